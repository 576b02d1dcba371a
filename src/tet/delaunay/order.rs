//! Insertion order: biased randomized insertion order (BRIO, Amenta, Choi and
//! Rote 2003) with every round sorted along a 3D Hilbert curve, so that
//! consecutive points are close (short walks, cache locality) while the
//! rounds keep the expected cost of randomized insertion.

use rayon::prelude::*;

/// Bits per axis of the Hilbert keys (3·21 = 63 bits).
const BITS: u32 = 21;

/// Hilbert index of integer coordinates (Skilling's transpose algorithm,
/// "Programming the Hilbert curve", 2004).
fn hilbert_key(mut x: [u32; 3]) -> u64 {
    // Inverse undo of the excess work.
    let mut q = 1u32 << (BITS - 1);
    while q > 1 {
        let p = q - 1;
        for i in 0..3 {
            if x[i] & q != 0 {
                x[0] ^= p;
            } else {
                let t = (x[0] ^ x[i]) & p;
                x[0] ^= t;
                x[i] ^= t;
            }
        }
        q >>= 1;
    }
    // Gray encode.
    for i in 1..3 {
        x[i] ^= x[i - 1];
    }
    let mut t = 0;
    let mut q = 1u32 << (BITS - 1);
    while q > 1 {
        if x[2] & q != 0 {
            t ^= q - 1;
        }
        q >>= 1;
    }
    for v in &mut x {
        *v ^= t;
    }
    // Interleave the transposed bits, most significant first.
    let mut key = 0u64;
    for b in (0..BITS).rev() {
        for v in &x {
            key = (key << 1) | u64::from((v >> b) & 1);
        }
    }
    key
}

/// The BRIO order of `points` (indices): a deterministic shuffle, rounds of
/// doubling size (the last holds about half the points), each sorted by
/// Hilbert key over the points' bounding box. Also returns where each round
/// ends in the order.
pub fn brio(points: &[[f64; 3]]) -> (Vec<u32>, Vec<usize>) {
    let n = points.len();
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let scale: [f64; 3] = std::array::from_fn(|a| {
        let e = hi[a] - lo[a];
        if e > 0.0 {
            ((1u64 << BITS) - 1) as f64 / e
        } else {
            0.0
        }
    });
    let keys: Vec<u64> = points
        .par_iter()
        .with_min_len(4096)
        .map(|p| hilbert_key(std::array::from_fn(|a| ((p[a] - lo[a]) * scale[a]) as u32)))
        .collect();
    let mut order: Vec<u32> = (0..n as u32).collect();
    // Fisher–Yates with a fixed xorshift seed: the same order on every run.
    let mut s = 0x2545_F491_4F6C_DD1Du64;
    for i in (1..n).rev() {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        order.swap(i, (s % (i as u64 + 1)) as usize);
    }
    let mut start = 0;
    let mut size = n;
    let mut rounds = Vec::new();
    while size > 64 {
        size /= 2;
        rounds.push(size);
    }
    // Smallest rounds first.
    let mut ends = Vec::new();
    for len in rounds.iter().rev().chain(std::iter::once(&0)) {
        let end = if *len == 0 { n } else { (start + len).min(n) };
        order[start..end].par_sort_unstable_by_key(|&i| keys[i as usize]);
        ends.push(end);
        start = end;
    }
    (order, ends)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hilbert_keys_are_a_bijection_with_unit_steps() {
        // On a 4×4×4 lattice (scaled into the top bits), consecutive keys
        // are neighbouring cells.
        let shift = BITS - 2;
        let mut cells: Vec<(u64, [u32; 3])> = Vec::new();
        for x in 0..4 {
            for y in 0..4 {
                for z in 0..4 {
                    cells.push((hilbert_key([x << shift, y << shift, z << shift]), [x, y, z]));
                }
            }
        }
        cells.sort();
        cells.dedup_by_key(|c| c.0);
        assert_eq!(cells.len(), 64);
        for w in cells.windows(2) {
            let d: u32 = (0..3).map(|a| w[0].1[a].abs_diff(w[1].1[a])).sum();
            assert_eq!(d, 1, "{:?} -> {:?}", w[0].1, w[1].1);
        }
    }

    #[test]
    fn brio_is_a_permutation() {
        let pts: Vec<[f64; 3]> = (0..1000)
            .map(|i| [(i % 10) as f64, (i / 10 % 10) as f64, (i / 100) as f64])
            .collect();
        let (mut o, ends) = brio(&pts);
        assert_eq!(ends.last(), Some(&1000));
        o.sort();
        assert_eq!(o, (0..1000).collect::<Vec<u32>>());
    }
}
