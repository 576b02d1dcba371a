use super::shapes::{cube, octahedron};
use super::*;
use crate::ErrorKind;

fn invalid(result: Result<SurfaceMesh>, expected: &str) {
    let e = result.unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    assert!(e.message.contains(expected), "{}", e.message);
}

#[test]
fn constructors_reject_bad_faces_and_positions() {
    let p = || vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]];
    assert!(SurfaceMesh::from_faces(p(), [[0, 1, 2]]).is_ok());
    invalid(
        SurfaceMesh::from_faces(p(), [[0, 1, 4]]),
        "face 0 [0, 1, 4] refers to vertex 4, but the mesh has 4 vertices",
    );
    invalid(
        SurfaceMesh::from_faces(p(), [vec![0, 1, 2], vec![0, 1]]),
        "face 1 has 2 vertices, expected at least 3",
    );
    invalid(
        SurfaceMesh::from_faces(p(), [[0, 1, 2, 1]]),
        "face 0 [0, 1, 2, 1] repeats vertex 1",
    );
    let mut bad = p();
    bad[2][2] = f64::INFINITY;
    invalid(
        SurfaceMesh::from_faces(bad, [[0, 1, 2]]),
        "vertex 2 has a non-finite position [0.0, 1.0, inf]",
    );
    invalid(
        SurfaceMesh::from_parts(p(), vec![0, 3], vec![0, 1, 2, 3]),
        "face offsets must run from 0 to the 4 indices",
    );
    invalid(
        SurfaceMesh::from_parts(p(), vec![0, 4, 3, 6], vec![0, 1, 2, 3, 0, 1]),
        "face 1 has 0 vertices",
    );
    let m = SurfaceMesh::from_faces(p(), [[0, 1, 2]]).unwrap();
    invalid(
        m.clone().with_normals(vec![[0.0; 3]; 3]),
        "normals has 3 values for 4 vertices",
    );
    invalid(
        m.clone().with_normals(vec![[f64::NAN, 0.0, 0.0]; 4]),
        "normal 0 has a non-finite value",
    );
    let mut m = m;
    let a = |name: &str, n| NamedArray {
        name: name.into(),
        values: vec![1.0; n],
    };
    m.add_attribute(a("t", 4)).unwrap();
    let e = m.add_attribute(a("t", 4)).unwrap_err();
    assert!(
        e.message.contains("already has an attribute named \"t\""),
        "{}",
        e.message
    );
    let e = m.add_attribute(a("u", 3)).unwrap_err();
    assert!(
        e.message
            .contains("attribute \"u\" has 3 values for 4 vertices"),
        "{}",
        e.message
    );
    assert_eq!(m.attribute("t").unwrap().values, [1.0; 4]);
    assert!(m.attribute("u").is_none());
}

#[test]
fn accessors_and_fan_triangulation() {
    let c = cube();
    assert_eq!((c.num_vertices(), c.num_faces()), (8, 6));
    assert_eq!(c.face(1), [4, 5, 7, 6]);
    assert_eq!(c.faces().len(), 6);
    assert_eq!(c.offsets(), [0, 4, 8, 12, 16, 20, 24]);
    assert!(!c.is_triangle_mesh());
    let t = c.triangles();
    assert_eq!(t.len(), 12);
    assert_eq!(t[2..4], [[4, 5, 7], [4, 7, 6]]);
    let tm = c.triangulated();
    assert!(tm.is_triangle_mesh());
    assert_eq!(tm.num_faces(), 12);
    assert_eq!(tm.face(3), [4, 7, 6]);
    assert_eq!(tm.positions(), c.positions());
    let big: Vec<u32> = (0..20).chain([7]).collect();
    invalid(
        SurfaceMesh::from_faces(vec![[0.0; 3]; 20], [big]),
        "repeats vertex 7",
    );
    let pentagon = SurfaceMesh::from_faces(vec![[0.0; 3]; 5], [[0, 1, 2, 3, 4]]).unwrap();
    assert_eq!(pentagon.triangles(), [[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
}

#[test]
fn closed_shapes_have_exact_measures_and_sphere_topology() {
    let s3 = 3f64.sqrt();
    for (m, area, volume) in [
        (cube(), 6.0, 1.0),
        (cube().triangulated(), 6.0, 1.0),
        (octahedron(), 4.0 * s3, 4.0 / 3.0),
    ] {
        assert!((m.area() - area).abs() <= 1e-12, "{}", m.area());
        assert!((m.volume() - volume).abs() <= 1e-12, "{}", m.volume());
        let t = m.topology();
        assert!(t.is_closed() && t.is_edge_manifold() && t.is_consistently_oriented());
        assert_eq!(t.euler_characteristic(), 2);
    }
    assert_eq!(cube().bounding_box(), Some([[0.0; 3], [1.0; 3]]));
    let empty = SurfaceMesh::from_faces(vec![], Vec::<[u32; 3]>::new()).unwrap();
    assert_eq!(empty.bounding_box(), None);
    assert_eq!(empty.area(), 0.0);
}

#[test]
fn edge_table_groups_the_uses_of_each_edge() {
    let c = cube();
    let e = c.edges();
    assert_eq!(e.len(), 12);
    let i = e.find(3, 1).unwrap();
    assert_eq!(e.edge(i), [1, 3]);
    // Face 0 runs 3 → 1, face 5 runs 1 → 3.
    assert_eq!(
        e.uses(i),
        [
            EdgeUse {
                face: 0,
                forward: false
            },
            EdgeUse {
                face: 5,
                forward: true
            }
        ]
    );
    assert_eq!(e.find(0, 7), None);
}

#[test]
fn defects_are_counted() {
    // An open cube: the four edges around the missing face are boundary.
    let c = cube();
    let open = SurfaceMesh::from_faces(c.positions().to_vec(), c.faces().skip(1)).unwrap();
    let t = open.topology();
    assert_eq!(
        (t.boundary_edges, t.non_manifold_edges, t.inconsistent_edges),
        (4, 0, 0)
    );
    assert!(!t.is_closed() && t.is_edge_manifold() && t.is_consistently_oriented());
    assert_eq!(t.euler_characteristic(), 1);
    // Flipping one face makes its four edges inconsistent.
    let mut faces: Vec<Vec<u32>> = c.faces().map(<[u32]>::to_vec).collect();
    faces[2].reverse();
    let t = SurfaceMesh::from_faces(c.positions().to_vec(), faces)
        .unwrap()
        .topology();
    assert_eq!(t.inconsistent_edges, 4);
    assert!(t.is_closed() && !t.is_consistently_oriented());
    // Three triangles on one edge.
    let p = vec![
        [0.0; 3],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    let fin = SurfaceMesh::from_faces(p, [[0, 1, 2], [1, 0, 3], [0, 1, 4]]).unwrap();
    let t = fin.topology();
    assert_eq!((t.non_manifold_edges, t.boundary_edges), (1, 6));
    assert!(!t.is_edge_manifold() && !t.is_consistently_oriented());
    // Unused vertices do not count.
    let mut p = octahedron().positions().to_vec();
    p.push([5.0; 3]);
    let faces: Vec<Vec<u32>> = octahedron().faces().map(<[u32]>::to_vec).collect();
    let t = SurfaceMesh::from_faces(p, faces).unwrap().topology();
    assert_eq!((t.vertices, t.euler_characteristic()), (6, 2));
}
