//! Loop limit evaluation at (triangle, u, v): against the vertex limits
//! (`limit_loop`) of refined levels at dyadic parameters, against finite
//! differences of itself, against hand-worked polynomial reproduction on
//! a regular triangulated torus, and its error paths. The OpenSubdiv
//! comparison is tests/compare/compare_osd_limit_loop.cpp.

// Coordinate loops index several arrays at once.
#![allow(clippy::needless_range_loop)]

use tessera::subdiv::{
    limit_loop, Boundary, Creasing, Level, LimitEvaluator, LoopOptions, LoopWeights, Refiner, Tags,
    INFINITELY_SHARP,
};

struct Mesh {
    p: Vec<f64>,
    offsets: Vec<usize>,
    indices: Vec<u32>,
    tags: Tags,
    options: LoopOptions,
}

fn mesh(p: Vec<[f64; 3]>, faces: &[[u32; 3]]) -> Mesh {
    Mesh {
        p: p.into_iter().flatten().collect(),
        offsets: (0..=faces.len()).map(|i| 3 * i).collect(),
        indices: faces.iter().flatten().copied().collect(),
        tags: Tags::default(),
        options: LoopOptions::default(),
    }
}

fn icosahedron() -> Mesh {
    let m = tessera::surface::shapes::icosahedron();
    Mesh {
        p: m.positions().iter().flatten().copied().collect(),
        offsets: m.offsets().to_vec(),
        indices: m.indices().to_vec(),
        tags: Tags::default(),
        options: LoopOptions::default(),
    }
}

/// An open fan of 5 triangles around a raised centre.
fn fan(boundary: Boundary) -> Mesh {
    let mut p = vec![[0.0, 0.0, 0.5]];
    for k in 0..6 {
        let a = k as f64 * 0.9;
        p.push([a.cos(), a.sin(), 0.1 * k as f64]);
    }
    let faces: Vec<[u32; 3]> = (1..6).map(|k| [0, k, k + 1]).collect();
    let mut m = mesh(p, &faces);
    m.options.boundary = boundary;
    m
}

