//! Faces that list a vertex more than once, refined as OpenSubdiv's Far
//! refines them (docs/opensubdiv-rules.md §9): the edges and tags of the
//! base level and the child faces as `docs/opensubdiv-probes/degenerate.cpp`
//! printed them from OpenSubdiv 3.5, and the points by hand from the
//! masks. The points are dyadic fractions or short sums of them, so the
//! tolerance is a few ulps of the unit coordinates (1e-15).

use super::topology::Rows;
use super::*;
use crate::surface::SurfaceMesh;

const EPS: f64 = 1e-15;

/// The level-0 edges of `faces` and which of them and of the vertices are
/// infinitely sharp.
fn base(nv: usize, faces: &[&[u32]]) -> Level {
    let mut offsets = vec![0];
    let mut indices = Vec::new();
    for f in faces {
        indices.extend_from_slice(f);
        offsets.push(indices.len());
    }
    Level::new(nv, &offsets, &indices, &[], &[], &[]).unwrap()
}

fn edges(level: &Level) -> Vec<[u32; 2]> {
    (0..level.num_edges()).map(|e| level.edge(e)).collect()
}

fn sharp_edges(level: &Level) -> Vec<usize> {
    (0..level.num_edges())
        .filter(|&e| level.edge_sharpness(e) >= INFINITELY_SHARP)
        .collect()
}

fn sharp_vertices(level: &Level) -> Vec<usize> {
    (0..level.num_vertices())
        .filter(|&v| level.vertex_sharpness(v) >= INFINITELY_SHARP)
        .collect()
}

fn faces_of(refiner: &Refiner, l: usize) -> Vec<Vec<u32>> {
    let (faces, _) = refiner.faces(l);
    (0..faces.len()).map(|f| faces.row(f).to_vec()).collect()
}

