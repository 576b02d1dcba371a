use super::volume::Volume;
use super::*;
use crate::grid::marschner_lobb;
use crate::render::{Camera, Filter, Projection};
use crate::surface::SurfaceMesh;

const FILTERS: [Filter; 3] = [Filter::Linear, Filter::CubicBSpline, Filter::CatmullRom];

fn grid_from(dims: [usize; 3], f: impl Fn([f64; 3]) -> f64) -> Grid {
    let mut v = Vec::new();
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                v.push(f([i as f64, j as f64, k as f64]) as f32);
            }
        }
    }
    Grid::new(dims, [0.0; 3], [1.0; 3], v).unwrap()
}

/// An orthographic camera looking down −z at (x, y), the image `height`
/// world units tall.
fn down_z(x: f64, y: f64, z: f64, height: f64) -> Camera {
    Camera {
        eye: [x, y, z],
        target: [x, y, 0.0],
        up: [0.0, 1.0, 0.0],
        projection: Projection::Orthographic { height },
    }
}

fn params(grid: &Grid, camera: Camera, size: usize) -> VolumeRender {
    let mut p = VolumeRender::new(camera, grid).unwrap();
    p.width = size;
    p.height = size;
    p
}

/// A camera looking at Marschner–Lobb's [−1, 1]³ from an oblique direction.
fn ml_camera() -> Camera {
    Camera {
        eye: [2.2, 1.4, 2.6],
        target: [0.0; 3],
        up: [0.0, 0.0, 1.0],
        projection: Projection::Perspective {
            fov_y_degrees: 40.0,
        },
    }
}

/// A narrow opacity peak at 0.5 (half width 0.04) in a colour ramp: the
/// transfer function that point sampling resolves worst.
fn spike() -> TransferFunction {
    let rgba = (0..256)
        .map(|k| {
            let x = k as f32 / 255.0;
            let a = 0.8 * (-((x - 0.5) / 0.04).powi(2)).exp();
            [x, 1.0 - x, 0.5, a]
        })
        .collect();
    TransferFunction::new(rgba, [0.0, 1.0]).unwrap()
}

/// A `size` × `size` render of `grid` through [`ml_camera`] with the
/// [`spike`] transfer function and no early ray termination.
fn spike_params(grid: &Grid, size: usize) -> VolumeRender {
    let mut p = params(grid, ml_camera(), size);
    p.tf = spike();
    p.early_termination = 1.0;
    p
}

fn constant_slab(alpha: f32) -> (Grid, VolumeRender) {
    // 8 voxels thick along z, the orthographic rays along −z.
    let grid = grid_from([4, 4, 9], |_| 0.5);
    let mut p = params(&grid, down_z(1.5, 1.5, 20.0, 2.0), 4);
    p.tf = TransferFunction::new(vec![[1.0, 1.0, 1.0, alpha]; 2], [0.0, 1.0]).unwrap();
    p.early_termination = 1.0;
    p.background = [0.0; 4];
    (grid, p)
}

/// Checks that every pixel of a render of [`constant_slab`]`(alpha)` has
/// the slab's opacity 1 − (1 − α)⁸ within `tol`.
fn assert_slab_opacity(img: &Image, alpha: f32, tol: f64, what: &str) {
    let expected = 1.0 - (1.0 - alpha as f64).powi(8);
    for px in img.rgba.chunks(4) {
        assert!(
            (px[3] as f64 - expected).abs() < tol,
            "{what}: {} vs {expected}",
            px[3]
        );
    }
}

/// A constant slab d = 8 voxels thick has opacity 1 − (1 − α₀)^d for every
/// step, filter, pre-integration and shading choice (its gradient is zero).
#[test]
fn analytic_slab() {
    let alpha = 0.1f32;
    let (grid, mut p) = constant_slab(alpha);
    for step in [0.25, 0.5, 1.0] {
        for filter in FILTERS {
            for (pre, shading) in [(false, None), (true, None), (false, Some(Phong::default()))] {
                p.step = step;
                p.filter = filter;
                p.preintegrated = pre;
                p.shading = shading;
                p.gradients = Gradients::Precomputed;
                let img = render_volume(&grid, &p).unwrap();
                let what = format!("step {step} {filter:?} pre {pre}");
                assert_slab_opacity(&img, alpha, 1e-4, &what);
                for px in img.rgba.chunks(4) {
                    assert!((px[0] - px[3]).abs() < 1e-5, "white premultiplied");
                }
            }
        }
    }
}

