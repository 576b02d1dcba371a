//! PLY surfaces, `ascii`, `binary_little_endian` or `binary_big_endian`
//! (what VTK's `vtkPLYWriter` writes by default).
//!
//! Reading: the `vertex` element's `x y z` give positions, `nx ny nz` (all
//! three) normals, and every other scalar property (any PLY type) becomes a
//! per-vertex attribute of that name; vertex list properties are skipped.
//! The `face` element's `vertex_indices` (or `vertex_index`) list, with any
//! integer count and index types, gives the faces; its other properties and
//! all other elements are skipped. A file without a `face` element gives a
//! mesh without faces. The header is read as for point clouds
//! ([`read_points`](crate::io::read_points)).
//!
//! Writing: doubles for `x y z`, `nx ny nz` when the mesh has normals and
//! one property per attribute, then `face` with a `uchar` count (`int` when
//! a face has more than 255 vertices) and `int` indices (`uint` past 2³¹
//! vertices). Both formats read back bit for bit.

use crate::attributes::NamedArray;
use std::path::Path;

use super::{in_file, Faces};
use crate::io::num::Num;
use crate::io::points::{ascii_number, instance, ply_header, Cursor, Element, Format, Property};
use crate::io::samples::fmt_float;
use crate::io::tetdata::reserve;
use crate::io::text::{at, Tokens};
use crate::io::write_file;
use crate::surface::SurfaceMesh;
use crate::{Error, Result};

/// Reads a PLY file; see the module documentation.
pub fn read_ply(path: &Path) -> Result<SurfaceMesh> {
    let bytes = crate::io::bounded::read_whole(path)?;
    let mut t = Tokens::new(&bytes, 1);
    let h = ply_header(path, &mut t)?;
    let mut src = match h.format {
        Format::Ascii => Source::Ascii(path, t),
        Format::Binary { big } => Source::Binary(Cursor {
            path,
            bytes: &bytes,
            pos: t.pos(),
            big,
        }),
    };
    let mut vertices: Option<Vertices> = None;
    let mut faces: Option<Faces> = None;
    for (k, e) in h.elements.iter().enumerate() {
        if vertices.is_some() && faces.is_some() {
            break;
        }
        if e.properties.is_empty() {
            continue; // nothing to read, however large the count
        }
        if k == h.vertex {
            vertices = Some(read_vertices(&mut src, e, h.xyz, bytes.len())?);
        } else if e.name == "face" && faces.is_none() {
            let Some(v) = &vertices else {
                return Err(at(
                    path,
                    e.line,
                    "the face element comes before the vertex element",
                ));
            };
            faces = Some(read_faces(&mut src, e, v.positions.len())?);
        } else {
            skip(&mut src, e)?;
        }
    }
    let v = vertices.expect("the header has a vertex element with x, y, z");
    let mut mesh = faces.unwrap_or_default().into_mesh(path, v.positions)?;
    if let Some(normals) = v.normals {
        mesh = mesh.with_normals(normals).map_err(|e| in_file(path, e))?;
    }
    for a in v.attributes {
        mesh.add_attribute(a).map_err(|e| in_file(path, e))?;
    }
    Ok(mesh)
}

/// PLY data after the header.
enum Source<'a> {
    Ascii(&'a Path, Tokens<'a>),
    Binary(Cursor<'a>),
}

impl Source<'_> {
    /// The next value, of type `s`, in `what`; it must pass `ok`, else the
    /// error says it was not `expected`.
    fn value(
        &mut self,
        s: Num,
        what: &dyn Fn() -> String,
        ok: fn(f64) -> bool,
        expected: &str,
    ) -> Result<f64> {
        match self {
            Source::Ascii(path, t) => {
                let (v, token, line) = ascii_number(path, t, what)?;
                match ok(v) {
                    true => Ok(v),
                    false => Err(at(
                        path,
                        line,
                        format!("{} is {token:?}, expected {expected}", what()),
                    )),
                }
            }
            Source::Binary(c) => {
                let pos = c.pos;
                let v = c.scalar(s, what)?;
                match ok(v) {
                    true => Ok(v),
                    false => Err(c.err(pos, format!("{} is {v}, expected {expected}", what()))),
                }
            }
        }
    }

    /// Reads and drops a list: its count, then that many items.
    fn skip_list(&mut self, count: Num, item: Num, what: &dyn Fn() -> String) -> Result<()> {
        let n = self.value(count, what, whole, "a list count")?;
        if let Source::Binary(c) = self {
            // n < 2³² and item sizes ≤ 8: no overflow on 64-bit targets.
            let bytes = (n as usize).checked_mul(item.size());
            let pos = c.pos;
            let bytes =
                bytes.ok_or_else(|| c.err(pos, format!("{}: the list overflows", what())))?;
            c.take(bytes, what)?;
            return Ok(());
        }
        // Each item is a token: the file's end bounds the loop.
        for _ in 0..n as u64 {
            self.value(item, what, any, "a number")?;
        }
        Ok(())
    }
}

