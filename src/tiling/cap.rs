//! Caps: the flat triangulation of a region of one slice (an outer contour
//! minus the holes directly inside it), closing the surface where there is
//! no material beyond the slice. A constrained Delaunay triangulation of
//! the region's contours (`spade`, exact predicates) with the triangles
//! outside the region dropped: every contour edge is a cap edge, and no
//! vertex is added.

use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use super::planar::{side, Point, Side};
use crate::{Error, Result};

/// The triangles of the region bounded by `rings[0]` (the outer contour,
/// counter-clockwise) and `rings[1..]` (its holes, clockwise), as indices
/// into the rings' vertices numbered ring after ring, counter-clockwise.
pub fn cap(rings: &[&[Point]]) -> Result<Vec<[usize; 3]>> {
    let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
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
    let inside = |p: Point| {
        side(rings[0], p) == Side::Inside && rings[1..].iter().all(|h| side(h, p) == Side::Outside)
    };
    Ok(cdt
        .inner_faces()
        .filter_map(|f| {
            let [a, b, c] = f.positions();
            let mid = [(a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0];
            inside(mid).then(|| f.vertices().map(|v| v.fix().index()))
        })
        .collect())
}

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
}
