//! Tetrahedral-mesh subcommands (`tetinfo`, `locate`, `tetrahedralize-grid`)
//! and the demo's tet-mesh section.

use std::fmt::Write as _;
use std::path::Path;

use tessera::grid::{Grid, MarschnerLobb};
use tessera::io;

use crate::demo::{gray_png, value_range, Wrote};
use tessera::tet::{quality_stats, tetrahedralize_grid, BuildOptions, CellSplit, TetMesh, OUTSIDE};
use tessera::{Error, Result};

/// Loads a mesh (.ele/.node/.vtk), flipping negatively oriented tets.
pub fn load(path: &Path) -> Result<TetMesh> {
    TetMesh::from_data(
        io::read_tetmesh(path)?,
        BuildOptions {
            fix_orientation: true,
        },
    )
    .map_err(|e| io::naming(path, e))
}

/// The `tetinfo` report: sizes, boundary, attributes and quality statistics.
pub fn info(mesh: &TetMesh) -> Result<String> {
    let s = quality_stats(mesh.points(), mesh.tets())?;
    let mut r = String::new();
    let boundary = mesh.boundary_faces().len();
    let _ = writeln!(
        r,
        "vertices {}, tets {}, boundary triangles {boundary}, flipped on load {}",
        mesh.num_points(),
        mesh.num_tets(),
        mesh.flipped()
    );
    let names: Vec<&str> = mesh.attributes().iter().map(|a| a.name.as_str()).collect();
    let _ = writeln!(
        r,
        "attributes: {}",
        if names.is_empty() {
            "none".to_owned()
        } else {
            names.join(", ")
        }
    );
    let _ = writeln!(r, "total volume {}", volume_text(s.volume.sum, 9));
    let _ = writeln!(
        r,
        "{:<22} {:>14} {:>14} {:>14}",
        "measure", "min", "mean", "max"
    );
    for (name, m) in [
        ("volume", s.volume),
        ("radius ratio 3r/R", s.radius_ratio),
        ("radius-edge R/lmin", s.radius_edge_ratio),
        ("min dihedral (deg)", s.min_dihedral),
        ("max dihedral (deg)", s.max_dihedral),
    ] {
        let cell = |x: f64| {
            if name == "volume" {
                volume_text(x, 6)
            } else {
                format!("{x:.6e}")
            }
        };
        let _ = writeln!(
            r,
            "{name:<22} {:>14} {:>14} {:>14}",
            cell(m.min),
            cell(m.mean),
            cell(m.max)
        );
    }
    Ok(r)
}

/// A volume with `digits` decimals, or "overflow" / "underflow" where it is
/// not representable in doubles (a tet of a valid mesh never has volume 0:
/// the volumes are computed in world units and saturate, see
/// `TetMesh::volume`).
fn volume_text(v: f64, digits: usize) -> String {
    if v.is_infinite() {
        "overflow".to_owned()
    } else if v == 0.0 {
        "underflow".to_owned()
    } else {
        format!("{v:.digits$e}")
    }
}

/// Locates points and interpolates one attribute: one line "tet value" per
/// point (tet −1 and value nan outside), or "tet" when the mesh has none.
pub fn locate(mesh: &TetMesh, points: &[[f64; 3]], attribute: Option<&str>) -> Result<String> {
    let attr = match attribute {
        Some(name) => Some(
            mesh.attribute_index(name)
                .ok_or_else(|| Error::invalid(format!("the mesh has no attribute `{name}`")))?,
        ),
        None => (!mesh.attributes().is_empty()).then_some(0),
    };
    let mut tets = vec![0u32; points.len()];
    let mut values = vec![f64::NAN; points.len()];
    let bar = crate::progress_bar("locate");
    match attr {
        Some(a) => mesh.interpolate_batch_with_progress(
            a,
            points,
            f64::NAN,
            &mut tets,
            &mut values,
            Some(&bar),
        )?,
        None => mesh.locate_batch_with_progress(points, &mut tets, Some(&bar))?,
    }
    let mut out = String::with_capacity(points.len() * 24);
    if let Some(a) = attr {
        let _ = writeln!(out, "# tet {}", mesh.attributes()[a].name);
    }
    for (&t, v) in tets.iter().zip(&values) {
        let t = if t == OUTSIDE { -1 } else { t as i64 };
        if attr.is_some() {
            let _ = writeln!(out, "{t} {v:e}");
        } else {
            let _ = writeln!(out, "{t}");
        }
    }
    Ok(out)
}

