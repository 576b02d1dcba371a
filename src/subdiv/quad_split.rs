//! The topology of one Catmull–Clark step, derived from the parent's
//! incidences in parallel, without hashing or searching the mesh (as
//! OpenSubdiv's Vtr refinement does).
//!
//! Child vertices: the children of the parent's vertices first (same
//! numbers), then one per face, then one per edge. Face `f` of n vertices
//! gives n child quads in a row; child j holds corner j's vertex child, the
//! children of edges j and j − 1 and the face point, with a quad parent's
//! child rotated so the corner sits at position j (as OpenSubdiv keeps
//! each quad's parameterisation). Child edges: each face's interior edges
//! (face point to the children of its edges), then both halves of each
//! edge (towards its first, then its second vertex).
//!
//! A base face may list a vertex twice, and then an edge may join a vertex
//! to itself (see `topology`): a vertex's place in a face is then told by
//! its occurrence (the k-th time the face is listed at the vertex, its
//! k-th place there), and a degenerate edge's first half goes with the
//! face corner it leaves, its second with the corner it enters, as in
//! OpenSubdiv's `Vtr::QuadRefinement`.

use rayon::prelude::*;

use super::crease::{child_edge_sharpness, decay, Creasing};
use super::topology::{par_rows_mut, written_rows, Level, RowWriter, Rows};
use crate::memory::{collected, filled};

