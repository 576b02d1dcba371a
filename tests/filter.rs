//! Filters against ground truth: brute-force 3D convolution, linear ramps,
//! the analytic Marschner–Lobb gradient, reconstruction kernels at vertices.

use std::sync::Arc;

use tessera::filter::{
    convolve_separable, gaussian, gaussian_kernel, gradient, gradient_into, gradient_magnitude,
    Border, GaussianOptions, GradientOperator, Kernel1d, SigmaUnits,
};
use tessera::grid::{marschner_lobb, Grid, MarschnerLobb};
use tessera::recon::{Kernel, Sampler, SamplerOptions};
use tessera::ErrorKind;

const OPERATORS: [GradientOperator; 5] = [
    GradientOperator::CentralDifference,
    GradientOperator::Sobel44,
    GradientOperator::Sobel32,
    GradientOperator::VtkSobel,
    GradientOperator::BSpline,
];

/// A small volume of reproducible pseudo-random values in [0, 1).
fn noise(dims: [usize; 3], spacing: [f64; 3]) -> Grid {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let values = (0..dims.iter().product::<usize>())
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 40) as f32 / (1u64 << 24) as f32
        })
        .collect();
    Grid::new(dims, [0.5, -1.0, 2.0], spacing, values).unwrap()
}

/// Direct 3D convolution with the tensor product of `k`, border by `border`.
fn brute_force(g: &Grid, k: &[Vec<f64>; 3], border: Border) -> Vec<f64> {
    let d = g.dims();
    let mut out = vec![0.0; g.len()];
    for z in 0..d[2] {
        for y in 0..d[1] {
            for x in 0..d[0] {
                let (mut sum, mut wsum, mut full) = (0.0, 0.0, 0.0);
                for (c, &wz) in k[2].iter().enumerate() {
                    for (b, &wy) in k[1].iter().enumerate() {
                        for (a, &wx) in k[0].iter().enumerate() {
                            let w = wx * wy * wz;
                            full += w;
                            let at = |p: usize, t: usize, kk: &Vec<f64>, n: usize| {
                                border.index((p + t) as isize - (kk.len() / 2) as isize, n)
                            };
                            match (
                                at(x, a, &k[0], d[0]),
                                at(y, b, &k[1], d[1]),
                                at(z, c, &k[2], d[2]),
                            ) {
                                (Some(i), Some(j), Some(l)) => {
                                    sum += w * g.value(i, j, l) as f64;
                                    wsum += w;
                                }
                                _ => sum += w * border.constant() as f64,
                            }
                        }
                    }
                }
                out[g.index(x, y, z)] = if border == Border::Renormalize {
                    sum * full / wsum
                } else {
                    sum
                };
            }
        }
    }
    out
}

#[test]
fn separable_convolution_matches_brute_force() {
    let g = noise([11, 7, 9], [1.0; 3]);
    let k = [
        vec![0.1, 0.2, 0.4, 0.2, 0.1],
        vec![-0.5, 0.0, 0.5],
        vec![0.25, 0.5, 0.25, 0.3, 0.05, 0.1, 0.2],
    ];
    let kernels = k.clone().map(|w| Kernel1d::new(w).unwrap());
    for border in [Border::Clamp, Border::Mirror, Border::Constant(0.7)] {
        let got = convolve_separable(&g, &kernels, border, None).unwrap();
        let want = brute_force(&g, &k, border);
        let err = got
            .values()
            .iter()
            .zip(&want)
            .map(|(&a, &b)| (a as f64 - b).abs())
            .fold(0.0, f64::max);
        // f32 passes with ≤ 7 taps of |w| ≤ 0.5 on values < 1: a few 1e-7.
        assert!(err < 2e-6, "{border:?}: max error {err}");
    }
    // Renormalisation needs non-negative weights: smooth on every axis.
    let k = [
        vec![0.1, 0.2, 0.4, 0.2, 0.1],
        vec![0.3, 0.4, 0.3],
        vec![0.05, 0.1, 0.2, 0.3, 0.2, 0.1, 0.05],
    ];
    let kernels = k.clone().map(|w| Kernel1d::new(w).unwrap());
    let got = convolve_separable(&g, &kernels, Border::Renormalize, None).unwrap();
    let want = brute_force(&g, &k, Border::Renormalize);
    for (&a, &b) in got.values().iter().zip(&want) {
        assert!((a as f64 - b).abs() < 2e-6, "{a} vs {b}");
    }
}

