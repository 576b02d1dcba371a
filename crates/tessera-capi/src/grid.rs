//! C functions for regular grids: creation, getters, point location and
//! sampling, and the Marschner–Lobb signal.

use crate::arg_lattice;
use crate::c_options;
use crate::enums::{
    reconstruction_from_c, scalar_type_from_c, tsr_outside, tsr_reconstruction, tsr_scalar_type,
    TSR_OUTSIDE_CLAMP, TSR_OUTSIDE_CONSTANT, TSR_OUTSIDE_REPORT, TSR_RECON_LINEAR, TSR_SCALAR_F32,
    TSR_SCALAR_I16, TSR_SCALAR_U16, TSR_SCALAR_U8,
};
use crate::handle::{free_function, Handle};
use crate::tsr_progress_fn;
use crate::{write_array, write_out};
use std::ffi::c_void;
use std::sync::Arc;

use super::{
    arg_mut, arg_opt_slice_mut, arg_slice, arg_slice_mut, arg_vec3, guard, read_options, tsr_status,
};
use tessera::grid::{
    finite_point, CellLocation, Grid, MarschnerLobb, Outside, SampleOptions, ScalarType, Scalars,
};
use tessera::{Error, Result};

/// Opaque handle to a regular grid: samples at `origin + (i, j, k)·spacing`,
/// stored x-fastest, held as float. Create with `tsr_grid_create`,
/// `tsr_grid_create_marschner_lobb` or `tsr_grid_load*`; release with
/// `tsr_grid_free`. Grids are immutable: any number of threads may use one
/// grid concurrently.
#[allow(non_camel_case_types)]
pub struct tsr_grid(pub(crate) Arc<Grid>);

c_options! {
    /// Options for sampling a grid. Fill with `tsr_sample_options_default()`.
    pub struct tsr_sample_options;
    /// Default sampling options: trilinear, clamp to the border.
    fn tsr_sample_options_default;
    {
        /// `TSR_RECON_*`; default `TSR_RECON_LINEAR`.
        reconstruction: tsr_reconstruction = TSR_RECON_LINEAR,
        /// `TSR_OUTSIDE_*`; default `TSR_OUTSIDE_CLAMP`.
        outside: tsr_outside = TSR_OUTSIDE_CLAMP,
        /// Value returned outside the domain with `TSR_OUTSIDE_CONSTANT`; default 0.
        outside_value: f32 = 0.0,
    }
}

fn scalar_type_to_c(t: ScalarType) -> tsr_scalar_type {
    match t {
        ScalarType::U8 => TSR_SCALAR_U8,
        ScalarType::U16 => TSR_SCALAR_U16,
        ScalarType::I16 => TSR_SCALAR_I16,
        ScalarType::F32 => TSR_SCALAR_F32,
    }
}

pub(crate) fn sample_options_from_c(p: *const tsr_sample_options) -> Result<SampleOptions> {
    let o = read_options(p, "options")?;
    let reconstruction = reconstruction_from_c(o.reconstruction, "unknown reconstruction")?;
    let outside = outside_from_c(o.outside, o.outside_value)?;
    Ok(SampleOptions {
        reconstruction,
        outside,
    })
}

/// The outside-domain behaviour from a `TSR_OUTSIDE_*` value and its constant.
pub(crate) fn outside_from_c(mode: tsr_outside, value: f32) -> Result<Outside> {
    match mode {
        TSR_OUTSIDE_CLAMP => Ok(Outside::Clamp),
        TSR_OUTSIDE_CONSTANT => Ok(Outside::Constant(value)),
        TSR_OUTSIDE_REPORT => Ok(Outside::Report),
        m => Err(Error::invalid(format!(
            "unknown outside mode {m} (expected TSR_OUTSIDE_*)"
        ))),
    }
}

pub(crate) fn grid_ref<'a>(grid: *const tsr_grid) -> Result<&'a Grid> {
    tsr_grid::borrow(grid, "grid").map(|g| &*g.0)
}

/// A shared reference-counted handle on the grid, for objects that keep it.
pub(crate) fn grid_arc(grid: *const tsr_grid) -> Result<Arc<Grid>> {
    tsr_grid::borrow(grid, "grid").map(|g| g.0.clone())
}

/// Hands a new grid to the caller through `out`.
pub(crate) fn give_grid(out: &mut *mut tsr_grid, grid: Grid) {
    *out = Handle::into_raw(tsr_grid(Arc::new(grid)));
}

