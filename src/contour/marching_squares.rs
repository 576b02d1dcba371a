//! Marching squares on one axis-aligned slice of a regular [`Grid`]: the
//! level set of the bilinear interpolant's edge crossings at an iso-value,
//! as polylines with one shared vertex per crossed grid edge.
//!
//! Conventions (see the [module conventions](super)):
//! - a sample is above when `value > iso`; the region above iso is the
//!   inside and contours run counter-clockwise around it (outer boundaries
//!   counter-clockwise, holes clockwise) in the slice's in-plane frame
//!   `(u, v)`, chosen so that `(u, v, axis)` is right-handed
//!   ([`slice_frame`]): axis z → (x, y), axis x → (y, z), axis y → (z, x);
//! - coordinates are world units (`origin + index·spacing`); a vertex on the
//!   edge from sample `a` to sample `b` (`a` the lower index) lies at
//!   `p_a + t·(p_b − p_a)`, `t = (iso − f_a)/(f_b − f_a)`, all in f64;
//! - ambiguous squares (corners alternating above and below) are resolved
//!   by [`decider::above_joined`] on the four values relative to iso
//!   (`f64::from(value) − iso`), passed in a canonical order: the above
//!   corner of the lower sample index first, then the others in
//!   counter-clockwise cyclic order. (The test `a·c > b·d` is symmetric
//!   under that cycle and products commute exactly in IEEE arithmetic, so
//!   marching cubes, which sees the same face with the same four values,
//!   makes the same choice bit for bit.)
//!
//! Determinism: vertices are keyed by their grid edge, `(v, u, direction)`
//! lexicographically (the edge's lower sample, v-major, then the u-edge
//! before the v-edge). Open polylines, which start and end on the slice
//! boundary, come first, ordered by their start vertex's key; closed ones
//! follow, ordered by their smallest key, and start at that vertex. A
//! closed polyline lists each vertex once (the last point connects to the
//! first).
//!
//! [`decider::above_joined`]: super::decider::above_joined

use super::decider;
use crate::grid::Grid;
use crate::{Error, Result};

/// A contour of a slice: points `(u, v)` in world units, in order;
/// `closed` when the last point connects back to the first.
#[derive(Debug, Clone, PartialEq)]
pub struct Polyline {
    /// Whether the polyline is a closed loop (else it starts and ends on
    /// the slice boundary).
    pub closed: bool,
    /// The vertices in order, `(u, v)` in the slice's frame.
    pub points: Vec<[f64; 2]>,
}

/// The in-plane axes `(u, v)` of slices normal to `axis`, so that
/// `(u, v, axis)` is right-handed: z → (x, y), x → (y, z), y → (z, x).
/// Errors: `InvalidArgument` for `axis > 2`.
pub fn slice_frame(axis: usize) -> Result<(usize, usize)> {
    match axis {
        0 => Ok((1, 2)),
        1 => Ok((2, 0)),
        2 => Ok((0, 1)),
        _ => Err(Error::invalid(format!(
            "slice axis {axis} is out of range (0 = x, 1 = y, 2 = z)"
        ))),
    }
}

/// Checks the arguments shared by every slice-contouring entry point.
pub(crate) fn check_args(axis: usize, iso: f64) -> Result<(usize, usize)> {
    let frame = slice_frame(axis)?;
    if !iso.is_finite() {
        return Err(Error::invalid(format!("iso-value {iso} is not finite")));
    }
    Ok(frame)
}

/// Contours slice `index` normal to `axis` (0, 1, 2 = x, y, z) of `grid`
/// at `iso`, ordered as the [module documentation](self) states. An
/// iso-value outside the grid's range, or a slice with fewer than 2 samples
/// along u or v, gives no polylines. Errors: `InvalidArgument` for
/// `axis > 2`, `index ≥ dims[axis]` or a non-finite `iso`.
pub fn contour_slice(grid: &Grid, axis: usize, index: usize, iso: f64) -> Result<Vec<Polyline>> {
    check_args(axis, iso)?;
    let n = grid.dims()[axis];
    if index >= n {
        return Err(Error::invalid(format!(
            "slice index {index} is out of range: the grid has {n} slices along axis {axis}"
        )));
    }
    Ok(contour_slice_unchecked(grid, axis, index, iso))
}

