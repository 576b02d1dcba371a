//! Regular B-spline patches of a face (with phantom points across sharp
//! edges), their basis and the limit at an irregular corner.

use super::*;

/// A 4×4 B-spline control grid over a face, `[i][j]` with i along u and j
/// along v (the face spans i, j ∈ {1, 2}): a vertex, or a phantom point
/// mirrored across an infinitely sharp edge of the face.
pub(super) type PatchGrid = [[Option<u32>; 4]; 4];

/// The vertices of `face` if it has `n`, and the sharpness of its edge
/// from each vertex to the next.
pub(super) fn sided_face<'a>(
    level: &'a Level,
    inc: &Incidence,
    face: usize,
    n: usize,
) -> Option<(&'a [u32], Vec<f32>)> {
    let p = level.face(face);
    if p.len() != n {
        return None;
    }
    let sharpness = (0..n).map(|k| inc.sharpness_between(level, p[k], p[(k + 1) % n]));
    Some((p, sharpness.collect()))
}

/// The face (if any) with the directed edge a → b.
pub(super) fn face_with(level: &Level, inc: &Incidence, a: u32, b: u32) -> Option<(u32, u32)> {
    inc.faces(a).iter().copied().find(|&(f, j)| {
        let fv = level.face(f as usize);
        fv[(j as usize + 1) % fv.len()] == b
    })
}

/// The control grid of `face` if its limit surface is one uniform bicubic
/// B-spline patch: a quad whose corners are each smooth and regular
/// (valence 4, no sharp edge), regular crease vertices (two infinitely
/// sharp edges, one of them an edge of the face, the face in a two-face
/// sector) or corners (the corner rule with both of the face's edges there
/// infinitely sharp), no semi-sharp edge or vertex at any corner, and all
/// neighbours quads. Infinitely sharp edges of the face get mirrored
/// phantom rows (p = 2 p_edge − p_inner), as OpenSubdiv's boundary
/// patches do.
pub(super) fn regular_patch(level: &Level, inc: &Incidence, face: usize) -> Option<PatchGrid> {
    let (p, sharpness) = sided_face(level, inc, face, 4)?;
    let inf = |x: f32| x >= INFINITELY_SHARP;
    let sharp_edge: Vec<bool> = sharpness.into_iter().map(inf).collect();
    let mut g: PatchGrid = [[None; 4]; 4];
    // PatchGrid places (i, j) of the corners, of the outward neighbours a_k
    // (next to p_k) and b_k (next to p_{k+1}) across edge k, and of the
    // diagonal at corner k.
    const CORNER: [(usize, usize); 4] = [(1, 1), (2, 1), (2, 2), (1, 2)];
    const A: [(usize, usize); 4] = [(1, 0), (3, 1), (2, 3), (0, 2)];
    const B: [(usize, usize); 4] = [(2, 0), (3, 2), (1, 3), (0, 1)];
    const DIAG: [(usize, usize); 4] = [(0, 0), (3, 0), (3, 3), (0, 3)];
    for k in 0..4 {
        g[CORNER[k].0][CORNER[k].1] = Some(p[k]);
    }
    let mut across = [None; 4];
    for k in 0..4 {
        if sharp_edge[k] {
            continue;
        }
        let (nf, j) = face_with(level, inc, p[(k + 1) % 4], p[k])?;
        let n = level.face(nf as usize);
        if n.len() != 4 {
            return None;
        }
        let (a, b) = (n[(j as usize + 2) % 4], n[(j as usize + 3) % 4]);
        g[A[k].0][A[k].1] = Some(a);
        g[B[k].0][B[k].1] = Some(b);
        across[k] = Some((a, b));
    }
    for k in 0..4 {
        let v = p[k];
        let prev = (k + 3) % 4;
        let vs = level.vertex_sharpness(v as usize);
        let edges = inc.edges(v);
        let sharpness: Vec<f32> = edges
            .iter()
            .map(|&e| level.edge_sharpness(e as usize))
            .collect();
        if (vs > 0.0 && !inf(vs)) || sharpness.iter().any(|&x| x > 0.0 && !inf(x)) {
            return None;
        }
        let n_sharp = sharpness.iter().filter(|&&x| x > 0.0).count();
        match (sharp_edge[k], sharp_edge[prev]) {
            (false, false) => {
                if vs > 0.0 || n_sharp > 0 || edges.len() != 4 || inc.faces(v).len() != 4 {
                    return None;
                }
                let (a, _) = across[k]?;
                let (h, j) = face_with(level, inc, a, v)?;
                let hv = level.face(h as usize);
                if hv.len() != 4 {
                    return None;
                }
                g[DIAG[k].0][DIAG[k].1] = Some(hv[(j as usize + 3) % 4]);
            }
            (true, false) => {
                let (_, b) = across[prev]?;
                if vs > 0.0 || n_sharp != 2 || !inf(inc.sharpness_between(level, v, b)) {
                    return None;
                }
            }
            (false, true) => {
                let (a, _) = across[k]?;
                if vs > 0.0 || n_sharp != 2 || !inf(inc.sharpness_between(level, v, a)) {
                    return None;
                }
            }
            (true, true) => {
                if !(inf(vs) || n_sharp > 2) {
                    return None;
                }
            }
        }
    }
    Some(g)
}

