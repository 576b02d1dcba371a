//! The permutohedral-lattice bilateral filter (Adams, Baek & Davis,
//! "Fast High-Dimensional Filtering Using the Permutohedral Lattice", 2010)
//! in the 4D space p = (i/σ_x, j/σ_y, k/σ_z, (v − v_min)/σ_r):
//!
//! 1. splat: each sample's p is embedded in the hyperplane Σx = 0 of 5D space
//!    (scaled so the blur below approximates a unit Gaussian), its enclosing
//!    simplex found (closest remainder-0 point plus the rank differential),
//!    and (v, 1) is added to the simplex's 5 vertices with its barycentric
//!    weights;
//! 2. blur: a 1-2-1 filter along each of the 5 lattice directions (missing
//!    neighbours count as 0);
//! 3. slice: each sample reads its vertices back with the same weights and is
//!    normalised by the homogeneous weight.
//!
//! The splat runs in parallel over fixed chunks of samples (independent of the
//! thread count), each into its own hash table in sample order; the chunks'
//! tables are then merged into the global one in chunk order, so indices and
//! sums, hence the output, are bit-identical for any thread count. Blur and
//! slice are parallel maps. Memory: the input and output plus about 100 bytes
//! per lattice point (at most 5 per sample) and the chunk tables of one batch.

use rayon::prelude::*;

use crate::grid::{sample_buffer, Grid};
use crate::progress::Progress;
use crate::{parallel, Error, ErrorKind, Result};

/// Dimension of the filtered space; the lattice lives in D + 1 coordinates.
const D: usize = 4;
const D1: usize = D + 1;

/// The first D lattice coordinates of a point (the last is minus their sum).
type Key = [i32; D];

/// A sample's simplex: its D + 1 vertices and barycentric weights.
#[derive(Clone, Copy, Default)]
struct Simplex {
    keys: [Key; D1],
    weights: [f32; D1],
}

/// Samples per splat chunk: a chunk's own table stays in cache.
const CHUNK: usize = 1 << 16;
/// Chunks splatted in parallel before they are merged (bounds their memory).
const BATCH: usize = 64;

/// Progress units of [`filter`]: one per splat chunk, blur direction and slice z-slice.
pub(super) fn progress_units(grid: &Grid) -> u64 {
    (grid.len().div_ceil(CHUNK) + D1 + grid.dims()[2]) as u64
}

/// Lattice points with their accumulated (Σw·v, Σw).
struct Lattice {
    table: HashTable,
    acc: Vec<[f32; 2]>,
}

impl Lattice {
    fn new() -> Self {
        Lattice {
            table: HashTable::new(),
            acc: Vec::new(),
        }
    }

    fn add(&mut self, key: &Key, value: [f32; 2]) -> Result<()> {
        let at = self.table.insert(key)? as usize;
        if at == self.acc.len() {
            try_reserve(&mut self.acc, 1)?;
            self.acc.push([0.0; 2]);
        }
        self.acc[at][0] += value[0];
        self.acc[at][1] += value[1];
        Ok(())
    }
}

