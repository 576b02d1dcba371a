//! VTK legacy files holding `STRUCTURED_POINTS` with one scalar array, ASCII
//! or BINARY (big endian, as the legacy format requires).
//!
//! The reader accepts what VTK's own reader accepts for such files:
//! keywords in any case, tokens separated by any whitespace, `SPACING` or
//! `ASPECT_RATIO`, scalar types `unsigned_char`, `unsigned_short`, `short`,
//! `float` and `double` (read into f32), and `COLOR_SCALARS name 1`, which is
//! how VTK writes unsigned char scalars (fractions of 255 in ASCII files).
//! Sections after the scalars are ignored. Negative spacings are flipped as
//! for NRRD. Tetrahedral meshes (`UNSTRUCTURED_GRID`) are in [`ugrid`].

pub mod polydata;
pub mod ugrid;
mod write;

#[cfg(test)]
mod tests;

use std::path::Path;

use super::samples::{self, DiskType};
use super::text::{at, Tokens};
use super::Endian;
use crate::grid::Grid;
use crate::{Error, Result};

pub use write::write;

/// Reads a VTK legacy structured-points file.
pub fn read(path: &Path) -> Result<Grid> {
    let bytes = crate::io::bounded::read_whole(path)?;
    let mut r = Reader::new(path, &bytes);
    let binary = r.preamble("STRUCTURED_POINTS")?.binary;
    let Lattice {
        dims,
        origin,
        spacing,
        count,
    } = r.structured_points()?;
    let (ty, color) = r.attribute()?;
    let values = if binary {
        r.binary(count, ty)?
    } else if color {
        let expected = "a color fraction in [0, 1]";
        r.t.samples_with(path, count, color_from_fraction, expected)?
    } else {
        r.t.samples(path, count, ty)?
    };
    samples::to_grid(path, dims, origin, spacing, values, ty)
}

/// ASCII color scalars are fractions of 255; VTK reads them as
/// `(unsigned char)(255.0 * f + 0.5)`.
fn color_from_fraction(token: &str) -> Option<f32> {
    let f = samples::parse_text(token, DiskType::F32)?;
    let byte = (255.0 * f as f64 + 0.5).floor();
    (0.0..256.0).contains(&byte).then_some(byte as f32)
}

fn finite(w: &str) -> Option<f64> {
    w.parse().ok().filter(|v: &f64| v.is_finite())
}

/// The geometry of `STRUCTURED_POINTS`.
struct Lattice {
    dims: [usize; 3],
    origin: [f64; 3],
    /// Signed: negative axes are flipped by `to_grid`.
    spacing: [f64; 3],
    /// Samples (`POINT_DATA`).
    count: usize,
}

/// What the first lines of a legacy file say.
struct Preamble {
    binary: bool,
    /// The major file version (5 for VTK 9's default 5.1), 0 when unreadable
    /// (as VTK reads it).
    major: u32,
}

/// The token scanner of one file, with messages naming it.
struct Reader<'a> {
    path: &'a Path,
    t: Tokens<'a>,
}

impl<'a> Reader<'a> {
    /// A reader of the file at `path` holding `bytes`, at line 1.
    fn new(path: &'a Path, bytes: &'a [u8]) -> Self {
        Reader {
            path,
            t: Tokens::new(bytes, 1),
        }
    }

    /// The bytes of a BINARY block of `count` values of `size` bytes
    /// starting on the next line, and that line, for messages (an empty
    /// block reads nothing, not even the line ending, as VTK). `what` names
    /// the values.
    fn binary_block(&mut self, count: usize, size: usize, what: &str) -> Result<(&'a [u8], usize)> {
        if count == 0 {
            return Ok((&[], self.t.line()));
        }
        self.t.rest_of_line();
        let line = self.t.line();
        let remain = self.t.remaining().len();
        let bytes = count
            .checked_mul(size)
            .and_then(|need| self.t.take_bytes(need))
            .ok_or_else(|| {
                let message = format!(
                    "truncated binary data: {count} {what} of {size} bytes each, {remain} bytes left"
                );
                self.err(line, message)
            })?;
        Ok((bytes, line))
    }
}

