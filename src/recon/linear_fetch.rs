//! The cubic tensor-product sum written as weighted linear fetches, as GPU
//! texture hardware evaluates it (Sigg & Hadwiger 2005; Ruijters, ter Haar
//! Romeny & Suetens 2008). On each axis the taps (ω₀, ω₁) and (ω₂, ω₃) become
//! two linear fetches with weights w₀ = ω₀ + ω₁, w₁ = ω₂ + ω₃ at offsets
//! a₀ = ω₁/w₀, a₁ = ω₃/w₁ into their cells, so 3D costs 2³ = 8 trilinear
//! fetches instead of 4³ = 64 samples.
//!
//! The rewrite is exact only while each pair keeps one sign, so that a lies in
//! [0, 1]: true for the B-spline and the notch filter, false for Catmull-Rom
//! and Mitchell (at α = ½ Catmull-Rom gives a₀ = 1.125). Hardware clamps a to
//! its cell and returns a wrong value there; [`Evaluation::TwoFetchesPerAxis`]
//! reproduces that. [`Evaluation::LinearFetch`] instead uses three fetches per
//! axis where the pairs change sign — ω₀ alone, (ω₁, ω₂) as one fetch (both
//! positive for these kernels), ω₃ alone — and plain taps if even that fails,
//! so it always equals the direct sum up to rounding.
//!
//! The fetches blend in f32, as texture units do; weights are f64.

use super::kernel::Weights;
use super::sampler::Derivatives;
use super::taps::AxisTaps;

/// How a cubic sum is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Evaluation {
    /// The direct sum over all 4ⁿ taps.
    #[default]
    Direct,
    /// Linear fetches: 2 per axis where valid, else 3, else 4 (always exact).
    LinearFetch,
    /// Always 2 fetches per axis with a clamped to [0, 1], like texture
    /// hardware: exact for the B-spline and notch filter, wrong where a pair
    /// changes sign (Catmull-Rom, Mitchell). For studying the method.
    TwoFetchesPerAxis,
}

/// One linear fetch on an axis: between element offsets `lo` and `hi`
/// at fraction `a`, with weight `w`.
#[derive(Debug, Clone, Copy, Default)]
struct Fetch {
    lo: usize,
    hi: usize,
    a: f32,
    w: f64,
}

/// Up to 4 fetches on one axis.
#[derive(Debug, Clone, Copy, Default)]
struct Fetches {
    len: usize,
    f: [Fetch; 4],
}

impl Fetches {
    fn push(&mut self, f: Fetch) {
        self.f[self.len] = f;
        self.len += 1;
    }
    fn as_slice(&self) -> &[Fetch] {
        &self.f[..self.len]
    }
}

/// A pair of taps as one fetch, if their weights share a sign (or `force`,
/// which clamps the offset to [0, 1] as hardware does).
fn pair(t: &AxisTaps, w: &Weights, i: usize, force: bool) -> Option<Fetch> {
    let sum = w[i] + w[i + 1];
    let same_sign = w[i] * w[i + 1] >= 0.0;
    if !(same_sign || force) {
        return None;
    }
    let a = if sum != 0.0 {
        (w[i + 1] / sum).clamp(0.0, 1.0)
    } else {
        0.0
    };
    Some(Fetch {
        lo: t.index[i],
        hi: t.index[i + 1],
        a: a as f32,
        w: sum,
    })
}

fn single(t: &AxisTaps, w: &Weights, i: usize) -> Fetch {
    Fetch {
        lo: t.index[i],
        hi: t.index[i],
        a: 0.0,
        w: w[i],
    }
}

/// The fetches reproducing Σ w[i]·v[index[i]] on one axis.
fn axis_fetches(t: &AxisTaps, w: &Weights, evaluation: Evaluation) -> Fetches {
    let mut out = Fetches::default();
    if t.first == t.last {
        out.push(single(t, w, t.first));
        return out;
    }
    if t.last - t.first == 1 {
        match pair(t, w, t.first, evaluation == Evaluation::TwoFetchesPerAxis) {
            Some(f) => out.push(f),
            None => (t.first..=t.last).for_each(|i| out.push(single(t, w, i))),
        }
        return out;
    }
    let force = evaluation == Evaluation::TwoFetchesPerAxis;
    if let (Some(a), Some(b)) = (pair(t, w, 0, force), pair(t, w, 2, force)) {
        out.push(a);
        out.push(b);
    } else if let Some(mid) = pair(t, w, 1, false) {
        out.push(single(t, w, 0));
        out.push(mid);
        out.push(single(t, w, 3));
    } else {
        (0..4).for_each(|i| out.push(single(t, w, i)));
    }
    out
}

/// A trilinear fetch between the given samples, blended in f32.
#[inline(always)]
fn fetch(v: &[f32], x: &Fetch, y: &Fetch, z: &Fetch) -> f32 {
    let lerp = |a: f32, b: f32, t: f32| a + t * (b - a);
    let row = |yo: usize, zo: usize| lerp(v[x.lo + yo + zo], v[x.hi + yo + zo], x.a);
    let plane = |zo: usize| lerp(row(y.lo, zo), row(y.hi, zo), y.a);
    lerp(plane(z.lo), plane(z.hi), z.a)
}

fn sum(v: &[f32], fx: &Fetches, fy: &Fetches, fz: &Fetches) -> f64 {
    let mut acc = 0.0;
    for z in fz.as_slice() {
        for y in fy.as_slice() {
            for x in fx.as_slice() {
                acc += x.w * y.w * z.w * fetch(v, x, y, z) as f64;
            }
        }
    }
    acc
}

/// Value and (for `ORDER` ≥ 1) gradient per voxel by linear fetches; the
/// gradient's axis uses the derivative weights δ, the others ω.
pub(crate) fn evaluate<const ORDER: u32>(
    v: &[f32],
    t: &[AxisTaps; 3],
    evaluation: Evaluation,
) -> Derivatives {
    let fw: [Fetches; 3] = std::array::from_fn(|a| axis_fetches(&t[a], &t[a].w, evaluation));
    let value = sum(v, &fw[0], &fw[1], &fw[2]);
    let mut g = [0.0; 3];
    if ORDER >= 1 {
        let fd: [Fetches; 3] = std::array::from_fn(|a| axis_fetches(&t[a], &t[a].d1, evaluation));
        g = [
            sum(v, &fd[0], &fw[1], &fw[2]),
            sum(v, &fw[0], &fd[1], &fw[2]),
            sum(v, &fw[0], &fw[1], &fd[2]),
        ];
    }
    (value, g, [0.0; 6])
}

/// The number of trilinear fetches the value costs at fractional positions
/// `alpha` per axis (for reporting: 8 where the 2-fetch form is valid).
pub fn fetch_count(kernel: &super::Kernel, alpha: [f64; 3], evaluation: Evaluation) -> usize {
    (0..3)
        .map(|a| {
            let l = crate::grid::AxisLocation {
                cell: 1,
                alpha: alpha[a],
                clamped: false,
            };
            let t = AxisTaps::new::<0>(
                &super::kernel::KernelEval::new(kernel),
                &l,
                8,
                1,
                super::taps::Border::Clamp,
            );
            axis_fetches(&t, &t.w, evaluation).len
        })
        .product()
}
