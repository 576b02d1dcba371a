//! The unit cell's local numbering (VTK_HEXAHEDRON), shared by hex meshes
//! and the contour case tables: corner `i` sits at parametric bits
//! [`CORNER_BITS`]`[i]`, 0–3 the bottom quad counter-clockwise seen from
//! above, 4–7 above them.

/// Parametric position of each corner, in {0, 1}³.
pub const CORNER_BITS: [[u8; 3]; 8] = [
    [0, 0, 0],
    [1, 0, 0],
    [1, 1, 0],
    [0, 1, 0],
    [0, 0, 1],
    [1, 0, 1],
    [1, 1, 1],
    [0, 1, 1],
];

/// The six faces as corner quadruples, in VTK's order, counter-clockwise
/// seen from outside (outward normals).
pub const HEX_FACES: [[usize; 4]; 6] = [
    [0, 4, 7, 3],
    [1, 2, 6, 5],
    [0, 1, 5, 4],
    [3, 7, 6, 2],
    [0, 3, 2, 1],
    [4, 5, 6, 7],
];
