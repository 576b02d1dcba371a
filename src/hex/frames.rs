//! Frames of a d-cube's elements in its point lattice (d = 3 a hex, 2 a
//! quad face, 1 an edge). A lattice has `n` points per axis: 2 the
//! corners, 3 after one split (corners, midpoints, centres), 5 after two.
//! An element's frame is its origin corner, its own axes (tangents, each
//! toward a neighbouring corner of the element) and then the cube's
//! remaining axes pointing into the cube (normals). Frames orient an
//! element as the mesh numbers it, whichever cube it is seen from: an
//! edge runs from its first vertex, a face from its vertex 0 toward its
//! vertices 1 and 3.

use std::sync::LazyLock;

use super::tables::{CORNER_BITS, HEX_EDGES, HEX_FACES};

/// A quad's corners in cycle order as cube corner bits.
const QUAD_BITS: [[u8; 3]; 4] = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]];

/// An element's frame in a d-cube.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Frame {
    /// Corner bits of the origin.
    origin: [u8; 3],
    /// The cube axis of each frame axis, tangents first.
    axis: [u8; 3],
    /// +1 or −1: the direction along it.
    sign: [i8; 3],
    /// The cube's dimension.
    dims: usize,
}

impl Frame {
    /// The frame at corner `origin` of a `d`-cube whose tangents run toward
    /// the corners `toward`, each one bit away from `origin`.
    fn new(d: usize, origin: [u8; 3], toward: &[[u8; 3]]) -> Frame {
        let mut f = Frame {
            origin,
            axis: [0; 3],
            sign: [1; 3],
            dims: d,
        };
        let mut used = [false; 3];
        for (t, b) in toward.iter().enumerate() {
            let a = (0..d)
                .find(|&a| b[a] != origin[a])
                .expect("a corner one bit away");
            used[a] = true;
            f.axis[t] = a as u8;
            f.sign[t] = if b[a] > origin[a] { 1 } else { -1 };
        }
        let normals = (0..d).filter(|&a| !used[a]);
        for (t, a) in (toward.len()..).zip(normals) {
            f.axis[t] = a as u8;
            f.sign[t] = if origin[a] == 0 { 1 } else { -1 };
        }
        f
    }

    /// The d-cube's own frame: origin corner 0, tangents +x, +y, +z.
    fn cube(d: usize) -> Frame {
        const UNIT: [[u8; 3]; 3] = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
        Frame::new(d, [0; 3], &UNIT[..d])
    }

    /// The frame of hex corner `c`.
    fn hex_corner(c: usize) -> Frame {
        Frame::new(3, CORNER_BITS[c], &[])
    }

    /// The frame of local edge `le` running from its corner `end`
    /// (0 or 1) of [`HEX_EDGES`].
    fn hex_edge(le: usize, end: usize) -> Frame {
        let e = HEX_EDGES[le];
        Frame::new(3, CORNER_BITS[e[end]], &[CORNER_BITS[e[1 - end]]])
    }

    /// The frame of local face `lf` from its corner position `s` in
    /// [`HEX_FACES`], tangent u toward position s + 1 (s − 1 if
    /// `backward`), v the other way.
    fn hex_face(lf: usize, s: usize, backward: usize) -> Frame {
        let c = HEX_FACES[lf];
        let (next, prev) = (c[(s + 1) % 4], c[(s + 3) % 4]);
        let (u, v) = if backward == 0 {
            (next, prev)
        } else {
            (prev, next)
        };
        Frame::new(3, CORNER_BITS[c[s]], &[CORNER_BITS[u], CORNER_BITS[v]])
    }

    /// The frame of corner `k` of a quad.
    fn quad_corner(k: usize) -> Frame {
        Frame::new(2, QUAD_BITS[k], &[])
    }

    /// The frame of quad edge `k` (corner k to k + 1) running from its
    /// corner `end` (0: k, 1: k + 1).
    fn quad_edge(k: usize, end: usize) -> Frame {
        let c = [k, (k + 1) % 4];
        Frame::new(2, QUAD_BITS[c[end]], &[QUAD_BITS[c[1 - end]]])
    }

    /// The frame of end `end` (0 or 1) of a segment.
    fn segment_end(end: usize) -> Frame {
        Frame::new(1, [end as u8, 0, 0], &[])
    }

    /// The origin's lattice index (`x + n·y + n²·z`) and the signed lattice
    /// strides of the frame axes, in a lattice of `n` points per axis.
    fn strides(&self, n: i32) -> Strides {
        let pow = [1, n, n * n];
        let origin = (0..self.dims)
            .map(|a| i32::from(self.origin[a]) * (n - 1) * pow[a])
            .sum();
        let strides = std::array::from_fn(|t| {
            if t < self.dims {
                i32::from(self.sign[t]) * pow[self.axis[t] as usize]
            } else {
                0
            }
        });
        (origin, strides)
    }
}

