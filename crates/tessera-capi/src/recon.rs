//! C functions for reconstruction kernels: samplers with value, gradient and
//! Hessian, B-spline coefficients, resampling, and kernel weights.

use super::grid::{give_grid, grid_arc, grid_ref, outside_from_c, tsr_grid};
use super::{
    arg_mut, arg_opt_mut, arg_opt_slice_mut, arg_ref, arg_slice_mut, arg_vec3, guard, read_options,
    tsr_progress_fn, tsr_status, BatchArgs, CProgress,
};
use crate::arg_lattice;
use crate::c_options;
use crate::enums::{
    evaluation_from_c, preset_from_c, tsr_evaluation, tsr_kernel_type, tsr_outside, tsr_preset,
    TSR_EVAL_DIRECT, TSR_KERNEL_BC, TSR_KERNEL_INTERPOLATING_BSPLINE, TSR_KERNEL_KEYS,
    TSR_KERNEL_LINEAR, TSR_KERNEL_NEAREST, TSR_OUTSIDE_CLAMP,
};
use crate::handle::{free_function, Handle};
use crate::read_progress_options;
use tessera::grid::{check_geometry, finite_point, Outside};
use tessera::recon::{
    prefilter, resample_with_progress, Geometry, Kernel, Sampler, SamplerOptions,
};
use tessera::{Error, Result};

c_options! {
    /// A reconstruction kernel. Fill with `tsr_kernel_default()` or
    /// `tsr_kernel_preset()`.
    pub struct tsr_kernel;
    /// The default kernel: Catmull-Rom (`TSR_KERNEL_KEYS`, v = −0.5).
    fn tsr_kernel_default;
    {
        /// `TSR_KERNEL_*`.
        r#type: tsr_kernel_type = TSR_KERNEL_KEYS,
        /// Keys' parameter v (`TSR_KERNEL_KEYS`); finite.
        v: f64 = -0.5,
        /// BC-spline B (`TSR_KERNEL_BC`); finite.
        b: f64 = 0.0,
        /// BC-spline C (`TSR_KERNEL_BC`); finite.
        c: f64 = 0.5,
    }
}

c_options! {
    /// Options for sampler queries. Fill with `tsr_sampler_options_default()`.
    pub struct tsr_sampler_options;
    /// Default sampler options: clamp outside, direct evaluation.
    fn tsr_sampler_options_default;
    first 16;
    {
        /// `TSR_OUTSIDE_*` for points outside the domain; default clamp. Taps beyond
        /// the border of points inside repeat the edge sample (mirror the
        /// coefficients for the interpolating B-spline).
        outside: tsr_outside = TSR_OUTSIDE_CLAMP,
        /// Value outside with `TSR_OUTSIDE_CONSTANT`; default 0.
        outside_value: f32 = 0.0,
        /// `TSR_EVAL_*`; default `TSR_EVAL_DIRECT`. Hessians need `TSR_EVAL_DIRECT`.
        evaluation: tsr_evaluation = TSR_EVAL_DIRECT,
    }
    /// `tsr_grid_resample` only: called (when not NULL) with `progress_user`
    /// and the fraction of rows done, from any thread, one call at a time;
    /// returning 0 cancels (`TSR_ERROR_CANCELLED`, nothing written).
    /// Structs from before this field get no progress.
    progress;
}

/// Opaque handle to a grid prepared for one kernel (it keeps the grid alive:
/// the grid handle may be freed first; for the interpolating B-spline it holds
/// the prefiltered coefficients). Immutable: safe to use from many threads.
#[allow(non_camel_case_types)]
pub struct tsr_sampler(Sampler);

/// Writes the named kernel to `*out`.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (unknown preset).
#[no_mangle]
pub unsafe extern "C" fn tsr_kernel_preset(preset: tsr_preset, out: *mut tsr_kernel) -> tsr_status {
    guard(|| {
        let out = arg_mut(out, "out")?;
        let k = preset_from_c(preset, "unknown kernel preset")?;
        *out = kernel_to_c(k);
        Ok(())
    })
}

fn kernel_to_c(k: Kernel) -> tsr_kernel {
    let mut c = tsr_kernel_default();
    match k {
        Kernel::Nearest => c.r#type = TSR_KERNEL_NEAREST,
        Kernel::Linear => c.r#type = TSR_KERNEL_LINEAR,
        Kernel::Keys { v } => c.v = v,
        Kernel::Bc { b, c: cc } => {
            c.r#type = TSR_KERNEL_BC;
            c.b = b;
            c.c = cc;
        }
        Kernel::InterpolatingBSpline => c.r#type = TSR_KERNEL_INTERPOLATING_BSPLINE,
    }
    c
}

