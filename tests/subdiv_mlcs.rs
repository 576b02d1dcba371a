//! MLCS properties proven on standard cases: convergence to the tricubic
//! B-spline inside regular grids, the end-interpolating cubic B-spline on
//! crease curves, the quad surface scheme on boundaries, affine invariance,
//! interpolated corners, no inverted hexes, attributes with the same
//! weights.

mod common;

use std::collections::HashMap;
use tessera::attributes::NamedArray;

use tessera::hex::{hex_block, hex_l_block, hex_ring, HexMesh};
use tessera::subdiv::{
    hex_vertex_dimensions, subdivide_centroid, subdivide_centroid_with_progress, subdivide_hex,
    HexTags, MlcsOptions,
};
use tessera::ErrorKind;

/// A deterministic uniform value in [−1, 1).
fn noise(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// `mesh` with every vertex moved by up to `amount` per axis.
fn perturbed(mesh: &HexMesh, amount: f64, seed: u64) -> HexMesh {
    let mut s = seed;
    let p = mesh
        .positions()
        .iter()
        .map(|q| q.map(|x| x + amount * noise(&mut s)))
        .collect();
    HexMesh::new(p, mesh.hexes().to_vec()).unwrap()
}

fn split_only() -> MlcsOptions {
    MlcsOptions {
        smooth: false,
        ..MlcsOptions::default()
    }
}

/// The uniform cubic B-spline basis centred at 0 (support (−2, 2)).
fn basis(t: f64) -> f64 {
    let t = t.abs();
    if t < 1.0 {
        (4.0 - 6.0 * t * t + 3.0 * t * t * t) / 6.0
    } else if t < 2.0 {
        (2.0 - t).powi(3) / 6.0
    } else {
        0.0
    }
}

/// Integer grid coordinates of `mesh`'s vertices, exact in f64 (a unit
/// block split without smoothing puts vertex v at its parameter · 2^k).
fn grid_index(params: &[[f64; 3]], scale: f64) -> Vec<[i64; 3]> {
    params
        .iter()
        .map(|p| p.map(|x| (x * scale).round() as i64))
        .collect()
}

fn max_norm(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max)
}

#[test]
fn interior_converges_to_the_tricubic_bspline() {
    let n = 8;
    let unit = hex_block([n; 3], [1.0; 3]).unwrap();
    let control = perturbed(&unit, 0.2, 7);
    // Control point of grid node (i, j, k): the block numbers nodes in
    // grid order, x fastest.
    let node = |i: usize, j: usize, k: usize| control.positions()[i + (n + 1) * (j + (n + 1) * k)];
    let spline = |u: [f64; 3]| -> [f64; 3] {
        let mut s = [0.0; 3];
        let lo = u.map(|x| (x.floor() as i64 - 1).max(0) as usize);
        for k in lo[2]..=(lo[2] + 3).min(n) {
            for j in lo[1]..=(lo[1] + 3).min(n) {
                for i in lo[0]..=(lo[0] + 3).min(n) {
                    let w =
                        basis(u[0] - i as f64) * basis(u[1] - j as f64) * basis(u[2] - k as f64);
                    let p = node(i, j, k);
                    for a in 0..3 {
                        s[a] += w * p[a];
                    }
                }
            }
        }
        s
    };
    let mut errors = Vec::new();
    for levels in 1..=3 {
        let scale = (1 << levels) as f64;
        let params = subdivide_hex(&unit, levels, &HexTags::default(), &split_only()).unwrap();
        let mesh = subdivide_hex(
            &control,
            levels,
            &HexTags::default(),
            &MlcsOptions::default(),
        )
        .unwrap();
        let index = grid_index(params.positions(), scale);
        let at: HashMap<[i64; 3], usize> = index.iter().enumerate().map(|(v, &g)| (g, v)).collect();
        let (mut err, mut limit_err, mut count) = (0.0f64, 0.0f64, 0);
        for (v, g) in index.iter().enumerate() {
            let u = params.positions()[v];
            // Two rings of control cells from the boundary: no boundary
            // rule reaches these vertices.
            if !u.iter().all(|&x| (2.0..=(n - 2) as f64).contains(&x)) {
                continue;
            }
            let b = spline(u);
            err = err.max(max_norm(mesh.positions()[v], b));
            // The limit mask (1, 4, 1)/6 per axis on level-k control points
            // gives the spline's point exactly.
            let mut lim = [0.0; 3];
            for dz in -1i64..=1 {
                for dy in -1i64..=1 {
                    for dx in -1i64..=1 {
                        let w = [dx, dy, dz]
                            .iter()
                            .map(|&d| if d == 0 { 4.0 / 6.0 } else { 1.0 / 6.0 })
                            .product::<f64>();
                        let p = mesh.positions()[at[&[g[0] + dx, g[1] + dy, g[2] + dz]]];
                        for a in 0..3 {
                            lim[a] += w * p[a];
                        }
                    }
                }
            }
            limit_err = limit_err.max(max_norm(lim, b));
            count += 1;
        }
        assert!(count > 0);
        assert!(
            limit_err < 1e-12,
            "level {levels}: limit points off by {limit_err:e}"
        );
        eprintln!("tricubic, level {levels}: {count} vertices, control points off by {err:.3e}, limit points by {limit_err:.1e}");
        errors.push(err);
    }
    // Control points approach the spline as h²: about 1/4 per level.
    for w in errors.windows(2) {
        let rate = w[1] / w[0];
        assert!((0.2..0.3).contains(&rate), "decay {rate} ({errors:?})");
    }
}

