//! Exact orientation and in-sphere signs in fixed-point integer arithmetic,
//! for points whose coordinates are multiples of one power of two and span
//! at most [`SPAN`] bits above it: lattices, grids of i/n in [0, 1], random
//! doubles in [0, 1). The coordinates become integers, their differences are
//! exact in i64, and the determinants are evaluated exactly in 192-bit
//! (orientation) and 320-bit (in-sphere) two's-complement integers.
//!
//! This is the predicates' last resort before Shewchuk's adaptive
//! arithmetic: far cheaper than expansions that must run to their exact
//! stage, which is what proving the many exact zeros of cospherical or
//! coplanar input (grid points) takes.

/// Most bits between a coordinate's highest set bit and the lowest set bit
/// of all coordinates: coordinates are integers below 2⁵⁹, differences
/// below 2⁶⁰, 2×2 minors below 2¹²¹, 3×3 minors below 2¹⁸³ and the in-sphere
/// determinant below 2³⁰⁷.
pub(crate) const SPAN: i32 = 59;

/// The coordinates of the points as integers X with x = X·2^s for one s
/// shared by all, and the number of bits they span (all |X| < 2^span), or
/// `None` when they span more than [`SPAN`] bits (or are not finite).
fn integers<const N: usize>(p: &[[f64; 3]; N]) -> Option<([[i64; 3]; N], i32)> {
    // Small integers (lattices, voxel indices) directly.
    const SMALL: f64 = (1u64 << SPAN_128) as f64;
    // (`x as i64` rather than `trunc`, a library call without SSE4.1.)
    if p.iter()
        .flatten()
        .all(|&x| x.abs() < SMALL && x == x as i64 as f64)
    {
        return Some((p.map(|q| q.map(|x| x as i64)), SPAN_128));
    }
    // |x| = m·2^u with an integer mantissa m.
    let split = p.map(|q| {
        q.map(|x| {
            let bits = x.to_bits();
            let e = ((bits >> 52) & 0x7FF) as i32;
            let frac = bits & ((1 << 52) - 1);
            let m = if e == 0 { frac } else { frac | (1 << 52) };
            (m, e.max(1) - 1075, e == 0x7FF)
        })
    });
    let (mut low, mut high) = (i32::MAX, i32::MIN);
    for &(m, u, special) in split.iter().flatten() {
        if special {
            return None;
        }
        if m != 0 {
            low = low.min(u + m.trailing_zeros() as i32);
            high = high.max(u + 64 - m.leading_zeros() as i32);
        }
    }
    if low == i32::MAX {
        return Some(([[0; 3]; N], 0));
    }
    if high - low > SPAN {
        return None;
    }
    let ints = std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            let (m, u, _) = split[i][k];
            // Exact: a right shift drops only trailing zeros, a left shift
            // stays below 2^SPAN (zeros, whose u is arbitrary, stay zero).
            let v = if m == 0 {
                0
            } else if u >= low {
                m << (u - low)
            } else {
                m >> (low - u)
            } as i64;
            if p[i][k] < 0.0 {
                -v
            } else {
                v
            }
        })
    });
    Some((ints, high - low))
}

/// A two's-complement integer of N 64-bit limbs, least significant first;
/// arithmetic wraps modulo 2^(64N) (callers keep results in range).
#[derive(Clone, Copy)]
struct Wide<const N: usize>([u64; N]);

impl<const N: usize> Wide<N> {
    fn from_i128(x: i128) -> Self {
        let mut l = [if x < 0 { u64::MAX } else { 0 }; N];
        l[0] = x as u64;
        l[1] = (x >> 64) as u64;
        Wide(l)
    }

    /// Sign-extended to M ≥ N limbs.
    fn widen<const M: usize>(self) -> Wide<M> {
        let fill = if self.negative() { u64::MAX } else { 0 };
        Wide(std::array::from_fn(
            |i| if i < N { self.0[i] } else { fill },
        ))
    }

    fn negative(self) -> bool {
        self.0[N - 1] >> 63 == 1
    }

    fn add(self, o: Self) -> Self {
        let mut r = [0; N];
        let mut carry = false;
        for (i, r) in r.iter_mut().enumerate() {
            let (s, c1) = self.0[i].overflowing_add(o.0[i]);
            let (s, c2) = s.overflowing_add(carry as u64);
            *r = s;
            carry = c1 || c2;
        }
        Wide(r)
    }

    fn neg(self) -> Self {
        Wide(self.0.map(|l| !l)).add(Wide::from_i128(1))
    }

    fn sub(self, o: Self) -> Self {
        self.add(o.neg())
    }

