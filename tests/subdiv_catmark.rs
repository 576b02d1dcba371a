//! Catmull–Clark refinement against values worked out by hand from the
//! Catmark rules: a cube's first level, fully sharp meshes that refine
//! bilinearly, the linear blend of semi-sharp edges, boundary corners
//! under both boundary rules, affine invariance of the stencils, holes,
//! the faces `Boundary::None` leaves out, and the error paths.

use tessera::subdiv::{Boundary, CatmarkOptions, Refiner, Tags, TriangleRule, INFINITELY_SHARP};
use tessera::surface::shapes;

/// The cube [−1, 1]³ (the library's unit cube scaled about its centre):
/// positions, face offsets, face vertices.
fn cube() -> (Vec<[f64; 3]>, Vec<usize>, Vec<u32>) {
    let c = shapes::cube();
    let p = c
        .positions()
        .iter()
        .map(|x| x.map(|v| 2.0 * v - 1.0))
        .collect();
    (p, c.offsets().to_vec(), c.indices().to_vec())
}

fn refine(
    p: &[[f64; 3]],
    offsets: &[usize],
    indices: &[u32],
    tags: &Tags,
    options: &CatmarkOptions,
    levels: usize,
) -> (Refiner, Vec<[f64; 3]>) {
    let r = Refiner::catmark(p.len(), offsets, indices, tags, options, levels).unwrap();
    let flat: Vec<f64> = p.iter().flatten().copied().collect();
    let out = r.interpolate(&flat, 3, levels).unwrap();
    let pts = out.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    (r, pts)
}

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    (0..3).all(|d| (a[d] - b[d]).abs() < 1e-14)
}

#[test]
fn cube_first_level_by_hand() {
    let (p, o, i) = cube();
    let (r, q) = refine(&p, &o, &i, &Tags::default(), &CatmarkOptions::default(), 1);
    let l = r.level(1);
    assert_eq!(
        (l.num_vertices(), l.num_faces(), l.num_edges()),
        (26, 24, 48)
    );
    // Vertex children first: corner (1,1,1) (vertex 7, valence 3) moves to
    // V/3 + Σ neighbours/9 + Σ face points/9 = 5/9 per coordinate.
    assert!(close(q[7], [5.0 / 9.0; 3]), "{:?}", q[7]);
    assert!(close(q[0], [-5.0 / 9.0; 3]));
    // Face points next: face 1 (z = 1) has its centroid at (0, 0, 1).
    assert!(close(q[8 + 1], [0.0, 0.0, 1.0]));
    // Edge points last, in order of first appearance: edge 0 is (0, 2),
    // from (−1,−1,−1) to (−1,1,−1): ends and face points (z = −1, x = −1)
    // averaged.
    assert_eq!(l.num_vertices(), 8 + 6 + 12);
    assert_eq!(r.level(0).edge(0), [0, 2]);
    assert!(close(q[14], [-0.75, 0.0, -0.75]), "{:?}", q[14]);
    // Child face 0 is the corner-0 quad of face 0: [V0, E(0,2), F0, E(1,0)].
    assert_eq!(l.face(0)[0], 0);
    assert_eq!(l.face(0)[2], 8);
}

#[test]
fn infinitely_sharp_everywhere_refines_bilinearly() {
    let (p, o, i) = cube();
    let creases: Vec<([u32; 2], f32)> = (0..6)
        .flat_map(|f| (0..4).map(move |j| (f, j)))
        .map(|(f, j)| ([i[4 * f + j], i[4 * f + (j + 1) % 4]], INFINITELY_SHARP))
        .collect();
    let tags = Tags {
        creases,
        ..Default::default()
    };
    let (r, q) = refine(&p, &o, &i, &tags, &CatmarkOptions::default(), 3);
    // Corners (vertex children keep their numbers) stay, and every vertex
    // stays on the cube's surface.
    for v in 0..8 {
        assert!(close(q[v], p[v]));
    }
    for x in &q {
        assert!(x.iter().any(|c| (c.abs() - 1.0).abs() < 1e-15), "{x:?}");
    }
    assert_eq!(r.level(3).num_faces(), 6 * 64);
}

#[test]
fn semi_sharp_edge_points_blend_linearly_below_one() {
    // One crease edge (0, 2) of the cube with sharpness s: its edge point is
    // s · midpoint + (1 − s) · smooth point for s ≤ 1, the midpoint above.
    let (p, o, i) = cube();
    let point = |s: f32| {
        let tags = Tags {
            creases: vec![([0, 2], s)],
            ..Default::default()
        };
        refine(&p, &o, &i, &tags, &CatmarkOptions::default(), 1).1[14]
    };
    let (smooth, mid) = (point(0.0), [-1.0, 0.0, -1.0]);
    for s in [0.25f32, 0.5, 1.0] {
        let w = f64::from(s);
        let expected = [0, 1, 2].map(|d| w * mid[d] + (1.0 - w) * smooth[d]);
        assert!(close(point(s), expected), "{s}");
    }
    assert!(close(point(2.5), mid));
    assert!(close(point(INFINITELY_SHARP), mid));
}

