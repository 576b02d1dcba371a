//! Step 3 of tiling: which contours of adjacent slices correspond.
//!
//! The rule: a contour of slice s and a contour of slice s + 1 correspond
//! when they bound the same kind of region (both outer boundaries of
//! material, or both holes) and their own regions, projected along the
//! stack's axis onto one plane, overlap (share an open set: touching
//! boundaries do not count). A contour's own region is its interior less
//! the contours directly inside it: the material an outer boundary bounds,
//! the void a hole bounds. So an island inside a hole does not pair with the
//! outer boundary around that hole, though it lies in that boundary's
//! interior. A contour with no partner is roofed in its slab; one with
//! several partners branches. The test is exact: boundary crossings and
//! contacts are decided by exact orientation, so identical, nested and
//! edge-sharing contours are classified as the geometry says.

use super::planar::{bounds, boxes_meet, contact, on_segment, side, Contact, Point, Side};
use super::sections::{Contour, Section, Sections};

/// The corresponding pairs of every slab: entry `s` lists the pairs
/// `(contour of slice s, contour of slice s + 1)`, in increasing order.
pub fn correspondences(sections: &Sections) -> Vec<Vec<(usize, usize)>> {
    sections
        .slices()
        .windows(2)
        .map(|w| pairs(&w[0], &w[1]))
        .collect()
}

/// The corresponding pairs `(contour of lower, contour of upper)` of one
/// slab, in increasing order.
pub(crate) fn pairs(lower: &Section, upper: &Section) -> Vec<(usize, usize)> {
    let (l, u) = (&lower.contours, &upper.contours);
    let mut pairs = Vec::new();
    for (i, a) in l.iter().enumerate() {
        for (j, b) in u.iter().enumerate() {
            if a.is_outer() == b.is_outer()
                && interiors_overlap(a, b)
                && !in_a_child(l, i, b)
                && !in_a_child(u, j, a)
            {
                pairs.push((i, j));
            }
        }
    }
    pairs
}

/// Whether the interiors of two contours (of any slices, projected onto one
/// plane) overlap. Exact: the boundaries cross, or after splitting each
/// one's edges at the other's vertices some piece lies strictly inside the
/// other, or the two boundaries coincide.
pub fn interiors_overlap(a: &Contour, b: &Contour) -> bool {
    if !boxes_meet(&a.bounds, &b.bounds) {
        return false;
    }
    if boundaries_cross(a, b) {
        return true;
    }
    let ab = pieces_inside(a, b);
    if ab.inside {
        return true;
    }
    let ba = pieces_inside(b, a);
    ba.inside || (ab.all_on() && ba.all_on())
}

/// Whether `other` lies in the closed interior of one of the contours
/// directly inside `contours[c]` (so outside `c`'s own region).
fn in_a_child(contours: &[Contour], c: usize, other: &Contour) -> bool {
    contours
        .iter()
        .any(|h| h.parent == Some(c) && encloses(h, other))
}

/// Whether the closed interior of `outer` (a contour of any slice,
/// projected) holds all of `inner`. Exact.
pub fn encloses(outer: &Contour, inner: &Contour) -> bool {
    boxes_meet(&outer.bounds, &inner.bounds)
        && !boundaries_cross(inner, outer)
        && !pieces_inside(inner, outer).outside
}

fn boundaries_cross(a: &Contour, b: &Contour) -> bool {
    let b_boxes: Vec<[Point; 2]> = (0..b.points.len())
        .map(|j| {
            let (r, s) = b.edge(j);
            bounds(&[r, s])
        })
        .collect();
    (0..a.points.len()).any(|i| {
        let (p, q) = a.edge(i);
        let bi = bounds(&[p, q]);
        b_boxes.iter().enumerate().any(|(j, bj)| {
            let (r, s) = b.edge(j);
            boxes_meet(&bi, bj) && contact(p, q, r, s) == Contact::Cross
        })
    })
}

/// Where the pieces of one boundary lie with respect to another contour.
#[derive(Debug, PartialEq)]
struct Pieces {
    /// Some piece lies strictly inside.
    inside: bool,
    /// Some piece lies strictly outside.
    outside: bool,
}

impl Pieces {
    /// Every piece lies on the other's boundary.
    fn all_on(&self) -> bool {
        !self.inside && !self.outside
    }
}

/// Splits the edges of `a` at the vertices of `b` on them and classifies
/// each piece: on an edge of `b` (both ends on it), else by its midpoint
/// (no piece crosses `b`'s boundary once the boundaries do not cross).
fn pieces_inside(a: &Contour, b: &Contour) -> Pieces {
    let mut found = Pieces {
        inside: false,
        outside: false,
    };
    for i in 0..a.points.len() {
        let (p, q) = a.edge(i);
        let box_pq = bounds(&[p, q]);
        let mut cuts: Vec<Point> = b
            .points
            .iter()
            .copied()
            .filter(|&v| v != p && v != q && in_box(&box_pq, v) && on_segment(p, q, v))
            .collect();
        let d = [q[0] - p[0], q[1] - p[1]];
        cuts.sort_by(|u, v| {
            let t = |w: &Point| (w[0] - p[0]) * d[0] + (w[1] - p[1]) * d[1];
            t(u).total_cmp(&t(v))
        });
        cuts.insert(0, p);
        cuts.push(q);
        for w in cuts.windows(2) {
            let (s, t) = (w[0], w[1]);
            let on = (0..b.points.len()).any(|j| {
                let (r, u) = b.edge(j);
                on_segment(r, u, s) && on_segment(r, u, t)
            });
            if on {
                continue;
            }
            let mid = [0.5 * (s[0] + t[0]), 0.5 * (s[1] + t[1])];
            match side(&b.points, mid) {
                Side::Inside => found.inside = true,
                _ => found.outside = true,
            }
            if found.inside && found.outside {
                return found;
            }
        }
    }
    found
}

