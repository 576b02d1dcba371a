//! Tetrahedra between slices (Meshing II, after Bajaj, Coyle and Lin,
//! *Tetrahedral meshes from planar cross sections*, CMAME 179, 1999): the
//! solid a tiled surface bounds, cut by the slice planes into one
//! polyhedron per slab (the surface's triangles between two slices, closed
//! by the triangulated regions of both slices), each carved by the
//! advancing front of [`front`](super::front). Every slice region is
//! triangulated once and shared by the slabs on either side, so the tets
//! conform across slices; the flat end caps are the surface's own
//! triangles. The boundary of the mesh is therefore the tiled surface
//! itself, vertex for vertex and triangle for triangle; Steiner points lie
//! strictly inside and follow the surface's vertices.

use rayon::prelude::*;

use super::cap::cap;
use super::front::{carve, Polyhedron};
use super::sections::Sections;
use super::tiler::Layout;
use crate::progress::{Callback, Progress};
use crate::surface::{intersecting_pairs, SurfaceMesh};
use crate::tet::predicates::orient;
use crate::tet::{quality_stats, BuildOptions, QualityStats, TetMesh};
use crate::{Error, Result};

/// A tetrahedral mesh of the solid bounded by a tiled surface.
#[derive(Debug)]
pub struct SlabTets {
    /// The surface's vertices (same ids), then the Steiner points.
    pub mesh: TetMesh,
    /// Vertices added inside (where a slab could not be carved from its
    /// own vertices alone).
    pub steiner_points: usize,
}

/// [`tetrahedralize_with_progress`] without progress.
pub fn tetrahedralize(sections: &Sections, surface: &SurfaceMesh) -> Result<SlabTets> {
    tetrahedralize_with_progress(sections, surface, None)
}

/// The tets of the solid that `surface`, [`tile`](super::tile)'s output
/// for `sections` (either end mode), bounds: slab by slab, in parallel on
/// Tessera's pool, reporting the fraction of slabs done to `progress`
/// (cancel: `Cancelled`). The result does not depend on the thread count.
/// Errors: `InvalidArgument` for a surface that is not that tiling, or
/// whose triangles intersect one another within a slab (tets need a
/// surface free of self-intersections: see
/// [`check_surface`](super::check_surface)); `Internal` if a slab cannot
/// be carved; `OutOfMemory`.
pub fn tetrahedralize_with_progress(
    sections: &Sections,
    surface: &SurfaceMesh,
    progress: Option<Callback<'_>>,
) -> Result<SlabTets> {
    let all = sections.slices();
    let (Some(lo), Some(hi)) = (
        all.iter().position(|s| !s.contours.is_empty()),
        all.iter().rposition(|s| !s.contours.is_empty()),
    ) else {
        return Err(Error::invalid("no slice has contours"));
    };
    let slices = &all[lo..=hi];
    let layout = Layout::new(sections.axis(), slices)?;
    let p = surface.positions();
    let contour_vertices = layout.positions.len();
    if p.len() < contour_vertices || p[..contour_vertices] != layout.positions[..] {
        return Err(Error::invalid(
            "the surface is not the tiling of these sections: its first vertices must be the \
             contour vertices, slice after slice, contour after contour",
        ));
    }
    let axis = sections.axis();
    let levels: Vec<f64> = slices.iter().map(|s| s.position).collect();
    let n = levels.len();
    // Chunk k lies between levels k − 1 and k: 0 below the first slice,
    // n above the last.
    let mut lateral: Vec<Vec<[u32; 3]>> = vec![Vec::new(); n + 1];
    let mut flat: Vec<Vec<[u32; 3]>> = vec![Vec::new(); n];
    for t in surface.triangles() {
        let h = t.map(|v| p[v as usize][axis]);
        let low = h[0].min(h[1]).min(h[2]);
        match levels.binary_search_by(|z| z.total_cmp(&low)) {
            Ok(s) if h.iter().all(|&x| x == low) => flat[s].push(t),
            _ => lateral[levels.partition_point(|&z| z <= low)].push(t),
        }
    }
    // The region triangles of every slice, facing up (towards higher
    // positions): the caps where the surface has them, else triangulated.
    let regions: Vec<Vec<[u32; 3]>> = crate::parallel::install(|| {
        flat.into_par_iter()
            .enumerate()
            .map(|(s, caps)| {
                let tris = if caps.is_empty() {
                    slice_region(&layout, s)?
                } else {
                    caps
                };
                Ok(tris
                    .into_iter()
                    .map(|t| {
                        let [a, b, c] = t.map(|v| p[v as usize]);
                        let mut above = a;
                        above[axis] += a[axis].abs().max(1.0);
                        if orient(a, b, c, above) > 0.0 {
                            t
                        } else {
                            [t[0], t[2], t[1]]
                        }
                    })
                    .collect())
            })
            .collect::<Result<_>>()
    })??;
    let progress = Progress::new((n + 1) as u64, progress);
    let carved: Vec<Option<(Vec<u32>, super::front::Carved)>> = crate::parallel::install(|| {
        (0..=n)
            .into_par_iter()
            .map(|k| {
                progress.check()?;
                let out = chunk(p, &lateral[k], &regions, &levels, k, axis)?;
                progress.advance(1)?;
                Ok(out)
            })
            .collect::<Result<_>>()
    })??;
    let steiner: usize = carved.iter().flatten().map(|(_, c)| c.steiner.len()).sum();
    let mut points = crate::memory::buffer(p.len() + steiner, "tet mesh vertices")?;
    points.extend_from_slice(p);
    let mut tets = crate::memory::buffer(
        carved.iter().flatten().map(|(_, c)| c.tets.len()).sum(),
        "tets",
    )?;
    for (ids, c) in carved.iter().flatten() {
        let first = points.len() as u32;
        let local = ids.len() as u32;
        tets.extend(c.tets.iter().map(|t| {
            t.map(|v| {
                if v < local {
                    ids[v as usize]
                } else {
                    first + v - local
                }
            })
        }));
        points.extend_from_slice(&c.steiner);
    }
    if points.len() > u32::MAX as usize {
        return Err(Error::invalid(format!(
            "{} tet mesh vertices exceed the 2^32 - 1 a mesh may have",
            points.len()
        )));
    }
    Ok(SlabTets {
        mesh: TetMesh::new(points, tets, BuildOptions::default())?,
        steiner_points: steiner,
    })
}

