//! C functions for hexahedral meshes and MLCS volumetric subdivision:
//! creation, arrays, attributes, Jacobians, boundary, tags, subdivision and
//! the standard shapes.

use crate::c_options;
use crate::handle::Handle;
use crate::handle::{free_function, mesh_getter};
use crate::handle::{load_function, save_function};
use crate::read_progress_options;
use crate::write_out;
use std::ffi::CString;
use tessera::attributes::NamedArray;
use tessera::memory::try_copy;

use super::surface::{give_surface, tsr_surface};
use super::tet::write_counted;
use super::{
    arg_cells, arg_mut, arg_points, arg_ref, arg_slice, arg_slice_mut, guard, read_options,
    tsr_progress_fn, tsr_status, CProgress,
};
use crate::attributes::{attribute_functions, c_names};
use tessera::hex::{hex_block, hex_l_block, hex_ring, HexMesh};
use tessera::subdiv::{hex_vertex_dimensions, subdivide_hex_with_progress, HexTags, MlcsOptions};
use tessera::{Error, Result};

/// Opaque handle to a validated hexahedral mesh: vertex positions (double
/// x y z, world units), hexes as 8 vertex indices (`uint32_t`, 0-based) in
/// VTK_HEXAHEDRON order (the bottom quad 0 1 2 3 counter-clockwise seen
/// from above, then the top quad 4 5 6 7 above it), every corner Jacobian
/// positive, every face shared by at most two hexes, and named per-vertex
/// double attributes that subdivision carries along.
///
/// Thread safety: functions taking a `const tsr_hexmesh *` may be called
/// concurrently; `tsr_hexmesh_add_attribute` must not run concurrently with
/// any other call on the same mesh.
#[allow(non_camel_case_types)]
pub struct tsr_hexmesh {
    mesh: HexMesh,
    names: Vec<CString>,
}

impl tsr_hexmesh {
    fn new(mesh: HexMesh) -> Self {
        let names = c_names(mesh.attributes());
        tsr_hexmesh { mesh, names }
    }
}

fn hex_ref<'a>(mesh: *const tsr_hexmesh) -> Result<&'a HexMesh> {
    tsr_hexmesh::borrow(mesh, "mesh").map(|m| &m.mesh)
}

/// Hands a new mesh to the caller (release it with `tsr_hexmesh_free`).
fn give_hexmesh(out: &mut *mut tsr_hexmesh, mesh: HexMesh) {
    *out = Handle::into_raw(tsr_hexmesh::new(mesh));
}

fn give_tagset(out: &mut *mut tsr_hex_tagset, tags: HexTags) {
    *out = Handle::into_raw(tsr_hex_tagset(tags));
}

/// Creates a mesh by copying `n_vertices` positions (3·n_vertices finite
/// doubles) and `n_hexes` hexes (8·n_hexes vertex indices in VTK_HEXAHEDRON
/// order), then validating and linking it in O(n_vertices + n_hexes).
///
/// On success `*out` receives a mesh to release with `tsr_hexmesh_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (no
/// hexes, counts that overflow, 2³² − 1 vertices or more, a non-finite
/// position, an index out of range, a hex repeating a vertex);
/// `TSR_ERROR_DEGENERATE` (an inverted or degenerate hex, a face shared by
/// three or more hexes or covered twice from the same side); the message
/// names the first offending vertex or hex. `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_hexmesh_create(
    positions: *const f64,
    n_vertices: usize,
    hexes: *const u32,
    n_hexes: usize,
    out: *mut *mut tsr_hexmesh,
) -> tsr_status {
    guard(|| {
        let positions = arg_points(positions, n_vertices, "positions")?;
        let hexes = arg_cells::<8>(hexes, n_hexes, "hexes")?;
        let out = arg_mut(out, "out")?;
        if n_hexes == 0 {
            return Err(Error::invalid(
                "n_hexes is 0: a mesh needs at least one hex",
            ));
        }
        if n_vertices >= u32::MAX as usize {
            return Err(Error::invalid(format!(
                "{n_vertices} vertices: at most {} are supported",
                u32::MAX - 1
            )));
        }
        let mesh = HexMesh::new(try_copy(positions, "positions")?, try_copy(hexes, "hexes")?)?;
        give_hexmesh(out, mesh);
        Ok(())
    })
}