#[test]
fn gaussian_matches_brute_force_and_units() {
    let g = noise([14, 9, 12], [0.5, 1.0, 2.0]);
    let sigma = [1.6, 1.6, 3.0];
    let o = GaussianOptions::default();
    let got = gaussian(&g, sigma, &o, None).unwrap();
    let k = [0, 1, 2].map(|a| {
        gaussian_kernel(sigma[a], 3.0, 100)
            .unwrap()
            .weights()
            .to_vec()
    });
    let want = brute_force(&g, &k, Border::Renormalize);
    for (&a, &b) in got.values().iter().zip(&want) {
        assert!((a as f64 - b).abs() < 1e-6, "{a} vs {b}");
    }
    // World units: σ divided by the spacing of each axis.
    let world = GaussianOptions {
        units: SigmaUnits::World,
        ..o
    };
    let w = gaussian(&g, [0.8, 1.6, 6.0], &world, None).unwrap();
    assert_eq!(w.values(), got.values());
    assert_eq!(w.spacing(), g.spacing());
    // A constant volume stays constant with every border (constant = same value).
    let c = Grid::new([9, 8, 7], [0.0; 3], [1.0; 3], vec![0.25; 504]).unwrap();
    for border in [
        Border::Clamp,
        Border::Mirror,
        Border::Renormalize,
        Border::Constant(0.25),
    ] {
        let s = gaussian(&c, [2.0; 3], &GaussianOptions { border, ..o }, None).unwrap();
        for &v in s.values() {
            assert!((v - 0.25).abs() < 1e-6, "{border:?}: {v}");
        }
    }
    // A 2D image (one z-slice) is smoothed in x and y only.
    let flat = noise([10, 10, 1], [1.0; 3]);
    let s = gaussian(&flat, [1.0; 3], &o, None).unwrap();
    assert_eq!(s.dims(), [10, 10, 1]);
}

