//! One level of a subdivision hierarchy: polygon faces, their edges, the
//! incidence relations the masks need, and the sharpness tags.
//!
//! Edges are numbered as OpenSubdiv numbers them: walking the faces in
//! order, edge `(v_j, v_{j+1})` of a face is new the first time it is
//! met. Boundary edges (one face) and non-manifold edges (more than two
//! faces, or two faces running along them the same way) are infinitely
//! sharp; so are non-manifold vertices (see [`Level::new`]).
//!
//! A base face may list a vertex more than once (a quad collapsed into a
//! triangle, `4 3 5 5`, as modelling tools make at poles), as OpenSubdiv's
//! `Vtr::Level` allows (docs/opensubdiv-rules.md §9): a step from a vertex
//! to itself is a degenerate edge of its own, made anew at every such
//! step, and a face that would run along one edge twice gets a second
//! edge between the same vertices; both kinds are non-manifold. So within
//! a face the edges are always distinct, and the refined faces never
//! repeat a vertex: only the base level has such faces and degenerate
//! edges, while refined levels may hold several edges between one pair of
//! vertices (the two halves of a degenerate edge).

use std::collections::HashMap;
use std::mem::MaybeUninit;

use rayon::prelude::*;

use crate::{Error, Result};

/// Sharpness at or above which an edge or vertex is infinitely sharp
/// (OpenSubdiv's `SHARPNESS_INFINITE`).
pub const INFINITELY_SHARP: f32 = 10.0;

/// Compressed rows: row `r` is `items[offsets[r]..offsets[r + 1]]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Rows {
    pub(crate) offsets: Vec<u32>,
    pub(crate) items: Vec<u32>,
}

/// Calls `fill(r, row)` for every row of `items`, in parallel over blocks
/// of rows: row `r` is `items[(offsets[r] - offsets[0]) · scale ..
/// (offsets[r + 1] - offsets[0]) · scale]`.
pub(crate) fn par_rows_mut<T: Send>(
    items: &mut [T],
    offsets: &[u32],
    scale: usize,
    fill: impl Fn(usize, &mut [T]) + Sync,
) {
    const BLOCK: usize = 4096;
    let rows = offsets.len() - 1;
    let mut blocks = Vec::with_capacity(rows / BLOCK + 1);
    let mut rest = items;
    let mut start = 0;
    while start < rows {
        let end = (start + BLOCK).min(rows);
        let len = (offsets[end] - offsets[start]) as usize * scale;
        let (head, tail) = std::mem::take(&mut rest).split_at_mut(len);
        blocks.push((start, end, head));
        rest = tail;
        start = end;
    }
    blocks.into_par_iter().for_each(|(start, end, mut block)| {
        for r in start..end {
            let len = (offsets[r + 1] - offsets[r]) as usize * scale;
            let (row, tail) = std::mem::take(&mut block).split_at_mut(len);
            fill(r, row);
            block = tail;
        }
    });
}

/// Appends one row's items in order; [`written_rows`] checks that a row
/// gets exactly its length.
pub(crate) struct RowWriter<'a, T> {
    out: &'a mut [MaybeUninit<T>],
    n: usize,
}

impl<T> RowWriter<'_, T> {
    #[inline(always)]
    pub(crate) fn push(&mut self, x: T) {
        self.out[self.n].write(x);
        self.n += 1;
    }
}

/// Rows laid out as for [`par_rows_mut`] (row r has `(offsets[r + 1] −
/// offsets[r]) · scale` items), each written in parallel by `fill(r,
/// writer)` straight into fresh memory with no zero-fill first: a refined
/// level's incidence arrays are written once, and zeroing them before
/// would cost about as much again.
pub(crate) fn written_rows<T: Copy + Send>(
    offsets: &[u32],
    scale: usize,
    fill: impl Fn(usize, &mut RowWriter<T>) + Sync,
) -> Vec<T> {
    let len = (offsets[offsets.len() - 1] - offsets[0]) as usize * scale;
    let mut v = crate::memory::reserved(len);
    par_rows_mut(
        &mut v.spare_capacity_mut()[..len],
        offsets,
        scale,
        |r, out| {
            let n = out.len();
            let mut w = RowWriter { out, n: 0 };
            fill(r, &mut w);
            assert_eq!(w.n, n, "row {r} written in full");
        },
    );
    // SAFETY: the rows tile the first `len` slots, and every row was
    // written in full (checked above; a panic leaves `v` empty).
    unsafe { v.set_len(len) };
    v
}

