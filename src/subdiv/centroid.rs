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

use super::dimension_rule::{self, Cells};
use super::{CatmarkOptions, Refiner, Tags};
use crate::surface::SurfaceMesh;
use crate::{Error, Result};

/// Subdivides `mesh` `levels` times by bilinear subdivision and centroid
/// smoothing (module documentation). Errors (`InvalidArgument`): an edge
/// used by more than two faces, and what [`Refiner::catmark`] rejects (more
/// than 2³² − 1 vertices or indices).
pub fn subdivide_centroid(mesh: &SurfaceMesh, levels: usize) -> Result<SurfaceMesh> {
    let edges = mesh.edges();
    if let Some(e) = (0..edges.len()).find(|&e| edges.uses(e).len() > 2) {
        let [a, b] = edges.edge(e);
        return Err(Error::invalid(format!(
            "centroid subdivision needs a manifold mesh: edge ({a}, {b}) has {} faces",
            edges.uses(e).len()
        )));
    }
    let refiner = Refiner::catmark(
        mesh.num_vertices(),
        mesh.offsets(),
        mesh.indices(),
        &Tags::default(),
        &CatmarkOptions::default(),
        levels,
    )?;
    let mut positions = mesh.positions().to_vec();
    for l in 1..=levels {
        let bilinear = bilinear(&refiner, l - 1, &positions);
        positions = crate::parallel::install(|| smooth(&refiner, l, &bilinear))??;
    }
    let (offsets, indices) = refiner.level(levels).surface_faces();
    SurfaceMesh::from_parts(positions, offsets, indices)
}

fn average(points: impl ExactSizeIterator<Item = [f64; 3]>) -> [f64; 3] {
    let n = points.len() as f64;
    let sum = points.fold([0.0; 3], |s, p| std::array::from_fn(|a| s[a] + p[a]));
    sum.map(|c| c / n)
}

/// The positions of level `l + 1`'s vertices after bilinear subdivision of
/// level `l` (positions `p`): old vertices, face centroids, edge midpoints.
fn bilinear(refiner: &Refiner, l: usize, p: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let level = refiner.level(l);
    let mut out = p.to_vec();
    out.reserve(level.num_faces() + level.num_edges());
    out.extend(
        (0..level.num_faces()).map(|f| average(level.face(f).iter().map(|&v| p[v as usize]))),
    );
    out.extend((0..level.num_edges()).map(|e| {
        let [a, b] = level.edge(e);
        average([p[a as usize], p[b as usize]].into_iter())
    }));
    out
}

/// Level `l`'s vertices moved by the dimension rule: a vertex on two
/// boundary edges (dimension 1) to the average of their midpoints, one on
/// none (dimension 2) to the average of its quads' centroids; one on more
/// (or on a single one) is a corner and stays.
fn smooth(refiner: &Refiner, l: usize, p: &[[f64; 3]]) -> Result<Vec<[f64; 3]>> {
    let level = refiner.level(l);
    let mut on_boundary = vec![0u32; level.num_vertices()];
    let mut boundary = Vec::new();
    for e in (0..level.num_edges()).filter(|&e| level.edge_faces.row(e).len() == 1) {
        let [a, b] = level.edge(e);
        on_boundary[a as usize] += 1;
        on_boundary[b as usize] += 1;
        boundary.extend_from_slice(&[a, b]);
    }
    let dims: Vec<u8> = on_boundary
        .iter()
        .map(|&k| match k {
            0 => 2,
            2 => 1,
            _ => 0,
        })
        .collect();
    let quads = Cells {
        dim: 2,
        arity: 4,
        vertices: &level.faces.items,
    };
    let edges = Cells {
        dim: 1,
        arity: 2,
        vertices: &boundary,
    };
    let out = dimension_rule::smooth(p.as_flattened(), 3, &dims, &[quads, edges])?;
    Ok(out.chunks_exact(3).map(|r| [r[0], r[1], r[2]]).collect())
}

#[cfg(test)]
mod tests;
