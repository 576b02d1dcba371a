//! C functions for the bilateral filter (brute force and permutohedral lattice).

use crate::c_options;
use crate::enums::{
    method_from_c, sigma_units_from_c, tsr_bilateral_method, tsr_sigma_units,
    TSR_BILATERAL_LATTICE, TSR_SIGMA_VOXELS,
};
use crate::grid::give_filtered;
use std::ffi::c_void;

use super::grid::{grid_ref, tsr_grid};
use super::{arg_vec3, guard, read_options, tsr_progress_fn, tsr_status};
use tessera::filter::bilateral::{bilateral, BilateralOptions};
use tessera::Result;

c_options! {
    /// Options of `tsr_grid_bilateral`. Fill with `tsr_bilateral_options_default()`.
    pub struct tsr_bilateral_options;
    /// Default bilateral options: lattice, σ_r 0.1, radius factor 3, voxels.
    fn tsr_bilateral_options_default;
    {
        /// `TSR_BILATERAL_BRUTE` or `TSR_BILATERAL_LATTICE`; default lattice.
        method: tsr_bilateral_method = TSR_BILATERAL_LATTICE,
        /// Range σ_r in sample units (weights e^{−Δv²/(2σ_r²)}); finite and > 0;
        /// default 0.1 (data in [0, 1]).
        sigma_range: f64 = 0.1,
        /// Truncation radius r = ceil(radius_factor·σ) voxels per axis (ITK's
        /// rounding); finite and > 0; default 3. The brute force sums over it;
        /// both methods require r ≤ n − 1 on every axis with n > 1 samples.
        radius_factor: f64 = 3.0,
        /// `TSR_SIGMA_VOXELS` or `TSR_SIGMA_WORLD`; default voxels.
        units: tsr_sigma_units = TSR_SIGMA_VOXELS,
    }
}

fn options_from_c(p: *const tsr_bilateral_options) -> Result<BilateralOptions> {
    let o = read_options(p, "options")?;
    let method = method_from_c(o.method, "unknown bilateral method")?;
    let units = sigma_units_from_c(o.units, "unknown sigma units")?;
    Ok(BilateralOptions {
        method,
        sigma_range: o.sigma_range,
        radius_factor: o.radius_factor,
        units,
    })
}

/// Bilateral-filters `grid`: weights e^{−Σ(Δx_a)²/(2σ_a²)}·e^{−Δv²/(2σ_r²)},
/// normalised by their sum. `sigma_spatial` is 3 doubles (x, y, z, in
/// `options->units`); `options` may be NULL (defaults). `*out` receives a new
/// float grid with the input's geometry. Deterministic: bit-identical for any
/// thread count. `progress` (may be NULL) is called with `user` from any of
/// Tessera's threads, one call at a time; returning 0 cancels.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (a σ ≤ 0 or
/// not finite, a bad radius factor, a radius too large for the volume, bad
/// options), `TSR_ERROR_CANCELLED`, `TSR_ERROR_OUT_OF_MEMORY`. Nothing is
/// written on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_bilateral(
    grid: *const tsr_grid,
    sigma_spatial: *const f64,
    options: *const tsr_bilateral_options,
    progress: tsr_progress_fn,
    user: *mut c_void,
    out: *mut *mut tsr_grid,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        let sigma = arg_vec3(sigma_spatial, "sigma_spatial")?;
        let o = options_from_c(options)?;
        give_filtered(out, progress, user, |p| bilateral(g, sigma, &o, p))
    })
}
