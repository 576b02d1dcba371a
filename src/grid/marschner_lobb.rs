//! The Marschner–Lobb test signal (Marschner & Lobb, 1994):
//! `ρ(x,y,z) = (1 − sin(πz/2) + α(1 + ρ_r(√(x²+y²)))) / (2(1+α))`,
//! `ρ_r(r) = cos(2π f_M cos(πr/2))`, on [−1, 1]³, with f_M = 6 and α = 0.25
//! by default. Its values lie in [0, 1].

use std::f64::consts::PI;

use super::Grid;
use crate::{parallel, Error, Result};
use rayon::prelude::*;

/// Parameters of the Marschner–Lobb signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarschnerLobb {
    /// Frequency of the radial modulation f_M (6 in the paper).
    pub f_m: f64,
    /// Weight of the radial term α (0.25 in the paper).
    pub alpha: f64,
}

impl Default for MarschnerLobb {
    fn default() -> Self {
        MarschnerLobb {
            f_m: 6.0,
            alpha: 0.25,
        }
    }
}

impl MarschnerLobb {
    /// ρ at a point.
    pub fn value(&self, p: [f64; 3]) -> f64 {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        let rho_r = (2.0 * PI * self.f_m * (PI * r / 2.0).cos()).cos();
        (1.0 - (PI * p[2] / 2.0).sin() + self.alpha * (1.0 + rho_r)) / (2.0 * (1.0 + self.alpha))
    }

    /// The analytic gradient ∇ρ at a point.
    pub fn gradient(&self, p: [f64; 3]) -> [f64; 3] {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        let norm = 2.0 * (1.0 + self.alpha);
        // dρ_r/dr = π² f_M sin(πr/2) sin(2π f_M cos(πr/2)); divided by r it stays
        // finite at r = 0, where sin(πr/2)/r → π/2.
        let sin_over_r = if r > 1e-300 {
            (PI * r / 2.0).sin() / r
        } else {
            PI / 2.0
        };
        let drho_over_r =
            PI * PI * self.f_m * sin_over_r * (2.0 * PI * self.f_m * (PI * r / 2.0).cos()).sin();
        let radial = self.alpha * drho_over_r / norm;
        [
            radial * p[0],
            radial * p[1],
            -(PI / 2.0) * (PI * p[2] / 2.0).cos() / norm,
        ]
    }

    /// Samples the signal on n³ vertices spanning [−1, 1]³ (spacing 2/(n−1)).
    pub fn grid(&self, n: usize) -> Result<Grid> {
        if n < 2 {
            return Err(Error::invalid(format!(
                "Marschner-Lobb grid needs at least 2 samples per axis, got {n}"
            )));
        }
        if !(self.f_m.is_finite() && self.alpha.is_finite() && self.alpha > -1.0) {
            return Err(Error::invalid(format!(
                "Marschner-Lobb parameters must be finite with alpha > -1, got f_M = {}, alpha = {}",
                self.f_m, self.alpha
            )));
        }
        let h = 2.0 / (n - 1) as f64;
        let count = n
            .checked_mul(n)
            .and_then(|m| m.checked_mul(n))
            .ok_or_else(|| Error::invalid(format!("Marschner-Lobb grid {n}³ overflows")))?;
        let mut values = super::sample_buffer(count)?;
        values.resize(count, 0.0);
        parallel::install(|| {
            values
                .par_chunks_mut(n * n)
                .enumerate()
                .for_each(|(k, slab)| {
                    for (idx, v) in slab.iter_mut().enumerate() {
                        let (i, j) = (idx % n, idx / n);
                        let p = [
                            -1.0 + i as f64 * h,
                            -1.0 + j as f64 * h,
                            -1.0 + k as f64 * h,
                        ];
                        *v = self.value(p) as f32;
                    }
                })
        })?;
        Grid::new([n; 3], [-1.0; 3], [h; 3], values)
    }
}

/// The standard Marschner–Lobb volume (f_M = 6, α = 0.25) with n³ samples.
pub fn marschner_lobb(n: usize) -> Result<Grid> {
    MarschnerLobb::default().grid(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_and_known_values() {
        let ml = MarschnerLobb::default();
        // At the origin: r = 0, ρ_r = cos(2π·6) = 1, sin(0) = 0 → (1 + 0.5)/2.5.
        assert!((ml.value([0.0; 3]) - 0.6).abs() < 1e-15);
        // At z = 1 and r = 1: ρ_r = cos(0) = 1 → (1 − 1 + 0.5)/2.5 = 0.2.
        assert!((ml.value([1.0, 0.0, 1.0]) - 0.2).abs() < 1e-15);
        let g = ml.grid(17).unwrap();
        let [lo, hi] = g.range();
        assert!(lo >= 0.0 && hi <= 1.0);
    }

    #[test]
    fn gradient_matches_central_differences() {
        let ml = MarschnerLobb::default();
        let h = 1e-6;
        for p in [
            [0.3, -0.2, 0.1],
            [0.0, 0.0, 0.5],
            [-0.7, 0.6, -0.9],
            [1e-9, 0.0, 0.0],
        ] {
            let g = ml.gradient(p);
            for a in 0..3 {
                let (mut lo, mut hi) = (p, p);
                lo[a] -= h;
                hi[a] += h;
                let fd = (ml.value(hi) - ml.value(lo)) / (2.0 * h);
                assert!(
                    (fd - g[a]).abs() < 1e-6 * (1.0 + g[a].abs()),
                    "{p:?} axis {a}: {fd} vs {}",
                    g[a]
                );
            }
        }
    }

    #[test]
    fn grid_layout() {
        let g = marschner_lobb(5).unwrap();
        assert_eq!(g.dims(), [5; 3]);
        assert_eq!(g.spacing(), [0.5; 3]);
        let p = g.position(1, 3, 4);
        assert_eq!(g.value(1, 3, 4), MarschnerLobb::default().value(p) as f32);
        assert!(marschner_lobb(1).is_err());
    }
}
