//! Tetrahedral meshes: the half-face data structure, point location by
//! walking, barycentric interpolation and gradients, quality measures and the
//! tetrahedralization of grids.
//!
//! Orientation convention: a tet (x0, x1, x2, x3) is positive when
//! det[x1−x0, x2−x0, x3−x0] > 0 (the 4×4 determinant with a homogeneous row
//! of ones has the opposite sign). Half-face f of tet t is 4·t + f, the face
//! opposite local vertex f, with vertex order (1,2,3), (0,3,2), (0,1,3),
//! (1,0,2): counter-clockwise seen from outside a positive tet.

mod data;
pub mod delaunay;
mod fixed;
pub mod grid_tets;
mod interp;
pub(crate) mod link;
mod locate;
mod mesh;
pub mod predicates;
pub mod quality;

pub use data::TetData;
pub use delaunay::{delaunay, delaunay_with_progress, Delaunay};
pub use grid_tets::{tetrahedralize_curvilinear, tetrahedralize_grid, CellSplit};
pub use interp::Interpolated;
pub use link::link_half_faces;
pub use locate::OUTSIDE;
pub use mesh::{
    BoundarySurface, BuildOptions, TetMesh, BOUNDARY, FACE_VERTICES, MAX_COORDINATE, MAX_TETS,
};
pub use quality::{qualities, quality_stats, tet_quality, QualityStats, TetQuality};