impl Rows {
    /// The rows of `offsets`, each written in full by `fill(r, row)` in
    /// parallel (as [`written_rows`]).
    pub(crate) fn written(
        offsets: Vec<u32>,
        fill: impl Fn(usize, &mut RowWriter<u32>) + Sync,
    ) -> Self {
        let items = written_rows(&offsets, 1, fill);
        Rows { offsets, items }
    }

    /// Rows of `n` lists from (row, item) pairs, items in pair order.
    fn from_pairs(n: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone) -> Self {
        let mut offsets = vec![0u32; n + 1];
        for (r, _) in pairs.clone() {
            offsets[r as usize + 1] += 1;
        }
        for r in 0..n {
            offsets[r + 1] += offsets[r];
        }
        let mut next = offsets.clone();
        let mut items = vec![0; offsets[n] as usize];
        for (r, x) in pairs {
            items[next[r as usize] as usize] = x;
            next[r as usize] += 1;
        }
        Rows { offsets, items }
    }

    pub(crate) fn row(&self, r: usize) -> &[u32] {
        &self.items[self.offsets[r] as usize..self.offsets[r + 1] as usize]
    }

    pub(crate) fn len(&self) -> usize {
        self.offsets.len() - 1
    }
}

/// One level: faces, edges, incidences and sharpness.
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    pub(crate) num_vertices: usize,
    pub(crate) faces: Rows,
    /// Edge j of face f (from its vertex j to j + 1), parallel to `faces`.
    pub(crate) face_edges: Vec<u32>,
    pub(crate) edges: Vec<[u32; 2]>,
    pub(crate) edge_faces: Rows,
    pub(crate) vertex_edges: Rows,
    /// Each vertex's faces in index order; no rows at all on Loop's
    /// refined levels, where no mask reads them (a vertex under the smooth
    /// rule is interior and manifold: it has as many faces as edges).
    pub(crate) vertex_faces: Rows,
    pub(crate) edge_sharpness: Vec<f32>,
    pub(crate) vertex_sharpness: Vec<f32>,
    pub(crate) holes: Vec<bool>,
    /// On a base level, per vertex: whether OpenSubdiv orders the vertex's
    /// faces and edges as a fan (it is on no non-manifold edge and
    /// [`Level::orders_fan`] holds). Such a vertex finds itself at its
    /// first place in each of its faces, even in one that lists it twice
    /// (OpenSubdiv's `populateLocalIndices` after the faces are reordered);
    /// the split follows it. Empty on refined levels, whose faces never list
    /// a vertex twice.
    pub(crate) fan_ordered: Vec<bool>,
}

