//! C functions for curvilinear grids: creation, getters, point location and
//! sampling.

use super::grid::{locate_c, sample_functions};
use super::{arg_mut, arg_points, arg_slice, arg_slice_mut, guard, tsr_status};
use crate::arg_vec3;
use crate::handle::{free_function, Handle};
use crate::write_array;
use tessera::grid::CurvilinearGrid;
use tessera::memory::try_copy;
use tessera::Result;

/// Opaque handle to a curvilinear grid: the i, j, k topology of a regular
/// grid with an arbitrary position (double x, y, z) and a float sample at
/// every vertex, both stored x-fastest (`index = i + nx·(j + ny·k)`). Each
/// cell is the trilinear image of the unit cube (VTK's hexahedron: corner
/// (a, b, c) ∈ {0,1}³ is vertex (i + a, j + b, k + c)), and samples are
/// interpolated trilinearly in its parametric coordinates ξ. Create with
/// `tsr_curvilinear_grid_create`; release with `tsr_curvilinear_grid_free`.
/// Grids are immutable: any number of threads may use one grid concurrently.
#[allow(non_camel_case_types)]
pub struct tsr_curvilinear_grid(pub(crate) CurvilinearGrid);

fn grid_ref<'a>(grid: *const tsr_curvilinear_grid) -> Result<&'a CurvilinearGrid> {
    tsr_curvilinear_grid::borrow(grid, "grid").map(|g| &g.0)
}

/// Creates a curvilinear grid by copying `count` vertex positions and
/// samples, x-fastest; `count` must equal dims[0]·dims[1]·dims[2].
///
/// - `dims`: 3 vertex counts, each ≥ 2 (a grid has volume on every axis).
/// - `points`: 3·count finite doubles, x y z interleaved, world units.
/// - `values`: count finite floats.
///
/// Every cell must be valid: its Jacobian determinant, checked at its 8
/// corners and its centre, nonzero and of one sign for the whole grid (a grid
/// with all cells negatively oriented, i.e. left-handed i, j, k, is accepted).
/// Creation validates the cells and builds the location index in parallel on
/// Tessera's pool; the result does not depend on the thread count.
///
/// On success `*out` receives a new grid to release with
/// `tsr_curvilinear_grid_free`. Errors: `TSR_ERROR_NULL_ARGUMENT`,
/// `TSR_ERROR_INVALID_ARGUMENT` (dims below 2, more than 2³² − 1 vertices,
/// wrong count, non-finite positions or samples — the message names the first
/// bad index), `TSR_ERROR_DEGENERATE` (a folded, flat or inverted cell; the
/// message names its (i, j, k)), `TSR_ERROR_OUT_OF_MEMORY`. `*out` is
/// untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_curvilinear_grid_create(
    dims: *const usize,
    points: *const f64,
    values: *const f32,
    count: usize,
    out: *mut *mut tsr_curvilinear_grid,
) -> tsr_status {
    guard(|| {
        let dims = arg_vec3(dims, "dims")?;
        let points = try_copy(arg_points(points, count, "points")?, "points")?;
        let values = try_copy(arg_slice(values, count, "values")?, "values")?;
        let out = arg_mut(out, "out")?;
        let grid = CurvilinearGrid::new(dims, points, values)?;
        *out = Handle::into_raw(tsr_curvilinear_grid(grid));
        Ok(())
    })
}

free_function! {
    /// Releases a curvilinear grid. NULL is accepted and ignored.
    fn tsr_curvilinear_grid_free(grid: tsr_curvilinear_grid)
}

/// Writes the vertex counts (nx, ny, nz) to `dims` (3 size_t).
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`.
#[no_mangle]
pub unsafe extern "C" fn tsr_curvilinear_grid_dims(
    grid: *const tsr_curvilinear_grid,
    dims: *mut usize,
) -> tsr_status {
    guard(|| write_array(dims, grid_ref(grid)?.dims(), "dims"))
}

/// Writes the axis-aligned bounding box of the vertices: `lower` and `upper`
/// (3 doubles each, world units).
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`.
#[no_mangle]
pub unsafe extern "C" fn tsr_curvilinear_grid_bounds(
    grid: *const tsr_curvilinear_grid,
    lower: *mut f64,
    upper: *mut f64,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        let lower = arg_slice_mut(lower, 3, "lower")?;
        let upper = arg_slice_mut(upper, 3, "upper")?;
        let [lo, hi] = g.bounds();
        lower.copy_from_slice(&lo);
        upper.copy_from_slice(&hi);
        Ok(())
    })
}

