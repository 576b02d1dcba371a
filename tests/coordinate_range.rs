//! Geometry at extreme scales: the same mesh or point set scaled from
//! subnormal sizes to 1e300 gives the same locations, barycentric
//! coordinates, quality measures, Delaunay tets and surface normals, and
//! volumes, areas and gradients in world units: right to rounding where the
//! world-unit value is a normal double, ±∞ or 0 (never a number of another
//! magnitude) where it is not. Coordinates beyond ±1e307 are refused.
//!
//! Tolerances: the scaled meshes have coordinates 0 or exactly ±S, so after
//! the power-of-two rescaling each computation rounds like the unscaled one
//! plus the rounding of S itself (1.1e-16 relative, up to 2⁻¹⁰⁷⁴/S for a
//! subnormal S); a quantity formed in about 10 operations is compared at
//! 1e-14 relative plus 16 times that rounding.

mod common;

use tessera::contour::marching_tetrahedra;
use tessera::surface::{shapes, SurfaceMesh};
use tessera::tet::predicates::orient;
use tessera::tet::{delaunay, quality_stats, BuildOptions, TetMesh};
use tessera::ErrorKind;

/// Scales from the smallest subnormal's neighbourhood to 1e300: the
/// reproducers of issue 22 (1e-300, 1e-120, 1e-110, subnormal, 1e100,
/// 1e110, 1e300) and their neighbours.
const SCALES: [f64; 11] = [
    9.4e-322, 1e-310, 1e-300, 1e-120, 1e-110, 1e-105, 1.0, 1e100, 1e110, 1e154, 1e300,
];

/// The relative rounding of a value of magnitude s (at least one subnormal
/// ulp in absolute terms).
fn rounding(s: f64) -> f64 {
    (f64::EPSILON / 2.0).max(f64::from_bits(1) / s)
}

/// x·2^k for any k, in steps that keep the intermediate values normal.
fn times_power_of_two(mut x: f64, mut k: i32) -> f64 {
    while k > 500 {
        x *= 2f64.powi(500);
        k -= 500;
    }
    while k < -500 {
        x *= 2f64.powi(-500);
        k += 500;
    }
    x * 2f64.powi(k)
}

/// unit·sⁿ without overflow or underflow on the way: s = m·2^e with
/// m ∈ [1, 2), unit·mⁿ formed first, then scaled by 2^(n·e) once.
fn world(unit: f64, s: f64, n: i32) -> f64 {
    let mut e = s.log2().floor() as i32;
    let mut m = times_power_of_two(s, -e);
    while m >= 2.0 {
        e += 1;
        m = times_power_of_two(s, -e);
    }
    while m < 1.0 {
        e -= 1;
        m = times_power_of_two(s, -e);
    }
    times_power_of_two(unit * m.powi(n), n * e)
}

/// `got` equals the world-unit value `unit`·sⁿ: within `rel` where that is
/// a normal double, +∞ where it overflows, and within a few subnormal ulps
/// (so 0 or subnormal) where it underflows.
fn check_world(got: f64, unit: f64, s: f64, n: i32, rel: f64, what: &str) {
    let want = world(unit, s, n);
    if want.is_infinite() {
        assert_eq!(got, want, "{what} at {s:e}: {got:e} (overflow)");
    } else if want.abs() < f64::MIN_POSITIVE {
        assert!(
            (got - want).abs() <= 4.0 * f64::from_bits(1),
            "{what} at {s:e}: {got:e}, want {want:e} (underflow)"
        );
    } else {
        assert!(
            (got - want).abs() <= rel * want.abs(),
            "{what} at {s:e}: {got:e}, want {want:e}"
        );
    }
}

fn tol(s: f64) -> f64 {
    1e-14 + 16.0 * rounding(s)
}

