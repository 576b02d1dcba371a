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
use tessera::{Error, Result};

use crate::{
    delaunay, hexsubdivide, image_points, progress_bar, render, slices, subdivide, surface, tet,
};

/// The files the demo writes into its folder, each with a line on what it
/// holds (printed at the end).
pub struct Wrote {
    folder: PathBuf,
    files: Vec<(PathBuf, String)>,
}

impl Wrote {
    fn new(folder: &Path) -> Self {
        Self {
            folder: folder.to_path_buf(),
            files: Vec::new(),
        }
    }

    /// Writes `name` in the folder with `write` and records it as `what`.
    pub fn file(
        &mut self,
        name: impl AsRef<Path>,
        write: impl FnOnce(&Path) -> Result<()>,
        what: impl Into<String>,
    ) -> Result<()> {
        let path = self.folder.join(name);
        write(&path)?;
        self.files.push((path, what.into()));
        Ok(())
    }

    /// Writes the text `contents` as `name` (see [`Wrote::file`]).
    pub fn text(&mut self, name: &str, contents: &str, what: impl Into<String>) -> Result<()> {
        let write = |path: &Path| std::fs::write(path, contents).map_err(|e| Error::io_at(path, e));
        self.file(name, write, what)
    }
}

/// The smallest and largest of `values` (a grey window).
pub fn value_range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let range = (f64::INFINITY, f64::NEG_INFINITY);
    values
        .into_iter()
        .fold(range, |(lo, hi), v| (lo.min(v), hi.max(v)))
}

/// Writes `values` (row-major, `w`×`h`) as an 8-bit grey PNG over `window`.
pub fn gray_png(path: &Path, w: usize, h: usize, values: &[f64], window: (f64, f64)) -> Result<()> {
    let pixels: Vec<f32> = values.iter().map(|&v| v as f32).collect();
    io::png::write_gray(path, w, h, &pixels, window.0 as f32, window.1 as f32)
}

/// The demo's steps after the volume is written (the slice images, one per
/// study kernel and the exact one, count as one): what the bar counts.
const STEPS: usize = 13;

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
fn curvilinear_demo(wrote: &mut Wrote, ml: &MarschnerLobb) -> Result<()> {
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
    wrote.file(
        "curvilinear_shell_z0.png",
        |path| io::png::write_gray(path, w, h, &image, 0.0, 1.0),
        format!("a 48x180x5 curvilinear cylindrical shell sampled trilinearly at z = 0, {w}x{h}"),
    )
}

/// Marschner–Lobb 41³ plus Gaussian noise (σ 0.05, seed 1) and its lattice
/// bilateral (σ_d 1 voxel, σ_r 0.15): the central slices z = 0, 4× magnified.
fn bilateral_demo(wrote: &mut Wrote, g: &Grid) -> Result<()> {
    let noisy = add_gaussian_noise(g, 0.05, 1)?;
    let options = BilateralOptions {
        sigma_range: 0.15,
        ..Default::default()
    };
    let filtered = bilateral(&noisy, [1.0; 3], &options, None)?;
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
        wrote.file(
            name,
            |path| io::png::write_gray(path, w, h, &pixels, 0.0, 1.0),
            format!("{what}, slice z = 0, {w}x{h} (4x)"),
        )?;
    }
    Ok(())
}

/// |∇| of the Marschner–Lobb volume (cubic B-spline derivative at the
/// vertices), its central slice z = 0 magnified 4× trilinearly, window [0, max].
fn gradient_demo(wrote: &mut Wrote, g: &Grid) -> Result<()> {
    let m = gradient_magnitude(g, GradientOperator::BSpline, Border::Mirror, None)?;
    let sampler = Sampler::new(Arc::new(m), Kernel::Linear)?;
    let (w, h, pixels) = slice_image(&sampler, 0.0, 4)?;
    let hi = pixels.iter().fold(0.0f32, |a, &v| a.max(v));
    wrote.file(
        "ml41_gradient_magnitude_z0.png",
        |path| io::png::write_gray(path, w, h, &pixels, 0.0, hi),
        format!("|∇| (cubic B-spline derivative), slice z = 0, {w}x{h} (4x), window 0..{hi:.1}"),
    )
}