/// Cubic B-spline basis at t and its derivative.
pub(super) fn basis(t: f64) -> ([f64; 4], [f64; 4]) {
    let s = 1.0 - t;
    (
        [
            s * s * s / 6.0,
            (3.0 * t * t * t - 6.0 * t * t + 4.0) / 6.0,
            (-3.0 * t * t * t + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
            t * t * t / 6.0,
        ],
        [
            -s * s / 2.0,
            (3.0 * t * t - 4.0 * t) / 2.0,
            (-3.0 * t * t + 2.0 * t + 1.0) / 2.0,
            t * t / 2.0,
        ],
    )
}

/// Evaluates the patch of `grid` at (s, t): value, and derivatives times
/// `scale`, into `out`. Phantom points are mirrored first across the edge
/// rows, then at the corners.
pub(super) fn bspline(
    grid: &PatchGrid,
    values: &[f64],
    c: usize,
    s: f64,
    t: f64,
    scale: f64,
    out: &mut [f64],
) {
    let mut pts = vec![0.0; 16 * c];
    let idx = |i: usize, j: usize| (i * 4 + j) * c;
    let mut known = [[false; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            if let Some(v) = grid[i][j] {
                pts[idx(i, j)..idx(i, j) + c].copy_from_slice(&values[v as usize * c..][..c]);
                known[i][j] = true;
            }
        }
    }
    let mirror =
        |pts: &mut Vec<f64>, (i, j): (usize, usize), a: (usize, usize), b: (usize, usize)| {
            for x in 0..c {
                pts[idx(i, j) + x] = 2.0 * pts[idx(a.0, a.1) + x] - pts[idx(b.0, b.1) + x];
            }
        };
    // Edge rows and columns: the row beyond a sharp edge of the face.
    for m in 1..3 {
        for (out_, edge, inner) in [
            ((m, 0), (m, 1), (m, 2)),
            ((3, m), (2, m), (1, m)),
            ((m, 3), (m, 2), (m, 1)),
            ((0, m), (1, m), (2, m)),
        ] {
            if !known[out_.0][out_.1] {
                mirror(&mut pts, out_, edge, inner);
                known[out_.0][out_.1] = true;
            }
        }
    }
    for (ci, cj) in [(0, 0), (3, 0), (3, 3), (0, 3)] {
        if known[ci][cj] {
            continue;
        }
        let (n1, n2) = if ci == 0 { (1, 2) } else { (2, 1) };
        let (m1, m2) = if cj == 0 { (1, 2) } else { (2, 1) };
        // The row beyond a sharp edge along u is phantom when (ci, m1) is
        // real; mirror along v from the column otherwise.
        if grid[ci][m1].is_some() || grid[n1][cj].is_none() {
            mirror(&mut pts, (ci, cj), (ci, m1), (ci, m2));
        } else {
            mirror(&mut pts, (ci, cj), (n1, cj), (n2, cj));
        }
    }
    let (bu, du) = basis(s);
    let (bv, dv) = basis(t);
    out.iter_mut().for_each(|x| *x = 0.0);
    for i in 0..4 {
        for j in 0..4 {
            let (w, wu, wv) = (bu[i] * bv[j], du[i] * bv[j] * scale, bu[i] * dv[j] * scale);
            for x in 0..c {
                let p = pts[idx(i, j) + x];
                out[x] += w * p;
                out[c + x] += wu * p;
                out[2 * c + x] += wv * p;
            }
        }
    }
}

/// The values of vertex `a` less those of vertex `p` (`c` per vertex).
pub(super) fn difference(values: &[f64], c: usize, a: u32, p: u32) -> Vec<f64> {
    (0..c)
        .map(|x| values[a as usize * c + x] - values[p as usize * c + x])
        .collect()
}

/// Writes a corner's limit value `pos` and its derivatives `du`, `dv`
/// times `scale` to `out` (value, du, dv: `c` each).
pub(super) fn write_corner(out: &mut [f64], pos: &[f64], du: &[f64], dv: &[f64], scale: f64) {
    let c = pos.len();
    out[..c].copy_from_slice(pos);
    for x in 0..c {
        out[c + x] = du[x] * scale;
        out[2 * c + x] = dv[x] * scale;
    }
}

/// Corner `k` of `face` as its limit masks see it: the face's vertices
/// `fv`, the corner's vertex `p`, its ring started at the face and its rule.
pub(super) struct Corner<'a> {
    pub(super) face: usize,
    pub(super) k: usize,
    pub(super) fv: &'a [u32],
    pub(super) p: u32,
    pub(super) ring: Ring,
    pub(super) rule: Rule,
}

