//! Reading files with a bound on the bytes taken, so that no header field
//! and no endless device can make a reader consume more than the file holds
//! or the format allows.
//!
//! A regular file is read at most up to the size the operating system
//! reports for it, and a reader can ask that size before reading (a sparse
//! 1.5 GB file behind a header that promises 6,912 bytes is refused without
//! reading it). A device, pipe or other stream has no size: it is read at
//! most [`STREAM_LIMIT`] bytes, and a stream longer than that is an error.
//! Buffers are reserved fallibly, so a file too large for memory is an
//! out-of-memory error, never an abort.

use std::fs::File;
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// Most bytes read from a file that is not a regular file (a device such as
/// `/dev/zero`, a pipe): 256 MiB, more than any attached header, mesh or
/// volume a pipe is used for here, and read in well under a second.
pub(crate) const STREAM_LIMIT: u64 = 256 << 20;

/// The whole content of `path`: at most its size for a regular file, at
/// most [`STREAM_LIMIT`] bytes for a stream.
pub(crate) fn read_whole(path: &Path) -> Result<Vec<u8>> {
    let mut source = Source::open(path)?;
    let all = source.budget();
    let bytes = source.read_up_to(all)?;
    source.check_stream_end()?;
    Ok(bytes)
}

/// A file being read front to back, with the bytes it may still give.
pub(crate) struct Source {
    path: PathBuf,
    reader: BufReader<File>,
    /// Bytes before the end of a regular file; `None` for a stream.
    left_in_file: Option<u64>,
    /// Bytes still allowed from a stream.
    left_in_stream: u64,
}

impl Source {
    /// Opens `path` for bounded reading.
    pub fn open(path: &Path) -> Result<Self> {
        let file = File::open(path).map_err(|e| Error::io_at(path, e))?;
        let meta = file.metadata().map_err(|e| Error::io_at(path, e))?;
        Ok(Source {
            path: path.to_path_buf(),
            reader: BufReader::new(file),
            left_in_file: meta.is_file().then_some(meta.len()),
            left_in_stream: STREAM_LIMIT,
        })
    }

    /// The file's path, for messages.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Bytes left before the end of a regular file; `None` for a stream.
    pub fn remaining(&self) -> Option<u64> {
        self.left_in_file
    }

    /// Bytes that may still be read.
    fn budget(&self) -> u64 {
        self.left_in_file.unwrap_or(self.left_in_stream)
    }

    /// Counts `n` bytes as read.
    fn consumed(&mut self, n: u64) {
        match &mut self.left_in_file {
            Some(left) => *left = left.saturating_sub(n),
            None => self.left_in_stream = self.left_in_stream.saturating_sub(n),
        }
    }

    /// The error for a stream that gave all [`STREAM_LIMIT`] bytes and has more.
    fn stream_too_long(&self) -> Error {
        Error::parse(format!(
            "{}: not a regular file and longer than {} MiB, the most read from a device or pipe",
            self.path.display(),
            STREAM_LIMIT >> 20
        ))
    }

    /// Whether a stream whose budget is spent still has bytes.
    fn stream_has_more(&mut self) -> Result<bool> {
        if self.left_in_file.is_some() || self.left_in_stream > 0 {
            return Ok(false);
        }
        let more = self
            .reader
            .fill_buf()
            .map_err(|e| Error::io_at(&self.path, e))?;
        Ok(!more.is_empty())
    }

    /// Fails when the reader stopped at the stream limit rather than at
    /// the end of the data.
    fn check_stream_end(&mut self) -> Result<()> {
        match self.stream_has_more()? {
            true => Err(self.stream_too_long()),
            false => Ok(()),
        }
    }

    /// Appends the next line, its `\n` included, to `buf`, reading at most
    /// `max` bytes; returns the bytes read (0 at the end of the file).
    pub fn read_line(&mut self, buf: &mut Vec<u8>, max: u64) -> Result<usize> {
        let take = max.min(self.budget());
        let n = (&mut self.reader)
            .take(take)
            .read_until(b'\n', buf)
            .map_err(|e| Error::io_at(&self.path, e))?;
        self.consumed(n as u64);
        if n as u64 == take && !buf.ends_with(b"\n") {
            self.check_stream_end()?;
        }
        Ok(n)
    }

