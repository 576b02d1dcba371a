//! Polygon surface meshes shared by contouring, subdivision and diffusion:
//! positions, faces of any size ≥ 3 stored compactly (offsets into one flat
//! index array), optional per-vertex normals and named per-vertex scalars.
//!
//! Faces are counter-clockwise seen from outside (DESIGN.md). Adjacency is
//! built on demand ([`EdgeTable`]) and summarised by [`Topology`]; geometry
//! ([`SurfaceMesh::area`], [`SurfaceMesh::volume`]) uses the fan
//! triangulation of each face from its first vertex.

mod geometry;
mod intersections;
mod topology;

pub(crate) use intersections::{intersect as triangles_meet, intersecting_pairs};
pub use topology::{EdgeTable, EdgeUse, Topology};

use crate::attributes::NamedArray;
use rayon::prelude::*;

use crate::{Error, Result};

/// A validated polygon mesh. Positions are in world units; face `i` is
/// `indices[offsets[i]..offsets[i + 1]]`.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceMesh {
    positions: Vec<[f64; 3]>,
    offsets: Vec<usize>,
    indices: Vec<u32>,
    normals: Option<Vec<[f64; 3]>>,
    attributes: Vec<NamedArray>,
}

impl SurfaceMesh {
    /// A mesh from positions and faces given one by one (triangles as
    /// `[u32; 3]`, quads as `[u32; 4]`, polygons as `Vec<u32>` …).
    /// Validated as in [`SurfaceMesh::from_parts`].
    pub fn from_faces<F: AsRef<[u32]>>(
        positions: Vec<[f64; 3]>,
        faces: impl IntoIterator<Item = F>,
    ) -> Result<Self> {
        let mut offsets = vec![0];
        let mut indices = Vec::new();
        for f in faces {
            indices.extend_from_slice(f.as_ref());
            offsets.push(indices.len());
        }
        Self::from_parts(positions, offsets, indices)
    }

    /// A mesh from the compact layout: `offsets` starts at 0, ends at
    /// `indices.len()` and has one entry more than there are faces. Every
    /// position must be finite, every face have at least 3 vertices, all
    /// below `positions.len()` and none repeated within the face. Errors are
    /// `InvalidArgument` naming the first offending vertex or face.
    pub fn from_parts(
        positions: Vec<[f64; 3]>,
        offsets: Vec<usize>,
        indices: Vec<u32>,
    ) -> Result<Self> {
        Self::checked(positions, offsets, indices, true)
    }

    /// A mesh as [`SurfaceMesh::from_parts`] makes it, except that a face
    /// may list a vertex more than once: a quad collapsed into a triangle
    /// (`4 3 5 5`) as modelling tools write them at poles and cone tips, a
    /// face stepping back along an edge, or one of a single vertex. Only
    /// Catmull–Clark and Loop refinement (`subdiv::Refiner`) give such faces
    /// a meaning (OpenSubdiv's); the other subdivision schemes and
    /// `subdiv::tag_features` reject them, and other operations read them
    /// as the polygons they list. [`SurfaceMesh::repeated_vertex_face`]
    /// finds them.
    pub fn from_polygons(
        positions: Vec<[f64; 3]>,
        offsets: Vec<usize>,
        indices: Vec<u32>,
    ) -> Result<Self> {
        Self::checked(positions, offsets, indices, false)
    }

    /// The first face that lists a vertex more than once, with that vertex
    /// (only a mesh made by [`SurfaceMesh::from_polygons`] has one).
    pub fn repeated_vertex_face(&self) -> Option<(usize, u32)> {
        self.faces()
            .enumerate()
            .find_map(|(f, face)| repeated_vertex(face).map(|v| (f, v)))
    }

    /// An error naming the first face that lists a vertex more than once,
    /// for an operation (`what`) that cannot read such faces.
    pub fn reject_repeated_vertices(&self, what: &str) -> Result<()> {
        match self.repeated_vertex_face() {
            Some((f, v)) => Err(Error::invalid(format!(
                "face {f} {:?} repeats vertex {v}: {what} needs faces of distinct vertices \
                 (Catmull–Clark and Loop refine such faces)",
                self.face(f)
            ))),
            None => Ok(()),
        }
    }

