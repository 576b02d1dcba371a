//! The volume commands: info, marschner-lobb, sample, resample, accuracy,
//! bilateral, smooth, gradient and convert.

use clap::ValueEnum;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use tessera::filter::bilateral::{bilateral, BilateralMethod, BilateralOptions};
use tessera::filter::{
    gaussian, gradient, gradient_magnitude, Border, GaussianOptions, GradientOperator, SigmaUnits,
};
use tessera::grid::{marschner_lobb, Grid, Outside};
use tessera::io::{self, GridWriteOptions};
use tessera::recon::{accuracy, resample_with_progress, Geometry, Kernel, Sampler, SamplerOptions};
use tessera::Result;

use crate::progress_bar;

/// Prints a volume's geometry, scalar type and value range.
#[derive(clap::Args)]
pub struct InfoArgs {
    /// The volume (.nrrd, .nhdr, .vtk).
    pub file: PathBuf,
}

/// Writes the Marschner–Lobb volume with n³ samples (.nrrd, .nhdr, .vtk or .raw).
#[derive(clap::Args)]
pub struct MarschnerLobbArgs {
    /// Samples per axis.
    #[arg(short, default_value_t = 41)]
    pub n: usize,
    /// The volume file to write.
    #[arg(short, long)]
    pub output: PathBuf,
}

/// Samples a volume at a point and prints value, gradient and (C² kernels) Hessian.
#[derive(clap::Args)]
pub struct SampleArgs {
    /// The volume (.nrrd, .nhdr, .vtk).
    pub file: PathBuf,
    /// The point's x (world units).
    #[arg(allow_negative_numbers = true)]
    pub x: f64,
    /// The point's y (world units).
    #[arg(allow_negative_numbers = true)]
    pub y: f64,
    /// The point's z (world units).
    #[arg(allow_negative_numbers = true)]
    pub z: f64,
    #[command(flatten)]
    pub kernel: KernelArgs,
    /// Outside the domain: clamp to the border, report (NaN value and
    /// gradient, "inside false"), or the constant --outside-value.
    #[arg(long, value_enum, default_value_t = OutsideName::Clamp)]
    pub outside: OutsideName,
    /// The value outside with --outside constant.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub outside_value: f32,
}

/// `sample --outside`.
#[derive(Clone, Copy, ValueEnum)]
pub enum OutsideName {
    Clamp,
    Report,
    Constant,
}

/// Resamples a volume onto a new lattice with any kernel (like vtkImageResize).
#[derive(clap::Args)]
pub struct ResampleArgs {
    /// The volume to resample (.nrrd, .nhdr, .vtk).
    pub input: PathBuf,
    /// The volume file to write.
    #[arg(short, long)]
    pub output: PathBuf,
    /// New sample counts "nx,ny,nz" spanning the same bounds.
    #[arg(long, value_parser = parse_triple::<usize>, conflicts_with = "spacing")]
    pub dims: Option<[usize; 3]>,
    /// New spacing "sx,sy,sz" (world units) over the same bounds.
    #[arg(long, value_parser = parse_triple::<f64>)]
    pub spacing: Option<[f64; 3]>,
    #[command(flatten)]
    pub kernel: KernelArgs,
}

/// Prints the Marschner–Lobb accuracy table of every reconstruction kernel.
#[derive(clap::Args)]
pub struct AccuracyArgs {
    /// Samples per axis.
    #[arg(short, default_value_t = 41)]
    pub n: usize,
    /// Random interior points to measure at.
    #[arg(long, default_value_t = 100_000)]
    pub points: usize,
}

/// Edge-preserving bilateral filter, brute force or permutohedral lattice.
#[derive(clap::Args)]
pub struct BilateralArgs {
    /// The volume to filter (.nrrd, .nhdr, .vtk).
    pub input: PathBuf,
    /// The volume file to write.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Spatial σ: one value or "sx,sy,sz" (voxels; world units with --world).
    #[arg(long, value_parser = parse_sigma)]
    pub sigma: [f64; 3],
    /// Range σ, in sample units.
    #[arg(long)]
    pub sigma_range: f64,
    /// The permutohedral lattice (fast, approximate) or brute force (exact).
    #[arg(long, value_enum, default_value_t = BilateralMethodName::Lattice)]
    pub method: BilateralMethodName,
    /// Truncation radius ceil(factor·σ) voxels (brute force; also bounds σ).
    #[arg(long, default_value_t = 3.0)]
    pub radius_factor: f64,
    /// σ in world units instead of voxels.
    #[arg(long)]
    pub world: bool,
}

