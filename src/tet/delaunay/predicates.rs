//! The conflict predicates of incremental Delaunay insertion, exact
//! (Shewchuk's adaptive arithmetic from `robust`) and with a symbolic
//! perturbation that settles every cospherical or cocircular case, so that
//! grids and spheres of points get a valid tetrahedralization.
//!
//! Perturbation: each point's lifted height |x|² is raised by ε^(rank),
//! the rank being the point's lexicographic (x, y, z) order, largest first
//! (as in Devillers and Teillaud, "Perturbations for Delaunay and weighted
//! Delaunay 3D triangulations", 2011). A zero determinant is then decided by
//! the first nonzero cofactor in that order — an orientation of four of the
//! points — so the result depends on the points only, never on the
//! insertion order.

use robust::{insphere, orient2d, Coord};

use crate::tet::predicates::{coord, orient, EPSILON};

/// Positive when e lies inside the circumsphere of the positive tet
/// (a, b, c, d), negative outside, zero when cospherical. Exact.
/// The floating-point determinant is returned when it exceeds Shewchuk's
/// stage-A error bound (inlined, with a semi-static bound on his permanent);
/// else fixed-point integer arithmetic decides (±1 or 0) where the
/// coordinates allow it, or the adaptive exact evaluation.
#[inline]
pub fn in_sphere(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3], e: [f64; 3]) -> f64 {
    let (aex, aey, aez) = (a[0] - e[0], a[1] - e[1], a[2] - e[2]);
    let (bex, bey, bez) = (b[0] - e[0], b[1] - e[1], b[2] - e[2]);
    let (cex, cey, cez) = (c[0] - e[0], c[1] - e[1], c[2] - e[2]);
    let (dex, dey, dez) = (d[0] - e[0], d[1] - e[1], d[2] - e[2]);
    let (aexbey, bexaey) = (aex * bey, bex * aey);
    let (bexcey, cexbey) = (bex * cey, cex * bey);
    let (cexdey, dexcey) = (cex * dey, dex * cey);
    let (dexaey, aexdey) = (dex * aey, aex * dey);
    let (aexcey, cexaey) = (aex * cey, cex * aey);
    let (bexdey, dexbey) = (bex * dey, dex * bey);
    let ab = aexbey - bexaey;
    let bc = bexcey - cexbey;
    let cd = cexdey - dexcey;
    let da = dexaey - aexdey;
    let ac = aexcey - cexaey;
    let bd = bexdey - dexbey;
    let abc = aez * bc - bez * ac + cez * ab;
    let bcd = bez * cd - cez * bd + dez * bc;
    let cda = cez * da + dez * ac + aez * cd;
    let dab = dez * ab + aez * bd + bez * da;
    let alift = aex * aex + aey * aey + aez * aez;
    let blift = bex * bex + bey * bey + bez * bez;
    let clift = cex * cex + cey * cey + cez * cez;
    let dlift = dex * dex + dey * dey + dez * dez;
    let det = (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
    // A semi-static bound on Shewchuk's permanent: each of its 24 products
    // |x·y|·|z|·lift is at most mx·my·mz·(mx² + my² + mz²), with m the largest
    // magnitude of each difference coordinate.
    let m = |p: f64, q: f64, r: f64, s: f64| p.abs().max(q.abs()).max(r.abs()).max(s.abs());
    let (mx, my, mz) = (
        m(aex, bex, cex, dex),
        m(aey, bey, cey, dey),
        m(aez, bez, cez, dez),
    );
    let permanent = mx * my * mz * (mx * mx + my * my + mz * mz);
    if det.abs() > ISP_SEMI_STATIC * permanent {
        // Shewchuk's insphere is positive inside for orient3d(a,b,c,d) > 0,
        // which is our negative orientation.
        return -det;
    }
    if let Some(sign) = crate::tet::fixed::insphere_sign([a, b, c, d, e]) {
        return -sign;
    }
    -insphere(coord(a), coord(b), coord(c), coord(d), coord(e))
}

/// Stage-A relative error bound of the in-sphere determinant (Shewchuk),
/// times the 24 products of the permanent, with a margin for the rounding
/// of the bound itself.
const ISP_SEMI_STATIC: f64 = (16.0 + 224.0 * EPSILON) * EPSILON * 24.0 * (1.0 + 1e-6);

/// Lexicographic order on (x, y, z).
#[inline]
fn lex_greater(p: [f64; 3], q: [f64; 3]) -> bool {
    (p[0], p[1], p[2]) > (q[0], q[1], q[2])
}

/// Indices 0..N sorted by decreasing lexicographic position.
fn by_rank<const N: usize>(p: &[[f64; 3]; N]) -> [usize; N] {
    let mut order: [usize; N] = std::array::from_fn(|i| i);
    for i in 1..N {
        let mut j = i;
        while j > 0 && lex_greater(p[order[j]], p[order[j - 1]]) {
            order.swap(j, j - 1);
            j -= 1;
        }
    }
    order
}

/// Whether e conflicts with (is inside the perturbed circumsphere of) the
/// positive tet q. e must differ from q's vertices.
pub fn sphere_conflict(q: [[f64; 3]; 4], e: [f64; 3]) -> bool {
    let s = in_sphere(q[0], q[1], q[2], q[3], e);
    if s != 0.0 {
        return s > 0.0;
    }
    let all = [q[0], q[1], q[2], q[3], e];
    for i in by_rank(&all) {
        if i == 4 {
            // Raising e's own height moves it outside.
            return false;
        }
        // Raising vertex i's height pulls the sphere over e when e is on
        // i's side of the opposite face.
        let mut r = q;
        r[i] = e;
        let o = orient(r[0], r[1], r[2], r[3]);
        if o != 0.0 {
            return o > 0.0;
        }
    }
    unreachable!("e is among the ranked points")
}

/// The axis to drop for 2D orientation tests in the plane of (a, b, c): one
/// where the projected triangle is not degenerate, and that orientation.
/// `None` when a, b, c are collinear.
pub fn projection(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Option<(usize, f64)> {
    (0..3).rev().find_map(|k| {
        let o = orient_dropping(k, a, b, c);
        (o != 0.0).then_some((k, o))
    })
}

/// 2D orientation of (a, b, c) projected along axis k (exact).
pub fn orient_dropping(k: usize, a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let (i, j) = match k {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    let p = |v: [f64; 3]| Coord { x: v[i], y: v[j] };
    orient2d(p(a), p(b), p(c))
}

/// Whether p, coplanar with triangle (a, b, c), conflicts with the infinite
/// tet on that hull face: p inside the triangle's (perturbed) circumcircle.
pub fn circle_conflict(f: [[f64; 3]; 3], p: [f64; 3]) -> bool {
    let Some((k, sign)) = projection(f[0], f[1], f[2]) else {
        unreachable!("hull faces are not degenerate")
    };
    // The sphere through the triangle and any point q off its plane meets
    // the plane in the circumcircle, so the in-circle test is an in-sphere
    // test against (a, b, c, q).
    let mut q = f[0];
    let step = q[k].abs().max(1.0);
    q[k] += step;
    let (b, c) = if orient(f[0], f[1], f[2], q) > 0.0 {
        (f[1], f[2])
    } else {
        (f[2], f[1])
    };
    let s = in_sphere(f[0], b, c, q, p);
    if s != 0.0 {
        return s > 0.0;
    }
    let all = [f[0], f[1], f[2], p];
    for i in by_rank(&all) {
        if i == 3 {
            return false;
        }
        let mut r = f;
        r[i] = p;
        let o = orient_dropping(k, r[0], r[1], r[2]);
        if o != 0.0 {
            return (o > 0.0) == (sign > 0.0);
        }
    }
    unreachable!("p is among the ranked points")
}

#[cfg(test)]
mod tests {
    use super::*;

    const O: [f64; 3] = [0.0, 0.0, 0.0];
    const X: [f64; 3] = [1.0, 0.0, 0.0];
    const Y: [f64; 3] = [0.0, 1.0, 0.0];
    const Z: [f64; 3] = [0.0, 0.0, 1.0];

    #[test]
    fn in_sphere_sign() {
        assert!(in_sphere(O, X, Y, Z, [0.25, 0.25, 0.25]) > 0.0);
        assert!(in_sphere(O, X, Y, Z, [2.0, 2.0, 2.0]) < 0.0);
        assert_eq!(in_sphere(O, X, Y, Z, [1.0, 1.0, 1.0]), 0.0);
    }

    #[test]
    fn perturbation_decides_the_flip_consistently() {
        // The 8 cube corners are cospherical. Tets (O,X,Y,Z) and
        // (X,Y,Z,xyz) share face (X,Y,Z); as for any pair across a face,
        // "xyz in the first sphere" and "O in the second" must agree, or the
        // triangulation would depend on which tet was tested.
        let xyz = [1.0, 1.0, 1.0];
        assert!(orient(X, Y, Z, xyz) > 0.0);
        assert_eq!(in_sphere(O, X, Y, Z, xyz), 0.0);
        let a = sphere_conflict([O, X, Y, Z], xyz);
        let b = sphere_conflict([X, Y, Z, xyz], O);
        assert_eq!(a, b);
    }

    #[test]
    fn filter_agrees_with_shewchuk_near_degeneracy() {
        // Points a few ulps off a common sphere (the filter must hand these
        // to exact arithmetic), at several scales and offsets.
        let mut s = 7u64;
        let mut unit = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let sign = |x: f64| if x == 0.0 { 0.0 } else { x.signum() };
        let mut decided = 0;
        for k in 0..20_000 {
            let scale = 10f64.powi(k % 13 - 6);
            let centre = [unit(), unit(), unit()].map(|x| (x - 0.5) * scale * 10.0);
            let p: [[f64; 3]; 5] = std::array::from_fn(|_| {
                let (t, f) = (
                    unit() * std::f64::consts::PI,
                    unit() * std::f64::consts::TAU,
                );
                let dir = [t.sin() * f.cos(), t.sin() * f.sin(), t.cos()];
                let r = scale * (1.0 + (unit() - 0.5) * 1e-14);
                std::array::from_fn(|i| centre[i] + r * dir[i])
            });
            let [a, b, c, d, e] = p.map(coord);
            let exact = -insphere(a, b, c, d, e);
            let fast = in_sphere(p[0], p[1], p[2], p[3], p[4]);
            assert_eq!(sign(fast), sign(exact), "{p:?}");
            decided += (exact != 0.0) as usize;
        }
        assert!(decided > 10_000);
    }

    #[test]
    fn circle_conflict_in_a_plane() {
        let f = [O, X, Y];
        assert!(circle_conflict(f, [0.4, 0.4, 0.0]));
        assert!(!circle_conflict(f, [2.0, 2.0, 0.0]));
        // Cocircular (1, 1, 0): the perturbation decides, and consistently
        // for the two triangles of the square across edge X–Y.
        let a = circle_conflict([O, X, Y], [1.0, 1.0, 0.0]);
        let b = circle_conflict([X, [1.0, 1.0, 0.0], Y], O);
        assert_eq!(a, b);
    }
}