/// The child level of one Catmull–Clark step of `parent`.
pub(crate) fn split(parent: &Level, creasing: Creasing) -> Level {
    let (nv, nf, ne) = parent.sizes();
    let corners = parent.faces.items.len();
    let fo = &parent.faces.offsets;
    let efo = &parent.edge_faces.offsets;
    let face_child = |f: usize| (nv + f) as u32;
    let edge_child = |e: u32| (nv + nf) as u32 + e;
    // The child of edge `e` next to its end `v`; `degenerate` (0 or 1):
    // which half, should the edge join `v` to itself.
    let half = |e: u32, v: u32, degenerate: usize| {
        (corners + 2 * e as usize + half_towards(parent, e, v, degenerate)) as u32
    };
    // The two child faces of `f` on either side of its edge `e`.
    let beside = |f: u32, e: u32| {
        let fe = parent.face_edge_row(f as usize);
        let j = fe.iter().position(|&x| x == e).expect("edge of face");
        let (a, b) = (
            fo[f as usize] + j as u32,
            fo[f as usize] + ((j + 1) % fe.len()) as u32,
        );
        [a.min(b), a.max(b)]
    };

    let face_edges = written_rows(fo, 4, |f, out| {
        let face = parent.face(f);
        let fe = parent.face_edge_row(f);
        let n = face.len();
        let first = fo[f] as usize;
        for j in 0..n {
            let prev = (j + n - 1) % n;
            // Corner j leaves by edge j and enters by edge j − 1.
            let quad = [
                half(fe[j], face[j], 0),
                (first + j) as u32,
                (first + prev) as u32,
                half(fe[prev], face[j], 1),
            ];
            push_child_quad(out, quad, j, n);
        }
    });
    let child = split_faces(parent, creasing);
    let (edge_sharpness, vertex_sharpness) = child.level_sharpness(corners);
    let ChildFaces { faces, holes, .. } = child;

    // Edges: interior ones by face, then halves by edge.
    let mut edges = filled(corners + 2 * ne, [0u32; 2]);
    let (interior, halves) = edges.split_at_mut(corners);
    par_rows_mut(interior, fo, 1, |f, out| {
        for (x, &e) in out.iter_mut().zip(parent.face_edge_row(f)) {
            *x = [face_child(f), edge_child(e)];
        }
    });
    halves
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(h, x)| *x = half_edge(parent, h, edge_child(0)));

    // Edge faces: two per interior edge, then each half has its parent
    // edge's face count.
    let ef_offsets = child_edge_face_offsets(parent, corners);
    let mut ef = filled(ef_offsets[corners + 2 * ne] as usize, 0u32);
    let (ef_interior, ef_halves) = ef.split_at_mut(2 * corners);
    par_rows_mut(ef_interior, fo, 2, |f, out| {
        for (pair, &e) in out.chunks_exact_mut(2).zip(parent.face_edge_row(f)) {
            pair.copy_from_slice(&beside(f as u32, e));
        }
    });
    par_rows_mut(ef_halves, &ef_offsets[corners..], 1, |h, out| {
        let e = h / 2;
        for (x, &f) in out.iter_mut().zip(parent.edge_faces.row(e)) {
            *x = fo[f as usize] + corner_of_half(parent, f, e as u32, h % 2) as u32;
        }
    });
    let edge_faces = Rows {
        offsets: ef_offsets,
        items: ef,
    };

    // Vertex faces: each vertex child has its parent's faces' corners, each
    // face child its face's children, each edge child two per face.
    let vfo = &parent.vertex_faces.offsets;
    let vf_total = vfo[nv];
    let vf_offsets = section_offsets(
        vfo,
        fo.par_iter().map(|&o| vf_total + o),
        efo.par_iter().map(|&o| vf_total + corners as u32 + 2 * o),
    );
    let vertex_faces = child_rows(
        parent,
        vf_offsets,
        |v, out| for_each_corner(parent, v, |f, j| out.push(fo[f as usize] + j as u32)),
        |e, out| {
            for &f in parent.edge_faces.row(e) {
                let [a, b] = beside(f, e as u32);
                out.push(a);
                out.push(b);
            }
        },
    );

    // Vertex edges: each vertex child has its edges' halves, each face
    // child its face's interior edges, each edge child one interior edge
    // per face and its two halves.
    let veo = &parent.vertex_edges.offsets;
    let ve_total = veo[nv];
    let ve_offsets = section_offsets(
        veo,
        fo.par_iter().map(|&o| ve_total + o),
        (0..ne + 1)
            .into_par_iter()
            .map(|e| ve_total + corners as u32 + efo[e] + 2 * e as u32),
    );
    let vertex_edges = child_rows(
        parent,
        ve_offsets,
        |v, out| for_each_half(parent, v, |e, k| out.push(half(e, v as u32, k))),
        |e, out| {
            for &f in parent.edge_faces.row(e) {
                let fe = parent.face_edge_row(f as usize);
                let j = fe.iter().position(|&y| y == e as u32).expect("edge");
                out.push(fo[f as usize] + j as u32);
            }
            out.push((corners + 2 * e) as u32);
            out.push((corners + 2 * e + 1) as u32);
        },
    );

    Level {
        num_vertices: nv + nf + ne,
        faces,
        face_edges,
        edges,
        edge_faces,
        vertex_edges,
        vertex_faces,
        edge_sharpness,
        vertex_sharpness,
        holes,
        fan_ordered: Vec::new(),
    }
}

/// Which half of edge `e` (0: towards its first vertex, 1: its second)
/// lies next to its end `v`; for an edge from `v` to itself, half
/// `degenerate`.
#[inline(always)]
pub(crate) fn half_towards(parent: &Level, e: u32, v: u32, degenerate: usize) -> usize {
    let [a, b] = parent.edges[e as usize];
    match a == b {
        true => degenerate,
        false => usize::from(a != v),
    }
}

/// The place in face `f` of the corner that half `i` of its edge `e`
/// reaches: the corner the edge leaves or the one it enters, whichever
/// holds the half's end vertex (for a degenerate edge, the corner it
/// leaves for its first half and the one it enters for its second).
pub(crate) fn corner_of_half(parent: &Level, f: u32, e: u32, i: usize) -> usize {
    let fe = parent.face_edge_row(f as usize);
    let j = fe.iter().position(|&x| x == e).expect("edge of its face");
    let [a, b] = parent.edges[e as usize];
    let step = match a == b {
        true => i,
        false => usize::from(parent.face(f as usize)[j] != [a, b][i]),
    };
    (j + step) % fe.len()
}

