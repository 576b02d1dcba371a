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
//! rows of `S` channels (positions, S = 3; each per-vertex attribute,
//! S = 1), all moved with the same weights.

/// One vertex's values: `S` channels.
pub(crate) type Row<const S: usize> = [f64; S];

/// The centroid of the rows `vertices` of `values`.
#[inline]
pub(crate) fn centroid<const S: usize>(values: &[Row<S>], vertices: &[u32]) -> Row<S> {
    let mut out = [0.0; S];
    mean_of(&mut out, vertices.iter().map(|&v| &values[v as usize]));
    out
}

/// Writes the mean of `rows` into `out`; returns how many there were
/// (`out` is zero when none).
#[inline]
pub(crate) fn mean_of<'a, const S: usize>(
    out: &mut Row<S>,
    rows: impl Iterator<Item = &'a Row<S>>,
) -> usize {
    let mut sum = [0.0; S];
    let mut n = 0;
    for r in rows {
        for k in 0..S {
            sum[k] += r[k];
        }
        n += 1;
    }
    if n > 0 {
        let w = 1.0 / n as f64;
        for x in &mut sum {
            *x *= w;
        }
    }
    *out = sum;
    n
}

/// Turns the corner rows of a `d`-cube (corner c at row Σ bitₐ(c)·2ᵃ) into
/// the centroids of its 2ᵈ children after the multi-linear split (child c,
/// at corner c, at row c), in place. Along each axis a child spans its
/// corner and the midpoint, so its centroid weighs the near corner ¾ and
/// the far one ¼; the weights multiply across axes. This equals the
/// centroid of the child's split vertices for any corner positions.
#[inline]
pub(crate) fn cube_child_centroids<const S: usize>(rows: &mut [Row<S>], d: usize) {
    for a in 0..d {
        let bit = 1 << a;
        for c in (0..1usize << d).filter(|c| c & bit == 0) {
            let (u, v) = (rows[c], rows[c | bit]);
            for k in 0..S {
                rows[c][k] = 0.75 * u[k] + 0.25 * v[k];
                rows[c | bit][k] = 0.25 * u[k] + 0.75 * v[k];
            }
        }
    }
}

/// The centroids of the children of polygon `corners` (rows of `values`)
/// after its bilinear split into quads `[vⱼ, mⱼ, F, mⱼ₋₁]` (mⱼ the midpoint
/// of the edge from vⱼ, F the centroid), child j into `out[j]`. For a quad
/// they equal [`cube_child_centroids`] with d = 2.
pub(crate) fn polygon_child_centroids<const S: usize>(
    values: &[Row<S>],
    corners: &[u32],
    out: &mut [Row<S>],
) {
    let n = corners.len();
    let f = centroid(values, corners);
    let row = |j: usize| &values[corners[j % n] as usize];
    for (j, o) in out.iter_mut().enumerate() {
        let (v, next, prev) = (row(j), row(j + 1), row(j + n - 1));
        for k in 0..S {
            // (v + (v + next)/2 + F + (prev + v)/2) / 4
            o[k] = (2.0 * v[k] + 0.5 * (next[k] + prev[k]) + f[k]) / 4.0;
        }
    }
}

/// The dimension rule along one axis of a cube lattice of `m` points per
/// axis (2: a cell's corners; 3: a cell split once), seen from an element:
/// along its own axes (tangents) the `2m − 3` new points inside it, along
/// the cube's other axes (normals) the one child layer at the element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AxisRule {
    /// Weights of the two lattice layers nearest the element.
    pub normal: [f64; 2],
    /// Row `i`: weights of the `m` lattice points for new point `i + 1`.
    pub tangent: [[f64; 3]; 3],
    /// What one tangent axis adds to the count each value is divided by.
    pub count: f64,
}

