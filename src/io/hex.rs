//! Files of hexahedral meshes ([`HexMesh`]): VTK legacy unstructured grids
//! of VTK_HEXAHEDRON cells (read and written by [`vtk::ugrid`](super::vtk::ugrid),
//! the tetrahedral reader's code with cell type 12), the boundary quads as
//! OBJ, and the crease tags MLCS takes ([`HexTags`]) as text.
//!
//! A tags file has one record per line, vertex indices 0-based:
//! `corner v`, `edge a b`, `face a b c d`; `#` starts a comment and blank
//! lines are skipped. The reader checks only the syntax: whether the tags
//! name vertices, edges and faces of a mesh is for
//! [`subdivide_hex`](crate::subdiv::subdivide_hex) to say.

use std::path::Path;

use super::surface::obj::write_obj;
use super::text::at;
use super::vtk::ugrid;
use crate::hex::HexMesh;
use crate::subdiv::HexTags;
use crate::Result;

/// Reads a VTK legacy unstructured grid of hexahedra, ASCII or BINARY, in
/// the ≤ 4.2 or 5.x cell layout ([`ugrid::read_hex_ugrid`]). One-component
/// point arrays become attributes. `Parse` for malformed files and cells of
/// another type (naming the cell, its type and the line); the mesh's own
/// validation errors (e.g. `Degenerate` for an inverted hex) name the file.
pub fn read_hex_vtk(path: &Path) -> Result<HexMesh> {
    ugrid::read_hex_ugrid(path)
}

/// Writes `mesh` as an ASCII VTK legacy unstructured grid (version 4.2,
/// `double` points in shortest round-trip form, cell type 12, attributes
/// as `POINT_DATA`); [`read_hex_vtk`] reads it back bit for bit.
pub fn write_hex_vtk(mesh: &HexMesh, path: &Path) -> Result<()> {
    ugrid::write_hex_ugrid(path, mesh, false)
}

/// Writes the boundary of `mesh` ([`HexMesh::boundary`]: outward quads on
/// the boundary vertices) as OBJ.
pub fn write_hex_boundary_obj(mesh: &HexMesh, path: &Path) -> Result<()> {
    let (surface, _) = mesh.boundary()?;
    write_obj(&surface, path)
}

/// Reads a tags file (module documentation). `Parse` errors name the file
/// and the line; `Io` when it cannot be read.
pub fn read_hex_tags(path: &Path) -> Result<HexTags> {
    let text = crate::io::read_text(path)?;
    let mut tags = HexTags::default();
    for (k, line) in text.lines().enumerate() {
        let content = line.split('#').next().unwrap_or("");
        let fields: Vec<&str> = content.split_ascii_whitespace().collect();
        tag_line(&mut tags, &fields).map_err(|m| at(path, k + 1, m))?;
    }
    Ok(tags)
}

/// Adds the record of one line's `fields` (comment removed) to `tags`.
fn tag_line(tags: &mut HexTags, fields: &[&str]) -> std::result::Result<(), String> {
    let Some((&record, args)) = fields.split_first() else {
        return Ok(());
    };
    let wanted = match record {
        "corner" => 1,
        "edge" => 2,
        "face" => 4,
        _ => {
            return Err(format!(
                "unknown record {record:?} (expected corner, edge or face)"
            ))
        }
    };
    if args.len() != wanted {
        return Err(format!(
            "{record} takes {wanted} vertex indices, found {}",
            args.len()
        ));
    }
    let mut v = [0u32; 4];
    for (slot, a) in v.iter_mut().zip(args) {
        *slot = a.parse().map_err(|_| {
            format!("{record}: {a:?} is not a vertex index (a non-negative 32-bit integer)")
        })?;
    }
    match wanted {
        1 => tags.corners.push(v[0]),
        2 => tags.edges.push([v[0], v[1]]),
        _ => tags.faces.push(v),
    }
    Ok(())
}

#[cfg(test)]
mod tests;
