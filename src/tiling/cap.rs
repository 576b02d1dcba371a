//! Caps: the flat triangulation of a region of one slice (an outer contour
//! minus the holes directly inside it), closing the surface where there is
//! no material beyond the slice. A constrained Delaunay triangulation of
//! the region's contours (`spade`, exact predicates) with the triangles
//! outside the region dropped: every contour edge is a cap edge, and no
//! vertex is added. Inside and outside are told apart topologically, by
//! the parity of contour edges crossed from the unbounded face, so slivers
//! between nearly coincident contour points are classified as exactly as
//! the triangulation itself.

use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use super::planar::Point;
use crate::{Error, Result};

/// The triangles of the region bounded by `rings[0]` (the outer contour,
/// counter-clockwise) and `rings[1..]` (its holes, clockwise), as indices
/// into the rings' vertices numbered ring after ring, counter-clockwise.
pub fn cap(rings: &[&[Point]]) -> Result<Vec<[usize; 3]>> {
    // spade allocates infallibly: its vertices, half-edges and faces, and
    // the face depths here, are checked against the memory budget first.
    let vertices: usize = rings.iter().map(|r| r.len()).sum();
    crate::memory::check(vertices as u128 * BYTES_PER_VERTEX, || {
        format!("a cap of {vertices} contour points")
    })?;
    let mut cdt = Cdt::new();
    let mut first = 0;
    for ring in rings {
        let mut handles = Vec::with_capacity(ring.len());
        for (k, p) in ring.iter().enumerate() {
            let h = cdt.insert(Point2::new(p[0], p[1])).map_err(|e| {
                Error::invalid(format!("cap: point {p:?} cannot be triangulated ({e:?})"))
            })?;
            if h.index() != first + k {
                return Err(Error::invalid(format!(
                    "cap: point {p:?} repeats another vertex"
                )));
            }
            handles.push(h);
        }
        for k in 0..ring.len() {
            let (from, to) = (handles[k], handles[(k + 1) % ring.len()]);
            if cdt.try_add_constraint(from, to).is_empty() {
                return Err(Error::invalid(format!(
                    "cap: the edge from {:?} crosses another contour",
                    ring[k]
                )));
            }
        }
        first += ring.len();
    }
    // Breadth-first from the unbounded face: crossing a contour edge goes
    // one ring deeper; odd depth is inside the region (material between the
    // outer ring and its holes).
    let mut depth = vec![usize::MAX; cdt.num_all_faces()];
    let mut queue = std::collections::VecDeque::new();
    for hull in cdt.convex_hull() {
        let e = if hull.face().is_outer() {
            hull.rev()
        } else {
            hull
        };
        if let Some(f) = e.face().as_inner() {
            if depth[f.fix().index()] == usize::MAX {
                depth[f.fix().index()] = usize::from(e.is_constraint_edge());
                queue.push_back(f);
            }
        }
    }
    while let Some(f) = queue.pop_front() {
        for e in f.adjacent_edges() {
            if let Some(next) = e.rev().face().as_inner() {
                if depth[next.fix().index()] == usize::MAX {
                    depth[next.fix().index()] =
                        depth[f.fix().index()] + usize::from(e.is_constraint_edge());
                    queue.push_back(next);
                }
            }
        }
    }
    Ok(cdt
        .inner_faces()
        .filter(|f| depth[f.fix().index()] % 2 == 1)
        .map(|f| f.vertices().map(|v| v.fix().index()))
        .collect())
}

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// Memory spade's triangulation takes per vertex, with room to spare: the
/// vertex (24 bytes), about 3 edges of two half-edges and constraint data
/// (some 100 bytes), 2 faces (16) and their depths here (16).
const BYTES_PER_VERTEX: u128 = 256;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_with_a_square_hole() {
        let outer = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
        let hole = [[1.0, 1.0], [1.0, 3.0], [3.0, 3.0], [3.0, 1.0]];
        let t = cap(&[&outer, &hole]).unwrap();
        let all: Vec<Point> = outer.iter().chain(&hole).copied().collect();
        let twice: f64 = t
            .iter()
            .map(|&[a, b, c]| super::super::planar::orient(all[a], all[b], all[c]))
            .inspect(|&o| assert!(o > 0.0, "counter-clockwise"))
            .sum();
        assert_eq!(twice, 2.0 * 12.0);
        assert_eq!(t.len(), 8, "V − 2 + 2·holes triangles");
    }

    #[test]
    fn nearly_coincident_points_leave_no_sliver_out_or_in_twice() {
        // Marching squares puts two vertices 1e-16 apart where a contour
        // passes through a grid node; the cap still covers the square once.
        let ring = [
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [1.0 - 1e-16, 1.0 + 1e-16],
            [0.0, 1.0],
        ];
        let t = cap(&[&ring]).unwrap();
        assert_eq!(t.len(), 3);
        let twice: f64 = t
            .iter()
            .map(|&[a, b, c]| super::super::planar::orient(ring[a], ring[b], ring[c]))
            .inspect(|&o| assert!(o > 0.0))
            .sum();
        assert!((twice - 2.0).abs() < 1e-15);
    }
}
