//! Writing grids as NRRD0004, attached or detached.

use std::io::Write;
use std::path::{Path, PathBuf};

use flate2::write::GzEncoder;
use flate2::Compression;

use super::{NrrdEncoding, NrrdWriteOptions};
use crate::grid::{Grid, ScalarType};
use crate::io::samples::{self, fmt_float};
use crate::io::{write_file, Endian};
use crate::{Error, Result};

/// Writes `grid` to `path` in its scalar type, little endian. With
/// `options.detached`, `path` receives the header and the data goes next to
/// it (see [`NrrdWriteOptions`]).
pub fn write(grid: &Grid, path: &Path, options: &NrrdWriteOptions) -> Result<()> {
    samples::check_representable(grid.values(), grid.scalar_type())?;
    let mut header = header(grid, options.encoding);
    if !options.detached {
        header.push('\n');
        return write_file(path, |w| {
            w.write_all(header.as_bytes())?;
            write_data(w, grid, options.encoding)
        });
    }
    let data_path = data_path(path, options.encoding)?;
    let name = data_path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| {
            Error::invalid(format!(
                "{}: the data file name must be valid UTF-8",
                path.display()
            ))
        })?;
    header.push_str(&format!("data file: {name}\n"));
    write_file(&data_path, |w| write_data(w, grid, options.encoding))?;
    write_file(path, |w| w.write_all(header.as_bytes()))
}

/// The header's fields, without the blank line that precedes attached data.
fn header(grid: &Grid, encoding: NrrdEncoding) -> String {
    let [nx, ny, nz] = grid.dims();
    let [sx, sy, sz] = grid.spacing().map(fmt_float);
    let [ox, oy, oz] = grid.origin().map(fmt_float);
    let ty = match grid.scalar_type() {
        ScalarType::U8 => "unsigned char",
        ScalarType::U16 => "unsigned short",
        ScalarType::I16 => "short",
        ScalarType::F32 => "float",
    };
    let endian = if grid.scalar_type().size() > 1 {
        "endian: little\n"
    } else {
        ""
    };
    let encoding = match encoding {
        NrrdEncoding::Raw => "raw",
        NrrdEncoding::Gzip => "gzip",
        NrrdEncoding::Ascii => "ascii",
    };
    format!(
        "NRRD0004\ntype: {ty}\ndimension: 3\nspace dimension: 3\nsizes: {nx} {ny} {nz}\n\
         space directions: ({sx},0,0) (0,{sy},0) (0,0,{sz})\nkinds: domain domain domain\n\
         {endian}encoding: {encoding}\nspace origin: ({ox},{oy},{oz})\n"
    )
}

/// The detached data file: `path` with the encoding's extension.
fn data_path(path: &Path, encoding: NrrdEncoding) -> Result<PathBuf> {
    let ext = match encoding {
        NrrdEncoding::Raw => "raw",
        NrrdEncoding::Gzip => "raw.gz",
        NrrdEncoding::Ascii => "txt",
    };
    let data = path.with_extension(ext);
    if path.file_name().is_none() || data == path {
        return Err(Error::invalid(format!(
            "{}: a detached header needs a file name other than its data file's (*.{ext})",
            path.display()
        )));
    }
    Ok(data)
}

fn write_data(w: &mut dyn Write, grid: &Grid, encoding: NrrdEncoding) -> std::io::Result<()> {
    let (values, ty) = (grid.values(), grid.scalar_type());
    match encoding {
        NrrdEncoding::Raw => samples::write_binary(w, values, ty, Endian::Little),
        NrrdEncoding::Ascii => samples::write_text(w, values, ty, grid.dims()[0]),
        NrrdEncoding::Gzip => {
            let mut gz = GzEncoder::new(w, Compression::default());
            samples::write_binary(&mut gz, values, ty, Endian::Little)?;
            gz.finish().map(drop)
        }
    }
}