impl Level {
    /// A level from faces (`offsets` into `indices`, at least 3 vertices
    /// each, all below `num_vertices`, repeats allowed as the module
    /// documentation describes) with sharpness tags: edge sharpness for
    /// vertex pairs that must be edges of the mesh (a pair joined by
    /// several edges tags the first, as OpenSubdiv's `findEdge` does),
    /// vertex sharpness, and hole faces. Boundary and non-manifold edges
    /// and non-manifold vertices are made infinitely sharp. A vertex is
    /// non-manifold when it is on a non-manifold edge or its faces do not
    /// form one fan (as OpenSubdiv walks them), except a vertex on exactly
    /// two non-manifold edges with no boundary edge and more faces than
    /// edges (a crease along a fin), which keeps its crease rule.
    pub fn new(
        num_vertices: usize,
        offsets: &[usize],
        indices: &[u32],
        creases: &[([u32; 2], f32)],
        corners: &[(u32, f32)],
        holes: &[u32],
    ) -> Result<Self> {
        if num_vertices >= u32::MAX as usize || indices.len() >= u32::MAX as usize {
            return Err(Error::invalid(
                "a subdivision level is limited to 2^32 - 1 vertices and indices",
            ));
        }
        if offsets.first() != Some(&0) || offsets.last() != Some(&indices.len()) {
            return Err(Error::invalid(
                "face offsets must run from 0 to the number of indices",
            ));
        }
        let nf = offsets.len() - 1;
        for f in 0..nf {
            let face = &indices[offsets[f]..offsets[f + 1]];
            if face.len() < 3 {
                return Err(Error::invalid(format!(
                    "face {f} has {} vertices, fewer than 3",
                    face.len()
                )));
            }
            if let Some(&v) = face.iter().find(|&&v| v as usize >= num_vertices) {
                return Err(Error::invalid(format!(
                    "face {f} uses vertex {v}, but there are {num_vertices}"
                )));
            }
        }
        let faces = Rows {
            offsets: offsets.iter().map(|&o| o as u32).collect(),
            items: indices.to_vec(),
        };
        let mut level = Self::from_faces(num_vertices, faces, vec![false; nf]);
        for &([a, b], s) in creases {
            let e = level.find_edge(a, b).ok_or_else(|| {
                Error::invalid(format!("crease ({a}, {b}) is not an edge of the mesh"))
            })?;
            if s.is_nan() || s < 0.0 {
                return Err(Error::invalid(format!(
                    "crease ({a}, {b}) has sharpness {}",
                    crate::error::Num(s)
                )));
            }
            level.edge_sharpness[e] = level.edge_sharpness[e].max(s.min(INFINITELY_SHARP));
        }
        for &(v, s) in corners {
            if v as usize >= num_vertices || s.is_nan() || s < 0.0 {
                return Err(Error::invalid(format!(
                    "corner {v} with sharpness {}: vertex out of range or sharpness not ≥ 0",
                    crate::error::Num(s)
                )));
            }
            let v = v as usize;
            level.vertex_sharpness[v] = level.vertex_sharpness[v].max(s.min(INFINITELY_SHARP));
        }
        for &f in holes {
            let flag = level
                .holes
                .get_mut(f as usize)
                .ok_or_else(|| Error::invalid(format!("hole {f}: there are {nf} faces")))?;
            *flag = true;
        }
        Ok(level)
    }

    /// The level of `faces` (already validated), edges numbered in the
    /// order faces first use them, incidences derived, boundary and
    /// non-manifold components sharpened.
    ///
    /// Edges are made as OpenSubdiv's `Level::completeTopologyFromFaceVertices`
    /// makes them: a step `(a, b)` of a face reuses the first edge made
    /// between a and b, unless a = b (a degenerate edge, always new) or
    /// that edge's last face is this face (then a new edge between the same
    /// vertices is made, and both are non-manifold); an edge reused by a
    /// third face, or by a second face running along it the same way, is
    /// non-manifold.
    pub(crate) fn from_faces(num_vertices: usize, faces: Rows, holes: Vec<bool>) -> Self {
        // The first edge made between each pair, and each edge's last face.
        let mut first: HashMap<(u32, u32), u32> = HashMap::with_capacity(faces.items.len());
        let mut edges: Vec<[u32; 2]> = Vec::new();
        let mut last_face: Vec<u32> = Vec::new();
        let mut face_count: Vec<u32> = Vec::new();
        let mut marked: Vec<bool> = Vec::new();
        let mut face_edges = Vec::with_capacity(faces.items.len());
        for f in 0..faces.len() {
            let face = faces.row(f);
            for j in 0..face.len() {
                let (a, b) = (face[j], face[(j + 1) % face.len()]);
                let key = (a.min(b), a.max(b));
                let found = (a != b).then(|| first.get(&key)).flatten();
                let e = match found.map(|&e| e as usize) {
                    Some(e) if last_face[e] != f as u32 => {
                        if face_count[e] > 1 || edges[e][0] == a {
                            marked[e] = true;
                        }
                        e
                    }
                    again => {
                        // A new edge: degenerate, the pair's first, or the
                        // pair's second in this face (then both are marked).
                        if let Some(e) = again {
                            marked[e] = true;
                        }
                        first.entry(key).or_insert(edges.len() as u32);
                        edges.push([a, b]);
                        last_face.push(f as u32);
                        face_count.push(0);
                        marked.push(a == b || again.is_some());
                        edges.len() - 1
                    }
                };
                last_face[e] = f as u32;
                face_count[e] += 1;
                face_edges.push(e as u32);
            }
        }
        Self::from_edges(num_vertices, faces, face_edges, edges, holes, &marked)
    }

