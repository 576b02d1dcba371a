//! One MLCS step (or plain split) on values, gathered straight into the
//! child level's rows from the grandparent level's structure: no split
//! mesh, no child-cell centroids and no incidences of the parent level are
//! made.
//!
//! Every new vertex lies inside exactly one element (vertex, edge, face,
//! cell) of a coarser level G whose cells ("cubes") carry a lattice of the
//! current values: G is the current level itself for the first step (the
//! lattice is a cell's corners, `M = 2`) and the level before it for later
//! steps (the lattice is a cell split once, `M = 3`). A vertex of
//! dimension d (its G element's) averages the child-cell centroids of the
//! dimension-d d-cells around it (the dimension rule); those cells are
//! children of the dimension-d d-cubes of G around its element, so each
//! cube contributes the separable [`AxisRule`] seen through the element's
//! frame, and the sums over the cubes are divided by the cells counted.
//! The split is the same machinery with each element seen only through
//! itself and the split's [`AxisRule`].

use rayon::prelude::*;

use super::Dims;
use crate::hex::frames::{
    hex_edge_orientation, hex_face_orientation, quad_edge_orientation, FrameTable, Strides,
};
use crate::hex::{mini_grid_ids, Children, HexLevel, CELL_POINTS, FACE_INNER_EDGE, FACE_QUARTER};
use crate::memory::{collected, filled};
use crate::subdiv::dimension_rule::{AxisRule, Row};

/// Lattice index (x + 2y + 4z) of a cell's corners → VTK corner: 2, 3 and
/// 6, 7 swap.
const BIT_CORNER: [usize; 8] = [0, 1, 3, 2, 4, 5, 7, 6];

/// Rows of a compressed incidence: row `r` is
/// `items[offsets[r]..offsets[r + 1]]`, each item `K · cell + local`.
pub(super) struct Incidence {
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl Incidence {
    /// Items `K · c + k` of every cell `c` and slot `k < K` in row
    /// `row(c, k)`, in increasing order within rows (so sums are
    /// reproducible): a counting sort, serial because its random
    /// increments and stores gain nothing from atomics on a few cores.
    pub(super) fn new<const K: usize>(rows: usize, cells: &[[u32; K]]) -> Self {
        let mut offsets = filled(rows + 1, 0u32);
        for c in cells {
            for &r in c {
                offsets[r as usize + 1] += 1;
            }
        }
        for r in 0..rows {
            offsets[r + 1] += offsets[r];
        }
        let mut items = filled(offsets[rows] as usize, 0u32);
        let mut cursor = offsets[..rows].to_vec();
        for (i, c) in cells.iter().enumerate() {
            for (k, &r) in c.iter().enumerate() {
                let s = &mut cursor[r as usize];
                items[*s as usize] = (K * i + k) as u32;
                *s += 1;
            }
        }
        Incidence { offsets, items }
    }

    #[inline]
    fn row(&self, r: usize) -> &[u32] {
        &self.items[self.offsets[r] as usize..self.offsets[r + 1] as usize]
    }
}

/// The incidences of G the gather reads.
pub(super) struct Around {
    /// Vertex → `8 · hex + corner`.
    vertex_hexes: Incidence,
    /// Edge → `12 · hex + local edge`.
    edge_hexes: Incidence,
    /// Face → `6 · hex + local face`.
    face_hexes: Incidence,
    /// Dimension-2 faces (indices into the level's faces), and vertex /
    /// edge → `4 · (index in that list) + k`.
    quads: Vec<u32>,
    vertex_quads: Incidence,
    edge_quads: Incidence,
    /// Dimension-1 edges, and vertex → `2 · (index in that list) + end`.
    segments: Vec<u32>,
    vertex_segments: Incidence,
}

impl Around {
    pub(super) fn new(level: &HexLevel, dims: &Dims) -> Self {
        let quads: Vec<u32> = (0..level.faces.len() as u32)
            .filter(|&f| dims.face[f as usize] == 2)
            .collect();
        let segments: Vec<u32> = (0..level.edges.len() as u32)
            .filter(|&e| dims.edge[e as usize] == 1)
            .collect();
        let quad_vertices: Vec<[u32; 4]> = quads.iter().map(|&f| level.faces[f as usize]).collect();
        let quad_edges: Vec<[u32; 4]> = quads
            .iter()
            .map(|&f| level.face_edges[f as usize])
            .collect();
        let segment_vertices: Vec<[u32; 2]> =
            segments.iter().map(|&e| level.edges[e as usize]).collect();
        Around {
            vertex_hexes: Incidence::new(level.num_vertices, &level.hexes),
            edge_hexes: Incidence::new(level.edges.len(), &level.cell_edges),
            face_hexes: Incidence::new(level.faces.len(), &level.cell_faces),
            vertex_quads: Incidence::new(level.num_vertices, &quad_vertices),
            edge_quads: Incidence::new(level.edges.len(), &quad_edges),
            vertex_segments: Incidence::new(level.num_vertices, &segment_vertices),
            quads,
            segments,
        }
    }
}

/// Where G's cubes' lattices read the current level's rows: made once per
/// step and used for every plane.
pub(super) struct Lattices<'a, const M: usize> {
    g: &'a HexLevel,
    /// Each hex's 27 lattice points (M = 3), made once per step.
    hexes: Vec<[u32; 27]>,
    /// The current level's first edge-midpoint and face-centre vertex
    /// (M = 3).
    e0: u32,
    f0: u32,
}

