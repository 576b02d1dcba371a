//! Surface meshes against analytic ground truth, and through every file format.

use tessera::io::{read_surface, write_surface};
use tessera::surface::shapes::cube;
use tessera::surface::{NamedArray, SurfaceMesh};

/// The icosahedron of edge 2 centred at the origin: vertices are the cyclic
/// permutations of (0, ±1, ±φ), faces the triples at mutual distance 2,
/// oriented outward.
fn icosahedron() -> SurfaceMesh {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let mut p = Vec::new();
    for s in [[1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], [-1.0, -1.0]] {
        let (a, b) = (s[0], s[1] * phi);
        p.extend([[0.0, a, b], [a, b, 0.0], [b, 0.0, a]]);
    }
    let d2 = |i: usize, j: usize| (0..3).map(|k| (p[i][k] - p[j][k]).powi(2)).sum::<f64>();
    let edge = |i, j| (d2(i, j) - 4.0).abs() < 1e-9;
    let mut faces = Vec::new();
    for i in 0..12 {
        for j in i + 1..12 {
            for k in j + 1..12 {
                if edge(i, j) && edge(j, k) && edge(i, k) {
                    let (u, v) = (
                        [0, 1, 2].map(|c| p[j][c] - p[i][c]),
                        [0, 1, 2].map(|c| p[k][c] - p[i][c]),
                    );
                    let n = [
                        u[1] * v[2] - u[2] * v[1],
                        u[2] * v[0] - u[0] * v[2],
                        u[0] * v[1] - u[1] * v[0],
                    ];
                    let outward = (0..3).map(|c| n[c] * p[i][c]).sum::<f64>() > 0.0;
                    faces.push(if outward {
                        [i as u32, j as u32, k as u32]
                    } else {
                        [i as u32, k as u32, j as u32]
                    });
                }
            }
        }
    }
    assert_eq!(faces.len(), 20);
    SurfaceMesh::from_faces(p, faces).unwrap()
}

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol * b.abs().max(1.0), "{a} vs {b}");
}

#[test]
fn closed_solids_have_their_analytic_area_volume_and_topology() {
    let s5 = 5f64.sqrt();
    // Icosahedron of edge a = 2: area 5√3 a², volume 5 (3 + √5) a³ / 12.
    let cases = [
        ("cube", cube(), 6.0, 1.0),
        ("triangulated cube", cube().triangulated(), 6.0, 1.0),
        (
            "icosahedron",
            icosahedron(),
            20.0 * 3f64.sqrt(),
            10.0 * (3.0 + s5) / 3.0,
        ),
    ];
    for (name, m, area, volume) in cases {
        // Sums of a few dozen products of O(1) terms: a few ulps of the total.
        close(m.area(), area, 1e-12);
        close(m.volume(), volume, 1e-12);
        let t = m.topology();
        assert!(t.is_closed(), "{name}");
        assert!(t.is_edge_manifold(), "{name}");
        assert!(t.is_consistently_oriented(), "{name}");
        assert_eq!(t.euler_characteristic(), 2, "{name}");
    }
    assert_eq!(cube().triangulated().num_faces(), 12);
    // Turning the icosahedron inside out negates its volume.
    let ico = icosahedron();
    let inside_out: Vec<Vec<u32>> = ico
        .faces()
        .map(|f| f.iter().rev().copied().collect())
        .collect();
    let flipped = SurfaceMesh::from_faces(ico.positions().to_vec(), inside_out).unwrap();
    close(flipped.volume(), -ico.volume(), 1e-15);
    assert!(flipped.topology().is_consistently_oriented());
}

#[test]
fn defects_are_detected() {
    let c = cube();
    let open = SurfaceMesh::from_faces(c.positions().to_vec(), c.faces().take(5)).unwrap();
    let t = open.topology();
    assert!(!t.is_closed() && t.is_edge_manifold() && t.is_consistently_oriented());
    assert_eq!((t.boundary_edges, t.euler_characteristic()), (4, 1));

    let mut faces: Vec<Vec<u32>> = c.faces().map(<[u32]>::to_vec).collect();
    faces[4].reverse();
    let t = SurfaceMesh::from_faces(c.positions().to_vec(), faces)
        .unwrap()
        .topology();
    assert!(t.is_closed() && !t.is_consistently_oriented());
    assert_eq!(t.inconsistent_edges, 4);

    // Bow-tie: two tetrahedra touching along the edge 0–1, which four faces use.
    let p = vec![
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
    ];
    let tet = |a: u32, b: u32, c: u32, d: u32| [[a, c, b], [a, b, d], [a, d, c], [b, c, d]];
    let faces: Vec<[u32; 3]> = tet(0, 1, 2, 3).into_iter().chain(tet(0, 1, 4, 5)).collect();
    let bowtie = SurfaceMesh::from_faces(p, faces).unwrap();
    let t = bowtie.topology();
    assert_eq!(t.non_manifold_edges, 1);
    assert!(!t.is_edge_manifold() && !t.is_closed());
    let e = bowtie.edges();
    assert_eq!(e.uses(e.find(1, 0).unwrap()).len(), 4);
}

#[test]
fn every_format_round_trips_positions_and_faces() {
    let dir = std::env::temp_dir().join(format!("tessera-surface-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ico = icosahedron();
    let mut m = SurfaceMesh::from_faces(ico.positions().to_vec(), ico.faces()).unwrap();
    m.add_attribute(NamedArray {
        name: "height".into(),
        values: m.positions().iter().map(|p| p[2] / 3.0).collect(),
    })
    .unwrap();
    let bits = |m: &SurfaceMesh| -> Vec<u64> {
        m.positions()
            .iter()
            .flatten()
            .map(|x| x.to_bits())
            .collect()
    };
    let faces = |m: &SurfaceMesh| -> Vec<Vec<u32>> { m.faces().map(<[u32]>::to_vec).collect() };
    for ext in ["obj", "ply", "off", "vtk"] {
        let path = dir.join(format!("ico.{ext}"));
        write_surface(&m, &path).unwrap();
        let r = read_surface(&path).unwrap();
        assert_eq!(bits(&r), bits(&m), "{ext}");
        assert_eq!(faces(&r), faces(&m), "{ext}");
    }
    // STL holds f32 corners: the cube's are exact; vertices are renumbered.
    let path = dir.join("cube.stl");
    write_surface(&cube(), &path).unwrap();
    let r = read_surface(&path).unwrap();
    assert_eq!(r.num_vertices(), 8);
    assert_eq!(r.num_faces(), 12);
    let corners = |m: &SurfaceMesh| {
        let mut t: Vec<[[u64; 3]; 3]> = m
            .triangles()
            .iter()
            .map(|t| t.map(|v| m.positions()[v as usize].map(f64::to_bits)))
            .collect();
        t.sort();
        t
    };
    assert_eq!(corners(&r), corners(&cube()));
    assert!(r.topology().is_closed() && r.topology().is_consistently_oriented());
    std::fs::remove_dir_all(&dir).unwrap();
}