/// Two tets sharing the face (1, 2, 3): volumes 1/6 and 1/3; f = x + 2y + 3z.
fn two_tets(s: f64) -> TetMesh {
    let p = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 1.0, 1.0],
    ];
    let points: Vec<[f64; 3]> = p.iter().map(|q| q.map(|x| x * s)).collect();
    let mut m = TetMesh::new(
        points,
        vec![[0, 1, 2, 3], [1, 2, 3, 4]],
        BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("scale {s:e}: {e}"));
    let f = p.iter().map(|q| q[0] + 2.0 * q[1] + 3.0 * q[2]).collect();
    m.add_attribute("f", f).unwrap();
    m
}

#[test]
fn tet_volumes_and_quality_are_in_world_units_at_every_scale() {
    let unit = quality_stats(two_tets(1.0).points(), two_tets(1.0).tets()).unwrap();
    for s in SCALES {
        let m = two_tets(s);
        check_world(m.volume(0), 1.0 / 6.0, s, 3, tol(s), "volume 0");
        check_world(m.volume(1), 1.0 / 3.0, s, 3, tol(s), "volume 1");
        let q = quality_stats(m.points(), m.tets()).unwrap();
        check_world(q.volume.sum, 0.5, s, 3, tol(s), "total volume");
        check_world(q.volume.min, 1.0 / 6.0, s, 3, tol(s), "min volume");
        // The shape measures do not depend on the scale.
        for (got, want) in [
            (q.radius_ratio, unit.radius_ratio),
            (q.radius_edge_ratio, unit.radius_edge_ratio),
            (q.min_dihedral, unit.min_dihedral),
            (q.max_dihedral, unit.max_dihedral),
        ] {
            for (g, w) in [
                (got.min, want.min),
                (got.max, want.max),
                (got.mean, want.mean),
            ] {
                assert!((g - w).abs() <= tol(s) * w.abs(), "scale {s:e}: {g} vs {w}");
            }
        }
    }
}

#[test]
fn location_interpolation_and_gradients_at_every_scale() {
    for s in SCALES {
        let m = two_tets(s);
        let inside = [([0.25, 0.25, 0.25], 0, 1.5), ([0.5, 0.5, 0.5], 1, 3.0)];
        for (c, tet, value) in inside {
            let p = c.map(|x| x * s);
            let got = m
                .interpolate(0, p, None)
                .unwrap()
                .unwrap_or_else(|| panic!("scale {s:e}: {p:?} not found"));
            assert_eq!(got.tet, tet, "scale {s:e}");
            let want = two_tets(1.0).barycentric(tet, c);
            for (w, u) in got.weights.iter().zip(want) {
                assert!(
                    w.is_finite() && (w - u).abs() <= tol(s),
                    "scale {s:e}: {:?}",
                    got.weights
                );
            }
            assert!(
                (got.value - value).abs() <= tol(s) * value,
                "scale {s:e}: {}",
                got.value
            );
        }
        // Outside the box and outside the tets but inside the box.
        assert_eq!(m.locate([2.0 * s, 0.0, 0.0], None), None, "scale {s:e}");
        assert_eq!(m.locate([0.9 * s, 0.9 * s, 0.0], None), None, "scale {s:e}");
        let mut tets = [0u32; 3];
        let pts = [[0.25 * s; 3], [0.5 * s; 3], [0.4 * s; 3]];
        m.locate_batch(&pts, &mut tets).unwrap();
        assert_eq!(tets, [0, 1, 1], "scale {s:e}");
        // f = x + 2y + 3z in scale-1 units: ∇f = (1, 2, 3) / S in world units.
        let per_tet = m.tet_gradients(0).unwrap();
        let per_vertex = m.vertex_gradients(0).unwrap();
        for g in per_tet.iter().chain(&per_vertex) {
            for (a, want) in [1.0, 2.0, 3.0].into_iter().enumerate() {
                check_world(g[a], want, s, -1, tol(s), "gradient");
            }
        }
    }
}

