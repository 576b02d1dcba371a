//! The asymptotic decider (Nielsen and Hamann 1991) for ambiguous faces:
//! a face whose corners alternate above, below, above, below the iso-value
//! is cut by two contour segments, and the bilinear interpolant decides
//! which pair of corners they separate. It depends only on the face's four
//! values, so both cells that share a face (and a 2D slice through it) make
//! the same choice, which keeps isosurfaces crack-free.

/// Whether the two *above* corners of an ambiguous face are joined, given
/// the corner values relative to the iso-value in cyclic order around the
/// face: `a` and `c` above (> 0), `b` and `d` not above (≤ 0).
///
/// The bilinear interpolant's saddle value is `(a·c − b·d) / (a + c − b −
/// d)`, and the denominator is positive, so the saddle lies above (and the
/// above corners are joined through it) exactly when `a·c > b·d`. A saddle
/// exactly at the iso-value counts as not above, as the corners do.
#[inline]
pub(crate) fn above_joined(a: f64, b: f64, c: f64, d: f64) -> bool {
    a * c > b * d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saddle_sign() {
        // Saddle of the bilinear interpolant on the unit square with
        // corners 2, −1, 2, −1: (4 − 1)/6 > 0, joined.
        assert!(above_joined(2.0, -1.0, 2.0, -1.0));
        assert!(!above_joined(1.0, -2.0, 1.0, -2.0));
        // Symmetric values: the saddle is exactly at the iso-value.
        assert!(!above_joined(1.0, -1.0, 1.0, -1.0));
    }
}