free_function! {
    /// Releases a mesh. NULL is accepted and ignored.
    fn tsr_hexmesh_free(mesh: tsr_hexmesh)
}

mesh_getter! {
    /// Writes the vertex and hex counts; either out-pointer may be NULL.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT` (mesh).
    fn tsr_hexmesh_counts(mesh: tsr_hexmesh) {
        n_vertices: usize = mesh.num_vertices(),
        n_hexes: usize = mesh.num_hexes(),
    }
}

/// Copies the positions into the caller's `positions` array of `capacity`
/// vertices (3·capacity doubles); `*count` receives the vertex count. Pass
/// `positions` = NULL to query the count.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT` (mesh, count),
/// `TSR_ERROR_INVALID_ARGUMENT` (`capacity` too small; nothing is written).
#[no_mangle]
pub unsafe extern "C" fn tsr_hexmesh_positions(
    mesh: *const tsr_hexmesh,
    positions: *mut f64,
    capacity: usize,
    count: *mut usize,
) -> tsr_status {
    guard(|| {
        let m = hex_ref(mesh)?;
        write_counted(m.positions(), positions.cast(), capacity, count)
    })
}

/// Copies the hexes (8 indices each, VTK_HEXAHEDRON order) into the
/// caller's `hexes` array of `capacity` hexes (8·capacity `uint32_t`);
/// `*count` receives the hex count. Pass `hexes` = NULL to query the count.
///
/// Errors: as `tsr_hexmesh_positions`.
#[no_mangle]
pub unsafe extern "C" fn tsr_hexmesh_hexes(
    mesh: *const tsr_hexmesh,
    hexes: *mut u32,
    capacity: usize,
    count: *mut usize,
) -> tsr_status {
    guard(|| {
        let m = hex_ref(mesh)?;
        write_counted(m.hexes(), hexes.cast(), capacity, count)
    })
}

attribute_functions!(
    tsr_hexmesh,
    append(mesh, name, values) => mesh.add_attribute(NamedArray { name: name.to_owned(), values }),
    /// Adds a per-vertex attribute by copying `count` finite doubles (`count`
    /// must equal the vertex count) under `name` (UTF-8, NUL-terminated, not
    /// empty, not yet used); `*index` (may be NULL) receives its index.
    /// Subdivision interpolates it with the weights of the positions.
    /// Attribute arrays already borrowed stay valid.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT` (mesh, name, values with a nonzero
    /// count), `TSR_ERROR_INVALID_ARGUMENT` (wrong count, a non-finite value,
    /// a name empty, used or not UTF-8). The mesh is unchanged on error.
    tsr_hexmesh_add_attribute,
    tsr_hexmesh_num_attributes,
    tsr_hexmesh_attribute,
    tsr_hexmesh_attribute_index,
);

/// Writes the smallest corner Jacobian over all hexes to `*out`: the triple
/// product of the three edges leaving a corner along the parametric +x, +y,
/// +z directions (world units cubed; vtkMeshQuality's corner Jacobians,
/// unnormalised). Positive for a valid mesh. Computed in parallel.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`.
#[no_mangle]
pub unsafe extern "C" fn tsr_hexmesh_min_jacobian(
    mesh: *const tsr_hexmesh,
    out: *mut f64,
) -> tsr_status {
    guard(|| write_out(out, hex_ref(mesh)?.min_jacobian(), "out"))
}

