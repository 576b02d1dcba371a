//! C functions for polygon surface meshes: creation, arrays, normals,
//! attributes, topology, area, volume, bounds, triangulation and files.

use crate::handle::Handle;
use crate::handle::{free_function, mesh_getter};
use crate::handle::{load_function, save_function};
use crate::write_out;
use crate::{arg_cells, arg_offsets};
use std::ffi::CString;
use tessera::attributes::NamedArray;
use tessera::memory::try_copy;

use super::{arg_mut, arg_points, arg_slice, arg_slice_mut, guard, tsr_status};
use crate::attributes::{attribute_functions, c_names};
use tessera::surface::SurfaceMesh;
use tessera::{Error, Result};

/// Opaque handle to a polygon surface mesh: vertex positions (double x y z,
/// world units), faces of 3 or more vertices stored compactly (face `i` is
/// `indices[offsets[i] .. offsets[i+1]]`, offsets as `size_t`, indices as
/// 0-based `uint32_t`), counter-clockwise seen from outside, optional
/// per-vertex normals (3 doubles each, not necessarily unit length) and
/// named per-vertex double attributes. Faces never repeat a vertex and every
/// index is below the vertex count; positions and normals are finite.
///
/// Thread safety: functions taking a `const tsr_surface *` may be called
/// concurrently; `tsr_surface_set_normals` and `tsr_surface_add_attribute`
/// must not run concurrently with any other call on the same mesh.
#[allow(non_camel_case_types)]
pub struct tsr_surface {
    pub(crate) mesh: SurfaceMesh,
    names: Vec<CString>,
}

impl tsr_surface {
    pub(crate) fn new(mesh: SurfaceMesh) -> Self {
        let names = c_names(mesh.attributes());
        tsr_surface { mesh, names }
    }
}

/// The mesh behind a handle argument named `mesh` (NULL is an error).
pub(crate) fn surface_ref<'a>(mesh: *const tsr_surface) -> Result<&'a SurfaceMesh> {
    tsr_surface::borrow(mesh, "mesh").map(|m| &m.mesh)
}

/// Hands a new surface to the caller (release it with `tsr_surface_free`).
pub(crate) fn give_surface(out: &mut *mut tsr_surface, mesh: SurfaceMesh) {
    *out = Handle::into_raw(tsr_surface::new(mesh));
}

/// Counts and flags describing the topology of a surface (see
/// `tsr_surface_topology`). Counts are over the faces' edges and the
/// vertices faces use.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct tsr_topology {
    /// Vertices used by at least one face (unused vertices are not counted).
    pub vertices: usize,
    /// Undirected edges.
    pub edges: usize,
    /// Faces.
    pub faces: usize,
    /// Edges used by exactly one face.
    pub boundary_edges: usize,
    /// Edges used by three faces or more.
    pub non_manifold_edges: usize,
    /// Edges shared by two faces that run along them in the same direction.
    pub inconsistent_edges: usize,
    /// V − E + F over `vertices`, `edges`, `faces`: 2 for a sphere, 0 for a
    /// torus, 1 for a disc.
    pub euler_characteristic: i64,
    /// 1 when every edge is used by at most two faces, else 0.
    pub edge_manifold: u32,
    /// 1 when every edge is used by exactly two faces, else 0.
    pub closed: u32,
    /// 1 when every edge shared by two faces is run in opposite directions
    /// by them and no edge has three faces or more, else 0.
    pub oriented: u32,
}

/// Creates a mesh by copying `n_vertices` positions (3·n_vertices finite
/// doubles), `n_faces + 1` face offsets (`size_t`, starting at 0,
/// non-decreasing, each face at least 3 vertices long) and the
/// `face_offsets[n_faces]` vertex indices they delimit (0-based `uint32_t`).
/// An empty mesh (no vertices, no faces) is valid; `positions` may be NULL
/// when `n_vertices` is 0, `face_offsets` when `n_faces` is 0 (and `indices`
/// when there are no indices).
///
/// On success `*out` receives a mesh to release with `tsr_surface_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (sizes
/// that overflow, more than 2³² − 1 vertices, offsets not starting at 0 or
/// decreasing, a face of fewer than 3 vertices, an index out of range, a
/// face repeating a vertex, a non-finite position; the message names the
/// first offending face or vertex); `TSR_ERROR_OUT_OF_MEMORY`. `*out` is
/// untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_surface_create(
    positions: *const f64,
    n_vertices: usize,
    face_offsets: *const usize,
    indices: *const u32,
    n_faces: usize,
    out: *mut *mut tsr_surface,
) -> tsr_status {
    guard(|| {
        let positions = arg_points(positions, n_vertices, "positions")?;
        check_vertex_count(n_vertices)?;
        let offsets = arg_offsets(face_offsets, n_faces, "face_offsets")?;
        check_face_sizes(offsets)?;
        let indices = arg_slice(indices, offsets[n_faces], "indices")?;
        let out = arg_mut(out, "out")?;
        let mesh = SurfaceMesh::from_parts(
            try_copy(positions, "positions")?,
            try_copy(offsets, "face offsets")?,
            try_copy(indices, "indices")?,
        )?;
        give_surface(out, mesh);
        Ok(())
    })
}

