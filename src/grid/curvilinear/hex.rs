//! The trilinear map of one cell and its inversion: Newton's method from the
//! centre, and a subdivision search for when that fails.
//!
//! Corner `n` of a cell sits at offset `(n & 1, (n >> 1) & 1, n >> 2)` along
//! (i, j, k). Relative to a query point p the map is the polynomial
//! `r(ξ) = x(ξ) − p = a + b ξ0 + c ξ1 + d ξ2 + e ξ0ξ1 + f ξ0ξ2 + g ξ1ξ2 + h ξ0ξ1ξ2`,
//! whose constant term `x_0 − p` is small near a root, so residuals keep their
//! precision for grids far from the origin.

use crate::vec3::{cross, dot, empty_box, norm_inf, scale, sub, union, Vec3};

/// Parametric tolerance of "inside a cell": ξ ∈ [−INSIDE, 1 + INSIDE]³. It
/// absorbs the rounding of points on shared faces (≈ 1e-16) with a wide margin
/// while moving the boundary by at most 1e-9 of a cell.
pub(super) const INSIDE: f64 = 1e-9;

/// Newton iterations of one run.
const MAX_ITERATIONS: usize = 20;
/// Convergence: a parametric step below this, or a residual below this times
/// the cell size.
const TOLERANCE: f64 = 1e-12;
/// Newton iterates this far from the cell's centre (parametric units) have
/// diverged.
const DIVERGED: f64 = 1e3;
/// Levels of the subdivision search: sub-cubes down to 1/16 of the cell.
const MAX_DEPTH: u32 = 4;

/// Whether ξ lies in the cell within [`INSIDE`].
pub(super) fn in_cell(xi: Vec3) -> bool {
    xi.iter().all(|&t| (-INSIDE..=1.0 + INSIDE).contains(&t))
}

/// The trilinear map of a cell, relative to a query point.
pub(super) struct Hex {
    /// Coefficients a, b, c, d, e, f, g, h of the polynomial form.
    k: [Vec3; 8],
}

impl Hex {
    /// The map of the cell with corners `x`, relative to `p`.
    pub(super) fn new(x: &[Vec3; 8], p: Vec3) -> Hex {
        let b = sub(x[1], x[0]);
        let c = sub(x[2], x[0]);
        let d = sub(x[4], x[0]);
        let e = sub(sub(x[3], x[2]), b);
        let f = sub(sub(x[5], x[4]), b);
        let g = sub(sub(x[6], x[4]), c);
        let h = sub(sub(sub(x[7], x[6]), sub(x[5], x[4])), e);
        Hex {
            k: [sub(x[0], p), b, c, d, e, f, g, h],
        }
    }

    /// `x(ξ) − p`.
    pub(super) fn residual(&self, [u, v, w]: Vec3) -> Vec3 {
        let [a, b, c, d, e, f, g, h] = self.k;
        std::array::from_fn(|n| {
            a[n] + u * (b[n] + v * (e[n] + w * h[n]) + w * f[n]) + v * (c[n] + w * g[n]) + w * d[n]
        })
    }

    /// The Jacobian ∂x/∂ξ at ξ, as its three columns ∂x/∂ξ_a.
    pub(super) fn jacobian(&self, [u, v, w]: Vec3) -> [Vec3; 3] {
        let [_, b, c, d, e, f, g, h] = self.k;
        [
            std::array::from_fn(|n| b[n] + v * (e[n] + w * h[n]) + w * f[n]),
            std::array::from_fn(|n| c[n] + u * (e[n] + w * h[n]) + w * g[n]),
            std::array::from_fn(|n| d[n] + u * (f[n] + v * h[n]) + v * g[n]),
        ]
    }

    /// Newton's method for `x(ξ) = p` from the centre of the cell, stopping
    /// when a step is below 1e-12 or the residual below 1e-12·`size`
    /// (`size`: the cell's extent, world units), within 20 iterations.
    /// `None` when it fails (a singular Jacobian, divergence, no convergence).
    /// The root may lie outside the cell, and for a strongly distorted cell it
    /// may be a root of the map's extension beyond the cell while p is inside.
    pub(super) fn newton(&self, size: f64) -> Option<Vec3> {
        self.newton_from([0.5; 3], TOLERANCE * size)
    }

