//! The volume as the renderer reconstructs it: values and shading
//! gradients at continuous positions with the render's [`Filter`].

use std::sync::Arc;

use crate::grid::Grid;
use crate::recon::{Kernel, Sampler, SamplerOptions};
use crate::render::{gradient_components, Filter};
use crate::Result;

/// The recon kernel of a render filter: trilinear, the interpolating cubic
/// B-spline on prefiltered coefficients (mirrored border), Catmull–Rom.
pub(super) fn kernel(filter: Filter) -> Kernel {
    match filter {
        Filter::Linear => Kernel::Linear,
        Filter::CubicBSpline => Kernel::InterpolatingBSpline,
        Filter::CatmullRom => Kernel::CATMULL_ROM,
    }
}

/// A grid prepared for one filter, with its precomputed gradients when
/// asked for.
pub(super) struct Volume {
    value: Sampler,
    /// Central differences (world units, edge samples repeated) of each
    /// component, reconstructed with the same filter.
    gradients: Option<[Sampler; 3]>,
}

const OPTIONS: SamplerOptions = SamplerOptions {
    outside: crate::grid::Outside::Clamp,
    evaluation: crate::recon::Evaluation::Direct,
};

impl Volume {
    /// Errors: a grid too small for the filter (see [`Sampler::new`]).
    pub(super) fn new(grid: &Grid, filter: Filter, precomputed: bool) -> Result<Self> {
        let kernel = kernel(filter);
        let value = Sampler::new(Arc::new(grid.clone()), kernel)?;
        let gradients = if precomputed {
            let component = |values: Vec<f32>| -> Result<Sampler> {
                let c = Grid::new(grid.dims(), grid.origin(), grid.spacing(), values)?;
                Sampler::new(Arc::new(c), kernel)
            };
            let [x, y, z] = gradient_components(grid)?;
            Some([component(x)?, component(y)?, component(z)?])
        } else {
            None
        };
        Ok(Volume { value, gradients })
    }

    /// The reconstructed value at world point `p` (clamped to the box).
    pub(super) fn value(&self, p: [f64; 3]) -> f32 {
        self.value.sample_unchecked::<0>(p, &OPTIONS).value
    }

    /// The shading gradient at `p` in value units per world unit: the
    /// filter's derivative, or the reconstructed precomputed gradient.
    pub(super) fn gradient(&self, p: [f64; 3]) -> [f64; 3] {
        match &self.gradients {
            Some(g) => g
                .each_ref()
                .map(|s| s.sample_unchecked::<0>(p, &OPTIONS).value as f64),
            None => self
                .value
                .sample_unchecked::<1>(p, &OPTIONS)
                .gradient
                .map(f64::from),
        }
    }
}
