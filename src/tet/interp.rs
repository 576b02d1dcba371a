//! Barycentric interpolation of vertex attributes, constant per-tet
//! gradients and volume-weighted per-vertex gradients. All three reproduce
//! a linear field exactly up to rounding.

use rayon::prelude::*;

use super::locate::OUTSIDE;
use super::mesh::{scaled_edges, scaled_volume, TetMesh};
use crate::vec3::{cross, dot, sub};
use crate::Result;

/// Interpolated value (and gradient) at a point, or `None` outside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interpolated {
    /// The containing tet.
    pub tet: usize,
    /// Barycentric coordinates σ (sum 1), weights of the tet's 4 vertices.
    pub weights: [f64; 4],
    pub value: f64,
}

impl TetMesh {
    /// Barycentric coordinates of p in tet t: σ = X̃⁻¹ x̃ with X̃ the 4×4
    /// matrix of homogeneous corners, solved by Cramer's rule relative to
    /// corner 0 (σ₁..σ₃ from the 3×3 system, σ₀ = 1 − σ₁ − σ₂ − σ₃).
    /// Components are negative outside the tet. Solved on the edges
    /// rescaled by a power of two, so the result does not depend on the
    /// mesh's scale (the same bits at 1e-300 as at 1).
    pub fn barycentric(&self, t: usize, p: [f64; 3]) -> [f64; 4] {
        let c = self.corners(t);
        let ([e1, e2, e3], k) = scaled_edges(&c);
        let d = crate::pow2::ldexp3(sub(p, c[0]), k);
        let n1 = cross(e2, e3);
        let det = dot(e1, n1);
        let s1 = dot(d, n1) / det;
        let s2 = dot(e1, cross(d, e3)) / det;
        let s3 = dot(e1, cross(e2, d)) / det;
        [1.0 - s1 - s2 - s3, s1, s2, s3]
    }

    /// Locates p (see [`TetMesh::locate`]) and interpolates attribute
    /// `attr` barycentrically; `None` outside the mesh.
    pub fn interpolate(
        &self,
        attr: usize,
        p: [f64; 3],
        hint: Option<usize>,
    ) -> Result<Option<Interpolated>> {
        let values = self.attribute(attr)?;
        Ok(self
            .locate(p, hint)
            .map(|t| self.interpolate_in(values, t, p)))
    }

    fn interpolate_in(&self, values: &[f64], t: usize, p: [f64; 3]) -> Interpolated {
        let w = self.barycentric(t, p);
        let v = self.tets()[t].map(|i| values[i as usize]);
        Interpolated {
            tet: t,
            weights: w,
            value: w[0] * v[0] + w[1] * v[1] + w[2] * v[2] + w[3] * v[3],
        }
    }

    /// Interpolates attribute `attr` at many points in parallel: `tets`
    /// receives each point's tet or [`OUTSIDE`], `values` the interpolated
    /// value or `outside` for points outside the mesh.
    pub fn interpolate_batch(
        &self,
        attr: usize,
        points: &[[f64; 3]],
        outside: f64,
        tets: &mut [u32],
        values: &mut [f64],
    ) -> Result<()> {
        self.interpolate_batch_with_progress(attr, points, outside, tets, values, None)
    }

    /// [`TetMesh::interpolate_batch`], reporting the fraction of points
    /// located to `progress` (see [`crate::progress`]); when it asks to
    /// cancel, the work stops and the call fails with `Cancelled`, leaving
    /// `tets` partly written and `values` untouched.
    pub fn interpolate_batch_with_progress(
        &self,
        attr: usize,
        points: &[[f64; 3]],
        outside: f64,
        tets: &mut [u32],
        values: &mut [f64],
        progress: Option<crate::progress::Callback<'_>>,
    ) -> Result<()> {
        let a = self.attribute(attr)?;
        if values.len() != points.len() {
            return Err(crate::Error::invalid(format!(
                "{} points but room for {} values",
                points.len(),
                values.len()
            )));
        }
        self.locate_batch_with_progress(points, tets, progress)?;
        crate::parallel::install(|| {
            values
                .par_iter_mut()
                .with_min_len(1024)
                .zip(points.par_iter().zip(tets.par_iter()))
                .for_each(|(v, (p, &t))| {
                    *v = if t == OUTSIDE {
                        outside
                    } else {
                        self.interpolate_in(a, t as usize, *p).value
                    }
                });
        })
    }

    /// Gradient of the linear interpolant of `values` in tet t (values per
    /// world unit): g = M⁻ᵀ (f₁−f₀, f₂−f₀, f₃−f₀) with
    /// M = [x₁−x₀, x₂−x₀, x₃−x₀], i.e. the xyz rows of Sᵀ X̃⁻¹. Solved on
    /// rescaled edges, so it is right at any scale where the gradient is a
    /// normal double (±∞ where it overflows, as for a steep field on a mesh
    /// of subnormal size).
    pub fn tet_gradient_of(&self, values: &[f64], t: usize) -> [f64; 3] {
        let (g, k) = self.scaled_gradient(values, t);
        crate::pow2::ldexp3(g, k)
    }

