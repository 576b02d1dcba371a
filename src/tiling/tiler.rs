//! The surface from a stack of contours, as far as it is built: bands
//! between contours that correspond one to one (step 5's first pass, by
//! [`band`](super::band)) and flat caps on the first and last slices.
//! Branching (a contour with several partners), contours with no partner
//! inside the stack, and the untiled regions (steps 2, 4, 6 and 7) are
//! refused with a message that says so.

use super::band::{band, Corner};
use super::cap::cap;
use super::correspond::correspondences;
use super::planar::Point;
use super::sections::{Section, Sections};
use crate::contour::slice_frame;
use crate::progress::{Callback, Progress};
use crate::surface::SurfaceMesh;
use crate::{Error, Result};

/// The closed, oriented (outward) triangle surface through the contours of
/// `sections`, whose every contour edge is a surface edge and whose
/// triangles stay between adjacent slice planes: one band per pair of
/// corresponding contours and a cap over each region of the first and the
/// last slice with contours. Errors: `InvalidArgument` for fewer than two
/// slices with contours, for a
/// contour with no partner or several in an adjacent slice (not tiled yet:
/// the message names the slice and contour), for a cap that cannot be
/// triangulated; `OutOfMemory`.
pub fn tile(sections: &Sections) -> Result<SurfaceMesh> {
    tile_with_progress(sections, None)
}

/// [`tile`], reporting the fraction of slabs tiled to `progress` (see
/// [`crate::progress`]); when it asks to cancel, tiling stops at the next
/// slab with `Cancelled`.
pub fn tile_with_progress(
    sections: &Sections,
    progress: Option<Callback<'_>>,
) -> Result<SurfaceMesh> {
    // Slices without contours before the first and after the last one
    // with contours bound nothing.
    let all = sections.slices();
    let Some(lo) = all.iter().position(|s| !s.contours.is_empty()) else {
        return Err(Error::invalid("no slice has contours"));
    };
    let hi = all
        .iter()
        .rposition(|s| !s.contours.is_empty())
        .unwrap_or(lo);
    if hi == lo {
        return Err(Error::invalid(format!(
            "only slice {lo} has contours: tiling needs at least two (a single slice is \
             only its caps)"
        )));
    }
    let slices = &all[lo..=hi];
    let (ua, va) = slice_frame(sections.axis())?;
    let axis = sections.axis();
    // Vertex numbering: slice after slice, contour after contour.
    let mut first = Vec::with_capacity(slices.len());
    let total: usize = slices
        .iter()
        .flat_map(|s| s.contours.iter().map(|c| c.points.len()))
        .sum();
    if total > u32::MAX as usize {
        return Err(Error::invalid(format!(
            "{total} contour points: at most {} can be surface vertices",
            u32::MAX
        )));
    }
    let mut positions = crate::memory::buffer(total, "surface vertices")?;
    for slice in slices {
        let mut starts = Vec::with_capacity(slice.contours.len());
        for c in &slice.contours {
            starts.push(positions.len());
            positions.extend(c.points.iter().map(|p| {
                let mut x = [0.0; 3];
                (x[ua], x[va], x[axis]) = (p[0], p[1], slice.position);
                x
            }));
        }
        first.push(starts);
    }
    // Bands hold each contour point twice at most, caps once.
    let mut faces: Vec<[u32; 3]> = crate::memory::buffer(2 * total, "surface triangles")?;
    let progress = Progress::new((hi - lo) as u64, progress);
    for (s, pairs) in correspondences(sections)[lo..hi].iter().enumerate() {
        check_one_to_one(lo + s, pairs, &slices[s], &slices[s + 1])?;
        for &(i, j) in pairs {
            let (li, uj) = (first[s][i], first[s + 1][j]);
            let (nl, nu) = (
                slices[s].contours[i].points.len(),
                slices[s + 1].contours[j].points.len(),
            );
            let triangles = band(&positions[li..li + nl], &positions[uj..uj + nu])?;
            faces.extend(triangles.iter().map(|t| {
                t.map(|c| match c {
                    Corner::Lower(k) => (li + k) as u32,
                    Corner::Upper(k) => (uj + k) as u32,
                })
            }));
        }
        progress.advance(1)?;
    }
    let last = slices.len() - 1;
    for (s, downward) in [(0, true), (last, false)] {
        for (region, ids) in regions(&slices[s], &first[s]) {
            let rings: Vec<&[Point]> = region
                .iter()
                .map(|&c| &slices[s].contours[c].points[..])
                .collect();
            for t in cap(&rings)? {
                let [a, b, c] = t.map(|k| ids[k] as u32);
                faces.push(if downward { [a, c, b] } else { [a, b, c] });
            }
        }
    }
    SurfaceMesh::from_faces(positions, &faces)
}

/// The regions of a slice: each outer contour with the holes directly in
/// it, as contour indices, and the global vertex id of each of their
/// vertices in ring order.
fn regions(slice: &Section, first: &[usize]) -> Vec<(Vec<usize>, Vec<usize>)> {
    let c = &slice.contours;
    (0..c.len())
        .filter(|&o| c[o].is_outer())
        .map(|o| {
            let mut region = vec![o];
            region.extend((0..c.len()).filter(|&h| c[h].parent == Some(o)));
            let ids = region
                .iter()
                .flat_map(|&k| (0..c[k].points.len()).map(move |v| first[k] + v))
                .collect();
            (region, ids)
        })
        .collect()
}

/// Refuses a slab whose correspondence is not one to one (what the tiler
/// does not build yet).
fn check_one_to_one(
    s: usize,
    pairs: &[(usize, usize)],
    lower: &Section,
    upper: &Section,
) -> Result<()> {
    for (slice, contours, side) in [
        (s, lower.contours.len(), 0),
        (s + 1, upper.contours.len(), 1),
    ] {
        for c in 0..contours {
            let k = pairs.iter().filter(|p| [p.0, p.1][side] == c).count();
            if k != 1 {
                let other = if side == 0 { s + 1 } else { s };
                return Err(Error::invalid(format!(
                    "slice {slice} contour {c} has {k} partners in slice {other}: \
                     only one-to-one correspondence is tiled so far \
                     (branching and unpaired contours are not)"
                )));
            }
        }
    }
    Ok(())
}