/// A frame in a lattice: the origin's index and the signed strides of the
/// frame axes (tangents, then normals; unused axes 0).
pub(crate) type Strides = (i32, [i32; 3]);

/// Every element frame of a hex, a quad and a segment in a lattice of `n`
/// points per axis, indexed by orientation (see the `*_orientation`
/// functions).
pub(crate) struct FrameTable {
    pub hex_corner: [Strides; 8],
    /// By local edge and end it runs from.
    pub hex_edge: [[Strides; 2]; 12],
    /// By local face, origin position and direction.
    pub hex_face: [[[Strides; 2]; 4]; 6],
    pub quad_corner: [Strides; 4],
    /// By quad edge and end it runs from.
    pub quad_edge: [[Strides; 2]; 4],
    pub segment_end: [Strides; 2],
    /// The d-cube's own frame, by d (index 0 unused).
    pub cube: [Strides; 4],
}

impl FrameTable {
    fn new(n: i32) -> FrameTable {
        use std::array::from_fn;
        FrameTable {
            hex_corner: from_fn(|c| Frame::hex_corner(c).strides(n)),
            hex_edge: from_fn(|le| from_fn(|end| Frame::hex_edge(le, end).strides(n))),
            hex_face: from_fn(|lf| {
                from_fn(|s| from_fn(|back| Frame::hex_face(lf, s, back).strides(n)))
            }),
            quad_corner: from_fn(|k| Frame::quad_corner(k).strides(n)),
            quad_edge: from_fn(|k| from_fn(|end| Frame::quad_edge(k, end).strides(n))),
            segment_end: from_fn(|end| Frame::segment_end(end).strides(n)),
            cube: from_fn(|d| Frame::cube(d).strides(n)),
        }
    }

    /// The table for `n` points per axis (2, 3 or 5).
    pub(crate) fn of(n: usize) -> &'static FrameTable {
        static TABLES: LazyLock<[FrameTable; 3]> = LazyLock::new(|| [2, 3, 5].map(FrameTable::new));
        &TABLES[match n {
            2 => 0,
            3 => 1,
            _ => 2,
        }]
    }
}

/// Which end of local edge `le` of `hex` (0 or 1 in [`HEX_EDGES`]) is
/// vertex `first`.
#[inline]
pub(crate) fn hex_edge_orientation(hex: &[u32; 8], le: usize, first: u32) -> usize {
    usize::from(hex[HEX_EDGES[le][0]] != first)
}

/// Local face `lf` of `hex` as the mesh lists it (`face`): the position of
/// its vertex 0 among the local face's corners, and 1 if its vertex 1 comes
/// before that position rather than after.
#[inline]
pub(crate) fn hex_face_orientation(hex: &[u32; 8], lf: usize, face: &[u32; 4]) -> (usize, usize) {
    let c = HEX_FACES[lf];
    let s = (0..4).find(|&s| hex[c[s]] == face[0]).unwrap_or(0);
    (s, usize::from(hex[c[(s + 1) % 4]] != face[1]))
}

/// Which end of edge `k` of quad `face` (0: corner k, 1: corner k + 1) is
/// vertex `first`.
#[inline]
pub(crate) fn quad_edge_orientation(face: &[u32; 4], k: usize, first: u32) -> usize {
    usize::from(face[k] != first)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_follow_the_mesh_orientation() {
        let hex = [10, 11, 12, 13, 14, 15, 16, 17];
        let t3 = FrameTable::of(3);
        // Edge 2 joins corners 3 and 2; seen from vertex 12 (corner 2, at
        // (1, 1, 0)) it runs along −x, its normals along −y and +z.
        let o = hex_edge_orientation(&hex, 2, 12);
        assert_eq!(t3.hex_edge[2][o], (2 + 3 * 2, [-1, -3, 9]));
        // Face 0 is [0, 4, 7, 3]; listed from vertex 17 toward 14 and 13 it
        // starts at corner 7 (0, 1, 1), u toward corner 4 (−y), v toward
        // corner 3 (−z), normal +x.
        let (s, b) = hex_face_orientation(&hex, 0, &[17, 14, 10, 13]);
        let t5 = FrameTable::of(5);
        assert_eq!(t5.hex_face[0][s][b], (4 * 5 + 4 * 25, [-5, -25, 1]));
        // The same face listed the other way round swaps u and v.
        let (s, b) = hex_face_orientation(&hex, 0, &[17, 13, 10, 14]);
        assert_eq!(t5.hex_face[0][s][b].1, [-25, -5, 1]);
        assert_eq!(FrameTable::of(2).cube[3], (0, [1, 2, 4]));
        assert_eq!(t3.quad_corner[2], (8, [-1, -3, 0]));
        let o = quad_edge_orientation(&[5, 6, 7, 8], 3, 5);
        assert_eq!(t3.quad_edge[3][o], (0, [3, 1, 0]));
        assert_eq!(t3.segment_end[1], (2, [-1, 0, 0]));
    }
}
