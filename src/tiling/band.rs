//! Step 5 for a pair of rings: the band of triangles between them of
//! least total area (Fuchs, Kedem and Uselton's optimal tiling, a shortest
//! path through the toroidal graph of the two rings, from the closest pair
//! of vertices). Each triangle has one edge on one ring and its third
//! vertex on the other, so the band never crosses the slice planes and
//! every ring edge is a band edge.
//!
//! Large rings are solved coarse to fine (as dynamic time warping is): the
//! path of the rings with every other vertex, refined within a corridor of
//! a few cells about it, so the work grows as (m + n)·corridor instead of
//! m·n. The corridor holds the optimum wherever the coarse path is within
//! its width of the fine one, which similar neighbouring contours give;
//! elsewhere the band is the least-area one within the corridor.

use crate::memory::try_vec;
use crate::Result;

/// A vertex of the band: lower ring vertex `i`, or upper ring vertex `j`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    Lower(usize),
    Upper(usize),
}

/// Rings of up to this many cell pairs are solved in full.
const FULL: usize = 4096;
/// Fine cells kept on either side of the refined coarse path.
const CORRIDOR: usize = 3;

type P = [f64; 3];

fn area(a: P, b: P, c: P) -> f64 {
    let (u, v) = (
        [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
        [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
    );
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
}

/// The triangles of the least-area band between the closed rings `lower`
/// and `upper` (vertices in 3D, both in the same rotational sense), each
/// `[a, b, c]` oriented as the rings are: outward for counter-clockwise
/// outer boundaries below counter-clockwise ones above (seen from above),
/// and so for clockwise holes too. `lower.len() + upper.len()` triangles.
pub fn band(lower: &[P], upper: &[P]) -> Result<Vec<[Corner; 3]>> {
    let (m, n) = (lower.len(), upper.len());
    // Areas are compared on coordinates moved to the first lower vertex and
    // scaled by a power of two to magnitude about 1: exact scaling, so the
    // choices do not depend on the units, and no square overflows.
    let o = lower[0];
    let far = lower
        .iter()
        .chain(upper)
        .flat_map(|p| (0..3).map(move |k| (p[k] - o[k]).abs()))
        .fold(0.0, f64::max);
    let k = if far > 0.0 && far.is_finite() {
        crate::pow2::normalising(far)
    } else {
        0
    };
    let scaled = |p: &P| p.map(|x| crate::pow2::ldexp(x, k));
    let shift = scaled(&o);
    let local = |p: &P| {
        let q = scaled(p);
        [q[0] - shift[0], q[1] - shift[1], q[2] - shift[2]]
    };
    let d2 = |p: &P| {
        let q = local(p);
        q[0] * q[0] + q[1] * q[1] + q[2] * q[2]
    };
    let start = (0..n)
        .min_by(|&a, &b| d2(&upper[a]).total_cmp(&d2(&upper[b])))
        .unwrap_or(0);
    // The rings unrolled from the start pair: m + 1 and n + 1 points.
    let mut a = try_vec::<P>(m + 1, "band ring")?;
    let mut b = try_vec::<P>(n + 1, "band ring")?;
    for i in 0..=m {
        a[i] = local(&lower[i % m]);
    }
    for j in 0..=n {
        b[j] = local(&upper[(start + j) % n]);
    }
    let path = least_path(&a, &b)?;
    let mut triangles = crate::memory::buffer(m + n, "band triangles")?;
    let up = |j: usize| Corner::Upper((start + j) % n);
    let low = |i: usize| Corner::Lower(i % m);
    for w in path.windows(2) {
        let ((i0, j0), (i1, j1)) = (w[0], w[1]);
        triangles.push(if i1 > i0 {
            [low(i0), low(i1), up(j0)]
        } else {
            [low(i0), up(j1), up(j0)]
        });
    }
    Ok(triangles)
}

/// The cells (i, j) of the least-area monotone path from (0, 0) to
/// (a.len() − 1, b.len() − 1): a step in i adds triangle (a[i−1], a[i],
/// b[j]), a step in j adds (a[i], b[j], b[j−1]).
fn least_path(a: &[P], b: &[P]) -> Result<Vec<(usize, usize)>> {
    let (m, n) = (a.len() - 1, b.len() - 1);
    if (m + 1).saturating_mul(n + 1) > FULL && m >= 4 && n >= 4 {
        if let Some(path) = path_within(a, b, &corridor(a, b)?)? {
            return Ok(path);
        }
    }
    let mut full = try_vec::<(usize, usize)>(m + 1, "band rows")?;
    full.fill((0, n));
    Ok(path_within(a, b, &full)?.expect("the full grid reaches every cell"))
}

/// [`least_path`] through the cells of `rows` (row i: j from `rows[i].0`
/// to `rows[i].1`); None when they do not connect the corners.
fn path_within(a: &[P], b: &[P], rows: &[(usize, usize)]) -> Result<Option<Vec<(usize, usize)>>> {
    let (m, n) = (a.len() - 1, b.len() - 1);
    // Cells of row i are j in rows[i].0 ..= rows[i].1, stored from at[i].
    let mut at = try_vec::<usize>(m + 2, "band rows")?;
    for i in 0..=m {
        at[i + 1] = at[i] + rows[i].1 - rows[i].0 + 1;
    }
    let cells = at[m + 1];
    let mut cost = try_vec::<f64>(cells, "tiling costs")?;
    let mut from_lower = try_vec::<bool>(cells, "tiling steps")?;
    let get = |cost: &[f64], i: usize, j: usize| {
        let (lo, hi) = rows[i];
        if j < lo || j > hi {
            f64::INFINITY
        } else {
            cost[at[i] + j - lo]
        }
    };
    for i in 0..=m {
        let (lo, hi) = rows[i];
        for j in lo..=hi {
            let c = at[i] + j - lo;
            if i == 0 && j == 0 {
                cost[c] = 0.0;
                continue;
            }
            let via_lower = if i > 0 {
                get(&cost, i - 1, j) + area(a[i - 1], a[i], b[j])
            } else {
                f64::INFINITY
            };
            let via_upper = if j > lo {
                cost[c - 1] + area(a[i], b[j], b[j - 1])
            } else {
                f64::INFINITY
            };
            // Ties (symmetric quads) alternate with the row, so that a
            // prism's quads are not all split the same way round: a band so
            // twisted bounds a slab no tets fill without a Steiner point
            // (Rambau's generalised Schönhardt prism).
            let lower_first = via_lower < via_upper || (via_lower == via_upper && i % 2 == 0);
            (cost[c], from_lower[c]) = if lower_first {
                (via_lower, true)
            } else {
                (via_upper, false)
            };
        }
    }
    if !get(&cost, m, n).is_finite() {
        return Ok(None);
    }
    let mut path = crate::memory::buffer(m + n + 1, "band path")?;
    let (mut i, mut j) = (m, n);
    path.push((i, j));
    while i > 0 || j > 0 {
        if j == 0 || (i > 0 && from_lower[at[i] + j - rows[i].0]) {
            i -= 1;
        } else {
            j -= 1;
        }
        path.push((i, j));
    }
    path.reverse();
    Ok(Some(path))
}

/// The rows' j ranges about the path of the rings with every other vertex
/// (the last kept), widened by [`CORRIDOR`] cells and made to chain.
fn corridor(a: &[P], b: &[P]) -> Result<Vec<(usize, usize)>> {
    let (m, n) = (a.len() - 1, b.len() - 1);
    // Every other index, the last one kept, and the points there.
    let keep = |len: usize, ring: &[P]| -> Result<(Vec<usize>, Vec<P>)> {
        let mut k = crate::memory::buffer(len / 2 + 2, "coarse band ring")?;
        k.extend((0..=len).step_by(2));
        if k.last() != Some(&len) {
            k.push(len);
        }
        let mut points = crate::memory::buffer(k.len(), "coarse band ring")?;
        points.extend(k.iter().map(|&i| ring[i]));
        Ok((k, points))
    };
    let ((ka, ca), (kb, cb)) = (keep(m, a)?, keep(n, b)?);
    let coarse = least_path(&ca, &cb)?;
    let mut rows = try_vec::<(usize, usize)>(m + 1, "band rows")?;
    rows.fill((usize::MAX, 0));
    let mut widen = |i: usize, j0: usize, j1: usize| {
        let near = i.saturating_sub(CORRIDOR)..=(i + CORRIDOR).min(m);
        for (lo, hi) in &mut rows[near] {
            *lo = (*lo).min(j0.saturating_sub(CORRIDOR));
            *hi = (*hi).max((j1 + CORRIDOR).min(n));
        }
    };
    for w in coarse.windows(2) {
        let ((i0, j0), (i1, j1)) = (w[0], w[1]);
        let (fi0, fi1, fj0, fj1) = (ka[i0], ka[i1], kb[j0], kb[j1]);
        for i in fi0..=fi1 {
            widen(i, fj0, fj1);
        }
    }
    // Monotone bounds, so every row reaches the next.
    for i in 1..=m {
        rows[i].0 = rows[i].0.max(rows[i - 1].0);
    }
    for i in (0..m).rev() {
        rows[i].1 = rows[i].1.min(rows[i + 1].1);
    }
    rows[0].0 = 0;
    rows[m].1 = n;
    for r in &mut rows {
        r.0 = r.0.min(r.1);
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(n: usize, r: f64, z: f64, phase: f64) -> Vec<[f64; 3]> {
        (0..n)
            .map(|k| {
                let t = phase + std::f64::consts::TAU * k as f64 / n as f64;
                [r * t.cos(), r * t.sin(), z]
            })
            .collect()
    }

    #[test]
    fn a_band_between_circles_is_a_closed_strip_facing_out() {
        let (lower, upper) = (circle(12, 1.0, 0.0, 0.0), circle(7, 1.0, 1.0, 0.3));
        let t = band(&lower, &upper).unwrap();
        assert_eq!(t.len(), 19);
        let p = |c: Corner| match c {
            Corner::Lower(i) => lower[i],
            Corner::Upper(j) => upper[j],
        };
        let mut total = 0.0;
        for tri in &t {
            let [a, b, c] = tri.map(p);
            let n = crate::vec3::cross(crate::vec3::sub(b, a), crate::vec3::sub(c, a));
            let mid = [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0];
            assert!(n[0] * mid[0] + n[1] * mid[1] > 0.0, "{tri:?} faces in");
            total += 0.5 * area(a, b, c);
        }
        // Near the lateral area of the unit cylinder of height 1.
        assert!((total - std::f64::consts::TAU).abs() < 0.2, "{total}");
        // Every ring edge appears once, in the ring's direction.
        for (k, ring) in [(12, true), (7, false)] {
            for i in 0..k {
                let (from, to) = if ring {
                    (Corner::Lower(i), Corner::Lower((i + 1) % k))
                } else {
                    (Corner::Upper((i + 1) % k), Corner::Upper(i))
                };
                let uses = t
                    .iter()
                    .filter(|tri| (0..3).any(|e| tri[e] == from && tri[(e + 1) % 3] == to))
                    .count();
                assert_eq!(uses, 1, "edge {from:?} → {to:?}");
            }
        }
    }

    #[test]
    fn the_corridor_finds_the_full_optimum_between_similar_rings() {
        // A 300-gon and a turned, wobbly 280-gon: 84,000 cells, solved
        // coarse to fine; the same least area as the full grid.
        let lower = circle(300, 1.0, 0.0, 0.0);
        let upper: Vec<P> = circle(280, 1.0, 0.3, 0.4)
            .into_iter()
            .enumerate()
            .map(|(k, p)| {
                let r = 1.0 + 0.2 * (5.0 * k as f64 * std::f64::consts::TAU / 280.0).sin();
                [p[0] * r, p[1] * r, p[2]]
            })
            .collect();
        let (mut a, mut b) = (lower.clone(), upper.clone());
        a.push(lower[0]);
        let start = 0;
        b.rotate_left(start);
        b.push(b[0]);
        let total = |path: &[(usize, usize)]| -> f64 {
            path.windows(2)
                .map(|w| {
                    let ((i0, j0), (i1, j1)) = (w[0], w[1]);
                    if i1 > i0 {
                        area(a[i0], a[i1], b[j0])
                    } else {
                        area(a[i0], b[j1], b[j0])
                    }
                })
                .sum()
        };
        let fast = least_path(&a, &b).unwrap();
        let full = path_within(&a, &b, &vec![(0, 280); 301]).unwrap().unwrap();
        assert_eq!(fast.len(), 301 + 280 - 1 + 1);
        assert!((total(&fast) - total(&full)).abs() <= 1e-12 * total(&full));
        // Scale does not change the choice: the same band at 1e-200 and 1e200.
        let t = band(&lower, &upper).unwrap();
        for s in [1e-200, 1e200] {
            let scale = |v: &[P]| v.iter().map(|p| p.map(|x| x * s)).collect::<Vec<_>>();
            assert_eq!(band(&scale(&lower), &scale(&upper)).unwrap(), t);
        }
    }
}
