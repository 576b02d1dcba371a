//! The wgpu renderer against the CPU reference renderer on the same input:
//! every mode, filter and gradient source on a Marschner–Lobb volume, and a
//! mesh and slice planes, must agree to PSNR ≥ 40 dB (both compute the same
//! integral with the same rays and samples; they differ by f32 rounding,
//! the GPU's 8-bit fixed-point filtering weights and its R16/R32 texel
//! formats). Each test returns with a notice where no device exists (CI
//! runs them on lavapipe).

mod common;

use tessera::grid::marschner_lobb;
use tessera::render::cpu::{self, MeshRender};
use tessera::render::gpu::{self, GpuVolume};
use tessera::render::{
    Camera, Filter, Gradients, Image, Mode, Phong, TransferFunction, VolumeRender,
};
use tessera::surface::shapes;

const SIZE: usize = 128;
const MIN_PSNR: f64 = 40.0;

/// Every volume mode, filter and gradient source: GPU image against CPU
/// image. Also measures how far the cubic images are from the linear one
/// (Marschner–Lobb's rings are where trilinear filtering fails).
#[test]
fn gpu_matches_cpu_reference() {
    let Some(gpu) = common::gpu() else { return };
    let grid = marschner_lobb(41).unwrap();
    let base = {
        let mut p = VolumeRender::new(common::diagonal_camera(), &grid).unwrap();
        p.width = SIZE;
        p.height = SIZE;
        p.tf = TransferFunction::ramp(0.3, 0.7, 0.6, 256).unwrap();
        p
    };
    let filters = [Filter::Linear, Filter::CubicBSpline, Filter::CatmullRom];
    let mut worst = f64::INFINITY;
    let mut linear_dvr: Option<Image> = None;
    for filter in filters {
        for gradients in [Gradients::OnTheFly, Gradients::Precomputed] {
            let volume = GpuVolume::new(&gpu, &grid, filter, gradients).unwrap();
            let mut cases: Vec<(String, VolumeRender)> = Vec::new();
            let with = |f: &dyn Fn(&mut VolumeRender)| {
                let mut p = base.clone();
                p.filter = filter;
                p.gradients = gradients;
                f(&mut p);
                p
            };
            cases.push((
                "dvr shaded".into(),
                with(&|p| p.shading = Some(Phong::default())),
            ));
            cases.push((
                "iso 0.5".into(),
                with(&|p| p.mode = Mode::Iso { value: 0.5 }),
            ));
            cases.push((
                "iso 0.5 shaded".into(),
                with(&|p| {
                    p.mode = Mode::Iso { value: 0.5 };
                    p.shading = Some(Phong::default());
                }),
            ));
            if gradients == Gradients::OnTheFly {
                cases.push(("dvr".into(), with(&|_| {})));
                cases.push((
                    "dvr pre-integrated".into(),
                    with(&|p| p.preintegrated = true),
                ));
                cases.push(("mip".into(), with(&|p| p.mode = Mode::Mip)));
            }
            for (name, p) in cases {
                let reference = cpu::render_volume(&grid, &p).unwrap();
                let image = gpu::render_volume(&gpu, &volume, &grid, &p).unwrap();
                let psnr = image.psnr(&reference);
                let off = |t: f32| {
                    image
                        .rgba
                        .chunks(4)
                        .zip(reference.rgba.chunks(4))
                        .filter(|(a, b)| a.iter().zip(*b).any(|(x, y)| (x - y).abs() > t))
                        .count()
                };
                eprintln!(
                    "{filter:?} {gradients:?} {name}: PSNR {psnr:.1} dB; pixels off by > 0.01: {}, > 0.1: {}",
                    off(0.01),
                    off(0.1)
                );
                // Measured on lavapipe: DVR ≥ 121 dB, isosurfaces 97.5–
                // 101 dB (they were 30–40 dB while the GPU left shaded
                // colours above 1 unclamped).
                assert!(
                    psnr >= MIN_PSNR,
                    "{filter:?} {gradients:?} {name}: {psnr:.1} dB"
                );
                worst = worst.min(psnr);
                if name == "dvr" {
                    match (&linear_dvr, filter) {
                        (None, Filter::Linear) => linear_dvr = Some(image),
                        (Some(linear), _) => {
                            let apart = image.psnr(linear);
                            eprintln!("{filter:?} vs linear DVR: PSNR {apart:.1} dB");
                            // Measured on lavapipe: 36–40 dB apart, where the
                            // GPU and CPU images agree to 130 dB.
                            assert!(apart < 45.0, "{filter:?} barely differs from linear");
                        }
                        _ => {}
                    }
                }
            }
        }
    }
    eprintln!("worst GPU-CPU PSNR {worst:.1} dB");
}

