//! Subdivision shapes ([`SubdivShape`]) in files: a surface mesh with its
//! sharpness tags and scheme options, read from OBJ files carrying OpenSubdiv's `t` records
//! (or any other surface format, untagged) and from crease files; the
//! formats are described in `docs/subdiv-files.md`.
//!
//! OBJ tags: `t <name> <ints>/<floats>/<strings> <ints…> <floats…>
//! <strings…>`, vertex and face indices 0-based:
//!
//! * `crease n/1/0 v0 … v(n−1) s` (n ≥ 2): the chain of edges v0–v1, v1–v2 …
//!   gets sharpness s (RenderMan's reading; `n/(n−1)/0` gives each edge its
//!   own value). OpenSubdiv's regression reader reads the ints as disjoint
//!   pairs instead: the two agree on one-edge tags, `2/1/0 v0 v1 s`.
//! * `corner n/1/0 v… s` or `n/n/0`: vertex sharpness.
//! * `hole n/0/0 f…`: hole faces.
//! * `interpolateboundary 1/0/0 k`: RenderMan numbering, 0 none, 1
//!   edge-and-corner, 2 edge-only.
//! * `creasemethod 0/0/1 uniform|normal|chaikin`.
//! * `smoothtriangles 0/0/1 catmark|smooth`, or `1/0/0 0|1`.
//! * `facevaryinginterpolateboundary 1/0/0 k` is checked and ignored (there
//!   are no face-varying attributes).
//!
//! Any other tag, wrong counts, malformed numbers, indices out of range or
//! crease pairs that are not edges of the mesh are parse errors naming the
//! file and line.

use std::path::Path;

use super::surface::obj::{read_obj_polygons_tagged, write_obj_tagged};
use crate::subdiv::{Boundary, Creasing, SubdivShape, Tags, TriangleRule, INFINITELY_SHARP};
use crate::surface::{EdgeTable, SurfaceMesh};
use crate::{Error, Result};

/// A parse error at `line` of `path`.
fn at(path: &Path, line: usize, message: impl std::fmt::Display) -> Error {
    Error::parse(format!("{}: line {line}: {message}", path.display()))
}

fn is_obj(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("obj"))
}

/// Reads a shape: an OBJ file with its `t` tags (module documentation), or
/// any other surface format `io::read_surface_polygons` reads, without
/// tags. OBJ and OFF faces may list a vertex more than once (a quad
/// collapsed into a triangle, `f 4 3 5 5`), as OpenSubdiv's shapes do.
pub fn read_shape(path: &Path) -> Result<SubdivShape> {
    if !is_obj(path) {
        return crate::io::read_surface_polygons(path).map(SubdivShape::new);
    }
    let (mesh, records) = read_obj_polygons_tagged(path)?;
    let mut shape = SubdivShape::new(mesh);
    let edges = shape.mesh.edges();
    for (line, fields) in &records {
        apply_tag(&mut shape, &edges, fields).map_err(|m| at(path, *line, format!("t: {m}")))?;
    }
    Ok(shape)
}

/// The parsed arguments of one `t` record.
struct TagArgs<'a> {
    name: &'a str,
    ints: Vec<i64>,
    floats: Vec<f32>,
    strings: Vec<&'a str>,
}

/// Every argument of tag `name` as a `T`; else which is not `what`.
fn parse_all<T: std::str::FromStr>(
    name: &str,
    args: &[String],
    what: &str,
) -> std::result::Result<Vec<T>, String> {
    args.iter()
        .map(|s| {
            s.parse()
                .map_err(|_| format!("{name}: {s:?} is not {what}"))
        })
        .collect()
}

fn tag_args(fields: &[String]) -> std::result::Result<TagArgs<'_>, String> {
    let name = fields.first().ok_or("expected a tag name")?.as_str();
    let counts = fields
        .get(1)
        .ok_or_else(|| format!("{name}: expected the counts ints/floats/strings"))?;
    let counts: Vec<usize> = counts
        .split('/')
        .map(|c| c.parse::<usize>())
        .collect::<std::result::Result<_, _>>()
        .ok()
        .filter(|c: &Vec<usize>| c.len() == 3)
        .ok_or_else(|| {
            format!("{name}: counts {counts:?} are not ints/floats/strings, e.g. 2/1/0")
        })?;
    let args = &fields[2..];
    let total = counts[0]
        .saturating_add(counts[1])
        .saturating_add(counts[2]);
    if args.len() != total {
        return Err(format!(
            "{name}: counts {}/{}/{} call for {total} arguments, found {}",
            counts[0],
            counts[1],
            counts[2],
            args.len()
        ));
    }
    let (ints, rest) = args.split_at(counts[0]);
    let (floats, strings) = rest.split_at(counts[1]);
    Ok(TagArgs {
        name,
        ints: parse_all(name, ints, "an integer")?,
        floats: parse_all(name, floats, "a number")?,
        strings: strings.iter().map(String::as_str).collect(),
    })
}

