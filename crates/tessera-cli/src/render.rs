//! The `render` subcommand (volumes and surface meshes to PNG) and the
//! demo's renderings of Marschner–Lobb.
//!
//! The camera is [`fit_camera`] of the volume's or mesh's bounding box: a
//! perspective view of its centre from the direction (2, −3, 2) (in front,
//! right, above), +z up, 30° field of view, far enough that the whole box
//! shows.

use std::path::{Path, PathBuf};

use clap::ValueEnum;
use tessera::grid::Grid;
use tessera::io;

use crate::demo::Wrote;
use tessera::render::backend::{fit_camera, Backend, Preference, Renderer};
use tessera::render::cpu::MeshRender;
use tessera::render::{Filter, Image, Mode, Phong, TransferFunction, VolumeRender};
use tessera::{Error, Result};

/// Keeps the Vulkan device probe quiet on a machine without a Wayland
/// session. Mesa's implicit layer `VK_LAYER_MESA_device_select` looks for
/// the GPU that drives the display by connecting to Wayland, and libwayland
/// prints "error: XDG_RUNTIME_DIR is invalid or not set in the environment."
/// when there is no session, though rendering then succeeds: users read it
/// as a failure. Without a session there is no display GPU for the layer to
/// put first, so it is turned off (its documented `NODEVICE_SELECT=1`)
/// unless the user set that variable. Nothing else changes: wgpu still
/// picks the adapter, and a device that fails still fails with its message.
/// Runs first in `main`, before any thread exists, so setting the variable
/// is sound.
pub fn quiet_device_probe() {
    let session = std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| Path::new(&d).is_dir());
    if !session && std::env::var_os("NODEVICE_SELECT").is_none() {
        std::env::set_var("NODEVICE_SELECT", "1");
    }
}

/// Arguments of `tessera render`.
#[derive(clap::Args)]
pub struct RenderArgs {
    /// A volume (.nrrd, .nhdr, .vtk) or a surface mesh (.ply, .obj,
    /// .off, .stl).
    input: PathBuf,
    /// Transfer function: `ramp` (grey, opacity 0.5 per voxel, over the
    /// volume's range) or `ramp:LO:HI` (over [LO, HI]).
    #[arg(long, default_value = "ramp")]
    tf: String,
    /// Direct volume rendering, maximum intensity projection or an isosurface.
    #[arg(long, value_enum, default_value_t = ModeName::Dvr)]
    mode: ModeName,
    /// The isovalue of --mode iso.
    #[arg(long, allow_negative_numbers = true)]
    iso: Option<f32>,
    /// Reconstruction filter of the volume samples.
    #[arg(long, value_enum, default_value_t = FilterName::Linear)]
    filter: FilterName,
    /// Headlight Blinn–Phong shading by the gradient (isosurfaces are
    /// always shaded).
    #[arg(long)]
    shade: bool,
    /// The pre-integrated transfer function (DVR).
    #[arg(long)]
    preintegrated: bool,
    /// Sampling distance in voxels (a ray takes at most 131072 samples: a
    /// smaller step is refused, naming the smallest one for the volume).
    #[arg(long, default_value_t = 0.5)]
    step: f32,
    /// Image size in pixels, WxH.
    #[arg(long, value_parser = parse_size, default_value = "512x512")]
    size: (usize, usize),
    /// `gpu` (wgpu), `cpu` (the reference renderer), or `auto`: the GPU when
    /// there is one, else the CPU.
    #[arg(long, value_enum, default_value_t = BackendName::Auto)]
    backend: BackendName,
    /// The PNG to write (8-bit RGBA).
    #[arg(short, long)]
    output: PathBuf,
}

#[derive(Clone, Copy, ValueEnum)]
enum ModeName {
    Dvr,
    Mip,
    Iso,
}

#[derive(Clone, Copy, ValueEnum)]
enum FilterName {
    Linear,
    /// The interpolating cubic B-spline.
    Cubic,
    CatmullRom,
}

#[derive(Clone, Copy, ValueEnum)]
enum BackendName {
    /// The GPU when available, else the CPU reference (with a notice).
    Auto,
    Gpu,
    Cpu,
}

/// Parses "WxH".
fn parse_size(s: &str) -> std::result::Result<(usize, usize), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WxH, got {s:?}"))?;
    let n = |t: &str| {
        t.trim()
            .parse::<usize>()
            .ok()
            .filter(|&v| v > 0)
            .ok_or_else(|| format!("bad image size {s:?}: sides must be positive integers"))
    };
    Ok((n(w)?, n(h)?))
}

/// The transfer function named by `--tf` for `grid`.
fn transfer_function(spec: &str, grid: &Grid) -> Result<TransferFunction> {
    let parts: Vec<&str> = spec.split(':').collect();
    match parts.as_slice() {
        ["ramp"] => {
            let [lo, hi] = grid.range();
            TransferFunction::ramp(lo, if hi > lo { hi } else { lo + 1.0 }, 0.5, 256)
        }
        ["ramp", lo, hi] => {
            let v = |t: &str| {
                t.parse::<f32>()
                    .map_err(|_| Error::invalid(format!("--tf {spec}: bad number {t:?}")))
            };
            TransferFunction::ramp(v(lo)?, v(hi)?, 0.5, 256)
        }
        _ => Err(Error::invalid(format!(
            "--tf {spec}: expected `ramp` or `ramp:LO:HI`"
        ))),
    }
}