    /// The gradient of tet t in the units of its rescaled edges, and the
    /// power k with world gradient = g·2^k (see [`scaled_edges`]).
    fn scaled_gradient(&self, values: &[f64], t: usize) -> ([f64; 3], i32) {
        let ([e1, e2, e3], k) = scaled_edges(&self.corners(t));
        let v = self.tets()[t].map(|i| values[i as usize]);
        let (c23, c31, c12) = (cross(e2, e3), cross(e3, e1), cross(e1, e2));
        let det = dot(e1, c23);
        let (d1, d2, d3) = (v[1] - v[0], v[2] - v[0], v[3] - v[0]);
        (
            [0, 1, 2].map(|a| (d1 * c23[a] + d2 * c31[a] + d3 * c12[a]) / det),
            k,
        )
    }

    /// Constant gradient of attribute `attr` in every tet (parallel).
    pub fn tet_gradients(&self, attr: usize) -> Result<Vec<[f64; 3]>> {
        let values = self.attribute(attr)?;
        crate::parallel::install(|| {
            (0..self.num_tets())
                .into_par_iter()
                .with_min_len(4096)
                .map(|t| self.tet_gradient_of(values, t))
                .collect()
        })
    }

    /// Per-vertex gradients of attribute `attr`: the volume-weighted mean of
    /// the gradients of the tets around each vertex (zero at unused
    /// vertices). Accumulated in tet order, so bit-for-bit deterministic.
    /// Formed in the mesh's rescaled units (see
    /// [`TetMesh::scaled_vertex_gradients`]), so right at any scale where
    /// the result is a normal double.
    pub fn vertex_gradients(&self, attr: usize) -> Result<Vec<[f64; 3]>> {
        let (g, k) = self.scaled_vertex_gradients(attr)?;
        Ok(g.into_iter().map(|g| crate::pow2::ldexp3(g, k)).collect())
    }

    /// [`TetMesh::vertex_gradients`] in mesh units, x·2^K with K the power
    /// that brings the mesh's largest bounding-box side into [1, 2), and K:
    /// the world-unit gradient is `ldexp3(g, K)`. Directions (surface
    /// normals) come from these without the overflow that world units meet
    /// on meshes of subnormal size.
    pub(crate) fn scaled_vertex_gradients(&self, attr: usize) -> Result<(Vec<[f64; 3]>, i32)> {
        let values = self.attribute(attr)?;
        let mesh_k = self.extent_exponent();
        let per_tet: Vec<([f64; 3], f64)> = crate::parallel::install(|| {
            (0..self.num_tets())
                .into_par_iter()
                .with_min_len(4096)
                .map(|t| {
                    // World gradient g = g_t·2^k_t, so in mesh units
                    // g·2^−K = g_t·2^(k_t − K); the weight is the volume in
                    // mesh units, V·2^(3K) = (det_t / 6)·2^(3(K − k_t)).
                    let (g, k) = self.scaled_gradient(values, t);
                    let (det6, kv) = scaled_volume(&self.corners(t));
                    let weight = crate::pow2::ldexp(det6.abs(), 3 * (mesh_k - kv));
                    (crate::pow2::ldexp3(g, k - mesh_k), weight)
                })
                .collect()
        })?;
        let mut sum = vec![[0.0f64; 4]; self.num_points()];
        for (tet, (g, vol)) in self.tets().iter().zip(&per_tet) {
            for &v in tet {
                let s = &mut sum[v as usize];
                s[0] += vol * g[0];
                s[1] += vol * g[1];
                s[2] += vol * g[2];
                s[3] += vol;
            }
        }
        let mean = sum
            .into_iter()
            .map(|s| {
                if s[3] > 0.0 {
                    [s[0] / s[3], s[1] / s[3], s[2] / s[3]]
                } else {
                    [0.0; 3]
                }
            })
            .collect();
        Ok((mean, mesh_k))
    }

    /// A continuous gradient at p: the barycentric interpolation of
    /// `vertex_gradients` (as returned by [`TetMesh::vertex_gradients`]) in
    /// tet t.
    pub fn gradient_at(&self, vertex_gradients: &[[f64; 3]], t: usize, p: [f64; 3]) -> [f64; 3] {
        let w = self.barycentric(t, p);
        let g = self.tets()[t].map(|i| vertex_gradients[i as usize]);
        [0, 1, 2].map(|a| w[0] * g[0][a] + w[1] * g[1][a] + w[2] * g[2][a] + w[3] * g[3][a])
    }
}
