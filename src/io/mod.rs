//! File formats for grids and images: NRRD ([`nrrd`]), raw sample dumps
//! ([`raw`]), VTK legacy structured points ([`vtk`]) and PNG output ([`png`]);
//! for tetrahedral meshes ([`TetData`]): TetGen `.node`/`.ele`/`.face`
//! ([`tetgen`]) and VTK legacy unstructured grids ([`vtk::ugrid`]), chosen by
//! extension in [`read_tetmesh`] and [`write_tetmesh`]; point clouds (TetGen
//! `.node`, `.xyz`/`.pts`/`.txt`, OBJ, PLY) by extension in [`read_points`] ([`points`]);
//! surface meshes (OBJ, PLY, OFF, VTK legacy polydata, STL) by extension in
//! [`read_surface`] and [`write_surface`] ([`surface`]); slice contours
//! ([`crate::contour::PolygonStack`]) as line-based text ([`polygon_stack`]);
//! hexahedral meshes as VTK legacy unstructured grids, their boundary as OBJ
//! and MLCS crease tags as text ([`hex`]); subdivision shapes (OBJ with
//! OpenSubdiv's `t` tags, crease files) in [`read_shape`], [`write_shape`] and
//! [`read_creases`] ([`subdiv_shape`]). `io` imports the data types; no
//! other module imports `io`.
//!
//! Readers never panic on malformed input: they return [`Error`] of kind
//! `Parse` whose message names the file and the line or field at fault, or of
//! kind `Io` when the operating system fails.

pub mod hex;
pub mod inr;
pub mod nrrd;
pub mod png;
pub mod points;
pub mod polygon_stack;
pub mod raw;
pub mod rtstruct;
pub mod subdiv_shape;
pub mod surface;
pub mod tetgen;
pub mod vtk;

mod bounded;
mod num;
mod samples;
mod tetdata;
mod text;

use std::io::{BufWriter, Read, Write};
use std::path::Path;

use crate::grid::Grid;
use crate::tet::TetData;
use crate::{Error, Result};

pub use hex::{read_hex_tags, read_hex_vtk, write_hex_boundary_obj, write_hex_vtk};
pub use points::read_points;
pub use subdiv_shape::{read_creases, read_shape, tag_records, write_shape};
pub use surface::{read_surface, read_surface_polygons, write_surface};
pub use text::read_text;

/// Byte order of multi-byte samples in a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Endian {
    Little,
    Big,
}

impl Endian {
    /// The byte order of the machine running this code.
    pub fn native() -> Self {
        if cfg!(target_endian = "big") {
            Endian::Big
        } else {
            Endian::Little
        }
    }
}

/// Reads a grid, choosing the format by extension (.nrrd/.nhdr → NRRD, .vtk →
/// VTK legacy) or, failing that, by magic bytes ("NRRD000", "# vtk DataFile").
/// A `.raw` file has no header to say its dims and type: it is refused with
/// a message pointing to [`raw::read`], which takes them as a [`raw::RawLayout`].
pub fn read_grid(path: &Path) -> Result<Grid> {
    match extension(path).as_deref() {
        Some("nrrd" | "nhdr") => return nrrd::read(path),
        Some("inr") => return inr::read(path),
        Some("vtk") => return vtk::read(path),
        Some("raw") => {
            return Err(Error::invalid(format!(
                "{}: a .raw file holds samples without dims or type, so it cannot be read \
                 on its own: describe it with a detached NRRD header (.nhdr with \
                 'data file: {}'), or read it with tessera::io::raw::read and a layout",
                path.display(),
                path.file_name()
                    .map_or(String::new(), |n| n.to_string_lossy().into_owned())
            )))
        }
        _ => {}
    }
    let mut magic = Vec::with_capacity(14);
    std::fs::File::open(path)
        .and_then(|f| f.take(14).read_to_end(&mut magic))
        .map_err(|e| Error::io_at(path, e))?;
    if magic.starts_with(b"NRRD000") {
        nrrd::read(path)
    } else if magic.starts_with(b"#INRIMAGE-4#") || magic.starts_with(&[0x1f, 0x8b]) {
        inr::read(path)
    } else if magic.starts_with(b"# vtk DataFile") {
        vtk::read(path)
    } else {
        Err(Error::parse(format!(
            "{}: unrecognised grid format (expected a .nrrd, .nhdr, .vtk or .inr file, \
             or one starting with \"NRRD000\", \"# vtk DataFile\" or \"#INRIMAGE-4#\")",
            path.display()
        )))
    }
}

