//! Unvalidated tetrahedral-mesh data as files and generators produce it; a
//! [`TetMesh`](super::TetMesh) is built from it after validation.

use crate::attributes::NamedArray;

/// Raw tetrahedral mesh: positions, 0-based vertex indices, optional
/// attributes and markers. Nothing is checked here: indices may be out of
/// range and tets inverted until [`TetMesh::from_data`](super::TetMesh::from_data) says so.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TetData {
    /// Vertex positions, world units.
    pub points: Vec<[f64; 3]>,
    /// Tets as 4 vertex indices (0-based), ideally positively oriented:
    /// det[x1−x0, x2−x0, x3−x0] > 0.
    pub tets: Vec<[u32; 4]>,
    /// Per-vertex attributes (each `points.len()` values).
    pub point_attributes: Vec<NamedArray>,
    /// Per-vertex boundary markers (TetGen `.node`), if present.
    pub point_markers: Option<Vec<i32>>,
    /// Per-tet attributes, e.g. TetGen region attributes (each `tets.len()` values).
    pub tet_attributes: Vec<NamedArray>,
    /// Triangles of a TetGen `.face` file (0-based), if one was read.
    pub faces: Vec<[u32; 3]>,
    /// Markers of `faces`, if present.
    pub face_markers: Option<Vec<i32>>,
}
