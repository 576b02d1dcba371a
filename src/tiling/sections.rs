//! Step 1 of tiling: the closed contours of every slice, checked and
//! nested. A [`Sections`] holds each slice's contours as simple polygons
//! that do not meet one another, with their nesting: a contour's parent is
//! the innermost contour of its slice that contains it, and its depth
//! decides what it bounds (even depth: the outer boundary of material,
//! odd: a hole), as marching squares writes them — outer boundaries
//! counter-clockwise, holes clockwise.

use super::planar::{bounds, boxes_meet, contact, orient, side, twice_area, Contact, Point, Side};
use crate::contour::PolygonStack;
use crate::error::Num;
use crate::{Error, Result};

/// How the orientation of the input contours is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Orientation {
    /// The contours' winding must agree with their nesting (outer
    /// boundaries counter-clockwise, holes clockwise): a contour that does
    /// not is an error. Marching squares and Tessera's stacks are written so.
    #[default]
    Checked,
    /// The nesting alone decides, and each contour is reversed where its
    /// winding disagrees (sources that do not orient their contours, such as
    /// DICOM RT structure sets).
    FromNesting,
}

/// One contour of a slice: a simple polygon, oriented by its role.
#[derive(Debug, Clone, PartialEq)]
pub struct Contour {
    /// The vertices in order, closed implicitly (no repeated last point):
    /// counter-clockwise for even depth, clockwise for odd.
    pub points: Vec<Point>,
    /// The innermost contour of the same slice that contains this one.
    pub parent: Option<usize>,
    /// The number of contours of the slice that contain this one.
    pub depth: usize,
    /// Twice the signed area (positive counter-clockwise).
    pub twice_area: f64,
    /// The bounding box `[lower, upper]`.
    pub bounds: [Point; 2],
}

impl Contour {
    /// Whether this contour bounds material from outside (even depth) rather
    /// than a hole.
    pub fn is_outer(&self) -> bool {
        self.depth.is_multiple_of(2)
    }

    /// The segment from vertex `i` to the next.
    pub fn edge(&self, i: usize) -> (Point, Point) {
        (self.points[i], self.points[(i + 1) % self.points.len()])
    }
}

/// One slice of a [`Sections`].
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Position along the stack's axis, world units.
    pub position: f64,
    pub contours: Vec<Contour>,
}

/// The checked, nested contours of a stack of slices: the input of tiling.
#[derive(Debug, Clone, PartialEq)]
pub struct Sections {
    axis: usize,
    slices: Vec<Section>,
}

