//! Limit evaluation: limit positions and tangents at the vertices of any
//! level (OpenSubdiv's `PrimvarRefinerReal<double>::Limit`, Catmark and
//! Loop masks), and exact evaluation of the Catmull–Clark limit surface
//! with first derivatives at any ptex (face, u, v).
//!
//! Vertex masks act on a vertex, the far ends of its incident edges and
//! (Catmark) the vertex opposite it in each incident face, with edges and
//! faces ordered counter-clockwise as OpenSubdiv orders them (face i lies
//! between edges i and i + 1; a boundary vertex starts at its leading
//! boundary edge; an interior vertex starts where OpenSubdiv's refinement
//! puts its first face; a non-manifold vertex keeps the order in which
//! that refinement lists its edges and faces). The rule of a vertex is
//! that of its level: semi-sharp edges and vertices count as sharp, as in
//! OpenSubdiv.
//!
//! The evaluator descends from the base face through local one-level
//! refinements of the one-ring of the face holding the point until that
//! face is a regular B-spline patch (interior, or next to infinitely sharp
//! edges and boundaries through mirrored phantom points); at exactly an
//! irregular vertex it applies the limit masks. See `docs/subdiv-limit.md`.

use std::collections::HashMap;

use rayon::prelude::*;

use super::{
    Boundary, CatmarkOptions, Creasing, Level, LoopOptions, LoopWeights, Refiner, Tags,
    TriangleRule, INFINITELY_SHARP,
};

mod loop_patch;
use crate::{Error, Result};

/// Vertex–face (face, position of the vertex in it) and vertex–edge
/// incidence of one level, from its faces and edges.
struct Incidence {
    face_offsets: Vec<usize>,
    faces: Vec<(u32, u32)>,
    edge_offsets: Vec<usize>,
    edges: Vec<u32>,
}

impl Incidence {
    fn new(level: &Level) -> Self {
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
    fn faces(&self, v: u32) -> &[(u32, u32)] {
        &self.faces[self.face_offsets[v as usize]..self.face_offsets[v as usize + 1]]
    }

    fn edges(&self, v: u32) -> &[u32] {
        &self.edges[self.edge_offsets[v as usize]..self.edge_offsets[v as usize + 1]]
    }

    fn edge_between(&self, level: &Level, a: u32, b: u32) -> Option<usize> {
        self.edges(a)
            .iter()
            .map(|&e| e as usize)
            .find(|&e| level.edge(e) == [a, b] || level.edge(e) == [b, a])
    }

    fn sharpness_between(&self, level: &Level, a: u32, b: u32) -> f32 {
        self.edge_between(level, a, b)
            .map_or(INFINITELY_SHARP, |e| level.edge_sharpness(e))
    }
}

/// A vertex's neighbourhood in OpenSubdiv's order: faces (face, position
/// of the vertex) counter-clockwise, face i between edges i and i + 1, and
/// the far end and sharpness of each incident edge.
struct Ring {
    faces: Vec<(u32, u32)>,
    edges: Vec<(u32, f32)>,
    /// Faces and edges form one closed fan (so the ring may be rotated).
    interior: bool,
    /// Faces and edges form one fan (open or closed); otherwise they are
    /// in level order.
    fan: bool,
}

/// The ring of `v`; an interior vertex starts at face `first` when given.
/// A vertex whose faces do not form one fan (non-manifold: a corner, or a
/// crease between the halves of a non-manifold edge) keeps faces and edges
/// in level order; [`LimitStencils::build`] replaces them with OpenSubdiv's.
fn ring(level: &Level, inc: &Incidence, v: u32, first: Option<u32>) -> Ring {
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

/// A vertex rule (OpenSubdiv's `Sdc::Crease::Rule`, dart folded into
/// smooth); a crease carries its first and last sharp edge in ring order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rule {
    Smooth,
    Crease(usize, usize),
    Corner,
}

fn rule_of(vertex_sharpness: f32, ring: &Ring) -> Rule {
    let sharp: Vec<usize> = (0..ring.edges.len())
        .filter(|&i| ring.edges[i].1 > 0.0)
        .collect();
    match (vertex_sharpness > 0.0, sharp.len()) {
        (true, _) => Rule::Corner,
        (false, 0 | 1) => Rule::Smooth,
        (false, 2) => Rule::Crease(sharp[0], sharp[1]),
        _ => Rule::Corner,
    }
}

/// Position, first-tangent and second-tangent weights of one vertex
/// (`[pos, t1, t2]`) on the vertex, each edge's far end and (Catmark)
/// each face's opposite vertex.
struct Masks {
    v: [f64; 3],
    e: Vec<[f64; 3]>,
    f: Vec<[f64; 3]>,
}

impl Masks {
    fn zero(ne: usize, nf: usize) -> Self {
        Masks {
            v: [0.0; 3],
            e: vec![[0.0; 3]; ne],
            f: vec![[0.0; 3]; nf],
        }
    }

