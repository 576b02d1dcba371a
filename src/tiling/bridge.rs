//! Step 2 of tiling: the augmented contour of a slice's side of a branching
//! slab. When a contour has several partners, those partners are joined
//! into one ring by bridges (the spanning tree of their closest vertex
//! pairs), so that a single least-area band (step 5) can join the ring to
//! the other side. Each bridge leaves a contour edge (a0 → a1), goes to the
//! other contour's edge (b0 → b1) and comes back: the ring runs
//! … a0, m1, b1, …, b0, m2, a1 …, where the midpoints m1 (of a0 b1) and
//! m2 (of b0 a1) are lifted into the slab by the caller. The two bridge
//! edges are not on the ring; a hexagonal patch (a0 a1 m2 b0 b1 m1) closes
//! the saddle between the joined contours, so every contour edge still
//! bounds exactly one triangle of the slab and no vertex repeats on the
//! ring.

use super::planar::{contact, Contact, Point};
use super::sections::Contour;
use crate::{Error, Result};

/// A vertex of an augmented ring: vertex `k` of member contour `c`, or
/// bridge midpoint `m`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Node {
    On(usize, usize),
    Mid(usize),
}

/// Several contours of one slice joined by bridges into rings: one when
/// the bridges form a tree, one more for every bridge that closes a cycle
/// (the ring around the void the cycle encloses, turning the other way).
#[derive(Debug)]
pub struct Joined {
    /// The rings, each in the rotational sense of the region it bounds.
    pub rings: Vec<Vec<Node>>,
    /// The bridge midpoints, in the slice's plane (the caller lifts them).
    pub mids: Vec<Point>,
    /// The saddle patches, oriented for a ring on the lower slice of its
    /// slab (reversed for the upper slice).
    pub patches: Vec<[Node; 3]>,
}

/// Where a ring leaves a contour at the start of one of its edges: through
/// midpoint `mid` to vertex `vertex` of member `to`.
#[derive(Clone, Copy)]
struct Exit {
    mid: usize,
    to: usize,
    vertex: usize,
}

fn d2(p: Point, q: Point) -> f64 {
    (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)
}

fn mid(p: Point, q: Point) -> Point {
    [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])]
}

/// The closest pair of vertices of `a` and `b`: squared distance and the
/// two vertex indices.
fn closest(a: &Contour, b: &Contour) -> (f64, usize, usize) {
    let mut best = (f64::INFINITY, 0, 0);
    for (i, &p) in a.points.iter().enumerate() {
        for (j, &q) in b.points.iter().enumerate() {
            let d = d2(p, q);
            if d < best.0 {
                best = (d, i, j);
            }
        }
    }
    best
}

/// The bridge from edge `a0` of `a` to edge `b0` of `b`, if its two
/// segments (a0 b1 and b0 a1) do not cross and neither edge is taken: the
/// sum of their squared lengths.
fn bridge_cost(a: &Contour, a0: usize, b: &Contour, b0: usize, taken: [&[bool]; 2]) -> Option<f64> {
    if taken[0][a0] || taken[1][b0] {
        return None;
    }
    let (p0, p1) = a.edge(a0);
    let (q0, q1) = b.edge(b0);
    (contact(p0, q1, q0, p1) == Contact::None).then(|| d2(p0, q1) + d2(q0, p1))
}

/// The edges of `a` and `b` to bridge: around their closest vertices
/// `(i, j)` when one of the four choices is free and uncrossed, else the
/// cheapest free and uncrossed pair of all.
fn attachment(
    a: &Contour,
    b: &Contour,
    (i, j): (usize, usize),
    taken: [&[bool]; 2],
) -> Result<(usize, usize)> {
    let (m, n) = (a.points.len(), b.points.len());
    let near = [(i + m - 1) % m, i]
        .into_iter()
        .flat_map(|a0| [(j + n - 1) % n, j].map(|b0| (a0, b0)));
    let cheapest = |pairs: &mut dyn Iterator<Item = (usize, usize)>| {
        pairs
            .filter_map(|(a0, b0)| bridge_cost(a, a0, b, b0, taken).map(|c| (c, a0, b0)))
            .min_by(|x, y| x.0.total_cmp(&y.0))
            .map(|(_, a0, b0)| (a0, b0))
    };
    cheapest(&mut near.into_iter())
        .or_else(|| cheapest(&mut (0..m).flat_map(|a0| (0..n).map(move |b0| (a0, b0)))))
        .ok_or_else(|| Error::invalid("branching: no free edges left to bridge two contours"))
}

