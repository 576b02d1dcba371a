//! NRRD files (teem's "nearly raw raster data", format versions 1 to 5) holding
//! one scalar per sample on a 1-, 2- or 3-D axis-aligned grid.
//!
//! Reading follows the NRRD0005 specification and teem's conventions:
//! attached (`.nrrd`) or detached (`.nhdr` plus one data file) data, raw, gzip
//! or ascii encoding, either byte order, `line skip` and `byte skip`. Geometry
//! comes from `space directions` (axis-aligned only) and `space origin`, or
//! else `spacings` and `axis mins`; spacing defaults to 1 and origin to 0.
//! A `none` direction (teem's mark of a non-spatial axis) is accepted only
//! with that axis's spacing in `spacings`, since every axis of a scalar grid
//! is spatial. `kinds`, `centers`, `axis maxs` and `thicknesses` must have one
//! entry per axis, and no axis may be of a component kind (`vector`,
//! `RGB-color` …). An axis with a negative direction is flipped so that
//! every world position keeps its value. Writing produces NRRD0004 with
//! little-endian data.
//!
//! Reads are bounded by what the header promises: the header up to its
//! blank line (at most 1 MiB), then exactly the samples' bytes
//! plus one to see excess; a regular data file's size is checked before any
//! sample is read, and a device or pipe (`data file: /dev/zero`) is read no
//! further.

mod data;
mod fields;
mod geometry;
mod header;
mod write;

#[cfg(test)]
mod tests;

use std::path::Path;

use crate::grid::Grid;
use crate::io::bounded::Source;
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

/// Most bytes of a header, the blank line that ends it included: 1 MiB
/// (teem's headers are a few hundred bytes; key/value comments can be long).
const HEADER_LIMIT: u64 = 1 << 20;

/// Reads a NRRD file (attached `.nrrd` or detached `.nhdr` header). The
/// header is read line by line up to the blank line that ends it, then only
/// the bytes it promises: see [`data::read_values`].
pub fn read(path: &Path) -> Result<Grid> {
    let mut source = Source::open(path)?;
    let bytes = read_header(&mut source)?;
    let header = header::parse(path, &bytes)?;
    let values = data::read_values(path, &header, source)?;
    crate::io::samples::to_grid(
        path,
        header.dims,
        header.origin,
        header.spacing,
        values,
        header.ty,
    )
}

/// The header's lines, up to and including the blank line that ends it (or
/// the end of the file); only the first line when it is not NRRD magic, so
/// that the parser reports that without reading on.
fn read_header(source: &mut Source) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    loop {
        let start = bytes.len();
        let budget = HEADER_LIMIT.saturating_sub(start as u64);
        let n = source.read_line(&mut bytes, budget)?;
        let line = &bytes[start..];
        let blank = line == b"\n" || line == b"\r\n";
        let at_end = n == 0 && budget > 0;
        if at_end || blank || (start == 0 && !line.starts_with(b"NRRD000")) {
            return Ok(bytes);
        }
        if n as u64 == budget && !line.ends_with(b"\n") {
            return Err(Error::parse(format!(
                "{}: the header is longer than {} MiB without the blank line that ends it",
                source.path().display(),
                HEADER_LIMIT >> 20
            )));
        }
    }
}