    fn corner(&mut self, scale: f64) {
        self.v = [1.0, -scale, -scale];
        if self.e.len() >= 2 {
            self.e[0][1] = scale;
            self.e[1][2] = scale;
        }
    }
}

/// OpenSubdiv's Catmark limit masks (Sdc/catmarkScheme.h).
fn catmark_masks(ring: &Ring, rule: Rule) -> Masks {
    let (ne, nf) = (ring.edges.len(), ring.faces.len());
    let mut m = Masks::zero(ne, nf);
    match rule {
        Rule::Smooth if nf > 2 => {
            let n = nf as f64;
            if nf == 4 {
                m.v[0] = 4.0 / 9.0;
                m.e.iter_mut().for_each(|w| w[0] = 1.0 / 9.0);
                m.f.iter_mut().for_each(|w| w[0] = 1.0 / 36.0);
            } else {
                let fw = 1.0 / (n * (n + 5.0));
                m.v[0] = 1.0 - n * (4.0 * fw + fw);
                m.e.iter_mut().for_each(|w| w[0] = 4.0 * fw);
                m.f.iter_mut().for_each(|w| w[0] = fw);
            }
            let (et, ft): (Vec<f64>, Vec<f64>) = if nf == 4 {
                (vec![4.0, 0.0, -4.0, 0.0], vec![1.0, -1.0, -1.0, 1.0])
            } else {
                let theta = 2.0 * std::f64::consts::PI / n;
                let lambda = 5.0 / 16.0
                    + (theta.cos() + (theta * 0.5).cos() * (2.0 * (9.0 + theta.cos())).sqrt())
                        / 16.0;
                let fs = 1.0 / (4.0 * lambda - 1.0);
                (0..nf)
                    .map(|i| {
                        let (c0, c1) = ((i as f64 * theta).cos(), ((i + 1) as f64 * theta).cos());
                        (4.0 * c0, fs * (c0 + c1))
                    })
                    .unzip()
            };
            for i in 0..nf {
                m.e[i][1] = et[i];
                m.f[i][1] = ft[i];
                m.e[i][2] = et[(i + nf - 1) % nf];
                m.f[i][2] = ft[(i + nf - 1) % nf];
            }
        }
        Rule::Smooth | Rule::Corner => m.corner(1.0),
        Rule::Crease(c0, c1) => {
            m.v[0] = 2.0 / 3.0;
            m.e[c0][0] = 1.0 / 6.0;
            m.e[c1][0] = 1.0 / 6.0;
            m.e[c0][1] = 0.5;
            m.e[c1][1] = -0.5;
            match c1 - c0 - 1 {
                0 => {
                    m.v[2] = -6.0;
                    m.e[c0][2] = 3.0;
                    m.e[c1][2] = 3.0;
                }
                1 => {
                    m.v[2] = -4.0 / 6.0;
                    m.e[c0][2] = -1.0 / 6.0;
                    m.e[c0 + 1][2] = 4.0 / 6.0;
                    m.e[c1][2] = -1.0 / 6.0;
                    m.f[c0][2] = 1.0 / 6.0;
                    m.f[c0 + 1][2] = 1.0 / 6.0;
                }
                interior => {
                    // Biermann et al., as OpenSubdiv scales it.
                    let k = (interior + 1) as f64;
                    let theta = std::f64::consts::PI / k;
                    let (c, s) = (theta.cos(), theta.sin());
                    let d = 1.0 / (k * (3.0 + c));
                    let r = (c + 1.0) / s;
                    m.v[2] = 4.0 * r * (c - 1.0) * d;
                    m.e[c0][2] = -r * (1.0 + 2.0 * c) * d;
                    m.e[c1][2] = -r * (1.0 + 2.0 * c) * d;
                    m.f[c0][2] = s * d;
                    for i in 1..=interior {
                        let (si, si1) = ((i as f64 * theta).sin(), ((i + 1) as f64 * theta).sin());
                        m.e[c0 + i][2] = 4.0 * si * d;
                        m.f[c0 + i][2] = (si + si1) * d;
                    }
                }
            }
        }
    }
    m
}

/// OpenSubdiv's Loop limit masks (Sdc/loopScheme.h); no face weights.
fn loop_masks(ring: &Ring, rule: Rule, weights: LoopWeights) -> Masks {
    let ne = ring.edges.len();
    let mut m = Masks::zero(ne, 0);
    const ROOT3: f64 = 1.732_050_807_568_877_2;
    match rule {
        Rule::Smooth => {
            let nf = ring.faces.len();
            let n = nf as f64;
            if nf == 6 {
                m.v[0] = 0.5;
                let t1 = [1.0, 0.5, -0.5, -1.0, -0.5, 0.5];
                let h = ROOT3 * 0.5;
                let t2 = [0.0, h, h, 0.0, -h, -h];
                for i in 0..6 {
                    m.e[i] = [1.0 / 12.0, t1[i], t2[i]];
                }
            } else {
                let inv = 1.0 / n;
                let gamma = match weights {
                    LoopWeights::Loop => {
                        let beta = 0.25 * (std::f64::consts::PI * 2.0 * inv).cos() + 0.375;
                        (0.625 - beta * beta) * inv
                    }
                    LoopWeights::Warren => weights.smooth(nf).0,
                };
                let e = 1.0 / (n + 3.0 / (8.0 * gamma));
                m.v[0] = 1.0 - e * n;
                let alpha = 2.0 * std::f64::consts::PI / n;
                for (i, w) in m.e.iter_mut().enumerate().take(nf) {
                    let a = alpha * i as f64;
                    *w = [e, a.cos(), a.sin()];
                }
            }
        }
        Rule::Corner => m.corner(3.0),
        Rule::Crease(c0, c1) => {
            m.v[0] = 4.0 / 6.0;
            m.e[c0][0] = 1.0 / 6.0;
            m.e[c1][0] = 1.0 / 6.0;
            m.e[c0][1] = 1.5;
            m.e[c1][1] = -1.5;
            match c1 - c0 - 1 {
                0 => {
                    m.v[2] = -6.0;
                    m.e[c0][2] = 3.0;
                    m.e[c1][2] = 3.0;
                }
                1 => {
                    m.v[2] = -3.0;
                    m.e[c0 + 1][2] = 3.0;
                }
                2 => {
                    m.v[2] = -ROOT3;
                    m.e[c0][2] = -ROOT3 * 0.5;
                    m.e[c1][2] = -ROOT3 * 0.5;
                    m.e[c0 + 1][2] = ROOT3;
                    m.e[c0 + 2][2] = ROOT3;
                }
                interior => {
                    let theta = std::f64::consts::PI / (interior + 1) as f64;
                    let cw = -3.0 * theta.sin();
                    m.e[c0][2] = cw;
                    m.e[c1][2] = cw;
                    let coeff = -3.0 * 2.0 * (theta.cos() - 1.0);
                    for i in 1..=interior {
                        m.e[c0 + i][2] = coeff * (i as f64 * theta).sin();
                    }
                }
            }
        }
    }
    m
}

/// Per-vertex limit stencils of one level: for vertex v, vertex indices of
/// that level with `[position, tangent1, tangent2]` weights, applied in
/// stored order (face-opposite vertices, edge ends, the vertex itself, as
/// OpenSubdiv accumulates them).
#[derive(Debug, Clone, PartialEq)]
pub struct LimitStencils {
    offsets: Vec<usize>,
    indices: Vec<u32>,
    weights: Vec<[f64; 3]>,
}

/// Limit values at the vertices of a level, `components` per vertex:
/// positions and the two tangents as OpenSubdiv's `Limit` scales them.
#[derive(Debug, Clone, PartialEq)]
pub struct Limit {
    pub components: usize,
    pub positions: Vec<f64>,
    pub tangents1: Vec<f64>,
    pub tangents2: Vec<f64>,
}

/// The edges and faces of a vertex whose faces do not form one fan, in
/// OpenSubdiv's order (which it keeps as the refinement lists them).
struct Unordered {
    edges: Vec<u32>,
    /// `None`: faces in level order, for masks without face weights.
    faces: Option<Vec<u32>>,
}

impl LimitStencils {
    /// `first`: the face each interior vertex's ring starts at;
    /// `sharpness`: each vertex's sharpness; `unordered`: the edges and
    /// faces, in OpenSubdiv's order, of a vertex whose faces do not form
    /// one fan (`None`: level order); `catmark`: Catmark masks, else Loop
    /// masks.
    fn build(
        level: &Level,
        first: &[u32],
        sharpness: impl Fn(u32) -> f32 + Sync,
        unordered: impl Fn(u32) -> Option<Unordered> + Sync,
        catmark: bool,
    ) -> Self {
        let inc = Incidence::new(level);
        let rows: Vec<(Vec<u32>, Vec<[f64; 3]>)> = (0..level.num_vertices() as u32)
            .into_par_iter()
            .map(|v| {
                let mut r = ring(level, &inc, v, first.get(v as usize).copied());
                if let Some(u) = (!r.fan).then(|| unordered(v)).flatten() {
                    r.edges = u
                        .edges
                        .iter()
                        .map(|&e| {
                            let [a, b] = level.edge(e as usize);
                            (if a == v { b } else { a }, level.edge_sharpness(e as usize))
                        })
                        .collect();
                    if let Some(faces) = u.faces {
                        r.faces = faces.iter().map(|&f| (f, corner_of(level, f, v))).collect();
                    }
                }
                if r.edges.is_empty() {
                    return (vec![v], vec![[1.0, 0.0, 0.0]]);
                }
                let rule = rule_of(sharpness(v), &r);
                let m = if catmark {
                    catmark_masks(&r, rule)
                } else {
                    loop_masks(&r, rule, LoopWeights::Loop)
                };
                let mut idx = Vec::with_capacity(1 + m.e.len() + m.f.len());
                let mut w = Vec::with_capacity(idx.capacity());
                for (&(f, j), &fw) in r.faces.iter().zip(&m.f) {
                    let face = level.face(f as usize);
                    idx.push(face[(j as usize + 2) % face.len()]);
                    w.push(fw);
                }
                for (&(e, _), &ew) in r.edges.iter().zip(&m.e) {
                    idx.push(e);
                    w.push(ew);
                }
                idx.push(v);
                w.push(m.v);
                (idx, w)
            })
            .collect();
        let mut offsets = Vec::with_capacity(rows.len() + 1);
        offsets.push(0);
        let (mut indices, mut weights) = (Vec::new(), Vec::new());
        for (i, w) in rows {
            indices.extend(i);
            weights.extend(w);
            offsets.push(indices.len());
        }
        LimitStencils {
            offsets,
            indices,
            weights,
        }
    }

    /// The number of vertices (stencils).
    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Vertex `v`'s stencil: source vertices and their
    /// `[position, tangent1, tangent2]` weights.
    pub fn stencil(&self, v: usize) -> (&[u32], &[[f64; 3]]) {
        let r = self.offsets[v]..self.offsets[v + 1];
        (&self.indices[r.clone()], &self.weights[r])
    }

