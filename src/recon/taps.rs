//! Per-axis taps of a kernel at a located coordinate: the sample indices
//! (with the border rule applied) and the weights of value, first and second
//! derivative filters.

use super::kernel::{KernelEval, Weights};
use super::prefilter::mirror_index;
use crate::grid::AxisLocation;

/// How tap indices beyond the grid's border are mapped back into it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Border {
    /// Repeat the edge sample (as VTK's clamp border mode).
    Clamp,
    /// Mirror about the edge sample (B-spline coefficients, see `prefilter`).
    Mirror,
}

/// Taps on one axis: element offsets `index[t]` (already multiplied by the
/// axis' stride) and weights for taps `first..=last`.
#[derive(Debug, Clone, Copy)]
pub struct AxisTaps {
    pub first: usize,
    pub last: usize,
    pub index: [usize; 4],
    pub w: Weights,
    pub d1: Weights,
    pub d2: Weights,
}

impl AxisTaps {
    /// Taps for location `l` on an axis of `n` samples with element stride
    /// `stride`. `ORDER` is the highest derivative needed (0, 1 or 2). An axis
    /// with one sample has the single tap 0 with weight 1 and zero derivatives.
    #[inline(always)]
    pub fn new<const ORDER: u32>(
        kernel: &KernelEval,
        l: &AxisLocation,
        n: usize,
        stride: usize,
        border: Border,
    ) -> Self {
        if n == 1 {
            return AxisTaps {
                first: 1,
                last: 1,
                index: [0; 4],
                w: [0.0, 1.0, 0.0, 0.0],
                d1: [0.0; 4],
                d2: [0.0; 4],
            };
        }
        let (first, last) = if kernel.is_cubic() { (0, 3) } else { (1, 2) };
        let base = l.cell as isize - 1;
        let interior = base >= 0 && l.cell + 2 < n;
        let index = std::array::from_fn(|t| {
            if interior {
                return (l.cell - 1 + t) * stride;
            }
            let i = base + t as isize;
            let i = if (0..n as isize).contains(&i) {
                i as usize
            } else {
                match border {
                    Border::Clamp => i.clamp(0, n as isize - 1) as usize,
                    Border::Mirror => mirror_index(i, n),
                }
            };
            i * stride
        });
        AxisTaps {
            first,
            last,
            index,
            w: kernel.weights(l.alpha, 0),
            d1: if ORDER >= 1 {
                kernel.weights(l.alpha, 1)
            } else {
                [0.0; 4]
            },
            d2: if ORDER >= 2 {
                kernel.weights(l.alpha, 2)
            } else {
                [0.0; 4]
            },
        }
    }
}
