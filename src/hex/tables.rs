//! The hexahedron's local numbering (VTK_HEXAHEDRON: corners and faces from
//! `crate::cube`, edges here) and the static tables of its split into eight
//! children.
//!
//! Corner `i` sits at parametric bits [`CORNER_BITS`]`[i]`: 0–3 the bottom
//! quad counter-clockwise seen from above, 4–7 above them. Splitting puts
//! a 3 × 3 × 3 "mini-grid" on the hex, point `(x, y, z)` in {0, 1, 2}³: a
//! coordinate 1 is a free direction, so the number of 1s is the dimension
//! of the parent element the new vertex sits on (corner, edge midpoint,
//! face centre, cell centre). Child `c` spans the mini-grid cube from
//! `bits(c)` to `bits(c) + 1` and has the parent's orientation.

use std::sync::LazyLock;

pub use crate::cube::{CORNER_BITS, HEX_FACES};

/// The twelve edges as corner pairs, in VTK's order.
pub const HEX_EDGES: [[usize; 2]; 12] = [
    [0, 1],
    [1, 2],
    [3, 2],
    [0, 3],
    [4, 5],
    [5, 6],
    [7, 6],
    [4, 7],
    [0, 4],
    [1, 5],
    [3, 7],
    [2, 6],
];

/// The parent element a mini-grid point (or a child's element) lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Point {
    Corner(u8),
    Edge(u8),
    Face(u8),
    Cell,
}

/// Where a child hex's edge lies in its parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChildEdge {
    /// The half of parent edge `edge` at parent corner `corner`.
    Half { edge: u8, corner: u8 },
    /// Inside parent face `face`, from its centre to the midpoint of `edge`.
    InFace { face: u8, edge: u8 },
    /// Inside the cell, from its centre to the centre of parent face `face`.
    InCell { face: u8 },
}

/// Where a child hex's face lies in its parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChildFace {
    /// The quarter of parent face `face` at parent corner `corner`.
    Quarter { face: u8, corner: u8 },
    /// Inside the cell: the quad through the midpoint of parent edge `edge`,
    /// the centres of the two faces on that edge and the cell centre.
    InCell { edge: u8 },
}

/// The split's static tables.
pub struct SplitTables {
    /// Mini-grid point of child `c`'s corner `j`, as an index `x + 3y + 9z`.
    pub child_corner: [[u8; 8]; 8],
    /// Parent element of each mini-grid point.
    pub point: [Point; 27],
    pub child_edge: [[ChildEdge; 12]; 8],
    pub child_face: [[ChildFace; 6]; 8],
    /// The two local faces on each local edge.
    pub edge_faces: [[u8; 2]; 12],
    /// Local edge `k` of local face `f` joins its corners `k` and `k + 1`.
    pub face_edges: [[u8; 4]; 6],
}

fn grid_index(g: [u8; 3]) -> usize {
    g[0] as usize + 3 * g[1] as usize + 9 * g[2] as usize
}

fn corner_of(bits: [u8; 3]) -> usize {
    CORNER_BITS.iter().position(|&b| b == bits).expect("bits")
}

fn edge_of(a: usize, b: usize) -> usize {
    HEX_EDGES
        .iter()
        .position(|&[p, q]| (p, q) == (a, b) || (p, q) == (b, a))
        .expect("hex edge")
}

fn classify(g: [u8; 3]) -> Point {
    let free: Vec<usize> = (0..3).filter(|&a| g[a] == 1).collect();
    match free.len() {
        0 => Point::Corner(corner_of(g.map(|x| x / 2)) as u8),
        1 => {
            let a = free[0];
            let mut lo = g.map(|x| x / 2);
            lo[a] = 0;
            let mut hi = lo;
            hi[a] = 1;
            Point::Edge(edge_of(corner_of(lo), corner_of(hi)) as u8)
        }
        2 => {
            let fixed = (0..3).find(|&a| g[a] != 1).expect("fixed axis");
            let side = g[fixed] / 2;
            let f = HEX_FACES
                .iter()
                .position(|q| q.iter().all(|&c| CORNER_BITS[c][fixed] == side))
                .expect("hex face");
            Point::Face(f as u8)
        }
        _ => Point::Cell,
    }
}

/// The dimension of the parent element `p` lies on, and that element's
/// number among those of its dimension (0 for the cell).
fn element(p: Point) -> (u8, u8) {
    match p {
        Point::Corner(k) => (0, k),
        Point::Edge(k) => (1, k),
        Point::Face(k) => (2, k),
        Point::Cell => (3, 0),
    }
}

