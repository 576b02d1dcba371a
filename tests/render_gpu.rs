//! The wgpu renderer against analytic values. Each test opens the device
//! first and returns with a notice where none exists (CI runs them on
//! lavapipe).

mod common;

use tessera::grid::{Grid, Scalars};
use tessera::render::cpu::MeshRender;
use tessera::render::gpu::{render_mesh, render_volume, render_volume_over, GpuVolume};
use tessera::render::{
    Camera, Filter, Gradients, Mode, Phong, Projection, TransferFunction, VolumeRender,
};

/// Looks down −z at (cx, cy) from z = `z`, orthographic, `height` tall.
fn ortho(cx: f64, cy: f64, z: f64, height: f64) -> Camera {
    Camera {
        eye: [cx, cy, z],
        target: [cx, cy, 0.0],
        up: [0.0, 1.0, 0.0],
        projection: Projection::Orthographic { height },
    }
}

fn params(camera: Camera, grid: &Grid, size: usize) -> VolumeRender {
    let mut p = VolumeRender::new(camera, grid).unwrap();
    p.width = size;
    p.height = size;
    p
}

/// A constant slab 8 voxels thick, TF opacity α0 per voxel: every ray's
/// opacity is 1 − (1 − α0)^8 whatever the step, for each filter, point
/// sampled and pre-integrated (a constant segment integrates exactly).
#[test]
fn slab_opacity_is_analytic() {
    let Some(gpu) = common::gpu() else { return };
    let n = 9;
    let grid = Grid::new([n; 3], [0.0; 3], [1.0; 3], vec![0.5; n * n * n]).unwrap();
    let a0 = 0.1f32;
    let tf = TransferFunction::new(vec![[1.0, 0.5, 0.25, a0]; 2], [0.0, 1.0]).unwrap();
    let expected = 1.0 - (1.0 - a0 as f64).powi(8);
    // Where 32-bit floats are not filterable (GL), the pre-integration
    // table is Rgba16Float: each segment's opacity α_s is rounded to 2⁻¹²
    // relative, and the errors add up to about Σ α_s · 2⁻¹² ≈
    // −8·ln(1 − α0) · 2⁻¹² = 2.2e-4 (measured up to 1.0e-4 on llvmpipe's GL).
    let tolerance = if gpu.float32_filterable() { 1e-4 } else { 3e-4 };
    for filter in [Filter::Linear, Filter::CubicBSpline, Filter::CatmullRom] {
        let volume = GpuVolume::new(&gpu, &grid, filter, Gradients::OnTheFly).unwrap();
        for step in [0.25f32, 0.5, 1.0] {
            let mut p = params(ortho(4.0, 4.0, 20.0, 4.0), &grid, 8);
            p.tf = tf.clone();
            p.filter = filter;
            p.step = step;
            p.early_termination = 1.0;
            p.background = [0.0; 4];
            for preintegrated in [false, true] {
                p.preintegrated = preintegrated;
                let image = render_volume(&gpu, &volume, &grid, &p).unwrap();
                let worst = image
                    .rgba
                    .chunks(4)
                    .map(|c| {
                        (f64::from(c[3]) - expected)
                            .abs()
                            .max((f64::from(c[0]) - expected).abs())
                    })
                    .fold(0.0, f64::max);
                eprintln!(
                    "slab {filter:?} step {step} pre-integrated {preintegrated}: \
                     worst opacity error {worst:.2e}"
                );
                assert!(worst < tolerance, "{filter:?} step {step}: error {worst}");
            }
        }
    }
}

