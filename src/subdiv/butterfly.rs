//! The modified butterfly scheme of Zorin, Schröder and Sweldens (1996,
//! "Interpolating Subdivision for Meshes with Arbitrary Topology") for
//! triangle meshes: interpolating (old vertices stay exactly where they
//! are), one new vertex per edge, four child triangles per triangle. The
//! rules, the boundary rules and where VTK's `vtkButterflySubdivisionFilter`
//! differs are in `docs/butterfly.md`.
//!
//! Numbering (the same as VTK's): level l + 1 keeps the vertices of level l
//! and appends one per edge, in the order their edges are first met walking
//! the triangles in order, each triangle (a, b, c) through its edges
//! (c, a), (a, b), (b, c). Triangle f makes triangles 4f … 4f + 3:
//! (a, m_ab, m_ca), (m_ab, b, m_bc), (m_bc, c, m_ca), (m_ab, m_bc, m_ca).

use crate::attributes::NamedArray;
use std::f64::consts::PI;

use rayon::prelude::*;

use crate::progress::{Callback, Progress};
use crate::surface::SurfaceMesh;
use crate::{Error, Result};

const NONE: u32 = u32::MAX;
/// A twin slot whose edge is used twice in one direction.
const BAD: u32 = u32::MAX - 1;
/// Work items per rayon task.
const GRAIN: usize = 2048;

/// Subdivides a triangle mesh `levels` times by the modified butterfly
/// scheme. Named per-vertex attributes are refined with the same weights;
/// normals are dropped.
///
/// Errors (`InvalidArgument`): a face that is not a triangle or lists a
/// vertex twice; an edge used
/// twice in one direction (inconsistent orientation) or by three faces or
/// more; a vertex whose faces do not form one fan (non-manifold vertex);
/// an interior vertex of valence below 3; more than 2³² − 1 vertices or
/// half-edges in the result (checked before refining).
pub fn butterfly(mesh: &SurfaceMesh, levels: usize) -> Result<SurfaceMesh> {
    butterfly_with_progress(mesh, levels, None)
}

/// [`butterfly`] reporting one unit of `progress` per level; cancelling
/// fails with `Cancelled`.
pub fn butterfly_with_progress(
    mesh: &SurfaceMesh,
    levels: usize,
    progress: Option<Callback<'_>>,
) -> Result<SurfaceMesh> {
    mesh.reject_repeated_vertices("the butterfly scheme")?;
    let mut tris = Vec::with_capacity(mesh.num_faces());
    for (f, face) in mesh.faces().enumerate() {
        match face {
            &[a, b, c] => tris.push([a, b, c]),
            _ => {
                return Err(Error::invalid(format!(
                    "face {f} has {} vertices: the butterfly scheme needs triangles",
                    face.len()
                )))
            }
        }
    }
    let width = 3 + mesh.attributes().len();
    let mut values = Vec::with_capacity(mesh.num_vertices() * width);
    for (v, p) in mesh.positions().iter().enumerate() {
        values.extend_from_slice(p);
        values.extend(mesh.attributes().iter().map(|a| a.values[v]));
    }
    let (values, tris) = refine(values, width, tris, levels, progress)?;
    let positions = values
        .chunks_exact(width)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let mut out =
        SurfaceMesh::from_valid_triangles(positions, tris.into_iter().flatten().collect(), None);
    for (k, a) in mesh.attributes().iter().enumerate() {
        out.add_attribute(NamedArray {
            name: a.name.clone(),
            values: values.chunks_exact(width).map(|c| c[3 + k]).collect(),
        })?;
    }
    Ok(out)
}

/// Refines per-vertex values (`width` f64 per vertex) over triangles, one
/// unit of `progress` per level.
fn refine(
    mut values: Vec<f64>,
    width: usize,
    mut tris: Vec<[u32; 3]>,
    levels: usize,
    progress: Option<Callback<'_>>,
) -> Result<(Vec<f64>, Vec<[u32; 3]>)> {
    let progress = Progress::new(levels as u64, progress);
    if levels == 0 {
        Topology::new(values.len() / width, &tris)?;
    }
    for l in 0..levels {
        let topo = Topology::new(values.len() / width, &tris)?;
        if l == 0 {
            check_size(
                values.len() / width,
                topo.num_edges(),
                tris.len(),
                width,
                levels,
            )?;
        }
        let refined = (
            topo.refine_values(&values, width),
            topo.refine_triangles(&tris),
        );
        (values, tris) = refined;
        progress.advance(1)?;
    }
    Ok((values, tris))
}

