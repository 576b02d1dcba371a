//! C functions for curve subdivision (cubic B-spline, 4-point) and the
//! modified butterfly scheme for triangle meshes.

use super::subdiv::tsr_subdiv_options;
use super::surface::{give_surface, tsr_surface};
use super::{
    arg_mut, arg_points, arg_slice, arg_slice_mut, guard, read_options, tsr_status, with_progress,
};
use crate::arg_cells;
use tessera::memory::try_copy;
use tessera::subdiv::{
    bspline_limit, butterfly_with_progress, curve_output_points, subdivide_curve, CurveScheme,
};
use tessera::surface::SurfaceMesh;
use tessera::{Error, Result};

/// `tsr_subdivide_curve` scheme: the uniform cubic B-spline (old vertices
/// (1, 6, 1)/8, new ones at edge midpoints; open ends stay fixed).
pub const TSR_CURVE_BSPLINE: u32 = 0;
/// `tsr_subdivide_curve` scheme: the interpolating 4-point scheme of Dyn,
/// Levin and Gregory with tension `tension` ((−w, ½ + w, ½ + w, −w)).
pub const TSR_CURVE_FOUR_POINT: u32 = 1;
/// The classic 4-point tension, 1/16: the mask (−1, 9, 9, −1)/16, which
/// reproduces cubic polynomials.
pub const TSR_FOUR_POINT_TENSION: f64 = 0.0625;
const _: () = assert!(TSR_FOUR_POINT_TENSION == tessera::subdiv::FOUR_POINT_TENSION);

fn scheme_from_c(scheme: u32, tension: f64) -> Result<CurveScheme> {
    match scheme {
        TSR_CURVE_BSPLINE => Ok(CurveScheme::BSpline),
        TSR_CURVE_FOUR_POINT => Ok(CurveScheme::FourPoint(tension)),
        s => Err(Error::invalid(format!(
            "scheme is {s}, expected TSR_CURVE_BSPLINE (0) or TSR_CURVE_FOUR_POINT (1)"
        ))),
    }
}

fn closed_from_c(closed: u32) -> Result<bool> {
    match closed {
        0 => Ok(false),
        1 => Ok(true),
        c => Err(Error::invalid(format!("closed is {c}, expected 0 or 1"))),
    }
}

/// The curve's values: `n_points`·`components` doubles.
fn curve_values<'a>(points: *const f64, n_points: usize, components: usize) -> Result<&'a [f64]> {
    let len = n_points
        .checked_mul(components)
        .ok_or_else(|| Error::invalid("n_points · components overflows"))?;
    arg_slice(points, len, "points")
}

/// Subdivides a polyline `levels` times.
///
/// - `points`: `n_points` points of `components` doubles each (any
///   dimension ≥ 1, finite), one after the other.
/// - `closed`: 1 joins the last point to the first (at least 3 points),
///   0 leaves the curve open (at least 2 points).
/// - `scheme`: `TSR_CURVE_BSPLINE` or `TSR_CURVE_FOUR_POINT`; `tension` is
///   the 4-point scheme's w (0 ≤ w < 1/4; `TSR_FOUR_POINT_TENSION` is the
///   classic 1/16) and is ignored by the B-spline.
/// - `out`: caller-allocated room for `capacity` points
///   (`capacity`·`components` doubles), or NULL to query the count.
///
/// `*n_out` receives the output point count: closed curves double per
/// level, open ones go from n to 2n − 1; old (B-spline: smoothed old)
/// vertices at even positions, new ones between them. Rules in
/// docs/curves.md. Errors: `TSR_ERROR_NULL_ARGUMENT`;
/// `TSR_ERROR_INVALID_ARGUMENT` (components 0, too few points, non-finite
/// values, bad `closed`, `scheme` or `tension`, more than 2³² − 1 output
/// points — checked before allocating — or `capacity` below the count);
/// `TSR_ERROR_OUT_OF_MEMORY`. Nothing is written on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_subdivide_curve(
    points: *const f64,
    n_points: usize,
    components: usize,
    closed: u32,
    scheme: u32,
    tension: f64,
    levels: u32,
    out: *mut f64,
    capacity: usize,
    n_out: *mut usize,
) -> tsr_status {
    guard(|| {
        let values = curve_values(points, n_points, components)?;
        let closed = closed_from_c(closed)?;
        let scheme = scheme_from_c(scheme, tension)?;
        let n_out = arg_mut(n_out, "n_out")?;
        let levels = levels as usize;
        let count = curve_output_points(values, components, closed, scheme, levels)?;
        if out.is_null() {
            *n_out = count;
            return Ok(());
        }
        if capacity < count {
            return Err(Error::invalid(format!(
                "capacity {capacity} is below the {count} points to write (pass NULL to query)"
            )));
        }
        let out = arg_slice_mut(out, count * components, "out")?;
        out.copy_from_slice(&subdivide_curve(
            values, components, closed, scheme, levels,
        )?);
        *n_out = count;
        Ok(())
    })
}

