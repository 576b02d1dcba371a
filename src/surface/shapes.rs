//! Small closed meshes with known area and volume (tests, examples).

use super::SurfaceMesh;

/// The unit cube [0, 1]³ as 6 outward quads (area 6, volume 1); vertex
/// x + 2y + 4z is at (x, y, z).
pub fn cube() -> SurfaceMesh {
    let positions = (0..8)
        .map(|i| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2 & 1) as f64])
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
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
