//! Line-numbered scanning of text (headers and ASCII data) and the error
//! messages that point at a line.

use std::path::Path;

use super::samples::{self, DiskType};
use crate::{Error, Result};

/// The content of the text file `path` (read as
/// [`crate::io::bounded::read_whole`] reads), or a parse error naming the
/// file, the line and the column of the first byte that is not UTF-8.
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = super::bounded::read_whole(path)?;
    String::from_utf8(bytes).map_err(|e| {
        let bytes = e.as_bytes();
        let bad = e.utf8_error().valid_up_to();
        let line = 1 + bytes[..bad].iter().filter(|&&b| b == b'\n').count();
        let column = bad
            - bytes[..bad]
                .iter()
                .rposition(|&b| b == b'\n')
                .map_or(0, |p| p + 1)
            + 1;
        at(
            path,
            line,
            format!("not UTF-8 text (invalid byte at column {column}; is this a binary file?)"),
        )
    })
}

/// A parse error at `line` (1-based) of `file`.
pub(crate) fn at(file: &Path, line: usize, message: impl std::fmt::Display) -> Error {
    Error::parse(format!("{}: line {line}: {message}", file.display()))
}

/// Whitespace-separated tokens of a byte buffer, tracking the line each
/// token is on. Cloning gives a cheap look-ahead.
#[derive(Clone)]
pub(crate) struct Tokens<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> Tokens<'a> {
    /// Scans `bytes`, whose first byte is on line `first_line`.
    pub fn new(bytes: &'a [u8], first_line: usize) -> Self {
        Tokens {
            bytes,
            pos: 0,
            line: first_line,
        }
    }

    /// The line the scanner is on.
    pub fn line(&self) -> usize {
        self.line
    }

    /// Byte offset of the scanner in the buffer.
    pub fn pos(&self) -> usize {
        self.pos
    }

    /// The bytes after the scanner.
    pub fn remaining(&self) -> &'a [u8] {
        &self.bytes[self.pos..]
    }

    /// The next `n` bytes (binary data), or `None` when fewer remain. Newline
    /// bytes among them still count as lines, so line numbers stay those an
    /// editor shows.
    pub fn take_bytes(&mut self, n: usize) -> Option<&'a [u8]> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len())?;
        let taken = &self.bytes[self.pos..end];
        self.line += taken.iter().filter(|&&b| b == b'\n').count();
        self.pos = end;
        Some(taken)
    }

    /// The rest of the current line, without its line ending; `None` at the
    /// end of the buffer. Moves to the start of the next line.
    pub fn rest_of_line(&mut self) -> Option<&'a str> {
        if self.pos >= self.bytes.len() {
            return None;
        }
        let rest = &self.bytes[self.pos..];
        let end = rest.iter().position(|&b| b == b'\n');
        let text = &rest[..end.unwrap_or(rest.len())];
        self.pos += end.map_or(rest.len(), |e| e + 1);
        if end.is_some() {
            self.line += 1;
        }
        let text = text.strip_suffix(b"\r").unwrap_or(text);
        Some(std::str::from_utf8(text).unwrap_or("\u{fffd}"))
    }

    /// The rest of the current line as [`Tokens::rest_of_line`] gives it,
    /// or a parse error naming `file` and the line when it is not UTF-8
    /// text (binary data under a text format's name).
    pub fn text_line(&mut self, file: &Path) -> Result<Option<&'a str>> {
        let (line, start) = (self.line, self.pos);
        let Some(text) = self.rest_of_line() else {
            return Ok(None);
        };
        let raw = &self.bytes[start..];
        let raw = &raw[..raw.iter().position(|&b| b == b'\n').unwrap_or(raw.len())];
        match std::str::from_utf8(raw) {
            Ok(_) => Ok(Some(text)),
            Err(e) => Err(at(
                file,
                line,
                format!(
                    "not UTF-8 text (invalid byte at column {}; is this a binary file?)",
                    e.valid_up_to() + 1
                ),
            )),
        }
    }

    /// The next token and its line, or `None` at the end of the buffer.
    /// A token that is not UTF-8 is returned as U+FFFD, which no caller accepts.
    pub fn next_token(&mut self) -> Option<(&'a str, usize)> {
        while let Some(&b) = self.bytes.get(self.pos) {
            if !b.is_ascii_whitespace() {
                break;
            }
            if b == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
        let start = self.pos;
        while self
            .bytes
            .get(self.pos)
            .is_some_and(|b| !b.is_ascii_whitespace())
        {
            self.pos += 1;
        }
        (self.pos > start).then(|| {
            (
                std::str::from_utf8(&self.bytes[start..self.pos]).unwrap_or("\u{fffd}"),
                self.line,
            )
        })
    }

    /// Parses the next `count` tokens as samples of `ty`.
    pub fn samples(&mut self, file: &Path, count: usize, ty: DiskType) -> Result<Vec<f32>> {
        self.samples_with(
            file,
            count,
            |t| samples::parse_text(t, ty),
            &samples::text_expectation(ty),
        )
    }

    /// Parses the next `count` tokens with `parse`, which returns `None` for a
    /// token that is not `expected`.
    pub fn samples_with(
        &mut self,
        file: &Path,
        count: usize,
        parse: impl Fn(&str) -> Option<f32>,
        expected: &str,
    ) -> Result<Vec<f32>> {
        let mut out = Vec::new();
        out.try_reserve_exact(count.min(self.bytes.len() / 2 + 1))
            .map_err(|_| Error::out_of_memory(format!("cannot allocate {count} grid samples")))?;
        for i in 0..count {
            let Some((token, line)) = self.next_token() else {
                return Err(at(
                    file,
                    self.line,
                    format!("data ends after {i} of {count} samples"),
                ));
            };
            match parse(token) {
                Some(v) => out.push(v),
                None => {
                    return Err(at(
                        file,
                        line,
                        format!("sample {i} is '{token}', expected {expected}"),
                    ))
                }
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_files_that_are_not_utf8_name_line_and_column() {
        let dir = crate::io::testutil::scratch("text-utf8");
        let p = dir.join("t.txt");
        std::fs::write(&p, b"0 1\n2 3\n4 \xff\n").unwrap();
        let e = read_text(&p).unwrap_err();
        assert_eq!(e.kind, crate::ErrorKind::Parse);
        assert_eq!(
            e.message,
            format!(
                "{}: line 3: not UTF-8 text (invalid byte at column 3; is this a binary file?)",
                p.display()
            )
        );
        std::fs::write(&p, "é 1\n").unwrap();
        assert_eq!(read_text(&p).unwrap(), "é 1\n");
    }

    #[test]
    fn tracks_lines() {
        let mut t = Tokens::new(b"a b\r\n\n  c\nrest of line\nx", 3);
        assert_eq!(t.next_token(), Some(("a", 3)));
        assert_eq!(t.rest_of_line(), Some(" b"));
        assert_eq!(t.next_token(), Some(("c", 5)));
        assert_eq!(t.rest_of_line(), Some(""));
        assert_eq!(t.rest_of_line(), Some("rest of line"));
        assert_eq!(t.line(), 7);
        assert_eq!(t.rest_of_line(), Some("x"));
        assert_eq!(t.rest_of_line(), None);
        assert_eq!(t.next_token(), None);
    }

    #[test]
    fn takes_bytes_counting_newlines() {
        let mut t = Tokens::new(b"a\n\x00\n\x01b c", 1);
        assert_eq!(t.next_token(), Some(("a", 1)));
        t.rest_of_line();
        assert_eq!(t.take_bytes(3), Some(&b"\x00\n\x01"[..]));
        assert_eq!(t.line(), 3);
        assert_eq!(t.clone().next_token(), Some(("b", 3)));
        assert_eq!(t.take_bytes(4), None);
        assert_eq!(t.next_token(), Some(("b", 3)));
    }

    #[test]
    fn sample_errors_name_line_and_index() {
        let f = Path::new("d.txt");
        let e = Tokens::new(b"1 2\n3 x", 10)
            .samples(f, 4, DiskType::U8)
            .unwrap_err();
        assert_eq!(
            e.message,
            "d.txt: line 11: sample 3 is 'x', expected an integer in 0..=255"
        );
        let e = Tokens::new(b"1 2\n", 1)
            .samples(f, 3, DiskType::F32)
            .unwrap_err();
        assert_eq!(e.message, "d.txt: line 2: data ends after 2 of 3 samples");
        assert_eq!(
            Tokens::new(b" -1.5e2 ", 1)
                .samples(f, 1, DiskType::F64)
                .unwrap(),
            [-150.0]
        );
    }
}
