//! TetGen `.node`, `.ele` and `.face` files (TetGen 1.5 manual, §5.2).
//!
//! * `.node`: `<#points> <dimension (3)> <#attributes> <markers (0|1)>`, then
//!   `<index> <x> <y> <z> [attributes…] [marker]` per point;
//! * `.ele`: `<#tets> <nodes per tet (4|10)> <#region attributes>`, then
//!   `<index> <n1> <n2> <n3> <n4> [n5…n10] [attributes…]` per tet (of ten-node
//!   tets only the four corners are kept);
//! * `.face`: `<#faces> <markers (0|1)>`, then `<index> <n1> <n2> <n3> [marker]`.
//!
//! As in TetGen, `#` starts a comment anywhere on a line, blank lines are
//! skipped, commas separate fields like spaces, header fields after the
//! first may be left out (dimension 3, no attributes, no markers, 4 nodes),
//! fields after the expected ones are ignored (TetGen's `-nn` appends
//! neighbours to `.face` lines) and the first point's index (0 or 1) sets the
//! numbering of every file. Unlike TetGen, which reads only the first
//! record's number, records must be numbered consecutively (a gap or a
//! repeated number is an error), a record missing a field is an error
//! rather than a zero, and numbers must be finite. Coordinates are in
//! world units, as written.

use crate::attributes::NamedArray;
use std::fmt::Display;
use std::path::{Path, PathBuf};

use super::samples::fmt_float;
use super::tetdata::{check_writable, reserve};
use super::text::{at, Tokens};
use super::write_file;
use crate::tet::TetData;
use crate::{Error, Result};

/// Reads `base.node`, `base.ele` and, when it exists, `base.face`. `path` is
/// the `.node` or `.ele` file or the basename without extension (TetGen's
/// `mesh.1` names `mesh.1.node`). Point attributes are named `attribute0`,
/// `attribute1`…, region attributes `region0`…; vertex indices become 0-based.
/// A missing `.node` or `.ele` is an `Io` error naming it; malformed content
/// or an index outside the points is a `Parse` error naming file and line.
pub fn read_tetgen(path: &Path) -> Result<TetData> {
    let base = basename(path);
    let (node, ele, face) = (
        suffixed(&base, "node"),
        suffixed(&base, "ele"),
        suffixed(&base, "face"),
    );
    let node_bytes = crate::io::bounded::read_whole(&node)?;
    let ele_bytes = crate::io::bounded::read_whole(&ele)?;
    let mut data = TetData::default();
    let first = parse_node(&mut Records::new(&node, &node_bytes), &mut data)?;
    read_ele(&mut Records::new(&ele, &ele_bytes), first, &mut data)?;
    match std::fs::metadata(&face) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        _ => {
            let bytes = crate::io::bounded::read_whole(&face)?;
            read_face(&mut Records::new(&face, &bytes), first, &mut data)?
        }
    }
    Ok(data)
}

/// Reads a `.node` file alone: the points, their attributes (`attribute0`…)
/// and markers, with no tets. `path` is the `.node` file (any case of the
/// extension) or the basename without extension. A missing file is an `Io`
/// error naming it; malformed content a `Parse` error naming file and line.
pub fn read_node(path: &Path) -> Result<TetData> {
    let node = match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("node") => path.to_path_buf(),
        _ => suffixed(&basename(path), "node"),
    };
    let bytes = crate::io::bounded::read_whole(&node)?;
    let mut data = TetData::default();
    parse_node(&mut Records::new(&node, &bytes), &mut data)?;
    Ok(data)
}

