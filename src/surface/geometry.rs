//! Area, enclosed volume and bounds of a surface mesh.

use super::SurfaceMesh;

use crate::vec3::{cross, dot, sub};

impl SurfaceMesh {
    /// The fan triangles of every face as position triples.
    fn fan(&self) -> impl Iterator<Item = [[f64; 3]; 3]> + '_ {
        let p = |v: u32| self.positions()[v as usize];
        self.faces()
            .flat_map(move |f| f[1..].windows(2).map(move |w| [p(f[0]), p(w[0]), p(w[1])]))
    }

    /// Total area (square world units) of the fan triangulation of the faces;
    /// the exact polygon area for planar convex faces.
    pub fn area(&self) -> f64 {
        self.fan()
            .map(|[a, b, c]| {
                let n = cross(sub(b, a), sub(c, a));
                0.5 * dot(n, n).sqrt()
            })
            .sum()
    }

    /// Signed volume (cubic world units) enclosed by the surface, by the
    /// divergence theorem: the sum over fan triangles of det[a, b, c] / 6.
    /// Positive for a closed surface oriented outward; for an open surface
    /// the value depends on where the origin is.
    pub fn volume(&self) -> f64 {
        self.fan().map(|[a, b, c]| dot(a, cross(b, c))).sum::<f64>() / 6.0
    }

    /// The smallest axis-aligned box holding every vertex, as (min, max);
    /// `None` for a mesh without vertices.
    pub fn bounding_box(&self) -> Option<[[f64; 3]; 2]> {
        let (first, rest) = self.positions().split_first()?;
        Some(rest.iter().fold([*first; 2], |[lo, hi], p| {
            [
                std::array::from_fn(|a| lo[a].min(p[a])),
                std::array::from_fn(|a| hi[a].max(p[a])),
            ]
        }))
    }
}