#[test]
fn crease_curves_converge_to_the_end_interpolating_cubic_bspline() {
    // A 4 × 1 × 1 bar, perturbed, with its bottom front edge line tagged:
    // the crease polygon is the 5 vertices at y = z = 0, its ends become
    // corners (one crease edge each).
    let unit = hex_block([4, 1, 1], [1.0; 3]).unwrap();
    let mesh = perturbed(&unit, 0.2, 3);
    let crease: Vec<u32> = (0..5).collect();
    let tags = HexTags {
        edges: crease.windows(2).map(|w| [w[0], w[1]]).collect(),
        ..HexTags::default()
    };
    let dims = hex_vertex_dimensions(&mesh, &tags, &MlcsOptions::default()).unwrap();
    assert_eq!(&dims[..5], &[0, 1, 1, 1, 0]);
    let p: Vec<[f64; 3]> = crease
        .iter()
        .map(|&v| mesh.positions()[v as usize])
        .collect();
    // Phantom points 2p0 − p1 and 2p4 − p3 make the end rule "stay".
    let control: Vec<[f64; 3]> = std::iter::once(std::array::from_fn(|a| 2.0 * p[0][a] - p[1][a]))
        .chain(p.iter().copied())
        .chain(std::iter::once(std::array::from_fn(|a| {
            2.0 * p[4][a] - p[3][a]
        })))
        .collect();
    let curve = |u: f64| -> [f64; 3] {
        let mut s = [0.0; 3];
        for (i, c) in control.iter().enumerate() {
            let w = basis(u - (i as f64 - 1.0));
            for a in 0..3 {
                s[a] += w * c[a];
            }
        }
        s
    };
    let mut errors = Vec::new();
    for levels in 1..=4 {
        let scale = (1 << levels) as f64;
        let params = subdivide_hex(&unit, levels, &tags, &split_only()).unwrap();
        let out = subdivide_hex(&mesh, levels, &tags, &MlcsOptions::default()).unwrap();
        let mut on: Vec<(i64, [f64; 3])> = params
            .positions()
            .iter()
            .zip(out.positions())
            .filter(|(u, _)| u[1] == 0.0 && u[2] == 0.0)
            .map(|(u, &q)| ((u[0] * scale).round() as i64, q))
            .collect();
        on.sort_by_key(|x| x.0);
        assert_eq!(on.len(), 4 * (1 << levels) + 1);
        // Corners stay exactly.
        assert_eq!(on[0].1, p[0]);
        assert_eq!(on[on.len() - 1].1, p[4]);
        let mut err = 0.0f64;
        for i in 0..on.len() {
            let u = on[i].0 as f64 / scale;
            let b = curve(u);
            err = err.max(max_norm(on[i].1, b));
            if i > 0 && i + 1 < on.len() {
                let lim: [f64; 3] = std::array::from_fn(|a| {
                    (on[i - 1].1[a] + 4.0 * on[i].1[a] + on[i + 1].1[a]) / 6.0
                });
                let e = max_norm(lim, b);
                assert!(
                    e < 1e-13,
                    "level {levels}, crease vertex {i}: limit off by {e:e}"
                );
            }
        }
        eprintln!("crease curve, level {levels}: control points off by {err:.3e}");
        errors.push(err);
    }
    for w in errors.windows(2) {
        let rate = w[1] / w[0];
        assert!((0.2..0.3).contains(&rate), "decay {rate} ({errors:?})");
    }
}