/// Writes `base.node`, `base.ele` and, when `data.faces` is not empty,
/// `base.face` — otherwise an existing `base.face` is removed, so the files
/// read back as written (a trailing `.node` or `.ele` on `base` is dropped), numbering
/// from 1 when `one_based`, else from 0. Numbers are written in their
/// shortest round-trip form, so reading the files back gives `data` bit for
/// bit except attribute names (TetGen has none). `InvalidArgument` when
/// `data` is inconsistent or has non-finite values; nothing is written then.
pub fn write_tetgen(base: &Path, data: &TetData, one_based: bool) -> Result<()> {
    check_writable(data, true)?;
    let base = basename(base);
    let first = usize::from(one_based);
    write_file(&suffixed(&base, "node"), |w| {
        let (attrs, markers) = (&data.point_attributes, &data.point_markers);
        writeln!(
            w,
            "{} 3 {} {}",
            data.points.len(),
            attrs.len(),
            u8::from(markers.is_some())
        )?;
        for (i, p) in data.points.iter().enumerate() {
            let values = joined(p.iter().copied().chain(attrs.iter().map(|a| a.values[i])));
            match markers {
                Some(m) => writeln!(w, "{}{values} {}", i + first, m[i])?,
                None => writeln!(w, "{}{values}", i + first)?,
            }
        }
        Ok(())
    })?;
    write_file(&suffixed(&base, "ele"), |w| {
        let attrs = &data.tet_attributes;
        writeln!(w, "{} 4 {}", data.tets.len(), attrs.len())?;
        for (i, t) in data.tets.iter().enumerate() {
            let [a, b, c, d] = t.map(|v| v as usize + first);
            let values = joined(attrs.iter().map(|a| a.values[i]));
            writeln!(w, "{} {a} {b} {c} {d}{values}", i + first)?;
        }
        Ok(())
    })?;
    if data.faces.is_empty() {
        // A stale base.face would be read back with the new mesh.
        let face = suffixed(&base, "face");
        return match std::fs::remove_file(&face) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::io_at(&face, e)),
            _ => Ok(()),
        };
    }
    write_file(&suffixed(&base, "face"), |w| {
        let markers = &data.face_markers;
        writeln!(w, "{} {}", data.faces.len(), u8::from(markers.is_some()))?;
        for (i, f) in data.faces.iter().enumerate() {
            let [a, b, c] = f.map(|v| v as usize + first);
            match markers {
                Some(m) => writeln!(w, "{} {a} {b} {c} {}", i + first, m[i])?,
                None => writeln!(w, "{} {a} {b} {c}", i + first)?,
            }
        }
        Ok(())
    })
}

/// ` v1 v2 …`, each in its shortest round-trip form.
fn joined(values: impl Iterator<Item = f64>) -> String {
    values.map(|v| format!(" {}", fmt_float(v))).collect()
}

/// `path` without a `.node` or `.ele` extension.
fn basename(path: &Path) -> PathBuf {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("node") || e.eq_ignore_ascii_case("ele") => {
            path.with_extension("")
        }
        _ => path.to_path_buf(),
    }
}

/// `base` with `.ext` appended (not replacing a dot already in the name).
fn suffixed(base: &Path, ext: &str) -> PathBuf {
    let mut name = base.as_os_str().to_owned();
    name.push(".");
    name.push(ext);
    PathBuf::from(name)
}

/// Reads the points; returns the index of the first point (0 or 1).
fn parse_node(r: &mut Records, data: &mut TetData) -> Result<usize> {
    let mut h = r.next("the header line")?;
    let n = h.count("the number of points")?;
    let dim = h.optional_count("the dimension", 3)?;
    if dim != 3 {
        return Err(h.err(format!(
            "dimension {dim}: only 3-dimensional points are supported"
        )));
    }
    let n_attr = h.optional_count("the number of attributes", 0)?;
    let markers = h.flag("the boundary-marker flag")?;
    if n as u64 > 1 << 32 {
        return Err(h.err(format!("{n} points do not fit 32-bit indices")));
    }
    if n_attr > r.len / 2 {
        let bytes = r.len;
        return Err(h.err(format!(
            "{n_attr} attributes per point cannot fit in a file of {bytes} bytes"
        )));
    }
    let per_record = 2 * (4 + n_attr + usize::from(markers));
    data.points = reserve(n, r.len, per_record, "points")?;
    data.point_attributes = attribute_arrays("attribute", n_attr, n, r.len, per_record)?;
    let mut point_markers = if markers {
        Some(reserve(n, r.len, per_record, "markers")?)
    } else {
        None
    };
    let mut first = 0;
    for i in 0..n {
        let mut f = r.next(format_args!("point {i} of {n}"))?;
        first = f.record_number("point", i, first)?;
        let [x, y, z] = [f.real("x")?, f.real("y")?, f.real("z")?];
        data.points.push([x, y, z]);
        for (a, attr) in data.point_attributes.iter_mut().enumerate() {
            attr.values.push(f.real(format_args!("attribute {a}"))?);
        }
        if let Some(m) = &mut point_markers {
            m.push(f.marker()?);
        }
    }
    data.point_markers = point_markers;
    Ok(first)
}