/// Refuses output beyond 32-bit vertex and half-edge indices
/// (`InvalidArgument`) and beyond memory (`OutOfMemory`, see
/// [`crate::memory`]): the last step holds the previous level's values,
/// triangles and adjacency (28 bytes a triangle, 4 an edge, 12 a vertex)
/// beside the new values and triangles, and the result copies them.
fn check_size(nv: usize, ne: usize, nf: usize, width: usize, levels: usize) -> Result<()> {
    super::check_levels("butterfly", levels)?;
    let (mut v, mut e, mut f) = (nv as u128, ne as u128, nf as u128);
    let (mut pv, mut pe, mut pf) = (v, e, f);
    for _ in 0..levels {
        (pv, pe, pf) = (v, e, f);
        (v, e, f) = (v + e, 2 * e + 3 * f, 4 * f);
        if v > u128::from(u32::MAX) || 3 * f >= u128::from(BAD) {
            return Err(Error::invalid(format!(
                "{levels} levels of butterfly subdivision would make {v} vertices and {f} triangles, more than 32-bit indices allow"
            )));
        }
    }
    let w = width as u128;
    // Calibrated against the peak resident size of `tessera subdivide
    // --scheme butterfly` (refine, write, report): 2.25 times this sum for
    // 10 levels of a tetrahedron; three times covers it with room.
    let bytes = 3 * (8 * w * (pv + 2 * v) + 12 * (pf + 2 * f) + 28 * pf + 4 * pe + 12 * pv);
    crate::memory::check(bytes, || {
        format!("{levels} levels of butterfly subdivision of {nf} triangles")
    })
}

/// Half-edge adjacency of one level. Half-edge 3f + k of triangle
/// f = (a, b, c) runs (c → a), (a → b), (b → c) for k = 0, 1, 2.
struct Topology<'a> {
    tris: &'a [[u32; 3]],
    /// The opposite half-edge, or NONE on the boundary.
    twin: Vec<u32>,
    /// The edge of each half-edge (edges numbered by their first half-edge).
    edge_of: Vec<u32>,
    /// Each edge's first half-edge.
    edge_he: Vec<u32>,
    /// Per vertex: the outgoing half-edge its fan starts with (on the
    /// boundary, the outgoing boundary half-edge), NONE when unused.
    start: Vec<u32>,
    /// Per vertex: the number of neighbours.
    valence: Vec<u32>,
    /// Per boundary vertex: the boundary vertex before it (NONE inside).
    before: Vec<u32>,
    /// Zorin's weights s_j for valence K at `weights[K]` (K ≥ 3).
    weights: Vec<Vec<f64>>,
}

fn next(h: u32) -> u32 {
    h - h % 3 + (h + 1) % 3
}

fn prev(h: u32) -> u32 {
    h - h % 3 + (h + 2) % 3
}

