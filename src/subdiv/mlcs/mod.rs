//! MLCS, multi-linear cell subdivision with centroid smoothing (Bajaj,
//! Schaefer, Warren & Xu, "A subdivision scheme for hexahedral meshes",
//! The Visual Computer 18, 2002). One step is
//!
//! 1. a multi-linear split: every hex into eight, new vertices at edge
//!    midpoints, face centroids and cell centroids;
//! 2. centroid smoothing by the dimension rule ([`dimension_rule`]): each
//!    vertex of dimension d moves to the average of the centroids of the
//!    d-cells of dimension d containing it.
//!
//! Every element carries a dimension: hexes 3; faces 2 on the boundary or
//! tagged as crease faces, else 3; edges 1 where tagged, where the number
//! of dimension-2 faces on them is neither 0 nor 2 (the border of a crease
//! sheet, a non-manifold boundary edge), or between two boundary faces
//! meeting at more than the feature angle, else 2 with two such faces and
//! 3 with none; vertices 0 where tagged or where the number of dimension-1
//! edges on them is neither 0 nor 2 (crease ends and junctions) or where
//! their dimension-2 faces form more than one fan, 1 with two such edges,
//! 2 with dimension-2 faces, else 3. Children inherit the dimension of the
//! parent element they lie in. So boundary surfaces follow the quad
//! surface scheme, crease curves the cubic B-spline curve scheme, and
//! corners stay put.
//!
//! [`dimension_rule`]: super::dimension_rule

use crate::attributes::NamedArray;
use crate::progress::{Callback, Progress};
use std::collections::HashMap;

mod step;

use crate::hex::{link, refine, refine_twice, Children, HexLevel, HexMesh, NONE};
use crate::{Error, ErrorKind, Result};
use step::{step_plane, Around, Lattices};

/// Caller-given sharp features, by vertex indices of the input mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HexTags {
    /// Corners: vertices that stay put (dimension 0).
    pub corners: Vec<u32>,
    /// Crease edges (dimension 1): vertex pairs that must be hex edges.
    pub edges: Vec<[u32; 2]>,
    /// Crease faces (dimension 2): vertex quadruples, in any order, that
    /// must be hex faces.
    pub faces: Vec<[u32; 4]>,
}

/// MLCS options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MlcsOptions {
    /// Boundary edges whose two faces' normals differ by more than this
    /// angle (degrees, in (0, 180)) become crease edges; `None`: none do.
    pub feature_angle: Option<f64>,
    /// Centroid smoothing after each split; `false` gives plain
    /// multi-linear subdivision.
    pub smooth: bool,
}

impl Default for MlcsOptions {
    fn default() -> Self {
        MlcsOptions {
            feature_angle: None,
            smooth: true,
        }
    }
}

/// Dimensions of a level's vertices, edges and faces.
#[derive(Debug, Clone, Default)]
struct Dims {
    vertex: Vec<u8>,
    edge: Vec<u8>,
    face: Vec<u8>,
}

/// The dimensions (0–3) of the input mesh's vertices under `tags` and
/// `options`, as MLCS assigns them (module documentation). Errors as
/// [`subdivide_hex`] for tags.
pub fn hex_vertex_dimensions(
    mesh: &HexMesh,
    tags: &HexTags,
    options: &MlcsOptions,
) -> Result<Vec<u8>> {
    let (level, face_cells) = link(mesh.num_vertices(), mesh.hexes())?;
    Ok(base_dims(mesh, &level, &face_cells, tags, options)?.vertex)
}

fn sorted<const N: usize>(mut k: [u32; N]) -> [u32; N] {
    k.sort_unstable();
    k
}

fn quad_normal(p: &[[f64; 3]], q: &[u32; 4]) -> [f64; 3] {
    let d = |a: usize, b: usize| -> [f64; 3] {
        std::array::from_fn(|k| p[q[b] as usize][k] - p[q[a] as usize][k])
    };
    let (u, v) = (d(0, 2), d(1, 3));
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let l = n.iter().map(|x| x * x).sum::<f64>().sqrt();
    n.map(|x| x / l)
}

