//! Prefiltering for interpolating cubic B-splines (Unser, Aldroubi & Eden 1991;
//! Thévenaz, Blu & Unser 2000): the coefficients c with Σ c[k] β³(x − k) = s(x)
//! at every sample, computed per axis by a causal and an anticausal first-order
//! recursive filter with pole z = √3 − 2 and gain 6.
//!
//! Boundary condition: whole-sample mirror symmetry (s[−k] = s[k],
//! s[N−1+k] = s[N−1−k]), the standard choice that keeps the reconstruction
//! smooth at the border. Evaluating the spline beyond the last coefficient
//! mirrors coefficient indices the same way ([`mirror_index`]).
//! VTK's `vtkImageBSplineCoefficients` defaults to a clamped border instead; the
//! two agree to 1e-5 from about 9 samples inside the border (|z|⁹ ≈ 7e-6).

use rayon::prelude::*;

use crate::grid::{sample_buffer, Grid};
use crate::{parallel, Error, Result};

/// The pole of the cubic B-spline's inverse filter.
pub const POLE: f64 = -0.267_949_192_431_122_7; // √3 − 2

/// Mirrors an index into [0, n): −k → k, n − 1 + k → n − 1 − k (n ≥ 2).
#[inline]
pub fn mirror_index(i: isize, n: usize) -> usize {
    let period = 2 * (n as isize - 1);
    let m = i.rem_euclid(period);
    (if m < n as isize { m } else { period - m }) as usize
}

/// Number of terms after which z^k < 1e-17: the causal initialisation is
/// truncated there (longer lines), or summed exactly over the mirrored period.
const HORIZON: usize = 30;

/// B-spline coefficients of every sample of `grid`, in a grid of the same
/// geometry. Axes with one sample are left as they are; other axes need at
/// least 2 samples. Computed in f64, stored as f32. Deterministic.
pub fn bspline_coefficients(grid: &Grid) -> Result<Grid> {
    let [nx, ny, nz] = grid.dims();
    let mut c: Vec<f64> = Vec::new();
    c.try_reserve_exact(grid.len())
        .map_err(|_| Error::out_of_memory("cannot allocate B-spline coefficients"))?;
    c.extend(grid.values().iter().map(|&v| v as f64));
    parallel::install(|| {
        if nx > 1 {
            c.par_chunks_mut(nx)
                .for_each(|row| filter_strided(row, 1, 1, nx));
        }
        if ny > 1 {
            c.par_chunks_mut(nx * ny)
                .for_each(|slab| filter_strided(slab, nx, nx, ny));
        }
        if nz > 1 {
            // Columns along z interleave in memory; filter them in blocks of
            // whole xy-slices' column ranges, so every pass streams contiguously.
            let nxy = nx * ny;
            let block = 256.min(nxy);
            let ptr = SharedMut(c.as_mut_ptr());
            (0..nxy.div_ceil(block)).into_par_iter().for_each(|b| {
                let (c0, c1) = (b * block, ((b + 1) * block).min(nxy));
                let ptr = &ptr;
                // SAFETY: tasks touch the disjoint column ranges c0..c1 of every
                // slice; the buffer outlives the parallel loop.
                let view = |k: usize| unsafe {
                    std::slice::from_raw_parts_mut(ptr.0.add(k * nxy + c0), c1 - c0)
                };
                filter_slices(view, nz);
            });
        }
    })?;
    let mut values = sample_buffer(grid.len())?;
    values.extend(c.iter().map(|&v| v as f32));
    Grid::new(grid.dims(), grid.origin(), grid.spacing(), values)
}

struct SharedMut(*mut f64);
// SAFETY: used only to hand disjoint column ranges to parallel tasks.
unsafe impl Sync for SharedMut {}

/// Filters `width` interleaved lines of `len` elements in `data`: element k of
/// line l is `data[l + k·stride]` (stride ≥ width).
fn filter_strided(data: &mut [f64], width: usize, stride: usize, len: usize) {
    if width == 1 {
        let mut line: Vec<f64> = (0..len).map(|k| data[k * stride]).collect();
        filter_line(&mut line);
        for (k, v) in line.into_iter().enumerate() {
            data[k * stride] = v;
        }
        return;
    }
    let ptr = data.as_mut_ptr();
    // SAFETY: slice k covers data[k·stride .. k·stride + width], inside `data`
    // (stride ≥ width), and distinct k never overlap; `filter_slices` holds at
    // most two of them at a time, for distinct k.
    let view = |k: usize| unsafe { std::slice::from_raw_parts_mut(ptr.add(k * stride), width) };
    filter_slices(view, len);
}

