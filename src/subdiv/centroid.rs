//! Catmull–Clark's alternate formulation (Warren & Weimer; the "linear
//! subdivision followed by averaging" of the subdivision course notes):
//! bilinear subdivision (face centroids, edge midpoints, old vertices kept,
//! every n-gon split into n quads) followed by centroid smoothing, each
//! vertex moved to the average of the centroids of its incident quads.
//!
//! Face points equal Catmull–Clark's everywhere, edge points wherever both
//! faces of the edge are quads, and vertex points become
//! ½ v + ¼ ē + ¼ f̄ (ē, f̄: the averages of the neighbours and of the face
//! centroids) instead of Catmull–Clark's ((n − 2) v + ē + f̄) / n, so the
//! two schemes agree exactly where every vertex has valence 4
//! (docs/subdiv-centroid.md derives the weights).
//!
//! Boundaries are smoothed as curves: a vertex on two boundary edges (an
//! old boundary vertex or a boundary edge's midpoint) moves to the average
//! of the midpoints of its two boundary half-edges, which gives the cubic
//! B-spline rules (¾, ⅛, ⅛ at vertices, midpoints on edges), Catmull–Clark's
//! edge-only boundary. A vertex on more than two boundary edges (where fans
//! of faces touch) stays at its bilinear position.
//!
//! Vertices and faces are numbered as [`Refiner::catmark`] numbers them
//! (children of vertices, then of faces, then of edges), whose topology
//! this scheme shares.

use super::dimension_rule::{centroid, cube_child_centroids, mean_of, polygon_child_centroids};
use super::{CatmarkOptions, Counts, Refiner, Tags};
use crate::progress::{Callback, Progress};
use crate::surface::SurfaceMesh;
use crate::{Error, Result};

/// Subdivides `mesh` `levels` times by bilinear subdivision and centroid
/// smoothing (module documentation). Errors (`InvalidArgument`): a face
/// that lists a vertex twice, an edge used by more than two faces, and
/// what [`Refiner::catmark`] rejects (more
/// than 2³² − 1 vertices or indices).
pub fn subdivide_centroid(mesh: &SurfaceMesh, levels: usize) -> Result<SurfaceMesh> {
    subdivide_centroid_with_progress(mesh, levels, None)
}

/// [`subdivide_centroid`] reporting one unit of `progress` per level (the
/// topology, then the positions); cancelling fails with `Cancelled`.
pub fn subdivide_centroid_with_progress(
    mesh: &SurfaceMesh,
    levels: usize,
    progress: Option<Callback<'_>>,
) -> Result<SurfaceMesh> {
    mesh.reject_repeated_vertices("centroid subdivision")?;
    let edges = mesh.edges();
    if let Some(e) = (0..edges.len()).find(|&e| edges.uses(e).len() > 2) {
        let [a, b] = edges.edge(e);
        return Err(Error::invalid(format!(
            "centroid subdivision needs a manifold mesh: edge ({a}, {b}) has {} faces",
            edges.uses(e).len()
        )));
    }
    // Half the work is the topology, half the positions.
    let progress = Progress::new(2 * levels as u64, progress);
    let refiner = Refiner::catmark(
        mesh.num_vertices(),
        mesh.offsets(),
        mesh.indices(),
        &Tags::default(),
        &CatmarkOptions::default(),
        levels,
    )?;
    progress.advance(levels as u64)?;
    if levels > 0 {
        // Beyond what the refiner checked: the last level built whole
        // (its surface faces are read from it) and each step's child-quad
        // centroids and positions. A quad level has 4 corners a face and
        // at most v + f edges (Euler: v − e + f ≤ 2 per component).
        let (v, f) = (
            refiner.num_vertices(levels) as u128,
            refiner.num_faces(levels) as u128,
        );
        let last = Counts {
            v,
            f,
            e: v + f,
            n: 4 * f,
        };
        crate::memory::check(last.level_bytes() + 24 * f + 48 * v, || {
            format!(
                "{levels} levels of centroid subdivision of {} faces",
                mesh.num_faces()
            )
        })?;
    }
    let mut positions = mesh.positions().to_vec();
    for l in 0..levels {
        positions = step(&refiner, l, &positions);
        progress.advance(1)?;
    }
    let (offsets, indices) = refiner.level(levels).surface_faces();
    SurfaceMesh::from_parts(positions, offsets, indices)
}

/// One step from level `l` (positions `p`) to level `l + 1`: bilinear
/// subdivision and centroid smoothing in one gather. Each new vertex takes
/// the mean of the centroids of the child cells of its dimension around it
/// (the dimension rule, as MLCS applies it): a vertex on two boundary
/// edges (dimension 1) those of the boundary edges' halves, one on none
/// (dimension 2) those of the child quads; a vertex on one or more than two
/// boundary edges is a corner and stays. Face points are the face
/// centroids, boundary edge points the midpoints.
fn step(refiner: &Refiner, l: usize, p: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let level = refiner.level(l);
    let (nv, nf) = (level.num_vertices(), level.num_faces());
    // Child quad centroids, in the faces' vertex order.
    let mut quads = vec![[0.0; 3]; level.faces.items.len()];
    for f in 0..nf {
        let s = level.faces.offsets[f] as usize;
        let face = level.face(f);
        polygon_child_centroids(p, face, &mut quads[s..s + face.len()]);
    }
    let child = |f: usize, v: u32| -> &[f64; 3] {
        let s = level.faces.offsets[f] as usize;
        &quads[s + level.face(f).iter().position(|&x| x == v).unwrap_or(0)]
    };
    let boundary = |e: u32| level.edge_faces.row(e as usize).len() == 1;
    let mut out = vec![[0.0; 3]; nv + nf + level.num_edges()];
    for (w, row) in out.iter_mut().enumerate() {
        if w < nv {
            let edges = level.vertex_edges.row(w);
            let halves: Vec<[f64; 3]> = edges
                .iter()
                .filter(|&&e| boundary(e))
                .map(|&e| {
                    let [a, b] = level.edge(e as usize);
                    let mut seg = [p[w], p[(a ^ b ^ w as u32) as usize]];
                    cube_child_centroids(&mut seg, 1);
                    seg[0]
                })
                .collect();
            let n = match halves.len() {
                0 => mean_of(
                    row,
                    level
                        .vertex_faces
                        .row(w)
                        .iter()
                        .map(|&f| child(f as usize, w as u32)),
                ),
                2 => mean_of(row, halves.iter()),
                _ => 0,
            };
            if n == 0 {
                *row = p[w];
            }
        } else if w < nv + nf {
            *row = centroid(p, level.face(w - nv));
        } else {
            let e = w - nv - nf;
            let [a, b] = level.edge(e);
            if boundary(e as u32) {
                *row = centroid(p, &[a, b]);
            } else {
                let faces = level.edge_faces.row(e).iter();
                mean_of(
                    row,
                    faces.flat_map(|&f| [child(f as usize, a), child(f as usize, b)]),
                );
            }
        }
    }
    out
}

#[cfg(test)]
mod tests;
