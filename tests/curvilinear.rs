//! Curvilinear grids against regular grids and analytic ground truth.

use tessera::grid::{CurvilinearGrid, Grid, Outside, Reconstruction, SampleOptions};
use tessera::ErrorKind;

/// f32 unit roundoff.
const U: f64 = f32::EPSILON as f64 / 2.0;

/// Vertex positions x-fastest.
fn positions(dims: [usize; 3], pos: impl Fn([usize; 3]) -> [f64; 3]) -> Vec<[f64; 3]> {
    let mut points = Vec::new();
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                points.push(pos([i, j, k]));
            }
        }
    }
    points
}

/// A grid with vertex (i, j, k) at `pos(i, j, k)` and sample `f(i, j, k, position)`.
fn make(
    dims: [usize; 3],
    pos: impl Fn([usize; 3]) -> [f64; 3],
    f: impl Fn([usize; 3], [f64; 3]) -> f64,
) -> CurvilinearGrid {
    let points = positions(dims, &pos);
    let ijks = positions(dims, |ijk| ijk.map(|c| c as f64));
    let values = ijks
        .iter()
        .zip(&points)
        .map(|(ijk, p)| f(ijk.map(|c| c as usize), *p) as f32)
        .collect();
    CurvilinearGrid::new(dims, points, values).unwrap()
}

/// x' = x + 0.1 sin(3y), y' = y + 0.08 cos(2z), z' = z + 0.05 x y over [0, 1]³.
fn sine_warp(dims: [usize; 3]) -> impl Fn([usize; 3]) -> [f64; 3] {
    move |ijk| {
        let [x, y, z] = std::array::from_fn(|a| ijk[a] as f64 / (dims[a] - 1) as f64);
        [
            x + 0.1 * (3.0 * y).sin(),
            y + 0.08 * (2.0 * z).cos(),
            z + 0.05 * x * y,
        ]
    }
}

/// Cylindrical shell: r ∈ [1, 2] along i, θ ∈ [0, π/2] along j, z ∈ [0, 1] along k.
fn shell(dims: [usize; 3]) -> impl Fn([usize; 3]) -> [f64; 3] {
    move |[i, j, k]| {
        let r = 1.0 + i as f64 / (dims[0] - 1) as f64;
        let t = std::f64::consts::FRAC_PI_2 * j as f64 / (dims[1] - 1) as f64;
        [r * t.cos(), r * t.sin(), k as f64 / (dims[2] - 1) as f64]
    }
}

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn points(&mut self, n: usize, [lo, hi]: [[f64; 3]; 2]) -> Vec<[f64; 3]> {
        (0..n)
            .map(|_| std::array::from_fn(|a| lo[a] + (hi[a] - lo[a]) * self.next()))
            .collect()
    }
}

/// The corners of cell (i, j, k) in the grid's corner order.
fn corners(g: &CurvilinearGrid, [i, j, k]: [usize; 3]) -> [[f64; 3]; 8] {
    std::array::from_fn(|n| g.points()[g.index(i + (n & 1), j + ((n >> 1) & 1), k + (n >> 2))])
}

/// The trilinear map of a cell at ξ, in f64.
fn map(x: &[[f64; 3]; 8], xi: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|a| {
        (0..8)
            .map(|n| {
                let w: f64 = (0..3)
                    .map(|b| {
                        if (n >> b) & 1 == 1 {
                            xi[b]
                        } else {
                            1.0 - xi[b]
                        }
                    })
                    .product();
                w * x[n][a]
            })
            .sum()
    })
}

fn cell_size(x: &[[f64; 3]; 8]) -> f64 {
    (0..3)
        .map(|a| {
            let (lo, hi) = x
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                    (l.min(p[a]), h.max(p[a]))
                });
            hi - lo
        })
        .fold(0.0, f64::max)
}

fn report() -> SampleOptions {
    SampleOptions {
        outside: Outside::Report,
        ..Default::default()
    }
}