    /// Limit positions and tangents of an attribute with `components`
    /// values per vertex of the stencils' level, in parallel.
    pub fn apply(&self, values: &[f64], components: usize) -> Result<Limit> {
        if components == 0 || values.len() != components * self.len() {
            return Err(Error::invalid(format!(
                "{} values for {} vertices of {components} components",
                values.len(),
                self.len()
            )));
        }
        let n = values.len();
        let (mut p, mut t1, mut t2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        p.par_chunks_mut(components)
            .zip(t1.par_chunks_mut(components))
            .zip(t2.par_chunks_mut(components))
            .enumerate()
            .for_each(|(v, ((p, t1), t2))| {
                let (idx, w) = self.stencil(v);
                for (&i, w) in idx.iter().zip(w) {
                    let src = &values[i as usize * components..][..components];
                    for c in 0..components {
                        p[c] += w[0] * src[c];
                        t1[c] += w[1] * src[c];
                        t2[c] += w[2] * src[c];
                    }
                }
            });
        Ok(Limit {
            components,
            positions: p,
            tangents1: t1,
            tangents2: t2,
        })
    }
}

/// For every vertex of level `l`, the face OpenSubdiv's refinement lists
/// first around it (used to start the rings of interior vertices): at the
/// base the lowest-numbered face; a vertex's child starts at its first
/// face's child at that corner, a face's child at the face's child 0, an
/// edge's child at child j + 1 of the edge's first face (j: the edge's
/// place in it). An edge's first face is, at the base, the lowest-numbered
/// face using it; for an edge's half, the child of the edge's first face at
/// that half's end; for an edge inside face f from its point to edge j's
/// point, f's child j.
fn first_faces(refiner: &Refiner, l: usize) -> Vec<u32> {
    let base = refiner.level(0);
    let mut vertex_first = vec![u32::MAX; base.num_vertices()];
    for f in (0..base.num_faces()).rev() {
        for &v in base.face(f) {
            vertex_first[v as usize] = f as u32;
        }
    }
    let inc = Incidence::new(base);
    let mut edge_first = vec![u32::MAX; base.num_edges()];
    for f in (0..base.num_faces()).rev() {
        let face = base.face(f);
        for j in 0..face.len() {
            if let Some(e) = inc.edge_between(base, face[j], face[(j + 1) % face.len()]) {
                edge_first[e] = f as u32;
            }
        }
    }
    for k in 1..=l {
        let (parent, child) = (refiner.level(k - 1), refiner.level(k));
        let (nv, nf) = (parent.num_vertices(), parent.num_faces());
        let mut child_offset = Vec::with_capacity(nf + 1);
        child_offset.push(0u32);
        for f in 0..nf {
            child_offset.push(child_offset[f] + parent.face(f).len() as u32);
        }
        let corner = |f: u32, v: u32| {
            parent
                .face(f as usize)
                .iter()
                .position(|&x| x == v)
                .expect("vertex in face") as u32
        };
        // Place j of edge e in face f: f[j] → f[j + 1] runs along e.
        let edge_place = |f: u32, e: usize| {
            let face = parent.face(f as usize);
            let [a, b] = parent.edge(e);
            (0..face.len())
                .find(|&j| {
                    let (x, y) = (face[j], face[(j + 1) % face.len()]);
                    (x, y) == (a, b) || (x, y) == (b, a)
                })
                .expect("edge in face") as u32
        };
        let mut vf = vec![u32::MAX; child.num_vertices()];
        for v in 0..nv {
            let f = vertex_first[v];
            if f != u32::MAX {
                vf[v] = child_offset[f as usize] + corner(f, v as u32);
            }
        }
        vf[nv..nv + nf].copy_from_slice(&child_offset[..nf]);
        for (e, &f) in edge_first.iter().enumerate() {
            if f != u32::MAX {
                let n = parent.face(f as usize).len() as u32;
                vf[nv + nf + e] = child_offset[f as usize] + (edge_place(f, e) + 1) % n;
            }
        }
        let mut ef = vec![u32::MAX; child.num_edges()];
        for (c, first) in ef.iter_mut().enumerate() {
            let [a, b] = child.edge(c);
            let (x, y) = if a as usize >= nv + nf {
                (a, b)
            } else {
                (b, a)
            };
            let e = x as usize - nv - nf;
            let f = edge_first[e];
            if f == u32::MAX {
                continue;
            }
            *first = if (y as usize) < nv {
                child_offset[f as usize] + corner(f, y)
            } else {
                let g = y - nv as u32;
                child_offset[g as usize] + edge_place(g, e)
            };
        }
        vertex_first = vf;
        edge_first = ef;
    }
    vertex_first
}

/// Catmull–Clark limit stencils for the vertices of level `l` of a
/// refiner, as OpenSubdiv's `PrimvarRefinerReal<double>::Limit` computes
/// them at that level (semi-sharp features count as sharp), except where
/// OpenSubdiv 3.5 overruns its mask buffer: a crease vertex with more faces
/// than the level's max valence gets the intended first tangent here.
pub fn limit_stencils_catmark(refiner: &Refiner, l: usize) -> Result<LimitStencils> {
    refiner.level(0).reject_repeated_vertices("the limit")?;
    if refiner.is_loop() {
        return Err(Error::invalid(
            "Catmull-Clark limit of a Loop refiner: use limit_stencils_loop",
        ));
    }
    if l > refiner.max_level() {
        return Err(Error::invalid(format!(
            "level {l}: refined to {} levels",
            refiner.max_level()
        )));
    }
    let first = first_faces(refiner, l);
    let level = refiner.level(l);
    Ok(LimitStencils::build(
        level,
        &first,
        |v| level.vertex_sharpness(v as usize),
        |v| Some(catmark_unordered(refiner, l, v)),
        true,
    ))
}

/// Vertex `w`'s edges and faces at level `l` of a Catmull–Clark refiner in
/// the order of `Vtr::QuadRefinement`, for a vertex whose faces do not
/// form one fan (OpenSubdiv orders only fans, and at the base only):
/// - at the base, edges and faces in index order;
/// - a vertex's child takes the halves of its parent's edges at it and
///   the children of its parent's faces at it, in the parent's order;
/// - a face's child takes the face's inner edges from that of its last
///   edge on, and the face's children in order;
/// - an edge's child takes the half towards the next corner of the edge's
///   first face, that face's inner edge to it, the other half, then the
///   inner edges of the other faces; and, for each face of the edge, the
///   face's child at the edge's second corner in it, then at its first.
///
/// An edge's faces are listed as OpenSubdiv lists them for every edge
/// with non-manifold children: at the base and for the halves of edges,
/// in index order.
fn catmark_unordered(refiner: &Refiner, l: usize, w: u32) -> Unordered {
    if l == 0 {
        let base = refiner.level(0);
        let mut edges = base.vertex_edges.row(w as usize).to_vec();
        let mut faces = base.vertex_faces.row(w as usize).to_vec();
        edges.sort_unstable();
        faces.sort_unstable();
        return Unordered {
            edges,
            faces: Some(faces),
        };
    }
    let parent = refiner.level(l - 1);
    let (nv, nf) = (parent.num_vertices() as u32, parent.num_faces() as u32);
    let fo = &parent.faces.offsets;
    let inner = parent.faces.items.len() as u32;
    let half = |e: u32, v: u32| inner + 2 * e + u32::from(parent.edge(e as usize)[0] != v);
    if w < nv {
        let p = catmark_unordered(refiner, l - 1, w);
        return Unordered {
            edges: p.edges.into_iter().map(|e| half(e, w)).collect(),
            faces: p.faces.map(|faces| {
                faces
                    .into_iter()
                    .map(|f| fo[f as usize] + corner_of(parent, f, w))
                    .collect()
            }),
        };
    }
    if w < nv + nf {
        let (a, b) = (fo[(w - nv) as usize], fo[(w - nv) as usize + 1]);
        return Unordered {
            edges: std::iter::once(b - 1).chain(a..b - 1).collect(),
            faces: Some((a..b).collect()),
        };
    }
    let e = w - nv - nf;
    let faces = parent.edge_faces.row(e as usize);
    let mut edges = Vec::with_capacity(faces.len() + 2);
    let mut children = Vec::with_capacity(2 * faces.len());
    for (i, &f) in faces.iter().enumerate() {
        let (face, j) = (parent.face(f as usize), place_of(parent, f, e));
        let next = (j + 1) % face.len() as u32;
        if i == 0 {
            edges.push(half(e, face[next as usize]));
        }
        edges.push(fo[f as usize] + j);
        if i == 0 {
            edges.push(half(e, face[j as usize]));
        }
        children.extend([fo[f as usize] + next, fo[f as usize] + j]);
    }
    Unordered {
        edges,
        faces: Some(children),
    }
}

/// Catmull–Clark limit positions and tangents of an attribute given at the
/// vertices of level `l` (`values`: `components` per vertex, e.g. from
/// [`Refiner::interpolate`]).
pub fn limit_catmark(
    refiner: &Refiner,
    l: usize,
    values: &[f64],
    components: usize,
) -> Result<Limit> {
    limit_stencils_catmark(refiner, l)?.apply(values, components)
}

/// Loop limit stencils for the vertices of a triangle level (as OpenSubdiv
/// computes them at level 0: rings start at each interior vertex's
/// lowest-numbered face, a non-manifold vertex keeps its edges in level
/// order). Under [`Boundary::EdgeAndCorner`] a vertex with one face and
/// two edges is a corner. Errors: a face that is not a triangle.
pub fn limit_stencils_loop(level: &Level, boundary: Boundary) -> Result<LimitStencils> {
    loop_stencils(
        level,
        boundary,
        &[],
        |v| level.vertex_sharpness(v as usize),
        |_| None,
    )
}

/// Loop limit stencils for the vertices of level `l` of a Loop refiner,
/// exactly as OpenSubdiv's `PrimvarRefinerReal<double>::Limit` computes
/// them at that level: rings and tangent pairs start where
/// `Vtr::TriRefinement` orders each vertex's faces and edges.
pub fn limit_stencils_loop_refined(refiner: &Refiner, l: usize) -> Result<LimitStencils> {
    refiner.level(0).reject_repeated_vertices("the limit")?;
    if !refiner.is_loop() {
        return Err(Error::invalid(
            "Loop limit of a Catmull-Clark refiner: use limit_stencils_catmark",
        ));
    }
    if l > refiner.max_level() {
        return Err(Error::invalid(format!(
            "level {l}: refined to {} levels",
            refiner.max_level()
        )));
    }
    let first = loop_first_faces(refiner, l);
    let level = refiner.level(l);
    loop_stencils(
        level,
        refiner.boundary(),
        &first,
        |v| level.vertex_sharpness(v as usize),
        |v| {
            Some(Unordered {
                edges: loop_unordered_edges(refiner, l, v),
                faces: None,
            })
        },
    )
}

/// Loop stencils of `level` with rings starting at `first` (interior
/// vertices), vertex sharpness `sharpness` (made infinite at
/// [`Boundary::EdgeAndCorner`] corners) and the `unordered` edge orders of
/// vertices whose faces do not form one fan.
fn loop_stencils(
    level: &Level,
    boundary: Boundary,
    first: &[u32],
    sharpness: impl Fn(u32) -> f32 + Sync,
    unordered: impl Fn(u32) -> Option<Unordered> + Sync,
) -> Result<LimitStencils> {
    level.reject_repeated_vertices("the limit")?;
    if let Some(f) = (0..level.num_faces()).find(|&f| level.face(f).len() != 3) {
        return Err(Error::invalid(format!(
            "Loop limit: face {f} has {} vertices, not 3",
            level.face(f).len()
        )));
    }
    let inc = Incidence::new(level);
    let sharpness = |v: u32| {
        let corner = boundary == Boundary::EdgeAndCorner
            && inc.faces(v).len() == 1
            && inc.edges(v).len() == 2;
        if corner {
            INFINITELY_SHARP
        } else {
            sharpness(v)
        }
    };
    Ok(LimitStencils::build(
        level, first, sharpness, unordered, false,
    ))
}

/// Loop limit positions and tangents of an attribute on a triangle level.
pub fn limit_loop(
    level: &Level,
    boundary: Boundary,
    values: &[f64],
    components: usize,
) -> Result<Limit> {
    limit_stencils_loop(level, boundary)?.apply(values, components)
}

/// Loop limit positions and tangents of an attribute given at the vertices
/// of level `l` of a Loop refiner (`values`: `components` per vertex, e.g.
/// from [`Refiner::interpolate`]).
pub fn limit_loop_refined(
    refiner: &Refiner,
    l: usize,
    values: &[f64],
    components: usize,
) -> Result<Limit> {
    limit_stencils_loop_refined(refiner, l)?.apply(values, components)
}

/// The place of `v` in face `f`.
fn corner_of(level: &Level, f: u32, v: u32) -> u32 {
    level
        .face(f as usize)
        .iter()
        .position(|&x| x == v)
        .expect("vertex of face") as u32
}

/// The place of edge `e` in face `f` (edge j runs from corner j to
/// j + 1).
fn place_of(level: &Level, f: u32, e: u32) -> u32 {
    level
        .face_edge_row(f as usize)
        .iter()
        .position(|&x| x == e)
        .expect("edge of face") as u32
}

/// For every vertex of level `l` of a Loop refiner, the face
/// `Vtr::TriRefinement` lists first around it (where the rings of interior
/// vertices start): at the base its lowest-numbered face; a vertex's child
/// starts at its first face's child at that corner; an edge's child at
/// child j + 1 of the edge's lowest-numbered face (j: the edge's place in
/// it). OpenSubdiv lists each edge's faces in index order at every level,
/// as the children of a face are numbered together and in parent order.
fn loop_first_faces(refiner: &Refiner, l: usize) -> Vec<u32> {
    let base = refiner.level(0);
    let mut first: Vec<u32> = (0..base.num_vertices())
        .into_par_iter()
        .map(|v| {
            let faces = base.vertex_faces.row(v);
            faces.iter().copied().min().unwrap_or(u32::MAX)
        })
        .collect();
    for k in 1..=l {
        let parent = refiner.level(k - 1);
        let mut next = Vec::with_capacity(parent.num_vertices() + parent.num_edges());
        next.par_extend(first.par_iter().enumerate().map(|(v, &f)| match f {
            u32::MAX => f,
            f => 4 * f + corner_of(parent, f, v as u32),
        }));
        next.par_extend((0..parent.num_edges() as u32).into_par_iter().map(|e| {
            let faces = parent.edge_faces.row(e as usize);
            match faces.iter().copied().min() {
                Some(f) => 4 * f + (place_of(parent, f, e) + 1) % 3,
                None => u32::MAX,
            }
        }));
        first = next;
    }
    first
}

/// Vertex `w`'s edges at level `l` of a Loop refiner in OpenSubdiv's order,
/// for a vertex whose faces do not form one fan (OpenSubdiv orders only
/// fans, and at the base only): at the base in edge order; a vertex's child
/// takes the halves of its parent's edges at it, in the parent's order; an
/// edge's child takes, for each face of the edge in index order, the
/// face's two middle edges at it (the one towards the face's next corner
/// first), the first face's pair between the edge's halves (the half
/// towards that next corner first).
fn loop_unordered_edges(refiner: &Refiner, l: usize, w: u32) -> Vec<u32> {
    if l == 0 {
        let mut edges = refiner.level(0).vertex_edges.row(w as usize).to_vec();
        edges.sort_unstable();
        return edges;
    }
    let parent = refiner.level(l - 1);
    let nv = parent.num_vertices() as u32;
    let inner = 3 * parent.num_faces() as u32;
    let half = |e: u32, v: u32| inner + 2 * e + u32::from(parent.edge(e as usize)[0] != v);
    if w < nv {
        let edges = loop_unordered_edges(refiner, l - 1, w);
        return edges.into_iter().map(|e| half(e, w)).collect();
    }
    let e = w - nv;
    let mut faces = parent.edge_faces.row(e as usize).to_vec();
    faces.sort_unstable();
    let mut edges = Vec::with_capacity(2 * faces.len() + 2);
    for (i, &f) in faces.iter().enumerate() {
        let j = place_of(parent, f, e);
        let (t, lead) = (parent.face(f as usize), (j + 1) % 3);
        if i == 0 {
            edges.push(half(e, t[lead as usize]));
        }
        edges.extend([3 * f + lead, 3 * f + j]);
        if i == 0 {
            edges.push(half(e, t[j as usize]));
        }
    }
    edges
}

/// Levels the evaluator descends at most: below 2⁻⁶⁰ of a ptex face from
/// an irregular vertex the vertex's limit is used.
const MAX_DEPTH: usize = 60;

/// Limit-surface value of an attribute and its derivatives along the ptex
/// face's u and v.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitSample {
    pub value: Vec<f64>,
    pub du: Vec<f64>,
    pub dv: Vec<f64>,
}

/// The subdivision scheme of a [`LimitEvaluator`] and its options (the
/// crease method is shared).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum EvalScheme {
    Catmark(TriangleRule),
    Loop(LoopWeights),
}