/// The recursive filter applied to many lines in lockstep: `slice(k)` gives
/// element k of every line, contiguous across lines.
fn filter_slices<'a>(slice: impl Fn(usize) -> &'a mut [f64], len: usize) {
    let z = POLE;
    let width = slice(0).len();
    // Causal initialisation c⁺[0] = Σ z^k s[k] over the mirror-extended signal.
    let mut init = vec![0.0; width];
    if len > HORIZON {
        let mut zk = 1.0;
        for k in 0..HORIZON {
            for (acc, &s) in init.iter_mut().zip(slice(k).iter()) {
                *acc += zk * s;
            }
            zk *= z;
        }
    } else {
        // Exact sum over one mirrored period of length 2(len − 1).
        let zn = z.powi(len as i32 - 1);
        let z2n = zn * zn;
        let mut zk = z;
        let mut zr = z2n / z;
        let first = slice(0);
        let last = slice(len - 1);
        for ((acc, &s0), &sl) in init.iter_mut().zip(first.iter()).zip(last.iter()) {
            *acc = s0 + zn * sl;
        }
        for k in 1..len - 1 {
            for (acc, &s) in init.iter_mut().zip(slice(k).iter()) {
                *acc += (zk + zr) * s;
            }
            zk *= z;
            zr /= z;
        }
        for acc in init.iter_mut() {
            *acc /= 1.0 - z2n;
        }
    }
    // Gain 6 = (1 − z)(1 − 1/z), then the causal pass.
    {
        let s0 = slice(0);
        for (s, &i) in s0.iter_mut().zip(&init) {
            *s = 6.0 * i;
        }
    }
    for k in 1..len {
        let prev = slice(k - 1);
        let cur = slice(k);
        for (c, &p) in cur.iter_mut().zip(prev.iter()) {
            *c = 6.0 * *c + z * p;
        }
    }
    // Anticausal initialisation and pass.
    {
        let last = slice(len - 1);
        let before = slice(len - 2);
        for (l, &b) in last.iter_mut().zip(before.iter()) {
            *l = (z / (z * z - 1.0)) * (*l + z * b);
        }
    }
    for k in (0..len - 1).rev() {
        let next = slice(k + 1);
        let cur = slice(k);
        for (c, &n) in cur.iter_mut().zip(next.iter()) {
            *c = z * (n - *c);
        }
    }
}

/// The filter on one contiguous line.
fn filter_line(line: &mut [f64]) {
    let len = line.len();
    let ptr = line.as_mut_ptr();
    // SAFETY: each view is the single element k of `line`; distinct k never alias.
    filter_slices(
        |k| unsafe { std::slice::from_raw_parts_mut(ptr.add(k), 1) },
        len,
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recon::Kernel;

    /// Evaluates Σ c[k] β³(x − k) on a line with mirrored coefficient indices.
    fn eval_line(c: &[f64], x: f64) -> f64 {
        let i = x.floor();
        let w = Kernel::B_SPLINE.weights(x - i);
        (0..4)
            .map(|o| w[o] * c[mirror_index(i as isize - 1 + o as isize, c.len())])
            .sum()
    }

    #[test]
    fn coefficients_interpolate_every_sample() {
        for len in [2, 3, 5, 17, 40, 100] {
            let s: Vec<f64> = (0..len)
                .map(|k| ((k * 7919) % 13) as f64 - 6.0 + 0.1 * k as f64)
                .collect();
            let mut c = s.clone();
            filter_line(&mut c);
            for (k, &v) in s.iter().enumerate() {
                let r = eval_line(&c, k as f64);
                assert!((r - v).abs() < 1e-12, "len {len} sample {k}: {r} vs {v}");
            }
        }
    }

    #[test]
    fn mirror_indices() {
        let m: Vec<usize> = (-3..8).map(|i| mirror_index(i, 4)).collect();
        assert_eq!(m, [3, 2, 1, 0, 1, 2, 3, 2, 1, 0, 1]);
        assert_eq!(mirror_index(-1, 2), 1);
    }

    #[test]
    fn grid_coefficients_interpolate_in_3d() {
        let g = crate::grid::marschner_lobb(9).unwrap();
        let c = bspline_coefficients(&g).unwrap();
        // Reconstruct sample (i,j,k) = Σ c β(0)… with weights (1,4,1)/6 per axis.
        let w = [1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0];
        for (i, j, k) in [(0, 0, 0), (4, 5, 6), (8, 8, 8), (1, 7, 3)] {
            let mut r = 0.0;
            for (dk, wk) in w.iter().enumerate() {
                for (dj, wj) in w.iter().enumerate() {
                    for (di, wi) in w.iter().enumerate() {
                        let m = |v: usize, d: usize| mirror_index(v as isize + d as isize - 1, 9);
                        r += wi * wj * wk * c.value(m(i, di), m(j, dj), m(k, dk)) as f64;
                    }
                }
            }
            assert!(
                (r - g.value(i, j, k) as f64).abs() < 2e-6,
                "({i},{j},{k}): {r} vs {}",
                g.value(i, j, k)
            );
        }
    }
}