/// Gives dimension `d` to the element of `elements` each of `tags` names
/// (its vertices in any order); an error names `what` (the element, and
/// the element with its article) for a tag that names none.
fn tag<const N: usize>(
    elements: &[[u32; N]],
    tags: &[[u32; N]],
    dims: &mut [u8],
    d: u8,
    what: (&str, &str),
) -> Result<()> {
    if tags.is_empty() {
        return Ok(());
    }
    let index: HashMap<[u32; N], usize> = elements
        .iter()
        .enumerate()
        .map(|(i, k)| (sorted(*k), i))
        .collect();
    for t in tags {
        let i = index.get(&sorted(*t)).ok_or_else(|| {
            Error::invalid(format!(
                "tagged crease {} {t:?} is not {} of the mesh",
                what.0, what.1
            ))
        })?;
        dims[*i] = d;
    }
    Ok(())
}

/// Level 0's dimensions from the boundary, the tags and the feature angle.
fn base_dims(
    mesh: &HexMesh,
    level: &HexLevel,
    face_cells: &[[u32; 2]],
    tags: &HexTags,
    options: &MlcsOptions,
) -> Result<Dims> {
    let nv = level.num_vertices;
    if let Some(a) = options.feature_angle {
        if !(a > 0.0 && a < 180.0) {
            return Err(Error::invalid(format!(
                "feature angle {a}° is not in (0°, 180°)"
            )));
        }
    }
    let mut face: Vec<u8> = face_cells
        .iter()
        .map(|c| if c[1] == NONE { 2 } else { 3 })
        .collect();
    tag(&level.faces, &tags.faces, &mut face, 2, ("face", "a face"))?;
    // Dimension-2 faces per edge, and the boundary ones' outward normals.
    let mut on_edge = vec![0u32; level.edges.len()];
    let mut normals: Vec<Vec<[f64; 3]>> = vec![Vec::new(); level.edges.len()];
    for (f, fe) in level.face_edges.iter().enumerate() {
        if face[f] == 2 {
            let n =
                (face_cells[f][1] == NONE).then(|| quad_normal(mesh.positions(), &level.faces[f]));
            for &e in fe {
                on_edge[e as usize] += 1;
                if let Some(n) = n {
                    normals[e as usize].push(n);
                }
            }
        }
    }
    let cos_limit = options.feature_angle.map(|a| a.to_radians().cos());
    let mut edge: Vec<u8> = (0..level.edges.len())
        .map(|e| match on_edge[e] {
            0 => 3,
            2 => {
                let sharp = match (cos_limit, normals[e].as_slice()) {
                    (Some(c), [a, b]) => a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>() < c,
                    _ => false,
                };
                if sharp {
                    1
                } else {
                    2
                }
            }
            _ => 1,
        })
        .collect();
    tag(&level.edges, &tags.edges, &mut edge, 1, ("edge", "an edge"))?;
    let mut creases = vec![0u32; nv];
    for (e, k) in level.edges.iter().enumerate() {
        if edge[e] == 1 {
            creases[k[0] as usize] += 1;
            creases[k[1] as usize] += 1;
        }
    }
    let fans = surface_fans(level, &face, &edge);
    let mut vertex: Vec<u8> = (0..nv)
        .map(|v| match (creases[v], fans[v]) {
            (0, 0) => 3,
            (0, 1) => 2,
            (2, _) => 1,
            _ => 0,
        })
        .collect();
    for &v in &tags.corners {
        *vertex.get_mut(v as usize).ok_or_else(|| {
            Error::invalid(format!(
                "tagged corner {v} is not a vertex of the mesh ({nv} vertices)"
            ))
        })? = 0;
    }
    Ok(Dims { vertex, edge, face })
}

