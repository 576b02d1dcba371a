//! C functions for contour tiling: surfaces from a stack of planar
//! cross-sections, and stacks from one label of a label volume.

use crate::c_options;
use crate::enums::{orientation_from_c, TSR_TILE_ORIENTATION_CHECKED};
use crate::read_progress_options;

use super::contour::{give_stack, stack_ref, tsr_polygon_stack};
use super::grid::{grid_ref, tsr_grid};
use super::surface::{give_surface, surface_ref, tsr_surface};
use super::tet::{give_mesh, mesh_ref, tsr_tetmesh};
use super::{arg_mut, arg_path, arg_ref, arg_str, guard, tsr_progress_fn, tsr_status, CProgress};
use std::ffi::c_char;
use tessera::contour::PolygonStack;
use tessera::tiling::{
    check_surface, check_tets, tetrahedralize_with_progress, tile_with_progress, Sections,
    SurfaceChecks, TetChecks, TileOptions,
};

c_options! {
    /// Options for `tsr_tile`. Fill with `tsr_tile_options_default()`.
    pub struct tsr_tile_options;
    /// The default tiling options: orientation checked, no progress callback.
    fn tsr_tile_options_default;
    {
        /// `TSR_TILE_ORIENTATION_*`; default `TSR_TILE_ORIENTATION_CHECKED`.
        orientation: u32 = TSR_TILE_ORIENTATION_CHECKED,
        /// How far beyond the first and last slice with contours their
        /// regions are roofed, world units: 0 (default) caps them flat in
        /// those slices; a positive distance roofs them like features that
        /// end between slices, and lets a single slice be tiled.
        end_roof: f64 = 0.0,
    }
    /// Called (when not NULL) with `progress_user` and the fraction of the
    /// slabs tiled (`tsr_tile`) or carved into tets (`tsr_tile_tets`), one
    /// call at a time; returning 0 cancels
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

/// The CLOSED_PLANAR contours of the ROI named `roi` (UTF-8) in the DICOM
/// RT structure set `path`: one slice per distinct position along the
/// patient axis the contours are flat along (z for axial planning), points
/// in that slice's frame (mm), keyhole contours split into outer contour
/// and hole where their channel repeats a point. Tile it with
/// `TSR_TILE_ORIENTATION_FROM_NESTING` (RT contours carry no reliable
/// winding). Files without the Part 10 header are read as Implicit VR
/// Little Endian data sets.
///
/// On success `*out` receives a stack to release with
/// `tsr_polygon_stack_free`. Errors: `TSR_ERROR_NULL_ARGUMENT`,
/// `TSR_ERROR_IO` (unreadable or not DICOM), `TSR_ERROR_INVALID_ARGUMENT`
/// (not a structure set; no ROI of that name, the message listing the
/// names; no closed contours; an OPEN_PLANAR contour or one not flat along
/// a patient axis, naming it), `TSR_ERROR_OUT_OF_MEMORY`. `*out` is
/// untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_polygon_stack_from_rtstruct(
    path: *const c_char,
    roi: *const c_char,
    out: *mut *mut tsr_polygon_stack,
) -> tsr_status {
    guard(|| {
        let path = arg_path(path, "path")?;
        let roi = arg_str(roi, "roi")?;
        let out = arg_mut(out, "out")?;
        give_stack(out, tessera::io::rtstruct::read_roi(path, roi)?);
        Ok(())
    })
}

