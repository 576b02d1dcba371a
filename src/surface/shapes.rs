//! Small closed meshes with known area and volume (tests, examples).

use super::SurfaceMesh;
use crate::cube::{CORNER_BITS, HEX_FACES};

/// The unit cube [0, 1]³ as 6 outward quads (area 6, volume 1); vertex
/// x + 2y + 4z is at (x, y, z). The quads are [`HEX_FACES`] in that
/// numbering, the faces z = 0 and z = 1 first, then y = 0, 1 and x = 0, 1.
pub fn cube() -> SurfaceMesh {
    let positions = (0..8)
        .map(|i| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2 & 1) as f64])
        .collect();
    let vertex = |c: usize| {
        let [x, y, z] = CORNER_BITS[c].map(u32::from);
        x + 2 * y + 4 * z
    };
    let quads = [4, 5, 2, 3, 0, 1].map(|f| HEX_FACES[f].map(vertex));
    SurfaceMesh::from_faces(positions, quads).expect("a valid mesh")
}

/// The octahedron with vertices ±x, ±y, ±z (area 4√3, volume 4/3).
pub fn octahedron() -> SurfaceMesh {
    let positions = vec![
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let faces = [
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    SurfaceMesh::from_faces(positions, faces).expect("a valid mesh")
}

/// The regular icosahedron with vertices at the cyclic permutations of
/// (0, ±1, ±φ), φ the golden ratio (circumradius √(1 + φ²); every vertex of
/// valence 5), as 20 outward triangles.
pub fn icosahedron() -> SurfaceMesh {
    let g = (1.0 + 5f64.sqrt()) / 2.0;
    let positions = vec![
        [-1.0, g, 0.0],
        [1.0, g, 0.0],
        [-1.0, -g, 0.0],
        [1.0, -g, 0.0],
        [0.0, -1.0, g],
        [0.0, 1.0, g],
        [0.0, -1.0, -g],
        [0.0, 1.0, -g],
        [g, 0.0, -1.0],
        [g, 0.0, 1.0],
        [-g, 0.0, -1.0],
        [-g, 0.0, 1.0],
    ];
    let faces = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    SurfaceMesh::from_faces(positions, faces).expect("a valid mesh")
}

/// A torus about the z axis of major radius `major` and tube radius
/// `minor`, as `around × tube` outward quads (every vertex of valence 4);
/// vertex `i·tube + j` is at angle 2πi/around about z and 2πj/tube about
/// the tube. Needs `around, tube ≥ 3` and `0 < minor < major`.
pub fn torus(major: f64, minor: f64, around: usize, tube: usize) -> crate::Result<SurfaceMesh> {
    if around < 3 || tube < 3 || !(minor > 0.0 && minor < major) {
        return Err(crate::Error::invalid(format!(
            "torus {around} × {tube} with radii {major}, {minor}: needs at least 3 × 3 \
             quads and 0 < minor < major"
        )));
    }
    let tau = std::f64::consts::TAU;
    let positions = (0..around * tube)
        .map(|k| {
            let (u, v) = (
                tau * (k / tube) as f64 / around as f64,
                tau * (k % tube) as f64 / tube as f64,
            );
            let rho = major + minor * v.cos();
            [rho * u.cos(), rho * u.sin(), minor * v.sin()]
        })
        .collect();
    let at = |i: usize, j: usize| ((i % around) * tube + j % tube) as u32;
    let quads = (0..around * tube).map(|k| {
        let (i, j) = (k / tube, k % tube);
        [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]
    });
    SurfaceMesh::from_faces(positions, quads)
}
