//! Polygon stacks ([`PolygonStack`]: slice contours) as line-based text,
//! `.txt` by convention:
//!
//! ```text
//! tessera-polygon-stack 1
//! axis z
//! slices 2
//! slice -1 0
//! slice -0.5 1
//! contour closed 4
//! 0.5 0
//! 0 0.5
//! -0.5 0
//! 0 -0.5
//! ```
//!
//! - line 1: the magic `tessera-polygon-stack` and the format version, 1;
//! - `axis x|y|z`: the axis the slices are normal to; points are `(u, v)`
//!   in the right-handed in-plane frame z → (x, y), x → (y, z), y → (z, x);
//! - `slices <n>`: the number of slices that follow;
//! - per slice, `slice <position> <n_contours>` (position along the axis),
//!   then per contour `contour closed|open <n_points>` and one `u v` line
//!   per point. A closed contour lists each point once (the last connects
//!   back to the first); it has at least 3 points, an open one at least 2.
//!
//! Numbers are decimal, finite and written in the shortest form that reads
//! back to the same f64, so a round trip is exact. Fields are separated by
//! spaces or tabs; blank lines and lines starting with `#` are skipped;
//! nothing may follow the last slice. Malformed files give `Parse` errors
//! naming the file and the line.

use std::io::Write;
use std::path::Path;

use super::samples::fmt_float;
use super::text::at;
use super::write_file;
use crate::contour::{PolygonStack, Polyline, StackSlice};
use crate::{Error, Result};

const MAGIC: &str = "tessera-polygon-stack";
const AXES: [&str; 3] = ["x", "y", "z"];

/// Reads a polygon stack. A missing file is an `Io` error; malformed content
/// a `Parse` error naming `path` and the line.
pub fn read(path: &Path) -> Result<PolygonStack> {
    let bytes = crate::io::bounded::read_whole(path)?;
    parse(path, &bytes)
}

/// Writes `stack` to `path` in the format above.
pub fn write(path: &Path, stack: &PolygonStack) -> Result<()> {
    write_file(path, |w| write_to(w, stack))
}

/// Writes `stack` in the format above to any writer.
pub fn write_to(w: &mut dyn Write, stack: &PolygonStack) -> std::io::Result<()> {
    writeln!(w, "{MAGIC} 1")?;
    writeln!(w, "axis {}", AXES[stack.axis()])?;
    writeln!(w, "slices {}", stack.slices().len())?;
    for s in stack.slices() {
        writeln!(w, "slice {} {}", fmt_float(s.position), s.contours.len())?;
        for c in &s.contours {
            let kind = if c.closed { "closed" } else { "open" };
            writeln!(w, "contour {kind} {}", c.points.len())?;
            for p in &c.points {
                writeln!(w, "{} {}", fmt_float(p[0]), fmt_float(p[1]))?;
            }
        }
    }
    Ok(())
}

/// Parses the bytes of a polygon-stack file; `file` names it in errors.
pub fn parse(file: &Path, bytes: &[u8]) -> Result<PolygonStack> {
    let mut lines = Lines::new(file, bytes);
    let (n, f) = lines.next("the header line `tessera-polygon-stack 1`")?;
    match f.as_slice() {
        [MAGIC, "1"] => {}
        [MAGIC, v] => {
            return Err(at(
                file,
                n,
                format!("unsupported format version '{v}' (expected 1)"),
            ))
        }
        _ => {
            return Err(at(
                file,
                n,
                "not a polygon stack: expected the header line `tessera-polygon-stack 1`",
            ))
        }
    }
    let (n, f) = lines.next("`axis x|y|z`")?;
    let axis = match f.as_slice() {
        ["axis", a] => AXES
            .iter()
            .position(|x| x == a)
            .ok_or_else(|| at(file, n, format!("axis is '{a}', expected x, y or z")))?,
        _ => return Err(at(file, n, "expected `axis x|y|z`")),
    };
    let n_slices = lines.keyword_count("slices", "`slices <count>`")?;
    let mut slices = Vec::new();
    for s in 0..n_slices {
        let what = format!("`slice <position> <contours>` (slice {s} of {n_slices})");
        let (n, f) = lines.next(&what)?;
        let (position, n_contours) = match f.as_slice() {
            ["slice", p, c] => (number(file, n, p, "slice position")?, count(file, n, c)?),
            _ => return Err(at(file, n, format!("expected {what}"))),
        };
        let mut contours = Vec::new();
        for c in 0..n_contours {
            let what = format!("`contour closed|open <points>` (contour {c} of {n_contours})");
            let (n, f) = lines.next(&what)?;
            let (closed, n_points) = match f.as_slice() {
                ["contour", k @ ("closed" | "open"), p] => (*k == "closed", count(file, n, p)?),
                _ => return Err(at(file, n, format!("expected {what}"))),
            };
            let min = if closed { 3 } else { 2 };
            if n_points < min {
                return Err(at(
                    file,
                    n,
                    format!(
                        "{} contour with {n_points} points (at least {min} needed)",
                        if closed { "closed" } else { "open" }
                    ),
                ));
            }
            let mut points = Vec::new();
            for i in 0..n_points {
                let what = format!("point `u v` ({i} of {n_points})");
                let (n, f) = lines.next(&what)?;
                match f.as_slice() {
                    [u, v] => points.push([
                        number(file, n, u, "u coordinate")?,
                        number(file, n, v, "v coordinate")?,
                    ]),
                    _ => return Err(at(file, n, format!("expected {what}, two numbers"))),
                }
            }
            contours.push(Polyline { closed, points });
        }
        slices.push(StackSlice { position, contours });
    }
    if let Some((n, _)) = lines.try_next() {
        return Err(at(
            file,
            n,
            format!("unexpected content after the {n_slices} slices the header announces"),
        ));
    }
    PolygonStack::new(axis, slices).map_err(|e| Error::parse(format!("{}: {}", file.display(), e)))
}

