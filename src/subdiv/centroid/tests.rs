use super::*;

fn average(points: impl ExactSizeIterator<Item = [f64; 3]>) -> [f64; 3] {
    let n = points.len() as f64;
    let sum = points.fold([0.0; 3], |s, p| std::array::from_fn(|a| s[a] + p[a]));
    sum.map(|c| c / n)
}
use crate::subdiv::Boundary;
use crate::surface::shapes::{cube, torus};

fn catmark(mesh: &SurfaceMesh, boundary: Boundary, levels: usize) -> SurfaceMesh {
    let options = CatmarkOptions {
        boundary,
        ..CatmarkOptions::default()
    };
    Refiner::catmark(
        mesh.num_vertices(),
        mesh.offsets(),
        mesh.indices(),
        &Tags::default(),
        &options,
        levels,
    )
    .unwrap()
    .surface(levels, mesh.positions())
    .unwrap()
}

fn max_diff(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(p, q)| (0..3).map(move |k| (p[k] - q[k]).abs()))
        .fold(0.0, f64::max)
}

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    max_diff(&[a], &[b]) <= 1e-14
}

#[test]
fn equals_catmull_clark_where_every_vertex_is_regular() {
    let t = torus(2.0, 0.75, 8, 6).unwrap();
    // An open 3 × 3 quad grid, bumped: valence 4 inside, and the boundary
    // follows the same cubic B-spline rules as edge-only Catmull–Clark.
    let grid = SurfaceMesh::from_faces(
        (0..16)
            .map(|k| [(k % 4) as f64, (k / 4) as f64, ((k * 7) % 5) as f64 * 0.1])
            .collect(),
        (0..9).map(|q| {
            let v = (q / 3 * 4 + q % 3) as u32;
            [v, v + 1, v + 5, v + 4]
        }),
    )
    .unwrap();
    for levels in 1..=3 {
        for mesh in [&t, &grid] {
            let ours = subdivide_centroid(mesh, levels).unwrap();
            let reference = catmark(mesh, Boundary::EdgeOnly, levels);
            assert_eq!(ours.offsets(), reference.offsets());
            assert_eq!(ours.indices(), reference.indices());
            let d = max_diff(ours.positions(), reference.positions());
            assert!(d <= 1e-14, "level {levels}: {d:e}");
        }
    }
}

/// ½ v + ¼ ē + ¼ f̄ and Catmull–Clark's ((n − 2) v + ē + f̄) / n at base
/// vertex `v` (all its faces interior).
fn vertex_points(mesh: &SurfaceMesh, v: u32) -> ([f64; 3], [f64; 3]) {
    let p = mesh.positions();
    let edges = mesh.edges();
    let ring: Vec<[f64; 3]> = (0..edges.len())
        .filter_map(|e| {
            let [a, b] = edges.edge(e);
            (a == v).then_some(b).or((b == v).then_some(a))
        })
        .map(|w| p[w as usize])
        .collect();
    let faces: Vec<[f64; 3]> = mesh
        .faces()
        .filter(|f| f.contains(&v))
        .map(|f| average(f.iter().map(|&w| p[w as usize])))
        .collect();
    assert_eq!(ring.len(), faces.len());
    let n = ring.len() as f64;
    let (e, f) = (average(ring.into_iter()), average(faces.into_iter()));
    let x = p[v as usize];
    (
        std::array::from_fn(|a| 0.5 * x[a] + 0.25 * e[a] + 0.25 * f[a]),
        std::array::from_fn(|a| ((n - 2.0) * x[a] + e[a] + f[a]) / n),
    )
}

