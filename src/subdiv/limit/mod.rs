//! Limit evaluation: limit positions and tangents at the vertices of any
//! level (OpenSubdiv's `PrimvarRefinerReal<double>::Limit`, Catmark and
//! Loop masks), and exact evaluation of the Catmull–Clark limit surface
//! with first derivatives at any ptex (face, u, v).
//!
//! Vertex masks act on a vertex, the far ends of its incident edges and
//! (Catmark) the vertex opposite it in each incident face, with edges and
//! faces ordered counter-clockwise as OpenSubdiv orders them (face i lies
//! between edges i and i + 1; a boundary vertex starts at its leading
//! boundary edge; an interior vertex starts where OpenSubdiv's refinement
//! puts its first face; a non-manifold vertex keeps the order in which
//! that refinement lists its edges and faces). The rule of a vertex is
//! that of its level: semi-sharp edges and vertices count as sharp, as in
//! OpenSubdiv.
//!
//! The evaluator descends from the base face through local one-level
//! refinements of the one-ring of the face holding the point until that
//! face is a regular B-spline patch (interior, or next to infinitely sharp
//! edges and boundaries through mirrored phantom points); at exactly an
//! irregular vertex it applies the limit masks. See `docs/subdiv-limit.md`.

use std::collections::HashMap;

use rayon::prelude::*;

use super::{
    Boundary, CatmarkOptions, Creasing, Level, LoopOptions, LoopWeights, Refiner, Tags,
    TriangleRule, INFINITELY_SHARP,
};

mod evaluate;
mod loop_patch;
mod masks;
mod patch;
mod rings;
mod stencils;

use crate::{Error, Result};
pub use evaluate::{LimitEvaluator, LimitSample, LimitSamples};
use masks::*;
use patch::*;
use rings::*;
pub use stencils::{
    limit_catmark, limit_loop, limit_loop_refined, limit_stencils_catmark, limit_stencils_loop,
    limit_stencils_loop_refined, Limit, LimitStencils,
};