/// The triangle surface through the closed contours of `stack` (contour
/// tiling; `options` may be NULL). The contours are checked first: closed,
/// simple, of nonzero area, not meeting others of their slice, slices in
/// increasing position; nested contours alternate outer boundaries and
/// holes. Contours of adjacent slices correspond when they bound the same
/// kind of region and their own regions (interior less the contours
/// directly inside) overlap. Each group of corresponding contours is joined
/// by one band of least area; where a group branches (one to many, many to
/// many), the contours of a side are first joined into one ring by bridges
/// lifted into the slab, with a saddle patch under each bridge. A region
/// with no partner across a slab is roofed at mid-slab; the regions of the
/// first and last slices with contours are capped flat (or roofed
/// `options.end_roof` beyond them). The surface is
/// closed, oriented outward, every contour edge is one of its edges and its
/// triangles stay between adjacent slices; `tsr_tile_check` verifies that
/// and that no two triangles intersect.
///
/// On success `*out` receives a surface to release with `tsr_surface_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (bad
/// contours, naming the slice and contour; fewer than two slices with
/// contours and `end_roof` 0; a negative or non-finite `end_roof`; a bad
/// `options.struct_size` or orientation),
/// `TSR_ERROR_CANCELLED`, `TSR_ERROR_OUT_OF_MEMORY`. `*out` is untouched
/// on error.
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
        let options = TileOptions {
            end_roof: o.end_roof,
        };
        let surface = CProgress::lend(progress.as_ref(), |p| {
            tile_with_progress(&sections, &options, p)
        })?;
        give_surface(out, surface);
        Ok(())
    })
}

/// What `tsr_tile_check` found. Flags are 1 (yes) or 0 (no).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct tsr_tile_checks {
    pub vertices: usize,
    pub triangles: usize,
    /// Every edge bounds exactly two triangles.
    pub closed: u32,
    /// No edge bounds more than two triangles.
    pub edge_manifold: u32,
    /// Every shared edge is run in opposite directions by its triangles.
    pub oriented: u32,
    /// 1 when all the checks pass and the volume is positive.
    pub passed: u32,
    /// V − E + F: 2 per sphere-like part, 0 per torus.
    pub euler_characteristic: i64,
    /// Pairs of triangles that meet outside their shared vertices and edge,
    /// decided exactly (counted up to 1000).
    pub self_intersections: usize,
    /// Edges of the input contours that are not surface edges.
    pub missing_contour_edges: usize,
    /// Triangles with vertices strictly on both sides of a slice plane.
    pub crossing_triangles: usize,
    /// Enclosed volume, world units cubed (positive when facing out).
    pub volume: f64,
    /// Surface area, world units squared.
    pub area: f64,
}

impl From<SurfaceChecks> for tsr_tile_checks {
    fn from(c: SurfaceChecks) -> Self {
        tsr_tile_checks {
            vertices: c.vertices,
            triangles: c.triangles,
            closed: c.closed.into(),
            edge_manifold: c.edge_manifold.into(),
            oriented: c.oriented.into(),
            passed: c.passed().into(),
            euler_characteristic: c.euler_characteristic,
            self_intersections: c.self_intersections,
            missing_contour_edges: c.missing_contour_edges,
            crossing_triangles: c.crossing_triangles,
            volume: c.volume,
            area: c.area,
        }
    }
}

/// Checks the surface `mesh` as a tiling of `stack` (whose
/// contours are read as `tsr_tile` reads them, with `orientation`, a
/// `TSR_TILE_ORIENTATION_*`): closed, edge-manifold, consistently
/// oriented, free of self-intersections (exact predicates), every contour
/// edge a surface edge (contour points matched to vertices by exact
/// position) and no triangle across a slice plane. Any surface can be
/// checked, a reference tiler's too; faces that are not triangles are
/// fanned from their first vertex.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (bad
/// contours as for `tsr_tile`, a bad orientation),
/// `TSR_ERROR_OUT_OF_MEMORY`. `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_tile_check(
    mesh: *const tsr_surface,
    stack: *const tsr_polygon_stack,
    orientation: u32,
    out: *mut tsr_tile_checks,
) -> tsr_status {
    guard(|| {
        let m = surface_ref(mesh)?;
        let s = stack_ref(stack)?;
        let orientation = orientation_from_c(orientation, "orientation is")?;
        let out = arg_mut(out, "out")?;
        *out = check_surface(m, &Sections::new(s, orientation)?)?.into();
        Ok(())
    })
}

