//! Reading the samples a NRRD header describes, checked to exactly the size
//! the header implies.

use std::io::Read;
use std::path::Path;

use flate2::read::GzDecoder;

use super::header::Header;
use super::NrrdEncoding;
use crate::io::samples::{self, DiskType};
use crate::io::text::{at, Tokens};
use crate::io::Endian;
use crate::{Error, Result};

/// Reads the samples of the NRRD file `file` (content `bytes`) per `h`.
pub(super) fn read_values(file: &Path, h: &Header, bytes: &[u8]) -> Result<Vec<f32>> {
    let detached;
    let (data, source, first_line) = match (&h.data_file, h.attached) {
        (Some(path), _) => {
            detached = std::fs::read(path).map_err(|e| Error::io_at(path, e))?;
            (&detached[..], path.as_path(), 1)
        }
        (None, Some((offset, line))) => (&bytes[offset..], file, line),
        (None, None) => {
            return Err(Error::parse(format!(
                "{}: no data: the header has no 'data file' field \
                 and no blank line before attached data",
                file.display()
            )))
        }
    };
    let mut lines = Tokens::new(data, first_line);
    for skipped in 0..h.line_skip {
        if lines.rest_of_line().is_none() {
            return Err(Error::parse(format!(
                "{}: line skip {} goes past the end of the data ({skipped} lines)",
                source.display(),
                h.line_skip
            )));
        }
    }
    let count = h.dims.iter().product::<usize>();
    let data = Data {
        source,
        count,
        need: samples::byte_count(source, count, h.ty)?,
        ty: h.ty,
        endian: h.endian,
        skip: usize::try_from(h.byte_skip).ok(),
    };
    match h.encoding {
        NrrdEncoding::Raw => data.raw(lines.remaining()),
        NrrdEncoding::Gzip => data.gzip(lines.remaining()),
        NrrdEncoding::Ascii => data.ascii(lines.remaining(), lines.line()),
    }
}

/// The samples the header calls for and where they come from.
struct Data<'a> {
    /// The file holding the data, for messages.
    source: &'a Path,
    count: usize,
    /// Bytes of binary samples.
    need: usize,
    ty: DiskType,
    endian: Endian,
    /// The byte skip; `None` for -1 (raw data ends the file).
    skip: Option<usize>,
}

impl Data<'_> {
    fn raw(&self, bytes: &[u8]) -> Result<Vec<f32>> {
        let bytes = match self.skip {
            None => &bytes[bytes.len().saturating_sub(self.need)..],
            Some(skip) => self.skip(bytes, skip)?,
        };
        samples::decode(self.exact(bytes)?, self.ty, self.endian)
    }

    /// Inflates at most one byte more than needed, so a stream that claims a
    /// huge size costs no more memory than the header's samples.
    fn gzip(&self, bytes: &[u8]) -> Result<Vec<f32>> {
        let skip = self.skip.unwrap_or(0);
        let limit = self.need.saturating_add(skip).saturating_add(1);
        let mut inflated = Vec::new();
        GzDecoder::new(bytes)
            .take(limit as u64)
            .read_to_end(&mut inflated)
            .map_err(|e| self.error(format!("gzip data cannot be decompressed: {e}")))?;
        if inflated.len() == limit {
            return Err(self.error(format!(
                "too much data: gzip data decompresses to more than the {} bytes expected \
                 ({skip} byte skip + {} {} samples)",
                limit - 1,
                self.count,
                self.ty.name()
            )));
        }
        samples::decode(
            self.exact(self.skip(&inflated, skip)?)?,
            self.ty,
            self.endian,
        )
    }

    /// Text data starting on line `line` of the source.
    fn ascii(&self, bytes: &[u8], line: usize) -> Result<Vec<f32>> {
        let skip = self.skip.unwrap_or(0);
        let text = self.skip(bytes, skip)?;
        let line = line + bytes[..skip].iter().filter(|&&b| b == b'\n').count();
        let mut tokens = Tokens::new(text, line);
        let values = tokens.samples(self.source, self.count, self.ty)?;
        match tokens.next_token() {
            None => Ok(values),
            Some((extra, line)) => Err(at(
                self.source,
                line,
                format!(
                    "more data than the {} samples the header describes (next: {extra:?})",
                    self.count
                ),
            )),
        }
    }

    fn error(&self, message: String) -> Error {
        Error::parse(format!("{}: {message}", self.source.display()))
    }

    /// `bytes` after the `byte skip`.
    fn skip<'d>(&self, bytes: &'d [u8], skip: usize) -> Result<&'d [u8]> {
        bytes.get(skip..).ok_or_else(|| {
            let len = bytes.len();
            self.error(format!(
                "byte skip {skip} goes past the end of the {len} bytes of data"
            ))
        })
    }

    /// `bytes` when they hold exactly the samples, else an error saying how
    /// many bytes were expected and found.
    fn exact<'d>(&self, bytes: &'d [u8]) -> Result<&'d [u8]> {
        let (need, found) = (self.need, bytes.len());
        if found == need {
            return Ok(bytes);
        }
        let problem = if found < need {
            "truncated data"
        } else {
            "too much data"
        };
        Err(self.error(format!(
            "{problem}: expected {need} bytes ({} {} samples), found {found}",
            self.count,
            self.ty.name()
        )))
    }
}