fn any(_: f64) -> bool {
    true
}

fn finite(v: f64) -> bool {
    v.is_finite()
}

/// A whole number that fits a u32.
fn whole(v: f64) -> bool {
    v.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(&v)
}

/// What the vertex element gives.
struct Vertices {
    positions: Vec<[f64; 3]>,
    normals: Option<Vec<[f64; 3]>>,
    attributes: Vec<NamedArray>,
}

/// What one vertex property is read into.
#[derive(Clone, Copy)]
enum Role {
    Position(usize),
    Normal(usize),
    Attribute(usize),
    Skip,
}

fn read_vertices(src: &mut Source, e: &Element, xyz: [usize; 3], len: usize) -> Result<Vertices> {
    let scalar = |name: &str| {
        e.properties
            .iter()
            .position(|(n, p)| n == name && matches!(p, Property::Scalar(_)))
    };
    let normal = ["nx", "ny", "nz"].map(scalar);
    let has_normals = normal.iter().all(Option::is_some);
    let mut roles = Vec::new();
    let mut attributes = Vec::new();
    for (p, (name, property)) in e.properties.iter().enumerate() {
        let role = if let Some(a) = xyz.iter().position(|&x| x == p) {
            Role::Position(a)
        } else if let Some(a) = normal.iter().position(|&n| n == Some(p) && has_normals) {
            Role::Normal(a)
        } else if matches!(property, Property::Scalar(_)) {
            attributes.push(NamedArray {
                name: name.clone(),
                values: Vec::new(),
            });
            Role::Attribute(attributes.len() - 1)
        } else {
            Role::Skip
        };
        roles.push(role);
    }
    let min_bytes = match src {
        Source::Ascii(..) => 2 * e.properties.len(),
        Source::Binary(_) => e.properties.len(),
    };
    let mut positions = reserve(e.count, len, min_bytes, "vertices")?;
    let mut normals = match has_normals {
        true => Some(reserve(e.count, len, min_bytes, "normals")?),
        false => None,
    };
    for i in 0..e.count {
        let (mut p, mut n) = ([0.0; 3], [0.0; 3]);
        for ((name, property), &role) in e.properties.iter().zip(&roles) {
            let what = || format!("{}, property {name}", instance(e, i));
            match (*property, role) {
                (Property::List { count, item }, _) => src.skip_list(count, item, &what)?,
                (Property::Scalar(s), Role::Position(a)) => {
                    p[a] = src.value(s, &what, finite, "a finite number")?
                }
                (Property::Scalar(s), Role::Normal(a)) => {
                    n[a] = src.value(s, &what, finite, "a finite number")?
                }
                (Property::Scalar(s), Role::Attribute(a)) => {
                    let v = src.value(s, &what, any, "a number")?;
                    attributes[a].values.push(v);
                }
                (Property::Scalar(_), Role::Skip) => unreachable!("scalars have a role"),
            }
        }
        positions.push(p);
        if let Some(normals) = &mut normals {
            normals.push(n);
        }
    }
    Ok(Vertices {
        positions,
        normals,
        attributes,
    })
}

