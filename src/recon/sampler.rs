//! Tensor-product reconstruction of a regular grid with any [`Kernel`], in 1D,
//! 2D and 3D (axes with a single sample are ignored): value, gradient (δ on the
//! derivative's axis, ω on the others) and, for C² kernels, the Hessian; all in
//! world units. Single points and deterministic parallel batches.

use std::sync::Arc;

use rayon::prelude::*;

use super::kernel::Kernel;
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
                "Hessians are evaluated directly: use Evaluation::Direct",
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
                .map(|((vals, pts), ((mut g, mut h), mut f))| {
                    let mut outside = 0;
                    for (k, p) in pts.iter().enumerate() {
                        let s = match order {
                            0 => self.sample_unchecked::<0>(*p, options),
                            1 => self.sample_unchecked::<1>(*p, options),
                            _ => self.sample_unchecked::<2>(*p, options),
                        };
                        vals[k] = s.value;
                        if let Some(g) = g.as_deref_mut() {
                            g[k] = s.gradient;
                        }
                        if let Some(h) = h.as_deref_mut() {
                            h[k] = s.hessian;
                        }
                        if let Some(f) = f.as_deref_mut() {
                            f[k] = s.inside as u8;
                        }
                        outside += !s.inside as usize;
                    }
                    outside
                })
                .sum()
        })
    }

    /// Samples at a finite point, with derivatives up to `ORDER`.
    #[inline(always)]
    pub(crate) fn sample_unchecked<const ORDER: u32>(
        &self,
        p: [f64; 3],
        options: &SamplerOptions,
    ) -> KernelSample {
        let g = &*self.grid;
        let l: [AxisLocation; 3] = std::array::from_fn(|a| {
            crate::grid::locate_axis(p[a], g.origin()[a], g.spacing()[a], g.dims()[a])
        });
        let inside = !(l[0].clamped || l[1].clamped || l[2].clamped);
        if !inside {
            match options.outside {
                Outside::Clamp => {}
                Outside::Constant(c) => return constant(c, inside),
                Outside::Report => return constant(f32::NAN, inside),
            }
        }
        let (data, border) = self.data();
        let [nx, ny, nz] = g.dims();
        let taps = [
            AxisTaps::new::<ORDER>(&self.kernel, &l[0], nx, 1, border),
            AxisTaps::new::<ORDER>(&self.kernel, &l[1], ny, nx, border),
            AxisTaps::new::<ORDER>(&self.kernel, &l[2], nz, nx * ny, border),
        ];
        let mut s = match options.evaluation {
            Evaluation::Direct => direct::<ORDER>(data.values(), &taps),
            e => linear_fetch::evaluate::<ORDER>(data.values(), &taps, e),
        };
        // World units; zero the derivatives along clamped or inactive axes.
        let scale: [f64; 3] = std::array::from_fn(|a| {
            if l[a].clamped || g.dims()[a] == 1 {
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
