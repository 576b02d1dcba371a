//! The `tessera` command-line tool: the demo, and one subcommand per capability.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod curve;
mod delaunay;
mod hexsubdivide;
mod render;
mod slices;
mod subdivide;
mod surface;
mod tet;

use clap::{Parser, Subcommand, ValueEnum};
use std::sync::Arc;

use tessera::contour::AmbiguousFaces;
use tessera::filter::bilateral::noise::add_gaussian_noise;
use tessera::filter::bilateral::{bilateral, BilateralMethod, BilateralOptions};
use tessera::filter::{
    gaussian, gradient, gradient_magnitude, Border, GaussianOptions, GradientOperator, SigmaUnits,
};
use tessera::grid::{marschner_lobb, CurvilinearGrid, Grid, MarschnerLobb, Outside, SampleOptions};
use tessera::io::{self, GridWriteOptions};
use tessera::recon::{accuracy, resample, Geometry, Kernel, Sampler, SamplerOptions};
use tessera::Result;

#[derive(Parser)]
#[command(
    name = "tessera",
    version,
    about = "Tessera: scientific-visualization building blocks"
)]
struct Cli {
    /// Worker threads (0: one per core).
    #[arg(long, global = true, default_value_t = 0)]
    threads: usize,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Writes the built-in Marschner–Lobb volume and its renderings to a folder.
    Demo {
        /// Output folder.
        #[arg(short, long, alias = "out", default_value = "out")]
        output: PathBuf,
    },
    /// Prints a volume's geometry, scalar type and value range.
    Info {
        /// The volume (.nrrd, .nhdr, .vtk).
        file: PathBuf,
    },
    /// Writes the Marschner–Lobb volume with n³ samples (.nrrd, .nhdr, .vtk or .raw).
    MarschnerLobb {
        /// Samples per axis.
        #[arg(short, default_value_t = 41)]
        n: usize,
        /// The volume file to write.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Samples a volume at a point and prints value, gradient and (C² kernels) Hessian.
    Sample {
        /// The volume (.nrrd, .nhdr, .vtk).
        file: PathBuf,
        /// The point's x (world units).
        #[arg(allow_negative_numbers = true)]
        x: f64,
        /// The point's y (world units).
        #[arg(allow_negative_numbers = true)]
        y: f64,
        /// The point's z (world units).
        #[arg(allow_negative_numbers = true)]
        z: f64,
        #[command(flatten)]
        kernel: KernelArgs,
        /// Outside the domain: clamp, report, or a constant value.
        #[arg(long, default_value = "clamp")]
        outside: String,
    },
    /// Resamples a volume onto a new lattice with any kernel (like vtkImageResize).
    Resample {
        /// The volume to resample (.nrrd, .nhdr, .vtk).
        input: PathBuf,
        /// The volume file to write.
        #[arg(short, long)]
        output: PathBuf,
        /// New sample counts "nx,ny,nz" spanning the same bounds.
        #[arg(long, value_parser = parse_triple::<usize>, conflicts_with = "spacing")]
        dims: Option<[usize; 3]>,
        /// New spacing "sx,sy,sz" (world units) over the same bounds.
        #[arg(long, value_parser = parse_triple::<f64>)]
        spacing: Option<[f64; 3]>,
        #[command(flatten)]
        kernel: KernelArgs,
    },
    /// Prints the Marschner–Lobb accuracy table of every reconstruction kernel.
    Accuracy {
        /// Samples per axis.
        #[arg(short, default_value_t = 41)]
        n: usize,
        /// Random interior points to measure at.
        #[arg(long, default_value_t = 100_000)]
        points: usize,
    },
    /// Edge-preserving bilateral filter, brute force or permutohedral lattice.
    Bilateral {
        /// The volume to filter (.nrrd, .nhdr, .vtk).
        input: PathBuf,
        /// The volume file to write.
        #[arg(short, long)]
        output: PathBuf,
        /// Spatial σ: one value or "sx,sy,sz" (voxels; world units with --world).
        #[arg(long, value_parser = parse_sigma)]
        sigma: [f64; 3],
        /// Range σ, in sample units.
        #[arg(long)]
        sigma_range: f64,
        /// The permutohedral lattice (fast, approximate) or brute force (exact).
        #[arg(long, value_enum, default_value_t = BilateralMethodName::Lattice)]
        method: BilateralMethodName,
        /// Truncation radius ceil(factor·σ) voxels (brute force; also bounds σ).
        #[arg(long, default_value_t = 3.0)]
        radius_factor: f64,
        /// σ in world units instead of voxels.
        #[arg(long)]
        world: bool,
    },
    /// Gaussian smoothing e^(−d²/2σ²) as vtkImageGaussianSmooth (renormalised at the border).
    Smooth {
        /// The volume to smooth (.nrrd, .nhdr, .vtk).
        input: PathBuf,
        /// The volume file to write.
        #[arg(short, long)]
        output: PathBuf,
        /// σ: one value or "sx,sy,sz" (voxels; world units with --world).
        #[arg(long, value_parser = parse_sigma)]
        sigma: [f64; 3],
        /// Radius ⌊factor·σ⌋ voxels.
        #[arg(long, default_value_t = 3.0)]
        radius_factor: f64,
        /// σ in world units instead of voxels.
        #[arg(long)]
        world: bool,
    },
    /// Gradient (world units) written as OUT_x, OUT_y, OUT_z, or its magnitude as OUT.
    Gradient {
        /// The volume (.nrrd, .nhdr, .vtk).
        input: PathBuf,
        /// The volume file to write (OUT_x, OUT_y, OUT_z, or OUT with --magnitude).
        #[arg(short, long)]
        output: PathBuf,
        /// The derivative operator.
        #[arg(long, value_enum, default_value_t = GradientName::Sobel44)]
        operator: GradientName,
        /// Write |∇| to OUTPUT instead of the three components.
        #[arg(long)]
        magnitude: bool,
    },
    /// Prints a tet mesh's sizes, attributes and quality statistics (.ele, .node, .vtk).
    #[command(name = "tet-info", alias = "tetinfo")]
    TetInfo {
        /// The tet mesh (.ele, .node, .vtk).
        mesh: PathBuf,
    },
    /// Locates points (.xyz/.txt/.pts, .obj, .ply, .node) in a tet mesh and interpolates an attribute.
    Locate {
        /// The tet mesh (.ele, .node, .vtk).
        mesh: PathBuf,
        /// The points (.xyz/.txt/.pts, .obj, .ply, .node).
        points: PathBuf,
        /// Output text file: one line "tet value" per point (tet −1 outside).
        #[arg(short, long)]
        output: PathBuf,
        /// Attribute to interpolate (default: the first).
        #[arg(long)]
        attribute: Option<String>,
    },
    /// Delaunay-tetrahedralizes points (.node, .xyz, .pts, .txt, .obj, .ply); writes
    /// TetGen .node/.ele/.face (the convex hull) or a .vtk unstructured grid.
    Delaunay {
        /// The points (.node, .xyz, .pts, .txt, .obj, .ply).
        points: PathBuf,
        /// The mesh to write (.ele with .node/.face beside it, or .vtk).
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Marching-squares contours of a volume's slices at an iso-value, written
    /// as a polygon stack (text: `tessera-polygon-stack 1`).
    Slices {
        /// The volume (.nrrd, .nhdr, .vtk).
        volume: PathBuf,
        /// The axis the slices are normal to.
        #[arg(long, value_enum, default_value_t = slices::AxisName::Z)]
        axis: slices::AxisName,
        /// Iso-value; the region above it is the inside (contours run counter-clockwise around it).
        #[arg(long)]
        iso: f64,
        /// Only slice N (0-based) instead of every slice.
        #[arg(long, value_name = "N")]
        index: Option<usize>,
        /// The polygon-stack file to write.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Splits every cell of a volume into 5 or 6 tets and writes the mesh (.vtk or .ele).
    TetrahedralizeGrid {
        /// The volume (.nrrd, .nhdr, .vtk).
        input: PathBuf,
        /// The tet mesh to write (.vtk or .ele).
        #[arg(short, long)]
        output: PathBuf,
        /// Tets per cell: 5 or 6.
        #[arg(long, default_value_t = 6)]
        split: u32,
    },
    /// Prints a surface mesh's sizes, topology (manifold, closed, oriented, Euler
    /// characteristic, boundary edges), area, volume and bounding box
    /// (.obj, .ply, .off, .vtk, .stl).
    #[command(name = "surf-info", alias = "surfinfo")]
    SurfInfo {
        /// The surface mesh (.obj, .ply, .off, .vtk, .stl).
        mesh: PathBuf,
    },
    /// Extracts the isosurface at --iso of a volume by marching cubes (closed and
    /// manifold wherever the level set stays inside the grid; samples > iso inside),
    /// or with --attribute of a tet mesh by marching tetrahedra, and writes it by
    /// extension (.ply, .obj, .off, .vtk, .stl).
    Isosurface {
        /// A volume (.nrrd, .nhdr, .vtk), or a tet mesh with --attribute.
        volume: PathBuf,
        /// Treat the input as a tet mesh (.ele, .vtk unstructured grid) and contour
        /// this vertex attribute.
        #[arg(long)]
        attribute: Option<String>,
        /// The iso-value.
        #[arg(long, allow_negative_numbers = true)]
        iso: f64,
        /// The surface file to write.
        #[arg(short, long)]
        output: PathBuf,
        /// Leave out per-vertex normals.
        #[arg(long)]
        no_normals: bool,
        /// How ambiguous faces are cut: the asymptotic decider, a fixed
        /// rule (join-above, separate-above), or `vtk`: vtkFlyingEdges3D's
        /// triangles (samples >= iso inside, VTK's case table).
        #[arg(long, value_enum, default_value = "decider")]
        ambiguous: AmbiguousName,
    },
    /// Converts a surface mesh between formats, by extension (.obj, .ply, .off, .vtk,
    /// .stl); what a format cannot hold (normals, attributes) is dropped.
    #[command(name = "surf-convert", alias = "surfconvert")]
    SurfConvert {
        /// The surface mesh to read.
        input: PathBuf,
        /// The surface mesh to write.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Subdivides a surface mesh (Catmull–Clark, centroid averaging or
    /// butterfly; creases, corners and holes from
    /// OpenSubdiv-style OBJ `t` tags, a crease file or a feature angle) and writes
    /// the last level by extension (.obj, .ply, .off, .vtk, .stl).
    Subdivide(subdivide::SubdivideArgs),
    /// Subdivides a polyline (uniform cubic B-spline or interpolating 4-point
    /// scheme, open or closed) from a text file of points.
    SubdivideCurve(curve::CurveArgs),
    /// Subdivides a hexahedral mesh by MLCS (multi-linear split and centroid
    /// smoothing; boundaries, creases and corners by the dimension rule) and
    /// writes it as a VTK legacy unstructured grid.
    #[command(name = "hex-subdivide", alias = "hexsubdivide")]
    HexSubdivide(hexsubdivide::HexSubdivideArgs),
    /// Renders a volume (DVR, MIP or an isosurface) or a surface mesh to a PNG,
    /// with a camera viewing the whole bounding box; prints the backend used.
    Render(render::RenderArgs),
    /// Converts a volume between formats by extension: reads .nrrd, .nhdr or
    /// .vtk; writes .nrrd, .nhdr, .vtk or .raw (samples only, little endian:
    /// a .raw file has no header, so it is written, never read).
    Convert {
        /// The volume to read (.nrrd, .nhdr, .vtk).
        input: PathBuf,
        /// The volume file to write (.nrrd, .nhdr, .vtk, .raw).
        #[arg(short, long)]
        output: PathBuf,
        /// gzip-compress NRRD data.
        #[arg(long)]
        gzip: bool,
        /// Write VTK legacy files as ASCII instead of BINARY.
        #[arg(long)]
        ascii: bool,
    },
}

/// A reconstruction kernel chosen on the command line.
#[derive(clap::Args)]
struct KernelArgs {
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
enum KernelName {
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
    fn kernel(&self) -> Kernel {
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
fn parse_triple<T: std::str::FromStr>(s: &str) -> std::result::Result<[T; 3], String> {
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

fn main() -> ExitCode {
    render::quiet_device_probe();
    let cli = Cli::parse();
    // Inside Tessera's pool, so that a large allocation that fails comes
    // back as an error (see tessera::memory) rather than an abort.
    let result = tessera::parallel::set_num_threads(cli.threads)
        .and_then(|_| tessera::parallel::install(|| run(cli.command)))
        .and_then(|r| r);
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("tessera: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(command: Command) -> Result<()> {
    match command {
        Command::Demo { output } => demo(&output),
        Command::Info { file } => {
            let g = io::read_grid(&file)?;
            print_info(&file, &g);
            Ok(())
        }
        Command::MarschnerLobb { n, output } => {
            let g = marschner_lobb(n)?;
            io::write_grid(&g, &output, &GridWriteOptions::default())?;
            println!("wrote {} ({n}³ Marschner–Lobb samples)", output.display());
            Ok(())
        }
        Command::Sample {
            file,
            x,
            y,
            z,
            kernel,
            outside,
        } => {
            let kernel = kernel.kernel();
            let sampler = Sampler::new(Arc::new(io::read_grid(&file)?), kernel)?;
            let options = SamplerOptions {
                outside: parse_outside(&outside)?,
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
        Command::Resample {
            input,
            output,
            dims,
            spacing,
            kernel,
        } => {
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
            let out = resample(&sampler, &target, &SamplerOptions::default())?;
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
        Command::Accuracy { n, points } => {
            let rows = accuracy::marschner_lobb_study(n, points)?;
            print!("{}", accuracy::format_table(n, points, &rows));
            Ok(())
        }
        Command::Bilateral {
            input,
            output,
            sigma,
            sigma_range,
            method,
            radius_factor,
            world,
        } => {
            let options = BilateralOptions {
                method: match method {
                    BilateralMethodName::Lattice => BilateralMethod::Lattice,
                    BilateralMethodName::Brute => BilateralMethod::Brute,
                },
                sigma_range,
                radius_factor,
                units: if world {
                    SigmaUnits::World
                } else {
                    SigmaUnits::Voxels
                },
            };
            let g = io::read_grid(&input)?;
            let bar = progress_bar("bilateral");
            let out = bilateral(&g, sigma, &options, Some(&bar))?;
            io::write_grid(&out, &output, &GridWriteOptions::default())?;
            println!("wrote {}", output.display());
            Ok(())
        }
        Command::Smooth {
            input,
            output,
            sigma,
            radius_factor,
            world,
        } => {
            let g = io::read_grid(&input)?;
            let options = GaussianOptions {
                units: if world {
                    SigmaUnits::World
                } else {
                    SigmaUnits::Voxels
                },
                radius_factor,
                ..Default::default()
            };
            let bar = progress_bar("smooth");
            let out = gaussian(&g, sigma, &options, Some(&bar))?;
            io::write_grid(&out, &output, &GridWriteOptions::default())?;
            println!("wrote {}", output.display());
            Ok(())
        }
        Command::Gradient {
            input,
            output,
            operator,
            magnitude,
        } => {
            let g = io::read_grid(&input)?;
            let op = operator.operator();
            let bar = progress_bar("gradient");
            if magnitude {
                let m = gradient_magnitude(&g, op, Border::Clamp, Some(&bar))?;
                io::write_grid(&m, &output, &GridWriteOptions::default())?;
                println!("wrote {}", output.display());
                return Ok(());
            }
            let d = gradient(&g, op, Border::Clamp, Some(&bar))?;
            let stem = output.with_extension("");
            let ext = output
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
                io::write_grid(&c, &path, &GridWriteOptions::default())?;
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::TetInfo { mesh } => {
            print!("{}", tet::info(&tet::load(&mesh)?)?);
            Ok(())
        }
        Command::Locate {
            mesh,
            points,
            output,
            attribute,
        } => {
            let m = tet::load(&mesh)?;
            let p = io::read_points(&points)?;
            let text = tet::locate(&m, &p, attribute.as_deref())?;
            std::fs::write(&output, text).map_err(|e| tessera::Error::io_at(&output, e))?;
            println!("located {} points, wrote {}", p.len(), output.display());
            Ok(())
        }
        Command::Slices {
            volume,
            axis,
            iso,
            index,
            output,
        } => {
            print!("{}", slices::run(&volume, axis, iso, index, &output)?);
            Ok(())
        }
        Command::Render(args) => {
            print!("{}", render::run(&args)?);
            Ok(())
        }
        Command::Delaunay { points, output } => {
            print!("{}", delaunay::run(&points, &output)?);
            Ok(())
        }
        Command::TetrahedralizeGrid {
            input,
            output,
            split,
        } => {
            let split = match split {
                5 => tessera::tet::CellSplit::Five,
                6 => tessera::tet::CellSplit::Six,
                _ => return Err(tessera::Error::invalid("--split must be 5 or 6")),
            };
            let m = tet::tetrahedralize(&input, &output, split)?;
            println!(
                "wrote {}: {} vertices, {} tets",
                output.display(),
                m.num_points(),
                m.num_tets()
            );
            Ok(())
        }
        Command::Isosurface {
            volume,
            iso,
            output,
            no_normals,
            ambiguous,
            attribute,
        } => {
            if let Some(name) = attribute {
                let mesh = tet::load(&volume)?;
                let index = mesh.attribute_index(&name).ok_or_else(|| {
                    tessera::Error::invalid(format!("{}: no attribute {name:?}", volume.display()))
                })?;
                let m = tessera::contour::marching_tetrahedra(&mesh, index, iso)?;
                io::write_surface(&m, &output)?;
                println!("wrote {}: {}", output.display(), surface::summary(&m));
                return Ok(());
            }
            let g = io::read_grid(&volume)?;
            let start = std::time::Instant::now();
            let options = tessera::contour::IsosurfaceOptions {
                normals: !no_normals,
                fields: &[],
                ambiguous_faces: match ambiguous {
                    AmbiguousName::Decider => AmbiguousFaces::Decider,
                    AmbiguousName::JoinAbove => AmbiguousFaces::JoinAbove,
                    AmbiguousName::SeparateAbove => AmbiguousFaces::SeparateAbove,
                    AmbiguousName::Vtk => AmbiguousFaces::Vtk,
                },
            };
            let m = tessera::contour::marching_cubes(&g, iso, &options)?;
            let seconds = start.elapsed().as_secs_f64();
            io::write_surface(&m, &output)?;
            println!(
                "wrote {}: {} in {:.3} s",
                output.display(),
                surface::summary(&m),
                seconds
            );
            Ok(())
        }
        Command::SurfInfo { mesh } => {
            print!("{}", surface::info(&io::read_surface(&mesh)?));
            Ok(())
        }
        Command::SurfConvert { input, output } => {
            let m = io::read_surface(&input)?;
            io::write_surface(&m, &output)?;
            println!(
                "wrote {} ({} vertices, {} faces)",
                output.display(),
                m.num_vertices(),
                m.num_faces()
            );
            Ok(())
        }
        Command::Subdivide(args) => subdivide::run(&args),
        Command::SubdivideCurve(args) => curve::run(&args),
        Command::HexSubdivide(args) => hexsubdivide::run(&args),
        Command::Convert {
            input,
            output,
            gzip,
            ascii,
        } => {
            let g = io::read_grid(&input)?;
            io::write_grid(&g, &output, &GridWriteOptions { gzip, ascii })?;
            println!("wrote {}", output.display());
            Ok(())
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum AmbiguousName {
    Decider,
    JoinAbove,
    SeparateAbove,
    Vtk,
}

fn parse_outside(s: &str) -> Result<Outside> {
    match s {
        "clamp" => Ok(Outside::Clamp),
        "report" => Ok(Outside::Report),
        v => v
            .parse::<f32>()
            .ok()
            .filter(|c| c.is_finite())
            .map(Outside::Constant)
            .ok_or_else(|| {
                tessera::Error::invalid(format!(
                    "--outside: expected clamp, report or a number, got {v:?}"
                ))
            }),
    }
}

fn print_info(path: &Path, g: &Grid) {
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

/// Saves by extension: .nrrd (attached), .nhdr (detached), .vtk, .raw (little endian).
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

#[derive(Clone, Copy, ValueEnum)]
enum BilateralMethodName {
    Lattice,
    Brute,
}

/// Parses "s" (all axes) or "sx,sy,sz".
fn parse_sigma(s: &str) -> std::result::Result<[f64; 3], String> {
    match s.parse::<f64>() {
        Ok(v) => Ok([v; 3]),
        Err(_) => parse_triple(s),
    }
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

#[derive(Clone, Copy, ValueEnum)]
enum GradientName {
    Central,
    Sobel44,
    Sobel32,
    VtkSobel,
    BSpline,
}

impl GradientName {
    fn operator(self) -> GradientOperator {
        match self {
            GradientName::Central => GradientOperator::CentralDifference,
            GradientName::Sobel44 => GradientOperator::Sobel44,
            GradientName::Sobel32 => GradientOperator::Sobel32,
            GradientName::VtkSobel => GradientOperator::VtkSobel,
            GradientName::BSpline => GradientOperator::BSpline,
        }
    }
}

/// The sample points of a w×h image of the rectangle [lo, hi] in the plane
/// at height z: x to the right, y up (row 0 at the top), corners included.
pub(crate) fn image_points(
    w: usize,
    h: usize,
    lo: [f64; 2],
    hi: [f64; 2],
    z: f64,
) -> Vec<[f64; 3]> {
    (0..w * h)
        .map(|p| {
            let (col, row) = (p % w, h - 1 - p / w);
            [
                lo[0] + (hi[0] - lo[0]) * col as f64 / (w - 1) as f64,
                lo[1] + (hi[1] - lo[1]) * row as f64 / (h - 1) as f64,
                z,
            ]
        })
        .collect()
}

/// A 40-column progress bar on stderr; never cancels.
fn progress_bar(label: &'static str) -> impl Fn(f64) -> bool + Sync {
    move |f: f64| {
        let n = (f * 40.0).round() as usize;
        eprint!(
            "\r{label} [{}{}] {:3.0}%",
            "#".repeat(n),
            ".".repeat(40 - n),
            f * 100.0
        );
        if f >= 1.0 {
            eprintln!();
        }
        true
    }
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

fn demo(out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).map_err(|e| tessera::Error::io_at(out, e))?;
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

    let (path, what) = curvilinear_demo(out, &ml)?;
    wrote.push((path, what));
    wrote.extend(bilateral_demo(out, &g)?);
    wrote.push(gradient_demo(out, &g)?);
    wrote.extend(surface::demo(out, &g)?);
    wrote.extend(tet::demo(out, &g, &ml)?);
    wrote.extend(delaunay::demo(out, &ml)?);
    wrote.extend(subdivide::demo(out)?);
    wrote.extend(hexsubdivide::demo(out)?);
    wrote.extend(render::demo(out, &g)?);
    let stack = slices::contours(&g, slices::AxisName::Z, 0.5, None)?;
    let path = out.join("ml_slices_iso0.5.txt");
    io::polygon_stack::write(&path, &stack)?;
    wrote.push((
        path,
        format!(
            "marching squares on every z-slice at 0.5: {}",
            slices::summary(&stack)
        ),
    ));

    let points = 100_000;
    let rows = accuracy::marschner_lobb_study(n, points)?;
    let path = out.join("recon_accuracy.md");
    std::fs::write(&path, accuracy::format_table(n, points, &rows))
        .map_err(|e| tessera::Error::io_at(&path, e))?;
    wrote.push((
        path,
        "reconstruction accuracy on Marschner–Lobb 41³, every kernel".into(),
    ));

    println!("Tessera {} demo: wrote", tessera::VERSION);
    for (path, what) in wrote {
        println!("  {:<40} {what}", path.display());
    }
    Ok(())
}
