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

    /// The rule `v ≥ iso` (a sample at iso counts as above) in the same
    /// form: `v ≥ t` where `t` did not round below iso, `v > t` where it
    /// did.
    pub(crate) fn at_least(iso: f64) -> Self {
        let t = iso as f32;
        Threshold {
            t,
            inclusive: f64::from(t) >= iso,
        }
    }

    /// The above and missing bits of up to 64 samples (bit n for `v[n]`);
    /// a missing sample is not above.
    fn word(self, v: &[f32]) -> (u64, u64) {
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

    /// [`Self::word`] for 64 samples, four at a time; words with a sample
    /// that is not finite (rare) go to the scalar rule.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "sse2")]
    fn word_sse2(self, v: &[f32; 64]) -> (u64, u64) {
        use std::arch::x86_64::*;
        let t = _mm_set1_ps(self.t);
        let inf = _mm_set1_ps(f32::INFINITY);
        let abs = _mm_castsi128_ps(_mm_set1_epi32(0x7fff_ffff));
        let mut above = 0u64;
        let mut finite = _mm_cmpeq_ps(t, t);
        for (n, quad) in v.chunks_exact(4).enumerate() {
            // SAFETY: `quad` holds four f32s; the load is unaligned.
            let x = unsafe { _mm_loadu_ps(quad.as_ptr()) };
            let up = match self.inclusive {
                true => _mm_cmpge_ps(x, t),
                false => _mm_cmpgt_ps(x, t),
            };
            above |= (_mm_movemask_ps(up) as u64) << (4 * n);
            // |x| < inf is false for infinities and NaN.
            finite = _mm_and_ps(finite, _mm_cmplt_ps(_mm_and_ps(x, abs), inf));
        }
        match _mm_movemask_ps(finite) {
            0xf => (above, 0),
            _ => self.word(v),
        }
    }

    /// [`Self::word_sse2`] eight samples at a time.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn word_avx2(self, v: &[f32; 64]) -> (u64, u64) {
        use std::arch::x86_64::*;
        let t = _mm256_set1_ps(self.t);
        let inf = _mm256_set1_ps(f32::INFINITY);
        let abs = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fff_ffff));
        let mut above = 0u64;
        let mut finite = _mm256_cmp_ps::<_CMP_EQ_OQ>(t, t);
        for (n, oct) in v.chunks_exact(8).enumerate() {
            // SAFETY: `oct` holds eight f32s; the load is unaligned.
            let x = unsafe { _mm256_loadu_ps(oct.as_ptr()) };
            let up = match self.inclusive {
                true => _mm256_cmp_ps::<_CMP_GE_OQ>(x, t),
                false => _mm256_cmp_ps::<_CMP_GT_OQ>(x, t),
            };
            above |= (_mm256_movemask_ps(up) as u64) << (8 * n);
            let f = _mm256_cmp_ps::<_CMP_LT_OQ>(_mm256_and_ps(x, abs), inf);
            finite = _mm256_and_ps(finite, f);
        }
        match _mm256_movemask_ps(finite) {
            0xff => (above, 0),
            _ => self.word(v),
        }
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
    /// an empty slice gives an empty layer. Uses AVX2 where the CPU has it.
    pub(crate) fn classify(&mut self, threshold: Threshold, values: &[f32], nx: usize) {
        self.words = nx.div_ceil(64);
        self.above.clear();
        self.missing.clear();
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2 (checked).
                unsafe { self.push_rows_avx2(threshold, values, nx) };
            } else {
                // SAFETY: SSE2 is part of the x86-64 baseline.
                unsafe { self.push_rows_sse2(threshold, values, nx) };
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        self.push_rows(threshold, values, nx, |v| threshold.word(v));
    }

    /// Appends the words of `values`' rows, full words by `full`, the
    /// rest by the scalar rule.
    #[inline(always)]
    fn push_rows(
        &mut self,
        threshold: Threshold,
        values: &[f32],
        nx: usize,
        full: impl Fn(&[f32; 64]) -> (u64, u64),
    ) {
        let n = values.len() / nx * self.words;
        self.above.reserve(n);
        self.missing.reserve(n);
        for row in values.chunks_exact(nx) {
            let words = row.chunks_exact(64);
            let rest = words.remainder();
            for w in words {
                let (a, m) = full(w.try_into().expect("64 samples"));
                self.above.push(a);
                self.missing.push(m);
            }
            if !rest.is_empty() {
                let (a, m) = threshold.word(rest);
                self.above.push(a);
                self.missing.push(m);
            }
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "sse2")]
    fn push_rows_sse2(&mut self, threshold: Threshold, values: &[f32], nx: usize) {
        self.push_rows(threshold, values, nx, |v| threshold.word_sse2(v));
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn push_rows_avx2(&mut self, threshold: Threshold, values: &[f32], nx: usize) {
        self.push_rows(threshold, values, nx, |v| threshold.word_avx2(v));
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
#[inline(always)]
pub(crate) fn nonempty_cells(rows: [&[u64]; 4], n: usize, w: usize) -> u64 {
    let all = rows[0][w] & rows[1][w] & rows[2][w] & rows[3][w];
    let any = rows[0][w] | rows[1][w] | rows[2][w] | rows[3][w];
    let all_next = rows.iter().fold(!0, |x, r| x & next_sample(r, w));
    let any_next = rows.iter().fold(0, |x, r| x | next_sample(r, w));
    !((all & all_next) | !(any | any_next)) & below_last(w, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The SSE2, AVX2 and scalar classifications agree with `v > iso`
    /// ([`Threshold::new`]) and `v ≥ iso` ([`Threshold::at_least`]), NaN
    /// and infinities included, for both rounding directions of iso and
    /// for iso equal to samples; so do layers classified row by row with a
    /// partial last word.
    #[test]
    fn words_agree_with_the_rule() {
        let finite: Vec<f32> = (0..64).map(|n| (n as f32 - 30.0) * 0.25).collect();
        let mut special = finite.clone();
        special[3] = f32::NAN;
        special[10] = f32::INFINITY;
        special[50] = f32::NEG_INFINITY;
        // f32 neighbours of inexact iso-values (0.1 rounds up, -0.1 down).
        special[20] = 0.1;
        special[21] = -0.1;
        for v in [&finite, &special] {
            // A threshold constructor and the comparison it stands for.
            type Rule = (fn(f64) -> Threshold, fn(f64, f64) -> bool);
            let rules: [Rule; 2] = [
                (Threshold::new, |x, iso| x > iso),
                (Threshold::at_least, |x, iso| x >= iso),
            ];
            for (iso, (rule, holds)) in [0.5, 0.1, -2.0, 1e40, 1.0, -0.1]
                .into_iter()
                .flat_map(|iso| rules.map(|r| (iso, r)))
            {
                let t = rule(iso);
                let expected = (0..64).fold((0u64, 0u64), |(a, m), n| {
                    let x = v[n];
                    (
                        a | u64::from(x.is_finite() && holds(f64::from(x), iso)) << n,
                        m | u64::from(!x.is_finite()) << n,
                    )
                });
                assert_eq!(t.word(v), expected, "{iso}");
                let full: &[f32; 64] = v.as_slice().try_into().unwrap();
                #[cfg(target_arch = "x86_64")]
                {
                    // SAFETY: SSE2 is baseline; AVX2 is checked.
                    assert_eq!(unsafe { t.word_sse2(full) }, expected);
                    if std::arch::is_x86_feature_detected!("avx2") {
                        assert_eq!(unsafe { t.word_avx2(full) }, expected);
                    }
                }
                // Two rows of 32 samples: partial words.
                let mut layer = LayerBits::default();
                layer.classify(t, v, 32);
                let mut rows = LayerBits::default();
                rows.classify(t, &[v.as_slice(), v.as_slice()].concat(), 64);
                assert_eq!(rows.above, [expected.0; 2]);
                assert_eq!(rows.missing, [expected.1; 2]);
                assert_eq!(layer.row(1).0[0], expected.0 >> 32 & ((1 << 32) - 1));
            }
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
    }
}
