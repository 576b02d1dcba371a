//! C functions for slice contours: marching squares on grid slices and the
//! polygon stack that holds them.

use crate::args::write_optional;
use crate::c_options;
use crate::handle::{free_function, Handle};
use crate::handle::{load_function, save_function};
use crate::read_progress_options;
use crate::write_out;

use super::grid::{grid_ref, tsr_grid};
use super::{
    arg_mut, arg_offsets, arg_opt_mut, arg_slice, guard, offsets_grow, tsr_progress_fn, tsr_status,
    CProgress,
};
use tessera::contour::{PolygonStack, Polyline, StackSlice};
use tessera::{Error, Result};

/// Opaque handle to a polygon stack: contours on parallel slices normal to
/// one axis (0, 1, 2 = x, y, z). Each slice has a position along the axis
/// (world units) and polylines of (u, v) points (world units) in the
/// right-handed in-plane frame: axis z → (x, y), axis x → (y, z), axis y →
/// (z, x). Contours run counter-clockwise around the region where the
/// values are above (>) the iso-value (holes clockwise); a closed contour
/// lists each point once, an open one starts and ends on the slice boundary.
/// Created by `tsr_slice_contours`, `tsr_grid_slices`,
/// `tsr_polygon_stack_from_label`, `tsr_polygon_stack_create` or
/// `tsr_polygon_stack_load`; released with `tsr_polygon_stack_free`.
/// Stacks are immutable: any number of threads may read one concurrently.
#[allow(non_camel_case_types)]
pub struct tsr_polygon_stack(pub(crate) PolygonStack);

pub(crate) fn stack_ref<'a>(stack: *const tsr_polygon_stack) -> Result<&'a PolygonStack> {
    tsr_polygon_stack::borrow(stack, "stack").map(|s| &s.0)
}

pub(crate) fn give_stack(out: &mut *mut tsr_polygon_stack, stack: PolygonStack) {
    *out = Handle::into_raw(tsr_polygon_stack(stack));
}

fn slice_at(stack: &PolygonStack, slice: usize) -> Result<&StackSlice> {
    stack.slices().get(slice).ok_or_else(|| {
        Error::invalid(format!(
            "slice {slice} is out of range: the stack has {} slices",
            stack.slices().len()
        ))
    })
}

fn contour_at(stack: &PolygonStack, slice: usize, contour: usize) -> Result<&Polyline> {
    let s = slice_at(stack, slice)?;
    s.contours.get(contour).ok_or_else(|| {
        Error::invalid(format!(
            "contour {contour} is out of range: slice {slice} has {} contours",
            s.contours.len()
        ))
    })
}

/// Contours grid slice `index` normal to `axis` (0 = x, 1 = y, 2 = z) at
/// `iso` by marching squares: one vertex per crossed grid edge (linear
/// interpolation), ambiguous squares resolved by the asymptotic decider (the
/// same choice as Tessera's marching cubes), open polylines first (by the
/// grid edge of their first point), then closed ones (each starting at, and
/// ordered by, its lowest grid edge). An iso-value outside the grid's range,
/// or a slice with fewer than 2 samples along u or v, gives a slice with no
/// contours.
///
/// On success `*out` receives a stack of one slice, to release with
/// `tsr_polygon_stack_free`. Errors: `TSR_ERROR_NULL_ARGUMENT`,
/// `TSR_ERROR_INVALID_ARGUMENT` (`axis` > 2, `index` ≥ the grid's sample
/// count along `axis`, non-finite `iso`). `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_slice_contours(
    grid: *const tsr_grid,
    axis: u32,
    index: usize,
    iso: f64,
    out: *mut *mut tsr_polygon_stack,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        let out = arg_mut(out, "out")?;
        let stack = PolygonStack::from_slice(g, axis as usize, index, iso)?;
        give_stack(out, stack);
        Ok(())
    })
}

