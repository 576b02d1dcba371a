//! Point clouds, read by extension (case-insensitive) in [`read_points`]:
//!
//! * `.node`: TetGen nodes ([`tetgen::read_node`]); attributes and markers
//!   are dropped;
//! * `.xyz`, `.pts`, `.txt`: one point per line, `x y z` separated by
//!   whitespace; further columns (normals, colours, intensity) are ignored,
//!   `#` starts a comment anywhere on a line and blank lines are skipped. In a
//!   `.pts` file a line holding a single integer is a Leica PTS point-count
//!   header (one per scan) and is skipped;
//! * `.obj`: the `v x y z [w]` records of a Wavefront OBJ file (`w`, and the
//!   vertex colours some tools append, are ignored); every other record is
//!   skipped;
//! * `.ply`: PLY 1.0 in `ascii`, `binary_little_endian` or
//!   `binary_big_endian`: the `x`, `y` and `z` properties of the `vertex`
//!   element, of any PLY scalar type (`char` … `double` or `int8` …
//!   `float64`); other properties and elements, list properties included,
//!   are skipped (elements after `vertex` are not read at all).
//!
//! Points come back in file order; coordinates must be finite. Errors: `Io`
//! naming the file; `Parse` naming the file and the line (the byte offset in
//! binary PLY data) at fault; `InvalidArgument` for an unknown extension.
//! Counts in headers never make a reader allocate more than the file's size
//! allows.

use std::fmt::Display;
use std::path::Path;

use super::num::Num;
use super::tetdata::reserve;
use super::text::{at, Tokens};
use super::{extension, tetgen};
use crate::{Error, Result};

/// Reads the points of a `.node`, `.xyz`, `.pts`, `.txt`, `.obj` or `.ply`
/// file; see the module documentation for each format.
pub fn read_points(path: &Path) -> Result<Vec<[f64; 3]>> {
    enum Kind {
        Xyz,
        Pts,
        Obj,
        Ply,
    }
    let kind = match extension(path).as_deref() {
        Some("node") => return Ok(tetgen::read_node(path)?.points),
        Some("xyz" | "txt") => Kind::Xyz,
        Some("pts") => Kind::Pts,
        Some("obj") => Kind::Obj,
        Some("ply") => Kind::Ply,
        _ => {
            return Err(Error::invalid(format!(
                "{}: unknown point-cloud format (expected .node, .xyz, .pts, .txt, .obj or .ply)",
                path.display()
            )))
        }
    };
    let bytes = crate::io::bounded::read_whole(path)?;
    match kind {
        Kind::Xyz => parse_xyz(path, &bytes, false),
        Kind::Pts => parse_xyz(path, &bytes, true),
        Kind::Obj => parse_obj(path, &bytes),
        Kind::Ply => parse_ply(path, &bytes),
    }
}

/// Coordinate `axis` of a record from its text field; `prefix` names the
/// record in messages ("" or e.g. "v: ").
fn coordinate(
    path: &Path,
    line: usize,
    prefix: &str,
    axis: usize,
    field: Option<&str>,
) -> Result<f64> {
    let name = ["x", "y", "z"][axis];
    let Some(field) = field else {
        return Err(at(
            path,
            line,
            format!("{prefix}expected x y z, found {axis} number(s): {name} is missing"),
        ));
    };
    field
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or_else(|| {
            at(
                path,
                line,
                format!("{prefix}{name} is {field:?}, expected a finite number"),
            )
        })
}

/// x y z (finite) from the first three of `fields`; a non-empty `record`
/// (an OBJ `v`, `vn`) prefixes the messages.
pub(super) fn triple<'a>(
    path: &Path,
    line: usize,
    record: &str,
    mut fields: impl Iterator<Item = &'a str>,
) -> Result<[f64; 3]> {
    let prefix = if record.is_empty() {
        String::new()
    } else {
        format!("{record}: ")
    };
    Ok([
        coordinate(path, line, &prefix, 0, fields.next())?,
        coordinate(path, line, &prefix, 1, fields.next())?,
        coordinate(path, line, &prefix, 2, fields.next())?,
    ])
}

/// The comment-stripped lines of a text file with their 1-based numbers.
fn lines(bytes: &[u8]) -> impl Iterator<Item = (usize, &str)> {
    let mut t = Tokens::new(bytes, 1);
    std::iter::from_fn(move || {
        let line = t.line();
        let text = t.rest_of_line()?;
        Some((line, text.split('#').next().unwrap_or("")))
    })
}

