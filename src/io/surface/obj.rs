//! Wavefront OBJ surfaces.
//!
//! Reading: `v x y z [w …]` (w and appended colours ignored), `vn x y z` and
//! `f` records whose corners are `v`, `v/vt`, `v//vn` or `v/vt/vn`, 1-based
//! or negative (relative to the records read so far); `#` starts a comment
//! and every other record (`vt`, `g`, `o`, `s`, `l`, `usemtl` …) is skipped.
//! OBJ normals belong to face corners; a [`SurfaceMesh`] has one per vertex,
//! so normals are kept only when every vertex is used by a face and all its
//! corners name normals of equal value; otherwise they are dropped.
//!
//! Writing: `v`, then `vn` when the mesh has normals (`f a//a …`), then `f`
//! records; numbers are written so that they read back exactly. Attributes
//! are not written.

use std::path::Path;

use super::Faces;
use crate::io::points::triple;
use crate::io::samples::fmt_float;
use crate::io::text::{at, Tokens};
use crate::io::write_file;
use crate::surface::SurfaceMesh;
use crate::{Error, Result};

/// Reads an OBJ file; see the module documentation.
pub fn read_obj(path: &Path) -> Result<SurfaceMesh> {
    let bytes = std::fs::read(path).map_err(|e| Error::io_at(path, e))?;
    let mut t = Tokens::new(&bytes, 1);
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut faces: Vec<(usize, Vec<Corner>)> = Vec::new();
    loop {
        let line = t.line();
        let Some(text) = t.rest_of_line() else { break };
        let text = text.split('#').next().unwrap_or("");
        let mut fields = text.split_ascii_whitespace();
        match fields.next() {
            Some("v") => positions.push(triple(path, line, "v", fields)?),
            Some("vn") => normals.push(triple(path, line, "vn", fields)?),
            Some("f") => {
                let mut corners = Vec::new();
                for field in fields {
                    corners.push(corner(path, line, field, positions.len(), normals.len())?);
                }
                faces.push((line, corners));
            }
            _ => {}
        }
    }
    let n = positions.len();
    let mut out = Faces::default();
    let mut vertex_normals: Vec<Option<u32>> = vec![None; n];
    let mut keep_normals = true;
    let mut face = Vec::new();
    for (line, corners) in &faces {
        face.clear();
        face.extend(corners.iter().map(|c| c.0));
        out.push(&face, n).map_err(|m| at(path, *line, m))?;
        for &(v, vn) in corners {
            let slot = &mut vertex_normals[v as usize];
            match (vn, *slot) {
                (None, _) => keep_normals = false,
                (Some(vn), None) => *slot = Some(vn),
                (Some(vn), Some(old)) => {
                    keep_normals &= normals[vn as usize] == normals[old as usize]
                }
            }
        }
    }
    let per_vertex: Option<Vec<[f64; 3]>> = vertex_normals
        .iter()
        .map(|vn| vn.map(|k| normals[k as usize]))
        .collect();
    let mesh = out.into_mesh(path, positions)?;
    match per_vertex.filter(|_| keep_normals && n > 0) {
        Some(normals) => mesh
            .with_normals(normals)
            .map_err(|e| super::in_file(path, e)),
        None => Ok(mesh),
    }
}

/// A face corner as 0-based (vertex, normal); faces are kept with their line.
type Corner = (u32, Option<u32>);

/// One `v[/vt][/vn]` corner of an `f` record, as 0-based (vertex, normal).
/// Positive indices may refer to vertices defined later (checked when the
/// face is added); negative ones count back from the `defined` so far.
fn corner(
    path: &Path,
    line: usize,
    field: &str,
    vertices: usize,
    normals: usize,
) -> Result<Corner> {
    let mut parts = field.split('/');
    let resolve = |part: &str, what: &str, defined: usize| -> Result<u32> {
        let bad = |why: &str| {
            at(
                path,
                line,
                format!("face corner {field:?}: {what} index {part:?} {why}"),
            )
        };
        let k: i64 = part.parse().map_err(|_| bad("is not an integer"))?;
        let zero_based = match k {
            0 => return Err(bad("is 0 (OBJ indices start at 1)")),
            k if k > 0 => k - 1,
            k => defined as i64 + k,
        };
        if zero_based < 0 {
            return Err(bad(&format!(
                "reaches before the first of the {defined} {what}s so far"
            )));
        }
        u32::try_from(zero_based).map_err(|_| bad("does not fit 32 bits"))
    };
    let v = resolve(parts.next().unwrap_or(""), "vertex", vertices)?;
    let _texture = parts.next();
    let vn = match parts.next() {
        None | Some("") => None,
        Some(part) => {
            let vn = resolve(part, "normal", normals)?;
            if vn as usize >= normals {
                let message = format!(
                    "face corner {field:?}: normal {} is not defined (there are {normals} so far)",
                    vn as u64 + 1
                );
                return Err(at(path, line, message));
            }
            Some(vn)
        }
    };
    if parts.next().is_some() {
        let message = format!("face corner {field:?}: expected v, v/vt, v//vn or v/vt/vn");
        return Err(at(path, line, message));
    }
    Ok((v, vn))
}

/// Writes `mesh` as OBJ; see the module documentation.
pub fn write_obj(mesh: &SurfaceMesh, path: &Path) -> Result<()> {
    write_file(path, |w| {
        writeln!(w, "# tessera surface mesh")?;
        for p in mesh.positions() {
            let [x, y, z] = p.map(fmt_float);
            writeln!(w, "v {x} {y} {z}")?;
        }
        for n in mesh.normals().unwrap_or(&[]) {
            let [x, y, z] = n.map(fmt_float);
            writeln!(w, "vn {x} {y} {z}")?;
        }
        let with_normals = mesh.normals().is_some();
        for f in mesh.faces() {
            w.write_all(b"f")?;
            for &v in f {
                match with_normals {
                    true => write!(w, " {}//{}", v as u64 + 1, v as u64 + 1)?,
                    false => write!(w, " {}", v as u64 + 1)?,
                }
            }
            writeln!(w)?;
        }
        Ok(())
    })
}