/// Locates `point` (3 doubles, world units): `cell` (3 size_t) receives the
/// (i, j, k) of the cell containing it and `xi` (3 doubles) its parametric
/// position there, in [0, 1]³, such that the cell's trilinear map gives back
/// the point to about 1e-12 of the cell's size. A point lies in a cell when
/// Newton's inversion of the cell's map (from the centre, with a subdivision
/// search where that fails) finds ξ within [−1e-9, 1 + 1e-9]³; on a face shared
/// by several cells the lowest linear cell index i + (nx−1)·(j + (ny−1)·k)
/// wins. `*inside` receives 1 when the point lies in the grid; otherwise 0,
/// and `cell`/`xi` are left untouched.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (non-finite point).
#[no_mangle]
pub unsafe extern "C" fn tsr_curvilinear_grid_locate(
    grid: *const tsr_curvilinear_grid,
    point: *const f64,
    cell: *mut usize,
    xi: *mut f64,
    inside: *mut u8,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        locate_c(point, cell, (xi, "xi"), inside, |p| g.locate(p))
    })
}

/// Like `tsr_curvilinear_grid_locate`, starting from the cell `hint` (3
/// size_t, e.g. the previous answer along a streamline; clamped to the grid):
/// walks from cell to cell towards the point and falls back to the full search
/// when the walk leaves the grid or has not arrived after 16 cells. On a face
/// shared by several cells it may return another of them than
/// `tsr_curvilinear_grid_locate`; the sampled values agree.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (non-finite point).
#[no_mangle]
pub unsafe extern "C" fn tsr_curvilinear_grid_locate_from(
    grid: *const tsr_curvilinear_grid,
    hint: *const usize,
    point: *const f64,
    cell: *mut usize,
    xi: *mut f64,
    inside: *mut u8,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        let h = arg_slice(hint, 3, "hint")?;
        let hint = [h[0], h[1], h[2]];
        locate_c(point, cell, (xi, "xi"), inside, |p| g.locate_from(hint, p))
    })
}

sample_functions! {
    tsr_curvilinear_grid,
    /// Samples the grid at one `point` (3 doubles, world units). `*value`
    /// receives the value; `gradient` (3 floats, value per world unit, ∇f = J⁻ᵀ∇_ξf
    /// of the trilinear interpolant in the located cell) and `*inside` (1 inside
    /// the grid, else 0) are written when not NULL. `options` may be NULL for the
    /// defaults; its reconstruction must be `TSR_RECON_LINEAR` (trilinear in ξ) or
    /// `TSR_RECON_NEAREST` (the cell corner nearest in ξ, ties up; gradient 0).
    /// Outside the grid: `TSR_OUTSIDE_CLAMP` samples the nearest point of the
    /// grid's boundary surface (the bilinear faces of its boundary cells) and keeps
    /// only the gradient's components along the boundary there (tangential on a
    /// face, along the edge on an edge, none at a corner); `TSR_OUTSIDE_CONSTANT`
    /// and `TSR_OUTSIDE_REPORT` behave as for regular grids.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (non-finite
    /// point, bad options or another reconstruction).
    tsr_curvilinear_grid_sample,
    /// Samples the grid at `n` points (`points`: 3n doubles, x y z interleaved),
    /// as `tsr_curvilinear_grid_sample` does, in parallel on Tessera's pool; the
    /// result does not depend on the thread count. Caller-allocated outputs:
    /// `values` (n floats, required), `gradients` (3n floats, or NULL), `inside`
    /// (n bytes, 1 inside / 0 outside, or NULL); `*n_outside` (or NULL) receives
    /// the number of points outside the grid. `options` may be NULL for the
    /// defaults. Safe to call concurrently on the same grid.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (a
    /// non-finite coordinate — the message names the first such point — bad
    /// options or another reconstruction). Nothing is written on error.
    tsr_curvilinear_grid_sample_batch,
}

#[cfg(test)]
mod tests {
    use super::super::tsr_status::*;
    use super::*;
    use crate::grid::{tsr_sample_options, tsr_sample_options_default};

    /// `tsr_curvilinear_grid_create` of `dims` over `pts` with one value each.
    fn create(
        dims: [usize; 3],
        pts: &[f64],
        vals: &[f32],
    ) -> (tsr_status, *mut tsr_curvilinear_grid) {
        let mut g = std::ptr::null_mut();
        let (d, p, v) = (dims.as_ptr(), pts.as_ptr(), vals.as_ptr());
        let s = unsafe { tsr_curvilinear_grid_create(d, p, v, vals.len(), &mut g) };
        (s, g)
    }