/// The boundary as a quad surface: every face with one hex, once,
/// counter-clockwise seen from outside, on the vertices the boundary uses,
/// renumbered in increasing order of their mesh index (see
/// `tsr_hexmesh_boundary_vertices`), with the attributes restricted to
/// them. On success `*out` receives a surface to release with
/// `tsr_surface_free`.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_OUT_OF_MEMORY`. `*out` is
/// untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_hexmesh_boundary(
    mesh: *const tsr_hexmesh,
    out: *mut *mut tsr_surface,
) -> tsr_status {
    guard(|| {
        let m = hex_ref(mesh)?;
        let out = arg_mut(out, "out")?;
        let (surface, _) = m.boundary()?;
        give_surface(out, surface);
        Ok(())
    })
}

/// The mesh index of each vertex of `tsr_hexmesh_boundary`'s surface
/// (increasing) into the caller's `vertices` array of `capacity` entries;
/// `*count` receives their number. Pass `vertices` = NULL to query it.
///
/// Errors: as `tsr_hexmesh_positions`.
#[no_mangle]
pub unsafe extern "C" fn tsr_hexmesh_boundary_vertices(
    mesh: *const tsr_hexmesh,
    vertices: *mut u32,
    capacity: usize,
    count: *mut usize,
) -> tsr_status {
    guard(|| {
        let m = hex_ref(mesh)?;
        write_counted(&m.boundary()?.1, vertices, capacity, count)
    })
}

/// Sharp features for MLCS, by vertex indices of the mesh to subdivide.
/// Any array may be NULL when its count is 0.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct tsr_hex_tags {
    /// Corners: `n_corners` vertices that stay put (dimension 0).
    pub n_corners: usize,
    pub corners: *const u32,
    /// Crease edges (dimension 1): `2·n_edges` indices, each pair a hex edge.
    pub n_edges: usize,
    pub edges: *const u32,
    /// Crease faces (dimension 2): `4·n_faces` indices, each quadruple (in
    /// any order) a hex face.
    pub n_faces: usize,
    pub faces: *const u32,
}

c_options! {
    /// Options for `tsr_hexmesh_subdivide`. Fill with
    /// `tsr_mlcs_options_default()`.
    pub struct tsr_mlcs_options;
    /// The default MLCS options: smoothing on, no feature angle.
    fn tsr_mlcs_options_default;
    first 16;
    {
        /// Nonzero (default): centroid smoothing after each split (MLCS); 0:
        /// plain multi-linear subdivision.
        smooth: u32 = 1,
        /// Boundary edges whose two faces' normals differ by more than this
        /// angle (degrees, in (0, 180)) become crease edges; 0 (default): none.
        feature_angle: f64 = 0.0,
    }
    /// `tsr_hexmesh_subdivide` only: called (when not NULL) with
    /// `progress_user` and the fraction of levels done, from any thread, one
    /// call at a time; returning 0 cancels (`TSR_ERROR_CANCELLED`, nothing
    /// written). Structs from before this field get no progress.
    progress;
}

fn mlcs_options_from_c(p: *const tsr_mlcs_options) -> Result<MlcsOptions> {
    Ok(mlcs_options(&read_options(p, "options")?))
}

/// The MLCS options of a checked options struct.
fn mlcs_options(o: &tsr_mlcs_options) -> MlcsOptions {
    MlcsOptions {
        feature_angle: (o.feature_angle != 0.0).then_some(o.feature_angle),
        smooth: o.smooth != 0,
    }
}

