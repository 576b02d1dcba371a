//! Hexahedral meshes: vertex positions and hexes as eight vertex indices in
//! VTK_HEXAHEDRON order, validated on construction, with their face and edge
//! topology (linked in O(n)), boundary quad surface and per-vertex
//! attributes. MLCS ([`subdivide_hex`](crate::subdiv::subdivide_hex)) refines them;
//! the multi-linear split it starts from is here ([`refine`]), as it is
//! the hex mesh's own structure one level down.

pub(crate) mod frames;
mod refine;
pub mod shapes;
pub(crate) mod tables;
pub(crate) mod topology;

pub use shapes::{hex_block, hex_grid_block, hex_l_block, hex_ring};
pub use tables::{CORNER_BITS, HEX_EDGES, HEX_FACES};
pub(crate) use topology::{link, HexLevel, NONE};

use crate::attributes::NamedArray;
use crate::surface::SurfaceMesh;
use crate::vec3::first_non_finite;
use crate::{Error, ErrorKind, Result};

pub(crate) use refine::{
    mini_grid_ids, refine, refine_twice, Children, CELL_POINTS, FACE_INNER_EDGE, FACE_QUARTER,
};

/// A validated hexahedral mesh. Positions are in world units; per-vertex
/// attributes (scalar fields) travel with the vertices through subdivision.
#[derive(Debug, Clone, PartialEq)]
pub struct HexMesh {
    positions: Vec<[f64; 3]>,
    hexes: Vec<[u32; 8]>,
    attributes: Vec<NamedArray>,
}

/// The Jacobian determinant at each corner of a hex: the triple product of
/// its three edges along the parametric +x, +y, +z directions there
/// (vtkMeshQuality's corner Jacobians, unnormalised). Positive for a valid,
/// positively oriented hex.
pub fn corner_jacobians(p: &[[f64; 3]; 8]) -> [f64; 8] {
    std::array::from_fn(|i| {
        let d: [[f64; 3]; 3] = std::array::from_fn(|a| {
            let mut bits = CORNER_BITS[i];
            bits[a] ^= 1;
            let j = CORNER_BITS.iter().position(|&b| b == bits).unwrap_or(i);
            let s = if CORNER_BITS[i][a] == 0 { 1.0 } else { -1.0 };
            std::array::from_fn(|k| s * (p[j][k] - p[i][k]))
        });
        let [a, b, c] = d;
        a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0])
    })
}

impl HexMesh {
    /// A mesh from positions and hexes, validated: finite positions,
    /// indices in range, eight distinct vertices per hex, a positive
    /// Jacobian at every corner (relative to the hex's size: a zero or
    /// negative one is a degenerate or inverted hex), every face shared by
    /// at most two hexes lying on opposite sides of it.
    ///
    /// Errors: `InvalidArgument` (range, distinctness, non-finite values,
    /// more than 2³² − 1 vertices), `Degenerate` (inverted or degenerate
    /// hexes, non-manifold or doubly covered faces), each naming the hex.
    pub fn new(positions: Vec<[f64; 3]>, hexes: Vec<[u32; 8]>) -> Result<Self> {
        if positions.len() >= u32::MAX as usize {
            return Err(Error::invalid(format!(
                "{} vertices: at most {} are supported",
                positions.len(),
                u32::MAX - 1
            )));
        }
        if let Some(v) = first_non_finite(&positions) {
            return Err(Error::invalid(format!(
                "vertex {v} has a non-finite position {:?}",
                positions[v]
            )));
        }
        for (h, hex) in hexes.iter().enumerate() {
            if let Some(&v) = hex.iter().find(|&&v| v as usize >= positions.len()) {
                return Err(Error::invalid(format!(
                    "hex {h} names vertex {v}, but the mesh has {} vertices",
                    positions.len()
                )));
            }
            for i in 0..8 {
                if hex[i + 1..].contains(&hex[i]) {
                    return Err(Error::invalid(format!(
                        "hex {h} {hex:?} repeats vertex {}",
                        hex[i]
                    )));
                }
            }
            let p = hex.map(|v| positions[v as usize]);
            let scale = HEX_EDGES
                .iter()
                .map(|&[a, b]| (0..3).map(|k| (p[a][k] - p[b][k]).powi(2)).sum::<f64>())
                .fold(0.0, f64::max);
            let tolerance = 1e-12 * scale.powf(1.5);
            let jac = corner_jacobians(&p);
            let (corner, &j) = jac
                .iter()
                .enumerate()
                .min_by(|a, b| a.1.total_cmp(b.1))
                .expect("eight corners");
            if j <= tolerance {
                let what = if j < -tolerance {
                    "inverted"
                } else {
                    "degenerate"
                };
                return Err(Error::new(
                    ErrorKind::Degenerate,
                    format!("hex {h} {hex:?} is {what}: Jacobian {j:e} at its corner {corner}"),
                ));
            }
        }
        link(positions.len(), &hexes)?;
        Ok(HexMesh {
            positions,
            hexes,
            attributes: Vec::new(),
        })
    }

