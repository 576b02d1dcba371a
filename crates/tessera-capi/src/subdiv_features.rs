//! C function for feature tagging: creases and corners from a
//! dihedral-angle threshold, as input for `tsr_subdiv_tags`.

use super::subdiv::base_from_c;
use super::{arg_mut, arg_points, arg_slice_mut, guard, tsr_status};
use tessera::subdiv::tag_features;
use tessera::surface::SurfaceMesh;
use tessera::Error;

/// Tags the sharp features of a polygon mesh (positions, `offsets` and
/// `indices` as for `tsr_subdivide_catmark`): every interior edge whose two
/// face normals (Newell's method) are more than `angle_degrees` apart, and
/// every vertex where three or more such edges meet or where two meet and
/// the feature line turns by more than `angle_degrees`. All of them are
/// meant to be infinitely sharp: give each `TSR_SHARPNESS_INFINITE` in
/// `tsr_subdiv_tags`.
///
/// Outputs are caller-allocated with a size query: `*n_creases` and
/// `*n_corners` receive the counts. `crease_vertices` receives 2 vertex
/// indices per crease (ordered by the pair (smaller, larger)) and holds
/// `crease_capacity` creases; `corner_vertices` receives the corner
/// vertices in increasing order and holds `corner_capacity`. Pass both
/// arrays NULL to query the counts only (capacities are then ignored).
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (bad
/// faces or offsets, non-finite positions, `angle_degrees` not in
/// [0, 180], only one of the arrays NULL, a capacity below its count).
/// Nothing is written on error.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn tsr_subdiv_tag_features(
    positions: *const f64,
    n_vertices: usize,
    offsets: *const usize,
    n_faces: usize,
    indices: *const u32,
    angle_degrees: f64,
    crease_vertices: *mut u32,
    crease_capacity: usize,
    n_creases: *mut usize,
    corner_vertices: *mut u32,
    corner_capacity: usize,
    n_corners: *mut usize,
) -> tsr_status {
    guard(|| {
        let positions = arg_points(positions, n_vertices, "positions")?;
        // SAFETY: the caller's arguments, as documented.
        let base = unsafe { base_from_c(n_vertices, offsets, n_faces, indices) }?;
        let n_creases = arg_mut(n_creases, "n_creases")?;
        let n_corners = arg_mut(n_corners, "n_corners")?;
        let query = match (crease_vertices.is_null(), corner_vertices.is_null()) {
            (true, true) => true,
            (false, false) => false,
            _ => {
                return Err(Error::invalid(
                    "crease_vertices and corner_vertices must both be NULL (a count query) or both be arrays",
                ))
            }
        };
        let mesh = SurfaceMesh::from_parts(
            positions.to_vec(),
            base.offsets.to_vec(),
            base.indices.to_vec(),
        )?;
        let tags = tag_features(&mesh, angle_degrees)?;
        let (nc, nk) = (tags.creases.len(), tags.corners.len());
        if !query {
            if crease_capacity < nc || corner_capacity < nk {
                return Err(Error::invalid(format!(
                    "capacities {crease_capacity} creases and {corner_capacity} corners are below the {nc} and {nk} found (pass NULL arrays to query)"
                )));
            }
            let creases = arg_slice_mut(crease_vertices, 2 * nc, "crease_vertices")?;
            let corners = arg_slice_mut(corner_vertices, nk, "corner_vertices")?;
            for (out, (pair, _)) in creases.chunks_exact_mut(2).zip(&tags.creases) {
                out.copy_from_slice(pair);
            }
            for (out, (v, _)) in corners.iter_mut().zip(&tags.corners) {
                *out = *v;
            }
        }
        *n_creases = nc;
        *n_corners = nk;
        Ok(())
    })
}
