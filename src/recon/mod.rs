//! Reconstruction: kernels (nearest, linear, Keys, BC-splines, interpolating
//! B-splines), their derivative filters, tensor-product sampling of regular
//! grids with value, gradient and Hessian, the linear-fetch formulation of
//! cubic filtering, and resampling.

pub mod accuracy;
mod kernel;
pub mod linear_fetch;
pub mod prefilter;
mod resample;
mod sampler;
mod taps;

pub use kernel::{Kernel, Weights, NEAREST_TIE};
pub use linear_fetch::Evaluation;
pub use resample::{resample, resample_with_progress, Geometry};
pub use sampler::{KernelSample, Sampler, SamplerOptions};