/// A 0-based index below `n` (`what` names it in the message).
fn index(k: i64, n: usize, what: &str) -> std::result::Result<u32, String> {
    match u32::try_from(k) {
        Ok(i) if (i as usize) < n => Ok(i),
        _ => Err(format!(
            "{what} {k} is out of range (there are {n}; tag indices are 0-based)"
        )),
    }
}

fn sharpness(s: f32, what: &str) -> std::result::Result<f32, String> {
    match s >= 0.0 {
        true => Ok(s.min(INFINITELY_SHARP)),
        false => Err(format!(
            "{what} sharpness {} is not ≥ 0",
            crate::error::Num(s)
        )),
    }
}

/// One value per item, or one shared by all of them.
fn per_item(floats: &[f32], items: usize, name: &str) -> std::result::Result<Vec<f32>, String> {
    match floats.len() {
        1 => Ok(vec![floats[0]; items]),
        n if n == items => Ok(floats.to_vec()),
        n => Err(format!(
            "{name}: {n} sharpness values for {items} items (give 1 or {items})"
        )),
    }
}

fn exactly(a: &TagArgs, counts: [usize; 3]) -> std::result::Result<(), String> {
    let found = [a.ints.len(), a.floats.len(), a.strings.len()];
    match found == counts {
        true => Ok(()),
        false => Err(format!(
            "{}: expected counts {}/{}/{}, found {}/{}/{}",
            a.name, counts[0], counts[1], counts[2], found[0], found[1], found[2]
        )),
    }
}

fn apply_tag(
    shape: &mut SubdivShape,
    edges: &EdgeTable,
    fields: &[String],
) -> std::result::Result<(), String> {
    let a = tag_args(fields)?;
    let nv = shape.mesh.num_vertices();
    let name = a.name;
    match name {
        "crease" => {
            if a.ints.len() < 2 || !a.strings.is_empty() {
                return Err("crease: expected n/1/0 or n/(n-1)/0 with n ≥ 2 vertices".into());
            }
            let chain: Vec<u32> = a
                .ints
                .iter()
                .map(|&k| index(k, nv, "crease vertex"))
                .collect::<std::result::Result<_, _>>()?;
            let values = per_item(&a.floats, chain.len() - 1, name)?;
            for (w, &s) in chain.windows(2).zip(&values) {
                if edges.find(w[0], w[1]).is_none() {
                    return Err(format!(
                        "crease ({}, {}) is not an edge of the mesh",
                        w[0], w[1]
                    ));
                }
                shape
                    .tags
                    .creases
                    .push(([w[0], w[1]], sharpness(s, "crease")?));
            }
        }
        "corner" => {
            if a.ints.is_empty() || !a.strings.is_empty() {
                return Err("corner: expected n/1/0 or n/n/0 with n ≥ 1 vertices".into());
            }
            let values = per_item(&a.floats, a.ints.len(), name)?;
            for (&k, &s) in a.ints.iter().zip(&values) {
                let v = index(k, nv, "corner vertex")?;
                shape.tags.corners.push((v, sharpness(s, "corner")?));
            }
        }
        "hole" => {
            if a.ints.is_empty() || !a.floats.is_empty() || !a.strings.is_empty() {
                return Err("hole: expected n/0/0 with n ≥ 1 faces".into());
            }
            for &k in &a.ints {
                let f = index(k, shape.mesh.num_faces(), "hole face")?;
                shape.tags.holes.push(f);
            }
        }
        "interpolateboundary" => {
            exactly(&a, [1, 0, 0])?;
            shape.boundary = match a.ints[0] {
                1 => Boundary::EdgeAndCorner,
                2 => Boundary::EdgeOnly,
                0 => Boundary::None,
                k => {
                    return Err(format!(
                        "interpolateboundary {k}: expected 0 (none), 1 (edge and corner) or 2 (edge only)"
                    ))
                }
            };
        }
        "facevaryinginterpolateboundary" => {
            exactly(&a, [1, 0, 0])?;
            if !(0..=5).contains(&a.ints[0]) {
                return Err(format!(
                    "facevaryinginterpolateboundary {}: expected 0 to 5",
                    a.ints[0]
                ));
            }
        }
        "creasemethod" => {
            exactly(&a, [0, 0, 1])?;
            shape.crease_method = match a.strings[0] {
                "uniform" | "normal" => Creasing::Uniform,
                "chaikin" => Creasing::Chaikin,
                s => return Err(format!("creasemethod {s:?}: expected uniform or chaikin")),
            };
        }
        "smoothtriangles" => {
            let smooth = match (a.ints.as_slice(), a.floats.len(), a.strings.as_slice()) {
                ([], 0, ["catmark"]) | ([0], 0, []) => false,
                ([], 0, ["smooth"]) | ([1], 0, []) => true,
                _ => {
                    return Err(
                        "smoothtriangles: expected 0/0/1 catmark|smooth or 1/0/0 0|1".into(),
                    )
                }
            };
            shape.triangles = match smooth {
                true => TriangleRule::Smooth,
                false => TriangleRule::Catmark,
            };
        }
        _ => return Err(format!("unknown tag {name:?}")),
    }
    Ok(())
}

