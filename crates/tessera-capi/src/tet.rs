//! C functions for tetrahedral meshes: creation, arrays, attributes,
//! boundary, point location, interpolation and gradients.

use crate::c_options;
use crate::enums::{cell_split_from_c, tsr_cell_split};
use crate::handle::save_function;
use crate::handle::Handle;
use crate::handle::{free_function, mesh_getter};
use crate::read_progress_options;
use std::ffi::{c_char, CString};
use tessera::memory::try_copy;

use rayon::prelude::*;

use super::curvilinear::tsr_curvilinear_grid;
use super::grid::{grid_arc, tsr_grid};
use super::{
    arg_cells, arg_mut, arg_opt_mut, arg_opt_slice_mut, arg_path, arg_points, arg_slice_mut, guard,
    read_options, tsr_progress_fn, tsr_status, CProgress,
};
use crate::attributes::{attribute_functions, c_names};
use tessera::grid::check_batch_finite;
use tessera::tet::{
    qualities, quality_stats, tetrahedralize_curvilinear, tetrahedralize_grid, BuildOptions,
    TetData, TetMesh, TetQuality,
};
use tessera::{Error, Result};

/// Opaque handle to a tetrahedral mesh with half-face adjacency: vertex
/// positions (double x y z), tets as 4 vertex indices (uint32_t), all
/// positively oriented (det[x1−x0, x2−x0, x3−x0] > 0), `opposite` links and
/// named per-vertex double attributes. Half-face f of tet t is 4·t + f, the
/// face opposite local vertex f, vertices in order (1,2,3), (0,3,2), (0,1,3),
/// (1,0,2): counter-clockwise seen from outside.
///
/// Thread safety: functions taking a `const tsr_tetmesh *` may be called
/// concurrently (the location index is built once, on first use, safely);
/// `tsr_tetmesh_add_attribute` must not run concurrently with any other call
/// on the same mesh.
#[allow(non_camel_case_types)]
pub struct tsr_tetmesh {
    pub(crate) mesh: TetMesh,
    names: Vec<CString>,
    /// (duplicate, kept) input points merged by a Delaunay tetrahedralization.
    duplicates: Vec<[u32; 2]>,
}

impl tsr_tetmesh {
    pub(crate) fn new(mesh: TetMesh) -> Self {
        let names = c_names(mesh.attributes());
        tsr_tetmesh {
            mesh,
            names,
            duplicates: Vec::new(),
        }
    }
}

/// `opposite[h]` of a boundary half-face.
pub const TSR_BOUNDARY: u32 = u32::MAX;
/// The tet index reported for a point outside the mesh.
pub const TSR_NO_TET: u32 = u32::MAX;

c_options! {
    /// Options for building a tetrahedral mesh. Fill with
    /// `tsr_tetmesh_options_default()`.
    pub struct tsr_tetmesh_options;
    /// The default mesh options: reject negatively oriented tets.
    fn tsr_tetmesh_options_default;
    first 8;
    {
        /// Nonzero: swap local vertices 2 and 3 of negatively oriented tets
        /// instead of failing (default 0). Zero-volume tets fail either way.
        fix_orientation: u32 = 0,
    }
}

pub(crate) fn build_options(options: *const tsr_tetmesh_options) -> Result<BuildOptions> {
    let o = read_options(options, "options")?;
    Ok(BuildOptions {
        fix_orientation: o.fix_orientation != 0,
    })
}

pub(crate) fn mesh_ref<'a>(mesh: *const tsr_tetmesh) -> Result<&'a TetMesh> {
    tsr_tetmesh::borrow(mesh, "mesh").map(|m| &m.mesh)
}

/// Hands a new mesh to the caller.
pub(crate) fn give_mesh(out: &mut *mut tsr_tetmesh, mesh: TetMesh) {
    *out = Handle::into_raw(tsr_tetmesh::new(mesh));
}

