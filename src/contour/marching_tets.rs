//! Marching tetrahedra: the isosurface of a per-vertex scalar on a
//! [`TetMesh`], linear in each tet, with one shared vertex per crossed
//! edge, so the surface is closed wherever the level set does not reach
//! the mesh boundary.
//!
//! Above, below and orientation follow the [module conventions](super): a
//! vertex equal to iso counts as below (the surface passes through it and
//! its edges' crossings coincide there), and triangles face out of the
//! region above iso, towards decreasing values. A tet with one vertex on
//! one side gives a triangle, two and two a quad (two triangles).

use crate::attributes::NamedArray;
use rayon::prelude::*;

use crate::progress::{Callback, Progress};
use crate::surface::SurfaceMesh;
use crate::tet::{TetMesh, FACE_VERTICES};
use crate::Result;

/// Tets per unit of progress (and per parallel task).
const TET_CHUNK: usize = 4096;

/// The isosurface at `iso` of vertex attribute `attr` of `mesh`, with
/// per-vertex normals (minus the normalised volume-weighted vertex
/// gradients, interpolated along each edge, so they agree with the
/// triangles' facing; zero where the gradient vanishes) and
/// every attribute of the mesh interpolated to the surface vertices.
/// Vertices are ordered by the crossed edge (lower vertex, higher vertex),
/// triangles by tet: deterministic for any thread count. (Mesh attributes
/// are finite, so there are no NaN samples to skip.) An iso-value outside
/// the range gives an empty mesh. Errors: `InvalidArgument` for a bad
/// attribute index or a non-finite `iso`.
pub fn marching_tetrahedra(mesh: &TetMesh, attr: usize, iso: f64) -> Result<SurfaceMesh> {
    marching_tetrahedra_with_progress(mesh, attr, iso, None)
}

/// [`marching_tetrahedra`], reporting to `progress` (see
/// [`crate::progress`]) the fraction of its two passes over blocks of tets
/// done (the last report, 1, follows the vertices); when it asks to cancel,
/// the work stops and the call fails with `Cancelled`.
pub fn marching_tetrahedra_with_progress(
    mesh: &TetMesh,
    attr: usize,
    iso: f64,
    progress: Option<Callback<'_>>,
) -> Result<SurfaceMesh> {
    let values = mesh.attribute(attr)?;
    if !iso.is_finite() {
        return Err(crate::Error::invalid(format!(
            "iso-value {iso} is not finite"
        )));
    }
    let above = |v: u32| values[v as usize] > iso;
    let crossed = |t: &[u32; 4]| {
        let t = *t;
        EDGES
            .iter()
            .filter(move |&&(i, j)| above(t[i]) != above(t[j]))
            .map(move |&(i, j)| key(t[i], t[j]))
    };
    let blocks = mesh.tets().len().div_ceil(TET_CHUNK) as u64;
    let progress = Progress::new(2 * blocks + 1, progress);
    let (edges, triangles) = crate::parallel::install(|| -> Result<_> {
        let edges: Vec<Vec<u64>> = mesh
            .tets()
            .par_chunks(TET_CHUNK)
            .map(|c| {
                let e: Vec<u64> = c.iter().flat_map(&crossed).collect();
                progress.advance(1).map(|()| e)
            })
            .collect::<Result<_>>()?;
        let mut edges = edges.concat();
        edges.par_sort_unstable();
        edges.dedup();
        let id = |a: u32, b: u32| {
            edges
                .binary_search(&key(a, b))
                .expect("every crossed edge is listed") as u32
        };
        let triangles: Vec<Vec<[u32; 3]>> = mesh
            .tets()
            .par_chunks(TET_CHUNK)
            .map(|c| {
                let t: Vec<[u32; 3]> = c
                    .iter()
                    .flat_map(|t| tet_triangles(t, &above, &id))
                    .collect();
                progress.advance(1).map(|()| t)
            })
            .collect::<Result<_>>()?;
        Ok((edges, triangles.concat()))
    })??;
    // Crossing points, from the lower vertex of each edge.
    let crossing = |e: u64| {
        let (a, b) = ((e >> 32) as usize, e as u32 as usize);
        let t = (iso - values[a]) / (values[b] - values[a]);
        (a, b, t)
    };
    let lerp3 =
        |p: [f64; 3], q: [f64; 3], t: f64| std::array::from_fn(|k| p[k] + t * (q[k] - p[k]));
    let points = mesh.points();
    let positions: Vec<[f64; 3]> = edges
        .iter()
        .map(|&e| {
            let (a, b, t) = crossing(e);
            lerp3(points[a], points[b], t)
        })
        .collect();
    // Directions only: the gradients in mesh units, which neither overflow
    // on a mesh of subnormal size nor underflow on one 1e300 across, each
    // rescaled by a power of two before it is normalised.
    let (gradients, _) = mesh.scaled_vertex_gradients(attr)?;
    let normals = edges
        .iter()
        .map(|&e| {
            let (a, b, t) = crossing(e);
            let g = lerp3(gradients[a], gradients[b], t);
            let largest = crate::vec3::norm_inf(g);
            if largest > 0.0 {
                let g = crate::pow2::ldexp3(g, crate::pow2::normalising(largest));
                let len = crate::vec3::dot(g, g).sqrt();
                g.map(|x| -x / len)
            } else {
                [0.0; 3]
            }
        })
        .collect();
    let mut surface = SurfaceMesh::from_faces(positions, triangles)?.with_normals(normals)?;
    for a in mesh.attributes() {
        let values = edges
            .iter()
            .map(|&e| {
                let (i, j, t) = crossing(e);
                a.values[i] + t * (a.values[j] - a.values[i])
            })
            .collect();
        surface.add_attribute(NamedArray {
            name: a.name.clone(),
            values,
        })?;
    }
    progress.advance(1)?;
    Ok(surface)
}

