//! Tetrahedral meshes: linking, boundary, location, interpolation and
//! gradients against brute force and analytic ground truth.

mod common;

use tessera::tet::{BuildOptions, TetMesh, BOUNDARY, OUTSIDE};

/// A jittered n³-cell grid of the unit cube split into 6 Kuhn tets per cell
/// (all containing the cell diagonal), positively oriented.
fn kuhn_cube(n: usize, jitter: f64, keep: impl Fn(usize, usize, usize) -> bool) -> TetMesh {
    let m = n + 1;
    let mut rng = 12345u64;
    let mut rand = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut points = Vec::new();
    for k in 0..m {
        for j in 0..m {
            for i in 0..m {
                let mut p = [i, j, k].map(|c| c as f64 / n as f64);
                for (a, c) in [i, j, k].into_iter().enumerate() {
                    if c > 0 && c < n {
                        p[a] += jitter * rand() / n as f64;
                    }
                }
                points.push(p);
            }
        }
    }
    let id = |i: usize, j: usize, k: usize| (i + m * (j + m * k)) as u32;
    let mut tets = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                if !keep(i, j, k) {
                    continue;
                }
                let c = |d: [usize; 3]| id(i + d[0], j + d[1], k + d[2]);
                // Paths from corner 000 to 111 along the axes, one per permutation.
                for perm in [
                    [0, 1, 2],
                    [1, 2, 0],
                    [2, 0, 1],
                    [0, 2, 1],
                    [2, 1, 0],
                    [1, 0, 2],
                ] {
                    let mut d = [0usize; 3];
                    let mut t = [c(d); 4];
                    for (s, &a) in perm.iter().enumerate() {
                        d[a] = 1;
                        t[s + 1] = c(d);
                    }
                    tets.push(t);
                }
            }
        }
    }
    TetMesh::new(
        points,
        tets,
        BuildOptions {
            fix_orientation: true,
        },
    )
    .unwrap()
}

fn brute_contains(mesh: &TetMesh, p: [f64; 3]) -> Vec<usize> {
    (0..mesh.num_tets())
        .filter(|&t| mesh.barycentric(t, p).iter().all(|&w| w >= -1e-12))
        .collect()
}

#[test]
fn linking_and_boundary_of_a_cube() {
    let n = 4;
    let mesh = kuhn_cube(n, 0.3, |_, _, _| true);
    assert_eq!(mesh.num_tets(), 6 * n * n * n);
    let opp = mesh.opposite();
    for (h, &g) in opp.iter().enumerate() {
        if g != BOUNDARY {
            assert_eq!(opp[g as usize] as usize, h, "links are symmetric");
            assert_ne!(g as usize / 4, h / 4);
            let mut a = mesh.half_face(h);
            let mut b = mesh.half_face(g as usize);
            a.sort();
            b.sort();
            assert_eq!(a, b);
        }
    }
    let boundary = mesh.boundary_surface();
    assert_eq!(boundary.triangles.len(), 2 * 6 * n * n);
    assert_eq!(boundary.points.len(), 6 * n * n + 2);
    // Outward orientation: the divergence theorem gives the enclosed volume.
    let volume: f64 = boundary
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| boundary.points[v as usize]);
            (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0]))
                / 6.0
        })
        .sum();
    assert!((volume - 1.0).abs() < 1e-12, "{volume}");
    let total: f64 = (0..mesh.num_tets()).map(|t| mesh.volume(t)).sum();
    assert!((total - 1.0).abs() < 1e-12);
}