    /// Up to `max` bytes (fewer at the end of the file), in a buffer
    /// reserved fallibly.
    pub fn read_up_to(&mut self, max: u64) -> Result<Vec<u8>> {
        let take = max.min(self.budget());
        let mut out = Vec::new();
        let reserve = usize::try_from(take).unwrap_or(usize::MAX);
        if self.left_in_file.is_some() {
            out.try_reserve_exact(reserve).map_err(|_| {
                Error::out_of_memory(format!(
                    "{}: cannot allocate {take} bytes to read the file",
                    self.path.display()
                ))
            })?;
        }
        (&mut self.reader)
            .take(take)
            .read_to_end(&mut out)
            .map_err(|e| match e.kind() {
                std::io::ErrorKind::OutOfMemory => Error::out_of_memory(format!(
                    "{}: cannot allocate memory to read the file",
                    self.path.display()
                )),
                _ => Error::io_at(&self.path, e),
            })?;
        self.consumed(out.len() as u64);
        if out.len() as u64 == take && take < max {
            self.check_stream_end()?;
        }
        Ok(out)
    }

    /// Skips up to `n` bytes; returns how many were skipped (fewer at the
    /// end of the file).
    pub fn skip(&mut self, n: u64) -> Result<u64> {
        let take = n.min(self.budget());
        let skipped = match self.left_in_file {
            Some(_) => {
                self.reader
                    .seek(SeekFrom::Current(take as i64))
                    .map_err(|e| Error::io_at(&self.path, e))?;
                take
            }
            None => std::io::copy(&mut (&mut self.reader).take(take), &mut std::io::sink())
                .map_err(|e| Error::io_at(&self.path, e))?,
        };
        self.consumed(skipped);
        if skipped == take && take < n {
            self.check_stream_end()?;
        }
        Ok(skipped)
    }

    /// Skips up to `n` bytes reading them, and counts the newlines among
    /// them; returns the bytes skipped (fewer at the end of the file) and
    /// the newlines.
    pub fn skip_counting_lines(&mut self, n: u64) -> Result<(u64, usize)> {
        let take = n.min(self.budget());
        let (mut skipped, mut lines) = (0u64, 0usize);
        while skipped < take {
            let buf = self
                .reader
                .fill_buf()
                .map_err(|e| Error::io_at(&self.path, e))?;
            if buf.is_empty() {
                break;
            }
            let len = buf
                .len()
                .min(usize::try_from(take - skipped).unwrap_or(usize::MAX));
            lines += buf[..len].iter().filter(|&&b| b == b'\n').count();
            self.reader.consume(len);
            skipped += len as u64;
        }
        self.consumed(skipped);
        if skipped == take && take < n {
            self.check_stream_end()?;
        }
        Ok((skipped, lines))
    }

    /// A reader over the bytes still allowed, for decoders that pull what
    /// they need (gzip); it is the last use of the source.
    pub fn rest(&mut self) -> impl BufRead + '_ {
        let budget = self.budget();
        (&mut self.reader).take(budget)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::testutil::scratch;
    use crate::ErrorKind;

    #[test]
    fn regular_files_report_their_size_and_read_to_it() {
        let dir = scratch("bounded-regular");
        let p = dir.join("a.bin");
        std::fs::write(&p, b"ab\ncdef").unwrap();
        let mut s = Source::open(&p).unwrap();
        assert_eq!(s.remaining(), Some(7));
        let mut line = Vec::new();
        assert_eq!(s.read_line(&mut line, 100).unwrap(), 3);
        assert_eq!(line, b"ab\n");
        assert_eq!(s.remaining(), Some(4));
        assert_eq!(s.skip(1).unwrap(), 1);
        assert_eq!(s.read_up_to(100).unwrap(), b"def");
        assert_eq!(s.skip(5).unwrap(), 0);
        assert_eq!(read_whole(&p).unwrap(), b"ab\ncdef");
    }

    #[cfg(unix)]
    #[test]
    fn endless_devices_stop_at_the_request_or_the_stream_limit() {
        let zero = Path::new("/dev/zero");
        let mut s = Source::open(zero).unwrap();
        assert_eq!(s.remaining(), None);
        assert_eq!(s.read_up_to(10).unwrap(), vec![0; 10]);
        let mut line = Vec::new();
        assert_eq!(s.read_line(&mut line, 1000).unwrap(), 1000);
        let start = std::time::Instant::now();
        let e = read_whole(zero).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Parse);
        assert!(
            e.message
                .starts_with("/dev/zero: not a regular file and longer than 256 MiB"),
            "{}",
            e.message
        );
        // Generous: 256 MiB from /dev/zero take ~0.1 s; a slow CI machine
        // must still be far from the 2.1 GB read the limit replaces.
        assert!(start.elapsed().as_secs() < 20, "{:?}", start.elapsed());
    }
}
