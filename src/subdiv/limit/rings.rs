//! Vertex–face and vertex–edge incidence of a level and the ordered ring
//! of edges and faces around a vertex, as OpenSubdiv orders them.

use super::*;

/// Vertex–face (face, position of the vertex in it) and vertex–edge
/// incidence of one level, from its faces and edges.
pub(super) struct Incidence {
    pub(super) face_offsets: Vec<usize>,
    pub(super) faces: Vec<(u32, u32)>,
    pub(super) edge_offsets: Vec<usize>,
    pub(super) edges: Vec<u32>,
}

impl Incidence {
    pub(super) fn new(level: &Level) -> Self {
        let nv = level.num_vertices();
        let mut face_offsets = vec![0usize; nv + 1];
        for f in 0..level.num_faces() {
            for &v in level.face(f) {
                face_offsets[v as usize + 1] += 1;
            }
        }
        let mut edge_offsets = vec![0usize; nv + 1];
        for e in 0..level.num_edges() {
            for v in level.edge(e) {
                edge_offsets[v as usize + 1] += 1;
            }
        }
        for v in 0..nv {
            face_offsets[v + 1] += face_offsets[v];
            edge_offsets[v + 1] += edge_offsets[v];
        }
        let mut next = face_offsets.clone();
        let mut faces = vec![(0, 0); face_offsets[nv]];
        for f in 0..level.num_faces() {
            for (j, &v) in level.face(f).iter().enumerate() {
                faces[next[v as usize]] = (f as u32, j as u32);
                next[v as usize] += 1;
            }
        }
        let mut next = edge_offsets.clone();
        let mut edges = vec![0; edge_offsets[nv]];
        for e in 0..level.num_edges() {
            for v in level.edge(e) {
                edges[next[v as usize]] = e as u32;
                next[v as usize] += 1;
            }
        }
        Incidence {
            face_offsets,
            faces,
            edge_offsets,
            edges,
        }
    }

    /// The faces around `v` in face order, with `v`'s position in each.
    pub(super) fn faces(&self, v: u32) -> &[(u32, u32)] {
        &self.faces[self.face_offsets[v as usize]..self.face_offsets[v as usize + 1]]
    }

    pub(super) fn edges(&self, v: u32) -> &[u32] {
        &self.edges[self.edge_offsets[v as usize]..self.edge_offsets[v as usize + 1]]
    }

    pub(super) fn edge_between(&self, level: &Level, a: u32, b: u32) -> Option<usize> {
        self.edges(a)
            .iter()
            .map(|&e| e as usize)
            .find(|&e| level.edge(e) == [a, b] || level.edge(e) == [b, a])
    }

    pub(super) fn sharpness_between(&self, level: &Level, a: u32, b: u32) -> f32 {
        self.edge_between(level, a, b)
            .map_or(INFINITELY_SHARP, |e| level.edge_sharpness(e))
    }

    /// The sharpness of `v`'s sharp (sharpness > 0) edges, in edge order.
    pub(super) fn sharp_edges(&self, level: &Level, v: u32) -> Vec<f32> {
        self.edges(v)
            .iter()
            .map(|&e| level.edge_sharpness(e as usize))
            .filter(|&x| x > 0.0)
            .collect()
    }
}

/// A vertex's neighbourhood in OpenSubdiv's order: faces (face, position
/// of the vertex) counter-clockwise, face i between edges i and i + 1, and
/// the far end and sharpness of each incident edge.
pub(super) struct Ring {
    pub(super) faces: Vec<(u32, u32)>,
    pub(super) edges: Vec<(u32, f32)>,
    /// Faces and edges form one closed fan (so the ring may be rotated).
    pub(super) interior: bool,
    /// Faces and edges form one fan (open or closed); otherwise they are
    /// in level order.
    pub(super) fan: bool,
}

/// The ring of `v`; an interior vertex starts at face `first` when given.
/// A vertex whose faces do not form one fan (non-manifold: a corner, or a
/// crease between the halves of a non-manifold edge) keeps faces and edges
/// in level order; [`LimitStencils::build`] replaces them with OpenSubdiv's.
pub(super) fn ring(level: &Level, inc: &Incidence, v: u32, first: Option<u32>) -> Ring {
    let fs = inc.faces(v);
    let neighbour = |&(f, j): &(u32, u32), step: usize| {
        let face = level.face(f as usize);
        face[(j as usize + step) % face.len()]
    };
    let next: Vec<u32> = fs.iter().map(|x| neighbour(x, 1)).collect();
    let prev: Vec<u32> = fs
        .iter()
        .map(|x| neighbour(x, level.face(x.0 as usize).len() - 1))
        .collect();
    let ne = inc.edges(v).len();
    let sharp = |w: u32| inc.sharpness_between(level, v, w);
    let ordered = || -> Option<Ring> {
        let n = fs.len();
        if n == 0 {
            return None;
        }
        let starts: Vec<usize> = (0..n).filter(|&i| !prev.contains(&next[i])).collect();
        let interior = match (starts.len(), ne) {
            (0, e) if e == n => true,
            (1, e) if e == n + 1 => false,
            _ => return None,
        };
        let start = if interior {
            first
                .and_then(|f| fs.iter().position(|x| x.0 == f))
                .unwrap_or(0)
        } else {
            starts[0]
        };
        let mut order = vec![start];
        while order.len() < n {
            let cur = *order.last().expect("start");
            let j = (0..n).find(|&j| next[j] == prev[cur])?;
            if order.contains(&j) {
                return None;
            }
            order.push(j);
        }
        let last = *order.last().expect("start");
        if interior && next[start] != prev[last] {
            return None;
        }
        let mut edges: Vec<(u32, f32)> = order.iter().map(|&i| (next[i], sharp(next[i]))).collect();
        if !interior {
            edges.push((prev[last], sharp(prev[last])));
        }
        Some(Ring {
            faces: order.iter().map(|&i| fs[i]).collect(),
            edges,
            interior,
            fan: true,
        })
    };
    ordered().unwrap_or_else(|| Ring {
        faces: fs.to_vec(),
        edges: inc
            .edges(v)
            .iter()
            .map(|&e| {
                let [a, b] = level.edge(e as usize);
                (if a == v { b } else { a }, level.edge_sharpness(e as usize))
            })
            .collect(),
        interior: false,
        fan: false,
    })
}
