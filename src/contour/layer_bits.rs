//! One grid layer classified against an iso-value as bit rows: which
//! samples are above, which are missing (not finite). Marching cubes works
//! on these a 64-sample word at a time: crossed edges are the bits where
//! two present neighbours differ, empty cells those whose eight corners
//! agree.

/// `v > iso` for f32 samples as one f32 comparison: `iso` rounded to the
/// nearest f32 `t`, and `v ≥ t` where rounding went up (no f32 lies in
/// between), `v > t` otherwise. Beyond the f32 range `t` is infinite and
/// the rule still holds for finite samples.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Threshold {
    t: f32,
    inclusive: bool,
}

impl Threshold {
    pub(crate) fn new(iso: f64) -> Self {
        let t = iso as f32;
        Threshold {
            t,
            inclusive: f64::from(t) > iso,
        }
    }

    /// The above and missing bits of up to 64 samples (bit n for `v[n]`);
    /// a missing sample is not above.
    #[inline]
    fn word(self, v: &[f32]) -> (u64, u64) {
        #[cfg(target_arch = "x86_64")]
        if v.len() == 64 {
            // SAFETY: SSE2 is part of the x86-64 baseline: every CPU this
            // code runs on has it.
            return unsafe { self.word_sse2(v.try_into().expect("64 samples")) };
        }
        let (mut above, mut missing) = (0u64, 0u64);
        for (n, &x) in v.iter().enumerate() {
            let finite = x.is_finite();
            let up = match self.inclusive {
                true => x >= self.t,
                false => x > self.t,
            };
            above |= u64::from(up && finite) << n;
            missing |= u64::from(!finite) << n;
        }
        (above, missing)
    }

    /// [`Self::word`] for 64 samples, four at a time (SSE2 is part of
    /// every x86-64 CPU).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "sse2")]
    fn word_sse2(self, v: &[f32; 64]) -> (u64, u64) {
        use std::arch::x86_64::*;
        let t = _mm_set1_ps(self.t);
        let inf = _mm_set1_ps(f32::INFINITY);
        let abs = _mm_castsi128_ps(_mm_set1_epi32(0x7fff_ffff));
        let (mut above, mut finite) = (0u64, 0u64);
        for (n, quad) in v.chunks_exact(4).enumerate() {
            // SAFETY: `quad` holds four f32s; the load is unaligned.
            let x = unsafe { _mm_loadu_ps(quad.as_ptr()) };
            // |x| < inf is false for infinities and NaN.
            let f = _mm_cmplt_ps(_mm_and_ps(x, abs), inf);
            let up = match self.inclusive {
                true => _mm_cmpge_ps(x, t),
                false => _mm_cmpgt_ps(x, t),
            };
            above |= (_mm_movemask_ps(_mm_and_ps(up, f)) as u64) << (4 * n);
            finite |= (_mm_movemask_ps(f) as u64) << (4 * n);
        }
        (above, !finite)
    }
}

/// A layer of `ny` rows of `nx` samples as bits: bit `i % 64` of word
/// `j * words + i / 64` for sample (i, j); bits past `nx` are clear.
#[derive(Debug, Default)]
pub(crate) struct LayerBits {
    pub words: usize,
    pub above: Vec<u64>,
    pub missing: Vec<u64>,
}

impl LayerBits {
    /// Classifies a layer's samples (x fastest, rows of `nx`) into `self`;
    /// an empty slice gives an empty layer.
    pub(crate) fn classify(&mut self, threshold: Threshold, values: &[f32], nx: usize) {
        self.words = nx.div_ceil(64);
        self.above.clear();
        self.missing.clear();
        for row in values.chunks_exact(nx) {
            for chunk in row.chunks(64) {
                let (a, m) = threshold.word(chunk);
                self.above.push(a);
                self.missing.push(m);
            }
        }
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.above.is_empty()
    }

    /// Row `j`'s above and missing words.
    #[inline]
    pub(crate) fn row(&self, j: usize) -> (&[u64], &[u64]) {
        let r = j * self.words..(j + 1) * self.words;
        (&self.above[r.clone()], &self.missing[r])
    }
}

/// Bits `i` of word `w` with `i + 1` below `n` (cells and x-edges of a row
/// of `n` samples).
#[inline]
fn below_last(w: usize, n: usize) -> u64 {
    let lo = 64 * w;
    match (n - 1).saturating_sub(lo) {
        0 => 0,
        k if k >= 64 => !0,
        k => (1 << k) - 1,
    }
}