#[test]
fn deterministic_for_any_thread_count() {
    let g = noise([33, 20, 17], [1.0; 3]);
    let run = |threads| {
        tessera::parallel::set_num_threads(threads).unwrap();
        let s = gaussian(&g, [2.0, 1.0, 1.5], &GaussianOptions::default(), None).unwrap();
        let d = gradient(&g, GradientOperator::Sobel44, Border::Clamp, None).unwrap();
        (s.into_values(), d)
    };
    let one = run(1);
    let three = run(3);
    tessera::parallel::set_num_threads(0).unwrap();
    assert!(one
        .0
        .iter()
        .zip(&three.0)
        .all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(one
        .1
        .iter()
        .zip(&three.1)
        .all(|(a, b)| (0..3).all(|c| a[c].to_bits() == b[c].to_bits())));
}

#[test]
fn every_operator_is_exact_on_a_linear_ramp() {
    let n = 24;
    let spacing = [0.5, 1.25, 2.0];
    let slope = [0.3, -1.1, 0.45];
    let values = (0..n * n * n)
        .map(|idx| {
            let (i, j, k) = (idx % n, (idx / n) % n, idx / (n * n));
            (slope[0] * i as f64 * spacing[0]
                + slope[1] * j as f64 * spacing[1]
                + slope[2] * k as f64 * spacing[2]) as f32
        })
        .collect();
    let g = Grid::new([n; 3], [0.0; 3], spacing, values).unwrap();
    for op in OPERATORS {
        let d = gradient(&g, op, Border::Clamp, None).unwrap();
        // The B-spline coefficients of a ramp differ from it near the mirrored
        // border by |√3 − 2|^k: look 10 samples inside.
        let m = if op == GradientOperator::BSpline {
            10
        } else {
            1
        };
        let gain = if op == GradientOperator::VtkSobel {
            0.060445 * 2.0 * 8.344
        } else {
            1.0
        };
        for k in m..n - m {
            for j in m..n - m {
                for i in m..n - m {
                    let v = d[g.index(i, j, k)];
                    for a in 0..3 {
                        let want = slope[a] * gain;
                        assert!(
                            (v[a] as f64 - want).abs() < 2e-5,
                            "{op:?} ({i},{j},{k}) axis {a}: {} vs {want}",
                            v[a]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn marschner_lobb_gradient_error_per_operator() {
    let n = 41;
    let g = marschner_lobb(n).unwrap();
    let ml = MarschnerLobb::default();
    // RMS |∇ − ∇ρ| over the interior vertices (the border layer excluded),
    // measured once; each must stay within ±10 %.
    let expected = [
        (GradientOperator::CentralDifference, 2.4906),
        (GradientOperator::Sobel44, 2.9950),
        (GradientOperator::Sobel32, 3.0552),
        (GradientOperator::VtkSobel, 3.0784),
        (GradientOperator::BSpline, 1.5565),
    ];
    for (op, want) in expected {
        let d = gradient(&g, op, Border::Clamp, None).unwrap();
        let (mut sum, mut count, mut norm) = (0.0, 0usize, 0.0);
        for k in 1..n - 1 {
            for j in 1..n - 1 {
                for i in 1..n - 1 {
                    let exact = ml.gradient(g.position(i, j, k));
                    let v = d[g.index(i, j, k)];
                    sum += (0..3)
                        .map(|a| (v[a] as f64 - exact[a]).powi(2))
                        .sum::<f64>();
                    norm += exact.iter().map(|e| e * e).sum::<f64>();
                    count += 1;
                }
            }
        }
        let rms = (sum / count as f64).sqrt();
        let norm = (norm / count as f64).sqrt();
        println!("{op:?}: RMS gradient error {rms:.5} (RMS |∇ρ| {norm:.5})");
        assert!(
            (rms - want).abs() <= 0.1 * want,
            "{op:?}: RMS {rms} vs {want}"
        );
    }
}

#[test]
fn keys_and_bspline_gradients_at_vertices() {
    // Catmull-Rom at a vertex: value weights (0, 1, 0, 0), derivative weights
    // (−½, 0, ½, 0): the tensor-product gradient is the central difference.
    assert_eq!(Kernel::CATMULL_ROM.weights(0.0), [0.0, 1.0, 0.0, 0.0]);
    assert_eq!(
        Kernel::CATMULL_ROM.derivative_weights(0.0),
        [-0.5, 0.0, 0.5, 0.0]
    );
    let g = Arc::new(noise([9, 8, 10], [0.5, 1.0, 2.0]));
    let o = SamplerOptions::default();
    for (kernel, op) in [
        (Kernel::CATMULL_ROM, GradientOperator::CentralDifference),
        (Kernel::InterpolatingBSpline, GradientOperator::BSpline),
    ] {
        let s = Sampler::new(g.clone(), kernel).unwrap();
        let d = gradient(&g, op, Border::Clamp, None).unwrap();
        let [nx, ny, nz] = g.dims();
        for k in 1..nz - 1 {
            for j in 1..ny - 1 {
                for i in 1..nx - 1 {
                    let want = s.sample(g.position(i, j, k), &o).unwrap().gradient;
                    let got = d[g.index(i, j, k)];
                    for a in 0..3 {
                        assert!(
                            (got[a] - want[a]).abs() < 2e-5,
                            "{op:?} ({i},{j},{k}) axis {a}: {} vs {}",
                            got[a],
                            want[a]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn gradient_magnitude_and_caller_buffer() {
    let g = noise([6, 5, 4], [1.0, 2.0, 0.5]);
    let d = gradient(&g, GradientOperator::Sobel32, Border::Mirror, None).unwrap();
    let m = gradient_magnitude(&g, GradientOperator::Sobel32, Border::Mirror, None).unwrap();
    for (v, &mag) in d.iter().zip(m.values()) {
        assert_eq!(mag, (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt());
    }
    let mut buf = vec![[9.0f32; 3]; g.len() + 2];
    gradient_into(
        &g,
        GradientOperator::Sobel32,
        Border::Mirror,
        &mut buf,
        None,
    )
    .unwrap();
    assert_eq!(&buf[..g.len()], &d[..]);
    assert_eq!(buf[g.len()], [9.0; 3]);
}

#[test]
fn bad_input_is_rejected() {
    let g = noise([6, 5, 4], [1.0; 3]);
    let o = GaussianOptions::default();
    for sigma in [[0.0, 1.0, 1.0], [1.0, -1.0, 1.0], [1.0, 1.0, f64::NAN]] {
        let e = gaussian(&g, sigma, &o, None).unwrap_err();
        assert_eq!(e.kind, ErrorKind::InvalidArgument);
        assert!(e.message.contains("sigma"), "{}", e.message);
    }
    // Radius ⌊3·2⌋ = 6 on an axis of 5 samples: more than 2n + 1 taps.
    let e = gaussian(&g, [1.0, 2.0, 1.0], &o, None).unwrap_err();
    assert!(e.message.contains("axis 1"), "{}", e.message);
    let bad_factor = GaussianOptions {
        radius_factor: f64::INFINITY,
        ..o
    };
    assert!(gaussian(&g, [1.0; 3], &bad_factor, None).is_err());
    assert!(Kernel1d::new(vec![0.5, 0.5]).is_err());
    let long = Kernel1d::new(vec![0.1; 15]).unwrap();
    let id = Kernel1d::identity();
    assert!(convolve_separable(&g, &[long, id.clone(), id.clone()], Border::Clamp, None).is_err());
    let deriv = Kernel1d::new(vec![-0.5, 0.0, 0.5]).unwrap();
    assert!(convolve_separable(&g, &[deriv, id.clone(), id], Border::Renormalize, None).is_err());
    let mut small = vec![[0.0f32; 3]; g.len() - 1];
    let e = gradient_into(
        &g,
        GradientOperator::Sobel44,
        Border::Clamp,
        &mut small,
        None,
    )
    .unwrap_err();
    assert!(e.message.contains("buffer"), "{}", e.message);
    assert!(small.iter().all(|v| *v == [0.0; 3]));
    assert!(gradient(&g, GradientOperator::Sobel44, Border::Renormalize, None).is_err());
}

#[test]
fn progress_reports_and_cancels() {
    let g = noise([8, 8, 40], [1.0; 3]);
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let cancel = |f: f64| {
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        f < 0.3
    };
    let e = gaussian(&g, [1.0; 3], &GaussianOptions::default(), Some(&cancel)).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Cancelled);
    let e = gradient(
        &g,
        GradientOperator::CentralDifference,
        Border::Clamp,
        Some(&cancel),
    )
    .unwrap_err();
    assert_eq!(e.kind, ErrorKind::Cancelled);
    let last = std::sync::Mutex::new(0.0);
    let track = |f: f64| {
        *last.lock().unwrap() = f;
        true
    };
    gaussian(&g, [1.0; 3], &GaussianOptions::default(), Some(&track)).unwrap();
    assert_eq!(*last.lock().unwrap(), 1.0);
    assert!(calls.load(std::sync::atomic::Ordering::Relaxed) > 0);
}

/// Direct evaluation of the 3×3×3 stencil (mask centre, edge, corner; factor).
fn stencil_reference(g: &Grid, mask: [f64; 3], factor: f64, border: Border) -> Vec<[f64; 3]> {
    let d = g.dims();
    let at = |p: [isize; 3]| -> f64 {
        match (
            border.index(p[0], d[0]),
            border.index(p[1], d[1]),
            border.index(p[2], d[2]),
        ) {
            (Some(i), Some(j), Some(k)) => g.value(i, j, k) as f64,
            _ => border.constant() as f64,
        }
    };
    let weight = |a: isize, b: isize| mask[2 - ((a == 0) as usize + (b == 0) as usize)];
    let mut out = vec![[0.0; 3]; g.len()];
    for k in 0..d[2] {
        for j in 0..d[1] {
            for i in 0..d[0] {
                let c = [i as isize, j as isize, k as isize];
                for axis in 0..3 {
                    let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                    let mut sum = 0.0;
                    for a in -1..=1 {
                        for b in -1..=1 {
                            let (mut hi, mut lo) = (c, c);
                            hi[axis] += 1;
                            lo[axis] -= 1;
                            for p in [&mut hi, &mut lo] {
                                p[u] += a;
                                p[v] += b;
                            }
                            sum += weight(a, b) * (at(hi) - at(lo));
                        }
                    }
                    out[g.index(i, j, k)][axis] = sum * factor / g.spacing()[axis];
                }
            }
        }
    }
    out
}

#[test]
fn stencils_match_direct_evaluation_for_every_border() {
    let g = noise([7, 6, 5], [0.5, 1.0, 2.0]);
    let cases = [
        (GradientOperator::CentralDifference, [1.0, 0.0, 0.0], 0.5),
        (GradientOperator::Sobel44, [6.0, 3.0, 1.0], 1.0 / 44.0),
        (GradientOperator::Sobel32, [4.0, 2.0, 1.0], 1.0 / 32.0),
        (GradientOperator::VtkSobel, [2.0, 1.0, 0.586], 0.060445),
    ];
    for (op, mask, factor) in cases {
        for border in [Border::Clamp, Border::Mirror, Border::Constant(0.4)] {
            let got = gradient(&g, op, border, None).unwrap();
            let want = stencil_reference(&g, mask, factor, border);
            for (a, b) in got.iter().zip(&want) {
                for c in 0..3 {
                    assert!(
                        (a[c] as f64 - b[c]).abs() < 1e-5,
                        "{op:?} {border:?}: {a:?} vs {b:?}"
                    );
                }
            }
        }
    }
}
