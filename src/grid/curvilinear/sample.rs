//! Sampling: trilinear interpolation in the parametric coordinates of the cell
//! containing the point, with the gradient in world units by the chain rule
//! (∇f = J⁻ᵀ·∇_ξ f); outside the grid, as the [`Outside`] option says.

use super::hex::{inverse_rows, weights, Hex};
use super::patch::Foot;
use super::{corner_ids, CurvilinearGrid};
use crate::grid::{finite_point, Outside, Reconstruction, Sample, SampleOptions};
use crate::vec3::{add, dot, scale, sub, Vec3};
use crate::Result;

/// Points per parallel task.
const CHUNK: usize = 1024;

/// Points ahead of the current one at which a batch starts prefetching what
/// locating them reads, one more level of the index per point closer: 25%
/// faster on random points of a warped 64³ grid (two points per level: 10%).
const PREFETCH_AHEAD: usize = 4;

/// Nearest reconstruction rounds parametric positions within this of ½ up,
/// as regular grids do.
const NEAREST_TIE: f64 = 1e-9;

impl CurvilinearGrid {
    /// Samples the grid at world point `p`. Fails only for a non-finite `p`.
    pub fn sample(&self, p: [f64; 3], options: &SampleOptions) -> Result<Sample> {
        Ok(self.sample_finite(finite_point(p)?, options))
    }

    /// Samples at many points, in parallel on Tessera's pool. `values` has one
    /// entry per point; `gradients` and `inside` (1 inside, 0 outside) are
    /// filled when given. Returns the number of points outside the grid.
    /// On error (a non-finite point, a length mismatch) nothing is written.
    /// The result does not depend on the number of threads.
    pub fn sample_batch(
        &self,
        points: &[[f64; 3]],
        options: &SampleOptions,
        values: &mut [f32],
        gradients: Option<&mut [[f32; 3]]>,
        inside: Option<&mut [u8]>,
    ) -> Result<usize> {
        crate::grid::batch::run_batch(points, values, gradients, inside, CHUNK, |mut c| {
            let mut outside = 0;
            let points = c.points;
            for (k, p) in points.iter().enumerate() {
                for stage in 0..4 {
                    if let Some(q) = points.get(k + PREFETCH_AHEAD - stage) {
                        self.prefetch(*q, stage);
                    }
                }
                outside += c.store(k, self.sample_finite(*p, options));
            }
            outside
        })
    }

    /// Samples at a point known to be finite.
    fn sample_finite(&self, p: Vec3, options: &SampleOptions) -> Sample {
        if let Some((c, xi)) = self.find(p) {
            return self.interpolate(c, xi, options.reconstruction);
        }
        match options.outside {
            Outside::Clamp => self.clamp(p, options.reconstruction),
            Outside::Constant(value) => Sample {
                value,
                gradient: [0.0; 3],
                inside: false,
            },
            Outside::Report => Sample {
                value: f32::NAN,
                gradient: [f32::NAN; 3],
                inside: false,
            },
        }
    }

    /// Reconstructs at parametric position `xi` of cell `c`.
    fn interpolate(&self, c: usize, xi: Vec3, recon: Reconstruction) -> Sample {
        let ids = corner_ids(self.dims, self.cell_ijk(c));
        let (value, gradient) = match recon {
            Reconstruction::Nearest => {
                let n: usize = (0..3)
                    .map(|a| ((xi[a] >= 0.5 - NEAREST_TIE) as usize) << a)
                    .sum();
                (self.values[ids[n]], [0.0; 3])
            }
            Reconstruction::Linear => {
                let f = ids.map(|v| self.values[v] as f64);
                let w = weights(xi);
                let value = (0..8).map(|n| w[n] * f[n]).sum::<f64>();
                let df = parametric_gradient(&f, xi);
                let x = ids.map(|v| self.points[v]);
                let gradient = match inverse_rows(&Hex::new(&x, x[0]).jacobian(xi)) {
                    // ∇f = J⁻ᵀ ∇_ξ f: the rows of J⁻¹ weighted by ∂f/∂ξ.
                    Some(rows) => {
                        let g = (0..3).fold([0.0; 3], |g, a| add(g, scale(rows[a], df[a])));
                        g.map(|c| c as f32)
                    }
                    None => [f32::NAN; 3],
                };
                (value as f32, gradient)
            }
        };
        Sample {
            value,
            gradient,
            inside: true,
        }
    }

    /// Samples at the boundary point nearest to the (outside) point `p`; the
    /// gradient keeps only its components along the boundary there.
    fn clamp(&self, p: Vec3, recon: Reconstruction) -> Sample {
        let near = self.boundary.nearest(&self.points, p);
        let [u, v] = near.closest.uv;
        let ids = near.face.map(|id| id as usize);
        let (value, gradient) = match recon {
            Reconstruction::Nearest => {
                let n =
                    (u >= 0.5 - NEAREST_TIE) as usize | ((v >= 0.5 - NEAREST_TIE) as usize) << 1;
                (self.values[ids[n]], [0.0; 3])
            }
            Reconstruction::Linear => {
                let f = ids.map(|id| self.values[id] as f64);
                let q = ids.map(|id| self.points[id]);
                let value =
                    (1.0 - v) * ((1.0 - u) * f[0] + u * f[1]) + v * ((1.0 - u) * f[2] + u * f[3]);
                let fu = (1.0 - v) * (f[1] - f[0]) + v * (f[3] - f[2]);
                let fv = (1.0 - u) * (f[2] - f[0]) + u * (f[3] - f[1]);
                let xu = add(scale(sub(q[1], q[0]), 1.0 - v), scale(sub(q[3], q[2]), v));
                let xv = add(scale(sub(q[2], q[0]), 1.0 - u), scale(sub(q[3], q[1]), u));
                let g = match near.closest.foot {
                    // The surface gradient: the tangent vector whose
                    // derivatives along x_u and x_v are f_u and f_v.
                    Foot::Interior => {
                        let (guu, guv, gvv) = (dot(xu, xu), dot(xu, xv), dot(xv, xv));
                        let det = guu * gvv - guv * guv;
                        let a = (gvv * fu - guv * fv) / det;
                        let b = (guu * fv - guv * fu) / det;
                        add(scale(xu, a), scale(xv, b))
                    }
                    Foot::Edge(0) => scale(xu, fu / dot(xu, xu)),
                    Foot::Edge(_) => scale(xv, fv / dot(xv, xv)),
                    Foot::Corner => [0.0; 3],
                };
                (value as f32, g.map(|c| c as f32))
            }
        };
        Sample {
            value,
            gradient,
            inside: false,
        }
    }
}

/// ∂f/∂ξ of the trilinear interpolant of corner values `f` at ξ: along each
/// axis, the corner differences blended by the other two axes' weights.
fn parametric_gradient(f: &[f64; 8], xi: Vec3) -> Vec3 {
    std::array::from_fn(|a| {
        (0..8)
            .filter(|n| n & (1 << a) == 0)
            .map(|n| {
                let w: f64 = (0..3)
                    .filter(|&b| b != a)
                    .map(|b| {
                        if n & (1 << b) != 0 {
                            xi[b]
                        } else {
                            1.0 - xi[b]
                        }
                    })
                    .product();
                w * (f[n | 1 << a] - f[n])
            })
            .sum()
    })
}