    /// The robust search for a root inside the cell, for when Newton from the
    /// centre fails or lands outside: the cell is split into 8 sub-cubes,
    /// recursively down to 1/16 of the cell; a sub-cube is skipped unless the
    /// box of its corners' images (which contains its image) contains p, and
    /// otherwise Newton runs from its centre. `None`: no root in the cell.
    pub(super) fn search(&self, size: f64) -> Option<Vec3> {
        let pad = 8.0 * INSIDE * size;
        self.children([0.0; 3], 1.0, 1, TOLERANCE * size, pad)
    }

    /// Searches the 8 sub-cubes of the cube at `lo` with edge `h`, in order.
    fn children(&self, lo: Vec3, h: f64, depth: u32, tol: f64, pad: f64) -> Option<Vec3> {
        let h = 0.5 * h;
        (0..8).find_map(|n| {
            let lo = std::array::from_fn(|a| lo[a] + h * ((n >> a) & 1) as f64);
            self.sub_cube(lo, h, depth, tol, pad)
        })
    }

    fn sub_cube(&self, lo: Vec3, h: f64, depth: u32, tol: f64, pad: f64) -> Option<Vec3> {
        let corner = |n: usize| std::array::from_fn(|a| lo[a] + h * ((n >> a) & 1) as f64);
        // p is the origin of the residuals.
        let [rlo, rhi] = (0..8).fold(empty_box(), |b, n| {
            let r = self.residual(corner(n));
            union(b, [r, r])
        });
        if !(0..3).all(|a| rlo[a] <= pad && rhi[a] >= -pad) {
            return None;
        }
        let centre = lo.map(|c| c + 0.5 * h);
        if let Some(xi) = self.newton_from(centre, tol).filter(|&xi| in_cell(xi)) {
            return Some(xi);
        }
        if depth == MAX_DEPTH {
            return None;
        }
        self.children(lo, h, depth + 1, tol, pad)
    }

    /// The Newton step J⁻¹·r at ξ; `None` where J is singular.
    fn step(&self, xi: Vec3, r: Vec3) -> Option<Vec3> {
        let inv = inverse_rows(&self.jacobian(xi))?;
        Some(inv.map(|row| dot(row, r)))
    }

    fn newton_from(&self, start: Vec3, tol: f64) -> Option<Vec3> {
        let mut xi = start;
        for _ in 0..MAX_ITERATIONS {
            let r = self.residual(xi);
            if norm_inf(r) <= tol {
                return Some(xi);
            }
            let step = self.step(xi, r)?;
            xi = sub(xi, step);
            // Written so that NaN counts as diverged.
            if !xi.iter().all(|t| (t - 0.5).abs() <= DIVERGED) {
                return None;
            }
            if norm_inf(step) < TOLERANCE {
                return Some(xi);
            }
        }
        None
    }
}

/// The rows of the inverse of the matrix with columns `j`; `None` when it is
/// singular (or not finite).
pub(super) fn inverse_rows(j: &[Vec3; 3]) -> Option<[Vec3; 3]> {
    let r0 = cross(j[1], j[2]);
    let det = dot(j[0], r0);
    if !(det.is_finite() && det != 0.0) {
        return None;
    }
    let s = 1.0 / det;
    Some([
        scale(r0, s),
        scale(cross(j[2], j[0]), s),
        scale(cross(j[0], j[1]), s),
    ])
}

