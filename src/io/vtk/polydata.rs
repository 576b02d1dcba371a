//! VTK legacy `DATASET POLYDATA` surfaces, ASCII or BINARY (big endian, as
//! the legacy format requires).
//!
//! Reading: `POINTS n type` (any numeric type, read into f64, finite),
//! `POLYGONS` and `TRIANGLE_STRIPS` in both layouts (up to version 4.2
//! `POLYGONS n size` lists each cell's point count before its indices, as
//! 32-bit integers in BINARY files; from 5.0, `OFFSETS` and `CONNECTIVITY`
//! arrays of any integer type), `VERTICES` and `LINES` (read and dropped),
//! then `POINT_DATA n` with one-component `SCALARS` (with their
//! `LOOKUP_TABLE` line) as attributes and `NORMALS` as the normals. Keywords
//! are read in any case; the `METADATA` blocks VTK 9 writes after arrays are
//! skipped. As in VTK (`vtkTriangleStrip::DecomposeStrip`), a strip
//! (p0, p1, p2, p3, …) gives the triangles (p0, p1, p2), (p2, p1, p3), …,
//! every odd one flipped to keep the orientation, and the strips' triangles
//! follow the polygons whatever the order of the sections (VTK numbers cells
//! verts, lines, polys, strips); triangles with a repeated point (how strips
//! are joined) are dropped. `CELL_DATA` and `FIELD` data are refused with an
//! error naming them, and so is the `bit` type in BINARY files.
//!
//! Writing: version 4.2 ASCII, `POINTS … double`, `POLYGONS`, and
//! `POINT_DATA` with one `SCALARS … double 1` per attribute and `NORMALS`,
//! all as text that reads back exactly.

use crate::attributes::NamedArray;
use std::path::Path;

use super::ugrid::num::Num;
use super::{Preamble, Reader};
use crate::io::samples::fmt_float;
use crate::io::surface::{in_file, Faces};
use crate::io::tetdata::reserve;
use crate::io::write_file;
use crate::surface::SurfaceMesh;
use crate::{Error, ErrorKind, Result};

/// The VTK data type names this reader accepts.
const TYPES: [&str; 14] = [
    "bit",
    "unsigned_char",
    "char",
    "unsigned_short",
    "short",
    "unsigned_int",
    "int",
    "unsigned_long",
    "long",
    "float",
    "double",
    "vtkidtype",
    "vtktypeint64",
    "vtktypeuint64",
];

/// Reads an ASCII or BINARY VTK legacy polydata file; see the module
/// documentation.
pub fn read_polydata(path: &Path) -> Result<SurfaceMesh> {
    let bytes = crate::io::bounded::read_whole(path)?;
    let mut r = Reader::new(path, &bytes);
    let Preamble { binary, major } = r.preamble("POLYDATA")?;
    let mut p = Polydata {
        r,
        len: bytes.len(),
        offsets: major >= 5,
        binary,
    };
    p.body()
}

struct Polydata<'a> {
    r: Reader<'a>,
    /// File size in bytes, which bounds reservations.
    len: usize,
    /// Whether cells use the 5.x `OFFSETS`/`CONNECTIVITY` layout.
    offsets: bool,
    /// Whether arrays are big-endian binary.
    binary: bool,
}

/// Where the cells of a section go.
enum Sink<'a> {
    /// Read and dropped (`VERTICES`, `LINES`).
    Drop,
    /// Each cell is a face.
    Polygons(&'a mut Faces),
    /// Each cell is a strip, split into triangles.
    Strips(&'a mut Vec<[u32; 3]>),
}

impl Sink<'_> {
    /// Takes one cell whose indices are all below `n`.
    fn cell(&mut self, cell: &[u32], n: usize) -> std::result::Result<(), String> {
        match self {
            Sink::Drop => Ok(()),
            Sink::Polygons(f) => f.push(cell, n),
            Sink::Strips(t) => {
                if let Some(&v) = cell.iter().find(|&&v| v as usize >= n) {
                    return Err(format!(
                        "vertex index {v} is out of range (there are {n} vertices)"
                    ));
                }
                for (i, w) in cell.windows(3).enumerate() {
                    let tri = match i % 2 {
                        0 => [w[0], w[1], w[2]],
                        _ => [w[1], w[0], w[2]],
                    };
                    if tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2] {
                        t.push(tri);
                    }
                }
                Ok(())
            }
        }
    }
}