fn hex_tags_from_c(p: *const tsr_hex_tags) -> Result<HexTags> {
    if p.is_null() {
        return Ok(HexTags::default());
    }
    let t = arg_ref(p, "tags")?;
    let times = |n: usize, k: usize, what: &str| {
        n.checked_mul(k)
            .ok_or_else(|| Error::invalid(format!("tags.{what} ({n}) overflows")))
    };
    let corners = arg_slice(t.corners, t.n_corners, "tags.corners")?;
    times(t.n_edges, 2, "n_edges")?;
    times(t.n_faces, 4, "n_faces")?;
    let edges = arg_slice(t.edges.cast::<[u32; 2]>(), t.n_edges, "tags.edges")?;
    let faces = arg_slice(t.faces.cast::<[u32; 4]>(), t.n_faces, "tags.faces")?;
    Ok(HexTags {
        corners: try_copy(corners, "corner tags")?,
        edges: try_copy(edges, "edge tags")?,
        faces: try_copy(faces, "face tags")?,
    })
}

/// Subdivides `mesh` `levels` times by MLCS (Bajaj, Schaefer, Warren & Xu):
/// each level splits every hex into 8 (new vertices at edge midpoints,
/// face and cell centroids), then moves each vertex of dimension d to the
/// average of the centroids of its incident d-cells of dimension d.
/// Boundary faces have dimension 2; crease edges (tagged, or at more than
/// `options.feature_angle` between boundary faces, or bordering crease
/// sheets) 1; corners (tagged, or where crease edges end or meet) 0 and
/// stay put. `tags` and `options` may be NULL (none; the defaults).
/// Attributes are subdivided with the weights of the positions. Runs on
/// Tessera's pool; the result is the same bit for bit whatever the thread
/// count.
///
/// The result numbers vertices level by level: the previous level's, then
/// edge midpoints, face centres, cell centres; hex 8·h + c of a level is
/// the child of hex h at its corner c. On success `*out` receives it
/// (release with `tsr_hexmesh_free`); `levels` 0 gives a copy.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (tags
/// naming a vertex, edge or face the mesh lacks, counts that overflow,
/// a feature angle outside [0, 180) or NaN, a bad `struct_size`);
/// `TSR_ERROR_OUT_OF_MEMORY` (the result would exceed 32-bit indices or the
/// machine's memory, checked before allocating). `*out` is untouched on
/// error.
#[no_mangle]
pub unsafe extern "C" fn tsr_hexmesh_subdivide(
    mesh: *const tsr_hexmesh,
    levels: u32,
    tags: *const tsr_hex_tags,
    options: *const tsr_mlcs_options,
    out: *mut *mut tsr_hexmesh,
) -> tsr_status {
    guard(|| {
        let m = hex_ref(mesh)?;
        let tags = hex_tags_from_c(tags)?;
        let (raw, progress) = read_progress_options(options, "options")?;
        let options = mlcs_options(&raw);
        let out = arg_mut(out, "out")?;
        let result = CProgress::lend(progress.as_ref(), |p| {
            subdivide_hex_with_progress(m, levels as usize, &tags, &options, p)
        })?;
        give_hexmesh(out, result);
        Ok(())
    })
}

/// The dimension MLCS gives each vertex of `mesh` under `tags` and
/// `options` (either may be NULL, as for `tsr_hexmesh_subdivide`): 3
/// interior, 2 on a boundary or crease surface, 1 on a crease edge, 0 a
/// corner. `dimensions` receives n_vertices bytes.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (as
/// `tsr_hexmesh_subdivide`). Nothing is written on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_hexmesh_vertex_dimensions(
    mesh: *const tsr_hexmesh,
    tags: *const tsr_hex_tags,
    options: *const tsr_mlcs_options,
    dimensions: *mut u8,
) -> tsr_status {
    guard(|| {
        let m = hex_ref(mesh)?;
        let tags = hex_tags_from_c(tags)?;
        let options = mlcs_options_from_c(options)?;
        let out = arg_slice_mut(dimensions, m.num_vertices(), "dimensions")?;
        out.copy_from_slice(&hex_vertex_dimensions(m, &tags, &options)?);
        Ok(())
    })
}

/// Largest cell count of the generated shapes: their vertex count stays
/// far below 2³² − 1 and their arrays below a few GiB.
const MAX_SHAPE_CELLS: usize = 1 << 27;