/// Vertices of `a` matched to those of `b` by position (to `tol`), and
/// faces compared as sets of matched vertices.
fn same_surface(
    a: &tessera::surface::SurfaceMesh,
    b: &tessera::surface::SurfaceMesh,
    tol: f64,
) -> f64 {
    assert_eq!(a.num_vertices(), b.num_vertices());
    assert_eq!(a.num_faces(), b.num_faces());
    let mut worst = 0.0f64;
    let map: Vec<u32> = a
        .positions()
        .iter()
        .map(|p| {
            let (j, d) = b
                .positions()
                .iter()
                .enumerate()
                .map(|(j, q)| (j, max_norm(*p, *q)))
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .unwrap();
            worst = worst.max(d);
            j as u32
        })
        .collect();
    assert!(worst <= tol, "vertices differ by {worst:e}");
    let key = |f: &[u32]| {
        let mut k = f.to_vec();
        k.sort_unstable();
        k
    };
    let mut fa: Vec<Vec<u32>> = a
        .faces()
        .map(|f| key(&f.iter().map(|&v| map[v as usize]).collect::<Vec<_>>()))
        .collect();
    let mut fb: Vec<Vec<u32>> = b.faces().map(key).collect();
    fa.sort();
    fb.sort();
    assert_eq!(fa, fb);
    worst
}

#[test]
fn boundary_follows_the_quad_surface_scheme() {
    for mesh in [
        perturbed(&hex_block([3, 3, 3], [1.0; 3]).unwrap(), 0.2, 11),
        perturbed(&hex_ring(5, 2).unwrap(), 0.1, 12),
    ] {
        let (surface, _) = mesh.boundary().unwrap();
        for levels in 1..=2 {
            let volume =
                subdivide_hex(&mesh, levels, &HexTags::default(), &MlcsOptions::default()).unwrap();
            let (from_volume, _) = volume.boundary().unwrap();
            let from_surface = subdivide_centroid(&surface, levels).unwrap();
            let d = same_surface(&from_volume, &from_surface, 1e-13);
            eprintln!("boundary vs surface scheme, level {levels}: {d:.1e}");
        }
    }
}

#[test]
fn commutes_with_affine_maps() {
    let mesh = perturbed(&hex_ring(5, 2).unwrap(), 0.1, 5);
    let a = [[1.2, 0.3, -0.4], [0.1, 0.9, 0.2], [-0.3, 0.5, 1.1]];
    let t = [3.0, -2.0, 0.5];
    let map = |p: [f64; 3]| -> [f64; 3] {
        std::array::from_fn(|r| (0..3).map(|c| a[r][c] * p[c]).sum::<f64>() + t[r])
    };
    let moved = HexMesh::new(
        mesh.positions().iter().map(|&p| map(p)).collect(),
        mesh.hexes().to_vec(),
    )
    .unwrap();
    // Tags, not a feature angle: angles are not affine invariants.
    let options = MlcsOptions::default();
    let tags = HexTags {
        corners: vec![0],
        edges: vec![[1, 2], [2, 3], [12, 13]],
        ..HexTags::default()
    };
    let x = subdivide_hex(&mesh, 2, &tags, &options).unwrap();
    let y = subdivide_hex(&moved, 2, &tags, &options).unwrap();
    let worst = x
        .positions()
        .iter()
        .zip(y.positions())
        .map(|(&p, &q)| max_norm(map(p), q))
        .fold(0.0, f64::max);
    assert!(worst < 1e-12, "{worst:e}");
}