impl<'a> Topology<'a> {
    fn new(nv: usize, tris: &'a [[u32; 3]]) -> Result<Self> {
        let nh = 3 * tris.len();
        if nh >= BAD as usize {
            return Err(Error::invalid(format!(
                "{} triangles: more half-edges than 32-bit indices allow",
                tris.len()
            )));
        }
        let from = |h: u32| tris[h as usize / 3][(h as usize + 2) % 3];
        let to = |h: u32| tris[h as usize / 3][h as usize % 3];
        // Outgoing half-edges per vertex, in half-edge order.
        let mut offsets = vec![0u32; nv + 1];
        for t in tris {
            for &v in t {
                offsets[v as usize + 1] += 1;
            }
        }
        for v in 0..nv {
            offsets[v + 1] += offsets[v];
        }
        let mut fill = offsets.clone();
        let mut out = vec![0u32; nh];
        for h in 0..nh as u32 {
            let v = from(h) as usize;
            out[fill[v] as usize] = h;
            fill[v] += 1;
        }
        let outgoing =
            |v: u32| &out[offsets[v as usize] as usize..offsets[v as usize + 1] as usize];
        let twin: Vec<u32> = (0..nh as u32)
            .into_par_iter()
            .with_min_len(GRAIN)
            .map(|h| {
                let (a, b) = (from(h), to(h));
                if outgoing(a).iter().filter(|&&g| to(g) == b).count() > 1 {
                    return BAD;
                }
                let mut back = outgoing(b).iter().filter(|&&g| to(g) == a);
                match (back.next(), back.next()) {
                    (None, _) => NONE,
                    (Some(&g), None) => g,
                    _ => BAD,
                }
            })
            .collect();
        if let Some(h) = twin.iter().position(|&t| t == BAD) {
            let (a, b) = (from(h as u32), to(h as u32));
            return Err(Error::invalid(format!(
                "edge ({a}, {b}) is used twice in one direction or by three faces or more: the mesh must be a consistently oriented manifold"
            )));
        }
        // Edges in the order of their first half-edge.
        let mut edge_of = vec![0u32; nh];
        let mut edge_he = Vec::new();
        for h in 0..nh as u32 {
            let t = twin[h as usize];
            if t == NONE || h < t {
                edge_of[h as usize] = edge_he.len() as u32;
                edge_he.push(h);
            } else {
                edge_of[h as usize] = edge_of[t as usize];
            }
        }
        // Fans: walk backwards to the boundary (or all the way round), then
        // forwards counting faces.
        let fans: Vec<(u32, u32, u32, bool)> = (0..nv as u32)
            .into_par_iter()
            .with_min_len(GRAIN)
            .map(|v| {
                let hs = outgoing(v);
                let Some(&first) = hs.first() else {
                    return (NONE, 0, NONE, true);
                };
                let deg = hs.len();
                let mut s = first;
                for _ in 0..deg {
                    let t = twin[s as usize];
                    if t == NONE {
                        break;
                    }
                    s = next(t);
                    if s == first {
                        break;
                    }
                }
                let (mut h, mut count) = (s, 1);
                loop {
                    let t = twin[prev(h) as usize];
                    if t == NONE {
                        // Boundary: v's neighbours are one more than its faces.
                        let ok = twin[s as usize] == NONE && count == deg;
                        return (s, deg as u32 + 1, from(prev(h)), ok);
                    }
                    h = t;
                    if h == s {
                        return (s, deg as u32, NONE, count == deg);
                    }
                    count += 1;
                    if count > deg {
                        return (s, 0, NONE, false);
                    }
                }
            })
            .collect();
        if let Some(v) = fans.iter().position(|f| !f.3) {
            return Err(Error::invalid(format!(
                "vertex {v} is non-manifold: its faces do not form one fan"
            )));
        }
        if let Some(v) = fans
            .iter()
            .position(|f| f.0 != NONE && f.2 == NONE && f.1 < 3)
        {
            return Err(Error::invalid(format!(
                "interior vertex {v} has valence {}: the butterfly scheme needs at least 3",
                fans[v].1
            )));
        }
        let max_valence = fans.iter().map(|f| f.1).max().unwrap_or(0) as usize;
        let weights = (0..=max_valence).map(zorin_weights).collect();
        Ok(Topology {
            tris,
            twin,
            edge_of,
            edge_he,
            start: fans.iter().map(|f| f.0).collect(),
            valence: fans.iter().map(|f| f.1).collect(),
            before: fans.iter().map(|f| f.2).collect(),
            weights,
        })
    }

    fn num_edges(&self) -> usize {
        self.edge_he.len()
    }

    fn from(&self, h: u32) -> u32 {
        self.tris[h as usize / 3][(h as usize + 2) % 3]
    }

    fn to(&self, h: u32) -> u32 {
        self.tris[h as usize / 3][h as usize % 3]
    }

    fn on_boundary(&self, v: u32) -> bool {
        self.before[v as usize] != NONE
    }

    /// Interior and of valence other than 6.
    fn extraordinary(&self, v: u32) -> bool {
        !self.on_boundary(v) && self.valence[v as usize] != 6
    }

    /// Calls `emit(vertex, weight)` for the stencil of the new vertex on the
    /// edge of half-edge `h`.
    fn stencil(&self, h: u32, emit: &mut impl FnMut(u32, f64)) {
        let g = self.twin[h as usize];
        let (p1, p2) = (self.from(h), self.to(h));
        if g == NONE {
            // Boundary edge: the 4-point rule along the boundary.
            let p0 = self.before[p1 as usize];
            let p3 = self.to(self.start[p2 as usize]);
            emit(p0, -1.0 / 16.0);
            emit(p1, 9.0 / 16.0);
            emit(p2, 9.0 / 16.0);
            emit(p3, -1.0 / 16.0);
            return;
        }
        let (x1, x2) = (self.extraordinary(p1), self.extraordinary(p2));
        match (x1, x2) {
            (true, true) => {
                self.zorin(h, 0.5, emit);
                self.zorin(g, 0.5, emit);
            }
            (true, false) => self.zorin(h, 1.0, emit),
            (false, true) => self.zorin(g, 1.0, emit),
            (false, false) => self.butterfly(h, g, emit),
        }
    }