fn read_faces(src: &mut Source, e: &Element, n: usize) -> Result<Faces> {
    let list = e.properties.iter().position(|(name, p)| {
        matches!(name.as_str(), "vertex_indices" | "vertex_index")
            && matches!(p, Property::List { item, .. } if item.is_integer())
    });
    let Some(list) = list else {
        let path = match src {
            Source::Ascii(path, _) => *path,
            Source::Binary(c) => c.path,
        };
        let message = "element face has no vertex_indices (or vertex_index) list of integers";
        return Err(at(path, e.line, message));
    };
    let mut faces = Faces::default();
    let mut face = Vec::new();
    for i in 0..e.count {
        for (p, (name, property)) in e.properties.iter().enumerate() {
            let what = || format!("{}, property {name}", instance(e, i));
            match *property {
                Property::Scalar(s) => {
                    src.value(s, &what, any, "a number")?;
                }
                Property::List { count, item } if p == list => {
                    let k = src.value(count, &what, whole, "a vertex count")?;
                    face.clear();
                    for _ in 0..k as u64 {
                        face.push(src.value(item, &what, whole, "a vertex index")? as u32);
                    }
                    // Where the face ends: the line or byte offset after it.
                    if let Err(m) = faces.push(&face, n) {
                        return Err(match src {
                            Source::Ascii(path, t) => {
                                at(path, t.line(), format!("{}: {m}", what()))
                            }
                            Source::Binary(c) => c.err(c.pos, format!("{}: {m}", what())),
                        });
                    }
                }
                Property::List { count, item } => src.skip_list(count, item, &what)?,
            }
        }
    }
    Ok(faces)
}

/// Reads and drops every instance of `e`.
fn skip(src: &mut Source, e: &Element) -> Result<()> {
    for i in 0..e.count {
        for (name, property) in &e.properties {
            let what = || format!("{}, property {name}", instance(e, i));
            match *property {
                Property::Scalar(s) => {
                    src.value(s, &what, any, "a number")?;
                }
                Property::List { count, item } => src.skip_list(count, item, &what)?,
            }
        }
    }
    Ok(())
}

/// Writes `mesh` as PLY, binary little endian or ASCII (never big endian);
/// see the module
/// documentation.
pub fn write_ply(mesh: &SurfaceMesh, path: &Path, binary: bool) -> Result<()> {
    let reserved = ["x", "y", "z", "nx", "ny", "nz"];
    for a in mesh.attributes() {
        if a.name.is_empty()
            || a.name
                .bytes()
                .any(|b| b.is_ascii_whitespace() || !b.is_ascii_graphic())
            || reserved.contains(&a.name.as_str())
        {
            return Err(Error::invalid(format!(
                "attribute name {:?} cannot be a PLY property name (it must be printable ASCII \
                 without spaces, and not x, y, z, nx, ny or nz)",
                a.name
            )));
        }
    }
    let mut header = format!(
        "ply\nformat {} 1.0\ncomment tessera surface mesh\nelement vertex {}\n\
         property double x\nproperty double y\nproperty double z\n",
        if binary {
            "binary_little_endian"
        } else {
            "ascii"
        },
        mesh.num_vertices()
    );
    if mesh.normals().is_some() {
        header += "property double nx\nproperty double ny\nproperty double nz\n";
    }
    for a in mesh.attributes() {
        header += &format!("property double {}\n", a.name);
    }
    let wide_count = mesh.faces().any(|f| f.len() > 255);
    let wide_index = mesh.num_vertices() > i32::MAX as usize;
    header += &format!(
        "element face {}\nproperty list {} {} vertex_indices\nend_header\n",
        mesh.num_faces(),
        if wide_count { "int" } else { "uchar" },
        if wide_index { "uint" } else { "int" },
    );
    write_file(path, |w| {
        w.write_all(header.as_bytes())?;
        for i in 0..mesh.num_vertices() {
            let mut values: Vec<f64> = mesh.positions()[i].to_vec();
            if let Some(n) = mesh.normals() {
                values.extend(n[i]);
            }
            values.extend(mesh.attributes().iter().map(|a| a.values[i]));
            if binary {
                for v in values {
                    w.write_all(&v.to_le_bytes())?;
                }
            } else {
                let text: Vec<String> = values.into_iter().map(fmt_float).collect();
                writeln!(w, "{}", text.join(" "))?;
            }
        }
        for f in mesh.faces() {
            if !binary {
                let text: Vec<String> = f.iter().map(u32::to_string).collect();
                writeln!(w, "{} {}", f.len(), text.join(" "))?;
                continue;
            }
            match wide_count {
                true => w.write_all(&(f.len() as i32).to_le_bytes())?,
                false => w.write_all(&[f.len() as u8])?,
            }
            for &v in f {
                w.write_all(&v.to_le_bytes())?; // int and uint agree below 2³¹
            }
        }
        Ok(())
    })
}