/// The limit positions of a cubic B-spline control polygon (of any level):
/// (p₋ + 4p + p₊)/6 for every point, and for an open curve its end points
/// themselves. Arguments as for `tsr_subdivide_curve`; `out` receives
/// `n_points`·`components` doubles. Errors: `TSR_ERROR_NULL_ARGUMENT`,
/// `TSR_ERROR_INVALID_ARGUMENT` (as `tsr_subdivide_curve`),
/// `TSR_ERROR_OUT_OF_MEMORY`; `out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_curve_bspline_limit(
    points: *const f64,
    n_points: usize,
    components: usize,
    closed: u32,
    out: *mut f64,
) -> tsr_status {
    guard(|| {
        let values = curve_values(points, n_points, components)?;
        let closed = closed_from_c(closed)?;
        let out = arg_slice_mut(out, values.len(), "out")?;
        out.copy_from_slice(&bspline_limit(values, components, closed)?);
        Ok(())
    })
}

/// Subdivides a triangle mesh `levels` times by the modified butterfly
/// scheme of Zorin, Schröder and Sweldens (interpolating: old vertices stay;
/// boundary edges use the 4-point rule along the boundary; rules and the
/// differences from vtkButterflySubdivisionFilter in docs/butterfly.md).
///
/// - `positions`: 3·`n_vertices` finite doubles.
/// - `triangles`: 3·`n_triangles` vertex indices, counter-clockwise seen
///   from outside; the mesh must be a consistently oriented manifold (with
///   or without boundary).
///
/// On success `*out` receives the last level (release with
/// `tsr_surface_free`): the old vertices first, then one per edge in the
/// order edges are first met walking the triangles through their edges
/// (c, a), (a, b), (b, c) — VTK's order; triangle f of a level makes
/// triangles 4f … 4f + 3 of the next. Errors: `TSR_ERROR_NULL_ARGUMENT`;
/// `TSR_ERROR_INVALID_ARGUMENT` (indices out of range, repeated vertices,
/// non-finite positions, edges used twice in one direction or by three
/// triangles, non-manifold vertices, interior vertices of valence below 3,
/// more than 15 levels, output beyond 32-bit indices — checked before
/// refining);
/// `TSR_ERROR_OUT_OF_MEMORY`. `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_subdivide_butterfly(
    positions: *const f64,
    n_vertices: usize,
    triangles: *const u32,
    n_triangles: usize,
    levels: u32,
    out: *mut *mut tsr_surface,
) -> tsr_status {
    // SAFETY: the caller's arguments, as documented.
    unsafe {
        tsr_subdivide_butterfly_ex(
            positions,
            n_vertices,
            triangles,
            n_triangles,
            levels,
            std::ptr::null(),
            out,
        )
    }
}

/// `tsr_subdivide_butterfly` with `options` (may be NULL), of which only
/// `progress` and `progress_user` are read (the butterfly has no other
/// options): one step per level, from any thread, one call at a time;
/// returning 0 cancels with `TSR_ERROR_CANCELLED`, `*out` untouched.
#[no_mangle]
pub unsafe extern "C" fn tsr_subdivide_butterfly_ex(
    positions: *const f64,
    n_vertices: usize,
    triangles: *const u32,
    n_triangles: usize,
    levels: u32,
    options: *const tsr_subdiv_options,
    out: *mut *mut tsr_surface,
) -> tsr_status {
    guard(|| {
        let positions = arg_points(positions, n_vertices, "positions")?;
        if n_vertices as u64 > u64::from(u32::MAX) {
            return Err(Error::invalid(format!(
                "{n_vertices} vertices do not fit 32-bit indices"
            )));
        }
        let indices = arg_cells::<3>(triangles, n_triangles, "triangles")?.as_flattened();
        let o = read_options(options, "options")?;
        let out = arg_mut(out, "out")?;
        let offsets = (0..=n_triangles).map(|t| 3 * t).collect();
        let mesh = SurfaceMesh::from_parts(
            try_copy(positions, "positions")?,
            offsets,
            try_copy(indices, "triangles")?,
        )?;
        let refined = with_progress(o.progress, o.progress_user, |p| {
            tessera::parallel::install(|| butterfly_with_progress(&mesh, levels as usize, p))
        })??;
        give_surface(out, refined);
        Ok(())
    })
}