#[test]
fn regular_grid_as_curvilinear_equals_the_regular_grid() {
    let (dims, origin, spacing) = ([13, 11, 9], [-1.0, 0.5, 2.0], [0.15, 0.1, 0.2]);
    let f = |p: [f64; 3]| (1.3 * p[0]).sin() * (0.7 * p[1]).cos() + 0.3 * p[0] * p[2];
    let pos = |ijk: [usize; 3]| std::array::from_fn(|a| origin[a] + ijk[a] as f64 * spacing[a]);
    let curvi = make(dims, pos, |_, p| f(p));
    let regular = Grid::new(dims, origin, spacing, curvi.values().to_vec()).unwrap();
    // Bound: the regular grid blends in f32, ≤ 3u(M + 3D) from the exact
    // trilinear value; the curvilinear grid blends in f64 and rounds once
    // (≤ uM). Gradients: the regular grid's parametric derivative carries
    // ≤ 5uD, divided by the spacing, and both round the result (2u|g|).
    let m = curvi
        .values()
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs() as f64));
    let d = 2.0; // ≥ the largest difference of neighbouring samples
    let value_bound = 3.0 * U * (m + 3.0 * d) + U * m;
    let pts = Lcg(3).points(20_000, regular.bounds());
    for recon in [Reconstruction::Linear, Reconstruction::Nearest] {
        let o = SampleOptions {
            reconstruction: recon,
            ..report()
        };
        let n = pts.len();
        let (mut va, mut vb) = (vec![0.0; n], vec![0.0; n]);
        let (mut ga, mut gb) = (vec![[0.0; 3]; n], vec![[0.0; 3]; n]);
        let out_a = curvi
            .sample_batch(&pts, &o, &mut va, Some(&mut ga), None)
            .unwrap();
        let out_b = regular
            .sample_batch(&pts, &o, &mut vb, Some(&mut gb), None)
            .unwrap();
        assert_eq!((out_a, out_b), (0, 0));
        for k in 0..n {
            let dv = (va[k] as f64 - vb[k] as f64).abs();
            match recon {
                Reconstruction::Nearest => assert_eq!(va[k], vb[k], "{:?}", pts[k]),
                Reconstruction::Linear => {
                    assert!(dv <= value_bound, "{:?}: {dv} > {value_bound}", pts[k]);
                    for a in 0..3 {
                        let g = gb[k][a] as f64;
                        let bound = 5.0 * U * d / spacing[a] + 2.0 * U * g.abs();
                        let dg = (ga[k][a] as f64 - g).abs();
                        assert!(dg <= bound, "{:?} axis {a}: {dg} > {bound}", pts[k]);
                    }
                }
            }
        }
    }
}

/// A function trilinear in the global index coordinates (i + ξ0, j + ξ1, k + ξ2).
fn trilinear_in_index([s, t, w]: [f64; 3]) -> f64 {
    0.3 + 0.2 * s - 0.1 * t + 0.05 * w + 0.01 * s * t - 0.02 * s * w
        + 0.03 * t * w
        + 0.001 * s * t * w
}

/// Samples at random parametric positions of random cells must reproduce a
/// function trilinear in (i, j, k): the grid interpolates exactly that.
fn reproduces_index_trilinear(g: &CurvilinearGrid, seed: u64) {
    let mut rng = Lcg(seed);
    let cells = g.cell_dims();
    let m = g.values().iter().fold(0.0f64, |m, v| m.max(v.abs() as f64));
    // Samples are rounded to f32 (≤ uM each, and the weights sum to 1), and
    // so is the result (≤ uM); ξ is recovered to ~1e-13, worth ≤ 1e-12 here.
    let bound = 2.0 * U * m + 1e-12;
    for _ in 0..5000 {
        let ijk: [usize; 3] =
            std::array::from_fn(|a| ((rng.next() * cells[a] as f64) as usize).min(cells[a] - 1));
        let xi: [f64; 3] = std::array::from_fn(|_| rng.next());
        let x = corners(g, ijk);
        let p = map(&x, xi);
        let l = g.locate(p).unwrap();
        assert_eq!(l.cell, ijk, "{p:?}");
        for a in 0..3 {
            assert!(
                (l.alpha[a] - xi[a]).abs() < 1e-10,
                "{:?} vs {xi:?}",
                l.alpha
            );
        }
        let s = g.sample(p, &report()).unwrap();
        let exact = trilinear_in_index(std::array::from_fn(|a| ijk[a] as f64 + xi[a]));
        assert!(s.inside);
        assert!(
            (s.value as f64 - exact).abs() <= bound,
            "{p:?}: {} vs {exact}",
            s.value
        );
    }
}

