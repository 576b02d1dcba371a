//! Curve subdivision of open and closed polylines in any dimension: the
//! uniform cubic B-spline (Lane–Riesenfeld: midpoint insertion, then the
//! (1/4, 1/2, 1/4) smoothing of the old vertices) and the interpolating
//! 4-point scheme of Dyn, Levin and Gregory. Points are `components` f64
//! values each, stored one after the other. The rules are in
//! `docs/curves.md`.

use crate::{Error, Result};

/// The 4-point scheme's tension that reproduces cubic polynomials
/// (the mask (−1, 9, 9, −1)/16).
pub const FOUR_POINT_TENSION: f64 = 1.0 / 16.0;

/// A curve subdivision scheme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CurveScheme {
    /// Uniform cubic B-spline: old vertex (1/8, 6/8, 1/8), new vertex at
    /// the edge midpoint (1/2, 1/2). Open ends stay where they are (the
    /// boundary crease rule of OpenSubdiv's boundary curves).
    BSpline,
    /// The interpolating 4-point scheme with tension `w` (0 ≤ w < 1/4;
    /// [`FOUR_POINT_TENSION`] = 1/16 is the classic one): old vertices stay,
    /// the new vertex between p1 and p2 is (1/2 + w)(p1 + p2) − w(p0 + p3).
    FourPoint(f64),
}

impl CurveScheme {
    /// The classic 4-point scheme, w = 1/16.
    pub fn four_point() -> Self {
        CurveScheme::FourPoint(FOUR_POINT_TENSION)
    }
}

/// Output points at most (the 32-bit index limit used by every mesh).
const MAX_POINTS: u128 = u32::MAX as u128;

/// The point count after `levels` refinements of `n` points: closed curves
/// double, open ones go from n to 2n − 1. Errors when the result would
/// exceed 2³² − 1 points.
fn refined_count(n: usize, closed: bool, levels: usize) -> Result<usize> {
    let base = if closed { n } else { n.saturating_sub(1) } as u128;
    let extra = u128::from(!closed && n > 0);
    if base == 0 || levels == 0 {
        return Ok(n);
    }
    match levels < 64 && (base << levels) + extra <= MAX_POINTS {
        true => Ok(((base << levels) + extra) as usize),
        false => Err(Error::invalid(format!(
            "{levels} levels of subdivision of {n} points would make more than 2^32 - 1 points"
        ))),
    }
}

/// The number of points [`subdivide_curve`] returns for these arguments,
/// after the same checks (errors as there, without allocating).
pub fn curve_output_points(
    points: &[f64],
    components: usize,
    closed: bool,
    scheme: CurveScheme,
    levels: usize,
) -> Result<usize> {
    let n = check(points, components, closed)?;
    check_scheme(scheme)?;
    refined_count(n, closed, levels)
}

/// Checks a polyline and returns its point count.
fn check(points: &[f64], components: usize, closed: bool) -> Result<usize> {
    if components == 0 {
        return Err(Error::invalid("components is 0"));
    }
    if !points.len().is_multiple_of(components) {
        return Err(Error::invalid(format!(
            "{} values are not a whole number of points of {components} components",
            points.len()
        )));
    }
    let n = points.len() / components;
    let least = if closed { 3 } else { 2 };
    if n < least {
        return Err(Error::invalid(format!(
            "{} curve of {n} points: at least {least} are needed",
            if closed { "a closed" } else { "an open" }
        )));
    }
    if let Some(i) = points.iter().position(|v| !v.is_finite()) {
        return Err(Error::invalid(format!(
            "point {} has a non-finite component {}",
            i / components,
            points[i]
        )));
    }
    Ok(n)
}

fn check_scheme(scheme: CurveScheme) -> Result<()> {
    match scheme {
        CurveScheme::FourPoint(w) if !(0.0..0.25).contains(&w) => Err(Error::invalid(format!(
            "4-point tension {}: expected 0 <= w < 1/4",
            crate::error::Num(w)
        ))),
        _ => Ok(()),
    }
}

/// Subdivides a polyline `levels` times. `points` holds the points'
/// `components` values one point after the other; a closed curve joins its
/// last point to its first. The result has the same layout: closed curves
/// go from n to 2n points per level, open ones from n to 2n − 1, with the
/// old (or, for the B-spline, smoothed old) vertices at even positions and
/// the new ones between them.
///
/// Errors (`InvalidArgument`): `components` 0 or not dividing the values,
/// fewer than 2 points (open) or 3 (closed), a non-finite value, a 4-point
/// tension outside [0, 1/4), more than 2³² − 1 output points (checked
/// before allocating); `OutOfMemory`.
pub fn subdivide_curve(
    points: &[f64],
    components: usize,
    closed: bool,
    scheme: CurveScheme,
    levels: usize,
) -> Result<Vec<f64>> {
    let total = curve_output_points(points, components, closed, scheme, levels)?;
    let len = total
        .checked_mul(components)
        .ok_or_else(|| Error::invalid("the refined curve's size overflows"))?;
    let mut cur = reserve(len)?;
    cur.extend_from_slice(points);
    let mut next = reserve(len)?;
    for _ in 0..levels {
        next.clear();
        match scheme {
            CurveScheme::BSpline => bspline_step(&cur, components, closed, &mut next),
            CurveScheme::FourPoint(w) => four_point_step(&cur, components, closed, w, &mut next),
        }
        std::mem::swap(&mut cur, &mut next);
    }
    Ok(cur)
}

