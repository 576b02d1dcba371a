//! Tensor-product reconstruction of a regular grid with any [`Kernel`], in 1D,
//! 2D and 3D (axes with a single sample are ignored): value, gradient (δ on the
//! derivative's axis, ω on the others) and, for C² kernels, the Hessian; all in
//! world units. Single points and deterministic parallel batches.

use std::sync::Arc;

use rayon::prelude::*;

use super::kernel::{Kernel, KernelEval};
use super::linear_fetch::{self, Evaluation};
use super::prefilter::bspline_coefficients;
use super::taps::{AxisTaps, Border};
use crate::grid::{finite_point, AxisLocation, Grid, Outside};
use crate::{parallel, Error, Result};

/// Options for [`Sampler`] queries.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SamplerOptions {
    /// What a point outside the domain gives. Taps that fall beyond the border
    /// of a point inside repeat the edge sample (mirror the coefficients for
    /// the interpolating B-spline).
    pub outside: Outside,
    /// How cubic sums are evaluated (value and gradient; Hessians are direct).
    pub evaluation: Evaluation,
}

/// A reconstruction at one point. `hessian` holds (xx, xy, xz, yy, yz, zz).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KernelSample {
    pub value: f32,
    /// Value per world unit.
    pub gradient: [f32; 3],
    /// Value per world unit², upper triangle row by row.
    pub hessian: [f32; 6],
    pub inside: bool,
}

/// A grid prepared for reconstruction with one kernel (for the interpolating
/// B-spline this holds the prefiltered coefficients). Immutable; share it
/// between threads freely.
#[derive(Debug, Clone)]
pub struct Sampler {
    grid: Arc<Grid>,
    kernel: Kernel,
    eval: KernelEval,
    /// B-spline coefficients, for `Kernel::InterpolatingBSpline`.
    coefficients: Option<Grid>,
}

/// Points per parallel task.
const CHUNK: usize = 1024;