/// Creates a mesh by copying `n_points` positions (3·n_points finite
/// doubles, |x| ≤ 1e307, no lower limit: location, interpolation, gradients
/// and quality work on coordinates rescaled by powers of two and give the
/// same answers from subnormal sizes to 1e307) and `n_tets` tets (4·n_tets vertex indices, 0-based), then
/// validating and linking it in O(n_points + n_tets) on Tessera's pool.
/// `options` may be NULL (defaults).
///
/// On success `*out` receives a mesh to release with `tsr_tetmesh_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (no tets,
/// more than 2³⁰ − 1 tets or 2³² − 1 vertices, a non-finite position or a
/// coordinate beyond ±1e307, an index out of range); `TSR_ERROR_DEGENERATE` (a zero-volume tet, a
/// negatively oriented tet without `fix_orientation`, a face shared by three
/// or more tets, duplicate tets, two tets overlapping across a face); the
/// message names the first offending vertex or tet. `*out` is untouched on
/// error.
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_create(
    points: *const f64,
    n_points: usize,
    tets: *const u32,
    n_tets: usize,
    options: *const tsr_tetmesh_options,
    out: *mut *mut tsr_tetmesh,
) -> tsr_status {
    guard(|| {
        let points = arg_points(points, n_points, "points")?;
        let tets = arg_cells::<4>(tets, n_tets, "tets")?;
        let options = build_options(options)?;
        let out = arg_mut(out, "out")?;
        let mesh = TetMesh::new(
            try_copy(points, "points")?,
            try_copy(tets, "tets")?,
            options,
        )?;
        give_mesh(out, mesh);
        Ok(())
    })
}

free_function! {
    /// Releases a mesh. NULL is accepted and ignored.
    fn tsr_tetmesh_free(mesh: tsr_tetmesh)
}

mesh_getter! {
    /// Writes the vertex count, the tet count and how many input tets were
    /// flipped by `fix_orientation`; any of the three out-pointers may be NULL.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT` (mesh).
    fn tsr_tetmesh_counts(mesh: tsr_tetmesh) {
        n_points: usize = mesh.num_points(),
        n_tets: usize = mesh.num_tets(),
        n_flipped: usize = mesh.flipped(),
    }
}

mesh_getter! {
    /// Borrows the mesh's arrays: `points` (3·n_points doubles), `tets`
    /// (4·n_tets indices, positively oriented, in input order) and `opposite`
    /// (4·n_tets half-face ids or `TSR_BOUNDARY`). Any out-pointer may be NULL.
    /// The arrays belong to the mesh and stay valid until it is freed.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT` (mesh).
    fn tsr_tetmesh_arrays(mesh: tsr_tetmesh) {
        points: *const f64 = mesh.points().as_ptr().cast(),
        tets: *const u32 = mesh.tets().as_ptr().cast(),
        opposite: *const u32 = mesh.opposite().as_ptr(),
    }
}

attribute_functions!(
    tsr_tetmesh,
    append(mesh, name, values) => mesh.add_attribute(name, values).map(drop),
    /// Adds a per-vertex attribute by copying `count` finite doubles (`count`
    /// must equal the vertex count) under `name` (UTF-8, NUL-terminated);
    /// `*index` (may be NULL) receives its index. Attribute arrays already
    /// borrowed stay valid.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (wrong
    /// count, a non-finite value, a name that is not UTF-8).
    tsr_tetmesh_add_attribute,
    tsr_tetmesh_num_attributes,
    tsr_tetmesh_attribute,
    tsr_tetmesh_attribute_index,
);

/// Copies data to a caller array with a capacity and a size query: with
/// `out` NULL only `*count` is written.
pub(crate) fn write_counted<T: Copy>(
    data: &[T],
    out: *mut T,
    capacity: usize,
    count: *mut usize,
) -> Result<()> {
    let count = arg_mut(count, "count")?;
    if out.is_null() {
        *count = data.len();
        return Ok(());
    }
    if capacity < data.len() {
        return Err(Error::invalid(format!(
            "capacity {capacity} is below the {} elements to write (pass NULL to query)",
            data.len()
        )));
    }
    arg_slice_mut(out, data.len(), "out")?.copy_from_slice(data);
    *count = data.len();
    Ok(())
}

/// The boundary half-faces (ids 4·t + f, ascending) into the caller's
/// `faces` array of `capacity` entries; `*count` receives their number.
/// Pass `faces` = NULL to query the count.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT`
/// (`capacity` too small; nothing is written).
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_boundary_faces(
    mesh: *const tsr_tetmesh,
    faces: *mut u32,
    capacity: usize,
    count: *mut usize,
) -> tsr_status {
    guard(|| write_counted(&mesh_ref(mesh)?.boundary_faces(), faces, capacity, count))
}