/// Volumes of every scalar type upload in a format that keeps their
/// values: the MIP of a block of value v through a TF over [v − 1, v + 1]
/// reads 0.5 (one unit off would read 0 or 1).
#[test]
fn formats_keep_values() {
    let Some(gpu) = common::gpu() else { return };
    let n = 8;
    let inside = |i: usize| {
        let (x, y, z) = (i % n, (i / n) % n, i / (n * n));
        (2..6).contains(&x) && (2..6).contains(&y) && (2..6).contains(&z)
    };
    let cases: Vec<(f32, Grid)> = vec![
        {
            let v: Vec<u8> = (0..n * n * n)
                .map(|i| if inside(i) { 201 } else { 3 })
                .collect();
            (
                201.0,
                Grid::from_scalars([n; 3], [0.0; 3], [1.0; 3], Scalars::U8(&v)).unwrap(),
            )
        },
        {
            let v: Vec<u16> = (0..n * n * n)
                .map(|i| if inside(i) { 60001 } else { 7 })
                .collect();
            (
                60001.0,
                Grid::from_scalars([n; 3], [0.0; 3], [1.0; 3], Scalars::U16(&v)).unwrap(),
            )
        },
        {
            let v: Vec<i16> = (0..n * n * n)
                .map(|i| if inside(i) { 30001 } else { -20000 })
                .collect();
            (
                30001.0,
                Grid::from_scalars([n; 3], [0.0; 3], [1.0; 3], Scalars::I16(&v)).unwrap(),
            )
        },
        {
            let v: Vec<f32> = (0..n * n * n)
                .map(|i| if inside(i) { 1234.5 } else { -1.0 })
                .collect();
            (
                1234.5,
                Grid::from_scalars([n; 3], [0.0; 3], [1.0; 3], Scalars::F32(&v)).unwrap(),
            )
        },
    ];
    for (v, grid) in cases {
        let volume = GpuVolume::new(&gpu, &grid, Filter::Linear, Gradients::OnTheFly).unwrap();
        let mut p = params(ortho(3.5, 3.5, 20.0, 1.0), &grid, 4);
        p.mode = Mode::Mip;
        p.tf = TransferFunction::new(
            vec![[0.0, 0.0, 0.0, 1.0], [1.0, 1.0, 1.0, 1.0]],
            [v - 1.0, v + 1.0],
        )
        .unwrap();
        let image = render_volume(&gpu, &volume, &grid, &p).unwrap();
        let worst = image
            .rgba
            .chunks(4)
            .map(|c| (c[0] - 0.5).abs())
            .fold(0.0f32, f32::max);
        eprintln!(
            "{:?} as {}: worst error {worst:.2e}",
            grid.scalar_type(),
            volume.format_name()
        );
        assert!(
            worst < 0.05,
            "{:?} as {}: {worst}",
            grid.scalar_type(),
            volume.format_name()
        );
    }
}

/// The distance field of a sphere of radius 10 voxels: along the ray
/// through its centre the field is linear, so every filter's isosurface
/// sits at the analytic distance (bisection to Δ / 2^10); shading with
/// the exact radial normal gives ambient + diffuse.
#[test]
fn iso_sphere_distance() {
    let Some(gpu) = common::gpu() else { return };
    let n = 33;
    let c = 16.0f32;
    let values: Vec<f32> = (0..n * n * n)
        .map(|i| {
            let (x, y, z) = ((i % n) as f32, ((i / n) % n) as f32, (i / (n * n)) as f32);
            ((x - c).powi(2) + (y - c).powi(2) + (z - c).powi(2)).sqrt()
        })
        .collect();
    let grid = Grid::new([n; 3], [0.0; 3], [1.0; 3], values).unwrap();
    for filter in [Filter::Linear, Filter::CubicBSpline, Filter::CatmullRom] {
        for gradients in [Gradients::OnTheFly, Gradients::Precomputed] {
            let volume = GpuVolume::new(&gpu, &grid, filter, gradients).unwrap();
            // 3 × 3 pixels, the centre one on the axis x = y = 16.
            let mut p = params(ortho(16.0, 16.0, 50.0, 3.0), &grid, 3);
            p.mode = Mode::Iso { value: 10.0 };
            p.filter = filter;
            p.gradients = gradients;
            p.shading = Some(Phong {
                ambient: 0.2,
                diffuse: 0.8,
                specular: 0.0,
                shininess: 1.0,
            });
            let (image, depth) = render_volume_over(&gpu, &volume, &grid, &p, None).unwrap();
            let centre = 4;
            let err = (depth[centre] - 24.0).abs();
            let shade = image.rgba[4 * centre];
            eprintln!("iso {filter:?} {gradients:?}: distance error {err:.2e}, shade {shade}");
            assert!(err < 1e-3, "{filter:?}: hit at {} not 24", depth[centre]);
            assert!(
                (shade - 1.0).abs() < 0.02,
                "{filter:?} {gradients:?}: shade {shade}"
            );
        }
    }
}