/// Filters with spatial σ `sigma` (voxels) and range σ `sigma_range`.
pub(super) fn filter(
    grid: &Grid,
    sigma: [f64; 3],
    sigma_range: f64,
    progress: &Progress,
) -> Result<Vec<f32>> {
    let [nx, ny, nz] = grid.dims();
    let values = grid.values();
    let [lo, hi] = grid.range();
    let inv = [
        1.0 / sigma[0],
        1.0 / sigma[1],
        1.0 / sigma[2],
        1.0 / sigma_range,
    ];
    let ext = [
        (nx - 1) as f64,
        (ny - 1) as f64,
        (nz - 1) as f64,
        hi as f64 - lo as f64,
    ];
    // Lattice coordinates are about 4·p; keep them far inside i32.
    if (0..D).any(|a| ext[a] * inv[a] > 1e8) {
        return Err(Error::invalid(format!(
            "bilateral lattice: sigma too small for the volume's extent (sigma {sigma:?} voxels, \
             sigma_range {sigma_range}, value range {}); at most 1e8 sigma per axis",
            ext[3]
        )));
    }
    let scale: [f64; D] = std::array::from_fn(|a| {
        // Adams et al.: inverse std. dev. √(2/3)·(d+1), per-axis 1/√((i+1)(i+2)).
        inv[a] * (2.0f64 / 3.0).sqrt() * D1 as f64 / (((a + 1) * (a + 2)) as f64).sqrt()
    });
    let simplex_of = |idx: usize| {
        let (i, j, k) = (idx % nx, (idx / nx) % ny, idx / (nx * ny));
        let p = [i as f64, j as f64, k as f64, values[idx] as f64 - lo as f64];
        simplex(&p, &scale)
    };

    // Splat: chunks in parallel into their own lattices, merged in order.
    let slice_len = nx * ny;
    let chunks = values.len().div_ceil(CHUNK);
    let mut lattice = Lattice::new();
    for first in (0..chunks).step_by(BATCH) {
        let locals: Vec<Result<Lattice>> = parallel::install(|| {
            (first..(first + BATCH).min(chunks))
                .into_par_iter()
                .map(|c| {
                    let mut local = Lattice::new();
                    let end = ((c + 1) * CHUNK).min(values.len());
                    for (idx, &v) in values.iter().enumerate().take(end).skip(c * CHUNK) {
                        let s = simplex_of(idx);
                        for (key, &w) in s.keys.iter().zip(&s.weights) {
                            local.add(key, [w * v, w])?;
                        }
                    }
                    progress.advance(1)?;
                    Ok(local)
                })
                .collect()
        })?;
        for local in locals {
            let local = local?;
            for (key, &a) in local.table.keys.iter().zip(&local.acc) {
                lattice.add(key, a)?;
            }
        }
    }
    let Lattice { table, mut acc } = lattice;

    // Blur along each lattice direction, ping-ponging two buffers.
    let mut next: Vec<[f32; 2]> = Vec::new();
    try_reserve(&mut next, acc.len())?;
    next.resize(acc.len(), [0.0; 2]);
    for dir in 0..D1 {
        let (old, table) = (&acc, &table);
        parallel::install(|| {
            next.par_iter_mut().enumerate().for_each(|(n, out)| {
                let key = &table.keys[n];
                let (mut up, mut down) = (*key, *key);
                for c in 0..D {
                    up[c] += 1;
                    down[c] -= 1;
                }
                if dir < D {
                    up[dir] = key[dir] - D as i32;
                    down[dir] = key[dir] + D as i32;
                }
                let get = |k: &Key| table.find(k).map_or([0.0; 2], |i| old[i as usize]);
                let (a, b, c) = (get(&up), old[n], get(&down));
                *out = [
                    0.25 * a[0] + 0.5 * b[0] + 0.25 * c[0],
                    0.25 * a[1] + 0.5 * b[1] + 0.25 * c[1],
                ];
            })
        })?;
        std::mem::swap(&mut acc, &mut next);
        progress.advance(1)?;
    }
    drop(next);

    // Slice: re-embed each sample and read its vertices back.
    let mut out = sample_buffer(values.len())?;
    out.resize(values.len(), 0.0);
    let (acc, table) = (&acc, &table);
    parallel::install(|| {
        out.par_chunks_mut(slice_len)
            .enumerate()
            .try_for_each(|(k, slab)| {
                // Neighbouring samples mostly share vertices: reuse their indices.
                let mut prev: [(Key, u32); D1] = [([i32::MIN; D], 0); D1];
                for (n, o) in slab.iter_mut().enumerate() {
                    let idx = k * slice_len + n;
                    let s = simplex_of(idx);
                    let (mut v, mut w) = (0.0f64, 0.0f64);
                    let mut found = prev;
                    for (r, (key, &sw)) in s.keys.iter().zip(&s.weights).enumerate() {
                        let at = match prev.iter().find(|(pk, _)| pk == key) {
                            Some(&(_, at)) => at,
                            None => table.find(key).ok_or_else(|| {
                                Error::new(ErrorKind::Internal, "bilateral lattice: vertex lost")
                            })?,
                        };
                        found[r] = (*key, at);
                        let [av, aw] = acc[at as usize];
                        v += sw as f64 * av as f64;
                        w += sw as f64 * aw as f64;
                    }
                    prev = found;
                    *o = if w > 0.0 { (v / w) as f32 } else { values[idx] };
                }
                progress.advance(1)
            })
    })??;
    Ok(out)
}

