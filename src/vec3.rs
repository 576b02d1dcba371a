//! Small 3-vector and box helpers in f64, shared by the modules that need them.

pub(crate) type Vec3 = [f64; 3];

#[inline]
pub(crate) fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline]
pub(crate) fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
#[inline]
pub(crate) fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
#[inline]
pub(crate) fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
#[inline]
pub(crate) fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Index of the first point (of any dimension) with a non-finite coordinate.
pub(crate) fn first_non_finite<const N: usize>(points: &[[f64; N]]) -> Option<usize> {
    points.iter().position(|p| !p.iter().all(|c| c.is_finite()))
}

#[inline]
pub(crate) fn norm_inf(a: Vec3) -> f64 {
    a[0].abs().max(a[1].abs()).max(a[2].abs())
}

/// Axis-aligned box `[lower, upper]` containing nothing.
#[inline]
pub(crate) fn empty_box() -> [Vec3; 2] {
    [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]]
}

/// The smallest box containing both boxes.
#[inline]
pub(crate) fn union(a: [Vec3; 2], b: [Vec3; 2]) -> [Vec3; 2] {
    [
        std::array::from_fn(|i| a[0][i].min(b[0][i])),
        std::array::from_fn(|i| a[1][i].max(b[1][i])),
    ]
}

/// Squared distance from `p` to box `b` (0 inside).
#[inline]
pub(crate) fn box_dist2(b: &[Vec3; 2], p: Vec3) -> f64 {
    (0..3)
        .map(|a| {
            let d = (b[0][a] - p[a]).max(p[a] - b[1][a]).max(0.0);
            d * d
        })
        .sum()
}

/// `a` as a unit vector, `None` for zero (or non-finite) `a`. Rescaled by
/// a power of two first, so cameras work at any scale: an eye 1e-300 or
/// 1e300 from its target (whose squared distance under- or overflows).
pub(crate) fn unit(a: [f64; 3]) -> Option<[f64; 3]> {
    let largest = norm_inf(a);
    if !(largest > 0.0 && largest.is_finite()) {
        return None;
    }
    let a = crate::pow2::ldexp3(a, crate::pow2::normalising(largest));
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    Some([a[0] / n, a[1] / n, a[2] / n])
}

/// Euclidean length, rescaled by a power of two so that the squares can
/// neither overflow nor underflow (+∞ only when the length does).
pub(crate) fn length(a: [f64; 3]) -> f64 {
    let largest = norm_inf(a);
    if !(largest > 0.0 && largest.is_finite()) {
        return largest;
    }
    let k = crate::pow2::normalising(largest);
    let b = crate::pow2::ldexp3(a, k);
    crate::pow2::ldexp((b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt(), -k)
}
