//! The modified butterfly scheme against values worked out by hand and
//! against the properties it must have: old vertices kept exactly, V + E
//! vertices and 4F triangles per level in VTK's numbering, planes kept
//! planar, affine invariance, cubic height fields reproduced on a regular
//! grid, Zorin's extraordinary stencils, the boundary rules, thread-count
//! independence and the error paths.

mod common;

use tessera::attributes::NamedArray;
use tessera::subdiv::{butterfly, butterfly_with_progress};
use tessera::surface::{shapes, SurfaceMesh};

/// A torus of n × m vertices whose quads are split along one diagonal:
/// every vertex has valence 6.
fn torus(n: usize, m: usize) -> SurfaceMesh {
    let (r0, r1) = (2.0, 0.7);
    let mut p = Vec::new();
    for i in 0..n {
        for j in 0..m {
            let (u, v) = (
                2.0 * std::f64::consts::PI * i as f64 / n as f64,
                2.0 * std::f64::consts::PI * j as f64 / m as f64,
            );
            p.push([
                (r0 + r1 * v.cos()) * u.cos(),
                (r0 + r1 * v.cos()) * u.sin(),
                r1 * v.sin(),
            ]);
        }
    }
    let id = |i: usize, j: usize| ((i % n) * m + j % m) as u32;
    let mut t = Vec::new();
    for i in 0..n {
        for j in 0..m {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            t.push([a, b, c]);
            t.push([a, c, d]);
        }
    }
    SurfaceMesh::from_faces(p, t).unwrap()
}

/// A grid of (n+1) × (n+1) vertices at (i, j, f(i, j)), quads split along
/// the (i, j)–(i+1, j+1) diagonal: interior vertices have valence 6.
fn grid(n: usize, f: impl Fn(f64, f64) -> f64) -> SurfaceMesh {
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut p = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64, j as f64);
            p.push([x, y, f(x, y)]);
        }
    }
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    SurfaceMesh::from_faces(p, t).unwrap()
}

fn num_edges(m: &SurfaceMesh) -> usize {
    m.edges().len()
}

#[test]
fn counts_and_old_vertices_kept_exactly() {
    for mesh in [
        torus(8, 6),
        shapes::icosahedron(),
        shapes::octahedron(),
        grid(4, |_, _| 0.0),
    ] {
        let mut cur = mesh.clone();
        for levels in 1..=3 {
            let out = butterfly(&mesh, levels).unwrap();
            assert_eq!(out.num_vertices(), cur.num_vertices() + num_edges(&cur));
            assert_eq!(out.num_faces(), 4 * cur.num_faces());
            assert_eq!(&out.positions()[..mesh.num_vertices()], mesh.positions());
            assert_eq!(&out.positions()[..cur.num_vertices()], cur.positions());
            assert!(out.topology().is_consistently_oriented());
            assert_eq!(
                out.topology().euler_characteristic(),
                mesh.topology().euler_characteristic()
            );
            cur = out;
        }
    }
}

#[test]
fn single_triangle_by_hand() {
    // Boundary edges only: on a loop of three boundary vertices the
    // 4-point rule's outer points are both the third vertex.
    let p = vec![[0.0, 0.0, 0.0], [16.0, 0.0, 0.0], [0.0, 16.0, 0.0]];
    let m = SurfaceMesh::from_faces(p.clone(), [[0u32, 1, 2]]).unwrap();
    let out = butterfly(&m, 1).unwrap();
    let rule = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
        [0, 1, 2].map(|k| (9.0 * (a[k] + b[k]) - 2.0 * c[k]) / 16.0)
    };
    // Edges numbered (c, a), (a, b), (b, c).
    assert_eq!(out.positions()[3], rule(p[2], p[0], p[1]));
    assert_eq!(out.positions()[4], rule(p[0], p[1], p[2]));
    assert_eq!(out.positions()[5], rule(p[1], p[2], p[0]));
    let faces: Vec<&[u32]> = out.faces().collect();
    assert_eq!(faces, [[0, 4, 3], [4, 1, 5], [5, 2, 3], [4, 5, 3]]);
}

