//! NRRD files (teem's "nearly raw raster data", format versions 1 to 5) holding
//! one scalar per sample on a 1-, 2- or 3-D axis-aligned grid.
//!
//! Reading follows the NRRD0005 specification and teem's conventions:
//! attached (`.nrrd`) or detached (`.nhdr` plus one data file) data, raw, gzip
//! or ascii encoding, either byte order, `line skip` and `byte skip`. Geometry
//! comes from `space directions` (axis-aligned only) and `space origin`, or
//! else `spacings` and `axis mins`; spacing defaults to 1 and origin to 0.
//! An axis with a negative direction is flipped so that every world position
//! keeps its value. Writing produces NRRD0004 with little-endian data.

mod data;
mod fields;
mod geometry;
mod header;
mod write;

#[cfg(test)]
mod tests;

use std::path::Path;

use crate::grid::Grid;
use crate::{Error, Result};

pub use write::write;

/// How the samples are encoded in the data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NrrdEncoding {
    /// Binary samples as they lie in memory (little endian when written).
    #[default]
    Raw,
    /// Raw samples compressed with gzip.
    Gzip,
    /// Whitespace-separated decimal text.
    Ascii,
}

/// Options for [`write`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NrrdWriteOptions {
    pub encoding: NrrdEncoding,
    /// Write the data to a separate file next to the header: the header's
    /// path with extension `.raw`, `.raw.gz` or `.txt` (by encoding).
    pub detached: bool,
}

/// Reads a NRRD file (attached `.nrrd` or detached `.nhdr` header).
pub fn read(path: &Path) -> Result<Grid> {
    let bytes = std::fs::read(path).map_err(|e| Error::io_at(path, e))?;
    let header = header::parse(path, &bytes)?;
    let values = data::read_values(path, &header, &bytes)?;
    crate::io::samples::to_grid(
        path,
        header.dims,
        header.origin,
        header.spacing,
        values,
        header.ty,
    )
}
