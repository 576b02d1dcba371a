//! The cell index used for point location: every cell's bounding box, and a
//! uniform lattice of bins over the grid's bounding box in which each bin
//! lists the cells whose boxes overlap it, in increasing cell order.

use rayon::prelude::*;

use super::hex::INSIDE;
use super::{cell_ijk, corner_ids, CurvilinearGrid};
use crate::memory::try_vec;
use crate::vec3::{empty_box, union, Vec3};
use crate::Result;

/// Bins per cell (by volume): with 1, a bin lists about 7 cells and random
/// queries on a warped 64³ grid test 7 boxes each; 0.25 to 1 measured within
/// 10% of each other, 2 and 4 slower (more memory, more cache misses).
const BINS_PER_CELL: f64 = 1.0;
/// Most bins along one axis.
const MAX_BINS_PER_AXIS: usize = 1024;
/// Cells per parallel task when filling the bins.
const CHUNK: usize = 4096;

#[derive(Clone)]
pub(super) struct CellIndex {
    /// Per cell: its corners' bounding box, widened by the parametric
    /// tolerance so that every point accepted in the cell lies in it.
    boxes: Vec<[Vec3; 2]>,
    /// The vertices' bounding box.
    bounds: [Vec3; 2],
    /// The box the bins tile: the union of the widened cell boxes.
    lattice: [Vec3; 2],
    inv_size: Vec3,
    dims: [usize; 3],
    /// Bin b lists `cells[offsets[b]..offsets[b + 1]]`.
    offsets: Vec<usize>,
    cells: Vec<u32>,
}

impl CellIndex {
    pub(super) fn build(dims: [usize; 3], points: &[Vec3]) -> Result<CellIndex> {
        let n = dims.iter().map(|d| d - 1).product();
        let mut boxes = try_vec::<[Vec3; 2]>(n, "cell bounding boxes")?;
        boxes.par_iter_mut().enumerate().for_each(|(c, b)| {
            *b = cell_box(&corner_ids(dims, cell_ijk(dims, c)).map(|v| points[v]));
        });
        let bounds = points
            .par_iter()
            .fold(empty_box, |b, p| union(b, [*p, *p]))
            .reduce(empty_box, union);
        let wide = boxes.par_iter().copied().reduce(empty_box, union);
        let extent: Vec3 = std::array::from_fn(|a| wide[1][a] - wide[0][a]);
        let bin = (extent.iter().product::<f64>() / (n as f64 * BINS_PER_CELL)).cbrt();
        let bin_dims = extent.map(|e| ((e / bin).ceil() as usize).clamp(1, MAX_BINS_PER_AXIS));
        let mut index = CellIndex {
            boxes,
            bounds,
            lattice: wide,
            inv_size: std::array::from_fn(|a| bin_dims[a] as f64 / extent[a]),
            dims: bin_dims,
            offsets: Vec::new(),
            cells: Vec::new(),
        };
        index.fill()?;
        Ok(index)
    }

    /// Lists every cell in the bins its box overlaps: (bin, cell) keys are
    /// written per chunk of cells in parallel, then sorted (they are unique,
    /// so the order does not depend on the thread count).
    fn fill(&mut self) -> Result<()> {
        let counts: Vec<usize> = self
            .boxes
            .par_chunks(CHUNK)
            .map(|chunk| chunk.iter().map(|b| self.bin_range(b).len()).sum())
            .collect();
        let total = counts.iter().sum();
        let mut keys = try_vec::<u64>(total, "curvilinear grid bins")?;
        let mut slices = Vec::with_capacity(counts.len());
        let mut rest = keys.as_mut_slice();
        for &c in &counts {
            let (head, tail) = rest.split_at_mut(c);
            slices.push(head);
            rest = tail;
        }
        slices.into_par_iter().enumerate().for_each(|(chunk, out)| {
            let first = chunk * CHUNK;
            let boxes = &self.boxes[first..(first + CHUNK).min(self.boxes.len())];
            let mut k = 0;
            for (c, b) in boxes.iter().enumerate() {
                for bin in self.bin_range(b).iter() {
                    out[k] = (bin as u64) << 32 | (first + c) as u64;
                    k += 1;
                }
            }
        });
        keys.par_sort_unstable();
        let bins = self.dims.iter().product::<usize>();
        let mut offsets = try_vec::<usize>(bins + 1, "curvilinear grid bin offsets")?;
        offsets
            .par_iter_mut()
            .enumerate()
            .for_each(|(b, o)| *o = keys.partition_point(|&k| ((k >> 32) as usize) < b));
        let mut cells = try_vec::<u32>(total, "curvilinear grid bins")?;
        cells
            .par_iter_mut()
            .zip(keys.par_iter())
            .for_each(|(c, &k)| *c = k as u32);
        self.offsets = offsets;
        self.cells = cells;
        Ok(())
    }