/// Contours every slice of `grid` normal to `axis` at `iso`, as
/// `tsr_slice_contours` does one, in parallel on Tessera's pool; slice i of
/// the stack is grid slice i (slices the level set misses have no
/// contours). The result is the same whatever the thread count.
///
/// On success `*out` receives a stack to release with
/// `tsr_polygon_stack_free`. Errors: `TSR_ERROR_NULL_ARGUMENT`,
/// `TSR_ERROR_INVALID_ARGUMENT` (`axis` > 2, non-finite `iso`),
/// `TSR_ERROR_OUT_OF_MEMORY`. `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_slices(
    grid: *const tsr_grid,
    axis: u32,
    iso: f64,
    out: *mut *mut tsr_polygon_stack,
) -> tsr_status {
    tsr_grid_slices_ex(grid, axis, iso, std::ptr::null(), out)
}

c_options! {
    /// Options for `tsr_grid_slices_ex`. Fill with `tsr_slice_options_default()`.
    pub struct tsr_slice_options;
    /// The default slice options: no progress callback.
    fn tsr_slice_options_default;
    {}
    /// Called (when not NULL) with `progress_user` and the fraction of the
    /// slices contoured, from any thread, one call at a time; returning 0
    /// cancels (`TSR_ERROR_CANCELLED`, nothing written). Default NULL.
    progress;
}

/// `tsr_grid_slices` with options (may be NULL: the defaults): a progress
/// callback, one unit per slice, that may cancel.
///
/// Errors: as `tsr_grid_slices`, and `TSR_ERROR_INVALID_ARGUMENT` for a bad
/// `options.struct_size`, `TSR_ERROR_CANCELLED`. `*out` is untouched on
/// error.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_slices_ex(
    grid: *const tsr_grid,
    axis: u32,
    iso: f64,
    options: *const tsr_slice_options,
    out: *mut *mut tsr_polygon_stack,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        let (_, progress) = read_progress_options(options, "options")?;
        let out = arg_mut(out, "out")?;
        let stack = CProgress::lend(progress.as_ref(), |p| {
            PolygonStack::from_grid_with_progress(g, axis as usize, iso, p)
        })?;
        give_stack(out, stack);
        Ok(())
    })
}

/// Creates a stack of `n_slices` slices normal to `axis` (0 = x, 1 = y,
/// 2 = z) from arrays, copied: slice `s` lies at `positions[s]` (world
/// units) and holds contours `slice_offsets[s]` to `slice_offsets[s + 1]`
/// (`slice_offsets`: n_slices + 1 entries from 0, non-decreasing; NULL
/// when `n_slices` is 0); contour `c` has points `point_offsets[c]` to
/// `point_offsets[c + 1]` (`point_offsets`: n_contours + 1 entries from 0,
/// non-decreasing, where n_contours = `slice_offsets[n_slices]`) of
/// `points` (2 doubles per point, u v interleaved in the slice's frame:
/// axis z → (x, y), axis x → (y, z), axis y → (z, x)). Contour `c` is
/// closed when `closed` is NULL or `closed[c]` is nonzero (list each point
/// once), else an open polyline. Orientation is not checked here (see
/// `tsr_tile`).
///
/// On success `*out` receives a stack to release with
/// `tsr_polygon_stack_free`. Errors: `TSR_ERROR_NULL_ARGUMENT`,
/// `TSR_ERROR_INVALID_ARGUMENT` (`axis` > 2, offsets that do not start at 0
/// or decrease, a non-finite position or point, a closed contour of fewer
/// than 3 points or an open one of fewer than 2; the message names the slice
/// and contour), `TSR_ERROR_OUT_OF_MEMORY`. `*out` is untouched on error.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn tsr_polygon_stack_create(
    axis: u32,
    n_slices: usize,
    positions: *const f64,
    slice_offsets: *const usize,
    point_offsets: *const usize,
    closed: *const u32,
    points: *const f64,
    out: *mut *mut tsr_polygon_stack,
) -> tsr_status {
    guard(|| {
        let out = arg_mut(out, "out")?;
        let positions = arg_slice(positions, n_slices, "positions")?;
        let slice_offsets = arg_offsets(slice_offsets, n_slices, "slice_offsets")?;
        offsets_grow(slice_offsets, "slice_offsets")?;
        let n_contours = slice_offsets[n_slices];
        let point_offsets = arg_offsets(point_offsets, n_contours, "point_offsets")?;
        offsets_grow(point_offsets, "point_offsets")?;
        let n_points = point_offsets[n_contours];
        let closed = if closed.is_null() {
            None
        } else {
            Some(arg_slice(closed, n_contours, "closed")?)
        };
        let points = arg_slice(points.cast::<[f64; 2]>(), n_points, "points")?;
        let mut slices = tessera::memory::buffer(n_slices, "stack slices")?;
        for (s, w) in slice_offsets.windows(2).enumerate() {
            let mut contours = tessera::memory::buffer(w[1] - w[0], "slice contours")?;
            for c in w[0]..w[1] {
                let (a, b) = (point_offsets[c], point_offsets[c + 1]);
                contours.push(Polyline {
                    closed: closed.is_none_or(|k| k[c] != 0),
                    points: tessera::memory::try_copy(&points[a..b], "contour points")?,
                });
            }
            slices.push(StackSlice {
                position: positions[s],
                contours,
            });
        }
        give_stack(out, PolygonStack::new(axis as usize, slices)?);
        Ok(())
    })
}

