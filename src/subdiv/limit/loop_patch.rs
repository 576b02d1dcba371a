//! The Loop parts of the limit evaluator: the regular triangle patch (the
//! quartic three-direction box spline of 12 control points) and the limit
//! masks at a triangle's corner with derivatives along its ptex (u, v).

use super::{face_with, loop_masks, ring, rule_of, Incidence, Level, LoopWeights, Rule};

/// Bernstein–Bézier ordinates (×24) over the patch triangle of the box
/// spline of each of the 12 control points of a regular patch. With the
/// patch at lattice (0, 0), (1, 0), (0, 1) (its vertices 0, 1, 2), the
/// points are, as OpenSubdiv orders them
/// (`Far::internal::EvalBasisBoxSplineTri`), in rows of constant lattice
/// v from v = −1 up, u increasing: (0, −1) (1, −1) (2, −1); (−1, 0)
/// (0, 0) (1, 0) (2, 0); (−1, 1) (0, 1) (1, 1); (−1, 2) (0, 2). Column order is
/// that of the quartic Bernstein polynomials w^i u^j v^k (w = 1 − u − v),
/// k = 0..4 outer and j = 0..4 − k inner. Derived by Loop subdivision of
/// a unit impulse on the regular lattice: the exact rational limits at the
/// 15 level-2 points of the triangle fix the quartic, and the 45 level-3
/// points agree with it exactly.
const BEZIER: [[u8; 15]; 12] = [
    [2, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
    [2, 3, 4, 3, 2, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0],
    [0, 0, 0, 1, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
    [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0],
    [12, 12, 8, 4, 2, 12, 10, 6, 3, 8, 6, 4, 4, 3, 2],
    [2, 4, 8, 12, 12, 3, 6, 10, 12, 4, 6, 8, 3, 4, 2],
    [0, 0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0],
    [2, 1, 0, 0, 0, 3, 1, 0, 0, 4, 1, 0, 3, 1, 2],
    [2, 3, 4, 3, 2, 4, 6, 6, 4, 8, 10, 8, 12, 12, 12],
    [0, 0, 0, 1, 2, 0, 0, 1, 3, 0, 1, 4, 1, 3, 2],
    [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 2],
    [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 2],
];

/// The control points of `face` if its limit surface is one box-spline
/// patch: each of its three vertices interior, smooth (no sharp edge, no
/// vertex sharpness) and of valence 6. Faces next to boundaries or sharp
/// edges are refined further instead (no phantom points).
pub(super) fn regular(level: &Level, inc: &Incidence, face: usize) -> Option<[u32; 12]> {
    let p = level.face(face);
    if p.len() != 3 {
        return None;
    }
    for &v in p {
        let faces = inc.faces(v).len();
        let edges = inc.edges(v);
        if faces != 6
            || edges.len() != 6
            || level.vertex_sharpness(v as usize) > 0.0
            || edges
                .iter()
                .any(|&e| level.edge_sharpness(e as usize) > 0.0)
        {
            return None;
        }
    }
    // The vertex across directed edge a → b of a counter-clockwise
    // triangle [a, b, c]: at lattice a + b − c.
    let across = |a: u32, b: u32| -> Option<u32> {
        let (f, j) = face_with(level, inc, b, a)?;
        Some(level.face(f as usize)[(j as usize + 2) % 3])
    };
    let (p0, p1, p2) = (p[0], p[1], p[2]);
    let q = across(p0, p1)?; // (1, −1)
    let r = across(p1, p2)?; // (1, 1)
    let s = across(p2, p0)?; // (−1, 1)
    Some([
        across(p0, q)?,
        q,
        across(q, p1)?,
        across(s, p0)?,
        p0,
        p1,
        across(p1, r)?,
        s,
        p2,
        r,
        across(p2, s)?,
        across(r, p2)?,
    ])
}

/// Evaluates the box-spline patch of `points` at (s, t): value, and the
/// derivatives times `scale`, into `out` (`c` components each).
pub(super) fn box_spline(
    points: &[u32; 12],
    values: &[f64],
    c: usize,
    s: f64,
    t: f64,
    scale: f64,
    out: &mut [f64],
) {
    let w = 1.0 - s - t;
    let pow = |x: f64, n: usize| -> f64 { (0..n).fold(1.0, |a, _| a * x) };
    let mut basis = [[0.0f64; 3]; 15];
    let mut n = 0;
    for k in 0..5usize {
        for j in 0..5 - k {
            let i = 4 - j - k;
            let m = (24 / [1, 1, 2, 6, 24][i] / [1, 1, 2, 6, 24][j] / [1, 1, 2, 6, 24][k]) as f64;
            let d = |e: usize, x: f64| {
                if e == 0 {
                    0.0
                } else {
                    e as f64 * pow(x, e - 1)
                }
            };
            let (wi, uj, vk) = (pow(w, i), pow(s, j), pow(t, k));
            let (dwi, duj, dvk) = (d(i, w), d(j, s), d(k, t));
            basis[n] = [
                m * wi * uj * vk,
                m * (duj * wi - dwi * uj) * vk,
                m * (dvk * wi - dwi * vk) * uj,
            ];
            n += 1;
        }
    }
    out.iter_mut().for_each(|x| *x = 0.0);
    for (p, row) in points.iter().zip(&BEZIER) {
        let mut wt = [0.0; 3];
        for (b, &o) in basis.iter().zip(row) {
            for q in 0..3 {
                wt[q] += b[q] * f64::from(o);
            }
        }
        let src = &values[*p as usize * c..][..c];
        for x in 0..c {
            out[x] += wt[0] / 24.0 * src[x];
            out[c + x] += wt[1] / 24.0 * scale * src[x];
            out[2 * c + x] += wt[2] / 24.0 * scale * src[x];
        }
    }
}

/// The limit value at corner k of triangle `face` with derivatives along
/// the ptex u and v (times `scale`), from Loop's limit masks. The
/// derivative along the face's edge e out of the corner is taken as
/// (cos φ T1 + sin φ T2) / 3, φ the edge's angle in the masks' frame: 2πe/n
/// at a smooth vertex; at a crease, π spread evenly over the sector holding
/// the face (from the crease's first sharp edge, or down to it from −π in
/// the other sector of an interior crease; the trailing edge of a one-face
/// sector at a right angle to the leading one). This is the patch derivative
/// at valence-6 and regular crease vertices; at irregular ones it is a
/// convention that spans the tangent plane with du × dv on the face's
/// side. Corners take one-sided differences along the face's edges.
#[allow(clippy::too_many_arguments)]
pub(super) fn corner_limit(
    level: &Level,
    inc: &Incidence,
    values: &[f64],
    c: usize,
    face: usize,
    k: usize,
    weights: LoopWeights,
    scale: f64,
    out: &mut [f64],
) {
    let fv = level.face(face);
    let p = fv[k];
    let r = ring(level, inc, p, Some(face as u32));
    let rule = rule_of(level.vertex_sharpness(p as usize), &r);
    let m = loop_masks(&r, rule, weights);
    let mut acc = vec![0.0; 3 * c];
    let mut add = |v: u32, w: [f64; 3]| {
        for x in 0..c {
            let val = values[v as usize * c + x];
            for (q, wq) in w.iter().enumerate() {
                acc[q * c + x] += wq * val;
            }
        }
    };
    for (&(e, _), &w) in r.edges.iter().zip(&m.e) {
        add(e, w);
    }
    add(p, m.v);
    let (pos, t1, t2) = (&acc[..c], &acc[c..2 * c], &acc[2 * c..]);
    let along = |phi: f64| -> Vec<f64> {
        let (cs, sn) = (phi.cos(), phi.sin());
        (0..c).map(|x| (cs * t1[x] + sn * t2[x]) / 3.0).collect()
    };
    let diff = |a: u32| -> Vec<f64> {
        (0..c)
            .map(|x| values[a as usize * c + x] - values[p as usize * c + x])
            .collect()
    };
    let ne = r.edges.len();
    let i = r
        .faces
        .iter()
        .position(|x| x.0 as usize == face)
        .expect("face around its corner");
    let pi = std::f64::consts::PI;
    let (lead, trail) = match rule {
        Rule::Corner => (diff(fv[(k + 1) % 3]), diff(fv[(k + 2) % 3])),
        Rule::Smooth => {
            let n = r.faces.len() as f64;
            let angle = |e: usize| 2.0 * pi * e as f64 / n;
            (along(angle(i)), along(angle(i + 1)))
        }
        Rule::Crease(c0, c1) => {
            let main = c0 <= i && i < c1;
            let angle = |e: usize| {
                if main {
                    pi * (e - c0) as f64 / (c1 - c0) as f64
                } else {
                    let other = ne - (c1 - c0);
                    -pi + pi * ((e + ne - c1) % ne) as f64 / other as f64
                }
            };
            let sector = if main { c1 - c0 } else { ne - (c1 - c0) };
            // A one-face sector spans π: its edges are collinear in the
            // frame, so the trailing direction is taken a right angle on.
            let trail = match sector {
                1 => angle(i) + pi / 2.0,
                _ => angle((i + 1) % ne),
            };
            (along(angle(i)), along(trail))
        }
    };
    let (du, dv): (Vec<f64>, Vec<f64>) = match k {
        0 => (lead, trail),
        1 => (
            trail.iter().map(|x| -x).collect(),
            lead.iter().zip(&trail).map(|(l, t)| l - t).collect(),
        ),
        _ => (
            trail.iter().zip(&lead).map(|(t, l)| t - l).collect(),
            lead.iter().map(|x| -x).collect(),
        ),
    };
    out[..c].copy_from_slice(pos);
    for x in 0..c {
        out[c + x] = du[x] * scale;
        out[2 * c + x] = dv[x] * scale;
    }
}