/// A finite decimal number.
fn number(file: &Path, line: usize, token: &str, what: &str) -> Result<f64> {
    token
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| {
            at(
                file,
                line,
                format!("{what} is '{token}', expected a finite number"),
            )
        })
}

/// A non-negative count.
fn count(file: &Path, line: usize, token: &str) -> Result<usize> {
    token.parse::<usize>().map_err(|_| {
        at(
            file,
            line,
            format!("count is '{token}', expected a non-negative integer"),
        )
    })
}

/// The significant lines of a file (not blank, not `#` comments), split
/// into fields, with their 1-based numbers.
struct Lines<'a> {
    file: &'a Path,
    text: std::iter::Enumerate<std::str::Lines<'a>>,
    last: usize,
    invalid_utf8: bool,
}

impl<'a> Lines<'a> {
    fn new(file: &'a Path, bytes: &'a [u8]) -> Self {
        let (text, invalid_utf8) = match std::str::from_utf8(bytes) {
            Ok(t) => (t, false),
            Err(e) => (
                std::str::from_utf8(&bytes[..e.valid_up_to()]).expect("valid prefix"),
                true,
            ),
        };
        Lines {
            file,
            text: text.lines().enumerate(),
            last: 0,
            invalid_utf8,
        }
    }

    fn try_next(&mut self) -> Option<(usize, Vec<&'a str>)> {
        for (i, line) in self.text.by_ref() {
            self.last = i + 1;
            let t = line.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            return Some((
                i + 1,
                t.split([' ', '\t']).filter(|f| !f.is_empty()).collect(),
            ));
        }
        None
    }

    /// The next significant line; at the end of the file an error saying
    /// `expected` was due.
    fn next(&mut self, expected: &str) -> Result<(usize, Vec<&'a str>)> {
        let line = self.try_next();
        if self.invalid_utf8 && line.is_none() {
            return Err(at(
                self.file,
                self.last + 1,
                "the file is not valid UTF-8 text",
            ));
        }
        line.ok_or_else(|| {
            at(
                self.file,
                self.last + 1,
                format!("the file ends where {expected} was expected"),
            )
        })
    }

    /// A line `<keyword> <count>`.
    fn keyword_count(&mut self, keyword: &str, expected: &str) -> Result<usize> {
        let (n, f) = self.next(expected)?;
        match f.as_slice() {
            [k, c] if *k == keyword => count(self.file, n, c),
            _ => Err(at(self.file, n, format!("expected {expected}"))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ErrorKind;

    fn stack() -> PolygonStack {
        PolygonStack::new(
            1,
            vec![
                StackSlice {
                    position: -1.0,
                    contours: vec![],
                },
                StackSlice {
                    position: 0.1 + 0.2,
                    contours: vec![
                        Polyline {
                            closed: true,
                            points: vec![[0.5, 0.0], [1e-300, 0.5], [-0.5, 1.0 / 3.0]],
                        },
                        Polyline {
                            closed: false,
                            points: vec![[1e20, -7.0], [f64::MIN_POSITIVE, 2.5e-8]],
                        },
                    ],
                },
            ],
        )
        .unwrap()
    }

    #[test]
    fn round_trip_is_exact() {
        let s = stack();
        let mut buf = Vec::new();
        write_to(&mut buf, &s).unwrap();
        let text = String::from_utf8(buf.clone()).unwrap();
        assert!(text.starts_with("tessera-polygon-stack 1\naxis y\nslices 2\nslice -1 0\n"));
        assert_eq!(parse(Path::new("a.txt"), &buf).unwrap(), s);
    }

    #[test]
    fn errors_name_the_line() {
        let f = Path::new("s.txt");
        let e = |text: &str| {
            let e = parse(f, text.as_bytes()).unwrap_err();
            assert_eq!(e.kind, ErrorKind::Parse);
            e.message
        };
        assert_eq!(
            e("tessera-polygon-stack 2\n"),
            "s.txt: line 1: unsupported format version '2' (expected 1)"
        );
        assert_eq!(
            e("# c\n\ntessera-polygon-stack 1\naxis w\n"),
            "s.txt: line 4: axis is 'w', expected x, y or z"
        );
        assert!(e(
            "tessera-polygon-stack 1\naxis z\nslices 1\nslice 0 1\ncontour open 2\n1 2\n1 nan\n"
        )
        .starts_with("s.txt: line 7: v coordinate is 'nan'"));
        assert!(
            e("tessera-polygon-stack 1\naxis z\nslices 1\nslice 0 1\ncontour open 2\n1 2\n")
                .starts_with("s.txt: line 7: the file ends where point")
        );
        assert!(e("tessera-polygon-stack 1\naxis z\nslices 0\nslice 0 0\n")
            .starts_with("s.txt: line 4: unexpected content"));
        assert!(
            e("tessera-polygon-stack 1\naxis z\nslices 1\nslice 0 1\ncontour closed 2\n")
                .starts_with("s.txt: line 5: closed contour with 2 points")
        );
    }
}