/// The triangles of every material region of slice `s` (an outer contour
/// less the holes directly inside it), over the layout's vertex ids.
fn slice_region(layout: &Layout, s: usize) -> Result<Vec<[u32; 3]>> {
    let contours = &layout.slices[s].contours;
    let mut out = Vec::new();
    for c in (0..contours.len()).filter(|&c| contours[c].is_outer()) {
        let members: Vec<usize> = std::iter::once(c)
            .chain((0..contours.len()).filter(|&h| contours[h].parent == Some(c)))
            .collect();
        let rings: Vec<&[super::Point]> =
            members.iter().map(|&m| &contours[m].points[..]).collect();
        let ids: Vec<u32> = members
            .iter()
            .flat_map(|&m| {
                let f = layout.first[s][m];
                (0..contours[m].points.len() as u32).map(move |k| f + k)
            })
            .collect();
        out.extend(cap(&rings)?.into_iter().map(|t| t.map(|k| ids[k])));
    }
    Ok(out)
}

/// Carves chunk `k`: its lateral triangles (reversed to face in) closed by
/// the regions of the slices below (facing up) and above (facing down).
/// Returns the chunk's vertex ids (local id → surface id) and its tets over
/// them, or `None` for a chunk without lateral triangles (beyond a flat
/// cap, or between empty slices).
fn chunk(
    p: &[[f64; 3]],
    lateral: &[[u32; 3]],
    regions: &[Vec<[u32; 3]>],
    levels: &[f64],
    k: usize,
    axis: usize,
) -> Result<Option<(Vec<u32>, super::front::Carved)>> {
    if lateral.is_empty() {
        return Ok(None);
    }
    let n = levels.len();
    let mut faces: Vec<[u32; 3]> = lateral.iter().map(|t| [t[0], t[2], t[1]]).collect();
    let mut on_slice = vec![false; faces.len()];
    if k >= 1 {
        faces.extend_from_slice(&regions[k - 1]);
        on_slice.resize(faces.len(), true);
    }
    if k < n {
        faces.extend(regions[k].iter().map(|t| [t[0], t[2], t[1]]));
        on_slice.resize(faces.len(), true);
    }
    let mut ids: Vec<u32> = faces.iter().flatten().copied().collect();
    ids.sort_unstable();
    ids.dedup();
    let local = |v: u32| ids.binary_search(&v).unwrap_or(0) as u32;
    let faces: Vec<[u32; 3]> = faces.iter().map(|t| t.map(local)).collect();
    let points: Vec<[f64; 3]> = ids.iter().map(|&v| p[v as usize]).collect();
    let between = |z: f64| match k {
        0 => format!("below the slice at {z}"),
        _ if k == n => format!("above the slice at {z}"),
        _ => format!("between the slices at {} and {z}", levels[k - 1]),
    };
    if !intersecting_pairs(&points, &faces, 1)?.is_empty() {
        return Err(Error::invalid(format!(
            "the surface intersects itself {}: tets need a surface free of self-intersections",
            between(levels[k.min(n - 1)])
        )));
    }
    let height = if k >= 1 && k < n {
        levels[k] - levels[k - 1]
    } else {
        let z = levels[k.min(n - 1)];
        points
            .iter()
            .map(|x| (x[axis] - z).abs())
            .fold(0.0, f64::max)
    };
    let carved = carve(&Polyhedron {
        points: &points,
        faces: &faces,
        on_slice: &on_slice,
        axis,
        height,
    })
    .map_err(|e| {
        Error::new(
            e.kind,
            format!("{} {}", e.message, between(levels[k.min(n - 1)])),
        )
    })?;
    Ok(Some((ids, carved)))
}