/// Checks `out`, then runs `make` with the C progress callback (`progress`
/// with `user`; NULL: none) and hands its grid to `*out`: the tail of every
/// filter entry point.
pub(crate) fn give_filtered(
    out: *mut *mut tsr_grid,
    progress: tsr_progress_fn,
    user: *mut c_void,
    make: impl FnOnce(Option<tessera::progress::Callback<'_>>) -> Result<Grid>,
) -> Result<()> {
    let out = arg_mut(out, "out")?;
    give_grid(out, crate::with_progress(progress, user, make)?);
    Ok(())
}

/// Creates a grid by copying `count` samples of type `type` from `data`
/// (x-fastest, `count` must equal dims[0]·dims[1]·dims[2]).
///
/// - `dims`: 3 sample counts, each ≥ 1.
/// - `origin`: 3 finite coordinates of sample (0,0,0), world units.
/// - `spacing`: 3 finite distances > 0, world units.
///
/// On success `*out` receives a new grid to release with `tsr_grid_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (zero or
/// overflowing dims, bad spacing or origin, wrong count, unknown type,
/// non-finite samples), `TSR_ERROR_OUT_OF_MEMORY`. `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_create(
    dims: *const usize,
    origin: *const f64,
    spacing: *const f64,
    r#type: tsr_scalar_type,
    data: *const c_void,
    count: usize,
    out: *mut *mut tsr_grid,
) -> tsr_status {
    guard(|| {
        let (dims, origin, spacing) = arg_lattice(dims, origin, spacing)?;
        let scalars = match scalar_type_from_c(r#type, "unknown scalar type")? {
            ScalarType::U8 => Scalars::U8(arg_slice(data.cast::<u8>(), count, "data")?),
            ScalarType::U16 => Scalars::U16(arg_slice(data.cast::<u16>(), count, "data")?),
            ScalarType::I16 => Scalars::I16(arg_slice(data.cast::<i16>(), count, "data")?),
            ScalarType::F32 => Scalars::F32(arg_slice(data.cast::<f32>(), count, "data")?),
        };
        let out = arg_mut(out, "out")?;
        let grid = Grid::from_scalars(dims, origin, spacing, scalars)?;
        give_grid(out, grid);
        Ok(())
    })
}

/// Samples the Marschner–Lobb signal (f_M = 6, α = 0.25) on n³ vertices
/// spanning [−1, 1]³ (origin −1, spacing 2/(n−1)), as float.
///
/// Errors: `TSR_ERROR_INVALID_ARGUMENT` for n < 2 or n³ overflowing,
/// `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_OUT_OF_MEMORY`.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_create_marschner_lobb(
    n: usize,
    out: *mut *mut tsr_grid,
) -> tsr_status {
    guard(|| {
        let out = arg_mut(out, "out")?;
        let grid = MarschnerLobb::default().grid(n)?;
        give_grid(out, grid);
        Ok(())
    })
}

