//! Grid sampling against analytic ground truth.

use tessera::grid::{marschner_lobb, Grid, MarschnerLobb, Outside, Reconstruction, SampleOptions};

/// A smooth test function with known derivative bounds:
/// f = sin(a x)·cos(b y)·sin(c z) + 0.3 x y; |f_xx| ≤ a², |f_yy| ≤ b², |f_zz| ≤ c².
const ABC: [f64; 3] = [1.3, 0.7, 2.1];
fn smooth(p: [f64; 3]) -> f64 {
    (ABC[0] * p[0]).sin() * (ABC[1] * p[1]).cos() * (ABC[2] * p[2]).sin() + 0.3 * p[0] * p[1]
}

fn sampled(
    dims: [usize; 3],
    origin: [f64; 3],
    spacing: [f64; 3],
    f: impl Fn([f64; 3]) -> f64,
) -> Grid {
    let mut v = Vec::new();
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                let ijk = [i, j, k];
                v.push(f(std::array::from_fn(|a| {
                    origin[a] + ijk[a] as f64 * spacing[a]
                })) as f32);
            }
        }
    }
    Grid::new(dims, origin, spacing, v).unwrap()
}

fn lcg_points(n: usize, lo: [f64; 3], hi: [f64; 3], seed: u64) -> Vec<[f64; 3]> {
    let mut s = seed;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| std::array::from_fn(|a| lo[a] + (hi[a] - lo[a]) * next()))
        .collect()
}

#[test]
fn trilinear_error_is_within_the_interpolation_bound() {
    // |f − L f| ≤ (h_x² |f_xx| + h_y² |f_yy| + h_z² |f_zz|)/8 for the tensor-product
    // linear interpolant, plus f32 rounding of samples and arithmetic (≤ 1e-6 here).
    let (dims, origin, spacing) = ([23, 17, 29], [-1.0, -0.5, 0.25], [0.1, 0.15, 0.07]);
    let g = sampled(dims, origin, spacing, smooth);
    let bound: f64 = (0..3)
        .map(|a| spacing[a] * spacing[a] * ABC[a] * ABC[a])
        .sum::<f64>()
        / 8.0
        + 1e-6;
    let [lo, hi] = g.bounds();
    let pts = lcg_points(20_000, lo, hi, 7);
    let mut vals = vec![0.0; pts.len()];
    g.sample_batch(&pts, &SampleOptions::default(), &mut vals, None, None)
        .unwrap();
    let worst = pts
        .iter()
        .zip(&vals)
        .map(|(p, &v)| (v as f64 - smooth(*p)).abs())
        .fold(0.0, f64::max);
    assert!(worst <= bound, "max error {worst} exceeds bound {bound}");
    // The bound is not vacuous: the error reaches a sizeable fraction of it.
    assert!(
        worst > 0.1 * bound,
        "max error {worst} suspiciously small against {bound}"
    );
}

#[test]
fn trilinear_reproduces_samples_and_nearest_picks_them() {
    let g = marschner_lobb(9).unwrap();
    for o in [Reconstruction::Linear, Reconstruction::Nearest] {
        let opts = SampleOptions {
            reconstruction: o,
            ..Default::default()
        };
        for (i, j, k) in [(0, 0, 0), (8, 8, 8), (3, 5, 7), (8, 0, 4)] {
            let s = g.sample(g.position(i, j, k), &opts).unwrap();
            assert_eq!(s.value, g.value(i, j, k), "{o:?} at ({i},{j},{k})");
        }
    }
}

#[test]
fn gradient_matches_finite_differences_of_the_interpolant() {
    let g = marschner_lobb(17).unwrap();
    let opts = SampleOptions::default();
    let h = 1e-4;
    for p in lcg_points(200, [-0.99; 3], [0.99; 3], 3) {
        let s = g.sample(p, &opts).unwrap();
        for a in 0..3 {
            let (mut pl, mut ph) = (p, p);
            pl[a] -= h;
            ph[a] += h;
            // Skip differences that straddle a cell face, where the interpolant kinks.
            let cell = |q: [f64; 3]| g.locate(q).unwrap().cell[a];
            if cell(pl) != cell(ph) {
                continue;
            }
            let fd = (g.sample(ph, &opts).unwrap().value as f64
                - g.sample(pl, &opts).unwrap().value as f64)
                / (2.0 * h);
            // f32 values (ulp ~6e-8) over 2h = 2e-4 give ~1e-3 of noise.
            assert!(
                (fd - s.gradient[a] as f64).abs() < 2e-3,
                "{p:?} axis {a}: fd {fd} vs {}",
                s.gradient[a]
            );
        }
    }
}

#[test]
fn gradient_converges_to_the_analytic_gradient() {
    // The trilinear gradient is first-order accurate: the RMS error against the
    // analytic Marschner–Lobb gradient falls as the grid is refined.
    let ml = MarschnerLobb::default();
    let pts = lcg_points(5_000, [-0.9; 3], [0.9; 3], 11);
    let rms = |n: usize| {
        let g = ml.grid(n).unwrap();
        let mut vals = vec![0.0; pts.len()];
        let mut grads = vec![[0.0; 3]; pts.len()];
        g.sample_batch(
            &pts,
            &SampleOptions::default(),
            &mut vals,
            Some(&mut grads),
            None,
        )
        .unwrap();
        let se: f64 = pts
            .iter()
            .zip(&grads)
            .map(|(p, gr)| {
                let e = ml.gradient(*p);
                (0..3).map(|a| (gr[a] as f64 - e[a]).powi(2)).sum::<f64>()
            })
            .sum();
        (se / pts.len() as f64).sqrt()
    };
    let (coarse, fine) = (rms(81), rms(161));
    assert!(
        fine < 0.7 * coarse,
        "gradient RMS {coarse} at 81³ → {fine} at 161³"
    );
}

#[test]
fn batch_is_bit_identical_for_any_thread_count() {
    let g = marschner_lobb(33).unwrap();
    let pts = lcg_points(50_000, [-1.1; 3], [1.1; 3], 5);
    let opts = SampleOptions {
        outside: Outside::Report,
        ..Default::default()
    };
    let run = |threads: usize| {
        tessera::parallel::set_num_threads(threads).unwrap();
        let mut vals = vec![0.0; pts.len()];
        let mut grads = vec![[0.0; 3]; pts.len()];
        let outside = g
            .sample_batch(&pts, &opts, &mut vals, Some(&mut grads), None)
            .unwrap();
        (
            vals.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            grads,
            outside,
        )
    };
    let one = run(1);
    for t in [2, 3, 7] {
        let other = run(t);
        assert!(
            one.0 == other.0 && one.2 == other.2,
            "values differ with {t} threads"
        );
        assert!(
            one.1
                .iter()
                .zip(&other.1)
                .all(|(a, b)| a.map(f32::to_bits) == b.map(f32::to_bits)),
            "gradients differ with {t} threads"
        );
    }
    tessera::parallel::set_num_threads(0).unwrap();
}

#[test]
fn marschner_lobb_samples_equal_the_analytic_signal() {
    let ml = MarschnerLobb::default();
    let g = ml.grid(41).unwrap();
    assert_eq!(g.spacing(), [0.05; 3]);
    let worst = (0..41)
        .flat_map(|k| (0..41).flat_map(move |j| (0..41).map(move |i| (i, j, k))))
        .map(|(i, j, k)| (g.value(i, j, k) as f64 - ml.value(g.position(i, j, k))).abs())
        .fold(0.0, f64::max);
    // Only the f32 rounding of each sample (half an ulp of values ≤ 1).
    assert!(worst <= 6e-8, "{worst}");
}
