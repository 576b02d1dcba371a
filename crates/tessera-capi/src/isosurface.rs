//! C functions for isosurfaces: marching cubes on grids and on raw float
//! volumes (which may hold NaN for missing samples), marching tetrahedra on
//! tet meshes.

use crate::arg_lattice;
use crate::args::WithProgress;
use crate::c_options;
use crate::enums::{ambiguous_faces_from_c, TSR_AMBIGUOUS_DECIDER};
use crate::read_progress_options;
use std::ffi::c_char;

use super::attributes::arg_name;
use super::grid::{grid_ref, tsr_grid};
use super::surface::{give_surface, tsr_surface};
use super::tet::{mesh_ref, tsr_tetmesh};
use super::{arg_mut, arg_slice, guard, read_options, tsr_progress_fn, tsr_status, CProgress};
use tessera::contour::{
    marching_cubes_with_progress, marching_tetrahedra_with_progress, AmbiguousFaces,
    IsosurfaceOptions, Volume,
};
use tessera::grid::check_geometry;
use tessera::Result;

c_options! {
    /// Options for `tsr_isosurface`. Fill with `tsr_isosurface_options_default()`.
    pub struct tsr_isosurface_options;
    /// The default isosurface options: with normals.
    fn tsr_isosurface_options_default;
    first 8;
    {
        /// Nonzero (default 1): per-vertex unit normals, minus the
        /// central-difference gradient interpolated along the edge (they point
        /// the way the triangles face, out of the region above iso).
        normals: u32 = 1,
        /// How faces whose corners alternate above and below iso are cut:
        /// `TSR_AMBIGUOUS_DECIDER` (default, the asymptotic decider),
        /// `TSR_AMBIGUOUS_JOIN_ABOVE`, `TSR_AMBIGUOUS_SEPARATE_ABOVE` (VTK's
        /// connectivity, Tessera's triangulation) or `TSR_AMBIGUOUS_VTK`
        /// (VTK's triangles). The first three give crack-free, manifold
        /// surfaces; `TSR_AMBIGUOUS_VTK` gives vtkFlyingEdges3D's triangles up
        /// to order (samples >= iso inside, zero-area triangles where samples
        /// equal iso, edges with more than two triangles where VTK has them).
        ambiguous_faces: u32 = TSR_AMBIGUOUS_DECIDER,
    }
    /// Called (when not NULL) with `progress_user` and the fraction done,
    /// from any thread, one call at a time; returning 0 cancels
    /// (`TSR_ERROR_CANCELLED`, nothing written). Default NULL. Structs from
    /// before this field (`struct_size` 8) get no progress.
    progress;
}

/// The checked options struct, its normals and face rule, and its progress
/// callback.
fn options_from_c(
    p: *const tsr_isosurface_options,
) -> Result<(bool, AmbiguousFaces, Option<CProgress>)> {
    let o = read_options(p, "options")?;
    let faces = ambiguous_faces_from_c(o.ambiguous_faces, "options.ambiguous_faces is")?;
    Ok((o.normals != 0, faces, o.callback()))
}

/// The isosurface at `iso` of a grid by marching cubes, as a triangle mesh
/// with one vertex per crossed grid edge (world units) and, by default,
/// normals. Samples > iso are inside (>= iso with `TSR_AMBIGUOUS_VTK`);
/// triangles are counter-clockwise seen from outside (facing decreasing
/// values). Faces shared by two cells are cut the same way on both sides
/// (by default the asymptotic decider), so a level set that stays inside
/// the grid gives a closed, edge-manifold, consistently oriented mesh
/// (with `TSR_AMBIGUOUS_VTK`: VTK's triangles, which need not be
/// edge-manifold); a loop through three ambiguous faces of one cell may get
/// an extra centre vertex (numbered after the edge vertices). The result
/// is the same for every thread count. An iso-value outside the range, or
/// a grid with fewer than 2 samples on an axis, gives an empty mesh (not
/// an error). `options` may be NULL (defaults); its `progress` callback
/// sees the fraction of the two passes over the grid done.
///
/// On success `*out` receives a surface to release with `tsr_surface_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (a
/// non-finite `iso`, bad `options.struct_size` or `ambiguous_faces`, more than 2³¹ − 1
/// vertices); `TSR_ERROR_CANCELLED`; `TSR_ERROR_OUT_OF_MEMORY`. `*out` is
/// untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_isosurface(
    grid: *const tsr_grid,
    iso: f64,
    options: *const tsr_isosurface_options,
    out: *mut *mut tsr_surface,
) -> tsr_status {
    guard(|| marching_cubes_c(grid_ref(grid)?, iso, &[], options, out))
}