impl Sampler {
    /// Prepares `grid` for `kernel`. Fails for invalid kernel parameters and for
    /// an axis with fewer samples than the kernel's support needs (4 for cubic
    /// kernels, 2 for linear; 1 sample makes an axis inactive).
    pub fn new(grid: Arc<Grid>, kernel: Kernel) -> Result<Self> {
        kernel.validate()?;
        let need = kernel.min_samples();
        if let Some(a) = (0..3).find(|&a| grid.dims()[a] != 1 && grid.dims()[a] < need) {
            return Err(Error::invalid(format!(
                "grid {:?} too small for the {} kernel: axis {a} has {} samples, the kernel needs at least {need} (or 1 to ignore the axis)",
                grid.dims(),
                kernel.name(),
                grid.dims()[a]
            )));
        }
        let coefficients = match kernel {
            Kernel::InterpolatingBSpline => Some(bspline_coefficients(&grid)?),
            _ => None,
        };
        Ok(Sampler {
            grid,
            kernel,
            eval: KernelEval::new(&kernel),
            coefficients,
        })
    }

    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The samples the kernel is applied to (coefficients or the grid's values)
    /// and the rule for taps beyond the border.
    pub(crate) fn data(&self) -> (&Grid, Border) {
        match &self.coefficients {
            Some(c) => (c, Border::Mirror),
            None => (&self.grid, Border::Clamp),
        }
    }

    /// Value, gradient and (for C² kernels, else zero) Hessian at `p`.
    pub fn sample(&self, p: [f64; 3], options: &SamplerOptions) -> Result<KernelSample> {
        let p = finite_point(p)?;
        if self.kernel.is_c2() {
            Ok(self.sample_unchecked::<2>(p, options))
        } else {
            Ok(self.sample_unchecked::<1>(p, options))
        }
    }

    /// Samples many points in parallel on Tessera's pool. `values` has one entry
    /// per point; `gradients`, `hessians` (C² kernels only) and `inside` are
    /// filled when given. Returns the number of points outside the domain.
    /// Nothing is written on error. The result does not depend on the thread count.
    pub fn sample_batch(
        &self,
        points: &[[f64; 3]],
        options: &SamplerOptions,
        values: &mut [f32],
        gradients: Option<&mut [[f32; 3]]>,
        hessians: Option<&mut [[f32; 6]]>,
        inside: Option<&mut [u8]>,
    ) -> Result<usize> {
        let n = points.len();
        if values.len() != n
            || gradients.as_ref().is_some_and(|g| g.len() != n)
            || hessians.as_ref().is_some_and(|h| h.len() != n)
            || inside.as_ref().is_some_and(|f| f.len() != n)
        {
            return Err(Error::invalid(format!(
                "sample_batch: output lengths do not match the {n} points"
            )));
        }
        if hessians.is_some() && !self.kernel.is_c2() {
            return Err(Error::invalid(format!(
                "Hessians need a C² kernel (the cubic B-spline, plain or interpolating); {} is not",
                self.kernel.name()
            )));
        }
        if hessians.is_some() && options.evaluation != Evaluation::Direct {
            return Err(Error::invalid(
                "Hessians need direct evaluation (TSR_EVAL_DIRECT, Evaluation::Direct)",
            ));
        }
        crate::grid::check_batch_finite(points)?;
        let order = if hessians.is_some() {
            2
        } else if gradients.is_some() {
            1
        } else {
            0
        };
        parallel::install(|| {
            let chunks = n.div_ceil(CHUNK);
            let mut grads = split_opt(gradients, chunks);
            let mut hess = split_opt(hessians, chunks);
            let mut flags = split_opt(inside, chunks);
            let tasks: Vec<_> = values
                .chunks_mut(CHUNK)
                .zip(points.chunks(CHUNK))
                .zip(grads.drain(..).zip(hess.drain(..)).zip(flags.drain(..)))
                .collect();
            tasks
                .into_par_iter()
                .map(|((vals, pts), ((g, h), f))| {
                    let out = Outputs { vals, g, h, f };
                    match order {
                        0 => self.sample_run_dispatch::<0>(pts, options, out),
                        1 => self.sample_run_dispatch::<1>(pts, options, out),
                        _ => self.sample_run_dispatch::<2>(pts, options, out),
                    }
                })
                .sum()
        })
    }

    /// Runs [`Self::sample_run`] compiled for AVX2 where the CPU has it (the
    /// tap sums vectorise 4-wide); the operations and their order are the same
    /// either way, so the results are bit-identical.
    fn sample_run_dispatch<const ORDER: u32>(
        &self,
        pts: &[[f64; 3]],
        options: &SamplerOptions,
        out: Outputs<'_>,
    ) -> usize {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { self.sample_run_avx2::<ORDER>(pts, options, out) };
        }
        self.sample_run::<ORDER>(pts, options, out)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn sample_run_avx2<const ORDER: u32>(
        &self,
        pts: &[[f64; 3]],
        options: &SamplerOptions,
        out: Outputs<'_>,
    ) -> usize {
        self.sample_run::<ORDER>(pts, options, out)
    }

    /// Samples a run of points, preparing (locating, weighting) and
    /// prefetching the taps of the next `BLOCK` points before evaluating the
    /// current ones, so that cache misses overlap with arithmetic.
    fn sample_run<const ORDER: u32>(
        &self,
        pts: &[[f64; 3]],
        options: &SamplerOptions,
        mut out: Outputs<'_>,
    ) -> usize {
        let mut outside = 0;
        let blank = self.prepare::<ORDER>([f64::NAN; 3]);
        // Two buffers used alternately: block b is evaluated from bufs[b % 2]
        // while block b + 1 is prepared into the other.
        let mut bufs = [[blank; BLOCK]; 2];
        let blocks: Vec<&[[f64; 3]]> = pts.chunks(BLOCK).collect();
        let prepare_block = |block: &[[f64; 3]], prep: &mut [Prepared; BLOCK]| {
            for (k, p) in block.iter().enumerate() {
                prep[k] = self.prepare::<ORDER>(*p);
                self.prefetch(&prep[k]);
            }
        };
        if let Some(first) = blocks.first() {
            prepare_block(first, &mut bufs[0]);
        }
        for (b, block) in blocks.iter().enumerate() {
            let [even, odd] = &mut bufs;
            let (current, next) = if b % 2 == 0 { (even, odd) } else { (odd, even) };
            if let Some(following) = blocks.get(b + 1) {
                prepare_block(following, next);
            }
            for (k, prep) in current[..block.len()].iter().enumerate() {
                let s = self.finish::<ORDER>(prep, options);
                let idx = b * BLOCK + k;
                out.vals[idx] = s.value;
                if let Some(g) = out.g.as_deref_mut() {
                    g[idx] = s.gradient;
                }
                if let Some(h) = out.h.as_deref_mut() {
                    h[idx] = s.hessian;
                }
                if let Some(f) = out.f.as_deref_mut() {
                    f[idx] = s.inside as u8;
                }
                outside += !s.inside as usize;
            }
        }
        outside
    }

    /// Samples at a finite point, with derivatives up to `ORDER`.
    #[inline(always)]
    pub(crate) fn sample_unchecked<const ORDER: u32>(
        &self,
        p: [f64; 3],
        options: &SamplerOptions,
    ) -> KernelSample {
        self.finish::<ORDER>(&self.prepare::<ORDER>(p), options)
    }

    /// Locates `p` and computes its taps (indices and weights) on every axis.
    #[inline(always)]
    fn prepare<const ORDER: u32>(&self, p: [f64; 3]) -> Prepared {
        let g = &*self.grid;
        let [nx, ny, nz] = g.dims();
        let l: [AxisLocation; 3] = std::array::from_fn(|a| {
            crate::grid::locate_axis(p[a], g.origin()[a], g.spacing()[a], g.dims()[a])
        });
        let border = self.data().1;
        Prepared {
            taps: [
                AxisTaps::new::<ORDER>(&self.eval, &l[0], nx, 1, border),
                AxisTaps::new::<ORDER>(&self.eval, &l[1], ny, nx, border),
                AxisTaps::new::<ORDER>(&self.eval, &l[2], nz, nx * ny, border),
            ],
            clamped: [l[0].clamped, l[1].clamped, l[2].clamped],
        }
    }

    /// Hints the CPU to load the first cache line of every tap row.
    #[inline(always)]
    fn prefetch(&self, prep: &Prepared) {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
            let [tx, ty, tz] = &prep.taps;
            let ptr = self.data().0.values().as_ptr();
            for c in tz.first..=tz.last {
                for b in ty.first..=ty.last {
                    let p = ptr.wrapping_add(tz.index[c] + ty.index[b] + tx.index[tx.first]);
                    // SAFETY: _mm_prefetch only hints the cache and never faults;
                    // SSE is baseline on x86_64.
                    unsafe { _mm_prefetch(p.cast::<i8>(), _MM_HINT_T0) };
                }
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = prep;
    }

    /// Evaluates a prepared point.
    #[inline(always)]
    fn finish<const ORDER: u32>(&self, prep: &Prepared, options: &SamplerOptions) -> KernelSample {
        let g = &*self.grid;
        let inside = !(prep.clamped[0] || prep.clamped[1] || prep.clamped[2]);
        if !inside {
            match options.outside {
                Outside::Clamp => {}
                Outside::Constant(c) => return constant(c, inside),
                Outside::Report => return constant(f32::NAN, inside),
            }
        }
        let data = self.data().0.values();
        let taps = &prep.taps;
        let mut s = match options.evaluation {
            Evaluation::Direct if taps.iter().all(|t| t.first == 0 && t.last == 3) => {
                direct_cubic::<ORDER>(data, taps)
            }
            Evaluation::Direct => direct::<ORDER>(data, taps),
            e => linear_fetch::evaluate::<ORDER>(data, taps, e),
        };
        // World units; zero the derivatives along clamped or inactive axes.
        let scale: [f64; 3] = std::array::from_fn(|a| {
            if prep.clamped[a] || g.dims()[a] == 1 {
                0.0
            } else {
                1.0 / g.spacing()[a]
            }
        });
        let mut out = KernelSample {
            value: s.0 as f32,
            gradient: [0.0; 3],
            hessian: [0.0; 6],
            inside,
        };
        if ORDER >= 1 {
            out.gradient = std::array::from_fn(|a| (s.1[a] * scale[a]) as f32);
        }
        if ORDER >= 2 {
            const PAIRS: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];
            for (h, &(a, b)) in s.2.iter_mut().zip(PAIRS.iter()) {
                *h *= scale[a] * scale[b];
            }
            out.hessian = s.2.map(|h| h as f32);
        }
        out
    }
}

/// A point located and weighted, ready to evaluate.
#[derive(Debug, Clone, Copy)]
struct Prepared {
    taps: [AxisTaps; 3],
    clamped: [bool; 3],
}

/// One task's output slices.
struct Outputs<'a> {
    vals: &'a mut [f32],
    g: Option<&'a mut [[f32; 3]]>,
    h: Option<&'a mut [[f32; 6]]>,
    f: Option<&'a mut [u8]>,
}