    /// Zorin's stencil around the extraordinary vertex `from(h)` (valence
    /// K, neighbours counted from `to(h)`), scaled by `scale`.
    fn zorin(&self, h: u32, scale: f64, emit: &mut impl FnMut(u32, f64)) {
        let v = self.from(h);
        let s = &self.weights[self.valence[v as usize] as usize];
        let mut hj = h;
        for &w in s {
            emit(self.to(hj), scale * w);
            hj = self.twin[prev(hj) as usize];
        }
        emit(v, scale * 0.75);
    }

    /// The 8-point butterfly (the 10-point stencil with w = 0): 1/2 on the
    /// edge's ends, 1/8 on the opposite vertices, −1/16 on the four wings;
    /// a wing missing at the boundary is replaced by the reflection
    /// a + c − b of the face (a, c, b) across the wing's edge (a, c).
    fn butterfly(&self, h: u32, g: u32, emit: &mut impl FnMut(u32, f64)) {
        let (p1, p2) = (self.from(h), self.to(h));
        let (p3, p4) = (self.to(next(h)), self.to(next(g)));
        emit(p1, 0.5);
        emit(p2, 0.5);
        emit(p3, 0.125);
        emit(p4, 0.125);
        // (half-edge of the wing's edge, its ends, the face's third vertex)
        let wings = [
            (prev(h), p1, p3, p2),
            (next(h), p2, p3, p1),
            (next(g), p1, p4, p2),
            (prev(g), p2, p4, p1),
        ];
        for (e, a, c, b) in wings {
            match self.twin[e as usize] {
                NONE => {
                    emit(a, -1.0 / 16.0);
                    emit(c, -1.0 / 16.0);
                    emit(b, 1.0 / 16.0);
                }
                t => emit(self.to(next(t)), -1.0 / 16.0),
            }
        }
    }

    /// The next level's values: the old ones, then one per edge.
    fn refine_values(&self, values: &[f64], width: usize) -> Vec<f64> {
        let mut out = vec![0.0; values.len() + self.num_edges() * width];
        let (old, new) = out.split_at_mut(values.len());
        old.copy_from_slice(values);
        new.par_chunks_mut(width)
            .with_min_len(GRAIN)
            .zip(self.edge_he.par_iter())
            .for_each(|(dst, &h)| {
                self.stencil(h, &mut |v, w| {
                    let src = &values[v as usize * width..][..width];
                    for (d, s) in dst.iter_mut().zip(src) {
                        *d += w * s;
                    }
                });
            });
        out
    }

    /// The next level's triangles, four per triangle (module docs).
    fn refine_triangles(&self, tris: &[[u32; 3]]) -> Vec<[u32; 3]> {
        let nv = self.start.len() as u32;
        let mut out = vec![[0u32; 3]; 4 * tris.len()];
        out.par_chunks_mut(4)
            .with_min_len(GRAIN)
            .enumerate()
            .for_each(|(f, children)| {
                let [a, b, c] = tris[f];
                let m = |k: usize| nv + self.edge_of[3 * f + k];
                let (ca, ab, bc) = (m(0), m(1), m(2));
                children.copy_from_slice(&[[a, ab, ca], [ab, b, bc], [bc, c, ca], [ab, bc, ca]]);
            });
        out
    }
}

/// Zorin's weights for the neighbours of an extraordinary vertex of
/// valence K (3/4 goes on the vertex itself): K = 3: (5/12, −1/12, −1/12);
/// K = 4: (3/8, 0, −1/8, 0); K ≥ 5: s_j = (1/4 + cos(2πj/K) +
/// ½ cos(4πj/K))/K. Empty below 3.
fn zorin_weights(k: usize) -> Vec<f64> {
    match k {
        0..=2 => Vec::new(),
        3 => vec![5.0 / 12.0, -1.0 / 12.0, -1.0 / 12.0],
        4 => vec![3.0 / 8.0, 0.0, -1.0 / 8.0, 0.0],
        _ => (0..k)
            .map(|j| {
                let t = 2.0 * PI * j as f64 / k as f64;
                (0.25 + t.cos() + 0.5 * (2.0 * t).cos()) / k as f64
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zorin_weights_sum_to_a_quarter() {
        for k in 3..20 {
            let s: f64 = zorin_weights(k).iter().sum();
            assert!((s - 0.25).abs() < 1e-15, "K = {k}: {s}");
        }
        // K = 6 by hand: (1/4 + cos(πj/3) + cos(2πj/3)/2)/6.
        let want = [
            7.0 / 24.0,
            1.0 / 12.0,
            -1.0 / 12.0,
            -1.0 / 24.0,
            -1.0 / 12.0,
            1.0 / 12.0,
        ];
        for (s, w) in zorin_weights(6).iter().zip(want) {
            assert!((s - w).abs() < 1e-15);
        }
    }
}