/// The limit positions of the cubic B-spline's control points (any level):
/// (p_{i−1} + 4 p_i + p_{i+1})/6, and for an open curve its two end points
/// themselves. Errors as for [`subdivide_curve`].
pub fn bspline_limit(points: &[f64], components: usize, closed: bool) -> Result<Vec<f64>> {
    let n = check(points, components, closed)?;
    let mut out = reserve(points.len())?;
    let p = |i: usize| &points[i * components..(i + 1) * components];
    for i in 0..n {
        if !closed && (i == 0 || i == n - 1) {
            out.extend_from_slice(p(i));
            continue;
        }
        let (a, b, c) = (p((i + n - 1) % n), p(i), p((i + 1) % n));
        out.extend((0..components).map(|k| (a[k] + 4.0 * b[k] + c[k]) / 6.0));
    }
    Ok(out)
}

fn reserve(len: usize) -> Result<Vec<f64>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| Error::out_of_memory(format!("cannot allocate {len} values for the curve")))?;
    Ok(v)
}

/// One B-spline level: even (1, 6, 1)/8 (ends of open curves kept), odd
/// (1, 1)/2.
fn bspline_step(cur: &[f64], c: usize, closed: bool, out: &mut Vec<f64>) {
    let n = cur.len() / c;
    let p = |i: usize| &cur[i * c..(i + 1) * c];
    for i in 0..n {
        if !closed && (i == 0 || i == n - 1) {
            out.extend_from_slice(p(i));
        } else {
            let (a, b, d) = (p((i + n - 1) % n), p(i), p((i + 1) % n));
            out.extend((0..c).map(|k| 0.125 * a[k] + 0.75 * b[k] + 0.125 * d[k]));
        }
        if closed || i + 1 < n {
            let (b, d) = (p(i), p((i + 1) % n));
            out.extend((0..c).map(|k| 0.5 * (b[k] + d[k])));
        }
    }
}