fn check_vertex_count(n: usize) -> Result<()> {
    match n as u64 <= u32::MAX as u64 {
        true => Ok(()),
        false => Err(Error::invalid(format!(
            "{n} vertices do not fit 32-bit indices (at most 2^32 - 1)"
        ))),
    }
}

/// Offsets (from 0) that grow by at least 3 per face: checked before the
/// index array (whose length is the last offset) is touched.
fn check_face_sizes(offsets: &[usize]) -> Result<()> {
    for (i, w) in offsets.windows(2).enumerate() {
        if w[1] < w[0] || w[1] - w[0] < 3 {
            return Err(Error::invalid(format!(
                "face {i} has offsets {} .. {}: bad offsets, a face needs at least 3 vertices",
                w[0], w[1]
            )));
        }
    }
    Ok(())
}

/// Creates a triangle mesh by copying `n_vertices` positions (3·n_vertices
/// finite doubles) and `n_triangles` triangles (3·n_triangles 0-based
/// `uint32_t`, counter-clockwise seen from outside). `positions` may be
/// NULL when `n_vertices` is 0, `triangles` when `n_triangles` is 0.
///
/// On success `*out` receives a mesh to release with `tsr_surface_free`.
/// Errors: as `tsr_surface_create` (`TSR_ERROR_NULL_ARGUMENT`,
/// `TSR_ERROR_INVALID_ARGUMENT` for overflowing sizes, an index out of
/// range, a repeated vertex in a triangle, a non-finite position;
/// `TSR_ERROR_OUT_OF_MEMORY`). `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_surface_create_triangles(
    positions: *const f64,
    n_vertices: usize,
    triangles: *const u32,
    n_triangles: usize,
    out: *mut *mut tsr_surface,
) -> tsr_status {
    guard(|| {
        let positions = arg_points(positions, n_vertices, "positions")?;
        check_vertex_count(n_vertices)?;
        let indices = arg_cells::<3>(triangles, n_triangles, "triangles")?.as_flattened();
        let out = arg_mut(out, "out")?;
        let mut offsets = Vec::new();
        offsets
            .try_reserve_exact(n_triangles + 1)
            .map_err(|_| Error::out_of_memory("cannot allocate the face offsets"))?;
        offsets.extend((0..=n_triangles).map(|t| 3 * t));
        let mesh = SurfaceMesh::from_parts(
            try_copy(positions, "positions")?,
            offsets,
            try_copy(indices, "triangles")?,
        )?;
        give_surface(out, mesh);
        Ok(())
    })
}

free_function! {
    /// Releases a mesh. NULL is accepted and ignored.
    fn tsr_surface_free(mesh: tsr_surface)
}

mesh_getter! {
    /// Writes the vertex count, the face count and the number of vertex
    /// indices (`offsets[n_faces]`, the length of the index array); any of the
    /// three out-pointers may be NULL.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT` (mesh).
    fn tsr_surface_counts(mesh: tsr_surface) {
        n_vertices: usize = mesh.num_vertices(),
        n_faces: usize = mesh.num_faces(),
        n_indices: usize = mesh.indices().len(),
    }
}

mesh_getter! {
    /// Borrows the mesh's arrays: `positions` (3·n_vertices doubles),
    /// `offsets` (n_faces + 1 `size_t`, from 0 to n_indices), `indices`
    /// (n_indices `uint32_t`) and `normals` (3·n_vertices doubles, or NULL when
    /// the mesh has none). Any out-pointer may be NULL. The arrays belong to the
    /// mesh and stay valid until it is freed; `normals` also until the next
    /// `tsr_surface_set_normals` on it.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT` (mesh).
    fn tsr_surface_arrays(mesh: tsr_surface) {
        positions: *const f64 = mesh.positions().as_ptr().cast(),
        offsets: *const usize = mesh.offsets().as_ptr(),
        indices: *const u32 = mesh.indices().as_ptr(),
        normals: *const f64 = mesh.normals().map_or(std::ptr::null(), |n| n.as_ptr().cast()),
    }
}