#[test]
fn location_matches_brute_force_in_a_non_convex_mesh() {
    // An L-shaped block with a notch: walks leave through the notch and must
    // fall back to the grid.
    let mesh = kuhn_cube(5, 0.4, |i, _, k| !(i >= 2 && k >= 2));
    let mut rng = 99u64;
    let mut rand = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64
    };
    let pts: Vec<[f64; 3]> = (0..3000)
        .map(|_| [rand() * 1.2 - 0.1, rand() * 1.2 - 0.1, rand() * 1.2 - 0.1])
        .collect();
    let mut found = vec![0u32; pts.len()];
    mesh.locate_batch(&pts, &mut found).unwrap();
    let mut inside = 0;
    for (p, &t) in pts.iter().zip(&found) {
        let brute = brute_contains(&mesh, *p);
        if t == OUTSIDE {
            assert!(brute.is_empty(), "{p:?} is in {brute:?}");
        } else {
            inside += 1;
            assert!(brute.contains(&(t as usize)), "{p:?}: {t} not in {brute:?}");
            // A hint far away gives a containing tet too.
            let again = mesh.locate(*p, Some(0)).unwrap();
            assert!(brute.contains(&again));
        }
    }
    assert!(inside > 1000 && inside < 2500, "{inside}");
}

#[test]
fn points_on_vertices_faces_and_boundary_are_inside() {
    let mesh = kuhn_cube(3, 0.0, |_, _, _| true);
    for p in [
        [0.0, 0.0, 0.0],
        [1.0, 1.0, 1.0],
        [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0],
        [0.5, 0.5, 1.0],
        [0.5, 0.0, 0.25],
    ] {
        let t = mesh.locate(p, None).unwrap_or_else(|| panic!("{p:?} lost"));
        assert!(mesh.barycentric(t, p).iter().all(|&w| w >= -1e-15));
    }
    for p in [
        [1.0 + 1e-15, 0.5, 0.5],
        [-1e-300, 0.5, 0.5],
        [f64::NAN, 0.5, 0.5],
    ] {
        assert_eq!(mesh.locate(p, None), None, "{p:?}");
    }
}

#[test]
fn linear_fields_are_reproduced() {
    let mut mesh = kuhn_cube(4, 0.35, |_, _, _| true);
    let g = [0.7, -1.3, 2.1];
    let f = |p: [f64; 3]| 0.25 + g[0] * p[0] + g[1] * p[1] + g[2] * p[2];
    let values = mesh.points().iter().map(|&p| f(p)).collect();
    let a = mesh.add_attribute("linear", values).unwrap();
    for tg in mesh.tet_gradients(a).unwrap() {
        for c in 0..3 {
            assert!((tg[c] - g[c]).abs() < 1e-12, "{tg:?}");
        }
    }
    let vg = mesh.vertex_gradients(a).unwrap();
    for v in &vg {
        for c in 0..3 {
            assert!((v[c] - g[c]).abs() < 1e-12, "{v:?}");
        }
    }
    let pts: Vec<[f64; 3]> = (0..500)
        .map(|i| {
            let s = i as f64 / 500.0;
            [s, (s * 7.3).fract(), (s * 13.1).fract()]
        })
        .collect();
    let mut tets = vec![0; pts.len()];
    let mut vals = vec![0.0; pts.len()];
    mesh.interpolate_batch(a, &pts, f64::NAN, &mut tets, &mut vals)
        .unwrap();
    for ((p, &t), v) in pts.iter().zip(&tets).zip(&vals) {
        assert!((v - f(*p)).abs() < 1e-13, "{p:?}: {v} vs {}", f(*p));
        let ga = mesh.gradient_at(&vg, t as usize, *p);
        for c in 0..3 {
            assert!((ga[c] - g[c]).abs() < 1e-12);
        }
    }
}

