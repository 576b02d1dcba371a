//! A base mesh with the sharpness tags and scheme options a file gives it;
//! [`crate::io::read_shape`] and [`crate::io::write_shape`] read and write
//! it (OBJ with OpenSubdiv's `t` tags, crease files).

use super::{Boundary, CatmarkOptions, Creasing, Tags, TriangleRule};
use crate::surface::SurfaceMesh;

/// A base mesh with the tags and options a file gave it.
#[derive(Debug, Clone, PartialEq)]
pub struct SubdivShape {
    pub mesh: SurfaceMesh,
    pub tags: Tags,
    pub boundary: Boundary,
    pub triangles: TriangleRule,
    pub crease_method: Creasing,
}

impl SubdivShape {
    /// An untagged shape with the default options.
    pub fn new(mesh: SurfaceMesh) -> Self {
        SubdivShape {
            mesh,
            tags: Tags::default(),
            boundary: Boundary::default(),
            triangles: TriangleRule::default(),
            crease_method: Creasing::default(),
        }
    }

    /// The Catmull–Clark options the shape asks for.
    pub fn catmark_options(&self) -> CatmarkOptions {
        CatmarkOptions {
            boundary: self.boundary,
            triangles: self.triangles,
            creasing: self.crease_method,
        }
    }
}