impl<'a, const M: usize> Lattices<'a, M> {
    pub(super) fn new(g: &'a HexLevel) -> Self {
        let ch = Children::of(g);
        let hexes = if M == 2 {
            Vec::new()
        } else {
            let ids = (0..g.hexes.len()).into_par_iter().with_min_len(256);
            collected(&[], ids.map(|h| mini_grid_ids(g, &ch, h)))
        };
        Lattices {
            g,
            hexes,
            e0: ch.edge0,
            f0: ch.face0,
        }
    }

    /// Hex `h`'s lattice point `p` (`x + M·y + M²·z`).
    #[inline]
    fn hex(&self, h: usize, p: usize) -> u32 {
        if M == 2 {
            self.g.hexes[h][BIT_CORNER[p]]
        } else {
            self.hexes[h][p]
        }
    }

    /// Face `f`'s lattice point `p` (`x + M·y`, corner k of the face at
    /// quad bits k).
    #[inline]
    fn quad(&self, f: usize, p: usize) -> u32 {
        let (q, fe) = (&self.g.faces[f], &self.g.face_edges[f]);
        if M == 2 {
            return q[[0, 1, 3, 2][p]];
        }
        match p {
            0 => q[0],
            2 => q[1],
            8 => q[2],
            6 => q[3],
            1 => self.e0 + fe[0],
            5 => self.e0 + fe[1],
            7 => self.e0 + fe[2],
            3 => self.e0 + fe[3],
            _ => self.f0 + f as u32,
        }
    }

    /// Edge `e`'s lattice point `p`, from its first vertex.
    #[inline]
    fn segment(&self, e: usize, p: usize) -> u32 {
        let [a, b] = self.g.edges[e];
        match (p, M) {
            (0, _) => a,
            (1, 3) => self.e0 + e as u32,
            _ => b,
        }
    }
}

/// A frame with its normal layers under a step's rule: the lattice
/// origin, the tangent strides, and the offsets and weights of the layers
/// along the normals (those of zero weight left out).
#[derive(Debug, Clone, Copy)]
struct View {
    origin: i32,
    strides: [i32; 3],
    layers: [(i32, f64); 8],
    n: usize,
}

impl View {
    fn new(&(origin, strides): &Strides, tangents: usize, dims: usize, rule: &AxisRule) -> View {
        let mut v = View {
            origin,
            strides,
            layers: [(0, 0.0); 8],
            n: 0,
        };
        let normals = dims - tangents;
        for j in 0..1usize << normals {
            let mut off = 0;
            let mut w = 1.0;
            for b in 0..normals {
                let bit = (j >> b) & 1;
                off += bit as i32 * strides[tangents + b];
                w *= rule.normal[bit];
            }
            if w != 0.0 {
                v.layers[v.n] = (off, w);
                v.n += 1;
            }
        }
        v
    }
}

/// Every frame of [`FrameTable`] as a [`View`], made once per step.
struct Views {
    hex_corner: [View; 8],
    hex_edge: [[View; 2]; 12],
    hex_face: [[[View; 2]; 4]; 6],
    quad_corner: [View; 4],
    quad_edge: [[View; 2]; 4],
    segment_end: [View; 2],
    cube: [View; 4],
}

impl Views {
    fn new(t: &FrameTable, rule: &AxisRule) -> Views {
        let v = |s: &Strides, k: usize, d: usize| View::new(s, k, d, rule);
        Views {
            hex_corner: t.hex_corner.each_ref().map(|s| v(s, 0, 3)),
            hex_edge: t
                .hex_edge
                .each_ref()
                .map(|e| e.each_ref().map(|s| v(s, 1, 3))),
            hex_face: t
                .hex_face
                .each_ref()
                .map(|f| f.each_ref().map(|o| o.each_ref().map(|s| v(s, 2, 3)))),
            quad_corner: t.quad_corner.each_ref().map(|s| v(s, 0, 2)),
            quad_edge: t
                .quad_edge
                .each_ref()
                .map(|e| e.each_ref().map(|s| v(s, 1, 2))),
            segment_end: t.segment_end.each_ref().map(|s| v(s, 0, 1)),
            cube: std::array::from_fn(|d| v(&t.cube[d], d, d)),
        }
    }
}