/// What [`write_grid`] chooses where a format leaves it open.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GridWriteOptions {
    /// gzip-compress NRRD data.
    pub gzip: bool,
    /// Write VTK legacy files as ASCII instead of BINARY.
    pub ascii: bool,
}

/// Writes a grid, choosing the format by extension: `.nrrd` (attached) or
/// `.nhdr` (detached data beside it) NRRD, `.vtk` legacy structured points,
/// `.raw` samples only (little endian, no header). Errors: `InvalidArgument`
/// for another extension, `Io` when writing fails.
pub fn write_grid(g: &Grid, path: &Path, options: &GridWriteOptions) -> Result<()> {
    match extension(path).as_deref() {
        Some(e @ ("nrrd" | "nhdr")) => {
            let encoding = match options.gzip {
                true => nrrd::NrrdEncoding::Gzip,
                false => nrrd::NrrdEncoding::Raw,
            };
            let detached = e == "nhdr";
            nrrd::write(g, path, &nrrd::NrrdWriteOptions { encoding, detached })
        }
        Some("vtk") => vtk::write(g, path, !options.ascii),
        Some("raw") => raw::write(g, path, Endian::Little),
        _ => Err(Error::invalid(format!(
            "{}: unknown output format (use .nrrd, .nhdr, .vtk or .raw)",
            path.display()
        ))),
    }
}

/// Reads a tetrahedral mesh, choosing the format by extension: `.ele` or
/// `.node` → TetGen ([`tetgen::read_tetgen`], which also reads the other
/// files of the basename), `.vtk` → VTK legacy unstructured grid.
pub fn read_tetmesh(path: &Path) -> Result<TetData> {
    match is_vtk_mesh(path)? {
        true => vtk::ugrid::read_ugrid(path),
        false => tetgen::read_tetgen(path),
    }
}

/// Writes a tetrahedral mesh, choosing the format by extension: `.vtk` →
/// ASCII VTK legacy unstructured grid, `.ele` or `.node` → TetGen files of
/// that basename, numbered from 0.
pub fn write_tetmesh(path: &Path, data: &TetData) -> Result<()> {
    match is_vtk_mesh(path)? {
        true => vtk::ugrid::write_ugrid(path, data, false),
        false => tetgen::write_tetgen(path, data, false),
    }
}

/// Whether a mesh path names a VTK file rather than TetGen files.
fn is_vtk_mesh(path: &Path) -> Result<bool> {
    match extension(path).as_deref() {
        Some("vtk") => Ok(true),
        Some("ele" | "node") => Ok(false),
        _ => Err(Error::invalid(format!(
            "{}: unknown tetrahedral mesh format (expected .ele, .node or .vtk)",
            path.display()
        ))),
    }
}

/// `e` with its message prefixed by `path`, for an error found in what was
/// read from that file after the reader accepted it (a mesh that fails
/// validation, tags that name no element of the mesh): every error from
/// reading a file names the file. A message that already names it is kept.
pub fn naming(path: &Path, e: Error) -> Error {
    let file = path.display().to_string();
    match e.message.starts_with(&file) {
        true => e,
        false => Error::new(e.kind, format!("{file}: {}", e.message)),
    }
}

/// The extension of `path`, lower-cased.
fn extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

/// Creates `path` and fills it through a buffered writer; failures become
/// I/O errors naming `path`.
pub(crate) fn write_file(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    let file = std::fs::File::create(path).map_err(|e| Error::io_at(path, e))?;
    let mut w = BufWriter::new(file);
    fill(&mut w)
        .and_then(|()| w.flush())
        .map_err(|e| Error::io_at(path, e))
}

#[cfg(test)]
pub(crate) mod testutil {
    use std::fmt::Debug;
    use std::path::{Path, PathBuf};

    use crate::error::expect_error;
    use crate::surface::SurfaceMesh;
    use crate::{Error, ErrorKind, Result};

    /// Asserts that `read` fails on each file `(name in dir, kind, part of
    /// the message)`.
    #[track_caller]
    pub fn expect_read_errors<T: Debug>(
        dir: &Path,
        read: impl Fn(&Path) -> Result<T>,
        cases: &[(&str, ErrorKind, &str)],
    ) {
        for &(name, kind, part) in cases {
            expect_error(read(&dir.join(name)), kind, part);
        }
    }

