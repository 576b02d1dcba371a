//! Edge-preserving bilateral filtering of regular grids (Tomasi & Manduchi
//! 1998): each output sample is the average of its neighbours weighted by
//! `e^{−|Δx|²/(2σ_d²)} · e^{−Δv²/(2σ_r²)}` (the VTK/ITK/Adams convention; σ
//! per axis in space, σ_r in sample units), normalised by the weight sum.
//!
//! Two methods:
//! * [`BilateralMethod::Brute`]: the direct sum over the box of
//!   `r_a = ceil(radius_factor · σ_a)` voxels on each side per axis, clipped to
//!   the domain (only existing samples contribute; nothing is extrapolated),
//!   accumulated in f64. Cost ∝ N·Π(2r_a+1).
//! * [`BilateralMethod::Lattice`]: the permutohedral lattice of Adams, Baek &
//!   Davis (2010) in the 4D space (x/σ_x, y/σ_y, z/σ_z, v/σ_r): an approximation
//!   of the untruncated Gaussian whose cost grows with the number of lattice
//!   points, not with σ. Against the brute force (radius factor 3) it is
//!   within 42–53 dB PSNR (relative L2 0.4–1.7 %) for σ_d = 1–4 voxels and
//!   σ_r = 0.1–0.3 on noisy test volumes (`tests/bilateral.rs`); it is least
//!   accurate at σ_d = 1 voxel with small σ_r, where the lattice is coarse
//!   against the kernel.
//!
//! Both are deterministic: the output is bit-identical for any thread count.
//! Grids hold finite samples only, so NaN input cannot occur. The output is a
//! float grid with the input's geometry.

mod brute;
pub mod noise;
mod permutohedral;

use super::SigmaUnits;
use crate::grid::Grid;
use crate::progress::{Callback, Progress};
use crate::{Error, Result};

/// How the bilateral filter is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BilateralMethod {
    /// Direct sum over the truncated box (exact up to the truncation).
    Brute,
    /// Permutohedral lattice (fast approximation of the untruncated filter).
    Lattice,
}

/// Options of [`bilateral`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BilateralOptions {
    pub method: BilateralMethod,
    /// Range σ_r in sample units; finite and > 0. Default 0.1 (data in [0, 1]).
    pub sigma_range: f64,
    /// Truncation radius in σ: `r_a = ceil(radius_factor · σ_a)` voxels (ITK's
    /// rounding; its default factor is 2.5). The brute force sums over it; both methods require `r_a ≤ n_a − 1` on every
    /// axis with more than one sample. Default 3.
    pub radius_factor: f64,
    /// Units of the spatial σ; default voxels.
    pub units: SigmaUnits,
}

impl Default for BilateralOptions {
    fn default() -> Self {
        BilateralOptions {
            method: BilateralMethod::Lattice,
            sigma_range: 0.1,
            radius_factor: 3.0,
            units: SigmaUnits::Voxels,
        }
    }
}

/// The spatial σ in voxels and the truncation radius per axis, validated.
fn voxel_sigma_and_radius(
    grid: &Grid,
    sigma: [f64; 3],
    options: &BilateralOptions,
) -> Result<([f64; 3], [usize; 3])> {
    if let Some(a) = (0..3).find(|&a| !(sigma[a].is_finite() && sigma[a] > 0.0)) {
        return Err(Error::invalid(format!(
            "bilateral: spatial sigma must be finite and > 0 on every axis, got {sigma:?} (axis {a})"
        )));
    }
    let (sr, rf) = (options.sigma_range, options.radius_factor);
    if !(sr.is_finite() && sr > 0.0) {
        return Err(Error::invalid(format!(
            "bilateral: sigma_range must be finite and > 0, got {sr}"
        )));
    }
    if !(rf.is_finite() && rf > 0.0) {
        return Err(Error::invalid(format!(
            "bilateral: radius_factor must be finite and > 0, got {rf}"
        )));
    }
    let s: [f64; 3] = std::array::from_fn(|a| match options.units {
        SigmaUnits::Voxels => sigma[a],
        SigmaUnits::World => sigma[a] / grid.spacing()[a],
    });
    let dims = grid.dims();
    let mut radius = [0; 3];
    for a in 0..3 {
        let r = (rf * s[a]).ceil();
        let max = dims[a].saturating_sub(1);
        if max > 0 && r > max as f64 {
            return Err(Error::invalid(format!(
                "bilateral: radius too large for the volume: ceil({} x {} voxels) = {} on axis {a}, \
                 which has only {} samples (at most {max})",
                crate::error::Num(rf),
                crate::error::Num(s[a]),
                crate::error::Num(r),
                dims[a]
            )));
        }
        radius[a] = (r as usize).min(max);
    }
    Ok((s, radius))
}

/// Bilateral-filters `grid` with spatial σ `sigma` (per axis, in
/// `options.units`) and range σ `options.sigma_range`; `progress` (optional)
/// sees the finished fraction and may cancel (`ErrorKind::Cancelled`).
pub fn bilateral(
    grid: &Grid,
    sigma: [f64; 3],
    options: &BilateralOptions,
    progress: Option<Callback<'_>>,
) -> Result<Grid> {
    let (s, radius) = voxel_sigma_and_radius(grid, sigma, options)?;
    let nz = grid.dims()[2] as u64;
    let values = match options.method {
        BilateralMethod::Brute => {
            let p = Progress::new(nz, progress);
            brute::filter(grid, s, radius, options.sigma_range, &p)?
        }
        BilateralMethod::Lattice => {
            let p = Progress::new(permutohedral::progress_units(grid), progress);
            permutohedral::filter(grid, s, options.sigma_range, &p)?
        }
    };
    Grid::new(grid.dims(), grid.origin(), grid.spacing(), values)
}