#[test]
fn corners_stay_and_no_hex_inverts() {
    let feature = MlcsOptions {
        feature_angle: Some(60.0),
        ..MlcsOptions::default()
    };
    let cases: Vec<(&str, HexMesh, MlcsOptions, usize)> = vec![
        (
            "cube",
            hex_block([1, 1, 1], [1.0; 3]).unwrap(),
            MlcsOptions::default(),
            4,
        ),
        (
            "creased cube",
            hex_block([1, 1, 1], [1.0; 3]).unwrap(),
            feature,
            4,
        ),
        (
            "3×3×3 block",
            hex_block([3, 3, 3], [1.0; 3]).unwrap(),
            MlcsOptions::default(),
            3,
        ),
        (
            "ring of 3",
            hex_ring(3, 2).unwrap(),
            MlcsOptions::default(),
            3,
        ),
        (
            "ring of 5",
            hex_ring(5, 2).unwrap(),
            MlcsOptions::default(),
            3,
        ),
        ("ring of 6, creased", hex_ring(6, 1).unwrap(), feature, 3),
        ("L block", hex_l_block(4, 2, 2).unwrap(), feature, 3),
    ];
    for (name, mesh, options, levels) in cases {
        let dims = hex_vertex_dimensions(&mesh, &HexTags::default(), &options).unwrap();
        let corners: Vec<usize> = (0..dims.len()).filter(|&v| dims[v] == 0).collect();
        let out = subdivide_hex(&mesh, levels, &HexTags::default(), &options).unwrap();
        assert_eq!(out.num_hexes(), mesh.num_hexes() << (3 * levels), "{name}");
        let j = out.min_jacobian();
        assert!(j > 0.0, "{name}: min Jacobian {j:e}");
        // The output is a valid mesh (linking, orientation, Jacobians).
        HexMesh::new(out.positions().to_vec(), out.hexes().to_vec()).unwrap();
        for &v in &corners {
            assert_eq!(
                out.positions()[v],
                mesh.positions()[v],
                "{name}: corner {v}"
            );
        }
    }
    // The L block's corners: the six corners of its footprint, top and
    // bottom, each on three feature edges.
    let l = hex_l_block(4, 2, 2).unwrap();
    let dims = hex_vertex_dimensions(&l, &HexTags::default(), &feature).unwrap();
    assert_eq!(dims.iter().filter(|&&d| d == 0).count(), 12);
}

#[test]
fn attributes_use_the_positions_weights() {
    let mut mesh = perturbed(&hex_l_block(3, 1, 2).unwrap(), 0.15, 9);
    let f = |p: [f64; 3]| 2.0 * p[0] - p[1] + 3.0 * p[2] + 1.0;
    let values = mesh.positions().iter().map(|&p| f(p)).collect();
    mesh.add_attribute(NamedArray {
        name: "f".into(),
        values,
    })
    .unwrap();
    for options in [
        MlcsOptions::default(),
        split_only(),
        MlcsOptions {
            feature_angle: Some(45.0),
            smooth: true,
        },
    ] {
        let out = subdivide_hex(&mesh, 2, &HexTags::default(), &options).unwrap();
        let a = out.attribute("f").unwrap();
        let worst = out
            .positions()
            .iter()
            .zip(&a.values)
            .map(|(&p, &x)| (f(p) - x).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-12, "{worst:e}");
    }
}

