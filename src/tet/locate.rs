//! Point location: a stochastic visibility walk with exact orientation
//! tests, started from a hint or from a seed taken from a uniform grid of
//! tet bounding boxes. The same grid is the fallback when a walk leaves the
//! mesh through a boundary face, so location is exact in non-convex meshes
//! too: any tet containing p has its box in p's grid cell.

use std::sync::atomic::Ordering::Relaxed;

use rayon::prelude::*;

use super::link::as_atomic;

use super::mesh::{TetMesh, BOUNDARY, FACE_VERTICES};
use super::predicates::orient;

/// The result for a point outside every tet.
pub const OUTSIDE: u32 = u32::MAX;

/// Tets per location-grid cell, on average: with fewer cells each tet's box
/// meets fewer of them (less memory), with more the seeds are nearer.
const CELL_TETS: f64 = 6.0;

/// Uniform grid over the mesh's bounding box; cell c lists (ascending) the
/// tets whose bounding box meets it.
#[derive(Debug)]
pub(crate) struct Locator {
    lower: [f64; 3],
    upper: [f64; 3],
    inv_size: [f64; 3],
    dims: [usize; 3],
    start: Vec<u32>,
    tets: Vec<u32>,
    /// Per cell, where walks start: a tet whose centroid is in the cell.
    seeds: Vec<u32>,
    /// Walks longer than this (far beyond any walk in a valid mesh) give up
    /// and test the grid cell's tets.
    max_steps: usize,
}

impl Locator {
    /// About [`CELL_TETS`] tets per cell on average, cells as cubic as the box allows.
    pub(crate) fn new(mesh: &TetMesh) -> Self {
        let points = mesh.points();
        let mut lower = [f64::INFINITY; 3];
        let mut upper = [f64::NEG_INFINITY; 3];
        for t in mesh.tets() {
            for &v in t {
                let p = points[v as usize];
                for a in 0..3 {
                    lower[a] = lower[a].min(p[a]);
                    upper[a] = upper[a].max(p[a]);
                }
            }
        }
        // (A valid mesh has tets of positive volume, so every side is > 0.)
        let extent = [0, 1, 2].map(|a| (upper[a] - lower[a]).max(f64::from_bits(1)));
        let cells = (mesh.num_tets() as f64 / CELL_TETS).max(1.0);
        let dims = grid_dims(extent, cells);
        let inv_size = [0, 1, 2].map(|a| dims[a] as f64 / extent[a]);
        let mut locator = Locator {
            lower,
            upper,
            inv_size,
            dims,
            start: Vec::new(),
            tets: Vec::new(),
            seeds: Vec::new(),
            max_steps: 64 + 8 * (mesh.num_tets() as f64).cbrt() as usize,
        };
        locator.bin(mesh);
        locator
    }

    /// Cell coordinate of x along axis a, clamped to the grid.
    fn cell_coord(&self, x: f64, a: usize) -> usize {
        let c = ((x - self.lower[a]) * self.inv_size[a]).floor();
        (c.max(0.0) as usize).min(self.dims[a] - 1)
    }

    fn cell_range(&self, mesh: &TetMesh, t: usize) -> [[usize; 2]; 3] {
        let c = mesh.corners(t);
        [0, 1, 2].map(|a| {
            let lo = c.iter().map(|p| p[a]).fold(f64::INFINITY, f64::min);
            let hi = c.iter().map(|p| p[a]).fold(f64::NEG_INFINITY, f64::max);
            [self.cell_coord(lo, a), self.cell_coord(hi, a)]
        })
    }

