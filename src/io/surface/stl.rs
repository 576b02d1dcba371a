//! STL surfaces: triangles only, each with its own three corners.
//!
//! Reading accepts ASCII (`solid … facet normal … outer loop vertex x y z ×3
//! endloop endfacet … endsolid`, keywords in any case) and binary (80-byte
//! header, u32 count, 50 bytes per triangle: f32 normal, 3 × f32 corners, u16
//! attribute); its size must be exactly 84 + 50 × count, so a count that
//! disagrees with the data is an error. A file starting with `solid` is
//! binary when its size is exactly 84 + 50 × count. Corners with bit-equal coordinates become one
//! vertex, numbered in order of first appearance; facet normals and
//! attribute words are ignored, and triangles with two equal corners dropped.
//!
//! Writing is binary: faces are fan-triangulated, positions rounded to f32
//! and each facet normal computed from its corners (zero when degenerate).

use std::collections::HashMap;
use std::path::Path;

use super::Faces;
use crate::io::text::{at, Tokens};
use crate::io::write_file;
use crate::surface::SurfaceMesh;
use crate::{Error, Result};

/// Reads an ASCII or binary STL file; see the module documentation.
pub fn read_stl(path: &Path) -> Result<SurfaceMesh> {
    let bytes = crate::io::bounded::read_whole(path)?;
    let count = bytes
        .get(80..84)
        .map(|b| u32::from_le_bytes(b.try_into().unwrap()));
    let binary_size = count.map(|n| 84 + 50 * n as u64);
    let mut merge = Merge::default();
    if !bytes.starts_with(b"solid") || binary_size == Some(bytes.len() as u64) {
        read_binary(path, &bytes, &mut merge)?;
    } else {
        read_ascii(path, &bytes, &mut merge)?;
    }
    merge.faces.into_mesh(path, merge.positions)
}

/// Triangles with their corners merged by exact coordinates.
#[derive(Default)]
struct Merge {
    positions: Vec<[f64; 3]>,
    ids: HashMap<[u64; 3], u32>,
    faces: Faces,
}

impl Merge {
    fn vertex(&mut self, p: [f64; 3]) -> u32 {
        // +0.0 and −0.0 are the same point.
        let key = p.map(|c| (c + 0.0).to_bits());
        *self.ids.entry(key).or_insert_with(|| {
            self.positions.push(p);
            (self.positions.len() - 1) as u32
        })
    }

    /// Adds a triangle unless two corners are equal; `Err` says what is wrong
    /// with it.
    fn triangle(&mut self, corners: [[f64; 3]; 3]) -> std::result::Result<(), String> {
        if let Some(c) = corners.iter().flatten().find(|c| !c.is_finite()) {
            return Err(format!(
                "a corner coordinate is {c}, expected a finite number"
            ));
        }
        let t = corners.map(|p| self.vertex(p));
        if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
            return Ok(()); // degenerate: no face to keep
        }
        self.faces.push(&t, self.positions.len())
    }
}

fn read_binary(path: &Path, bytes: &[u8], merge: &mut Merge) -> Result<()> {
    let Some(count) = bytes.get(80..84) else {
        return Err(Error::parse(format!(
            "{}: {} bytes is too short for binary STL (an 80-byte header and a triangle count)",
            path.display(),
            bytes.len()
        )));
    };
    let count = u32::from_le_bytes(count.try_into().unwrap()) as usize;
    let data = &bytes[84..];
    if data.len() as u64 != count as u64 * 50 {
        let problem = match data.len() as u64 > count as u64 * 50 {
            true => "more than",
            false => "fewer than",
        };
        return Err(Error::parse(format!(
            "{}: binary STL: the header promises {count} triangles ({} bytes), \
             the file holds {problem} that: {} bytes after it",
            path.display(),
            count as u64 * 50,
            data.len()
        )));
    }
    for (i, record) in data.chunks_exact(50).take(count).enumerate() {
        let f = |k: usize| {
            let b = &record[12 + 4 * k..16 + 4 * k];
            f32::from_le_bytes(b.try_into().unwrap()) as f64
        };
        let corners = [0, 1, 2].map(|c| [f(3 * c), f(3 * c + 1), f(3 * c + 2)]);
        merge.triangle(corners).map_err(|m| {
            Error::parse(format!(
                "{}: byte offset {}: triangle {i}: {m}",
                path.display(),
                84 + 50 * i
            ))
        })?;
    }
    Ok(())
}

