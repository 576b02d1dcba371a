//! The classic Marschner–Lobb evaluation of reconstruction filters
//! (Marschner & Lobb 1994): sample the signal at 41³, reconstruct it with each
//! kernel, and measure value and gradient against the analytic function and its
//! analytic gradient.

use std::sync::Arc;

use super::{Kernel, Sampler, SamplerOptions};
use crate::grid::MarschnerLobb;
use crate::Result;

/// Errors of one kernel.
#[derive(Debug, Clone, PartialEq)]
pub struct AccuracyRow {
    pub kernel: Kernel,
    pub value_rms: f64,
    pub value_max: f64,
    /// Euclidean norm of the gradient error, world units.
    pub gradient_rms: f64,
    pub gradient_max: f64,
}

/// The kernels of the study, in table order.
pub const STUDY_KERNELS: [Kernel; 7] = [
    Kernel::Nearest,
    Kernel::Linear,
    Kernel::CATMULL_ROM,
    Kernel::MITCHELL,
    Kernel::NOTCH,
    Kernel::B_SPLINE,
    Kernel::InterpolatingBSpline,
];

/// Measures every kernel of [`STUDY_KERNELS`] on Marschner–Lobb sampled at n³
/// over [−1, 1]³, at `points` pseudo-random points (fixed seed) in the interior
/// [−1 + 2h, 1 − 2h]³, h = 2/(n − 1), where no tap reaches beyond the border,
/// so that border handling does not enter the comparison.
pub fn marschner_lobb_study(n: usize, points: usize) -> Result<Vec<AccuracyRow>> {
    let ml = MarschnerLobb::default();
    let grid = Arc::new(ml.grid(n)?);
    let margin = 2.0 * grid.spacing()[0];
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let pts: Vec<[f64; 3]> = (0..points)
        .map(|_| std::array::from_fn(|_| -1.0 + margin + (2.0 - 2.0 * margin) * next()))
        .collect();
    let exact: Vec<(f64, [f64; 3])> = pts.iter().map(|&p| (ml.value(p), ml.gradient(p))).collect();
    STUDY_KERNELS
        .iter()
        .map(|&kernel| {
            let sampler = Sampler::new(grid.clone(), kernel)?;
            let mut values = vec![0.0; pts.len()];
            let mut grads = vec![[0.0; 3]; pts.len()];
            sampler.sample_batch(
                &pts,
                &SamplerOptions::default(),
                &mut values,
                Some(&mut grads),
                None,
                None,
            )?;
            let mut row = AccuracyRow {
                kernel,
                value_rms: 0.0,
                value_max: 0.0,
                gradient_rms: 0.0,
                gradient_max: 0.0,
            };
            for ((v, g), (ev, eg)) in values.iter().zip(&grads).zip(&exact) {
                let dv = (*v as f64 - ev).abs();
                let dg = (0..3)
                    .map(|a| (g[a] as f64 - eg[a]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                row.value_rms += dv * dv;
                row.gradient_rms += dg * dg;
                row.value_max = row.value_max.max(dv);
                row.gradient_max = row.gradient_max.max(dg);
            }
            row.value_rms = (row.value_rms / pts.len() as f64).sqrt();
            row.gradient_rms = (row.gradient_rms / pts.len() as f64).sqrt();
            Ok(row)
        })
        .collect()
}

/// The study as a Markdown table.
pub fn format_table(n: usize, points: usize, rows: &[AccuracyRow]) -> String {
    let mut s = format!(
        "Marschner–Lobb (f_M = 6, α = 0.25) sampled at {n}³ on [−1, 1]³; errors at {points} random interior points\n\
         (values lie in [0, 1]; gradient errors are Euclidean norms in world units).\n\n\
         | kernel | value RMS | value max | gradient RMS | gradient max |\n|---|---:|---:|---:|---:|\n"
    );
    for r in rows {
        s += &format!(
            "| {} | {:.5} | {:.5} | {:.4} | {:.4} |\n",
            r.kernel.name(),
            r.value_rms,
            r.value_max,
            r.gradient_rms,
            r.gradient_max
        );
    }
    s
}
