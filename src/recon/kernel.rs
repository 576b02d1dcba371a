//! Reconstruction kernels as one abstraction: for a fractional position
//! α ∈ [0, 1] in a cell, the weights ω₀..ω₃ of the samples at offsets −1, 0, 1, 2
//! from the cell's lower corner, and the weights of the first (δ) and second
//! derivative filters. A weight set is `h(α − o)` for tap offset `o`.

pub use crate::grid::NEAREST_TIE;
use crate::{Error, Result};

/// A 1D reconstruction kernel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kernel {
    /// The nearest sample (ties at α = ½ go up); derivatives are zero.
    Nearest,
    /// The tent: linear interpolation between the two nearest samples.
    Linear,
    /// Keys' interpolating cubic family h(x; v) (Keys 1981, with v the free
    /// parameter, called a there); v = −0.5 is Catmull-Rom, the only member
    /// with cubic convergence.
    Keys { v: f64 },
    /// Mitchell–Netravali BC-spline h(x; B, C); (0, C) is Keys with v = −C,
    /// (1, 0) the cubic B-spline.
    Bc { b: f64, c: f64 },
    /// The cubic B-spline applied to coefficients prefiltered so that the
    /// reconstruction passes through the samples (see [`crate::recon::prefilter`]).
    InterpolatingBSpline,
}

/// Weights of the 4 taps at offsets −1, 0, 1, 2.
pub type Weights = [f64; 4];

impl Kernel {
    /// Catmull-Rom: Keys with v = −½.
    pub const CATMULL_ROM: Kernel = Kernel::Keys { v: -0.5 };
    /// The (approximating) cubic B-spline, BC = (1, 0).
    pub const B_SPLINE: Kernel = Kernel::Bc { b: 1.0, c: 0.0 };
    /// Catmull-Rom as a BC-spline, (0, ½).
    pub const CATMULL_ROM_BC: Kernel = Kernel::Bc { b: 0.0, c: 0.5 };
    /// The notch filter, BC = (3/2, −1/4).
    pub const NOTCH: Kernel = Kernel::Bc { b: 1.5, c: -0.25 };
    /// Mitchell and Netravali's recommendation, BC = (1/3, 1/3).
    pub const MITCHELL: Kernel = Kernel::Bc {
        b: 1.0 / 3.0,
        c: 1.0 / 3.0,
    };

    /// Checks the parameters (finite).
    pub fn validate(&self) -> Result<()> {
        let finite = match *self {
            Kernel::Keys { v } => v.is_finite(),
            Kernel::Bc { b, c } => b.is_finite() && c.is_finite(),
            _ => true,
        };
        if finite {
            Ok(())
        } else {
            Err(Error::invalid(match *self {
                Kernel::Keys { v } => format!("Keys kernel parameter v must be finite, got {v}"),
                Kernel::Bc { b, c } => {
                    format!("BC-spline parameters must be finite, got B = {b}, C = {c}")
                }
                _ => unreachable!("only parametric kernels can be non-finite"),
            }))
        }
    }

    /// A short name, e.g. "catmull-rom" or "bc(0.333,0.333)".
    pub fn name(&self) -> String {
        match *self {
            Kernel::Nearest => "nearest".into(),
            Kernel::Linear => "trilinear".into(),
            k if k == Self::CATMULL_ROM => "catmull-rom".into(),
            Kernel::Keys { v } => format!("keys(v={v})"),
            k if k == Self::B_SPLINE => "b-spline".into(),
            k if k == Self::NOTCH => "notch".into(),
            k if k == Self::MITCHELL => "mitchell".into(),
            Kernel::Bc { b, c } => format!("bc(B={b},C={c})"),
            Kernel::InterpolatingBSpline => "interpolating-b-spline".into(),
        }
    }

    /// Whether the kernel has 4 taps (cubic support [−2, 2]).
    pub fn is_cubic(&self) -> bool {
        !matches!(self, Kernel::Nearest | Kernel::Linear)
    }

