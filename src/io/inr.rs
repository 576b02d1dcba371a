//! INRIMAGE-4 images (`.inr`, gzip-compressed `.inr.gz`), the format of
//! CGAL's labelled images (its Mesh_3 examples segment `liver.inr.gz`): a
//! text header of `KEY=value` lines from `#INRIMAGE-4#{` to `##}`, padded to
//! a multiple of 256 bytes, then the samples x fastest. Read: XDIM, YDIM,
//! ZDIM, VDIM (must be 1), TYPE (`unsigned fixed`, `signed fixed`,
//! `float`) with PIXSIZE (8, 16, 32 or 64 bits: u8, u16, i16, f32, f64),
//! CPU (`decm`, `pc`, `alpha`: little-endian; `sun`, `sgi`: big-endian),
//! VX VY VZ (spacing, default 1) and XO YO ZO (origin, default 0).

use std::io::{BufRead, Read};
use std::path::Path;

use flate2::bufread::GzDecoder;

use super::bounded::Source;
use super::samples::{decode, DiskType};
use super::Endian;
use crate::grid::Grid;
use crate::{Error, Result};

const MAGIC: &[u8] = b"#INRIMAGE-4#{";

/// Header blocks read at most while looking for the closing `##}`.
const MAX_HEADER_BLOCKS: usize = 64;

/// Reads an INRIMAGE-4 file, gzip-compressed or not. At most the bytes the
/// header's samples need are read (or inflated), so neither a header
/// promising more than the file holds nor a gzip stream inflating past it
/// costs more memory than the data. Errors: `Io`; `Parse` for a header
/// that is not INRIMAGE-4, a missing or bad field, a type Tessera does not
/// hold, too few samples or gzip data that does not decompress (naming the
/// file); `OutOfMemory`.
pub fn read(path: &Path) -> Result<Grid> {
    let mut source = Source::open(path)?;
    let mut rest = source.rest();
    let gzip = rest
        .fill_buf()
        .map_err(|e| Error::io_at(path, e))?
        .starts_with(&[0x1f, 0x8b]);
    if gzip {
        from_reader(path, &mut GzDecoder::new(rest))
    } else {
        from_reader(path, &mut rest)
    }
}

/// Up to `max` bytes of `from`, in a buffer that grows with what arrives.
fn take(path: &Path, from: &mut impl Read, max: usize) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    from.take(max as u64)
        .read_to_end(&mut out)
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::OutOfMemory => Error::out_of_memory(format!(
                "{}: cannot allocate memory to read the file",
                path.display()
            )),
            _ => Error::parse(format!("{}: cannot be read: {e}", path.display())),
        })?;
    Ok(out)
}