/// Points prepared (and prefetched) one block ahead of evaluation.
const BLOCK: usize = 4;

fn constant(value: f32, inside: bool) -> KernelSample {
    let d = if value.is_nan() { f32::NAN } else { 0.0 };
    KernelSample {
        value,
        gradient: [d; 3],
        hessian: [d; 6],
        inside,
    }
}

/// Splits an optional output slice into per-task chunks.
fn split_opt<T>(out: Option<&mut [T]>, chunks: usize) -> Vec<Option<&mut [T]>> {
    match out {
        Some(o) => o.chunks_mut(CHUNK).map(Some).collect(),
        None => (0..chunks).map(|_| None).collect(),
    }
}

/// Value, gradient (per voxel) and Hessian (per voxel², xx xy xz yy yz zz).
pub(crate) type Derivatives = (f64, [f64; 3], [f64; 6]);

/// [`direct`] for 4 taps on every axis, contracted z first with 4-wide
/// vectors along x (which the compiler maps to SIMD): for each y-row b,
/// A_b[x] = Σ_c ωz_c·s[c][b][x] (and B_b, C_b with the z-derivative filters),
/// then Σ_b over y, and a final dot product along x. 16 row loads, about 40
/// vector operations for value and gradient.
#[inline(always)]
pub(crate) fn direct_cubic<const ORDER: u32>(v: &[f32], t: &[AxisTaps; 3]) -> Derivatives {
    type V4 = [f64; 4];
    #[inline(always)]
    fn axpy(acc: &mut V4, w: f64, x: &V4) {
        for i in 0..4 {
            acc[i] += w * x[i];
        }
    }
    #[inline(always)]
    fn dot(w: &V4, s: &V4) -> f64 {
        (w[0] * s[0] + w[1] * s[1]) + (w[2] * s[2] + w[3] * s[3])
    }
    let [tx, ty, tz] = t;
    // Per y-row: z-contractions with ω (a), δ (b) and δ² (c) of z.
    let mut a = [[0.0; 4]; 4];
    let mut b = [[0.0; 4]; 4];
    let mut c = [[0.0; 4]; 4];
    for (row, ((ar, br), cr)) in a.iter_mut().zip(b.iter_mut()).zip(c.iter_mut()).enumerate() {
        for z in 0..4 {
            let base = tz.index[z] + ty.index[row];
            debug_assert!(tx.index.iter().all(|&i| base + i < v.len()));
            // SAFETY: tap indices are clamped or mirrored into their axes by
            // `AxisTaps::new`, so base + index[x] addresses a sample of the grid.
            let s: V4 =
                std::array::from_fn(|x| unsafe { *v.get_unchecked(base + tx.index[x]) } as f64);
            axpy(ar, tz.w[z], &s);
            if ORDER >= 1 {
                axpy(br, tz.d1[z], &s);
            }
            if ORDER >= 2 {
                axpy(cr, tz.d2[z], &s);
            }
        }
    }
    // Contract over y: T = Σ ωy·A, U = Σ δy·A, V = Σ ωy·B, and for the Hessian
    // W = Σ δ²y·A, X = Σ δy·B, Y = Σ ωy·C.
    let over_y = |w: &V4, m: &[V4; 4]| -> V4 {
        let mut acc = [0.0; 4];
        for (row, wr) in m.iter().zip(w) {
            axpy(&mut acc, *wr, row);
        }
        acc
    };
    let tt = over_y(&ty.w, &a);
    let value = dot(&tx.w, &tt);
    let mut g = [0.0; 3];
    let mut h = [0.0; 6];
    if ORDER >= 1 {
        let (u, vv) = (over_y(&ty.d1, &a), over_y(&ty.w, &b));
        g = [dot(&tx.d1, &tt), dot(&tx.w, &u), dot(&tx.w, &vv)];
        if ORDER >= 2 {
            let (w2, x2, y2) = (over_y(&ty.d2, &a), over_y(&ty.d1, &b), over_y(&ty.w, &c));
            h = [
                dot(&tx.d2, &tt),
                dot(&tx.d1, &u),
                dot(&tx.d1, &vv),
                dot(&tx.w, &w2),
                dot(&tx.w, &x2),
                dot(&tx.w, &y2),
            ];
        }
    }
    (value, g, h)
}

