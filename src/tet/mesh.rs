//! The half-face tetrahedral mesh: validated positions and tets, opposite
//! half-face links, per-vertex attributes and the boundary surface.

use crate::attributes::NamedArray;
use std::sync::OnceLock;

use rayon::prelude::*;

use super::link::link_half_faces;
use super::locate::Locator;
use super::predicates::orient;
use super::TetData;
use crate::{Error, ErrorKind, Result};

/// `opposite[h]` of a half-face on the boundary.
pub const BOUNDARY: u32 = u32::MAX;

/// Local vertices of half-face f (the face opposite local vertex f), ordered
/// counter-clockwise seen from outside a positive tet.
pub const FACE_VERTICES: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [1, 0, 2]];

/// The most tets a mesh may have: half-face ids 4·t + f stay below [`BOUNDARY`].
pub const MAX_TETS: usize = (BOUNDARY as usize) / 4;

/// Largest accepted coordinate magnitude of a tet mesh (and of Delaunay
/// input): the differences of any two coordinates, which every geometric
/// computation starts from, are then finite doubles. Below it there is no
/// lower limit: predicates, location, interpolation, gradients and quality
/// work on coordinates rescaled by powers of two, so they give the same
/// answers from subnormal coordinates up to this bound (see `pow2`).
pub const MAX_COORDINATE: f64 = 1e307;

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
    /// Validates and links a mesh. Positions must be finite with
    /// |x| ≤ [`MAX_COORDINATE`] (no lower limit: subnormal coordinates are
    /// fine), indices below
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
                .position_first(|p| !p.iter().all(|c| c.abs() <= MAX_COORDINATE))
            {
                let what = if points[i].iter().all(|c| c.is_finite()) {
                    format!("a coordinate beyond ±{MAX_COORDINATE:e}, the supported range")
                } else {
                    "a non-finite position".to_owned()
                };
                return Err(Error::invalid(format!(
                    "vertex {i} {:?} has {what}",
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

    /// Volume of tet t in world units cubed, positive. Computed on the
    /// edges rescaled by a power of two and rescaled back, so it is right to
    /// rounding at any scale where the volume is a normal double; +∞ when it
    /// overflows doubles (edges beyond about 1e102), a subnormal or 0 when
    /// it underflows (edges below about 1e-102), never a value of another
    /// magnitude.
    pub fn volume(&self, t: usize) -> f64 {
        signed_volume(&self.corners(t))
    }

    /// Per-vertex attributes in the order they were added.
    pub fn attributes(&self) -> &[NamedArray] {
        &self.attributes
    }

    /// Index of the first attribute called `name`.
    pub fn attribute_index(&self, name: &str) -> Option<usize> {
        crate::attributes::find(&self.attributes, name).map(|(i, _)| i)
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

/// The edges x₁−x₀, x₂−x₀, x₃−x₀ of a tet times 2^k, with k the power that
/// brings their largest component into [1, 2) (0 for a tet collapsed to a
/// point). Ratios of quantities formed from them (barycentric coordinates)
/// are those of the world-unit edges; a quantity of length dimension n
/// converts back to world units with `ldexp(q, −n·k)`.
pub(crate) fn scaled_edges(c: &[[f64; 3]; 4]) -> ([[f64; 3]; 3], i32) {
    let e = [1, 2, 3].map(|i| crate::vec3::sub(c[i], c[0]));
    let largest = e.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    let k = crate::pow2::normalising(largest);
    (e.map(|v| crate::pow2::ldexp3(v, k)), k)
}

/// The signed volume det[x₁−x₀, x₂−x₀, x₃−x₀] / 6 of a tet, world units
/// cubed, with its sign from the exact predicate and its magnitude from the
/// rescaled edges (see [`TetMesh::volume`] for the range).
pub(crate) fn signed_volume(c: &[[f64; 3]; 4]) -> f64 {
    let sign = orient(c[0], c[1], c[2], c[3]);
    if sign == 0.0 {
        return 0.0;
    }
    let (det6, k) = scaled_volume(c);
    crate::pow2::ldexp(det6.abs(), -3 * k).copysign(sign)
}

/// The determinant of the rescaled edges over 6 and their power k (see
/// [`scaled_edges`]): the volume is det6·2^(−3k). The sign is that of the
/// rounded determinant; [`signed_volume`] takes the exact one.
pub(crate) fn scaled_volume(c: &[[f64; 3]; 4]) -> (f64, i32) {
    let ([a, b, d], k) = scaled_edges(c);
    (crate::vec3::dot(a, crate::vec3::cross(b, d)) / 6.0, k)
}

impl TetMesh {
    /// The power K that brings the largest side of the mesh's bounding box
    /// into [1, 2): the scale of the mesh's "mesh units" x·2^K.
    pub(crate) fn extent_exponent(&self) -> i32 {
        let mut lower = [f64::INFINITY; 3];
        let mut upper = [f64::NEG_INFINITY; 3];
        for p in &self.points {
            for a in 0..3 {
                lower[a] = lower[a].min(p[a]);
                upper[a] = upper[a].max(p[a]);
            }
        }
        let side = (0..3).map(|a| upper[a] - lower[a]).fold(0.0, f64::max);
        crate::pow2::normalising(side)
    }
}
