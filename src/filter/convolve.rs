//! Separable convolution: one 1D kernel per axis, three passes (3·N·M work
//! instead of N·M³ for an M-tap kernel on N samples).
//!
//! Arithmetic: samples, weights and accumulators are f32, summed tap by tap in
//! a fixed order. f32 accumulation keeps twice the SIMD lanes of f64 and the
//! passes stay memory-bound; for kernels of non-negative weights summing to 1
//! each pass adds at most M·2⁻²⁴ of max |sample| of rounding error (4e-7 at
//! 13 taps), below the 1e-5 the VTK comparison asks for (VTK sums in double but
//! also stores every pass as float).
//!
//! Memory order: output z-slices are independent tasks on Tessera's pool. Each
//! task accumulates whole input slices into a slice buffer (z pass), whole rows
//! of that buffer into a second one (y pass), then filters its contiguous rows
//! (x pass): no pass strides through memory one sample at a time. Each output
//! sample's arithmetic is the same whatever the thread count, so results are
//! bit-identical.

use rayon::prelude::*;

use super::simd::axpy;
use super::Border;
use crate::grid::{sample_buffer, Grid};
use crate::progress::{Callback, Progress};
use crate::{parallel, Error, Result};

/// A centred 1D kernel of odd length 2r + 1: weight t applies to the sample at
/// offset t − r.
#[derive(Debug, Clone, PartialEq)]
pub struct Kernel1d {
    weights: Vec<f64>,
}

impl Kernel1d {
    /// A kernel from its weights; the length must be odd and every weight finite.
    pub fn new(weights: Vec<f64>) -> Result<Self> {
        if weights.len().is_multiple_of(2) {
            return Err(Error::invalid(format!(
                "a centred kernel needs an odd number of taps, got {}",
                weights.len()
            )));
        }
        if let Some(w) = weights.iter().find(|w| !w.is_finite()) {
            return Err(Error::invalid(format!(
                "kernel weights must be finite, got {w}"
            )));
        }
        Ok(Kernel1d { weights })
    }

    /// The kernel [1]: leaves an axis as it is.
    pub fn identity() -> Self {
        Kernel1d { weights: vec![1.0] }
    }

    /// The weights, offset −r first.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// r: the kernel reaches r samples to each side.
    pub fn radius(&self) -> usize {
        self.weights.len() / 2
    }

    fn is_identity(&self) -> bool {
        self.weights == [1.0]
    }
}

/// The taps of one output position along an axis: (source index, weight),
/// plus the summed weight of the taps that read the border constant.
struct Taps {
    taps: Vec<(usize, f32)>,
    constant_weight: f32,
}

/// The taps of every output position on an axis of `n` samples.
fn axis_taps(kernel: &Kernel1d, border: Border, n: usize) -> Vec<Taps> {
    let r = kernel.radius() as isize;
    let total: f64 = kernel.weights.iter().sum();
    (0..n as isize)
        .map(|i| {
            let mut taps = Vec::with_capacity(kernel.weights.len());
            let mut constant = 0.0;
            let mut inside = 0.0;
            for (t, &w) in kernel.weights.iter().enumerate() {
                match border.index(i + t as isize - r, n) {
                    Some(s) => {
                        taps.push((s, w));
                        inside += w;
                    }
                    None => constant += w,
                }
            }
            let scale = if border == Border::Renormalize {
                total / inside
            } else {
                1.0
            };
            Taps {
                taps: taps
                    .into_iter()
                    .map(|(s, w)| (s, (w * scale) as f32))
                    .collect(),
                constant_weight: constant as f32,
            }
        })
        .collect()
}

/// Checks one axis's kernel against its length and the border mode.
fn check_kernel(axis: usize, kernel: &Kernel1d, border: Border, n: usize) -> Result<()> {
    if n == 1 {
        return Ok(());
    }
    if kernel.radius() > n {
        return Err(Error::invalid(format!(
            "kernel on axis {axis} has {} taps, more than 2n + 1 = {} for its {n} samples",
            kernel.weights.len(),
            2 * n + 1
        )));
    }
    if border == Border::Renormalize {
        let sum: f64 = kernel.weights.iter().sum();
        if kernel.weights.iter().any(|&w| w < 0.0) || sum <= 0.0 {
            return Err(Error::invalid(format!(
                "renormalising border needs non-negative weights with a positive sum (axis {axis})"
            )));
        }
    }
    Ok(())
}

