//! Multi-linear split of a level's topology: every hex into eight, made
//! structurally from the parent's incidences (no sorting). Vertices of the
//! child level are numbered parent vertices, then edge midpoints, face
//! centres and cell centres; child edges are the halves of parent edges
//! (2e, 2e + 1: the half at the edge's first vertex first), then the four
//! inner edges of each face (centre to the midpoint of its edge k), then
//! the six inner edges of each cell (centre to the centre of its local face
//! k); child faces are the quarters of parent faces (4f + k: at its vertex
//! k), then the twelve inner faces of each cell (one per local edge).

use rayon::prelude::*;

use std::sync::LazyLock;

use super::frames::{hex_edge_orientation, hex_face_orientation, FrameTable};
use super::tables::{ChildEdge, ChildFace, Point, CORNER_BITS, HEX_EDGES, HEX_FACES, SPLIT};
use super::topology::HexLevel;
use crate::memory::{collected, filled, flat};

/// The offsets of the child level's vertex classes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Children {
    /// First edge-midpoint vertex (the parent's vertex count).
    pub edge0: u32,
    /// First face-centre vertex.
    pub face0: u32,
    /// First cell-centre vertex.
    pub cell0: u32,
    /// The child level's vertex count.
    pub vertices: usize,
}

impl Children {
    pub(crate) fn of(level: &HexLevel) -> Self {
        let edge0 = level.num_vertices as u32;
        let face0 = edge0 + level.edges.len() as u32;
        let cell0 = face0 + level.faces.len() as u32;
        Children {
            edge0,
            face0,
            cell0,
            vertices: cell0 as usize + level.hexes.len(),
        }
    }
}

/// The child of parent edge `e` at its end `v`.
#[inline]
fn half(level: &HexLevel, e: u32, v: u32) -> u32 {
    2 * e + u32::from(level.edges[e as usize][0] != v)
}

#[inline]
fn position(row: &[u32; 4], x: u32) -> u32 {
    row.iter().position(|&y| y == x).unwrap_or(0) as u32
}

/// The child-level ids of hex `h`'s 3 × 3 × 3 mini-grid (`x + 3y + 9z`):
/// its corners, edge midpoints, face centres and centre.
#[inline]
pub(crate) fn mini_grid_ids(level: &HexLevel, ch: &Children, h: usize) -> [u32; 27] {
    let (hex, ce, cf) = (&level.hexes[h], &level.cell_edges[h], &level.cell_faces[h]);
    SPLIT.point.map(|p| match p {
        Point::Corner(i) => hex[i as usize],
        Point::Edge(e) => ch.edge0 + ce[e as usize],
        Point::Face(f) => ch.face0 + cf[f as usize],
        Point::Cell => ch.cell0 + h as u32,
    })
}