    /// [`SurfaceMesh::from_parts`], with repeated vertices in a face an
    /// error when `distinct`.
    fn checked(
        positions: Vec<[f64; 3]>,
        offsets: Vec<usize>,
        indices: Vec<u32>,
        distinct: bool,
    ) -> Result<Self> {
        check_finite("vertex", "position", &positions)?;
        if offsets.first() != Some(&0) || offsets.last() != Some(&indices.len()) {
            return Err(Error::invalid(format!(
                "face offsets must run from 0 to the {} indices (found {:?} … {:?})",
                indices.len(),
                offsets.first(),
                offsets.last()
            )));
        }
        let n = positions.len();
        for (i, w) in offsets.windows(2).enumerate() {
            if w[1] < w[0] + 3 {
                return Err(Error::invalid(format!(
                    "face {i} has {} vertices, expected at least 3",
                    w[1].saturating_sub(w[0])
                )));
            }
            let face = &indices[w[0]..w[1]];
            if let Some(&v) = face.iter().find(|&&v| v as usize >= n) {
                return Err(Error::invalid(format!(
                    "face {i} {face:?} refers to vertex {v}, but the mesh has {n} vertices"
                )));
            }
            if let Some(v) = repeated_vertex(face).filter(|_| distinct) {
                return Err(Error::invalid(format!(
                    "face {i} {face:?} repeats vertex {v}"
                )));
            }
        }
        Ok(SurfaceMesh {
            positions,
            offsets,
            indices,
            normals: None,
            attributes: Vec::new(),
        })
    }

    /// A triangle mesh (`indices` in triples) from parts its producer
    /// guarantees valid (as [`SurfaceMesh::from_parts`] and
    /// [`SurfaceMesh::with_normals`] would check): checked in debug builds
    /// only, for the contouring routines that build them by construction.
    pub(crate) fn from_valid_triangles(
        positions: Vec<[f64; 3]>,
        indices: Vec<u32>,
        normals: Option<Vec<[f64; 3]>>,
    ) -> Self {
        let offsets = (0..=indices.len() / 3)
            .into_par_iter()
            .map(|f| 3 * f)
            .collect();
        let mesh = SurfaceMesh {
            positions,
            offsets,
            indices,
            normals,
            attributes: Vec::new(),
        };
        #[cfg(debug_assertions)]
        {
            let checked = Self::from_parts(
                mesh.positions.clone(),
                mesh.offsets.clone(),
                mesh.indices.clone(),
            )
            .expect("valid triangles");
            if let Some(n) = &mesh.normals {
                checked.with_normals(n.clone()).expect("valid normals");
            }
        }
        mesh
    }

    /// Sets per-vertex normals (one finite vector per vertex; they need not
    /// be unit length), replacing any present.
    pub fn with_normals(mut self, normals: Vec<[f64; 3]>) -> Result<Self> {
        self.check_len("normals", normals.len())?;
        check_finite("normal", "value", &normals)?;
        self.normals = Some(normals);
        Ok(self)
    }

    /// Replaces the per-vertex normals (validated as in
    /// [`SurfaceMesh::with_normals`]) or removes them (`None`); on error the
    /// mesh is unchanged.
    pub fn set_normals(&mut self, normals: Option<Vec<[f64; 3]>>) -> Result<()> {
        if let Some(n) = &normals {
            self.check_len("normals", n.len())?;
            check_finite("normal", "value", n)?;
        }
        self.normals = normals;
        Ok(())
    }

    /// Adds a per-vertex scalar array (one value per vertex, any f64) under
    /// a name not yet used.
    pub fn add_attribute(&mut self, attribute: NamedArray) -> Result<()> {
        self.check_len(
            &format!("attribute {:?}", attribute.name),
            attribute.values.len(),
        )?;
        if self.attribute(&attribute.name).is_some() {
            return Err(Error::invalid(format!(
                "the mesh already has an attribute named {:?}",
                attribute.name
            )));
        }
        self.attributes.push(attribute);
        Ok(())
    }

