//! C functions for volume filters: separable convolution, Gaussian smoothing,
//! gradient operators and gradient magnitude.

use super::grid::{grid_ref, tsr_grid};
use super::{
    arg_slice, arg_slice_mut, guard, read_options, tsr_progress_fn, tsr_status, with_progress,
};
use crate::c_options;
use crate::enums::{
    operator_from_c, sigma_units_from_c, tsr_border, tsr_gradient_operator, tsr_sigma_units,
    TSR_BORDER_CLAMP, TSR_BORDER_CONSTANT, TSR_BORDER_DEFAULT, TSR_BORDER_MIRROR,
    TSR_BORDER_RENORMALIZE, TSR_SIGMA_VOXELS,
};
use crate::grid::give_filtered;
use tessera::filter::{
    convolve_separable, gaussian, gradient_into, gradient_magnitude, Border, GaussianOptions,
    Kernel1d,
};
use tessera::{Error, Result};

c_options! {
    /// Options for the filters. Fill with `tsr_filter_options_default()`.
    pub struct tsr_filter_options;
    /// Default filter options: the filter's default border, σ in voxels, radius factor 3.
    fn tsr_filter_options_default;
    {
        /// `TSR_BORDER_*`; default `TSR_BORDER_DEFAULT`.
        border: tsr_border = TSR_BORDER_DEFAULT,
        /// Value beyond the border with `TSR_BORDER_CONSTANT`; finite; default 0.
        border_value: f32 = 0.0,
        /// `TSR_SIGMA_*` for `tsr_grid_gaussian`; default `TSR_SIGMA_VOXELS`.
        sigma_units: tsr_sigma_units = TSR_SIGMA_VOXELS,
        /// Gaussian radius ⌊radius_factor·σ⌋ voxels per axis (VTK's rule: 13 taps
        /// at σ = 2 with the default 3); finite, > 0.
        radius_factor: f64 = 3.0,
    }
}

fn options_from_c(p: *const tsr_filter_options) -> Result<tsr_filter_options> {
    read_options(p, "options")
}

fn border_from_c(o: &tsr_filter_options, default: Border) -> Result<Border> {
    if !o.border_value.is_finite() {
        return Err(Error::invalid(format!(
            "border_value must be finite, got {}",
            o.border_value
        )));
    }
    Ok(match o.border {
        TSR_BORDER_DEFAULT => default,
        TSR_BORDER_CLAMP => Border::Clamp,
        TSR_BORDER_MIRROR => Border::Mirror,
        TSR_BORDER_CONSTANT => Border::Constant(o.border_value),
        TSR_BORDER_RENORMALIZE => Border::Renormalize,
        b => {
            return Err(Error::invalid(format!(
                "unknown border mode {b} (expected TSR_BORDER_*)"
            )))
        }
    })
}

/// Smooths `grid` with a sampled, normalised Gaussian e^{−d²/(2σ²)} of
/// standard deviation `sigma` (3 doubles: x, y, z, in `options->sigma_units`),
/// exactly as vtkImageGaussianSmooth does with the same σ (voxels) and radius
/// factor: radius ⌊radius_factor·σ⌋, renormalised where truncated at the border
/// (the default border). For a kernel written e^{−d²/σ'²} pass σ = σ'/√2.
/// Axes with one sample are left as they are. `options`
/// may be NULL. `progress` (or NULL) is called with `user` about 100 times,
/// possibly from worker threads, one call at a time; returning 0 cancels.
/// On success `*out` receives a new float grid of the same geometry.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (σ ≤ 0 or
/// not finite, bad options, a radius larger than the axis's sample count),
/// `TSR_ERROR_CANCELLED`, `TSR_ERROR_OUT_OF_MEMORY`. Nothing is written on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_gaussian(
    grid: *const tsr_grid,
    sigma: *const f64,
    options: *const tsr_filter_options,
    progress: tsr_progress_fn,
    user: *mut std::ffi::c_void,
    out: *mut *mut tsr_grid,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        let s = arg_slice(sigma, 3, "sigma")?;
        let o = options_from_c(options)?;
        let units = sigma_units_from_c(o.sigma_units, "unknown sigma units")?;
        let go = GaussianOptions {
            units,
            radius_factor: o.radius_factor,
            border: border_from_c(&o, Border::Renormalize)?,
        };
        give_filtered(out, progress, user, |p| {
            gaussian(g, [s[0], s[1], s[2]], &go, p)
        })
    })
}