#[test]
fn warped_grids_reproduce_functions_trilinear_in_the_indices() {
    let f = |ijk: [usize; 3], _: [f64; 3]| trilinear_in_index(ijk.map(|c| c as f64));
    let dims = [17, 14, 11];
    reproduces_index_trilinear(&make(dims, sine_warp(dims), f), 1);
    let dims = [9, 33, 7];
    reproduces_index_trilinear(&make(dims, shell(dims), f), 2);
}

/// ‖J⁻ᵀ‖∞ of a cell's map at ξ (the largest row sum of |J⁻ᵀ|).
fn inverse_transpose_norm(x: &[[f64; 3]; 8], xi: [f64; 3]) -> f64 {
    let col = |a: usize| -> [f64; 3] {
        std::array::from_fn(|c| {
            (0..8)
                .map(|n| {
                    let w: f64 = (0..3)
                        .map(|b| match (b == a, (n >> b) & 1 == 1) {
                            (true, true) => 1.0,
                            (true, false) => -1.0,
                            (false, true) => xi[b],
                            (false, false) => 1.0 - xi[b],
                        })
                        .product();
                    w * x[n][c]
                })
                .sum()
        })
    };
    let j = [col(0), col(1), col(2)];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let rows = [cross(j[1], j[2]), cross(j[2], j[0]), cross(j[0], j[1])];
    let det: f64 = (0..3).map(|c| j[0][c] * rows[0][c]).sum();
    (0..3)
        .map(|c| rows.iter().map(|r| r[c].abs()).sum::<f64>() / det.abs())
        .fold(0.0, f64::max)
}

#[test]
fn linear_functions_have_exact_gradients() {
    // The interpolant of f = a·x is a·x(ξ) = a·p on any trilinear cell, so the
    // gradient is a everywhere, however curved the cells, up to the f32
    // rounding of the samples: ≤ uM each, so ≤ 2uM in each ∂f/∂ξ (a convex
    // blend of differences), amplified by ‖J⁻ᵀ‖∞ at the point, plus the final
    // rounding (u|a|).
    let a = [0.7, -1.2, 2.5];
    let lin = |_: [usize; 3], p: [f64; 3]| a[0] * p[0] + a[1] * p[1] + a[2] * p[2];
    for dims in [[17, 14, 11], [9, 33, 7]] {
        let g = if dims[1] == 33 {
            make(dims, shell(dims), lin)
        } else {
            make(dims, sine_warp(dims), lin)
        };
        let m = g.values().iter().fold(0.0f64, |m, v| m.max(v.abs() as f64));
        let mut checked = 0;
        for p in Lcg(11).points(5000, g.bounds()) {
            let Some(l) = g.locate(p) else { continue };
            let s = g.sample(p, &report()).unwrap();
            checked += 1;
            let exact = a[0] * p[0] + a[1] * p[1] + a[2] * p[2];
            assert!((s.value as f64 - exact).abs() <= 2.0 * U * m + 1e-12);
            let amplify = inverse_transpose_norm(&corners(&g, l.cell), l.alpha);
            for (&g, &ac) in s.gradient.iter().zip(&a) {
                let bound = 2.0 * U * m * amplify + U * ac.abs() + 1e-12;
                let e = (g as f64 - ac).abs();
                assert!(
                    e <= bound,
                    "{p:?}: gradient {:?}, error {e} > {bound}",
                    s.gradient
                );
            }
        }
        assert!(checked > 1000, "{checked} points inside");
    }
}

