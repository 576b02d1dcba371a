//! Exact planar predicates on slice contours (Shewchuk's adaptive
//! orientation from `robust`): segment contacts and point-in-polygon, so
//! that the topological decisions of tiling never depend on rounding.

use robust::{orient2d, Coord};

/// A point of a slice, `(u, v)` in its frame.
pub type Point = [f64; 2];

/// Positive when (a, b, c) turn counter-clockwise, negative clockwise, zero
/// when collinear. Exact.
#[inline]
pub fn orient(a: Point, b: Point, c: Point) -> f64 {
    let p = |q: Point| Coord { x: q[0], y: q[1] };
    orient2d(p(a), p(b), p(c))
}

/// Whether `p`, collinear with the segment (a, b), lies in its closed box
/// (so on the segment).
#[inline]
fn within(a: Point, b: Point, p: Point) -> bool {
    p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// Whether `p` lies on the closed segment (a, b).
pub fn on_segment(a: Point, b: Point, p: Point) -> bool {
    orient(a, b, p) == 0.0 && within(a, b, p)
}

/// How two closed segments meet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contact {
    /// No common point.
    None,
    /// One common point interior to both: they cross.
    Cross,
    /// A common point that is an endpoint of one of them (or a collinear
    /// overlap): they touch.
    Touch,
}

/// How the segments (a, b) and (c, d) meet. Exact.
pub fn contact(a: Point, b: Point, c: Point, d: Point) -> Contact {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return Contact::Cross;
    }
    let touches = (o1 == 0.0 && within(a, b, c))
        || (o2 == 0.0 && within(a, b, d))
        || (o3 == 0.0 && within(c, d, a))
        || (o4 == 0.0 && within(c, d, b));
    if touches {
        Contact::Touch
    } else {
        Contact::None
    }
}

/// Where `p` lies with respect to the closed polygon `ring`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Inside,
    Outside,
    Boundary,
}

/// Where `p` lies with respect to the polygon `ring` (its vertices in
/// order, closed implicitly), by the crossing number with exact
/// orientation tests; any orientation of the ring.
pub fn side(ring: &[Point], p: Point) -> Side {
    let mut inside = false;
    for (i, &a) in ring.iter().enumerate() {
        let b = ring[(i + 1) % ring.len()];
        if on_segment(a, b, p) {
            return Side::Boundary;
        }
        // Half-open rule on v: the edge counts when it spans p's v, and p
        // lies left of the upward edge (right of the downward one).
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let o = orient(a, b, p);
            if (o > 0.0) == (b[1] > a[1]) {
                inside = !inside;
            }
        }
    }
    if inside {
        Side::Inside
    } else {
        Side::Outside
    }
}

/// Twice the signed area of the polygon `ring` (positive counter-clockwise),
/// by the shoelace formula about its first vertex (rounded).
pub fn twice_area(ring: &[Point]) -> f64 {
    let o = ring[0];
    (1..ring.len().saturating_sub(1))
        .map(|i| {
            let (a, b) = (ring[i], ring[i + 1]);
            (a[0] - o[0]) * (b[1] - o[1]) - (b[0] - o[0]) * (a[1] - o[1])
        })
        .sum()
}

/// The bounding box `[lower, upper]` of `points` (non-empty).
pub fn bounds(points: &[Point]) -> [Point; 2] {
    points.iter().fold([points[0], points[0]], |[lo, hi], p| {
        [
            [lo[0].min(p[0]), lo[1].min(p[1])],
            [hi[0].max(p[0]), hi[1].max(p[1])],
        ]
    })
}

/// Whether two boxes share a point.
pub fn boxes_meet(a: &[Point; 2], b: &[Point; 2]) -> bool {
    a[0][0] <= b[1][0] && b[0][0] <= a[1][0] && a[0][1] <= b[1][1] && b[0][1] <= a[1][1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contacts_of_segments() {
        let (a, b) = ([0.0, 0.0], [2.0, 2.0]);
        assert_eq!(contact(a, b, [0.0, 2.0], [2.0, 0.0]), Contact::Cross);
        assert_eq!(contact(a, b, [1.0, 1.0], [3.0, 0.0]), Contact::Touch);
        assert_eq!(contact(a, b, [1.0, 1.0], [3.0, 3.0]), Contact::Touch);
        assert_eq!(contact(a, b, [3.0, 3.0], [4.0, 4.0]), Contact::None);
        assert_eq!(contact(a, b, [0.0, 1.0], [1.0, 2.0]), Contact::None);
        // Exactness: a point a hair off the diagonal does not touch it.
        let off = [1.0, 1.0 + f64::EPSILON];
        assert_eq!(contact(a, b, off, [0.0, 3.0]), Contact::None);
    }

    #[test]
    fn sides_of_a_square_with_a_notch() {
        // Counter-clockwise, notch down into the top edge.
        let ring = [
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 4.0],
            [3.0, 4.0],
            [2.0, 1.0],
            [1.0, 4.0],
            [0.0, 4.0],
        ];
        assert_eq!(side(&ring, [0.5, 0.5]), Side::Inside);
        assert_eq!(side(&ring, [2.0, 3.0]), Side::Outside);
        assert_eq!(side(&ring, [2.0, 1.0]), Side::Boundary);
        assert_eq!(side(&ring, [4.0, 2.0]), Side::Boundary);
        assert_eq!(side(&ring, [5.0, 0.0]), Side::Outside);
        // A ray through a vertex (v = 4 passes the two top corners).
        assert_eq!(side(&ring, [-1.0, 4.0]), Side::Outside);
        assert_eq!(side(&ring, [0.5, 1.0]), Side::Inside);
        let reversed: Vec<_> = ring.iter().rev().copied().collect();
        assert_eq!(side(&reversed, [0.5, 0.5]), Side::Inside);
        assert_eq!(twice_area(&ring), 2.0 * (16.0 - 3.0));
        assert_eq!(twice_area(&reversed), -2.0 * 13.0);
    }
}
