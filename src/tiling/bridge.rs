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

/// Several contours of one slice joined into one ring.
#[derive(Debug)]
pub struct Joined {
    /// The ring, in the members' rotational sense.
    pub ring: Vec<Node>,
    /// The bridge midpoints, in the slice's plane (the caller lifts them).
    pub mids: Vec<Point>,
    /// The saddle patches, oriented for a ring on the lower slice of its
    /// slab (reversed for the upper slice).
    pub patches: Vec<[Node; 3]>,
}

/// Where a bridge leaves a contour: its edge `k → k + 1` leads to member
/// `child`, entered at vertex `enter`, through midpoints `m1` and `m2`.
#[derive(Clone, Copy)]
struct Attachment {
    child: usize,
    enter: usize,
    m1: usize,
    m2: usize,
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
/// holes) into one ring by bridges along the minimum spanning tree of their
/// closest-vertex distances.
pub fn join(members: &[&Contour]) -> Result<Joined> {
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
    let mut links = Vec::with_capacity(n - 1);
    for _ in 1..n {
        let (p, c) = (0..n)
            .filter(|&p| in_tree[p])
            .flat_map(|p| (0..n).filter(|&c| !in_tree[c]).map(move |c| (p, c)))
            .min_by(|&(p, c), &(q, d)| near[p * n + c].0.total_cmp(&near[q * n + d].0))
            .expect("a member outside the tree");
        in_tree[c] = true;
        links.push((p, c));
    }
    let mut taken: Vec<Vec<bool>> = members
        .iter()
        .map(|c| vec![false; c.points.len()])
        .collect();
    let mut attached: Vec<Vec<Option<Attachment>>> =
        members.iter().map(|c| vec![None; c.points.len()]).collect();
    let mut mids = Vec::with_capacity(2 * links.len());
    let mut patches = Vec::with_capacity(4 * links.len());
    for (p, c) in links {
        let (_, i, j) = near[p * n + c];
        let (a0, b0) = attachment(members[p], members[c], (i, j), [&taken[p], &taken[c]])?;
        taken[p][a0] = true;
        taken[c][b0] = true;
        let (pa0, pa1) = members[p].edge(a0);
        let (pb0, pb1) = members[c].edge(b0);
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
        attached[p][a0] = Some(Attachment {
            child: c,
            enter: b1,
            m1,
            m2,
        });
    }
    let mut ring =
        Vec::with_capacity(members.iter().map(|c| c.points.len()).sum::<usize>() + mids.len());
    walk(0, 0, &attached, &mut ring);
    Ok(Joined {
        ring,
        mids,
        patches,
    })
}

/// Appends member `c`'s vertices from `start` once around, descending into
/// each member bridged from one of its edges.
fn walk(c: usize, start: usize, attached: &[Vec<Option<Attachment>>], ring: &mut Vec<Node>) {
    let len = attached[c].len();
    for t in 0..len {
        let k = (start + t) % len;
        ring.push(Node::On(c, k));
        if let Some(a) = attached[c][k] {
            ring.push(Node::Mid(a.m1));
            walk(a.child, a.enter, attached, ring);
            ring.push(Node::Mid(a.m2));
        }
    }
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
        let j = join(&[&c[0], &c[1], &c[2]]).unwrap();
        // 12 vertices once each and two midpoints per bridge.
        assert_eq!(j.ring.len(), 12 + 4);
        assert_eq!(j.mids.len(), 4);
        assert_eq!(j.patches.len(), 8);
        let mut seen = std::collections::HashSet::new();
        assert!(j.ring.iter().all(|n| seen.insert(*n)), "no node repeats");
        // The ring, midpoints flattened, is counter-clockwise and encloses
        // the three squares and the two bridge strips: area 3 + 2·1.
        let p = |n: &Node| match *n {
            Node::On(k, v) => c[k].points[v],
            Node::Mid(m) => j.mids[m],
        };
        let ring: Vec<Point> = j.ring.iter().map(p).collect();
        assert_eq!(super::super::planar::twice_area(&ring), 2.0 * 5.0);
    }
}