#[test]
fn boundary_corners_follow_the_boundary_rule() {
    // A single quad: its corners are valence-2 boundary vertices.
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    let (o, i) = (vec![0, 4], vec![0, 1, 2, 3]);
    let edge_only = refine(&p, &o, &i, &Tags::default(), &CatmarkOptions::default(), 1).1;
    // Crease rule: 3/4 corner + 1/8 of each neighbour.
    assert!(close(edge_only[0], [0.125, 0.125, 0.0]));
    let corner = CatmarkOptions {
        boundary: Boundary::EdgeAndCorner,
        ..Default::default()
    };
    let fixed = refine(&p, &o, &i, &Tags::default(), &corner, 2).1;
    assert!(close(fixed[0], [0.0; 3]) && close(fixed[2], [1.0, 1.0, 0.0]));
    // Boundary edge points are midpoints.
    assert!(close(edge_only[4 + 1], [0.5, 0.0, 0.0]));
}

#[test]
fn stencils_reproduce_affine_functions() {
    // Triangles and a pentagon mixed with quads, both triangle rules, a
    // crease and a corner: every stencil is an affine combination, so a
    // linear function of the positions refines to the same function of
    // the refined positions.
    let p: Vec<[f64; 3]> = (0..9)
        .map(|n| [(n % 3) as f64, (n / 3) as f64, ((n * 7) % 5) as f64 * 0.1])
        .collect();
    let faces: Vec<Vec<u32>> = vec![
        vec![0, 1, 4, 3],
        vec![1, 2, 5],
        vec![1, 5, 4],
        vec![3, 4, 5, 8, 7, 6],
    ];
    let mut offsets = vec![0];
    let mut indices = Vec::new();
    for f in &faces {
        indices.extend_from_slice(f);
        offsets.push(indices.len());
    }
    let tags = Tags {
        creases: vec![([1, 4], 1.5)],
        corners: vec![(2, 0.5)],
        holes: vec![],
    };
    for triangles in [TriangleRule::Catmark, TriangleRule::Smooth] {
        let options = CatmarkOptions {
            triangles,
            ..Default::default()
        };
        let (r, q) = refine(&p, &offsets, &indices, &tags, &options, 3);
        let f = |x: &[f64; 3]| 2.0 * x[0] - 0.5 * x[1] + 3.0 * x[2] + 1.0;
        let values: Vec<f64> = p.iter().map(f).collect();
        let refined = r.interpolate(&values, 1, 3).unwrap();
        for (x, v) in q.iter().zip(&refined) {
            assert!((f(x) - v).abs() < 1e-12, "{triangles:?}");
        }
    }
}

#[test]
fn holes_are_refined_but_not_output() {
    let (p, o, i) = cube();
    let tags = Tags {
        holes: vec![1],
        ..Default::default()
    };
    let r = Refiner::catmark(8, &o, &i, &tags, &CatmarkOptions::default(), 2).unwrap();
    let s = r.surface(2, &p).unwrap();
    assert_eq!(r.level(2).num_faces(), 96);
    assert_eq!(s.num_faces(), 80);
    // The hole does not change its neighbours: same points as without it.
    let full =
        Refiner::catmark(8, &o, &i, &Tags::default(), &CatmarkOptions::default(), 2).unwrap();
    assert_eq!(s.positions(), full.surface(2, &p).unwrap().positions());
}

/// An n × n open grid of unit quads (vertices row by row), and the same
/// grid with each quad split along a diagonal.
fn grid(n: u32) -> (Vec<[f64; 3]>, Vec<u32>, Vec<u32>) {
    let p = (0..=n)
        .flat_map(|j| (0..=n).map(move |i| [f64::from(i), f64::from(j), 0.0]))
        .collect();
    let (mut quads, mut tris) = (Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..n {
            let v = i + (n + 1) * j;
            let [a, b, c, d] = [v, v + 1, v + n + 2, v + n + 1];
            quads.extend([a, b, c, d]);
            tris.extend([a, b, c, a, c, d]);
        }
    }
    (p, quads, tris)
}

