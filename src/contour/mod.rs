//! Contouring: isosurfaces of scalar fields as [`SurfaceMesh`]es.
//!
//! [`SurfaceMesh`]: crate::surface::SurfaceMesh

mod marching_tets;

pub use marching_tets::marching_tetrahedra;