    /// The level of `faces` whose edges are known: `face_edges[k]` is the
    /// edge from face vertex k to the next (never one edge twice in a
    /// face). `marked[e]` (or nothing, when `marked` is empty): edge e was
    /// found non-manifold while the edges were made (see
    /// [`Level::from_faces`]).
    pub(crate) fn from_edges(
        num_vertices: usize,
        faces: Rows,
        face_edges: Vec<u32>,
        edges: Vec<[u32; 2]>,
        holes: Vec<bool>,
        marked: &[bool],
    ) -> Self {
        let nf = faces.len();
        let edge_faces = Rows::from_pairs(
            edges.len(),
            (0..nf).flat_map(|f| {
                let (s, e) = (faces.offsets[f] as usize, faces.offsets[f + 1] as usize);
                face_edges[s..e].iter().map(move |&e| (e, f as u32))
            }),
        );
        let vertex_edges = Rows::from_pairs(
            num_vertices,
            edges
                .iter()
                .enumerate()
                .flat_map(|(e, &[a, b])| [(a, e as u32), (b, e as u32)]),
        );
        let vertex_faces = Rows::from_pairs(
            num_vertices,
            (0..nf).flat_map(|f| faces.row(f).iter().map(move |&v| (v, f as u32))),
        );
        let mut level = Level {
            num_vertices,
            faces,
            face_edges,
            edges,
            edge_faces,
            vertex_edges,
            vertex_faces,
            edge_sharpness: Vec::new(),
            vertex_sharpness: vec![0.0; num_vertices],
            holes,
            fan_ordered: Vec::new(),
        };
        let non_manifold: Vec<bool> = (0..level.edges.len())
            .map(|e| {
                marked.get(e) == Some(&true)
                    || level.edge_faces.row(e).len() >= 2 && !level.is_manifold_interior_edge(e)
            })
            .collect();
        level.edge_sharpness = (0..level.edges.len())
            .map(
                |e| match non_manifold[e] || level.edge_faces.row(e).len() < 2 {
                    true => INFINITELY_SHARP,
                    false => 0.0,
                },
            )
            .collect();
        let mut fan_ordered = vec![false; num_vertices];
        for (v, ordered) in fan_ordered.iter_mut().enumerate() {
            let (tagged, sharpen) = level.non_manifold_vertex(v, &non_manifold);
            if sharpen {
                level.vertex_sharpness[v] = INFINITELY_SHARP;
            }
            *ordered = !tagged;
        }
        // Only a base level (with marks from its construction) keeps them.
        if !marked.is_empty() {
            level.fan_ordered = fan_ordered;
        }
        level
    }

    /// Whether edge `e` has two faces running along it in opposite
    /// directions.
    pub(crate) fn is_manifold_interior_edge(&self, e: usize) -> bool {
        let faces = self.edge_faces.row(e);
        if faces.len() != 2 {
            return false;
        }
        // The edge's place in a face (unique there) says which way the face
        // runs along it, even where the face repeats a vertex.
        let forward = |f: u32| {
            let f = f as usize;
            let j = self
                .face_edge_row(f)
                .iter()
                .position(|&x| x as usize == e)
                .expect("edge of its face");
            self.faces.row(f)[j] == self.edges[e][0]
        };
        forward(faces[0]) != forward(faces[1])
    }

    /// The first edge made between `a` and `b` (OpenSubdiv's
    /// `Level::findEdge`), if any; `a = b` finds a degenerate edge.
    pub(crate) fn find_edge(&self, a: u32, b: u32) -> Option<usize> {
        if a as usize >= self.num_vertices || b as usize >= self.num_vertices {
            return None;
        }
        self.vertex_edges
            .row(a as usize)
            .iter()
            .map(|&e| e as usize)
            .find(|&e| {
                let [x, y] = self.edges[e];
                (x, y) == (a, b) || (x, y) == (b, a)
            })
    }

    /// Whether vertex `v` is non-manifold, and whether it is made
    /// infinitely sharp (see [`Level::new`]); `non_manifold[e]`: whether
    /// edge e is. A vertex without faces is neither.
    fn non_manifold_vertex(&self, v: usize, non_manifold: &[bool]) -> (bool, bool) {
        let edges = self.vertex_edges.row(v);
        let faces = self.vertex_faces.row(v);
        if faces.is_empty() {
            return (false, false);
        }
        // Counted over the vertex's edge list, where a degenerate edge is
        // listed twice (once per end).
        let tagged = edges.iter().filter(|&&e| non_manifold[e as usize]).count();
        let boundary = edges
            .iter()
            .filter(|&&e| self.edge_faces.row(e as usize).len() < 2)
            .count();
        let fin = tagged == 2 && boundary == 0 && faces.len() > edges.len();
        let non_manifold = tagged > 0 || !self.orders_fan(v);
        (non_manifold, non_manifold && !fin)
    }