fn kernel_from_c(p: *const tsr_kernel) -> Result<Kernel> {
    let k = read_options(p, "kernel")?;
    let kernel = match k.r#type {
        TSR_KERNEL_NEAREST => Kernel::Nearest,
        TSR_KERNEL_LINEAR => Kernel::Linear,
        TSR_KERNEL_KEYS => Kernel::Keys { v: k.v },
        TSR_KERNEL_BC => Kernel::Bc { b: k.b, c: k.c },
        TSR_KERNEL_INTERPOLATING_BSPLINE => Kernel::InterpolatingBSpline,
        t => {
            return Err(Error::invalid(format!(
                "unknown kernel type {t} (expected TSR_KERNEL_*)"
            )))
        }
    };
    kernel.validate()?;
    Ok(kernel)
}

fn sampler_options_from_c(p: *const tsr_sampler_options) -> Result<SamplerOptions> {
    sampler_options(&read_options(p, "options")?)
}

/// The sampling options of a checked options struct.
fn sampler_options(o: &tsr_sampler_options) -> Result<SamplerOptions> {
    let outside = outside_from_c(o.outside, o.outside_value)?;
    let evaluation = evaluation_from_c(o.evaluation, "unknown evaluation")?;
    Ok(SamplerOptions {
        outside,
        evaluation,
    })
}

/// Kernel weights at fractional position `alpha` ∈ [0, 1] for the taps at
/// offsets −1, 0, 1, 2: `w` (4 doubles) the value weights ω, and, when not NULL,
/// `d1` the derivative weights δ (per voxel) and `d2` the second-derivative
/// weights (per voxel²).
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (bad kernel,
/// alpha outside [0, 1] or NaN).
#[no_mangle]
pub unsafe extern "C" fn tsr_kernel_weights(
    kernel: *const tsr_kernel,
    alpha: f64,
    w: *mut f64,
    d1: *mut f64,
    d2: *mut f64,
) -> tsr_status {
    guard(|| {
        if kernel.is_null() {
            return Err(crate::null_error("kernel"));
        }
        let k = kernel_from_c(kernel)?;
        if !(0.0..=1.0).contains(&alpha) {
            return Err(Error::invalid(format!(
                "alpha must lie in [0, 1], got {alpha}"
            )));
        }
        let w = arg_slice_mut(w, 4, "w")?;
        let d1 = arg_opt_slice_mut(d1, 4, "d1")?;
        let d2 = arg_opt_slice_mut(d2, 4, "d2")?;
        w.copy_from_slice(&k.weights(alpha));
        if let Some(d) = d1 {
            d.copy_from_slice(&k.derivative_weights(alpha));
        }
        if let Some(d) = d2 {
            d.copy_from_slice(&k.second_derivative_weights(alpha));
        }
        Ok(())
    })
}

/// Prepares `grid` for reconstruction with `kernel` (NULL: Catmull-Rom). The
/// sampler shares the grid's samples, so `grid` may be freed afterwards. For
/// the interpolating B-spline this computes the coefficients (3 recursive
/// passes over the volume, parallel).
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (bad kernel;
/// an axis with fewer samples than the kernel needs: 4 for cubics, 2 for linear,
/// 1 makes the axis inactive), `TSR_ERROR_OUT_OF_MEMORY`.
#[no_mangle]
pub unsafe extern "C" fn tsr_sampler_create(
    grid: *const tsr_grid,
    kernel: *const tsr_kernel,
    out: *mut *mut tsr_sampler,
) -> tsr_status {
    guard(|| {
        let g = grid_arc(grid)?;
        let k = kernel_from_c(kernel)?;
        let out = arg_mut(out, "out")?;
        let s = Sampler::new(g, k)?;
        *out = Handle::into_raw(tsr_sampler(s));
        Ok(())
    })
}

free_function! {
    /// Releases a sampler. NULL is accepted and ignored.
    fn tsr_sampler_free(sampler: tsr_sampler)
}

/// Samples at one `point` (3 doubles, world units): `*value`, and when not
/// NULL `gradient` (3 floats, per world unit), `hessian` (6 floats: xx xy xz yy
/// yz zz, per world unit²; C² kernels only) and `*inside`. `options` may be NULL.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (non-finite
/// point, bad options, a Hessian from a kernel that is not C²).
#[no_mangle]
pub unsafe extern "C" fn tsr_sampler_sample(
    sampler: *const tsr_sampler,
    options: *const tsr_sampler_options,
    point: *const f64,
    value: *mut f32,
    gradient: *mut f32,
    hessian: *mut f32,
    inside: *mut u8,
) -> tsr_status {
    guard(|| {
        let s = &arg_ref(sampler, "sampler")?.0;
        let o = sampler_options_from_c(options)?;
        let p = finite_point(arg_vec3(point, "point")?)?;
        let value = arg_mut(value, "value")?;
        let gradient = arg_opt_slice_mut(gradient, 3, "gradient")?;
        let hessian = arg_opt_slice_mut(hessian, 6, "hessian")?;
        let inside = arg_opt_mut(inside, "inside")?;
        let mut v = [0.0];
        let mut g = [[0.0; 3]];
        let mut h = [[0.0; 6]];
        let mut f = [0];
        s.sample_batch(
            &[p],
            &o,
            &mut v,
            gradient.is_some().then_some(&mut g[..]),
            hessian.is_some().then_some(&mut h[..]),
            Some(&mut f),
        )?;
        *value = v[0];
        if let Some(out) = gradient {
            out.copy_from_slice(&g[0]);
        }
        if let Some(out) = hessian {
            out.copy_from_slice(&h[0]);
        }
        if let Some(out) = inside {
            *out = f[0];
        }
        Ok(())
    })
}

/// Samples at `n` points (3n doubles, x y z interleaved) in parallel on
/// Tessera's pool; bit-identical results for any thread count. Caller-allocated
/// outputs: `values` (n floats, required), `gradients` (3n floats or NULL),
/// `hessians` (6n floats or NULL; C² kernels and `TSR_EVAL_DIRECT` only),
/// `inside` (n bytes or NULL); `*n_outside` (or NULL) receives the number of
/// points outside the domain. Safe to call concurrently on one sampler.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (a non-finite
/// coordinate — the message names the first — bad options, Hessians that the
/// kernel or evaluation cannot give). Nothing is written on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_sampler_sample_batch(
    sampler: *const tsr_sampler,
    options: *const tsr_sampler_options,
    points: *const f64,
    n: usize,
    values: *mut f32,
    gradients: *mut f32,
    hessians: *mut f32,
    inside: *mut u8,
    n_outside: *mut usize,
) -> tsr_status {
    guard(|| {
        let s = &arg_ref(sampler, "sampler")?.0;
        let o = sampler_options_from_c(options)?;
        let b = BatchArgs::new(points, n, values, gradients, inside, n_outside)?;
        let hessians = arg_opt_slice_mut(hessians.cast::<[f32; 6]>(), n, "hessians")?;
        let outside = s.sample_batch(b.points, &o, b.values, b.gradients, hessians, b.inside)?;
        if let Some(c) = b.n_outside {
            *c = outside;
        }
        Ok(())
    })
}

/// Computes the interpolating cubic B-spline coefficients of `grid` (pole
/// √3 − 2, mirror boundary) into a new float grid of the same geometry.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_OUT_OF_MEMORY`.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_bspline_coefficients(
    grid: *const tsr_grid,
    out: *mut *mut tsr_grid,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        let out = arg_mut(out, "out")?;
        give_grid(out, prefilter::bspline_coefficients(g)?);
        Ok(())
    })
}