/// `x y z …` per line; with `pts_counts`, single-integer lines are skipped.
fn parse_xyz(path: &Path, bytes: &[u8], pts_counts: bool) -> Result<Vec<[f64; 3]>> {
    let mut points = Vec::new();
    for (line, text) in lines(bytes) {
        let mut fields = text.split_ascii_whitespace().peekable();
        let Some(&first) = fields.peek() else {
            continue;
        };
        if pts_counts
            && text.split_ascii_whitespace().nth(1).is_none()
            && first.parse::<u64>().is_ok()
        {
            continue;
        }
        points.push(triple(path, line, "", fields)?);
    }
    Ok(points)
}

/// The `v` records of a Wavefront OBJ file.
fn parse_obj(path: &Path, bytes: &[u8]) -> Result<Vec<[f64; 3]>> {
    let mut points = Vec::new();
    for (line, text) in lines(bytes) {
        let mut fields = text.split_ascii_whitespace();
        if fields.next() == Some("v") {
            points.push(triple(path, line, "", fields)?);
        }
    }
    Ok(points)
}

/// PLY's names of its scalar types (no 64-bit integers).
impl Num {
    fn from_ply_name(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Num::I8,
            "uchar" | "uint8" => Num::U8,
            "short" | "int16" => Num::I16,
            "ushort" | "uint16" => Num::U16,
            "int" | "int32" => Num::I32,
            "uint" | "uint32" => Num::U32,
            "float" | "float32" => Num::F32,
            "double" | "float64" => Num::F64,
            _ => return None,
        })
    }
}

/// A property of a PLY element.
#[derive(Debug, Clone, Copy)]
pub(super) enum Property {
    Scalar(Num),
    /// A count of type `count`, then that many items of type `item`.
    List {
        count: Num,
        item: Num,
    },
}

