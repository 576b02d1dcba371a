//! One MLCS step on values, written straight into the child level's rows
//! by gathering: every child cell's centroid is made once from its parent's
//! corners ([`cube_child_centroids`]), and every new vertex takes the mean
//! of the centroids of the children of dimension-d parent cells around its
//! parent element, d its dimension (the dimension rule), through the
//! parent level's incidences. No split mesh is materialised: the children
//! are known from the parent structurally.

use rayon::prelude::*;

use super::Dims;
use crate::subdiv::dimension_rule::{centroid, cube_child_centroids, mean_of, Row};
use crate::subdiv::hex::tables::{HEX_EDGES, HEX_FACES};
use crate::subdiv::hex::{Children, HexLevel};
use crate::subdiv::topology::{collected, filled};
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

/// Child-cell centroids of `cells` (2^d parent corner rows of `values`
/// each, in bit order), `N = 2^d` rows per cell in bit order.
fn centroids<const S: usize, const N: usize>(
    values: &[Row<S>],
    d: usize,
    cells: impl IndexedParallelIterator<Item = [u32; N]>,
) -> Vec<Row<S>> {
    let per_cell = cells.map(|corners| {
        let mut rows = corners.map(|v| values[v as usize]);
        cube_child_centroids(&mut rows, d);
        rows
    });
    collected(&[], per_cell).into_flattened()
}

/// One smoothing step of one plane of values (`S` channels per vertex):
/// the child level's rows from `level`'s `values` and dimensions.
pub(super) fn smooth_plane<const S: usize>(
    level: &HexLevel,
    dims: &Dims,
    around: &Around,
    values: &[Row<S>],
) -> Vec<Row<S>> {
    let ch = Children::of(level);
    // Hex children in bit order; quad children in bit order of the face
    // cycle (corners 0, 1, 3, 2); segment children in end order.
    let hexes = level.hexes.par_iter().map(|h| BIT_ORDER.map(|i| h[i]));
    let hex_c = centroids(values, 3, hexes);
    let quads = around.quads.par_iter().map(|&f| {
        let q = level.faces[f as usize];
        [q[0], q[1], q[3], q[2]]
    });
    let quad_c = centroids(values, 2, quads);
    let segs = around.segments.par_iter().map(|&e| level.edges[e as usize]);
    let seg_c = centroids(values, 1, segs);
    let hex_row = |h: u32, corner: usize| &hex_c[8 * h as usize + BIT_ORDER[corner]];
    const QUAD_BITS: [usize; 4] = [0, 1, 3, 2];
    let quad_row = |q: u32, k: usize| &quad_c[4 * q as usize + QUAD_BITS[k]];
    let seg_row = |s: u32, end: usize| &seg_c[2 * s as usize + end];
    let mut out = filled(ch.vertices, [0.0; S]);
    let (old, rest) = out.split_at_mut(ch.edge0 as usize);
    let (on_edges, rest) = rest.split_at_mut(level.edges.len());
    let (on_faces, on_cells) = rest.split_at_mut(level.faces.len());
    old.par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(v, row)| {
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
            if n == 0 {
                // Corners, and vertices no cell of their dimension holds
                // (unused by any hex), stay.
                *row = values[v];
            }
        });
    on_edges
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(e, row)| {
            match dims.edge[e] {
                3 => {
                    let hexes = around.edge_hexes.row(e).iter();
                    mean_of(
                        row,
                        hexes.flat_map(|&i| {
                            HEX_EDGES[(i % 12) as usize].map(|c| hex_row(i / 12, c))
                        }),
                    );
                }
                2 => {
                    let quads = around.edge_quads.row(e).iter();
                    mean_of(
                        row,
                        quads.flat_map(|&i| {
                            let (q, k) = (i / 4, (i % 4) as usize);
                            [quad_row(q, k), quad_row(q, (k + 1) % 4)]
                        }),
                    );
                }
                // A crease edge's two halves: their centroids' mean is the midpoint.
                _ => *row = centroid(values, &level.edges[e]),
            }
        });
    on_faces
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(f, row)| {
            if dims.face[f] == 3 {
                let hexes = around.face_hexes.row(f).iter();
                mean_of(
                    row,
                    hexes.flat_map(|&i| HEX_FACES[(i % 6) as usize].map(|c| hex_row(i / 6, c))),
                );
            } else {
                // A dimension-2 face's four quarters: their centroids' mean is
                // the face centroid.
                *row = centroid(values, &level.faces[f]);
            }
        });
    // A hex's eight children: their centroids' mean is its centroid.
    on_cells
        .par_iter_mut()
        .zip(level.hexes.par_iter())
        .with_min_len(1024)
        .for_each(|(row, h)| *row = centroid(values, h));
    out
}

/// One plain split (no smoothing) of one plane of values: the parent's
/// rows, then edge midpoints, face centroids and cell centroids.
pub(super) fn split_plane<const S: usize>(level: &HexLevel, values: &[Row<S>]) -> Vec<Row<S>> {
    let edges = level.edges.par_iter().map(|e| centroid(values, e));
    let faces = level.faces.par_iter().map(|f| centroid(values, f));
    let cells = level.hexes.par_iter().map(|h| centroid(values, h));
    collected(values, edges.chain(faces).chain(cells))
}