    /// `tsr_curvilinear_grid_sample_batch` of `n` points into `values`, no
    /// optional outputs.
    fn sample_batch(
        g: *const tsr_curvilinear_grid,
        options: *const tsr_sample_options,
        pts: &[f64],
        values: *mut f32,
    ) -> tsr_status {
        let none = std::ptr::null_mut();
        unsafe {
            tsr_curvilinear_grid_sample_batch(
                g,
                options,
                pts.as_ptr(),
                pts.len() / 3,
                values,
                none,
                none.cast(),
                none.cast(),
            )
        }
    }

    fn unit_cube_grid() -> *mut tsr_curvilinear_grid {
        let pts: Vec<f64> = (0..8)
            .flat_map(|n: usize| [n & 1, (n >> 1) & 1, n >> 2].map(|c| c as f64))
            .collect();
        let vals: Vec<f32> = (0..8).map(|n| n as f32).collect();
        let (s, g) = create([2, 2, 2], &pts, &vals);
        assert_eq!(s, TSR_OK);
        g
    }

    #[test]
    fn create_locate_sample_free() {
        let g = unit_cube_grid();
        let (mut cell, mut xi, mut inside) = ([9usize; 3], [9.0; 3], 9u8);
        let s = unsafe {
            tsr_curvilinear_grid_locate(
                g,
                [0.25, 0.5, 1.0].as_ptr(),
                cell.as_mut_ptr(),
                xi.as_mut_ptr(),
                &mut inside,
            )
        };
        assert_eq!((s, cell, xi, inside), (TSR_OK, [0; 3], [0.25, 0.5, 1.0], 1));
        let s = unsafe {
            tsr_curvilinear_grid_locate_from(
                g,
                [5, 5, 5].as_ptr(),
                [3.0, 0.5, 0.5].as_ptr(),
                cell.as_mut_ptr(),
                xi.as_mut_ptr(),
                &mut inside,
            )
        };
        assert_eq!((s, inside), (TSR_OK, 0));
        // Value at ξ: 1·ξ0 + 2·ξ1 + 4·ξ2 (the corner index bits).
        let (mut v, mut grad) = (0.0f32, [0.0f32; 3]);
        let s = unsafe {
            tsr_curvilinear_grid_sample(
                g,
                std::ptr::null(),
                [0.25, 0.5, 0.75].as_ptr(),
                &mut v,
                grad.as_mut_ptr(),
                std::ptr::null_mut(),
            )
        };
        assert_eq!((s, v, grad), (TSR_OK, 4.25, [1.0, 2.0, 4.0]));
        let (mut dims, mut lo, mut hi) = ([0usize; 3], [9.0; 3], [9.0; 3]);
        unsafe {
            assert_eq!(tsr_curvilinear_grid_dims(g, dims.as_mut_ptr()), TSR_OK);
            assert_eq!(
                tsr_curvilinear_grid_bounds(g, lo.as_mut_ptr(), hi.as_mut_ptr()),
                TSR_OK
            );
            tsr_curvilinear_grid_free(g);
            tsr_curvilinear_grid_free(std::ptr::null_mut());
        }
        assert_eq!((dims, lo, hi), ([2; 3], [0.0; 3], [1.0; 3]));
    }

    #[test]
    fn errors_leave_outputs_untouched() {
        let g = unit_cube_grid();
        let pts = [0.0f64; 24];
        let vals = [0.0f32; 8];
        let (s, out) = create([2, 2, 2], &pts, &vals);
        assert_eq!((s, out.is_null()), (TSR_ERROR_DEGENERATE, true));
        let (s, out) = create([2, 2, 1], &pts, &vals[..4]);
        assert_eq!((s, out.is_null()), (TSR_ERROR_INVALID_ARGUMENT, true));
        let mut opts = tsr_sample_options_default();
        opts.reconstruction = 77;
        let mut vals = [5.0f32; 2];
        let pts = [0.5f64; 6];
        let s = sample_batch(g, &opts, &pts, vals.as_mut_ptr());
        assert_eq!((s, vals), (TSR_ERROR_INVALID_ARGUMENT, [5.0; 2]));
        let s = sample_batch(g, std::ptr::null(), &pts, std::ptr::null_mut());
        assert_eq!(s, TSR_ERROR_NULL_ARGUMENT);
        unsafe { tsr_curvilinear_grid_free(g) };
    }
}