#[test]
fn orientation_is_checked_and_fixed() {
    let points = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 1.0, 1.0],
    ];
    // Tet 1 shares face (1,2,3) and is given negatively oriented.
    let tets = vec![[0, 1, 2, 3], [1, 3, 2, 4]];
    let e = TetMesh::new(points.clone(), tets.clone(), BuildOptions::default()).unwrap_err();
    assert!(
        e.message.contains("tet 1") && e.message.contains("negatively"),
        "{}",
        e.message
    );
    let mesh = TetMesh::new(
        points.clone(),
        tets,
        BuildOptions {
            fix_orientation: true,
        },
    )
    .unwrap();
    assert_eq!(mesh.flipped(), 1);
    assert_eq!(mesh.tets()[1], [1, 3, 4, 2]);
    assert_eq!(mesh.neighbor(0, 0), Some(1));
    assert!(mesh.volume(1) > 0.0);

    let flat = vec![[0, 1, 2, 2]];
    let e = TetMesh::new(
        points.clone(),
        flat,
        BuildOptions {
            fix_orientation: true,
        },
    )
    .unwrap_err();
    assert!(e.message.contains("zero volume"), "{}", e.message);
    let e = TetMesh::new(points.clone(), vec![[0, 1, 2, 9]], BuildOptions::default()).unwrap_err();
    assert!(e.message.contains("out of range"), "{}", e.message);
    let mut nan = points.clone();
    nan[3][1] = f64::NAN;
    let e = TetMesh::new(nan, vec![[0, 1, 2, 3]], BuildOptions::default()).unwrap_err();
    assert!(e.message.contains("vertex 3"), "{}", e.message);
    let e = TetMesh::new(points, vec![], BuildOptions::default()).unwrap_err();
    assert!(e.message.contains("no tets"), "{}", e.message);
}

#[test]
fn tetrahedralized_grids_link_and_interpolate_like_trilinear_at_vertices() {
    use tessera::grid::marschner_lobb;
    use tessera::tet::{tetrahedralize_grid, CellSplit};
    let g = marschner_lobb(9).unwrap();
    for (split, per_cell) in [(CellSplit::Five, 5), (CellSplit::Six, 6)] {
        let mesh = TetMesh::from_data(
            tetrahedralize_grid(&g, split).unwrap(),
            BuildOptions::default(),
        )
        .unwrap();
        assert_eq!(mesh.num_tets(), per_cell * 8 * 8 * 8);
        // Each boundary quad is split in two: 6 faces of 8×8 quads.
        assert_eq!(mesh.boundary_faces().len(), 2 * 6 * 64);
        assert_eq!(mesh.flipped(), 0);
        // At grid vertices the interpolant is the sample itself.
        let a = mesh.attribute_index("scalars").unwrap();
        for (i, &p) in mesh.points().iter().enumerate().step_by(7) {
            let got = mesh.interpolate(a, p, None).unwrap().unwrap();
            let want = g.values()[i] as f64;
            assert!(
                (got.value - want).abs() <= 1e-15 * want.abs().max(1.0),
                "{got:?} vs {want}"
            );
        }
    }
}

/// Location and interpolation batches report one unit per block of points
/// (increasing fractions ending at 1), give the same results with a
/// callback as without, and stop with `Cancelled` when asked.
#[test]
fn batches_report_progress_and_can_be_cancelled() {
    let mut mesh = kuhn_cube(4, 0.35, |_, _, _| true);
    let values = mesh.points().iter().map(|p| p[0] + 2.0 * p[1]).collect();
    let a = mesh.add_attribute("f", values).unwrap();
    let pts: Vec<[f64; 3]> = (0..5000)
        .map(|i| {
            let s = i as f64 / 5000.0;
            [s, (s * 7.3).fract(), (s * 13.1).fract() * 1.2]
        })
        .collect();
    let located = common::check_progress(|p| {
        let mut tets = vec![0; pts.len()];
        mesh.locate_batch_with_progress(&pts, &mut tets, p)
            .map(|()| tets)
    });
    let mut plain = vec![0; pts.len()];
    mesh.locate_batch(&pts, &mut plain).unwrap();
    assert_eq!(located, plain);
    assert!(plain.contains(&OUTSIDE));
    let (tets, vals) = common::check_progress(|p| {
        let mut tets = vec![0; pts.len()];
        let mut vals = vec![0.0; pts.len()];
        mesh.interpolate_batch_with_progress(a, &pts, -1.0, &mut tets, &mut vals, p)
            .map(|()| (tets, vals))
    });
    let mut plain_vals = vec![0.0; pts.len()];
    mesh.interpolate_batch(a, &pts, -1.0, &mut plain, &mut plain_vals)
        .unwrap();
    assert_eq!((tets, vals), (plain, plain_vals));
}
