//! Reading the samples a NRRD header describes, checked to exactly the size
//! the header implies.

use std::io::Read;
use std::path::Path;

use flate2::bufread::GzDecoder;

use super::header::Header;
use super::NrrdEncoding;
use crate::io::bounded::Source;
use crate::io::samples::{self, DiskType};
use crate::io::text::{at, Tokens};
use crate::io::Endian;
use crate::{Error, Result};

/// Most bytes the `line skip` lines may hold together: 1 MiB, far more than
/// the text headers of other formats that line skip exists to pass over.
const LINE_SKIP_LIMIT: u64 = 1 << 20;

/// Most bytes of ascii text read per sample (a double printed with 17
/// significant digits and its separator takes 25), plus [`ASCII_SLACK`].
const ASCII_BYTES_PER_SAMPLE: u64 = 64;
/// Text allowed beyond [`ASCII_BYTES_PER_SAMPLE`] per sample: 1 MiB.
const ASCII_SLACK: u64 = 1 << 20;

/// Reads the samples of the NRRD file `file` per `h`. `rest` is the file
/// after its header; detached data is read from the file the header names.
/// No more than the bytes the header promises (plus one, to see excess) are
/// read: a regular file's size is checked before reading, and a device or
/// pipe stops at one byte past the samples.
pub(super) fn read_values(file: &Path, h: &Header, rest: Source) -> Result<Vec<f32>> {
    let (mut source, first_line) = match (&h.data_file, h.attached) {
        (Some(path), _) => (Source::open(path)?, 1),
        (None, Some(line)) => (rest, line),
        (None, None) => {
            return Err(Error::parse(format!(
                "{}: no data: the header has no 'data file' field \
                 and no blank line before attached data",
                file.display()
            )))
        }
    };
    let line = skip_lines(&mut source, h.line_skip)? + first_line;
    let count = h.dims.iter().product::<usize>();
    let data = Data {
        count,
        need: samples::byte_count(source.path(), count, h.ty)? as u64,
        ty: h.ty,
        endian: h.endian,
        skip: u64::try_from(h.byte_skip).ok(),
        source,
    };
    match h.encoding {
        NrrdEncoding::Raw => data.raw(),
        NrrdEncoding::Gzip => data.gzip(),
        NrrdEncoding::Ascii => data.ascii(line),
    }
}

/// Passes over the `line skip` lines; returns how many lines that was.
fn skip_lines(source: &mut Source, lines: usize) -> Result<usize> {
    let mut budget = LINE_SKIP_LIMIT;
    let mut line = Vec::new();
    for skipped in 0..lines {
        line.clear();
        let n = source.read_line(&mut line, budget)? as u64;
        let message = if n == 0 {
            format!("line skip {lines} goes past the end of the data ({skipped} lines)")
        } else if n == budget && !line.ends_with(b"\n") {
            format!(
                "line skip {lines}: the skipped lines hold more than {} MiB",
                LINE_SKIP_LIMIT >> 20
            )
        } else {
            budget -= n;
            continue;
        };
        return Err(Error::parse(format!(
            "{}: {message}",
            source.path().display()
        )));
    }
    Ok(lines)
}

/// The samples the header calls for and where they come from.
struct Data {
    /// The file holding the data, positioned after the skipped lines.
    source: Source,
    count: usize,
    /// Bytes of binary samples.
    need: u64,
    ty: DiskType,
    endian: Endian,
    /// The byte skip; `None` for -1 (raw data ends the file).
    skip: Option<u64>,
}

impl Data {
    fn raw(mut self) -> Result<Vec<f32>> {
        match self.skip {
            None => {
                let Some(left) = self.source.remaining() else {
                    return Err(self.error(
                        "byte skip -1 (data at the end of the file) needs a regular file, \
                         not a device or pipe"
                            .into(),
                    ));
                };
                if left < self.need {
                    self.check_size(left, false)?;
                }
                self.source.skip(left - self.need)?;
            }
            Some(skip) => {
                let skipped = self.source.skip(skip)?;
                if skipped < skip {
                    return Err(self.error(format!(
                        "byte skip {skip} goes past the end of the {skipped} bytes of data"
                    )));
                }
            }
        }
        if let Some(left) = self.source.remaining() {
            self.check_size(left, false)?;
        }
        let bytes = self.source.read_up_to(self.need.saturating_add(1))?;
        self.check_size(bytes.len() as u64, bytes.len() as u64 > self.need)?;
        samples::decode(&bytes, self.ty, self.endian)
    }