    /// The minimum number of samples on an axis (other than 1) the kernel needs.
    pub fn min_samples(&self) -> usize {
        if self.is_cubic() {
            4
        } else {
            2
        }
    }

    /// Whether the reconstruction is twice continuously differentiable, so that
    /// its Hessian exists everywhere: the cubic B-spline, plain or interpolating.
    pub fn is_c2(&self) -> bool {
        matches!(self, Kernel::InterpolatingBSpline) || *self == Self::B_SPLINE
    }

    /// Whether the kernel reproduces the samples at the sample positions.
    pub fn is_interpolating(&self) -> bool {
        match *self {
            Kernel::Bc { b, .. } => b == 0.0,
            _ => true,
        }
    }

    /// The BC coefficients of the piecewise cubic: h(x) = p(|x|) with
    /// `p = [a3, a2, a1, a0]` on [0, 1) and `q` on [1, 2).
    fn cubic_pieces(&self) -> ([f64; 4], [f64; 4]) {
        match *self {
            Kernel::Keys { v } => (
                [v + 2.0, -(v + 3.0), 0.0, 1.0],
                [v, -5.0 * v, 8.0 * v, -4.0 * v],
            ),
            Kernel::Bc { b, c } => {
                // Multiplying by 1/6 (not dividing) keeps this hot path free of
                // divisions; the coefficients differ by at most an ulp.
                const SIXTH: f64 = 1.0 / 6.0;
                (
                    [
                        (12.0 - 9.0 * b - 6.0 * c) * SIXTH,
                        (-18.0 + 12.0 * b + 6.0 * c) * SIXTH,
                        0.0,
                        (6.0 - 2.0 * b) * SIXTH,
                    ],
                    [
                        (-b - 6.0 * c) * SIXTH,
                        (6.0 * b + 30.0 * c) * SIXTH,
                        (-12.0 * b - 48.0 * c) * SIXTH,
                        (8.0 * b + 24.0 * c) * SIXTH,
                    ],
                )
            }
            Kernel::InterpolatingBSpline => Self::B_SPLINE.cubic_pieces(),
            Kernel::Nearest | Kernel::Linear => unreachable!("not a cubic kernel"),
        }
    }

    /// The kernel h(x) (order 0), its derivative h'(x) (1) or h''(x) (2).
    pub fn eval(&self, x: f64, order: u32) -> f64 {
        let t = x.abs();
        let sign = if x < 0.0 && order == 1 { -1.0 } else { 1.0 };
        match self {
            Kernel::Nearest => (order == 0 && (-0.5..0.5).contains(&x)) as u8 as f64,
            Kernel::Linear => match order {
                0 => (1.0 - t).max(0.0),
                1 if t < 1.0 => -sign,
                _ => 0.0,
            },
            _ => {
                if t >= 2.0 {
                    return 0.0;
                }
                let (p, q) = self.cubic_pieces();
                let k = if t < 1.0 { p } else { q };
                sign * match order {
                    0 => ((k[0] * t + k[1]) * t + k[2]) * t + k[3],
                    1 => (3.0 * k[0] * t + 2.0 * k[1]) * t + k[2],
                    _ => 6.0 * k[0] * t + 2.0 * k[1],
                }
            }
        }
    }

    /// Weights ω₀..ω₃ of the samples at offsets −1, 0, 1, 2 for α ∈ [0, 1].
    pub fn weights(&self, alpha: f64) -> Weights {
        KernelEval::new(self).weights(alpha, 0)
    }

    /// Weights δ₀..δ₃ of the derivative filter (d/dα, per voxel).
    pub fn derivative_weights(&self, alpha: f64) -> Weights {
        KernelEval::new(self).weights(alpha, 1)
    }

    /// Weights of the second-derivative filter (d²/dα², per voxel²).
    pub fn second_derivative_weights(&self, alpha: f64) -> Weights {
        KernelEval::new(self).weights(alpha, 2)
    }
}