/// A shaded icosahedron: GPU raster against the CPU reference rasteriser,
/// image and ray distances.
#[test]
fn gpu_mesh_matches_cpu_reference() {
    let Some(gpu) = common::gpu() else { return };
    let mesh = shapes::icosahedron();
    let normals: Vec<[f64; 3]> = mesh
        .positions()
        .iter()
        .map(|p| {
            let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            [p[0] / n, p[1] / n, p[2] / n]
        })
        .collect();
    let mesh = mesh.with_normals(normals.clone()).unwrap();
    let params = MeshRender {
        width: SIZE,
        height: SIZE,
        camera: Camera {
            eye: [0.0, 0.5, 4.0],
            ..common::diagonal_camera()
        },
        color: [0.9, 0.6, 0.3],
        phong: Phong::default(),
        background: [0.1, 0.1, 0.2, 1.0],
    };
    let (reference, ref_depth) = cpu::render_mesh(&mesh, &params).unwrap();
    let (image, depth) =
        gpu::render_mesh(&gpu, mesh.positions(), &normals, &mesh.triangles(), &params).unwrap();
    let psnr = image.psnr(&reference);
    eprintln!("mesh: PSNR {psnr:.1} dB");
    // Measured on lavapipe: 138.9 dB (38.4 dB while the GPU left shaded
    // colours above 1 unclamped).
    assert!(psnr >= MIN_PSNR, "mesh: {psnr:.1} dB");
    let both = depth
        .iter()
        .zip(&ref_depth)
        .filter(|(a, b)| a.is_finite() && b.is_finite());
    let worst = both.map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
    eprintln!("mesh: worst ray-distance difference {worst:.2e}");
    assert!(worst < 1e-4, "{worst}");
}

/// Slice planes (oblique and axis-aligned) for every filter: the GPU's
/// compute shader against `cpu::render_slice`.
#[test]
fn gpu_slice_matches_cpu_reference() {
    let Some(gpu) = common::gpu() else { return };
    let grid = marschner_lobb(41).unwrap();
    let mut params = VolumeRender::new(common::diagonal_camera(), &grid).unwrap();
    params.width = SIZE;
    params.height = SIZE;
    params.tf = TransferFunction::ramp(0.2, 0.8, 0.9, 256).unwrap();
    params.background = [0.1, 0.1, 0.2, 1.0];
    let planes = [
        ([0.1, -0.05, 0.2], [1.0, 0.5, 0.3]),
        ([0.0, 0.0, 0.25], [0.0, 0.0, 2.0]),
    ];
    for filter in [Filter::Linear, Filter::CubicBSpline, Filter::CatmullRom] {
        params.filter = filter;
        let volume = GpuVolume::new(&gpu, &grid, filter, Gradients::OnTheFly).unwrap();
        for (point, normal) in planes {
            let reference = cpu::render_slice(&grid, &params, point, normal).unwrap();
            let image = gpu::render_slice(&gpu, &volume, &grid, &params, point, normal).unwrap();
            let psnr = image.psnr(&reference);
            // The plane covers a good part of the image (not just background).
            let covered = reference
                .rgba
                .chunks(4)
                .filter(|c| (c[3] - 1.0).abs() > 1e-6 || (c[0] - 0.1).abs() > 1e-3)
                .count();
            eprintln!(
                "{filter:?} slice {normal:?}: PSNR {psnr:.1} dB, {covered} pixels on the plane"
            );
            assert!(covered > SIZE * SIZE / 8, "{covered}");
            assert!(
                psnr >= MIN_PSNR,
                "{filter:?} slice {normal:?}: {psnr:.1} dB"
            );
        }
    }
    assert!(gpu::render_slice(
        &gpu,
        &GpuVolume::new(&gpu, &grid, Filter::Linear, Gradients::OnTheFly).unwrap(),
        &grid,
        &params,
        [0.0; 3],
        [0.0; 3]
    )
    .is_err());
}

/// Every render reports progress (increasing fractions ending at 1: rows on
/// the CPU, the end of the frame on a GPU), gives the image it gives without
/// a callback (on the CPU: GPU frames are compared elsewhere), and stops
/// with `Cancelled` when asked; on the CPU and, where one exists, the GPU.
#[test]
fn renders_report_progress_and_can_be_cancelled() {
    use tessera::render::backend::{Preference, Renderer};
    let grid = marschner_lobb(17).unwrap();
    let mut volume = VolumeRender::new(common::diagonal_camera(), &grid).unwrap();
    volume.width = 32;
    volume.height = 24;
    volume.tf = TransferFunction::ramp(0.3, 0.7, 0.6, 256).unwrap();
    let mut surface = MeshRender::new(common::diagonal_camera());
    surface.width = 32;
    surface.height = 24;
    let mesh = shapes::icosahedron();
    let mut renderers = vec![Renderer::new(Preference::Cpu).unwrap()];
    renderers.extend(Renderer::new(Preference::Gpu).ok());
    for r in &renderers {
        let image = common::check_progress(|p| r.render_volume_with_progress(&grid, &volume, p));
        assert!(
            r.is_gpu() || image == r.render_volume(&grid, &volume).unwrap(),
            "{}",
            r.name()
        );
        let (image, depth) =
            common::check_progress(|p| r.render_mesh_with_progress(&mesh, &surface, p));
        let (plain, plain_depth) = r.render_mesh(&mesh, &surface).unwrap();
        assert!(
            r.is_gpu() || image == plain && depth == plain_depth,
            "{}",
            r.name()
        );
        let image = common::check_progress(|p| {
            r.render_volume_over_mesh_with_progress(&grid, &volume, &mesh, &surface, p)
        });
        let plain = r
            .render_volume_over_mesh(&grid, &volume, &mesh, &surface)
            .unwrap();
        assert!(r.is_gpu() || image == plain, "{}", r.name());
        let (point, normal) = ([0.0; 3], [0.0, 0.3, 1.0]);
        let image = common::check_progress(|p| {
            r.render_slice_with_progress(&grid, &volume, point, normal, p)
        });
        let plain = r.render_slice(&grid, &volume, point, normal).unwrap();
        assert!(r.is_gpu() || image == plain, "{}", r.name());
    }
}