/// One 4-point level. Open curves get a ghost point beyond each end: the
/// extrapolation of the polynomial through the nearest min(n, 4) points
/// (for four or more, p₋₁ = 4p₀ − 6p₁ + 4p₂ − p₃), so that with w = 1/16
/// the first new point is (5p₀ + 15p₁ − 5p₂ + p₃)/16, the value of the
/// cubic through p₀ … p₃.
fn four_point_step(cur: &[f64], c: usize, closed: bool, w: f64, out: &mut Vec<f64>) {
    let n = cur.len() / c;
    let p = |i: usize| &cur[i * c..(i + 1) * c];
    // Ghosts before the first point and after the last (open curves).
    let ghost = |q: [&[f64]; 4], k: usize| -> f64 {
        match n {
            2 => 2.0 * q[0][k] - q[1][k],
            3 => 3.0 * q[0][k] - 3.0 * q[1][k] + q[2][k],
            _ => 4.0 * q[0][k] - 6.0 * q[1][k] + 4.0 * q[2][k] - q[3][k],
        }
    };
    let at = |i: usize| p(i.min(n - 1));
    let (mut head, mut tail) = (Vec::new(), Vec::new());
    if !closed {
        head = (0..c)
            .map(|k| ghost([p(0), p(1), at(2), at(3)], k))
            .collect();
        let r = |j: usize| p(n - 1 - j.min(n - 1));
        tail = (0..c).map(|k| ghost([r(0), r(1), r(2), r(3)], k)).collect();
    }
    let point = |i: isize| -> &[f64] {
        if closed {
            p(i.rem_euclid(n as isize) as usize)
        } else if i < 0 {
            &head
        } else if i as usize >= n {
            &tail
        } else {
            p(i as usize)
        }
    };
    let (a, b) = (0.5 + w, -w);
    for i in 0..n {
        out.extend_from_slice(p(i));
        if closed || i + 1 < n {
            let i = i as isize;
            let (q0, q1, q2, q3) = (point(i - 1), point(i), point(i + 1), point(i + 2));
            out.extend((0..c).map(|k| a * (q1[k] + q2[k]) + b * (q0[k] + q3[k])));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The uniform cubic B-spline of the (periodic) control polygon at
    /// parameter u (knot units).
    fn bspline_at(ctrl: &[[f64; 2]], u: f64) -> [f64; 2] {
        let n = ctrl.len() as isize;
        let i = u.floor() as isize;
        let t = u - i as f64;
        let b = [
            (1.0 - t).powi(3) / 6.0,
            (3.0 * t.powi(3) - 6.0 * t * t + 4.0) / 6.0,
            (-3.0 * t.powi(3) + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
            t.powi(3) / 6.0,
        ];
        let mut out = [0.0; 2];
        for (j, bj) in b.iter().enumerate() {
            let p = ctrl[(i - 1 + j as isize).rem_euclid(n) as usize];
            out[0] += bj * p[0];
            out[1] += bj * p[1];
        }
        out
    }

    fn flat(p: &[[f64; 2]]) -> Vec<f64> {
        p.iter().flatten().copied().collect()
    }

    #[test]
    fn closed_bspline_limits_lie_on_the_analytic_curve() {
        let ctrl = [[0.0, 0.0], [3.0, 0.5], [4.0, 2.0], [2.0, 4.0], [-1.0, 2.5]];
        let pts = flat(&ctrl);
        for levels in 0..6 {
            let refined = subdivide_curve(&pts, 2, true, CurveScheme::BSpline, levels).unwrap();
            assert_eq!(refined.len(), (2 * 5) << levels);
            let limit = bspline_limit(&refined, 2, true).unwrap();
            let scale = (1u64 << levels) as f64;
            for (j, l) in limit.chunks(2).enumerate() {
                let exact = bspline_at(&ctrl, j as f64 / scale);
                assert!(
                    (l[0] - exact[0]).abs() < 1e-14 && (l[1] - exact[1]).abs() < 1e-14,
                    "level {levels} vertex {j}: {l:?} vs {exact:?}"
                );
            }
        }
    }

    #[test]
    fn closed_bspline_polygon_converges_to_the_curve() {
        let ctrl = [[0.0, 0.0], [3.0, 0.5], [4.0, 2.0], [2.0, 4.0], [-1.0, 2.5]];
        let mut last = f64::INFINITY;
        for levels in 1..8 {
            let r = subdivide_curve(&flat(&ctrl), 2, true, CurveScheme::BSpline, levels).unwrap();
            let scale = (1u64 << levels) as f64;
            let err = r
                .chunks(2)
                .enumerate()
                .map(|(j, p)| {
                    let e = bspline_at(&ctrl, j as f64 / scale);
                    (p[0] - e[0]).hypot(p[1] - e[1])
                })
                .fold(0.0, f64::max);
            // The control points approach the curve like 4^-levels.
            assert!(err < last / 3.5, "level {levels}: {err} after {last}");
            last = err;
        }
        assert!(last < 1e-3);
    }

    #[test]
    fn bspline_masks_by_hand() {
        // Open: ends fixed, even (1, 6, 1)/8, odd midpoints.
        let r = subdivide_curve(&[0.0, 8.0, 0.0, 16.0], 1, false, CurveScheme::BSpline, 1).unwrap();
        assert_eq!(r, vec![0.0, 4.0, 6.0, 4.0, 3.0, 8.0, 16.0]);
        // Closed triangle of scalars.
        let r = subdivide_curve(&[0.0, 8.0, 16.0], 1, true, CurveScheme::BSpline, 1).unwrap();
        assert_eq!(r, vec![3.0, 4.0, 8.0, 12.0, 13.0, 8.0]);
        let l = bspline_limit(&[0.0, 6.0, 12.0, 6.0], 1, false).unwrap();
        assert_eq!(l, vec![0.0, 6.0, 10.0, 6.0]);
    }

    #[test]
    fn open_bspline_is_the_curve_of_the_reflected_polygon() {
        // The end rule equals extending the polygon by p₋ₖ = 2p₀ − pₖ.
        let ctrl = [[0.0, 0.0], [1.0, 2.0], [3.0, 2.5], [4.0, 0.5], [6.0, 1.0]];
        let n = ctrl.len();
        let mut ext: Vec<[f64; 2]> = (1..4)
            .rev()
            .map(|k| [2.0 * ctrl[0][0] - ctrl[k][0], 2.0 * ctrl[0][1] - ctrl[k][1]])
            .collect();
        ext.extend_from_slice(&ctrl);
        ext.extend((1..4).map(|k| {
            let (e, p) = (ctrl[n - 1], ctrl[n - 1 - k]);
            [2.0 * e[0] - p[0], 2.0 * e[1] - p[1]]
        }));
        for levels in 1..5 {
            let r = subdivide_curve(&flat(&ctrl), 2, false, CurveScheme::BSpline, levels).unwrap();
            let limit = bspline_limit(&r, 2, false).unwrap();
            let scale = (1u64 << levels) as f64;
            for (j, l) in limit.chunks(2).enumerate() {
                // ext is long enough that its periodic wrap is never reached.
                let e = bspline_at(&ext, 3.0 + j as f64 / scale);
                assert!((l[0] - e[0]).abs() < 1e-13 && (l[1] - e[1]).abs() < 1e-13);
            }
            assert_eq!(&r[..2], &flat(&ctrl)[..2]);
            assert_eq!(&r[r.len() - 2..], &flat(&ctrl)[2 * n - 2..]);
        }
    }

    fn cubic(t: f64) -> [f64; 3] {
        [
            t,
            0.5 * t * t * t - 2.0 * t * t + t - 1.0,
            -t * t * t + 0.25 * t,
        ]
    }

    #[test]
    fn four_point_reproduces_cubics_open_and_closed() {
        let n = 7;
        let pts: Vec<f64> = (0..n).flat_map(|i| cubic(i as f64 * 0.5)).collect();
        for levels in 1..5 {
            let r = subdivide_curve(&pts, 3, false, CurveScheme::four_point(), levels).unwrap();
            let m = (n - 1) << levels;
            assert_eq!(r.len(), 3 * (m + 1));
            for (j, p) in r.chunks(3).enumerate() {
                let e = cubic(0.5 * j as f64 / (1u64 << levels) as f64);
                for k in 0..3 {
                    assert!((p[k] - e[k]).abs() < 1e-14, "{levels} {j}: {p:?} {e:?}");
                }
            }
            // The old points are kept exactly.
            for i in 0..n {
                assert_eq!(&r[3 * (i << levels)..][..3], &pts[3 * i..][..3]);
            }
        }
        // Closed: a periodic sampling of a cubic is not a cubic, but the
        // interior of one period is: check points whose stencils do not wrap.
        let r = subdivide_curve(&pts, 3, true, CurveScheme::four_point(), 1).unwrap();
        for i in 1..n - 2 {
            let e = cubic(0.5 * (i as f64 + 0.5));
            for k in 0..3 {
                assert!((r[3 * (2 * i + 1) + k] - e[k]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn four_point_end_rule_by_hand() {
        let r = subdivide_curve(
            &[1.0, 2.0, 4.0, 8.0],
            1,
            false,
            CurveScheme::four_point(),
            1,
        )
        .unwrap();
        assert_eq!(r[1], (5.0 + 30.0 - 20.0 + 8.0) / 16.0);
        assert_eq!(r[5], (5.0 * 8.0 + 15.0 * 4.0 - 5.0 * 2.0 + 1.0) / 16.0);
        assert_eq!(r[3], (-1.0 + 18.0 + 36.0 - 8.0) / 16.0);
        // Two points: midpoints; three: the quadratic through them.
        let r = subdivide_curve(&[0.0, 4.0], 1, false, CurveScheme::four_point(), 2).unwrap();
        assert_eq!(r, vec![0.0, 1.0, 2.0, 3.0, 4.0]);
        let r = subdivide_curve(&[0.0, 1.0, 4.0], 1, false, CurveScheme::four_point(), 1).unwrap();
        assert_eq!(r, vec![0.0, 0.25, 1.0, 2.25, 4.0]);
        // w = 0 is linear interpolation.
        let r = subdivide_curve(&[0.0, 1.0, 4.0], 1, true, CurveScheme::FourPoint(0.0), 1).unwrap();
        assert_eq!(r, vec![0.0, 0.5, 1.0, 2.5, 4.0, 2.0]);
    }

    #[test]
    fn bad_input() {
        let e = |r: Result<Vec<f64>>| r.unwrap_err().message;
        let s = CurveScheme::BSpline;
        assert!(e(subdivide_curve(&[0.0; 2], 0, false, s, 1)).contains("components is 0"));
        assert!(e(subdivide_curve(&[0.0; 3], 2, false, s, 1)).contains("whole number"));
        assert!(e(subdivide_curve(&[0.0; 1], 1, false, s, 1)).contains("at least 2"));
        assert!(e(subdivide_curve(&[0.0; 2], 1, true, s, 1)).contains("at least 3"));
        assert!(e(subdivide_curve(&[0.0, f64::NAN], 1, false, s, 1)).contains("point 1"));
        assert!(e(subdivide_curve(&[0.0; 3], 1, true, s, 31)).contains("more than 2^32 - 1 points"));
        assert!(e(subdivide_curve(&[0.0; 3], 1, true, s, usize::MAX)).contains("2^32"));
        let w = CurveScheme::FourPoint(0.25);
        assert!(e(subdivide_curve(&[0.0; 3], 1, true, w, 1)).contains("tension"));
        let w = CurveScheme::FourPoint(f64::NAN);
        assert!(e(subdivide_curve(&[0.0; 3], 1, true, w, 1)).contains("tension"));
    }
}
