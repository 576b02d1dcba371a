//! Tessera: scientific-visualization building blocks with a stable C ABI.
//!
//! The crate is organised by capability (see `DESIGN.md` in the shared folder):
//!
//! * [`grid`]: regular grids of scalar samples, point location, nearest and
//!   trilinear sampling, and the Marschner–Lobb test signal;
//! * [`recon`]: reconstruction kernels (Keys, BC-splines, interpolating
//!   B-splines) with derivatives, tensor-product sampling, resampling;
//! * [`filter`]: separable convolution, Gaussian smoothing, gradient operators;
//! * [`tet`]: tetrahedral meshes (half-faces, point location, interpolation,
//!   gradients, quality, grid tetrahedralization);
//! * [`surface`]: polygon surface meshes, their edges, topology checks, area
//!   and volume;
//! * [`io`]: NRRD, raw and VTK legacy volumes, PNG images;
//! * [`ffi`]: the C ABI (`include/tessera.h`), a thin layer over the modules above.
//!
//! Parallel work runs on Tessera's own thread pool ([`parallel`]), whose size the
//! host sets, so Tessera never competes with a host's own pool.

pub mod contour;
pub mod error;
pub mod ffi;
pub mod filter;
pub mod grid;
pub mod io;
pub mod memory;
pub mod parallel;
mod pow2;
pub mod progress;
pub mod recon;
pub mod render;
pub mod subdiv;
pub mod surface;
pub mod tet;
mod vec3;

pub use error::{Error, ErrorKind, Result};

/// Crate version, e.g. `"0.1.0"`.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Version of the C ABI (see `tsr_abi_version`).
pub use ffi::TSR_ABI_VERSION as ABI_VERSION;