/// An opaque quad half-way through the slab stops the rays there: the
/// volume (4 voxels, 1 − 0.9⁴) is composited over the quad's red.
#[test]
fn geometry_stops_rays() {
    let (grid, mut p) = constant_slab(0.1);
    p.step = 0.5;
    let quad = SurfaceMesh::from_faces(
        vec![
            [-1.0, -1.0, 4.0],
            [5.0, -1.0, 4.0],
            [5.0, 5.0, 4.0],
            [-1.0, 5.0, 4.0],
        ],
        [[0u32, 1, 2, 3]],
    )
    .unwrap();
    let mut m = MeshRender::new(p.camera);
    (m.width, m.height) = (4, 4);
    m.color = [1.0, 0.0, 0.0];
    m.phong = Phong {
        ambient: 1.0,
        diffuse: 0.0,
        specular: 0.0,
        shininess: 1.0,
    };
    let (under, depth) = render_mesh(&quad, &m).unwrap();
    assert!(depth.iter().all(|&d| d == 16.0), "{depth:?}");
    let img = render_volume_with_depth(&grid, &p, Some(&depth), Some(&under)).unwrap();
    let a = 1.0 - 0.9f32.powi(4);
    for px in img.rgba.chunks(4) {
        assert!((px[0] - (a + (1.0 - a))).abs() < 1e-5, "{px:?}");
        assert!(
            (px[1] - a).abs() < 1e-5 && (px[3] - 1.0).abs() < 1e-6,
            "{px:?}"
        );
    }
}

/// Pre-integrated and point-sampled DVR of Marschner–Lobb converge to the
/// same image as the step shrinks; at a coarse step pre-integration is the
/// closer to a fine reference.
#[test]
fn preintegration_converges() {
    let grid = marschner_lobb(33).unwrap();
    let p = spike_params(&grid, 48);
    let render = |step: f32, pre: bool| {
        let mut q = p.clone();
        (q.step, q.preintegrated) = (step, pre);
        render_volume(&grid, &q).unwrap()
    };
    let reference = render(1.0 / 32.0, false);
    let mut last = 0.0;
    for step in [2.0, 1.0, 0.5, 0.25, 0.125] {
        let (point, pre) = (render(step, false), render(step, true));
        let between = point.psnr(&pre);
        let (e_point, e_pre) = (point.psnr(&reference), pre.psnr(&reference));
        eprintln!("step {step}: pre vs point {between:.1} dB; vs reference: point {e_point:.1}, pre {e_pre:.1}");
        assert!(between > last, "PSNR rises as the step shrinks");
        last = between;
        if step == 2.0 {
            assert!(e_pre > e_point + 3.0);
        }
    }
    assert!(last > 40.0);
}

/// What pre-integration's assumption (the scalar linear along each
/// segment) costs with each filter: the error of pre-integrated and of
/// point-sampled DVR at a coarse step against a fine point-sampled
/// reference with the same filter (docs/render.md quotes the figures).
/// Pre-integration still wins with the cubic B-spline, whose scalar curves
/// within a segment, by no less than with trilinear, whose scalar kinks
/// at cell faces.
#[test]
fn preintegration_cost_by_filter() {
    let grid = marschner_lobb(25).unwrap();
    let p = spike_params(&grid, 32);
    let mut gains = Vec::new();
    for filter in [Filter::Linear, Filter::CubicBSpline] {
        let render = |step: f32, pre: bool| {
            let mut q = p.clone();
            (q.step, q.preintegrated, q.filter) = (step, pre, filter);
            render_volume(&grid, &q).unwrap()
        };
        let reference = render(1.0 / 16.0, false);
        for step in [1.0, 0.5] {
            let (e_point, e_pre) = (
                render(step, false).psnr(&reference),
                render(step, true).psnr(&reference),
            );
            eprintln!(
                "{filter:?} step {step}: point {e_point:.1} dB, pre-integrated {e_pre:.1} dB"
            );
            let margin = if step == 1.0 { 2.0 } else { 0.0 };
            assert!(e_pre > e_point + margin, "{filter:?} step {step}");
            gains.push(e_pre - e_point);
        }
    }
    assert!(
        gains[2] >= gains[0] - 1.0,
        "cubic gains as much as linear: {gains:?}"
    );
}

/// Every filter reproduces the samples at the voxels; the precomputed
/// gradient at a voxel is the central difference.
#[test]
fn filters_interpolate() {
    let grid = marschner_lobb(12).unwrap();
    for filter in FILTERS {
        let v = Volume::new(&grid, filter, true).unwrap();
        for (i, j, k) in [(0, 0, 0), (3, 5, 7), (11, 11, 11), (1, 10, 0), (6, 6, 6)] {
            let p = grid.position(i, j, k);
            let (s, r) = (grid.value(i, j, k), v.value(p));
            assert!((s - r).abs() < 1e-5, "{filter:?} ({i},{j},{k}): {r} vs {s}");
            let h = grid.spacing()[0];
            let cd = (grid.value(i, j, (k + 1).min(11)) - grid.value(i, j, k.saturating_sub(1)))
                as f64
                / (2.0 * h);
            assert!((v.gradient(p)[2] - cd).abs() < 1e-4, "{filter:?} gradient");
        }
    }
}