/// The `t` records describing a shape's tags and non-default options, in
/// the order [`read_shape`] reads them back to the same shape.
pub fn tag_records(shape: &SubdivShape) -> Vec<String> {
    let mut out = Vec::new();
    match shape.boundary {
        Boundary::EdgeOnly => {}
        Boundary::EdgeAndCorner => out.push("interpolateboundary 1/0/0 1".to_owned()),
        Boundary::None => out.push("interpolateboundary 1/0/0 0".to_owned()),
    }
    if shape.crease_method == Creasing::Chaikin {
        out.push("creasemethod 0/0/1 chaikin".to_owned());
    }
    if shape.triangles == TriangleRule::Smooth {
        out.push("smoothtriangles 0/0/1 smooth".to_owned());
    }
    for &([a, b], s) in &shape.tags.creases {
        out.push(format!("crease 2/1/0 {a} {b} {s}"));
    }
    for &(v, s) in &shape.tags.corners {
        out.push(format!("corner 1/1/0 {v} {s}"));
    }
    for &f in &shape.tags.holes {
        out.push(format!("hole 1/0/0 {f}"));
    }
    out
}

/// Writes a shape as OBJ with its tags ([`tag_records`]); positions
/// round-trip bit for bit. Errors: `InvalidArgument` for a path not ending
/// in `.obj`, `Io`.
pub fn write_shape(shape: &SubdivShape, path: &Path) -> Result<()> {
    if !is_obj(path) {
        return Err(Error::invalid(format!(
            "{}: tagged shapes are written as .obj",
            path.display()
        )));
    }
    write_obj_tagged(&shape.mesh, path, &tag_records(shape))
}

/// Reads a crease file for `mesh`: one tag a line, `#` starting a comment,
/// 0-based indices:
///
/// ```text
/// crease v0 v1 sharpness   # an edge of the mesh
/// corner v sharpness
/// hole f
/// ```
///
/// Sharpness is a number ≥ 0; 10 and above (or `inf`) is infinitely sharp.
/// Errors: `Io`; `Parse` naming the line (unknown keyword, wrong number of
/// fields, malformed numbers, indices out of range, a crease that is not an
/// edge, negative sharpness).
pub fn read_creases(path: &Path, mesh: &SurfaceMesh) -> Result<Tags> {
    let text = crate::io::read_text(path)?;
    let edges = mesh.edges();
    let mut tags = Tags::default();
    for (k, line) in text.lines().enumerate() {
        let fields: Vec<&str> = line
            .split('#')
            .next()
            .unwrap_or("")
            .split_ascii_whitespace()
            .collect();
        crease_line(&mut tags, mesh, &edges, &fields).map_err(|m| at(path, k + 1, m))?;
    }
    Ok(tags)
}

fn crease_line(
    tags: &mut Tags,
    mesh: &SurfaceMesh,
    edges: &EdgeTable,
    fields: &[&str],
) -> std::result::Result<(), String> {
    let int = |s: &str| {
        s.parse::<i64>()
            .map_err(|_| format!("{s:?} is not an integer"))
    };
    let sharp = |s: &str, what: &str| {
        s.parse::<f32>()
            .map_err(|_| format!("{s:?} is not a number"))
            .and_then(|v| sharpness(v, what))
    };
    let nv = mesh.num_vertices();
    match fields {
        [] => {}
        ["crease", a, b, s] => {
            let (a, b) = (index(int(a)?, nv, "vertex")?, index(int(b)?, nv, "vertex")?);
            if edges.find(a, b).is_none() {
                return Err(format!("crease ({a}, {b}) is not an edge of the mesh"));
            }
            tags.creases.push(([a, b], sharp(s, "crease")?));
        }
        ["corner", v, s] => {
            let v = index(int(v)?, nv, "vertex")?;
            tags.corners.push((v, sharp(s, "corner")?));
        }
        ["hole", f] => tags.holes.push(index(int(f)?, mesh.num_faces(), "face")?),
        [keyword @ ("crease" | "corner" | "hole"), ..] => {
            return Err(format!(
                "{keyword}: expected `crease v0 v1 sharpness`, `corner v sharpness` or `hole f`"
            ))
        }
        [other, ..] => {
            return Err(format!(
                "unknown keyword {other:?} (expected crease, corner or hole)"
            ))
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
