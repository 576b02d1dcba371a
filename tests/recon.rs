//! Reconstruction kernels against ground truth: sample reproduction,
//! polynomial reproduction, derivatives, dimensions, linear-fetch evaluation,
//! the Marschner–Lobb accuracy study, resampling and bad input.

use std::sync::Arc;

use tessera::grid::{marschner_lobb, Grid, Outside, Reconstruction, SampleOptions};
use tessera::recon::accuracy::{marschner_lobb_study, STUDY_KERNELS};
use tessera::recon::{resample, Evaluation, Geometry, Kernel, Sampler, SamplerOptions};

fn sampled(
    dims: [usize; 3],
    origin: [f64; 3],
    spacing: [f64; 3],
    f: impl Fn([f64; 3]) -> f64,
) -> Arc<Grid> {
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
    Arc::new(Grid::new(dims, origin, spacing, v).unwrap())
}

fn random_points(n: usize, lo: [f64; 3], hi: [f64; 3], seed: u64) -> Vec<[f64; 3]> {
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

const INTERPOLATING: [Kernel; 6] = [
    Kernel::Nearest,
    Kernel::Linear,
    Kernel::CATMULL_ROM,
    Kernel::Keys { v: -0.75 },
    Kernel::CATMULL_ROM_BC,
    Kernel::InterpolatingBSpline,
];

#[test]
fn interpolating_kernels_reproduce_the_samples() {
    let g = Arc::new(marschner_lobb(12).unwrap());
    for k in INTERPOLATING {
        let s = Sampler::new(g.clone(), k).unwrap();
        let mut worst: f64 = 0.0;
        for (i, j, kk) in [(0, 0, 0), (11, 11, 11), (3, 7, 5), (11, 0, 6), (5, 5, 0)] {
            let v = s
                .sample(g.position(i, j, kk), &SamplerOptions::default())
                .unwrap()
                .value;
            worst = worst.max((v as f64 - g.value(i, j, kk) as f64).abs());
        }
        // Exact for the direct sums of interpolating weights (0/1); the prefiltered
        // B-spline goes through f32 coefficients: a few ulp of values ≤ 1.
        let tol = if k == Kernel::InterpolatingBSpline {
            1e-6
        } else {
            0.0
        };
        assert!(worst <= tol, "{k:?}: {worst}");
    }
    // The approximating B-spline does not interpolate.
    let s = Sampler::new(g.clone(), Kernel::B_SPLINE).unwrap();
    let v = s
        .sample(g.position(5, 5, 5), &SamplerOptions::default())
        .unwrap()
        .value;
    assert!((v - g.value(5, 5, 5)).abs() > 1e-3);
}

#[test]
fn cubic_kernels_reproduce_low_order_polynomials() {
    // Catmull-Rom reproduces quadratics, the interpolating B-spline cubics (away
    // from the border, where the mirror condition is felt: |z|^k < 1e-9 after 16
    // samples); gradients exactly too.
    let (dims, origin, spacing) = ([40, 36, 38], [-2.0, 1.0, 0.5], [0.1, 0.12, 0.09]);
    let quad =
        |p: [f64; 3]| 0.3 + p[0] - 0.5 * p[1] * p[1] + 0.25 * p[0] * p[2] + 0.1 * p[2] * p[2];
    let cubic = |p: [f64; 3]| quad(p) + 0.2 * p[0] * p[0] * p[0] - 0.1 * p[0] * p[1] * p[2];
    let grad = |p: [f64; 3], c: f64| {
        [
            1.0 + 0.25 * p[2] + c * (0.6 * p[0] * p[0] - 0.1 * p[1] * p[2]),
            -p[1] - c * 0.1 * p[0] * p[2],
            0.25 * p[0] + 0.2 * p[2] - c * 0.1 * p[0] * p[1],
        ]
    };
    for (kernel, f, c, margin) in [
        (
            Kernel::CATMULL_ROM,
            &quad as &dyn Fn([f64; 3]) -> f64,
            0.0,
            2,
        ),
        (Kernel::InterpolatingBSpline, &cubic, 1.0, 16),
    ] {
        let g = sampled(dims, origin, spacing, f);
        let s = Sampler::new(g.clone(), kernel).unwrap();
        let lo = std::array::from_fn(|a| origin[a] + margin as f64 * spacing[a]);
        let hi = std::array::from_fn(|a| origin[a] + (dims[a] - 1 - margin) as f64 * spacing[a]);
        for p in random_points(2000, lo, hi, 3) {
            let r = s.sample(p, &SamplerOptions::default()).unwrap();
            // f32 samples of values up to ~10: ~1e-6 absolute; derivatives divide
            // by spacing ~0.1 and sum 16–64 taps: ~1e-4.
            assert!(
                (r.value as f64 - f(p)).abs() < 5e-6,
                "{kernel:?} value at {p:?}"
            );
            for (a, e) in grad(p, c).iter().enumerate() {
                assert!(
                    (r.gradient[a] as f64 - e).abs() < 2e-4,
                    "{kernel:?} ∂{a} at {p:?}: {} vs {}",
                    r.gradient[a],
                    e
                );
            }
        }
    }
}

#[test]
fn gradient_and_hessian_match_finite_differences() {
    let g = Arc::new(marschner_lobb(21).unwrap());
    let h = 1e-4;
    let o = SamplerOptions::default();
    for kernel in [
        Kernel::CATMULL_ROM,
        Kernel::MITCHELL,
        Kernel::B_SPLINE,
        Kernel::InterpolatingBSpline,
    ] {
        let s = Sampler::new(g.clone(), kernel).unwrap();
        for p in random_points(100, [-0.9; 3], [0.9; 3], 9) {
            let r = s.sample(p, &o).unwrap();
            for a in 0..3 {
                let (mut pl, mut ph) = (p, p);
                pl[a] -= h;
                ph[a] += h;
                let (rl, rh) = (s.sample(pl, &o).unwrap(), s.sample(ph, &o).unwrap());
                let fd = (rh.value as f64 - rl.value as f64) / (2.0 * h);
                // f32 values (ulp 6e-8) over 2h: ~1e-3 of noise.
                assert!(
                    (fd - r.gradient[a] as f64).abs() < 3e-3,
                    "{kernel:?} ∂{a} {p:?}: {fd} vs {}",
                    r.gradient[a]
                );
                if kernel.is_c2() {
                    for b in 0..3 {
                        let idx = [[0, 1, 2], [1, 3, 4], [2, 4, 5]][a][b];
                        let fd = (rh.gradient[b] as f64 - rl.gradient[b] as f64) / (2.0 * h);
                        // Gradients ~10 in f32 (ulp 1e-6) over 2h: ~1e-2 of noise.
                        assert!(
                            (fd - r.hessian[idx] as f64).abs() < 0.05,
                            "{kernel:?} H{a}{b} {p:?}: {fd} vs {}",
                            r.hessian[idx]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn lower_dimensions_ignore_single_sample_axes() {
    // A 2D image equals the z = const slice of its extrusion, for every kernel.
    let f = |p: [f64; 3]| (3.0 * p[0]).sin() * (2.0 * p[1]).cos();
    let img = sampled([17, 13, 1], [0.0; 3], [0.1, 0.15, 1.0], f);
    let vol = sampled([17, 13, 6], [0.0, 0.0, -2.0], [0.1, 0.15, 1.0], f);
    let line = sampled([17, 1, 1], [0.0; 3], [0.1, 1.0, 1.0], |p| {
        f([p[0], 0.0, 0.0])
    });
    for kernel in STUDY_KERNELS {
        let (si, sv, sl) = (
            Sampler::new(img.clone(), kernel).unwrap(),
            Sampler::new(vol.clone(), kernel).unwrap(),
            Sampler::new(line.clone(), kernel).unwrap(),
        );
        for p in random_points(200, [0.0; 2 + 1], [1.6, 1.8, 0.0], 4) {
            let a = si.sample(p, &SamplerOptions::default()).unwrap();
            let b = sv
                .sample([p[0], p[1], 1.0], &SamplerOptions::default())
                .unwrap();
            assert!((a.value - b.value).abs() < 1e-6, "{kernel:?} {p:?}");
            assert!(
                (a.gradient[0] - b.gradient[0]).abs() < 1e-4
                    && (a.gradient[1] - b.gradient[1]).abs() < 1e-4
            );
            assert_eq!(a.gradient[2], 0.0);
            assert!(a.inside);
            // On the row y = 0 an interpolating kernel reduces to the 1D line.
            if !kernel.is_interpolating() {
                continue;
            }
            let c = sl
                .sample([p[0], 0.0, 0.0], &SamplerOptions::default())
                .unwrap();
            let d = si
                .sample([p[0], 0.0, 0.0], &SamplerOptions::default())
                .unwrap();
            assert!(
                (c.value - d.value).abs() < 1e-6 && (c.gradient[0] - d.gradient[0]).abs() < 1e-4,
                "{kernel:?} 1D"
            );
        }
    }
}

#[test]
fn linear_kernel_matches_the_grid_trilinear_sampler() {
    let g = Arc::new(marschner_lobb(19).unwrap());
    let s = Sampler::new(g.clone(), Kernel::Linear).unwrap();
    let n = Sampler::new(g.clone(), Kernel::Nearest).unwrap();
    for p in random_points(2000, [-1.2; 3], [1.2; 3], 5) {
        let a = s.sample(p, &SamplerOptions::default()).unwrap();
        let b = g.sample(p, &SampleOptions::default()).unwrap();
        assert!(
            (a.value - b.value).abs() < 1e-6 && a.inside == b.inside,
            "{p:?}"
        );
        for ax in 0..3 {
            assert!((a.gradient[ax] - b.gradient[ax]).abs() < 1e-4, "{p:?}");
        }
        let nearest = SampleOptions {
            reconstruction: Reconstruction::Nearest,
            ..Default::default()
        };
        assert_eq!(
            n.sample(p, &SamplerOptions::default()).unwrap().value,
            g.sample(p, &nearest).unwrap().value
        );
    }
}

#[test]
fn two_fetches_per_axis_is_exact_only_where_weight_pairs_keep_their_sign() {
    let g = Arc::new(marschner_lobb(24).unwrap());
    let direct = SamplerOptions::default();
    let fetch = |e| SamplerOptions {
        evaluation: e,
        ..Default::default()
    };
    let pts = random_points(3000, [-0.95; 3], [0.95; 3], 6);
    let max_diff = |k: Kernel, e: Evaluation| {
        let s = Sampler::new(g.clone(), k).unwrap();
        pts.iter()
            .map(|&p| {
                let (a, b) = (
                    s.sample(p, &direct).unwrap(),
                    s.sample(p, &fetch(e)).unwrap(),
                );
                let dg = (0..3)
                    .map(|i| (a.gradient[i] - b.gradient[i]).abs() as f64 * g.spacing()[0])
                    .fold(0.0, f64::max);
                (a.value - b.value).abs().max(dg as f32) as f64
            })
            .fold(0.0, f64::max)
    };
    // Valid: equal to f32 rounding of the fetch blends (values ≤ 1; gradients
    // compared per voxel).
    for k in [
        Kernel::B_SPLINE,
        Kernel::NOTCH,
        Kernel::InterpolatingBSpline,
    ] {
        let d = max_diff(k, Evaluation::TwoFetchesPerAxis);
        assert!(d < 2e-6, "{k:?}: {d}");
    }
    // Invalid for Catmull-Rom and Mitchell: the clamped offsets give visibly
    // wrong values (a₀ = 1.125 at α = ½ for Catmull-Rom).
    for k in [Kernel::CATMULL_ROM, Kernel::MITCHELL] {
        let d = max_diff(k, Evaluation::TwoFetchesPerAxis);
        assert!(
            d > 1e-3,
            "{k:?}: two fetches per axis should fail, max diff {d}"
        );
    }
    // The exact alternative (3 fetches per axis where needed) matches for all.
    for k in STUDY_KERNELS {
        let d = max_diff(k, Evaluation::LinearFetch);
        assert!(d < 2e-6, "{k:?} linear fetch: {d}");
    }
    // Fetch counts: 8 for the B-spline, 27 for Catmull-Rom at α = ½.
    use tessera::recon::linear_fetch::fetch_count;
    assert_eq!(
        fetch_count(&Kernel::B_SPLINE, [0.5; 3], Evaluation::LinearFetch),
        8
    );
    assert_eq!(
        fetch_count(&Kernel::CATMULL_ROM, [0.5; 3], Evaluation::LinearFetch),
        27
    );
    assert_eq!(
        fetch_count(
            &Kernel::CATMULL_ROM,
            [0.5; 3],
            Evaluation::TwoFetchesPerAxis
        ),
        8
    );
}

#[test]
fn marschner_lobb_study_ordering_and_figures() {
    let rows = marschner_lobb_study(41, 100_000).unwrap();
    let by = |k: Kernel| rows.iter().find(|r| r.kernel == k).unwrap();
    let (bs, cr, tl, nn) = (
        by(Kernel::InterpolatingBSpline),
        by(Kernel::CATMULL_ROM),
        by(Kernel::Linear),
        by(Kernel::Nearest),
    );
    assert!(
        bs.value_rms < cr.value_rms && cr.value_rms < tl.value_rms && tl.value_rms < nn.value_rms
    );
    // Measured on 100,000 interior points (see the demo's table); ±10 %.
    let expected = [
        (Kernel::Nearest, 0.04878, 3.557),
        (Kernel::Linear, 0.03412, 2.232),
        (Kernel::CATMULL_ROM, 0.02478, 1.652),
        (Kernel::MITCHELL, 0.03101, 1.829),
        (Kernel::NOTCH, 0.05697, 3.070),
        (Kernel::B_SPLINE, 0.04644, 2.536),
        (Kernel::InterpolatingBSpline, 0.01617, 1.059),
    ];
    for (k, v, g) in expected {
        let r = by(k);
        assert!(
            (r.value_rms / v - 1.0).abs() < 0.1,
            "{k:?} value RMS {}",
            r.value_rms
        );
        assert!(
            (r.gradient_rms / g - 1.0).abs() < 0.1,
            "{k:?} gradient RMS {}",
            r.gradient_rms
        );
    }
}

#[test]
fn resampling() {
    let g = Arc::new(marschner_lobb(21).unwrap());
    // Onto itself with an interpolating kernel: the samples come back.
    let s = Sampler::new(g.clone(), Kernel::CATMULL_ROM).unwrap();
    let same = resample(&s, &Geometry::of(&g), &SamplerOptions::default()).unwrap();
    assert_eq!(same.values(), g.values());
    // Upsampled linearly: equal to trilinear sampling at the new vertices.
    let lin = Sampler::new(g.clone(), Kernel::Linear).unwrap();
    let geo = Geometry::covering(&g, [41, 33, 27]);
    let up = resample(&lin, &geo, &SamplerOptions::default()).unwrap();
    assert_eq!(up.dims(), [41, 33, 27]);
    for (i, j, k) in [(0, 0, 0), (40, 32, 26), (7, 19, 3)] {
        let p = up.position(i, j, k);
        let e = g.sample(p, &SampleOptions::default()).unwrap().value;
        assert!((up.value(i, j, k) - e).abs() < 1e-6);
    }
    let report = SamplerOptions {
        outside: Outside::Report,
        ..Default::default()
    };
    assert!(resample(&lin, &geo, &report).is_err());
}

#[test]
fn bad_input_is_rejected() {
    let small = Arc::new(Grid::new([3, 5, 5], [0.0; 3], [1.0; 3], vec![0.0; 75]).unwrap());
    let e = Sampler::new(small.clone(), Kernel::CATMULL_ROM).unwrap_err();
    assert!(e.message.contains("axis 0 has 3 samples"), "{}", e.message);
    assert!(Sampler::new(small.clone(), Kernel::Linear).is_ok());
    assert!(Sampler::new(small.clone(), Kernel::Keys { v: f64::NAN }).is_err());
    let g = Arc::new(marschner_lobb(8).unwrap());
    let s = Sampler::new(g.clone(), Kernel::CATMULL_ROM).unwrap();
    assert!(s
        .sample([0.0, f64::NAN, 0.0], &SamplerOptions::default())
        .is_err());
    let pts = vec![[0.0; 3]; 4];
    let mut v = vec![0.0; 4];
    let mut h = vec![[0.0; 6]; 4];
    let e = s
        .sample_batch(
            &pts,
            &SamplerOptions::default(),
            &mut v,
            None,
            Some(&mut h),
            None,
        )
        .unwrap_err();
    assert!(e.message.contains("C²"), "{}", e.message);
    let mut bad = pts.clone();
    bad[2][0] = f64::INFINITY;
    let mut v = vec![7.0; 4];
    assert!(s
        .sample_batch(&bad, &SamplerOptions::default(), &mut v, None, None, None)
        .is_err());
    assert_eq!(v, [7.0; 4]);
}

#[test]
fn batches_are_bit_identical_for_any_thread_count() {
    let g = Arc::new(marschner_lobb(30).unwrap());
    let s = Sampler::new(g, Kernel::InterpolatingBSpline).unwrap();
    let pts = random_points(20_000, [-1.1; 3], [1.1; 3], 8);
    let run = |t| {
        tessera::parallel::set_num_threads(t).unwrap();
        let mut v = vec![0.0; pts.len()];
        let mut h = vec![[0.0; 6]; pts.len()];
        s.sample_batch(
            &pts,
            &SamplerOptions::default(),
            &mut v,
            None,
            Some(&mut h),
            None,
        )
        .unwrap();
        (
            v.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            h.iter().map(|x| x.map(f32::to_bits)).collect::<Vec<_>>(),
        )
    };
    let one = run(1);
    assert!(one == run(3));
    tessera::parallel::set_num_threads(0).unwrap();
}

/// Resampling reports its rows (the last report is 1), gives the same grid
/// with a callback as without, and stops with `Cancelled` when asked.
#[test]
fn resampling_reports_progress_and_can_be_cancelled() {
    let sampler = Sampler::new(Arc::new(marschner_lobb(9).unwrap()), Kernel::CATMULL_ROM).unwrap();
    let target = Geometry::covering(sampler.grid(), [12, 10, 8]);
    let options = SamplerOptions::default();
    let last = std::sync::Mutex::new(0.0);
    let record = |f: f64| {
        *last.lock().unwrap() = f;
        true
    };
    let with =
        tessera::recon::resample_with_progress(&sampler, &target, &options, Some(&record)).unwrap();
    assert_eq!(*last.lock().unwrap(), 1.0);
    assert_eq!(with, resample(&sampler, &target, &options).unwrap());
    let stop = |_: f64| false;
    let e = tessera::recon::resample_with_progress(&sampler, &target, &options, Some(&stop))
        .err()
        .map(|e| e.kind);
    assert_eq!(e, Some(tessera::ErrorKind::Cancelled));
}
