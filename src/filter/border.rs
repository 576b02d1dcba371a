//! How filters read samples beyond the border of an axis.

use crate::recon::prefilter::mirror_index;

/// Values beyond the border of an axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Border {
    /// Repeat the edge sample (VTK's `vtkImageGradient` and `vtkImageSobel3D`).
    Clamp,
    /// Whole-sample mirror: s[−k] = s[k], s[n−1+k] = s[n−1−k].
    Mirror,
    /// A constant value.
    Constant(f32),
    /// Drop the taps beyond the border and rescale the remaining weights to the
    /// kernel's full sum (VTK's `vtkImageGaussianSmooth`). Kernels with
    /// non-negative weights only.
    Renormalize,
}

impl Border {
    /// The sample index that stands for index `i` of an axis of `n` samples,
    /// or `None` where the value is the constant (or the tap is dropped).
    #[inline]
    pub fn index(self, i: isize, n: usize) -> Option<usize> {
        if (0..n as isize).contains(&i) {
            return Some(i as usize);
        }
        match self {
            Border::Clamp => Some(i.clamp(0, n as isize - 1) as usize),
            Border::Mirror if n > 1 => Some(mirror_index(i, n)),
            Border::Mirror => Some(0),
            Border::Constant(_) | Border::Renormalize => None,
        }
    }

    /// The value of samples that [`Border::index`] maps to `None`.
    pub fn constant(self) -> f32 {
        match self {
            Border::Constant(c) => c,
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_indices() {
        assert_eq!(Border::Clamp.index(-3, 4), Some(0));
        assert_eq!(Border::Clamp.index(5, 4), Some(3));
        assert_eq!(Border::Mirror.index(-1, 4), Some(1));
        assert_eq!(Border::Mirror.index(4, 4), Some(2));
        assert_eq!(Border::Mirror.index(-2, 1), Some(0));
        assert_eq!(Border::Constant(2.0).index(-1, 4), None);
        assert_eq!(Border::Renormalize.index(2, 4), Some(2));
    }
}
