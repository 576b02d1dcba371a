//! Curvilinear grids: the i, j, k topology of a regular grid (vertices stored
//! x-fastest, `index = i + nx·(j + ny·k)`) with an arbitrary position (f64 xyz)
//! and an f32 sample at every vertex.
//!
//! Each cell is the image of the unit cube under the trilinear map
//! `x(ξ) = Σ_c w_c(ξ)·x_c` of its 8 corners (VTK's hexahedron), and samples are
//! interpolated trilinearly in ξ. Conventions:
//!
//! * **Validity.** At least 2 vertices on each of the 3 axes (a 2D sheet has no
//!   volume to locate points in); finite positions and samples; at most
//!   2³² − 1 vertices. Every cell's Jacobian determinant, checked at its 8 corners
//!   and its centre (Verdict's hexahedron Jacobian test), must be nonzero
//!   (scaled Jacobian above 1e-10) with one sign for the whole grid; otherwise
//!   the grid is rejected as degenerate, naming the first bad cell. A grid whose
//!   cells are all negatively oriented (a left-handed i, j, k) is accepted:
//!   nothing below depends on the orientation. Cells that overlap without
//!   folding (a grid wrapping onto itself) are not detected.
//! * **Location.** Uniform bins over the bounding box list the cells whose
//!   boxes overlap them; a point lies in a candidate cell when inverting the
//!   cell's map finds ξ within `[−1e-9, 1 + 1e-9]³` (the returned ξ is clamped
//!   to `[0, 1]³`). Newton's method from the cell's centre is tried on every
//!   candidate first; only when it places the point in none of them does a
//!   robust subdivision search (see `hex.rs`) retry them, so strongly
//!   distorted cells are handled without slowing down the common case. A point
//!   on a face shared by several cells belongs to the one with the lowest
//!   linear cell index `i + (nx−1)·(j + (ny−1)·k)` (among those found by the
//!   first pass, when that pass finds one).
//! * **Sampling.** Linear: trilinear in ξ, in f64, rounded once to f32; the
//!   gradient in world units by the chain rule, ∇f = J⁻ᵀ·∇_ξ f. Nearest: the
//!   cell corner nearest in ξ (ties at ½, within 1e-9, go up), gradient 0.
//! * **Outside.** [`Outside::Clamp`] samples the nearest point of the grid's
//!   boundary surface (the bilinear faces of the boundary cells), as a regular
//!   grid's clamp does; the gradient keeps only its components along the
//!   boundary there (tangential on a face, along the edge on an edge, zero at a
//!   corner), since the extended function is constant along the others.
//!   `Constant` and `Report` behave as for regular grids.
//!
//! [`Outside::Clamp`]: crate::grid::Outside::Clamp

mod bins;
mod boundary;
mod hex;
mod locate;
mod patch;
mod sample;
mod validate;

#[cfg(test)]
mod tests;

use crate::{Error, Result};

use bins::CellIndex;
use boundary::Boundary;

/// A structured grid of arbitrarily positioned vertices with f32 samples.
/// Immutable once built: any number of threads may query it concurrently.
#[derive(Clone)]
pub struct CurvilinearGrid {
    dims: [usize; 3],
    points: Vec<[f64; 3]>,
    values: Vec<f32>,
    cells: CellIndex,
    boundary: Boundary,
}

impl std::fmt::Debug for CurvilinearGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CurvilinearGrid")
            .field("dims", &self.dims)
            .field("bounds", &self.bounds())
            .finish_non_exhaustive()
    }
}

impl CurvilinearGrid {
    /// Builds a grid from vertex positions (world units) and samples, both
    /// x-fastest with `dims[0]·dims[1]·dims[2]` entries, taking ownership of
    /// them. Validation, the cell index used for point location and the
    /// boundary hierarchy used for clamping run in parallel on Tessera's pool;
    /// the result does not depend on the thread count.
    ///
    /// Errors: `InvalidArgument` for dims below 2, wrong lengths, non-finite
    /// positions or samples, more than 2³² − 1 vertices; `Degenerate` for a
    /// folded, flat or inverted cell (the message names its (i, j, k));
    /// `OutOfMemory`.
    pub fn new(dims: [usize; 3], points: Vec<[f64; 3]>, values: Vec<f32>) -> Result<Self> {
        crate::parallel::install(|| {
            validate::check_inputs(dims, &points, &values)?;
            validate::check_cells(dims, &points)?;
            let cells = CellIndex::build(dims, &points)?;
            let boundary = Boundary::build(dims, &points)?;
            Ok(CurvilinearGrid {
                dims,
                points,
                values,
                cells,
                boundary,
            })
        })?
    }

    /// Vertices per axis (nx, ny, nz), each ≥ 2.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }
    /// Vertex positions, x-fastest, world units.
    pub fn points(&self) -> &[[f64; 3]] {
        &self.points
    }
    /// Samples, x-fastest.
    pub fn values(&self) -> &[f32] {
        &self.values
    }
    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.points.len()
    }
    /// Always false: a grid has at least 8 vertices.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
    /// Linear index of vertex (i, j, k).
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }
    /// Axis-aligned bounding box of the vertices: lower and upper corners.
    pub fn bounds(&self) -> [[f64; 3]; 2] {
        self.cells.bounds()
    }
    /// Cells per axis, `dims − 1`.
    pub fn cell_dims(&self) -> [usize; 3] {
        self.dims.map(|d| d - 1)
    }

    /// (i, j, k) of the cell with linear index `c`.
    fn cell_ijk(&self, c: usize) -> [usize; 3] {
        cell_ijk(self.dims, c)
    }

    /// The 8 corner positions of cell `c`, corner `n` at offset
    /// `(n & 1, (n >> 1) & 1, n >> 2)` along (i, j, k).
    fn corners(&self, c: usize) -> [[f64; 3]; 8] {
        corner_ids(self.dims, self.cell_ijk(c)).map(|v| self.points[v])
    }
}

/// (i, j, k) of the cell with linear index `c` in a grid of `dims` vertices.
fn cell_ijk(dims: [usize; 3], c: usize) -> [usize; 3] {
    let (cx, cy) = (dims[0] - 1, dims[1] - 1);
    [c % cx, (c / cx) % cy, c / (cx * cy)]
}

/// Vertex indices of the corners of cell (i, j, k), in [`hex`] corner order.
fn corner_ids(dims: [usize; 3], [i, j, k]: [usize; 3]) -> [usize; 8] {
    let (sy, sz) = (dims[0], dims[0] * dims[1]);
    let base = i + sy * j + sz * k;
    [0, 1, sy, sy + 1, sz, sz + 1, sz + sy, sz + sy + 1].map(|o| base + o)
}

/// A `Degenerate` error.
fn degenerate(message: String) -> Error {
    Error::new(crate::ErrorKind::Degenerate, message)
}
