//! The `delaunay` subcommand: Delaunay tetrahedralization of a point file.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use tessera::io;

use crate::demo::{gray_png, value_range, Wrote};
use tessera::tet::{delaunay, delaunay_with_progress, TetData};

use crate::progress_bar;
use tessera::{Error, Result};

/// How many merged duplicates the report lists.
const SHOWN_DUPLICATES: usize = 5;

/// Reads `input` (.node, .xyz, .pts, .txt, .obj, .ply), tetrahedralizes it
/// and writes `output`: TetGen base.node (every input point), base.ele and
/// base.face (the convex hull, outward, no markers) for `.ele`/`.node`, or a
/// VTK unstructured grid for `.vtk`. Returns the report to print.
pub fn run(input: &Path, output: &Path) -> Result<String> {
    // Refuse a bad output name before the work, not after it.
    let ext = output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let vtk = match ext.as_deref() {
        Some("vtk") => true,
        Some("ele" | "node") => false,
        _ => {
            return Err(Error::invalid(format!(
                "{}: unknown output format (expected .ele, .node or .vtk)",
                output.display()
            )))
        }
    };
    let start = Instant::now();
    let points = io::read_points(input)?;
    let read = start.elapsed();
    let start = Instant::now();
    let bar = progress_bar("delaunay");
    let d = delaunay_with_progress(points, Some(&bar))?;
    let tetrahedralize = start.elapsed();
    let mesh = &d.mesh;
    let hull: Vec<[u32; 3]> = mesh
        .boundary_faces()
        .iter()
        .map(|&h| mesh.half_face(h as usize))
        .collect();
    let hull_triangles = hull.len();
    let data = TetData {
        faces: hull,
        ..mesh.to_data()
    };
    let start = Instant::now();
    io::write_tetmesh(output, &data)?;
    let write = start.elapsed();

    let mut r = String::new();
    let _ = writeln!(
        r,
        "points {} (read from {} in {:.1} ms)",
        mesh.num_points(),
        input.display(),
        read.as_secs_f64() * 1e3
    );
    let _ = writeln!(r, "tets {}", mesh.num_tets());
    let _ = writeln!(r, "hull triangles {hull_triangles}");
    let shown: Vec<String> = d
        .duplicates
        .iter()
        .take(SHOWN_DUPLICATES)
        .map(|[dup, kept]| format!("{dup} = {kept}"))
        .collect();
    let more = d.duplicates.len().saturating_sub(SHOWN_DUPLICATES);
    let _ = writeln!(
        r,
        "duplicates merged {}{}{}",
        d.duplicates.len(),
        if shown.is_empty() {
            String::new()
        } else {
            format!(": {}", shown.join(", "))
        },
        if more > 0 {
            format!(", … ({more} more)")
        } else {
            String::new()
        }
    );
    let _ = writeln!(
        r,
        "delaunay time {:.1} ms",
        tetrahedralize.as_secs_f64() * 1e3
    );
    let written = if vtk {
        output.display().to_string()
    } else {
        let base = output.with_extension("");
        let b = base.display();
        format!("{b}.node, {b}.ele, {b}.face")
    };
    let _ = writeln!(r, "wrote {written} in {:.1} ms", write.as_secs_f64() * 1e3);
    Ok(r)
}

/// The demo's Delaunay section: 20,000 random points in [−1, 1]³,
/// tetrahedralized, carrying the Marschner–Lobb signal, and
/// the central slice interpolated through that irregular mesh.
pub fn demo(wrote: &mut Wrote, ml: &tessera::grid::MarschnerLobb) -> Result<()> {
    let mut s = 0x0005_DEEC_E66D_u64;
    let mut r = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        2.0 * ((s >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    };
    let points: Vec<[f64; 3]> = (0..20_000).map(|_| [r(), r(), r()]).collect();
    let start = Instant::now();
    let d = delaunay(points)?;
    let seconds = start.elapsed().as_secs_f64();
    let mut mesh = d.mesh;
    let values = mesh.points().iter().map(|&p| ml.value(p)).collect();
    let a = mesh.add_attribute("marschner_lobb", values)?;
    wrote.file(
        "delaunay_20k_ml.vtk",
        |path| io::write_tetmesh(path, &mesh.to_data()),
        format!(
            "Delaunay tetrahedralization of 20,000 random points ({} tets) with the signal",
            mesh.num_tets()
        ),
    )?;
    let (w, h) = (161, 161);
    let grid = crate::image_points(w, h, [-1.0, -1.0], [1.0, 1.0], 0.0);
    let (_, slice) = crate::tet::interpolate_at(&mesh, a, &grid)?;
    let window = value_range(grid.iter().map(|&p| ml.value(p)));
    wrote.file(
        "delaunay_20k_slice_z0.png",
        |path| gray_png(path, w, h, &slice, window),
        format!("central slice through it, barycentric, {w}x{h}"),
    )?;
    let stats = tessera::tet::quality_stats(mesh.points(), mesh.tets())?;
    let mut report = String::new();
    let _ = writeln!(
        report,
        "# Delaunay tetrahedralization of 20,000 random points in [-1,1]^3\n\n\
         tets {}, hull triangles {}, {seconds:.3} s on {} threads\n\
         radius ratio 3r/R: min {:.3e}, mean {:.3}; dihedral angles {:.2}..{:.2} degrees\n\
         volume of the convex hull {:.6}",
        mesh.num_tets(),
        mesh.boundary_faces().len(),
        tessera::parallel::num_threads(),
        stats.radius_ratio.min,
        stats.radius_ratio.mean,
        stats.min_dihedral.min,
        stats.max_dihedral.max,
        stats.volume.sum
    );
    wrote.text("delaunay_20k.md", &report, "its size, time and quality")
}
