//! The half-face tetrahedral mesh: validated positions and tets, opposite
//! half-face links, per-vertex attributes and the boundary surface.

use std::sync::OnceLock;

use rayon::prelude::*;

use super::link::link_half_faces;
use super::locate::Locator;
use super::predicates::orient;
use super::{NamedArray, TetData};
use crate::{Error, ErrorKind, Result};

/// `opposite[h]` of a half-face on the boundary.
pub const BOUNDARY: u32 = u32::MAX;

/// Local vertices of half-face f (the face opposite local vertex f), ordered
/// counter-clockwise seen from outside a positive tet.
pub const FACE_VERTICES: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [1, 0, 2]];

/// The most tets a mesh may have: half-face ids 4·t + f stay below [`BOUNDARY`].
pub const MAX_TETS: usize = (BOUNDARY as usize) / 4;

/// How [`TetMesh::new`] treats negatively oriented tets.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BuildOptions {
    /// Swap local vertices 2 and 3 of negatively oriented tets instead of
    /// failing. Zero-volume tets are an error either way.
    pub fix_orientation: bool,
}

/// A conforming tetrahedral mesh with half-face adjacency. Immutable except
/// for its attribute list; any number of threads may query one mesh.
#[derive(Debug)]
pub struct TetMesh {
    points: Vec<[f64; 3]>,
    tets: Vec<[u32; 4]>,
    opposite: Vec<u32>,
    attributes: Vec<NamedArray>,
    flipped: usize,
    locator: OnceLock<Locator>,
}

/// The boundary of a mesh as a triangle mesh with its own compact vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundarySurface {
    /// Positions of the boundary vertices.
    pub points: Vec<[f64; 3]>,
    /// Triangles into `points`, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// For each of `points`, its index in the mesh.
    pub vertex_ids: Vec<u32>,
    /// For each triangle, the half-face it comes from.
    pub half_faces: Vec<u32>,
}

impl TetMesh {
    /// Validates and links a mesh. Positions must be finite, indices below
    /// `points.len()` (≤ 2³² − 1 vertices), at least one and at most
    /// [`MAX_TETS`] tets, every tet positively oriented by the exact
    /// predicate (or negative with `fix_orientation`), and the tets must form
    /// a manifold: no face shared by three tets, no duplicate or overlapping
    /// tets. Errors name the first offending vertex or tet. Runs on
    /// Tessera's pool; the result does not depend on the thread count.
    pub fn new(
        points: Vec<[f64; 3]>,
        mut tets: Vec<[u32; 4]>,
        options: BuildOptions,
    ) -> Result<Self> {
        check_sizes(points.len(), tets.len())?;
        crate::parallel::install(|| -> Result<Self> {
            if let Some(i) = points
                .par_iter()
                .position_first(|p| !p.iter().all(|c| c.is_finite()))
            {
                return Err(Error::invalid(format!(
                    "vertex {i} has a non-finite position {:?}",
                    points[i]
                )));
            }
            let n = points.len() as u32;
            if let Some(t) = tets
                .par_iter()
                .position_first(|t| t.iter().any(|&v| v >= n))
            {
                return Err(Error::invalid(format!(
                    "tet {t} {:?} has a vertex index out of range (the mesh has {n} vertices)",
                    tets[t]
                )));
            }
            let flipped = orient_tets(&points, &mut tets, options.fix_orientation)?;
            let opposite = link_half_faces(&tets, points.len())?;
            Ok(TetMesh {
                points,
                tets,
                opposite,
                attributes: Vec::new(),
                flipped,
                locator: OnceLock::new(),
            })
        })?
    }

    /// A mesh from parts that are valid by construction (positive tets,
    /// symmetric links), e.g. a Delaunay tetrahedralization's.
    pub(crate) fn from_linked(
        points: Vec<[f64; 3]>,
        tets: Vec<[u32; 4]>,
        opposite: Vec<u32>,
    ) -> Self {
        debug_assert_eq!(opposite.len(), 4 * tets.len());
        TetMesh {
            points,
            tets,
            opposite,
            attributes: Vec::new(),
            flipped: 0,
            locator: OnceLock::new(),
        }
    }

    /// Builds a mesh from file or generator data, keeping its per-vertex
    /// attributes (each must have one finite value per vertex).
    pub fn from_data(data: TetData, options: BuildOptions) -> Result<Self> {
        let mut mesh = Self::new(data.points, data.tets, options)?;
        for a in data.point_attributes {
            mesh.add_attribute(&a.name, a.values)?;
        }
        Ok(mesh)
    }

    /// The mesh as plain data (positions, tets, attributes).
    pub fn to_data(&self) -> TetData {
        TetData {
            points: self.points.clone(),
            tets: self.tets.clone(),
            point_attributes: self.attributes.clone(),
            ..TetData::default()
        }
    }

    pub fn points(&self) -> &[[f64; 3]] {
        &self.points
    }

    /// Tets as 4 vertex indices, all positively oriented.
    pub fn tets(&self) -> &[[u32; 4]] {
        &self.tets
    }

    /// `opposite[4·t + f]`: the neighbour's matching half-face, or [`BOUNDARY`].
    pub fn opposite(&self) -> &[u32] {
        &self.opposite
    }

    pub fn num_points(&self) -> usize {
        self.points.len()
    }

    pub fn num_tets(&self) -> usize {
        self.tets.len()
    }

    /// How many input tets were negatively oriented and flipped.
    pub fn flipped(&self) -> usize {
        self.flipped
    }