/// A unit square facing the camera covers exactly the pixels whose centres
/// it contains, at ray distance 5, shaded ambient + diffuse + specular.
#[test]
fn mesh_square_coverage_and_depth() {
    let Some(gpu) = common::gpu() else { return };
    let positions = [
        [-0.5, -0.5, 0.0],
        [0.5, -0.5, 0.0],
        [0.5, 0.5, 0.0],
        [-0.5, 0.5, 0.0],
    ];
    let normals = [[0.0, 0.0, 1.0]; 4];
    let triangles = [[0, 1, 2], [0, 2, 3]];
    let phong = Phong {
        ambient: 0.2,
        diffuse: 0.5,
        specular: 0.25,
        shininess: 8.0,
    };
    let mut p = MeshRender {
        width: 8,
        height: 8,
        camera: ortho(0.0, 0.0, 5.0, 2.0),
        color: [0.4, 0.6, 1.0],
        phong,
        background: [0.0, 0.0, 0.0, 1.0],
    };
    let (image, depth) = render_mesh(&gpu, &positions, &normals, &triangles, &p).unwrap();
    for j in 0..8 {
        for i in 0..8 {
            let k = j * 8 + i;
            let covered = (2..6).contains(&i) && (2..6).contains(&j);
            if covered {
                assert!((depth[k] - 5.0).abs() < 1e-5, "pixel {i},{j}: {}", depth[k]);
                let expect = 0.4 * 0.7 + 0.25;
                assert!(
                    (image.rgba[4 * k] - expect).abs() < 1e-5,
                    "{}",
                    image.rgba[4 * k]
                );
            } else {
                assert!(
                    depth[k].is_infinite(),
                    "pixel {i},{j} covered at {}",
                    depth[k]
                );
                assert_eq!(&image.rgba[4 * k..4 * k + 4], &[0.0, 0.0, 0.0, 1.0]);
            }
        }
    }
    // Perspective: the centre pixel of a 9 × 9 image looks straight at it.
    p.width = 9;
    p.height = 9;
    p.camera.projection = Projection::Perspective {
        fov_y_degrees: 30.0,
    };
    let (_, depth) = render_mesh(&gpu, &positions, &normals, &triangles, &p).unwrap();
    assert!((depth[40] - 5.0).abs() < 1e-5, "{}", depth[40]);
    // Corner pixels see past the square.
    assert!(depth[0].is_infinite());
}

/// A mesh inside the slab stops the rays: the opacity is that of the
/// thickness in front of it, composited over the mesh colour.
#[test]
fn mesh_stops_volume_rays() {
    let Some(gpu) = common::gpu() else { return };
    let n = 9;
    let grid = Grid::new([n; 3], [0.0; 3], [1.0; 3], vec![0.5; n * n * n]).unwrap();
    let volume = GpuVolume::new(&gpu, &grid, Filter::Linear, Gradients::OnTheFly).unwrap();
    let camera = ortho(4.0, 4.0, 20.0, 4.0);
    // A square at z = 4: 4 voxels of the slab lie in front of it.
    let positions = [
        [0.0, 0.0, 4.0],
        [8.0, 0.0, 4.0],
        [8.0, 8.0, 4.0],
        [0.0, 8.0, 4.0],
    ];
    let mp = MeshRender {
        width: 8,
        height: 8,
        camera,
        color: [1.0, 1.0, 1.0],
        phong: Phong {
            ambient: 1.0,
            diffuse: 0.0,
            specular: 0.0,
            shininess: 1.0,
        },
        background: [0.0; 4],
    };
    let (mesh, depth) = render_mesh(
        &gpu,
        &positions,
        &[[0.0, 0.0, 1.0]; 4],
        &[[0, 1, 2], [0, 2, 3]],
        &mp,
    )
    .unwrap();
    assert!(depth.iter().all(|&t| (t - 16.0).abs() < 1e-5));
    let mut p = params(camera, &grid, 8);
    p.tf = TransferFunction::new(vec![[0.0, 0.0, 0.0, 0.2]; 2], [0.0, 1.0]).unwrap();
    p.early_termination = 1.0;
    p.step = 0.5;
    p.background = [0.0; 4];
    let (image, _) = render_volume_over(&gpu, &volume, &grid, &p, Some((&mesh, &depth))).unwrap();
    let a = 1.0 - 0.8f32.powi(4);
    for c in image.rgba.chunks(4) {
        assert!(
            (c[0] - (1.0 - a)).abs() < 1e-4 && (c[3] - 1.0).abs() < 1e-5,
            "{c:?}"
        );
    }
}

