//! `tessera demo`: the built-in volumes and meshes and what every
//! capability makes of them, written to a folder.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use tessera::filter::bilateral::noise::add_gaussian_noise;
use tessera::filter::bilateral::{bilateral, BilateralOptions};
use tessera::filter::{gradient_magnitude, Border, GradientOperator};
use tessera::grid::{marschner_lobb, CurvilinearGrid, Grid, MarschnerLobb, Outside, SampleOptions};
use tessera::io::{self, GridWriteOptions};
use tessera::recon::{accuracy, Kernel, Sampler, SamplerOptions};
use tessera::Result;

use crate::{
    delaunay, hexsubdivide, image_points, progress_bar, render, slices, subdivide, surface, tet,
};

/// The demo's steps after the volume is written (the slice images, one per
/// study kernel and the exact one, count as one): what the bar counts.
const STEPS: usize = 12;

/// Renders the xy plane z = `z` of the sampler's grid at `scale`× the sample
/// density, as a row-major image with +y up.
fn slice_image(sampler: &Sampler, z: f64, scale: usize) -> Result<(usize, usize, Vec<f32>)> {
    let g = sampler.grid();
    let [nx, ny, _] = g.dims();
    let (w, h) = ((nx - 1) * scale + 1, (ny - 1) * scale + 1);
    let (o, s) = (g.origin(), g.spacing());
    let points: Vec<[f64; 3]> = (0..w * h)
        .map(|p| {
            let (col, row) = (p % w, h - 1 - p / w);
            [
                o[0] + col as f64 * s[0] / scale as f64,
                o[1] + row as f64 * s[1] / scale as f64,
                z,
            ]
        })
        .collect();
    let mut pixels = vec![0.0; points.len()];
    sampler.sample_batch(
        &points,
        &SamplerOptions::default(),
        &mut pixels,
        None,
        None,
        None,
    )?;
    Ok((w, h, pixels))
}

/// A curvilinear grid: a cylindrical shell (r ∈ [0.3, 1], θ ∈ [0, 2π) minus a
/// gap, z ∈ [−0.2, 0.2]) carrying the Marschner–Lobb signal at its vertices,
/// rendered trilinearly on the plane z = 0 (white outside the shell).
fn curvilinear_demo(out: &Path, ml: &MarschnerLobb) -> Result<(PathBuf, String)> {
    let dims = [48, 180, 5];
    let mut points = Vec::with_capacity(dims.iter().product());
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                let r = 0.3 + 0.7 * i as f64 / (dims[0] - 1) as f64;
                let t = 0.3 + 5.8 * j as f64 / (dims[1] - 1) as f64;
                let z = -0.2 + 0.4 * k as f64 / (dims[2] - 1) as f64;
                points.push([r * t.cos(), r * t.sin(), z]);
            }
        }
    }
    let values = points.iter().map(|&p| ml.value(p) as f32).collect();
    let grid = CurvilinearGrid::new(dims, points, values)?;
    let (w, h) = (241, 241);
    let pixels = image_points(w, h, [-1.0, -1.0], [1.0, 1.0], 0.0);
    let mut image = vec![0.0; pixels.len()];
    let options = SampleOptions {
        outside: Outside::Constant(1.0),
        ..Default::default()
    };
    grid.sample_batch(&pixels, &options, &mut image, None, None)?;
    let path = out.join("curvilinear_shell_z0.png");
    io::png::write_gray(&path, w, h, &image, 0.0, 1.0)?;
    let what =
        format!("a 48x180x5 curvilinear cylindrical shell sampled trilinearly at z = 0, {w}x{h}");
    Ok((path, what))
}

/// Marschner–Lobb 41³ plus Gaussian noise (σ 0.05, seed 1) and its lattice
/// bilateral (σ_d 1 voxel, σ_r 0.15): the central slices z = 0, 4× magnified.
fn bilateral_demo(out: &Path, g: &Grid) -> Result<Vec<(PathBuf, String)>> {
    let noisy = add_gaussian_noise(g, 0.05, 1)?;
    let options = BilateralOptions {
        sigma_range: 0.15,
        ..Default::default()
    };
    let filtered = bilateral(&noisy, [1.0; 3], &options, None)?;
    let mut wrote = Vec::new();
    for (grid, name, what) in [
        (
            noisy,
            "ml41_noisy_z0.png",
            "noisy Marschner–Lobb 41³ (noise σ 0.05)",
        ),
        (
            filtered,
            "ml41_bilateral_z0.png",
            "its lattice bilateral (σ_d 1 voxel, σ_r 0.15)",
        ),
    ] {
        let sampler = Sampler::new(Arc::new(grid), Kernel::Linear)?;
        let (w, h, pixels) = slice_image(&sampler, 0.0, 4)?;
        let path = out.join(name);
        io::png::write_gray(&path, w, h, &pixels, 0.0, 1.0)?;
        wrote.push((path, format!("{what}, slice z = 0, {w}x{h} (4x)")));
    }
    Ok(wrote)
}