    /// Inflates the skipped bytes into nothing and then at most one byte
    /// more than the samples, so a stream that inflates to a huge size costs
    /// no more memory than the header's samples (and a header that promises
    /// more than the stream holds no more than the stream).
    fn gzip(mut self) -> Result<Vec<f32>> {
        let skip = self.skip.unwrap_or(0);
        let (need, count, ty) = (self.need, self.count, self.ty);
        let path = self.source.path().to_path_buf();
        let fail = |e: std::io::Error| {
            Error::parse(format!(
                "{}: gzip data cannot be decompressed: {e}",
                path.display()
            ))
        };
        let mut inflate = GzDecoder::new(self.source.rest());
        let skipped =
            std::io::copy(&mut (&mut inflate).take(skip), &mut std::io::sink()).map_err(fail)?;
        if skipped < skip {
            return Err(Error::parse(format!(
                "{}: byte skip {skip} goes past the end of the {skipped} bytes of data",
                path.display()
            )));
        }
        // Not reserved up front: the buffer grows with what the stream
        // really inflates to, so a header promising more than the data
        // holds costs nothing.
        let mut inflated = Vec::new();
        inflate
            .take(need.saturating_add(1))
            .read_to_end(&mut inflated)
            .map_err(fail)?;
        if inflated.len() as u64 > need {
            return Err(Error::parse(format!(
                "{}: too much data: gzip data decompresses to more than the {} bytes expected \
                 ({skip} byte skip + {count} {} samples)",
                path.display(),
                need.saturating_add(skip),
                ty.name()
            )));
        }
        self.check_size(inflated.len() as u64, false)?;
        samples::decode(&inflated, self.ty, self.endian)
    }

    /// Text data starting on line `line` of the source, read up to
    /// [`ASCII_BYTES_PER_SAMPLE`] bytes per sample plus [`ASCII_SLACK`].
    fn ascii(mut self, line: usize) -> Result<Vec<f32>> {
        let skip = self.skip.unwrap_or(0);
        let (skipped, newlines) = self.source.skip_counting_lines(skip)?;
        if skipped < skip {
            return Err(self.error(format!(
                "byte skip {skip} goes past the end of the {skipped} bytes of data"
            )));
        }
        let limit = (self.count as u64)
            .saturating_mul(ASCII_BYTES_PER_SAMPLE)
            .saturating_add(ASCII_SLACK);
        let text = self.source.read_up_to(limit.saturating_add(1))?;
        if text.len() as u64 > limit {
            return Err(self.error(format!(
                "more than {limit} bytes of ascii data for {} samples \
                 ({ASCII_BYTES_PER_SAMPLE} per sample and {} MiB are read at most)",
                self.count,
                ASCII_SLACK >> 20
            )));
        }
        let source = self.source.path();
        let mut tokens = Tokens::new(&text, line + newlines);
        let values = tokens.samples(source, self.count, self.ty)?;
        match tokens.next_token() {
            None => Ok(values),
            Some((extra, line)) => Err(at(
                source,
                line,
                format!(
                    "more data than the {} samples the header describes (next: {extra:?})",
                    self.count
                ),
            )),
        }
    }

    fn error(&self, message: String) -> Error {
        Error::parse(format!("{}: {message}", self.source.path().display()))
    }

    /// Ok when `found` bytes are exactly the samples; else an error saying
    /// how many bytes were expected and found (`more`: at least `found`,
    /// from a stream read no further).
    fn check_size(&self, found: u64, more: bool) -> Result<()> {
        let need = self.need;
        if found == need && !more {
            return Ok(());
        }
        let problem = if found < need {
            "truncated data"
        } else {
            "too much data"
        };
        let found = match more {
            true => format!("more than {need}"),
            false => found.to_string(),
        };
        Err(self.error(format!(
            "{problem}: expected {need} bytes ({} {} samples), found {found}",
            self.count,
            self.ty.name()
        )))
    }
}
