use super::patch::closest;
use super::*;
use crate::error::expect_error;
use crate::grid::{Grid, Outside, Reconstruction, SampleOptions};
use crate::ErrorKind;

/// A grid with vertex (i, j, k) at `pos(i, j, k)` and sample `f(position)`.
fn make(
    dims: [usize; 3],
    pos: impl Fn([usize; 3]) -> [f64; 3],
    f: impl Fn([f64; 3]) -> f64,
) -> Result<CurvilinearGrid> {
    let mut points = Vec::new();
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                points.push(pos([i, j, k]));
            }
        }
    }
    let values = points.iter().map(|p| f(*p) as f32).collect();
    CurvilinearGrid::new(dims, points, values)
}

fn unit(dims: [usize; 3]) -> impl Fn([usize; 3]) -> [f64; 3] {
    move |ijk| std::array::from_fn(|a| ijk[a] as f64 / (dims[a] - 1) as f64)
}

#[test]
fn rejects_bad_inputs() {
    let e = make([1, 3, 3], unit([2, 3, 3]), |_| 0.0).unwrap_err();
    assert!(e.message.contains("at least 2") && e.message.contains("axis 0"));
    let e = CurvilinearGrid::new([2, 2, 2], vec![[0.0; 3]; 8], vec![0.0; 7]).unwrap_err();
    assert!(e
        .message
        .contains("needs 8 points and values, got 8 points and 7 values"));
    let e = CurvilinearGrid::new([usize::MAX, 2, 2], vec![], vec![]).unwrap_err();
    assert!(e.message.contains("2^32 - 1 vertices"), "{}", e.message);
    let mut pts: Vec<[f64; 3]> = (0..8)
        .map(|n| [n & 1, (n >> 1) & 1, n >> 2].map(|c| c as f64))
        .collect();
    pts[5][2] = f64::INFINITY;
    let e = CurvilinearGrid::new([2, 2, 2], pts.clone(), vec![0.0; 8]).unwrap_err();
    assert!(e.message.contains("point 5"), "{}", e.message);
    pts[5][2] = 1.0;
    let mut vals = vec![0.0; 8];
    vals[6] = f32::NAN;
    let e = CurvilinearGrid::new([2, 2, 2], pts.clone(), vals).unwrap_err();
    assert!(e.message.contains("sample 6"), "{}", e.message);
    assert!(CurvilinearGrid::new([2, 2, 2], pts, vec![0.0; 8]).is_ok());
}

#[test]
fn folded_flat_and_inverted_cells_are_named() {
    let dims = [4, 3, 3];
    let base = unit(dims);
    // Vertex (2, 1, 1) pushed past its +i neighbour: cells (1|2, 0|1, 0|1) fold.
    let folded = |ijk: [usize; 3]| {
        let mut p = base(ijk);
        if ijk == [2, 1, 1] {
            p[0] += 0.5;
        }
        p
    };
    expect_error(
        make(dims, folded, |_| 0.0),
        ErrorKind::Degenerate,
        "cell (2, 0, 0) is folded",
    );
    // A zero-length edge makes its cells flat.
    let flat = |ijk: [usize; 3]| {
        if ijk == [3, 2, 2] {
            base([2, 2, 2])
        } else {
            base(ijk)
        }
    };
    expect_error(
        make(dims, flat, |_| 0.0),
        ErrorKind::Degenerate,
        "cell (2, 1, 1) is flat",
    );
    // The last layer of cells mirrored through the plane x = 2/3: each cell is
    // valid but negatively oriented, so the grid folds over itself.
    let mirrored = |ijk: [usize; 3]| {
        let mut p = base(ijk);
        if ijk[0] == 3 {
            p[0] = 1.0 / 3.0;
        }
        p
    };
    expect_error(
        make(dims, mirrored, |_| 0.0),
        ErrorKind::Degenerate,
        "cell (2, 0, 0) is inverted: 4 of 12",
    );
}

#[test]
fn negatively_oriented_grids_are_accepted() {
    // i runs towards −x: every cell is negatively oriented.
    let dims = [5, 4, 3];
    let pos = |ijk: [usize; 3]| {
        let p = unit(dims)(ijk);
        [1.0 - p[0], p[1], p[2]]
    };
    let f = |p: [f64; 3]| 2.0 * p[0] - p[1] + 3.0 * p[2];
    let g = make(dims, pos, f).unwrap();
    let p = [0.3, 0.55, 0.8];
    let l = g.locate(p).unwrap();
    assert_eq!(l.cell, [2, 1, 1]);
    assert!((l.alpha[0] - 0.8).abs() < 1e-12, "{:?}", l.alpha);
    let s = g.sample(p, &SampleOptions::default()).unwrap();
    assert!((s.value as f64 - f(p)).abs() < 1e-6);
    for (a, e) in [2.0, -1.0, 3.0].iter().enumerate() {
        assert!((s.gradient[a] as f64 - e).abs() < 1e-5, "{:?}", s.gradient);
    }
}

