//! The `delaunay` subcommand: Delaunay tetrahedralization of a point file.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use tessera::io;
use tessera::tet::{delaunay, TetData};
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
    let d = delaunay(points)?;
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
