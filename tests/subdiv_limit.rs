//! Limit evaluation: vertex limit masks against hand-worked values and
//! against themselves one level finer (a limit point is a fixed point of
//! refinement), and the (face, u, v) evaluator against the vertex limits
//! at dyadic parameters, against finite differences of itself, and its
//! error paths. The OpenSubdiv comparison is tests/compare/compare_osd_limit.cpp.

// Coordinate loops index several arrays at once.
#![allow(clippy::needless_range_loop)]

use tessera::subdiv::{
    limit_catmark, limit_loop, Boundary, CatmarkOptions, Level, LimitEvaluator, Refiner, Tags,
    INFINITELY_SHARP,
};

struct Mesh {
    p: Vec<f64>,
    offsets: Vec<usize>,
    indices: Vec<u32>,
    tags: Tags,
    options: CatmarkOptions,
}

fn mesh(p: Vec<[f64; 3]>, faces: &[&[u32]]) -> Mesh {
    let mut offsets = vec![0];
    let mut indices = Vec::new();
    for f in faces {
        indices.extend_from_slice(f);
        offsets.push(indices.len());
    }
    Mesh {
        p: p.into_iter().flatten().collect(),
        offsets,
        indices,
        tags: Tags::default(),
        options: CatmarkOptions::default(),
    }
}

fn cube() -> Mesh {
    let p = (0..8)
        .map(|i| [0, 1, 2].map(|b| if i >> b & 1 == 1 { 1.0 } else { -1.0 }))
        .collect();
    mesh(
        p,
        &[
            &[0, 2, 3, 1],
            &[4, 5, 7, 6],
            &[0, 1, 5, 4],
            &[2, 6, 7, 3],
            &[0, 4, 6, 2],
            &[1, 3, 7, 5],
        ],
    )
}

fn creased_cube() -> Mesh {
    let mut m = cube();
    m.tags.creases = vec![
        ([0, 2], 1.0),
        ([2, 3], 2.5),
        ([4, 5], INFINITELY_SHARP),
        ([5, 7], INFINITELY_SHARP),
        ([1, 5], INFINITELY_SHARP),
    ];
    m.tags.corners = vec![(6, INFINITELY_SHARP)];
    m
}

fn grid(boundary: Boundary) -> Mesh {
    let mut p = Vec::new();
    for j in 0..4 {
        for i in 0..4 {
            p.push([i as f64, j as f64, 0.1 * ((i * 3 + j * 5) % 4) as f64]);
        }
    }
    let faces: Vec<Vec<u32>> = (0..3)
        .flat_map(|j| (0..3).map(move |i| i + 4 * j))
        .map(|v| vec![v, v + 1, v + 5, v + 4])
        .collect();
    let refs: Vec<&[u32]> = faces.iter().map(|f| f.as_slice()).collect();
    let mut m = mesh(p, &refs);
    m.options.boundary = boundary;
    m
}

fn mixed() -> Mesh {
    let mut p = Vec::new();
    for k in 0..5 {
        let a = 2.0 * std::f64::consts::PI * k as f64 / 5.0;
        p.push([a.cos(), a.sin(), 0.0]);
    }
    for k in 0..5 {
        let a = 2.0 * std::f64::consts::PI * (k as f64 + 0.5) / 5.0;
        p.push([2.0 * a.cos(), 2.0 * a.sin(), -0.3]);
    }
    let mut faces: Vec<Vec<u32>> = vec![vec![0, 1, 2, 3, 4]];
    for k in 0..4u32 {
        faces.push(vec![k, 5 + k, (k + 1) % 5]);
        faces.push(vec![(k + 1) % 5, 5 + k, 5 + (k + 1) % 5]);
    }
    faces.push(vec![4, 9, 5, 0]);
    let refs: Vec<&[u32]> = faces.iter().map(|f| f.as_slice()).collect();
    mesh(p, &refs)
}