fn from_reader(path: &Path, from: &mut impl Read) -> Result<Grid> {
    let bad = |what: String| Error::parse(format!("{}: {what}", path.display()));
    // The header: 256-byte blocks up to the one holding the closing ##}.
    let mut head = Vec::new();
    let end = loop {
        let block = take(path, from, 256)?;
        head.extend_from_slice(&block);
        if !head.starts_with(MAGIC) {
            return Err(bad(
                "not an INRIMAGE-4 file (no #INRIMAGE-4#{ header)".into()
            ));
        }
        // The closing line is "##}\n"; the block that ends it ends the header.
        let closing = head.windows(3).position(|w| w == b"##}");
        if let Some(end) = closing.filter(|&e| e + 4 <= head.len()) {
            break end;
        }
        if block.len() < 256 || head.len() >= 256 * MAX_HEADER_BLOCKS {
            return Err(bad("the header has no closing ##}".into()));
        }
    };
    let header = String::from_utf8_lossy(&head[..end]);
    let field = |key: &str| {
        header.lines().find_map(|l| {
            let (k, v) = l.split_once('=')?;
            (k.trim() == key).then(|| v.trim().to_string())
        })
    };
    let number = |key: &str, default: Option<f64>| -> Result<f64> {
        match field(key) {
            Some(v) => v
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| bad(format!("{key}={v} is not a number"))),
            None => default.ok_or_else(|| bad(format!("the header has no {key}"))),
        }
    };
    let dim = |key: &str| -> Result<usize> {
        let v = number(key, None)?;
        if v < 1.0 || v.fract() != 0.0 || v > u32::MAX as f64 {
            return Err(bad(format!("{key}={v} is not a positive integer")));
        }
        Ok(v as usize)
    };
    let dims = [dim("XDIM")?, dim("YDIM")?, dim("ZDIM")?];
    if number("VDIM", Some(1.0))? != 1.0 {
        return Err(bad("VDIM is not 1: only scalar images are read".into()));
    }
    let kind = field("TYPE").unwrap_or_default();
    let bits = field("PIXSIZE").unwrap_or_default();
    let bits = bits.split_whitespace().next().unwrap_or("");
    let ty = match (kind.as_str(), bits) {
        ("unsigned fixed", "8") => DiskType::U8,
        ("unsigned fixed", "16") => DiskType::U16,
        ("signed fixed", "16") => DiskType::I16,
        ("float", "32") => DiskType::F32,
        ("float", "64") => DiskType::F64,
        _ => {
            return Err(bad(format!(
                "TYPE={kind} with PIXSIZE={bits} bits is not one Tessera reads (unsigned fixed \
                 8 or 16, signed fixed 16, float 32 or 64)"
            )))
        }
    };
    let endian = match field("CPU").as_deref().unwrap_or("decm") {
        "decm" | "pc" | "alpha" => Endian::Little,
        "sun" | "sgi" => Endian::Big,
        other => {
            return Err(bad(format!(
                "CPU={other} is not decm, pc, alpha, sun or sgi"
            )))
        }
    };
    let spacing = [
        number("VX", Some(1.0))?,
        number("VY", Some(1.0))?,
        number("VZ", Some(1.0))?,
    ];
    let origin = [
        number("XO", Some(0.0))?,
        number("YO", Some(0.0))?,
        number("ZO", Some(0.0))?,
    ];
    // The samples follow the header block (whole 256-byte blocks, all read).
    let need = dims
        .iter()
        .try_fold(ty.size(), |a, &d| a.checked_mul(d))
        .unwrap_or(usize::MAX);
    let data = take(path, from, need)?;
    if data.len() < need {
        return Err(bad(format!(
            "{} × {} × {} samples of {} bytes need more than the {} bytes after the header",
            dims[0],
            dims[1],
            dims[2],
            ty.size(),
            data.len()
        )));
    }
    let values = decode(&data, ty, endian)?;
    Grid::with_type(dims, origin, spacing, values, ty.scalar_type())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(fields: &str) -> Vec<u8> {
        let mut h = format!("#INRIMAGE-4#{{\n{fields}").into_bytes();
        h.resize(252, b'\n');
        h.extend_from_slice(b"##}\n");
        h
    }

    #[test]
    fn big_endian_u16_and_gzip() {
        let dir = std::env::temp_dir().join(format!("tessera-inr-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut file = header(
            "XDIM=2\nYDIM=1\nZDIM=1\nTYPE=unsigned fixed\nPIXSIZE=16 bits\nCPU=sun\nVX=0.5\n",
        );
        file.extend_from_slice(&[0x01, 0x02, 0x00, 0x07]);
        let plain = dir.join("a.inr");
        std::fs::write(&plain, &file).unwrap();
        let g = read(&plain).unwrap();
        assert_eq!(
            (g.dims(), g.spacing(), g.values()),
            ([2, 1, 1], [0.5, 1.0, 1.0], &[258.0f32, 7.0][..])
        );
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        std::io::Write::write_all(&mut gz, &file).unwrap();
        let packed = dir.join("a.inr.gz");
        std::fs::write(&packed, gz.finish().unwrap()).unwrap();
        assert_eq!(read(&packed).unwrap(), g);
        // Too few samples, a bad type, not INR at all.
        std::fs::write(&plain, &file[..257]).unwrap();
        assert!(read(&plain)
            .unwrap_err()
            .message
            .contains("need more than the 1 bytes"));
        let mut odd = header("XDIM=1\nYDIM=1\nZDIM=1\nTYPE=packed\nPIXSIZE=1 bits\n");
        odd.push(0);
        std::fs::write(&plain, &odd).unwrap();
        assert!(read(&plain).unwrap_err().message.contains("TYPE=packed"));
        std::fs::write(&plain, b"P5 1 1 255\n\x00").unwrap();
        assert!(read(&plain)
            .unwrap_err()
            .message
            .contains("not an INRIMAGE-4 file"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