#[test]
fn marching_tets_gives_world_areas_and_unit_normals_at_every_scale() {
    let unit = marching_tetrahedra(&two_tets(1.0), 0, 2.5).unwrap();
    let unit_area = unit.area();
    assert!(unit_area > 0.1);
    for s in SCALES {
        let surface = marching_tetrahedra(&two_tets(s), 0, 2.5).unwrap();
        assert_eq!(surface.num_faces(), unit.num_faces());
        check_world(surface.area(), unit_area, s, 2, tol(s), "area");
        // The level set of x + 2y + 3z: normals −(1, 2, 3)/√14 everywhere.
        let n = -1.0 / 14f64.sqrt();
        for v in surface.normals().unwrap() {
            for (a, k) in [1.0, 2.0, 3.0].into_iter().enumerate() {
                assert!((v[a] - k * n).abs() <= 1e-14, "scale {s:e}: normal {v:?}");
            }
        }
    }
}

#[test]
fn surface_area_and_volume_at_every_scale() {
    let cube = shapes::cube();
    for s in SCALES {
        let positions = cube.positions().iter().map(|p| p.map(|x| x * s)).collect();
        let faces: Vec<Vec<u32>> = cube.faces().map(|f| f.to_vec()).collect();
        let m = SurfaceMesh::from_faces(positions, faces).unwrap();
        check_world(m.area(), 6.0, s, 2, tol(s), "cube area");
        check_world(m.volume(), 1.0, s, 3, tol(s), "cube volume");
    }
}

/// 300 pseudo-random points in [0, 1)³ (53-bit mantissas).
fn cloud() -> Vec<[f64; 3]> {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..300).map(|_| [next(), next(), next()]).collect()
}

#[test]
fn delaunay_is_the_same_at_every_scale() {
    let unit = delaunay(cloud()).unwrap();
    let want = common::tet_set(&unit.mesh);
    // Powers of two: the points are scaled exactly, so the tets are the
    // same list, bit for bit (order included).
    for k in [-1070, -1000, -400, -101, -60, 99, 300, 1000] {
        let s = 2f64.powi(k.max(-1000)) * 2f64.powi((k + 1000).min(0));
        let points: Vec<[f64; 3]> = cloud().iter().map(|p| p.map(|x| x * s)).collect();
        let d = delaunay(points).unwrap_or_else(|e| panic!("2^{k}: {e}"));
        if k >= -1000 {
            assert_eq!(d.mesh.tets(), unit.mesh.tets(), "2^{k}");
        } else {
            // Subnormal coordinates keep only some of their bits: another
            // point set (with duplicates), still a tetrahedralization of
            // positive tets.
            assert!(!d.duplicates.is_empty());
            for t in d.mesh.tets() {
                let [a, b, c, e] = t.map(|v| d.mesh.points()[v as usize]);
                assert!(orient(a, b, c, e) > 0.0, "2^{k}: {t:?}");
            }
        }
    }
    // Decimal scales round every coordinate; these points are far enough
    // from degenerate that the triangulation survives the rounding.
    for s in [1e-310, 1e-300, 1e-120, 1e-110, 1e100, 1e110, 1e300] {
        let points: Vec<[f64; 3]> = cloud().iter().map(|p| p.map(|x| x * s)).collect();
        let d = delaunay(points.clone()).unwrap_or_else(|e| panic!("scale {s:e}: {e}"));
        if s >= 1e-300 {
            assert_eq!(common::tet_set(&d.mesh), want, "scale {s:e}");
        }
        // The mesh is usable at its scale: every input point is located in
        // a tet that has it as a vertex or contains it, and the volumes sum
        // to the hull's, in world units.
        for (i, p) in points.iter().enumerate().step_by(7) {
            let t = d
                .mesh
                .locate(*p, None)
                .unwrap_or_else(|| panic!("{s:e}: point {i}"));
            let w = d.mesh.barycentric(t, *p);
            assert!(w.iter().all(|x| *x >= -1e-9), "{s:e}: point {i}: {w:?}");
        }
        let total: f64 = (0..d.mesh.num_tets()).map(|t| d.mesh.volume(t)).sum();
        let unit_total: f64 = (0..unit.mesh.num_tets()).map(|t| unit.mesh.volume(t)).sum();
        check_world(total, unit_total, s, 3, 1e-9, "hull volume");
    }
}

