//! Writing grids as VTK legacy structured points.

use std::path::Path;

use crate::grid::{Grid, ScalarType};
use crate::io::samples::{self, fmt_float};
use crate::io::{write_file, Endian};
use crate::Result;

/// Writes `grid` as a version 3.0 legacy file: `SCALARS scalars <type> 1` in
/// the grid's scalar type, as text (exact round trip) or big-endian binary.
pub fn write(grid: &Grid, path: &Path, binary: bool) -> Result<()> {
    let ty = grid.scalar_type();
    samples::check_representable(grid.values(), ty)?;
    let [nx, ny, nz] = grid.dims();
    let [ox, oy, oz] = grid.origin().map(fmt_float);
    let [sx, sy, sz] = grid.spacing().map(fmt_float);
    let name = match ty {
        ScalarType::U8 => "unsigned_char",
        ScalarType::U16 => "unsigned_short",
        ScalarType::I16 => "short",
        ScalarType::F32 => "float",
    };
    let header = format!(
        "# vtk DataFile Version 3.0\ntessera grid\n{}\nDATASET STRUCTURED_POINTS\nDIMENSIONS {nx} {ny} {nz}\n\
         ORIGIN {ox} {oy} {oz}\nSPACING {sx} {sy} {sz}\nPOINT_DATA {}\nSCALARS scalars {name} 1\n\
         LOOKUP_TABLE default\n",
        if binary { "BINARY" } else { "ASCII" },
        grid.len()
    );
    write_file(path, |w| {
        w.write_all(header.as_bytes())?;
        if binary {
            samples::write_binary(w, grid.values(), ty, Endian::Big)?;
            w.write_all(b"\n")
        } else {
            samples::write_text(w, grid.values(), ty, 9)
        }
    })
}
