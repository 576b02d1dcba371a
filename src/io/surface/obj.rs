//! Wavefront OBJ surfaces.
//!
//! Reading: `v x y z [w …]` (w and appended colours ignored), `vt u [v [w]]`,
//! `vn x y z` and `f` records whose corners are `v`, `v/vt`, `v//vn` or
//! `v/vt/vn`, 1-based or negative (relative to the records read so far);
//! `#` starts a comment and every other record of the OBJ specification
//! (`g`, `o`, `s`, `l`, `usemtl` …) is skipped; a line that is not UTF-8 or
//! starts with a keyword the specification does not define is an error, so
//! that a binary file named `.obj` is not read as an empty mesh. Texture coordinates are checked (finite numbers,
//! corners naming defined ones) and then dropped: a [`SurfaceMesh`] has no
//! place for them. OBJ normals belong to face corners; a [`SurfaceMesh`]
//! has one per vertex, so normals are kept only when every vertex is used
//! by a face and all its corners name normals of equal value; otherwise
//! they are dropped. [`read_obj_tagged`] also returns the `t` (tag) records,
//! which `subdiv::read_shape` interprets.
//!
//! Writing: `v`, then `vn` when the mesh has normals (`f a//a …`), then `f`
//! records; numbers are written in the shortest form that reads back to the
//! same f64 bit for bit. Attributes are not written.

use std::path::Path;

use super::Faces;
use crate::io::points::triple;
use crate::io::samples::fmt_float;
use crate::io::text::{at, Tokens};
use crate::io::write_file;
use crate::surface::SurfaceMesh;
use crate::Result;

/// Reads an OBJ file; see the module documentation.
pub fn read_obj(path: &Path) -> Result<SurfaceMesh> {
    read_obj_tagged(path).map(|(mesh, _)| mesh)
}

/// A `t` record of an OBJ file: its 1-based line and its fields after `t`
/// (comment removed).
pub type TagRecord = (usize, Vec<String>);

/// Reads an OBJ file as [`read_obj`] does, also returning its `t` records
/// in file order, uninterpreted.
pub fn read_obj_tagged(path: &Path) -> Result<(SurfaceMesh, Vec<TagRecord>)> {
    read_obj_with(path, false)
}

/// Reads an OBJ file as [`read_obj_tagged`] does, except that a face may
/// list a vertex more than once (see `SurfaceMesh::from_polygons`), as in
/// the subdivision shapes OpenSubdiv refines.
pub fn read_obj_polygons_tagged(path: &Path) -> Result<(SurfaceMesh, Vec<TagRecord>)> {
    read_obj_with(path, true)
}

/// [`read_obj_tagged`], faces listing a vertex twice allowed when `repeats`.
fn read_obj_with(path: &Path, repeats: bool) -> Result<(SurfaceMesh, Vec<TagRecord>)> {
    let bytes = crate::io::bounded::read_whole(path)?;
    let mut t = Tokens::new(&bytes, 1);
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut textures = 0usize;
    let mut tags = Vec::new();
    let mut faces: Vec<(usize, Vec<Corner>)> = Vec::new();
    loop {
        let line = t.line();
        let Some(text) = t.text_line(path)? else {
            break;
        };
        let text = text.split('#').next().unwrap_or("");
        let mut fields = text.split_ascii_whitespace();
        match fields.next() {
            Some("v") => positions.push(triple(path, line, "v", fields)?),
            Some("vn") => normals.push(triple(path, line, "vn", fields)?),
            Some("vt") => {
                texture(path, line, fields)?;
                textures += 1;
            }
            Some("t") => tags.push((line, fields.map(str::to_owned).collect())),
            Some("f") => {
                let mut corners = Vec::new();
                let defined = [positions.len(), textures, normals.len()];
                for field in fields {
                    corners.push(corner(path, line, field, defined)?);
                }
                faces.push((line, corners));
            }
            Some(keyword) if OTHER_KEYWORDS.contains(&keyword) => {}
            Some(keyword) => {
                let shown: String = keyword.chars().take(32).collect();
                return Err(at(
                    path,
                    line,
                    format!("{shown:?} is not an OBJ record keyword"),
                ));
            }
            None => {}
        }
    }
    let n = positions.len();
    let mut out = Faces::new(1, repeats);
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
    let mesh = match per_vertex.filter(|_| keep_normals && n > 0) {
        Some(normals) => mesh
            .with_normals(normals)
            .map_err(|e| super::in_file(path, e))?,
        None => mesh,
    };
    Ok((mesh, tags))
}