    /// self·m (m ≥ 0).
    fn mul_u64(self, m: u64) -> Self {
        let mut r = [0; N];
        let mut carry = 0u128;
        for (i, r) in r.iter_mut().enumerate() {
            let t = u128::from(self.0[i]) * u128::from(m) + carry;
            *r = t as u64;
            carry = t >> 64;
        }
        Wide(r)
    }

    /// self·m for a signed 64-bit m.
    fn mul_i64(self, m: i64) -> Self {
        let r = self.mul_u64(m.unsigned_abs());
        if m < 0 {
            r.neg()
        } else {
            r
        }
    }

    /// self·m (m ≥ 0).
    fn mul_u128(self, m: u128) -> Self {
        let lo = self.mul_u64(m as u64);
        let hi = self.mul_u64((m >> 64) as u64);
        let mut shifted = [0; N];
        shifted[1..].copy_from_slice(&hi.0[..N - 1]);
        lo.add(Wide(shifted))
    }

    fn signum(self) -> f64 {
        if self.negative() {
            -1.0
        } else if self.0.iter().any(|&l| l != 0) {
            1.0
        } else {
            0.0
        }
    }
}

/// The 2×2 minors d_i.x·d_j.y − d_j.x·d_i.y of the difference vectors.
#[inline]
fn minor(d: &[[i64; 3]], i: usize, j: usize) -> i128 {
    i128::from(d[i][0]) * i128::from(d[j][1]) - i128::from(d[j][0]) * i128::from(d[i][1])
}

/// z_i·m_jk − z_j·m_ik + z_k·m_ij: a 3×3 determinant from its minors.
#[inline]
fn det3(z: [i64; 3], m: [i128; 3]) -> Wide<3> {
    Wide::<3>::from_i128(m[0])
        .mul_i64(z[0])
        .add(Wide::<3>::from_i128(m[1]).mul_i64(z[1]))
        .add(Wide::<3>::from_i128(m[2]).mul_i64(z[2]))
}