/// Cubic and linear filtering differ measurably on Marschner–Lobb, and the
/// cubic isosurface is the closer to that of a 4× denser sampling.
#[test]
fn cubic_differs_from_linear() {
    let coarse = marschner_lobb(33).unwrap();
    let fine = marschner_lobb(129).unwrap();
    let render = |grid: &Grid, filter: Filter, mode: Mode| {
        let mut p = params(grid, ml_camera(), 64);
        (p.filter, p.mode) = (filter, mode);
        p.tf = spike();
        render_volume(grid, &p).unwrap()
    };
    let dvr: Vec<Image> = FILTERS.map(|f| render(&coarse, f, Mode::Dvr)).into();
    let (lb, lc) = (dvr[0].psnr(&dvr[1]), dvr[0].psnr(&dvr[2]));
    eprintln!("DVR linear vs B-spline {lb:.1} dB, vs Catmull-Rom {lc:.1} dB");
    assert!(lb < 35.0 && lc < 37.0);
    let iso = Mode::Iso { value: 0.5 };
    let reference = render(&fine, Filter::CatmullRom, iso);
    let e: Vec<f64> = FILTERS
        .map(|f| render(&coarse, f, iso).psnr(&reference))
        .into();
    eprintln!(
        "iso 0.5 vs 129³: linear {:.1}, B-spline {:.1}, Catmull-Rom {:.1} dB",
        e[0], e[1], e[2]
    );
    assert!(e[1] > e[0] + 1.0 && e[2] > e[0] + 0.5);
}

/// MIP finds a plateau of 0.8 (planes z = 5, 6) above values ≤ 0.5; rays
/// that miss the box show the background.
#[test]
fn mip_known_maximum() {
    let grid = grid_from([8, 8, 12], |[x, y, z]| {
        if z == 5.0 || z == 6.0 {
            0.8
        } else {
            ((x * 7.0 + y * 13.0 + z * 3.0) % 11.0) / 22.0
        }
    });
    let mut p = params(&grid, down_z(3.5, 3.5, 30.0, 12.0), 16);
    p.mode = Mode::Mip;
    p.tf = TransferFunction::ramp(0.0, 1.0, 0.5, 256).unwrap();
    p.background = [0.0, 0.0, 0.2, 1.0];
    let img = render_volume(&grid, &p).unwrap();
    let c = p.tf.lookup(0.8);
    let want = [
        c[0] * c[3],
        c[1] * c[3],
        c[2] * c[3] + (1.0 - c[3]) * 0.2,
        1.0,
    ];
    let frame = p.camera.frame(16, 16).unwrap();
    let (mut hits, mut misses) = (0, 0);
    for (n, px) in img.rgba.chunks(4).enumerate() {
        let (o, _) = frame.ray(16, 16, n % 16, n / 16);
        let inside = (0.0..=7.0).contains(&o[0]) && (0.0..=7.0).contains(&o[1]);
        let w = if inside { want } else { [0.0, 0.0, 0.2, 1.0] };
        (hits, misses) = (hits + inside as usize, misses + !inside as usize);
        for k in 0..4 {
            assert!((px[k] - w[k]).abs() < 1e-6, "pixel {n}: {px:?} vs {w:?}");
        }
    }
    assert!(hits > 0 && misses > 0);
}

/// The isosurface of a distance field is hit at the analytic distance.
#[test]
fn iso_hits_sphere() {
    // |p − (16, 16, 16)| on 33 × 33 × 48 voxels; the radius 10.3 lies
    // mid-cell, far from the border (the B-spline's mirror).
    let grid = grid_from([33, 33, 48], |p| {
        ((p[0] - 16.0).powi(2) + (p[1] - 16.0).powi(2) + (p[2] - 16.0).powi(2)).sqrt()
    });
    for filter in FILTERS {
        let mut p = params(&grid, down_z(16.0, 16.0, 100.0, 1.0), 1);
        p.mode = Mode::Iso { value: 10.3 };
        p.filter = filter;
        let volume = Volume::new(&grid, filter, false).unwrap();
        let caster = Caster {
            volume: &volume,
            params: &p,
            box_lo: grid.origin(),
            box_hi: grid.bounds()[1],
            delta: 0.5,
            table: None,
        };
        let frame = p.validate().unwrap();
        let (o, d) = frame.ray(1, 1, 0, 0);
        let (t0, t1) = ray_box(o, d, caster.box_lo, caster.box_hi).unwrap();
        let t = caster.iso_hit(&Ray { o, d, t0, t1 }, 10.3).unwrap();
        assert!((t - (100.0 - 26.3)).abs() < 1e-3, "{filter:?}: t = {t}");
        // The pixel: white, facing the headlight: ambient + diffuse + specular.
        let img = render_volume(&grid, &p).unwrap();
        assert!((img.rgba[0] - 1.0).abs() < 1e-6 && img.rgba[3] == 1.0);
    }
}

