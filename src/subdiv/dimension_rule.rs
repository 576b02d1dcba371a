//! Centroid smoothing by the dimension rule, the one implementation shared
//! by the volumetric scheme (MLCS), the quad-surface scheme
//! ([`subdivide_centroid`](super::subdivide_centroid)) and the curve scheme
//! on crease edges.
//!
//! After a split (every new vertex at the centroid of the parent element it
//! was made for), each vertex of dimension d ∈ {1, 2, 3} moves to the
//! uniform average of the centroids of the d-cells of dimension d that
//! contain it: interior vertices average hexes (or quads on a surface),
//! vertices on a boundary surface or crease face average its quads,
//! vertices on a crease curve average its edges' midpoints (giving the
//! cubic B-spline's ¾, ⅛, ⅛), and corners (dimension 0) stay put. Values
//! are flat `f64` rows of `stride` channels (positions and any per-vertex
//! attributes), all moved with the same weights.

use rayon::prelude::*;

use crate::error::try_vec;
use crate::Result;

/// Cells of one dimension in the split mesh: cell `c` is
/// `vertices[c * arity..(c + 1) * arity]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cells<'a> {
    /// The cells' dimension: vertices of this dimension average them.
    pub dim: u8,
    /// Vertices per cell (2 edges, 4 quads, 8 hexes).
    pub arity: usize,
    pub vertices: &'a [u32],
}

/// Writes the centroid of the rows `vertices` of `values` into `out`
/// (`stride` channels).
#[inline]
pub(crate) fn centroid(values: &[f64], stride: usize, vertices: &[u32], out: &mut [f64]) {
    out.fill(0.0);
    for &v in vertices {
        let row = &values[v as usize * stride..][..stride];
        for (o, x) in out.iter_mut().zip(row) {
            *o += x;
        }
    }
    let w = 1.0 / vertices.len() as f64;
    for o in out {
        *o *= w;
    }
}

/// Appends to `values` the centroid of every cell of `arity` vertices in
/// `cells` (the split's new vertices for those parent elements).
pub(crate) fn push_centroids(values: &mut Vec<f64>, stride: usize, arity: usize, cells: &[u32]) {
    let start = values.len();
    let n = cells.len() / arity;
    values.resize(start + n * stride, 0.0);
    let (old, new) = values.split_at_mut(start);
    new.par_chunks_mut(stride)
        .zip(cells.par_chunks(arity))
        .with_min_len(1024)
        .for_each(|(out, cell)| centroid(old, stride, cell, out));
}

/// Accumulates centroids of `cells` (only into vertices of their dimension)
/// into `sum` and `count`, which cover every vertex.
fn accumulate(
    split: &[f64],
    stride: usize,
    vertex_dim: &[u8],
    cells: Cells,
    sum: &mut [f64],
    count: &mut [u32],
) {
    let mut c = vec![0.0; stride];
    for cell in cells.vertices.chunks_exact(cells.arity) {
        centroid(split, stride, cell, &mut c);
        for &v in cell {
            let v = v as usize;
            if vertex_dim[v] == cells.dim {
                count[v] += 1;
                for (s, x) in sum[v * stride..][..stride].iter_mut().zip(&c) {
                    *s += x;
                }
            }
        }
    }
}

/// Centroid smoothing of the split values `split` (rows of `stride`
/// channels, one per vertex, dimensions `vertex_dim`) over the cell groups
/// `groups`: see the module documentation. A vertex no cell of its own
/// dimension contains (a corner) keeps its split value.
pub(crate) fn smooth(
    split: &[f64],
    stride: usize,
    vertex_dim: &[u8],
    groups: &[Cells],
) -> Result<Vec<f64>> {
    let n = vertex_dim.len();
    debug_assert_eq!(split.len(), n * stride);
    let threads = rayon::current_num_threads().max(1);
    // Each worker scatters a contiguous share of every group into its own
    // sums; worker 0's become the result.
    let mut sums: Vec<(Vec<f64>, Vec<u32>)> = Vec::with_capacity(threads);
    for _ in 0..threads {
        sums.push((
            try_vec(n * stride, "smoothing sums")?,
            try_vec(n, "smoothing counts")?,
        ));
    }
    sums.par_iter_mut()
        .enumerate()
        .for_each(|(t, (sum, count))| {
            for g in groups {
                let cells = g.vertices.len() / g.arity;
                let (a, b) = (cells * t / threads, cells * (t + 1) / threads);
                let share = Cells {
                    vertices: &g.vertices[a * g.arity..b * g.arity],
                    ..*g
                };
                accumulate(split, stride, vertex_dim, share, sum, count);
            }
        });
    let (mut out, mut total) = sums.swap_remove(0);
    const BLOCK: usize = 4096;
    out.par_chunks_mut(BLOCK * stride)
        .zip(total.par_chunks_mut(BLOCK))
        .enumerate()
        .for_each(|(b, (out, total))| {
            let v0 = b * BLOCK;
            for (sum, count) in &sums {
                for (o, s) in out.iter_mut().zip(&sum[v0 * stride..]) {
                    *o += s;
                }
                for (o, c) in total.iter_mut().zip(&count[v0..]) {
                    *o += c;
                }
            }
            for (i, (row, &k)) in out.chunks_exact_mut(stride).zip(total.iter()).enumerate() {
                if k == 0 {
                    row.copy_from_slice(&split[(v0 + i) * stride..][..stride]);
                } else {
                    let w = 1.0 / k as f64;
                    for x in row {
                        *x *= w;
                    }
                }
            }
        });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_rule_is_the_cubic_bspline() {
        // A split polyline p0 m0 p1 m1 p2 (dimension 1 inside, corners at
        // the ends): p1 → ¾ p1 + ⅛ (p0 + p2), midpoints stay.
        let split = [0.0, 0.5, 1.0, 3.0, 5.0];
        let order = [0u32, 1, 1, 2, 2, 3, 3, 4];
        let dims = [0, 1, 1, 1, 0];
        let cells = Cells {
            dim: 1,
            arity: 2,
            vertices: &order,
        };
        let out = smooth(&split, 1, &dims, &[cells]).unwrap();
        assert_eq!(out, [0.0, 0.5, 0.75 + 0.625, 3.0, 5.0]);
    }
}