#[test]
fn bins_list_few_cells() {
    let dims = [21, 17, 9];
    let warp = |ijk: [usize; 3]| {
        let [x, y, z] = unit(dims)(ijk);
        [
            x + 0.05 * (6.0 * y).sin(),
            y + 0.05 * (5.0 * z).cos(),
            z + 0.03 * x * y,
        ]
    };
    let g = make(dims, warp, |_| 0.0).unwrap();
    let mean = g.mean_bin_list();
    assert!((1.0..=12.0).contains(&mean), "{mean} cells per bin");
}

#[test]
fn shared_faces_belong_to_the_lowest_cell() {
    let dims = [3, 3, 3];
    let g = make(dims, unit(dims), |_| 0.0).unwrap();
    // The centre vertex is a corner of all 8 cells.
    let l = g.locate([0.5; 3]).unwrap();
    assert_eq!((l.cell, l.alpha), ([0, 0, 0], [1.0; 3]));
    let l = g.locate([0.5, 0.25, 0.75]).unwrap();
    assert_eq!(l.cell, [0, 0, 1]);
    assert!((l.alpha[0] - 1.0).abs() < 1e-15 && (l.alpha[2] - 0.5).abs() < 1e-15);
    // Just outside the domain within the parametric tolerance counts as on it.
    assert!(g.locate([1.0 + 1e-10, 0.5, 0.5]).is_some());
    assert!(g.locate([1.0 + 1e-8, 0.5, 0.5]).is_none());
    assert!(g.locate([f64::NAN, 0.5, 0.5]).is_none());
}

#[test]
fn locate_from_walks_to_the_cell() {
    let dims = [12, 10, 8];
    let warp = |ijk: [usize; 3]| {
        let [x, y, z] = unit(dims)(ijk);
        [x + 0.04 * (5.0 * y).sin(), y, z + 0.05 * (4.0 * x).cos()]
    };
    let g = make(dims, warp, |_| 0.0).unwrap();
    for (hint, p) in [
        ([0, 0, 0], [0.51, 0.47, 0.33]),
        ([10, 8, 6], [0.12, 0.05, 0.9]),
        ([99, 99, 99], [0.7, 0.2, 0.4]),
    ] {
        let a = g.locate(p).unwrap();
        let b = g.locate_from(hint, p).unwrap();
        assert_eq!(a.cell, b.cell);
        assert!((0..3).all(|k| (a.alpha[k] - b.alpha[k]).abs() < 1e-12));
    }
    assert!(g.locate_from([3, 3, 3], [2.0, 0.5, 0.5]).is_none());
}

#[test]
fn nearest_boundary_point_matches_brute_force() {
    let dims = [9, 7, 6];
    let shell = |[i, j, k]: [usize; 3]| {
        let r = 1.0 + i as f64 / 8.0;
        let t = 1.5 * j as f64 / 6.0;
        [r * t.cos(), r * t.sin(), 0.2 * k as f64]
    };
    let g = make(dims, shell, |_| 0.0).unwrap();
    let faces = boundary::faces(dims).unwrap();
    let mut s = 12345u64;
    let mut next = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..300 {
        let p = [4.0 * next() - 2.0, 4.0 * next() - 1.5, 2.0 * next() - 0.5];
        let fast = g.boundary.nearest(&g.points, p).closest.dist2;
        let brute = faces
            .iter()
            .map(|f| closest(&f.map(|v| g.points[v as usize]), p).dist2)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(fast, brute, "{p:?}");
    }
}

#[test]
fn clamp_on_a_regular_grid_equals_the_regular_clamp() {
    let (dims, origin, spacing) = ([5, 4, 6], [-1.0, 0.5, 2.0], [0.5, 0.25, 0.4]);
    let f = |p: [f64; 3]| (p[0] * 1.3).sin() + p[1] * p[2];
    let pos = |ijk: [usize; 3]| std::array::from_fn(|a| origin[a] + ijk[a] as f64 * spacing[a]);
    let curvi = make(dims, pos, f).unwrap();
    let values = curvi.values().to_vec();
    let regular = Grid::new(dims, origin, spacing, values).unwrap();
    for recon in [Reconstruction::Linear, Reconstruction::Nearest] {
        let o = SampleOptions {
            reconstruction: recon,
            outside: Outside::Clamp,
        };
        // Beyond a face, an edge and a corner of the box, and inside.
        for p in [
            [0.2, 0.9, 1.0],
            [2.0, 0.7, 3.1],
            [1.5, 2.0, 3.3],
            [-3.0, -1.0, 9.0],
            [0.1, 0.6, 2.5],
        ] {
            let a = curvi.sample(p, &o).unwrap();
            let b = regular.sample(p, &o).unwrap();
            assert_eq!(a.inside, b.inside, "{p:?}");
            // The regular grid blends in f32: ≤ 3u(M + 3D) ≈ 2e-6 for
            // |samples| ≤ 6 and neighbour differences ≤ 1.3.
            assert!((a.value - b.value).abs() <= 2e-6, "{p:?}: {a:?} vs {b:?}");
            for c in 0..3 {
                let tol = 1e-5 * b.gradient[c].abs().max(1.0);
                assert!(
                    (a.gradient[c] - b.gradient[c]).abs() <= tol,
                    "{p:?}: {a:?} vs {b:?}"
                );
            }
        }
    }
}