/// The six edges of a tet as local vertex pairs.
const EDGES: [(usize, usize); 6] = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];

/// An undirected edge as (lower vertex, higher vertex) in one integer.
fn key(a: u32, b: u32) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    (u64::from(lo) << 32) | u64::from(hi)
}

/// The 0, 1 or 2 triangles of positive tet `t`, facing towards the below
/// side, with `id(a, b)` the surface vertex on edge a–b.
fn tet_triangles(
    t: &[u32; 4],
    above: &impl Fn(u32) -> bool,
    id: &impl Fn(u32, u32) -> u32,
) -> impl Iterator<Item = [u32; 3]> {
    let up: [bool; 4] = t.map(above);
    let count = up.iter().filter(|&&u| u).count();
    let e = |i: usize, j: usize| id(t[i], t[j]);
    let mut out = [[0; 3]; 2];
    let n = match count {
        1 | 3 => {
            // The lone vertex k; the face opposite it, (b, c, d), faces away
            // from k (outward of a positive tet), and so does the triangle
            // parallel to it: towards the below side when k is above.
            let k = (0..4)
                .find(|&k| up[k] == (count == 1))
                .expect("a lone vertex");
            let [b, c, d] = FACE_VERTICES[k].map(|l| e(k, l));
            out[0] = if count == 1 { [b, c, d] } else { [b, d, c] };
            1
        }
        2 => {
            // (a, b) below and (c, d) above as an even permutation of the
            // tet: the quad ac, bc, bd, ad faces towards a and b.
            let mut p = [0, 1, 2, 3];
            p.sort_by_key(|&k| up[k]);
            if !is_even(p) {
                p.swap(2, 3);
            }
            let [a, b, c, d] = p;
            let (ac, bc, bd, ad) = (e(a, c), e(b, c), e(b, d), e(a, d));
            out = [[ac, bc, bd], [ac, bd, ad]];
            2
        }
        _ => 0,
    };
    out.into_iter().take(n)
}

/// Whether a permutation of 0..4 is even.
fn is_even(p: [usize; 4]) -> bool {
    let inversions = (0..4)
        .flat_map(|i| (i + 1..4).map(move |j| (i, j)))
        .filter(|&(i, j)| p[i] > p[j])
        .count();
    inversions % 2 == 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permutation_parity() {
        assert!(is_even([0, 1, 2, 3]));
        assert!(!is_even([1, 0, 2, 3]));
        assert!(is_even([1, 0, 3, 2]));
        assert!(is_even([2, 3, 0, 1]));
        assert!(!is_even([0, 1, 3, 2]));
    }
}