/// Tetrahedralizes a volume file and writes the mesh (.vtk or .ele).
pub fn tetrahedralize(input: &Path, output: &Path, split: CellSplit) -> Result<TetMesh> {
    let grid = io::read_grid(input)?;
    let data = tetrahedralize_grid(&grid, split)?;
    io::write_tetmesh(output, &data)?;
    TetMesh::from_data(data, BuildOptions::default())
}

/// Attribute `attribute` of `mesh` interpolated at `points` (0 outside),
/// and the tets that hold them.
pub fn interpolate_at(
    mesh: &TetMesh,
    attribute: usize,
    points: &[[f64; 3]],
) -> Result<(Vec<u32>, Vec<f64>)> {
    let mut tets = vec![0u32; points.len()];
    let mut values = vec![0.0; points.len()];
    mesh.interpolate_batch(attribute, points, 0.0, &mut tets, &mut values)?;
    Ok((tets, values))
}

/// The demo's tet section: the Marschner–Lobb volume split into tets,
/// interpolated on the central slice (compare with the trilinear slice) and
/// its gradient magnitude from per-vertex gradients; the quality report;
/// the isosurface at 0.5 by marching tetrahedra (PLY).
pub fn demo(wrote: &mut Wrote, g: &Grid, ml: &MarschnerLobb) -> Result<()> {
    let data = tetrahedralize_grid(g, CellSplit::Five)?;
    let mesh = TetMesh::from_data(data, BuildOptions::default())?;
    let [lo, hi] = g.bounds();
    let scale = 4;
    let [nx, ny, _] = g.dims();
    let (w, h) = ((nx - 1) * scale + 1, (ny - 1) * scale + 1);
    let points = crate::image_points(w, h, [lo[0], lo[1]], [hi[0], hi[1]], 0.5 * (lo[2] + hi[2]));
    let (tets, values) = interpolate_at(&mesh, 0, &points)?;
    let exact: Vec<f64> = points.iter().map(|&p| ml.value(p)).collect();
    wrote.file(
        "ml41_slice_z0_tets5_4x.png",
        |path| gray_png(path, w, h, &values, value_range(exact.iter().copied())),
        format!("central slice through the 5-tets-per-cell mesh, barycentric, {w}x{h}"),
    )?;

    let vg = mesh.vertex_gradients(0)?;
    let mag: Vec<f32> = points
        .iter()
        .zip(&tets)
        .map(|(&p, &t)| {
            let d = mesh.gradient_at(&vg, t as usize, p);
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() as f32
        })
        .collect();
    let top = mag.iter().fold(0.0f32, |m, &v| m.max(v));
    wrote.file(
        "ml41_slice_z0_tets5_gradmag_4x.png",
        |path| io::png::write_gray(path, w, h, &mag, 0.0, top),
        "|∇f| from volume-weighted vertex gradients, interpolated",
    )?;

    let rms = (values
        .iter()
        .zip(&exact)
        .map(|(v, e)| (v - e) * (v - e))
        .sum::<f64>()
        / values.len() as f64)
        .sqrt();
    let mut report = info(&mesh)?;
    let _ = writeln!(
        report,
        "central-slice RMS error against the analytic signal: {rms:.6e}"
    );
    wrote.text(
        "tet_mesh_ml41.md",
        &format!("# Marschner–Lobb 41³, 5 tets per cell\n\n```\n{report}```\n"),
        "tet mesh of the volume: sizes and quality statistics",
    )?;

    let surface = tessera::contour::marching_tetrahedra(&mesh, 0, 0.5)?;
    let t = surface.topology();
    wrote.file(
        "ml41_tets5_iso0.5.ply",
        |path| io::write_surface(&surface, path),
        format!(
            "isosurface 0.5 by marching tetrahedra: {} vertices, {} triangles, closed: {}, area {:.4}",
            surface.num_vertices(),
            surface.num_faces(),
            t.is_closed(),
            surface.area()
        ),
    )?;

    let coarse = tetrahedralize_grid(&tessera::grid::marschner_lobb(17)?, CellSplit::Six)?;
    wrote.file(
        "ml17_tets6.vtk",
        |path| io::write_tetmesh(path, &coarse),
        "Marschner–Lobb 17³ as 6 tets per cell, VTK unstructured grid",
    )
}