/// Splits `level`. With `full`, the child level has all its incidences;
/// without, only its hexes and vertex count (a last level).
pub(crate) fn refine(level: &HexLevel, full: bool) -> HexLevel {
    let t = &*SPLIT;
    let ch = Children::of(level);
    let (ne, nf) = (level.edges.len() as u32, level.faces.len() as u32);
    let hexes: Vec<[u32; 8]> = flat::<_, 8>(level.hexes.len(), |h| {
        let ids = mini_grid_ids(level, &ch, h);
        std::array::from_fn(|c| t.child_corner[c].map(|g| ids[g as usize]))
    });
    if !full {
        return HexLevel {
            num_vertices: ch.vertices,
            hexes,
            ..HexLevel::default()
        };
    }
    let cell_edges: Vec<[u32; 12]> = flat::<_, 8>(level.hexes.len(), |h| {
        let (hex, ce, cf) = (&level.hexes[h], &level.cell_edges[h], &level.cell_faces[h]);
        std::array::from_fn(|c| {
            t.child_edge[c].map(|k| match k {
                ChildEdge::Half { edge, corner } => {
                    half(level, ce[edge as usize], hex[corner as usize])
                }
                ChildEdge::InFace { face, edge } => {
                    let f = cf[face as usize];
                    2 * ne + 4 * f + position(&level.face_edges[f as usize], ce[edge as usize])
                }
                ChildEdge::InCell { face } => 2 * ne + 4 * nf + 6 * h as u32 + face as u32,
            })
        })
    });
    let cell_faces: Vec<[u32; 6]> = flat::<_, 8>(level.hexes.len(), |h| {
        let (hex, cf) = (&level.hexes[h], &level.cell_faces[h]);
        std::array::from_fn(|c| {
            t.child_face[c].map(|k| match k {
                ChildFace::Quarter { face, corner } => {
                    let f = cf[face as usize];
                    4 * f + position(&level.faces[f as usize], hex[corner as usize])
                }
                ChildFace::InCell { edge } => 4 * nf + 12 * h as u32 + edge as u32,
            })
        })
    });
    let edge_halves = (0..2 * level.edges.len()).into_par_iter().map(|i| {
        let [a, b] = level.edges[i / 2];
        let m = ch.edge0 + (i / 2) as u32;
        if i % 2 == 0 {
            [a, m]
        } else {
            [m, b]
        }
    });
    let face_inner = (0..4 * level.faces.len()).into_par_iter().map(|i| {
        [
            ch.face0 + (i / 4) as u32,
            ch.edge0 + level.face_edges[i / 4][i % 4],
        ]
    });
    let cell_inner = (0..6 * level.hexes.len()).into_par_iter().map(|i| {
        [
            ch.cell0 + (i / 6) as u32,
            ch.face0 + level.cell_faces[i / 6][i % 6],
        ]
    });
    let edges = collected(&[], edge_halves.chain(face_inner).chain(cell_inner));
    let quarters = (0..4 * level.faces.len()).into_par_iter().map(|i| {
        let (f, k) = (i / 4, i % 4);
        let (q, fe) = (&level.faces[f], &level.face_edges[f]);
        let p = (k + 3) % 4;
        let fid = 2 * ne + 4 * f as u32;
        (
            [
                q[k],
                ch.edge0 + fe[k],
                ch.face0 + f as u32,
                ch.edge0 + fe[p],
            ],
            [
                half(level, fe[k], q[k]),
                fid + k as u32,
                fid + p as u32,
                half(level, fe[p], q[k]),
            ],
        )
    });
    let inner = (0..12 * level.hexes.len()).into_par_iter().map(|i| {
        let (h, le) = (i / 12, i % 12);
        let (ce, cf) = (&level.cell_edges[h], &level.cell_faces[h]);
        let [a, b] = t.edge_faces[le].map(|lf| cf[lf as usize]);
        let e = ce[le];
        let cid = 2 * ne + 4 * nf + 6 * h as u32;
        let [la, lb] = t.edge_faces[le].map(u32::from);
        (
            [
                ch.edge0 + e,
                ch.face0 + a,
                ch.cell0 + h as u32,
                ch.face0 + b,
            ],
            [
                2 * ne + 4 * a + position(&level.face_edges[a as usize], e),
                cid + la,
                cid + lb,
                2 * ne + 4 * b + position(&level.face_edges[b as usize], e),
            ],
        )
    });
    let (faces, face_edges): (Vec<[u32; 4]>, Vec<[u32; 4]>) = quarters.chain(inner).unzip();
    HexLevel {
        num_vertices: ch.vertices,
        hexes,
        cell_edges,
        cell_faces,
        edges,
        faces,
        face_edges,
    }
}

/// Frame index (`x + 3y`) of a face's new vertices two splits down: the
/// centre of its quarter at vertex k, the midpoint of its inner edge toward
/// edge k; its centre is index 4. An edge's are 0 and 2 (its halves'
/// midpoints, from its first vertex) and 1 (its midpoint).
pub(crate) const FACE_QUARTER: [usize; 4] = [0, 2, 8, 6];
pub(crate) const FACE_INNER_EDGE: [usize; 4] = [1, 5, 7, 3];

/// Frame index (`x + 3y + 9z`, the cell's own axes) of a cell's new
/// vertices two splits down; its centre is index 13.
pub(crate) struct CellPoints {
    /// The centre of child `c`.
    pub child: [usize; 8],
    /// The centre of the inner face on local edge `le`.
    pub inner_face: [usize; 12],
    /// The midpoint of the inner edge toward local face `lf`.
    pub inner_edge: [usize; 6],
}

pub(crate) static CELL_POINTS: LazyLock<CellPoints> = LazyLock::new(|| {
    let index = |p: [usize; 3]| p[0] + 3 * p[1] + 9 * p[2];
    let bits = |c: usize| CORNER_BITS[c].map(usize::from);
    CellPoints {
        child: std::array::from_fn(|c| index(bits(c).map(|b| 2 * b))),
        inner_face: std::array::from_fn(|le| {
            let [a, b] = HEX_EDGES[le].map(bits);
            index(std::array::from_fn(|x| a[x] + b[x]))
        }),
        inner_edge: std::array::from_fn(|lf| {
            let q = HEX_FACES[lf].map(bits);
            index(std::array::from_fn(|x| {
                if q.iter().all(|c| c[x] == q[0][x]) {
                    2 * q[0][x]
                } else {
                    1
                }
            }))
        }),
    }
});