fn build() -> SplitTables {
    let mut point = [Point::Cell; 27];
    for z in 0..3 {
        for y in 0..3 {
            for x in 0..3 {
                point[grid_index([x, y, z])] = classify([x, y, z]);
            }
        }
    }
    let mut child_corner = [[0u8; 8]; 8];
    for (c, row) in child_corner.iter_mut().enumerate() {
        for (j, slot) in row.iter_mut().enumerate() {
            let g: [u8; 3] = std::array::from_fn(|a| CORNER_BITS[c][a] + CORNER_BITS[j][a]);
            *slot = grid_index(g) as u8;
        }
    }
    let edge_faces: [[u8; 2]; 12] = std::array::from_fn(|e| {
        let [a, b] = HEX_EDGES[e];
        let on: Vec<u8> = (0..6)
            .filter(|&f| HEX_FACES[f].contains(&a) && HEX_FACES[f].contains(&b))
            .map(|f| f as u8)
            .collect();
        [on[0], on[1]]
    });
    let face_edges: [[u8; 4]; 6] = std::array::from_fn(|f| {
        std::array::from_fn(|k| edge_of(HEX_FACES[f][k], HEX_FACES[f][(k + 1) % 4]) as u8)
    });
    let child_edge = std::array::from_fn(|c| {
        std::array::from_fn(|e| {
            let [a, b] = HEX_EDGES[e].map(|j| point[child_corner[c][j] as usize]);
            let (lo, hi) = if element(a).0 < element(b).0 {
                (a, b)
            } else {
                (b, a)
            };
            match (lo, hi) {
                (Point::Corner(corner), Point::Edge(edge)) => ChildEdge::Half { edge, corner },
                (Point::Edge(edge), Point::Face(face)) => ChildEdge::InFace { face, edge },
                (Point::Face(face), Point::Cell) => ChildEdge::InCell { face },
                _ => unreachable!("a child edge joins elements one dimension apart"),
            }
        })
    });
    let child_face = std::array::from_fn(|c| {
        std::array::from_fn(|f| {
            let pts = HEX_FACES[f].map(|j| point[child_corner[c][j] as usize]);
            // The first parent element of dimension `d` the corners lie on.
            let on = |d: u8| {
                pts.iter()
                    .map(|&p| element(p))
                    .find_map(|(dim, k)| (dim == d).then_some(k))
            };
            match on(0) {
                Some(corner) => {
                    let face = on(2).expect("a quarter face holds its face centre");
                    ChildFace::Quarter { face, corner }
                }
                None => {
                    let edge = on(1).expect("an inner face holds an edge midpoint");
                    ChildFace::InCell { edge }
                }
            }
        })
    });
    SplitTables {
        child_corner,
        point,
        child_edge,
        child_face,
        edge_faces,
        face_edges,
    }
}

/// The split tables, built once.
pub static SPLIT: LazyLock<SplitTables> = LazyLock::new(build);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::needless_range_loop)] // corners and faces are indices into several tables
    fn tables_are_consistent() {
        let t = &*SPLIT;
        // Child c's corner c is the parent's corner c; its opposite corner
        // is the cell centre.
        for c in 0..8 {
            assert_eq!(
                t.point[t.child_corner[c][c] as usize],
                Point::Corner(c as u8)
            );
            let opposite = corner_of(CORNER_BITS[c].map(|b| 1 - b));
            assert_eq!(t.point[t.child_corner[c][opposite] as usize], Point::Cell);
        }
        // Each parent edge is split in two halves, each face in four
        // quarters; 12 inner faces and 6 inner edges.
        let mut halves = 0;
        let mut inner_edges = std::collections::HashSet::new();
        for c in 0..8 {
            for e in t.child_edge[c] {
                match e {
                    ChildEdge::Half { .. } => halves += 1,
                    ChildEdge::InCell { face } => {
                        inner_edges.insert(face);
                    }
                    ChildEdge::InFace { .. } => {}
                }
            }
        }
        assert_eq!(halves, 24);
        assert_eq!(inner_edges.len(), 6);
        for f in 0..6 {
            let [a, b] = [0, 1].map(|k| t.face_edges[f][k] as usize);
            assert!(
                HEX_EDGES[a].contains(&HEX_FACES[f][1]) && HEX_EDGES[b].contains(&HEX_FACES[f][1])
            );
        }
    }
}
