//! The `tile` subcommand: a surface from a stack of planar cross-sections
//! (a polygon-stack file, one label of a label volume, or one ROI of a
//! DICOM RT structure set, whose ROIs `--list` names).

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use tessera::contour::PolygonStack;
use tessera::io::{self, polygon_stack};
use tessera::tiling::{
    check_surface, check_tets, tetrahedralize_with_progress, tile_with_progress, Orientation,
    Sections, SurfaceChecks, TetChecks, TileOptions,
};
use tessera::Result;

use crate::slices::AxisName;

#[derive(Args)]
pub struct TileArgs {
    /// A polygon stack (`tessera-polygon-stack 1` text, as `tessera slices`
    /// writes), with --label a label volume (.nrrd, .nhdr, .vtk, .inr[.gz]), or with
    /// --roi or --list a DICOM RT structure set.
    input: PathBuf,
    /// The surface to write, by extension (.ply, .obj, .off, .vtk, .stl).
    #[arg(short, long, required_unless_present = "list")]
    output: Option<PathBuf>,
    /// List the ROIs of a DICOM RT structure set and stop.
    #[arg(long, conflicts_with_all = ["label", "roi"])]
    list: bool,
    /// Tile this ROI (by name) of a DICOM RT structure set; its contours'
    /// inside and outside come from their nesting.
    #[arg(long, value_name = "NAME", conflicts_with = "label")]
    roi: Option<String>,
    /// Tile this label of a label volume (an integer sample value).
    #[arg(long, allow_negative_numbers = true)]
    label: Option<f64>,
    /// With --label: contour every K-th slice (0, K, 2K, …).
    #[arg(long, value_name = "K", default_value_t = 1, requires = "label")]
    every: usize,
    /// With --label: the axis the slices are normal to.
    #[arg(long, value_enum, default_value_t = AxisName::Z, requires = "label")]
    axis: AxisName,
    /// Take inside and outside from the nesting alone, reversing contours
    /// whose winding disagrees (else outer contours must run
    /// counter-clockwise and holes clockwise).
    #[arg(long)]
    from_nesting: bool,
    /// Roof the first and last slices' regions this far beyond them (world
    /// units) instead of capping them flat; needed for a single slice.
    #[arg(long, value_name = "D", default_value_t = 0.0)]
    end_roof: f64,
    /// Also fill the surface with tetrahedra, slab by slab, and write them
    /// here (.vtk or TetGen .ele/.node).
    #[arg(long, value_name = "MESH")]
    tets: Option<PathBuf>,
}

/// Reads the stack (or contours the label), tiles it, writes the surface
/// and prints counts, the surface's checks and the time.
pub fn run(args: &TileArgs) -> Result<()> {
    if args.list {
        for r in io::rtstruct::list(&args.input)? {
            let volume = r
                .volume
                .map_or(String::new(), |v| format!(", ROIVolume {v}"));
            println!(
                "ROI {} \"{}\": {} contours, {} closed planar{volume}",
                r.number, r.name, r.contours, r.closed_planar
            );
        }
        return Ok(());
    }
    let output = args
        .output
        .as_ref()
        .expect("clap requires -o without --list");
    let stack = match (&args.roi, args.label) {
        (Some(name), _) => io::rtstruct::read_roi(&args.input, name)?,
        (None, Some(label)) => {
            let grid = io::read_grid(&args.input)?;
            PolygonStack::from_label(&grid, label, args.axis as usize, args.every)?
        }
        (None, None) => polygon_stack::read(&args.input)?,
    };
    if let Some(path) = &args.tets {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !["vtk", "ele", "node"].contains(&ext) {
            return Err(tessera::Error::invalid(format!(
                "{}: unknown tetrahedral mesh format (expected .vtk, .ele or .node)",
                path.display()
            )));
        }
    }
    let orientation = if args.from_nesting || args.roi.is_some() {
        Orientation::FromNesting
    } else {
        Orientation::Checked
    };
    let start = Instant::now();
    let sections = Sections::new(&stack, orientation)?;
    let bar = crate::progress_bar("tile");
    let options = TileOptions {
        end_roof: args.end_roof,
    };
    let surface = tile_with_progress(&sections, &options, Some(&bar))?;
    let seconds = start.elapsed().as_secs_f64();
    // The tets come before anything is written: a surface they cannot fill
    // leaves no files behind.
    let tets = match &args.tets {
        Some(_) => {
            let start = Instant::now();
            let bar = crate::progress_bar("tets");
            let tets = tetrahedralize_with_progress(&sections, &surface, Some(&bar))?;
            Some((tets, start.elapsed().as_secs_f64()))
        }
        None => None,
    };
    io::write_surface(&surface, output)?;
    println!(
        "wrote {}: {} from {}, in {seconds:.3} s",
        output.display(),
        crate::surface::summary(&surface),
        crate::slices::summary(&stack)
    );
    println!("{}", checks_line(&check_surface(&surface, &sections)?));
    if let (Some(path), Some((tets, seconds))) = (&args.tets, tets) {
        io::write_tetmesh(path, &tets.mesh.to_data())?;
        println!(
            "wrote {}: {} tets over {} vertices, in {seconds:.3} s",
            path.display(),
            tets.mesh.num_tets(),
            tets.mesh.num_points()
        );
        println!("{}", tet_checks_line(&check_tets(&surface, &tets.mesh)?));
    }
    Ok(())
}

