//! The scaffolding shared by batch samplers: output-length checks, the
//! finiteness pre-pass (so nothing is written on error), splitting the outputs
//! into per-task chunks, and the deterministic parallel sum of outside points.

use rayon::prelude::*;

use super::{check_batch_finite, Sample};
use crate::{parallel, Error, Result};

/// One task's share of a batch: its points and output slices.
pub struct BatchChunk<'a> {
    pub points: &'a [[f64; 3]],
    pub values: &'a mut [f32],
    pub gradients: Option<&'a mut [[f32; 3]]>,
    pub inside: Option<&'a mut [u8]>,
}

impl BatchChunk<'_> {
    /// Writes `s` as the outputs of point `k`; returns 1 if it lies outside,
    /// else 0.
    #[inline(always)]
    pub(crate) fn store(&mut self, k: usize, s: Sample) -> usize {
        self.values[k] = s.value;
        if let Some(g) = self.gradients.as_deref_mut() {
            g[k] = s.gradient;
        }
        if let Some(f) = self.inside.as_deref_mut() {
            f[k] = s.inside as u8;
        }
        !s.inside as usize
    }
}

/// Validates a batch and runs `run` on chunks of `chunk` points in parallel on
/// Tessera's pool; `run` returns the number of its points outside the domain.
/// Chunks are fixed by position, so the result does not depend on the thread
/// count. Nothing is written when validation fails.
pub fn run_batch(
    points: &[[f64; 3]],
    values: &mut [f32],
    gradients: Option<&mut [[f32; 3]]>,
    inside: Option<&mut [u8]>,
    chunk: usize,
    run: impl Fn(BatchChunk<'_>) -> usize + Sync,
) -> Result<usize> {
    let n = points.len();
    let lengths_ok = values.len() == n
        && gradients.as_ref().is_none_or(|g| g.len() == n)
        && inside.as_ref().is_none_or(|f| f.len() == n);
    if !lengths_ok {
        return Err(Error::invalid(format!(
            "sample_batch: {n} points but {} values, {:?} gradients, {:?} inside flags",
            values.len(),
            gradients.as_ref().map(|g| g.len()),
            inside.as_ref().map(|f| f.len())
        )));
    }
    check_batch_finite(points)?;
    parallel::install(|| {
        let chunks = n.div_ceil(chunk);
        let grads = split(gradients, chunk, chunks);
        let flags = split(inside, chunk, chunks);
        values
            .par_chunks_mut(chunk)
            .zip(points.par_chunks(chunk))
            .zip(grads)
            .zip(flags)
            .map(|(((values, points), gradients), inside)| {
                run(BatchChunk {
                    points,
                    values,
                    gradients,
                    inside,
                })
            })
            .sum()
    })
}

/// Splits an optional output into `chunks` per-task pieces.
fn split<T>(out: Option<&mut [T]>, chunk: usize, chunks: usize) -> Vec<Option<&mut [T]>> {
    match out {
        Some(o) => o.chunks_mut(chunk).map(Some).collect(),
        None => (0..chunks).map(|_| None).collect(),
    }
}
