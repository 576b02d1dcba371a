//! VTK legacy `DATASET UNSTRUCTURED_GRID` files of one linear cell type
//! (tetrahedra, VTK type 10, for [`TetData`]; hexahedra, type 12, for
//! [`HexMesh`]), ASCII or BINARY (big endian), in both cell layouts: up to version 4.2 `CELLS n size`
//! lists each cell's point count before its indices; from 5.0 (VTK 9 writes
//! 5.1) `CELLS` holds `OFFSETS` and `CONNECTIVITY` arrays.
//!
//! Reading follows `vtkUnstructuredGridReader`: keywords in any case, dataset
//! `FIELD` data (dropped), `POINTS` (any numeric type, read into f64),
//! `CELLS`, `CELL_TYPES`, then `POINT_DATA` and `CELL_DATA` sections in either
//! order. One-component `SCALARS` and `FIELD` arrays become attributes under
//! their names (`%XX`-decoded, as VTK encodes them); `VECTORS`, `NORMALS`,
//! `TENSORS`, `TEXTURE_COORDINATES`, `COLOR_SCALARS`, `LOOKUP_TABLE`, id
//! arrays and multi-component arrays are read and dropped, as are the
//! `METADATA` blocks VTK 9 writes after arrays. Every cell must be of the
//! reader's type with its point count; the first that is not is reported
//! with its type and line. As VTK writes them, `POINTS` must precede `CELLS` and `CELLS`
//! precede `CELL_TYPES`.
//!
//! Errors name the file and the line. Lines count every newline byte, those
//! inside binary data too; a value in binary data is reported at the line
//! where its block starts. No count in the file makes the reader allocate
//! more than the file could hold.

mod attributes;
mod cells;
pub(super) mod num;
mod write;

#[cfg(test)]
mod tests;

use crate::attributes::NamedArray;
use std::path::Path;

use self::cells::Cells;
use self::num::Num;
use super::{Preamble, Reader};
use crate::hex::HexMesh;
use crate::io::tetdata::reserve;
use crate::io::text::at;
use crate::tet::TetData;
use crate::{Error, Result};

pub use write::{write_hex_ugrid, write_ugrid};

/// Reads a VTK legacy unstructured grid of tetrahedra; see the module doc.
pub fn read_ugrid(path: &Path) -> Result<TetData> {
    let g = read::<4>(path, TETRA)?;
    Ok(TetData {
        points: g.points,
        tets: g.cells,
        point_attributes: g.point_attributes,
        tet_attributes: g.cell_attributes,
        ..Default::default()
    })
}

/// Reads a VTK legacy unstructured grid of hexahedra (VTK_HEXAHEDRON
/// vertex order, as [`HexMesh`] uses); see the module doc. One-component
/// point arrays become the mesh's attributes; cell arrays are dropped.
/// The mesh is validated by [`HexMesh::new`]: its errors (inverted or
/// degenerate hexes, non-manifold faces) keep their kind and are prefixed
/// with the file name, as are those of attributes (a repeated name, a
/// non-finite value in a binary file).
pub fn read_hex_ugrid(path: &Path) -> Result<HexMesh> {
    let g = read::<8>(path, HEXAHEDRON)?;
    let in_file = |e: Error| Error::new(e.kind, format!("{}: {}", path.display(), e.message));
    let mut mesh = HexMesh::new(g.points, g.cells).map_err(in_file)?;
    for a in g.point_attributes {
        mesh.add_attribute(a).map_err(in_file)?;
    }
    Ok(mesh)
}

/// A cell type the reader accepts; its point count is the `N` of the
/// cells it reads.
#[derive(Debug, Clone, Copy)]
pub(super) struct CellKind {
    /// VTK's cell type number.
    vtk: i32,
    name: &'static str,
    plural: &'static str,
}

const TETRA: CellKind = CellKind {
    vtk: 10,
    name: "tetrahedron",
    plural: "tetrahedra",
};

const HEXAHEDRON: CellKind = CellKind {
    vtk: 12,
    name: "hexahedron",
    plural: "hexahedra",
};

/// What an unstructured grid of `N`-point cells holds.
#[derive(Debug, Default)]
struct Parsed<const N: usize> {
    points: Vec<[f64; 3]>,
    cells: Vec<[u32; N]>,
    point_attributes: Vec<NamedArray>,
    cell_attributes: Vec<NamedArray>,
}

/// Reads a file whose cells must all be `kind` with `N` points.
fn read<const N: usize>(path: &Path, kind: CellKind) -> Result<Parsed<N>> {
    let bytes = crate::io::bounded::read_whole(path)?;
    let mut r = Reader::new(path, &bytes);
    let Preamble { binary, major } = r.preamble("UNSTRUCTURED_GRID")?;
    let mut g = Ugrid {
        r,
        binary,
        len: bytes.len(),
        kind,
    };
    g.body(major >= 5)
}

/// The reader of one unstructured-grid file.
struct Ugrid<'a> {
    r: Reader<'a>,
    binary: bool,
    /// File size in bytes, which bounds reservations.
    len: usize,
    /// The only cell type accepted.
    kind: CellKind,
}

