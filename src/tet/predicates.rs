//! Exact orientation predicate (Shewchuk's adaptive arithmetic via the
//! `robust` crate), in Tessera's sign convention.

use robust::{orient3d, Coord3D};

/// `p` as `robust`'s point type.
pub(crate) fn coord(p: [f64; 3]) -> Coord3D<f64> {
    Coord3D {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// A value whose sign is exactly that of det[b−a, c−a, d−a]: positive when
/// (a, b, c, d) is a positively oriented tet, i.e. when `d` lies on the side
/// of triangle (a, b, c) from which it appears clockwise. (Shewchuk's
/// `orient3d` has the opposite sign, like the 4×4 homogeneous determinant.)
///
/// The floating-point determinant is returned directly when it exceeds
/// Shewchuk's stage-A error bound (inlined: the common case) plus a bound on
/// what gradual underflow can add; otherwise fixed-point integer arithmetic
/// decides (±1 or 0) where the coordinates allow it, else the adaptive exact
/// evaluation on the coordinates rescaled by a power of two. Only the sign
/// is meaningful: the magnitude is not a volume (see [`TetMesh::volume`]).
///
/// Exact for every finite input whose coordinate differences are finite
/// (|x| ≤ [`MAX_COORDINATE`](super::MAX_COORDINATE)) at any scale, from
/// subnormal to 1e307: the stage-A value is used only when overflow and
/// underflow cannot have changed its sign, and the rescaling makes the
/// adaptive stages' products normal doubles.
///
/// [`TetMesh::volume`]: super::TetMesh::volume
#[inline]
pub fn orient(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> f64 {
    let (adx, ady, adz) = (a[0] - d[0], a[1] - d[1], a[2] - d[2]);
    let (bdx, bdy, bdz) = (b[0] - d[0], b[1] - d[1], b[2] - d[2]);
    let (cdx, cdy, cdz) = (c[0] - d[0], c[1] - d[1], c[2] - d[2]);
    let (bc, cb) = (bdx * cdy, cdx * bdy);
    let (ca, ac) = (cdx * ady, adx * cdy);
    let (ab, ba) = (adx * bdy, bdx * ady);
    let det = adz * (bc - cb) + bdz * (ca - ac) + cdz * (ab - ba);
    let permanent = (bc.abs() + cb.abs()) * adz.abs()
        + (ca.abs() + ac.abs()) * bdz.abs()
        + (ab.abs() + ba.abs()) * cdz.abs();
    // Gradual underflow adds at most 2^−1075 to each product and each of the
    // three final products (scaled by |adz|, |bdz|, |cdz|); 2^−1070 covers
    // that with a margin. An overflowed det or permanent (∞ or NaN) fails
    // the comparison.
    let underflow = UNDERFLOW * (1.0 + adz.abs() + bdz.abs() + cdz.abs());
    if det.abs() > O3D_ERRBOUND_A * permanent + underflow {
        return -det;
    }
    if let Some(sign) = super::fixed::orient3d_sign(a, b, c, d) {
        return -sign;
    }
    orient_rescaled(a, b, c, d)
}

/// Shewchuk's adaptive orientation on the points times the power of two
/// that brings their largest coordinate into [1, 2): the sign is unchanged
/// (scaling up is exact; scaling down rounds only coordinates below 2^−1022
/// of the largest), and no product of differences overflows or, unless
/// the coordinates span more than about 2^300, underflows.
#[cold]
fn orient_rescaled(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> f64 {
    let largest = [a, b, c, d]
        .iter()
        .flatten()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let k = crate::pow2::normalising(largest);
    let [a, b, c, d] = [a, b, c, d].map(|p| crate::pow2::ldexp3(p, k));
    -orient3d(coord(a), coord(b), coord(c), coord(d))
}

/// 2^−1070: 32 times the largest rounding error of a product that underflows.
const UNDERFLOW: f64 = f64::MIN_POSITIVE / (1u64 << 48) as f64;

/// Machine epsilon as Shewchuk defines it (half an ulp of 1).
pub(crate) const EPSILON: f64 = f64::EPSILON / 2.0;
/// Stage-A relative error bound of the 3×3 orientation determinant.
const O3D_ERRBOUND_A: f64 = (7.0 + 56.0 * EPSILON) * EPSILON;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vec3::{cross, dot, sub};

    /// The plain floating-point determinant, for comparison.
    fn det3(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> f64 {
        dot(sub(b, a), cross(sub(c, a), sub(d, a)))
    }

    #[test]
    fn unit_tet_is_positive() {
        let o = [0.0; 3];
        let (x, y, z) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
        assert_eq!(orient(o, x, y, z), 1.0);
        assert_eq!(det3(o, x, y, z), 1.0);
        assert_eq!(orient(o, y, x, z), -1.0);
        assert_eq!(orient(o, x, y, [0.5, 0.5, 0.0]), 0.0);
    }

    #[test]
    fn sign_is_exact_for_nearly_coplanar_points() {
        // Integer coordinates near 2^26: products need 80 bits, so the plain
        // determinant rounds; i128 arithmetic gives the exact sign.
        let exact = |p: [[i64; 3]; 4]| {
            let d = |a: usize, c: usize| (p[a][c] - p[0][c]) as i128;
            let m = [
                [d(1, 0), d(1, 1), d(1, 2)],
                [d(2, 0), d(2, 1), d(2, 2)],
                [d(3, 0), d(3, 1), d(3, 2)],
            ];
            (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))
                .signum()
        };
        let mut rng = 7u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 40) as i64
        };
        let base = 1i64 << 26;
        let (mut wrong_naive, mut zero) = (0, 0);
        for _ in 0..2000 {
            let a = [base + next(), base + next(), base + next()];
            let u = [next() - (1 << 23), next() - (1 << 23), next() - (1 << 23)];
            let v = [next() - (1 << 23), next() - (1 << 23), next() - (1 << 23)];
            let (s, t) = (next() % 5 - 2, next() % 5 - 2);
            let eps = next() % 3 - 1;
            let b = [0, 1, 2].map(|c| a[c] + u[c]);
            let c = [0, 1, 2].map(|c| a[c] + v[c]);
            let d = [0, 1, 2].map(|c| a[c] + s * u[c] + t * v[c] + if c == 0 { eps } else { 0 });
            let pts = [a, b, c, d];
            let f = pts.map(|p| p.map(|x| x as f64));
            let got = orient(f[0], f[1], f[2], f[3]);
            let want = exact(pts);
            assert_eq!(got.partial_cmp(&0.0).unwrap() as i128, want, "{pts:?}");
            wrong_naive +=
                (det3(f[0], f[1], f[2], f[3]).partial_cmp(&0.0).unwrap() as i128 != want) as usize;
            zero += (want == 0) as usize;
        }
        assert!(
            wrong_naive > 0,
            "the test must include cases the naive determinant gets wrong"
        );
        assert!(zero > 0);
    }
}