/// Gaussian smoothing e^(−d²/2σ²) as vtkImageGaussianSmooth (renormalised at the border).
#[derive(clap::Args)]
pub struct SmoothArgs {
    /// The volume to smooth (.nrrd, .nhdr, .vtk).
    pub input: PathBuf,
    /// The volume file to write.
    #[arg(short, long)]
    pub output: PathBuf,
    /// σ: one value or "sx,sy,sz" (voxels; world units with --world).
    #[arg(long, value_parser = parse_sigma)]
    pub sigma: [f64; 3],
    /// Radius ⌊factor·σ⌋ voxels.
    #[arg(long, default_value_t = 3.0)]
    pub radius_factor: f64,
    /// σ in world units instead of voxels.
    #[arg(long)]
    pub world: bool,
}

/// Gradient (world units) written as OUT_x, OUT_y, OUT_z, or its magnitude as OUT.
#[derive(clap::Args)]
pub struct GradientArgs {
    /// The volume (.nrrd, .nhdr, .vtk).
    pub input: PathBuf,
    /// The volume file to write (OUT_x, OUT_y, OUT_z, or OUT with --magnitude).
    #[arg(short, long)]
    pub output: PathBuf,
    /// The derivative operator.
    #[arg(long, value_enum, default_value_t = GradientName::Sobel44)]
    pub operator: GradientName,
    /// Write |∇| to OUTPUT instead of the three components.
    #[arg(long)]
    pub magnitude: bool,
}

/// Converts a volume between formats by extension: reads .nrrd, .nhdr or
/// .vtk; writes .nrrd, .nhdr, .vtk or .raw (samples only, little endian:
/// a .raw file has no header, so it is written, never read).
#[derive(clap::Args)]
pub struct ConvertArgs {
    /// The volume to read (.nrrd, .nhdr, .vtk).
    pub input: PathBuf,
    /// The volume file to write (.nrrd, .nhdr, .vtk, .raw).
    #[arg(short, long)]
    pub output: PathBuf,
    /// gzip-compress NRRD data.
    #[arg(long)]
    pub gzip: bool,
    /// Write VTK legacy files as ASCII instead of BINARY.
    #[arg(long)]
    pub ascii: bool,
}

/// `tessera info`.
pub fn run_info(args: InfoArgs) -> Result<()> {
    let InfoArgs { file } = args;
    let g = io::read_grid(&file)?;
    print_info(&file, &g);
    Ok(())
}

/// `tessera marschner-lobb`.
pub fn run_marschner_lobb(args: MarschnerLobbArgs) -> Result<()> {
    let MarschnerLobbArgs { n, output } = args;
    let g = marschner_lobb(n)?;
    io::write_grid(&g, &output, &GridWriteOptions::default())?;
    println!("wrote {} ({n}³ Marschner–Lobb samples)", output.display());
    Ok(())
}

/// `tessera sample`.
pub fn run_sample(args: SampleArgs) -> Result<()> {
    let SampleArgs {
        file,
        x,
        y,
        z,
        kernel,
        outside,
        outside_value,
    } = args;
    let kernel = kernel.kernel();
    let sampler = Sampler::new(Arc::new(io::read_grid(&file)?), kernel)?;
    let options = SamplerOptions {
        outside: match outside {
            OutsideName::Clamp => Outside::Clamp,
            OutsideName::Report => Outside::Report,
            OutsideName::Constant => Outside::Constant(outside_value),
        },
        ..Default::default()
    };
    let s = sampler.sample([x, y, z], &options)?;
    println!("kernel {}", kernel.name());
    println!("value {}", s.value);
    println!(
        "gradient {} {} {}",
        s.gradient[0], s.gradient[1], s.gradient[2]
    );
    if kernel.is_c2() {
        let h = s.hessian;
        println!(
            "hessian xx {} xy {} xz {} yy {} yz {} zz {}",
            h[0], h[1], h[2], h[3], h[4], h[5]
        );
    }
    println!("inside {}", s.inside);
    Ok(())
}