/// Shading with on-the-fly and precomputed gradients of a smooth volume
/// agree, and both differ from the unshaded image.
#[test]
fn gradient_sources_agree() {
    let grid = grid_from([32; 3], |p| {
        let r2 = (p[0] - 15.5).powi(2) + (p[1] - 14.0).powi(2) + (p[2] - 16.5).powi(2);
        (-r2 / (2.0 * 36.0)).exp()
    });
    let camera = Camera {
        eye: [60.0, 40.0, 50.0],
        target: [15.5; 3],
        up: [0.0, 0.0, 1.0],
        projection: Projection::Perspective {
            fov_y_degrees: 35.0,
        },
    };
    for filter in FILTERS {
        let mut p = params(&grid, camera, 48);
        p.filter = filter;
        p.tf = TransferFunction::ramp(0.2, 1.0, 0.9, 256).unwrap();
        let plain = render_volume(&grid, &p).unwrap();
        p.shading = Some(Phong::default());
        let fly = render_volume(&grid, &p).unwrap();
        p.gradients = Gradients::Precomputed;
        let pre = render_volume(&grid, &p).unwrap();
        let (agree, d_fly, d_pre) = (fly.psnr(&pre), fly.psnr(&plain), pre.psnr(&plain));
        eprintln!("{filter:?}: on-the-fly vs precomputed {agree:.1} dB; vs unshaded {d_fly:.1}, {d_pre:.1}");
        assert!(agree > 30.0 && agree > d_fly.max(d_pre) + 10.0);
    }
}

/// A plane z = 7.5 through a volume f = x shows tf(x) where it lies in the
/// box, the background elsewhere.
#[test]
fn slice_plane() {
    let grid = grid_from([16; 3], |p| p[0]);
    for filter in FILTERS {
        let mut p = params(&grid, down_z(7.5, 7.5, 40.0, 20.0), 20);
        p.filter = filter;
        p.tf = TransferFunction::ramp(0.0, 15.0, 1.0, 256).unwrap();
        p.background = [0.0, 0.5, 0.0, 1.0];
        let img = render_slice(&grid, &p, [0.0, 0.0, 7.5], [0.0, 0.0, 2.0]).unwrap();
        let frame = p.camera.frame(20, 20).unwrap();
        for (n, px) in img.rgba.chunks(4).enumerate() {
            let (o, _) = frame.ray(20, 20, n % 20, n / 20);
            let inside = (0.0..=15.0).contains(&o[0]) && (0.0..=15.0).contains(&o[1]);
            // Clamped Catmull–Rom and the mirrored B-spline reproduce a ramp
            // only a cell away from the border.
            if filter != Filter::Linear && inside && !(2.0..=13.0).contains(&o[0]) {
                continue;
            }
            let want = if inside {
                let c = p.tf.lookup(o[0] as f32);
                [
                    c[0] * c[3],
                    c[1] * c[3] + (1.0 - c[3]) * 0.5,
                    c[2] * c[3],
                    1.0,
                ]
            } else {
                [0.0, 0.5, 0.0, 1.0]
            };
            for k in 0..4 {
                assert!(
                    (px[k] - want[k]).abs() < 1e-5,
                    "{filter:?} {n}: {px:?} {want:?}"
                );
            }
        }
    }
    let p = params(&grid, down_z(7.5, 7.5, 40.0, 20.0), 8);
    assert!(render_slice(&grid, &p, [0.0; 3], [0.0; 3]).is_err());
}