fn read_ascii(path: &Path, bytes: &[u8], merge: &mut Merge) -> Result<()> {
    let mut t = Tokens::new(bytes, 1);
    t.rest_of_line(); // "solid [name]"
    let expect = |t: &mut Tokens, word: &str| -> Result<usize> {
        match t.next_token() {
            Some((w, line)) if w.eq_ignore_ascii_case(word) => Ok(line),
            Some((w, line)) => Err(at(path, line, format!("expected {word:?}, found {w:?}"))),
            None => Err(at(
                path,
                t.line(),
                format!("the file ends, expected {word:?}"),
            )),
        }
    };
    let mut facet = 0;
    loop {
        match t.next_token() {
            Some((w, _)) if w.eq_ignore_ascii_case("endsolid") => return Ok(()),
            Some((w, _)) if w.eq_ignore_ascii_case("facet") => {}
            Some((w, line)) => {
                return Err(at(
                    path,
                    line,
                    format!("expected \"facet\" or \"endsolid\", found {w:?}"),
                ))
            }
            None => return Err(at(path, t.line(), "the file ends before \"endsolid\"")),
        }
        expect(&mut t, "normal")?;
        for _ in 0..3 {
            number(path, &mut t, facet)?;
        }
        expect(&mut t, "outer")?;
        let line = expect(&mut t, "loop")?;
        let mut corners = [[0.0; 3]; 3];
        for c in &mut corners {
            expect(&mut t, "vertex")?;
            for x in c.iter_mut() {
                *x = number(path, &mut t, facet)?;
            }
        }
        expect(&mut t, "endloop")?;
        expect(&mut t, "endfacet")?;
        merge
            .triangle(corners)
            .map_err(|m| at(path, line, format!("facet {facet}: {m}")))?;
        facet += 1;
    }
}

fn number(path: &Path, t: &mut Tokens, facet: usize) -> Result<f64> {
    match t.next_token() {
        Some((w, line)) => w
            .parse()
            .map_err(|_| at(path, line, format!("facet {facet}: {w:?} is not a number"))),
        None => Err(at(
            path,
            t.line(),
            format!("the file ends in facet {facet}"),
        )),
    }
}

/// Writes `mesh` as binary STL; see the module documentation.
pub fn write_stl(mesh: &SurfaceMesh, path: &Path) -> Result<()> {
    let triangles = mesh.triangles();
    let count = u32::try_from(triangles.len()).map_err(|_| {
        Error::invalid(format!(
            "{} triangles exceed the u32 count of binary STL",
            triangles.len()
        ))
    })?;
    write_file(path, |w| {
        let mut header = [b' '; 80];
        header[..22].copy_from_slice(b"tessera surface mesh  ");
        w.write_all(&header)?;
        w.write_all(&count.to_le_bytes())?;
        for t in triangles {
            let [a, b, c] = t.map(|v| mesh.positions()[v as usize].map(|x| x as f32));
            let (u, v) = (
                [0, 1, 2].map(|k| b[k] - a[k]),
                [0, 1, 2].map(|k| c[k] - a[k]),
            );
            let n = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            let n = n.map(|x| if len > 0.0 { x / len } else { 0.0 });
            for x in [n, a, b, c].iter().flatten() {
                w.write_all(&x.to_le_bytes())?;
            }
            w.write_all(&[0, 0])?;
        }
        Ok(())
    })
}
