//! The Loop parts of the limit evaluator: the regular triangle patch (the
//! quartic three-direction box spline of 12 control points) and the limit
//! masks at a triangle's corner with derivatives along its ptex (u, v).

use super::{
    difference, face_with, loop_masks, sided_face, Corner, Incidence, Level, LoopWeights, Ring,
    Rule, INFINITELY_SHARP,
};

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

/// A control point of a patch: a vertex (weights 1, 0, 0) or a phantom
/// point, the combination a + b − c of three vertices.
pub(super) type Cv = [(u32, f64); 3];

/// A box-spline patch over a triangle: its 12 control points for the
/// triangle's vertices taken from `rotation` on (the patch's vertex i is
/// the face's vertex (i + rotation) mod 3).
pub(super) struct Patch {
    points: [Cv; 12],
    rotation: usize,
}

/// The patch of `face` if its limit surface is one box-spline patch:
/// each of its three vertices interior, smooth (no sharp edge, no vertex
/// sharpness) and of valence 6; or one edge of the face infinitely sharp,
/// its two ends regular crease vertices (no vertex sharpness, exactly two
/// sharp edges, both infinitely sharp, three faces on the face's side)
/// and the third vertex smooth of valence 6. Beyond the sharp edge the
/// points are phantoms mirrored through it (p = a + b − c, the lattice
/// reflection), as OpenSubdiv's boundary triangle patches fold them.
pub(super) fn regular(level: &Level, inc: &Incidence, face: usize) -> Option<Patch> {
    let (p, sharp) = sided_face(level, inc, face, 3)?;
    let inf = |x: f32| x >= INFINITELY_SHARP;
    let rotation = match sharp.iter().filter(|&&x| x > 0.0).count() {
        0 => 0,
        1 => (0..3).find(|&k| inf(sharp[k]))?,
        _ => return None,
    };
    let crease = sharp[rotation] > 0.0;
    let q = [p[rotation], p[(rotation + 1) % 3], p[(rotation + 2) % 3]];
    let smooth = |v: u32| {
        let edges = inc.edges(v);
        inc.faces(v).len() == 6
            && edges.len() == 6
            && level.vertex_sharpness(v as usize) <= 0.0
            && edges
                .iter()
                .all(|&e| level.edge_sharpness(e as usize) <= 0.0)
    };
    // A regular crease vertex of the sharp edge v–along whose other sharp
    // edge goes to `other`, three faces from `along`'s (other ≠ along: a
    // smaller sector wraps the walk round to the sharp edge itself).
    let crease_vertex = |v: u32, along: u32, other: u32| {
        let sharp = inc.sharp_edges(level, v);
        other != along
            && level.vertex_sharpness(v as usize) <= 0.0
            && sharp.len() == 2
            && sharp.iter().all(|&x| inf(x))
            && inf(inc.sharpness_between(level, v, other))
    };
    // The vertex across directed edge a → b of a counter-clockwise
    // triangle [a, b, c]: at lattice a + b − c.
    let across = |a: u32, b: u32| -> Option<u32> {
        let (f, j) = face_with(level, inc, b, a)?;
        Some(level.face(f as usize)[(j as usize + 2) % 3])
    };
    let real = |v: u32| -> Cv { [(v, 1.0), (v, 0.0), (v, 0.0)] };
    let phantom = |a: u32, b: u32, c: u32| -> Cv { [(a, 1.0), (b, 1.0), (c, -1.0)] };
    let (q0, q1, q2) = (q[0], q[1], q[2]);
    let r = across(q1, q2)?; // (1, 1)
    let s = across(q2, q0)?; // (−1, 1)
    let w = across(s, q0)?; // (−1, 0)
    let e = across(q1, r)?; // (2, 0)
    let bottom = if crease {
        if !smooth(q2) || !crease_vertex(q0, q1, w) || !crease_vertex(q1, q0, e) {
            return None;
        }
        [phantom(q0, w, s), phantom(q0, q1, q2), phantom(q1, e, r)]
    } else {
        if !q.iter().all(|&v| smooth(v)) {
            return None;
        }
        let b = across(q0, q1)?; // (1, −1)
        [real(across(q0, b)?), real(b), real(across(b, q1)?)]
    };
    Some(Patch {
        points: [
            bottom[0],
            bottom[1],
            bottom[2],
            real(w),
            real(q0),
            real(q1),
            real(e),
            real(s),
            real(q2),
            real(r),
            real(across(q2, s)?),
            real(across(r, q2)?),
        ],
        rotation,
    })
}