impl Polydata<'_> {
    fn body(&mut self) -> Result<SurfaceMesh> {
        let mut positions: Option<Vec<[f64; 3]>> = None;
        let mut faces = Faces::default();
        let mut strips = Vec::new();
        let mut normals = None;
        let mut attributes = Vec::new();
        let mut point_data = false;
        while let Some((word, line)) = self.r.t.next_token() {
            let k = word.to_ascii_lowercase();
            let n = positions.as_ref().map(Vec::len);
            match (k.as_str(), n) {
                ("points", None) => positions = Some(self.points()?),
                ("polygons" | "vertices" | "lines" | "triangle_strips", Some(n)) if !point_data => {
                    let key = k.to_ascii_uppercase();
                    let sink = match k.as_str() {
                        "polygons" => Sink::Polygons(&mut faces),
                        "triangle_strips" => Sink::Strips(&mut strips),
                        _ => Sink::Drop,
                    };
                    self.cells(&key, n, sink)?;
                }
                ("polygons" | "vertices" | "lines" | "triangle_strips", None) => {
                    return Err(self.r.err(line, format!("{word} before POINTS")));
                }
                ("point_data", Some(n)) if !point_data => {
                    let count = self.count("the POINT_DATA count")?;
                    if count != n {
                        let message = format!("POINT_DATA {count} does not match the {n} points");
                        return Err(self.r.err(line, message));
                    }
                    point_data = true;
                }
                ("scalars", Some(n)) if point_data => attributes.push(self.scalars(n)?),
                ("normals", Some(n)) if point_data => {
                    self.word("the normals' name")?;
                    let ty = self.data_type()?;
                    let mut v = reserve(n, self.len, 6, "normals")?;
                    self.values(3 * n, ty, "normal components", |k, x| {
                        if k % 3 == 0 {
                            v.push([0.0; 3]);
                        }
                        v[k / 3][k % 3] = x;
                    })?;
                    normals = Some(v);
                    self.r.skip_metadata();
                }
                _ => {
                    let message = format!(
                        "unexpected {word:?}: expected POINTS, then POLYGONS, TRIANGLE_STRIPS, \
                         VERTICES or LINES, then POINT_DATA with SCALARS and NORMALS"
                    );
                    return Err(self.r.err(line, message));
                }
            }
        }
        let path = self.r.path;
        let positions = positions.ok_or_else(|| self.r.err(self.r.t.line(), "no POINTS"))?;
        for t in strips {
            // Checked when the strip was read.
            faces
                .push(&t, positions.len())
                .map_err(|m| Error::new(ErrorKind::Internal, m))?;
        }
        let mut mesh = faces.into_mesh(path, positions)?;
        if let Some(normals) = normals {
            mesh = mesh.with_normals(normals).map_err(|e| in_file(path, e))?;
        }
        for a in attributes {
            mesh.add_attribute(a).map_err(|e| in_file(path, e))?;
        }
        Ok(mesh)
    }

    fn count(&mut self, what: &str) -> Result<usize> {
        let (w, line) = self.word(what)?;
        let message = format!("{what} is {w:?}, expected a non-negative integer");
        w.parse().map_err(|_| self.r.err(line, message))
    }

    fn word(&mut self, what: &str) -> Result<(String, usize)> {
        self.r.keyword(what)
    }

    /// A data type name; `bit` (ASCII only) reads as bytes of 0 or 1.
    fn data_type(&mut self) -> Result<Num> {
        let (w, line) = self.word("a data type")?;
        if !TYPES.contains(&w.as_str()) {
            return Err(self.r.err(line, format!("unknown data type {w:?}")));
        }
        match Num::from_vtk_name(&w) {
            Some(ty) => Ok(ty),
            None if !self.binary => Ok(Num::U8),
            None => Err(self.r.err(
                line,
                format!("data type {w:?} is not supported in BINARY files"),
            )),
        }
    }

    /// `count` numbers, each handed to `each` with its index; `what` names
    /// them in messages.
    fn values(
        &mut self,
        count: usize,
        ty: Num,
        what: &str,
        mut each: impl FnMut(usize, f64),
    ) -> Result<()> {
        self.checked(count, ty, what, |k, v| {
            each(k, v);
            Ok(())
        })
    }

    /// As [`Self::values`], with `each` returning what is wrong with a value.
    /// ASCII values are parsed as f64 whatever `ty`; binary ones are `count`
    /// big-endian values of `ty` starting on the next line, reported at the
    /// line where the block starts.
    fn checked(
        &mut self,
        count: usize,
        ty: Num,
        what: &str,
        mut each: impl FnMut(usize, f64) -> std::result::Result<(), String>,
    ) -> Result<()> {
        if self.binary {
            let (bytes, line) = self.r.binary_block(count, ty.size(), what)?;
            for (k, b) in bytes.chunks_exact(ty.size()).enumerate() {
                each(k, ty.decode(b, true))
                    .map_err(|m| self.r.err(line, format!("{what}: value {k}: {m}")))?;
            }
            return Ok(());
        }
        for k in 0..count {
            let Some((w, line)) = self.r.t.next_token() else {
                let message = format!("the file ends after {k} of {count} {what}");
                return Err(self.r.err(self.r.t.line(), message));
            };
            let v = w.parse::<f64>().map_err(|_| {
                self.r.err(
                    line,
                    format!("{what}: value {k} is {w:?}, expected a number"),
                )
            })?;
            each(k, v).map_err(|m| self.r.err(line, format!("{what}: value {k}: {m}")))?;
        }
        Ok(())
    }

    fn points(&mut self) -> Result<Vec<[f64; 3]>> {
        let n = self.count("the number of points")?;
        let ty = self.data_type()?;
        let mut points = reserve(n, self.len, 6, "points")?;
        self.checked(n.saturating_mul(3), ty, "point coordinates", |k, v| {
            if !v.is_finite() {
                return Err(format!("point {} has the non-finite coordinate {v}", k / 3));
            }
            if k % 3 == 0 {
                points.push([0.0; 3]);
            }
            points[k / 3][k % 3] = v;
            Ok(())
        })?;
        self.r.skip_metadata();
        Ok(points)
    }

    /// A cell section (`key` names it) in the file's layout; its cells go
    /// to `sink`.
    fn cells(&mut self, key: &str, n: usize, mut sink: Sink) -> Result<()> {
        let line = self.r.t.line();
        let a = self.count(&format!("the {key} cell count"))?;
        let b = self.count(&format!("the {key} size"))?;
        let index = move |v: f64| match v.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(&v) {
            true => Ok(v as u32),
            false => Err(format!("{v} is not a point index")),
        };
        let mut face = Vec::new();
        if !self.offsets {
            // a cells, b values: each cell's size, then its indices.
            let mut left = 0usize;
            let mut cell = 0;
            self.checked(b, Num::I32, &format!("{key} values"), |_, v| {
                if left == 0 {
                    if v.fract() != 0.0 || !(0.0..=b as f64).contains(&v) {
                        return Err(format!("cell {cell} has the size {v}"));
                    }
                    (left, cell) = (v as usize, cell + 1);
                    face.clear();
                    if left > 0 {
                        return Ok(());
                    }
                } else {
                    face.push(index(v)?);
                    left -= 1;
                }
                match left {
                    0 => sink
                        .cell(&face, n)
                        .map_err(|m| format!("cell {}: {m}", cell - 1)),
                    _ => Ok(()),
                }
            })?;
            if left != 0 || cell != a {
                let message = format!(
                    "{key} {a} {b}: the {b} values hold {cell} cells{}",
                    if left != 0 {
                        ", the last one incomplete"
                    } else {
                        ""
                    }
                );
                return Err(self.r.err(line, message));
            }
            return Ok(());
        }
        // a offsets (one more than cells), b connectivity entries.
        if a == 0 {
            return Ok(());
        }
        self.r.expect("OFFSETS")?;
        let ty = self.data_type()?;
        let mut starts: Vec<usize> = reserve(a, self.len, 2, "offsets")?;
        self.checked(a, ty, "offsets", |k, v| {
            let prev = starts.last().copied().unwrap_or(0);
            let ok = v.fract() == 0.0 && v >= prev as f64 && v <= b as f64 && (k > 0 || v == 0.0);
            if !ok {
                return Err(format!(
                    "{v}, expected {}",
                    match k {
                        0 => "0".to_string(),
                        _ => format!("an offset in {prev}..={b}"),
                    }
                ));
            }
            starts.push(v as usize);
            Ok(())
        })?;
        if starts.last() != Some(&b) {
            let message = format!("the last offset is {:?}, expected {b}", starts.last());
            return Err(self.r.err(line, message));
        }
        self.r.skip_metadata();
        self.r.expect("CONNECTIVITY")?;
        let ty = self.data_type()?;
        let mut cell = 0;
        // Cells before the first index (empty ones) are handled with it.
        let mut flush = |face: &mut Vec<u32>, cell: &mut usize, upto: usize| {
            while *cell + 1 < starts.len() && starts[*cell + 1] == upto {
                sink.cell(face, n)
                    .map_err(|m| format!("cell {cell}: {m}"))?;
                face.clear();
                *cell += 1;
            }
            Ok::<(), String>(())
        };
        if b == 0 {
            flush(&mut face, &mut cell, 0).map_err(|m| self.r.err(line, m))?;
        }
        self.checked(b, ty, "connectivity", |k, v| {
            if k == 0 {
                flush(&mut face, &mut cell, 0)?;
            }
            face.push(index(v)?);
            flush(&mut face, &mut cell, k + 1)
        })?;
        self.r.skip_metadata();
        Ok(())
    }

    /// `SCALARS name type [1]`, `LOOKUP_TABLE name` and `n` values.
    fn scalars(&mut self, n: usize) -> Result<NamedArray> {
        let (name, _) = self.r.t.next_token().ok_or_else(|| {
            self.r
                .err(self.r.t.line(), "the file ends, expected the scalars' name")
        })?;
        let name = name.to_owned();
        let ty = self.data_type()?;
        let (mut k, mut line) = self.word("LOOKUP_TABLE")?;
        if k.bytes().all(|b| b.is_ascii_digit()) {
            if k != "1" {
                let message = format!("SCALARS {name} has {k} components, expected 1");
                return Err(self.r.err(line, message));
            }
            (k, line) = self.word("LOOKUP_TABLE")?;
        }
        if k != "lookup_table" {
            return Err(self
                .r
                .err(line, format!("expected LOOKUP_TABLE, found {k:?}")));
        }
        self.word("the lookup table name")?;
        let mut values = reserve(n, self.len, 2, "scalars")?;
        self.values(n, ty, &format!("scalars {name}"), |_, v| values.push(v))?;
        self.r.skip_metadata();
        Ok(NamedArray { name, values })
    }
}