/// The tetrahedral mesh of the solid that `surface`, `tsr_tile`'s output
/// for `stack` (with the same `options`; NULL: the defaults), bounds
/// (Meshing II): the solid is cut by the slice planes into one polyhedron
/// per slab, each slice region triangulated once for the slabs on both
/// sides, and every slab carved by an advancing front whose tets take their
/// fourth vertex from the slab's own vertices, best first by volume over
/// longest edge cubed and the notes' weight factor; Steiner points are
/// added inside only where no vertex can close what remains. The mesh's
/// vertices are the surface's (same ids) followed by the Steiner points;
/// its boundary is the surface, triangle for triangle, and its volume the
/// surface's. `tsr_tile_tet_check` verifies that.
///
/// On success `*out` receives a mesh to release with `tsr_tetmesh_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (bad
/// contours as for `tsr_tile`; a surface that is not their tiling, or
/// whose triangles intersect within a slab, naming the slab),
/// `TSR_ERROR_INTERNAL` (a slab that cannot be carved), `TSR_ERROR_CANCELLED`,
/// `TSR_ERROR_OUT_OF_MEMORY`. `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_tile_tets(
    stack: *const tsr_polygon_stack,
    surface: *const tsr_surface,
    options: *const tsr_tile_options,
    out: *mut *mut tsr_tetmesh,
) -> tsr_status {
    guard(|| {
        let s = stack_ref(stack)?;
        arg_ref(surface, "surface")?;
        let m = surface_ref(surface)?;
        let (o, progress) = read_progress_options(options, "options")?;
        let orientation = orientation_from_c(o.orientation, "options.orientation is")?;
        let out = arg_mut(out, "out")?;
        let sections = Sections::new(s, orientation)?;
        let tets = CProgress::lend(progress.as_ref(), |p| {
            tetrahedralize_with_progress(&sections, m, p)
        })?;
        give_mesh(out, tets.mesh);
        Ok(())
    })
}

/// What `tsr_tile_tet_check` found. Flags are 1 (yes) or 0 (no).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct tsr_tile_tet_checks {
    pub vertices: usize,
    pub tets: usize,
    /// Mesh vertices beyond the surface's.
    pub steiner_points: usize,
    /// Tets whose orientation is not positive (exact predicate).
    pub inverted: usize,
    /// The mesh's boundary triangles are the surface's (same vertex ids and
    /// orientation, each once).
    pub boundary_is_surface: u32,
    /// 1 when no tet is inverted, the boundary is the surface and the
    /// volumes agree to a relative 1e-9.
    pub passed: u32,
    /// Sum of the tet volumes, world units cubed.
    pub volume: f64,
    /// The volume the surface encloses.
    pub surface_volume: f64,
    /// Smallest and largest dihedral angle, degrees.
    pub min_dihedral: f64,
    pub max_dihedral: f64,
}

impl From<TetChecks> for tsr_tile_tet_checks {
    fn from(c: TetChecks) -> Self {
        tsr_tile_tet_checks {
            vertices: c.vertices,
            tets: c.tets,
            steiner_points: c.steiner_points,
            inverted: c.inverted,
            boundary_is_surface: c.boundary_is_surface.into(),
            passed: c.passed().into(),
            volume: c.volume,
            surface_volume: c.surface_volume,
            min_dihedral: c.quality.min_dihedral.min,
            max_dihedral: c.quality.max_dihedral.max,
        }
    }
}

/// Checks the tet mesh `mesh` as a tetrahedralization of `surface` whose
/// vertices come first (`tsr_tile_tets`' output, or another mesher's that
/// keeps the boundary, TetGen's with `Y`): no inverted tet, boundary = the
/// surface, volume = the surface's; the vertices beyond the surface's are
/// counted as Steiner points.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_OUT_OF_MEMORY`. `*out` is
/// untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_tile_tet_check(
    surface: *const tsr_surface,
    mesh: *const tsr_tetmesh,
    out: *mut tsr_tile_tet_checks,
) -> tsr_status {
    guard(|| {
        arg_ref(surface, "surface")?;
        let s = surface_ref(surface)?;
        let m = mesh_ref(mesh)?;
        let out = arg_mut(out, "out")?;
        *out = check_tets(s, m)?.into();
        Ok(())
    })
}