/// No vertex (an edge that is not crossed) / no successor.
const NONE: u32 = u32::MAX;

/// The work of [`contour_slice`] on checked arguments.
pub(crate) fn contour_slice_unchecked(
    grid: &Grid,
    axis: usize,
    index: usize,
    iso: f64,
) -> Vec<Polyline> {
    let (ua, va) = slice_frame(axis).expect("checked axis");
    let dims = grid.dims();
    let (nu, nv) = (dims[ua], dims[va]);
    if nu < 2 || nv < 2 {
        return Vec::new();
    }
    let strides = [1, dims[0], dims[0] * dims[1]];
    let base = index * strides[axis];
    let (su, sv) = (strides[ua], strides[va]);
    let values = grid.values();
    // Slice values relative to iso, u-fastest.
    let mut rel = Vec::with_capacity(nu * nv);
    for j in 0..nv {
        let row = base + j * sv;
        rel.extend((0..nu).map(|i| f64::from(values[row + i * su]) - iso));
    }
    let above = |k: usize| rel[k] > 0.0;

    // Vertex ids per crossed edge, assigned in key order (v, u, direction).
    let mut uid = vec![NONE; nu * nv];
    let mut vid = vec![NONE; nu * nv];
    let mut keys: Vec<(u32, bool)> = Vec::new(); // (lower sample, is v-edge)
    for j in 0..nv {
        for i in 0..nu {
            let k = i + nu * j;
            if i + 1 < nu && above(k) != above(k + 1) {
                uid[k] = keys.len() as u32;
                keys.push((k as u32, false));
            }
            if j + 1 < nv && above(k) != above(k + nu) {
                vid[k] = keys.len() as u32;
                keys.push((k as u32, true));
            }
        }
    }
    if keys.is_empty() {
        return Vec::new();
    }

    // Directed segments: next[from] = to, with the above region on the left.
    let mut next = vec![NONE; keys.len()];
    let mut has_in = vec![false; keys.len()];
    let mut link = |from: u32, to: u32| {
        debug_assert!(from != NONE && to != NONE);
        next[from as usize] = to;
        has_in[to as usize] = true;
    };
    for j in 0..nv - 1 {
        for i in 0..nu - 1 {
            // Corners counter-clockwise: c0 (i,j), c1 (i+1,j), c2 (i+1,j+1), c3 (i,j+1);
            // edge e_m runs from c_m to c_(m+1).
            let c = [
                i + nu * j,
                i + 1 + nu * j,
                i + 1 + nu * (j + 1),
                i + nu * (j + 1),
            ];
            let bits = (0..4).fold(0u8, |acc, m| acc | (u8::from(above(c[m])) << m));
            if bits == 0 || bits == 15 {
                continue;
            }
            let e = [uid[c[0]], vid[c[1]], uid[c[3]], vid[c[0]]];
            match bits {
                0b0101 | 0b1010 => {
                    // Ambiguous: e0 and e2 run above → below when c0, c2 are above,
                    // else e1 and e3 do. The above corner of the lower sample
                    // index comes first: c0 or c1.
                    let r = |m: usize| rel[c[m]];
                    let (a0, joined) = if bits == 0b0101 {
                        (0, decider::above_joined(r(0), r(1), r(2), r(3)))
                    } else {
                        (1, decider::above_joined(r(1), r(2), r(3), r(0)))
                    };
                    // Out-edges (above → below) are e_a0, e_(a0+2); in-edges the others.
                    let (o0, o1) = (e[a0], e[a0 + 2]);
                    let (i0, i1) = (e[(a0 + 1) % 4], e[(a0 + 3) % 4]);
                    if joined {
                        // Each out-edge turns to the next edge: the below corner
                        // between them is cut off.
                        link(o0, i0);
                        link(o1, i1);
                    } else {
                        // Each above corner is cut off on its own.
                        link(o0, i1);
                        link(o1, i0);
                    }
                }
                _ => {
                    // One run of above corners: its last corner's edge leaves it
                    // (above → below), the edge before its first corner enters it.
                    let out = (0..4)
                        .find(|&m| bits >> m & 1 == 1 && bits >> ((m + 1) % 4) & 1 == 0)
                        .expect("a mixed square has an above → below edge");
                    let inn = (0..4)
                        .find(|&m| bits >> m & 1 == 0 && bits >> ((m + 1) % 4) & 1 == 1)
                        .expect("a mixed square has a below → above edge");
                    link(e[out], e[inn]);
                }
            }
        }
    }

    // World positions of the vertices, from the lower sample of each edge.
    let origin = grid.origin();
    let spacing = grid.spacing();
    let coord = |a: usize, i: usize| origin[a] + i as f64 * spacing[a];
    let position = |id: u32| -> [f64; 2] {
        let (k, along_v) = keys[id as usize];
        let k = k as usize;
        let (i, j) = (k % nu, k / nu);
        let (kb, ib, jb) = if along_v {
            (k + nu, i, j + 1)
        } else {
            (k + 1, i + 1, j)
        };
        let t = -rel[k] / (rel[kb] - rel[k]);
        let (pu, pv) = (coord(ua, i), coord(va, j));
        let (qu, qv) = (coord(ua, ib), coord(va, jb));
        [pu + t * (qu - pu), pv + t * (qv - pv)]
    };

    let mut visited = vec![false; keys.len()];
    let mut lines = Vec::new();
    let mut trace = |start: u32, closed: bool, visited: &mut Vec<bool>| {
        let mut points = Vec::new();
        let mut v = start;
        while v != NONE && !visited[v as usize] {
            visited[v as usize] = true;
            points.push(position(v));
            v = next[v as usize];
        }
        debug_assert!(!closed || v == start, "closed contours return to the start");
        lines.push(Polyline { closed, points });
    };
    for id in 0..keys.len() as u32 {
        if !has_in[id as usize] {
            trace(id, false, &mut visited);
        }
    }
    for id in 0..keys.len() as u32 {
        if !visited[id as usize] {
            trace(id, true, &mut visited);
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid2(nu: usize, nv: usize, v: &[f32]) -> Grid {
        Grid::new([nu, nv, 1], [0.0; 3], [1.0; 3], v.to_vec()).unwrap()
    }

    #[test]
    fn single_corner_is_a_ccw_diamond() {
        let mut v = vec![0.0f32; 9];
        v[4] = 1.0;
        let lines = contour_slice(&grid2(3, 3, &v), 2, 0, 0.5).unwrap();
        assert_eq!(lines.len(), 1);
        assert!(lines[0].closed);
        let p = &lines[0].points;
        // The smallest key: the v-edge from sample (1, 0).
        assert_eq!(p[0], [1.0, 0.5]);
        let area: f64 = (0..p.len())
            .map(|i| {
                let (a, b) = (p[i], p[(i + 1) % p.len()]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum::<f64>()
            / 2.0;
        assert_eq!(area, 0.5);
    }

    #[test]
    fn open_edge_run() {
        // Above on the right column (x > 0.5): the line runs down, the
        // above region on its left, starting on the top boundary.
        let v = [0.0f32, 1.0, 0.0, 1.0];
        let lines = contour_slice(&grid2(2, 2, &v), 2, 0, 0.5).unwrap();
        assert_eq!(
            lines,
            vec![Polyline {
                closed: false,
                points: vec![[0.5, 1.0], [0.5, 0.0]]
            }]
        );
    }
}