/// `n_attr` empty arrays named `{prefix}0`, `{prefix}1`, … with room for the
/// values of `n` records of at least `per_record` bytes in a file of `bytes`.
fn attribute_arrays(
    prefix: &str,
    n_attr: usize,
    n: usize,
    bytes: usize,
    per_record: usize,
) -> Result<Vec<NamedArray>> {
    (0..n_attr)
        .map(|a| {
            Ok(NamedArray {
                name: format!("{prefix}{a}"),
                values: reserve(n, bytes, per_record, "attributes")?,
            })
        })
        .collect()
}

/// Reads the tets, whose vertex indices count from `first`.
fn read_ele(r: &mut Records, first: usize, data: &mut TetData) -> Result<()> {
    let mut h = r.next("the header line")?;
    let n = h.count("the number of tetrahedra")?;
    let nodes = h.optional_count("the number of nodes per tetrahedron", 4)?;
    if nodes != 4 && nodes != 10 {
        return Err(h.err(format!(
            "{nodes} nodes per tetrahedron; TetGen writes 4 or 10"
        )));
    }
    let n_attr = h.optional_count("the number of region attributes", 0)?;
    if n_attr > r.len / 2 {
        let bytes = r.len;
        return Err(h.err(format!(
            "{n_attr} attributes per tetrahedron cannot fit in a file of {bytes} bytes"
        )));
    }
    let per_record = 2 * (1 + nodes + n_attr);
    data.tets = reserve(n, r.len, per_record, "tetrahedra")?;
    data.tet_attributes = attribute_arrays("region", n_attr, n, r.len, per_record)?;
    let points = data.points.len();
    let mut numbered_from = 0;
    for i in 0..n {
        let mut f = r.next(format_args!("tetrahedron {i} of {n}"))?;
        numbered_from = f.record_number("tetrahedron", i, numbered_from)?;
        let mut tet = [0; 4];
        for (k, v) in tet.iter_mut().enumerate() {
            *v = f.vertex(k, first, points)?;
        }
        data.tets.push(tet);
        for k in 4..nodes {
            f.vertex(k, first, points)?;
        }
        for (a, attr) in data.tet_attributes.iter_mut().enumerate() {
            attr.values
                .push(f.real(format_args!("region attribute {a}"))?);
        }
    }
    Ok(())
}

/// Reads the boundary faces, whose vertex indices count from `first`.
fn read_face(r: &mut Records, first: usize, data: &mut TetData) -> Result<()> {
    let mut h = r.next("the header line")?;
    let n = h.count("the number of faces")?;
    let markers = h.flag("the boundary-marker flag")?;
    let per_record = 2 * (4 + usize::from(markers));
    data.faces = reserve(n, r.len, per_record, "faces")?;
    let mut face_markers = if markers {
        Some(reserve(n, r.len, per_record, "markers")?)
    } else {
        None
    };
    let points = data.points.len();
    let mut numbered_from = 0;
    for i in 0..n {
        let mut f = r.next(format_args!("face {i} of {n}"))?;
        numbered_from = f.record_number("face", i, numbered_from)?;
        data.faces.push([
            f.vertex(0, first, points)?,
            f.vertex(1, first, points)?,
            f.vertex(2, first, points)?,
        ]);
        if let Some(m) = &mut face_markers {
            m.push(f.marker()?);
        }
    }
    data.face_markers = face_markers;
    Ok(())
}

/// The non-empty, comment-stripped lines of one file.
struct Records<'a> {
    path: &'a Path,
    t: Tokens<'a>,
    /// File size in bytes, which bounds what a header may announce.
    len: usize,
}

impl<'a> Records<'a> {
    fn new(path: &'a Path, bytes: &'a [u8]) -> Self {
        Records {
            path,
            t: Tokens::new(bytes, 1),
            len: bytes.len(),
        }
    }