/// Calls `visit(f, j)` for each face `f` at vertex `v`, in its row's order,
/// with the vertex's place j in the face, as OpenSubdiv's local indices
/// give it: a face listed k times at `v` (consecutively, as rows are
/// built) gives its k places in order, unless OpenSubdiv ordered the
/// vertex's faces as a fan (see `Level::fan_ordered`), which parts the
/// listings so that each finds the first place.
#[inline(always)]
pub(crate) fn for_each_corner(parent: &Level, v: usize, mut visit: impl FnMut(u32, usize)) {
    let mut last: Option<(u32, usize)> = None;
    let first_only = || parent.fan_ordered.get(v) == Some(&true);
    let place = |face: &[u32], from: usize| {
        face[from..]
            .iter()
            .position(|&x| x as usize == v)
            .map(|j| from + j)
    };
    for &f in parent.vertex_faces.row(v) {
        let face = parent.face(f as usize);
        let again = match last {
            Some((g, j)) if g == f && !first_only() => place(face, j + 1),
            _ => None,
        };
        let j = again
            .or_else(|| place(face, 0))
            .expect("vertex of its face");
        visit(f, j);
        last = Some((f, j));
    }
}

/// Calls `visit(e, k)` for each edge `e` at vertex `v`, in its row's order,
/// with k = 1 for the second listing of an edge from `v` to itself (which
/// its row lists twice, consecutively) and 0 otherwise.
#[inline(always)]
pub(crate) fn for_each_half(parent: &Level, v: usize, mut visit: impl FnMut(u32, usize)) {
    let mut last = None;
    for &e in parent.vertex_edges.row(v) {
        visit(e, usize::from(last == Some(e)));
        last = Some(e);
    }
}

/// The faces (with their hole flags) and the sharpness of the child level:
/// all that interpolation and output need of a refinement's last level.
/// Only the sharpness that can be non-zero is kept: the child edges inside
/// the parent's faces are smooth, and so are the new (face and edge)
/// vertices, since only the base sharpens non-manifold vertices.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ChildFaces {
    pub num_vertices: usize,
    pub faces: Rows,
    pub holes: Vec<bool>,
    /// Of the halves of each parent edge: towards its first, then its
    /// second vertex.
    pub half_sharpness: Vec<f32>,
    /// Of the vertex children (the parent's vertices).
    pub vertex_sharpness: Vec<f32>,
}

impl ChildFaces {
    /// The sharpness of every child edge (`inner` smooth interior edges,
    /// then the halves) and of every child vertex, as a [`Level`] holds it.
    pub(crate) fn level_sharpness(&self, inner: usize) -> (Vec<f32>, Vec<f32>) {
        let padded = |head: usize, body: &[f32], len: usize| {
            let mut v = filled(len, 0.0f32);
            v[head..head + body.len()].copy_from_slice(body);
            v
        };
        (
            padded(
                inner,
                &self.half_sharpness,
                inner + self.half_sharpness.len(),
            ),
            padded(0, &self.vertex_sharpness, self.num_vertices),
        )
    }
}

/// The sharpness of the halves of each edge of `parent` (towards its first,
/// then its second vertex) and of its vertices' children: decayed, and
/// for Chaikin creasing averaged over the vertex's semi-sharp edges.
pub(crate) fn child_sharpness(parent: &Level, creasing: Creasing) -> (Vec<f32>, Vec<f32>) {
    let sharp = parent.edge_sharpness.par_iter().any(|&s| s > 0.0);
    let mut halves = filled(2 * parent.num_edges(), 0.0f32);
    if sharp {
        halves
            .par_chunks_mut(2)
            .enumerate()
            .with_min_len(1024)
            .for_each(|(e, out)| {
                if parent.edge_sharpness[e] > 0.0 {
                    let [a, b] = parent.edges[e];
                    out.copy_from_slice(&[
                        child_edge_sharpness(parent, creasing, e as u32, a),
                        child_edge_sharpness(parent, creasing, e as u32, b),
                    ]);
                }
            });
    }
    let vertices = collected(&[], parent.vertex_sharpness.par_iter().map(|&s| decay(s)));
    (halves, vertices)
}

