//! Exact rescaling by powers of two: what makes geometry independent of the
//! overall scale of its input. Multiplying by 2^k changes no mantissa bit
//! while the result stays a normal double, so a computation done on
//! coordinates normalised to magnitude about 1 and rescaled at the end gives
//! the world-unit result with the rounding of the normalised computation, or
//! ±∞ (overflow) or a subnormal or 0 (underflow) where that result lies
//! outside the doubles.

use crate::vec3::Vec3;

/// The binary exponent e of a finite, nonzero `m`: 2^e ≤ |m| < 2^(e+1),
/// subnormals included (e from −1074 to 1023). 0 for m = 0.
pub(crate) fn exponent(m: f64) -> i32 {
    let bits = m.abs().to_bits();
    if bits == 0 {
        return 0;
    }
    match (bits >> 52) as i32 {
        // Subnormal: |m| = bits · 2^−1074.
        0 => 63 - bits.leading_zeros() as i32 - 1074,
        biased => biased - 1023,
    }
}

/// The k that brings `m` (finite, ≠ 0) into [1, 2): |m|·2^k ∈ [1, 2).
pub(crate) fn normalising(m: f64) -> i32 {
    -exponent(m)
}

/// 2^k for −1022 ≤ k ≤ 1023.
fn power(k: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// x·2^k for any k: exact whenever the result is a normal double, ±∞ when
/// it overflows, else the nearest subnormal or 0.
pub(crate) fn ldexp(x: f64, k: i32) -> f64 {
    const STEP: i32 = 1000;
    let (mut x, mut k) = (x, k);
    if k >= 0 {
        while k > STEP {
            x *= power(STEP);
            k -= STEP;
        }
        x * power(k)
    } else {
        // The remainder first, so only the last multiplication can land in
        // the subnormals (one rounding).
        let steps = (-k - 1) / STEP;
        x *= power(k + steps * STEP);
        for _ in 0..steps {
            x *= power(-STEP);
        }
        x
    }
}

/// Every component of `v` times 2^k (see [`ldexp`]).
pub(crate) fn ldexp3(v: Vec3, k: i32) -> Vec3 {
    v.map(|x| ldexp(x, k))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponent_of_normals_and_subnormals() {
        assert_eq!(exponent(1.0), 0);
        assert_eq!(exponent(-3.0), 1);
        assert_eq!(exponent(0.75), -1);
        assert_eq!(exponent(f64::MAX), 1023);
        assert_eq!(exponent(f64::MIN_POSITIVE), -1022);
        assert_eq!(exponent(f64::MIN_POSITIVE / 2.0), -1023);
        assert_eq!(exponent(f64::from_bits(1)), -1074);
        assert_eq!(exponent(0.0), 0);
        for m in [1e-320, 3e-310, 1e-110, 7.5, 1e110, 1e300] {
            let k = normalising(m);
            let n = ldexp(m, k);
            assert!((1.0..2.0).contains(&n), "{m:e} · 2^{k} = {n}");
        }
    }

    #[test]
    fn ldexp_is_exact_for_normal_results_and_saturates_outside() {
        let x = 1.0 + f64::EPSILON;
        assert_eq!(ldexp(x, 1023), x * 2f64.powi(1023));
        assert_eq!(ldexp(ldexp(x, -1022), 1022), x);
        // Two steps each way, back to the start bit for bit.
        assert_eq!(
            ldexp(ldexp(f64::from_bits(1), 2000), -2000),
            f64::from_bits(1)
        );
        assert_eq!(ldexp(ldexp(f64::MAX, -2000), 2000), f64::MAX);
        assert_eq!(ldexp(1.0, 1024), f64::INFINITY);
        assert_eq!(ldexp(-1.0, 5000), f64::NEG_INFINITY);
        assert_eq!(ldexp(1.0, -1074), f64::from_bits(1));
        assert_eq!(ldexp(1.0, -1076), 0.0);
        assert_eq!(ldexp(1.5, -1074), 2.0 * f64::from_bits(1));
        assert_eq!(ldexp3([1.0, -2.0, 0.0], 3), [8.0, -16.0, 0.0]);
    }
}
