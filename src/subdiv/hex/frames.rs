//! Frames of a d-cube's elements in its point lattice (d = 3 a hex, 2 a
//! quad face, 1 an edge). A lattice has `n` points per axis: 2 the
//! corners, 3 after one split (corners, midpoints, centres), 5 after two.
//! An element's frame is its origin corner, its own axes (tangents, each
//! toward a neighbouring corner of the element) and then the cube's
//! remaining axes pointing into the cube (normals). Frames orient an
//! element as the mesh numbers it, whichever cube it is seen from: an
//! edge runs from its first vertex, a face from its vertex 0 toward its
//! vertices 1 and 3.

use super::tables::{CORNER_BITS, HEX_EDGES, HEX_FACES};

/// A quad's corners in cycle order as cube corner bits.
const QUAD_BITS: [[u8; 3]; 4] = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]];

/// An element's frame in a d-cube.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Frame {
    /// Corner bits of the origin.
    origin: [u8; 3],
    /// The cube axis of each frame axis, tangents first.
    axis: [u8; 3],
    /// +1 or −1: the direction along it.
    sign: [i8; 3],
    /// How many frame axes are tangents (the element's dimension).
    pub tangents: usize,
    /// The cube's dimension.
    pub dims: usize,
}

impl Frame {
    /// The frame at corner `origin` of a `d`-cube whose tangents run toward
    /// the corners `toward`, each one bit away from `origin`.
    fn new(d: usize, origin: [u8; 3], toward: &[[u8; 3]]) -> Frame {
        let mut f = Frame {
            origin,
            axis: [0; 3],
            sign: [1; 3],
            tangents: toward.len(),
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
    pub(crate) fn cube(d: usize) -> Frame {
        const UNIT: [[u8; 3]; 3] = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
        Frame::new(d, [0; 3], &UNIT[..d])
    }

    /// The frame of hex corner `c`.
    pub(crate) fn hex_corner(c: usize) -> Frame {
        Frame::new(3, CORNER_BITS[c], &[])
    }

    /// The frame of local edge `le` of `hex`, running from vertex `first`.
    pub(crate) fn hex_edge(hex: &[u32; 8], le: usize, first: u32) -> Frame {
        let [a, b] = HEX_EDGES[le];
        let (o, t) = if hex[a] == first { (a, b) } else { (b, a) };
        Frame::new(3, CORNER_BITS[o], &[CORNER_BITS[t]])
    }

    /// The frame of local face `lf` of `hex`, whose vertices in the mesh's
    /// order are `face`.
    pub(crate) fn hex_face(hex: &[u32; 8], lf: usize, face: &[u32; 4]) -> Frame {
        let c = HEX_FACES[lf];
        let s = (0..4).find(|&s| hex[c[s]] == face[0]).unwrap_or(0);
        let (next, prev) = (c[(s + 1) % 4], c[(s + 3) % 4]);
        let (u, v) = if hex[next] == face[1] {
            (next, prev)
        } else {
            (prev, next)
        };
        Frame::new(3, CORNER_BITS[c[s]], &[CORNER_BITS[u], CORNER_BITS[v]])
    }

    /// The frame of corner `k` of a quad.
    pub(crate) fn quad_corner(k: usize) -> Frame {
        Frame::new(2, QUAD_BITS[k], &[])
    }

    /// The frame of edge `k` (from corner `k` to `k + 1`) of quad `face`,
    /// running from vertex `first`.
    pub(crate) fn quad_edge(face: &[u32; 4], k: usize, first: u32) -> Frame {
        let (a, b) = (k, (k + 1) % 4);
        let (o, t) = if face[a] == first { (a, b) } else { (b, a) };
        Frame::new(2, QUAD_BITS[o], &[QUAD_BITS[t]])
    }

    /// The frame of end `end` (0 or 1) of a segment.
    pub(crate) fn segment_end(end: usize) -> Frame {
        Frame::new(1, [end as u8, 0, 0], &[])
    }

    /// The origin's lattice index (`x + n·y + n²·z`) and the signed lattice
    /// strides of the frame axes, in a lattice of `n` points per axis.
    #[inline]
    pub(crate) fn strides(&self, n: i32) -> (i32, [i32; 3]) {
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

    /// The frame coordinates of lattice point `p` (cube coordinates in
    /// `0..n`).
    #[inline]
    pub(crate) fn coordinates(&self, n: i32, p: [i32; 3]) -> [i32; 3] {
        std::array::from_fn(|t| {
            if t >= self.dims {
                return 0;
            }
            let a = self.axis[t] as usize;
            let o = i32::from(self.origin[a]) * (n - 1);
            i32::from(self.sign[t]) * (p[a] - o)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_follow_the_mesh_orientation() {
        let hex = [10, 11, 12, 13, 14, 15, 16, 17];
        // Edge 2 joins corners 3 and 2; seen from vertex 12 (corner 2) it
        // runs along −x, its normals +y → −y (corner 2 has y = 1) and +z.
        let f = Frame::hex_edge(&hex, 2, 12);
        assert_eq!((f.tangents, f.dims), (1, 3));
        let (o, s) = f.strides(3);
        assert_eq!(o, 2 + 3 * 2);
        assert_eq!(s, [-1, -3, 9]);
        // Face 0 is [0, 4, 7, 3]; listed from vertex 17 toward 14 and 13 it
        // starts at corner 7 (0, 1, 1), u toward corner 4 (−y), v toward
        // corner 3 (−z), normal +x.
        let f = Frame::hex_face(&hex, 0, &[17, 14, 10, 13]);
        assert_eq!(f.strides(5), (4 * 5 + 4 * 25, [-5, -25, 1]));
        assert_eq!(f.coordinates(5, [1, 3, 2]), [1, 2, 1]);
        // The same face listed the other way round swaps u and v.
        let g = Frame::hex_face(&hex, 0, &[17, 13, 10, 14]);
        assert_eq!(g.strides(5).1, [-25, -5, 1]);
        assert_eq!(Frame::cube(3).strides(2), (0, [1, 2, 4]));
        assert_eq!(Frame::quad_corner(2).strides(3), (8, [-1, -3, 0]));
        let q = Frame::quad_edge(&[5, 6, 7, 8], 3, 5);
        assert_eq!(q.strides(3), (0, [3, 1, 0]));
        assert_eq!(Frame::segment_end(1).strides(3), (2, [-1, 0, 0]));
    }
}
