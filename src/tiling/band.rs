//! Step 5 for a pair of contours that correspond one to one: the band of
//! triangles between them of least total area (Fuchs, Kedem and Uselton's
//! optimal tiling, a shortest path through the toroidal graph of the two
//! rings, from the closest pair of vertices). Each triangle has one edge on
//! one contour and its third vertex on the other, so the band never crosses
//! the slice planes and every contour edge is a band edge.

use crate::memory::try_vec;
use crate::vec3::{cross, length, sub};
use crate::Result;

/// A vertex of the band: lower contour vertex `i`, or upper contour vertex
/// `j`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    Lower(usize),
    Upper(usize),
}

fn area(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    0.5 * length(cross(sub(b, a), sub(c, a)))
}

/// The triangles of the least-area band between the closed rings `lower`
/// and `upper` (vertices in 3D, both in the same rotational sense), each
/// `[a, b, c]` oriented as the rings are: outward for counter-clockwise
/// outer boundaries below counter-clockwise ones above (seen from above),
/// and so for clockwise holes too. `lower.len() + upper.len()` triangles.
pub fn band(lower: &[[f64; 3]], upper: &[[f64; 3]]) -> Result<Vec<[Corner; 3]>> {
    let (m, n) = (lower.len(), upper.len());
    let d2 = |p: [f64; 3]| {
        let d = sub(p, lower[0]);
        d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    };
    let start = (0..n)
        .min_by(|&a, &b| d2(upper[a]).total_cmp(&d2(upper[b])))
        .unwrap_or(0);
    let a = |i: usize| lower[i % m];
    let b = |j: usize| upper[(start + j) % n];
    // cost[i·(n+1) + j]: least area of a band from (0, 0) to (i, j); from[…]:
    // whether the last step advanced on the lower ring.
    let w = n + 1;
    let mut cost: Vec<f64> = try_vec((m + 1) * w, "tiling costs")?;
    let mut lower_step: Vec<bool> = try_vec((m + 1) * w, "tiling steps")?;
    for i in 0..=m {
        for j in 0..=n {
            if i == 0 && j == 0 {
                continue;
            }
            let via_lower = (i > 0).then(|| cost[(i - 1) * w + j] + area(a(i - 1), a(i), b(j)));
            let via_upper = (j > 0).then(|| cost[i * w + j - 1] + area(a(i), b(j), b(j - 1)));
            let (c, step) = match (via_lower, via_upper) {
                (Some(l), Some(u)) if l <= u => (l, true),
                (Some(l), None) => (l, true),
                (_, Some(u)) => (u, false),
                (None, None) => unreachable!("(0, 0) is skipped"),
            };
            cost[i * w + j] = c;
            lower_step[i * w + j] = step;
        }
    }
    let mut triangles = crate::memory::buffer(m + n, "band triangles")?;
    let (mut i, mut j) = (m, n);
    let up = |j: usize| Corner::Upper((start + j) % n);
    let low = |i: usize| Corner::Lower(i % m);
    while i > 0 || j > 0 {
        if lower_step[i * w + j] {
            triangles.push([low(i - 1), low(i), up(j)]);
            i -= 1;
        } else {
            triangles.push([low(i), up(j), up(j - 1)]);
            j -= 1;
        }
    }
    triangles.reverse();
    Ok(triangles)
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
            let n = cross(sub(b, a), sub(c, a));
            let mid = [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0];
            assert!(n[0] * mid[0] + n[1] * mid[1] > 0.0, "{tri:?} faces in");
            total += area(a, b, c);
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
}