/// Resamples `grid` with `kernel` (NULL: Catmull-Rom) onto the lattice `dims`
/// (3 size_t) × `origin` (3 doubles) × `spacing` (3 doubles), like
/// vtkImageResize / vtkImageReslice without rotation. `options` may be NULL;
/// its outside mode must be clamp or constant. `*out` receives a new float grid.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (bad
/// geometry or kernel, grid too small for the kernel, report mode),
/// `TSR_ERROR_OUT_OF_MEMORY`.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_resample(
    grid: *const tsr_grid,
    kernel: *const tsr_kernel,
    dims: *const usize,
    origin: *const f64,
    spacing: *const f64,
    options: *const tsr_sampler_options,
    out: *mut *mut tsr_grid,
) -> tsr_status {
    guard(|| {
        let g = grid_arc(grid)?;
        let k = kernel_from_c(kernel)?;
        let (dims, origin, spacing) = arg_lattice(dims, origin, spacing)?;
        let target = Geometry {
            dims,
            origin,
            spacing,
        };
        let (raw, progress) = read_progress_options(options, "options")?;
        let o = sampler_options(&raw)?;
        let out = arg_mut(out, "out")?;
        // Cheap checks first: the sampler may prefilter the whole volume.
        check_geometry(target.dims, target.origin, target.spacing)?;
        if o.outside == Outside::Report {
            return Err(Error::invalid(
                "resampling needs a value everywhere: the outside mode must be TSR_OUTSIDE_CLAMP or TSR_OUTSIDE_CONSTANT, not TSR_OUTSIDE_REPORT",
            ));
        }
        let s = Sampler::new(g, k)?;
        let resampled = CProgress::lend(progress.as_ref(), |p| {
            resample_with_progress(&s, &target, &o, p)
        })?;
        give_grid(out, resampled);
        Ok(())
    })
}