#[test]
fn split_only_is_multilinear() {
    let unit = hex_block([2, 3, 1], [1.0; 3]).unwrap();
    let out = subdivide_hex(&unit, 2, &HexTags::default(), &split_only()).unwrap();
    assert_eq!(out.num_hexes(), 6 * 64);
    assert_eq!(out.num_vertices(), 9 * 13 * 5);
    // Every vertex on the quarter grid, every hex a 1/4 cube.
    for p in out.positions() {
        for x in p {
            assert_eq!((x * 4.0).fract(), 0.0);
        }
    }
    assert!((out.min_jacobian() - 1.0 / 64.0).abs() < 1e-15);
}

#[test]
fn bad_tags_and_sizes_are_refused() {
    let mesh = hex_block([2, 2, 2], [1.0; 3]).unwrap();
    let o = MlcsOptions::default();
    let bad_edge = HexTags {
        edges: vec![[0, 4]],
        ..HexTags::default()
    };
    let e = subdivide_hex(&mesh, 1, &bad_edge, &o).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    assert!(
        e.message.contains("[0, 4]") && e.message.contains("not an edge"),
        "{}",
        e.message
    );
    let bad_face = HexTags {
        faces: vec![[0, 1, 4, 13]],
        ..HexTags::default()
    };
    let e = subdivide_hex(&mesh, 1, &bad_face, &o).unwrap_err();
    assert!(e.message.contains("not a face"), "{}", e.message);
    let bad_corner = HexTags {
        corners: vec![27],
        ..HexTags::default()
    };
    let e = subdivide_hex(&mesh, 1, &bad_corner, &o).unwrap_err();
    assert!(e.message.contains("corner 27"), "{}", e.message);
    let angle = MlcsOptions {
        feature_angle: Some(f64::NAN),
        ..o
    };
    assert!(subdivide_hex(&mesh, 1, &HexTags::default(), &angle).is_err());
    let e = subdivide_hex(&mesh, 12, &HexTags::default(), &o).unwrap_err();
    assert_eq!(e.kind, ErrorKind::OutOfMemory);
    // A tagged crease face inside the block: its four edges each have one
    // (or three) dimension-2 faces, so they become a crease loop.
    let inner = HexTags {
        faces: vec![[1, 4, 13, 10]],
        ..HexTags::default()
    };
    let dims = hex_vertex_dimensions(&mesh, &inner, &o).unwrap();
    for v in [1, 4, 10, 13] {
        assert_eq!(dims[v], 1, "vertex {v} on the crease loop");
    }
    let out = subdivide_hex(&mesh, 2, &inner, &o).unwrap();
    assert!(out.min_jacobian() > 0.0);
}

/// MLCS reports one step per level, ending at 1, and stops with
/// `Cancelled` when the callback asks; the result is the same with or
/// without a callback.
#[test]
fn mlcs_reports_levels_and_can_be_cancelled() {
    let block = hex_block([2, 2, 2], [1.0; 3]).unwrap();
    let (tags, options) = (HexTags::default(), MlcsOptions::default());
    let seen = std::sync::Mutex::new(Vec::new());
    let record = |f: f64| {
        seen.lock().unwrap().push(f);
        true
    };
    let with =
        tessera::subdiv::subdivide_hex_with_progress(&block, 2, &tags, &options, Some(&record))
            .unwrap();
    assert_eq!(*seen.lock().unwrap(), [0.5, 1.0]);
    assert_eq!(with, subdivide_hex(&block, 2, &tags, &options).unwrap());
    let stop = |_: f64| false;
    let e = tessera::subdiv::subdivide_hex_with_progress(&block, 2, &tags, &options, Some(&stop))
        .err()
        .map(|e| e.kind);
    assert_eq!(e, Some(ErrorKind::Cancelled));
}

#[test]
fn centroid_progress_per_level_and_cancellation() {
    let cube = tessera::surface::shapes::cube();
    let out = common::check_progress(|p| subdivide_centroid_with_progress(&cube, 3, p));
    assert_eq!(out, subdivide_centroid(&cube, 3).unwrap());
}