impl<'a> Ugrid<'a> {
    /// Everything after `DATASET UNSTRUCTURED_GRID`; `offsets` selects the
    /// 5.x cell layout.
    fn body<const N: usize>(&mut self, offsets: bool) -> Result<Parsed<N>> {
        let mut data = Parsed::default();
        let mut points = false;
        let mut cells: Option<Cells> = None;
        // The attribute section being read: (point data?, tuple count).
        let mut section: Option<(bool, usize)> = None;
        while let Some((word, line)) = self.r.t.next_token() {
            let k = word.to_ascii_lowercase();
            match (k.as_str(), section) {
                ("point_data", _) => {
                    let n = self.section_count("POINT_DATA", line, data.points.len(), "points")?;
                    section = Some((true, n));
                }
                ("cell_data", _) => {
                    let count = cells.as_ref().map_or(0, |c| c.count);
                    let n = self.section_count("CELL_DATA", line, count, "cells")?;
                    section = Some((false, n));
                }
                (_, Some((true, n))) => self.attribute(&k, line, n, &mut data.point_attributes)?,
                (_, Some((false, n))) => self.attribute(&k, line, n, &mut data.cell_attributes)?,
                ("field", None) => self.field(None, None)?,
                ("points", None) if !points => {
                    data.points = self.points()?;
                    points = true;
                }
                ("cells", None) if points && cells.is_none() => {
                    let np = data.points.len();
                    cells = Some(self.cells(line, offsets, np, &mut data.cells)?);
                }
                ("cells", None) if !points => {
                    return Err(self.r.err(line, "CELLS before POINTS"));
                }
                ("cell_types", None) => match &mut cells {
                    Some(c) if !c.typed => {
                        self.cell_types::<N>(line, c)?;
                        c.typed = true;
                    }
                    Some(_) => return Err(self.r.err(line, "a second CELL_TYPES")),
                    None => return Err(self.r.err(line, "CELL_TYPES before CELLS")),
                },
                _ => {
                    let message = format!("unexpected {word:?} in the UNSTRUCTURED_GRID geometry");
                    return Err(self.r.err(line, message));
                }
            }
        }
        match cells {
            Some(c) if !c.typed => Err(self.r.err(c.line, "CELLS without CELL_TYPES")),
            _ => Ok(data),
        }
    }

    /// The count after `POINT_DATA` or `CELL_DATA`, which must be `expected`.
    fn section_count(
        &mut self,
        key: &str,
        line: usize,
        expected: usize,
        what: &str,
    ) -> Result<usize> {
        let n = self.count(&format!("the {key} count"))?;
        match n == expected {
            true => Ok(n),
            false => Err(self.r.err(
                line,
                format!("{key} {n} does not match the {expected} {what}"),
            )),
        }
    }

    fn count(&mut self, what: &str) -> Result<usize> {
        let (w, line) = self.r.keyword(what)?;
        let message = format!("{what} is {w:?}, expected a non-negative integer");
        w.parse().map_err(|_| self.r.err(line, message))
    }

    /// The next token as it is written, and its line.
    fn word(&mut self, what: &str) -> Result<(&'a str, usize)> {
        let line = self.r.t.line();
        let message = format!("unexpected end of file: expected {what}");
        self.r
            .t
            .next_token()
            .ok_or_else(|| self.r.err(line, message))
    }

    /// An array name, `%XX`-decoded.
    fn name(&mut self) -> Result<String> {
        Ok(num::decode_name(self.word("an array name")?.0))
    }

    fn num_type(&mut self) -> Result<Num> {
        let (w, line) = self.r.keyword("a data type")?;
        Num::from_vtk_name(&w).ok_or_else(|| {
            let names = num::NAMES;
            self.r.err(
                line,
                format!("data type {w:?} is not supported (expected {names})"),
            )
        })
    }

    /// Bytes a value of `ty` takes at least: its size in binary, a digit and
    /// a separator in ASCII.
    fn min_bytes(&self, ty: Num) -> usize {
        if self.binary {
            ty.size()
        } else {
            2
        }
    }

    /// Reads `count` values of `ty`, handing each to `each` with its index and
    /// line. `what` names the values in messages.
    fn values(
        &mut self,
        count: usize,
        ty: Num,
        what: &str,
        mut each: impl FnMut(usize, f64, usize) -> Result<()>,
    ) -> Result<()> {
        if !self.binary {
            for k in 0..count {
                let Some((w, line)) = self.r.t.next_token() else {
                    let message = format!("the file ends after {k} of {count} {what}");
                    return Err(self.r.err(self.r.t.line(), message));
                };
                let Some(v) = ty.parse(w) else {
                    let message = format!("{what}: value {k} is {w:?}, expected {}", ty.expected());
                    return Err(self.r.err(line, message));
                };
                each(k, v, line)?;
            }
            return Ok(());
        }
        let (bytes, line) = self.r.binary_block(count, ty.size(), what)?;
        for (k, b) in bytes.chunks_exact(ty.size()).enumerate() {
            each(k, ty.decode(b, true), line)?;
        }
        Ok(())
    }

    /// `POINTS n type` and its 3·n coordinates, which must be finite.
    fn points(&mut self) -> Result<Vec<[f64; 3]>> {
        let n = self.count("the number of points")?;
        if n as u64 > 1 << 32 {
            return Err(self.r.err(
                self.r.t.line(),
                format!("{n} points do not fit 32-bit indices"),
            ));
        }
        let ty = self.num_type()?;
        let mut points = reserve(n, self.len, 3 * self.min_bytes(ty), "points")?;
        let (path, mut p) = (self.r.path, [0.0; 3]);
        self.values(
            n.saturating_mul(3),
            ty,
            "point coordinates",
            |k, v, line| {
                if !v.is_finite() {
                    let message = format!("point {} has the non-finite coordinate {v}", k / 3);
                    return Err(at(path, line, message));
                }
                p[k % 3] = v;
                if k % 3 == 2 {
                    points.push(p);
                }
                Ok(())
            },
        )?;
        self.r.skip_metadata();
        Ok(points)
    }
}
