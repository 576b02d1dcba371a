//! Raw sample files: nothing but samples (after an optional header of known
//! size), x-fastest, in a type and byte order the caller states.

use std::path::Path;

use super::bounded::Source;
use super::samples::{self, DiskType};
use super::{write_file, Endian};
use crate::grid::{check_geometry, Grid, ScalarType};
use crate::{Error, Result};

/// What a raw file holds and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawLayout {
    /// Samples per axis (nx, ny, nz).
    pub dims: [usize; 3],
    /// Position of sample (0, 0, 0), world units.
    pub origin: [f64; 3],
    /// Distance between neighbouring samples per axis, world units (> 0).
    pub spacing: [f64; 3],
    pub scalar_type: ScalarType,
    pub endian: Endian,
    /// Bytes before the first sample, skipped.
    pub header_bytes: u64,
}

/// Reads a raw file. Its size must be exactly `header_bytes` plus the
/// samples; a larger file is rejected rather than silently truncated. A
/// regular file's size is checked before reading; a device or pipe is read
/// no further than one byte past the samples.
pub fn read(path: &Path, layout: &RawLayout) -> Result<Grid> {
    let count = check_geometry(layout.dims, layout.origin, layout.spacing)?;
    let ty = DiskType::from(layout.scalar_type);
    let need = samples::byte_count(path, count, ty)?;
    let mut source = Source::open(path)?;
    let expected = layout.header_bytes.checked_add(need as u64);
    let size_error = |size: u64| {
        let found = size.saturating_sub(layout.header_bytes);
        let problem = if found < need as u64 {
            "truncated"
        } else {
            "larger than the layout"
        };
        Error::parse(format!(
            "{}: file is {problem}: {size} bytes, expected exactly {} header bytes + {need} bytes of samples \
             ({count} {} samples){}",
            path.display(),
            layout.header_bytes,
            ty.name(),
            if found > need as u64 { "; set header_bytes to skip a leading header" } else { "" }
        ))
    };
    // A regular file's size is known before reading; a stream's is what it
    // gives, read up to one byte more than the samples.
    if let Some(size) = source.remaining().filter(|&s| Some(s) != expected) {
        return Err(size_error(size));
    }
    let skipped = source.skip(layout.header_bytes)?;
    let bytes = source.read_up_to((need as u64).saturating_add(1))?;
    let size = skipped + bytes.len() as u64;
    if Some(size) != expected {
        return Err(size_error(size));
    }
    let values = samples::decode(&bytes, ty, layout.endian)?;
    samples::to_grid(path, layout.dims, layout.origin, layout.spacing, values, ty)
}

/// Writes the samples of `grid` in its scalar type and byte order `endian`,
/// with no header.
pub fn write(grid: &Grid, path: &Path, endian: Endian) -> Result<()> {
    samples::check_representable(grid.values(), grid.scalar_type())?;
    write_file(path, |w| {
        samples::write_binary(w, grid.values(), grid.scalar_type(), endian)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::expect_error;
    use crate::io::testutil::scratch;
    use crate::ErrorKind;

    fn layout(scalar_type: ScalarType, endian: Endian, header_bytes: u64) -> RawLayout {
        RawLayout {
            dims: [3, 2, 1],
            origin: [1.0, -2.0, 0.5],
            spacing: [0.5, 2.0, 1.0],
            scalar_type,
            endian,
            header_bytes,
        }
    }

    #[test]
    fn round_trips_every_type_and_byte_order() {
        let dir = scratch("raw-round-trip");
        let values = [0.0, 1.0, 255.0, 7.0, 3.0, 100.0];
        for ty in [
            ScalarType::U8,
            ScalarType::U16,
            ScalarType::I16,
            ScalarType::F32,
        ] {
            for endian in [Endian::Little, Endian::Big] {
                let l = layout(ty, endian, 0);
                let g = Grid::with_type(l.dims, l.origin, l.spacing, values.to_vec(), ty).unwrap();
                let p = dir.join("g.raw");
                write(&g, &p, endian).unwrap();
                assert_eq!(std::fs::metadata(&p).unwrap().len(), 6 * ty.size() as u64);
                assert_eq!(read(&p, &l).unwrap(), g);
            }
        }
    }

    #[test]
    fn skips_header_and_reads_big_endian() {
        let dir = scratch("raw-header");
        let p = dir.join("h.raw");
        let mut bytes = b"HEAD".to_vec();
        for v in [-1i16, 2, -300, 4, 5, 32767] {
            bytes.extend_from_slice(&v.to_be_bytes());
        }
        std::fs::write(&p, &bytes).unwrap();
        let g = read(&p, &layout(ScalarType::I16, Endian::Big, 4)).unwrap();
        assert_eq!(g.values(), &[-1.0, 2.0, -300.0, 4.0, 5.0, 32767.0]);
        assert_eq!(g.scalar_type(), ScalarType::I16);
        assert_eq!(g.origin(), [1.0, -2.0, 0.5]);
    }

    #[test]
    fn rejects_wrong_sizes_and_bad_input() {
        let dir = scratch("raw-errors");
        let p = dir.join("s.raw");
        std::fs::write(&p, [0u8; 11]).unwrap();
        expect_error(
            read(&p, &layout(ScalarType::U16, Endian::Little, 0)),
            ErrorKind::Parse,
            "truncated: 11 bytes, expected exactly 0 header bytes + 12 bytes",
        );
        std::fs::write(&p, [0u8; 13]).unwrap();
        let e = read(&p, &layout(ScalarType::U16, Endian::Little, 0)).unwrap_err();
        assert!(
            e.message.contains("larger than the layout") && e.message.contains("header_bytes"),
            "{}",
            e.message
        );
        assert!(read(&p, &layout(ScalarType::U16, Endian::Little, 1)).is_ok());
        let e = read(&p, &layout(ScalarType::U16, Endian::Little, u64::MAX)).unwrap_err();
        assert!(e.message.contains("truncated"), "{}", e.message);
        let mut bad = layout(ScalarType::U8, Endian::Little, 0);
        bad.spacing[1] = 0.0;
        assert_eq!(read(&p, &bad).unwrap_err().kind, ErrorKind::InvalidArgument);
        let e = read(
            &dir.join("missing.raw"),
            &layout(ScalarType::U8, Endian::Little, 0),
        )
        .unwrap_err();
        assert_eq!(e.kind, ErrorKind::Io);
        assert!(e.message.contains("missing.raw"));
        let nan: Vec<u8> = [0.0f32, 1.0, f32::NAN, 0.0, 0.0, 0.0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        std::fs::write(&p, nan).unwrap();
        expect_error(
            read(&p, &layout(ScalarType::F32, Endian::Little, 0)),
            ErrorKind::Parse,
            "s.raw: sample 2 is not finite",
        );
    }

    #[test]
    fn refuses_values_the_type_cannot_hold() {
        let g = Grid::with_type(
            [2, 1, 1],
            [0.0; 3],
            [1.0; 3],
            vec![1.0, 300.0],
            ScalarType::U8,
        )
        .unwrap();
        let e = write(&g, &scratch("raw-range").join("r.raw"), Endian::Little).unwrap_err();
        assert_eq!(e.kind, ErrorKind::InvalidArgument);
    }
}