fn flat(faces: &[&[u32]]) -> (Vec<usize>, Vec<u32>) {
    let mut offsets = vec![0];
    let mut indices = Vec::new();
    for f in faces {
        indices.extend_from_slice(f);
        offsets.push(indices.len());
    }
    (offsets, indices)
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

/// A step from a vertex to itself is an edge of its own (a new one each
/// time), and so is a face's second step between one pair; both are
/// non-manifold, and so are their vertices: OpenSubdiv's tags.
#[test]
fn base_edges_and_tags_match_opensubdiv() {
    // f 0 1 2 2: e2 is degenerate; vertex 2 is a sharp corner.
    let l = base(3, &[&[0, 1, 2, 2]]);
    assert_eq!(edges(&l), [[0, 1], [1, 2], [2, 2], [2, 0]]);
    assert_eq!(l.face_edge_row(0), [0, 1, 2, 3]);
    assert_eq!(sharp_edges(&l), [0, 1, 2, 3]);
    assert_eq!(sharp_vertices(&l), [2]);
    // f 0 1 0 2: the steps back along 0–1 and 2–0 make second edges.
    let l = base(4, &[&[0, 1, 0, 2]]);
    assert_eq!(edges(&l), [[0, 1], [1, 0], [0, 2], [2, 0]]);
    assert_eq!(sharp_vertices(&l), [0, 1, 2]);
    // f 0 1 2 0 3 4: distinct edges, but vertex 0's faces are no fan.
    let l = base(5, &[&[0, 1, 2, 0, 3, 4]]);
    assert_eq!(l.num_edges(), 6);
    assert_eq!(sharp_vertices(&l), [0]);
    // A closed pillow: that hexagon and two triangles filling its gaps make
    // vertex 0's faces one fan, through the hexagon twice: 0 stays smooth.
    let l = base(5, &[&[0, 1, 2, 0, 3, 4], &[0, 2, 1], &[0, 4, 3]]);
    assert_eq!(sharp_edges(&l), [] as [usize; 0]);
    assert_eq!(sharp_vertices(&l), [] as [usize; 0]);
    // A wrap-around repeat, f 3 0 1 3, and a face of one vertex.
    let l = base(4, &[&[3, 0, 1, 3]]);
    assert_eq!(edges(&l), [[3, 0], [0, 1], [1, 3], [3, 3]]);
    assert_eq!(sharp_vertices(&l), [3]);
    let l = base(4, &[&[0, 1, 2, 3], &[2, 2, 2, 2]]);
    assert_eq!(edges(&l)[4..], [[2, 2]; 4]);
    assert_eq!(sharp_vertices(&l), [2]);
    // A tetrahedron with the triangle 0 3 3 on its edge 3–0: that edge
    // gets a third face, the triangle's way back a second edge.
    let tet: &[&[u32]] = &[&[0, 2, 1], &[0, 1, 3], &[1, 2, 3], &[2, 0, 3], &[0, 3, 3]];
    let l = base(4, tet);
    assert_eq!(
        edges(&l),
        [
            [0, 2],
            [2, 1],
            [1, 0],
            [1, 3],
            [3, 0],
            [2, 3],
            [3, 3],
            [3, 0]
        ]
    );
    assert_eq!(l.edge_faces.row(4), [1, 3, 4]);
    assert_eq!(sharp_edges(&l), [4, 6, 7]);
    assert_eq!(sharp_vertices(&l), [0, 3]);
    // A crease tag on a pair joined twice tags the first edge.
    let (offsets, indices) = flat(tet);
    let l = Level::new(4, &offsets, &indices, &[([3, 0], 2.0)], &[], &[]).unwrap();
    assert_eq!(l.find_edge(0, 3), Some(4));
    assert_eq!(l.find_edge(3, 3), Some(6));
    assert_eq!(l.find_edge(1, 1), None);
}

/// A quad collapsed into a triangle, f 0 1 2 2, one Catmull–Clark step:
/// OpenSubdiv's child faces; the points by hand (crease rule at the two
/// boundary vertices, the doubled vertex a fixed corner, the face point
/// weighting it twice, the degenerate edge's point on it).
#[test]
fn collapsed_quad_refines_by_hand() {
    let (offsets, indices) = flat(&[&[0, 1, 2, 2]]);
    let p = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let options = CatmarkOptions::default();
    let r = Refiner::catmark(3, &offsets, &indices, &Tags::default(), &options, 2).unwrap();
    assert_eq!(
        faces_of(&r, 1),
        [[0, 4, 3, 7], [4, 1, 5, 3], [3, 5, 2, 6], [7, 3, 6, 2]]
    );
    // The degenerate edge's two halves both join its point 6 to vertex 2.
    let l1 = r.level(1);
    assert_eq!(l1.edge(8), [6, 2]);
    assert_eq!(l1.edge(9), [6, 2]);
    assert_eq!(l1.edge_faces.row(8), [2]);
    assert_eq!(l1.edge_faces.row(9), [3]);
    let got = r.interpolate(&p, 3, 1).unwrap();
    #[rustfmt::skip]
    let want = [
        0.125, 0.125, 0.0,  0.75, 0.125, 0.0,  0.0, 1.0, 0.0, // vertices
        0.25, 0.5, 0.0, // face point (p0 + p1 + 2 p2) / 4
        0.5, 0.0, 0.0,  0.5, 0.5, 0.0,  0.0, 1.0, 0.0,  0.0, 0.5, 0.0, // edges
    ];
    assert!(close(&got, &want, EPS), "{got:?}");
    // Level 2: the degenerate edge's point is a crease vertex between its
    // two sharp halves, both to the fixed vertex 2, so it stays on it.
    let got = r.interpolate(&p, 3, 2).unwrap();
    assert!(close(&got[6 * 3..6 * 3 + 3], &[0.0, 1.0, 0.0], EPS));
    assert!(close(&got[2 * 3..2 * 3 + 3], &[0.0, 1.0, 0.0], EPS));
    // Without boundary interpolation every face at the boundary is a hole.
    let none = CatmarkOptions {
        boundary: Boundary::None,
        ..options
    };
    let r = Refiner::catmark(3, &offsets, &indices, &Tags::default(), &none, 1).unwrap();
    let positions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    assert_eq!(r.surface(1, &positions).unwrap().num_faces(), 0);
}

/// A pyramid on the base 3 2 1 0 whose four sides are quads collapsed at
/// the apex 4 (a pole).
const POLE: [&[u32]; 5] = [
    &[0, 1, 4, 4],
    &[1, 2, 4, 4],
    &[2, 3, 4, 4],
    &[3, 0, 4, 4],
    &[3, 2, 1, 0],
];

/// A tetrahedron with the degenerate triangle 0 3 3 on its edge 3–0.
const TET_WITH_DEGENERATE: [&[u32]; 5] =
    [&[0, 2, 1], &[0, 1, 3], &[1, 2, 3], &[2, 0, 3], &[0, 3, 3]];

/// The [`POLE`] pyramid: OpenSubdiv's child faces; the apex is a fixed corner at every level;
/// a base vertex takes the smooth valence-3 mask with the side faces'
/// points weighting the apex twice.
#[test]
fn pole_of_collapsed_quads_refines_by_hand() {
    let faces = POLE;
    let (offsets, indices) = flat(&faces);
    #[rustfmt::skip]
    let p = [0.0, 0.0, 0.0,  1.0, 0.0, 0.0,  1.0, 1.0, 0.0,  0.0, 1.0, 0.0,  0.5, 0.5, 1.0];
    let options = CatmarkOptions::default();
    let r = Refiner::catmark(5, &offsets, &indices, &Tags::default(), &options, 3).unwrap();
    assert_eq!(r.level(0).num_edges(), 12);
    assert_eq!(sharp_edges(r.level(0)), [2, 6, 9, 11]);
    assert_eq!(sharp_vertices(r.level(0)), [4]);
    #[rustfmt::skip]
    let far: [[u32; 4]; 20] = [
        [0, 10, 5, 13], [10, 1, 11, 5], [5, 11, 4, 12], [13, 5, 12, 4],
        [1, 14, 6, 11], [14, 2, 15, 6], [6, 15, 4, 16], [11, 6, 16, 4],
        [2, 17, 7, 15], [17, 3, 18, 7], [7, 18, 4, 19], [15, 7, 19, 4],
        [3, 20, 8, 18], [20, 0, 13, 8], [8, 13, 4, 21], [18, 8, 21, 4],
        [3, 17, 9, 20], [17, 2, 14, 9], [9, 14, 1, 10], [20, 9, 10, 0],
    ];
    assert_eq!(faces_of(&r, 1), far);
    let at = |v: &[f64], i: usize| [v[3 * i], v[3 * i + 1], v[3 * i + 2]];
    let add =
        |a: [f64; 3], w: f64, b: [f64; 3]| [a[0] + w * b[0], a[1] + w * b[1], a[2] + w * b[2]];
    let face_point = |f: &[u32]| {
        f.iter()
            .fold([0.0; 3], |s, &v| add(s, 0.25, at(&p, v as usize)))
    };
    // Vertex 0: valence 3, neighbours 1, 4, 3, faces 0, 3, 4.
    let mut v0 = add([0.0; 3], 1.0 / 3.0, at(&p, 0));
    for n in [1, 4, 3] {
        v0 = add(v0, 1.0 / 9.0, at(&p, n));
    }
    for f in [0, 3, 4] {
        v0 = add(v0, 1.0 / 9.0, face_point(faces[f]));
    }
    let l1 = r.interpolate(&p, 3, 1).unwrap();
    assert!(close(&at(&l1, 0), &v0, EPS), "{:?} {v0:?}", at(&l1, 0));
    // The children of the four degenerate edges sit on the apex.
    for v in [4, 12, 16, 19, 21] {
        assert!(close(&at(&l1, v), &[0.5, 0.5, 1.0], EPS), "vertex {v}");
    }
    for l in 2..=3 {
        let got = r.interpolate(&p, 3, l).unwrap();
        assert!(close(&at(&got, 4), &[0.5, 0.5, 1.0], EPS), "level {l}");
    }
}

/// Loop on [`TET_WITH_DEGENERATE`]: OpenSubdiv's child triangles; a smooth valence-3 vertex by hand
/// (7/16 on itself, 3/16 on each neighbour), the non-manifold edge's point
/// its midpoint, and the tagged vertices fixed.
#[test]
fn loop_with_a_degenerate_triangle_refines_by_hand() {
    let (offsets, indices) = flat(&TET_WITH_DEGENERATE);
    #[rustfmt::skip]
    let p = [0.0, 0.0, 0.0,  1.0, 0.0, 0.0,  0.0, 1.0, 0.0,  0.0, 0.0, 1.0];
    let r = Refiner::loop_(
        4,
        &offsets,
        &indices,
        &Tags::default(),
        &LoopOptions::default(),
        2,
    )
    .unwrap();
    let last: [[u32; 3]; 4] = [[0, 8, 11], [8, 3, 10], [11, 10, 3], [10, 11, 8]];
    assert_eq!(faces_of(&r, 1)[16..], last);
    let l1 = r.interpolate(&p, 3, 1).unwrap();
    #[rustfmt::skip]
    let want = [
        0.0, 0.0, 0.0,  0.4375, 0.1875, 0.1875,  0.1875, 0.4375, 0.1875,  0.0, 0.0, 1.0,
    ];
    assert!(close(&l1[..12], &want, EPS), "{:?}", &l1[..12]);
    // Edge 4 (3–0, three faces) and its second edge 7 give midpoints; the
    // degenerate edge 6 gives vertex 3.
    assert!(close(&l1[3 * 8..3 * 8 + 3], &[0.0, 0.0, 0.5], EPS));
    assert!(close(&l1[3 * 11..3 * 11 + 3], &[0.0, 0.0, 0.5], EPS));
    assert!(close(&l1[3 * 10..3 * 10 + 3], &[0.0, 0.0, 1.0], EPS));
    let l2 = r.interpolate(&p, 3, 2).unwrap();
    assert!(close(&l2[..3], &[0.0; 3], EPS) && close(&l2[9..12], &[0.0, 0.0, 1.0], EPS));
}

/// The child levels derived from a base with repeated vertices equal the
/// ones built from their faces and edges by the general constructor, for
/// both schemes and three levels.
#[test]
fn derived_child_topology_matches_the_general_construction() {
    let more: [&[u32]; 4] = [
        &[5, 6, 5, 7],
        &[8, 9, 10, 8, 11, 12],
        &[13, 13, 13, 13],
        &[2, 14, 15, 2],
    ];
    let quads = [&POLE[..], &more].concat();
    let (offsets, indices) = flat(&quads);
    let mut level = Level::new(16, &offsets, &indices, &[([0, 1], 1.5)], &[], &[]).unwrap();
    for _ in 0..3 {
        let child = quad_split::split(&level, Creasing::Chaikin);
        assert_eq!(child, child.rebuilt(&level));
        for f in 0..child.num_faces() {
            assert!(surface_repeat(child.face(f)).is_none(), "face {f}");
        }
        level = child;
    }
    let tris = [&TET_WITH_DEGENERATE[..], &[&[4, 5, 4]]].concat();
    let (offsets, indices) = flat(&tris);
    let mut level = Level::new(6, &offsets, &indices, &[], &[], &[]).unwrap();
    for _ in 0..3 {
        let child = tri_split::split(&level, Creasing::Uniform);
        let mut general = child.rebuilt(&level);
        general.vertex_faces = Rows::default();
        assert_eq!(child, general);
        level = child;
    }
}

fn surface_repeat(face: &[u32]) -> Option<u32> {
    crate::surface::repeated_vertex(face)
}

/// The pillow (a hexagon listing its centre twice, two triangles filling
/// its gaps): OpenSubdiv orders the centre's faces as a fan, the hexagon's
/// two listings parted, so both find the centre's first place there; its
/// child's faces are the hexagon's first corner twice (OpenSubdiv's
/// `GetVertexFaces` at level 1: 0, 9, 0, 6), never its fourth (3).
#[test]
fn fan_through_one_face_twice_follows_opensubdiv() {
    let (offsets, indices) = flat(&[&[0, 1, 2, 0, 3, 4], &[0, 2, 1], &[0, 4, 3]]);
    let options = CatmarkOptions::default();
    let r = Refiner::catmark(5, &offsets, &indices, &Tags::default(), &options, 2).unwrap();
    assert_eq!(r.level(0).fan_ordered, [true; 5]);
    assert_eq!(r.level(1).vertex_faces.row(0), [0, 0, 6, 9]);
    // Where the face is not a fan (alone, vertex 0 on four boundary
    // edges) its two listings give its two corners.
    let (offsets, indices) = flat(&[&[0, 1, 2, 0, 3, 4]]);
    let r = Refiner::catmark(5, &offsets, &indices, &Tags::default(), &options, 1).unwrap();
    assert_eq!(r.level(1).vertex_faces.row(0), [0, 3]);
}

/// What does not read faces that list a vertex twice says which face:
/// limits, the limit evaluator, centroid and butterfly subdivision and
/// feature tagging; a surface mesh holds them only when made from polygons.
#[test]
fn operations_without_a_rule_for_repeats_name_the_face() {
    let (offsets, indices) = flat(&[&[0, 1, 2, 2], &[0, 2, 1]]);
    let options = CatmarkOptions::default();
    let r = Refiner::catmark(3, &offsets, &indices, &Tags::default(), &options, 1).unwrap();
    let needle = "face 0 [0, 1, 2, 2] repeats vertex 2";
    let e = limit_stencils_catmark(&r, 1).unwrap_err();
    assert!(e.message.contains(needle), "{}", e.message);
    let values = [0.0; 9];
    let e = LimitEvaluator::new(
        3,
        &offsets,
        &indices,
        &Tags::default(),
        &options,
        &values,
        3,
    )
    .err()
    .unwrap();
    assert!(e.message.contains(needle), "{}", e.message);
    let positions = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    assert!(SurfaceMesh::from_parts(positions.clone(), offsets.clone(), indices.clone()).is_err());
    let mesh = SurfaceMesh::from_polygons(positions, offsets, indices).unwrap();
    assert_eq!(mesh.repeated_vertex_face(), Some((0, 2)));
    for e in [
        subdivide_centroid(&mesh, 1).err().unwrap(),
        butterfly(&mesh, 1).err().unwrap(),
        tag_features(&mesh, 30.0).err().unwrap(),
    ] {
        assert!(e.message.contains(needle), "{}", e.message);
    }
}