/// The analytic Marschner–Lobb signal (f_M = 6, α = 0.25) at `point` (3
/// doubles): `*value` receives ρ and, when `gradient` is not NULL, `gradient`
/// receives ∇ρ (3 doubles).
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` for a
/// non-finite point.
#[no_mangle]
pub unsafe extern "C" fn tsr_marschner_lobb_eval(
    point: *const f64,
    value: *mut f64,
    gradient: *mut f64,
) -> tsr_status {
    guard(|| {
        let p = finite_point(arg_vec3(point, "point")?)?;
        let value = arg_mut(value, "value")?;
        let gradient = arg_opt_slice_mut(gradient, 3, "gradient")?;
        let ml = MarschnerLobb::default();
        *value = ml.value(p);
        if let Some(g) = gradient {
            g.copy_from_slice(&ml.gradient(p));
        }
        Ok(())
    })
}

free_function! {
    /// Releases a grid. NULL is accepted and ignored.
    fn tsr_grid_free(grid: tsr_grid)
}

/// Writes the sample counts (nx, ny, nz) to `dims` (3 size_t).
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_dims(grid: *const tsr_grid, dims: *mut usize) -> tsr_status {
    guard(|| write_array(dims, grid_ref(grid)?.dims(), "dims"))
}

/// Writes the position of sample (0,0,0) to `origin` (3 doubles, world units).
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_origin(grid: *const tsr_grid, origin: *mut f64) -> tsr_status {
    guard(|| write_array(origin, grid_ref(grid)?.origin(), "origin"))
}

/// Writes the sample spacing to `spacing` (3 doubles, world units).
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_spacing(grid: *const tsr_grid, spacing: *mut f64) -> tsr_status {
    guard(|| write_array(spacing, grid_ref(grid)?.spacing(), "spacing"))
}

/// Writes the type the samples were created or read as (`TSR_SCALAR_*`) to
/// `*type`; files are saved in this type.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_scalar_type(
    grid: *const tsr_grid,
    r#type: *mut tsr_scalar_type,
) -> tsr_status {
    guard(|| {
        write_out(
            r#type,
            scalar_type_to_c(grid_ref(grid)?.scalar_type()),
            "type",
        )
    })
}

/// Borrows the samples: `*values` receives a pointer to `*count` floats
/// (x-fastest), owned by the grid and valid until `tsr_grid_free(grid)`.
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_values(
    grid: *const tsr_grid,
    values: *mut *const f32,
    count: *mut usize,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        let values = arg_mut(values, "values")?;
        let count = arg_mut(count, "count")?;
        *values = g.values().as_ptr();
        *count = g.len();
        Ok(())
    })
}

/// Locates `point` (3 doubles): `cell` (3 size_t) receives the index of the
/// cell's lowest corner and `alpha` (3 doubles) the fractional position in it,
/// per axis `i = floor((x − x_min)/Δx)`, `α = (x − x_min)/Δx − i`, with the
/// last cell and α = 1 at x = x_max. `*inside` receives 1 when the point lies in
/// the closed domain; otherwise 0, and `cell`/`alpha` are left untouched.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (non-finite point).
#[no_mangle]
pub unsafe extern "C" fn tsr_grid_locate(
    grid: *const tsr_grid,
    point: *const f64,
    cell: *mut usize,
    alpha: *mut f64,
    inside: *mut u8,
) -> tsr_status {
    guard(|| {
        let g = grid_ref(grid)?;
        locate_c(point, cell, (alpha, "alpha"), inside, |p| g.locate(p))
    })
}

/// The body of a grid's `_locate`: checks the finite `point` and the out
/// arrays `cell` (3), `fraction` (3, with its name) and `inside`, then
/// writes the location `locate` finds (`*inside` = 0 and nothing else
/// written when there is none).
pub(crate) fn locate_c(
    point: *const f64,
    cell: *mut usize,
    (fraction, fraction_name): (*mut f64, &str),
    inside: *mut u8,
    locate: impl FnOnce([f64; 3]) -> Option<CellLocation>,
) -> Result<()> {
    let p = finite_point(arg_vec3(point, "point")?)?;
    let cell = arg_slice_mut(cell, 3, "cell")?;
    let fraction = arg_slice_mut(fraction, 3, fraction_name)?;
    let inside = arg_mut(inside, "inside")?;
    match locate(p) {
        Some(l) => {
            cell.copy_from_slice(&l.cell);
            fraction.copy_from_slice(&l.alpha);
            *inside = 1;
        }
        None => *inside = 0,
    }
    Ok(())
}

/// The point and batch sampling entry points of a grid handle type, one
/// pattern for regular and curvilinear grids: `$one` samples one point,
/// `$batch` many (see `BatchArgs`); `grid_ref` in the invoking module
/// borrows the grid.
macro_rules! sample_functions {
    (
        $handle:ident,
        $(#[$one_doc:meta])* $one:ident,
        $(#[$batch_doc:meta])* $batch:ident $(,)?
    ) => {
        $(#[$one_doc])*
        #[no_mangle]
        pub unsafe extern "C" fn $one(
            grid: *const $handle,
            options: *const $crate::grid::tsr_sample_options,
            point: *const f64,
            value: *mut f32,
            gradient: *mut f32,
            inside: *mut u8,
        ) -> $crate::tsr_status {
            $crate::guard(|| {
                let g = grid_ref(grid)?;
                let o = $crate::grid::sample_options_from_c(options)?;
                let p = $crate::args::arg_vec3(point, "point")?;
                let value = $crate::args::arg_mut(value, "value")?;
                let gradient = $crate::args::arg_opt_slice_mut(gradient, 3, "gradient")?;
                let inside = $crate::args::arg_opt_mut(inside, "inside")?;
                let s = g.sample(p, &o)?;
                *value = s.value;
                if let Some(gr) = gradient {
                    gr.copy_from_slice(&s.gradient);
                }
                if let Some(f) = inside {
                    *f = s.inside as u8;
                }
                Ok(())
            })
        }

        $(#[$batch_doc])*
        #[no_mangle]
        pub unsafe extern "C" fn $batch(
            grid: *const $handle,
            options: *const $crate::grid::tsr_sample_options,
            points: *const f64,
            n: usize,
            values: *mut f32,
            gradients: *mut f32,
            inside: *mut u8,
            n_outside: *mut usize,
        ) -> $crate::tsr_status {
            $crate::guard(|| {
                let g = grid_ref(grid)?;
                let o = $crate::grid::sample_options_from_c(options)?;
                let b = $crate::args::BatchArgs::new(points, n, values, gradients, inside, n_outside)?;
                let outside = g.sample_batch(b.points, &o, b.values, b.gradients, b.inside)?;
                if let Some(c) = b.n_outside {
                    *c = outside;
                }
                Ok(())
            })
        }
    };
}
pub(crate) use sample_functions;

sample_functions! {
    tsr_grid,
    /// Samples the grid at one `point` (3 doubles, world units). `*value`
    /// receives the value; `gradient` (3 floats, value per world unit) and
    /// `*inside` (1 inside the closed domain, else 0) are written when not NULL.
    /// `options` may be NULL for the defaults.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (non-finite
    /// point, bad options).
    tsr_grid_sample,
    /// Samples the grid at `n` points (`points`: 3n doubles, x y z interleaved),
    /// in parallel on Tessera's pool; the result does not depend on the thread
    /// count. Caller-allocated outputs: `values` (n floats, required), `gradients`
    /// (3n floats, or NULL), `inside` (n bytes, 1 inside / 0 outside, or NULL);
    /// `*n_outside` (or NULL) receives the number of points outside the domain.
    /// `options` may be NULL for the defaults. Safe to call concurrently on the
    /// same grid.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (a
    /// non-finite coordinate — the message names the first such point — or bad
    /// options). Nothing is written on error.
    tsr_grid_sample_batch,
}