    /// Bin coordinate of `x` on axis `a`, clamped to the lattice.
    fn bin_coord(&self, x: f64, a: usize) -> usize {
        let t = (x - self.lattice[0][a]) * self.inv_size[a];
        // Truncation is the floor for t ≥ 0; the cast saturates below.
        (t.max(0.0) as usize).min(self.dims[a] - 1)
    }

    fn bin_range(&self, b: &[Vec3; 2]) -> BinRange {
        BinRange {
            lo: std::array::from_fn(|a| self.bin_coord(b[0][a], a)),
            hi: std::array::from_fn(|a| self.bin_coord(b[1][a], a)),
            dims: self.dims,
        }
    }

    /// The bin containing `p`; `None` outside the lattice.
    fn bin(&self, p: Vec3) -> Option<usize> {
        let [lo, hi] = self.lattice;
        if !(0..3).all(|a| p[a] >= lo[a] && p[a] <= hi[a]) {
            return None;
        }
        let [i, j, k] = std::array::from_fn(|a| self.bin_coord(p[a], a));
        Some(i + self.dims[0] * (j + self.dims[1] * k))
    }

    /// The cells whose widened boxes may contain `p`, in increasing order;
    /// empty when `p` is outside all of them.
    pub(super) fn candidates(&self, p: Vec3) -> &[u32] {
        match self.bin(p) {
            Some(b) => &self.cells[self.offsets[b]..self.offsets[b + 1]],
            None => &[],
        }
    }

    /// Hints the CPU to load one level of what locating `p` reads: stage 0
    /// the bin's offsets, 1 its list of cells, 2 those cells' boxes. Each
    /// stage reads the data the previous one fetched.
    pub(super) fn prefetch(&self, p: Vec3, stage: usize) {
        let Some(b) = self.bin(p) else { return };
        match stage {
            0 => prefetch(&self.offsets[b]),
            1 => self
                .cells
                .get(self.offsets[b])
                .into_iter()
                .for_each(prefetch),
            _ => self
                .candidates(p)
                .iter()
                .for_each(|&c| prefetch(&self.boxes[c as usize])),
        }
    }

    /// Whether `p` lies in cell `c`'s widened box.
    pub(super) fn box_contains(&self, c: usize, p: Vec3) -> bool {
        let [lo, hi] = &self.boxes[c];
        (0..3).all(|a| p[a] >= lo[a] && p[a] <= hi[a])
    }

    /// The largest extent of cell `c`'s box, world units.
    pub(super) fn size(&self, c: usize) -> f64 {
        let [lo, hi] = &self.boxes[c];
        (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max)
    }

    pub(super) fn bounds(&self) -> [Vec3; 2] {
        self.bounds
    }

    /// Cells listed per bin, on average.
    #[cfg(test)]
    pub(super) fn mean_list_length(&self) -> f64 {
        self.cells.len() as f64 / (self.offsets.len() - 1) as f64
    }
}

/// Hints the CPU to load the cache line holding `*x`.
pub(super) fn prefetch<T>(x: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        // SAFETY: _mm_prefetch only hints the cache; SSE is baseline on x86_64.
        unsafe { _mm_prefetch((x as *const T).cast::<i8>(), _MM_HINT_T0) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = x;
}

/// A box of bins, inclusive.
struct BinRange {
    lo: [usize; 3],
    hi: [usize; 3],
    dims: [usize; 3],
}

impl BinRange {
    fn len(&self) -> usize {
        (0..3).map(|a| self.hi[a] - self.lo[a] + 1).product()
    }
    /// Linear bin indices, x-fastest.
    fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        let [nx, ny, _] = self.dims;
        (self.lo[2]..=self.hi[2]).flat_map(move |k| {
            (self.lo[1]..=self.hi[1])
                .flat_map(move |j| (self.lo[0]..=self.hi[0]).map(move |i| i + nx * (j + ny * k)))
        })
    }
}

/// The bounding box of a cell's corners, widened by 8·INSIDE of its extent
/// (more than the trilinear map moves within the parametric tolerance: its
/// derivative along each axis is at most √3 times the extent).
fn cell_box(x: &[Vec3; 8]) -> [Vec3; 2] {
    let [lo, hi] = x.iter().fold(empty_box(), |b, p| union(b, [*p, *p]));
    let size = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
    let pad = 8.0 * INSIDE * size;
    [lo.map(|v| v - pad), hi.map(|v| v + pad)]
}

impl CurvilinearGrid {
    /// Cells listed per bin of the location index, on average (for tests of
    /// the bin sizing).
    #[cfg(test)]
    pub(super) fn mean_bin_list(&self) -> f64 {
        self.cells.mean_list_length()
    }
}