/// The boundary surface as triangles of mesh vertex indices, counter-
/// clockwise seen from outside, in the order of `tsr_tetmesh_boundary_faces`:
/// `triangles` holds `capacity` triangles (3·capacity uint32_t) and
/// `*count` receives the triangle count. Pass NULL to query the count.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT`
/// (`capacity` too small; nothing is written).
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_boundary_triangles(
    mesh: *const tsr_tetmesh,
    triangles: *mut u32,
    capacity: usize,
    count: *mut usize,
) -> tsr_status {
    guard(|| {
        let m = mesh_ref(mesh)?;
        let tris: Vec<[u32; 3]> = m
            .boundary_faces()
            .into_iter()
            .map(|h| m.half_face(h as usize))
            .collect();
        write_counted(&tris, triangles.cast::<[u32; 3]>(), capacity, count)
    })
}

/// Locates one point: `*tet` receives the containing tet (closed tets: a
/// point on a shared face gets one of its tets) or `TSR_NO_TET`, and
/// `weights` (4 doubles, may be NULL) its barycentric coordinates in that
/// tet (untouched when outside). The walk starts at `hint` (a tet index,
/// ideally near the point) unless it is `TSR_NO_TET` or out of range.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT`
/// (non-finite point).
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_locate_point(
    mesh: *const tsr_tetmesh,
    point: *const f64,
    hint: u32,
    tet: *mut u32,
    weights: *mut f64,
) -> tsr_status {
    guard(|| {
        let m = mesh_ref(mesh)?;
        let p = tessera::grid::finite_point(super::arg_vec3(point, "point")?)?;
        let tet = arg_mut(tet, "tet")?;
        let weights = arg_opt_slice_mut(weights, 4, "weights")?;
        let hint = (hint != TSR_NO_TET).then_some(hint as usize);
        match m.locate(p, hint) {
            Some(t) => {
                if let Some(w) = weights {
                    w.copy_from_slice(&m.barycentric(t, p));
                }
                *tet = t as u32;
            }
            None => *tet = TSR_NO_TET,
        }
        Ok(())
    })
}

/// Locates `count` points (3·count doubles) in parallel; `tets` (count
/// uint32_t) receives each containing tet or `TSR_NO_TET`. Coherent
/// queries (consecutive points close together) walk from the previous
/// result and cost a step or two. Deterministic whatever the thread count.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (a
/// non-finite point; the message gives its index). Nothing is written on
/// error.
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_locate(
    mesh: *const tsr_tetmesh,
    points: *const f64,
    count: usize,
    tets: *mut u32,
) -> tsr_status {
    tsr_tetmesh_locate_ex(mesh, points, count, std::ptr::null(), tets)
}

c_options! {
    /// Options for `tsr_tetmesh_locate_ex` and `tsr_tetmesh_interpolate_ex`.
    /// Fill with `tsr_locate_options_default()`.
    pub struct tsr_locate_options;
    /// The default location options: no progress callback.
    fn tsr_locate_options_default;
    {}
    /// Called (when not NULL) with `progress_user` and the fraction of the
    /// points located, from any thread, one call at a time; returning 0
    /// cancels (`TSR_ERROR_CANCELLED`, nothing written). Default NULL.
    progress;
}

/// The progress callback of a location options struct (NULL: none).
fn locate_progress(options: *const tsr_locate_options) -> Result<Option<CProgress>> {
    Ok(read_progress_options(options, "options")?.1)
}

/// `tsr_tetmesh_locate` with options (may be NULL: the defaults): a
/// progress callback that may cancel.
///
/// Errors: as `tsr_tetmesh_locate`, and `TSR_ERROR_INVALID_ARGUMENT` for a
/// bad `options.struct_size`, `TSR_ERROR_CANCELLED`,
/// `TSR_ERROR_OUT_OF_MEMORY` (with a callback the tets are located into a
/// copy first). Nothing is written on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_locate_ex(
    mesh: *const tsr_tetmesh,
    points: *const f64,
    count: usize,
    options: *const tsr_locate_options,
    tets: *mut u32,
) -> tsr_status {
    guard(|| {
        let m = mesh_ref(mesh)?;
        let points = arg_points(points, count, "points")?;
        let progress = locate_progress(options)?;
        let tets = arg_slice_mut(tets, count, "tets")?;
        check_batch_finite(points)?;
        let Some(progress) = progress else {
            return m.locate_batch(points, tets);
        };
        // A cancelled batch is partly written: locate into a copy.
        let mut found: Vec<u32> = tessera::memory::try_vec(count, "tet indices")?;
        CProgress::lend(Some(&progress), |p| {
            m.locate_batch_with_progress(points, &mut found, p)
        })?;
        tets.copy_from_slice(&found);
        Ok(())
    })
}

