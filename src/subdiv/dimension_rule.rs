//! Centroid smoothing by the dimension rule, shared by the volumetric
//! scheme (MLCS, for its hexes, boundary and crease-face quads and crease
//! edges) and the quad-surface scheme
//! ([`subdivide_centroid`](super::subdivide_centroid)).
//!
//! After a split (every new vertex at the centroid of the parent element it
//! was made for), each vertex of dimension d ∈ {1, 2, 3} moves to the
//! uniform average of the centroids of the d-cells of dimension d that
//! contain it: interior vertices average hexes (or quads on a surface),
//! vertices on a boundary surface or crease face its quads, vertices on a
//! crease curve its edges' halves (giving the cubic B-spline's ¾, ⅛, ⅛),
//! and corners (dimension 0) stay put. The schemes gather: child-cell
//! centroids come straight from the parent cell's corners
//! ([`cube_child_centroids`], [`polygon_child_centroids`]) and each new
//! vertex takes their [`mean_of`], so no split mesh is built. Values are
//! flat `f64` rows of `stride` channels (positions and any per-vertex
//! attributes), all moved with the same weights.

use rayon::prelude::*;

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

/// Writes the mean of `rows` into `out`; returns how many there were
/// (`out` is zero when none).
#[inline]
pub(crate) fn mean_of<'a>(out: &mut [f64], rows: impl Iterator<Item = &'a [f64]>) -> usize {
    out.fill(0.0);
    let mut n = 0;
    for r in rows {
        for (o, x) in out.iter_mut().zip(r) {
            *o += x;
        }
        n += 1;
    }
    if n > 0 {
        let w = 1.0 / n as f64;
        for o in out {
            *o *= w;
        }
    }
    n
}

/// Turns the corner rows of a `d`-cube (corner c at row Σ bitₐ(c)·2ᵃ) into
/// the centroids of its 2ᵈ children after the multi-linear split (child c,
/// at corner c, at row c), in place. Along each axis a child spans its
/// corner and the midpoint, so its centroid weighs the near corner ¾ and
/// the far one ¼; the weights multiply across axes. This equals the
/// centroid of the child's split vertices for any corner positions.
pub(crate) fn cube_child_centroids(rows: &mut [f64], stride: usize, d: usize) {
    for a in 0..d {
        let bit = 1 << a;
        for c in (0..1usize << d).filter(|c| c & bit == 0) {
            let (lo, hi) = rows.split_at_mut((c | bit) * stride);
            let (x0, x1) = (&mut lo[c * stride..][..stride], &mut hi[..stride]);
            for (p, q) in x0.iter_mut().zip(x1.iter_mut()) {
                let (u, v) = (*p, *q);
                *p = 0.75 * u + 0.25 * v;
                *q = 0.25 * u + 0.75 * v;
            }
        }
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

/// The centroids of the children of polygon `corners` (rows of `values`)
/// after its bilinear split into quads `[vⱼ, mⱼ, F, mⱼ₋₁]` (mⱼ the midpoint
/// of the edge from vⱼ, F the centroid), child j into `out`'s row j. For a
/// quad they equal [`cube_child_centroids`] with d = 2.
pub(crate) fn polygon_child_centroids(
    values: &[f64],
    stride: usize,
    corners: &[u32],
    out: &mut [f64],
) {
    let n = corners.len();
    let mut f = vec![0.0; stride];
    centroid(values, stride, corners, &mut f);
    let row = |j: usize| &values[corners[j % n] as usize * stride..][..stride];
    for (j, o) in out.chunks_exact_mut(stride).enumerate() {
        let (v, next, prev) = (row(j), row(j + 1), row(j + n - 1));
        for k in 0..stride {
            // (v + (v + next)/2 + F + (prev + v)/2) / 4
            o[k] = (2.0 * v[k] + 0.5 * (next[k] + prev[k]) + f[k]) / 4.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quad_children_agree_in_both_forms() {
        // An arbitrary (non-planar) quad, one channel per axis plus one.
        let values = [
            0.0, 0.0, 0.3, 1.0, 1.1, 0.1, -0.2, 2.0, 0.9, 1.2, 0.4, 3.0, -0.1, 0.8, 0.0, 4.0,
        ];
        let mut polygon = [0.0; 16];
        polygon_child_centroids(&values, 4, &[0, 1, 2, 3], &mut polygon);
        // Bit order: corners 0, 1, 3, 2.
        let mut cube = [0.0; 16];
        for (slot, v) in [0usize, 1, 3, 2].into_iter().enumerate() {
            cube[4 * slot..4 * slot + 4].copy_from_slice(&values[4 * v..4 * v + 4]);
        }
        cube_child_centroids(&mut cube, 4, 2);
        for (j, b) in [0usize, 1, 3, 2].into_iter().enumerate() {
            for k in 0..4 {
                assert!((polygon[4 * j + k] - cube[4 * b + k]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn curve_children_give_the_cubic_bspline() {
        // The halves of (p, q) have centroids ¾p + ¼q and ¼p + ¾q; a vertex
        // between two crease edges averages its halves' centroids:
        // ¾ v + ⅛ (a + b).
        let mut left = [1.0, 0.0];
        let mut right = [1.0, 5.0];
        cube_child_centroids(&mut left, 1, 1);
        cube_child_centroids(&mut right, 1, 1);
        let mut v = [0.0];
        assert_eq!(mean_of(&mut v, [&left[..1], &right[..1]].into_iter()), 2);
        assert_eq!(v[0], 0.75 + 0.125 * 5.0);
    }
}