    /// Whether the faces and edges around vertex `v` (on no non-manifold
    /// edge) can be ordered as one fan, walked the way OpenSubdiv's
    /// `Level::orderVertexFacesAndEdges` walks them: from the first face
    /// (interior vertex) or from a boundary edge that leaves `v` in its
    /// face (else the last boundary edge), across the edge that enters `v`
    /// in the current face to its other face, until every edge is met; a
    /// vertex listed twice by a face is found at its first place in the
    /// face where the walk starts, and at the place of the edge crossed
    /// elsewhere.
    fn orders_fan(&self, v: usize) -> bool {
        let edges = self.vertex_edges.row(v);
        let faces = self.vertex_faces.row(v);
        let (ne, nf) = (edges.len(), faces.len());
        if nf == 0 || ne < 2 || ne > nf + 1 {
            return false;
        }
        let place_of_vertex = |f: u32| {
            self.faces
                .row(f as usize)
                .iter()
                .position(|&x| x as usize == v)
                .expect("vertex of its face")
        };
        let (mut face, mut place, mut edge) = if ne == nf {
            let f = faces[0];
            let j = place_of_vertex(f);
            (f, j, self.face_edge_row(f as usize)[j])
        } else {
            let mut start = None;
            for &e in edges {
                if let &[f] = self.edge_faces.row(e as usize) {
                    let j = place_of_vertex(f);
                    start = Some((f, j, e));
                    if self.face_edge_row(f as usize)[j] == e {
                        break;
                    }
                }
            }
            match start {
                Some(s) => s,
                None => return false,
            }
        };
        let first = edge;
        let (mut edges_met, mut faces_met) = (1, 1);
        while edges_met < ne {
            let fe = self.face_edge_row(face as usize);
            let next = fe[(place + fe.len() - 1) % fe.len()];
            if next == edge || next == first {
                return false;
            }
            edges_met += 1;
            if faces_met < nf {
                let around = self.edge_faces.row(next as usize);
                match around {
                    [] => return false,
                    &[f] if f == face => return false,
                    _ => {}
                }
                face = around[usize::from(around[0] == face)];
                place = self
                    .face_edge_row(face as usize)
                    .iter()
                    .position(|&x| x == next)
                    .expect("edge of its face");
                faces_met += 1;
            }
            edge = next;
        }
        true
    }

    pub fn num_vertices(&self) -> usize {
        self.num_vertices
    }

    pub fn num_faces(&self) -> usize {
        self.faces.len()
    }

    pub fn num_edges(&self) -> usize {
        self.edges.len()
    }

    /// The numbers of vertices, faces and edges.
    pub(crate) fn sizes(&self) -> (usize, usize, usize) {
        (self.num_vertices(), self.num_faces(), self.num_edges())
    }

    /// Face `f`'s vertices.
    pub fn face(&self, f: usize) -> &[u32] {
        self.faces.row(f)
    }

    /// Face `f`'s edges: edge j runs from its vertex j to j + 1.
    pub(crate) fn face_edge_row(&self, f: usize) -> &[u32] {
        let (s, e) = (
            self.faces.offsets[f] as usize,
            self.faces.offsets[f + 1] as usize,
        );
        &self.face_edges[s..e]
    }

    /// Whether face `f` is a hole: refined for its neighbours but not part
    /// of the surface.
    pub fn is_hole(&self, f: usize) -> bool {
        self.holes[f]
    }

    /// Edge `e`'s vertices, in the direction it was first met.
    pub fn edge(&self, e: usize) -> [u32; 2] {
        self.edges[e]
    }

    pub fn edge_sharpness(&self, e: usize) -> f32 {
        self.edge_sharpness[e]
    }

    pub fn vertex_sharpness(&self, v: usize) -> f32 {
        self.vertex_sharpness[v]
    }

    /// An error naming the first face that lists a vertex more than once,
    /// for an operation (`what`) that does not read such faces.
    pub(crate) fn reject_repeated_vertices(&self, what: &str) -> Result<()> {
        let found = (0..self.num_faces())
            .find_map(|f| crate::surface::repeated_vertex(self.face(f)).map(|v| (f, v)));
        match found {
            Some((f, v)) => Err(Error::invalid(format!(
                "face {f} {:?} repeats vertex {v}: {what} needs faces of distinct vertices",
                self.face(f)
            ))),
            None => Ok(()),
        }
    }