impl Reader<'_> {
    /// Skips the `METADATA` block VTK 9 may write after an array: lines up
    /// to the first blank one.
    fn skip_metadata(&mut self) {
        let mut ahead = self.t.clone();
        if !ahead
            .next_token()
            .is_some_and(|(w, _)| w.eq_ignore_ascii_case("metadata"))
        {
            return;
        }
        self.t = ahead;
        self.t.rest_of_line();
        while let Some(line) = self.t.rest_of_line() {
            if line.trim().is_empty() {
                break;
            }
        }
    }

    fn err(&self, line: usize, message: impl std::fmt::Display) -> Error {
        at(self.path, line, message)
    }

    /// The next token, lower-cased, and its line.
    fn keyword(&mut self, expected: &str) -> Result<(String, usize)> {
        match self.t.next_token() {
            Some((k, line)) => Ok((k.to_ascii_lowercase(), line)),
            None => {
                let message = format!("unexpected end of file: expected {expected}");
                Err(self.err(self.t.line(), message))
            }
        }
    }

    /// The next token, which must be `expected` (in any case).
    fn expect(&mut self, expected: &str) -> Result<()> {
        match self.keyword(expected)? {
            (k, _) if k.eq_ignore_ascii_case(expected) => Ok(()),
            (k, line) => Err(self.err(line, format!("expected {expected}, found {k:?}"))),
        }
    }

    fn numbers<T: Copy + Default, const N: usize>(
        &mut self,
        what: &str,
        parse: impl Fn(&str) -> Option<T>,
    ) -> Result<[T; N]> {
        let mut out = [T::default(); N];
        for v in &mut out {
            let (w, line) = self.keyword(what)?;
            *v = parse(&w).ok_or_else(|| self.err(line, format!("{w:?} is not {what}")))?;
        }
        Ok(out)
    }

    /// Magic line with the version, title line, ASCII or BINARY and
    /// `DATASET <dataset>`.
    fn preamble(&mut self, dataset: &str) -> Result<Preamble> {
        let magic = self.t.rest_of_line().unwrap_or("");
        let version = magic.get(22..).and_then(|v| v.trim().split('.').next());
        let major = version.and_then(|v| v.parse().ok()).unwrap_or(0);
        if !magic.to_ascii_lowercase().starts_with("# vtk datafile") {
            let shown: String = magic.chars().take(32).collect();
            let expected = "\"# vtk DataFile Version\"";
            return Err(self.err(
                1,
                format!("not a VTK legacy file: expected {expected}, found {shown:?}"),
            ));
        }
        if self.t.rest_of_line().is_none() {
            return Err(self.err(2, "unexpected end of file: expected the title line"));
        }
        let binary = match self.keyword("ASCII or BINARY")? {
            (k, _) if k == "ascii" => false,
            (k, _) if k == "binary" => true,
            (k, line) => {
                return Err(self.err(line, format!("expected ASCII or BINARY, found {k:?}")))
            }
        };
        self.expect("DATASET")?;
        match self.keyword("a dataset type")? {
            (k, _) if k.eq_ignore_ascii_case(dataset) => Ok(Preamble { binary, major }),
            (k, line) => Err(self.err(
                line,
                format!("dataset type {k:?} is not supported (only {dataset})"),
            )),
        }
    }

    /// `DIMENSIONS`, `ORIGIN` and `SPACING` in any order, up to `POINT_DATA n`;
    /// `n` must match the dimensions.
    fn structured_points(&mut self) -> Result<Lattice> {
        let (mut dims, mut origin, mut spacing) = (None, [0.0; 3], [1.0; 3]);
        let dimension = |w: &str| w.parse().ok().filter(|&d: &usize| d > 0);
        let (count, line) = loop {
            match self.keyword("DIMENSIONS, ORIGIN, SPACING or POINT_DATA")? {
                (k, _) if k == "dimensions" => {
                    dims = Some(self.numbers("a dimension >= 1", dimension)?)
                }
                (k, _) if k == "origin" => origin = self.numbers("a finite number", finite)?,
                (k, _) if k == "spacing" || k == "aspect_ratio" => {
                    let non_zero = |w: &str| finite(w).filter(|&s| s != 0.0);
                    spacing = self.numbers("a finite, non-zero spacing", non_zero)?
                }
                (k, line) if k == "point_data" => {
                    break (
                        self.numbers::<usize, 1>("a count", |w| w.parse().ok())?[0],
                        line,
                    )
                }
                (k, line) => {
                    return Err(self.err(
                        line,
                        format!("unexpected {k:?} in the STRUCTURED_POINTS header"),
                    ))
                }
            }
        };
        let dims = dims.ok_or_else(|| self.err(line, "POINT_DATA before DIMENSIONS"))?;
        if dims.iter().try_fold(1usize, |n, &d| n.checked_mul(d)) != Some(count) {
            return Err(self.err(
                line,
                format!("POINT_DATA {count} does not match DIMENSIONS {dims:?}"),
            ));
        }
        Ok(Lattice {
            dims,
            origin,
            spacing,
            count,
        })
    }

    /// `SCALARS name type [1]` plus `LOOKUP_TABLE name`, or `COLOR_SCALARS
    /// name 1` (how VTK writes unsigned char scalars). Returns the sample
    /// type and whether the data are color scalars.
    fn attribute(&mut self) -> Result<(DiskType, bool)> {
        match self.keyword("SCALARS")? {
            (k, _) if k == "scalars" => {}
            (k, _) if k == "color_scalars" => {
                self.keyword("the array name")?;
                let (k, line) = self.keyword("the number of components")?;
                self.check_components(&k, line)?;
                return Ok((DiskType::U8, true));
            }
            (k, line) => {
                return Err(self.err(
                    line,
                    format!(
                        "expected SCALARS or COLOR_SCALARS after POINT_DATA, found {k:?}: \
                         only a scalar array first in POINT_DATA is supported"
                    ),
                ))
            }
        }
        self.keyword("the array name")?;
        let ty = match self.keyword("the scalar type")? {
            (k, _) if k == "unsigned_char" => DiskType::U8,
            (k, _) if k == "unsigned_short" => DiskType::U16,
            (k, _) if k == "short" => DiskType::I16,
            (k, _) if k == "float" => DiskType::F32,
            (k, _) if k == "double" => DiskType::F64,
            (k, line) => {
                return Err(self.err(
                    line,
                    format!(
                        "scalar type {k:?} is not supported \
                         (unsigned_char, unsigned_short, short, float or double)"
                    ),
                ))
            }
        };
        let (mut k, mut line) = self.keyword("LOOKUP_TABLE")?;
        if k.bytes().all(|b| b.is_ascii_digit()) {
            self.check_components(&k, line)?;
            (k, line) = self.keyword("LOOKUP_TABLE")?;
        }
        if k != "lookup_table" {
            return Err(self.err(line, format!("expected LOOKUP_TABLE, found {k:?}")));
        }
        self.keyword("the lookup table name")?;
        Ok((ty, false))
    }

    fn check_components(&self, k: &str, line: usize) -> Result<()> {
        match k {
            "1" => Ok(()),
            _ => Err(self.err(
                line,
                format!("{k:?} components per sample; only scalars (1) are supported"),
            )),
        }
    }

    /// `count` big-endian samples starting on the line after the attribute
    /// header; any bytes after them (further sections) are ignored.
    fn binary(&mut self, count: usize, ty: DiskType) -> Result<Vec<f32>> {
        self.t.rest_of_line();
        let need = samples::byte_count(self.path, count, ty)?;
        let data = self.t.remaining();
        if data.len() < need {
            let (name, found) = (ty.name(), data.len());
            return Err(self.err(
                self.t.line(),
                format!(
                    "truncated data: expected {need} bytes ({count} {name} samples), found {found}"
                ),
            ));
        }
        samples::decode(&data[..need], ty, Endian::Big)
    }
}