/// Evaluates `patch` at the face's (s, t): value, and the derivatives
/// along the face's (s, t) times `scale`, into `out` (`c` components
/// each).
pub(super) fn box_spline(
    patch: &Patch,
    values: &[f64],
    c: usize,
    s: f64,
    t: f64,
    scale: f64,
    out: &mut [f64],
) {
    // The patch's own coordinates: its (s, t) are the barycentric weights
    // of its vertices 1 and 2.
    let w = 1.0 - s - t;
    let (ps, pt) = match patch.rotation {
        0 => (s, t),
        1 => (t, w),
        _ => (w, s),
    };
    let weights = basis_weights(ps, pt);
    out.iter_mut().for_each(|x| *x = 0.0);
    let mut acc = vec![0.0; 3 * c];
    for (cv, wt) in patch.points.iter().zip(&weights) {
        for &(v, f) in cv {
            if f == 0.0 {
                continue;
            }
            let src = &values[v as usize * c..][..c];
            for x in 0..c {
                for q in 0..3 {
                    acc[q * c + x] += f * wt[q] * src[x];
                }
            }
        }
    }
    // Chain rule from the patch's (s', t') to the face's (s, t).
    for x in 0..c {
        let (a, b) = (acc[c + x], acc[2 * c + x]);
        let (ds, dt) = match patch.rotation {
            0 => (a, b),
            1 => (-b, a - b),
            _ => (b - a, -a),
        };
        out[x] = acc[x];
        out[c + x] = ds * scale;
        out[2 * c + x] = dt * scale;
    }
}

/// The 12 box-spline basis functions at (s, t) with their s and t
/// derivatives.
fn basis_weights(s: f64, t: f64) -> [[f64; 3]; 12] {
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
    let mut out = [[0.0; 3]; 12];
    for (o, row) in out.iter_mut().zip(&BEZIER) {
        for (b, &x) in basis.iter().zip(row) {
            for q in 0..3 {
                o[q] += b[q] * f64::from(x) / 24.0;
            }
        }
    }
    out
}

/// The limit value at a triangle's corner and its derivatives along the
/// ptex u and v (`c` values each), from Loop's limit masks. The
/// derivative along the face's edge e out of the corner is taken as
/// (cos φ T1 + sin φ T2) / 3, φ the edge's angle in the masks' frame: 2πe/n
/// at a smooth vertex; at a crease, π spread evenly over the sector holding
/// the face from the sharp edge that opens it, with the masks of that
/// sector (the cross tangent T2 is one-sided; the trailing edge of a
/// one-face sector at a right angle to the leading one). This is the patch
/// derivative at valence-6 and regular crease vertices, on either side of
/// an interior crease; at irregular ones it is a convention that spans the
/// tangent plane with du × dv on the face's side. Corners take one-sided
/// differences along the face's edges.
pub(super) fn corner_limit(
    level: &Level,
    corner: Corner,
    values: &[f64],
    c: usize,
    weights: LoopWeights,
) -> [Vec<f64>; 3] {
    let (face, k, fv, p) = (corner.face, corner.k, corner.fv, corner.p);
    let (mut r, mut rule) = (corner.ring, corner.rule);
    let ne = r.edges.len();
    let at = |r: &Ring| {
        r.faces
            .iter()
            .position(|x| x.0 as usize == face)
            .expect("face around its corner")
    };
    // The crease masks' T2 is the one-sided tangent into the sector from
    // the first sharp edge to the last; a face in the other sector of an
    // interior crease takes the masks of the ring started at the last one.
    if let Rule::Crease(c0, c1) = rule {
        if r.interior && !(c0..c1).contains(&at(&r)) {
            r.faces.rotate_left(c1);
            r.edges.rotate_left(c1);
            rule = Rule::Crease(0, ne - (c1 - c0));
        }
    }
    let mut acc = loop_masks(&r, rule, weights).apply(level, &r, p, values, c);
    let (t1, t2) = (&acc[c..2 * c], &acc[2 * c..]);
    let along = |phi: f64| -> Vec<f64> {
        let (cs, sn) = (phi.cos(), phi.sin());
        (0..c).map(|x| (cs * t1[x] + sn * t2[x]) / 3.0).collect()
    };
    let diff = |a: u32| difference(values, c, a, p);
    let i = at(&r);
    let pi = std::f64::consts::PI;
    let (lead, trail) = match rule {
        Rule::Corner => (diff(fv[(k + 1) % 3]), diff(fv[(k + 2) % 3])),
        Rule::Smooth => {
            let n = r.faces.len() as f64;
            let angle = |e: usize| 2.0 * pi * e as f64 / n;
            (along(angle(i)), along(angle(i + 1)))
        }
        Rule::Crease(c0, c1) => {
            // Modulo the ring: a crease along a non-manifold fin keeps its
            // faces and edges in level order.
            let angle = |e: usize| pi * ((e + ne - c0) % ne) as f64 / (c1 - c0) as f64;
            // A one-face sector spans π: its edges are collinear in the
            // frame, so the trailing direction is taken a right angle on.
            let trail = match c1 - c0 {
                1 => angle(i) + pi / 2.0,
                _ => angle(i + 1),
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
    acc.truncate(c);
    [acc, du, dv]
}