    /// Bins tets by bounding box in two parallel passes (count, fill), then
    /// sorts each cell's list so the result is independent of scheduling.
    fn bin(&mut self, mesh: &TetMesh) {
        let [nx, ny, nz] = self.dims;
        let cells = nx * ny * nz;
        let each = |t: usize, f: &mut dyn FnMut(usize)| {
            let r = self.cell_range(mesh, t);
            for k in r[2][0]..=r[2][1] {
                for j in r[1][0]..=r[1][1] {
                    for i in r[0][0]..=r[0][1] {
                        f(i + nx * (j + ny * k));
                    }
                }
            }
        };
        let mut start = vec![0u32; cells + 1];
        {
            let count = as_atomic(&mut start[1..]);
            (0..mesh.num_tets())
                .into_par_iter()
                .with_min_len(4096)
                .for_each(|t| each(t, &mut |c| _ = count[c].fetch_add(1, Relaxed)));
        }
        for c in 1..start.len() {
            start[c] += start[c - 1];
        }
        let mut tets = vec![0u32; start[cells] as usize];
        {
            let mut cursor = start[..cells].to_vec();
            let cursor = as_atomic(&mut cursor);
            let slots = as_atomic(&mut tets);
            (0..mesh.num_tets())
                .into_par_iter()
                .with_min_len(4096)
                .for_each(|t| {
                    each(t, &mut |c| {
                        let s = cursor[c].fetch_add(1, Relaxed);
                        slots[s as usize].store(t as u32, Relaxed);
                    })
                });
        }
        let mut rest = tets.as_mut_slice();
        let mut lists = Vec::with_capacity(cells);
        for c in 0..cells {
            let (list, tail) = rest.split_at_mut((start[c + 1] - start[c]) as usize);
            lists.push(list);
            rest = tail;
        }
        lists
            .par_iter_mut()
            .with_min_len(1024)
            .for_each(|l| l.sort_unstable());
        self.start = start;
        self.tets = tets;
        // Seeds: per cell the lowest-numbered tet whose centroid lies in it
        // (a walk from there is about a cell long), else the cell's first
        // listed tet; none for a cell no tet's box meets.
        let mut seeds = vec![u32::MAX; cells];
        {
            let best = as_atomic(&mut seeds);
            (0..mesh.num_tets())
                .into_par_iter()
                .with_min_len(4096)
                .for_each(|t| {
                    let q = mesh.corners(t);
                    let centroid: [f64; 3] =
                        std::array::from_fn(|a| 0.25 * (q[0][a] + q[1][a] + q[2][a] + q[3][a]));
                    best[self.cell(centroid)].fetch_min(t as u32, Relaxed);
                });
        }
        seeds
            .par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(c, s)| {
                if *s == u32::MAX {
                    *s = self.list(c).first().copied().unwrap_or(u32::MAX);
                }
            });
        self.seeds = seeds;
    }

    fn list(&self, c: usize) -> &[u32] {
        &self.tets[self.start[c] as usize..self.start[c + 1] as usize]
    }

    /// Whether p is in the mesh's bounding box (false for NaN).
    fn in_box(&self, p: [f64; 3]) -> bool {
        (0..3).all(|a| p[a] >= self.lower[a] && p[a] <= self.upper[a])
    }

    /// The cell containing p, which must be in the box.
    fn cell(&self, p: [f64; 3]) -> usize {
        let [i, j, k] = [0, 1, 2].map(|a| self.cell_coord(p[a], a));
        i + self.dims[0] * (j + self.dims[1] * k)
    }

    /// Edge length of a cell along its longest side (world units).
    fn cell_size(&self) -> f64 {
        (0..3).map(|a| 1.0 / self.inv_size[a]).fold(0.0, f64::max)
    }
}

/// Cells per axis for about `cells` cells as cubic as a box with sides
/// `extent` allows: cell side h = (∏ extent / cells)^(1/3), formed in
/// logarithms so that no product of sides can overflow or underflow (a mesh
/// 1e-110 across has a volume that is 0 in doubles). A side shorter than h
/// gets one cell and h is re-solved over the other sides, so the total stays
/// within a small factor of `cells` (each rounded count is at most 1.5 times
/// its share) whatever the box's proportions; at most 2¹⁰ cells per axis.
fn grid_dims(extent: [f64; 3], cells: f64) -> [usize; 3] {
    let mut free = [true; 3];
    let mut log_h = 0.0;
    loop {
        let n = free.iter().filter(|&&f| f).count();
        if n == 0 {
            break;
        }
        let log_sides: f64 = (0..3).filter(|&a| free[a]).map(|a| extent[a].ln()).sum();
        log_h = (log_sides - cells.ln()) / n as f64;
        let short: Vec<usize> = (0..3)
            .filter(|&a| free[a] && extent[a].ln() < log_h)
            .collect();
        if short.is_empty() {
            break;
        }
        for a in short {
            free[a] = false;
        }
    }
    [0, 1, 2].map(|a| {
        if free[a] {
            ((extent[a].ln() - log_h).exp().round() as usize).clamp(1, 1 << 10)
        } else {
            1
        }
    })
}

/// Whether the closed tet t contains p (exact).
fn contains(mesh: &TetMesh, t: usize, p: [f64; 3]) -> bool {
    (0..4).all(|f| {
        let [a, b, c] = mesh.half_face(4 * t + f).map(|v| mesh.points()[v as usize]);
        orient(a, b, c, p) <= 0.0
    })
}

/// A small deterministic generator for the walk's face order.
fn seed(p: [f64; 3]) -> u64 {
    let h = p[0].to_bits() ^ p[1].to_bits().rotate_left(21) ^ p[2].to_bits().rotate_left(42);
    h.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1
}

enum Walk {
    Found(usize),
    /// Left the mesh through a boundary face or ran too long.
    Lost,
}

fn walk(mesh: &TetMesh, start: usize, p: [f64; 3], max_steps: usize) -> Walk {
    let points = mesh.points();
    let tets = mesh.tets();
    let opposite = mesh.opposite();
    let mut rng = seed(p);
    let mut t = start;
    let mut came = BOUNDARY;
    'step: for _ in 0..max_steps {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        let first = (rng >> 32) as usize;
        let q = tets[t].map(|v| points[v as usize]);
        for k in 0..4 {
            let f = (first + k) & 3;
            let h = (4 * t + f) as u32;
            if h == came {
                continue;
            }
            let [a, b, c] = FACE_VERTICES[f];
            if orient(q[a], q[b], q[c], p) > 0.0 {
                let n = opposite[h as usize];
                if n == BOUNDARY {
                    return Walk::Lost;
                }
                t = n as usize / 4;
                came = n;
                continue 'step;
            }
        }
        return Walk::Found(t);
    }
    Walk::Lost
}