/// Joins `members` (contours of one slice, all outer boundaries or all
/// holes) by bridges along the minimum spanning tree of their closest-vertex
/// distances, plus up to `cycles` more bridges (the shortest pairs left
/// whose bridges cross no other), each closing a cycle and so splitting off
/// one more ring.
pub fn join(members: &[&Contour], cycles: usize) -> Result<Joined> {
    let n = members.len();
    let mut near = vec![(f64::INFINITY, 0, 0); n * n];
    for a in 0..n {
        for b in a + 1..n {
            let (d, i, j) = closest(members[a], members[b]);
            near[a * n + b] = (d, i, j);
            near[b * n + a] = (d, j, i);
        }
    }
    // Prim's tree: each new member hangs from its closest member in the tree.
    let mut in_tree = vec![false; n];
    in_tree[0] = true;
    let mut links = Vec::with_capacity(n - 1 + cycles);
    for _ in 1..n {
        let (p, c) = (0..n)
            .filter(|&p| in_tree[p])
            .flat_map(|p| (0..n).filter(|&c| !in_tree[c]).map(move |c| (p, c)))
            .min_by(|&(p, c), &(q, d)| near[p * n + c].0.total_cmp(&near[q * n + d].0))
            .expect("a member outside the tree");
        in_tree[c] = true;
        links.push((p, c));
    }
    let tree = links.len();
    let mut others: Vec<(usize, usize)> = (0..n)
        .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
        .filter(|&(a, b)| !links.contains(&(a, b)) && !links.contains(&(b, a)))
        .collect();
    others.sort_by(|&(a, b), &(c, d)| near[a * n + b].0.total_cmp(&near[c * n + d].0));
    let mut taken: Vec<Vec<bool>> = members
        .iter()
        .map(|c| vec![false; c.points.len()])
        .collect();
    let mut exits: Vec<Vec<Option<Exit>>> =
        members.iter().map(|c| vec![None; c.points.len()]).collect();
    let mut mids = Vec::with_capacity(2 * (n - 1 + cycles));
    let mut patches = Vec::with_capacity(4 * (n - 1 + cycles));
    let mut segments: Vec<[Point; 2]> = Vec::new();
    let mut closed = 0;
    for (k, (p, c)) in links.into_iter().chain(others).enumerate() {
        if k >= tree && closed == cycles {
            break;
        }
        let (_, i, j) = near[p * n + c];
        let found = attachment(members[p], members[c], (i, j), [&taken[p], &taken[c]]);
        let (a0, b0) = match found {
            Ok(e) => e,
            Err(e) if k < tree => return Err(e),
            Err(_) => continue,
        };
        let (pa0, pa1) = members[p].edge(a0);
        let (pb0, pb1) = members[c].edge(b0);
        let crosses = |s: &[Point; 2]| {
            segments
                .iter()
                .any(|t| contact(s[0], s[1], t[0], t[1]) == Contact::Cross)
        };
        if k >= tree && (crosses(&[pa0, pb1]) || crosses(&[pb0, pa1])) {
            continue;
        }
        segments.extend([[pa0, pb1], [pb0, pa1]]);
        if k >= tree {
            closed += 1;
        }
        taken[p][a0] = true;
        taken[c][b0] = true;
        let a1 = (a0 + 1) % members[p].points.len();
        let b1 = (b0 + 1) % members[c].points.len();
        let (m1, m2) = (mids.len(), mids.len() + 1);
        mids.push(mid(pa0, pb1));
        mids.push(mid(pb0, pa1));
        let [a0n, a1n, b0n, b1n] =
            [(p, a0), (p, a1), (c, b0), (c, b1)].map(|(k, v)| Node::On(k, v));
        let (m1n, m2n) = (Node::Mid(m1), Node::Mid(m2));
        patches.extend([
            [a0n, a1n, m2n],
            [a0n, m2n, m1n],
            [m2n, b1n, m1n],
            [m2n, b0n, b1n],
        ]);
        exits[p][a0] = Some(Exit {
            mid: m1,
            to: c,
            vertex: b1,
        });
        exits[c][b0] = Some(Exit {
            mid: m2,
            to: p,
            vertex: a1,
        });
    }
    Ok(Joined {
        rings: walk(&exits),
        mids,
        patches,
    })
}

