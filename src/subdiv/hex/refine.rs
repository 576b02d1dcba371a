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

use super::tables::{ChildEdge, ChildFace, Point, SPLIT};
use super::topology::HexLevel;
use crate::subdiv::topology::{collected, flat};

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

/// Splits `level`. With `full`, the child level has all its incidences;
/// without, only its hexes and vertex count (a last level).
pub(crate) fn refine(level: &HexLevel, full: bool) -> HexLevel {
    let t = &*SPLIT;
    let ch = Children::of(level);
    let (ne, nf) = (level.edges.len() as u32, level.faces.len() as u32);
    let point_ids = |h: usize| -> [u32; 27] {
        let (hex, ce, cf) = (&level.hexes[h], &level.cell_edges[h], &level.cell_faces[h]);
        t.point.map(|p| match p {
            Point::Corner(i) => hex[i as usize],
            Point::Edge(e) => ch.edge0 + ce[e as usize],
            Point::Face(f) => ch.face0 + cf[f as usize],
            Point::Cell => ch.cell0 + h as u32,
        })
    };
    let hexes: Vec<[u32; 8]> = flat::<_, 8>(level.hexes.len(), |h| {
        let ids = point_ids(h);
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
