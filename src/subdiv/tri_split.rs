//! The topology of one Loop step (each triangle into four), derived from
//! the parent's incidences in parallel, without hashing or searching the
//! mesh, numbered as OpenSubdiv's `Vtr::TriRefinement` numbers it.
//!
//! Child vertices: the children of the parent's vertices first (same
//! numbers), then one per edge (Loop has no face points). Triangle f with
//! vertices v0 v1 v2 and edges e0 = v0v1, e1 = v1v2, e2 = v2v0 gives child
//! faces 4f … 4f + 3: [V0, E0, E2], [E0, V1, E1], [E2, E1, V2] at its
//! corners and the middle one [E1, E2, E0]. Child edges: the middle
//! triangle's edges by face (3f + j runs from E(e_j) to E(e_{j−1})), then
//! both halves of each edge (towards its first, then its second vertex).
//! Incidence lists are ordered by index, as [`Level::from_edges`] orders
//! them. A base triangle that lists a vertex twice is split as
//! `quad_split` describes for such faces.

use rayon::prelude::*;

use super::crease::Creasing;
use super::quad_split::{
    child_edge_face_offsets, child_sharpness, corner_of_half, for_each_half, half_edge,
    half_towards, ChildFaces,
};
use super::topology::{Level, Rows};
use crate::memory::{collected, filled, flat};

/// The child level of one Loop step of `parent` (all faces triangles).
pub(crate) fn split(parent: &Level, creasing: Creasing) -> Level {
    let (nv, nf, ne) = parent.sizes();
    let interior = 3 * nf;
    let efo = &parent.edge_faces.offsets;
    // The child of edge `e` next to its end `v`; `degenerate` (0 or 1):
    // which half, should the edge join `v` to itself (0 at the corner it
    // leaves, 1 at the one it enters).
    let half = |e: u32, v: u32, degenerate: usize| {
        (interior + 2 * e as usize + half_towards(parent, e, v, degenerate)) as u32
    };
    // The place of edge `e` in triangle `f`.
    let place = |f: u32, e: u32| {
        let t = triangle_edges(parent, f as usize);
        (1 + usize::from(t[2] == e) - usize::from(t[0] == e)) as u32
    };

    let face_edges = flat(nf, |f| {
        let t = triangle(parent, f);
        let fe = triangle_edges(parent, f);
        let i = (3 * f) as u32;
        [
            half(fe[0], t[0], 0),
            i,
            half(fe[2], t[0], 1),
            half(fe[0], t[1], 1),
            half(fe[1], t[1], 0),
            i + 1,
            i + 2,
            half(fe[1], t[2], 1),
            half(fe[2], t[2], 0),
            i + 2,
            i,
            i + 1,
        ]
    });
    let child = split_faces(parent, creasing);
    let (edge_sharpness, vertex_sharpness) = child.level_sharpness(interior);
    let ChildFaces { faces, holes, .. } = child;

    // Edges: the middle triangles' by face, then halves by edge.
    let edge_child = |e: u32| nv as u32 + e;
    let inner = (0..interior).into_par_iter().map(|k| {
        let fe = triangle_edges(parent, k / 3);
        let j = k % 3;
        [edge_child(fe[j]), edge_child(fe[(j + 2) % 3])]
    });
    let halves = (0..2 * ne)
        .into_par_iter()
        .map(|h| half_edge(parent, h, nv as u32));
    let edges = collected(&[], inner.chain(halves));

    // Edge faces: a middle edge has its corner child and the middle child;
    // each half the corner child of each of its parent edge's faces.
    let ef_offsets = child_edge_face_offsets(parent, interior);
    let edge_faces = Rows::written(ef_offsets, |k, out| match k.checked_sub(interior) {
        None => {
            out.push((4 * (k / 3) + k % 3) as u32);
            out.push((4 * (k / 3) + 3) as u32);
        }
        Some(h) => {
            for &f in parent.edge_faces.row(h / 2) {
                out.push(4 * f + corner_of_half(parent, f, (h / 2) as u32, h % 2) as u32);
            }
        }
    });

    // Vertex edges: each vertex child has its edges' halves; each edge
    // child the two middle edges of each face at it, then its two halves.
    let veo = &parent.vertex_edges.offsets;
    let ve_total = veo[nv];
    let ve_offsets = collected(
        veo,
        (1..ne + 1)
            .into_par_iter()
            .map(|e| ve_total + 2 * efo[e] + 2 * e as u32),
    );
    let vertex_edges = Rows::written(ve_offsets, |r, out| match r.checked_sub(nv) {
        None => for_each_half(parent, r, |e, k| out.push(half(e, r as u32, k))),
        Some(e) => {
            for &f in parent.edge_faces.row(e) {
                let j = place(f, e as u32);
                let k = (j + 1) % 3;
                out.push(3 * f + j.min(k));
                out.push(3 * f + j.max(k));
            }
            out.push((interior + 2 * e) as u32);
            out.push((interior + 2 * e + 1) as u32);
        }
    });

    Level {
        num_vertices: nv + ne,
        faces,
        face_edges,
        edges,
        edge_faces,
        vertex_edges,
        // No Loop mask reads a vertex's faces (see `Level::vertex_faces`).
        vertex_faces: Rows::default(),
        edge_sharpness,
        vertex_sharpness,
        holes,
        fan_ordered: Vec::new(),
    }
}