/// The sign of det[a−d, b−d, c−d] (Shewchuk's orient3d sign: negative for
/// Tessera's positive tets), exactly; `None` outside the fixed-point range.
pub(crate) fn orient3d_sign(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> Option<f64> {
    let ([a, b, c, d], _) = integers(&[a, b, c, d])?;
    let e: [[i64; 3]; 3] = [a, b, c].map(|p| std::array::from_fn(|k| p[k] - d[k]));
    let (bc, ca, ab) = (minor(&e, 1, 2), minor(&e, 2, 0), minor(&e, 0, 1));
    Some(det3([e[0][2], e[1][2], e[2][2]], [bc, ca, ab]).signum())
}

/// Spans up to this many bits take the in-sphere's 128-bit path:
/// differences below 2²³, every term below 2¹²².
const SPAN_128: i32 = 22;

/// The sign of Shewchuk's insphere(a, b, c, d, e) (positive when e is inside
/// the sphere of a tet his orient3d calls positive), exactly; `None` outside
/// the fixed-point range.
pub(crate) fn insphere_sign(p: [[f64; 3]; 5]) -> Option<f64> {
    let (q, span) = integers(&p)?;
    let d: [[i64; 3]; 4] = std::array::from_fn(|i| std::array::from_fn(|k| q[i][k] - q[4][k]));
    let lift: [i128; 4] = d.map(|v| v.iter().map(|&x| i128::from(x) * i128::from(x)).sum());
    let (ab, bc, cd) = (minor(&d, 0, 1), minor(&d, 1, 2), minor(&d, 2, 3));
    let (da, ac, bd) = (minor(&d, 3, 0), minor(&d, 0, 2), minor(&d, 1, 3));
    let z = |i: usize| i128::from(d[i][2]);
    if span <= SPAN_128 {
        // Lattices of small integers (voxel indices): all in i128.
        let abc = z(0) * bc - z(1) * ac + z(2) * ab;
        let bcd = z(1) * cd - z(2) * bd + z(3) * bc;
        let cda = z(2) * da + z(3) * ac + z(0) * cd;
        let dab = z(3) * ab + z(0) * bd + z(1) * da;
        let det = (lift[3] * abc - lift[2] * dab) + (lift[1] * cda - lift[0] * bcd);
        return Some(det.signum() as f64);
    }
    let z = |i: usize| d[i][2];
    let abc = det3([z(0), z(1), z(2)], [bc, -ac, ab]);
    let bcd = det3([z(1), z(2), z(3)], [cd, -bd, bc]);
    let cda = det3([z(2), z(3), z(0)], [da, ac, cd]);
    let dab = det3([z(3), z(0), z(1)], [ab, bd, da]);
    let term = |m: Wide<3>, l: i128| m.widen::<5>().mul_u128(l as u128);
    let det = term(abc, lift[3])
        .sub(term(dab, lift[2]))
        .add(term(cda, lift[1]))
        .sub(term(bcd, lift[0]));
    Some(det.signum())
}

#[cfg(test)]
mod tests {
    use super::*;
    use robust::{insphere, orient3d, Coord3D};

    fn c3(p: [f64; 3]) -> Coord3D<f64> {
        Coord3D {
            x: p[0],
            y: p[1],
            z: p[2],
        }
    }

    fn sign(x: f64) -> f64 {
        if x == 0.0 {
            0.0
        } else {
            x.signum()
        }
    }

    struct Rng(u64);
    impl Rng {
        fn next(&mut self, m: u64) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0 % m
        }
    }

    /// Point sets where exact zeros are common: grid points i/n (not exact
    /// in binary), integer lattice spheres shifted by large offsets, and
    /// random doubles spanning the full 59 bits.
    fn cases(rng: &mut Rng, kind: u64) -> [[f64; 3]; 5] {
        match kind {
            0 => std::array::from_fn(|_| [0; 3].map(|_| rng.next(4) as f64 / 49.0)),
            1 => {
                let s = 2f64.powi(rng.next(40) as i32);
                std::array::from_fn(|_| [0; 3].map(|_| (rng.next(3) as f64 - 1.0) * s + s * 4.0))
            }
            2 => std::array::from_fn(|_| [0; 3].map(|_| -(rng.next(1 << 58) as f64))),
            3 => {
                // Lattice points on the sphere of radius 5 (the 128-bit
                // path), shifted by up to 2^17.
                let on = |p: &[i64; 3]| p.iter().map(|x| x * x).sum::<i64>() == 25;
                let sphere: Vec<[i64; 3]> = (0..11 * 11 * 11)
                    .map(|i| [i % 11 - 5, i / 11 % 11 - 5, i / 121 - 5])
                    .filter(on)
                    .collect();
                let shift = rng.next(1 << 18) as i64 - (1 << 17);
                std::array::from_fn(|_| {
                    sphere[rng.next(sphere.len() as u64) as usize].map(|x| (x + shift) as f64)
                })
            }
            _ => std::array::from_fn(|_| {
                [0; 3].map(|_| rng.next(1 << 53) as f64 / (1u64 << 53) as f64)
            }),
        }
    }

    #[test]
    fn agrees_with_the_adaptive_predicates() {
        let mut rng = Rng(99);
        let (mut zeros, mut checked) = ([0; 2], 0);
        for k in 0..50_000 {
            let p = cases(&mut rng, k % 5);
            let exact = sign(insphere(c3(p[0]), c3(p[1]), c3(p[2]), c3(p[3]), c3(p[4])));
            assert_eq!(insphere_sign(p), Some(exact), "{p:?}");
            let o = sign(orient3d(c3(p[0]), c3(p[1]), c3(p[2]), c3(p[3])));
            assert_eq!(orient3d_sign(p[0], p[1], p[2], p[3]), Some(o), "{p:?}");
            zeros[0] += (exact == 0.0) as usize;
            zeros[1] += (o == 0.0) as usize;
            checked += 1;
        }
        // Both signs and many zeros were exercised.
        assert!(
            zeros.iter().all(|&z| z > 1000 && z < checked / 2),
            "{zeros:?}"
        );
    }

    #[test]
    fn extreme_values_in_range() {
        // The largest differences (just below 2^60) and lifts: the 320-bit
        // determinant must not wrap. A regular tet scaled to the range.
        // big = (2^53 − 1)·2^6 with 1.0 beside it: the full 59-bit span.
        let big = (1u64 << 59) as f64 - 64.0;
        let p = [
            [big, 1.0, 0.0],
            [0.0, big, 0.0],
            [0.0, 0.0, big],
            [0.0; 3],
            [-big, -big, -big],
        ];
        assert_eq!(integers(&p).map(|(_, span)| span), Some(59));
        let exact = sign(insphere(c3(p[0]), c3(p[1]), c3(p[2]), c3(p[3]), c3(p[4])));
        assert_eq!(insphere_sign(p), Some(exact));
        let neg = p.map(|q| q.map(|x| -x));
        let exact = sign(insphere(
            c3(neg[0]),
            c3(neg[1]),
            c3(neg[2]),
            c3(neg[3]),
            c3(neg[4]),
        ));
        assert_eq!(insphere_sign(neg), Some(exact));
    }

    #[test]
    fn out_of_range_is_declined() {
        let mut p = [[0.5, 0.25, 0.125]; 5];
        p[1][0] = 1e-30;
        assert_eq!(insphere_sign(p), None);
        assert_eq!(orient3d_sign(p[0], p[1], p[2], [f64::NAN; 3]), None);
        assert_eq!(insphere_sign([[0.0; 3]; 5]), Some(0.0));
    }
}
