//! Resampling a grid onto another regular grid with any kernel, like
//! `vtkImageResize` / `vtkImageReslice` without rotation.

use rayon::prelude::*;

use super::sampler::{Sampler, SamplerOptions};
use crate::grid::{check_geometry, sample_buffer, Grid, Outside};
use crate::progress::{Callback, Progress};
use crate::{parallel, Error, Result};

/// The lattice of a regular grid: sample counts, origin and spacing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    pub dims: [usize; 3],
    pub origin: [f64; 3],
    pub spacing: [f64; 3],
}

impl Geometry {
    /// The geometry of `grid`.
    pub fn of(grid: &Grid) -> Self {
        Geometry {
            dims: grid.dims(),
            origin: grid.origin(),
            spacing: grid.spacing(),
        }
    }

    /// `dims` samples spanning the same bounds as `grid` (an axis of 1 sample
    /// sits at the grid's origin on that axis).
    pub fn covering(grid: &Grid, dims: [usize; 3]) -> Self {
        let [lo, hi] = grid.bounds();
        Geometry {
            dims,
            origin: lo,
            spacing: std::array::from_fn(|a| {
                if dims[a] > 1 {
                    (hi[a] - lo[a]) / (dims[a] - 1) as f64
                } else {
                    grid.spacing()[a]
                }
            }),
        }
    }
}

/// Samples `sampler` at every vertex of `target`; the result has the source's
/// scalar type only if that is f32 (values are reconstructed in f32).
/// Deterministic; parallel over rows.
pub fn resample(sampler: &Sampler, target: &Geometry, options: &SamplerOptions) -> Result<Grid> {
    resample_with_progress(sampler, target, options, None)
}

/// [`resample`], reporting the fraction of rows done to `progress` (see
/// [`crate::progress`]); when it asks to cancel, the work stops and the
/// call fails with `Cancelled`.
pub fn resample_with_progress(
    sampler: &Sampler,
    target: &Geometry,
    options: &SamplerOptions,
    progress: Option<Callback<'_>>,
) -> Result<Grid> {
    if options.outside == Outside::Report {
        return Err(Error::invalid(
            "resampling needs a value everywhere: use the clamp or constant outside mode (TSR_OUTSIDE_CLAMP, TSR_OUTSIDE_CONSTANT), not report",
        ));
    }
    let count = check_geometry(target.dims, target.origin, target.spacing)?;
    let mut values = sample_buffer(count)?;
    values.resize(count, 0.0);
    let [nx, ny, nz] = target.dims;
    let progress = Progress::new((ny * nz) as u64, progress);
    parallel::install(|| {
        values
            .par_chunks_mut(nx)
            .enumerate()
            .try_for_each(|(row, out)| {
                let (j, k) = (row % ny, row / ny);
                for (i, v) in out.iter_mut().enumerate() {
                    let ijk = [i, j, k];
                    let p = std::array::from_fn(|a| {
                        target.origin[a] + ijk[a] as f64 * target.spacing[a]
                    });
                    *v = sampler.sample_unchecked::<0>(p, options).value;
                }
                progress.advance(1)
            })
    })??;
    Grid::new(target.dims, target.origin, target.spacing, values)
}