impl Sections {
    /// Checks and nests the contours of `stack`. Consecutive repeated
    /// points (and a last point equal to the first) are dropped. Errors
    /// (`InvalidArgument`, naming the slice and contour): no slice; slices
    /// not in strictly increasing position; an open contour; a contour of
    /// fewer than 3 distinct points, of zero area, or that meets itself;
    /// two contours of a slice that meet; with [`Orientation::Checked`], a
    /// contour whose winding disagrees with its nesting.
    pub fn new(stack: &PolygonStack, orientation: Orientation) -> Result<Self> {
        let input = stack.slices();
        if input.is_empty() {
            return Err(Error::invalid("the stack has no slices"));
        }
        if let Some(s) = (1..input.len()).find(|&s| input[s].position <= input[s - 1].position) {
            return Err(Error::invalid(format!(
                "slice {s} at {} does not follow slice {} at {}: positions must increase",
                Num(input[s].position),
                s - 1,
                Num(input[s - 1].position)
            )));
        }
        let slices = input
            .iter()
            .enumerate()
            .map(|(s, slice)| {
                let rings = slice
                    .contours
                    .iter()
                    .enumerate()
                    .map(|(c, line)| {
                        if !line.closed {
                            return Err(Error::invalid(format!(
                                "slice {s} contour {c}: open (tiling needs closed contours)"
                            )));
                        }
                        let ring = crate::memory::buffer(line.points.len(), "contour points")?;
                        simple_ring(&line.points, ring).map_err(|e| named(s, c, e))
                    })
                    .collect::<Result<Vec<_>>>()?;
                let contours = nest(rings, orientation).map_err(|(c, e)| named(s, c, e))?;
                Ok(Section {
                    position: slice.position,
                    contours,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Sections {
            axis: stack.axis(),
            slices,
        })
    }

    /// The axis the slices are normal to (0, 1, 2 = x, y, z).
    pub fn axis(&self) -> usize {
        self.axis
    }

    pub fn slices(&self) -> &[Section] {
        &self.slices
    }
}

fn named(s: usize, c: usize, e: String) -> Error {
    Error::invalid(format!("slice {s} contour {c}: {e}"))
}

/// The ring of `points` without repeated consecutive points, gathered in
/// `ring` (empty, with room for them), checked to be a simple polygon of
/// nonzero area.
fn simple_ring(points: &[Point], mut ring: Vec<Point>) -> std::result::Result<Vec<Point>, String> {
    for &p in points {
        if ring.last() != Some(&p) {
            ring.push(p);
        }
    }
    while ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    if ring.len() < 3 {
        return Err(format!("{} distinct points, at least 3 needed", ring.len()));
    }
    if let Some((i, j)) = self_contact(&ring) {
        return Err(format!(
            "edges {i} and {j} meet: the contour intersects itself"
        ));
    }
    if twice_area(&ring) == 0.0 {
        return Err("zero area".into());
    }
    Ok(ring)
}

/// The edges of `ring` sorted by their lowest u, for sweeps over pairs whose
/// u-ranges overlap.
fn sweep_order(ring: &[Point]) -> Vec<(usize, [Point; 2])> {
    let n = ring.len();
    let mut edges: Vec<_> = (0..n)
        .map(|i| (i, bounds(&[ring[i], ring[(i + 1) % n]])))
        .collect();
    edges.sort_by(|a, b| a.1[0][0].total_cmp(&b.1[0][0]));
    edges
}

/// The first pair of edges of `ring` that meet other than at their shared
/// vertex: non-neighbours with any common point, neighbours that fold back
/// over each other.
fn self_contact(ring: &[Point]) -> Option<(usize, usize)> {
    let n = ring.len();
    let edges = sweep_order(ring);
    let edge = |i: usize| (ring[i], ring[(i + 1) % n]);
    for (k, &(i, bi)) in edges.iter().enumerate() {
        for &(j, bj) in edges[k + 1..]
            .iter()
            .take_while(|(_, b)| b[0][0] <= bi[1][0])
        {
            if !boxes_meet(&bi, &bj) {
                continue;
            }
            let (a, b) = edge(i);
            let (c, d) = edge(j);
            let (lo, hi) = (i.min(j), i.max(j));
            let meet = if hi == lo + 1 || (lo == 0 && hi == n - 1) {
                // Neighbours share one vertex; they meet elsewhere only when
                // collinear and pointing back over each other.
                let (shared, p, q) = if hi == lo + 1 {
                    (ring[hi], ring[lo], ring[(hi + 1) % n])
                } else {
                    (ring[0], ring[n - 1], ring[1])
                };
                orient(p, shared, q) == 0.0
                    && (p[0] - shared[0]) * (q[0] - shared[0])
                        + (p[1] - shared[1]) * (q[1] - shared[1])
                        > 0.0
            } else {
                contact(a, b, c, d) != Contact::None
            };
            if meet {
                return Some((lo, hi));
            }
        }
    }
    None
}

/// Whether an edge of `a` and an edge of `b` share a point.
fn rings_meet(a: &[Point], b: &[Point]) -> bool {
    let (ea, eb) = (sweep_order(a), sweep_order(b));
    let edge = |r: &[Point], i: usize| (r[i], r[(i + 1) % r.len()]);
    for &(i, bi) in &ea {
        for &(j, bj) in eb.iter().take_while(|(_, b)| b[0][0] <= bi[1][0]) {
            if boxes_meet(&bi, &bj) {
                let (p, q) = edge(a, i);
                let (r, s) = edge(b, j);
                if contact(p, q, r, s) != Contact::None {
                    return true;
                }
            }
        }
    }
    false
}

/// Nests the simple rings of one slice: checks that no two meet, finds each
/// one's parent (the smallest ring containing it) and orients it by its
/// depth. The error names the contour.
fn nest(
    rings: Vec<Vec<Point>>,
    orientation: Orientation,
) -> std::result::Result<Vec<Contour>, (usize, String)> {
    let boxes: Vec<_> = rings.iter().map(|r| bounds(r)).collect();
    let areas: Vec<_> = rings.iter().map(|r| twice_area(r)).collect();
    let n = rings.len();
    // `inside[i]`: the rings containing ring i.
    let mut inside = vec![Vec::new(); n];
    for i in 0..n {
        for j in i + 1..n {
            if !boxes_meet(&boxes[i], &boxes[j]) {
                continue;
            }
            if rings_meet(&rings[i], &rings[j]) {
                return Err((j, format!("meets contour {i} of the same slice")));
            }
            // Disjoint boundaries: one vertex decides containment.
            if side(&rings[j], rings[i][0]) == Side::Inside {
                inside[i].push(j);
            } else if side(&rings[i], rings[j][0]) == Side::Inside {
                inside[j].push(i);
            }
        }
    }
    let mut contours = Vec::with_capacity(n);
    for (i, mut ring) in rings.into_iter().enumerate() {
        let depth = inside[i].len();
        let parent = inside[i]
            .iter()
            .copied()
            .min_by(|&a, &b| areas[a].abs().total_cmp(&areas[b].abs()));
        let outer = depth.is_multiple_of(2);
        let mut area = areas[i];
        if (area > 0.0) != outer {
            if orientation == Orientation::Checked {
                let (is, should) = if area > 0.0 {
                    ("counter-clockwise", "clockwise")
                } else {
                    ("clockwise", "counter-clockwise")
                };
                let role = if outer { "an outer boundary" } else { "a hole" };
                return Err((
                    i,
                    format!(
                        "{is} at nesting depth {depth} ({role}), which runs {should} \
                         (outer boundaries counter-clockwise, holes clockwise)"
                    ),
                ));
            }
            ring.reverse();
            area = -area;
        }
        contours.push(Contour {
            bounds: boxes[i],
            points: ring,
            parent,
            depth,
            twice_area: area,
        });
    }
    Ok(contours)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contour::{Polyline, StackSlice};

    fn square(c: [f64; 2], r: f64, ccw: bool) -> Polyline {
        let mut points = vec![
            [c[0] - r, c[1] - r],
            [c[0] + r, c[1] - r],
            [c[0] + r, c[1] + r],
            [c[0] - r, c[1] + r],
        ];
        if !ccw {
            points.reverse();
        }
        Polyline {
            closed: true,
            points,
        }
    }

    fn stack(slices: Vec<(f64, Vec<Polyline>)>) -> PolygonStack {
        let slices = slices
            .into_iter()
            .map(|(position, contours)| StackSlice { position, contours })
            .collect();
        PolygonStack::new(2, slices).unwrap()
    }

    /// A stack of one slice at 0.
    fn one_slice(contours: Vec<Polyline>) -> PolygonStack {
        stack(vec![(0.0, contours)])
    }

    fn error(s: &PolygonStack, o: Orientation) -> String {
        Sections::new(s, o).unwrap_err().message
    }

    #[test]
    fn nesting_to_depth_three() {
        let s = one_slice(vec![
            square([0.0, 0.0], 1.0, true),
            square([0.0, 0.0], 4.0, true),
            square([0.0, 0.0], 0.5, false),
            square([0.0, 0.0], 2.0, false),
            square([10.0, 0.0], 1.0, true),
        ]);
        let sec = Sections::new(&s, Orientation::Checked).unwrap();
        let c = &sec.slices()[0].contours;
        let nest: Vec<_> = c.iter().map(|c| (c.depth, c.parent)).collect();
        assert_eq!(
            nest,
            [
                (2, Some(3)),
                (0, None),
                (3, Some(0)),
                (1, Some(1)),
                (0, None)
            ]
        );
        assert!(c[1].is_outer() && c[0].is_outer() && !c[3].is_outer());
    }

    #[test]
    fn orientation_from_nesting_reverses_what_disagrees() {
        let s = one_slice(vec![
            square([0.0, 0.0], 2.0, false),
            square([0.0, 0.0], 1.0, true),
        ]);
        assert_eq!(
            error(&s, Orientation::Checked),
            "slice 0 contour 0: clockwise at nesting depth 0 (an outer boundary), which runs \
             counter-clockwise (outer boundaries counter-clockwise, holes clockwise)"
        );
        let sec = Sections::new(&s, Orientation::FromNesting).unwrap();
        let c = &sec.slices()[0].contours;
        assert!(c[0].twice_area > 0.0 && c[1].twice_area < 0.0);
        assert_eq!(c[0].twice_area, 32.0);
    }

    #[test]
    fn repeated_points_are_dropped() {
        let mut sq = square([0.0, 0.0], 1.0, true);
        let first = sq.points[0];
        sq.points.insert(1, sq.points[1]);
        sq.points.push(first);
        let sec = Sections::new(&one_slice(vec![sq]), Orientation::Checked).unwrap();
        assert_eq!(sec.slices()[0].contours[0].points.len(), 4);
    }

    #[test]
    fn bad_input_names_slice_and_contour() {
        let bowtie = Polyline {
            closed: true,
            points: vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]],
        };
        let s = stack(vec![
            (0.0, vec![square([0.0, 0.0], 1.0, true)]),
            (1.0, vec![bowtie]),
        ]);
        assert_eq!(
            error(&s, Orientation::Checked),
            "slice 1 contour 0: edges 0 and 2 meet: the contour intersects itself"
        );
        let open = Polyline {
            closed: false,
            points: vec![[0.0, 0.0], [1.0, 1.0]],
        };
        let two = Polyline {
            closed: true,
            points: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]],
        };
        let unit = || square([0.0, 0.0], 1.0, true);
        let meets = "slice 0 contour 1: meets contour 0 of the same slice";
        for (contours, want) in [
            (
                vec![unit(), open],
                "slice 0 contour 1: open (tiling needs closed contours)",
            ),
            (vec![unit(), square([1.5, 0.0], 1.0, true)], meets),
            // Touching at one corner is meeting too.
            (vec![unit(), square([2.0, 2.0], 1.0, true)], meets),
            (
                vec![two],
                "slice 0 contour 0: 2 distinct points, at least 3 needed",
            ),
        ] {
            assert_eq!(error(&one_slice(contours), Orientation::Checked), want);
        }
        let flat = Polyline {
            closed: true,
            points: vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]],
        };
        let s = one_slice(vec![flat]);
        assert!(error(&s, Orientation::Checked).starts_with("slice 0 contour 0: edges"));
        let s = stack(vec![(1.0, vec![]), (1.0, vec![])]);
        assert_eq!(
            error(&s, Orientation::Checked),
            "slice 1 at 1 does not follow slice 0 at 1: positions must increase"
        );
        assert_eq!(
            error(&stack(vec![]), Orientation::Checked),
            "the stack has no slices"
        );
    }

    #[test]
    fn a_fold_back_between_neighbours_is_a_self_contact() {
        // The third vertex turns back along the second edge.
        let ring = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [2.0, 1.0], [0.0, 2.0]];
        assert!(self_contact(&ring).is_some());
        let ok = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [2.0, 2.0], [0.0, 2.0]];
        assert_eq!(self_contact(&ok), None);
    }
}
