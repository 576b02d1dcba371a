//! Subdivision surfaces. Topology is refined once into levels, each with
//! its incidences and sharpness, from which the masks that make its
//! vertices from the previous level's follow; any number of per-vertex
//! attributes (positions, colours, scalars) are then interpolated cheaply
//! and in parallel, the way OpenSubdiv separates `Far::TopologyRefiner`
//! from primvar refinement.
//!
//! Catmull–Clark follows OpenSubdiv's Catmark rules (see
//! `docs/opensubdiv-rules.md`): boundaries (edge-only, or edge-and-corner),
//! infinitely sharp and semi-sharp creases with uniform or Chaikin decay,
//! sharp corners, darts, non-manifold edges and vertices made sharp, holes,
//! and both triangle rules; vertices and faces are numbered as OpenSubdiv
//! numbers them. Loop follows OpenSubdiv's Loop rules with the same
//! sharpness, boundary and hole support, on triangle meshes.

mod butterfly;
mod catmark;
mod centroid;
mod crease;
mod curve;
mod dimension_rule;
mod features;
mod limit;
mod loop_scheme;
mod mlcs;
mod quad_split;
mod refiner;
#[cfg(test)]
mod repeated_vertex_tests;
mod shape;
mod topology;
mod tri_split;
mod vertex_point;

pub use butterfly::{butterfly, butterfly_with_progress};
pub use catmark::TriangleRule;
pub use centroid::{subdivide_centroid, subdivide_centroid_with_progress};
pub use crease::Creasing;
pub use curve::{
    bspline_limit, curve_output_points, subdivide_curve, CurveScheme, FOUR_POINT_TENSION,
};
pub use features::tag_features;
pub use limit::{
    limit_catmark, limit_loop, limit_loop_refined, limit_stencils_catmark, limit_stencils_loop,
    limit_stencils_loop_refined, Limit, LimitEvaluator, LimitSample, LimitSamples, LimitStencils,
};
pub use loop_scheme::LoopWeights;
pub use mlcs::{
    hex_vertex_dimensions, subdivide_hex, subdivide_hex_with_progress, HexTags, MlcsOptions,
};
use refiner::{check_levels, Counts};
pub use refiner::{Boundary, CatmarkOptions, LoopOptions, Refiner, Tags};
pub use shape::SubdivShape;
pub use topology::{Level, INFINITELY_SHARP};