/// Pushes `quad`, the child of corner `j` of an `n`-sided face; the
/// children of a quad start at their vertex (4 − j) mod 4, as OpenSubdiv
/// orders them.
fn push_child_quad(out: &mut RowWriter<u32>, quad: [u32; 4], j: usize, n: usize) {
    let turn = if n == 4 { 4 - j } else { 0 };
    for p in 0..4 {
        out.push(quad[(p + turn) % 4]);
    }
}

/// The faces and sharpness of one Catmull–Clark step of `parent`.
pub(crate) fn split_faces(parent: &Level, creasing: Creasing) -> ChildFaces {
    let (nv, nf, ne) = parent.sizes();
    let corners = parent.faces.items.len();
    let fo = &parent.faces.offsets;
    let face_child = |f: usize| (nv + f) as u32;
    let edge_child = |e: u32| (nv + nf) as u32 + e;

    // One quad per parent corner.
    let items = written_rows(fo, 4, |f, out| {
        let face = parent.face(f);
        let fe = parent.face_edge_row(f);
        let n = face.len();
        for j in 0..n {
            let quad = [
                face[j],
                edge_child(fe[j]),
                face_child(f),
                edge_child(fe[(j + n - 1) % n]),
            ];
            push_child_quad(out, quad, j, n);
        }
    });
    let faces = Rows {
        offsets: collected(&[], (0..corners + 1).into_par_iter().map(|k| 4 * k as u32)),
        items,
    };
    let mut holes = filled(corners, false);
    if parent.holes.contains(&true) {
        par_rows_mut(&mut holes, fo, 1, |f, out| out.fill(parent.holes[f]));
    }
    // The child of a non-manifold edge is a crease between its two
    // infinitely sharp halves (OpenSubdiv sharpens non-manifold vertices
    // only at the base).
    let (half_sharpness, vertex_sharpness) = child_sharpness(parent, creasing);
    ChildFaces {
        num_vertices: nv + nf + ne,
        faces,
        holes,
        half_sharpness,
        vertex_sharpness,
    }
}

/// The edge-face offsets of a child level whose first `inner` edges (those
/// inside the parent's faces) have two faces each and whose other edges
/// are the two halves of each parent edge, each with that edge's faces.
pub(crate) fn child_edge_face_offsets(parent: &Level, inner: usize) -> Vec<u32> {
    let efo = &parent.edge_faces.offsets;
    let half_base = 2 * inner as u32;
    let halves = (0..2 * parent.num_edges()).into_par_iter().map(|h| {
        let (e, i) = (h / 2, h % 2);
        let n = efo[e + 1] - efo[e];
        half_base + 2 * efo[e] + n * (i as u32 + 1)
    });
    collected(
        &[],
        (0..inner + 1)
            .into_par_iter()
            .map(|k| 2 * k as u32)
            .chain(halves),
    )
}

/// Half `h` of the parent's edges (edge h / 2's half towards its end h %
/// 2, as the child edges number them): from the edge's child vertex
/// (`first_edge_child` + the edge's index) to that end.
pub(crate) fn half_edge(parent: &Level, h: usize, first_edge_child: u32) -> [u32; 2] {
    let e = h / 2;
    [first_edge_child + e as u32, parent.edges[e][h % 2]]
}