/// Interpolates attribute `attribute` barycentrically at `count` points
/// (3·count doubles) in parallel: `values` (count doubles) receives the
/// values, `outside_value` for points outside the mesh; `tets` (count
/// uint32_t, may be NULL) the containing tets or `TSR_NO_TET`.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT`
/// (attribute index out of range, a non-finite point). Nothing is written
/// on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_interpolate(
    mesh: *const tsr_tetmesh,
    attribute: u32,
    points: *const f64,
    count: usize,
    outside_value: f64,
    tets: *mut u32,
    values: *mut f64,
) -> tsr_status {
    tsr_tetmesh_interpolate_ex(
        mesh,
        attribute,
        points,
        count,
        outside_value,
        std::ptr::null(),
        tets,
        values,
    )
}

/// `tsr_tetmesh_interpolate` with options (may be NULL: the defaults): a
/// progress callback (the fraction of the points located) that may cancel.
///
/// Errors: as `tsr_tetmesh_interpolate`, and `TSR_ERROR_INVALID_ARGUMENT`
/// for a bad `options.struct_size`, `TSR_ERROR_CANCELLED`,
/// `TSR_ERROR_OUT_OF_MEMORY` (with a callback the tets are located into a
/// copy first). Nothing is written on error.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn tsr_tetmesh_interpolate_ex(
    mesh: *const tsr_tetmesh,
    attribute: u32,
    points: *const f64,
    count: usize,
    outside_value: f64,
    options: *const tsr_locate_options,
    tets: *mut u32,
    values: *mut f64,
) -> tsr_status {
    guard(|| {
        let m = mesh_ref(mesh)?;
        m.attribute(attribute as usize)?;
        let points = arg_points(points, count, "points")?;
        let progress = locate_progress(options)?;
        let values = arg_slice_mut(values, count, "values")?;
        let tets = arg_opt_slice_mut(tets, count, "tets")?;
        check_batch_finite(points)?;
        let mut own: Vec<u32>;
        // A cancelled batch leaves its tets partly written: with a callback
        // they go to a copy (the values are written only after the tets).
        let (tets, copy_to) = match (tets, progress.is_some()) {
            (Some(t), false) => (t, None),
            (t, _) => {
                own = tessera::memory::try_vec(count, "tet indices")?;
                (&mut own[..], t)
            }
        };
        CProgress::lend(progress.as_ref(), |p| {
            m.interpolate_batch_with_progress(
                attribute as usize,
                points,
                outside_value,
                tets,
                values,
                p,
            )
        })?;
        if let Some(t) = copy_to {
            t.copy_from_slice(tets);
        }
        Ok(())
    })
}

/// Gradients of attribute `attribute` (world units): with `per_vertex` 0,
/// the constant gradient of the linear interpolant in every tet
/// (`gradients` holds 3·n_tets doubles); otherwise the volume-weighted mean
/// of the gradients of the tets around each vertex (3·n_points doubles; 0 at
/// vertices no tet uses). Both reproduce a linear field exactly up to
/// rounding.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT`
/// (attribute index out of range).
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_gradients(
    mesh: *const tsr_tetmesh,
    attribute: u32,
    per_vertex: u32,
    gradients: *mut f64,
) -> tsr_status {
    guard(|| {
        let m = mesh_ref(mesh)?;
        m.attribute(attribute as usize)?;
        let n = if per_vertex != 0 {
            m.num_points()
        } else {
            m.num_tets()
        };
        let out = arg_slice_mut(gradients.cast::<[f64; 3]>(), n, "gradients")?;
        let g = if per_vertex != 0 {
            m.vertex_gradients(attribute as usize)?
        } else {
            m.tet_gradients(attribute as usize)?
        };
        out.copy_from_slice(&g);
        Ok(())
    })
}

