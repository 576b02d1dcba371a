//! The brute-force bilateral filter: the direct sum over a box, clipped to
//! the domain, in f64, parallel over z-slices.

use rayon::prelude::*;

use crate::grid::{sample_buffer, Grid};
use crate::parallel;
use crate::progress::Progress;
use crate::Result;

/// Filters with spatial σ `sigma` (voxels) over `radius` voxels per axis and
/// range σ `sigma_range`; returns the samples, x-fastest.
pub(super) fn filter(
    grid: &Grid,
    sigma: [f64; 3],
    radius: [usize; 3],
    sigma_range: f64,
    progress: &Progress,
) -> Result<Vec<f32>> {
    let [nx, ny, nz] = grid.dims();
    let v = grid.values();
    // Spatial weights per offset −r..=r on each axis.
    let w: [Vec<f64>; 3] = std::array::from_fn(|a| {
        let r = radius[a] as f64;
        (0..=2 * radius[a])
            .map(|t| {
                let d = t as f64 - r;
                (-d * d / (2.0 * sigma[a] * sigma[a])).exp()
            })
            .collect()
    });
    let range = -1.0 / (2.0 * sigma_range * sigma_range);
    let [rx, ry, rz] = radius;
    let mut out = sample_buffer(v.len())?;
    out.resize(v.len(), 0.0);
    parallel::install(|| {
        out.par_chunks_mut(nx * ny)
            .enumerate()
            .try_for_each(|(k, slab)| {
                for j in 0..ny {
                    for i in 0..nx {
                        let c = v[i + nx * (j + ny * k)] as f64;
                        let (mut sum, mut wsum) = (0.0, 0.0);
                        for kk in k.saturating_sub(rz)..=(k + rz).min(nz - 1) {
                            let wz = w[2][kk + rz - k];
                            for jj in j.saturating_sub(ry)..=(j + ry).min(ny - 1) {
                                let wzy = wz * w[1][jj + ry - j];
                                let (i0, i1) = (i.saturating_sub(rx), (i + rx).min(nx - 1));
                                let row = &v[nx * (jj + ny * kk)..][i0..=i1];
                                let wx = &w[0][i0 + rx - i..];
                                for (&s, &wxi) in row.iter().zip(wx) {
                                    let s = s as f64;
                                    let d = s - c;
                                    let wt = wzy * wxi * (d * d * range).exp();
                                    sum += wt * s;
                                    wsum += wt;
                                }
                            }
                        }
                        // wsum ≥ 1: the centre sample has weight 1.
                        slab[i + nx * j] = (sum / wsum) as f32;
                    }
                }
                progress.advance(1)
            })
    })?
    .map(|()| out)
}
