//! Object File Format (`.off`) surfaces: an `OFF` line (the counts may
//! follow on it), `vertices faces edges`, one `x y z` line per vertex, one
//! `n i1 … in` line per face with 0-based indices. Tokens after the ones
//! needed on a line (colours) are ignored, `#` starts a comment and blank
//! lines are skipped. The variants `STOFF`, `COFF`, `NOFF`, `4OFF`, `nOFF`
//! and their combinations, and `OFF BINARY`, are refused with an error
//! naming them. Normals and attributes are not written.

use std::path::Path;

use super::Faces;
use crate::io::samples::fmt_float;
use crate::io::tetdata::reserve;
use crate::io::text::{at, Tokens};
use crate::io::write_file;
use crate::surface::SurfaceMesh;
use crate::Result;

/// Reads an OFF file; see the module documentation.
pub fn read_off(path: &Path) -> Result<SurfaceMesh> {
    read_off_with(path, false)
}

/// Reads an OFF file as [`read_off`] does, except that a face may list a
/// vertex more than once (see `SurfaceMesh::from_polygons`).
pub fn read_off_polygons(path: &Path) -> Result<SurfaceMesh> {
    read_off_with(path, true)
}

/// [`read_off`], faces listing a vertex twice allowed when `repeats`.
fn read_off_with(path: &Path, repeats: bool) -> Result<SurfaceMesh> {
    let bytes = crate::io::bounded::read_whole(path)?;
    let mut t = Tokens::new(&bytes, 1);
    // Non-blank, comment-stripped lines with their numbers.
    let mut lines = std::iter::from_fn(move || loop {
        let line = t.line();
        let text = t.rest_of_line()?;
        let text = text.split('#').next().unwrap_or("");
        if !text.trim().is_empty() {
            return Some((line, text));
        }
    });
    let Some((line, first)) = lines.next() else {
        return Err(at(path, 1, "the file is empty, expected \"OFF\""));
    };
    let mut fields = first.split_ascii_whitespace();
    let magic = fields.next().unwrap_or("");
    if magic != "OFF" && magic.ends_with("OFF") {
        let message = format!(
            "{magic:?} files are not supported: only plain \"OFF\" (the ST, C, N, 4 and n \
             prefixes add texture coordinates, colours, normals or other dimensions)"
        );
        return Err(at(path, line, message));
    }
    if magic != "OFF" {
        let shown: String = first.chars().take(32).collect();
        return Err(at(path, line, format!("expected \"OFF\", found {shown:?}")));
    }
    let mut rest: Vec<&str> = fields.collect();
    if rest
        .first()
        .is_some_and(|w| w.eq_ignore_ascii_case("binary"))
    {
        return Err(at(path, line, "binary OFF is not supported (only ASCII)"));
    }
    let mut count_line = line;
    if rest.is_empty() {
        let Some((l, text)) = lines.next() else {
            return Err(at(
                path,
                line,
                "the file ends before the vertex and face counts",
            ));
        };
        (count_line, rest) = (l, text.split_ascii_whitespace().collect());
    }
    let count = |k: usize, what: &str| -> Result<usize> {
        let field = rest.get(k).copied().unwrap_or("");
        field.parse().map_err(|_| {
            let message = format!("the {what} count is {field:?}, expected a non-negative integer");
            at(path, count_line, message)
        })
    };
    let (nv, nf) = (count(0, "vertex")?, count(1, "face")?);
    let mut positions = reserve(nv, bytes.len(), 6, "vertices")?;
    for i in 0..nv {
        let Some((line, text)) = lines.next() else {
            let message = format!("the file ends after {i} of {nv} vertices");
            return Err(at(path, count_line, message));
        };
        let mut fields = text.split_ascii_whitespace();
        let mut p = [0.0; 3];
        for (axis, c) in p.iter_mut().enumerate() {
            let field = fields.next().unwrap_or("");
            *c = field
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| {
                    let name = ["x", "y", "z"][axis];
                    let message =
                        format!("vertex {i}: {name} is {field:?}, expected a finite number");
                    at(path, line, message)
                })?;
        }
        positions.push(p);
    }
    let mut faces = Faces::new(0, repeats);
    let mut face = Vec::new();
    for i in 0..nf {
        let Some((line, text)) = lines.next() else {
            let message = format!("the file ends after {i} of {nf} faces");
            return Err(at(path, count_line, message));
        };
        let mut fields = text.split_ascii_whitespace();
        let size = fields.next().unwrap_or("");
        let k: usize = size.parse().map_err(|_| {
            let message = format!("face {i}: the vertex count is {size:?}, expected an integer");
            at(path, line, message)
        })?;
        face.clear();
        for j in 0..k {
            let field = fields.next().unwrap_or("");
            let v = field.parse::<u32>().map_err(|_| {
                let message =
                    format!("face {i}: index {j} of {k} is {field:?}, expected a vertex index");
                at(path, line, message)
            })?;
            face.push(v);
        }
        faces
            .push(&face, nv)
            .map_err(|m| at(path, line, format!("face {i}: {m}")))?;
    }
    faces.into_mesh(path, positions)
}

/// Writes the positions and faces of `mesh` as OFF.
pub fn write_off(mesh: &SurfaceMesh, path: &Path) -> Result<()> {
    write_file(path, |w| {
        writeln!(w, "OFF\n{} {} 0", mesh.num_vertices(), mesh.num_faces())?;
        for p in mesh.positions() {
            let [x, y, z] = p.map(fmt_float);
            writeln!(w, "{x} {y} {z}")?;
        }
        for f in mesh.faces() {
            write!(w, "{}", f.len())?;
            for v in f {
                write!(w, " {v}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}