#[test]
fn locate_inverts_the_map_and_classifies_the_shell() {
    let dims = [9, 33, 7];
    let g = make(dims, shell(dims), |_, _| 0.0);
    // The shell's curved faces are polygons of chords: the inner one lies
    // between radii cos(Δθ/2) and 1, the outer one between 2cos(Δθ/2) and 2;
    // points between are not classified here.
    let sag = (std::f64::consts::FRAC_PI_2 / 32.0 / 2.0).cos();
    let eps = 1e-9;
    let (mut located, mut inside, mut outside) = (0, 0, 0);
    let pts = Lcg(5).points(20_000, [[-0.2, -0.2, -0.1], [2.2, 2.2, 1.1]]);
    for p in &pts {
        let r = p[0].hypot(p[1]);
        let sure_in = r > 1.0 + eps
            && r < 2.0 * sag - eps
            && p[0] > eps
            && p[1] > eps
            && p[2] > eps
            && p[2] < 1.0 - eps;
        let sure_out = r > 2.0 + eps
            || r < sag - eps
            || p[0] < -eps
            || p[1] < -eps
            || p[2] < -eps
            || p[2] > 1.0 + eps;
        match g.locate(*p) {
            Some(l) => {
                let x = corners(&g, l.cell);
                let back = map(&x, l.alpha);
                let err = (0..3).map(|a| (back[a] - p[a]).abs()).fold(0.0, f64::max);
                assert!(err < 1e-10 * cell_size(&x), "{p:?}: |x(ξ) − p| = {err}");
                assert!(!sure_out, "{p:?} is outside but located in {:?}", l.cell);
                located += 1;
            }
            None => assert!(!sure_in, "{p:?} is inside but not located"),
        }
        inside += sure_in as usize;
        outside += sure_out as usize;
    }
    assert!(
        inside > 5000 && outside > 5000,
        "{inside} inside, {outside} outside"
    );
    // The batch reports the same points outside.
    let mut vals = vec![0.0; pts.len()];
    let mut flags = vec![0u8; pts.len()];
    let n_out = g
        .sample_batch(&pts, &report(), &mut vals, None, Some(&mut flags))
        .unwrap();
    assert_eq!(n_out, pts.len() - located);
    for (k, p) in pts.iter().enumerate() {
        assert_eq!(flags[k] == 1, g.locate(*p).is_some());
        assert_eq!(flags[k] == 0, vals[k].is_nan());
    }
}

#[test]
fn outside_modes_on_the_shell() {
    let dims = [9, 33, 7];
    let f = |_: [usize; 3], p: [f64; 3]| p[0] * p[0] - 0.5 * p[1] + 0.25 * p[2];
    let g = make(dims, shell(dims), f);
    // Radially outside the middle of outer facet j = 10 at mid-height: the
    // nearest boundary point is the facet's foot, at radius 2cos(Δθ/2).
    let dt = std::f64::consts::FRAC_PI_2 / 32.0;
    let t = 10.5 * dt;
    // z = 0.55 keeps the foot off the rows of vertices.
    let (dir, z) = ([t.cos(), t.sin(), 0.0], 0.55);
    let at = |r: f64| [r * dir[0], r * dir[1], z];
    let foot = at(2.0 * (0.5 * dt).cos());
    let p = at(2.7);
    let on = g.sample(foot, &SampleOptions::default()).unwrap();
    assert!(on.inside);
    let clamp = g.sample(p, &SampleOptions::default()).unwrap();
    assert!(!clamp.inside);
    // Both interpolate the same face: they differ by rounding only.
    let m = g.values().iter().fold(0.0f32, |m, v| m.max(v.abs()));
    assert!(
        (clamp.value - on.value).abs() <= 4.0 * U as f32 * m,
        "{clamp:?} vs {on:?}"
    );
    // The clamped gradient is the inside gradient without its normal part.
    let normal = on.gradient[0] as f64 * dir[0] + on.gradient[1] as f64 * dir[1];
    for (a, &d) in dir.iter().enumerate() {
        let tangential = on.gradient[a] as f64 - normal * d;
        assert!(
            (clamp.gradient[a] as f64 - tangential).abs() < 1e-5,
            "{clamp:?} vs {on:?}"
        );
    }
    let c = SampleOptions {
        outside: Outside::Constant(-3.5),
        ..Default::default()
    };
    let s = g.sample(p, &c).unwrap();
    assert_eq!((s.value, s.gradient, s.inside), (-3.5, [0.0; 3], false));
    let s = g.sample(p, &report()).unwrap();
    assert!(s.value.is_nan() && s.gradient.iter().all(|v| v.is_nan()) && !s.inside);
    // Beyond the edge where the outer face meets the top face, the clamped
    // gradient is along that edge only (tangent to the circle, so no z part).
    let s = g
        .sample([p[0], p[1], 1.6], &SampleOptions::default())
        .unwrap();
    assert_eq!(s.gradient[2], 0.0);
    let radial = s.gradient[0] as f64 * dir[0] + s.gradient[1] as f64 * dir[1];
    assert!(radial.abs() < 0.05 * s.gradient[0].abs().max(s.gradient[1].abs()) as f64);
    // In the hole, the inner face is nearest; Nearest reconstruction clamps to
    // a boundary vertex.
    let nearest = SampleOptions {
        reconstruction: Reconstruction::Nearest,
        ..Default::default()
    };
    let s = g.sample(at(0.3), &nearest).unwrap();
    assert!(!s.inside);
    assert!(g.values().contains(&s.value));
}

