//! The `tile` subcommand: a surface from a stack of planar cross-sections
//! (a polygon-stack file, or one label of a label volume).

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use tessera::contour::PolygonStack;
use tessera::io::{self, polygon_stack};
use tessera::tiling::{tile_with_progress, Orientation, Sections};
use tessera::Result;

use crate::slices::AxisName;

#[derive(Args)]
pub struct TileArgs {
    /// A polygon stack (`tessera-polygon-stack 1` text, as `tessera slices`
    /// writes), or with --label a label volume (.nrrd, .nhdr, .vtk).
    input: PathBuf,
    /// The surface to write, by extension (.ply, .obj, .off, .vtk, .stl).
    #[arg(short, long)]
    output: PathBuf,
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
}

/// Reads the stack (or contours the label), tiles it, writes the surface
/// and prints counts, the surface's checks and the time.
pub fn run(args: &TileArgs) -> Result<()> {
    let stack = match args.label {
        Some(label) => {
            let grid = io::read_grid(&args.input)?;
            PolygonStack::from_label(&grid, label, args.axis as usize, args.every)?
        }
        None => polygon_stack::read(&args.input)?,
    };
    let orientation = if args.from_nesting {
        Orientation::FromNesting
    } else {
        Orientation::Checked
    };
    let start = Instant::now();
    let sections = Sections::new(&stack, orientation)?;
    let bar = crate::progress_bar("tile");
    let surface = tile_with_progress(&sections, Some(&bar))?;
    let seconds = start.elapsed().as_secs_f64();
    io::write_surface(&surface, &args.output)?;
    let t = surface.topology();
    let yes = |b: bool| if b { "yes" } else { "no" };
    println!(
        "wrote {}: {} from {}",
        args.output.display(),
        crate::surface::summary(&surface),
        crate::slices::summary(&stack)
    );
    println!(
        "closed: {}, edge-manifold: {}, oriented: {}, Euler characteristic {}, volume {:.6}, {seconds:.3} s",
        yes(t.is_closed()),
        yes(t.is_edge_manifold()),
        yes(t.is_consistently_oriented()),
        t.euler_characteristic(),
        surface.volume()
    );
    Ok(())
}

/// The demo's tiling: a ring label (the annulus 6 ≤ ρ ≤ 12 voxels about
/// the vertical axis of a 40³ volume, on slices 8 to 31), every 2nd slice
/// contoured and tiled into a closed solid with a hole (PLY).
pub fn demo(wrote: &mut crate::demo::Wrote) -> Result<()> {
    let n = 40;
    let mut labels = vec![0.0f32; n * n * n];
    for k in 8..32 {
        for j in 0..n {
            for i in 0..n {
                let rho = (i as f64 - 19.5).hypot(j as f64 - 19.5);
                if (6.0..=12.0).contains(&rho) {
                    labels[i + n * (j + n * k)] = 1.0;
                }
            }
        }
    }
    let grid = tessera::grid::Grid::new([n; 3], [0.0; 3], [1.0; 3], labels)?;
    let stack = PolygonStack::from_label(&grid, 1.0, 2, 2)?;
    let surface = tessera::tiling::tile(&Sections::new(&stack, Orientation::Checked)?)?;
    let t = surface.topology();
    wrote.file(
        "tiled_ring.ply",
        |path| io::write_surface(&surface, path),
        format!(
            "contour tiling of a ring label (every 2nd slice): {}, Euler characteristic {}, \
             volume {:.1} voxels (the annulus over 22 voxels: {:.1})",
            crate::surface::summary(&surface),
            t.euler_characteristic(),
            surface.volume(),
            std::f64::consts::PI * (144.0 - 36.0) * 22.0
        ),
    )
}