/// Continuous gradients of attribute `attribute` at `count` points: the
/// barycentric interpolation of the per-vertex gradients (see
/// `tsr_tetmesh_gradients`) in the containing tet. `gradients` (3·count
/// doubles) receives them, `outside_value` in all three components outside
/// the mesh; `tets` (count uint32_t, may be NULL) the containing tets.
///
/// Errors: as `tsr_tetmesh_interpolate`.
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_interpolate_gradient(
    mesh: *const tsr_tetmesh,
    attribute: u32,
    points: *const f64,
    count: usize,
    outside_value: f64,
    tets: *mut u32,
    gradients: *mut f64,
) -> tsr_status {
    guard(|| {
        let m = mesh_ref(mesh)?;
        m.attribute(attribute as usize)?;
        let points = arg_points(points, count, "points")?;
        let out = arg_slice_mut(gradients.cast::<[f64; 3]>(), count, "gradients")?;
        let tets = arg_opt_slice_mut(tets, count, "tets")?;
        check_batch_finite(points)?;
        let mut found: Vec<u32> = tessera::memory::try_vec(count, "tet indices")?;
        m.locate_batch(points, &mut found)?;
        let vg = m.vertex_gradients(attribute as usize)?;
        tessera::parallel::install(|| {
            out.par_iter_mut()
                .with_min_len(1024)
                .zip(points.par_iter().zip(found.par_iter()))
                .for_each(|(o, (p, &t))| {
                    *o = if t == TSR_NO_TET {
                        [outside_value; 3]
                    } else {
                        m.gradient_at(&vg, t as usize, *p)
                    };
                })
        })?;
        if let Some(t) = tets {
            t.copy_from_slice(&found);
        }
        Ok(())
    })
}

/// Builds a mesh from raw data (used by the loaders and the grid splitters).
fn mesh_from_data(data: TetData, options: BuildOptions, out: &mut *mut tsr_tetmesh) -> Result<()> {
    let mesh = TetMesh::from_data(data, options)?;
    give_mesh(out, mesh);
    Ok(())
}

/// Tetrahedralizes a regular grid: its vertices (in grid order) become the
/// mesh's vertices, each cell is split into 5 or 6 positively oriented tets
/// (cell by cell, x-fastest), conforming across cells, and the samples
/// become the attribute "scalars" (index 0).
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (unknown
/// split, a grid with a single vertex on some axis, more than 2³⁰ − 1 tets).
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_from_grid(
    grid: *const tsr_grid,
    split: tsr_cell_split,
    out: *mut *mut tsr_tetmesh,
) -> tsr_status {
    guard(|| {
        let g = grid_arc(grid)?;
        let split = cell_split_from_c(split, "unknown cell split")?;
        let out = arg_mut(out, "out")?;
        let data = tetrahedralize_grid(&g, split)?;
        mesh_from_data(data, BuildOptions::default(), out)
    })
}

/// As `tsr_tetmesh_from_grid` for a curvilinear grid (a left-handed grid
/// gives positively oriented tets too).
///
/// Errors: as `tsr_tetmesh_from_grid`, and `TSR_ERROR_DEGENERATE` when a
/// cell's split has a zero-volume or inverted tet (a cell far from affine).
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_from_curvilinear_grid(
    grid: *const tsr_curvilinear_grid,
    split: tsr_cell_split,
    out: *mut *mut tsr_tetmesh,
) -> tsr_status {
    guard(|| {
        let g = &crate::curvilinear::tsr_curvilinear_grid::borrow(grid, "grid")?.0;
        let split = cell_split_from_c(split, "unknown cell split")?;
        let out = arg_mut(out, "out")?;
        let data = tetrahedralize_curvilinear(g, split)?;
        mesh_from_data(data, BuildOptions::default(), out)
    })
}

/// Quality of one tet. Degenerate tets give volume 0, radius ratio 0,
/// radius–edge ratio +inf and dihedral angles of 0° or 180°. Every measure
/// but the volume is scale-free; the volume is in world units at any scale:
/// right to rounding where it is a normal double, +inf where it overflows
/// doubles (edges beyond about 1e102), a subnormal or 0 where it underflows
/// (edges below about 1e-102), never a value of another magnitude.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct tsr_tet_quality {
    /// Signed volume, world units cubed (positive in a mesh).
    pub volume: f64,
    /// 3·inradius / circumradius: 1 for the regular tet, → 0 for slivers
    /// (VTK's RadiusRatio is the reciprocal).
    pub radius_ratio: f64,
    /// Circumradius / shortest edge: √6/4 ≈ 0.612 for the regular tet
    /// (TetGen's and CGAL's Delaunay-refinement measure).
    pub radius_edge_ratio: f64,
    /// Smallest of the 6 interior dihedral angles, degrees.
    pub min_dihedral: f64,
    /// Largest of the 6 interior dihedral angles, degrees.
    pub max_dihedral: f64,
}