/// The checks of the tets between slices, on one line.
fn tet_checks_line(c: &TetChecks) -> String {
    format!(
        "tet checks {}: inverted {}, boundary is the surface {}, volume {:.6} (surface {:.6}), \
         Steiner points {}, dihedral angles {:.2}..{:.2} degrees, radius ratio min {:.4} mean {:.4}",
        if c.passed() { "passed" } else { "FAILED" },
        c.inverted,
        if c.boundary_is_surface { "yes" } else { "no" },
        c.volume,
        c.surface_volume,
        c.steiner_points,
        c.quality.min_dihedral.min,
        c.quality.max_dihedral.max,
        c.quality.radius_ratio.min,
        c.quality.radius_ratio.mean
    )
}

/// The checks of a tiled surface, on one line.
fn checks_line(c: &SurfaceChecks) -> String {
    let yes = |b: bool| if b { "yes" } else { "no" };
    format!(
        "checks {}: closed {}, edge-manifold {}, oriented {}, self-intersections {}, contour \
         edges missing {}, triangles across slice planes {}; Euler characteristic {}, volume \
         {:.6}, area {:.6}",
        if c.passed() { "passed" } else { "FAILED" },
        yes(c.closed),
        yes(c.edge_manifold),
        yes(c.oriented),
        c.self_intersections,
        c.missing_contour_edges,
        c.crossing_triangles,
        c.euler_characteristic,
        c.volume,
        c.area
    )
}

/// The demo's tiling: a torus label (tube radius 7 voxels about a circle of
/// radius 14 in the y-z plane of a 64³ volume), every 2nd slice along z
/// contoured (one section where a slice cuts the ring's top or bottom, two
/// where it cuts both sides: 1 → 2 → 1 branching) and tiled into a closed
/// solid of genus 1; the surface (PLY), its checks, the tets between its
/// slices (VTK) with theirs, and a CPU rendering.
pub fn demo(wrote: &mut crate::demo::Wrote) -> Result<()> {
    let n = 64;
    let c = 31.5;
    let (major, minor) = (14.0, 7.0);
    let mut labels = vec![0.0f32; n * n * n];
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let (x, y, z) = (i as f64 - c, j as f64 - c, k as f64 - c);
                if (y.hypot(z) - major).hypot(x) <= minor {
                    labels[i + n * (j + n * k)] = 1.0;
                }
            }
        }
    }
    let grid = tessera::grid::Grid::new([n; 3], [0.0; 3], [1.0; 3], labels)?;
    let stack = PolygonStack::from_label(&grid, 1.0, 2, 2)?;
    let sections = Sections::new(&stack, Orientation::Checked)?;
    let surface = tessera::tiling::tile(&sections)?;
    let checks = check_surface(&surface, &sections)?;
    let exact = 2.0 * std::f64::consts::PI.powi(2) * major * minor * minor;
    wrote.file(
        "tiled_torus.ply",
        |path| io::write_surface(&surface, path),
        format!(
            "contour tiling of a torus label sliced across its axis (1 → 2 → 1 branching, \
             every 2nd slice): {} vertices, {} triangles; {} (the analytic torus: {exact:.0} \
             voxels)",
            checks.vertices,
            checks.triangles,
            checks_line(&checks)
        ),
    )?;
    let tets = tetrahedralize_with_progress(&sections, &surface, None)?;
    let tet_checks = check_tets(&surface, &tets.mesh)?;
    wrote.file(
        "tiled_torus_tets.vtk",
        |path| io::write_tetmesh(path, &tets.mesh.to_data()),
        format!(
            "the tiled torus filled with tets slab by slab (Meshing II): {} tets; {}",
            tet_checks.tets,
            tet_checks_line(&tet_checks)
        ),
    )?;
    let r = tessera::render::backend::Renderer::new(tessera::render::backend::Preference::Cpu)?;
    wrote.file(
        "tiled_torus.png",
        |path| crate::render::mesh_png(&r, &surface, (480, 360), path),
        "the tiled torus, CPU rendering",
    )
}
