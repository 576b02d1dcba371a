//! Delaunay tetrahedralization by incremental Bowyer–Watson insertion in
//! BRIO/Hilbert order, with exact predicates and a symbolic perturbation for
//! degenerate (cospherical, coplanar) input: a regular grid of points gets a
//! valid tetrahedralization with no flat tet. The result is a [`TetMesh`]
//! whose boundary is the convex hull.

mod order;
mod predicates;
mod triangulation;

pub use predicates::{in_sphere, sphere_conflict};

use triangulation::{initial_tet, Inserted, Triangulation, INF};

use super::mesh::{TetMesh, BOUNDARY};
use crate::{Error, ErrorKind, Result};

/// Largest accepted coordinate magnitude: beyond it the in-sphere
/// determinant (degree 5) could overflow doubles.
pub const MAX_COORDINATE: f64 = 1e60;

/// A Delaunay tetrahedralization: the mesh (all input points, duplicates
/// unused) and the duplicates found.
#[derive(Debug)]
pub struct Delaunay {
    pub mesh: TetMesh,
    /// (duplicate, kept): input point `duplicate` equals point `kept`, which
    /// is the one the tets use.
    pub duplicates: Vec<[u32; 2]>,
}

/// Tetrahedralizes `points` (finite, |x| ≤ [`MAX_COORDINATE`]). Errors:
/// `InvalidArgument` for non-finite or too large coordinates or more than
/// 2³² − 3 points, `Degenerate` when fewer than 4 distinct points or all
/// points coplanar leave no tetrahedralization.
pub fn delaunay(points: Vec<[f64; 3]>) -> Result<Delaunay> {
    if points.len() > (u32::MAX - 2) as usize {
        return Err(Error::invalid(format!(
            "{} points: at most {} are supported",
            points.len(),
            u32::MAX - 2
        )));
    }
    if let Some(i) = points
        .iter()
        .position(|p| !p.iter().all(|c| c.is_finite() && c.abs() <= MAX_COORDINATE))
    {
        return Err(Error::invalid(format!(
            "point {i} {:?} has a coordinate that is not finite or exceeds {MAX_COORDINATE:e} in magnitude",
            points[i]
        )));
    }
    let order = crate::parallel::install(|| order::brio(&points))?;
    // Vertices are stored in insertion order: the points of neighbouring
    // tets were inserted close in time, so they are close in memory.
    let sorted: Vec<[f64; 3]> = order.iter().map(|&i| points[i as usize]).collect();
    let local: Vec<u32> = (0..sorted.len() as u32).collect();
    let Some(start) = initial_tet(&sorted, &local) else {
        let what = if points.len() < 4 {
            format!("{} points", points.len())
        } else {
            "all points are coplanar (or collinear, or equal)".to_owned()
        };
        return Err(Error::new(
            ErrorKind::Degenerate,
            format!("no tetrahedralization exists: {what}"),
        ));
    };
    let mut tri = Triangulation::new(&sorted, start, 7 * points.len() + 64);
    let mut duplicates = Vec::new();
    for i in 0..sorted.len() as u32 {
        if start.contains(&i) {
            continue;
        }
        if let Inserted::Duplicate(kept) = tri.insert(i) {
            duplicates.push([order[i as usize], order[kept as usize]]);
        }
    }
    let (mut tets, opposite) = finite_cells(&tri);
    drop(tri);
    for v in tets.iter_mut().flatten() {
        *v = order[*v as usize];
    }
    merge_to_lowest(&mut duplicates, &mut tets);
    Ok(Delaunay {
        mesh: TetMesh::from_linked(points, tets, opposite),
        duplicates,
    })
}

/// Makes the lowest index of each group of equal points the one the tets
/// use, and lists every other as (duplicate, kept), sorted.
fn merge_to_lowest(duplicates: &mut Vec<[u32; 2]>, tets: &mut [[u32; 4]]) {
    use std::collections::HashMap;
    let mut lowest: HashMap<u32, u32> = HashMap::new();
    for &[d, k] in duplicates.iter() {
        let m = lowest.entry(k).or_insert(k);
        *m = (*m).min(d);
    }
    let relabel: HashMap<u32, u32> = lowest
        .iter()
        .filter(|(k, m)| k != m)
        .map(|(&k, &m)| (k, m))
        .collect();
    if !relabel.is_empty() {
        for v in tets.iter_mut().flatten() {
            if let Some(&m) = relabel.get(v) {
                *v = m;
            }
        }
    }
    let mut out: Vec<[u32; 2]> = Vec::with_capacity(duplicates.len());
    for &[d, k] in duplicates.iter() {
        let m = lowest[&k];
        out.push(if d == m { [k, m] } else { [d, m] });
    }
    out.sort_unstable();
    *duplicates = out;
}

/// The finite cells, renumbered densely in storage order, with links to
/// infinite cells turned into boundary markers.
fn finite_cells(tri: &Triangulation) -> (Vec<[u32; 4]>, Vec<u32>) {
    let mut id = vec![u32::MAX; tri.cells.len()];
    let mut tets = Vec::new();
    for (c, cell) in tri.cells.iter().enumerate() {
        if !tri.is_dead(c) && !cell.v.contains(&INF) {
            id[c] = tets.len() as u32;
            tets.push(cell.v);
        }
    }
    let mut opposite = Vec::with_capacity(4 * tets.len());
    for (c, cell) in tri.cells.iter().enumerate() {
        if id[c] == u32::MAX {
            continue;
        }
        for g in cell.n {
            let d = id[g as usize / 4];
            opposite.push(if d == u32::MAX {
                BOUNDARY
            } else {
                4 * d + g % 4
            });
        }
    }
    (tets, opposite)
}