    /// A mesh the subdivision built: valid by construction.
    pub(crate) fn from_parts_unchecked(
        positions: Vec<[f64; 3]>,
        hexes: Vec<[u32; 8]>,
        attributes: Vec<NamedArray>,
    ) -> Self {
        HexMesh {
            positions,
            hexes,
            attributes,
        }
    }

    pub fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }

    pub fn hexes(&self) -> &[[u32; 8]] {
        &self.hexes
    }

    pub fn num_vertices(&self) -> usize {
        self.positions.len()
    }

    pub fn num_hexes(&self) -> usize {
        self.hexes.len()
    }

    /// Per-vertex attributes, in the order added.
    pub fn attributes(&self) -> &[NamedArray] {
        &self.attributes
    }

    /// The attribute called `name`, if any.
    pub fn attribute(&self, name: &str) -> Option<&NamedArray> {
        crate::attributes::find(&self.attributes, name).map(|(_, a)| a)
    }

    /// Adds a per-vertex attribute. Errors (`InvalidArgument`): a length
    /// other than the vertex count, a name already used or empty, a
    /// non-finite value.
    pub fn add_attribute(&mut self, attribute: NamedArray) -> Result<()> {
        if attribute.values.len() != self.positions.len() {
            return Err(Error::invalid(format!(
                "attribute \"{}\" has {} values for {} vertices",
                attribute.name,
                attribute.values.len(),
                self.positions.len()
            )));
        }
        if attribute.name.is_empty() || self.attribute(&attribute.name).is_some() {
            return Err(Error::invalid(format!(
                "attribute name \"{}\" is empty or already used",
                attribute.name
            )));
        }
        if let Some(v) = attribute.values.iter().position(|x| !x.is_finite()) {
            return Err(Error::invalid(format!(
                "attribute \"{}\" is not finite at vertex {v}",
                attribute.name
            )));
        }
        self.attributes.push(attribute);
        Ok(())
    }

    /// The corner positions of hex `h`.
    pub fn corners(&self, h: usize) -> [[f64; 3]; 8] {
        self.hexes[h].map(|v| self.positions[v as usize])
    }

    /// The smallest corner Jacobian over all hexes (positive when none is
    /// inverted); +∞ for an empty mesh.
    pub fn min_jacobian(&self) -> f64 {
        use rayon::prelude::*;
        let run = || {
            self.hexes
                .par_iter()
                .map(|h| {
                    corner_jacobians(&h.map(|v| self.positions[v as usize]))
                        .into_iter()
                        .fold(f64::INFINITY, f64::min)
                })
                .reduce(|| f64::INFINITY, f64::min)
        };
        crate::parallel::install(run).unwrap_or_else(|_| run())
    }

    /// Boundary faces as `6·hex + local face` (a face with one hex), in the
    /// order of their smallest vertex.
    pub fn boundary_faces(&self) -> Result<Vec<u32>> {
        let (_, face_cells) = link(self.positions.len(), &self.hexes)?;
        Ok(face_cells
            .iter()
            .filter(|c| c[1] == NONE)
            .map(|c| c[0])
            .collect())
    }

    /// The boundary as a quad surface: each boundary face once, outward
    /// (counter-clockwise seen from outside), on the vertices the boundary
    /// uses, renumbered in increasing order of their index here (returned
    /// beside it), with the attributes restricted to them.
    pub fn boundary(&self) -> Result<(SurfaceMesh, Vec<u32>)> {
        let faces = self.boundary_faces()?;
        let mut used = vec![false; self.positions.len()];
        let quads: Vec<[u32; 4]> = faces
            .iter()
            .map(|&u| HEX_FACES[u as usize % 6].map(|c| self.hexes[u as usize / 6][c]))
            .collect();
        for q in &quads {
            for &v in q {
                used[v as usize] = true;
            }
        }
        let original: Vec<u32> = (0..self.positions.len() as u32)
            .filter(|&v| used[v as usize])
            .collect();
        let mut new_index = vec![u32::MAX; self.positions.len()];
        for (i, &v) in original.iter().enumerate() {
            new_index[v as usize] = i as u32;
        }
        let positions = original
            .iter()
            .map(|&v| self.positions[v as usize])
            .collect();
        let offsets = (0..=quads.len()).map(|f| 4 * f).collect();
        let indices = quads
            .iter()
            .flat_map(|q| q.map(|v| new_index[v as usize]))
            .collect();
        let mut surface = SurfaceMesh::from_parts(positions, offsets, indices)?;
        for a in &self.attributes {
            surface.add_attribute(NamedArray {
                name: a.name.clone(),
                values: original.iter().map(|&v| a.values[v as usize]).collect(),
            })?;
        }
        Ok((surface, original))
    }
}

#[cfg(test)]
mod tests;