pub fn run(out: &Path) -> Result<()> {
    let start = std::time::Instant::now();
    std::fs::create_dir_all(out).map_err(|e| Error::io_at(out, e))?;
    // One bar over the steps, on a terminal only.
    let bar = progress_bar("demo");
    let mut done = 0;
    let mut step = || {
        done += 1;
        bar(done as f64 / STEPS as f64);
    };
    let mut wrote = Wrote::new(out);
    let n = 41;
    let g = marschner_lobb(n)?;
    wrote.file(
        "marschner_lobb_41.nrrd",
        |path| io::write_grid(&g, path, &GridWriteOptions::default()),
        format!("Marschner–Lobb volume, {n}³ float samples on [-1,1]³"),
    )?;

    // All three slice images share the analytic slice's value range as window.
    let scale = 4;
    let (w, h) = ((n - 1) * scale + 1, (n - 1) * scale + 1);
    let ml = MarschnerLobb::default();
    let exact: Vec<f32> = image_points(w, h, [-1.0, -1.0], [1.0, 1.0], 0.0)
        .into_iter()
        .map(|p| ml.value(p) as f32)
        .collect();
    let (lo, hi) = value_range(exact.iter().map(|&v| f64::from(v)));
    let (lo, hi) = (lo as f32, hi as f32);
    let shared = Arc::new(g.clone());
    for kernel in accuracy::STUDY_KERNELS {
        let sampler = Sampler::new(shared.clone(), kernel)?;
        let (w, h, pixels) = slice_image(&sampler, 0.0, scale)?;
        let name = kernel.name();
        wrote.file(
            format!("ml41_slice_z0_{name}_4x.png"),
            |path| io::png::write_gray(path, w, h, &pixels, lo, hi),
            format!("central slice z = 0, {name} reconstruction, {w}x{h} (4x)"),
        )?;
    }
    wrote.file(
        "ml_slice_z0_exact.png",
        |path| io::png::write_gray(path, w, h, &exact, lo, hi),
        format!("the analytic signal on the same slice, {w}x{h}"),
    )?;
    step();

    curvilinear_demo(&mut wrote, &ml)?;
    step();
    bilateral_demo(&mut wrote, &g)?;
    step();
    gradient_demo(&mut wrote, &g)?;
    step();
    surface::demo(&mut wrote, &g)?;
    step();
    tet::demo(&mut wrote, &g, &ml)?;
    step();
    delaunay::demo(&mut wrote, &ml)?;
    step();
    subdivide::demo(&mut wrote)?;
    step();
    hexsubdivide::demo(&mut wrote)?;
    step();
    render::demo(&mut wrote, &g)?;
    step();
    let stack = slices::contours(&g, slices::AxisName::Z, 0.5, None, None)?;
    wrote.file(
        "ml_slices_iso0.5.txt",
        |path| io::polygon_stack::write(path, &stack),
        format!(
            "marching squares on every z-slice at 0.5: {}",
            slices::summary(&stack)
        ),
    )?;
    step();

    crate::tile::demo(&mut wrote)?;
    step();

    let points = 100_000;
    let rows = accuracy::marschner_lobb_study(n, points)?;
    wrote.text(
        "recon_accuracy.md",
        &accuracy::format_table(n, points, &rows),
        "reconstruction accuracy on Marschner–Lobb 41³, every kernel",
    )?;
    step();

    println!("Tessera {} demo: wrote", tessera::VERSION);
    for (path, what) in &wrote.files {
        println!("  {:<40} {what}", path.display());
    }
    println!(
        "demo: {} files in {} ({STEPS} steps, {:.1} s)",
        wrote.files.len(),
        out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
