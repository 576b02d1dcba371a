//! C functions to load and save grids (NRRD, raw, VTK legacy) and write PNG images.

use crate::c_options;
use crate::enums::{
    encoding_from_c, endian_from_c, scalar_type_from_c, tsr_endian, tsr_nrrd_encoding,
    tsr_scalar_type, TSR_ENDIAN_LITTLE, TSR_NRRD_RAW, TSR_SCALAR_F32,
};
use crate::handle::{load_function, save_function};
use std::ffi::c_char;

use super::grid::{give_grid, grid_ref, tsr_grid};
use super::{arg_mut, arg_path, arg_slice, guard, read_options, tsr_status};
use std::path::Path;
use tessera::grid::Grid;
use tessera::io::nrrd::NrrdWriteOptions;
use tessera::io::raw::RawLayout;
use tessera::io::{self};
use tessera::{Error, Result};

c_options! {
    /// Options for `tsr_grid_save_nrrd`. Fill with `tsr_nrrd_write_options_default()`.
    pub struct tsr_nrrd_write_options;
    /// Default NRRD options: raw encoding, attached header.
    fn tsr_nrrd_write_options_default;
    {
        /// `TSR_NRRD_*`; default `TSR_NRRD_RAW`.
        encoding: tsr_nrrd_encoding = TSR_NRRD_RAW,
        /// Nonzero: write a detached header at `path` and the samples beside it
        /// (same stem, extension .raw, .raw.gz or .txt); default 0 (attached).
        detached: u32 = 0,
    }
}

c_options! {
    /// Layout of a headerless raw volume for `tsr_grid_load_raw`. Fill with
    /// `tsr_raw_layout_default()`, then set at least `dims` and `scalar_type`.
    pub struct tsr_raw_layout;
    /// Default raw layout: float, little endian, no header, origin 0, spacing 1, dims 0.
    fn tsr_raw_layout_default;
    {
        /// `TSR_SCALAR_*`; default `TSR_SCALAR_F32`.
        scalar_type: tsr_scalar_type = TSR_SCALAR_F32,
        /// Samples per axis; default 0 (must be set).
        dims: [usize; 3] = [0; 3],
        /// Position of sample (0,0,0); default 0.
        origin: [f64; 3] = [0.0; 3],
        /// Sample spacing; default 1.
        spacing: [f64; 3] = [1.0; 3],
        /// `TSR_ENDIAN_*`; default `TSR_ENDIAN_LITTLE`.
        endian: tsr_endian = TSR_ENDIAN_LITTLE,
        /// Bytes to skip at the start of the file; default 0.
        header_bytes: u64 = 0,
    }
}

load_function! {
    /// Loads a grid from `path` (UTF-8): NRRD (.nrrd attached, .nhdr detached;
    /// raw, gzip or ascii encoding) or VTK legacy STRUCTURED_POINTS (.vtk, ASCII
    /// or BINARY), chosen by extension, else by the file's magic bytes.
    /// On success `*out` receives a new grid to release with `tsr_grid_free`.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_IO` (missing or unreadable
    /// file), `TSR_ERROR_PARSE` (malformed file; the message names the line or
    /// field), `TSR_ERROR_OUT_OF_MEMORY`. `*out` is untouched on error.
    fn tsr_grid_load() -> tsr_grid = io::read_grid, give_grid;
}

/// Loads a headerless raw volume described by `layout`. The file must hold
/// exactly `header_bytes` + dims[0]·dims[1]·dims[2]·sizeof(sample) bytes.
///
/// Errors: as `tsr_grid_load`, plus `TSR_ERROR_INVALID_ARGUMENT` for a bad layout.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_load_raw(
    path: *const c_char,
    layout: *const tsr_raw_layout,
    out: *mut *mut tsr_grid,
) -> tsr_status {
    guard(|| {
        let path = arg_path(path, "path")?;
        if layout.is_null() {
            return Err(crate::null_error("layout"));
        }
        let l = read_options(layout, "layout")?;
        let out = arg_mut(out, "out")?;
        let layout = RawLayout {
            dims: l.dims,
            origin: l.origin,
            spacing: l.spacing,
            scalar_type: scalar_type_from_c(l.scalar_type, "unknown scalar type")?,
            endian: endian_from_c(l.endian, "unknown endianness")?,
            header_bytes: l.header_bytes,
        };
        let grid = io::raw::read(path, &layout).map_err(|mut e| {
            if e.kind == tessera::ErrorKind::InvalidArgument {
                e.message = format!("layout: {}", e.message);
            }
            e
        })?;
        give_grid(out, grid);
        Ok(())
    })
}

/// The NRRD writer of `tsr_grid_save_nrrd`: its options struct read and
/// checked.
fn save_nrrd(g: &Grid, path: &Path, options: *const tsr_nrrd_write_options) -> Result<()> {
    let o = read_options(options, "options")?;
    let encoding = encoding_from_c(o.encoding, "unknown NRRD encoding")?;
    let options = NrrdWriteOptions {
        encoding,
        detached: o.detached != 0,
    };
    io::nrrd::write(g, path, &options)
}

save_function! {
    /// Saves a grid as NRRD at `path`, in the grid's scalar type, little endian.
    /// `options` may be NULL (raw, attached).
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT`, `TSR_ERROR_IO`.
    fn tsr_grid_save_nrrd(grid: tsr_grid = grid_ref, options: *const tsr_nrrd_write_options)
        = save_nrrd;
}

save_function! {
    /// Saves a grid as VTK legacy STRUCTURED_POINTS (version 3.0) at `path`:
    /// BINARY (big endian, as the format requires) when `binary` is nonzero, else ASCII.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_IO`.
    fn tsr_grid_save_vtk(grid: tsr_grid = grid_ref, binary: u32)
        = |g: &Grid, path: &Path, binary: u32| io::vtk::write(g, path, binary != 0);
}

save_function! {
    /// Saves the samples alone (no header), in the grid's scalar type and the given byte order.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT`, `TSR_ERROR_IO`.
    fn tsr_grid_save_raw(grid: tsr_grid = grid_ref, endian: tsr_endian)
        = |g: &Grid, path: &Path, endian: tsr_endian| {
            io::raw::write(g, path, endian_from_c(endian, "unknown endianness")?)
        };
}

/// Writes a `width`×`height` float image (`pixels`, row-major, row 0 on top)
/// as an 8-bit grayscale PNG, mapping [lo, hi] linearly onto 0..255 with clamping.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (zero size,
/// overflowing size, lo ≥ hi or non-finite), `TSR_ERROR_IO`.
#[no_mangle]
pub unsafe extern "C" fn tsr_image_write_png_gray(
    path: *const c_char,
    width: usize,
    height: usize,
    pixels: *const f32,
    lo: f32,
    hi: f32,
) -> tsr_status {
    guard(|| {
        let path = arg_path(path, "path")?;
        let count = width
            .checked_mul(height)
            .ok_or_else(|| Error::invalid(format!("image {width}x{height} overflows")))?;
        let pixels = arg_slice(pixels, count, "pixels")?;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(Error::invalid(format!(
                "PNG window [{}, {}] must be finite with lo < hi",
                tessera::error::Num(lo),
                tessera::error::Num(hi)
            )));
        }
        io::png::write_gray(path, width, height, pixels, lo, hi)
    })
}
