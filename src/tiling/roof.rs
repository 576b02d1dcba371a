//! Roofs: the surface over a region of a slice that has no partner across
//! its slab (a feature that appears or disappears between two slices), and
//! the flat caps of the first and last slices. A roof is the region's cap
//! ([`cap`](super::cap)) with every interior edge split at its midpoint and
//! every triangle fanned about its centroid; the caller lifts those new
//! points to mid-slab. Only the contour edges stay in the slice plane, so
//! the roof meets that plane in the contours alone, and it is a graph over
//! the region, so it cannot fold onto itself.

use std::collections::HashMap;

use super::cap::cap;
use super::planar::Point;
use crate::memory::buffer;
use crate::{Error, Result};

/// A vertex of a roof: vertex `k` of the region's rings (numbered ring after
/// ring), or new point `p`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Node {
    Ring(usize),
    New(usize),
}

/// The triangles over a region, counter-clockwise seen from above when its
/// outer ring is, with their new points (in the slice plane; lift them).
#[derive(Debug, Default)]
pub struct Roof {
    pub points: Vec<Point>,
    pub triangles: Vec<[Node; 3]>,
}

/// The roof over the region bounded by `rings[0]` (counter-clockwise) less
/// `rings[1..]` (clockwise); with `lifted` false, the flat cap alone (no new
/// points).
pub fn roof(rings: &[&[Point]], lifted: bool) -> Result<Roof> {
    let flat = cap(rings)?;
    if !lifted {
        let mut triangles = buffer(flat.len(), "cap triangles")?;
        triangles.extend(flat.iter().map(|t| t.map(Node::Ring)));
        return Ok(Roof {
            points: Vec::new(),
            triangles,
        });
    }
    // Ring and place of every vertex, to tell contour edges from diagonals.
    let vertices = rings.iter().map(|r| r.len()).sum();
    let mut place = buffer(vertices, "roof vertices")?;
    let mut all = buffer(vertices, "roof vertices")?;
    for (r, ring) in rings.iter().enumerate() {
        place.extend((0..ring.len()).map(|k| (r, k)));
        all.extend_from_slice(ring);
    }
    let on_contour = |a: usize, b: usize| {
        let ((ra, ka), (rb, kb)) = (place[a], place[b]);
        let n = rings[ra].len();
        ra == rb && ((ka + 1) % n == kb || (kb + 1) % n == ka)
    };
    // A centroid per triangle and a midpoint per diagonal (shared by two);
    // at most six triangles per cap triangle.
    let mut out = Roof {
        points: buffer(3 * flat.len(), "roof points")?,
        triangles: buffer(6 * flat.len(), "roof triangles")?,
    };
    let mut split: HashMap<(usize, usize), usize> = HashMap::new();
    split
        .try_reserve(3 * flat.len() / 2 + 1)
        .map_err(|_| Error::out_of_memory("cannot allocate the roof's split diagonals"))?;
    for t in &flat {
        let centre = out.points.len();
        let p = t.map(|k| all[k]);
        out.points.push([
            (p[0][0] + p[1][0] + p[2][0]) / 3.0,
            (p[0][1] + p[1][1] + p[2][1]) / 3.0,
        ]);
        for e in 0..3 {
            let (a, b) = (t[e], t[(e + 1) % 3]);
            if on_contour(a, b) {
                out.triangles
                    .push([Node::Ring(a), Node::Ring(b), Node::New(centre)]);
                continue;
            }
            let m = *split.entry((a.min(b), a.max(b))).or_insert_with(|| {
                out.points
                    .push([0.5 * (all[a][0] + all[b][0]), 0.5 * (all[a][1] + all[b][1])]);
                out.points.len() - 1
            });
            out.triangles.extend([
                [Node::Ring(a), Node::New(m), Node::New(centre)],
                [Node::New(m), Node::Ring(b), Node::New(centre)],
            ]);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_roof_keeps_only_its_contour_in_the_plane() {
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let r = roof(&[&square], true).unwrap();
        // Two cap triangles: 2 centroids and the diagonal's midpoint; each
        // triangle gives two boundary fans and one split diagonal (2).
        assert_eq!(r.points.len(), 3);
        assert_eq!(r.triangles.len(), 8);
        // Every triangle has a new point, and each contour edge is used once.
        assert!(r
            .triangles
            .iter()
            .all(|t| t.iter().any(|n| matches!(n, Node::New(_)))));
        for k in 0..4 {
            let edge = [Node::Ring(k), Node::Ring((k + 1) % 4)];
            let uses = r
                .triangles
                .iter()
                .filter(|t| (0..3).any(|e| [t[e], t[(e + 1) % 3]] == edge))
                .count();
            assert_eq!(uses, 1, "edge {k}");
        }
        assert_eq!(roof(&[&square], false).unwrap().triangles.len(), 2);
    }
}
