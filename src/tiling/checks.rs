//! The checks a tiled surface must pass, as API (the tests use them and the
//! CLI prints them): closed, edge-manifold, consistently oriented, free of
//! self-intersections (exact), and consistent with the slice planes (every
//! input contour edge is a surface edge, no triangle crosses a slice
//! plane). They apply to any triangle surface over the same sections, so a
//! reference tiler's output can be judged by the same rules.

use std::collections::HashMap;

use super::sections::Sections;
use crate::contour::slice_frame;
use crate::surface::{intersecting_pairs, SurfaceMesh};
use crate::{Error, Result};

/// At most this many self-intersecting pairs are counted.
pub const INTERSECTION_LIMIT: usize = 1000;

/// What [`check_surface`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceChecks {
    pub vertices: usize,
    pub triangles: usize,
    /// Every edge bounds exactly two triangles.
    pub closed: bool,
    /// No edge bounds more than two triangles.
    pub edge_manifold: bool,
    /// Every shared edge is run in opposite directions by its two triangles.
    pub oriented: bool,
    /// V − E + F (2 per sphere-like component, 0 per torus).
    pub euler_characteristic: i64,
    /// Pairs of triangles that meet outside their shared vertices and edge
    /// (counted up to [`INTERSECTION_LIMIT`]).
    pub self_intersections: usize,
    /// Edges of the input contours that are not surface edges.
    pub missing_contour_edges: usize,
    /// Triangles with vertices strictly on both sides of a slice plane.
    pub crossing_triangles: usize,
    /// Enclosed volume, world units³: positive when the triangles face out.
    pub volume: f64,
    /// Surface area, world units².
    pub area: f64,
}

impl SurfaceChecks {
    /// Whether the surface is a valid tiling: closed, manifold, oriented
    /// outward, free of self-intersections and consistent with the slices.
    pub fn passed(&self) -> bool {
        self.closed
            && self.edge_manifold
            && self.oriented
            && self.self_intersections == 0
            && self.missing_contour_edges == 0
            && self.crossing_triangles == 0
            && self.volume > 0.0
    }
}

/// Checks `surface` as a tiling of `sections` (faces that are not triangles
/// fanned from their first vertex). Contour vertices are matched to surface
/// vertices by exact position.
/// Errors: `OutOfMemory`; `InvalidArgument` for an axis out of range.
pub fn check_surface(surface: &SurfaceMesh, sections: &Sections) -> Result<SurfaceChecks> {
    let edges = surface.edges();
    let t = edges.topology(surface);
    let tris = surface.triangles();
    let (u, v) = slice_frame(sections.axis())?;
    let axis = sections.axis();
    let key = |x: [f64; 3]| x.map(|c| (c + 0.0).to_bits());
    let mut id: HashMap<[u64; 3], u32> = HashMap::new();
    id.try_reserve(surface.num_vertices()).map_err(|_| {
        Error::out_of_memory(format!(
            "cannot index {} surface vertices",
            surface.num_vertices()
        ))
    })?;
    for (i, &x) in surface.positions().iter().enumerate() {
        id.entry(key(x)).or_insert(i as u32);
    }
    let mut missing = 0;
    for slice in sections.slices() {
        for c in &slice.contours {
            let at = |p: [f64; 2]| {
                let mut x = [0.0; 3];
                (x[u], x[v], x[axis]) = (p[0], p[1], slice.position);
                id.get(&key(x)).copied()
            };
            for k in 0..c.points.len() {
                let (a, b) = c.edge(k);
                match (at(a), at(b)) {
                    (Some(a), Some(b)) if edges.find(a, b).is_some() => {}
                    _ => missing += 1,
                }
            }
        }
    }
    let planes: Vec<f64> = sections.slices().iter().map(|s| s.position).collect();
    let p = surface.positions();
    let crossing = tris
        .iter()
        .filter(|tri| {
            let h = tri.map(|i| p[i as usize][axis]);
            let (lo, hi) = (h[0].min(h[1]).min(h[2]), h[0].max(h[1]).max(h[2]));
            let next = planes.partition_point(|&z| z <= lo);
            next < planes.len() && planes[next] < hi
        })
        .count();
    Ok(SurfaceChecks {
        vertices: surface.num_vertices(),
        triangles: tris.len(),
        closed: t.is_closed(),
        edge_manifold: t.is_edge_manifold(),
        oriented: t.is_consistently_oriented(),
        euler_characteristic: t.euler_characteristic(),
        self_intersections: intersecting_pairs(p, &tris, INTERSECTION_LIMIT)?.len(),
        missing_contour_edges: missing,
        crossing_triangles: crossing,
        volume: surface.volume(),
        area: surface.area(),
    })
}