/// The weighted sum of the layers at lattice index `base`.
#[inline(always)]
fn layered<const S: usize>(
    base: i32,
    layers: &[(i32, f64)],
    id: &impl Fn(usize) -> u32,
    values: &[Row<S>],
) -> Row<S> {
    let mut acc = [0.0; S];
    for &(off, w) in layers {
        let r = &values[id((base + off) as usize) as usize];
        for c in 0..S {
            acc[c] += w * r[c];
        }
    }
    acc
}

/// What one cube's lattice (points `id(p)` of `values`) adds at a vertex
/// of G seen through `view` (no tangents).
#[inline(always)]
fn corner_visit<const S: usize>(
    view: &View,
    id: impl Fn(usize) -> u32,
    values: &[Row<S>],
) -> Row<S> {
    layered(view.origin, &view.layers[..view.n], &id, values)
}

/// The sums one cube's lattice (points `id(p)` of `values`) adds at the
/// new points inside an element of dimension `K ≥ 1` (`(2M − 3)^K` of
/// them, frame order), the cube seen through `view` under `rule`; returns
/// the number of child cells counted.
#[inline(always)]
fn visit<const S: usize, const M: usize, const K: usize, const N: usize>(
    rule: &AxisRule,
    view: &View,
    id: impl Fn(usize) -> u32,
    values: &[Row<S>],
    sum: &mut [Row<S>; N],
) -> f64 {
    let (origin, strides, layers) = (view.origin, view.strides, &view.layers[..view.n]);
    // Reduce the normals onto the element's M^K lattice points.
    let points = M.pow(K as u32);
    let mut grid = [[0.0; S]; N];
    for (i, cell) in grid.iter_mut().enumerate().take(points) {
        let t = [i % M, i / M % M, i / (M * M)];
        let mut base = origin;
        for a in 0..K {
            base += t[a] as i32 * strides[a];
        }
        *cell = layered(base, layers, &id, values);
    }
    if M == 2 {
        // One new point: the tangent weights' product over all points.
        for (i, cell) in grid.iter().enumerate().take(points) {
            let mut w = 1.0;
            for a in 0..K {
                w *= rule.tangent[0][(i >> a) & 1];
            }
            for c in 0..S {
                sum[0][c] += w * cell[c];
            }
        }
    } else {
        // Apply the tangent rows along each axis in turn (3 → 3 points).
        for a in 0..K {
            let st = 3usize.pow(a as u32);
            for i in (0..points).filter(|i| (i / st).is_multiple_of(3)) {
                let v = [grid[i], grid[i + st], grid[i + 2 * st]];
                for (o, row) in rule.tangent.iter().enumerate() {
                    for c in 0..S {
                        grid[i + o * st][c] =
                            row[0] * v[0][c] + row[1] * v[1][c] + row[2] * v[2][c];
                    }
                }
            }
        }
        for (s, cell) in sum.iter_mut().zip(&grid).take(points) {
            for c in 0..S {
                s[c] += cell[c];
            }
        }
    }
    rule.count.powi(K as i32)
}

/// Divides the sums by `count`.
#[inline]
fn divide<const S: usize, const N: usize>(sum: &mut [Row<S>; N], count: f64) {
    let w = 1.0 / count;
    for r in sum {
        for x in r {
            *x *= w;
        }
    }
}

/// One step's evaluation of G's elements.
struct Step<'a, const S: usize, const M: usize> {
    lat: &'a Lattices<'a, M>,
    dims: &'a Dims,
    /// G's incidences when smoothing; none for the plain split.
    around: Option<&'a Around>,
    values: &'a [Row<S>],
    rule: AxisRule,
    views: Views,
}

