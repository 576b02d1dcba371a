//! C functions for contour tiling: surfaces from a stack of planar
//! cross-sections, and stacks from one label of a label volume.

use crate::c_options;
use crate::enums::{orientation_from_c, TSR_TILE_ORIENTATION_CHECKED};
use crate::read_progress_options;

use super::contour::{give_stack, stack_ref, tsr_polygon_stack};
use super::grid::{grid_ref, tsr_grid};
use super::surface::{give_surface, tsr_surface};
use super::{arg_mut, guard, tsr_progress_fn, tsr_status, CProgress};
use tessera::contour::PolygonStack;
use tessera::tiling::{tile_with_progress, Sections};

c_options! {
    /// Options for `tsr_tile`. Fill with `tsr_tile_options_default()`.
    pub struct tsr_tile_options;
    /// The default tiling options: orientation checked, no progress callback.
    fn tsr_tile_options_default;
    {
        /// `TSR_TILE_ORIENTATION_*`; default `TSR_TILE_ORIENTATION_CHECKED`.
        orientation: u32 = TSR_TILE_ORIENTATION_CHECKED,
    }
    /// Called (when not NULL) with `progress_user` and the fraction of the
    /// slabs tiled, one call at a time; returning 0 cancels
    /// (`TSR_ERROR_CANCELLED`, nothing written). Default NULL.
    progress;
}

/// The contours of label `label` (an integer) of the label volume `grid`:
/// on every `every`-th slice normal to `axis` (slices 0, every, 2·every …),
/// marching squares at 0.5 of the label's indicator with a one-sample
/// background border around each slice, so every contour closes (also where
/// the label touches the volume's border). Contours run counter-clockwise
/// around the label, holes clockwise.
///
/// On success `*out` receives a stack to release with
/// `tsr_polygon_stack_free`. Errors: `TSR_ERROR_NULL_ARGUMENT`,
/// `TSR_ERROR_INVALID_ARGUMENT` (`axis` > 2, `every` 0, a non-integer
/// label, a label absent from the volume or from the chosen slices),
/// `TSR_ERROR_OUT_OF_MEMORY`. `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_polygon_stack_from_label(
    grid: *const tsr_grid,
    label: f64,
    axis: u32,
    every: usize,
    out: *mut *mut tsr_polygon_stack,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        let out = arg_mut(out, "out")?;
        give_stack(
            out,
            PolygonStack::from_label(g, label, axis as usize, every)?,
        );
        Ok(())
    })
}

/// The triangle surface through the closed contours of `stack` (contour
/// tiling; `options` may be NULL). The contours are checked first: closed,
/// simple, of nonzero area, not meeting others of their slice, slices in
/// increasing position; nested contours alternate outer boundaries and
/// holes. Contours of adjacent slices correspond when they bound the same
/// kind of region and their interiors overlap; each pair is joined by the
/// band of least area, and the regions of the first and last slices with
/// contours are capped flat. The surface is closed, oriented outward, every
/// contour edge is one of its edges and its triangles stay between adjacent
/// slices.
///
/// Built so far for one-to-one correspondence only: a contour with no
/// partner or with several in an adjacent slice (branching) is refused.
///
/// On success `*out` receives a surface to release with `tsr_surface_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (bad
/// contours, naming the slice and contour; fewer than two slices with
/// contours; correspondence that is not one to one; a bad
/// `options.struct_size` or orientation), `TSR_ERROR_CANCELLED`,
/// `TSR_ERROR_OUT_OF_MEMORY`. `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_tile(
    stack: *const tsr_polygon_stack,
    options: *const tsr_tile_options,
    out: *mut *mut tsr_surface,
) -> tsr_status {
    guard(|| {
        let s = stack_ref(stack)?;
        let (o, progress) = read_progress_options(options, "options")?;
        let orientation = orientation_from_c(o.orientation, "options.orientation is")?;
        let out = arg_mut(out, "out")?;
        let sections = Sections::new(s, orientation)?;
        let surface = CProgress::lend(progress.as_ref(), |p| tile_with_progress(&sections, p))?;
        give_surface(out, surface);
        Ok(())
    })
}
