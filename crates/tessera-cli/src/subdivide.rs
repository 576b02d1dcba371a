//! The `subdivide` subcommand and the demo's subdivision surfaces.

use crate::progress_bar;
use std::path::PathBuf;

use clap::ValueEnum;
use tessera::io;

use crate::demo::Wrote;
use tessera::io::{read_creases, read_shape, write_shape};
use tessera::subdiv::{
    butterfly_with_progress, subdivide_centroid_with_progress, tag_features, Boundary, Creasing,
    LoopOptions, LoopWeights, Refiner, SubdivShape, Tags, TriangleRule, INFINITELY_SHARP,
};
use tessera::surface::{shapes, SurfaceMesh};
use tessera::{Error, Result};

use crate::surface::summary;

/// A subdivision scheme.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Scheme {
    /// Catmull–Clark with OpenSubdiv's Catmark rules (creases, corners,
    /// holes, boundary and triangle options).
    Catmark,
    /// Catmull–Clark as bilinear subdivision and centroid averaging: equal
    /// to catmark where every vertex has valence 4; no tags.
    Centroid,
    /// The interpolating modified butterfly (Zorin et al.) on triangles; no
    /// tags.
    Butterfly,
    /// Loop with OpenSubdiv's Loop rules, for triangle meshes (creases,
    /// corners, holes, boundary options; the triangle rule is ignored).
    Loop,
}

/// `--loop-weights`.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LoopWeightsName {
    /// Loop's original β(n) (OpenSubdiv, CGAL, VTK).
    Loop,
    /// Warren's β(n) = 3/(8n).
    Warren,
}

/// `--boundary`.
#[derive(Clone, Copy, ValueEnum)]
pub enum BoundaryName {
    EdgeOnly,
    EdgeAndCorner,
    None,
}

/// `--triangles`.
#[derive(Clone, Copy, ValueEnum)]
pub enum TrianglesName {
    Catmark,
    Smooth,
}

/// `--creasing`.
#[derive(Clone, Copy, ValueEnum)]
pub enum CreasingName {
    Uniform,
    Chaikin,
}

#[derive(clap::Args)]
pub struct SubdivideArgs {
    /// The base mesh: .obj (with OpenSubdiv `t` tags), .ply, .off, .vtk or
    /// .stl. OBJ and OFF faces may list a vertex twice (`f 4 3 5 5`, a quad
    /// collapsed at a pole); catmark and loop refine them as OpenSubdiv does.
    mesh: PathBuf,
    /// The subdivision scheme.
    #[arg(long, value_enum, default_value = "catmark")]
    scheme: Scheme,
    /// Refinement levels.
    #[arg(long, default_value_t = 1)]
    levels: usize,
    /// A crease file (lines `crease v0 v1 sharpness`, `corner v sharpness`,
    /// `hole f`; 0-based; docs/subdiv-files.md), added to the OBJ tags.
    #[arg(long)]
    creases: Option<PathBuf>,
    /// Boundary interpolation (default: the OBJ tag, else edge-only).
    #[arg(long, value_enum)]
    boundary: Option<BoundaryName>,
    /// Triangle rule (default: the OBJ tag, else catmark).
    #[arg(long, value_enum)]
    triangles: Option<TrianglesName>,
    /// Semi-sharp crease decay (default: the OBJ tag, else uniform).
    #[arg(long, value_enum)]
    creasing: Option<CreasingName>,
    /// Loop's smooth vertex weights.
    #[arg(long, value_enum, default_value = "loop")]
    loop_weights: LoopWeightsName,
    /// Also make infinitely sharp every edge whose faces meet at more than
    /// this dihedral angle (degrees), with corners where such edges meet.
    #[arg(long)]
    feature_angle: Option<f64>,
    /// The subdivided surface (.obj, .ply, .off, .vtk, .stl by extension).
    #[arg(short, long)]
    output: PathBuf,
}

/// Appends `more`'s tags to `tags`.
fn extend(tags: &mut Tags, more: Tags) {
    tags.creases.extend(more.creases);
    tags.corners.extend(more.corners);
    tags.holes.extend(more.holes);
}

/// The base shape with the command line's tags and options applied.
fn shape(args: &SubdivideArgs) -> Result<SubdivShape> {
    let mut shape = read_shape(&args.mesh)?;
    if let Some(path) = &args.creases {
        let tags = read_creases(path, &shape.mesh)?;
        extend(&mut shape.tags, tags);
    }
    if let Some(angle) = args.feature_angle {
        let tags = tag_features(&shape.mesh, angle)?;
        extend(&mut shape.tags, tags);
    }
    match args.boundary {
        Some(BoundaryName::EdgeOnly) => shape.boundary = Boundary::EdgeOnly,
        Some(BoundaryName::EdgeAndCorner) => shape.boundary = Boundary::EdgeAndCorner,
        Some(BoundaryName::None) => shape.boundary = Boundary::None,
        None => {}
    }
    match args.triangles {
        Some(TrianglesName::Catmark) => shape.triangles = TriangleRule::Catmark,
        Some(TrianglesName::Smooth) => shape.triangles = TriangleRule::Smooth,
        None => {}
    }
    match args.creasing {
        Some(CreasingName::Uniform) => shape.crease_method = Creasing::Uniform,
        Some(CreasingName::Chaikin) => shape.crease_method = Creasing::Chaikin,
        None => {}
    }
    Ok(shape)
}