/// Writes `mesh` as ASCII VTK legacy polydata; see the module documentation.
/// Attribute names must be printable ASCII without spaces and attribute
/// values finite (VTK reads neither spaces nor NaN in ASCII files).
pub fn write_polydata(mesh: &SurfaceMesh, path: &Path) -> Result<()> {
    for a in mesh.attributes() {
        if a.name.is_empty() || !a.name.bytes().all(|b| b.is_ascii_graphic()) {
            return Err(Error::invalid(format!(
                "attribute name {:?} is not printable ASCII without spaces",
                a.name
            )));
        }
        if let Some(v) = a.values.iter().find(|v| !v.is_finite()) {
            return Err(Error::invalid(format!(
                "attribute {:?} has the non-finite value {v}; ASCII VTK carries finite values only",
                a.name
            )));
        }
    }
    let (np, nf) = (mesh.num_vertices(), mesh.num_faces());
    let line = |w: &mut dyn std::io::Write, values: &[f64]| {
        let text: Vec<String> = values.iter().copied().map(fmt_float).collect();
        writeln!(w, "{}", text.join(" "))
    };
    write_file(path, |w| {
        write!(
            w,
            "# vtk DataFile Version 4.2\ntessera surface mesh\nASCII\nDATASET POLYDATA\n\
             POINTS {np} double\n"
        )?;
        for p in mesh.positions() {
            line(w, p)?;
        }
        writeln!(w, "POLYGONS {nf} {}", nf + mesh.indices().len())?;
        for f in mesh.faces() {
            let text: Vec<String> = f.iter().map(u32::to_string).collect();
            writeln!(w, "{} {}", f.len(), text.join(" "))?;
        }
        if mesh.normals().is_none() && mesh.attributes().is_empty() {
            return Ok(());
        }
        writeln!(w, "POINT_DATA {np}")?;
        for a in mesh.attributes() {
            writeln!(w, "SCALARS {} double 1\nLOOKUP_TABLE default", a.name)?;
            for v in &a.values {
                line(w, &[*v])?;
            }
        }
        if let Some(normals) = mesh.normals() {
            writeln!(w, "NORMALS Normals double")?;
            for n in normals {
                line(w, n)?;
            }
        }
        Ok(())
    })
}
