//! Surface-mesh subcommands (`isosurface`, `surfinfo`, `surfconvert`) and
//! the demo's isosurfaces.

use std::fmt::Write as _;

use tessera::contour::{marching_cubes, IsosurfaceOptions};
use tessera::grid::Grid;
use tessera::io;

use crate::demo::Wrote;

use tessera::surface::SurfaceMesh;

/// The `surfinfo` report: sizes, face kinds, topology, area, volume and
/// bounds.
pub fn info(mesh: &SurfaceMesh) -> String {
    let mut r = String::new();
    let (mut triangles, mut quads) = (0, 0);
    for f in mesh.faces() {
        match f.len() {
            3 => triangles += 1,
            4 => quads += 1,
            _ => {}
        }
    }
    let others = mesh.num_faces() - triangles - quads;
    let _ = writeln!(
        r,
        "vertices {}, faces {} ({triangles} triangles, {quads} quads, {others} other polygons), \
         indices {}",
        mesh.num_vertices(),
        mesh.num_faces(),
        mesh.indices().len()
    );
    let names: Vec<&str> = mesh.attributes().iter().map(|a| a.name.as_str()).collect();
    let _ = writeln!(
        r,
        "normals {}, attributes: {}",
        if mesh.normals().is_some() {
            "yes"
        } else {
            "no"
        },
        if names.is_empty() {
            "none".to_owned()
        } else {
            names.join(", ")
        }
    );
    let t = mesh.topology();
    let yes = |b: bool| if b { "yes" } else { "no" };
    let _ = writeln!(
        r,
        "edges {}, boundary edges {}, non-manifold edges {}, inconsistently oriented edges {}",
        t.edges, t.boundary_edges, t.non_manifold_edges, t.inconsistent_edges
    );
    let _ = writeln!(
        r,
        "edge-manifold {}, closed {}, consistently oriented {}, Euler characteristic {} \
         (over the {} vertices faces use)",
        yes(t.is_edge_manifold()),
        yes(t.is_closed()),
        yes(t.is_consistently_oriented()),
        t.euler_characteristic(),
        t.vertices
    );
    let _ = writeln!(r, "area {:.9e}", mesh.area());
    let _ = writeln!(
        r,
        "volume {:.9e}{}",
        mesh.volume(),
        if t.is_closed() {
            ""
        } else {
            " (the surface is open: depends on the origin)"
        }
    );
    match mesh.bounding_box() {
        Some([lo, hi]) => {
            let _ = writeln!(
                r,
                "bounding box min {:.9e} {:.9e} {:.9e}, max {:.9e} {:.9e} {:.9e}",
                lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
            );
        }
        None => r.push_str("bounding box: none (no vertices)\n"),
    }
    r
}

/// One line about a surface: sizes, soundness and area.
pub fn summary(mesh: &SurfaceMesh) -> String {
    let t = mesh.topology();
    format!(
        "{} vertices, {} faces, closed {}, edge-manifold {}, oriented {}, area {:.6}",
        mesh.num_vertices(),
        mesh.num_faces(),
        t.is_closed(),
        t.is_edge_manifold(),
        t.is_consistently_oriented(),
        mesh.area()
    )
}

/// The demo's marching-cubes isosurfaces of the Marschner–Lobb volume at
/// 0.5: the 41³ demo volume and a finer 128³ sampling.
pub fn demo(wrote: &mut Wrote, g: &Grid) -> tessera::Result<()> {
    let fine = tessera::grid::marschner_lobb(128)?;
    for (grid, n) in [(g, g.dims()[0]), (&fine, 128)] {
        let surface = marching_cubes(grid, 0.5, &IsosurfaceOptions::default())?;
        wrote.file(
            format!("ml{n}_iso0.5.ply"),
            |path| io::write_surface(&surface, path),
            format!("isosurface 0.5 by marching cubes: {}", summary(&surface)),
        )?;
    }
    Ok(())
}