/// The direct tensor-product sum over all taps, accumulated in f64: rows
/// along x first, then planes along y, then along z.
#[inline(always)]
pub(crate) fn direct<const ORDER: u32>(v: &[f32], t: &[AxisTaps; 3]) -> Derivatives {
    let [tx, ty, tz] = t;
    let mut value = 0.0;
    let mut g = [0.0; 3];
    let mut h = [0.0; 6];
    for c in tz.first..=tz.last {
        // Plane sums: P[ab] = Σ_j (y-filter a)(x-filter b) over the plane.
        let mut p00 = 0.0;
        let (mut p01, mut p10) = (0.0, 0.0);
        let (mut p02, mut p11, mut p20) = (0.0, 0.0, 0.0);
        for b in ty.first..=ty.last {
            let row = tz.index[c] + ty.index[b];
            let (mut r0, mut r1, mut r2) = (0.0, 0.0, 0.0);
            for a in tx.first..=tx.last {
                let s = v[row + tx.index[a]] as f64;
                r0 += tx.w[a] * s;
                if ORDER >= 1 {
                    r1 += tx.d1[a] * s;
                }
                if ORDER >= 2 {
                    r2 += tx.d2[a] * s;
                }
            }
            p00 += ty.w[b] * r0;
            if ORDER >= 1 {
                p01 += ty.w[b] * r1;
                p10 += ty.d1[b] * r0;
            }
            if ORDER >= 2 {
                p02 += ty.w[b] * r2;
                p11 += ty.d1[b] * r1;
                p20 += ty.d2[b] * r0;
            }
        }
        value += tz.w[c] * p00;
        if ORDER >= 1 {
            g[0] += tz.w[c] * p01;
            g[1] += tz.w[c] * p10;
            g[2] += tz.d1[c] * p00;
        }
        if ORDER >= 2 {
            h[0] += tz.w[c] * p02;
            h[1] += tz.w[c] * p11;
            h[2] += tz.d1[c] * p01;
            h[3] += tz.w[c] * p20;
            h[4] += tz.d1[c] * p10;
            h[5] += tz.d2[c] * p00;
        }
    }
    (value, g, h)
}