/// |∇| of the Marschner–Lobb volume (cubic B-spline derivative at the
/// vertices), its central slice z = 0 magnified 4× trilinearly, window [0, max].
fn gradient_demo(out: &Path, g: &Grid) -> Result<(PathBuf, String)> {
    let m = gradient_magnitude(g, GradientOperator::BSpline, Border::Mirror, None)?;
    let sampler = Sampler::new(Arc::new(m), Kernel::Linear)?;
    let (w, h, pixels) = slice_image(&sampler, 0.0, 4)?;
    let hi = pixels.iter().fold(0.0f32, |a, &v| a.max(v));
    let path = out.join("ml41_gradient_magnitude_z0.png");
    io::png::write_gray(&path, w, h, &pixels, 0.0, hi)?;
    let what =
        format!("|∇| (cubic B-spline derivative), slice z = 0, {w}x{h} (4x), window 0..{hi:.1}");
    Ok((path, what))
}

pub fn run(out: &Path) -> Result<()> {
    let start = std::time::Instant::now();
    std::fs::create_dir_all(out).map_err(|e| tessera::Error::io_at(out, e))?;
    // One bar over the steps, on a terminal only.
    let bar = progress_bar("demo");
    let mut done = 0;
    let mut step = || {
        done += 1;
        bar(done as f64 / STEPS as f64);
    };
    let mut wrote = Vec::new();
    let n = 41;
    let g = marschner_lobb(n)?;
    let volume = out.join("marschner_lobb_41.nrrd");
    io::write_grid(&g, &volume, &GridWriteOptions::default())?;
    wrote.push((
        volume,
        format!("Marschner–Lobb volume, {n}³ float samples on [-1,1]³"),
    ));

    // All three slice images share the analytic slice's value range as window.
    let scale = 4;
    let (w, h) = ((n - 1) * scale + 1, (n - 1) * scale + 1);
    let ml = MarschnerLobb::default();
    let exact: Vec<f32> = image_points(w, h, [-1.0, -1.0], [1.0, 1.0], 0.0)
        .into_iter()
        .map(|p| ml.value(p) as f32)
        .collect();
    let (lo, hi) = exact
        .iter()
        .fold((f32::MAX, f32::MIN), |(l, u), &v| (l.min(v), u.max(v)));
    let shared = Arc::new(g.clone());
    for kernel in accuracy::STUDY_KERNELS {
        let sampler = Sampler::new(shared.clone(), kernel)?;
        let (w, h, pixels) = slice_image(&sampler, 0.0, scale)?;
        let name = kernel.name();
        let path = out.join(format!("ml41_slice_z0_{name}_4x.png"));
        io::png::write_gray(&path, w, h, &pixels, lo, hi)?;
        wrote.push((
            path,
            format!("central slice z = 0, {name} reconstruction, {w}x{h} (4x)"),
        ));
    }
    let path = out.join("ml_slice_z0_exact.png");
    io::png::write_gray(&path, w, h, &exact, lo, hi)?;
    wrote.push((
        path,
        format!("the analytic signal on the same slice, {w}x{h}"),
    ));
    step();

    let (path, what) = curvilinear_demo(out, &ml)?;
    wrote.push((path, what));
    step();
    wrote.extend(bilateral_demo(out, &g)?);
    step();
    wrote.push(gradient_demo(out, &g)?);
    step();
    wrote.extend(surface::demo(out, &g)?);
    step();
    wrote.extend(tet::demo(out, &g, &ml)?);
    step();
    wrote.extend(delaunay::demo(out, &ml)?);
    step();
    wrote.extend(subdivide::demo(out)?);
    step();
    wrote.extend(hexsubdivide::demo(out)?);
    step();
    wrote.extend(render::demo(out, &g)?);
    step();
    let stack = slices::contours(&g, slices::AxisName::Z, 0.5, None, None)?;
    let path = out.join("ml_slices_iso0.5.txt");
    io::polygon_stack::write(&path, &stack)?;
    wrote.push((
        path,
        format!(
            "marching squares on every z-slice at 0.5: {}",
            slices::summary(&stack)
        ),
    ));
    step();

    let points = 100_000;
    let rows = accuracy::marschner_lobb_study(n, points)?;
    let path = out.join("recon_accuracy.md");
    std::fs::write(&path, accuracy::format_table(n, points, &rows))
        .map_err(|e| tessera::Error::io_at(&path, e))?;
    wrote.push((
        path,
        "reconstruction accuracy on Marschner–Lobb 41³, every kernel".into(),
    ));
    step();

    println!("Tessera {} demo: wrote", tessera::VERSION);
    for (path, what) in &wrote {
        println!("  {:<40} {what}", path.display());
    }
    println!(
        "demo: {} files in {} ({STEPS} steps, {:.1} s)",
        wrote.len(),
        out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
