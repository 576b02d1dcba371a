//! Volume filtering: separable convolution with any 1D kernel per axis,
//! Gaussian smoothing, gradient operators and gradient magnitude.
//!
//! All filters run on Tessera's pool, report progress per z-slice with
//! cancellation, and give bit-identical results for any thread count.

pub mod bilateral;
mod border;
mod convolve;
mod gaussian;
mod gradient;
mod simd;
mod stencil;

pub use border::Border;
pub use convolve::{convolve_separable, Kernel1d};
pub use gaussian::{gaussian, gaussian_kernel, GaussianOptions, SigmaUnits};
pub use gradient::{gradient, gradient_into, gradient_magnitude, GradientOperator};