/// The keywords of the OBJ specification (and OpenSubdiv's `t` tags, read
/// above) whose records a surface mesh has no use for: skipped.
const OTHER_KEYWORDS: [&str; 36] = [
    "vp",
    "g",
    "o",
    "s",
    "mg",
    "l",
    "p",
    "usemtl",
    "mtllib",
    "maplib",
    "usemap",
    "lod",
    "shadow_obj",
    "trace_obj",
    "bevel",
    "c_interp",
    "d_interp",
    "cstype",
    "deg",
    "bmat",
    "step",
    "curv",
    "curv2",
    "surf",
    "parm",
    "trim",
    "hole",
    "scrv",
    "sp",
    "end",
    "con",
    "ctech",
    "stech",
    "call",
    "csh",
    "res",
];

/// Checks a `vt u [v [w]]` record: one to three finite numbers.
fn texture<'a>(path: &Path, line: usize, fields: impl Iterator<Item = &'a str>) -> Result<()> {
    let mut count = 0;
    for field in fields {
        count += 1;
        if count > 3 || !field.parse::<f64>().is_ok_and(f64::is_finite) {
            let message = format!("vt: {field:?} is not the 1 to 3 finite numbers u [v [w]]");
            return Err(at(path, line, message));
        }
    }
    match count {
        0 => Err(at(path, line, "vt: expected u [v [w]]")),
        _ => Ok(()),
    }
}

/// A face corner as 0-based (vertex, normal); faces are kept with their line.
type Corner = (u32, Option<u32>);

/// One `v[/vt][/vn]` corner of an `f` record, as 0-based (vertex, normal).
/// Positive vertex indices may refer to vertices defined later (checked
/// when the face is added); texture and normal indices must name records
/// already read. Negative indices count back from the vertices, texture
/// coordinates and normals `defined` so far.
fn corner(path: &Path, line: usize, field: &str, defined: [usize; 3]) -> Result<Corner> {
    let [vertices, textures, normals] = defined;
    let mut parts = field.split('/');
    let resolve = |part: &str, (what, plural): (&str, &str), defined: usize| -> Result<u32> {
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
                "reaches before the first of the {defined} {plural} so far"
            )));
        }
        u32::try_from(zero_based).map_err(|_| bad("does not fit 32 bits"))
    };
    let v = resolve(parts.next().unwrap_or(""), ("vertex", "vertices"), vertices)?;
    if let Some(part) = parts.next().filter(|p| !p.is_empty()) {
        let vt = resolve(
            part,
            ("texture coordinate", "texture coordinates"),
            textures,
        )?;
        if vt as usize >= textures {
            let message = format!(
                "face corner {field:?}: texture coordinate {} is not defined (there are {textures} so far)",
                vt as u64 + 1
            );
            return Err(at(path, line, message));
        }
    }
    let vn = match parts.next() {
        None | Some("") => None,
        Some(part) => {
            let vn = resolve(part, ("normal", "normals"), normals)?;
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
    write_obj_tagged(mesh, path, &[])
}

/// Writes `mesh` as OBJ followed by one `t` record per entry of `tags`
/// (each the text after `t `, e.g. `crease 2/1/0 0 1 10`).
pub fn write_obj_tagged(mesh: &SurfaceMesh, path: &Path, tags: &[String]) -> Result<()> {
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
        for tag in tags {
            writeln!(w, "t {tag}")?;
        }
        Ok(())
    })
}