impl From<TetQuality> for tsr_tet_quality {
    fn from(q: TetQuality) -> Self {
        tsr_tet_quality {
            volume: q.volume,
            radius_ratio: q.radius_ratio,
            radius_edge_ratio: q.radius_edge_ratio,
            min_dihedral: q.min_dihedral,
            max_dihedral: q.max_dihedral,
        }
    }
}

/// Minimum, maximum and mean of one quality measure over a mesh.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct tsr_quality_range {
    pub min: f64,
    pub max: f64,
    pub mean: f64,
}

/// Statistics of every quality measure over a mesh (see `tsr_tet_quality`).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct tsr_tet_quality_stats {
    pub volume: tsr_quality_range,
    pub radius_ratio: tsr_quality_range,
    pub radius_edge_ratio: tsr_quality_range,
    pub min_dihedral: tsr_quality_range,
    pub max_dihedral: tsr_quality_range,
    /// Sum of the tet volumes (the mesh volume), world units cubed; +inf
    /// when it overflows doubles, 0 when every volume underflows.
    pub total_volume: f64,
}

/// Writes the quality of every tet to `out` (n_tets entries), computed in
/// parallel.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_OUT_OF_MEMORY`.
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_quality(
    mesh: *const tsr_tetmesh,
    out: *mut tsr_tet_quality,
) -> tsr_status {
    guard(|| {
        let m = mesh_ref(mesh)?;
        let out = arg_slice_mut(out, m.num_tets(), "out")?;
        let q = qualities(m.points(), m.tets())?;
        for (o, q) in out.iter_mut().zip(q) {
            *o = q.into();
        }
        Ok(())
    })
}

/// Writes the minimum, maximum and mean of each quality measure, computed
/// in parallel and identical bit for bit whatever the thread count.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`.
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_quality_stats(
    mesh: *const tsr_tetmesh,
    out: *mut tsr_tet_quality_stats,
) -> tsr_status {
    guard(|| {
        let m = mesh_ref(mesh)?;
        let out = arg_mut(out, "out")?;
        let s = quality_stats(m.points(), m.tets())?;
        let r = |s: tessera::tet::quality::Stats| tsr_quality_range {
            min: s.min,
            max: s.max,
            mean: s.mean,
        };
        *out = tsr_tet_quality_stats {
            volume: r(s.volume),
            radius_ratio: r(s.radius_ratio),
            radius_edge_ratio: r(s.radius_edge_ratio),
            min_dihedral: r(s.min_dihedral),
            max_dihedral: r(s.max_dihedral),
            total_volume: s.volume.sum,
        };
        Ok(())
    })
}

/// Loads a tet mesh, choosing the format by extension: TetGen `.ele` or
/// `.node` (the pair base.node + base.ele is read, and base.face when
/// present; 0- or 1-based, point attributes become attributes
/// "attribute0", …) or VTK legacy `.vtk` UNSTRUCTURED_GRID of tetrahedra
/// (ASCII or BINARY, versions 4.2 and 5.1; POINT_DATA scalars and 1-component
/// fields become attributes with their names). `options` may be NULL.
///
/// On success `*out` receives a mesh to release with `tsr_tetmesh_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_IO` (missing file),
/// `TSR_ERROR_PARSE` (malformed file, non-tet cells; the message names file
/// and line), and every error of `tsr_tetmesh_create`. `*out` is untouched
/// on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_load(
    path: *const c_char,
    options: *const tsr_tetmesh_options,
    out: *mut *mut tsr_tetmesh,
) -> tsr_status {
    guard(|| {
        let path = arg_path(path, "path")?;
        let options = build_options(options)?;
        let out = arg_mut(out, "out")?;
        mesh_from_data(tessera::io::read_tetmesh(path)?, options, out)
            .map_err(|e| tessera::io::naming(path, e))
    })
}