/// Position `p` scaled by `scale`, elevated onto the hyperplane Σx = 0 of
/// D + 1 dimensions (Adams et al., §3).
#[inline]
fn elevate(p: &[f64; D], scale: &[f64; D]) -> [f64; D1] {
    let mut el = [0.0; D1];
    let mut sum = 0.0;
    for i in (1..=D).rev() {
        let cf = p[i - 1] * scale[i - 1];
        el[i] = sum - i as f64 * cf;
        sum += cf;
    }
    el[0] = sum;
    el
}

/// The enclosing simplex of position `p` scaled by `scale` (Adams et al., §3).
fn simplex(p: &[f64; D], scale: &[f64; D]) -> Simplex {
    let d1 = D1 as f64;
    let el = elevate(p, scale);
    // The closest remainder-0 point and the coordinate sum of that guess.
    let d1i = D1 as i64;
    let mut greedy = [0i64; D1];
    let mut total = 0i64;
    for i in 0..D1 {
        // floor by truncation (f64::floor is a libm call on baseline x86-64).
        let v = el[i] / d1;
        let t = v as i64;
        let down = (if t as f64 > v { t - 1 } else { t }) * d1i;
        let (up, downf) = ((down + d1i) as f64, down as f64);
        greedy[i] = if up - el[i] < el[i] - downf {
            down + d1i
        } else {
            down
        };
        total += greedy[i];
    }
    let total = total / D1 as i64;
    // Rank of each coordinate's differential, then fix the guess onto the plane.
    let mut rank = [0i64; D1];
    for i in 0..D {
        for j in i + 1..D1 {
            if el[i] - (greedy[i] as f64) < el[j] - (greedy[j] as f64) {
                rank[i] += 1;
            } else {
                rank[j] += 1;
            }
        }
    }
    for i in 0..D1 {
        if total > 0 {
            if rank[i] >= d1i - total {
                greedy[i] -= d1i;
                rank[i] += total - d1i;
            } else {
                rank[i] += total;
            }
        } else if total < 0 {
            if rank[i] < -total {
                greedy[i] += d1i;
                rank[i] += d1i + total;
            } else {
                rank[i] += total;
            }
        }
    }
    // Barycentric coordinates.
    let mut bary = [0.0; D1 + 1];
    for i in 0..D1 {
        let t = (el[i] - greedy[i] as f64) / d1;
        bary[D - rank[i] as usize] += t;
        bary[D1 - rank[i] as usize] -= t;
    }
    bary[0] += 1.0 + bary[D1];
    let mut s = Simplex::default();
    for (r, (key, w)) in s.keys.iter_mut().zip(&mut s.weights).enumerate() {
        for i in 0..D {
            // The canonical simplex: vertex r has coordinate r where rank ≤ D − r, r − (D+1) elsewhere.
            let c = if rank[i] as usize <= D - r {
                r as i64
            } else {
                r as i64 - d1i
            };
            key[i] = (greedy[i] + c) as i32;
        }
        *w = bary[r] as f32;
    }
    s
}

fn try_reserve<T>(v: &mut Vec<T>, extra: usize) -> Result<()> {
    v.try_reserve(extra).map_err(|_| {
        Error::out_of_memory(format!(
            "bilateral lattice: cannot allocate {} more elements",
            extra
        ))
    })
}