fn check_cells(cells: Option<usize>, what: &str) -> Result<()> {
    match cells {
        Some(c) if c > 0 && c <= MAX_SHAPE_CELLS => Ok(()),
        _ => Err(Error::invalid(format!(
            "{what}: the cell count must be from 1 to {MAX_SHAPE_CELLS}"
        ))),
    }
}

/// A block of `nx × ny × nz` hexes of size `sx × sy × sz` (world units,
/// finite, > 0) from the origin, vertices in grid order (x fastest).
///
/// On success `*out` receives a mesh to release with `tsr_hexmesh_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (a count
/// of 0, more than 2²⁷ hexes, a size not finite and positive). `*out` is
/// untouched on error.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn tsr_hexmesh_block(
    nx: usize,
    ny: usize,
    nz: usize,
    sx: f64,
    sy: f64,
    sz: f64,
    out: *mut *mut tsr_hexmesh,
) -> tsr_status {
    guard(|| {
        let out = arg_mut(out, "out")?;
        check_cells(
            nx.checked_mul(ny)
                .and_then(|c| c.checked_mul(nz))
                .filter(|_| nx > 0 && ny > 0 && nz > 0),
            "block",
        )?;
        if ![sx, sy, sz].iter().all(|s| s.is_finite() && *s > 0.0) {
            return Err(Error::invalid(format!(
                "block cell size ({sx}, {sy}, {sz}) must be finite and positive"
            )));
        }
        give_hexmesh(out, hex_block([nx, ny, nz], [sx, sy, sz])?);
        Ok(())
    })
}

/// An L-shaped block of unit hexes: an `n × n × layers` block without its
/// `m × m` corner at large x and y (1 ≤ m < n). Its re-entrant edge makes
/// a crease with a 90° turn on the boundary.
///
/// Errors and ownership as `tsr_hexmesh_block`, and
/// `TSR_ERROR_INVALID_ARGUMENT` unless 1 ≤ m < n.
#[no_mangle]
pub unsafe extern "C" fn tsr_hexmesh_l_block(
    n: usize,
    m: usize,
    layers: usize,
    out: *mut *mut tsr_hexmesh,
) -> tsr_status {
    guard(|| {
        let out = arg_mut(out, "out")?;
        if m == 0 || m >= n {
            return Err(Error::invalid(format!(
                "L-block: the cut m = {m} must be from 1 to n - 1 (n = {n})"
            )));
        }
        check_cells(
            n.checked_mul(n).and_then(|c| c.checked_mul(layers)),
            "L-block",
        )?;
        give_hexmesh(out, hex_l_block(n, m, layers)?);
        Ok(())
    })
}

/// A ring of `sectors` (≥ 3) hexes around the z axis, `layers` unit
/// layers high: every hex has the axis segment of its layer as an edge, an
/// extraordinary edge of valence `sectors`; cross-sections are kites
/// reaching the unit circle.
///
/// Errors and ownership as `tsr_hexmesh_block`, and
/// `TSR_ERROR_INVALID_ARGUMENT` for fewer than 3 sectors.
#[no_mangle]
pub unsafe extern "C" fn tsr_hexmesh_ring(
    sectors: usize,
    layers: usize,
    out: *mut *mut tsr_hexmesh,
) -> tsr_status {
    guard(|| {
        let out = arg_mut(out, "out")?;
        if sectors < 3 {
            return Err(Error::invalid(format!(
                "ring: {sectors} sectors, at least 3 are needed"
            )));
        }
        check_cells(sectors.checked_mul(layers), "ring")?;
        give_hexmesh(out, hex_ring(sectors, layers)?);
        Ok(())
    })
}