save_function! {
    /// Writes the mesh and its attributes, by extension: `.vtk` (VTK legacy 4.2
    /// ASCII UNSTRUCTURED_GRID, attributes as POINT_DATA) or `.ele` / `.node`
    /// (TetGen base.node with attributes + base.ele, 0-based). Numbers are
    /// written with round-trip precision.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (unknown
    /// extension), `TSR_ERROR_IO`.
    fn tsr_tetmesh_save(mesh: tsr_tetmesh = mesh_ref) = |m: &TetMesh, path| tessera::io::write_tetmesh(path, &m.to_data());
}

/// Delaunay tetrahedralization of `n_points` points (3·n_points finite
/// doubles, |x| ≤ 1e307, no lower limit: the predicates see the points
/// rescaled by a power of two, so scaling the input by a power of two does
/// not change the tets) by incremental insertion in spatial (BRIO/Hilbert)
/// order with exact predicates. Degenerate input is handled by a symbolic
/// perturbation that depends on the points only: cospherical points (a
/// regular grid) give a valid tetrahedralization without flat tets, the same
/// whatever the insertion order. Equal points are merged into the lowest
/// index (see `tsr_tetmesh_duplicates`); the mesh keeps every input point,
/// in input order, with merged ones unused. The boundary is the convex hull.
/// Runs on Tessera's pool: the set of tets does not depend on the thread
/// count; their order and each tet's rotation (even, orientation kept)
/// follow the insertion and are reproducible bit for bit with one thread.
///
/// On success `*out` receives a mesh to release with `tsr_tetmesh_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (a
/// non-finite or too large coordinate, naming the point; more than 2³² − 3
/// points); `TSR_ERROR_DEGENERATE` (fewer than 4 distinct points, or all
/// coplanar: no tetrahedralization exists); `TSR_ERROR_OUT_OF_MEMORY`.
/// `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_delaunay(
    points: *const f64,
    n_points: usize,
    out: *mut *mut tsr_tetmesh,
) -> tsr_status {
    tsr_delaunay_ex(points, n_points, std::ptr::null(), out)
}

c_options! {
    /// Options for `tsr_delaunay_ex`. Fill with `tsr_delaunay_options_default()`.
    pub struct tsr_delaunay_options;
    /// The default Delaunay options: no progress callback.
    fn tsr_delaunay_options_default;
    {}
    /// Called (when not NULL) with `progress_user` and the fraction of the
    /// points inserted, from any thread, one call at a time; returning 0
    /// cancels (`TSR_ERROR_CANCELLED`, nothing written). Default NULL.
    progress;
}

/// `tsr_delaunay` with options (may be NULL: the defaults): a progress
/// callback that may cancel.
///
/// Errors: as `tsr_delaunay`, and `TSR_ERROR_INVALID_ARGUMENT` for a bad
/// `options.struct_size`, `TSR_ERROR_CANCELLED` when the callback asks to
/// stop. `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_delaunay_ex(
    points: *const f64,
    n_points: usize,
    options: *const tsr_delaunay_options,
    out: *mut *mut tsr_tetmesh,
) -> tsr_status {
    guard(|| {
        let points = try_copy(arg_points(points, n_points, "points")?, "points")?;
        let (_, progress) = read_progress_options(options, "options")?;
        let out = arg_mut(out, "out")?;
        let d = CProgress::lend(progress.as_ref(), |p| {
            tessera::tet::delaunay_with_progress(points, p)
        })?;
        let mut handle = tsr_tetmesh::new(d.mesh);
        handle.duplicates = d.duplicates;
        *out = Handle::into_raw(handle);
        Ok(())
    })
}

/// Borrows the duplicates a Delaunay tetrahedralization merged: `*pairs`
/// receives 2·`*count` indices, pairs (duplicate, kept) sorted by duplicate,
/// where `kept` is the lowest index of equal points (the one the tets use).
/// Meshes not made by `tsr_delaunay` have none (`*count` = 0). The array
/// belongs to the mesh (valid until it is freed); `pairs` may be NULL.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT` (mesh, count).
#[no_mangle]
pub unsafe extern "C" fn tsr_tetmesh_duplicates(
    mesh: *const tsr_tetmesh,
    pairs: *mut *const u32,
    count: *mut usize,
) -> tsr_status {
    guard(|| {
        let m = tsr_tetmesh::borrow(mesh, "mesh")?;
        let pairs = arg_opt_mut(pairs, "pairs")?;
        *arg_mut(count, "count")? = m.duplicates.len();
        if let Some(p) = pairs {
            *p = m.duplicates.as_ptr().cast();
        }
        Ok(())
    })
}