#[test]
fn extraordinary_vertices_take_the_derived_weights() {
    let bumped = |m: SurfaceMesh| {
        let p = m
            .positions()
            .iter()
            .enumerate()
            .map(|(i, p)| {
                [
                    p[0] + 0.01 * i as f64,
                    p[1] - 0.02 * (i % 3) as f64,
                    p[2] * 1.1,
                ]
            })
            .collect();
        SurfaceMesh::from_parts(p, m.offsets().to_vec(), m.indices().to_vec()).unwrap()
    };
    // A perturbed cube: valence 3 at every vertex; a fan of five quads
    // around vertex 0: valence 5 inside an open disc.
    let cube = bumped(cube());
    let fan = bumped(
        SurfaceMesh::from_faces(
            std::iter::once([0.0, 0.0, 0.3])
                .chain((0..10).map(|k| {
                    let (r, a) = (
                        if k % 2 == 0 { 1.0 } else { 1.6 },
                        k as f64 * 0.2 * std::f64::consts::PI,
                    );
                    [r * a.cos(), r * a.sin(), 0.0]
                }))
                .collect(),
            (0..5u32).map(|i| [0, 2 * i + 1, 2 * i + 2, (2 * i + 2) % 10 + 1]),
        )
        .unwrap(),
    );
    for (mesh, interior, valence) in [(&cube, 0..8, 3), (&fan, 0..1, 5)] {
        let ours = subdivide_centroid(mesh, 1).unwrap();
        let reference = catmark(mesh, Boundary::EdgeOnly, 1);
        for v in interior {
            let (centroid, cc) = vertex_points(mesh, v);
            assert!(
                close(reference.positions()[v as usize], cc),
                "Catmull–Clark at {v}"
            );
            assert!(
                close(ours.positions()[v as usize], centroid),
                "valence {valence} vertex {v}"
            );
            let n = valence as f64;
            let d: [f64; 3] = std::array::from_fn(|a| centroid[a] - cc[a]);
            assert!(
                d.iter().any(|c| c.abs() > 1e-3),
                "the schemes differ at valence {n}"
            );
        }
        // Face points equal everywhere; edge points where both faces are
        // quads (all of them here).
        let base = mesh.num_vertices();
        let d = max_diff(&ours.positions()[base..], &reference.positions()[base..]);
        assert!(d <= 1e-14, "face and edge points differ by {d:e}");
    }
}

#[test]
fn next_to_a_pentagon_edge_points_take_the_derived_weights() {
    // A pentagonal prism: two pentagons, five quads, valence 3 everywhere.
    let ring = |z: f64| {
        (0..5).map(move |k| {
            let a = k as f64 * 0.4 * std::f64::consts::PI;
            [
                a.cos() + 0.05 * k as f64,
                a.sin(),
                z + 0.03 * (k * k) as f64,
            ]
        })
    };
    let positions: Vec<[f64; 3]> = ring(0.0).chain(ring(1.0)).collect();
    let mut faces: Vec<Vec<u32>> = vec![vec![4, 3, 2, 1, 0], vec![5, 6, 7, 8, 9]];
    faces.extend((0..5u32).map(|i| vec![i, (i + 1) % 5, (i + 1) % 5 + 5, i + 5]));
    let mesh = SurfaceMesh::from_faces(positions, faces).unwrap();
    let ours = subdivide_centroid(&mesh, 1).unwrap();
    let reference = catmark(&mesh, Boundary::EdgeOnly, 1);
    let p = mesh.positions();
    for v in 0..10 {
        assert!(close(
            ours.positions()[v as usize],
            vertex_points(&mesh, v).0
        ));
    }
    // Face points are the centroids in both schemes.
    let (nv, nf) = (mesh.num_vertices(), mesh.num_faces());
    assert!(
        max_diff(
            &ours.positions()[nv..nv + nf],
            &reference.positions()[nv..nv + nf]
        ) <= 1e-14
    );
    // The edge (0, 1) between the bottom pentagon A and the quad B:
    // Catmull–Clark's (a + b + F_A + F_B)/4 plus (m_A − 2 F_A)/16, where
    // m_A is the sum of the midpoints of A's other edges at a and at b.
    let level = Refiner::catmark(
        nv,
        mesh.offsets(),
        mesh.indices(),
        &Tags::default(),
        &CatmarkOptions::default(),
        1,
    )
    .unwrap();
    let e = (0..level.level(0).num_edges())
        .find(|&e| {
            let [a, b] = level.level(0).edge(e);
            [a.min(b), a.max(b)] == [0, 1]
        })
        .unwrap();
    let mid = |a: usize, b: usize| average([p[a], p[b]].into_iter());
    let fa = average(p[..5].iter().copied());
    let (m1, m2) = (mid(0, 4), mid(1, 2));
    let expected: [f64; 3] = std::array::from_fn(|k| {
        reference.positions()[nv + nf + e][k] + (m1[k] + m2[k] - 2.0 * fa[k]) / 16.0
    });
    assert!(close(ours.positions()[nv + nf + e], expected));
    assert!(max_diff(&[expected], &[reference.positions()[nv + nf + e]]) > 1e-3);
}

#[test]
fn non_manifold_edges_are_refused() {
    let fin = SurfaceMesh::from_faces(
        vec![
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
        ],
        [[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    )
    .unwrap();
    let e = subdivide_centroid(&fin, 1).unwrap_err();
    assert!(
        e.message.contains("edge (0, 1) has 3 faces"),
        "{}",
        e.message
    );
}