    /// The faces and their offsets with holes left out, for output.
    pub fn surface_faces(&self) -> (Vec<usize>, Vec<u32>) {
        surface_faces(&self.faces, &self.holes)
    }
}

/// `faces` with the `holes` left out: offsets and indices, for output.
pub(crate) fn surface_faces(faces: &Rows, holes: &[bool]) -> (Vec<usize>, Vec<u32>) {
    let mut offsets = vec![0];
    let mut indices = Vec::with_capacity(faces.items.len());
    for f in (0..faces.len()).filter(|&f| !holes[f]) {
        indices.extend_from_slice(faces.row(f));
        offsets.push(indices.len());
    }
    (offsets, indices)
}

/// What the vertex masks of a level read besides the values, gathered once
/// per level so that interpolation reads it in vertex order instead of
/// chasing edges: whether each vertex is smooth (no vertex sharpness, no
/// incident edge of sharpness > 0), and the far end of each incident edge
/// (parallel to `vertex_edges`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct VertexRings {
    /// Whether any edge or vertex of the level has sharpness > 0. A level
    /// without (closed, manifold and past the creases' decay: boundary and
    /// non-manifold edges are infinitely sharp) has two faces at every
    /// edge and only smooth vertices.
    pub sharp: bool,
    pub smooth: Vec<bool>,
    pub far: Vec<u32>,
}

impl VertexRings {
    pub(crate) fn new(level: &Level) -> Self {
        // A level without sharpness (the common case past the creases'
        // decay) is smooth everywhere: no need to chase every vertex's edges.
        let sharp = level.edge_sharpness.par_iter().any(|&s| s > 0.0)
            || level.vertex_sharpness.par_iter().any(|&s| s > 0.0);
        let smooth = if sharp {
            (0..level.num_vertices)
                .into_par_iter()
                .with_min_len(1024)
                .map(|v| {
                    level.vertex_sharpness[v] <= 0.0
                        && level
                            .vertex_edges
                            .row(v)
                            .iter()
                            .all(|&e| level.edge_sharpness[e as usize] <= 0.0)
                })
                .collect()
        } else {
            crate::memory::filled(level.num_vertices, true)
        };
        let mut far = crate::memory::filled(level.vertex_edges.items.len(), 0u32);
        par_rows_mut(&mut far, &level.vertex_edges.offsets, 1, |v, out| {
            for (x, &e) in out.iter_mut().zip(level.vertex_edges.row(v)) {
                let [a, b] = level.edges[e as usize];
                *x = if a as usize == v { b } else { a };
            }
        });
        VertexRings { sharp, smooth, far }
    }
}

#[cfg(test)]
use super::crease::Creasing;

#[cfg(test)]
impl Level {
    /// This child level rebuilt from its faces and edges by the general
    /// (searching) constructor, with its edge sharpness and `parent`'s
    /// decayed vertex sharpness put back: what a level derived by a split
    /// must equal, incidence for incidence.
    pub(crate) fn rebuilt(&self, parent: &Level) -> Level {
        let mut general = Level::from_edges(
            self.num_vertices,
            self.faces.clone(),
            self.face_edges.clone(),
            self.edges.clone(),
            self.holes.clone(),
            &[],
        );
        for (s, &c) in general.edge_sharpness.iter_mut().zip(&self.edge_sharpness) {
            *s = s.max(c);
        }
        // Only the base sharpens non-manifold vertices: a vertex child has its
        // parent's sharpness decayed, a new vertex 0.
        general.vertex_sharpness.fill(0.0);
        for (s, &p) in general
            .vertex_sharpness
            .iter_mut()
            .zip(&parent.vertex_sharpness)
        {
            *s = super::crease::decay(p);
        }
        general
    }

    /// Splits this level three times by `split` under each creasing rule,
    /// calling `check(child, parent, creasing)` at every step.
    pub(crate) fn split_thrice(
        &self,
        split: impl Fn(&Level, Creasing) -> Level,
        mut check: impl FnMut(&Level, &Level, Creasing),
    ) {
        for creasing in [Creasing::Uniform, Creasing::Chaikin] {
            let mut level = self.clone();
            for _ in 0..3 {
                let child = split(&level, creasing);
                check(&child, &level, creasing);
                level = child;
            }
        }
    }
}