/// Exact evaluation of the Catmull–Clark or Loop limit surface of an
/// attribute at ptex coordinates (see the module documentation and
/// `docs/subdiv-limit.md`). Ptex faces are numbered as OpenSubdiv's
/// `Far::PtexIndices` numbers them: base faces in order.
///
/// Catmull–Clark: one ptex face per quad ((0, 0) at its vertex 0, u
/// towards vertex 1, v towards vertex 3), n per n-gon (sub-face j at
/// corner j: (0, 0) at vertex j, u towards the midpoint of edge j, v
/// towards that of edge j − 1, (1, 1) at the centre). As in OpenSubdiv's
/// patch evaluation, derivatives on an n-gon's sub-faces are taken as if
/// the sub-face were a quadrant of a unit domain: twice the derivatives
/// along its ptex (u, v).
///
/// Loop: one ptex face per triangle, u, v ≥ 0, u + v ≤ 1, with (0, 0) at
/// vertex 0, (1, 0) at vertex 1 and (0, 1) at vertex 2.
#[derive(Debug)]
pub struct LimitEvaluator {
    base: Refiner,
    incidence: Incidence,
    scheme: EvalScheme,
    creasing: Creasing,
    values: Vec<f64>,
    components: usize,
    ptex_offsets: Vec<u32>,
}