/// What [`check_tets`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TetChecks {
    pub vertices: usize,
    pub tets: usize,
    pub steiner_points: usize,
    /// Tets whose orientation is not positive (exact predicate).
    pub inverted: usize,
    /// The mesh's boundary triangles are the surface's, same vertex ids and
    /// orientation, each once.
    pub boundary_is_surface: bool,
    /// Sum of the tets' volumes, world units³.
    pub volume: f64,
    /// The volume the surface encloses.
    pub surface_volume: f64,
    pub quality: QualityStats,
}

impl TetChecks {
    /// Whether the mesh is a valid tetrahedralization of the surface: no
    /// inverted tet, boundary = surface, volumes equal to rounding
    /// (relative 1e-9).
    pub fn passed(&self) -> bool {
        self.inverted == 0
            && self.boundary_is_surface
            && (self.volume - self.surface_volume).abs() <= 1e-9 * self.surface_volume.abs()
    }
}

/// Checks `mesh` as a tetrahedralization of `surface` whose vertices come
/// first (any mesh so numbered, TetGen's with its boundary kept too); the
/// vertices after them count as Steiner points.
/// Errors: `OutOfMemory`, `Internal` (the pool).
pub fn check_tets(surface: &SurfaceMesh, mesh: &TetMesh) -> Result<TetChecks> {
    let p = mesh.points();
    let inverted = mesh
        .tets()
        .iter()
        .filter(|t| {
            let [a, b, c, d] = t.map(|v| p[v as usize]);
            orient(a, b, c, d) <= 0.0
        })
        .count();
    let canonical = |t: [u32; 3]| {
        let r = (0..3).min_by_key(|&i| t[i]).unwrap_or(0);
        [t[r], t[(r + 1) % 3], t[(r + 2) % 3]]
    };
    let boundary = mesh.boundary_surface();
    let mut ours: Vec<[u32; 3]> = boundary
        .triangles
        .iter()
        .map(|t| canonical(t.map(|v| boundary.vertex_ids[v as usize])))
        .collect();
    let mut theirs: Vec<[u32; 3]> = surface.triangles().into_iter().map(canonical).collect();
    ours.sort_unstable();
    theirs.sort_unstable();
    let volume = (0..mesh.num_tets()).map(|t| mesh.volume(t)).sum();
    Ok(TetChecks {
        vertices: mesh.num_points(),
        tets: mesh.num_tets(),
        steiner_points: p.len().saturating_sub(surface.num_vertices()),
        inverted,
        boundary_is_surface: ours == theirs
            && p.len() >= surface.num_vertices()
            && p[..surface.num_vertices()] == *surface.positions(),
        volume,
        surface_volume: surface.volume(),
        quality: quality_stats(p, mesh.tets())?,
    })
}
