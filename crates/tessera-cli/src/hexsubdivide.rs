//! The `hexsubdivide` subcommand (MLCS on hexahedral meshes) and the demo's
//! creased L-shaped block.

use std::path::{Path, PathBuf};
use std::time::Instant;

use tessera::hex::{hex_block, hex_l_block, HexMesh};
use tessera::io;

use crate::demo::Wrote;
use tessera::subdiv::{subdivide_hex, subdivide_hex_with_progress, HexTags, MlcsOptions};
use tessera::{Error, Result};

use crate::progress_bar;

#[derive(clap::Args)]
pub struct HexSubdivideArgs {
    /// The base mesh: a VTK legacy unstructured grid of hexahedra (.vtk), or
    /// `block:NXxNYxNZ` for a generated block of NX × NY × NZ unit cells.
    mesh: String,
    /// Refinement levels.
    #[arg(long, default_value_t = 1)]
    levels: usize,
    /// A tags file: lines `corner v`, `edge a b`, `face a b c d` (0-based
    /// vertex indices; docs/mlcs-files.md).
    #[arg(long)]
    creases: Option<PathBuf>,
    /// Also make crease edges of the boundary edges whose two faces' normals
    /// differ by more than this angle (degrees, in (0, 180)).
    #[arg(long)]
    feature_angle: Option<f64>,
    /// Plain multi-linear subdivision: split only, no centroid smoothing.
    #[arg(long)]
    split_only: bool,
    /// The subdivided mesh (ASCII VTK legacy unstructured grid).
    #[arg(short, long)]
    output: PathBuf,
    /// Also write the subdivided mesh's boundary quads as OBJ.
    #[arg(long)]
    boundary: Option<PathBuf>,
}

/// The mesh a `mesh` argument names: a file, or `block:NXxNYxNZ`.
fn base_mesh(mesh: &str) -> Result<HexMesh> {
    let Some(dims) = mesh.strip_prefix("block:") else {
        return io::read_hex_vtk(Path::new(mesh));
    };
    let bad = || {
        Error::invalid(format!(
            "{mesh:?}: expected block:NXxNYxNZ with three positive cell counts, e.g. block:20x20x20"
        ))
    };
    let n: Vec<usize> = dims
        .split('x')
        .map(|d| d.parse().ok().filter(|&d| d > 0))
        .collect::<Option<_>>()
        .ok_or_else(bad)?;
    let n: [usize; 3] = n.try_into().map_err(|_| bad())?;
    hex_block(n, [1.0; 3]).map_err(|e| Error::new(e.kind, format!("{mesh:?}: {}", e.message)))
}

/// Runs `tessera hex-subdivide`.
pub fn run(args: &HexSubdivideArgs) -> Result<()> {
    let mesh = base_mesh(&args.mesh)?;
    let tags = match &args.creases {
        Some(path) => io::read_hex_tags(path)?,
        None => HexTags::default(),
    };
    let options = MlcsOptions {
        feature_angle: args.feature_angle,
        smooth: !args.split_only,
    };
    let start = Instant::now();
    // Tags that name no vertex, edge or face of the mesh are an error in
    // the tags file: the message names it.
    let bar = progress_bar("MLCS");
    let out = subdivide_hex_with_progress(&mesh, args.levels, &tags, &options, Some(&bar))
        .map_err(
            |e| match (&args.creases, e.message.starts_with("tagged ")) {
                (Some(path), true) => io::naming(path, e),
                _ => e,
            },
        )?;
    let seconds = start.elapsed().as_secs_f64();
    io::write_hex_vtk(&out, &args.output)?;
    if let Some(path) = &args.boundary {
        io::write_hex_boundary_obj(&out, path)?;
    }
    let scheme = if args.split_only {
        "multi-linear split"
    } else {
        "MLCS"
    };
    println!(
        "input: {} hexes, {} vertices ({} corner, {} edge, {} face tags)",
        mesh.num_hexes(),
        mesh.num_vertices(),
        tags.corners.len(),
        tags.edges.len(),
        tags.faces.len()
    );
    println!(
        "output: {} hexes, {} vertices after {} levels of {scheme}",
        out.num_hexes(),
        out.num_vertices(),
        args.levels
    );
    println!("min Jacobian: {:e}", out.min_jacobian());
    println!(
        "time: {:.3} s ({:.1} million output hexes/s)",
        seconds,
        out.num_hexes() as f64 / seconds.max(1e-9) / 1e6
    );
    println!("wrote {}", args.output.display());
    if let Some(path) = &args.boundary {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// The demo's L-shaped block (4 × 4 cells without a 2 × 2 quadrant, 2
/// layers) and its MLCS level 2 with a 60° feature angle, so its sharp
/// edges are creases and its corners stay put; the result's boundary as OBJ.
pub fn demo(wrote: &mut Wrote) -> Result<()> {
    let base = hex_l_block(4, 2, 2)?;
    wrote.file(
        "hex_lblock.vtk",
        |path| io::write_hex_vtk(&base, path),
        format!(
            "L-shaped hex block: {} hexes, {} vertices",
            base.num_hexes(),
            base.num_vertices()
        ),
    )?;
    let levels = 2;
    let options = MlcsOptions {
        feature_angle: Some(60.0),
        smooth: true,
    };
    let mesh = subdivide_hex(&base, levels, &HexTags::default(), &options)?;
    wrote.file(
        "hex_lblock_mlcs.vtk",
        |path| io::write_hex_vtk(&mesh, path),
        format!(
            "that block, MLCS level {levels}, 60° creases: {} hexes, min Jacobian {:.3e}",
            mesh.num_hexes(),
            mesh.min_jacobian()
        ),
    )?;
    wrote.file(
        "hex_lblock_mlcs_boundary.obj",
        |path| io::write_hex_boundary_obj(&mesh, path),
        "its boundary quads",
    )
}
