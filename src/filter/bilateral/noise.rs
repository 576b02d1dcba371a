//! Deterministic Gaussian noise for tests and demos: sample `i` gets a value
//! drawn from a counter-based generator (SplitMix64 of seed and index, then
//! Box–Muller), so the result depends on neither the thread count nor order.

use rayon::prelude::*;

use crate::grid::{sample_buffer, Grid};
use crate::{parallel, Error, Result};

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A standard normal deviate for sample `index` of stream `seed`.
pub fn normal(seed: u64, index: u64) -> f64 {
    let a = splitmix(seed ^ splitmix(index.wrapping_mul(2)));
    let b = splitmix(seed ^ splitmix(index.wrapping_mul(2) + 1));
    // u1 in (0, 1], u2 in [0, 1).
    let u1 = ((a >> 11) + 1) as f64 / (1u64 << 53) as f64;
    let u2 = (b >> 11) as f64 / (1u64 << 53) as f64;
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// `grid` plus Gaussian noise of standard deviation `sigma` (sample units),
/// as a float grid; the same `seed` gives the same noise.
pub fn add_gaussian_noise(grid: &Grid, sigma: f64, seed: u64) -> Result<Grid> {
    if !(sigma.is_finite() && sigma >= 0.0) {
        return Err(Error::invalid(format!(
            "noise sigma must be finite and >= 0, got {}",
            crate::error::Num(sigma)
        )));
    }
    let v = grid.values();
    let mut out = sample_buffer(v.len())?;
    out.resize(v.len(), 0.0);
    parallel::install(|| {
        out.par_iter_mut().enumerate().for_each(|(i, o)| {
            *o = (v[i] as f64 + sigma * normal(seed, i as u64)) as f32;
        })
    })?;
    Grid::new(grid.dims(), grid.origin(), grid.spacing(), out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_has_unit_variance_and_zero_mean() {
        let n = 200_000u64;
        let (s, s2) = (0..n).fold((0.0, 0.0), |(s, s2), i| {
            let x = normal(7, i);
            (s + x, s2 + x * x)
        });
        let mean = s / n as f64;
        let var = s2 / n as f64 - mean * mean;
        // Standard errors: 1/√n ≈ 0.0022 for the mean, √(2/n) ≈ 0.0032 for the variance.
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.015, "variance {var}");
    }
}