/// `tessera resample`.
pub fn run_resample(args: ResampleArgs) -> Result<()> {
    let ResampleArgs {
        input,
        output,
        dims,
        spacing,
        kernel,
    } = args;
    let g = Arc::new(io::read_grid(&input)?);
    let target = match (dims, spacing) {
        (Some(d), _) => Geometry::covering(&g, d),
        (None, Some(s)) => {
            let [lo, hi] = g.bounds();
            let d = std::array::from_fn(|a| ((hi[a] - lo[a]) / s[a]).floor() as usize + 1);
            Geometry {
                dims: d,
                origin: lo,
                spacing: s,
            }
        }
        (None, None) => return Err(tessera::Error::invalid("give --dims or --spacing")),
    };
    let sampler = Sampler::new(g, kernel.kernel())?;
    let bar = progress_bar("resample");
    let out = resample_with_progress(&sampler, &target, &SamplerOptions::default(), Some(&bar))?;
    io::write_grid(&out, &output, &GridWriteOptions::default())?;
    let d = out.dims();
    println!(
        "wrote {} ({}x{}x{}, {})",
        output.display(),
        d[0],
        d[1],
        d[2],
        kernel.kernel().name()
    );
    Ok(())
}

/// `tessera accuracy`.
pub fn run_accuracy(args: AccuracyArgs) -> Result<()> {
    let AccuracyArgs { n, points } = args;
    let rows = accuracy::marschner_lobb_study(n, points)?;
    print!("{}", accuracy::format_table(n, points, &rows));
    Ok(())
}

/// `tessera bilateral`.
pub fn run_bilateral(args: BilateralArgs) -> Result<()> {
    let options = BilateralOptions {
        method: match args.method {
            BilateralMethodName::Lattice => BilateralMethod::Lattice,
            BilateralMethodName::Brute => BilateralMethod::Brute,
        },
        sigma_range: args.sigma_range,
        radius_factor: args.radius_factor,
        units: sigma_units(args.world),
    };
    let g = io::read_grid(&args.input)?;
    let bar = progress_bar("bilateral");
    let out = bilateral(&g, args.sigma, &options, Some(&bar))?;
    write(&out, &args.output)
}

/// `tessera smooth`.
pub fn run_smooth(args: SmoothArgs) -> Result<()> {
    let g = io::read_grid(&args.input)?;
    let options = GaussianOptions {
        units: sigma_units(args.world),
        radius_factor: args.radius_factor,
        ..Default::default()
    };
    let bar = progress_bar("smooth");
    let out = gaussian(&g, args.sigma, &options, Some(&bar))?;
    write(&out, &args.output)
}

/// `tessera gradient`.
pub fn run_gradient(args: GradientArgs) -> Result<()> {
    let g = io::read_grid(&args.input)?;
    let op = args.operator.operator();
    let bar = progress_bar("gradient");
    if args.magnitude {
        let m = gradient_magnitude(&g, op, Border::Clamp, Some(&bar))?;
        return write(&m, &args.output);
    }
    let d = gradient(&g, op, Border::Clamp, Some(&bar))?;
    let stem = args.output.with_extension("");
    let ext = args
        .output
        .extension()
        .map_or("nrrd".into(), |e| e.to_string_lossy());
    for (a, axis) in ["x", "y", "z"].iter().enumerate() {
        let c = Grid::new(
            g.dims(),
            g.origin(),
            g.spacing(),
            d.iter().map(|v| v[a]).collect(),
        )?;
        let path = PathBuf::from(format!("{}_{axis}.{ext}", stem.display()));
        write(&c, &path)?;
    }
    Ok(())
}

/// Writes a filter's result and says so.
fn write(g: &Grid, path: &Path) -> Result<()> {
    io::write_grid(g, path, &GridWriteOptions::default())?;
    println!("wrote {}", path.display());
    Ok(())
}