/// The rings: from each vertex to the next of its contour, or across the
/// bridge that leaves from it, until back at the start.
fn walk(exits: &[Vec<Option<Exit>>]) -> Vec<Vec<Node>> {
    let mut seen: Vec<Vec<bool>> = exits.iter().map(|e| vec![false; e.len()]).collect();
    let mut rings = Vec::new();
    for c in 0..exits.len() {
        for k in 0..exits[c].len() {
            if seen[c][k] {
                continue;
            }
            let mut ring = Vec::new();
            let (mut at, mut v) = (c, k);
            while !seen[at][v] {
                seen[at][v] = true;
                ring.push(Node::On(at, v));
                match exits[at][v] {
                    Some(e) => {
                        ring.push(Node::Mid(e.mid));
                        (at, v) = (e.to, e.vertex);
                    }
                    None => v = (v + 1) % exits[at].len(),
                }
            }
            rings.push(ring);
        }
    }
    rings
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contour::{PolygonStack, Polyline, StackSlice};
    use crate::tiling::{Orientation, Sections};

    #[test]
    fn three_squares_in_a_row_join_into_one_ring() {
        let square = |x: f64| Polyline {
            closed: true,
            points: vec![[x, 0.0], [x + 1.0, 0.0], [x + 1.0, 1.0], [x, 1.0]],
        };
        let stack = PolygonStack::new(
            2,
            vec![StackSlice {
                position: 0.0,
                contours: vec![square(0.0), square(2.0), square(4.0)],
            }],
        )
        .unwrap();
        let s = Sections::new(&stack, Orientation::Checked).unwrap();
        let c = &s.slices()[0].contours;
        let j = join(&[&c[0], &c[1], &c[2]], 0).unwrap();
        // 12 vertices once each and two midpoints per bridge.
        assert_eq!(j.rings.len(), 1);
        assert_eq!(j.rings[0].len(), 12 + 4);
        assert_eq!(j.mids.len(), 4);
        assert_eq!(j.patches.len(), 8);
        let mut seen = std::collections::HashSet::new();
        assert!(
            j.rings[0].iter().all(|n| seen.insert(*n)),
            "no node repeats"
        );
        // The ring, midpoints flattened, is counter-clockwise and encloses
        // the three squares and the two bridge strips: area 3 + 2·1.
        let p = |n: &Node| match *n {
            Node::On(k, v) => c[k].points[v],
            Node::Mid(m) => j.mids[m],
        };
        let ring: Vec<Point> = j.rings[0].iter().map(p).collect();
        assert_eq!(super::super::planar::twice_area(&ring), 2.0 * 5.0);
    }

    #[test]
    fn four_squares_around_a_void_join_into_two_rings_with_a_cycle() {
        let square = |x: f64, y: f64| Polyline {
            closed: true,
            points: vec![[x, y], [x + 1.0, y], [x + 1.0, y + 1.0], [x, y + 1.0]],
        };
        let stack = PolygonStack::new(
            2,
            vec![StackSlice {
                position: 0.0,
                contours: vec![
                    square(0.0, 0.0),
                    square(1.5, 0.0),
                    square(1.5, 1.5),
                    square(0.0, 1.5),
                ],
            }],
        )
        .unwrap();
        let s = Sections::new(&stack, Orientation::Checked).unwrap();
        let c: Vec<&Contour> = s.slices()[0].contours.iter().collect();
        let j = join(&c, 1).unwrap();
        assert_eq!((j.rings.len(), j.mids.len()), (2, 8));
        let p = |n: &Node| match *n {
            Node::On(k, v) => c[k].points[v],
            Node::Mid(m) => j.mids[m],
        };
        let mut areas: Vec<f64> = j
            .rings
            .iter()
            .map(|r| super::super::planar::twice_area(&r.iter().map(p).collect::<Vec<_>>()))
            .collect();
        areas.sort_by(f64::total_cmp);
        // The void in the middle (0.5 × 0.5, clockwise) and everything
        // around it: 4 squares, 4 bridge strips and the void.
        assert_eq!(areas, [-2.0 * 0.25, 2.0 * (4.0 + 4.0 * 0.5 + 0.25)]);
    }
}
