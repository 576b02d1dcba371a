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
//!   counter-clockwise cyclic order. (The test `a·c > b·d` does not depend
//!   on which above corner comes first or on the direction around the
//!   square, as IEEE products commute exactly, so marching cubes, which
//!   sees the same face with the same four values, makes the same choice
//!   bit for bit.)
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

/// Offsets (Δu, Δv) of a square's corners c0..c3, counter-clockwise.
const CORNERS: [(usize, usize); 4] = [(0, 0), (1, 0), (1, 1), (0, 1)];

/// No vertex / no successor.
const NONE: usize = usize::MAX;

/// Working arrays of [`contour_slice_with`], reused across the slices a
/// thread contours (every entry read is written first for the slice at hand).
#[derive(Default)]
pub(crate) struct Scratch {
    /// 1 where the sample is above iso, u-fastest.
    above: Vec<u8>,
    /// Vertex id of the crossed u-edge / v-edge from each sample.
    uid: Vec<usize>,
    vid: Vec<usize>,
    /// Per vertex: its edge key `2·sample + (1 for a v-edge)`, successor,
    /// whether it has a predecessor, whether it has been traced.
    keys: Vec<usize>,
    next: Vec<usize>,
    has_in: Vec<bool>,
    visited: Vec<bool>,
}

/// The largest f32 ≤ `iso`: for every f32 `v`, `f64::from(v) > iso` exactly
/// when `v > f32_threshold(iso)` (if iso is an f32 it is its own threshold;
/// otherwise no f32 lies between the threshold and iso).
fn f32_threshold(iso: f64) -> f32 {
    let c = iso as f32;
    if f64::from(c) > iso {
        c.next_down()
    } else {
        c
    }
}

/// Eight consecutive bytes of `a` from `k`.
#[inline]
fn word(a: &[u8], k: usize) -> u64 {
    u64::from_le_bytes(a[k..k + 8].try_into().expect("8 bytes"))
}

/// The work of [`contour_slice`] on checked arguments.
pub(crate) fn contour_slice_unchecked(
    grid: &Grid,
    axis: usize,
    index: usize,
    iso: f64,
) -> Vec<Polyline> {
    contour_slice_with(grid, axis, index, iso, &mut Scratch::default())
}