impl std::fmt::Debug for Incidence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Incidence({} vertices)", self.face_offsets.len() - 1)
    }
}

/// Checks an attribute of `components` finite values per vertex.
fn check_values(num_vertices: usize, values: &[f64], components: usize) -> Result<()> {
    if components == 0 || values.len() != components * num_vertices {
        return Err(Error::invalid(format!(
            "{} values for {num_vertices} vertices of {components} components",
            values.len()
        )));
    }
    if let Some(i) = values.iter().position(|x| !x.is_finite()) {
        return Err(Error::invalid(format!(
            "value {i} (vertex {}) is not finite",
            i / components
        )));
    }
    Ok(())
}

/// Where the descent is: `None` on the base mesh, else a local refiner
/// whose level 1 holds the current face, with its values and incidences.
type Local = Option<(Refiner, Vec<f64>, Incidence)>;

impl LimitEvaluator {
    /// A Catmull–Clark evaluator for the mesh (as for [`Refiner::catmark`])
    /// and an attribute of `components` finite values per base vertex.
    pub fn new(
        num_vertices: usize,
        offsets: &[usize],
        indices: &[u32],
        tags: &Tags,
        options: &CatmarkOptions,
        values: &[f64],
        components: usize,
    ) -> Result<Self> {
        check_values(num_vertices, values, components)?;
        let base = Refiner::catmark(num_vertices, offsets, indices, tags, options, 0)?;
        Self::build(
            base,
            EvalScheme::Catmark(options.triangles),
            options.creasing,
            values,
            components,
        )
    }

    /// A Loop evaluator for the triangle mesh (as for [`Refiner::loop_`])
    /// and an attribute of `components` finite values per base vertex.
    pub fn loop_(
        num_vertices: usize,
        offsets: &[usize],
        indices: &[u32],
        tags: &Tags,
        options: &LoopOptions,
        values: &[f64],
        components: usize,
    ) -> Result<Self> {
        check_values(num_vertices, values, components)?;
        let base = Refiner::loop_(num_vertices, offsets, indices, tags, options, 0)?;
        Self::build(
            base,
            EvalScheme::Loop(options.weights),
            options.creasing,
            values,
            components,
        )
    }

    fn build(
        base: Refiner,
        scheme: EvalScheme,
        creasing: Creasing,
        values: &[f64],
        components: usize,
    ) -> Result<Self> {
        let level = base.level(0);
        level.reject_repeated_vertices("limit evaluation")?;
        let mut ptex_offsets = Vec::with_capacity(level.num_faces() + 1);
        ptex_offsets.push(0u32);
        for f in 0..level.num_faces() {
            let n = level.face(f).len();
            let per_face = match scheme {
                EvalScheme::Catmark(_) if n != 4 => n as u64,
                _ => 1,
            };
            let last = ptex_offsets[f] as u64 + per_face;
            if last >= u64::from(u32::MAX) {
                return Err(Error::invalid("more than 2^32 - 1 ptex faces"));
            }
            ptex_offsets.push(last as u32);
        }
        Ok(LimitEvaluator {
            incidence: Incidence::new(level),
            base,
            scheme,
            creasing,
            values: values.to_vec(),
            components,
            ptex_offsets,
        })
    }

    pub fn components(&self) -> usize {
        self.components
    }

    /// Whether this evaluator evaluates Loop's limit surface (else
    /// Catmull–Clark's).
    pub fn is_loop(&self) -> bool {
        matches!(self.scheme, EvalScheme::Loop(_))
    }

    /// The number of ptex faces.
    pub fn num_ptex_faces(&self) -> usize {
        *self.ptex_offsets.last().expect("offsets") as usize
    }

    /// The first ptex face of base face `f` (a quad or a Loop triangle has
    /// one, a Catmull–Clark n-gon n).
    pub fn ptex_face(&self, f: usize) -> Result<usize> {
        if f + 1 >= self.ptex_offsets.len() {
            return Err(Error::invalid(format!(
                "face {f}: there are {} faces",
                self.ptex_offsets.len() - 1
            )));
        }
        Ok(self.ptex_offsets[f] as usize)
    }

    fn check(&self, ptex: usize, u: f64, v: f64) -> Result<(usize, usize)> {
        if ptex >= self.num_ptex_faces() {
            return Err(Error::invalid(format!(
                "ptex face {ptex}: there are {}",
                self.num_ptex_faces()
            )));
        }
        if !(0.0..=1.0).contains(&u) || !(0.0..=1.0).contains(&v) {
            return Err(Error::invalid(format!(
                "(u, v) = ({u}, {v}) is not in [0, 1]²"
            )));
        }
        if self.is_loop() && u + v > 1.0 {
            return Err(Error::invalid(format!(
                "(u, v) = ({u}, {v}): u + v > 1 on a Loop triangle"
            )));
        }
        let f = self.ptex_offsets.partition_point(|&o| o as usize <= ptex) - 1;
        if self.base.level(0).is_hole(f) {
            return Err(Error::invalid(format!(
                "ptex face {ptex} lies in hole face {f}"
            )));
        }
        Ok((f, ptex - self.ptex_offsets[f] as usize))
    }

    /// The limit value and its u and v derivatives at ptex face `ptex`,
    /// (u, v) ∈ [0, 1]² (Loop: also u + v ≤ 1). Errors: ptex face out of
    /// range or in a hole, (u, v) outside the domain or NaN.
    pub fn evaluate(&self, ptex: usize, u: f64, v: f64) -> Result<LimitSample> {
        let c = self.components;
        let mut out = vec![0.0; 3 * c];
        self.evaluate_into(ptex, u, v, &mut out)?;
        Ok(LimitSample {
            value: out[..c].to_vec(),
            du: out[c..2 * c].to_vec(),
            dv: out[2 * c..].to_vec(),
        })
    }