/// σ in world units with `--world`, else in voxels.
fn sigma_units(world: bool) -> SigmaUnits {
    if world {
        SigmaUnits::World
    } else {
        SigmaUnits::Voxels
    }
}

/// `tessera convert`.
pub fn run_convert(args: ConvertArgs) -> Result<()> {
    let ConvertArgs {
        input,
        output,
        gzip,
        ascii,
    } = args;
    let g = io::read_grid(&input)?;
    io::write_grid(&g, &output, &GridWriteOptions { gzip, ascii })?;
    println!("wrote {}", output.display());
    Ok(())
}

/// A reconstruction kernel chosen on the command line.
#[derive(clap::Args)]
pub(crate) struct KernelArgs {
    /// nearest, linear, catmull-rom, keys, bc, b-spline, notch, mitchell, interpolating-b-spline.
    #[arg(long, value_enum, default_value_t = KernelName::Linear)]
    kernel: KernelName,
    /// Keys' parameter v (with --kernel keys).
    #[arg(long, default_value_t = -0.5)]
    v: f64,
    /// BC-spline B (with --kernel bc).
    #[arg(long, default_value_t = 1.0 / 3.0)]
    b: f64,
    /// BC-spline C (with --kernel bc).
    #[arg(long, default_value_t = 1.0 / 3.0)]
    c: f64,
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum KernelName {
    Nearest,
    Linear,
    CatmullRom,
    Keys,
    Bc,
    BSpline,
    Notch,
    Mitchell,
    InterpolatingBSpline,
}

impl KernelArgs {
    pub(crate) fn kernel(&self) -> Kernel {
        match self.kernel {
            KernelName::Nearest => Kernel::Nearest,
            KernelName::Linear => Kernel::Linear,
            KernelName::CatmullRom => Kernel::CATMULL_ROM,
            KernelName::Keys => Kernel::Keys { v: self.v },
            KernelName::Bc => Kernel::Bc {
                b: self.b,
                c: self.c,
            },
            KernelName::BSpline => Kernel::B_SPLINE,
            KernelName::Notch => Kernel::NOTCH,
            KernelName::Mitchell => Kernel::MITCHELL,
            KernelName::InterpolatingBSpline => Kernel::InterpolatingBSpline,
        }
    }
}

/// Parses "a,b,c".
pub(crate) fn parse_triple<T: std::str::FromStr>(s: &str) -> std::result::Result<[T; 3], String> {
    let parts: Vec<T> = s
        .split(',')
        .map(|p| {
            p.trim()
                .parse::<T>()
                .map_err(|_| format!("bad number {p:?}"))
        })
        .collect::<std::result::Result<_, _>>()?;
    parts
        .try_into()
        .map_err(|_| format!("expected 3 comma-separated numbers, got {s:?}"))
}

pub(crate) fn print_info(path: &Path, g: &Grid) {
    let [lo, hi] = g.range();
    let b = g.bounds();
    println!("file     {}", path.display());
    println!(
        "dims     {} x {} x {}",
        g.dims()[0],
        g.dims()[1],
        g.dims()[2]
    );
    println!("origin   {:?}", g.origin());
    println!("spacing  {:?}", g.spacing());
    println!("bounds   {:?} .. {:?}", b[0], b[1]);
    println!("type     {:?}", g.scalar_type());
    println!("range    {lo} .. {hi}");
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum BilateralMethodName {
    Lattice,
    Brute,
}

/// Parses "s" (all axes) or "sx,sy,sz".
pub(crate) fn parse_sigma(s: &str) -> std::result::Result<[f64; 3], String> {
    match s.parse::<f64>() {
        Ok(v) => Ok([v; 3]),
        Err(_) => parse_triple(s),
    }
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum GradientName {
    Central,
    Sobel44,
    Sobel32,
    VtkSobel,
    BSpline,
}

impl GradientName {
    pub(crate) fn operator(self) -> GradientOperator {
        match self {
            GradientName::Central => GradientOperator::CentralDifference,
            GradientName::Sobel44 => GradientOperator::Sobel44,
            GradientName::Sobel32 => GradientOperator::Sobel32,
            GradientName::VtkSobel => GradientOperator::VtkSobel,
            GradientName::BSpline => GradientOperator::BSpline,
        }
    }
}
