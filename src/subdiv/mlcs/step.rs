//! One MLCS step on values, written straight into the child level's rows
//! by gathering: every child cell's centroid is made once from its parent's
//! corners ([`cube_child_centroids`]), and every new vertex takes the mean
//! of the centroids of the children of dimension-d parent cells around its
//! parent element, d its dimension (the dimension rule), through the
//! parent level's incidences. No split mesh is materialised: the children
//! are known from the parent structurally.

use rayon::prelude::*;

use super::Dims;
use crate::subdiv::dimension_rule::{cube_child_centroids, mean_of};
use crate::subdiv::hex::tables::{HEX_EDGES, HEX_FACES};
use crate::subdiv::hex::{Children, HexLevel};
use crate::subdiv::topology::filled;
use crate::tet::link::as_atomic;
use std::sync::atomic::Ordering::Relaxed;

/// VTK corner index → bit order (x + 2y + 4z): corners 2, 3 and 6, 7 swap.
const BIT_ORDER: [usize; 8] = [0, 1, 3, 2, 4, 5, 7, 6];

/// Rows of a compressed incidence: row `r` is
/// `items[offsets[r]..offsets[r + 1]]`, each item `K · cell + local`.
pub(super) struct Incidence {
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl Incidence {
    /// Items `K · c + k` of every cell `c` and slot `k < K` in row
    /// `row(c, k)`, sorted within rows (so sums are reproducible).
    pub(super) fn new<const K: usize>(rows: usize, cells: &[[u32; K]]) -> Self {
        let mut offsets = filled(rows + 1, 0u32);
        {
            let counts = as_atomic(&mut offsets[1..]);
            cells.par_iter().with_min_len(4096).for_each(|c| {
                for &r in c {
                    counts[r as usize].fetch_add(1, Relaxed);
                }
            });
        }
        for r in 0..rows {
            offsets[r + 1] += offsets[r];
        }
        let mut items = filled(offsets[rows] as usize, 0u32);
        {
            let mut cursor = offsets[..rows].to_vec();
            let cursor = as_atomic(&mut cursor);
            let slots = as_atomic(&mut items);
            cells
                .par_iter()
                .enumerate()
                .with_min_len(4096)
                .for_each(|(i, c)| {
                    for (k, &r) in c.iter().enumerate() {
                        let s = cursor[r as usize].fetch_add(1, Relaxed);
                        slots[s as usize].store((K * i + k) as u32, Relaxed);
                    }
                });
        }
        crate::subdiv::topology::par_rows_mut(&mut items, &offsets, 1, |_, r| r.sort_unstable());
        Incidence { offsets, items }
    }

    #[inline]
    fn row(&self, r: usize) -> &[u32] {
        &self.items[self.offsets[r] as usize..self.offsets[r + 1] as usize]
    }
}

/// The parent level's incidences the gather reads.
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

/// Child-cell centroids of `cells` (parent corner rows of `values` in
/// `order`, `2^d` per cell), `2^d` rows per cell in bit order.
fn centroids<const N: usize>(
    values: &[f64],
    stride: usize,
    d: usize,
    cells: impl IndexedParallelIterator<Item = [u32; N]>,
) -> Vec<f64> {
    let mut out = filled(cells.len() * N * stride, 0.0);
    out.par_chunks_mut(N * stride)
        .zip(cells)
        .with_min_len(256)
        .for_each(|(rows, corners)| {
            for (slot, &v) in rows.chunks_exact_mut(stride).zip(&corners) {
                slot.copy_from_slice(&values[v as usize * stride..][..stride]);
            }
            cube_child_centroids(rows, stride, d);
        });
    out
}

/// One smoothing step: the child level's values from `level`'s (`values`,
/// `stride` channels) and dimensions, written into `out` (the child
/// level's rows).
pub(super) fn smooth_step(
    level: &HexLevel,
    dims: &Dims,
    around: &Around,
    values: &[f64],
    stride: usize,
    out: &mut [f64],
) {
    let ch = Children::of(level);
    // Hex children in bit order; quad children in face order (face corner
    // k at bits of k along the cycle 0, 1, 3, 2); segment children in end
    // order.
    let hexes = level.hexes.par_iter().map(|h| BIT_ORDER.map(|i| h[i]));
    let hex_c = centroids(values, stride, 3, hexes);
    let quads = around.quads.par_iter().map(|&f| {
        let q = level.faces[f as usize];
        [q[0], q[1], q[3], q[2]]
    });
    let quad_c = centroids(values, stride, 2, quads);
    let segs = around.segments.par_iter().map(|&e| level.edges[e as usize]);
    let seg_c = centroids(values, stride, 1, segs);
    let hex_row =
        |h: u32, corner: usize| &hex_c[(8 * h as usize + BIT_ORDER[corner]) * stride..][..stride];
    const QUAD_BITS: [usize; 4] = [0, 1, 3, 2];
    let quad_row = |q: u32, k: usize| &quad_c[(4 * q as usize + QUAD_BITS[k]) * stride..][..stride];
    let seg_row = |s: u32, end: usize| &seg_c[(2 * s as usize + end) * stride..][..stride];
    out.par_chunks_mut(stride)
        .enumerate()
        .with_min_len(1024)
        .for_each(|(w, row)| {
            let w32 = w as u32;
            if w32 < ch.edge0 {
                let v = w;
                let n = match dims.vertex[v] {
                    3 => mean_of(
                        row,
                        around
                            .vertex_hexes
                            .row(v)
                            .iter()
                            .map(|&i| hex_row(i / 8, (i % 8) as usize)),
                    ),
                    2 => mean_of(
                        row,
                        around
                            .vertex_quads
                            .row(v)
                            .iter()
                            .map(|&i| quad_row(i / 4, (i % 4) as usize)),
                    ),
                    1 => mean_of(
                        row,
                        around
                            .vertex_segments
                            .row(v)
                            .iter()
                            .map(|&i| seg_row(i / 2, (i % 2) as usize)),
                    ),
                    _ => 0,
                };
                if dims.vertex[v] == 0 || n == 0 {
                    // Corners, and vertices no cell of their dimension
                    // holds (unused by any hex), stay.
                    row.copy_from_slice(&values[v * stride..][..stride]);
                }
            } else if w32 < ch.face0 {
                let e = (w32 - ch.edge0) as usize;
                let _ = match dims.edge[e] {
                    3 => mean_of(
                        row,
                        around.edge_hexes.row(e).iter().flat_map(|&i| {
                            let (h, le) = (i / 12, (i % 12) as usize);
                            HEX_EDGES[le].map(|c| hex_row(h, c))
                        }),
                    ),
                    2 => mean_of(
                        row,
                        around.edge_quads.row(e).iter().flat_map(|&i| {
                            let (q, k) = (i / 4, (i % 4) as usize);
                            [quad_row(q, k), quad_row(q, (k + 1) % 4)]
                        }),
                    ),
                    _ => {
                        let [a, b] = level.edges[e];
                        mean_of(
                            row,
                            [a, b]
                                .iter()
                                .map(|&v| &values[v as usize * stride..][..stride]),
                        )
                    }
                };
            } else if w32 < ch.cell0 {
                let f = (w32 - ch.face0) as usize;
                let _ = if dims.face[f] == 3 {
                    mean_of(
                        row,
                        around.face_hexes.row(f).iter().flat_map(|&i| {
                            let (h, lf) = (i / 6, (i % 6) as usize);
                            HEX_FACES[lf].map(|c| hex_row(h, c))
                        }),
                    )
                } else {
                    mean_of(
                        row,
                        level.faces[f]
                            .iter()
                            .map(|&v| &values[v as usize * stride..][..stride]),
                    )
                };
            } else {
                let h = (w32 - ch.cell0) as usize;
                mean_of(
                    row,
                    level.hexes[h]
                        .iter()
                        .map(|&v| &values[v as usize * stride..][..stride]),
                );
            }
        });
}