impl<const S: usize, const M: usize> Step<'_, S, M> {
    /// What the lattice `id` (lattice point → vertex) adds through `view`
    /// at an element of dimension `K`.
    fn through<const K: usize, const N: usize>(
        &self,
        id: impl Fn(usize) -> u32,
        view: &View,
        sum: &mut [Row<S>; N],
    ) -> f64 {
        visit::<S, M, K, N>(&self.rule, view, id, self.values, sum)
    }

    /// What the hexes around an element add, [`Self::through`] each: an
    /// incidence `i` is the hex's local element `i % per_hex` of hex
    /// `i / per_hex`, seen through `view(hex, local)`.
    fn through_hexes<'v, const K: usize, const N: usize>(
        &'v self,
        incidences: &[u32],
        per_hex: u32,
        view: impl Fn(usize, usize) -> &'v View,
        sum: &mut [Row<S>; N],
    ) -> f64 {
        let mut n = 0.0;
        for &i in incidences {
            let (h, local) = ((i / per_hex) as usize, (i % per_hex) as usize);
            n += self.through::<K, N>(|p| self.lat.hex(h, p), view(h, local), sum);
        }
        n
    }

    /// Vertex `v`'s new value.
    fn vertex(&self, v: usize) -> Row<S> {
        let (lat, values) = (&self.lat, self.values);
        let mut sum = [0.0; S];
        let mut n = 0usize;
        let mut add = |r: Row<S>| {
            for c in 0..S {
                sum[c] += r[c];
            }
            n += 1;
        };
        match self.around.map(|a| (a, self.dims.vertex[v])) {
            Some((a, 3)) => {
                for &i in a.vertex_hexes.row(v) {
                    let (h, c) = ((i / 8) as usize, (i % 8) as usize);
                    let f = &self.views.hex_corner[c];
                    add(corner_visit::<S>(f, |p| lat.hex(h, p), values));
                }
            }
            Some((a, 2)) => {
                for &i in a.vertex_quads.row(v) {
                    let q = a.quads[(i / 4) as usize] as usize;
                    let f = &self.views.quad_corner[(i % 4) as usize];
                    add(corner_visit::<S>(f, |p| lat.quad(q, p), values));
                }
            }
            Some((a, 1)) => {
                for &i in a.vertex_segments.row(v) {
                    let e = a.segments[(i / 2) as usize] as usize;
                    let f = &self.views.segment_end[(i % 2) as usize];
                    add(corner_visit::<S>(f, |p| lat.segment(e, p), values));
                }
            }
            _ => {}
        }
        if n == 0 {
            // Corners, the split, and vertices no cell of their dimension
            // holds stay.
            return self.values[v];
        }
        let w = 1.0 / n as f64;
        sum.map(|x| x * w)
    }

    /// Edge `e`'s new values, from its first vertex.
    fn edge(&self, e: usize) -> [Row<S>; 3] {
        let g = self.lat.g;
        let first = g.edges[e][0];
        let mut sum = [[0.0; S]; 3];
        let mut n = 0.0;
        match self.around.map(|a| (a, self.dims.edge[e])) {
            Some((a, 3)) => {
                let view = |h: usize, le| {
                    &self.views.hex_edge[le][hex_edge_orientation(&g.hexes[h], le, first)]
                };
                n += self.through_hexes::<1, 3>(a.edge_hexes.row(e), 12, view, &mut sum);
            }
            Some((a, 2)) => {
                for &i in a.edge_quads.row(e) {
                    let f = a.quads[(i / 4) as usize] as usize;
                    let k = (i % 4) as usize;
                    let frame =
                        &self.views.quad_edge[k][quad_edge_orientation(&g.faces[f], k, first)];
                    n += self.through::<1, _>(|p| self.lat.quad(f, p), frame, &mut sum);
                }
            }
            // A crease edge, and the split: the edge's own lattice.
            _ => {
                n += self.through::<1, _>(|p| self.lat.segment(e, p), &self.views.cube[1], &mut sum)
            }
        }
        divide(&mut sum, n);
        sum
    }

    /// Face `f`'s new values, in its frame.
    fn face(&self, f: usize) -> [Row<S>; 9] {
        let g = self.lat.g;
        let mut sum = [[0.0; S]; 9];
        let mut n = 0.0;
        match self.around.map(|a| (a, self.dims.face[f])) {
            Some((a, 3)) => {
                let view = |h: usize, lf| {
                    let (o, b) = hex_face_orientation(&g.hexes[h], lf, &g.faces[f]);
                    &self.views.hex_face[lf][o][b]
                };
                n += self.through_hexes::<2, 9>(a.face_hexes.row(f), 6, view, &mut sum);
            }
            // A boundary or crease face, and the split: its own lattice.
            _ => n += self.through::<2, _>(|p| self.lat.quad(f, p), &self.views.cube[2], &mut sum),
        }
        divide(&mut sum, n);
        sum
    }

    /// Hex `h`'s new values, in its frame.
    fn cell(&self, h: usize) -> [Row<S>; 27] {
        let mut sum = [[0.0; S]; 27];
        let n = self.through::<3, _>(|p| self.lat.hex(h, p), &self.views.cube[3], &mut sum);
        divide(&mut sum, n);
        sum
    }
}