pub(super) struct Element {
    pub name: String,
    pub count: usize,
    pub properties: Vec<(String, Property)>,
    /// The header line declaring it.
    pub line: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Format {
    Ascii,
    Binary { big: bool },
}

/// What a PLY header declares, and where its data starts.
pub(super) struct Header {
    pub format: Format,
    pub elements: Vec<Element>,
    /// Index in `elements` of the `vertex` element.
    pub vertex: usize,
    /// Indices in the vertex element's properties of x, y and z.
    pub xyz: [usize; 3],
}

/// Reads the header up to and including `end_header`, leaving `t` at the
/// first byte of the data.
pub(super) fn ply_header(path: &Path, t: &mut Tokens) -> Result<Header> {
    let magic = t.rest_of_line();
    if magic.map(str::trim_end) != Some("ply") {
        return Err(at(
            path,
            1,
            "not a PLY file: the first line must be \"ply\"",
        ));
    }
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    let end_line = loop {
        let line = t.line();
        let Some(text) = t.rest_of_line() else {
            return Err(at(path, line, "the file ends before \"end_header\""));
        };
        let fields: Vec<&str> = text.split_ascii_whitespace().collect();
        match fields[..] {
            [] | ["comment", ..] | ["obj_info", ..] => {}
            ["end_header"] => break line,
            ["format", name, _version] => {
                if format.is_some() {
                    return Err(at(path, line, "a second format line"));
                }
                format = Some(match name {
                    "ascii" => Format::Ascii,
                    "binary_little_endian" => Format::Binary { big: false },
                    "binary_big_endian" => Format::Binary { big: true },
                    _ => {
                        return Err(at(
                            path,
                            line,
                            format!(
                                "format {name:?}: expected ascii, binary_little_endian \
                                 or binary_big_endian"
                            ),
                        ))
                    }
                });
            }
            ["element", name, count] => {
                let count = count.parse().map_err(|_| {
                    at(
                        path,
                        line,
                        format!(
                            "element {name}: the count is {count:?}, expected a non-negative integer"
                        ),
                    )
                })?;
                elements.push(Element {
                    name: name.to_owned(),
                    count,
                    properties: Vec::new(),
                    line,
                });
            }
            ["property", ..] => {
                let Some(element) = elements.last_mut() else {
                    return Err(at(path, line, "a property before any element"));
                };
                let scalar = |name: &str| {
                    Num::from_ply_name(name).ok_or_else(|| {
                        at(
                            path,
                            line,
                            format!("unknown property type {name:?} (PLY has char, uchar, short, ushort, int, uint, float, double and int8 … float64)"),
                        )
                    })
                };
                let (name, property) = match fields[1..] {
                    ["list", count, item, name] => {
                        let count = scalar(count)?;
                        if !count.is_integer() {
                            return Err(at(
                                path,
                                line,
                                format!("list {name}: the count type must be an integer type"),
                            ));
                        }
                        (
                            name,
                            Property::List {
                                count,
                                item: scalar(item)?,
                            },
                        )
                    }
                    [ty, name] if ty != "list" => (name, Property::Scalar(scalar(ty)?)),
                    _ => {
                        return Err(at(
                            path,
                            line,
                            "expected \"property <type> <name>\" or \
                             \"property list <count type> <item type> <name>\"",
                        ))
                    }
                };
                element.properties.push((name.to_owned(), property));
            }
            _ => {
                let shown: String = text.chars().take(40).collect();
                return Err(at(path, line, format!("unexpected header line {shown:?}")));
            }
        }
    };
    let Some(format) = format else {
        return Err(at(path, end_line, "the header has no format line"));
    };
    let Some(vertex) = elements.iter().position(|e| e.name == "vertex") else {
        return Err(at(path, end_line, "the header declares no vertex element"));
    };
    let e = &elements[vertex];
    let mut xyz = [0; 3];
    for (axis, name) in ["x", "y", "z"].into_iter().enumerate() {
        match e.properties.iter().position(|(n, _)| n == name) {
            Some(i) if matches!(e.properties[i].1, Property::Scalar(_)) => xyz[axis] = i,
            Some(_) => {
                return Err(at(
                    path,
                    e.line,
                    format!("property {name} of element vertex is a list, expected a scalar"),
                ))
            }
            None => {
                return Err(at(
                    path,
                    e.line,
                    format!("element vertex has no property {name}"),
                ))
            }
        }
    }
    Ok(Header {
        format,
        elements,
        vertex,
        xyz,
    })
}

/// The x, y, z of the `vertex` element of a PLY file.
fn parse_ply(path: &Path, bytes: &[u8]) -> Result<Vec<[f64; 3]>> {
    let mut t = Tokens::new(bytes, 1);
    let h = ply_header(path, &mut t)?;
    match h.format {
        Format::Ascii => ply_ascii(path, &h, t),
        Format::Binary { big } => ply_binary(
            &h,
            Cursor {
                path,
                bytes,
                pos: t.pos(),
                big,
            },
        ),
    }
}

/// "vertex 3 of 10", "element face 0 of 2".
pub(super) fn instance(e: &Element, i: usize) -> String {
    match e.name.as_str() {
        "vertex" => format!("vertex {i} of {}", e.count),
        name => format!("element {name} {i} of {}", e.count),
    }
}

/// The next token of `what`, which must be a number (skipped data must be
/// well formed too, or the vertices after it would be misread).
pub(super) fn ascii_number<'a>(
    path: &Path,
    t: &mut Tokens<'a>,
    what: &dyn Fn() -> String,
) -> Result<(f64, &'a str, usize)> {
    let Some((token, line)) = t.next_token() else {
        return Err(at(path, t.line(), format!("the file ends in {}", what())));
    };
    match token.parse::<f64>() {
        Ok(v) => Ok((v, token, line)),
        Err(_) => Err(at(
            path,
            line,
            format!("{} is {token:?}, expected a number", what()),
        )),
    }
}

/// ASCII data: whitespace-separated numbers, element instances in order.
fn ply_ascii(path: &Path, h: &Header, mut t: Tokens) -> Result<Vec<[f64; 3]>> {
    for (k, e) in h.elements.iter().enumerate().take(h.vertex + 1) {
        let is_vertex = k == h.vertex;
        let mut points = match is_vertex {
            true => reserve(
                e.count,
                t.remaining().len(),
                2 * e.properties.len(),
                "points",
            )?,
            false => Vec::new(),
        };
        if e.properties.is_empty() {
            // Nothing to read, however large the count.
            continue;
        }
        for i in 0..e.count {
            let mut xyz = [0.0; 3];
            for (p, (name, property)) in e.properties.iter().enumerate() {
                let what = || format!("{}, property {name}", instance(e, i));
                let (v, token, line) = ascii_number(path, &mut t, &what)?;
                match property {
                    Property::Scalar(_) => {
                        let axis = h.xyz.iter().position(|&a| a == p);
                        if let Some(axis) = axis.filter(|_| is_vertex) {
                            if !v.is_finite() {
                                return Err(at(
                                    path,
                                    line,
                                    format!("{} is {token:?}, expected a finite number", what()),
                                ));
                            }
                            xyz[axis] = v;
                        }
                    }
                    Property::List { .. } => {
                        let Ok(n) = token.parse::<u64>() else {
                            return Err(at(
                                path,
                                line,
                                format!(
                                    "{}: the list count is {token:?}, expected a non-negative integer",
                                    what()
                                ),
                            ));
                        };
                        // Each item is a token: the file's end bounds the loop.
                        for _ in 0..n {
                            ascii_number(path, &mut t, &what)?;
                        }
                    }
                }
            }
            if is_vertex {
                points.push(xyz);
            }
        }
        if is_vertex {
            return Ok(points);
        }
    }
    unreachable!("the vertex element is among the elements")
}