/// Triangle `f`'s vertices.
fn triangle(level: &Level, f: usize) -> &[u32; 3] {
    level.faces.items[3 * f..3 * f + 3]
        .try_into()
        .expect("a triangle")
}

/// Triangle `f`'s edges.
fn triangle_edges(level: &Level, f: usize) -> &[u32; 3] {
    level.face_edges[3 * f..3 * f + 3]
        .try_into()
        .expect("a triangle")
}

/// The faces and sharpness of one Loop step of `parent`: all that
/// interpolation and output need of a refinement's last level.
pub(crate) fn split_faces(parent: &Level, creasing: Creasing) -> ChildFaces {
    let (nv, nf, ne) = parent.sizes();
    let edge_child = |e: u32| nv as u32 + e;
    let items = flat(nf, |f| {
        let t = triangle(parent, f);
        let fe = triangle_edges(parent, f);
        let [e0, e1, e2] = [edge_child(fe[0]), edge_child(fe[1]), edge_child(fe[2])];
        [t[0], e0, e2, e0, t[1], e1, e2, e1, t[2], e1, e2, e0]
    });
    let faces = Rows {
        offsets: collected(&[], (0..4 * nf + 1).into_par_iter().map(|k| 3 * k as u32)),
        items,
    };
    let mut holes = filled(4 * nf, false);
    if parent.holes.contains(&true) {
        holes
            .par_chunks_mut(4)
            .zip(&parent.holes)
            .with_min_len(1024)
            .for_each(|(out, &h)| out.fill(h));
    }
    // The child of a non-manifold edge is a crease between its two
    // infinitely sharp halves (OpenSubdiv sharpens non-manifold vertices
    // only at the base).
    let (half_sharpness, vertex_sharpness) = child_sharpness(parent, creasing);
    ChildFaces {
        num_vertices: nv + ne,
        faces,
        holes,
        half_sharpness,
        vertex_sharpness,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The derived child level equals the one built from its faces and
    /// edges by the general (searching) constructor, incidence for
    /// incidence, with the parent's sharpness decayed onto it.
    #[test]
    fn derived_topology_matches_the_general_construction() {
        // Triangles with a boundary, a fin (an edge with three faces), two
        // faces along one edge the same way, a hole and semi-sharp creases.
        let offsets = [0, 3, 6, 9, 12, 15, 18, 21];
        let indices = [
            0, 1, 2, 2, 1, 3, 1, 4, 3, 1, 3, 5, 6, 7, 8, 7, 9, 6, 7, 8, 10,
        ];
        let creases = [([0, 1], 2.5), ([1, 2], 0.5), ([1, 4], 10.0)];
        let parent = Level::new(11, &offsets, &indices, &creases, &[(0, 1.5)], &[2]).unwrap();
        parent.split_thrice(split, |child, level, creasing| {
            let mut general = child.rebuilt(level);
            general.vertex_faces = Rows::default();
            assert_eq!(*child, general, "{creasing:?}");
            // Each child triangle's edges run between its vertices.
            for f in 0..child.num_faces() {
                let t = child.face(f);
                for (j, &e) in child.face_edge_row(f).iter().enumerate() {
                    let [a, b] = child.edge(e as usize);
                    let (x, y) = (t[j], t[(j + 1) % 3]);
                    assert!((a, b) == (x, y) || (a, b) == (y, x), "face {f} edge {j}");
                }
            }
        });
    }

    /// The last level's faces and sharpness equal the full split's.
    #[test]
    fn split_faces_matches_split() {
        let offsets = [0, 3, 6, 9, 12];
        let indices = [0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2];
        let level = Level::new(4, &offsets, &indices, &[([0, 1], 1.5)], &[], &[1]).unwrap();
        let full = split(&level, Creasing::Uniform);
        let last = split_faces(&level, Creasing::Uniform);
        assert_eq!(last.faces, full.faces);
        assert_eq!(last.holes, full.holes);
        let inner = level.faces.items.len();
        let (edges, vertices) = last.level_sharpness(inner);
        assert_eq!(edges, full.edge_sharpness);
        assert_eq!(vertices, full.vertex_sharpness);
        assert_eq!(&full.edge_sharpness[inner..], &last.half_sharpness[..]);
        assert!(full.edge_sharpness[inner..].iter().any(|&s| s > 0.0));
        assert_eq!(full.num_vertices(), 4 + 6);
        assert_eq!(full.num_edges(), 2 * 6 + 3 * 4);
        assert_eq!(full.face(3), &[5, 6, 4]);
    }
}