impl<'a> Corner<'a> {
    pub(super) fn new(level: &'a Level, inc: &Incidence, face: usize, k: usize) -> Self {
        let fv = level.face(face);
        let p = fv[k];
        let ring = ring(level, inc, p, Some(face as u32));
        let rule = rule_of(level.vertex_sharpness(p as usize), &ring);
        Corner {
            face,
            k,
            fv,
            p,
            ring,
            rule,
        }
    }
}

/// The limit value at a quad's corner and its derivatives along the face's
/// u and v (`c` values each): the vertex's limit masks, the tangents
/// taken along the face's leading edge (from the corner to the next
/// vertex) and trailing edge. The smooth tangent masks are divided by 12
/// and the crease and corner ones kept, which makes them the patch
/// derivatives at regular vertices; at irregular vertices they span the
/// tangent plane (true parametric derivatives vanish or diverge there).
pub(super) fn corner_limit(
    level: &Level,
    corner: Corner,
    values: &[f64],
    c: usize,
) -> [Vec<f64>; 3] {
    let (face, k, fv, p) = (corner.face, corner.k, corner.fv, corner.p);
    let mut r = corner.ring;
    let rule = match corner.rule {
        Rule::Crease(c0, c1) if r.interior && r.edges[0].1 <= 0.0 => {
            // Start the ring at the sharp edge that opens the face's sector.
            let n = r.edges.len();
            r.faces.rotate_left(c1);
            r.edges.rotate_left(c1);
            Rule::Crease(0, c0 + n - c1)
        }
        other => other,
    };
    let mut acc = catmark_masks(&r, rule).apply(level, &r, p, values, c);
    let (t1, t2) = (&acc[c..2 * c], &acc[2 * c..]);
    let diff = |a: u32| difference(values, c, a, p);
    let (lead, trail): (Vec<f64>, Vec<f64>) = match rule {
        Rule::Smooth if r.faces.len() > 2 => (
            t1.iter().map(|x| x / 12.0).collect(),
            t2.iter().map(|x| x / 12.0).collect(),
        ),
        Rule::Smooth => (t1.to_vec(), t2.to_vec()),
        Rule::Corner => (diff(fv[(k + 1) % 4]), diff(fv[(k + 3) % 4])),
        Rule::Crease(_, c1) => {
            let i = r
                .faces
                .iter()
                .position(|x| x.0 as usize == face)
                .expect("face around its corner");
            if i + 1 == c1 && r.edges[i].1 <= 0.0 {
                (t2.to_vec(), t1.iter().map(|x| -x).collect())
            } else {
                (t1.to_vec(), t2.to_vec())
            }
        }
    };
    let neg = |v: &[f64]| -> Vec<f64> { v.iter().map(|x| -x).collect() };
    let (du, dv) = match k {
        0 => (lead, trail),
        1 => (neg(&trail), lead),
        2 => (neg(&lead), neg(&trail)),
        _ => (trail, neg(&lead)),
    };
    acc.truncate(c);
    [acc, du, dv]
}
