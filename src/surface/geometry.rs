//! Area, enclosed volume and bounds of a surface mesh.

use super::SurfaceMesh;

use crate::pow2::{ldexp, ldexp3, normalising};
use crate::vec3::{cross, dot, sub};

impl SurfaceMesh {
    /// The fan triangles of every face as position triples.
    fn fan(&self) -> impl Iterator<Item = [[f64; 3]; 3]> + '_ {
        let p = |v: u32| self.positions()[v as usize];
        self.faces()
            .flat_map(move |f| f[1..].windows(2).map(move |w| [p(f[0]), p(w[0]), p(w[1])]))
    }

    /// Total area (square world units) of the fan triangulation of the faces;
    /// the exact polygon area for planar convex faces. Summed in mesh units
    /// (edges times the power of two that brings the bounding box's largest
    /// side into [1, 2)) and rescaled once, so it is right to rounding at any
    /// scale where the area is a normal double: +∞ only when it overflows
    /// doubles (meshes beyond about 1e154 across), a subnormal or 0 only when
    /// it underflows (below about 1e-154).
    pub fn area(&self) -> f64 {
        let k = self.bounding_box().map_or(0, |[lo, hi]| {
            normalising((0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max))
        });
        let sum: f64 = self
            .fan()
            .map(|[a, b, c]| {
                let [u, v] = [sub(b, a), sub(c, a)].map(|e| ldexp3(e, k));
                let n = cross(u, v);
                0.5 * dot(n, n).sqrt()
            })
            .sum();
        ldexp(sum, -2 * k)
    }

    /// Signed volume (cubic world units) enclosed by the surface, by the
    /// divergence theorem: the sum over fan triangles of det[a, b, c] / 6.
    /// Positive for a closed surface oriented outward; for an open surface
    /// the value depends on where the origin is. Summed in mesh units like
    /// [`SurfaceMesh::area`]: right where the volume is a normal double (up
    /// to about 1e102 across, down to about 1e-102), ±∞ or 0 beyond.
    pub fn volume(&self) -> f64 {
        let k = self.coordinate_exponent();
        let sum = self
            .fan()
            .map(|t| {
                let [a, b, c] = t.map(|p| ldexp3(p, k));
                dot(a, cross(b, c))
            })
            .sum::<f64>();
        ldexp(sum / 6.0, -3 * k)
    }

    /// The power of two that brings the largest coordinate magnitude into
    /// [1, 2) (0 for an empty mesh or one at the origin).
    fn coordinate_exponent(&self) -> i32 {
        let largest = self
            .positions()
            .iter()
            .flatten()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        normalising(largest)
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