free_function! {
    /// Releases a polygon stack. NULL is accepted and ignored.
    fn tsr_polygon_stack_free(stack: tsr_polygon_stack)
}

/// Writes the axis the slices are normal to (0 = x, 1 = y, 2 = z) to `*axis`.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`.
#[no_mangle]
pub unsafe extern "C" fn tsr_polygon_stack_axis(
    stack: *const tsr_polygon_stack,
    axis: *mut u32,
) -> tsr_status {
    guard(|| write_out(axis, stack_ref(stack)?.axis() as u32, "axis"))
}

/// Writes the totals of the stack: slices, closed contours, open contours
/// and points; any out-pointer may be NULL.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT` (stack).
#[no_mangle]
pub unsafe extern "C" fn tsr_polygon_stack_counts(
    stack: *const tsr_polygon_stack,
    n_slices: *mut usize,
    n_closed: *mut usize,
    n_open: *mut usize,
    n_points: *mut usize,
) -> tsr_status {
    guard(|| {
        let c = stack_ref(stack)?.counts();
        let outs = [
            (arg_opt_mut(n_slices, "n_slices")?, c.slices),
            (arg_opt_mut(n_closed, "n_closed")?, c.closed),
            (arg_opt_mut(n_open, "n_open")?, c.open),
            (arg_opt_mut(n_points, "n_points")?, c.points),
        ];
        for (out, v) in outs {
            if let Some(o) = out {
                *o = v;
            }
        }
        Ok(())
    })
}

/// Slice `slice` of the stack: `*position` (may be NULL) receives its
/// position along the axis (world units), `*n_contours` (may be NULL) its
/// number of contours.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT` (stack), `TSR_ERROR_INVALID_ARGUMENT`
/// (`slice` out of range; nothing is written).
#[no_mangle]
pub unsafe extern "C" fn tsr_polygon_stack_slice(
    stack: *const tsr_polygon_stack,
    slice: usize,
    position: *mut f64,
    n_contours: *mut usize,
) -> tsr_status {
    guard(|| {
        let s = slice_at(stack_ref(stack)?, slice)?;
        write_optional!(position = s.position, n_contours = s.contours.len());
        Ok(())
    })
}

/// Contour `contour` of slice `slice`: `*closed` (may be NULL) receives 1
/// for a closed loop (the last point connects to the first) and 0 for an
/// open polyline, `*n_points` (may be NULL) its point count and `*points`
/// (may be NULL) its points, 2·n_points doubles u v interleaved, owned by
/// the stack and valid until it is freed.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT` (stack), `TSR_ERROR_INVALID_ARGUMENT`
/// (`slice` or `contour` out of range; nothing is written).
#[no_mangle]
pub unsafe extern "C" fn tsr_polygon_stack_contour(
    stack: *const tsr_polygon_stack,
    slice: usize,
    contour: usize,
    closed: *mut u32,
    n_points: *mut usize,
    points: *mut *const f64,
) -> tsr_status {
    guard(|| {
        let c = contour_at(stack_ref(stack)?, slice, contour)?;
        write_optional!(
            closed = u32::from(c.closed),
            n_points = c.points.len(),
            points = c.points.as_ptr().cast()
        );
        Ok(())
    })
}