impl AxisRule {
    /// Centroid smoothing: normals take the child centroid at the element
    /// (¾, ¼); a tangent point sums the centroids of the two children on
    /// either side of it along the axis, made by [`cube_child_centroids`]
    /// from the split lattice segment each child lies in.
    pub(crate) fn smoothing(m: usize) -> AxisRule {
        let child = |lattice_point: usize, cell: usize| -> f64 {
            // The centroid of child `cell % 2` of segment `cell / 2`, for
            // the value 1 at one lattice point and 0 elsewhere.
            let seg = cell / 2;
            let mut rows = [
                [f64::from(u8::from(seg == lattice_point))],
                [f64::from(u8::from(seg + 1 == lattice_point))],
            ];
            cube_child_centroids(&mut rows, 1);
            rows[cell % 2][0]
        };
        let mut tangent = [[0.0; 3]; 3];
        for (i, row) in tangent.iter_mut().enumerate().take(2 * m - 3) {
            for (p, w) in row.iter_mut().enumerate().take(m) {
                *w = child(p, i) + child(p, i + 1);
            }
        }
        AxisRule {
            normal: [child(0, 0), child(1, 0)],
            tangent,
            count: 2.0,
        }
    }

    /// The multi-linear split: a new point is a lattice point or the
    /// midpoint of two; normals take the element's own layer.
    pub(crate) fn split(m: usize) -> AxisRule {
        let mut tangent = [[0.0; 3]; 3];
        for (i, row) in tangent.iter_mut().enumerate().take(2 * m - 3) {
            let p = i + 1;
            if p % 2 == 0 {
                row[p / 2] = 1.0;
            } else {
                row[p / 2] = 0.5;
                row[p / 2 + 1] = 0.5;
            }
        }
        AxisRule {
            normal: [1.0, 0.0],
            tangent,
            count: 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quad_children_agree_in_both_forms() {
        // An arbitrary (non-planar) quad with one attribute channel.
        let values = [
            [0.0, 0.0, 0.3, 1.0],
            [1.1, 0.1, -0.2, 2.0],
            [0.9, 1.2, 0.4, 3.0],
            [-0.1, 0.8, 0.0, 4.0],
        ];
        let mut polygon = [[0.0; 4]; 4];
        polygon_child_centroids(&values, &[0, 1, 2, 3], &mut polygon);
        // Bit order: corners 0, 1, 3, 2.
        let mut cube = [0usize, 1, 3, 2].map(|v| values[v]);
        cube_child_centroids(&mut cube, 2);
        for (j, b) in [0usize, 1, 3, 2].into_iter().enumerate() {
            for k in 0..4 {
                assert!((polygon[j][k] - cube[b][k]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn axis_rules() {
        let s = AxisRule::smoothing(3);
        assert_eq!(s.normal, [0.75, 0.25]);
        assert_eq!(
            s.tangent,
            [[1.0, 1.0, 0.0], [0.25, 1.5, 0.25], [0.0, 1.0, 1.0]]
        );
        assert_eq!(AxisRule::smoothing(2).tangent[0], [1.0, 1.0, 0.0]);
        let p = AxisRule::split(3);
        assert_eq!(
            p.tangent,
            [[0.5, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.5, 0.5]]
        );
        assert_eq!(AxisRule::split(2).tangent[0], [0.5, 0.5, 0.0]);
    }

    #[test]
    fn curve_children_give_the_cubic_bspline() {
        // The halves of (p, q) have centroids ¾p + ¼q and ¼p + ¾q; a vertex
        // between two crease edges averages its halves' centroids:
        // ¾ v + ⅛ (a + b).
        let mut left = [[1.0], [0.0]];
        let mut right = [[1.0], [5.0]];
        cube_child_centroids(&mut left, 1);
        cube_child_centroids(&mut right, 1);
        let mut v = [0.0];
        assert_eq!(mean_of(&mut v, [&left[0], &right[0]].into_iter()), 2);
        assert_eq!(v[0], 0.75 + 0.125 * 5.0);
    }
}
