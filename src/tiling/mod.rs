//! Surfaces from planar cross-sections (contour tiling), after Bajaj,
//! Coyle and Lin, *Arbitrary topology shape reconstruction from planar
//! cross sections* (GMIP 58(6), 1996), following the seven steps of the
//! course notes ("Meshing I"). Built so far: step 1, the checked and nested
//! closed contours of every slice ([`Sections`]); step 3, the
//! correspondence between contours of adjacent slices
//! ([`correspondences`]); and [`tile`]: one least-area band per group of
//! corresponding contours, through augmented contours where a group
//! branches (step 2), roofs at mid-slab over regions with no partner, and
//! flat caps on the first and last slices. Every topological decision uses
//! exact planar predicates. [`tetrahedralize`] fills the tiled solid with
//! tets slab by slab (Meshing II), bounded by the surface itself.
//!
//! Floor: an algorithm module over `contour`'s polygon stacks; it never
//! imports `io`.

mod band;
mod bridge;
mod cap;
mod checks;
mod correspond;
mod front;
mod planar;
mod roof;
mod sections;
mod slab_tets;
mod tiler;

pub use checks::{check_surface, SurfaceChecks, INTERSECTION_LIMIT};
pub use correspond::{correspondences, interiors_overlap};
pub use planar::Point;
pub use sections::{Contour, Orientation, Section, Sections};
pub use slab_tets::{
    check_tets, tetrahedralize, tetrahedralize_with_progress, SlabTets, TetChecks,
};
pub use tiler::{tile, tile_with_progress, TileOptions};