    fn check_len(&self, what: &str, len: usize) -> Result<()> {
        match len == self.positions.len() {
            true => Ok(()),
            false => Err(Error::invalid(format!(
                "{what} has {len} values for {} vertices",
                self.positions.len()
            ))),
        }
    }

    pub fn num_vertices(&self) -> usize {
        self.positions.len()
    }

    pub fn num_faces(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Vertex positions, world units.
    pub fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }

    /// Face offsets into [`SurfaceMesh::indices`] (`num_faces() + 1` entries).
    pub fn offsets(&self) -> &[usize] {
        &self.offsets
    }

    /// The vertex indices of all faces, one face after the other.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// The vertices of face `i`, counter-clockwise seen from outside.
    /// Panics when `i >= num_faces()`.
    pub fn face(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i]..self.offsets[i + 1]]
    }

    /// The faces in order.
    pub fn faces(&self) -> impl ExactSizeIterator<Item = &[u32]> + '_ {
        self.offsets.windows(2).map(|w| &self.indices[w[0]..w[1]])
    }

    /// Per-vertex normals, if the mesh has them.
    pub fn normals(&self) -> Option<&[[f64; 3]]> {
        self.normals.as_deref()
    }

    /// Per-vertex scalar arrays, in the order they were added.
    pub fn attributes(&self) -> &[NamedArray] {
        &self.attributes
    }

    /// The attribute called `name`, if any.
    pub fn attribute(&self, name: &str) -> Option<&NamedArray> {
        crate::attributes::find(&self.attributes, name).map(|(_, a)| a)
    }

    /// Whether every face is a triangle.
    pub fn is_triangle_mesh(&self) -> bool {
        self.faces().all(|f| f.len() == 3)
    }

    /// The fan triangulation of every face, (v0, vk, vk+1) for k = 1 … n−2,
    /// face after face; orientation is kept.
    pub fn triangles(&self) -> Vec<[u32; 3]> {
        let mut out = Vec::with_capacity(self.indices.len() - 2 * self.num_faces());
        for f in self.faces() {
            out.extend(f[1..].windows(2).map(|w| [f[0], w[0], w[1]]));
        }
        out
    }

    /// The same mesh (positions, normals, attributes) with its faces replaced
    /// by their fan triangulation ([`SurfaceMesh::triangles`]).
    pub fn triangulated(&self) -> SurfaceMesh {
        let triangles = self.triangles();
        SurfaceMesh {
            positions: self.positions.clone(),
            offsets: (0..=triangles.len()).map(|t| 3 * t).collect(),
            indices: triangles.into_iter().flatten().collect(),
            normals: self.normals.clone(),
            attributes: self.attributes.clone(),
        }
    }

    /// The undirected edges and the faces using them (O(n log n) in the
    /// number of face corners).
    pub fn edges(&self) -> EdgeTable {
        EdgeTable::new(self)
    }

    /// Counts of vertices, edges, faces and defective edges.
    pub fn topology(&self) -> Topology {
        self.edges().topology(self)
    }
}

/// A vertex that occurs twice in `face`, if any: O(k²) for small faces,
/// O(k log k) for large ones.
pub(crate) fn repeated_vertex(face: &[u32]) -> Option<u32> {
    if face.len() <= 16 {
        return face
            .iter()
            .enumerate()
            .find(|&(k, v)| face[..k].contains(v))
            .map(|(_, &v)| v);
    }
    let mut sorted = face.to_vec();
    sorted.sort_unstable();
    sorted.windows(2).find(|w| w[0] == w[1]).map(|w| w[0])
}

fn check_finite(what: &str, field: &str, values: &[[f64; 3]]) -> Result<()> {
    match crate::vec3::first_non_finite(values) {
        Some(i) => Err(Error::invalid(format!(
            "{what} {i} has a non-finite {field} {:?}",
            values[i]
        ))),
        None => Ok(()),
    }
}

pub mod shapes;
#[cfg(test)]
mod tests;