/// Convolves `grid` with `kernels[a]` along axis a (x, y, z). Axes with one
/// sample are left as they are (2D images). Each kernel may have at most
/// 2n + 1 taps for its axis of n samples. The result is a float grid of the
/// same geometry. `progress` sees one unit per output z-slice.
///
/// Errors: a kernel too long for its axis, negative weights with
/// [`Border::Renormalize`], a non-finite result (overflow), cancellation,
/// out of memory.
pub fn convolve_separable(
    grid: &Grid,
    kernels: &[Kernel1d; 3],
    border: Border,
    progress: Option<Callback<'_>>,
) -> Result<Grid> {
    let dims = grid.dims();
    for a in 0..3 {
        check_kernel(a, &kernels[a], border, dims[a])?;
    }
    let active: [bool; 3] = std::array::from_fn(|a| dims[a] > 1 && !kernels[a].is_identity());
    let taps: [Vec<Taps>; 3] = std::array::from_fn(|a| {
        if active[a] {
            axis_taps(&kernels[a], border, dims[a])
        } else {
            Vec::new()
        }
    });
    // The constant each pass sees beyond the border: the earlier passes have
    // already filtered the constant extension of the volume.
    let sum = |a: usize| -> f32 {
        if active[a] {
            kernels[a].weights.iter().sum::<f64>() as f32
        } else {
            1.0
        }
    };
    let c = border.constant();
    let constants = [c * sum(2) * sum(1), c * sum(2), c];
    let [nx, ny, nz] = dims;
    let nxy = nx * ny;
    let mut values = sample_buffer(grid.len())?;
    // Zeroed in parallel: the page faults of a large output spread over the pool.
    parallel::install(|| values.par_extend(rayon::iter::repeat_n(0.0, grid.len())))?;
    let progress = Progress::new(nz as u64, progress);
    let input = grid.values();
    parallel::install(|| {
        values.par_chunks_mut(nxy).enumerate().try_for_each_init(
            || (vec![0.0f32; nxy], vec![0.0f32; nxy]),
            |(zbuf, ybuf), (k, out)| {
                progress.check()?;
                let zsrc: &[f32] = if active[2] {
                    z_pass(input, nxy, &taps[2][k], constants[2], zbuf);
                    zbuf
                } else {
                    &input[k * nxy..(k + 1) * nxy]
                };
                let ysrc: &[f32] = if active[1] {
                    y_pass(zsrc, nx, &taps[1], constants[1], ybuf);
                    ybuf
                } else {
                    zsrc
                };
                if active[0] {
                    for (src, dst) in ysrc.chunks_exact(nx).zip(out.chunks_exact_mut(nx)) {
                        x_pass(src, &kernels[0], &taps[0], constants[0], dst);
                    }
                } else {
                    out.copy_from_slice(ysrc);
                }
                progress.advance(1)
            },
        )
    })??;
    Grid::new(dims, grid.origin(), grid.spacing(), values)
}

/// Block of samples accumulated in registers/L1 by the z pass.
const BLOCK: usize = 512;

/// One output slice of the z pass: a weighted sum of whole input slices.
fn z_pass(input: &[f32], nxy: usize, taps: &Taps, constant: f32, out: &mut [f32]) {
    let c = constant * taps.constant_weight;
    for (b, acc) in out.chunks_mut(BLOCK).enumerate() {
        acc.fill(c);
        let start = b * BLOCK;
        for &(s, w) in &taps.taps {
            axpy(acc, &input[s * nxy + start..s * nxy + start + acc.len()], w);
        }
    }
}

/// The y pass over one slice: each output row a weighted sum of whole rows.
fn y_pass(slice: &[f32], nx: usize, taps: &[Taps], constant: f32, out: &mut [f32]) {
    for (row, t) in out.chunks_exact_mut(nx).zip(taps) {
        row.fill(constant * t.constant_weight);
        for &(s, w) in &t.taps {
            axpy(row, &slice[s * nx..(s + 1) * nx], w);
        }
    }
}

/// The x pass over one contiguous row: the interior accumulates shifted
/// copies of the row; the r samples at each end use the border taps.
fn x_pass(src: &[f32], kernel: &Kernel1d, taps: &[Taps], constant: f32, out: &mut [f32]) {
    let n = src.len();
    let r = kernel.radius();
    let border_sample = |i: usize| {
        let t = &taps[i];
        t.taps
            .iter()
            .fold(constant * t.constant_weight, |a, &(s, w)| a + w * src[s])
    };
    if n > 2 * r {
        let interior = &mut out[r..n - r];
        interior.fill(0.0);
        for (t, &w) in kernel.weights.iter().enumerate() {
            axpy(interior, &src[t..t + n - 2 * r], w as f32);
        }
        for i in (0..r).chain(n - r..n) {
            out[i] = border_sample(i);
        }
    } else {
        for (i, o) in out.iter_mut().enumerate() {
            *o = border_sample(i);
        }
    }
}