/// Subdivides `shape` by `scheme` (`weights`: Loop's β).
fn subdivide(
    shape: &SubdivShape,
    scheme: Scheme,
    weights: LoopWeights,
    levels: usize,
) -> Result<SurfaceMesh> {
    let m = &shape.mesh;
    match scheme {
        Scheme::Loop => {
            let options = LoopOptions {
                boundary: shape.boundary,
                creasing: shape.crease_method,
                weights,
            };
            let refiner = Refiner::loop_with_progress(
                m.num_vertices(),
                m.offsets(),
                m.indices(),
                &shape.tags,
                &options,
                levels,
                Some(&progress_bar("refine")),
            )?;
            refiner.surface(levels, m.positions())
        }
        Scheme::Catmark => {
            let refiner = Refiner::catmark_with_progress(
                m.num_vertices(),
                m.offsets(),
                m.indices(),
                &shape.tags,
                &shape.catmark_options(),
                levels,
                Some(&progress_bar("refine")),
            )?;
            refiner.surface(levels, m.positions())
        }
        Scheme::Centroid => {
            untagged(shape, "the centroid scheme")?;
            subdivide_centroid_with_progress(m, levels, Some(&progress_bar("centroid")))
        }
        Scheme::Butterfly => {
            untagged(shape, "the butterfly scheme")?;
            butterfly_with_progress(m, levels, Some(&progress_bar("butterfly")))
        }
    }
}

/// Refuses tags and non-default options for a scheme that has none.
fn untagged(shape: &SubdivShape, scheme: &str) -> Result<()> {
    if shape.tags != Tags::default()
        || shape.boundary != Boundary::EdgeOnly
        || shape.triangles != TriangleRule::Catmark
        || shape.crease_method != Creasing::Uniform
    {
        return Err(Error::invalid(format!(
            "{scheme} takes no creases, corners, holes, boundary, triangle or creasing options"
        )));
    }
    Ok(())
}

/// Runs `tessera subdivide`.
pub fn run(args: &SubdivideArgs) -> Result<()> {
    let shape = shape(args)?;
    let weights = match args.loop_weights {
        LoopWeightsName::Loop => LoopWeights::Loop,
        LoopWeightsName::Warren => LoopWeights::Warren,
    };
    if weights != LoopWeights::Loop && args.scheme != Scheme::Loop {
        return Err(Error::invalid(
            "--loop-weights applies to --scheme loop only",
        ));
    }
    let out = subdivide(&shape, args.scheme, weights, args.levels)?;
    io::write_surface(&out, &args.output)?;
    let tags = &shape.tags;
    println!(
        "wrote {}: {} levels from {} vertices, {} faces ({} creases, {} corners, {} holes): {}",
        args.output.display(),
        args.levels,
        shape.mesh.num_vertices(),
        shape.mesh.num_faces(),
        tags.creases.len(),
        tags.corners.len(),
        tags.holes.len(),
        summary(&out)
    );
    Ok(())
}

/// The demo's creased cube: creases of sharpness 1, 2.5 and ∞ on three
/// parallel edges and an infinitely sharp corner at (1, 1, 1).
pub fn creased_cube() -> SubdivShape {
    let mut shape = SubdivShape::new(shapes::cube());
    shape.tags = Tags {
        creases: vec![([0, 1], 1.0), ([2, 3], 2.5), ([4, 5], INFINITELY_SHARP)],
        corners: vec![(7, INFINITELY_SHARP)],
        holes: Vec::new(),
    };
    shape
}

/// The demo's subdivision surfaces: the creased cube (its tagged base
/// shape and Catmull–Clark level 3) and a 16 × 8 torus at level 3.
pub fn demo(wrote: &mut Wrote) -> Result<()> {
    let cube = creased_cube();
    wrote.file(
        "creased_cube_base.obj",
        |path| write_shape(&cube, path),
        "the unit cube with creases of sharpness 1, 2.5, ∞ and a corner (OBJ t tags)",
    )?;
    let levels = 3;
    let torus = SubdivShape::new(shapes::torus(1.0, 0.4, 16, 8)?);
    for (shape, name, what) in [
        (&cube, "creased_cube_catmark3.obj", "that cube"),
        (&torus, "torus_catmark3.obj", "16 × 8 quad torus"),
    ] {
        let surface = subdivide(shape, Scheme::Catmark, LoopWeights::Loop, levels)?;
        wrote.file(
            name,
            |path| io::write_surface(&surface, path),
            format!(
                "{what}, Catmull–Clark level {levels}: {}",
                summary(&surface)
            ),
        )?;
    }
    Ok(())
}