#[test]
fn coordinates_beyond_1e307_are_refused() {
    let mut p = vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    // The limit itself is fine (differences up to 2e307 are finite).
    let big: Vec<[f64; 3]> = p.iter().map(|q| q.map(|x| x * 1e307)).collect();
    let m = TetMesh::new(big.clone(), vec![[0, 1, 2, 3]], BuildOptions::default()).unwrap();
    assert_eq!(m.volume(0), f64::INFINITY, "1e921 / 6 overflows");
    assert!(delaunay(big).is_ok());
    p[2][1] = 2e307;
    let e = TetMesh::new(p.clone(), vec![[0, 1, 2, 3]], BuildOptions::default()).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    assert!(
        e.to_string().contains("vertex 2") && e.to_string().contains("1e307"),
        "{e}"
    );
    let e = delaunay(p).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    assert!(
        e.to_string().contains("point 2") && e.to_string().contains("1e307"),
        "{e}"
    );
}

/// A grid of |x − c| (a sphere's distance field) with spacing s.
fn sphere_grid(s: f64) -> tessera::grid::Grid {
    let n = 8;
    let mut v = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let (x, y, z) = (i as f64 - 3.5, j as f64 - 3.7, k as f64 - 3.3);
                v.push((x * x + y * y + z * z).sqrt() as f32);
            }
        }
    }
    tessera::grid::Grid::new([n; 3], [0.0; 3], [s; 3], v).unwrap()
}

/// Marching cubes on a grid of spacing s: positions are the scale-1 ones
/// times s, normals the scale-1 ones to 1e-14 (the rescaled spacing
/// differs from 1 by the rounding of s; the normals were NaN below spacing
/// 1e-154 and above 1e154, where the squared gradient under- or
/// overflowed), the area S² times the scale-1 area (or ±∞ / 0).
#[test]
fn marching_cubes_normals_and_area_at_every_scale() {
    use tessera::contour::{marching_cubes, IsosurfaceOptions};
    let options = IsosurfaceOptions::default();
    let unit = marching_cubes(&sphere_grid(1.0), 2.5, &options).unwrap();
    for s in SCALES {
        let m = marching_cubes(&sphere_grid(s), 2.5, &options).unwrap();
        for (n, u) in m.normals().unwrap().iter().zip(unit.normals().unwrap()) {
            assert!(
                (0..3).all(|a| (n[a] - u[a]).abs() <= 1e-14),
                "scale {s:e}: {n:?} vs {u:?}"
            );
        }
        for (p, q) in m.positions().iter().zip(unit.positions()) {
            for a in 0..3 {
                check_world(p[a], q[a], s, 1, tol(s), "position");
            }
        }
        check_world(m.area(), unit.area(), s, 2, tol(s), "area");
    }
}

/// The CPU renderer on a volume and camera scaled together gives the
/// scale-1 image: rays, box and samples are all in world units, and the
/// camera frame is formed from rescaled vectors (an eye 1e-300 or 1e300
/// from its target once "looked nowhere"). PSNR ≥ 80 dB: only the rounding
/// of the scaled coordinates differs.
#[test]
fn cpu_rendering_is_scale_free() {
    use tessera::render::{cpu, Camera, Projection, VolumeRender};
    let render = |s: f64| {
        let g = sphere_grid(s);
        let camera = Camera {
            eye: [9.0 * s, 7.0 * s, 8.0 * s],
            target: [3.5 * s; 3],
            up: [0.0, 0.0, s],
            projection: Projection::Perspective {
                fov_y_degrees: 40.0,
            },
        };
        let mut p = VolumeRender::new(camera, &g).unwrap();
        (p.width, p.height) = (16, 16);
        cpu::render_volume(&g, &p).unwrap_or_else(|e| panic!("scale {s:e}: {e}"))
    };
    let unit = render(1.0);
    for s in [1e-300, 1e-150, 1e-110, 1e110, 1e150, 1e300] {
        let img = render(s);
        let psnr = img.psnr(&unit);
        assert!(psnr >= 80.0, "scale {s:e}: {psnr} dB");
    }
}
