//! Subdivision surfaces. Topology is refined once into levels, each with
//! the stencils that make its vertices from the previous level's; any
//! number of per-vertex attributes (positions, colours, scalars) are then
//! interpolated cheaply and in parallel, the way OpenSubdiv separates
//! `Far::TopologyRefiner` from primvar refinement.
//!
//! Catmull–Clark follows OpenSubdiv's Catmark rules (see
//! `docs/opensubdiv-rules.md`): boundaries (edge-only, or edge-and-corner),
//! infinitely sharp and semi-sharp creases with uniform sharpness decay,
//! sharp corners, darts, non-manifold edges and vertices made sharp, holes,
//! and both triangle rules; vertices and faces are numbered as OpenSubdiv
//! numbers them.

mod catmark;
mod limit;
mod stencils;
mod topology;

pub use catmark::TriangleRule;
pub use limit::{
    limit_catmark, limit_loop, limit_stencils_catmark, limit_stencils_loop, Limit, LimitEvaluator,
    LimitSample, LimitSamples, LimitStencils,
};
pub use stencils::Stencils;
pub use topology::{Level, INFINITELY_SHARP};

use crate::surface::SurfaceMesh;
use crate::{Error, Result};

/// How boundaries are interpolated (OpenSubdiv's
/// `VtxBoundaryInterpolation`). Boundary edges are infinitely sharp under
/// both; the difference is a corner with one face and two edges.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Boundary {
    /// A valence-2 corner follows the crease rule (1/8, 3/4, 1/8) and the
    /// boundary curve is a smooth cubic B-spline through it.
    #[default]
    EdgeOnly,
    /// A valence-2 corner is infinitely sharp: it stays where it is.
    EdgeAndCorner,
}

/// Catmull–Clark options; the defaults are OpenSubdiv's regression
/// defaults (edge-only boundaries, uniform creasing, `TRI_SUB_CATMARK`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CatmarkOptions {
    pub boundary: Boundary,
    pub triangles: TriangleRule,
}

/// Sharpness tags of a base mesh: edges given by their two vertices
/// (sharpness ≥ 0, [`INFINITELY_SHARP`] and above infinitely sharp,
/// fractional values allowed), vertices (corners), and hole faces.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tags {
    pub creases: Vec<([u32; 2], f32)>,
    pub corners: Vec<(u32, f32)>,
    pub holes: Vec<u32>,
}

/// A uniformly refined hierarchy: level 0 is the base mesh; level `l + 1`
/// is made from level `l` by `stencils(l + 1)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Refiner {
    levels: Vec<Level>,
    stencils: Vec<Stencils>,
}

impl Refiner {
    /// Refines a polygon mesh (faces as `offsets` into `indices` over
    /// `num_vertices` vertices) `levels` times by Catmull–Clark. Errors
    /// (`InvalidArgument`): faces with fewer than three or repeated
    /// vertices, indices out of range, tags naming non-edges or bad
    /// sharpness, and output too large to index with 32 bits (checked
    /// before refining).
    pub fn catmark(
        num_vertices: usize,
        offsets: &[usize],
        indices: &[u32],
        tags: &Tags,
        options: &CatmarkOptions,
        levels: usize,
    ) -> Result<Self> {
        let mut base = Level::new(
            num_vertices,
            offsets,
            indices,
            &tags.creases,
            &tags.corners,
            &tags.holes,
        )?;
        if options.boundary == Boundary::EdgeAndCorner {
            for v in 0..base.num_vertices() {
                if base.vertex_faces.row(v).len() == 1 && base.vertex_edges.row(v).len() == 2 {
                    base.vertex_sharpness[v] = INFINITELY_SHARP;
                }
            }
        }
        // Every level multiplies the face-vertex count by 4 at most (a
        // quad per face corner), after the first.
        let mut size = indices.len() as u128;
        let (mut nv, mut nf, mut ne) = (
            num_vertices as u128,
            base.num_faces() as u128,
            base.num_edges() as u128,
        );
        for _ in 0..levels {
            let (v, f, e) = (nv + nf + ne, size, 2 * ne + size);
            size *= 4;
            (nv, nf, ne) = (v, f, e);
            if nv >= u128::from(u32::MAX) || size >= u128::from(u32::MAX) {
                return Err(Error::invalid(format!(
                    "{levels} levels would make {nv} vertices and {size} face indices, more than 2^32 - 1"
                )));
            }
        }
        let mut refiner = Refiner {
            levels: vec![base],
            stencils: vec![Stencils::new()],
        };
        for _ in 0..levels {
            let (child, stencils) =
                catmark::refine(refiner.levels.last().expect("base"), options.triangles);
            refiner.levels.push(child);
            refiner.stencils.push(stencils);
        }
        Ok(refiner)
    }

    /// The number of refinements (the last level's index).
    pub fn max_level(&self) -> usize {
        self.levels.len() - 1
    }

    pub fn level(&self, l: usize) -> &Level {
        &self.levels[l]
    }

    /// The stencils that make level `l`'s vertices from level `l − 1`'s
    /// (`l ≥ 1`).
    pub fn stencils(&self, l: usize) -> &Stencils {
        &self.stencils[l]
    }

    /// An attribute with `components` values per base vertex, refined to
    /// level `l` (only the level being made and the one before it are held).
    pub fn interpolate(&self, base: &[f64], components: usize, l: usize) -> Result<Vec<f64>> {
        if base.len() != components * self.levels[0].num_vertices() {
            return Err(Error::invalid(format!(
                "{} values for {} vertices of {components} components",
                base.len(),
                self.levels[0].num_vertices()
            )));
        }
        if l > self.max_level() {
            return Err(Error::invalid(format!(
                "level {l}: refined to {} levels",
                self.max_level()
            )));
        }
        let mut values = base.to_vec();
        for s in &self.stencils[1..=l] {
            values = s.apply(&values, components)?;
        }
        Ok(values)
    }

    /// The surface of level `l` (holes left out) with positions refined from
    /// the base `positions`.
    pub fn surface(&self, l: usize, positions: &[[f64; 3]]) -> Result<SurfaceMesh> {
        let flat: Vec<f64> = positions.iter().flatten().copied().collect();
        let p = self.interpolate(&flat, 3, l)?;
        let (offsets, indices) = self.levels[l].surface_faces();
        SurfaceMesh::from_parts(
            p.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            offsets,
            indices,
        )
    }
}
