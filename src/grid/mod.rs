//! Regular (voxel) grids: scalar samples at the vertices of an axis-aligned
//! lattice, `x_i = origin + i·spacing`, stored x-fastest
//! (`index = i + nx·(j + ny·k)`).
//!
//! Samples are read as u8, u16, i16 or f32 and held as f32; the type they were
//! read as is remembered so that files are written back in it.

pub mod batch;
mod curvilinear;
mod locate;
mod marschner_lobb;
mod sample;

pub use curvilinear::CurvilinearGrid;
pub use locate::{locate_axis, AxisLocation, CellLocation};
pub use marschner_lobb::{marschner_lobb, MarschnerLobb};
pub use sample::{
    check_batch_finite, finite_point, Outside, Reconstruction, Sample, SampleOptions, NEAREST_TIE,
};

use crate::error::{Num, Nums};
use crate::{Error, Result};

/// The scalar type samples were supplied or stored in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScalarType {
    U8,
    U16,
    I16,
    F32,
}

impl ScalarType {
    /// Size of one sample in bytes.
    pub fn size(self) -> usize {
        match self {
            ScalarType::U8 => 1,
            ScalarType::U16 | ScalarType::I16 => 2,
            ScalarType::F32 => 4,
        }
    }
}

/// Borrowed samples in one of the supported scalar types.
#[derive(Debug, Clone, Copy)]
pub enum Scalars<'a> {
    U8(&'a [u8]),
    U16(&'a [u16]),
    I16(&'a [i16]),
    F32(&'a [f32]),
}

impl Scalars<'_> {
    pub fn len(&self) -> usize {
        match self {
            Scalars::U8(s) => s.len(),
            Scalars::U16(s) => s.len(),
            Scalars::I16(s) => s.len(),
            Scalars::F32(s) => s.len(),
        }
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    pub fn scalar_type(&self) -> ScalarType {
        match self {
            Scalars::U8(_) => ScalarType::U8,
            Scalars::U16(_) => ScalarType::U16,
            Scalars::I16(_) => ScalarType::I16,
            Scalars::F32(_) => ScalarType::F32,
        }
    }
}

/// A regular grid of f32 samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    dims: [usize; 3],
    origin: [f64; 3],
    spacing: [f64; 3],
    scalar_type: ScalarType,
    values: Vec<f32>,
}

/// The number of vertices of a `dims` grid, if it fits u32 mesh indices.
pub(crate) fn vertex_count(dims: [usize; 3]) -> Option<usize> {
    dims.iter()
        .try_fold(1usize, |n, &d| n.checked_mul(d))
        .filter(|&n| n <= u32::MAX as usize)
}

/// Checks dims, origin and spacing and returns the number of samples.
pub fn check_geometry(dims: [usize; 3], origin: [f64; 3], spacing: [f64; 3]) -> Result<usize> {
    if let Some(a) = (0..3).find(|&a| dims[a] == 0) {
        return Err(Error::invalid(format!(
            "grid dims must be at least 1 on every axis, got {dims:?} (axis {a} is 0)"
        )));
    }
    let count = dims
        .iter()
        .try_fold(1usize, |acc, &d| acc.checked_mul(d))
        .filter(|&n| {
            n.checked_mul(std::mem::size_of::<f32>())
                .is_some_and(|b| b <= isize::MAX as usize)
        })
        .ok_or_else(|| Error::invalid(format!("grid dims {dims:?} overflow the address space")))?;
    for a in 0..3 {
        if !origin[a].is_finite() {
            return Err(Error::invalid(format!(
                "grid origin must be finite, got {}",
                Nums(&origin)
            )));
        }
        if !(spacing[a].is_finite() && spacing[a] > 0.0) {
            return Err(Error::invalid(format!(
                "grid spacing must be finite and > 0, got {}",
                Nums(&spacing)
            )));
        }
        let extent = origin[a] + spacing[a] * (dims[a] - 1) as f64;
        if !extent.is_finite() {
            return Err(Error::invalid(format!(
                "grid extent on axis {a} is not finite (origin {}, spacing {}, {} samples)",
                Num(origin[a]),
                Num(spacing[a]),
                dims[a]
            )));
        }
    }
    Ok(count)
}

/// [`check_geometry`], and that `len` samples fill the grid; returns the
/// sample count.
fn check_sample_count(
    dims: [usize; 3],
    origin: [f64; 3],
    spacing: [f64; 3],
    len: usize,
) -> Result<usize> {
    let count = check_geometry(dims, origin, spacing)?;
    if len != count {
        return Err(Error::invalid(format!(
            "grid {}x{}x{} needs {count} samples, got {len}",
            dims[0], dims[1], dims[2]
        )));
    }
    Ok(count)
}

/// An empty vector with capacity for `count` samples, advised to be huge
/// pages ([`crate::memory::buffer`]): sampling at random points of a large
/// volume is bound by TLB misses, and 2 MiB pages remove most of them.
pub fn sample_buffer(count: usize) -> Result<Vec<f32>> {
    crate::memory::buffer(count, "grid samples")
}

impl Grid {
    /// Creates an f32 grid that takes ownership of `values`.
    pub fn new(
        dims: [usize; 3],
        origin: [f64; 3],
        spacing: [f64; 3],
        values: Vec<f32>,
    ) -> Result<Self> {
        Self::with_type(dims, origin, spacing, values, ScalarType::F32)
    }

    /// Creates a grid of already-converted samples that were read as `scalar_type`.
    pub fn with_type(
        dims: [usize; 3],
        origin: [f64; 3],
        spacing: [f64; 3],
        values: Vec<f32>,
        scalar_type: ScalarType,
    ) -> Result<Self> {
        check_sample_count(dims, origin, spacing, values.len())?;
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid(format!(
                "sample {i} is not finite ({}); grids hold finite values only",
                values[i]
            )));
        }
        Ok(Grid {
            dims,
            origin,
            spacing,
            scalar_type,
            values,
        })
    }

    /// Creates a grid by converting (copying) samples of any supported type.
    pub fn from_scalars(
        dims: [usize; 3],
        origin: [f64; 3],
        spacing: [f64; 3],
        data: Scalars<'_>,
    ) -> Result<Self> {
        let count = check_sample_count(dims, origin, spacing, data.len())?;
        let mut values = sample_buffer(count)?;
        match data {
            Scalars::U8(s) => values.extend(s.iter().map(|&v| v as f32)),
            Scalars::U16(s) => values.extend(s.iter().map(|&v| v as f32)),
            Scalars::I16(s) => values.extend(s.iter().map(|&v| v as f32)),
            Scalars::F32(s) => values.extend_from_slice(s),
        }
        Self::with_type(dims, origin, spacing, values, data.scalar_type())
    }

    /// Samples per axis (nx, ny, nz).
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }
    /// Position of sample (0, 0, 0), world units.
    pub fn origin(&self) -> [f64; 3] {
        self.origin
    }
    /// Distance between neighbouring samples per axis, world units.
    pub fn spacing(&self) -> [f64; 3] {
        self.spacing
    }
    /// The type the samples were read as (the type files are written in).
    pub fn scalar_type(&self) -> ScalarType {
        self.scalar_type
    }
    /// All samples, x-fastest.
    pub fn values(&self) -> &[f32] {
        &self.values
    }
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.values.len()
    }
    /// Always false: a grid has at least one sample.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
    /// Linear index of sample (i, j, k).
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }
    /// Sample (i, j, k).
    pub fn value(&self, i: usize, j: usize, k: usize) -> f32 {
        self.values[self.index(i, j, k)]
    }
    /// World position of sample (i, j, k).
    pub fn position(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        let ijk = [i, j, k];
        std::array::from_fn(|a| self.origin[a] + ijk[a] as f64 * self.spacing[a])
    }
    /// Lower and upper corners of the domain.
    pub fn bounds(&self) -> [[f64; 3]; 2] {
        let last = self.position(self.dims[0] - 1, self.dims[1] - 1, self.dims[2] - 1);
        [self.origin, last]
    }
    /// Smallest and largest sample.
    pub fn range(&self) -> [f32; 2] {
        self.values
            .iter()
            .fold([f32::INFINITY, f32::NEG_INFINITY], |[lo, hi], &v| {
                [lo.min(v), hi.max(v)]
            })
    }
    /// Consumes the grid and returns its samples.
    pub fn into_values(self) -> Vec<f32> {
        self.values
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometry_errors_print_extreme_numbers_in_exponent_form() {
        let e = check_geometry([2, 1, 1], [1e308, 0.0, 0.0], [1e308, 1.0, 1.0]).unwrap_err();
        assert_eq!(
            e.message,
            "grid extent on axis 0 is not finite (origin 1e308, spacing 1e308, 2 samples)"
        );
        let e = check_geometry([1, 1, 1], [0.0; 3], [-1e300, 1.0, 1.0]).unwrap_err();
        assert_eq!(
            e.message,
            "grid spacing must be finite and > 0, got (-1e300, 1, 1)"
        );
    }

    #[test]
    fn rejects_bad_geometry() {
        let e = Grid::new([0, 2, 2], [0.0; 3], [1.0; 3], vec![]).unwrap_err();
        assert!(e.message.contains("axis 0 is 0"), "{}", e.message);
        let e = Grid::new([2, 2, 2], [0.0; 3], [1.0, 0.0, 1.0], vec![0.0; 8]).unwrap_err();
        assert!(e.message.contains("spacing"));
        let e = Grid::new([2, 2, 2], [0.0, f64::NAN, 0.0], [1.0; 3], vec![0.0; 8]).unwrap_err();
        assert!(e.message.contains("origin"));
        let e = Grid::new([usize::MAX, 2, 2], [0.0; 3], [1.0; 3], vec![]).unwrap_err();
        assert!(e.message.contains("overflow"));
        let e = Grid::new([2, 2, 2], [0.0; 3], [1.0; 3], vec![0.0; 7]).unwrap_err();
        assert!(e.message.contains("needs 8 samples, got 7"));
        let e = Grid::new([2, 1, 1], [0.0; 3], [1.0; 3], vec![0.0, f32::NAN]).unwrap_err();
        assert!(e.message.contains("sample 1"));
    }

    #[test]
    fn converts_scalar_types() {
        let g = Grid::from_scalars([3, 1, 1], [0.0; 3], [1.0; 3], Scalars::I16(&[-5, 0, 32767]))
            .unwrap();
        assert_eq!(g.values(), &[-5.0, 0.0, 32767.0]);
        assert_eq!(g.scalar_type(), ScalarType::I16);
        let g =
            Grid::from_scalars([2, 1, 1], [0.0; 3], [1.0; 3], Scalars::U16(&[65535, 1])).unwrap();
        assert_eq!(g.values(), &[65535.0, 1.0]);
        assert_eq!(g.range(), [1.0, 65535.0]);
    }

    #[test]
    fn indexing_is_x_fastest() {
        let g = Grid::new(
            [2, 3, 4],
            [1.0, 2.0, 3.0],
            [0.5, 1.0, 2.0],
            (0..24).map(|v| v as f32).collect(),
        )
        .unwrap();
        assert_eq!(g.value(1, 2, 3), (1 + 2 * (2 + 3 * 3)) as f32);
        assert_eq!(g.bounds(), [[1.0, 2.0, 3.0], [1.5, 4.0, 9.0]]);
    }
}