/// The number of fans the dimension-2 faces form around each vertex: the
/// components of its dimension-2 faces joined across the dimension-2 edges
/// at that vertex (so a surface pinched at a vertex counts twice there).
fn surface_fans(level: &HexLevel, face: &[u8], edge: &[u8]) -> Vec<u32> {
    let nv = level.num_vertices;
    let mut faces_at: Vec<Vec<u32>> = vec![Vec::new(); nv];
    let mut faces_on: Vec<Vec<u32>> = vec![Vec::new(); level.edges.len()];
    for (f, q) in level.faces.iter().enumerate() {
        if face[f] == 2 {
            for &v in q {
                faces_at[v as usize].push(f as u32);
            }
            for &e in &level.face_edges[f] {
                faces_on[e as usize].push(f as u32);
            }
        }
    }
    let mut joins: Vec<Vec<[u32; 2]>> = vec![Vec::new(); nv];
    for (e, k) in level.edges.iter().enumerate() {
        if let ([a, b], 2) = (faces_on[e].as_slice(), edge[e]) {
            for &v in k {
                joins[v as usize].push([*a, *b]);
            }
        }
    }
    (0..nv)
        .map(|v| {
            // Union-find over the vertex's own faces (by position).
            let fs = &faces_at[v];
            let mut parent: Vec<usize> = (0..fs.len()).collect();
            fn root(p: &mut [usize], mut x: usize) -> usize {
                while p[x] != x {
                    x = p[x];
                }
                x
            }
            let mut fans = fs.len() as u32;
            for &[a, b] in &joins[v] {
                let pos = |f: u32| fs.iter().position(|&g| g == f).expect("a face at v");
                let (ra, rb) = (root(&mut parent, pos(a)), root(&mut parent, pos(b)));
                if ra != rb {
                    parent[ra] = rb;
                    fans -= 1;
                }
            }
            fans
        })
        .collect()
}

/// The child level's dimensions (children inherit their parent element's).
fn child_dims(level: &HexLevel, dims: &Dims) -> Dims {
    let mut vertex = Vec::with_capacity(Children::of(level).vertices);
    vertex.extend_from_slice(&dims.vertex);
    vertex.extend_from_slice(&dims.edge);
    vertex.extend_from_slice(&dims.face);
    vertex.resize(vertex.len() + level.hexes.len(), 3);
    let mut edge: Vec<u8> = dims.edge.iter().flat_map(|&d| [d, d]).collect();
    edge.extend(dims.face.iter().flat_map(|&d| [d; 4]));
    edge.resize(edge.len() + 6 * level.hexes.len(), 3);
    let mut face: Vec<u8> = dims.face.iter().flat_map(|&d| [d; 4]).collect();
    face.resize(face.len() + 12 * level.hexes.len(), 3);
    Dims { vertex, edge, face }
}

/// Checks 32-bit indices (every level's vertices; the edges, faces and
/// incidence items `12 · hex + local edge` of the levels built whole, all
/// but the last two) and the bytes the largest step (the last) needs: the
/// values of the last two levels in every plane, the last level's hexes,
/// and the topology, incidences, dimensions and per-hex lattices (27 ids)
/// of the level it reads.
fn check_size(mesh: &HexMesh, levels: usize, stride: usize) -> Result<()> {
    let c0 = mesh.num_hexes() as u128;
    let max = u32::MAX as u128;
    // Vertices, edges, faces and hexes per level (level 0's edges and
    // faces bounded by 12 and 6 per hex); the hex count grows eightfold a
    // level, so past 11 levels of one hex no level fits 32-bit indices and
    // the loop stops at the first that does not.
    let mut counts = vec![(mesh.num_vertices() as u128, 12 * c0, 6 * c0, c0)];
    for l in 1..=levels {
        let (v, e, f, c) = counts[counts.len() - 1];
        let next = (v + e + f + c, 2 * e + 4 * f + 6 * c, 4 * f + 12 * c, 8 * c);
        let (v, e, f, c) = next;
        let built = l + 2 <= levels;
        if v >= max || (built && (e >= max || f >= max || 12 * c >= max)) {
            return Err(Error::new(
                ErrorKind::OutOfMemory,
                format!(
                    "{levels} levels of {} hexes make {v} vertices, {e} edges and {f} faces \
                     at level {l}: more than 32-bit indices hold",
                    mesh.num_hexes(),
                ),
            ));
        }
        counts.push(next);
    }
    if levels == 0 {
        return Ok(());
    }
    let ((v, ..), (vl, _, _, cl)) = (counts[levels - 1], counts[levels]);
    let (vg, eg, fg, cg) = counts[levels.saturating_sub(2)];
    let s = stride as u128;
    let bytes = (vl + v) * 8 * s
        + cl * 32
        + cg * (32 + 48 + 24 + 4 * 26 + 4 * 27)
        + eg * (8 + 4 + 1)
        + fg * (32 + 4 + 1)
        + vg * (4 + 1);
    crate::memory::check(bytes, || {
        format!("{levels} levels of MLCS of {} hexes", mesh.num_hexes())
    })
}