/// [`contour_slice_unchecked`] with caller-provided working arrays.
pub(crate) fn contour_slice_with(
    grid: &Grid,
    axis: usize,
    index: usize,
    iso: f64,
    s: &mut Scratch,
) -> Vec<Polyline> {
    let (ua, va) = slice_frame(axis).expect("checked axis");
    let dims = grid.dims();
    let (nu, nv) = (dims[ua], dims[va]);
    if nu < 2 || nv < 2 {
        return Vec::new();
    }
    let n = nu * nv;
    let strides = [1, dims[0], dims[0] * dims[1]];
    let base = index * strides[axis];
    let (su, sv) = (strides[ua], strides[va]);
    let values = grid.values();
    // The value of slice sample (i, j) relative to iso (above ⇔ rel > 0 ⇔
    // value > iso: distinct doubles never subtract to 0).
    let rel = |i: usize, j: usize| f64::from(values[base + i * su + j * sv]) - iso;

    // Above flags, compared in f32 (vectorises twice as wide; exact, see
    // `f32_threshold`).
    let t = f32_threshold(iso);
    let a = &mut s.above;
    a.clear();
    for j in 0..nv {
        let row = base + j * sv;
        if su == 1 {
            a.extend(values[row..row + nu].iter().map(|&v| u8::from(v > t)));
        } else {
            a.extend((0..nu).map(|i| u8::from(values[row + i * su] > t)));
        }
    }
    let a = &s.above[..];

    // Vertex ids per crossed edge, assigned in key order (v, u, direction);
    // runs of 8 samples with no crossed edge are skipped a word at a time.
    if s.uid.len() < n {
        s.uid.resize(n, NONE);
        s.vid.resize(n, NONE);
    }
    s.keys.clear();
    for j in 0..nv {
        let up = j + 1 < nv;
        let mut i = 0;
        while i < nu {
            let k = i + nu * j;
            if i + 9 <= nu {
                let w = word(a, k);
                if w == word(a, k + 1) && (!up || w == word(a, k + nu)) {
                    i += 8;
                    continue;
                }
            }
            if i + 1 < nu && a[k] != a[k + 1] {
                s.uid[k] = s.keys.len();
                s.keys.push(2 * k);
            }
            if up && a[k] != a[k + nu] {
                s.vid[k] = s.keys.len();
                s.keys.push(2 * k + 1);
            }
            i += 1;
        }
    }
    let nverts = s.keys.len();
    if nverts == 0 {
        return Vec::new();
    }

    // Directed segments: next[from] = to, with the above region on the left.
    s.next.clear();
    s.next.resize(nverts, NONE);
    s.has_in.clear();
    s.has_in.resize(nverts, false);
    let (uid, vid) = (&s.uid[..], &s.vid[..]);
    let (next, has_in) = (&mut s.next, &mut s.has_in);
    let mut link = |from: usize, to: usize| {
        next[from] = to;
        has_in[to] = true;
    };
    for j in 0..nv - 1 {
        let mut i = 0;
        while i + 1 < nu {
            let k = i + nu * j;
            if i + 9 <= nu {
                let w = word(a, k);
                if w == word(a, k + 1) && w == word(a, k + nu) && w == word(a, k + nu + 1) {
                    i += 8;
                    continue;
                }
            }
            i += 1;
            // Corners counter-clockwise: c0 (i,j), c1 (i+1,j), c2 (i+1,j+1), c3 (i,j+1);
            // edge e_m runs from c_m to c_(m+1).
            let c = [k, k + 1, k + 1 + nu, k + nu];
            let bits = a[c[0]] | a[c[1]] << 1 | a[c[2]] << 2 | a[c[3]] << 3;
            if bits == 0 || bits == 15 {
                continue;
            }
            // Only the crossed ones among these are read.
            let e = [uid[c[0]], vid[c[1]], uid[c[3]], vid[c[0]]];
            match bits {
                0b0101 | 0b1010 => {
                    // Ambiguous: e0 and e2 run above → below when c0, c2 are above,
                    // else e1 and e3 do. The above corner of the lower sample
                    // index comes first: c0 or c1.
                    let r = |m: usize| rel(i - 1 + CORNERS[m].0, j + CORNERS[m].1);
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
    let coord = |ax: usize, i: usize| origin[ax] + i as f64 * spacing[ax];
    let keys = &s.keys[..];
    let position = |id: usize| -> [f64; 2] {
        let (k, along_v) = (keys[id] / 2, keys[id] % 2 == 1);
        let (i, j) = (k % nu, k / nu);
        let (ib, jb) = if along_v { (i, j + 1) } else { (i + 1, j) };
        let (fa, fb) = (rel(i, j), rel(ib, jb));
        let t = -fa / (fb - fa);
        let (pu, pv) = (coord(ua, i), coord(va, j));
        let (qu, qv) = (coord(ua, ib), coord(va, jb));
        [pu + t * (qu - pu), pv + t * (qv - pv)]
    };

    // Open polylines from their first vertex (no predecessor), in key order;
    // then closed ones from their smallest key.
    let (next, has_in) = (&s.next[..], &s.has_in[..]);
    let visited = &mut s.visited;
    visited.clear();
    visited.resize(nverts, false);
    let mut lines = Vec::new();
    let mut trace = |start: usize, closed: bool, visited: &mut Vec<bool>| {
        let mut points = Vec::new();
        let mut v = start;
        while v != NONE && !visited[v] {
            visited[v] = true;
            points.push(position(v));
            v = next[v];
        }
        debug_assert!(!closed || v == start, "closed contours return to the start");
        lines.push(Polyline { closed, points });
    };
    for (id, _) in has_in.iter().enumerate().filter(|(_, &h)| !h) {
        trace(id, false, visited);
    }
    for id in 0..nverts {
        if !visited[id] {
            trace(id, true, visited);
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f32_threshold_agrees_with_f64_comparison() {
        let isos = [
            0.5,
            0.1,
            -0.1,
            1.0 / 3.0,
            0.0,
            -0.0,
            1e-45,
            -1e-45,
            1e-300,
            -1e-300,
            3.5e38,
            -3.5e38,
            f64::from(f32::MAX),
            f64::from(f32::MIN),
            f64::MAX,
            f64::MIN,
        ];
        for iso in isos {
            let t = f32_threshold(iso);
            let c = iso as f32;
            let near = [
                c.next_down().next_down(),
                c.next_down(),
                c,
                c.next_up(),
                c.next_up().next_up(),
                0.0,
                -0.0,
                f32::MAX,
                f32::MIN,
            ];
            for v in near.into_iter().filter(|v| v.is_finite()) {
                assert_eq!(v > t, f64::from(v) > iso, "v {v:e}, iso {iso:e}, t {t:e}");
            }
        }
    }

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