fn torus() -> Mesh {
    let (nu, nv) = (8u32, 6u32);
    let mut p = Vec::new();
    for j in 0..nv {
        for i in 0..nu {
            let (u, v) = (
                2.0 * std::f64::consts::PI * i as f64 / nu as f64,
                2.0 * std::f64::consts::PI * j as f64 / nv as f64,
            );
            p.push([
                (2.0 + 0.7 * v.cos()) * u.cos(),
                (2.0 + 0.7 * v.cos()) * u.sin(),
                0.7 * v.sin(),
            ]);
        }
    }
    let faces: Vec<Vec<u32>> = (0..nv)
        .flat_map(|j| {
            (0..nu).map(move |i| {
                vec![
                    i + nu * j,
                    (i + 1) % nu + nu * j,
                    (i + 1) % nu + nu * ((j + 1) % nv),
                    i + nu * ((j + 1) % nv),
                ]
            })
        })
        .collect();
    let refs: Vec<&[u32]> = faces.iter().map(|f| f.as_slice()).collect();
    mesh(p, &refs)
}

fn meshes() -> Vec<(&'static str, Mesh)> {
    vec![
        ("cube", cube()),
        ("creased cube", creased_cube()),
        ("grid, edge-only", grid(Boundary::EdgeOnly)),
        ("grid, edge-and-corner", grid(Boundary::EdgeAndCorner)),
        ("triangles and a pentagon", mixed()),
        ("torus", torus()),
    ]
}

fn diagonal(p: &[f64]) -> f64 {
    let mut lo = [f64::MAX; 3];
    let mut hi = [f64::MIN; 3];
    for c in p.chunks_exact(3) {
        for d in 0..3 {
            lo[d] = lo[d].min(c[d]);
            hi[d] = hi[d].max(c[d]);
        }
    }
    (0..3).map(|d| (hi[d] - lo[d]).powi(2)).sum::<f64>().sqrt()
}

fn refiner(m: &Mesh, levels: usize) -> Refiner {
    Refiner::catmark(
        m.p.len() / 3,
        &m.offsets,
        &m.indices,
        &m.tags,
        &m.options,
        levels,
    )
    .unwrap()
}

