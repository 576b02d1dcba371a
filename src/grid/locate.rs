//! Point location in a regular grid: on each axis the classic
//! `i = floor((x − x_min)/Δx)`, `α = (x − x_min)/Δx − i`, with the last cell
//! (α = 1) used at `x = x_max`.

use super::Grid;

/// Relative tolerance, in units of the axis length, under which a point just
/// outside a face (by floating-point rounding of `origin + (n−1)·spacing`) still
/// counts as on it.
const BOUNDARY_TOLERANCE: f64 = 4.0 * f64::EPSILON;

/// Location of one coordinate on one axis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisLocation {
    /// Cell index, `0 ≤ cell ≤ max(n − 2, 0)`.
    pub cell: usize,
    /// Fractional position in the cell, in [0, 1] (0 on an axis with one sample).
    pub alpha: f64,
    /// Whether the coordinate lies outside the axis' extent (and was clamped).
    pub clamped: bool,
}

/// Location of a point: the cell (its lowest-index corner) and the fractional
/// position in it per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellLocation {
    pub cell: [usize; 3],
    pub alpha: [f64; 3],
}

/// Locates coordinate `x` on an axis with `n` samples; outside coordinates are
/// clamped to the nearest end and flagged. `x` must not be NaN.
#[inline(always)]
pub fn locate_axis(x: f64, origin: f64, spacing: f64, n: usize) -> AxisLocation {
    let cells = (n - 1) as f64;
    let t = (x - origin) / spacing;
    let tol = BOUNDARY_TOLERANCE * cells.max(1.0);
    if n == 1 {
        return AxisLocation {
            cell: 0,
            alpha: 0.0,
            clamped: t.abs() > tol,
        };
    }
    if t < 0.0 {
        return AxisLocation {
            cell: 0,
            alpha: 0.0,
            clamped: t < -tol,
        };
    }
    if t >= cells {
        return AxisLocation {
            cell: n - 2,
            alpha: 1.0,
            clamped: t > cells + tol,
        };
    }
    // 0 ≤ t < n − 1 here, so truncation is the floor (and avoids a libm call).
    let cell = t as usize;
    AxisLocation {
        cell,
        alpha: t - cell as f64,
        clamped: false,
    }
}

impl Grid {
    /// Locates a world point; `None` when it lies outside the domain or has a
    /// non-finite coordinate.
    pub fn locate(&self, p: [f64; 3]) -> Option<CellLocation> {
        if p.iter().any(|c| !c.is_finite()) {
            return None;
        }
        let l: [AxisLocation; 3] = std::array::from_fn(|a| {
            locate_axis(p[a], self.origin[a], self.spacing[a], self.dims[a])
        });
        if l.iter().any(|a| a.clamped) {
            return None;
        }
        Some(CellLocation {
            cell: l.map(|a| a.cell),
            alpha: l.map(|a| a.alpha),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classic_formula_and_last_cell() {
        let l = locate_axis(2.75, 1.0, 0.5, 5);
        assert_eq!((l.cell, l.alpha, l.clamped), (3, 0.5, false));
        let l = locate_axis(3.0, 1.0, 0.5, 5);
        assert_eq!((l.cell, l.alpha, l.clamped), (3, 1.0, false));
        let l = locate_axis(1.0, 1.0, 0.5, 5);
        assert_eq!((l.cell, l.alpha, l.clamped), (0, 0.0, false));
        let l = locate_axis(3.1, 1.0, 0.5, 5);
        assert_eq!((l.cell, l.alpha, l.clamped), (3, 1.0, true));
        let l = locate_axis(0.9, 1.0, 0.5, 5);
        assert_eq!((l.cell, l.alpha, l.clamped), (0, 0.0, true));
    }

    #[test]
    fn far_end_computed_by_rounding_is_inside() {
        // -1 + 40·(2/40) rounds to 1 + ulp on some axes; it must stay inside.
        let sp = 2.0 / 40.0;
        let x = -1.0 + 40.0 * sp;
        let l = locate_axis(x, -1.0, sp, 41);
        assert!(!l.clamped);
        assert_eq!(l.cell, 39);
        assert!((l.alpha - 1.0).abs() < 1e-12);
    }

    #[test]
    fn single_sample_axis() {
        assert!(!locate_axis(2.0, 2.0, 1.0, 1).clamped);
        assert!(locate_axis(2.5, 2.0, 1.0, 1).clamped);
    }
}