/// Bad input is an error, never a panic.
#[test]
fn errors_not_panics() {
    let Some(gpu) = common::gpu() else { return };
    let grid = Grid::new([4; 3], [0.0; 3], [1.0; 3], vec![1.0; 64]).unwrap();
    let volume = GpuVolume::new(&gpu, &grid, Filter::Linear, Gradients::OnTheFly).unwrap();
    let mut p = params(ortho(1.5, 1.5, 10.0, 2.0), &grid, 4);
    p.width = 0;
    assert!(render_volume(&gpu, &volume, &grid, &p).is_err());
    p.width = 4;
    p.camera.eye = p.camera.target;
    assert!(render_volume(&gpu, &volume, &grid, &p).is_err());
    p.camera = ortho(1.5, 1.5, 10.0, 2.0);
    p.step = f32::NAN;
    assert!(render_volume(&gpu, &volume, &grid, &p).is_err());
    p.step = 0.5;
    p.filter = Filter::CatmullRom;
    assert!(
        render_volume(&gpu, &volume, &grid, &p).is_err(),
        "filter mismatch"
    );
    p.filter = Filter::Linear;
    p.shading = Some(Phong::default());
    p.gradients = Gradients::Precomputed;
    assert!(
        render_volume(&gpu, &volume, &grid, &p).is_err(),
        "no gradients uploaded"
    );
    p.width = gpu.limits().max_texture_dimension_2d as usize + 1;
    p.gradients = Gradients::OnTheFly;
    assert!(
        render_volume(&gpu, &volume, &grid, &p).is_err(),
        "image too large"
    );
    let long = gpu.limits().max_texture_dimension_3d as usize + 1;
    let big = Grid::new([long, 1, 1], [0.0; 3], [1.0; 3], vec![0.0; long]).unwrap();
    let e = GpuVolume::new(&gpu, &big, Filter::Linear, Gradients::OnTheFly)
        .err()
        .unwrap();
    assert!(e.message.contains("3D texture limit"), "{e}");
    let mp = MeshRender {
        width: 4,
        height: 4,
        camera: ortho(0.0, 0.0, 5.0, 2.0),
        color: [1.0; 3],
        phong: Phong::default(),
        background: [0.0; 4],
    };
    assert!(render_mesh(&gpu, &[[0.0; 3]], &[[0.0; 3]], &[[0, 0, 1]], &mp).is_err());
    assert!(render_mesh(&gpu, &[[f64::NAN; 3]], &[[0.0; 3]], &[[0, 0, 0]], &mp).is_err());
    assert!(render_mesh(&gpu, &[[0.0; 3]], &[], &[], &mp).is_err());
    // An empty mesh is the background.
    let (img, depth) = render_mesh(&gpu, &[], &[], &[], &mp).unwrap();
    assert!(depth.iter().all(|t| t.is_infinite()) && img.rgba.iter().all(|&x| x == 0.0));
    // A backdrop whose colours do not cover its stated size.
    let p = params(ortho(1.5, 1.5, 10.0, 2.0), &grid, 4);
    assert!(render_volume_over(&gpu, &volume, &grid, &p, Some((&img, &depth))).is_ok());
    let short = tessera::render::Image {
        rgba: img.rgba[..4].to_vec(),
        ..img
    };
    assert!(
        render_volume_over(&gpu, &volume, &grid, &p, Some((&short, &depth))).is_err(),
        "short backdrop"
    );
}

/// What f32 ray marching cannot do is refused, not hung or garbled: a step
/// beyond the samples-per-ray bound, a volume of spacing 1e-300 or 1e300
/// (outside f32), and a camera so far away that t + Δ rounds to t in f32.
/// The same volume at scale 1 and a near camera renders.
#[test]
fn f32_ranges_are_refused() {
    let Some(gpu) = common::gpu() else { return };
    let grid = Grid::new([4; 3], [0.0; 3], [1.0; 3], vec![1.0; 64]).unwrap();
    let volume = GpuVolume::new(&gpu, &grid, Filter::Linear, Gradients::OnTheFly).unwrap();
    let mut p = params(ortho(1.5, 1.5, 10.0, 2.0), &grid, 4);
    assert!(render_volume(&gpu, &volume, &grid, &p).is_ok());
    p.step = 1e-7;
    let e = render_volume(&gpu, &volume, &grid, &p).unwrap_err();
    assert!(e.to_string().contains("samples per ray"), "{e}");
    p.step = 0.5;
    p.camera = ortho(1.5, 1.5, 1e9, 2.0);
    let e = render_volume(&gpu, &volume, &grid, &p).unwrap_err();
    assert!(e.to_string().contains("cannot advance"), "{e}");
    for s in [1e-300, 1e300] {
        let g = Grid::new([4; 3], [0.0; 3], [s; 3], vec![1.0; 64]).unwrap();
        let v = GpuVolume::new(&gpu, &g, Filter::Linear, Gradients::OnTheFly).unwrap();
        let mut q = params(ortho(1.5 * s, 1.5 * s, 10.0 * s, 2.0 * s), &g, 4);
        q.step = 0.5;
        let e = render_volume(&gpu, &v, &g, &q).unwrap_err();
        assert!(
            e.to_string().contains("f32") && e.to_string().contains("CPU"),
            "{e}"
        );
    }
}