/// Marching cubes of `volume` at `iso` carrying `fields`, with the options
/// struct `options`, into `*out`: the body the grid and raw-sample entry
/// points share once their own arguments are checked.
fn marching_cubes_c<'a>(
    volume: impl Into<Volume<'a>>,
    iso: f64,
    fields: &[(&str, &[f32])],
    options: *const tsr_isosurface_options,
    out: *mut *mut tsr_surface,
) -> Result<()> {
    let (normals, ambiguous_faces, progress) = options_from_c(options)?;
    let out = arg_mut(out, "out")?;
    let options = IsosurfaceOptions {
        normals,
        fields,
        ambiguous_faces,
    };
    let surface = CProgress::lend(progress.as_ref(), |p| {
        marching_cubes_with_progress(volume, iso, &options, p)
    })?;
    give_surface(out, surface);
    Ok(())
}

/// The isosurface at `iso` of raw float samples, as `tsr_isosurface` does
/// for a grid, carrying further float fields to the vertices.
///
/// - `dims`, `origin`, `spacing`: 3 values each, as for `tsr_grid_create`.
/// - `values`: dims[0]·dims[1]·dims[2] floats, x fastest. NaN and ±inf
///   mark missing samples: cells with such a corner are skipped, leaving a
///   hole bounded by open edges.
/// - `fields`, `names`: `n_fields` pointers each (may be NULL when
///   `n_fields` is 0): arrays of as many floats as `values`, interpolated
///   linearly along the crossed edges into per-vertex attributes under the
///   given names (distinct, UTF-8).
///
/// On success `*out` receives a surface to release with `tsr_surface_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (bad
/// dims, origin or spacing, a non-finite `iso`, repeated or non-UTF-8
/// names, bad `options.struct_size` or `ambiguous_faces`, more than 2³¹ − 1 vertices);
/// `TSR_ERROR_CANCELLED`; `TSR_ERROR_OUT_OF_MEMORY`. `*out` is untouched on
/// error.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn tsr_isosurface_samples(
    dims: *const usize,
    origin: *const f64,
    spacing: *const f64,
    values: *const f32,
    iso: f64,
    n_fields: usize,
    fields: *const *const f32,
    names: *const *const c_char,
    options: *const tsr_isosurface_options,
    out: *mut *mut tsr_surface,
) -> tsr_status {
    guard(|| {
        let (dims, origin, spacing) = arg_lattice(dims, origin, spacing)?;
        let count = check_geometry(dims, origin, spacing)?;
        let values = arg_slice(values, count, "values")?;
        let (field_ptrs, name_ptrs) = match n_fields {
            0 => (&[][..], &[][..]),
            n => (
                arg_slice(fields, n, "fields")?,
                arg_slice(names, n, "names")?,
            ),
        };
        let mut named = Vec::with_capacity(n_fields);
        for (&f, &n) in field_ptrs.iter().zip(name_ptrs) {
            named.push((arg_name(n)?, arg_slice(f, count, "fields[i]")?));
        }
        if let Some(i) =
            (1..named.len()).find(|&i| named[..i].iter().any(|(n, _)| *n == named[i].0))
        {
            return Err(tessera::Error::invalid(format!(
                "field name {:?} is given twice",
                named[i].0
            )));
        }
        let volume = Volume {
            dims,
            origin,
            spacing,
            values,
        };
        marching_cubes_c(volume, iso, &named, options, out)
    })
}

/// The isosurface at `iso` of vertex attribute `attribute` of a tet mesh by
/// marching tetrahedra (linear in each tet): one shared vertex per crossed
/// edge, triangles facing out of the region above iso, unit normals from
/// the volume-weighted vertex gradients, and every mesh attribute
/// interpolated to the surface vertices. Closed wherever the level set does
/// not reach the mesh boundary; the same result for every thread count. An
/// iso-value outside the attribute's range gives an empty mesh.
///
/// On success `*out` receives a surface to release with `tsr_surface_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (an
/// attribute index out of range, a non-finite `iso`). `*out` is untouched
/// on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_isosurface(
    mesh: *const tsr_tetmesh,
    attribute: u32,
    iso: f64,
    out: *mut *mut tsr_surface,
) -> tsr_status {
    tsr_tetmesh_isosurface_ex(mesh, attribute, iso, std::ptr::null(), out)
}

/// `tsr_tetmesh_isosurface` with options (may be NULL: the defaults): of a
/// `tsr_isosurface_options` only `progress` and `progress_user` are read
/// (the normals are always computed, and tets have no ambiguous faces); the
/// callback sees the fraction of the passes over the tets done.
///
/// Errors: as `tsr_tetmesh_isosurface`, and `TSR_ERROR_INVALID_ARGUMENT`
/// for a bad `options.struct_size`, `TSR_ERROR_CANCELLED`. `*out` is
/// untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_isosurface_ex(
    mesh: *const tsr_tetmesh,
    attribute: u32,
    iso: f64,
    options: *const tsr_isosurface_options,
    out: *mut *mut tsr_surface,
) -> tsr_status {
    guard(|| {
        let mesh = mesh_ref(mesh)?;
        let (_, progress) = read_progress_options(options, "options")?;
        let out = arg_mut(out, "out")?;
        let surface = CProgress::lend(progress.as_ref(), |p| {
            marching_tetrahedra_with_progress(mesh, attribute as usize, iso, p)
        })?;
        give_surface(out, surface);
        Ok(())
    })
}