/// Under `Boundary::None` the faces at boundary vertices are holes: of a
/// 4 × 4 grid only the inner 2 × 2 quads (8 triangles) are output, and
/// tagging the bottom boundary infinitely sharp keeps its two middle
/// quads as well (OpenSubdiv's VTX_BOUNDARY_NONE; compared with it in
/// compare_osd_catmark).
#[test]
fn no_boundary_interpolation_makes_boundary_faces_holes() {
    let (p, quads, tris) = grid(4);
    let o4: Vec<usize> = (0..=16).map(|f| 4 * f).collect();
    let o3: Vec<usize> = (0..=32).map(|f| 3 * f).collect();
    let none = CatmarkOptions {
        boundary: Boundary::None,
        ..Default::default()
    };
    let r = Refiner::catmark(25, &o4, &quads, &Tags::default(), &none, 1).unwrap();
    assert_eq!(r.surface(1, &p).unwrap().num_faces(), 4 * 4);
    let bottom = Tags {
        creases: (0..4).map(|i| ([i, i + 1], INFINITELY_SHARP)).collect(),
        ..Default::default()
    };
    let r = Refiner::catmark(25, &o4, &quads, &bottom, &none, 1).unwrap();
    assert_eq!(r.surface(1, &p).unwrap().num_faces(), 6 * 4);
    let loop_none = tessera::subdiv::LoopOptions {
        boundary: Boundary::None,
        ..Default::default()
    };
    let r = Refiner::loop_(25, &o3, &tris, &Tags::default(), &loop_none, 1).unwrap();
    assert_eq!(r.surface(1, &p).unwrap().num_faces(), 8 * 4);
    // Edge-only keeps every face.
    let r = Refiner::catmark(
        25,
        &o4,
        &quads,
        &Tags::default(),
        &CatmarkOptions::default(),
        1,
    );
    assert_eq!(r.unwrap().surface(1, &p).unwrap().num_faces(), 16 * 4);
}

#[test]
fn bad_input_is_refused() {
    let (_, o, i) = cube();
    let opts = CatmarkOptions::default();
    let none = Tags::default();
    assert!(
        Refiner::catmark(7, &o, &i, &none, &opts, 1).is_err(),
        "index out of range"
    );
    assert!(
        Refiner::catmark(8, &[0, 2], &[0, 1], &none, &opts, 1).is_err(),
        "2-gon"
    );
    // A face listing a vertex twice is refined (as OpenSubdiv refines it),
    // not refused: one triangle 0 1 1 gives 3 + 1 + 3 vertices.
    let r = Refiner::catmark(8, &[0, 3], &[0, 1, 1], &none, &opts, 1).unwrap();
    assert_eq!((r.num_vertices(1), r.num_faces(1)), (8 + 1 + 3, 3));
    let not_edge = Tags {
        creases: vec![([0, 7], 1.0)],
        ..Default::default()
    };
    assert!(Refiner::catmark(8, &o, &i, &not_edge, &opts, 1).is_err());
    let bad_sharpness = Tags {
        creases: vec![([0, 2], f32::NAN)],
        ..Default::default()
    };
    assert!(Refiner::catmark(8, &o, &i, &bad_sharpness, &opts, 1).is_err());
    let bad_hole = Tags {
        holes: vec![6],
        ..Default::default()
    };
    assert!(Refiner::catmark(8, &o, &i, &bad_hole, &opts, 1).is_err());
    // 16 levels of a cube would need more than 2^32 vertices: refused
    // before any allocation.
    assert!(Refiner::catmark(8, &o, &i, &none, &opts, 16).is_err());
}

/// A mesh without faces refines to itself, so nothing bounds the work by
/// size: more than 15 levels (OpenSubdiv's limit too) are refused at once
/// for it as for any mesh, and 15 levels of it are its vertices again.
#[test]
fn levels_are_bounded_for_meshes_without_faces() {
    let opts = CatmarkOptions::default();
    let none = Tags::default();
    let start = std::time::Instant::now();
    for levels in [16, 1_000_000, usize::MAX] {
        let Err(e) = Refiner::catmark(3, &[0], &[], &none, &opts, levels) else {
            panic!("{levels} levels accepted");
        };
        assert!(e.to_string().contains("at most 15 levels"), "{e}");
    }
    assert!(
        start.elapsed().as_secs_f64() < 1.0,
        "refusals are immediate"
    );
    let r = Refiner::catmark(3, &[0], &[], &none, &opts, 15).expect("15 levels");
    assert_eq!((r.num_vertices(15), r.num_faces(15)), (3, 0));
}

/// Refinement reports one step per level, ending at 1, and stops with
/// `Cancelled` when the callback asks.
#[test]
fn refinement_reports_levels_and_can_be_cancelled() {
    let c = tessera::surface::shapes::cube();
    let opts = CatmarkOptions::default();
    let none = Tags::default();
    let seen = std::sync::Mutex::new(Vec::new());
    let record = |f: f64| {
        seen.lock().unwrap().push(f);
        true
    };
    let r =
        Refiner::catmark_with_progress(8, c.offsets(), c.indices(), &none, &opts, 4, Some(&record))
            .unwrap();
    assert_eq!(*seen.lock().unwrap(), [0.25, 0.5, 0.75, 1.0]);
    let plain = Refiner::catmark(8, c.offsets(), c.indices(), &none, &opts, 4).unwrap();
    assert_eq!(
        r.surface(4, c.positions()).unwrap(),
        plain.surface(4, c.positions()).unwrap()
    );
    let stop = |_: f64| false;
    let e =
        Refiner::catmark_with_progress(8, c.offsets(), c.indices(), &none, &opts, 4, Some(&stop))
            .err()
            .map(|e| e.kind);
    assert_eq!(e, Some(tessera::ErrorKind::Cancelled));
}
