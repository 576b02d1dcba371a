//! The bilateral filter: the brute force against a direct evaluation of the
//! definition, the permutohedral lattice against the brute force (PSNR and
//! relative L2 on noisy Marschner–Lobb and step-edge volumes), edge
//! preservation against a Gaussian, determinism, progress, bad input.

use tessera::filter::bilateral::noise::add_gaussian_noise;
use tessera::filter::bilateral::{bilateral, BilateralMethod, BilateralOptions};
use tessera::filter::{gaussian, GaussianOptions, SigmaUnits};
use tessera::grid::{marschner_lobb, Grid};
use tessera::{parallel, ErrorKind};

const N: usize = 24;

/// Marschner–Lobb 24³ plus noise of σ = 0.05 (signal range [0, 1]).
fn noisy_ml() -> Grid {
    add_gaussian_noise(&marschner_lobb(N).unwrap(), 0.05, 1).unwrap()
}

/// A unit step across x between i = 11 and 12, plus noise of σ = 0.1.
fn noisy_step() -> Grid {
    let v = (0..N * N * N)
        .map(|i| if i % N >= N / 2 { 1.0 } else { 0.0 })
        .collect();
    let g = Grid::new([N; 3], [0.0; 3], [1.0; 3], v).unwrap();
    add_gaussian_noise(&g, 0.1, 2).unwrap()
}

fn run(g: &Grid, sigma: f64, sigma_range: f64, method: BilateralMethod) -> Grid {
    let o = BilateralOptions {
        method,
        sigma_range,
        ..Default::default()
    };
    bilateral(g, [sigma; 3], &o, None).unwrap()
}

/// PSNR in dB with the reference's value range as peak, and relative L2.
fn compare(reference: &Grid, test: &Grid) -> (f64, f64) {
    let (mut se, mut norm) = (0.0, 0.0);
    for (&r, &t) in reference.values().iter().zip(test.values()) {
        se += ((r - t) as f64).powi(2);
        norm += (r as f64).powi(2);
    }
    let [lo, hi] = reference.range();
    let peak = (hi - lo) as f64;
    let mse = se / reference.len() as f64;
    (10.0 * (peak * peak / mse).log10(), (se / norm).sqrt())
}

/// Lattice against brute force (radius factor 3) on the 24³ volumes, as
/// measured: (volume, σ_d voxels, σ_r, PSNR dB, relative L2). The lattice is
/// within 42–53 dB (relative L2 0.4–1.7 %) throughout; it is least accurate at
/// σ_d = 1 voxel with a small σ_r (the lattice is coarse against the kernel)
/// and at σ_d = 4, σ_r = 0.3 on Marschner–Lobb (a wide kernel over strong
/// features, where the lattice's kernel shape departs most from a Gaussian).
const MEASURED: [(&str, f64, f64, f64, f64); 12] = [
    ("ml", 1.0, 0.1, 42.30, 0.0156),
    ("ml", 1.0, 0.3, 46.82, 0.0074),
    ("ml", 2.0, 0.1, 47.88, 0.0074),
    ("ml", 2.0, 0.3, 47.30, 0.0063),
    ("ml", 4.0, 0.1, 49.47, 0.0059),
    ("ml", 4.0, 0.3, 42.67, 0.0101),
    ("step", 1.0, 0.1, 43.18, 0.0164),
    ("step", 1.0, 0.3, 46.58, 0.0080),
    ("step", 2.0, 0.1, 50.72, 0.0061),
    ("step", 2.0, 0.3, 48.39, 0.0060),
    ("step", 4.0, 0.1, 52.95, 0.0044),
    ("step", 4.0, 0.3, 48.59, 0.0057),
];