impl TetMesh {
    /// The tet containing p (closed tets: a point on a shared face or edge
    /// gets one of the tets sharing it), or `None` outside the mesh. The walk
    /// starts at `hint` when given (any valid tet; a nearby one is fastest),
    /// else at a seed from the location grid. Non-finite p is outside.
    pub fn locate(&self, p: [f64; 3], hint: Option<usize>) -> Option<usize> {
        let loc = self.locator();
        if !loc.in_box(p) {
            return None;
        }
        let start = match hint.filter(|&h| h < self.num_tets()) {
            Some(h) => h,
            None => match loc.seeds[loc.cell(p)] {
                // No tet's box meets the cell: p is in no tet.
                u32::MAX => return None,
                seed => seed as usize,
            },
        };
        match walk(self, start, p, loc.max_steps) {
            Walk::Found(t) => Some(t),
            Walk::Lost => loc
                .list(loc.cell(p))
                .iter()
                .map(|&t| t as usize)
                .find(|&t| contains(self, t, p)),
        }
    }

    /// Locates many points (3 doubles each) in parallel, writing each
    /// point's tet or [`OUTSIDE`] to `out`. Within fixed blocks of points
    /// the walk starts from the previous point's tet when that point is
    /// within two grid cells, so coherent queries (along rays, slices) walk
    /// a step or two; the blocks do not depend on the thread count.
    pub fn locate_batch(&self, points: &[[f64; 3]], out: &mut [u32]) -> crate::Result<()> {
        self.locate_batch_with_progress(points, out, None)
    }

    /// [`TetMesh::locate_batch`], reporting the fraction of points located
    /// to `progress` (see [`crate::progress`]); when it asks to cancel, the
    /// work stops and the call fails with `Cancelled`, leaving `out` partly
    /// written (callers that promise untouched output locate into a copy).
    pub fn locate_batch_with_progress(
        &self,
        points: &[[f64; 3]],
        out: &mut [u32],
        progress: Option<crate::progress::Callback<'_>>,
    ) -> crate::Result<()> {
        if points.len() != out.len() {
            return Err(crate::Error::invalid(format!(
                "{} points but room for {} results",
                points.len(),
                out.len()
            )));
        }
        let loc = self.locator();
        let near = 2.0 * loc.cell_size();
        let progress =
            crate::progress::Progress::new(points.len().div_ceil(BATCH_BLOCK) as u64, progress);
        crate::parallel::install(|| {
            points
                .par_chunks(BATCH_BLOCK)
                .zip(out.par_chunks_mut(BATCH_BLOCK))
                .try_for_each(|(ps, os)| {
                    progress.check()?;
                    let mut prev: Option<([f64; 3], usize)> = None;
                    for (p, o) in ps.iter().zip(os) {
                        let hint = prev
                            .filter(|(q, _)| (0..3).all(|a| (p[a] - q[a]).abs() <= near))
                            .map(|(_, t)| t);
                        let found = self.locate(*p, hint);
                        *o = found.map_or(OUTSIDE, |t| t as u32);
                        if let Some(t) = found {
                            prev = Some((*p, t));
                        }
                    }
                    progress.advance(1)
                })
        })?
    }
}

/// Points per block of [`TetMesh::locate_batch`] (walks within a block
/// start from the previous point's tet) and per unit of its progress.
const BATCH_BLOCK: usize = 256;

#[cfg(test)]
mod tests {
    use super::*;

    /// The cell count stays within 1.5³ of the target for any proportions
    /// and scale (the 1e-110 mesh once got 2³⁰ cells: 4 GiB).
    #[test]
    fn grid_dims_are_bounded_at_any_scale_and_shape() {
        for cells in [1.0, 3.0, 1e3, 1e6] {
            for scale in [f64::from_bits(1), 1e-310, 1e-110, 1.0, 1e110, 1e300] {
                for shape in [
                    [1.0, 1.0, 1.0],
                    [1.0, 1e-3, 1e-9],
                    [1.0, 1.0, 1e-200],
                    [7.0, 1e-5, 3.0],
                ] {
                    let extent = shape.map(|s| (s * scale).max(f64::from_bits(1)));
                    let dims = grid_dims(extent, cells);
                    let total = (dims[0] * dims[1] * dims[2]) as f64;
                    assert!(
                        total >= 1.0 && total <= 3.375 * cells.max(1.0),
                        "{extent:?}, {cells} cells: {dims:?}"
                    );
                }
            }
        }
        // A cube gets cubic cells.
        assert_eq!(grid_dims([1e-110; 3], 1000.0), [10, 10, 10]);
        assert_eq!(grid_dims([2e300, 1e300, 1e300], 2000.0), [20, 10, 10]);
    }
}