/// Open-addressing hash table of lattice points; indices follow insertion order.
struct HashTable {
    keys: Vec<Key>,
    /// Keys with their index (`EMPTY`: free), so a probe touches one cache
    /// line. Capacity a power of two, load ≤ ½.
    slots: Vec<(Key, u32)>,
}

const EMPTY: u32 = u32::MAX;

fn hash(k: &Key) -> u64 {
    let a = (k[0] as u32 as u64) | ((k[1] as u32 as u64) << 32);
    let b = (k[2] as u32 as u64) | ((k[3] as u32 as u64) << 32);
    let mut h = a.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ b.wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    h ^= h >> 29;
    h = h.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    h ^ (h >> 32)
}

impl HashTable {
    fn new() -> Self {
        HashTable {
            keys: Vec::new(),
            slots: vec![([0; D], EMPTY); 1 << 10],
        }
    }

    /// The slot holding `k`, or the free slot where it would go.
    fn probe(&self, k: &Key) -> usize {
        let mask = self.slots.len() - 1;
        let mut s = hash(k) as usize & mask;
        while self.slots[s].1 != EMPTY && self.slots[s].0 != *k {
            s = (s + 1) & mask;
        }
        s
    }

    fn find(&self, k: &Key) -> Option<u32> {
        let (_, i) = self.slots[self.probe(k)];
        (i != EMPTY).then_some(i)
    }

    /// The index of `k`, inserting it (as the next index) when absent.
    fn insert(&mut self, k: &Key) -> Result<u32> {
        let s = self.probe(k);
        if self.slots[s].1 != EMPTY {
            return Ok(self.slots[s].1);
        }
        let n = self.keys.len();
        if n >= (EMPTY - 1) as usize {
            return Err(Error::out_of_memory(
                "bilateral lattice: more than 2^32 lattice points",
            ));
        }
        try_reserve(&mut self.keys, 1)?;
        self.keys.push(*k);
        self.slots[s] = (*k, n as u32);
        if 2 * self.keys.len() > self.slots.len() {
            self.grow()?;
        }
        Ok(n as u32)
    }

    fn grow(&mut self) -> Result<()> {
        let cap = self.slots.len() * 2;
        let mut slots = Vec::new();
        try_reserve(&mut slots, cap)?;
        slots.resize(cap, ([0; D], EMPTY));
        self.slots = slots;
        for n in 0..self.keys.len() {
            let s = self.probe(&self.keys[n]);
            self.slots[s] = (self.keys[n], n as u32);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simplex_weights_are_barycentric() {
        let scale = [1.3, 0.7, 2.1, 0.4];
        for p in [[0.0; 4], [0.3, -1.7, 2.2, 5.5], [10.1, 3.3, -4.4, 0.01]] {
            let s = simplex(&p, &scale);
            let sum: f32 = s.weights.iter().sum();
            assert!((sum - 1.0).abs() < 1e-6, "{sum}");
            assert!(s.weights.iter().all(|&w| w >= -1e-7));
            // The weighted vertices reproduce the elevated point (first D coordinates).
            for (c, e) in elevate(&p, &scale).iter().take(D).enumerate() {
                let x: f64 = (0..D1)
                    .map(|r| s.weights[r] as f64 * s.keys[r][c] as f64)
                    .sum();
                assert!((x - e).abs() < 1e-5 * (1.0 + e.abs()), "{x} vs {e}");
            }
        }
    }

    #[test]
    fn hash_table_assigns_indices_in_order() {
        let mut t = HashTable::new();
        for n in 0..10_000 {
            assert_eq!(t.insert(&[n, -n, 2 * n, 7]).unwrap(), n as u32);
        }
        assert_eq!(t.insert(&[5, -5, 10, 7]).unwrap(), 5);
        assert_eq!(t.find(&[9999, -9999, 19998, 7]), Some(9999));
        assert_eq!(t.find(&[1, 1, 1, 1]), None);
    }
}