/// The lattice point (`x + 5y + 25z`) of corner k of grandchild c′ of
/// child c of a hex, two splits down.
static TWICE: LazyLock<[[[u8; 8]; 8]; 8]> = LazyLock::new(|| {
    let b = |c: usize| CORNER_BITS[c].map(usize::from);
    std::array::from_fn(|c| {
        std::array::from_fn(|g| {
            std::array::from_fn(|k| {
                let p: [usize; 3] = std::array::from_fn(|a| 2 * b(c)[a] + b(g)[a] + b(k)[a]);
                (p[0] + 5 * p[1] + 25 * p[2]) as u8
            })
        })
    })
});

/// The hexes two splits below `level`, numbered as two [`refine`]s number
/// them (hex `64h + 8c + c′` is child c′ of child c of hex h), made
/// straight from `level` without the level between: each hex's 5 × 5 × 5
/// lattice of vertex ids is filled element by element through the
/// element's frame.
pub(crate) fn refine_twice(level: &HexLevel) -> Vec<[u32; 8]> {
    let (corners, cp, frames) = (&*TWICE, &*CELL_POINTS, FrameTable::of(5));
    let (nv, ne, nf, nh) = (
        level.num_vertices as u32,
        level.edges.len() as u32,
        level.faces.len() as u32,
        level.hexes.len() as u32,
    );
    // The first new vertex of each class two splits down.
    let e1 = nv + ne + nf + nh;
    let f1 = e1 + 2 * ne + 4 * nf + 6 * nh;
    let c1 = f1 + 4 * nf + 12 * nh;
    // The ids inside a cell, less the cell's index per class.
    let mut cell0 = [0u32; 27];
    cell0[13] = nv + ne + nf;
    for (c, &i) in cp.child.iter().enumerate() {
        cell0[i] = c1 + c as u32;
    }
    for (le, &i) in cp.inner_face.iter().enumerate() {
        cell0[i] = f1 + 4 * nf + le as u32;
    }
    for (lf, &i) in cp.inner_edge.iter().enumerate() {
        cell0[i] = e1 + 2 * ne + 4 * nf + lf as u32;
    }
    let mut cell_step = [12u32; 27];
    cell_step[13] = 1;
    for &i in &cp.child {
        cell_step[i] = 8;
    }
    for &i in &cp.inner_edge {
        cell_step[i] = 6;
    }
    let mut out = filled(64 * level.hexes.len(), [0u32; 8]);
    out.par_chunks_mut(64)
        .enumerate()
        .with_min_len(64)
        .for_each(|(h, out)| {
            let (hex, ce, cf) = (&level.hexes[h], &level.cell_edges[h], &level.cell_faces[h]);
            let mut ids = [0u32; 125];
            for (c, &v) in hex.iter().enumerate() {
                ids[frames.hex_corner[c].0 as usize] = v;
            }
            for (le, &e) in ce.iter().enumerate() {
                let o = hex_edge_orientation(hex, le, level.edges[e as usize][0]);
                let (origin, s) = frames.hex_edge[le][o];
                for (t, id) in [e1 + 2 * e, nv + e, e1 + 2 * e + 1].into_iter().enumerate() {
                    ids[(origin + (t as i32 + 1) * s[0]) as usize] = id;
                }
            }
            for (lf, &f) in cf.iter().enumerate() {
                let (o, b) = hex_face_orientation(hex, lf, &level.faces[f as usize]);
                let (origin, s) = frames.hex_face[lf][o][b];
                let mut face = [nv + ne + f; 9];
                for k in 0..4 {
                    face[FACE_QUARTER[k]] = f1 + 4 * f + k as u32;
                    face[FACE_INNER_EDGE[k]] = e1 + 2 * ne + 4 * f + k as u32;
                }
                for (i, id) in face.into_iter().enumerate() {
                    let (u, v) = ((i % 3) as i32 + 1, (i / 3) as i32 + 1);
                    ids[(origin + u * s[0] + v * s[1]) as usize] = id;
                }
            }
            for i in 0..27 {
                let p = (i % 3 + 1) + 5 * (i / 3 % 3 + 1) + 25 * (i / 9 + 1);
                ids[p] = cell0[i] + cell_step[i] * h as u32;
            }
            for (o, c) in out.iter_mut().zip(corners.as_flattened()) {
                *o = c.map(|p| ids[p as usize]);
            }
        });
    out
}