    /// Many points at once, in parallel: `ptex[i]` with `uv[i]`; values
    /// and derivatives `components` per point, in point order. Every point
    /// is checked before any is evaluated.
    pub fn evaluate_many(&self, ptex: &[u32], uv: &[[f64; 2]]) -> Result<LimitSamples> {
        if ptex.len() != uv.len() {
            return Err(Error::invalid(format!(
                "{} ptex faces for {} (u, v) pairs",
                ptex.len(),
                uv.len()
            )));
        }
        for (&p, &[u, v]) in ptex.iter().zip(uv) {
            self.check(p as usize, u, v)?;
        }
        let c = self.components;
        let mut out = vec![0.0; 3 * c * ptex.len()];
        out.par_chunks_mut(3 * c)
            .zip(ptex.par_iter().zip(uv))
            .try_for_each(|(o, (&p, &[u, v]))| self.evaluate_into(p as usize, u, v, o))?;
        let mut s = LimitSamples {
            values: Vec::with_capacity(c * ptex.len()),
            du: Vec::with_capacity(c * ptex.len()),
            dv: Vec::with_capacity(c * ptex.len()),
        };
        for o in out.chunks_exact(3 * c) {
            s.values.extend_from_slice(&o[..c]);
            s.du.extend_from_slice(&o[c..2 * c]);
            s.dv.extend_from_slice(&o[2 * c..]);
        }
        Ok(s)
    }

    /// Writes value, du, dv (`components` each) to `out`.
    fn evaluate_into(&self, ptex: usize, u: f64, v: f64, out: &mut [f64]) -> Result<()> {
        let (f, sub) = self.check(ptex, u, v)?;
        let base = self.base.level(0);
        let base_inc = &self.incidence;
        // `scale` turns derivatives along the current face's (s, t) into
        // derivatives along the ptex (u, v); its sign records Loop's
        // rotated middle children.
        let (mut s, mut t, mut scale) = (u, v, 1.0);
        let mut local: Local = None;
        let mut face = f;
        if matches!(self.scheme, EvalScheme::Catmark(_)) && base.face(f).len() != 4 {
            let (r, vals, lf) = self.one_ring(base, base_inc, &self.values, f)?;
            face = self.child_offset(r.level(0), lf) + sub;
            // OpenSubdiv scales an n-gon sub-face's derivatives as a
            // quadrant of its base face (twice the ptex-coordinate ones).
            scale = 2.0;
            let inc = Incidence::new(r.level(1));
            local = Some((r, vals, inc));
        }
        let c = self.components;
        let mut depth = 0;
        loop {
            let (level, vals, inc) = match &local {
                None => (base, &self.values[..], base_inc),
                Some((r, vals, inc)) => (r.level(1), &vals[..], inc),
            };
            match self.scheme {
                EvalScheme::Catmark(_) => {
                    if let Some(grid) = regular_patch(level, inc, face) {
                        bspline(&grid, vals, c, s, t, scale, out);
                        return Ok(());
                    }
                }
                EvalScheme::Loop(_) => {
                    if let Some(patch) = loop_patch::regular(level, inc, face) {
                        loop_patch::box_spline(&patch, vals, c, s, t, scale, out);
                        return Ok(());
                    }
                }
            }
            let corner = self.corner_at(s, t);
            if depth >= MAX_DEPTH {
                let k = self.nearest_corner(s, t);
                self.corner_limit(level, inc, vals, face, k, scale, out);
                return Ok(());
            }
            if let Some(k) = corner {
                let p = level.face(face)[k];
                if limit_mask_is_exact(level, inc, p, self.face_size()) {
                    self.corner_limit(level, inc, vals, face, k, scale, out);
                    return Ok(());
                }
            }
            let (r, nvals, lf) = self.one_ring(level, inc, vals, face)?;
            let (q, a, b, sign) = self.child_at(s, t);
            face = self.child_offset(r.level(0), lf) + q;
            s = sign * (2.0 * s - a);
            t = sign * (2.0 * t - b);
            scale *= 2.0 * sign;
            let ninc = Incidence::new(r.level(1));
            local = Some((r, nvals, ninc));
            depth += 1;
        }
    }

    /// The number of vertices of the scheme's faces below the base.
    fn face_size(&self) -> usize {
        match self.scheme {
            EvalScheme::Catmark(_) => 4,
            EvalScheme::Loop(_) => 3,
        }
    }

    /// The corner of the current face at exactly (s, t), if any.
    fn corner_at(&self, s: f64, t: f64) -> Option<usize> {
        match (self.scheme, s, t) {
            (_, a, b) if a == 0.0 && b == 0.0 => Some(0),
            (_, a, b) if a == 1.0 && b == 0.0 => Some(1),
            (EvalScheme::Catmark(_), a, b) if a == 1.0 && b == 1.0 => Some(2),
            (EvalScheme::Catmark(_), a, b) if a == 0.0 && b == 1.0 => Some(3),
            (EvalScheme::Loop(_), a, b) if a == 0.0 && b == 1.0 => Some(2),
            _ => None,
        }
    }

    /// The corner of the current face nearest (s, t).
    fn nearest_corner(&self, s: f64, t: f64) -> usize {
        match self.scheme {
            EvalScheme::Catmark(_) => match (s >= 0.5, t >= 0.5) {
                (false, false) => 0,
                (true, false) => 1,
                (true, true) => 2,
                (false, true) => 3,
            },
            EvalScheme::Loop(_) => {
                let w = 1.0 - s - t;
                if w >= s && w >= t {
                    0
                } else if s >= t {
                    1
                } else {
                    2
                }
            }
        }
    }

    /// The child of the current face holding (s, t): its number among the
    /// face's children, and (a, b, σ) with the child's coordinates
    /// σ (2s − a, 2t − b). Catmull–Clark child q covers quadrant q. Loop
    /// (OpenSubdiv's triangle parameterisation) has children 0, 1, 2 at
    /// corners 0, 1, 2 and child 3 in the middle, rotated by 180° in
    /// parameter space: (0, 0) at the midpoint of edge 1, σ = −1.
    fn child_at(&self, s: f64, t: f64) -> (usize, f64, f64, f64) {
        match self.scheme {
            EvalScheme::Catmark(_) => match (s >= 0.5, t >= 0.5) {
                (false, false) => (0, 0.0, 0.0, 1.0),
                (true, false) => (1, 1.0, 0.0, 1.0),
                (true, true) => (2, 1.0, 1.0, 1.0),
                (false, true) => (3, 0.0, 1.0, 1.0),
            },
            EvalScheme::Loop(_) => {
                if s >= 0.5 {
                    (1, 1.0, 0.0, 1.0)
                } else if t >= 0.5 {
                    (2, 0.0, 1.0, 1.0)
                } else if s + t <= 0.5 {
                    (0, 0.0, 0.0, 1.0)
                } else {
                    (3, 1.0, 1.0, -1.0)
                }
            }
        }
    }

    /// The number of face `f`'s first child in the next level.
    fn child_offset(&self, level: &Level, f: usize) -> usize {
        match self.scheme {
            EvalScheme::Catmark(_) => (0..f).map(|g| level.face(g).len()).sum(),
            EvalScheme::Loop(_) => 4 * f,
        }
    }

    /// The limit masks at corner k of `face`, with derivatives along the
    /// ptex u and v (times `scale`).
    #[allow(clippy::too_many_arguments)]
    fn corner_limit(
        &self,
        level: &Level,
        inc: &Incidence,
        vals: &[f64],
        face: usize,
        k: usize,
        scale: f64,
        out: &mut [f64],
    ) {
        let c = self.components;
        match self.scheme {
            EvalScheme::Catmark(_) => corner_limit(level, inc, vals, c, face, k, scale, out),
            EvalScheme::Loop(w) => {
                loop_patch::corner_limit(level, inc, vals, c, face, k, w, scale, out)
            }
        }
    }