/// Whether `path` names a surface mesh (by extension) rather than a volume.
fn is_mesh(path: &Path) -> bool {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    matches!(ext.as_deref(), Some("ply" | "obj" | "off" | "stl"))
}

/// The renderer for `--backend`, with the lines saying which backend runs.
fn renderer(backend: BackendName) -> Result<(Renderer, String)> {
    let r = Renderer::new(match backend {
        BackendName::Auto => Preference::Auto,
        BackendName::Gpu => Preference::Gpu,
        BackendName::Cpu => Preference::Cpu,
    })?;
    let mut text = match r.backend() {
        Backend::Gpu(g) => format!("backend: {} ({})\n", r.name(), g.backend()),
        Backend::Cpu => format!("backend: {}\n", r.name()),
    };
    if let Some(notice) = r.notice() {
        text.push_str(&format!("notice: {notice}\n"));
    }
    Ok((r, text))
}

/// Renders `mesh` at `size` with `r` under the fitted camera and writes the
/// PNG `path`.
pub fn mesh_png(
    r: &Renderer,
    mesh: &tessera::surface::SurfaceMesh,
    (width, height): (usize, usize),
    path: &Path,
) -> Result<()> {
    let [lo, hi] = mesh
        .bounding_box()
        .ok_or_else(|| Error::invalid("the mesh has no vertices"))?;
    let params = MeshRender {
        width,
        height,
        ..MeshRender::new(fit_camera(lo, hi)?)
    };
    let bar = crate::progress_bar("render");
    let (image, _) = r.render_mesh_with_progress(mesh, &params, Some(&bar))?;
    write_png(path, &image)
}

fn write_png(path: &Path, image: &Image) -> Result<()> {
    io::png::write_rgb8(path, image.width, image.height, 4, &image.to_rgba8())
}

/// Runs `tessera render`; returns what to print.
pub fn run(args: &RenderArgs) -> Result<String> {
    let (w, h) = args.size;
    if is_mesh(&args.input) {
        let mesh = io::surface::read_surface(&args.input)?;
        if mesh.num_vertices() == 0 {
            return Err(Error::invalid(format!(
                "{}: the mesh has no vertices",
                args.input.display()
            )));
        }
        let (r, mut text) = renderer(args.backend)?;
        mesh_png(&r, &mesh, (w, h), &args.output)?;
        text.push_str(&format!(
            "wrote {} ({w}x{h}, {} faces)\n",
            args.output.display(),
            mesh.num_faces()
        ));
        return Ok(text);
    }
    let grid = io::read_grid(&args.input)?;
    let [lo, hi] = grid.bounds();
    let mut params = VolumeRender::new(fit_camera(lo, hi)?, &grid)?;
    params.width = w;
    params.height = h;
    params.tf = transfer_function(&args.tf, &grid)?;
    params.mode = match (args.mode, args.iso) {
        (ModeName::Dvr, _) => Mode::Dvr,
        (ModeName::Mip, _) => Mode::Mip,
        (ModeName::Iso, Some(value)) => Mode::Iso { value },
        (ModeName::Iso, None) => return Err(Error::invalid("--mode iso needs --iso VALUE")),
    };
    params.filter = match args.filter {
        FilterName::Linear => Filter::Linear,
        FilterName::Cubic => Filter::CubicBSpline,
        FilterName::CatmullRom => Filter::CatmullRom,
    };
    params.shading = args.shade.then(Phong::default);
    params.preintegrated = args.preintegrated;
    params.step = args.step;
    params.validate()?;
    let (r, mut text) = renderer(args.backend)?;
    let bar = crate::progress_bar("render");
    let image = r.render_volume_with_progress(&grid, &params, Some(&bar))?;
    write_png(&args.output, &image)?;
    text.push_str(&format!(
        "wrote {} ({w}x{h}, {:?}, {:?} filter, step {})\n",
        args.output.display(),
        params.mode,
        params.filter,
        params.step
    ));
    Ok(text)
}

/// The demo's renderings of `g` (Marschner–Lobb) at 256², on the automatic
/// backend (printed): shaded DVR of a ramp over [0.3, 0.7] with trilinear
/// and with cubic B-spline filtering, and the 0.5 isosurface.
pub fn demo(wrote: &mut Wrote, g: &Grid) -> Result<()> {
    let (r, text) = renderer(BackendName::Auto)?;
    print!("render {text}");
    let [lo, hi] = g.bounds();
    let mut params = VolumeRender::new(fit_camera(lo, hi)?, g)?;
    (params.width, params.height) = (256, 256);
    params.tf = TransferFunction::ramp(0.3, 0.7, 0.5, 256)?;
    params.shading = Some(Phong::default());
    let n = g.dims()[0];
    for (name, mode, filter, what) in [
        (
            "ml_dvr_linear.png",
            Mode::Dvr,
            Filter::Linear,
            "DVR, trilinear",
        ),
        (
            "ml_dvr_cubic.png",
            Mode::Dvr,
            Filter::CubicBSpline,
            "DVR, interpolating cubic B-spline",
        ),
        (
            "ml_iso.png",
            Mode::Iso { value: 0.5 },
            Filter::Linear,
            "isosurface 0.5, trilinear",
        ),
    ] {
        params.mode = mode;
        params.filter = filter;
        let image = r.render_volume(g, &params)?;
        wrote.file(
            name,
            |path| write_png(path, &image),
            format!("Marschner–Lobb {n}³ {what}, shaded, 256x256 ({})", r.name()),
        )?;
    }
    Ok(())
}