/// The cube seen along −z covers exactly the pixels whose centres lie in
/// its square, at depth 4, shaded facing the light; vertex normals are
/// interpolated.
#[test]
fn mesh_render() {
    let cube = crate::surface::shapes::cube();
    let mut m = MeshRender::new(down_z(0.5, 0.5, 5.0, 2.0));
    (m.width, m.height) = (20, 20);
    m.background = [0.1, 0.2, 0.3, 0.5];
    let (img, depth) = render_mesh(&cube, &m).unwrap();
    let ph = m.phong;
    let lit = m.color[0] * (ph.ambient + ph.diffuse) + ph.specular;
    let mut covered = 0;
    for (n, px) in img.rgba.chunks(4).enumerate() {
        if depth[n].is_finite() {
            covered += 1;
            assert!((depth[n] - 4.0).abs() < 1e-6 && (px[0] - lit.min(1.0)).abs() < 1e-6);
        } else {
            assert_eq!(px, [0.05, 0.1, 0.15, 0.5]);
        }
    }
    assert_eq!(covered, 100);
    // One triangle, its normals tilted 60° from the view: |n·l| = ½.
    let (s, c) = (60f64.to_radians().sin(), 60f64.to_radians().cos());
    let tri = SurfaceMesh::from_faces(
        vec![[-1.0, -1.0, 0.0], [3.0, -1.0, 0.0], [-1.0, 3.0, 0.0]],
        [[0u32, 1, 2]],
    )
    .unwrap()
    .with_normals(vec![[s, 0.0, c]; 3])
    .unwrap();
    let (img, depth) = render_mesh(&tri, &m).unwrap();
    let want = 0.8 * (ph.ambient + ph.diffuse * 0.5) + ph.specular * 0.5f32.powf(ph.shininess);
    let centre = 10 * 20 + 10;
    assert!((img.rgba[4 * centre] - want).abs() < 1e-5);
    assert!((depth[centre] - 5.0).abs() < 1e-6);
}

#[test]
fn bad_input() {
    let grid = marschner_lobb(8).unwrap();
    let ok = params(&grid, ml_camera(), 8);
    assert!(render_volume(&grid, &ok).is_ok());
    let mut p = ok.clone();
    p.width = 0;
    assert!(render_volume(&grid, &p).is_err());
    let mut p = ok.clone();
    p.camera.target = p.camera.eye;
    assert!(render_volume(&grid, &p).is_err());
    let mut p = ok.clone();
    p.step = f32::NAN;
    assert!(render_volume(&grid, &p).is_err());
    let mut p = ok.clone();
    p.tf.rgba.truncate(1);
    assert!(render_volume(&grid, &p).is_err());
    let mut p = ok.clone();
    p.tf.range = [1.0, f32::NAN];
    assert!(render_volume(&grid, &p).is_err());
    assert!(render_volume_with_depth(&grid, &ok, Some(&[1.0; 3]), None).is_err());
    assert!(render_volume_with_depth(&grid, &ok, Some(&[f32::NAN; 64]), None).is_err());
    let small = grid_from([3, 3, 3], |_| 0.0);
    let mut p = ok.clone();
    p.filter = Filter::CatmullRom;
    assert!(render_volume(&small, &p).is_err());
    let mut m = MeshRender::new(ml_camera());
    m.height = 0;
    assert!(render_mesh(&crate::surface::shapes::cube(), &m).is_err());
}

/// A step that would take more than 2¹⁷ samples along the box diagonal is
/// refused before any work, naming the smallest step accepted; the smallest
/// accepted step renders the slab right. (`--step 1e-7` on a 41³ volume
/// once ran for minutes.)
#[test]
fn samples_per_ray_are_bounded() {
    let alpha = 0.1f32;
    let (grid, mut p) = constant_slab(alpha);
    // Diagonal of the 4×4×9 box: √(3² + 3² + 8²) voxels.
    let diagonal = (9.0f64 + 9.0 + 64.0).sqrt();
    let smallest = diagonal / crate::render::MAX_SAMPLES_PER_RAY;
    for step in [1e-30, 1e-7, 0.99 * smallest as f32] {
        p.step = step;
        let started = std::time::Instant::now();
        let e = render_volume(&grid, &p).unwrap_err();
        assert_eq!(e.kind, crate::ErrorKind::InvalidArgument);
        let text = e.to_string();
        assert!(
            text.contains("at most 131072") && text.contains(&format!("{smallest:.3e}")),
            "{text}"
        );
        assert!(
            started.elapsed().as_secs_f64() < 1.0,
            "refused before rendering"
        );
    }
    // At the bound (about 1.16e5 samples on the one ray, 8 voxels long)
    // the slab's opacity is 1 − (1 − α)⁸; f32 compositing over that many
    // samples drifts by up to about 1e-3.
    p.step = (1.001 * smallest) as f32;
    (p.width, p.height) = (1, 1);
    let img = render_volume(&grid, &p).unwrap();
    assert_slab_opacity(&img, alpha, 5e-3, "at the bound");
}