#[test]
fn lattice_matches_brute_force_as_measured() {
    let (ml, step) = (noisy_ml(), noisy_step());
    for (name, sd, sr, psnr, rel) in MEASURED {
        let g = if name == "ml" { &ml } else { &step };
        let b = run(g, sd, sr, BilateralMethod::Brute);
        let l = run(g, sd, sr, BilateralMethod::Lattice);
        let (p, e) = compare(&b, &l);
        println!("{name} sd {sd} sr {sr}: psnr {p:.2} rel {e:.4}");
        // The figures are deterministic; the tolerance covers libm differences.
        assert!(
            (p - psnr).abs() < 0.05,
            "{name} σ_d {sd} σ_r {sr}: PSNR {p:.3} dB, measured {psnr}"
        );
        assert!(
            (e - rel).abs() < 5e-4,
            "{name} σ_d {sd} σ_r {sr}: rel L2 {e:.5}, measured {rel}"
        );
    }
}

/// The definition evaluated directly at one voxel (box of radius r, clipped).
fn direct(g: &Grid, at: [usize; 3], sigma: [f64; 3], sr: f64, r: [usize; 3]) -> f64 {
    let n = g.dims();
    let c = g.value(at[0], at[1], at[2]) as f64;
    let (mut sum, mut wsum) = (0.0, 0.0);
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let d = [i, j, k].map(|x| x as f64);
                if (0..3).any(|a| (d[a] - at[a] as f64).abs() > r[a] as f64) {
                    continue;
                }
                let v = g.value(i, j, k) as f64;
                let s2: f64 = (0..3)
                    .map(|a| (d[a] - at[a] as f64).powi(2) / (2.0 * sigma[a] * sigma[a]))
                    .sum();
                let w = (-s2 - (v - c).powi(2) / (2.0 * sr * sr)).exp();
                sum += w * v;
                wsum += w;
            }
        }
    }
    sum / wsum
}

#[test]
fn brute_force_is_the_definition() {
    let g = noisy_step();
    let sigma = [1.5, 1.0, 0.7];
    let o = BilateralOptions {
        method: BilateralMethod::Brute,
        sigma_range: 0.2,
        radius_factor: 2.0,
        ..Default::default()
    };
    let out = bilateral(&g, sigma, &o, None).unwrap();
    // Radii ceil(2σ) = 3, 2, 2; corners and edges exercise the clipping.
    for at in [[0, 0, 0], [11, 12, 13], [12, 23, 0], [23, 5, 22]] {
        let want = direct(&g, at, sigma, 0.2, [3, 2, 2]);
        let got = out.value(at[0], at[1], at[2]) as f64;
        // f64 sums in another order, rounded to f32: half an f32 ulp plus slack.
        assert!(
            (got - want).abs() <= 1e-7 * (1.0 + want.abs()),
            "{at:?}: {got} vs {want}"
        );
    }
}

#[test]
fn constant_volumes_stay_constant() {
    let g = Grid::new([9, 7, 5], [0.0; 3], [1.0; 3], vec![0.75; 315]).unwrap();
    for m in [BilateralMethod::Brute, BilateralMethod::Lattice] {
        let out = run(&g, 1.0, 0.1, m);
        // Both normalise by the summed weight: only rounding remains.
        assert!(
            out.values().iter().all(|&v| (v - 0.75).abs() < 1e-6),
            "{m:?}"
        );
    }
}

/// Mean jump between the two columns either side of the step, per unit step.
fn edge_contrast(g: &Grid) -> f64 {
    let (mut lo, mut hi) = (0.0, 0.0);
    for k in 0..N {
        for j in 0..N {
            lo += g.value(N / 2 - 1, j, k) as f64;
            hi += g.value(N / 2, j, k) as f64;
        }
    }
    (hi - lo) / (N * N) as f64
}