    /// The tet across face f of tet t, if any.
    pub fn neighbor(&self, t: usize, f: usize) -> Option<usize> {
        let h = self.opposite[4 * t + f];
        (h != BOUNDARY).then_some(h as usize / 4)
    }

    /// Vertex indices of half-face h in half-face order (outward).
    pub fn half_face(&self, h: usize) -> [u32; 3] {
        let t = &self.tets[h / 4];
        FACE_VERTICES[h % 4].map(|l| t[l])
    }

    /// The 4 corner positions of tet t.
    pub fn corners(&self, t: usize) -> [[f64; 3]; 4] {
        self.tets[t].map(|v| self.points[v as usize])
    }

    /// Volume of tet t (positive: its sign is exact), world units cubed.
    pub fn volume(&self, t: usize) -> f64 {
        let [a, b, c, d] = self.corners(t);
        orient(a, b, c, d) / 6.0
    }

    /// Per-vertex attributes in the order they were added.
    pub fn attributes(&self) -> &[NamedArray] {
        &self.attributes
    }

    /// Index of the first attribute called `name`.
    pub fn attribute_index(&self, name: &str) -> Option<usize> {
        self.attributes.iter().position(|a| a.name == name)
    }

    /// Adds a per-vertex attribute (one finite value per vertex) and returns
    /// its index.
    pub fn add_attribute(&mut self, name: &str, values: Vec<f64>) -> Result<usize> {
        if values.len() != self.points.len() {
            return Err(Error::invalid(format!(
                "attribute `{name}` has {} values for {} vertices",
                values.len(),
                self.points.len()
            )));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid(format!(
                "attribute `{name}`: value {i} is not finite ({})",
                values[i]
            )));
        }
        self.attributes.push(NamedArray {
            name: name.to_owned(),
            values,
        });
        Ok(self.attributes.len() - 1)
    }

    /// The values of attribute `index`.
    pub fn attribute(&self, index: usize) -> Result<&[f64]> {
        self.attributes
            .get(index)
            .map(|a| a.values.as_slice())
            .ok_or_else(|| {
                Error::invalid(format!(
                    "attribute index {index} out of range (the mesh has {})",
                    self.attributes.len()
                ))
            })
    }

    /// Half-faces on the boundary, ascending.
    pub fn boundary_faces(&self) -> Vec<u32> {
        (0..self.opposite.len() as u32)
            .filter(|&h| self.opposite[h as usize] == BOUNDARY)
            .collect()
    }

    /// The boundary as an outward-oriented triangle mesh with compact
    /// vertex numbering (in order of first use).
    pub fn boundary_surface(&self) -> BoundarySurface {
        let half_faces = self.boundary_faces();
        let mut remap = vec![u32::MAX; self.points.len()];
        let mut vertex_ids = Vec::new();
        let triangles = half_faces
            .iter()
            .map(|&h| {
                self.half_face(h as usize).map(|v| {
                    let r = &mut remap[v as usize];
                    if *r == u32::MAX {
                        *r = vertex_ids.len() as u32;
                        vertex_ids.push(v);
                    }
                    *r
                })
            })
            .collect();
        BoundarySurface {
            points: vertex_ids
                .iter()
                .map(|&v| self.points[v as usize])
                .collect(),
            triangles,
            vertex_ids,
            half_faces,
        }
    }

    /// The point-location index, built on first use (on Tessera's pool).
    /// Batch operations fetch it before they fan out, so a worker never
    /// re-enters its initialisation.
    pub(crate) fn locator(&self) -> &Locator {
        self.locator.get_or_init(|| {
            crate::parallel::install(|| Locator::new(self)).unwrap_or_else(|_| Locator::new(self))
        })
    }
}

fn check_sizes(n_points: usize, n_tets: usize) -> Result<()> {
    if n_tets == 0 {
        return Err(Error::invalid("the mesh has no tets"));
    }
    if n_tets > MAX_TETS {
        return Err(Error::invalid(format!(
            "{n_tets} tets: at most {MAX_TETS} are supported"
        )));
    }
    if n_points > u32::MAX as usize {
        return Err(Error::invalid(format!(
            "{n_points} vertices: at most {} are supported",
            u32::MAX
        )));
    }
    Ok(())
}

/// Checks orientation with the exact predicate; flips negative tets when
/// `fix` is set. Returns the number flipped.
fn orient_tets(points: &[[f64; 3]], tets: &mut [[u32; 4]], fix: bool) -> Result<usize> {
    let sign = |t: &[u32; 4]| {
        let [a, b, c, d] = t.map(|v| points[v as usize]);
        orient(a, b, c, d)
    };
    if let Some(t) = tets.par_iter().position_first(|t| {
        let s = sign(t);
        s == 0.0 || (s < 0.0 && !fix)
    }) {
        let what = if sign(&tets[t]) == 0.0 {
            "has zero volume (its vertices are coplanar or repeated)"
        } else {
            "is negatively oriented (det[x1−x0, x2−x0, x3−x0] < 0); set fix_orientation to flip it"
        };
        return Err(Error::new(
            ErrorKind::Degenerate,
            format!("tet {t} {:?} {what}", tets[t]),
        ));
    }
    if !fix {
        return Ok(0);
    }
    Ok(tets
        .par_iter_mut()
        .map(|t| {
            if sign(t) < 0.0 {
                t.swap(2, 3);
                1
            } else {
                0
            }
        })
        .sum())
}