/// A kernel with its polynomial pieces precomputed, for the weights in hot loops.
#[derive(Debug, Clone, Copy)]
pub(crate) struct KernelEval {
    shape: Shape,
    /// Cubic pieces on [0, 1) and [1, 2) (see `Kernel::cubic_pieces`).
    p: [f64; 4],
    q: [f64; 4],
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Shape {
    Nearest,
    Linear,
    Cubic,
}

impl KernelEval {
    pub(crate) fn new(kernel: &Kernel) -> Self {
        let (shape, (p, q)) = match kernel {
            Kernel::Nearest => (Shape::Nearest, ([0.0; 4], [0.0; 4])),
            Kernel::Linear => (Shape::Linear, ([0.0; 4], [0.0; 4])),
            k => (Shape::Cubic, k.cubic_pieces()),
        };
        KernelEval { shape, p, q }
    }

    /// Whether the kernel has 4 taps.
    #[inline(always)]
    pub(crate) fn is_cubic(&self) -> bool {
        self.shape == Shape::Cubic
    }

    /// Weights of the `order`-th derivative filter at α for the taps at
    /// offsets −1, 0, 1, 2: `h⁽ᵏ⁾(α − o)`. Cubic taps −1 and 2 lie on the piece
    /// [1, 2), taps 0 and 1 on [0, 1); odd derivatives change sign for x < 0.
    #[inline(always)]
    pub(crate) fn weights(&self, alpha: f64, order: u32) -> Weights {
        match (self.shape, order) {
            (Shape::Nearest, 0) => {
                if alpha >= 0.5 - NEAREST_TIE {
                    [0.0, 0.0, 1.0, 0.0]
                } else {
                    [0.0, 1.0, 0.0, 0.0]
                }
            }
            (Shape::Linear, 0) => [0.0, 1.0 - alpha, alpha, 0.0],
            (Shape::Linear, 1) => [0.0, -1.0, 1.0, 0.0],
            (Shape::Nearest | Shape::Linear, _) => [0.0; 4],
            (Shape::Cubic, _) => {
                let piece = |k: &[f64; 4], t: f64| match order {
                    0 => ((k[0] * t + k[1]) * t + k[2]) * t + k[3],
                    1 => (3.0 * k[0] * t + 2.0 * k[1]) * t + k[2],
                    _ => 6.0 * k[0] * t + 2.0 * k[1],
                };
                let s = if order == 1 { -1.0 } else { 1.0 };
                [
                    piece(&self.q, 1.0 + alpha),
                    piece(&self.p, alpha),
                    s * piece(&self.p, 1.0 - alpha),
                    s * piece(&self.q, 2.0 - alpha),
                ]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CUBICS: [Kernel; 6] = [
        Kernel::CATMULL_ROM,
        Kernel::Keys { v: -0.75 },
        Kernel::B_SPLINE,
        Kernel::NOTCH,
        Kernel::MITCHELL,
        Kernel::InterpolatingBSpline,
    ];

    #[test]
    fn weights_are_kernel_values_and_partition_unity() {
        for k in CUBICS {
            for alpha in [0.0, 0.1, 0.37, 0.5, 0.93, 1.0] {
                let w = k.weights(alpha);
                let d = k.derivative_weights(alpha);
                let s = k.second_derivative_weights(alpha);
                for (o, off) in [-1.0, 0.0, 1.0, 2.0].iter().enumerate() {
                    assert!(
                        (w[o] - k.eval(alpha - off, 0)).abs() < 1e-14,
                        "{k:?} α={alpha} tap {o}"
                    );
                    assert!(
                        (d[o] - k.eval(alpha - off, 1)).abs() < 1e-13,
                        "{k:?} α={alpha} δ tap {o}"
                    );
                    // h'' jumps at the knots of C¹ kernels: either side is right there.
                    let at_knot = alpha == 0.0 || alpha == 1.0;
                    if k.is_c2() || !at_knot {
                        assert!(
                            (s[o] - k.eval(alpha - off, 2)).abs() < 1e-12,
                            "{k:?} α={alpha} δ² tap {o}"
                        );
                    }
                }
                assert!(
                    (w.iter().sum::<f64>() - 1.0).abs() < 1e-14,
                    "{k:?} sums to 1"
                );
                assert!(
                    d.iter().sum::<f64>().abs() < 1e-13,
                    "{k:?} derivative sums to 0"
                );
                // Derivative of a linear ramp f(o) = o is 1: the kernels reproduce
                // linear functions.
                let ramp: f64 = d
                    .iter()
                    .zip([-1.0, 0.0, 1.0, 2.0])
                    .map(|(d, o)| d * o)
                    .sum();
                // Keys with v ≠ −½ and BC-splines off B + 2C = 1 are only first order
                // and do not reproduce linear functions.
                if k != (Kernel::Keys { v: -0.75 }) {
                    assert!((ramp - 1.0).abs() < 1e-13, "{k:?} ramp derivative {ramp}");
                }
            }
        }
    }

    #[test]
    fn derivative_weights_match_finite_differences() {
        let h = 1e-6;
        for k in CUBICS {
            for alpha in [0.2, 0.5, 0.8] {
                let (lo, hi) = (k.weights(alpha - h), k.weights(alpha + h));
                let d = k.derivative_weights(alpha);
                for o in 0..4 {
                    let fd = (hi[o] - lo[o]) / (2.0 * h);
                    assert!(
                        (fd - d[o]).abs() < 1e-8,
                        "{k:?} α={alpha} tap {o}: {fd} vs {}",
                        d[o]
                    );
                }
            }
        }
    }

    #[test]
    fn catmull_rom_is_keys_and_bc_and_interpolates() {
        for alpha in [0.0, 0.25, 0.5, 0.75] {
            let a = Kernel::CATMULL_ROM.weights(alpha);
            let b = Kernel::CATMULL_ROM_BC.weights(alpha);
            for o in 0..4 {
                assert!((a[o] - b[o]).abs() < 1e-15);
            }
        }
        assert_eq!(Kernel::CATMULL_ROM.weights(0.0), [0.0, 1.0, 0.0, 0.0]);
        // At α = ½: (−1, 9, 9, −1)/16.
        let w = Kernel::CATMULL_ROM.weights(0.5);
        assert_eq!(w, [-0.0625, 0.5625, 0.5625, -0.0625]);
        // The B-spline at α = 0: (1, 4, 1, 0)/6, not interpolating.
        let w = Kernel::B_SPLINE.weights(0.0);
        assert!((w[0] - 1.0 / 6.0).abs() < 1e-15 && (w[1] - 4.0 / 6.0).abs() < 1e-15);
        assert!(!Kernel::B_SPLINE.is_interpolating() && Kernel::CATMULL_ROM.is_interpolating());
    }

    #[test]
    fn b_spline_is_c2_at_the_knots() {
        let k = Kernel::B_SPLINE;
        for x in [1.0, 2.0] {
            let e = 1e-9;
            assert!(
                (k.eval(x - e, 2) - k.eval(x + e, 2)).abs() < 1e-6,
                "h'' continuous at {x}"
            );
        }
        // Catmull-Rom's second derivative jumps at x = 1: C¹ only.
        let c = Kernel::CATMULL_ROM;
        assert!((c.eval(1.0 - 1e-9, 2) - c.eval(1.0 + 1e-9, 2)).abs() > 0.1);
        assert!(k.is_c2() && !c.is_c2());
    }

    #[test]
    fn rejects_non_finite_parameters() {
        assert!(Kernel::Keys { v: f64::NAN }.validate().is_err());
        assert!(Kernel::Bc {
            b: 0.0,
            c: f64::INFINITY
        }
        .validate()
        .is_err());
        assert!(Kernel::MITCHELL.validate().is_ok());
    }
}