    /// The faces of `level` sharing a vertex with `face` (with Chaikin
    /// creasing, also those sharing a vertex with these), with their tags
    /// and values, refined once: the refiner, the values at its level 1,
    /// and `face`'s number in it. The limit surface over `face` and over
    /// its children's one-rings depends only on these faces.
    fn one_ring(
        &self,
        level: &Level,
        inc: &Incidence,
        values: &[f64],
        face: usize,
    ) -> Result<(Refiner, Vec<f64>, usize)> {
        let mut faces: Vec<u32> = level
            .face(face)
            .iter()
            .flat_map(|&p| inc.faces(p).iter().map(|x| x.0))
            .collect();
        faces.sort_unstable();
        faces.dedup();
        if matches!(self.creasing, Creasing::Chaikin) {
            // Chaikin's child sharpness at a vertex averages all of its
            // semi-sharp edges, and the children's one-rings hold child
            // edges at every vertex of this one-ring: take their full stars.
            faces = faces
                .iter()
                .flat_map(|&g| level.face(g as usize))
                .flat_map(|&p| inc.faces(p).iter().map(|x| x.0))
                .collect();
            faces.sort_unstable();
            faces.dedup();
        }
        let mut map: HashMap<u32, u32> = HashMap::new();
        let mut verts = Vec::new();
        let mut offsets = vec![0usize];
        let mut indices = Vec::new();
        for &g in &faces {
            for &p in level.face(g as usize) {
                let id = *map.entry(p).or_insert_with(|| {
                    verts.push(p);
                    (verts.len() - 1) as u32
                });
                indices.push(id);
            }
            offsets.push(indices.len());
        }
        let mut tags = Tags::default();
        let mut seen = std::collections::HashSet::new();
        for &g in &faces {
            let fv = level.face(g as usize);
            for j in 0..fv.len() {
                let (a, b) = (fv[j], fv[(j + 1) % fv.len()]);
                let s = inc.sharpness_between(level, a, b);
                if s > 0.0 && seen.insert((a.min(b), a.max(b))) {
                    tags.creases.push(([map[&a], map[&b]], s));
                }
            }
        }
        for (i, &p) in verts.iter().enumerate() {
            let s = level.vertex_sharpness(p as usize);
            if s > 0.0 {
                tags.corners.push((i as u32, s));
            }
        }
        let c = self.components;
        let mut local = Vec::with_capacity(verts.len() * c);
        for &p in &verts {
            local.extend_from_slice(&values[p as usize * c..][..c]);
        }
        let n = verts.len();
        let r = match self.scheme {
            EvalScheme::Catmark(triangles) => {
                let options = CatmarkOptions {
                    boundary: Boundary::EdgeOnly,
                    triangles,
                    creasing: self.creasing,
                };
                Refiner::catmark(n, &offsets, &indices, &tags, &options, 1)?
            }
            EvalScheme::Loop(weights) => {
                let options = LoopOptions {
                    boundary: Boundary::EdgeOnly,
                    creasing: self.creasing,
                    weights,
                };
                Refiner::loop_(n, &offsets, &indices, &tags, &options, 1)?
            }
        };
        let refined = r.interpolate(&local, c, 1)?;
        let lf = faces
            .iter()
            .position(|&g| g as usize == face)
            .expect("face in its ring");
        Ok((r, refined, lf))
    }
}

/// Whether the limit masks give vertex `p`'s exact limit: its faces have
/// the scheme's `size` (the masks assume it), no semi-sharp
/// edge or vertex sharpness is left to decay, and `p` is not a dart (one
/// sharp edge: OpenSubdiv applies the smooth mask there, but the sharp
/// edge's midpoint rule changes the neighbourhood's eigenvectors; the
/// smooth mask's error shrinks by about half per level, so the descent
/// goes on to `MAX_DEPTH`).
fn limit_mask_is_exact(level: &Level, inc: &Incidence, p: u32, size: usize) -> bool {
    let semi = |x: f32| x > 0.0 && x < INFINITELY_SHARP;
    let vs = level.vertex_sharpness(p as usize);
    let sharp: Vec<f32> = inc
        .edges(p)
        .iter()
        .map(|&e| level.edge_sharpness(e as usize))
        .filter(|&x| x > 0.0)
        .collect();
    inc.faces(p)
        .iter()
        .all(|&(f, _)| level.face(f as usize).len() == size)
        && !semi(vs)
        && !sharp.iter().any(|&x| semi(x))
        && (vs > 0.0 || sharp.len() != 1)
}

/// Values, u derivatives and v derivatives of many points, `components`
/// each per point.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitSamples {
    pub values: Vec<f64>,
    pub du: Vec<f64>,
    pub dv: Vec<f64>,
}
/// A 4×4 B-spline control grid over a face, `[i][j]` with i along u and j
/// along v (the face spans i, j ∈ {1, 2}): a vertex, or a phantom point
/// mirrored across an infinitely sharp edge of the face.
type Grid = [[Option<u32>; 4]; 4];

/// The face (if any) with the directed edge a → b.
fn face_with(level: &Level, inc: &Incidence, a: u32, b: u32) -> Option<(u32, u32)> {
    inc.faces(a).iter().copied().find(|&(f, j)| {
        let fv = level.face(f as usize);
        fv[(j as usize + 1) % fv.len()] == b
    })
}

/// The control grid of `face` if its limit surface is one uniform bicubic
/// B-spline patch: a quad whose corners are each smooth and regular
/// (valence 4, no sharp edge), regular crease vertices (two infinitely
/// sharp edges, one of them an edge of the face, the face in a two-face
/// sector) or corners (the corner rule with both of the face's edges there
/// infinitely sharp), no semi-sharp edge or vertex at any corner, and all
/// neighbours quads. Infinitely sharp edges of the face get mirrored
/// phantom rows (p = 2 p_edge − p_inner), as OpenSubdiv's boundary
/// patches do.
fn regular_patch(level: &Level, inc: &Incidence, face: usize) -> Option<Grid> {
    let p = level.face(face);
    if p.len() != 4 {
        return None;
    }
    let inf = |x: f32| x >= INFINITELY_SHARP;
    let sharp_edge: Vec<bool> = (0..4)
        .map(|k| inf(inc.sharpness_between(level, p[k], p[(k + 1) % 4])))
        .collect();
    let mut g: Grid = [[None; 4]; 4];
    // Grid places (i, j) of the corners, of the outward neighbours a_k
    // (next to p_k) and b_k (next to p_{k+1}) across edge k, and of the
    // diagonal at corner k.
    const CORNER: [(usize, usize); 4] = [(1, 1), (2, 1), (2, 2), (1, 2)];
    const A: [(usize, usize); 4] = [(1, 0), (3, 1), (2, 3), (0, 2)];
    const B: [(usize, usize); 4] = [(2, 0), (3, 2), (1, 3), (0, 1)];
    const DIAG: [(usize, usize); 4] = [(0, 0), (3, 0), (3, 3), (0, 3)];
    for k in 0..4 {
        g[CORNER[k].0][CORNER[k].1] = Some(p[k]);
    }
    let mut across = [None; 4];
    for k in 0..4 {
        if sharp_edge[k] {
            continue;
        }
        let (nf, j) = face_with(level, inc, p[(k + 1) % 4], p[k])?;
        let n = level.face(nf as usize);
        if n.len() != 4 {
            return None;
        }
        let (a, b) = (n[(j as usize + 2) % 4], n[(j as usize + 3) % 4]);
        g[A[k].0][A[k].1] = Some(a);
        g[B[k].0][B[k].1] = Some(b);
        across[k] = Some((a, b));
    }
    for k in 0..4 {
        let v = p[k];
        let prev = (k + 3) % 4;
        let vs = level.vertex_sharpness(v as usize);
        let edges = inc.edges(v);
        let sharpness: Vec<f32> = edges
            .iter()
            .map(|&e| level.edge_sharpness(e as usize))
            .collect();
        if (vs > 0.0 && !inf(vs)) || sharpness.iter().any(|&x| x > 0.0 && !inf(x)) {
            return None;
        }
        let n_sharp = sharpness.iter().filter(|&&x| x > 0.0).count();
        match (sharp_edge[k], sharp_edge[prev]) {
            (false, false) => {
                if vs > 0.0 || n_sharp > 0 || edges.len() != 4 || inc.faces(v).len() != 4 {
                    return None;
                }
                let (a, _) = across[k]?;
                let (h, j) = face_with(level, inc, a, v)?;
                let hv = level.face(h as usize);
                if hv.len() != 4 {
                    return None;
                }
                g[DIAG[k].0][DIAG[k].1] = Some(hv[(j as usize + 3) % 4]);
            }
            (true, false) => {
                let (_, b) = across[prev]?;
                if vs > 0.0 || n_sharp != 2 || !inf(inc.sharpness_between(level, v, b)) {
                    return None;
                }
            }
            (false, true) => {
                let (a, _) = across[k]?;
                if vs > 0.0 || n_sharp != 2 || !inf(inc.sharpness_between(level, v, a)) {
                    return None;
                }
            }
            (true, true) => {
                if !(inf(vs) || n_sharp > 2) {
                    return None;
                }
            }
        }
    }
    Some(g)
}

