//! Tessera: scientific-visualization building blocks, the Rust library.
//! The C ABI (`crates/tessera-capi`, `include/tessera.h`) and the `tessera`
//! command-line tool (`crates/tessera-cli`) are separate crates over it; this
//! crate imports neither (docs/architecture.md).
//!
//! The crate is organised by capability:
//!
//! * [`attributes`]: named per-vertex (or per-cell) arrays shared by the mesh
//!   types;
//! * [`grid`]: regular grids of scalar samples, point location, nearest and
//!   trilinear sampling, and the Marschner–Lobb test signal;
//! * [`recon`]: reconstruction kernels (Keys, BC-splines, interpolating
//!   B-splines) with derivatives, tensor-product sampling, resampling;
//! * [`filter`]: separable convolution, Gaussian smoothing, gradient operators;
//! * [`tet`]: tetrahedral meshes (half-faces, point location, interpolation,
//!   gradients, quality, grid tetrahedralization);
//! * [`hex`]: hexahedral meshes (VTK hex order, validated, face and edge
//!   topology linked in O(n), boundary quads, attributes; block shapes), which
//!   MLCS in [`subdiv`] refines;
//! * [`surface`]: polygon surface meshes, their edges, topology checks, area
//!   and volume;
//! * [`io`]: NRRD, raw and VTK legacy volumes, PNG images;
//!
//! Parallel work runs on Tessera's own thread pool ([`parallel`]), whose size the
//! host sets, so Tessera never competes with a host's own pool.

pub mod attributes;
pub mod contour;
pub mod error;
pub mod filter;
pub mod grid;
pub mod hex;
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
