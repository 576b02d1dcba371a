//! Marching tetrahedra against analytic ground truth: spheres of a distance
//! field converge at O(h²) in area and volume, and every surface is closed,
//! edge-manifold and consistently oriented.

mod common;
use common::slope;

use tessera::contour::marching_tetrahedra;
use tessera::grid::Grid;
use tessera::surface::SurfaceMesh;
use tessera::tet::{tetrahedralize_grid, BuildOptions, CellSplit, TetMesh};

/// A tetrahedralization (`split`) of the grid of n³ cells over [−1, 1]³ with
/// attribute "f" = `f(x)` (f64), attribute index returned.
fn cube_mesh(n: usize, split: CellSplit, f: impl Fn([f64; 3]) -> f64) -> (TetMesh, usize) {
    let h = 2.0 / n as f64;
    let dims = [n + 1; 3];
    let grid = Grid::new(dims, [-1.0; 3], [h; 3], vec![0.0; (n + 1).pow(3)]).unwrap();
    let mut mesh = TetMesh::from_data(
        tetrahedralize_grid(&grid, split).unwrap(),
        BuildOptions::default(),
    )
    .unwrap();
    let values = mesh.points().iter().map(|&p| f(p)).collect();
    let a = mesh.add_attribute("f", values).unwrap();
    (mesh, a)
}

fn norm(p: [f64; 3]) -> f64 {
    (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()
}

fn assert_closed_sphere(s: &SurfaceMesh) {
    let t = s.topology();
    assert!(t.is_closed(), "{t:?}");
    assert!(t.is_edge_manifold(), "{t:?}");
    assert!(t.is_consistently_oriented(), "{t:?}");
    assert_eq!(t.euler_characteristic(), 2, "{t:?}");
}

#[test]
fn sphere_area_and_volume_converge_at_second_order() {
    let r: f64 = 0.63;
    let (mut hs, mut area_err, mut volume_err) = (vec![], vec![], vec![]);
    for n in [8, 16, 32] {
        let (mesh, a) = cube_mesh(n, CellSplit::Five, |p| -norm(p));
        let s = marching_tetrahedra(&mesh, a, -r).unwrap();
        assert_closed_sphere(&s);
        // Every vertex lies on its edge at the interpolated level.
        let f = s.attribute("f").unwrap();
        assert!(f.values.iter().all(|&v| (v + r).abs() < 1e-12));
        // Normals are the outward radial direction, up to the discretisation.
        for (p, nrm) in s.positions().iter().zip(s.normals().unwrap()) {
            let d = (p[0] * nrm[0] + p[1] * nrm[1] + p[2] * nrm[2]) / norm(*p);
            assert!(d > 0.9, "normal {nrm:?} at {p:?}");
        }
        hs.push(2.0 / n as f64);
        area_err.push((s.area() - 4.0 * std::f64::consts::PI * r * r).abs());
        volume_err.push((s.volume() - 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)).abs());
    }
    let (sa, sv) = (slope(&hs, &area_err), slope(&hs, &volume_err));
    assert!(
        (sa - 2.0).abs() < 0.3,
        "area slope {sa}: errors {area_err:?}"
    );
    assert!(
        (sv - 2.0).abs() < 0.3,
        "volume slope {sv}: errors {volume_err:?}"
    );
    // The finest surface is within 1 % in area.
    assert!(area_err[2] / (4.0 * std::f64::consts::PI * r * r) < 0.01);
}

#[test]
fn orientation_faces_decreasing_values() {
    // Outward for a maximum at the centre (positive volume: the region
    // above iso is inside), inward for a minimum (negative volume), on
    // both cell splits.
    for split in [CellSplit::Five, CellSplit::Six] {
        let (mesh, a) = cube_mesh(10, split, |p| -norm(p));
        let out = marching_tetrahedra(&mesh, a, -0.5).unwrap();
        assert_closed_sphere(&out);
        assert!(out.volume() > 0.0);
        let (mesh, a) = cube_mesh(10, split, norm);
        let inward = marching_tetrahedra(&mesh, a, 0.5).unwrap();
        assert!(inward.topology().is_consistently_oriented());
        assert!((inward.volume() + out.volume()).abs() < 1e-12);
    }
}

#[test]
fn level_through_vertices_stays_manifold_and_oriented() {
    // Planes and a box through grid vertices (values equal to iso count as
    // below): crossings meet at those vertices, the surface stays sound.
    let (mesh, a) = cube_mesh(6, CellSplit::Five, |p| {
        p[0].abs().max(p[1].abs()).max(p[2].abs())
    });
    let s = marching_tetrahedra(&mesh, a, 2.0 / 6.0).unwrap();
    let t = s.topology();
    assert!(
        t.is_edge_manifold() && t.is_consistently_oriented(),
        "{t:?}"
    );
    // The plane z = 0 (a grid plane) crosses the whole cube: an open sheet.
    let (mesh, a) = cube_mesh(4, CellSplit::Six, |p| p[2]);
    let s = marching_tetrahedra(&mesh, a, 0.0).unwrap();
    let t = s.topology();
    assert!(
        t.is_edge_manifold() && t.is_consistently_oriented(),
        "{t:?}"
    );
    assert!(t.boundary_edges > 0);
    assert!((s.area() - 4.0).abs() < 1e-12, "{}", s.area());
}

#[test]
fn empty_partial_and_bad_arguments() {
    let (mesh, a) = cube_mesh(4, CellSplit::Five, norm);
    // Outside the range: an empty mesh, not an error.
    let s = marching_tetrahedra(&mesh, a, 10.0).unwrap();
    assert_eq!((s.num_vertices(), s.num_faces()), (0, 0));
    // Corners only (|x| = √3 at the 8 corners): 8 separate corner
    // triangles, each open.
    let corners = marching_tetrahedra(&mesh, a, 1.7).unwrap();
    assert!(corners.num_faces() >= 8);
    assert!(corners.topology().boundary_edges > 0);
    let e = marching_tetrahedra(&mesh, 7, 0.5).unwrap_err();
    assert_eq!(e.kind, tessera::ErrorKind::InvalidArgument);
    let e = marching_tetrahedra(&mesh, a, f64::NAN).unwrap_err();
    assert!(e.message.contains("not finite"), "{}", e.message);
}

/// Marching tetrahedra reports its passes (increasing fractions ending at 1),
/// gives the same surface with a callback as without, and stops with
/// `Cancelled` when asked.
#[test]
fn marching_tets_report_progress_and_can_be_cancelled() {
    let (mesh, a) = cube_mesh(16, CellSplit::Six, |p| 0.6 - norm(p));
    let with = common::check_progress(|p| {
        tessera::contour::marching_tetrahedra_with_progress(&mesh, a, 0.0, p)
    });
    let without = marching_tetrahedra(&mesh, a, 0.0).unwrap();
    assert_eq!(with.positions(), without.positions());
    assert_eq!(with.triangles(), without.triangles());
}