/// Sets the per-vertex normals by copying `count` vectors (3·count finite
/// doubles; `count` must equal the vertex count; they need not be unit
/// length), replacing any present. `normals` NULL with `count` 0 removes the
/// normals. A normals array borrowed before becomes invalid.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT` (mesh; normals with a nonzero count),
/// `TSR_ERROR_INVALID_ARGUMENT` (wrong count, a non-finite component; the
/// message names the vertex). The mesh is unchanged on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_surface_set_normals(
    mesh: *mut tsr_surface,
    normals: *const f64,
    count: usize,
) -> tsr_status {
    guard(|| {
        let m = tsr_surface::borrow_mut(mesh, "mesh")?;
        if normals.is_null() && count == 0 {
            return m.mesh.set_normals(None);
        }
        let normals = try_copy(arg_points(normals, count, "normals")?, "normals")?;
        m.mesh.set_normals(Some(normals))
    })
}

attribute_functions!(
    tsr_surface,
    append(mesh, name, values) => mesh.add_attribute(NamedArray { name: name.to_owned(), values }),
    /// Adds a per-vertex attribute by copying `count` doubles (`count` must
    /// equal the vertex count; any values, NaN included, though VTK files carry
    /// finite ones only) under `name` (UTF-8, NUL-terminated, not yet used by
    /// the mesh); `*index` (may be NULL) receives its index. Attribute arrays
    /// already borrowed stay valid.
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT` (mesh, name, values with a nonzero
    /// count), `TSR_ERROR_INVALID_ARGUMENT` (wrong count, a name already used or
    /// not UTF-8). The mesh is unchanged on error.
    tsr_surface_add_attribute,
    tsr_surface_num_attributes,
    tsr_surface_attribute,
    tsr_surface_attribute_index,
);

/// Computes the mesh's topology (edge table: O(n log n) in the number of
/// face corners) into `*out`.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`.
#[no_mangle]
pub unsafe extern "C" fn tsr_surface_topology(
    mesh: *const tsr_surface,
    out: *mut tsr_topology,
) -> tsr_status {
    guard(|| {
        let m = surface_ref(mesh)?;
        let out = arg_mut(out, "out")?;
        let t = m.topology();
        *out = tsr_topology {
            vertices: t.vertices,
            edges: t.edges,
            faces: t.faces,
            boundary_edges: t.boundary_edges,
            non_manifold_edges: t.non_manifold_edges,
            inconsistent_edges: t.inconsistent_edges,
            euler_characteristic: t.euler_characteristic(),
            edge_manifold: t.is_edge_manifold().into(),
            closed: t.is_closed().into(),
            oriented: t.is_consistently_oriented().into(),
        };
        Ok(())
    })
}

/// Writes the total area (square world units) of the fan triangulation of
/// the faces (each face split from its first vertex: exact for planar convex
/// faces); 0 for a mesh without faces.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`.
#[no_mangle]
pub unsafe extern "C" fn tsr_surface_area(mesh: *const tsr_surface, area: *mut f64) -> tsr_status {
    guard(|| write_out(area, surface_ref(mesh)?.area(), "area"))
}

/// Writes the signed volume (cubic world units) the surface encloses, by
/// the divergence theorem over the fan triangles (Σ det[a, b, c] / 6):
/// positive for a closed surface oriented outward. For an open surface the
/// value depends on where the origin is (check `tsr_surface_topology`).
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`.
#[no_mangle]
pub unsafe extern "C" fn tsr_surface_volume(
    mesh: *const tsr_surface,
    volume: *mut f64,
) -> tsr_status {
    guard(|| write_out(volume, surface_ref(mesh)?.volume(), "volume"))
}

/// Writes the axis-aligned bounding box of all vertices (faces' or not) to
/// `bounds` (6 doubles: min x, min y, min z, max x, max y, max z; world
/// units).
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_DEGENERATE` (the mesh has
/// no vertices; nothing is written).
#[no_mangle]
pub unsafe extern "C" fn tsr_surface_bounds(
    mesh: *const tsr_surface,
    bounds: *mut f64,
) -> tsr_status {
    guard(|| {
        let m = surface_ref(mesh)?;
        let bounds = arg_slice_mut(bounds, 6, "bounds")?;
        let [lo, hi] = m.bounding_box().ok_or_else(|| {
            Error::new(
                tessera::ErrorKind::Degenerate,
                "the mesh has no vertices, so no bounding box",
            )
        })?;
        bounds[..3].copy_from_slice(&lo);
        bounds[3..].copy_from_slice(&hi);
        Ok(())
    })
}

/// Creates a new mesh with every face replaced by its fan triangulation
/// (v0, vk, vk+1) for k = 1 … n−2, face after face, orientation kept; the
/// positions, normals and attributes are copied. `mesh` is unchanged.
///
/// On success `*out` receives a mesh to release with `tsr_surface_free`.
/// Errors: `TSR_ERROR_NULL_ARGUMENT`. `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_surface_triangulate(
    mesh: *const tsr_surface,
    out: *mut *mut tsr_surface,
) -> tsr_status {
    guard(|| {
        let m = surface_ref(mesh)?;
        let out = arg_mut(out, "out")?;
        give_surface(out, m.triangulated());
        Ok(())
    })
}

load_function! {
    /// Loads a surface mesh, choosing the format by extension
    /// (case-insensitive): `.obj` (Wavefront; positions, per-vertex normals when
    /// consistent, polygons), `.ply` (ASCII, binary little or big endian;
    /// positions, `nx ny nz` normals, other vertex scalars as attributes,
    /// polygons), `.off` (plain `OFF` only; `COFF`, `NOFF`, `4OFF` … are refused),
    /// `.vtk` (VTK legacy `POLYDATA`, ASCII or BINARY, versions up to 4.2 and
    /// 5.x: `POLYGONS`, `TRIANGLE_STRIPS` split into triangles, point `SCALARS`
    /// as attributes, `NORMALS`) or `.stl` (ASCII or binary; corners with equal
    /// coordinates merged into shared vertices).
    ///
    /// On success `*out` receives a mesh to release with `tsr_surface_free`.
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (unknown
    /// extension, a path that is not UTF-8), `TSR_ERROR_IO` (missing or
    /// unreadable file), `TSR_ERROR_PARSE` (malformed file, an index out of
    /// range, a non-finite coordinate; the message names the file and the line
    /// or byte offset). `*out` is untouched on error.
    fn tsr_surface_load() -> tsr_surface = tessera::io::surface::read_surface, give_surface;
}

save_function! {
    /// Writes the mesh, choosing the format by extension (case-insensitive):
    /// `.ply` binary little endian (doubles: positions bit for bit, normals,
    /// attributes as `double` properties), `.obj` (positions and normals as
    /// round-trip text; no attributes), `.off` (positions and faces), `.vtk`
    /// (VTK legacy 4.2 ASCII `POLYDATA`, round-trip text: positions, polygons,
    /// attributes as `SCALARS`, `NORMALS`) or `.stl` (binary; faces
    /// fan-triangulated, positions rounded to float, no normals or attributes).
    ///
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (unknown
    /// extension; an attribute name the format cannot hold, e.g. with spaces
    /// for PLY and VTK; a non-finite attribute value for VTK), `TSR_ERROR_IO`.
    fn tsr_surface_save(mesh: tsr_surface = surface_ref) = tessera::io::surface::write_surface;
}

#[cfg(test)]
mod tests {
    use super::super::tsr_status::*;
    use super::*;
    use tessera::surface::shapes::cube;

    /// The unit cube through `tsr_surface_create`.
    fn cube_handle() -> *mut tsr_surface {
        let c = cube();
        let mut m = std::ptr::null_mut();
        let s = unsafe {
            tsr_surface_create(
                c.positions().as_ptr().cast(),
                c.num_vertices(),
                c.offsets().as_ptr(),
                c.indices().as_ptr(),
                c.num_faces(),
                &mut m,
            )
        };
        assert_eq!(s, TSR_OK);
        m
    }

    #[test]
    fn cube_topology_area_volume_bounds() {
        let m = cube_handle();
        let mut t = std::mem::MaybeUninit::<tsr_topology>::uninit();
        let (mut area, mut volume, mut bounds) = (0.0, 0.0, [9.0; 6]);
        unsafe {
            assert_eq!(tsr_surface_topology(m, t.as_mut_ptr()), TSR_OK);
            assert_eq!(tsr_surface_area(m, &mut area), TSR_OK);
            assert_eq!(tsr_surface_volume(m, &mut volume), TSR_OK);
            assert_eq!(tsr_surface_bounds(m, bounds.as_mut_ptr()), TSR_OK);
        }
        let t = unsafe { t.assume_init() };
        assert_eq!(
            (t.vertices, t.edges, t.faces, t.euler_characteristic),
            (8, 12, 6, 2)
        );
        assert_eq!((t.edge_manifold, t.closed, t.oriented), (1, 1, 1));
        assert_eq!((area, volume), (6.0, 1.0));
        assert_eq!(bounds, [0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        let mut tri = std::ptr::null_mut();
        let (mut nv, mut nf, mut ni) = (0, 0, 0);
        unsafe {
            assert_eq!(tsr_surface_triangulate(m, &mut tri), TSR_OK);
            assert_eq!(tsr_surface_counts(tri, &mut nv, &mut nf, &mut ni), TSR_OK);
            tsr_surface_free(tri);
            tsr_surface_free(m);
            tsr_surface_free(std::ptr::null_mut());
        }
        assert_eq!((nv, nf, ni), (8, 12, 36));
    }

    #[test]
    fn failures_leave_outputs_untouched() {
        let sentinel = 0x5e47 as *mut tsr_surface;
        let mut out = sentinel;
        let p = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, f64::NAN];
        let s =
            unsafe { tsr_surface_create_triangles(p.as_ptr(), 3, [0, 1, 2].as_ptr(), 1, &mut out) };
        assert_eq!((s, out), (TSR_ERROR_INVALID_ARGUMENT, sentinel));
        let s = unsafe {
            tsr_surface_create(p.as_ptr(), 2, [1, 4].as_ptr(), [0; 4].as_ptr(), 1, &mut out)
        };
        assert_eq!((s, out), (TSR_ERROR_INVALID_ARGUMENT, sentinel));
        let s = unsafe { tsr_surface_load(c"/nonexistent/m.ply".as_ptr(), &mut out) };
        assert_eq!((s, out), (TSR_ERROR_IO, sentinel));
        let m = cube_handle();
        let mut b = [7.0; 6];
        let s = unsafe { tsr_surface_bounds(std::ptr::null(), b.as_mut_ptr()) };
        assert_eq!((s, b), (TSR_ERROR_NULL_ARGUMENT, [7.0; 6]));
        let n = [0.0; 21];
        let s = unsafe { tsr_surface_set_normals(m, n.as_ptr(), 7) };
        assert_eq!(s, TSR_ERROR_INVALID_ARGUMENT);
        let mut normals = [1.0f64].as_ptr();
        let s = unsafe {
            tsr_surface_arrays(
                m,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                &mut normals,
            )
        };
        assert_eq!((s, normals), (TSR_OK, std::ptr::null()));
        unsafe { tsr_surface_free(m) };
    }

    #[test]
    fn attributes_and_files_round_trip() {
        let m = cube_handle();
        let values: Vec<f64> = (0..8).map(|i| i as f64 / 3.0).collect();
        let mut index = 9;
        let dir = std::env::temp_dir().join(format!("tessera-capi-{}-surface", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = CString::new(dir.join("c.ply").to_str().unwrap()).unwrap();
        let mut r = std::ptr::null_mut();
        unsafe {
            let name = c"third";
            let s = tsr_surface_add_attribute(m, name.as_ptr(), values.as_ptr(), 8, &mut index);
            assert_eq!((s, index), (TSR_OK, 0));
            let s = tsr_surface_add_attribute(m, name.as_ptr(), values.as_ptr(), 8, &mut index);
            assert_eq!(s, TSR_ERROR_INVALID_ARGUMENT);
            assert_eq!(tsr_surface_save(m, path.as_ptr()), TSR_OK);
            assert_eq!(tsr_surface_load(path.as_ptr(), &mut r), TSR_OK);
            let (mut name_out, mut v) = (std::ptr::null(), std::ptr::null());
            assert_eq!(tsr_surface_attribute(r, 0, &mut name_out, &mut v), TSR_OK);
            assert_eq!(std::ffi::CStr::from_ptr(name_out), name);
            assert_eq!(std::slice::from_raw_parts(v, 8), &values[..]);
            assert_eq!(
                tsr_surface_attribute_index(r, name.as_ptr(), &mut index),
                TSR_OK
            );
            assert_eq!(index, 0);
            assert_eq!((*r).mesh.positions(), cube().positions());
            tsr_surface_free(r);
            tsr_surface_free(m);
        }
    }
}