/// Binary PLY data, read from a byte offset.
pub(super) struct Cursor<'a> {
    pub path: &'a Path,
    pub bytes: &'a [u8],
    pub pos: usize,
    pub big: bool,
}

impl<'a> Cursor<'a> {
    pub(super) fn err(&self, pos: usize, message: impl Display) -> Error {
        Error::parse(format!(
            "{}: byte offset {pos}: {message}",
            self.path.display()
        ))
    }

    /// The next `n` bytes, in `what`.
    pub(super) fn take(&mut self, n: usize, what: &dyn Fn() -> String) -> Result<&'a [u8]> {
        match self.pos.checked_add(n).filter(|&e| e <= self.bytes.len()) {
            Some(end) => {
                let b = &self.bytes[self.pos..end];
                self.pos = end;
                Ok(b)
            }
            None => Err(self.err(
                self.pos,
                format!(
                    "the file ends in {} ({n} bytes needed, {} left)",
                    what(),
                    self.bytes.len() - self.pos
                ),
            )),
        }
    }

    pub(super) fn scalar(&mut self, s: Num, what: &dyn Fn() -> String) -> Result<f64> {
        let big = self.big;
        self.take(s.size(), what).map(|b| s.decode(b, big))
    }
}

/// Binary data: element instances in order, properties packed.
fn ply_binary(h: &Header, mut c: Cursor) -> Result<Vec<[f64; 3]>> {
    for (k, e) in h.elements.iter().enumerate().take(h.vertex + 1) {
        if e.properties.is_empty() {
            continue;
        }
        let fixed: Option<usize> = e
            .properties
            .iter()
            .map(|(_, p)| match p {
                Property::Scalar(s) => Some(s.size()),
                Property::List { .. } => None,
            })
            .sum();
        if k != h.vertex {
            if let Some(size) = fixed {
                // Fixed-size records: skip them at once.
                let what = || format!("the {} records of element {}", e.count, e.name);
                match e.count.checked_mul(size) {
                    Some(n) => c.take(n, &what)?,
                    None => return Err(c.err(c.pos, format!("{} overflows", what()))),
                };
                continue;
            }
        }
        let min = fixed.unwrap_or_else(|| {
            e.properties
                .iter()
                .map(|(_, p)| match p {
                    Property::Scalar(s) | Property::List { count: s, .. } => s.size(),
                })
                .sum()
        });
        let mut points = if k == h.vertex {
            reserve(e.count, c.bytes.len() - c.pos, min, "points")?
        } else {
            Vec::new()
        };
        for i in 0..e.count {
            let mut xyz = [0.0; 3];
            for (p, (name, property)) in e.properties.iter().enumerate() {
                let what = || format!("{}, property {name}", instance(e, i));
                match *property {
                    Property::Scalar(s) => {
                        let at = c.pos;
                        let v = c.scalar(s, &what)?;
                        if k == h.vertex {
                            if let Some(axis) = h.xyz.iter().position(|&a| a == p) {
                                if !v.is_finite() {
                                    return Err(c.err(
                                        at,
                                        format!("{} is {v}, expected a finite number", what()),
                                    ));
                                }
                                xyz[axis] = v;
                            }
                        }
                    }
                    Property::List { count, item } => {
                        let at = c.pos;
                        let n = c.scalar(count, &what)?;
                        if n < 0.0 {
                            return Err(c.err(at, format!("{}: the list count is {n}", what())));
                        }
                        // n < 2³² and item sizes ≤ 8: no overflow on 64-bit;
                        // checked for 32-bit targets.
                        match (n as usize).checked_mul(item.size()) {
                            Some(b) => c.take(b, &what)?,
                            None => {
                                return Err(c.err(
                                    at,
                                    format!("{}: the list of {n} items overflows", what()),
                                ))
                            }
                        };
                    }
                }
            }
            if k == h.vertex {
                points.push(xyz);
            }
        }
        if k == h.vertex {
            return Ok(points);
        }
    }
    unreachable!("the vertex element is among the elements")
}

#[cfg(test)]
mod tests;
