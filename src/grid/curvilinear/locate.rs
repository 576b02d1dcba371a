//! Point location: candidate cells from the bins, rejected by their boxes or
//! accepted by inverting their trilinear maps (Newton from the centre first,
//! the subdivision search only when that finds no cell); and a walk from a
//! hint cell for coherent queries.

use super::bins::prefetch;
use super::hex::{in_cell, Hex};
use super::{corner_ids, CurvilinearGrid};
use crate::grid::CellLocation;
use crate::vec3::Vec3;

/// Cells a walk visits before it falls back to the bins.
const MAX_WALK: usize = 16;

impl CurvilinearGrid {
    /// Locates a world point: the cell containing it and its parametric
    /// position ξ ∈ [0, 1]³ there (`alpha`), such that the cell's trilinear
    /// map gives back the point to about 1e-12 of the cell's size. On a face
    /// shared by several cells, the one with the lowest linear index (among
    /// those where Newton's method from the centre converges, which is all of
    /// them but for strongly distorted cells). `None` outside the grid or for
    /// a non-finite point.
    pub fn locate(&self, p: [f64; 3]) -> Option<CellLocation> {
        if !p.iter().all(|c| c.is_finite()) {
            return None;
        }
        self.find(p).map(|(c, xi)| self.location(c, xi))
    }

    /// Like [`locate`](Self::locate), starting from the cell `hint` (e.g. the
    /// previous answer along a streamline): walks from cell to cell towards
    /// the point as the parametric position directs, and falls back to
    /// `locate` when the walk leaves the grid or does not arrive within 16
    /// cells. On a face shared by several cells the walk may return another
    /// of them than `locate` would. A hint outside the grid is clamped to it.
    pub fn locate_from(&self, hint: [usize; 3], p: [f64; 3]) -> Option<CellLocation> {
        if !p.iter().all(|c| c.is_finite()) {
            return None;
        }
        let last = self.cell_dims().map(|n| n - 1);
        let mut ijk: [usize; 3] = std::array::from_fn(|a| hint[a].min(last[a]));
        for _ in 0..MAX_WALK {
            let c = self.cell_index(ijk);
            let Some(xi) = Hex::new(&self.corners(c), p).newton(self.cells.size(c)) else {
                break;
            };
            if in_cell(xi) {
                return Some(self.location(c, xi));
            }
            let next: [usize; 3] = std::array::from_fn(|a| {
                if xi[a] < 0.0 {
                    ijk[a].saturating_sub(1)
                } else if xi[a] > 1.0 {
                    (ijk[a] + 1).min(last[a])
                } else {
                    ijk[a]
                }
            });
            if next == ijk {
                break;
            }
            ijk = next;
        }
        self.locate(p)
    }

    /// The linear index of the cell containing finite `p` and the clamped ξ.
    pub(super) fn find(&self, p: Vec3) -> Option<(usize, Vec3)> {
        let candidates = self.cells.candidates(p);
        let newton = |c: usize| Hex::new(&self.corners(c), p).newton(self.cells.size(c));
        let search = |c: usize| Hex::new(&self.corners(c), p).search(self.cells.size(c));
        let first = |solve: &dyn Fn(usize) -> Option<Vec3>| {
            candidates.iter().find_map(|&c| {
                let c = c as usize;
                if !self.cells.box_contains(c, p) {
                    return None;
                }
                let xi = solve(c).filter(|&xi| in_cell(xi))?;
                Some((c, xi.map(|t| t.clamp(0.0, 1.0))))
            })
        };
        first(&newton).or_else(|| first(&search))
    }

    /// Hints the CPU to load one level of what locating `p` reads: stages
    /// 0 to 2 walk down the cell index, stage 3 loads the corners of the
    /// candidate cells whose boxes contain `p`. A batch runs stage s a few
    /// points ahead of the point it locates, so the levels' memory latencies
    /// overlap with work instead of adding up.
    pub(super) fn prefetch(&self, p: Vec3, stage: usize) {
        if stage < 3 {
            return self.cells.prefetch(p, stage);
        }
        for &c in self.cells.candidates(p) {
            if self.cells.box_contains(c as usize, p) {
                let ids = corner_ids(self.dims, self.cell_ijk(c as usize));
                // Corners pair up along i in one or two cache lines.
                for n in [0, 2, 4, 6] {
                    prefetch(&self.points[ids[n]]);
                    prefetch(&self.points[ids[n + 1]]);
                }
            }
        }
    }

    fn location(&self, c: usize, xi: Vec3) -> CellLocation {
        CellLocation {
            cell: self.cell_ijk(c),
            alpha: xi.map(|t| t.clamp(0.0, 1.0)),
        }
    }

    /// Linear index of cell (i, j, k).
    pub(super) fn cell_index(&self, [i, j, k]: [usize; 3]) -> usize {
        let [cx, cy, _] = self.cell_dims();
        i + cx * (j + cy * k)
    }
}