/// Trilinear weights of the 8 corners at ξ.
pub(super) fn weights([u, v, w]: Vec3) -> [f64; 8] {
    std::array::from_fn(|n| {
        let f = |t: f64, bit: usize| if (n >> bit) & 1 == 1 { t } else { 1.0 - t };
        f(u, 0) * f(v, 1) * f(w, 2)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vec3::add;

    fn corners(mut f: impl FnMut(Vec3) -> Vec3) -> [Vec3; 8] {
        std::array::from_fn(|n| f([(n & 1) as f64, ((n >> 1) & 1) as f64, (n >> 2) as f64]))
    }

    fn map(x: &[Vec3; 8], xi: Vec3) -> Vec3 {
        let w = weights(xi);
        (0..8).fold([0.0; 3], |acc, n| add(acc, scale(x[n], w[n])))
    }

    #[test]
    fn polynomial_form_equals_the_weighted_corners() {
        let x = corners(|[u, v, w]| [u + 0.3 * v * w, v - 0.2 * u * u, w + 0.1 * u * v]);
        let p = [0.1, 0.2, 0.3];
        let hex = Hex::new(&x, p);
        for xi in [[0.2, 0.7, 0.4], [1.0, 0.0, 1.0], [-0.3, 1.2, 0.5]] {
            let r = hex.residual(xi);
            let m = sub(map(&x, xi), p);
            assert!(norm_inf(sub(r, m)) < 1e-15, "{r:?} vs {m:?}");
        }
        // The Jacobian against central differences.
        let xi = [0.3, 0.6, 0.8];
        let j = hex.jacobian(xi);
        for a in 0..3 {
            let mut hi = xi;
            let mut lo = xi;
            hi[a] += 1e-6;
            lo[a] -= 1e-6;
            let fd = scale(sub(hex.residual(hi), hex.residual(lo)), 0.5e6);
            assert!(
                norm_inf(sub(fd, j[a])) < 1e-8,
                "axis {a}: {fd:?} vs {:?}",
                j[a]
            );
        }
    }

    #[test]
    fn newton_inverts_a_curved_cell() {
        // A sector of a cylindrical shell: strongly non-affine.
        let x = corners(|[u, v, w]| {
            let (r, t) = (1.0 + u, 0.8 * v);
            [r * t.cos(), r * t.sin(), w]
        });
        for xi in [[0.1, 0.2, 0.3], [0.9, 0.95, 0.05], [0.5, 0.0, 1.0]] {
            let p = map(&x, xi);
            let got = Hex::new(&x, p).newton(1.0).unwrap();
            assert!(norm_inf(sub(got, xi)) < 1e-12, "{got:?} vs {xi:?}");
            let found = Hex::new(&x, p).search(1.0).unwrap();
            assert!(norm_inf(sub(found, xi)) < 1e-12, "{found:?} vs {xi:?}");
        }
        // A point beyond the outer face: Newton converges to a root outside
        // the cell, and the search finds none inside.
        let p = map(&x, [1.5, 0.5, 0.5]);
        let got = Hex::new(&x, p).newton(1.0).unwrap();
        assert!((got[0] - 1.5).abs() < 1e-12 && !in_cell(got));
        assert!(Hex::new(&x, p).search(1.0).is_none());
    }

    /// Whether the Jacobian determinant is positive on a 7³ lattice of the cell.
    fn regular(x: &[Vec3; 8]) -> bool {
        let hex = Hex::new(x, [0.0; 3]);
        (0..343).all(|n| {
            let j = hex.jacobian([n % 7, (n / 7) % 7, n / 49].map(|t| t as f64 / 6.0));
            dot(j[0], cross(j[1], j[2])) > 0.0
        })
    }

    #[test]
    fn search_finds_roots_where_newton_from_the_centre_fails() {
        // Unit cubes with corners moved at random by up to half an edge, kept
        // when regular: Newton from the centre then fails for a few points,
        // or converges to a root of the map's extension outside the cell.
        let mut s = 99u64;
        let mut next = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut cells, mut points, mut newton_missed) = (0, 0, 0);
        while cells < 300 {
            let x = corners(|c| c.map(|v| v + 0.5 * (2.0 * next() - 1.0)));
            if !regular(&x) {
                continue;
            }
            cells += 1;
            for n in 0..216 {
                let xi = [n % 6, (n / 6) % 6, n / 36].map(|t| t as f64 / 5.0);
                let hex = Hex::new(&x, map(&x, xi));
                let newton = hex.newton(2.0);
                if newton.is_none_or(|r| norm_inf(sub(r, xi)) > 1e-9) {
                    newton_missed += 1;
                    let found = hex.search(2.0);
                    assert!(
                        found.is_some_and(|r| norm_inf(sub(r, xi)) < 1e-9),
                        "{x:?} at {xi:?}: {found:?}"
                    );
                }
                points += 1;
            }
        }
        assert!(newton_missed > 0, "Newton never failed in {points} points");
    }

    #[test]
    fn inverse_rows_inverts() {
        let j = [[2.0, 0.1, 0.0], [0.3, 1.0, 0.2], [0.0, -0.4, 3.0]];
        let inv = inverse_rows(&j).unwrap();
        for (a, row) in inv.iter().enumerate() {
            for (b, col) in j.iter().enumerate() {
                let e = dot(*row, *col) - (a == b) as u8 as f64;
                assert!(e.abs() < 1e-15);
            }
        }
        assert!(inverse_rows(&[[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 0.0, 1.0]]).is_none());
    }
}
