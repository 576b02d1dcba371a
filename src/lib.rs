//! Tessera: scientific-visualization building blocks, the Rust library.
//! The C ABI (`crates/tessera-capi`, `include/tessera.h`) and the `tessera`
//! command-line tool (`crates/tessera-cli`) are separate crates over it; this
//! crate imports neither (docs/architecture.md).
//!
//! The modules, by floor (what may import what: docs/architecture.md):
//!
//! Ground floor — imports nothing else from Tessera:
//! * [`error`]: the error type, its kinds, and [`error::Num`] for numbers in
//!   messages;
//! * [`memory`]: every buffer sized from input (fallible or unwinding to an
//!   error), huge-page advice, the memory budget and estimates;
//! * [`parallel`]: Tessera's own thread pool, whose size the host sets, so
//!   Tessera never competes with a host's pool;
//! * [`progress`]: progress callbacks with cancellation;
//! * [`attributes`]: named per-vertex (or per-cell) arrays of the mesh types;
//! * `vec3`, `pow2`, `cube` (private): small vector arithmetic; exact
//!   power-of-two rescaling for scale-free geometry; the unit cell's corner
//!   and face numbering.
//!
//! Data types:
//! * [`grid`]: regular and curvilinear grids of samples, point location,
//!   nearest and trilinear sampling, the Marschner–Lobb test signal;
//! * [`surface`]: polygon surface meshes, edges, topology checks, area,
//!   volume, shapes;
//! * [`tet`]: tetrahedral meshes (half-faces, location, interpolation,
//!   gradients, quality, grid tetrahedralization, Delaunay);
//! * [`hex`]: hexahedral meshes (VTK hex order, validated, faces and edges
//!   linked in O(n), boundary quads, block shapes, the multi-linear split).
//!
//! Algorithms:
//! * [`recon`]: reconstruction kernels (Keys, BC-splines, interpolating
//!   B-splines) with derivatives, tensor-product sampling, resampling;
//! * [`filter`]: separable convolution, Gaussian smoothing, gradients,
//!   bilateral filtering;
//! * [`contour`]: marching cubes, tets and squares, polygon stacks;
//! * [`subdiv`]: subdivision curves and surfaces (Catmull–Clark, Loop,
//!   centroid, butterfly), limits, feature tagging, MLCS on hex meshes;
//! * [`render`]: the wgpu renderer and the CPU reference renderer;
//! * [`tiling`]: surfaces from planar cross-sections (contour tiling; in
//!   progress: checked, nested contours and their correspondence).
//!
//! Files:
//! * [`io`]: every file format over the types above (volumes, images, tet,
//!   surface and hex meshes, point clouds, polygon stacks, subdivision
//!   shapes).

pub mod attributes;
pub mod contour;
mod cube;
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
pub mod tiling;
mod vec3;

pub use error::{Error, ErrorKind, Result};

/// Crate version, e.g. `"0.1.0"`.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