#[test]
fn batches_are_bit_identical_for_any_thread_count() {
    let dims = [30, 25, 20];
    let f = |_: [usize; 3], p: [f64; 3]| (3.0 * p[0]).sin() + p[1] * p[2];
    let pts = Lcg(9).points(50_000, [[-0.2; 3], [1.3; 3]]);
    let run = |threads: usize| {
        tessera::parallel::set_num_threads(threads).unwrap();
        let g = make(dims, sine_warp(dims), f);
        let mut vals = vec![0.0f32; pts.len()];
        let mut grads = vec![[0.0f32; 3]; pts.len()];
        let outside = g
            .sample_batch(
                &pts,
                &SampleOptions::default(),
                &mut vals,
                Some(&mut grads),
                None,
            )
            .unwrap();
        let bits: Vec<u32> = vals
            .iter()
            .chain(grads.iter().flatten())
            .map(|v| v.to_bits())
            .collect();
        (bits, outside)
    };
    let one = run(1);
    let three = run(3);
    tessera::parallel::set_num_threads(0).unwrap();
    assert!(one.1 > 0 && one.1 < pts.len());
    assert!(one == three, "results differ between 1 and 3 threads");
}

#[test]
fn batch_errors_leave_outputs_untouched() {
    let dims = [6, 5, 4];
    let g = make(dims, sine_warp(dims), |_, _| 1.0);
    let mut pts = Lcg(1).points(3000, g.bounds());
    pts[2345][2] = f64::INFINITY;
    let mut vals = vec![7.0; pts.len()];
    let mut flags = vec![9u8; pts.len()];
    let e = g
        .sample_batch(&pts, &report(), &mut vals, None, Some(&mut flags))
        .unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    assert!(e.message.contains("point 2345"), "{}", e.message);
    assert!(vals.iter().all(|&v| v == 7.0) && flags.iter().all(|&f| f == 9));
    let e = g
        .sample_batch(&pts[..10], &report(), &mut vals, None, None)
        .unwrap_err();
    assert!(
        e.message.contains("10 points but 3000 values"),
        "{}",
        e.message
    );
    assert!(g.sample([f64::NAN, 0.0, 0.0], &report()).is_err());
}

#[test]
fn a_folded_warp_is_rejected() {
    // A sine warp along x too strong for the spacing: ∂x/∂i changes sign.
    let dims = [40, 6, 4];
    let pos = |[i, j, k]: [usize; 3]| {
        let y = j as f64 / 5.0;
        let x = 0.01 * i as f64 + 0.05 * (0.5 * i as f64 + 12.0 * y).sin();
        [x, y, k as f64 / 3.0]
    };
    let points = positions(dims, pos);
    let n = points.len();
    let e = CurvilinearGrid::new(dims, points, vec![0.0; n]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Degenerate);
    assert!(e.message.starts_with("cell ("), "{}", e.message);
}