/// The offsets of the child rows of a split: the vertex children's rows
/// (the parent's `vertex` offsets), then the face children's, then the
/// edge children's, each already shifted; the first offset of each later
/// section equals the end of the one before and is dropped.
fn section_offsets(
    vertex: &[u32],
    face: impl IndexedParallelIterator<Item = u32>,
    edge: impl IndexedParallelIterator<Item = u32>,
) -> Vec<u32> {
    collected(vertex, face.skip(1).chain(edge.skip(1)))
}

/// Child rows of a split laid out by [`section_offsets`]: `vertex(v, out)`
/// writes vertex child v's row and `edge(e, out)` edge child e's; a face
/// child's row is its face's corners, which number both the face's child
/// quads and its interior child edges.
fn child_rows(
    parent: &Level,
    offsets: Vec<u32>,
    vertex: impl Fn(usize, &mut RowWriter<u32>) + Sync,
    edge: impl Fn(usize, &mut RowWriter<u32>) + Sync,
) -> Rows {
    let (nv, nf, _) = parent.sizes();
    let fo = &parent.faces.offsets;
    Rows::written(offsets, |r, out| {
        if r < nv {
            vertex(r, out);
        } else if r < nv + nf {
            let f = r - nv;
            (fo[f]..fo[f + 1]).for_each(|c| out.push(c));
        } else {
            edge(r - nv - nf, out);
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdiv::INFINITELY_SHARP;

    /// The derived child level equals the one built from its faces and
    /// edges by the general (searching) constructor, incidence for
    /// incidence, with the parent's sharpness decayed onto it.
    #[test]
    fn derived_topology_matches_the_general_construction() {
        // A quad, a triangle and a pentagon with a boundary, a fin (an edge
        // with three faces), two faces along one edge the same way, and
        // semi-sharp creases.
        let offsets = [0, 4, 7, 12, 15, 18, 21];
        let indices = [
            0, 1, 2, 3, 1, 4, 2, 4, 5, 6, 7, 2, 1, 2, 8, 9, 10, 11, 10, 12, 11,
        ];
        let creases = [([0, 1], 2.5), ([1, 2], 0.5), ([4, 5], 10.0)];
        let parent = Level::new(13, &offsets, &indices, &creases, &[(3, 1.5)], &[2]).unwrap();
        parent.split_thrice(split, |child, level, creasing| {
            assert_eq!(*child, child.rebuilt(level), "{creasing:?}");
        });
    }

    /// Chaikin's child sharpness, worked by hand: edges of sharpness 2 and 4
    /// meet at a vertex (¾·2 + ¼·4 − 1 = 1.5 and ¾·4 + ¼·2 − 1 = 2.5); an
    /// infinitely sharp neighbour takes no part in the average.
    #[test]
    fn chaikin_child_sharpness_by_hand() {
        // A 2 × 2 grid of quads around vertex 4.
        let offsets = [0, 4, 8, 12, 16];
        let indices = [0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 7, 6, 4, 5, 8, 7];
        let creases = [([3, 4], 2.0), ([4, 5], 4.0), ([1, 4], 10.0)];
        let level = Level::new(9, &offsets, &indices, &creases, &[], &[]).unwrap();
        let edge = |a: u32, b: u32| {
            (0..level.num_edges())
                .find(|&e| {
                    let [x, y] = level.edge(e);
                    [x.min(y), x.max(y)] == [a.min(b), a.max(b)]
                })
                .unwrap() as u32
        };
        let at = |e, v| child_edge_sharpness(&level, Creasing::Chaikin, e, v);
        assert_eq!(at(edge(3, 4), 4), 1.5);
        assert_eq!(at(edge(4, 5), 4), 2.5);
        // At boundary vertex 3 the crease is the only semi-sharp edge.
        assert_eq!(at(edge(3, 4), 3), 1.0);
        assert_eq!(at(edge(1, 4), 4), INFINITELY_SHARP);
        assert_eq!(
            child_edge_sharpness(&level, Creasing::Uniform, edge(4, 5), 4),
            3.0
        );
    }
}
