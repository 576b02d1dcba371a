//! Writing tetrahedral and hexahedral meshes as VTK legacy unstructured
//! grids.

use crate::attributes::NamedArray;
use std::io::{self, Write};
use std::path::Path;

use super::num::encode_name;
use crate::hex::HexMesh;
use crate::io::samples::fmt_float;
use crate::io::tetdata::check_writable;
use crate::io::write_file;
use crate::tet::TetData;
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
    let grid = Out {
        title: "tessera tetrahedral mesh",
        vtk_type: 10,
        points: &data.points,
        cells: &data.tets,
        cell_word: "tet",
        point_attributes: &data.point_attributes,
        cell_attributes: &data.tet_attributes,
    };
    grid.write(path, binary)
}

/// Writes a hex mesh as [`write_ugrid`] writes tets: cell type 12 (its
/// vertex order is VTK_HEXAHEDRON's), its per-vertex attributes in
/// `POINT_DATA` (the first as `SCALARS`, the others in a `FIELD`), no
/// `CELL_DATA`; reading it back gives the mesh bit for bit.
/// `InvalidArgument` for more than 2³¹ vertices or attribute names longer
/// than VTK's 255 bytes.
pub fn write_hex_ugrid(path: &Path, mesh: &HexMesh, binary: bool) -> Result<()> {
    let grid = Out {
        title: "tessera hexahedral mesh",
        vtk_type: 12,
        points: mesh.positions(),
        cells: mesh.hexes(),
        cell_word: "hex",
        point_attributes: mesh.attributes(),
        cell_attributes: &[],
    };
    grid.write(path, binary)
}

/// An unstructured grid of `N`-point cells of one VTK type, checked
/// consistent by the caller.
struct Out<'a, const N: usize> {
    title: &'a str,
    vtk_type: i32,
    points: &'a [[f64; 3]],
    cells: &'a [[u32; N]],
    /// What a cell is called in messages about its attributes.
    cell_word: &'a str,
    point_attributes: &'a [NamedArray],
    cell_attributes: &'a [NamedArray],
}

impl<const N: usize> Out<'_, N> {
    fn write(&self, path: &Path, binary: bool) -> Result<()> {
        if self.points.len() > 1 << 31 {
            let n = self.points.len();
            return Err(Error::invalid(format!(
                "{n} points exceed the int32 indices of legacy VTK cells"
            )));
        }
        let point_names = names(self.point_attributes, "point")?;
        let cell_names = names(self.cell_attributes, self.cell_word)?;
        let (np, nc) = (self.points.len(), self.cells.len());
        let format = if binary { "BINARY" } else { "ASCII" };
        write_file(path, |w| {
            write!(
                w,
                "# vtk DataFile Version 4.2\n{}\n{format}\n\
                 DATASET UNSTRUCTURED_GRID\nPOINTS {np} double\n",
                self.title
            )?;
            let mut out = Values { w, binary };
            out.doubles(self.points.iter().flatten().copied(), 3)?;
            writeln!(out.w, "CELLS {nc} {}", (N + 1) * nc)?;
            let cells = self
                .cells
                .iter()
                .flat_map(|c| std::iter::once(N as i32).chain(c.iter().map(|&v| v as i32)));
            out.ints(cells, N + 1)?;
            writeln!(out.w, "CELL_TYPES {nc}")?;
            out.ints(std::iter::repeat_n(self.vtk_type, nc), 1)?;
            out.section("CELL_DATA", nc, self.cell_attributes, &cell_names)?;
            out.section("POINT_DATA", np, self.point_attributes, &point_names)
        })
    }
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