fn evaluator(m: &Mesh) -> LimitEvaluator {
    LimitEvaluator::new(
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

#[test]
fn cube_corner_limit_by_hand() {
    // Valence 3: n/(n+5) = 3/8 on the vertex, 4/(n(n+5)) = 1/6 on each
    // neighbour, 1/24 on each diagonal: (1,1,1) goes to 3/8 + 1/6 − 1/24
    // = 1/2 per coordinate.
    let m = cube();
    let r = refiner(&m, 0);
    let l = limit_catmark(&r, 0, &m.p, 3).unwrap();
    for v in 0..8 {
        for d in 0..3 {
            assert!((l.positions[3 * v + d] - 0.5 * m.p[3 * v + d]).abs() < 1e-15);
        }
        // The normal T1 × T2 points outwards along the diagonal.
        let n = unit(cross(
            &l.tangents1[3 * v..3 * v + 3],
            &l.tangents2[3 * v..3 * v + 3],
        ));
        let dir = unit([m.p[3 * v], m.p[3 * v + 1], m.p[3 * v + 2]]);
        assert!((0..3).map(|d| n[d] * dir[d]).sum::<f64>() > 1.0 - 1e-14);
    }
}

#[test]
fn crease_limit_by_hand() {
    // A boundary vertex of the open grid: 2/3 on it, 1/6 on each boundary
    // neighbour; T1 = (E[c0] − E[c1])/2 along the boundary.
    let m = grid(Boundary::EdgeOnly);
    let r = refiner(&m, 0);
    let l = limit_catmark(&r, 0, &m.p, 3).unwrap();
    let v = 1; // (1, 0), neighbours 0 and 2 on the boundary
    for d in 0..3 {
        let want = (4.0 * m.p[3 + d] + m.p[d] + m.p[6 + d]) / 6.0;
        assert!((l.positions[3 * v + d] - want).abs() < 1e-15);
    }
    let t1 = &l.tangents1[3..6];
    assert!((t1[0].abs() - 1.0).abs() < 1e-15 && t1[1].abs() < 1e-15);
    // Edge-and-corner: the valence-2 corner stays put; edge-only: it is
    // a crease vertex (2/3, 1/6, 1/6).
    let mc = grid(Boundary::EdgeAndCorner);
    let lc = limit_catmark(&refiner(&mc, 0), 0, &mc.p, 3).unwrap();
    assert_eq!(&lc.positions[..3], &mc.p[..3]);
    let want0 = (4.0 * m.p[0] + m.p[3] + m.p[12]) / 6.0;
    assert!((l.positions[0] - want0).abs() < 1e-15);
}

/// Darts: vertices with one sharp edge and no vertex sharpness, where
/// OpenSubdiv's limit mask (the smooth one) is not the exact limit.
fn darts(l: &Level) -> Vec<bool> {
    classify(l).0
}

/// Corners (the corner rule), whose tangent masks are the differences to
/// the first two edge ends, not a tangent plane.
fn corners(l: &Level) -> Vec<bool> {
    classify(l).1
}

/// Crease vertices (two sharp edges), whose two sides have their own
/// normals.
fn creases(l: &Level) -> Vec<bool> {
    classify(l).2
}

fn classify(l: &Level) -> (Vec<bool>, Vec<bool>, Vec<bool>) {
    let mut sharp = vec![0usize; l.num_vertices()];
    for e in 0..l.num_edges() {
        if l.edge_sharpness(e) > 0.0 {
            for v in l.edge(e) {
                sharp[v as usize] += 1;
            }
        }
    }
    let smooth = |v: usize| l.vertex_sharpness(v) == 0.0;
    (
        (0..l.num_vertices())
            .map(|v| sharp[v] == 1 && smooth(v))
            .collect(),
        (0..l.num_vertices())
            .map(|v| sharp[v] > 2 || !smooth(v))
            .collect(),
        (0..l.num_vertices())
            .map(|v| sharp[v] == 2 && smooth(v))
            .collect(),
    )
}

/// The limit of a vertex at level k equals the limit of its child at
/// level k + 1, and the normals agree, once no semi-sharp feature is left
/// (darts excepted: see [`darts`]).
#[test]
fn vertex_limits_are_fixed_under_refinement() {
    for (name, m) in meshes() {
        let r = refiner(&m, 5);
        let tol = 1e-13 * diagonal(&m.p);
        // Level 0 of the mixed mesh has triangles, where the quad masks
        // (OpenSubdiv's too) are not the limit; semi-sharp creases are gone
        // by level 3.
        let first = if m.tags.creases.is_empty() { 1 } else { 3 };
        for k in first..4 {
            let a = r.interpolate(&m.p, 3, k).unwrap();
            let b = r.interpolate(&m.p, 3, k + 1).unwrap();
            let la = limit_catmark(&r, k, &a, 3).unwrap();
            let lb = limit_catmark(&r, k + 1, &b, 3).unwrap();
            let l = r.level(k);
            let (darts, corners, creases) = (darts(l), corners(l), creases(l));
            for v in (0..r.level(k).num_vertices()).filter(|&v| !darts[v]) {
                for d in 0..3 {
                    let (x, y) = (la.positions[3 * v + d], lb.positions[3 * v + d]);
                    assert!(
                        (x - y).abs() < tol,
                        "{name} level {k} vertex {v}: {x} vs {y}"
                    );
                }
                let na = unit(cross(
                    &la.tangents1[3 * v..3 * v + 3],
                    &la.tangents2[3 * v..3 * v + 3],
                ));
                let nb = unit(cross(
                    &lb.tangents1[3 * v..3 * v + 3],
                    &lb.tangents2[3 * v..3 * v + 3],
                ));
                // Along a crease only the crease tangent is exact (the cross
                // tangent of an irregular crease vertex is Biermann's).
                let (ta, tb) = (
                    unit([0, 1, 2].map(|d| la.tangents1[3 * v + d])),
                    unit([0, 1, 2].map(|d| lb.tangents1[3 * v + d])),
                );
                let dot: f64 = if creases[v] {
                    (0..3).map(|d| ta[d] * tb[d]).sum()
                } else {
                    (0..3).map(|d| na[d] * nb[d]).sum()
                };
                assert!(
                    corners[v] || dot > 1.0 - 1e-12,
                    "{name} level {k} vertex {v}: normals {na:?} {nb:?}"
                );
            }
        }
    }
}

/// Level-`levels` descendants of every base face: (level face, ptex face,
/// ptex (u, v) of its four corners).
fn dyadic_faces(
    r: &Refiner,
    ev: &LimitEvaluator,
    levels: usize,
) -> Vec<(usize, usize, [[f64; 2]; 4])> {
    const CORNERS: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let offset = |l: usize, f: usize| (0..f).map(|g| r.level(l).face(g).len()).sum::<usize>();
    let mut todo: Vec<(usize, usize, usize, [f64; 2], f64)> = Vec::new();
    let base = r.level(0);
    for f in 0..base.num_faces() {
        let p = ev.ptex_face(f).unwrap();
        if base.face(f).len() == 4 {
            todo.push((0, f, p, [0.0, 0.0], 1.0));
        } else {
            for j in 0..base.face(f).len() {
                todo.push((1, offset(0, f) + j, p + j, [0.0, 0.0], 1.0));
            }
        }
    }
    let mut out = Vec::new();
    while let Some((l, f, p, o, size)) = todo.pop() {
        if l == levels {
            out.push((
                f,
                p,
                CORNERS.map(|c| [o[0] + size * c[0], o[1] + size * c[1]]),
            ));
            continue;
        }
        for q in 0..4 {
            let c = CORNERS[q];
            let h = size / 2.0;
            todo.push((
                l + 1,
                offset(l, f) + q,
                p,
                [o[0] + h * c[0], o[1] + h * c[1]],
                h,
            ));
        }
    }
    out
}

#[test]
fn evaluation_matches_vertex_limits_at_dyadic_points() {
    for (name, m) in meshes() {
        let levels = 3;
        let r = refiner(&m, levels);
        let ev = evaluator(&m);
        let pts = r.interpolate(&m.p, 3, levels).unwrap();
        let lim = limit_catmark(&r, levels, &pts, 3).unwrap();
        let tol = 1e-12 * diagonal(&m.p);
        let l = r.level(levels);
        let (darts, corners, creases) = (darts(l), corners(l), creases(l));
        let (mut worst, mut worst_normal) = (0.0f64, 0.0f64);
        for (f, ptex, uvs) in dyadic_faces(&r, &ev, levels) {
            for (k, [u, v]) in uvs.into_iter().enumerate() {
                let vert = r.level(levels).face(f)[k] as usize;
                let s = ev.evaluate(ptex, u, v).unwrap();
                if darts[vert] {
                    continue;
                }
                for d in 0..3 {
                    worst = worst.max((s.value[d] - lim.positions[3 * vert + d]).abs());
                }
                let n = unit(cross(&s.du, &s.dv));
                let nl = unit(cross(
                    &lim.tangents1[3 * vert..3 * vert + 3],
                    &lim.tangents2[3 * vert..3 * vert + 3],
                ));
                let dot: f64 = (0..3).map(|d| n[d] * nl[d]).sum();
                if creases[vert] {
                    // Either side: the crease tangent lies in the plane.
                    let t = unit([0, 1, 2].map(|d| lim.tangents1[3 * vert + d]));
                    let along: f64 = (0..3).map(|d| n[d] * t[d]).sum();
                    worst_normal = worst_normal.max(along.abs());
                } else if !corners[vert] {
                    worst_normal = worst_normal.max(1.0 - dot);
                }
            }
        }
        assert!(worst < tol, "{name}: max |difference| {worst:e}");
        assert!(
            worst_normal < 1e-10,
            "{name}: normals differ, 1 − cos {worst_normal:e}"
        );
    }
}

/// At a dart the evaluator descends instead of applying the smooth mask:
/// OpenSubdiv's limit of the dart's child approaches its value level by
/// level.
#[test]
fn dart_limit_is_approached_by_finer_masks() {
    let m = creased_cube();
    let ev = evaluator(&m);
    // Vertex 4 is a dart (edge 4–5 infinitely sharp): ptex 1 at (0, 0).
    let exact = ev.evaluate(1, 0.0, 0.0).unwrap().value;
    let r = refiner(&m, 7);
    let mut last = f64::MAX;
    for k in 3..=7 {
        let pts = r.interpolate(&m.p, 3, k).unwrap();
        let lim = limit_catmark(&r, k, &pts, 3).unwrap();
        let d = (0..3)
            .map(|d| (lim.positions[12 + d] - exact[d]).abs())
            .fold(0.0, f64::max);
        assert!(d < 0.75 * last, "level {k}: {d:e} after {last:e}");
        last = d;
    }
}

#[test]
fn derivatives_match_finite_differences() {
    for (name, m) in meshes() {
        let ev = evaluator(&m);
        let scale = diagonal(&m.p);
        let h = 1e-6;
        // n-gon sub-faces: derivatives twice the ptex ones (OpenSubdiv's scale).
        let quad = |p: usize| {
            (0..m.offsets.len() - 1)
                .any(|f| ev.ptex_face(f).unwrap() == p && m.offsets[f + 1] - m.offsets[f] == 4)
        };
        for ptex in 0..ev.num_ptex_faces() {
            let k = if quad(ptex) { 1.0 } else { 2.0 };
            for &[u, v] in &[[0.3, 0.7], [0.51, 0.13], [0.9, 0.45], [0.02, 0.97]] {
                let s = ev.evaluate(ptex, u, v).unwrap();
                let pu = ev.evaluate(ptex, u + h, v).unwrap();
                let mu = ev.evaluate(ptex, u - h, v).unwrap();
                let pv = ev.evaluate(ptex, u, v + h).unwrap();
                let mv = ev.evaluate(ptex, u, v - h).unwrap();
                for d in 0..3 {
                    let fu = k * (pu.value[d] - mu.value[d]) / (2.0 * h);
                    let fv = k * (pv.value[d] - mv.value[d]) / (2.0 * h);
                    assert!(
                        (fu - s.du[d]).abs() < 1e-6 * scale && (fv - s.dv[d]).abs() < 1e-6 * scale,
                        "{name} ptex {ptex} ({u}, {v}): du {} vs {fu}, dv {} vs {fv}",
                        s.du[d],
                        s.dv[d]
                    );
                }
            }
        }
    }
}

#[test]
fn regular_torus_patch_is_the_bspline_of_its_grid() {
    // The 8×6 torus is regular everywhere: the centre of face 0 is its
    // 4×4 grid weighted by the tensor product of the cubic B-spline basis
    // at 1/2, (1, 23, 23, 1)/48, along u and v.
    let m = torus();
    let ev = evaluator(&m);
    let w = [1.0 / 48.0, 23.0 / 48.0, 23.0 / 48.0, 1.0 / 48.0];
    let idx = |i: i32, j: i32| (i.rem_euclid(8) + 8 * j.rem_euclid(6)) as usize;
    let mut want = [0.0; 3];
    for a in 0..4 {
        for b in 0..4 {
            let v = idx(a - 1, b - 1);
            for d in 0..3 {
                want[d] += w[a as usize] * w[b as usize] * m.p[3 * v + d];
            }
        }
    }
    let s = ev.evaluate(0, 0.5, 0.5).unwrap();
    for d in 0..3 {
        assert!((s.value[d] - want[d]).abs() < 1e-14);
    }
}

#[test]
fn evaluate_many_matches_evaluate() {
    let m = creased_cube();
    let ev = evaluator(&m);
    let ptex: Vec<u32> = (0..6).collect();
    let uv: Vec<[f64; 2]> = (0..6).map(|i| [0.1 * i as f64, 0.3]).collect();
    let many = ev.evaluate_many(&ptex, &uv).unwrap();
    for i in 0..6 {
        let s = ev.evaluate(i, uv[i][0], uv[i][1]).unwrap();
        assert_eq!(&many.values[3 * i..3 * i + 3], &s.value[..]);
        assert_eq!(&many.du[3 * i..3 * i + 3], &s.du[..]);
        assert_eq!(&many.dv[3 * i..3 * i + 3], &s.dv[..]);
    }
}

#[test]
fn evaluator_errors() {
    let m = mixed();
    let ev = evaluator(&m);
    // A pentagon (5 ptex faces), 8 triangles (3 each) and a quad.
    assert_eq!(ev.num_ptex_faces(), 5 + 8 * 3 + 1);
    assert!(ev.evaluate(30, 0.5, 0.5).is_err());
    assert!(ev.evaluate(0, 1.5, 0.5).is_err());
    assert!(ev.evaluate(0, 0.5, -0.1).is_err());
    assert!(ev.evaluate(0, f64::NAN, 0.5).is_err());
    assert!(ev.evaluate_many(&[0, 1], &[[0.5, 0.5]]).is_err());
    assert!(ev
        .evaluate_many(&[0, 99], &[[0.5, 0.5], [0.5, 0.5]])
        .is_err());
    let n = m.p.len() / 3;
    let bad = LimitEvaluator::new(n, &m.offsets, &m.indices, &m.tags, &m.options, &m.p, 2);
    assert!(bad.is_err());
    let mut p = m.p.clone();
    p[4] = f64::INFINITY;
    assert!(LimitEvaluator::new(n, &m.offsets, &m.indices, &m.tags, &m.options, &p, 3).is_err());
    let mut holed = cube();
    holed.tags.holes = vec![2];
    let eh = evaluator(&holed);
    assert!(eh.evaluate(2, 0.5, 0.5).is_err());
    assert!(eh.evaluate(1, 0.5, 0.5).is_ok());
}

/// The icosahedron scaled onto the unit sphere, as flat arrays.
fn icosahedron() -> (Vec<f64>, Vec<usize>, Vec<u32>) {
    let m = tessera::surface::shapes::icosahedron();
    let r = m.positions()[0].iter().map(|x| x * x).sum::<f64>().sqrt();
    let p = m
        .positions()
        .iter()
        .flat_map(|q| q.map(|x| x / r))
        .collect();
    (p, m.offsets().to_vec(), m.indices().to_vec())
}

#[test]
fn loop_icosahedron_by_hand() {
    // Valence 5: β = 3/8 + cos(2π/5)/4, γ = (5/8 − β²)/5, e = 1/(5 + 3/(8γ))
    // per neighbour; neighbours lie at v·n = 1/√5 on the unit sphere, so
    // the limit is v (1 − 5e + 5e/√5); the tangents are orthogonal to v.
    let (p, o, i) = icosahedron();
    let level = Level::new(12, &o, &i, &[], &[], &[]).unwrap();
    let l = limit_loop(&level, Boundary::EdgeOnly, &p, 3).unwrap();
    let beta = 0.375 + 0.25 * (2.0 * std::f64::consts::PI / 5.0).cos();
    let gamma = (0.625 - beta * beta) / 5.0;
    let e = 1.0 / (5.0 + 3.0 / (8.0 * gamma));
    let k = 1.0 - 5.0 * e + 5.0 * e / 5f64.sqrt();
    for v in 0..12 {
        let pv = &p[3 * v..3 * v + 3];
        for d in 0..3 {
            assert!((l.positions[3 * v + d] - k * pv[d]).abs() < 1e-15);
        }
        for t in [&l.tangents1, &l.tangents2] {
            let dot: f64 = (0..3).map(|d| t[3 * v + d] * pv[d]).sum();
            assert!(dot.abs() < 1e-14);
        }
        let n = unit(cross(
            &l.tangents1[3 * v..3 * v + 3],
            &l.tangents2[3 * v..3 * v + 3],
        ));
        assert!((0..3).map(|d| n[d] * pv[d]).sum::<f64>() > 1.0 - 1e-14);
    }
}

#[test]
fn loop_fan_boundary_and_corner() {
    // A fan of 4 triangles around vertex 0 (open): the boundary vertices
    // are creases (2/3, 1/6, 1/6 along the rim), the end vertices of the
    // rim valence-2 corners under edge-and-corner.
    let p = vec![
        0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0, 0.0,
    ];
    let i = vec![0, 1, 2, 0, 2, 3, 0, 3, 4];
    let o = vec![0, 3, 6, 9];
    let level = Level::new(5, &o, &i, &[], &[], &[]).unwrap();
    let l = limit_loop(&level, Boundary::EdgeOnly, &p, 3).unwrap();
    // Vertex 0: boundary, crease through rim neighbours 1 and 4.
    for d in 0..3 {
        let want = (4.0 * p[d] + p[3 + d] + p[12 + d]) / 6.0;
        assert!((l.positions[d] - want).abs() < 1e-15);
    }
    // Vertex 2: crease along the rim 1–2–3.
    for d in 0..3 {
        let want = (4.0 * p[6 + d] + p[3 + d] + p[9 + d]) / 6.0;
        assert!((l.positions[6 + d] - want).abs() < 1e-15);
    }
    let lc = limit_loop(&level, Boundary::EdgeAndCorner, &p, 3).unwrap();
    assert_eq!(&lc.positions[3..6], &p[3..6]);
    assert_ne!(&l.positions[3..6], &p[3..6]);
    // Corner tangents at vertex 1 (one face, 0 → 1 → 2): 3 (E0 − V) and
    // 3 (E1 − V) with E0 = vertex 2, E1 = vertex 0.
    for d in 0..3 {
        assert!((lc.tangents1[3 + d] - 3.0 * (p[6 + d] - p[3 + d])).abs() < 1e-15);
        assert!((lc.tangents2[3 + d] - 3.0 * (p[d] - p[3 + d])).abs() < 1e-15);
    }
    assert!(limit_loop(&level, Boundary::EdgeOnly, &p[..6], 3).is_err());
    let quad = Level::new(4, &[0, 4], &[0, 1, 2, 3], &[], &[], &[]).unwrap();
    assert!(limit_loop(&quad, Boundary::EdgeOnly, &p[..12], 3).is_err());
}