/// Subdivides `mesh` `levels` times by MLCS (module documentation), with
/// crease corners, edges and faces from `tags`, boundary features from the
/// mesh and `options`. Per-vertex attributes are subdivided with the same
/// weights as positions. Vertices of the result are numbered level by
/// level as the split numbers them: the previous level's vertices, then
/// edge midpoints, face centres, cell centres; hex `8·h + c` of a level is
/// the child of hex `h` at its corner `c`, oriented as its parent.
///
/// Errors: `InvalidArgument` for tags that name no vertex, edge or face of
/// the mesh or a feature angle outside (0°, 180°); `OutOfMemory` when the
/// result would exceed 32-bit indices or the machine's memory (checked
/// before allocating).
pub fn subdivide_hex(
    mesh: &HexMesh,
    levels: usize,
    tags: &HexTags,
    options: &MlcsOptions,
) -> Result<HexMesh> {
    subdivide_hex_with_progress(mesh, levels, tags, options, None)
}

/// [`subdivide_hex`], reporting the fraction of levels done to `progress`
/// (see [`crate::progress`]); when it asks to cancel, the subdivision stops
/// at the next level with `Cancelled`.
pub fn subdivide_hex_with_progress(
    mesh: &HexMesh,
    levels: usize,
    tags: &HexTags,
    options: &MlcsOptions,
    progress: Option<Callback<'_>>,
) -> Result<HexMesh> {
    let stride = 3 + mesh.attributes().len();
    check_size(mesh, levels, stride)?;
    let progress = Progress::new(levels as u64, progress);
    crate::parallel::install(|| run(mesh, levels, tags, options, &progress))?
}

fn run(
    mesh: &HexMesh,
    levels: usize,
    tags: &HexTags,
    options: &MlcsOptions,
    progress: &Progress,
) -> Result<HexMesh> {
    let (level0, face_cells) = link(mesh.num_vertices(), mesh.hexes())?;
    let dims0 = base_dims(mesh, &level0, &face_cells, tags, options)?;
    if levels == 0 {
        return Ok(mesh.clone());
    }
    // Positions and each attribute are planes of rows, moved with the same
    // weights. Step 0 reads level 0's cells' corners; step l ≥ 1 reads
    // the lattices of level l − 1's cells split once (step::step_plane).
    let mut positions = mesh.positions().to_vec();
    let mut attributes: Vec<Vec<[f64; 1]>> = mesh
        .attributes()
        .iter()
        .map(|a| a.values.iter().map(|&x| [x]).collect())
        .collect();
    let (mut g, mut dims) = (level0, dims0);
    let mut around = options.smooth.then(|| Around::new(&g, &dims));
    let lat = Lattices::<2>::new(&g);
    positions = step_plane(&lat, &dims, around.as_ref(), &positions);
    for a in &mut attributes {
        *a = step_plane(&lat, &dims, around.as_ref(), a);
    }
    progress.advance(1)?;
    for l in 1..levels {
        let lat = Lattices::<3>::new(&g);
        positions = step_plane(&lat, &dims, around.as_ref(), &positions);
        for a in &mut attributes {
            *a = step_plane(&lat, &dims, around.as_ref(), a);
        }
        progress.advance(1)?;
        if l + 1 < levels {
            dims = child_dims(&g, &dims);
            g = refine(&g, true);
            around = options.smooth.then(|| Around::new(&g, &dims));
        }
    }
    let hexes = if levels == 1 {
        refine(&g, false).hexes
    } else {
        refine_twice(&g)
    };
    let attributes = mesh
        .attributes()
        .iter()
        .zip(attributes)
        .map(|(a, values)| NamedArray {
            name: a.name.clone(),
            values: values.into_flattened(),
        })
        .collect();
    Ok(HexMesh::from_parts_unchecked(positions, hexes, attributes))
}