#[test]
fn bilateral_preserves_the_step_better_than_a_gaussian() {
    let g = noisy_step();
    for sd in [1.0, 2.0] {
        let gauss = gaussian(&g, [sd; 3], &GaussianOptions::default(), None).unwrap();
        let brute = run(&g, sd, 0.2, BilateralMethod::Brute);
        let lattice = run(&g, sd, 0.2, BilateralMethod::Lattice);
        let (cg, cb, cl) = (
            edge_contrast(&gauss),
            edge_contrast(&brute),
            edge_contrast(&lattice),
        );
        println!("σ_d {sd}: contrast gaussian {cg:.3} brute {cb:.3} lattice {cl:.3}");
        // A Gaussian spreads the unit step over both columns (measured
        // contrast 0.40 at σ = 1, 0.20 at σ = 2); the bilateral keeps it
        // (0.99–1.00: the range weight across the step is e^{-12.5}).
        assert!(cg < 0.42, "gaussian contrast {cg}");
        assert!(cb > 0.97 && cl > 0.97, "bilateral contrast {cb} {cl}");
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let g = noisy_ml();
    // 48³ > 2 splat chunks of 2^16 samples: exercises the ordered merge.
    let big = add_gaussian_noise(&marschner_lobb(48).unwrap(), 0.05, 3).unwrap();
    let mut outs = Vec::new();
    for threads in [1, 2, 3] {
        parallel::set_num_threads(threads).unwrap();
        outs.push((
            [BilateralMethod::Brute, BilateralMethod::Lattice].map(|m| run(&g, 1.5, 0.1, m)),
            run(&big, 2.0, 0.1, BilateralMethod::Lattice),
        ));
    }
    parallel::set_num_threads(0).unwrap();
    assert!(outs.iter().all(|o| o == &outs[0]));
}

#[test]
fn world_units_divide_by_the_spacing() {
    let v = noisy_ml().into_values();
    let g = Grid::new([N; 3], [0.0; 3], [0.5, 0.25, 2.0], v).unwrap();
    for method in [BilateralMethod::Brute, BilateralMethod::Lattice] {
        let world = BilateralOptions {
            method,
            units: SigmaUnits::World,
            ..Default::default()
        };
        let voxels = BilateralOptions {
            units: SigmaUnits::Voxels,
            ..world
        };
        let a = bilateral(&g, [1.0, 0.5, 4.0], &world, None).unwrap();
        let b = bilateral(&g, [2.0, 2.0, 2.0], &voxels, None).unwrap();
        assert_eq!(a, b, "{method:?}");
    }
}

#[test]
fn progress_reaches_one_and_cancels() {
    let g = noisy_ml();
    for method in [BilateralMethod::Brute, BilateralMethod::Lattice] {
        let o = BilateralOptions {
            method,
            ..Default::default()
        };
        let last = std::sync::Mutex::new(0.0);
        let cb = |f: f64| {
            *last.lock().unwrap() = f;
            true
        };
        bilateral(&g, [1.0; 3], &o, Some(&cb)).unwrap();
        assert_eq!(*last.lock().unwrap(), 1.0, "{method:?}");
        let stop = |f: f64| f < 0.3;
        let e = bilateral(&g, [1.0; 3], &o, Some(&stop)).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Cancelled, "{method:?}");
    }
}

#[test]
fn bad_input_is_rejected() {
    let g = noisy_ml();
    let o = BilateralOptions::default();
    let err = |sigma: [f64; 3], o: &BilateralOptions| bilateral(&g, sigma, o, None).unwrap_err();
    for s in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = err([1.0, s, 1.0], &o);
        assert_eq!(e.kind, ErrorKind::InvalidArgument);
        assert!(e.message.contains("spatial sigma"), "{}", e.message);
        let e = err(
            [1.0; 3],
            &BilateralOptions {
                sigma_range: s,
                ..o
            },
        );
        assert!(e.message.contains("sigma_range"), "{}", e.message);
        let e = err(
            [1.0; 3],
            &BilateralOptions {
                radius_factor: s,
                ..o
            },
        );
        assert!(e.message.contains("radius_factor"), "{}", e.message);
    }
    // ceil(3 · 8) = 24 > 23 on a 24-sample axis; 7.6 gives 23, which fits.
    let e = err([1.0, 8.0, 1.0], &o);
    assert!(
        e.message.contains("radius too large") && e.message.contains("axis 1"),
        "{}",
        e.message
    );
    assert!(bilateral(
        &g,
        [1.0, 7.6, 1.0],
        &BilateralOptions {
            method: BilateralMethod::Lattice,
            ..o
        },
        None
    )
    .is_ok());
    // A one-sample axis is inactive: any σ is accepted there.
    let flat = Grid::new([5, 5, 1], [0.0; 3], [1.0; 3], vec![0.5; 25]).unwrap();
    assert!(bilateral(&flat, [1.0, 1.0, 100.0], &o, None).is_ok());
}