fn in_box(b: &[Point; 2], p: Point) -> bool {
    p[0] >= b[0][0] && p[0] <= b[1][0] && p[1] >= b[0][1] && p[1] <= b[1][1]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contour::{PolygonStack, Polyline, StackSlice};
    use crate::tiling::{Orientation, Sections};

    fn ring(points: &[[f64; 2]]) -> Polyline {
        Polyline {
            closed: true,
            points: points.to_vec(),
        }
    }

    fn square(c: [f64; 2], r: f64) -> Polyline {
        ring(&[
            [c[0] - r, c[1] - r],
            [c[0] + r, c[1] - r],
            [c[0] + r, c[1] + r],
            [c[0] - r, c[1] + r],
        ])
    }

    fn sections(slices: Vec<Vec<Polyline>>) -> Sections {
        let slices = slices
            .into_iter()
            .enumerate()
            .map(|(k, contours)| StackSlice {
                position: k as f64,
                contours,
            })
            .collect();
        Sections::new(
            &PolygonStack::new(2, slices).unwrap(),
            Orientation::FromNesting,
        )
        .unwrap()
    }

    /// Whether contour 0 of slice 0 and contour 0 of slice 1 overlap.
    fn overlap(a: Polyline, b: Polyline) -> bool {
        let s = sections(vec![vec![a], vec![b]]);
        interiors_overlap(&s.slices()[0].contours[0], &s.slices()[1].contours[0])
    }

    #[test]
    fn overlap_is_decided_exactly() {
        let unit = || square([0.0, 0.0], 1.0);
        // Crossing boundaries, nesting either way, identical contours.
        assert!(overlap(unit(), square([1.0, 1.0], 1.0)));
        assert!(overlap(unit(), square([0.0, 0.0], 0.25)));
        assert!(overlap(square([0.0, 0.0], 0.25), unit()));
        assert!(overlap(unit(), unit()));
        // A shared edge or corner only: no overlap.
        assert!(!overlap(unit(), square([2.0, 0.0], 1.0)));
        assert!(!overlap(unit(), square([2.0, 2.0], 1.0)));
        assert!(!overlap(
            unit(),
            square([2.0 + 2.0 * f64::EPSILON, 0.0], 1.0)
        ));
        // A hair of overlap counts.
        assert!(overlap(unit(), square([2.0 - f64::EPSILON, 0.0], 1.0)));
        // The same region with its vertices elsewhere on the boundary.
        let refined = ring(&[
            [-1.0, -1.0],
            [0.0, -1.0],
            [1.0, -1.0],
            [1.0, 1.0],
            [-1.0, 1.0],
            [-1.0, 0.0],
        ]);
        assert!(overlap(unit(), refined));
        // A triangle inside the square touching its boundary at all corners.
        let inscribed = ring(&[[-1.0, -1.0], [1.0, -1.0], [0.0, 1.0]]);
        assert!(overlap(unit(), inscribed));
        // A square whose corners lie on the edges of the other (a diamond).
        let diamond = ring(&[[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]]);
        assert!(overlap(unit(), diamond));
        // An L around the square sharing two edges, outside it.
        let l_shape = ring(&[
            [-1.0, 1.0],
            [1.0, 1.0],
            [1.0, -1.0],
            [3.0, -1.0],
            [3.0, 3.0],
            [-1.0, 3.0],
        ]);
        assert!(!overlap(unit(), l_shape));
    }

    #[test]
    fn branching_and_kinds() {
        // 1 → 2 with a hole in the lower slice that meets only the hole
        // above, and a far contour above with no partner.
        let s = sections(vec![
            vec![square([0.0, 0.0], 4.0), square([0.0, 0.0], 1.0)],
            vec![
                square([-2.0, 0.0], 1.5),
                square([2.0, 0.0], 1.5),
                square([20.0, 0.0], 1.0),
                square([2.0, 0.0], 0.5),
            ],
        ]);
        let upper = &s.slices()[1].contours;
        assert!(upper[3].depth == 1 && !upper[3].is_outer());
        // The hole below (contour 1, [-1, 1]²) overlaps the material of both
        // branches but corresponds only to holes: the hole above sits at
        // [1.5, 2.5] × [-0.5, 0.5], outside it.
        assert_eq!(correspondences(&s), vec![vec![(0, 0), (0, 1)]]);
    }

    #[test]
    fn an_island_in_a_hole_pairs_only_with_islands() {
        // Below: a frame (outer 4, hole 2) around an island of 1; above: the
        // island alone, a little larger, still inside the hole below.
        let hole = |r: f64| {
            let mut h = square([0.0, 0.0], r);
            h.points.reverse();
            h
        };
        let s = sections(vec![
            vec![square([0.0, 0.0], 4.0), hole(2.0), square([0.0, 0.0], 1.0)],
            vec![square([0.0, 0.0], 1.5)],
        ]);
        assert_eq!(s.slices()[0].contours[2].depth, 2);
        assert_eq!(correspondences(&s), vec![vec![(2, 0)]]);
        // Reaching past the hole onto the frame's material, it pairs with
        // both the frame and the island.
        let s = sections(vec![
            vec![square([0.0, 0.0], 4.0), hole(2.0), square([0.0, 0.0], 1.0)],
            vec![square([0.0, 0.0], 2.5)],
        ]);
        assert_eq!(correspondences(&s), vec![vec![(0, 0), (2, 0)]]);
    }
}