load_function! {
    /// Reads a VTK legacy unstructured grid of VTK_HEXAHEDRON cells (ASCII or
    /// BINARY, the ≤ 4.2 and 5.x cell layouts); one-component POINT_DATA arrays
    /// become attributes. The mesh is validated as by `tsr_hexmesh_create`.
    ///
    /// On success `*out` receives a mesh to release with `tsr_hexmesh_free`.
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (empty or
    /// non-UTF-8 path), `TSR_ERROR_IO` (missing or unreadable file),
    /// `TSR_ERROR_PARSE` (malformed file, cells of another type; the message
    /// names the file and line), and the errors of `tsr_hexmesh_create` (e.g.
    /// `TSR_ERROR_DEGENERATE` for an inverted hex). `*out` is untouched on error.
    fn tsr_hexmesh_read_vtk() -> tsr_hexmesh = tessera::io::read_hex_vtk, give_hexmesh;
}

save_function! {
    /// Writes the mesh as an ASCII VTK legacy (4.2) unstructured grid: double
    /// points in shortest round-trip form (read back bit for bit), cell type 12,
    /// attributes as POINT_DATA.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (path),
    /// `TSR_ERROR_IO`.
    fn tsr_hexmesh_write_vtk(mesh: tsr_hexmesh = hex_ref) = tessera::io::write_hex_vtk;
}

save_function! {
    /// Writes the boundary (as `tsr_hexmesh_boundary`: outward quads on the
    /// boundary vertices) as an OBJ file.
    ///
    /// Errors: as `tsr_hexmesh_write_vtk`.
    fn tsr_hexmesh_write_boundary_obj(mesh: tsr_hexmesh = hex_ref) = tessera::io::write_hex_boundary_obj;
}

/// Opaque handle to MLCS tags read from a file; `tsr_hex_tagset_view`
/// lends them as a `tsr_hex_tags` to pass to `tsr_hexmesh_subdivide`.
/// Immutable: may be used from several threads at once.
#[allow(non_camel_case_types)]
pub struct tsr_hex_tagset(HexTags);

load_function! {
    /// Reads a tags file: one record per line, 0-based vertex indices,
    /// `corner v`, `edge a b` or `face a b c d`; `#` starts a comment, blank
    /// lines are skipped. Only the syntax is checked here: whether the tags
    /// name vertices, edges and faces of a mesh is checked by
    /// `tsr_hexmesh_subdivide`.
    ///
    /// On success `*out` receives a tag set to release with
    /// `tsr_hex_tagset_free`. Errors: `TSR_ERROR_NULL_ARGUMENT`,
    /// `TSR_ERROR_INVALID_ARGUMENT` (path), `TSR_ERROR_IO`, `TSR_ERROR_PARSE`
    /// (the message names the file and line). `*out` is untouched on error.
    fn tsr_hex_tags_read() -> tsr_hex_tagset = tessera::io::read_hex_tags, give_tagset;
}

/// Fills `*out` with a view of the tag set's arrays (in file order),
/// owned by the set and valid until it is freed.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`.
#[no_mangle]
pub unsafe extern "C" fn tsr_hex_tagset_view(
    tags: *const tsr_hex_tagset,
    out: *mut tsr_hex_tags,
) -> tsr_status {
    guard(|| {
        let t = &arg_ref(tags, "tags")?.0;
        let out = arg_mut(out, "out")?;
        let ptr = |empty: bool, p: *const u32| if empty { std::ptr::null() } else { p };
        *out = tsr_hex_tags {
            n_corners: t.corners.len(),
            corners: ptr(t.corners.is_empty(), t.corners.as_ptr()),
            n_edges: t.edges.len(),
            edges: ptr(t.edges.is_empty(), t.edges.as_ptr().cast()),
            n_faces: t.faces.len(),
            faces: ptr(t.faces.is_empty(), t.faces.as_ptr().cast()),
        };
        Ok(())
    })
}

free_function! {
    /// Releases a tag set. NULL is accepted and ignored.
    fn tsr_hex_tagset_free(tags: tsr_hex_tagset)
}