/// Cubic B-spline basis at t and its derivative.
fn basis(t: f64) -> ([f64; 4], [f64; 4]) {
    let s = 1.0 - t;
    (
        [
            s * s * s / 6.0,
            (3.0 * t * t * t - 6.0 * t * t + 4.0) / 6.0,
            (-3.0 * t * t * t + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
            t * t * t / 6.0,
        ],
        [
            -s * s / 2.0,
            (3.0 * t * t - 4.0 * t) / 2.0,
            (-3.0 * t * t + 2.0 * t + 1.0) / 2.0,
            t * t / 2.0,
        ],
    )
}

/// Evaluates the patch of `grid` at (s, t): value, and derivatives times
/// `scale`, into `out`. Phantom points are mirrored first across the edge
/// rows, then at the corners.
fn bspline(grid: &Grid, values: &[f64], c: usize, s: f64, t: f64, scale: f64, out: &mut [f64]) {
    let mut pts = vec![0.0; 16 * c];
    let idx = |i: usize, j: usize| (i * 4 + j) * c;
    let mut known = [[false; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            if let Some(v) = grid[i][j] {
                pts[idx(i, j)..idx(i, j) + c].copy_from_slice(&values[v as usize * c..][..c]);
                known[i][j] = true;
            }
        }
    }
    let mirror =
        |pts: &mut Vec<f64>, (i, j): (usize, usize), a: (usize, usize), b: (usize, usize)| {
            for x in 0..c {
                pts[idx(i, j) + x] = 2.0 * pts[idx(a.0, a.1) + x] - pts[idx(b.0, b.1) + x];
            }
        };
    // Edge rows and columns: the row beyond a sharp edge of the face.
    for m in 1..3 {
        for (out_, edge, inner) in [
            ((m, 0), (m, 1), (m, 2)),
            ((3, m), (2, m), (1, m)),
            ((m, 3), (m, 2), (m, 1)),
            ((0, m), (1, m), (2, m)),
        ] {
            if !known[out_.0][out_.1] {
                mirror(&mut pts, out_, edge, inner);
                known[out_.0][out_.1] = true;
            }
        }
    }
    for (ci, cj) in [(0, 0), (3, 0), (3, 3), (0, 3)] {
        if known[ci][cj] {
            continue;
        }
        let (n1, n2) = if ci == 0 { (1, 2) } else { (2, 1) };
        let (m1, m2) = if cj == 0 { (1, 2) } else { (2, 1) };
        // The row beyond a sharp edge along u is phantom when (ci, m1) is
        // real; mirror along v from the column otherwise.
        if grid[ci][m1].is_some() || grid[n1][cj].is_none() {
            mirror(&mut pts, (ci, cj), (ci, m1), (ci, m2));
        } else {
            mirror(&mut pts, (ci, cj), (n1, cj), (n2, cj));
        }
    }
    let (bu, du) = basis(s);
    let (bv, dv) = basis(t);
    out.iter_mut().for_each(|x| *x = 0.0);
    for i in 0..4 {
        for j in 0..4 {
            let (w, wu, wv) = (bu[i] * bv[j], du[i] * bv[j] * scale, bu[i] * dv[j] * scale);
            for x in 0..c {
                let p = pts[idx(i, j) + x];
                out[x] += w * p;
                out[c + x] += wu * p;
                out[2 * c + x] += wv * p;
            }
        }
    }
}

/// The limit value at corner k of `face` with derivatives along the
/// face's u and v (times `scale`): the vertex's limit masks, the tangents
/// taken along the face's leading edge (from the corner to the next
/// vertex) and trailing edge. The smooth tangent masks are divided by 12
/// and the crease and corner ones kept, which makes them the patch
/// derivatives at regular vertices; at irregular vertices they span the
/// tangent plane (true parametric derivatives vanish or diverge there).
#[allow(clippy::too_many_arguments)]
fn corner_limit(
    level: &Level,
    inc: &Incidence,
    values: &[f64],
    c: usize,
    face: usize,
    k: usize,
    scale: f64,
    out: &mut [f64],
) {
    let fv = level.face(face);
    let p = fv[k];
    let mut r = ring(level, inc, p, Some(face as u32));
    let rule = rule_of(level.vertex_sharpness(p as usize), &r);
    let rule = match rule {
        Rule::Crease(c0, c1) if r.interior && r.edges[0].1 <= 0.0 => {
            // Start the ring at the sharp edge that opens the face's sector.
            let n = r.edges.len();
            r.faces.rotate_left(c1);
            r.edges.rotate_left(c1);
            Rule::Crease(0, c0 + n - c1)
        }
        other => other,
    };
    let m = catmark_masks(&r, rule);
    let mut acc = vec![0.0; 3 * c];
    let mut add = |v: u32, w: [f64; 3]| {
        for x in 0..c {
            let val = values[v as usize * c + x];
            for (q, wq) in w.iter().enumerate() {
                acc[q * c + x] += wq * val;
            }
        }
    };
    for (&(f, j), &w) in r.faces.iter().zip(&m.f) {
        let face = level.face(f as usize);
        add(face[(j as usize + 2) % face.len()], w);
    }
    for (&(e, _), &w) in r.edges.iter().zip(&m.e) {
        add(e, w);
    }
    add(p, m.v);
    let (pos, t1, t2) = (&acc[..c], &acc[c..2 * c], &acc[2 * c..]);
    let diff = |a: u32| -> Vec<f64> {
        (0..c)
            .map(|x| values[a as usize * c + x] - values[p as usize * c + x])
            .collect()
    };
    let (lead, trail): (Vec<f64>, Vec<f64>) = match rule {
        Rule::Smooth if r.faces.len() > 2 => (
            t1.iter().map(|x| x / 12.0).collect(),
            t2.iter().map(|x| x / 12.0).collect(),
        ),
        Rule::Smooth => (t1.to_vec(), t2.to_vec()),
        Rule::Corner => (diff(fv[(k + 1) % 4]), diff(fv[(k + 3) % 4])),
        Rule::Crease(_, c1) => {
            let i = r
                .faces
                .iter()
                .position(|x| x.0 as usize == face)
                .expect("face around its corner");
            if i + 1 == c1 && r.edges[i].1 <= 0.0 {
                (t2.to_vec(), t1.iter().map(|x| -x).collect())
            } else {
                (t1.to_vec(), t2.to_vec())
            }
        }
    };
    let neg = |v: &[f64]| -> Vec<f64> { v.iter().map(|x| -x).collect() };
    let (du, dv) = match k {
        0 => (lead, trail),
        1 => (neg(&trail), lead),
        2 => (neg(&lead), neg(&trail)),
        _ => (trail, neg(&lead)),
    };
    out[..c].copy_from_slice(pos);
    for x in 0..c {
        out[c + x] = du[x] * scale;
        out[2 * c + x] = dv[x] * scale;
    }
}
