//! Gaussian smoothing, matching VTK's `vtkImageGaussianSmooth`.
//!
//! Convention (VTK, ITK, Adams et al.): g(d) = e^{−d²/(2σ²)}. Course notes
//! that write e^{−d²/σ'²} mean σ' = √2·σ: divide their σ' by √2 to get the σ
//! used here.
//!
//! VTK 9.1's kernel, reproduced exactly: radius r = ⌊factor·σ⌋ voxels
//! (`static_cast<int>`, so 13 taps at σ = 2, factor 3), the Gaussian sampled at
//! the integer offsets −r..r and divided by its sum; near the border the taps
//! beyond the volume are dropped and the rest divided by their own sum
//! ([`Border::Renormalize`]).

use super::{convolve_separable, Border, Kernel1d};
use crate::error::Num;
use crate::grid::Grid;
use crate::progress::Callback;
use crate::{Error, Result};

/// Units of σ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SigmaUnits {
    /// Samples (VTK's convention).
    Voxels,
    /// World units: σ is divided by the grid spacing of each axis.
    World,
}

/// Options of [`gaussian`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussianOptions {
    /// Units of σ; default voxels.
    pub units: SigmaUnits,
    /// The kernel reaches ⌊factor·σ⌋ voxels each side; default 3.
    pub radius_factor: f64,
    /// Border handling; default [`Border::Renormalize`] (VTK's).
    pub border: Border,
}

impl Default for GaussianOptions {
    fn default() -> Self {
        GaussianOptions {
            units: SigmaUnits::Voxels,
            radius_factor: 3.0,
            border: Border::Renormalize,
        }
    }
}

/// The normalised, sampled Gaussian of standard deviation `sigma` voxels
/// with radius ⌊`radius_factor`·σ⌋ (at most `max_radius`).
pub fn gaussian_kernel(sigma: f64, radius_factor: f64, max_radius: usize) -> Result<Kernel1d> {
    check_parameters(sigma, radius_factor)?;
    let reach = (sigma * radius_factor).floor();
    if reach > max_radius as f64 {
        return Err(Error::invalid(format!(
            "Gaussian radius {} voxels (sigma {} x factor {}) exceeds \
             the axis's {max_radius} samples",
            Num(reach),
            Num(sigma),
            Num(radius_factor)
        )));
    }
    let r = reach as i64;
    let g: Vec<f64> = (-r..=r)
        .map(|x| (-((x * x) as f64) / (sigma * sigma * 2.0)).exp())
        .collect();
    let sum: f64 = g.iter().sum();
    Kernel1d::new(g.into_iter().map(|w| w / sum).collect())
}

fn check_parameters(sigma: f64, radius_factor: f64) -> Result<()> {
    if !(sigma.is_finite() && sigma > 0.0) {
        return Err(Error::invalid(format!(
            "Gaussian sigma must be finite and > 0, got {}",
            Num(sigma)
        )));
    }
    if !(radius_factor.is_finite() && radius_factor > 0.0) {
        return Err(Error::invalid(format!(
            "Gaussian radius factor must be finite and > 0, got {radius_factor}"
        )));
    }
    Ok(())
}

/// Smooths `grid` with a Gaussian of standard deviation `sigma` per axis
/// (x, y, z) in `options.units`. Axes with one sample are left as they are.
/// The radius on an axis of n samples may be at most n voxels. Returns a float
/// grid of the same geometry; `progress` sees one unit per z-slice.
///
/// Errors: σ ≤ 0 or not finite, a bad radius factor, a radius above n,
/// cancellation, out of memory.
pub fn gaussian(
    grid: &Grid,
    sigma: [f64; 3],
    options: &GaussianOptions,
    progress: Option<Callback<'_>>,
) -> Result<Grid> {
    let dims = grid.dims();
    let spacing = grid.spacing();
    let mut kernels = [
        Kernel1d::identity(),
        Kernel1d::identity(),
        Kernel1d::identity(),
    ];
    for a in 0..3 {
        let s = match options.units {
            SigmaUnits::Voxels => sigma[a],
            SigmaUnits::World => sigma[a] / spacing[a],
        };
        let in_axis = |e: Error| Error::new(e.kind, format!("axis {a}: {}", e.message));
        if dims[a] == 1 {
            check_parameters(s, options.radius_factor).map_err(in_axis)?;
        } else {
            kernels[a] = gaussian_kernel(s, options.radius_factor, dims[a]).map_err(in_axis)?;
        }
    }
    convolve_separable(grid, &kernels, options.border, progress)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extreme_parameters_print_in_exponent_form() {
        let e = gaussian_kernel(1e300, 3.0, 10).unwrap_err();
        assert_eq!(
            e.message,
            "Gaussian radius 3e300 voxels (sigma 1e300 x factor 3) exceeds the axis's 10 samples"
        );
        let e = gaussian_kernel(-1e-300, 3.0, 10).unwrap_err();
        assert_eq!(
            e.message,
            "Gaussian sigma must be finite and > 0, got -1e-300"
        );
    }

    #[test]
    fn vtk_kernel_size_and_normalisation() {
        let k = gaussian_kernel(2.0, 3.0, 100).unwrap();
        assert_eq!(k.weights().len(), 13);
        assert!((k.weights().iter().sum::<f64>() - 1.0).abs() < 1e-15);
        // ⌊1.6 · 3⌋ = 4: VTK truncates, it does not round up.
        assert_eq!(gaussian_kernel(1.6, 3.0, 100).unwrap().radius(), 4);
        let w = k.weights();
        assert!((w[7] / w[6] - (-1.0f64 / 8.0).exp()).abs() < 1e-15);
        assert!(gaussian_kernel(0.0, 3.0, 100).is_err());
        assert!(gaussian_kernel(f64::NAN, 3.0, 100).is_err());
        assert!(gaussian_kernel(2.0, 3.0, 5).is_err());
    }
}