#[test]
fn tetrahedron_uses_the_valence_3_stencils() {
    // Both ends of every edge have valence 3: the average of the two
    // stencils 3/4 p1 + 5/12 p2 − 1/12 (p3 + p4), i.e.
    // 7/12 (p1 + p2) − 1/12 (p3 + p4).
    let p = vec![
        [0.0, 0.0, 0.0],
        [12.0, 0.0, 0.0],
        [0.0, 12.0, 0.0],
        [0.0, 0.0, 12.0],
    ];
    let t = [[0u32, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let m = SurfaceMesh::from_faces(p.clone(), t).unwrap();
    let out = butterfly(&m, 1).unwrap();
    let edges = m.edges();
    for e in 0..edges.len() {
        let [a, b] = edges.edge(e);
        let others: Vec<usize> = (0..4)
            .filter(|&v| v != a as usize && v != b as usize)
            .collect();
        let want = [0, 1, 2].map(|k| {
            7.0 / 12.0 * (p[a as usize][k] + p[b as usize][k])
                - (p[others[0]][k] + p[others[1]][k]) / 12.0
        });
        let got = out
            .positions()
            .iter()
            .skip(4)
            .map(|q| (0..3).map(|k| (q[k] - want[k]).abs()).fold(0.0, f64::max))
            .fold(f64::INFINITY, f64::min);
        assert!(got < 1e-14, "edge ({a}, {b})");
    }
}

#[test]
fn icosahedron_uses_the_valence_5_stencil() {
    let m = shapes::icosahedron();
    let out = butterfly(&m, 1).unwrap();
    let p = m.positions();
    // First edge met: (c, a) of triangle 0 = (5, 0); both ends valence 5,
    // so the two stencils are averaged. s_j = (1/4 + cos(2πj/5) + ½cos(4πj/5))/5.
    let s: Vec<f64> = (0..5)
        .map(|j| {
            let t = 2.0 * std::f64::consts::PI * j as f64 / 5.0;
            (0.25 + t.cos() + 0.5 * (2.0 * t).cos()) / 5.0
        })
        .collect();
    // Neighbours of 5 from 0 round the fan, and of 0 from 5.
    let ring5 = [0u32, 11, 4, 9, 1];
    let ring0 = [5u32, 11, 10, 7, 1];
    let want = [0, 1, 2].map(|k| {
        0.375 * (p[5][k] + p[0][k])
            + (0..5)
                .map(|j| 0.5 * s[j] * (p[ring5[j] as usize][k] + p[ring0[j] as usize][k]))
                .sum::<f64>()
    });
    for (got, want) in out.positions()[12].iter().zip(want) {
        assert!((got - want).abs() < 1e-14);
    }
}

#[test]
fn planes_stay_planar_with_boundaries() {
    let plane = |x: f64, y: f64| 0.25 * x - 0.5 * y + 2.0;
    let m = grid(5, plane);
    // An irregular interior and boundary: drop two triangles at a corner
    // and one in the middle.
    let faces: Vec<Vec<u32>> = m
        .faces()
        .enumerate()
        .filter(|(f, _)| ![0, 1, 24].contains(f))
        .map(|(_, f)| f.to_vec())
        .collect();
    let m = SurfaceMesh::from_faces(m.positions().to_vec(), faces).unwrap();
    let out = butterfly(&m, 3).unwrap();
    for q in out.positions() {
        assert!((q[2] - plane(q[0], q[1])).abs() < 1e-12, "{q:?}");
    }
}

#[test]
fn affine_invariance() {
    let a = [[1.5, 0.3, -0.2], [0.1, 0.8, 0.4], [-0.3, 0.2, 1.1]];
    let t = [3.0, -1.0, 0.5];
    let map = |p: &[f64; 3]| -> [f64; 3] {
        [0, 1, 2].map(|i| a[i][0] * p[0] + a[i][1] * p[1] + a[i][2] * p[2] + t[i])
    };
    for m in [
        shapes::icosahedron(),
        grid(4, |x, y| (x * y).sin()),
        torus(6, 5),
    ] {
        let moved =
            SurfaceMesh::from_faces(m.positions().iter().map(map).collect(), m.faces()).unwrap();
        let (r1, r2) = (butterfly(&m, 2).unwrap(), butterfly(&moved, 2).unwrap());
        for (p, q) in r1.positions().iter().zip(r2.positions()) {
            let mp = map(p);
            for k in 0..3 {
                assert!((mp[k] - q[k]).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn cubic_height_fields_are_reproduced_on_the_regular_grid() {
    let f = |x: f64, y: f64| {
        0.01 * x * x * x - 0.02 * x * x * y + 0.03 * x * y * y - 0.015 * y * y * y + 0.1 * x * y
            - 0.2 * x
            + 1.0
    };
    let n = 8;
    let m = grid(n, f);
    let out = butterfly(&m, 1).unwrap();
    let mut checked = 0;
    for q in &out.positions()[m.num_vertices()..] {
        // New vertices whose whole 8-point stencil lies inside the grid
        // (at least 2 from the boundary, so no reflected wings).
        let inside = |c: f64| (2.0..=n as f64 - 2.0).contains(&c);
        if inside(q[0]) && inside(q[1]) {
            assert!((q[2] - f(q[0], q[1])).abs() < 1e-13, "{q:?}");
            checked += 1;
        }
    }
    assert!(checked > 50, "{checked}");
    // A quartic is not reproduced.
    let g = |x: f64, y: f64| x * x * y * y;
    let out = butterfly(&grid(n, g), 1).unwrap();
    let err = out
        .positions()
        .iter()
        .filter(|q| (3.0..=5.0).contains(&q[0]) && (3.0..=5.0).contains(&q[1]))
        .map(|q| (q[2] - g(q[0], q[1])).abs())
        .fold(0.0, f64::max);
    assert!(err > 1e-3, "{err}");
}

#[test]
fn attributes_follow_the_positions() {
    let mut m = shapes::icosahedron();
    let x: Vec<f64> = m.positions().iter().map(|p| 2.0 * p[0] - 1.0).collect();
    m.add_attribute(NamedArray {
        name: "x".into(),
        values: x,
    })
    .unwrap();
    let out = butterfly(&m, 2).unwrap();
    let a = out.attribute("x").unwrap();
    for (p, v) in out.positions().iter().zip(&a.values) {
        assert!((2.0 * p[0] - 1.0 - v).abs() < 1e-13);
    }
}

#[test]
fn same_result_whatever_the_thread_count() {
    let m = torus(64, 40);
    let run = |threads| {
        tessera::parallel::set_num_threads(threads).unwrap();
        tessera::parallel::install(|| butterfly(&m, 2))
            .unwrap()
            .unwrap()
    };
    let (one, three) = (run(1), run(3));
    tessera::parallel::set_num_threads(0).unwrap();
    assert_eq!(one, three);
}

#[test]
fn bad_input() {
    let e = |m: &SurfaceMesh, levels| butterfly(m, levels).unwrap_err().message;
    assert!(e(&shapes::cube(), 1).contains("needs triangles"));
    let p = vec![
        [0.0; 3],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    // Three faces on one edge.
    let m = SurfaceMesh::from_faces(p.clone(), [[0u32, 1, 2], [1, 0, 3], [1, 0, 4]]).unwrap();
    assert!(e(&m, 1).contains("edge (0, 1)"));
    // Inconsistent orientation.
    let m = SurfaceMesh::from_faces(p.clone(), [[0u32, 1, 2], [0, 1, 3]]).unwrap();
    assert!(e(&m, 1).contains("consistently oriented"));
    // Two fans at vertex 0 (a bow tie).
    let q = vec![
        [0.0; 3],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [-1.0, 0.0, 0.0],
        [-1.0, -1.0, 0.0],
    ];
    let m = SurfaceMesh::from_faces(q, [[0u32, 1, 2], [0, 3, 4]]).unwrap();
    assert!(e(&m, 1).contains("vertex 0 is non-manifold"));
    // A closed pillow of two triangles: interior vertices of valence 2.
    let m = SurfaceMesh::from_faces(p.clone(), [[0u32, 1, 2], [0, 2, 1]]).unwrap();
    assert!(e(&m, 1).contains("valence 2"));
    // Output beyond 32-bit indices, refused before refining.
    assert!(e(&shapes::icosahedron(), 15).contains("32-bit"));
    // Level 0 is the mesh itself (normals dropped).
    let ico = shapes::icosahedron();
    assert_eq!(butterfly(&ico, 0).unwrap(), ico);
}

#[test]
fn progress_per_level_and_cancellation() {
    let mesh = shapes::icosahedron();
    let out = common::check_progress(|p| butterfly_with_progress(&mesh, 3, p));
    assert_eq!(out, butterfly(&mesh, 3).unwrap());
}