/// Convolves `grid` with one centred 1D kernel per axis: `kx` (`nkx` doubles,
/// odd, the weight for offset −r first), `ky`, `kz`. A NULL kernel with length
/// 0 leaves its axis as it is; so do axes with one sample. Each kernel may have
/// at most 2n + 1 taps on an axis of n samples. Computed in float in three
/// passes on Tessera's pool, bit-identical for any thread count. `options` may
/// be NULL (border: clamp); `progress`/`user` as for `tsr_grid_gaussian`.
/// `*out` receives a new float grid of the same geometry.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (even
/// length, non-finite weight, kernel too long, negative weights with
/// `TSR_BORDER_RENORMALIZE`, a non-finite result), `TSR_ERROR_CANCELLED`,
/// `TSR_ERROR_OUT_OF_MEMORY`. Nothing is written on error.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn tsr_grid_convolve_separable(
    grid: *const tsr_grid,
    kx: *const f64,
    nkx: usize,
    ky: *const f64,
    nky: usize,
    kz: *const f64,
    nkz: usize,
    options: *const tsr_filter_options,
    progress: tsr_progress_fn,
    user: *mut std::ffi::c_void,
    out: *mut *mut tsr_grid,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        let kernel = |p: *const f64, n: usize, name: &str| -> Result<Kernel1d> {
            if n == 0 {
                return Ok(Kernel1d::identity());
            }
            Kernel1d::new(arg_slice(p, n, name)?.to_vec())
                .map_err(|e| Error::invalid(format!("`{name}`: {}", e.message)))
        };
        let kernels = [
            kernel(kx, nkx, "kx")?,
            kernel(ky, nky, "ky")?,
            kernel(kz, nkz, "kz")?,
        ];
        let o = options_from_c(options)?;
        let border = border_from_c(&o, Border::Clamp)?;
        give_filtered(out, progress, user, |p| {
            convolve_separable(g, &kernels, border, p)
        })
    })
}

/// The gradient of `grid` at every vertex with `op`, in value units per world
/// unit, into the caller's `out`: 3 floats (x, y, z) per sample, x-fastest,
/// `capacity` floats available (at least 3 · sample count). `options` may be
/// NULL (border: clamp; `TSR_BORDER_RENORMALIZE` is rejected). Along an axis
/// with one sample the component is 0. `progress`/`user` as for
/// `tsr_grid_gaussian`; with a callback the result is computed in a temporary
/// buffer first, so a cancelled call writes nothing.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (unknown
/// operator, bad options, `capacity` too small), `TSR_ERROR_CANCELLED`,
/// `TSR_ERROR_OUT_OF_MEMORY`. Nothing is written on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_gradient(
    grid: *const tsr_grid,
    op: tsr_gradient_operator,
    options: *const tsr_filter_options,
    out: *mut f32,
    capacity: usize,
    progress: tsr_progress_fn,
    user: *mut std::ffi::c_void,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        let op = operator_from_c(op, "unknown gradient operator")?;
        let o = options_from_c(options)?;
        let border = border_from_c(&o, Border::Clamp)?;
        let need = g
            .len()
            .checked_mul(3)
            .ok_or_else(|| Error::invalid("gradient size overflows"))?;
        if capacity < need {
            return Err(Error::invalid(format!(
                "`capacity` is {capacity} floats, the gradient needs {need} (3 per sample)"
            )));
        }
        let out = arg_slice_mut(out.cast::<[f32; 3]>(), g.len(), "out")?;
        if progress.is_none() {
            return gradient_into(g, op, border, out, None);
        }
        let mut tmp = Vec::new();
        tmp.try_reserve_exact(g.len())
            .map_err(|_| Error::out_of_memory("cannot allocate the gradient"))?;
        tmp.resize(g.len(), [0.0; 3]);
        with_progress(progress, user, |p| {
            gradient_into(g, op, border, &mut tmp, p)
        })?;
        out.copy_from_slice(&tmp);
        Ok(())
    })
}

/// The gradient magnitude |∇| of `grid` with `op` (world units) as a new float
/// grid of the same geometry in `*out`. Arguments as for `tsr_grid_gradient`.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT`,
/// `TSR_ERROR_CANCELLED`, `TSR_ERROR_OUT_OF_MEMORY`. Nothing is written on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_gradient_magnitude(
    grid: *const tsr_grid,
    op: tsr_gradient_operator,
    options: *const tsr_filter_options,
    progress: tsr_progress_fn,
    user: *mut std::ffi::c_void,
    out: *mut *mut tsr_grid,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        let op = operator_from_c(op, "unknown gradient operator")?;
        let o = options_from_c(options)?;
        let border = border_from_c(&o, Border::Clamp)?;
        give_filtered(out, progress, user, |p| {
            gradient_magnitude(g, op, border, p)
        })
    })
}