/// A tetrahedron with an infinitely sharp crease around face 0 1 2, a
/// semi-sharp edge 0–3 (1.5), and vertex 3 a sharp corner.
fn creased_tetrahedron() -> Mesh {
    let mut m = mesh(
        vec![
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ],
        &[[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
    );
    m.tags.creases = vec![
        ([0, 1], INFINITELY_SHARP),
        ([1, 2], INFINITELY_SHARP),
        ([2, 0], INFINITELY_SHARP),
        ([0, 3], 1.5),
    ];
    m.tags.corners = vec![(3, INFINITELY_SHARP)];
    m
}

/// An n × m torus of quads each split along the same diagonal: every
/// vertex has valence 6. Vertex (i, j) is i + n j.
fn torus(n: u32, m: u32) -> Mesh {
    let mut p = Vec::new();
    for j in 0..m {
        for i in 0..n {
            let (a, b) = (
                2.0 * std::f64::consts::PI * i as f64 / n as f64,
                2.0 * std::f64::consts::PI * j as f64 / m as f64,
            );
            let r = 2.0 + b.cos();
            p.push([r * a.cos(), r * a.sin(), b.sin()]);
        }
    }
    let id = |i: u32, j: u32| (i % n) + n * (j % m);
    let mut faces = Vec::new();
    for j in 0..m {
        for i in 0..n {
            faces.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
            faces.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    mesh(p, &faces)
}

fn meshes() -> Vec<(&'static str, Mesh)> {
    vec![
        ("icosahedron", icosahedron()),
        ("fan", fan(Boundary::EdgeOnly)),
        ("fan corners", fan(Boundary::EdgeAndCorner)),
        ("creased tetrahedron", creased_tetrahedron()),
        ("torus", torus(6, 5)),
    ]
}

fn diagonal(p: &[f64]) -> f64 {
    let mut lo = [f64::MAX; 3];
    let mut hi = [f64::MIN; 3];
    for q in p.chunks(3) {
        for d in 0..3 {
            lo[d] = lo[d].min(q[d]);
            hi[d] = hi[d].max(q[d]);
        }
    }
    (0..3).map(|d| (hi[d] - lo[d]).powi(2)).sum::<f64>().sqrt()
}

fn evaluator(m: &Mesh) -> LimitEvaluator {
    LimitEvaluator::loop_(
        m.p.len() / 3,
        &m.offsets,
        &m.indices,
        &m.tags,
        &m.options,
        &m.p,
        3,
    )
    .unwrap()
}

fn cross(a: &[f64], b: &[f64]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    a.map(|x| x / n)
}

/// For every face of level k: its base face and the ptex (u, v) of its
/// three vertices. Face f's children are 4f (corner 0), 4f + 1, 4f + 2
/// and the middle one 4f + 3 = [E1, E2, E0].
fn dyadic_faces(num_base: usize, k: usize) -> Vec<(usize, [[f64; 2]; 3])> {
    let mut faces: Vec<(usize, [[f64; 2]; 3])> = (0..num_base)
        .map(|f| (f, [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]))
        .collect();
    let mid = |a: [f64; 2], b: [f64; 2]| [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
    for _ in 0..k {
        faces = faces
            .iter()
            .flat_map(|&(f, [c0, c1, c2])| {
                let (e0, e1, e2) = (mid(c0, c1), mid(c1, c2), mid(c2, c0));
                [
                    (f, [c0, e0, e2]),
                    (f, [e0, c1, e1]),
                    (f, [e2, e1, c2]),
                    (f, [e1, e2, e0]),
                ]
            })
            .collect();
    }
    faces
}

/// The number of sharp edges at each vertex.
fn sharp_edges(l: &Level) -> Vec<usize> {
    let mut sharp = vec![0; l.num_vertices()];
    for e in 0..l.num_edges() {
        if l.edge_sharpness(e) > 0.0 {
            for v in l.edge(e) {
                sharp[v as usize] += 1;
            }
        }
    }
    sharp
}

#[test]
fn evaluation_matches_vertex_limits_at_dyadic_points() {
    for (name, m) in meshes() {
        let ev = evaluator(&m);
        let diag = diagonal(&m.p);
        let nv = m.p.len() / 3;
        let levels = if name == "creased tetrahedron" {
            3..=4
        } else {
            1..=3
        };
        for k in levels {
            let r = Refiner::loop_(nv, &m.offsets, &m.indices, &m.tags, &m.options, k).unwrap();
            let level = r.level(k);
            let vals = r.interpolate(&m.p, 3, k).unwrap();
            let lim = limit_loop(level, m.options.boundary, &vals, 3).unwrap();
            let sharp = sharp_edges(level);
            let corner = |p: usize| level.vertex_sharpness(p) > 0.0 || sharp[p] > 2;
            let mut checked = 0;
            for (g, (f, uv)) in dyadic_faces(m.offsets.len() - 1, k).iter().enumerate() {
                for (j, &[u, v]) in uv.iter().enumerate() {
                    let p = level.face(g)[j] as usize;
                    // Darts: OpenSubdiv's smooth mask is not the exact limit.
                    if sharp[p] == 1 && !corner(p) {
                        continue;
                    }
                    let s = ev.evaluate(*f, u, v).unwrap();
                    for d in 0..3 {
                        let err = (s.value[d] - lim.positions[3 * p + d]).abs();
                        assert!(
                            err < 1e-12 * diag,
                            "{name} k={k} face {g} corner {j}: {err}"
                        );
                    }
                    // The normal du × dv agrees with T1 × T2 up to sign
                    // (the masks' orientation follows the ring) at smooth
                    // vertices; at creases (whose cross tangent is not exact
                    // at irregular ones) it is perpendicular to the crease
                    // tangent T1; corners take one-sided differences.
                    let n = unit(cross(&s.du, &s.dv));
                    let (t1, t2) = (
                        &lim.tangents1[3 * p..3 * p + 3],
                        &lim.tangents2[3 * p..3 * p + 3],
                    );
                    if !corner(p) && sharp[p] == 0 {
                        let t = unit(cross(t1, t2));
                        let dot: f64 = (0..3).map(|d| n[d] * t[d]).sum();
                        assert!(
                            1.0 - dot.abs() < 1e-10,
                            "{name} k={k} face {g} corner {j}: normals {n:?} {t:?}"
                        );
                    } else if !corner(p) {
                        let t = unit([t1[0], t1[1], t1[2]]);
                        let dot: f64 = (0..3).map(|d| n[d] * t[d]).sum();
                        assert!(dot.abs() < 1e-10, "{name} k={k} face {g} corner {j}: {dot}");
                    }
                    checked += 1;
                }
            }
            assert!(checked > 0);
        }
    }
}

#[test]
fn normals_point_out_of_closed_meshes() {
    // du × dv follows the face's orientation (counter-clockwise seen from
    // outside): on the icosahedron it points away from the centre.
    let m = icosahedron();
    let ev = evaluator(&m);
    for f in 0..20 {
        for &(u, v) in &[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.25, 0.5), (0.3, 0.3)] {
            let s = ev.evaluate(f, u, v).unwrap();
            let n = cross(&s.du, &s.dv);
            let out: f64 = (0..3).map(|d| n[d] * s.value[d]).sum();
            assert!(out > 0.0, "face {f} at ({u}, {v})");
        }
    }
}

#[test]
fn derivatives_match_finite_differences() {
    let h = 1e-6;
    for (name, m) in meshes() {
        let ev = evaluator(&m);
        let diag = diagonal(&m.p);
        for f in 0..m.offsets.len() - 1 {
            for &(u, v) in &[
                (0.2, 0.3),
                (0.6, 0.15),
                (0.1, 0.7),
                (0.3, 0.3),
                (0.45, 0.45),
            ] {
                let s = ev.evaluate(f, u, v).unwrap();
                let pu = ev.evaluate(f, u + h, v).unwrap();
                let mu = ev.evaluate(f, u - h, v).unwrap();
                let pv = ev.evaluate(f, u, v + h).unwrap();
                let mv = ev.evaluate(f, u, v - h).unwrap();
                for d in 0..3 {
                    let fu = (pu.value[d] - mu.value[d]) / (2.0 * h);
                    let fv = (pv.value[d] - mv.value[d]) / (2.0 * h);
                    assert!(
                        (fu - s.du[d]).abs() < 1e-6 * diag,
                        "{name} face {f} ({u}, {v}) du: {fu} vs {}",
                        s.du[d]
                    );
                    assert!(
                        (fv - s.dv[d]).abs() < 1e-6 * diag,
                        "{name} face {f} ({u}, {v}) dv: {fv} vs {}",
                        s.dv[d]
                    );
                }
            }
        }
    }
}

#[test]
fn regular_patch_reproduces_quadratics() {
    // On the regular lattice the limit of the lattice function p(i, j) is
    // p plus the second moments of the limit mask 1/2, 1/12 × 6: with
    // neighbours (±1, 0), (0, ±1), ±(1, −1), i² gains 4/12 = 1/3 and i j
    // gains −2/12 = −1/6; linear functions are reproduced. Torus vertex
    // (i, j) carries (i, i², i j) with i, j ∈ 0..8, so the patches away
    // from the seams see a polynomial.
    let (n, mm) = (8u32, 8u32);
    let mut m = torus(n, mm);
    m.p = (0..n * mm)
        .flat_map(|v| {
            let (i, j) = ((v % n) as f64, (v / n) as f64);
            [i, i * i, i * j]
        })
        .collect();
    let ev = evaluator(&m);
    // Face 2 (i + n j) is [(i, j), (i+1, j), (i, j+1)]; 2 (...) + 1 is
    // [(i+1, j), (i+1, j+1), (i, j+1)].
    let (i0, j0) = (3u32, 4u32);
    for &(u, v) in &[(1.0 / 3.0, 1.0 / 3.0), (0.1, 0.6), (0.0, 0.0), (0.5, 0.5)] {
        let s = ev.evaluate((2 * (i0 + n * j0)) as usize, u, v).unwrap();
        let (x, y) = (i0 as f64 + u, j0 as f64 + v);
        let want = [x, x * x + 1.0 / 3.0, x * y - 1.0 / 6.0];
        let du = [1.0, 2.0 * x, y];
        let dv = [0.0, 0.0, x];
        for d in 0..3 {
            assert!((s.value[d] - want[d]).abs() < 1e-12, "({u}, {v}) {d}");
            assert!((s.du[d] - du[d]).abs() < 1e-12, "({u}, {v}) du {d}");
            assert!((s.dv[d] - dv[d]).abs() < 1e-12, "({u}, {v}) dv {d}");
        }
        // The second triangle of the quad: vertex 0 at (i+1, j), u towards
        // (i+1, j+1), v towards (i, j+1).
        let s = ev.evaluate((2 * (i0 + n * j0) + 1) as usize, u, v).unwrap();
        let (x, y) = (i0 as f64 + 1.0 - v, j0 as f64 + u + v);
        let want = [x, x * x + 1.0 / 3.0, x * y - 1.0 / 6.0];
        // ∂/∂u = ∂/∂y, ∂/∂v = ∂/∂y − ∂/∂x.
        let du = [0.0, 0.0, x];
        let dv = [-1.0, -2.0 * x, x - y];
        for d in 0..3 {
            assert!((s.value[d] - want[d]).abs() < 1e-12, "({u}, {v}) {d}");
            assert!((s.du[d] - du[d]).abs() < 1e-12, "({u}, {v}) du {d}");
            assert!((s.dv[d] - dv[d]).abs() < 1e-12, "({u}, {v}) dv {d}");
        }
    }
}

#[test]
fn warren_weights_evaluate_their_own_limit() {
    // Warren's β differs from Loop's at valence 5: the icosahedron's
    // vertex limits differ, and the evaluator follows the refinement.
    let mut m = icosahedron();
    m.options.weights = LoopWeights::Warren;
    let ev = evaluator(&m);
    let loop_ev = evaluator(&icosahedron());
    let a = ev.evaluate(0, 0.0, 0.0).unwrap();
    let b = loop_ev.evaluate(0, 0.0, 0.0).unwrap();
    assert!((a.value[0] - b.value[0]).abs() > 1e-4);
    // Level 3 of Warren's refinement against the evaluator at 1/8 steps:
    // a vertex near the irregular corner converges towards it.
    let r = Refiner::loop_(12, &m.offsets, &m.indices, &m.tags, &m.options, 6).unwrap();
    let vals = r.interpolate(&m.p, 3, 6).unwrap();
    // Vertex 0 keeps its number; its level-6 position approaches the limit.
    let err: f64 = (0..3).map(|d| (vals[d] - a.value[d]).abs()).sum();
    let err0: f64 = (0..3).map(|d| (m.p[d] - a.value[d]).abs()).sum();
    assert!(err < 0.05 * err0, "{err} {err0}");
}

#[test]
fn evaluator_errors() {
    let m = icosahedron();
    let ev = evaluator(&m);
    assert!(ev.is_loop());
    assert_eq!(ev.num_ptex_faces(), 20);
    assert_eq!(ev.ptex_face(7).unwrap(), 7);
    assert!(ev.evaluate(20, 0.1, 0.1).is_err());
    assert!(ev.evaluate(0, 0.6, 0.5).is_err());
    assert!(ev.evaluate(0, -0.1, 0.5).is_err());
    assert!(ev.evaluate(0, f64::NAN, 0.5).is_err());
    assert!(ev.evaluate(0, 0.5, 0.5).is_ok());
    let quad = LimitEvaluator::loop_(
        4,
        &[0, 4],
        &[0, 1, 2, 3],
        &Tags::default(),
        &LoopOptions::default(),
        &[0.0; 4],
        1,
    );
    assert!(quad.is_err());
    let bad = LimitEvaluator::loop_(
        12,
        &m.offsets,
        &m.indices,
        &m.tags,
        &m.options,
        &m.p[..30],
        3,
    );
    assert!(bad.is_err());
    let mut nan = m.p.clone();
    nan[4] = f64::INFINITY;
    assert!(
        LimitEvaluator::loop_(12, &m.offsets, &m.indices, &m.tags, &m.options, &nan, 3).is_err()
    );
    let many = ev
        .evaluate_many(&[0, 3, 19], &[[0.1, 0.2], [0.0, 1.0], [0.5, 0.25]])
        .unwrap();
    let one = ev.evaluate(3, 0.0, 1.0).unwrap();
    assert_eq!(&many.values[3..6], &one.value[..]);
    assert!(ev.evaluate_many(&[0], &[[0.7, 0.7]]).is_err());
}

/// Regression: exactly on an infinitely sharp edge the derivatives are
/// those of the face's own surface (the crease box-spline patch), checked
/// against one-sided second-order differences stepping into the face, on
/// edges at v = 0, u = 0 and u + v = 1: inside sub-triangle edges, and at
/// crease vertices of levels 1 and 2 (a = 1/4, 1/2, 3/4), where the crease
/// masks of the face's own sector give them, on both sides of the crease.
#[test]
fn derivatives_on_sharp_edges_are_one_sided() {
    let m = creased_tetrahedron();
    let ev = evaluator(&m);
    let diag = diagonal(&m.p);
    let h = 1e-4;
    let sharp = |a: u32, b: u32| {
        m.tags
            .creases
            .iter()
            .any(|&([x, y], s)| s >= INFINITELY_SHARP && ((x, y) == (a, b) || (x, y) == (b, a)))
    };
    let mut checked = 0;
    for f in 0..m.offsets.len() - 1 {
        let fv = &m.indices[m.offsets[f]..m.offsets[f + 1]];
        for e in 0..3 {
            if !sharp(fv[e], fv[(e + 1) % 3]) {
                continue;
            }
            for a in [0.25, 0.3, 0.5, 0.55, 0.75, 0.8] {
                // The point, the direction along the edge and the one into
                // the face, in (u, v).
                let (p, along, inward): ([f64; 2], [f64; 2], [f64; 2]) = match e {
                    0 => ([a, 0.0], [1.0, 0.0], [0.0, 1.0]),
                    1 => ([1.0 - a, a], [-1.0, 1.0], [-1.0, 0.0]),
                    _ => ([0.0, 1.0 - a], [0.0, -1.0], [1.0, 0.0]),
                };
                let at = |d: [f64; 2], x: f64| {
                    ev.evaluate(f, p[0] + x * d[0], p[1] + x * d[1])
                        .unwrap()
                        .value
                };
                let s = ev.evaluate(f, p[0], p[1]).unwrap();
                let (fa, fb) = (at(along, h), at(along, -h));
                let (f1, f2) = (at(inward, h), at(inward, 2.0 * h));
                for d in 0..3 {
                    let da = (fa[d] - fb[d]) / (2.0 * h);
                    let di = (-3.0 * s.value[d] + 4.0 * f1[d] - f2[d]) / (2.0 * h);
                    let ga = along[0] * s.du[d] + along[1] * s.dv[d];
                    let gi = inward[0] * s.du[d] + inward[1] * s.dv[d];
                    assert!(
                        (da - ga).abs() < 1e-6 * diag && (di - gi).abs() < 1e-6 * diag,
                        "face {f} edge {e} at {p:?}: along {da} vs {ga}, inward {di} vs {gi}"
                    );
                }
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 36);
}

/// Regression: with Chaikin creasing a ring of semi-sharp edges of varying
/// sharpness on a regular torus; the evaluator's values at the level-2
/// dyadic points agree with the exact vertex limits of the globally
/// refined level 5, where all sharpness has decayed.
#[test]
fn chaikin_crease_ring_matches_refined_limits() {
    let mut m = torus(8, 6);
    let sharpness = [0.5, 1.5, 3.0, 2.2, 0.8, 4.0, 1.2, 2.7];
    m.tags.creases = (0..8)
        .map(|i| ([i, (i + 1) % 8], sharpness[i as usize]))
        .collect();
    m.options.creasing = Creasing::Chaikin;
    let ev = evaluator(&m);
    let diag = diagonal(&m.p);
    let nv = m.p.len() / 3;
    let k = 5;
    let r = Refiner::loop_(nv, &m.offsets, &m.indices, &m.tags, &m.options, k).unwrap();
    let level = r.level(k);
    assert!((0..level.num_edges()).all(|e| level.edge_sharpness(e) <= 0.0));
    let vals = r.interpolate(&m.p, 3, k).unwrap();
    let lim = limit_loop(level, m.options.boundary, &vals, 3).unwrap();
    let mut checked = 0;
    for (g, (f, uv)) in dyadic_faces(m.offsets.len() - 1, k).iter().enumerate() {
        for (j, &[u, v]) in uv.iter().enumerate() {
            if (4.0 * u).fract() != 0.0 || (4.0 * v).fract() != 0.0 {
                continue;
            }
            let p = level.face(g)[j] as usize;
            let s = ev.evaluate(*f, u, v).unwrap();
            for d in 0..3 {
                let err = (s.value[d] - lim.positions[3 * p + d]).abs();
                assert!(err < 1e-12 * diag, "face {f} ({u}, {v}): {err}");
            }
            checked += 1;
        }
    }
    assert!(checked > 0);
}
