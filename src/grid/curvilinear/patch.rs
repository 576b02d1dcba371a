//! Closest points on bilinear patches (the boundary faces of a curvilinear
//! grid): `x(u, v) = (1−u)(1−v)·q0 + u(1−v)·q1 + (1−u)v·q2 + uv·q3`.

use crate::vec3::{add, dot, scale, sub, Vec3};

/// Newton iterations for an interior closest point.
const MAX_ITERATIONS: usize = 20;
/// Convergence of the interior search: a parametric step below this.
const TOLERANCE: f64 = 1e-12;

/// Where on its patch a closest point lies, which decides along which
/// directions the clamped extension of a function is constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Foot {
    /// In the interior: only the normal direction.
    Interior,
    /// On an edge along parameter `0` (u) or `1` (v): all but the edge.
    Edge(usize),
    /// At a corner: every direction.
    Corner,
}

/// A closest point: patch parameters, kind, squared distance.
#[derive(Debug, Clone, Copy)]
pub(super) struct Closest {
    pub uv: [f64; 2],
    pub foot: Foot,
    pub dist2: f64,
}

/// The point of the patch with corners `q` nearest to `p`: the better of an
/// interior stationary point (Newton from the centre) and the exact closest
/// points of the four straight edges. For strongly curved patches the
/// interior search may miss a second interior minimum; boundary faces of
/// valid grids are close to planar at the scale of a cell.
pub(super) fn closest(q: &[Vec3; 4], p: Vec3) -> Closest {
    let mut best = interior(q, p).unwrap_or(Closest {
        uv: [0.0; 2],
        foot: Foot::Corner,
        dist2: f64::INFINITY,
    });
    // (start corner, end corner, the fixed parameter's value, varying parameter)
    for (a, b, fixed, along) in [
        (0, 1, 0.0, 0),
        (2, 3, 1.0, 0),
        (0, 2, 0.0, 1),
        (1, 3, 1.0, 1),
    ] {
        let e = sub(q[b], q[a]);
        let t = (dot(sub(p, q[a]), e) / dot(e, e)).clamp(0.0, 1.0);
        let d = sub(add(q[a], scale(e, t)), p);
        let dist2 = dot(d, d);
        if dist2 < best.dist2 {
            let mut uv = [fixed; 2];
            uv[along] = t;
            let foot = if t > 0.0 && t < 1.0 {
                Foot::Edge(along)
            } else {
                Foot::Corner
            };
            best = Closest { uv, foot, dist2 };
        }
    }
    best
}

/// A stationary point of |x(u, v) − p|² inside the patch, by Newton's method
/// on the gradient (Gauss–Newton where the Hessian is not positive definite).
fn interior(q: &[Vec3; 4], p: Vec3) -> Option<Closest> {
    let a = sub(q[0], p);
    let bu = sub(q[1], q[0]);
    let bv = sub(q[2], q[0]);
    let twist = sub(sub(q[3], q[2]), bu);
    let residual = |u: f64, v: f64| add(add(a, scale(bu, u)), scale(add(bv, scale(twist, u)), v));
    let (mut u, mut v) = (0.5, 0.5);
    for _ in 0..MAX_ITERATIONS {
        let r = residual(u, v);
        let xu = add(bu, scale(twist, v));
        let xv = add(bv, scale(twist, u));
        let (gu, gv) = (dot(xu, r), dot(xv, r));
        let (huu, hvv, gauss) = (dot(xu, xu), dot(xv, xv), dot(xu, xv));
        let newton = gauss + dot(r, twist);
        let huv = if huu * hvv > newton * newton {
            newton
        } else {
            gauss
        };
        let det = huu * hvv - huv * huv;
        if det.is_nan() || det <= 0.0 {
            return None;
        }
        let du = (hvv * gu - huv * gv) / det;
        let dv = (huu * gv - huv * gu) / det;
        u -= du;
        v -= dv;
        // Written so that NaN counts as having left the patch.
        if !((u - 0.5).abs() <= 1.0 && (v - 0.5).abs() <= 1.0) {
            return None;
        }
        if du.abs().max(dv.abs()) < TOLERANCE {
            if !((0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v)) {
                return None;
            }
            let r = residual(u, v);
            return Some(Closest {
                uv: [u, v],
                foot: Foot::Interior,
                dist2: dot(r, r),
            });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planar_square() {
        let q = [
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 1.0, 0.0],
        ];
        let c = closest(&q, [0.5, 0.25, 3.0]);
        assert_eq!(c.foot, Foot::Interior);
        assert!((c.uv[0] - 0.25).abs() < 1e-14 && (c.uv[1] - 0.25).abs() < 1e-14);
        assert!((c.dist2 - 9.0).abs() < 1e-12);
        let c = closest(&q, [1.0, -2.0, 2.0]);
        assert_eq!(c.foot, Foot::Edge(0));
        assert_eq!(c.uv, [0.5, 0.0]);
        assert!((c.dist2 - 8.0).abs() < 1e-12);
        let c = closest(&q, [3.0, 2.0, 0.0]);
        assert_eq!((c.foot, c.uv), (Foot::Corner, [1.0, 1.0]));
        assert!((c.dist2 - 2.0).abs() < 1e-12);
    }

    #[test]
    fn twisted_patch_against_brute_force() {
        let q = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.2],
            [0.0, 1.0, -0.1],
            [1.1, 0.9, 0.6],
        ];
        let eval = |u: f64, v: f64| {
            let w = [(1.0 - u) * (1.0 - v), u * (1.0 - v), (1.0 - u) * v, u * v];
            (0..4).fold([0.0; 3], |s, n| add(s, scale(q[n], w[n])))
        };
        for p in [
            [0.4, 0.6, 1.0],
            [0.3, 0.2, -0.8],
            [1.5, 0.5, 0.3],
            [-0.5, 2.0, 0.0],
        ] {
            let c = closest(&q, p);
            let n = 400;
            let brute = (0..=n)
                .flat_map(|i| (0..=n).map(move |j| (i as f64 / n as f64, j as f64 / n as f64)))
                .map(|(u, v)| {
                    let d = sub(eval(u, v), p);
                    dot(d, d)
                })
                .fold(f64::INFINITY, f64::min);
            let d = sub(eval(c.uv[0], c.uv[1]), p);
            assert!((dot(d, d) - c.dist2).abs() < 1e-12);
            assert!(
                c.dist2 <= brute + 1e-12,
                "{p:?}: {} vs brute {brute}",
                c.dist2
            );
            assert!(
                c.dist2 > brute - 1e-4,
                "{p:?}: {} vs brute {brute}",
                c.dist2
            );
        }
    }
}