    /// The fields of the next line that has any; `what` names the record
    /// expected, for the message when the file ends first.
    fn next(&mut self, what: impl Display) -> Result<Fields<'a>> {
        loop {
            let line = self.t.line();
            let Some(text) = self.t.rest_of_line() else {
                return Err(at(self.path, line, format!("the file ends before {what}")));
            };
            let rest = text.split('#').next().unwrap_or("");
            if !rest.trim_matches(is_separator).is_empty() {
                return Ok(Fields {
                    path: self.path,
                    line,
                    rest,
                });
            }
        }
    }
}

fn is_separator(c: char) -> bool {
    c.is_ascii_whitespace() || c == ','
}

/// The fields of one record line, read in order.
struct Fields<'a> {
    path: &'a Path,
    line: usize,
    rest: &'a str,
}

impl<'a> Fields<'a> {
    fn err(&self, message: impl Display) -> Error {
        at(self.path, self.line, message)
    }

    fn next(&mut self) -> Option<&'a str> {
        let s = self.rest.trim_start_matches(is_separator);
        let end = s.find(is_separator).unwrap_or(s.len());
        let (field, rest) = s.split_at(end);
        self.rest = rest;
        (!field.is_empty()).then_some(field)
    }

    /// The next field parsed by `parse`, which returns `None` for a field
    /// that is not `expected`.
    fn parse<T>(
        &mut self,
        what: impl Display,
        expected: &str,
        parse: impl Fn(&str) -> Option<T>,
    ) -> Result<T> {
        let Some(field) = self.next() else {
            return Err(self.err(format!("missing {what}")));
        };
        parse(field).ok_or_else(|| self.err(format!("{what} is {field:?}, expected {expected}")))
    }

    fn count(&mut self, what: &str) -> Result<usize> {
        self.parse(what, "a non-negative integer", |f| f.parse().ok())
    }

    /// A header field that may be left out (with all fields after it).
    fn optional_count(&mut self, what: &str, default: usize) -> Result<usize> {
        match self.rest.trim_matches(is_separator).is_empty() {
            true => Ok(default),
            false => self.count(what),
        }
    }

    fn flag(&mut self, what: &str) -> Result<bool> {
        match self.rest.trim_matches(is_separator).is_empty() {
            true => Ok(false),
            false => self.parse(what, "0 or 1", |f| match f {
                "0" => Some(false),
                "1" => Some(true),
                _ => None,
            }),
        }
    }

    fn int(&mut self, what: impl Display) -> Result<i64> {
        self.parse(what, "an integer", |f| f.parse().ok())
    }

    /// The number that starts record `i` of the file's `what`s: the first
    /// must be 0 or 1 and each after it one more than the one before, so a
    /// gap or a repeated number is an error rather than a silent renumbering.
    /// `first` is the first record's number (read when `i` is 0); returns it.
    fn record_number(&mut self, what: &str, i: usize, first: usize) -> Result<usize> {
        let index = self.int(format_args!("the {what} index"))?;
        if i == 0 {
            return match index {
                0 | 1 => Ok(index as usize),
                _ => Err(self.err(format!(
                    "the first {what} is numbered {index}; TetGen numbers from 0 or 1"
                ))),
            };
        }
        let expected = (first + i) as i64;
        match index == expected {
            true => Ok(first),
            false => Err(self.err(format!(
                "{what} {i} is numbered {index}, expected {expected} \
                 ({what}s are numbered consecutively from {first})"
            ))),
        }
    }

    fn marker(&mut self) -> Result<i32> {
        self.parse("the boundary marker", "a 32-bit integer", |f| {
            f.parse().ok()
        })
    }

    /// A coordinate or attribute: a finite number (text formats carry no NaN
    /// or infinity, see [`check_writable`]).
    fn real(&mut self, what: impl Display) -> Result<f64> {
        self.parse(what, "a finite number", |f| {
            f.parse().ok().filter(|v: &f64| v.is_finite())
        })
    }

    /// Vertex `k` of the record, converted to a 0-based index below `points`.
    fn vertex(&mut self, k: usize, first: usize, points: usize) -> Result<u32> {
        let v = self.int(format_args!("vertex {}", k + 1))?;
        match v.checked_sub(first as i64) {
            Some(i) if (0..points as i64).contains(&i) => Ok(i as u32),
            _ => Err(self.err(format!(
                "vertex {} is {v}, outside the {points} points numbered from {first}",
                k + 1
            ))),
        }
    }
}

#[cfg(test)]
mod tests;
