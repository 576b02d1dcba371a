//! Surface meshes ([`SurfaceMesh`]) in files, chosen by extension
//! (case-insensitive) in [`read_surface`] and [`write_surface`]:
//!
//! * `.obj`: Wavefront OBJ ([`obj`]): positions, normals, polygons;
//! * `.ply`: PLY ([`ply`]), ASCII or binary little endian: positions,
//!   normals, per-vertex scalars, polygons; written as binary;
//! * `.off`: Object File Format ([`off`]): positions and polygons;
//! * `.vtk`: VTK legacy ASCII `POLYDATA` ([`polydata`]): positions,
//!   polygons, point scalars and normals;
//! * `.stl`: STL ([`stl`]), ASCII or binary: triangles, whose equal corners
//!   are merged into shared vertices; written as binary (f32 positions).
//!
//! Errors: `Io` naming the file; `Parse` naming the file, the line (text) or
//! byte offset (binary) and what was expected; `InvalidArgument` for an
//! unknown extension or a mesh the format cannot hold.

pub mod obj;
pub mod off;
pub mod ply;
pub mod stl;

pub use crate::io::vtk::polydata;

#[cfg(test)]
mod tests;

use std::path::Path;

use super::extension;
use crate::surface::{repeated_vertex, SurfaceMesh};
use crate::{Error, Result};

/// Reads a surface mesh, choosing the format by extension (see the module
/// documentation).
pub fn read_surface(path: &Path) -> Result<SurfaceMesh> {
    match extension(path).as_deref() {
        Some("obj") => obj::read_obj(path),
        Some("ply") => ply::read_ply(path),
        Some("off") => off::read_off(path),
        Some("vtk") => polydata::read_polydata(path),
        Some("stl") => stl::read_stl(path),
        _ => Err(unknown(path)),
    }
}

/// Reads a surface mesh as [`read_surface`] does, except that OBJ and OFF
/// faces may list a vertex more than once (see
/// [`SurfaceMesh::from_polygons`]); the other formats are read as by
/// [`read_surface`].
pub fn read_surface_polygons(path: &Path) -> Result<SurfaceMesh> {
    match extension(path).as_deref() {
        Some("obj") => obj::read_obj_polygons_tagged(path).map(|(mesh, _)| mesh),
        Some("off") => off::read_off_polygons(path),
        _ => read_surface(path),
    }
}

/// Writes a surface mesh, choosing the format by extension: OBJ, binary
/// PLY, OFF, ASCII VTK `POLYDATA` or binary STL. What each format drops
/// (attributes, normals) is in its module documentation.
pub fn write_surface(mesh: &SurfaceMesh, path: &Path) -> Result<()> {
    match extension(path).as_deref() {
        Some("obj") => obj::write_obj(mesh, path),
        Some("ply") => ply::write_ply(mesh, path, true),
        Some("off") => off::write_off(mesh, path),
        Some("vtk") => polydata::write_polydata(mesh, path),
        Some("stl") => stl::write_stl(mesh, path),
        _ => Err(unknown(path)),
    }
}

fn unknown(path: &Path) -> Error {
    Error::invalid(format!(
        "{}: unknown surface mesh format (expected .obj, .ply, .off, .vtk or .stl)",
        path.display()
    ))
}

/// Faces as a reader collects them, each checked when it is added so that
/// the error can name where it was read.
#[derive(Default)]
pub(crate) struct Faces {
    offsets: Vec<usize>,
    indices: Vec<u32>,
    /// The number the file gives its first vertex (1 for OBJ, else 0):
    /// messages show the file's own indices.
    base: u64,
    /// Whether a face may list a vertex more than once (see
    /// [`SurfaceMesh::from_polygons`]).
    repeats: bool,
}

impl Faces {
    /// Faces of a file that numbers its first vertex `base`, which may list
    /// a vertex more than once when `repeats`.
    pub fn new(base: u64, repeats: bool) -> Self {
        Faces {
            base,
            repeats,
            ..Faces::default()
        }
    }

    /// Appends `face`, whose (0-based) indices must be below `n`; `Err` says
    /// what is wrong with it (too few vertices, an index out of range, a
    /// repeat unless allowed), in the file's numbering.
    pub fn push(&mut self, face: &[u32], n: usize) -> std::result::Result<(), String> {
        let shown = |v: u32| v as u64 + self.base;
        if face.len() < 3 {
            return Err(format!(
                "a face of {} vertices, expected at least 3",
                face.len()
            ));
        }
        if let Some(&v) = face.iter().find(|&&v| v as usize >= n) {
            let numbered = match (self.base, n) {
                (0, _) | (_, 0) => String::new(),
                (b, n) => format!(", numbered {b} to {}", n as u64 - 1 + b),
            };
            return Err(format!(
                "vertex index {} is out of range (there are {n} vertices{numbered})",
                shown(v)
            ));
        }
        if let Some(v) = repeated_vertex(face).filter(|_| !self.repeats) {
            return Err(format!("the face repeats vertex {}", shown(v)));
        }
        if self.offsets.is_empty() {
            self.offsets.push(0);
        }
        self.indices.extend_from_slice(face);
        self.offsets.push(self.indices.len());
        Ok(())
    }

    /// The mesh of `positions` and these faces; `path` names the file in
    /// the (unexpected) error.
    pub fn into_mesh(mut self, path: &Path, positions: Vec<[f64; 3]>) -> Result<SurfaceMesh> {
        if self.offsets.is_empty() {
            self.offsets.push(0);
        }
        match self.repeats {
            true => SurfaceMesh::from_polygons(positions, self.offsets, self.indices),
            false => SurfaceMesh::from_parts(positions, self.offsets, self.indices),
        }
        .map_err(|e| in_file(path, e))
    }
}

/// Converts a validation error of a mesh built from a file to a parse error
/// naming the file.
pub(crate) fn in_file(path: &Path, e: Error) -> Error {
    Error::parse(format!("{}: {}", path.display(), e.message))
}