    /// A fresh, empty scratch directory for one test.
    pub fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("tessera-io-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create scratch directory");
        dir
    }

    /// The bits of every position coordinate, for bit-for-bit comparisons.
    pub fn position_bits(m: &SurfaceMesh) -> Vec<u64> {
        m.positions()
            .iter()
            .flatten()
            .map(|x| x.to_bits())
            .collect()
    }

    /// Asserts that error case `i` is a parse error whose message starts
    /// with `prefix` (the file) and contains `expected`.
    #[track_caller]
    pub fn assert_parse_case(i: usize, e: &Error, prefix: &str, expected: &str) {
        assert_eq!(e.kind, ErrorKind::Parse, "case {i}: {}", e.message);
        assert!(e.message.starts_with(prefix), "case {i}: {}", e.message);
        assert!(
            e.message.contains(expected),
            "case {i}: {:?} should contain {expected:?}",
            e.message
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::expect_error;
    use crate::grid::ScalarType;
    use crate::ErrorKind;

    fn grid() -> Grid {
        Grid::with_type(
            [2, 2, 1],
            [1.0, 2.0, 3.0],
            [0.5, 0.25, 1.0],
            vec![0.0, 1.0, 2.0, 3.0],
            ScalarType::U8,
        )
        .unwrap()
    }

    #[test]
    fn native_endian_matches_target() {
        let little = 1u16.to_ne_bytes() == [1, 0];
        assert_eq!(Endian::native() == Endian::Little, little);
    }

    /// write_grid picks the format by extension (any case) and its options
    /// reach the writer; what it writes reads back equal.
    #[test]
    fn write_grid_chooses_the_format_by_extension() {
        let dir = testutil::scratch("write-grid");
        let g = grid();
        for (name, options) in [
            ("a.nrrd", GridWriteOptions::default()),
            ("b.NHDR", GridWriteOptions::default()),
            (
                "c.nrrd",
                GridWriteOptions {
                    gzip: true,
                    ascii: false,
                },
            ),
            ("d.vtk", GridWriteOptions::default()),
            (
                "e.vtk",
                GridWriteOptions {
                    gzip: false,
                    ascii: true,
                },
            ),
        ] {
            write_grid(&g, &dir.join(name), &options).unwrap();
            assert_eq!(read_grid(&dir.join(name)).unwrap(), g, "{name}");
        }
        let text = std::fs::read(dir.join("e.vtk")).unwrap();
        assert!(text.windows(5).any(|w| w == b"ASCII"));
        let gz = std::fs::read(dir.join("c.nrrd")).unwrap();
        assert!(gz.windows(14).any(|w| w == b"encoding: gzip"));
        write_grid(&g, &dir.join("f.raw"), &GridWriteOptions::default()).unwrap();
        assert_eq!(std::fs::metadata(dir.join("f.raw")).unwrap().len(), 4);
        let e = write_grid(&g, &dir.join("g.png"), &GridWriteOptions::default()).unwrap_err();
        assert_eq!(e.kind, ErrorKind::InvalidArgument);
        assert!(e.message.contains("g.png"), "{e}");
    }

    #[test]
    fn dispatches_by_extension_and_magic() {
        let dir = testutil::scratch("dispatch");
        let g = grid();
        nrrd::write(&g, &dir.join("a.nrrd"), &Default::default()).unwrap();
        vtk::write(&g, &dir.join("a.vtk"), true).unwrap();
        assert_eq!(read_grid(&dir.join("a.nrrd")).unwrap(), g);
        assert_eq!(read_grid(&dir.join("a.vtk")).unwrap(), g);
        std::fs::rename(dir.join("a.nrrd"), dir.join("a.dat")).unwrap();
        std::fs::rename(dir.join("a.vtk"), dir.join("b.dat")).unwrap();
        assert_eq!(read_grid(&dir.join("a.dat")).unwrap(), g);
        assert_eq!(read_grid(&dir.join("b.dat")).unwrap(), g);
        std::fs::write(dir.join("c.dat"), b"P5 2 2 255\n").unwrap();
        expect_error(
            read_grid(&dir.join("c.dat")),
            ErrorKind::Parse,
            "c.dat: unrecognised grid format",
        );
        raw::write(&g, &dir.join("d.raw"), Endian::Little).unwrap();
        let e = read_grid(&dir.join("d.raw")).unwrap_err();
        assert_eq!(e.kind, ErrorKind::InvalidArgument);
        assert!(
            e.message
                .contains("d.raw: a .raw file holds samples without dims or type")
                && e.message.contains("'data file: d.raw'"),
            "{}",
            e.message
        );
        expect_error(
            read_grid(&dir.join("missing.dat")),
            ErrorKind::Io,
            "missing.dat",
        );
    }
}
