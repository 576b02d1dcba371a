//! Writing tetrahedral meshes as VTK legacy unstructured grids.

use std::io::{self, Write};
use std::path::Path;

use super::num::encode_name;
use crate::io::samples::fmt_float;
use crate::io::tetdata::check_writable;
use crate::io::write_file;
use crate::tet::{NamedArray, TetData};
use crate::{Error, Result};

/// Writes `data` as a version 4.2 legacy file (read by VTK 9 and older
/// tools): `double` points, `CELLS` with int32 indices, cell type 10, then
/// `CELL_DATA` and `POINT_DATA` holding the first attribute as `SCALARS
/// <name> double 1` and the others in a `FIELD`. ASCII numbers are written
/// in their shortest round-trip form and binary ones as big-endian doubles,
/// so reading the file back gives points, tets and attributes bit for bit.
/// Point markers and faces have no place in the format and are not written.
/// `InvalidArgument` when `data` is inconsistent, has non-finite
/// coordinates (or, in ASCII, attributes), more than 2³¹ points, or
/// attribute names that are empty, repeated or longer than VTK's 255 bytes.
pub fn write_ugrid(path: &Path, data: &TetData, binary: bool) -> Result<()> {
    check_writable(data, !binary)?;
    if data.points.len() > 1 << 31 {
        let n = data.points.len();
        return Err(Error::invalid(format!(
            "{n} points exceed the int32 indices of legacy VTK cells"
        )));
    }
    let point_names = names(&data.point_attributes, "point")?;
    let tet_names = names(&data.tet_attributes, "tet")?;
    let (np, nt) = (data.points.len(), data.tets.len());
    let format = if binary { "BINARY" } else { "ASCII" };
    write_file(path, |w| {
        write!(
            w,
            "# vtk DataFile Version 4.2\ntessera tetrahedral mesh\n{format}\n\
             DATASET UNSTRUCTURED_GRID\nPOINTS {np} double\n"
        )?;
        let mut out = Values { w, binary };
        out.doubles(data.points.iter().flatten().copied(), 3)?;
        writeln!(out.w, "CELLS {nt} {}", 5 * nt)?;
        let cells = data.tets.iter().flat_map(|t| [4, t[0], t[1], t[2], t[3]]);
        out.ints(cells.map(|v| v as i32), 5)?;
        writeln!(out.w, "CELL_TYPES {nt}")?;
        out.ints(std::iter::repeat_n(10, nt), 1)?;
        out.section("CELL_DATA", nt, &data.tet_attributes, &tet_names)?;
        out.section("POINT_DATA", np, &data.point_attributes, &point_names)
    })
}

/// The encoded names of `list`, checked.
fn names(list: &[NamedArray], what: &str) -> Result<Vec<String>> {
    let mut out: Vec<String> = Vec::with_capacity(list.len());
    for (i, a) in list.iter().enumerate() {
        let encoded = encode_name(&a.name);
        let problem = if a.name.is_empty() {
            "is empty"
        } else if encoded.len() > 255 {
            "is longer than the 255 bytes VTK reads"
        } else if list[..i].iter().any(|b| b.name == a.name) {
            "repeats an earlier name (VTK would keep one array)"
        } else {
            out.push(encoded);
            continue;
        };
        return Err(Error::invalid(format!(
            "the name of {what} attribute {i} ({:?}) {problem}",
            a.name
        )));
    }
    Ok(out)
}

/// Array values as text or big-endian binary.
struct Values<'w> {
    w: &'w mut dyn Write,
    binary: bool,
}

impl Values<'_> {
    fn doubles(&mut self, values: impl Iterator<Item = f64>, per_line: usize) -> io::Result<()> {
        self.write(values, per_line, f64::to_be_bytes, fmt_float)
    }

    fn ints(&mut self, values: impl Iterator<Item = i32>, per_line: usize) -> io::Result<()> {
        self.write(values, per_line, i32::to_be_bytes, |v| v.to_string())
    }

    fn write<T, const N: usize>(
        &mut self,
        values: impl Iterator<Item = T>,
        per_line: usize,
        be: fn(T) -> [u8; N],
        text: impl Fn(T) -> String,
    ) -> io::Result<()> {
        if self.binary {
            for v in values {
                self.w.write_all(&be(v))?;
            }
            return self.w.write_all(b"\n");
        }
        let mut line = String::new();
        for (i, v) in values.enumerate() {
            if i > 0 {
                line.push(if i % per_line == 0 { '\n' } else { ' ' });
            }
            line.push_str(&text(v));
            if line.len() > 1 << 16 {
                self.w.write_all(line.as_bytes())?;
                line.clear();
            }
        }
        if !line.is_empty() {
            line.push('\n');
        }
        self.w.write_all(line.as_bytes())
    }

    /// `key n` with the first array as `SCALARS` and the rest in a `FIELD`;
    /// nothing when there are no arrays.
    fn section(
        &mut self,
        key: &str,
        n: usize,
        arrays: &[NamedArray],
        names: &[String],
    ) -> io::Result<()> {
        let Some((first, rest)) = arrays.split_first() else {
            return Ok(());
        };
        write!(
            self.w,
            "{key} {n}\nSCALARS {} double 1\nLOOKUP_TABLE default\n",
            names[0]
        )?;
        self.doubles(first.values.iter().copied(), 9)?;
        if !rest.is_empty() {
            writeln!(self.w, "FIELD FieldData {}", rest.len())?;
        }
        for (a, name) in rest.iter().zip(&names[1..]) {
            writeln!(self.w, "{name} 1 {n} double")?;
            self.doubles(a.values.iter().copied(), 9)?;
        }
        Ok(())
    }
}