/// One step of one plane of values (`S` channels per vertex): the next
/// level's rows from the current level's `values`, smoothed by G's `dims`
/// and incidences `around` (none: the plain split). G is the current
/// level for `M = 2` and its parent for `M = 3`. The rows are numbered as
/// the split numbers the next level's vertices.
pub(super) fn step_plane<const S: usize, const M: usize>(
    lat: &Lattices<M>,
    dims: &Dims,
    around: Option<&Around>,
    values: &[Row<S>],
) -> Vec<Row<S>> {
    let g = lat.g;
    let (nv, ne, nf, nh) = (g.num_vertices, g.edges.len(), g.faces.len(), g.hexes.len());
    let rule = if around.is_some() {
        AxisRule::smoothing(M)
    } else {
        AxisRule::split(M)
    };
    let step = Step::<S, M> {
        lat,
        dims,
        around,
        values,
        rule,
        views: Views::new(FrameTable::of(M), &rule),
    };
    const MIN: usize = 256;
    // The first four blocks: G's vertices, then one new vertex per edge,
    // face and cell of G (M = 2), or the vertices of the current level
    // (M = 3).
    let mut out = filled(
        if M == 2 {
            nv + ne + nf + nh
        } else {
            let (v1, e1, f1) = (
                nv + ne + nf + nh,
                2 * ne + 4 * nf + 6 * nh,
                4 * nf + 12 * nh,
            );
            v1 + e1 + f1 + 8 * nh
        },
        [0.0; S],
    );
    let (on_v, rest) = out.split_at_mut(nv);
    let (on_e, rest) = rest.split_at_mut(ne);
    let (on_f, rest) = rest.split_at_mut(nf);
    let (on_c, rest) = rest.split_at_mut(nh);
    on_v.par_iter_mut()
        .enumerate()
        .with_min_len(MIN)
        .for_each(|(v, row)| *row = step.vertex(v));
    if M == 2 {
        on_e.par_iter_mut()
            .enumerate()
            .with_min_len(MIN)
            .for_each(|(e, row)| *row = step.edge(e)[0]);
        on_f.par_iter_mut()
            .enumerate()
            .with_min_len(MIN)
            .for_each(|(f, row)| *row = step.face(f)[0]);
        on_c.par_iter_mut()
            .enumerate()
            .with_min_len(MIN)
            .for_each(|(h, row)| *row = step.cell(h)[0]);
        return out;
    }
    // M = 3: the current level's new vertices follow, in its numbering:
    // edge halves, face-inner and cell-inner edges, face quarters,
    // cell-inner faces, child cells.
    let (halves, rest) = rest.split_at_mut(2 * ne);
    let (face_edges, rest) = rest.split_at_mut(4 * nf);
    let (cell_edges, rest) = rest.split_at_mut(6 * nh);
    let (quarters, rest) = rest.split_at_mut(4 * nf);
    let (cell_faces, children) = rest.split_at_mut(12 * nh);
    on_e.par_iter_mut()
        .zip(halves.par_chunks_mut(2))
        .enumerate()
        .with_min_len(MIN)
        .for_each(|(e, (mid, half))| {
            let r = step.edge(e);
            (half[0], *mid, half[1]) = (r[0], r[1], r[2]);
        });
    on_f.par_iter_mut()
        .zip(face_edges.par_chunks_mut(4))
        .zip(quarters.par_chunks_mut(4))
        .enumerate()
        .with_min_len(MIN)
        .for_each(|(f, ((centre, inner), quarter))| {
            let r = step.face(f);
            *centre = r[4];
            for k in 0..4 {
                inner[k] = r[FACE_INNER_EDGE[k]];
                quarter[k] = r[FACE_QUARTER[k]];
            }
        });
    let cp = &*CELL_POINTS;
    on_c.par_iter_mut()
        .zip(cell_edges.par_chunks_mut(6))
        .zip(cell_faces.par_chunks_mut(12))
        .zip(children.par_chunks_mut(8))
        .enumerate()
        .with_min_len(MIN)
        .for_each(|(h, (((centre, edges), faces), kids))| {
            let r = step.cell(h);
            *centre = r[13];
            for (o, &i) in edges.iter_mut().zip(&cp.inner_edge) {
                *o = r[i];
            }
            for (o, &i) in faces.iter_mut().zip(&cp.inner_face) {
                *o = r[i];
            }
            for (o, &i) in kids.iter_mut().zip(&cp.child) {
                *o = r[i];
            }
        });
    out
}
