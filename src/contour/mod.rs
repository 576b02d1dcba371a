//! Contouring: isosurfaces of scalar fields as [`SurfaceMesh`]es and
//! contours of 2D slices.
//!
//! Conventions shared by every contouring routine:
//! - a sample is *above* when its value is > iso, else *below*; a value
//!   equal to iso counts as below, so the contour passes through it
//!   (marching cubes' [`AmbiguousFaces::Vtk`] follows VTK instead: ≥ iso
//!   is above);
//! - the region above the iso-value is the *inside* (the bright object of a
//!   CT scan): surfaces face out of it (towards decreasing values) and 2D
//!   contours run counter-clockwise around it (outer boundaries
//!   counter-clockwise, holes clockwise);
//! - ambiguous faces are resolved by the asymptotic decider
//!   ([`decider`]), identically in 2D and 3D, unless marching cubes is
//!   asked for another [`AmbiguousFaces`] rule.
//!
//! [`SurfaceMesh`]: crate::surface::SurfaceMesh

mod cube_cases;
pub(crate) mod decider;
mod layer_bits;
mod marching_cubes;
mod marching_squares;
mod marching_tets;
mod polygon_stack;
mod vtk_cube_cases;

pub use marching_cubes::{
    marching_cubes, marching_cubes_with_progress, AmbiguousFaces, IsosurfaceOptions, Volume,
};
pub use marching_squares::{contour_slice, slice_frame, Polyline};
pub use marching_tets::{marching_tetrahedra, marching_tetrahedra_with_progress};
pub use polygon_stack::{PolygonStack, StackCounts, StackSlice};