/// Word `w` of a bit row moved down by one: bit i holds sample i + 1.
#[inline]
fn next_sample(r: &[u64], w: usize) -> u64 {
    r[w] >> 1 | r.get(w + 1).map_or(0, |x| x << 63)
}

/// Calls `f(i)` for each set bit `i` of a bit row, in increasing order.
#[inline]
pub(crate) fn for_each_bit(words: impl Iterator<Item = u64>, mut f: impl FnMut(usize)) {
    for (w, mut m) in words.enumerate() {
        while m != 0 {
            f(64 * w + m.trailing_zeros() as usize);
            m &= m - 1;
        }
    }
}

/// Word `w` of the crossed x-edges of a row of `n` samples: both ends
/// present, one above.
#[inline]
pub(crate) fn x_cuts(row: (&[u64], &[u64]), n: usize, w: usize) -> u64 {
    let (a, m) = row;
    (a[w] ^ next_sample(a, w)) & !(m[w] | next_sample(m, w)) & below_last(w, n)
}

/// Word `w` of the crossed edges between two rows (y- or z-edges).
#[inline]
pub(crate) fn cuts_between(r: (&[u64], &[u64]), s: (&[u64], &[u64]), w: usize) -> u64 {
    (r.0[w] ^ s.0[w]) & !(r.1[w] | s.1[w])
}

/// Word `w` of the cells of a cell row (corner rows `rows`: (j, k),
/// (j+1, k), (j, k+1), (j+1, k+1) above bits) that are not empty: their
/// corners are not all above or all below (missing corners count as below,
/// so a cell whose present corners are all below stays empty).
#[inline]
pub(crate) fn nonempty_cells(rows: [&[u64]; 4], n: usize, w: usize) -> u64 {
    let all = rows[0][w] & rows[1][w] & rows[2][w] & rows[3][w];
    let any = rows[0][w] | rows[1][w] | rows[2][w] | rows[3][w];
    let all_next = rows.iter().fold(!0, |x, r| x & next_sample(r, w));
    let any_next = rows.iter().fold(0, |x, r| x | next_sample(r, w));
    !((all & all_next) | !(any | any_next)) & below_last(w, n)
}

/// Bits `i` and `i + 1` of a bit row as bits 0 and 1.
#[inline]
pub(crate) fn pair(r: &[u64], i: usize) -> u8 {
    let bit = |i: usize| (r[i / 64] >> (i % 64)) as u8 & 1;
    bit(i) | bit(i + 1) << 1
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The SSE2 and the scalar classification agree, NaN and infinities
    /// included, for both rounding directions of iso.
    #[test]
    fn words_agree_with_scalar_rule() {
        let mut v: Vec<f32> = (0..64).map(|n| (n as f32 - 30.0) * 0.25).collect();
        v[3] = f32::NAN;
        v[10] = f32::INFINITY;
        v[50] = f32::NEG_INFINITY;
        for iso in [0.5, 0.1, -2.0, 1e40] {
            let t = Threshold::new(iso);
            let (a, m) = t.word(&v);
            for (n, &x) in v.iter().enumerate() {
                assert_eq!(
                    a >> n & 1 == 1,
                    x.is_finite() && f64::from(x) > iso,
                    "{iso} {n}"
                );
                assert_eq!(m >> n & 1 == 1, !x.is_finite());
            }
            let (a5, m5) = t.word(&v[..5]);
            assert_eq!((a5, m5), (a & 31, m & 31));
        }
    }

    #[test]
    fn edges_and_cells_of_a_short_row() {
        // Samples 0..5 of one row: above at 1, 2; sample 4 missing.
        let a = [0b00110u64];
        let m = [0b10000u64];
        assert_eq!(x_cuts((&a, &m), 5, 0), 0b00101);
        let below = [0u64];
        let none = [0u64];
        assert_eq!(cuts_between((&a, &m), (&below, &none), 0), 0b00110);
        // Cells 0..4: 0 and 2 have differing corners; 1 is all above, 3
        // below and missing.
        assert_eq!(nonempty_cells([&a, &a, &a, &a], 5, 0), 0b0101);
        assert_eq!(pair(&a, 1), 0b11);
        assert_eq!(pair(&a, 2), 0b01);
    }
}
