//! The `tessera` command-line tool: the demo, and one subcommand per capability.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

mod curve;
mod delaunay;
mod demo;
mod hexsubdivide;
mod render;
mod slices;
mod subdivide;
mod surface;
mod tet;
mod tile;
mod volume;

use clap::{Parser, Subcommand, ValueEnum};

use tessera::contour::AmbiguousFaces;
use tessera::io;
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
    Info(volume::InfoArgs),
    /// Writes the Marschner–Lobb volume with n³ samples (.nrrd, .nhdr, .vtk or .raw).
    MarschnerLobb(volume::MarschnerLobbArgs),
    /// Samples a volume at a point and prints value, gradient and (C² kernels) Hessian.
    Sample(volume::SampleArgs),
    /// Resamples a volume onto a new lattice with any kernel (like vtkImageResize).
    Resample(volume::ResampleArgs),
    /// Prints the Marschner–Lobb accuracy table of every reconstruction kernel.
    Accuracy(volume::AccuracyArgs),
    /// Edge-preserving bilateral filter, brute force or permutohedral lattice.
    Bilateral(volume::BilateralArgs),
    /// Gaussian smoothing e^(−d²/2σ²) as vtkImageGaussianSmooth (renormalised at the border).
    Smooth(volume::SmoothArgs),
    /// Gradient (world units) written as OUT_x, OUT_y, OUT_z, or its magnitude as OUT.
    Gradient(volume::GradientArgs),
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
    /// Tiles a stack of planar cross-sections (a polygon-stack file, one
    /// label of a label volume, or one ROI of a DICOM RT structure set) into
    /// a closed triangle surface and writes it by extension; prints the
    /// surface's checks.
    Tile(tile::TileArgs),
    /// Renders a volume (DVR, MIP or an isosurface) or a surface mesh to a PNG,
    /// with a camera viewing the whole bounding box; prints the backend used.
    Render(render::RenderArgs),
    /// Converts a volume between formats by extension: reads .nrrd, .nhdr or
    /// .vtk; writes .nrrd, .nhdr, .vtk or .raw (samples only, little endian:
    /// a .raw file has no header, so it is written, never read).
    Convert(volume::ConvertArgs),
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
        Command::Demo { output } => demo::run(&output),
        Command::Info(args) => volume::run_info(args),
        Command::MarschnerLobb(args) => volume::run_marschner_lobb(args),
        Command::Sample(args) => volume::run_sample(args),
        Command::Resample(args) => volume::run_resample(args),
        Command::Accuracy(args) => volume::run_accuracy(args),
        Command::Bilateral(args) => volume::run_bilateral(args),
        Command::Smooth(args) => volume::run_smooth(args),
        Command::Gradient(args) => volume::run_gradient(args),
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
                let bar = progress_bar("isosurface");
                let m = tessera::contour::marching_tetrahedra_with_progress(
                    &mesh,
                    index,
                    iso,
                    Some(&bar),
                )?;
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
            let bar = progress_bar("isosurface");
            let m = tessera::contour::marching_cubes_with_progress(&g, iso, &options, Some(&bar))?;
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
        Command::Tile(args) => tile::run(&args),
        Command::Convert(args) => volume::run_convert(args),
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum AmbiguousName {
    Decider,
    JoinAbove,
    SeparateAbove,
    Vtk,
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

/// A 40-column progress bar on stderr when stderr is a terminal; never
/// cancels.
pub(crate) fn progress_bar(label: &'static str) -> impl Fn(f64) -> bool + Sync {
    // Drawn only for a person watching: a bar written to a log or a pipe is
    // noise (the command's summary line goes to stdout either way).
    let drawn = std::io::stderr().is_terminal();
    move |f: f64| {
        if drawn {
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
        }
        true
    }
}