load_function! {
    /// Reads a polygon stack from the text format `tessera-polygon-stack 1`
    /// (see README: header line, `axis x|y|z`, `slices <n>`, then per slice
    /// `slice <position> <n_contours>`, per contour `contour closed|open
    /// <n_points>` and one `u v` line per point). `path` is UTF-8,
    /// NUL-terminated.
    ///
    /// On success `*out` receives a stack to release with
    /// `tsr_polygon_stack_free`. Errors: `TSR_ERROR_NULL_ARGUMENT`,
    /// `TSR_ERROR_INVALID_ARGUMENT` (path not UTF-8 or empty), `TSR_ERROR_IO`
    /// (the file cannot be read), `TSR_ERROR_PARSE` (malformed; the message
    /// names the file and line). `*out` is untouched on error.
    fn tsr_polygon_stack_load() -> tsr_polygon_stack = tessera::io::polygon_stack::read, give_stack;
}

save_function! {
    /// Writes the stack to `path` (UTF-8, NUL-terminated) in the text format
    /// read by `tsr_polygon_stack_load`, numbers in the shortest form that reads
    /// back to the same double (the round trip is exact).
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (path),
    /// `TSR_ERROR_IO`.
    fn tsr_polygon_stack_save(stack: tsr_polygon_stack = stack_ref) =
        |s: &PolygonStack, path| tessera::io::polygon_stack::write(path, s);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tsr_status::*;

    #[test]
    fn handles_and_errors() {
        let mut g = std::ptr::null_mut();
        unsafe {
            assert_eq!(
                crate::grid::tsr_grid_create_marschner_lobb(21, &mut g),
                TSR_OK
            );
            let sentinel = 0x10 as *mut tsr_polygon_stack;
            let mut out = sentinel;
            assert_eq!(
                tsr_slice_contours(g, 3, 0, 0.5, &mut out),
                TSR_ERROR_INVALID_ARGUMENT
            );
            assert_eq!(
                tsr_slice_contours(g, 2, 21, 0.5, &mut out),
                TSR_ERROR_INVALID_ARGUMENT
            );
            assert_eq!(
                tsr_grid_slices(g, 2, f64::NAN, &mut out),
                TSR_ERROR_INVALID_ARGUMENT
            );
            assert_eq!(
                tsr_grid_slices(std::ptr::null(), 2, 0.5, &mut out),
                TSR_ERROR_NULL_ARGUMENT
            );
            assert_eq!(out, sentinel);
            assert_eq!(tsr_grid_slices(g, 2, 0.5, &mut out), TSR_OK);
            let (mut ns, mut nc, mut no, mut np) = (0, 0, 0, 0);
            assert_eq!(
                tsr_polygon_stack_counts(out, &mut ns, &mut nc, &mut no, &mut np),
                TSR_OK
            );
            assert_eq!(ns, 21);
            assert!(nc + no > 0 && np > 0);
            let mut pos = 7.0;
            assert_eq!(
                tsr_polygon_stack_slice(out, 21, &mut pos, std::ptr::null_mut()),
                TSR_ERROR_INVALID_ARGUMENT
            );
            assert_eq!(pos, 7.0);
            assert_eq!(
                tsr_polygon_stack_slice(out, 20, &mut pos, std::ptr::null_mut()),
                TSR_OK
            );
            assert_eq!(pos, 1.0);
            tsr_polygon_stack_free(out);
            tsr_polygon_stack_free(std::ptr::null_mut());
            crate::grid::tsr_grid_free(g);
        }
    }
}
