//! The surface from a stack of contours: for every slab, the contours of
//! its two slices grouped by correspondence (step 3); each group joined by
//! one least-area band (step 5), through an augmented contour where a side
//! of the group has several contours (step 2, [`bridge`](super::bridge));
//! each region with no partner across the slab roofed at mid-slab
//! ([`roof`](super::roof)); flat caps on the first and last slices with
//! contours, or roofs beyond them ([`TileOptions::end_roof`], which also
//! tiles a single slice). Not built yet: the tiling regions of vertices
//! (step 4), the multi-pass tiling of dissimilar portions and the edge
//! Voronoi diagram of untiled regions (steps 5–7 beyond one band per
//! group).

use super::band::{band, Corner};
use super::bridge::{self, join};
use super::correspond::{encloses, pairs};
use super::planar::Point;
use super::roof::{self, roof};
use super::sections::{Section, Sections};
use crate::contour::slice_frame;
use crate::memory::buffer;
use crate::progress::{Callback, Progress};
use crate::surface::{intersecting_pairs, SurfaceMesh};
use crate::{Error, Result};
use rayon::prelude::*;

/// How [`tile_with_progress`] closes the ends of the stack.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TileOptions {
    /// How far beyond the first and the last slice with contours their
    /// regions are roofed, world units. 0 (the default) caps them flat in
    /// those slices; a positive distance (half the slice spacing, say)
    /// roofs them as features that end between slices do, and lets a single
    /// slice be tiled (into a lens of that half-thickness).
    pub end_roof: f64,
}

/// The closed, oriented (outward) triangle surface through the contours of
/// `sections`, whose every contour edge is a surface edge and whose
/// triangles stay between adjacent slice planes (the flat end caps
/// excepted, which lie in the first and last of them): one band per group
/// of corresponding contours, a roof over each region with no partner, a
/// cap over each region of the first and the last slice with contours.
/// Errors: `InvalidArgument` for fewer than two slices with contours and
/// for a cap or bridge that cannot be built; `OutOfMemory`.
pub fn tile(sections: &Sections) -> Result<SurfaceMesh> {
    tile_with_progress(sections, &TileOptions::default(), None)
}

/// [`tile`] with `options`, reporting the fraction of slabs tiled to
/// `progress` (see [`crate::progress`]); when it asks to cancel, tiling
/// stops at the next slab with `Cancelled`. A single slice with contours
/// needs a positive `end_roof`. Errors as for [`tile`], and
/// `InvalidArgument` for an `end_roof` that is negative or not finite.
pub fn tile_with_progress(
    sections: &Sections,
    options: &TileOptions,
    progress: Option<Callback<'_>>,
) -> Result<SurfaceMesh> {
    let lift = options.end_roof;
    if !(lift.is_finite() && lift >= 0.0) {
        return Err(Error::invalid(format!(
            "end_roof {} must be finite and at least 0",
            crate::error::Num(lift)
        )));
    }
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
    if hi == lo && lift == 0.0 {
        return Err(Error::invalid(format!(
            "only slice {lo} has contours: a single slice has no thickness to tile unless its \
             ends are roofed (end_roof > 0)"
        )));
    }
    let slices = &all[lo..=hi];
    let layout = Layout::new(sections.axis(), slices)?;
    // Every slab, and each end, is tiled on its own (in parallel): its new
    // points are numbered after the contour vertices as if it came first,
    // then moved behind those of the pieces before it.
    let slabs = slices.len() - 1;
    let progress = Progress::new(slabs as u64, progress);
    let pieces: Vec<Piece> = crate::parallel::install(|| {
        (0..slabs + 2)
            .into_par_iter()
            .map(|k| {
                let mut b = Builder::new(&layout);
                if k < slabs {
                    progress.check()?;
                    b.slab(k, &pairs(&slices[k], &slices[k + 1]))?;
                    progress.advance(1)?;
                } else {
                    let (s, up) = if k == slabs {
                        (0, false)
                    } else {
                        (slabs, true)
                    };
                    let open = vec![true; slices[s].contours.len()];
                    let z = slices[s].position;
                    let height = (lift > 0.0).then_some(if up { z + lift } else { z - lift });
                    b.roofs(s, &open, height, up)?;
                }
                Ok(Piece {
                    points: b.points,
                    faces: b.faces,
                })
            })
            .collect::<Result<_>>()
    })??;
    let added: usize = pieces.iter().map(|p| p.points.len()).sum();
    let mut positions = layout.positions;
    let base = positions.len();
    if base + added > u32::MAX as usize {
        return Err(too_many(base + added));
    }
    positions.try_reserve_exact(added).map_err(|_| {
        Error::out_of_memory(format!("cannot allocate {} surface vertices", base + added))
    })?;
    let mut faces = buffer(
        pieces.iter().map(|p| p.faces.len()).sum(),
        "surface triangles",
    )?;
    for piece in &pieces {
        let shift = (positions.len() - base) as u32;
        let base = base as u32;
        faces.extend(
            piece
                .faces
                .iter()
                .map(|f| f.map(|v| if v >= base { v + shift } else { v })),
        );
        positions.extend_from_slice(&piece.points);
    }
    SurfaceMesh::from_faces(positions, &faces)
}

/// What one slab (or end) adds: its new points, numbered from the first id
/// after the contour vertices, and its triangles.
struct Piece {
    points: Vec<[f64; 3]>,
    faces: Vec<[u32; 3]>,
}

/// The contour vertices of the stack, numbered slice after slice, contour
/// after contour, and where each contour's begin.
pub(super) struct Layout<'a> {
    pub(super) slices: &'a [Section],
    /// The world axes of a slice point's (u, v) and of the slice position.
    frame: [usize; 3],
    /// The id of the first vertex of every contour of every slice.
    pub(super) first: Vec<Vec<u32>>,
    pub(super) positions: Vec<[f64; 3]>,
}

impl<'a> Layout<'a> {
    pub(super) fn new(axis: usize, slices: &'a [Section]) -> Result<Self> {
        let (u, v) = slice_frame(axis)?;
        let total: usize = slices
            .iter()
            .flat_map(|s| s.contours.iter().map(|c| c.points.len()))
            .sum();
        if total > u32::MAX as usize {
            return Err(too_many(total));
        }
        let mut l = Layout {
            slices,
            frame: [u, v, axis],
            first: Vec::with_capacity(slices.len()),
            positions: buffer(total, "surface vertices")?,
        };
        for slice in slices {
            let mut starts = Vec::with_capacity(slice.contours.len());
            for c in &slice.contours {
                starts.push(l.positions.len() as u32);
                for &p in &c.points {
                    let x = l.lift(p, slice.position);
                    l.positions.push(x);
                }
            }
            l.first.push(starts);
        }
        Ok(l)
    }

    /// The world point of slice point `p` at `height` along the axis.
    fn lift(&self, p: Point, height: f64) -> [f64; 3] {
        let mut x = [0.0; 3];
        (x[self.frame[0]], x[self.frame[1]], x[self.frame[2]]) = (p[0], p[1], height);
        x
    }
}

/// One piece of the surface as it is built: triangles over the stack's
/// contour vertices and the points it adds, numbered after them.
struct Builder<'a> {
    layout: &'a Layout<'a>,
    slices: &'a [Section],
    points: Vec<[f64; 3]>,
    faces: Vec<[u32; 3]>,
}

impl<'a> Builder<'a> {
    fn new(layout: &'a Layout<'a>) -> Self {
        Builder {
            layout,
            slices: layout.slices,
            points: Vec::new(),
            faces: Vec::new(),
        }
    }

    fn lift(&self, p: Point, height: f64) -> [f64; 3] {
        self.layout.lift(p, height)
    }

    /// The position of vertex `id`: a contour vertex or a point added here.
    fn position(&self, id: u32) -> [f64; 3] {
        let n = self.layout.positions.len();
        match (id as usize).checked_sub(n) {
            Some(k) => self.points[k],
            None => self.layout.positions[id as usize],
        }
    }

    fn add(&mut self, x: [f64; 3]) -> Result<u32> {
        let id = self.layout.positions.len() + self.points.len();
        if id >= u32::MAX as usize {
            return Err(too_many(id + 1));
        }
        self.points.try_reserve(1).map_err(|_| {
            Error::out_of_memory(format!("cannot allocate {} surface vertices", id + 1))
        })?;
        self.points.push(x);
        Ok(id as u32)
    }

    fn face(&mut self, f: [u32; 3]) -> Result<()> {
        self.faces.try_reserve(1).map_err(|_| {
            Error::out_of_memory(format!(
                "cannot allocate {} surface triangles",
                self.faces.len() + 1
            ))
        })?;
        self.faces.push(f);
        Ok(())
    }

    /// Whether any two of the triangles from `from` on intersect.
    fn tangled(&self, from: usize) -> Result<bool> {
        let faces = &self.faces[from..];
        let mut ids: Vec<u32> = faces.iter().flatten().copied().collect();
        ids.sort_unstable();
        ids.dedup();
        let at: Vec<[f64; 3]> = ids.iter().map(|&v| self.position(v)).collect();
        let local: Vec<[u32; 3]> = faces
            .iter()
            .map(|f| f.map(|v| ids.binary_search(&v).unwrap_or(0) as u32))
            .collect();
        Ok(!intersecting_pairs(&at, &local, 1)?.is_empty())
    }

    /// The ids of contour `c` of slice `s`, in ring order.
    fn contour_ids(&self, s: usize, c: usize) -> impl Iterator<Item = u32> + '_ {
        let f = self.layout.first[s][c];
        (0..self.slices[s].contours[c].points.len() as u32).map(move |k| f + k)
    }

    /// [`Builder::contour_ids`] as a ring for a band.
    fn contour_ring(&self, s: usize, c: usize) -> Result<Vec<u32>> {
        let mut ids = buffer(self.slices[s].contours[c].points.len(), "band ring")?;
        ids.extend(self.contour_ids(s, c));
        Ok(ids)
    }

    /// Tiles the slab between slices `s` and `s + 1` whose corresponding
    /// contours are `pairs`: a band per group of contours connected by
    /// correspondence, a roof over every region without a partner.
    fn slab(&mut self, s: usize, pairs: &[(usize, usize)]) -> Result<()> {
        let (lower, upper) = (&self.slices[s], &self.slices[s + 1]);
        let (nl, nu) = (lower.contours.len(), upper.contours.len());
        let mut parent: Vec<usize> = (0..nl + nu).collect();
        fn find(parent: &mut [usize], mut x: usize) -> usize {
            while parent[x] != x {
                parent[x] = parent[parent[x]];
                x = parent[x];
            }
            x
        }
        for &(i, j) in pairs {
            let (a, b) = (find(&mut parent, i), find(&mut parent, nl + j));
            parent[a] = b;
        }
        let mut group_of = vec![usize::MAX; nl + nu];
        let mut groups: Vec<Group> = Vec::new();
        for x in 0..nl + nu {
            let r = find(&mut parent, x);
            if group_of[r] == usize::MAX {
                group_of[r] = groups.len();
                groups.push(Group::default());
            }
            let g = &mut groups[group_of[r]];
            if x < nl {
                g.sides[0].main.push(x);
            } else {
                g.sides[1].main.push(x - nl);
            }
        }
        let mut open_lower: Vec<bool> = (0..nl).map(|i| !pairs.iter().any(|p| p.0 == i)).collect();
        let mut open_upper: Vec<bool> = (0..nu).map(|j| !pairs.iter().any(|p| p.1 == j)).collect();
        // A contour with no partner whose parent has partners either ends
        // inside one of them (a cavity closing, an island ending: roofed) or
        // reaches past them, where it joins its parent's group: the gap
        // between branches that a hole opens into.
        for g in &mut groups {
            let [low, up] = &mut g.sides;
            absorb(low, &up.main, &mut open_lower, lower, upper);
            absorb(up, &low.main, &mut open_upper, upper, lower);
        }
        for g in &groups {
            if !g.sides[0].main.is_empty() && !g.sides[1].main.is_empty() {
                self.branch_untangled(s, g)?;
            }
        }
        let middle = 0.5 * (lower.position + upper.position);
        self.roofs(s, &open_lower, Some(middle), true)?;
        self.roofs(s + 1, &open_upper, Some(middle), false)
    }

    /// [`Builder::branch`], tried again with the bridges lifted to other
    /// heights and the members taken in other orders while its triangles
    /// intersect one another (exactly tested; only where a side has several
    /// contours). When every try leaves intersections, the first stays: the
    /// checks report it.
    fn branch_untangled(&mut self, s: usize, g: &Group) -> Result<()> {
        let [low, up] = &g.sides;
        let both = low.len() > 1 && up.len() > 1;
        // A side's bridges rise this share of the slab: half-way, or a third
        // when both sides branch so the two sets of bridges stay apart.
        let first = if both { 1.0 / 3.0 } else { 0.5 };
        if low.len() == 1 && up.len() == 1 {
            return self.branch(s, g, first, 0);
        }
        let (faces, points) = (self.faces.len(), self.points.len());
        let turns = low.len().max(up.len());
        let tries = [first, 0.25, 0.125, 0.4]
            .into_iter()
            .flat_map(|share| (0..turns).map(move |turn| (share, turn)));
        let mut kept = None;
        for (share, turn) in tries {
            self.branch(s, g, share, turn)?;
            if !self.tangled(faces)? {
                return Ok(());
            }
            let tried = (self.faces.split_off(faces), self.points.split_off(points));
            kept.get_or_insert(tried);
        }
        if let Some((f, p)) = kept {
            self.faces.extend(f);
            self.points.extend(p);
        }
        Ok(())
    }

    /// Joins the group's contours of slice `s` to those of slice `s + 1`
    /// by least-area bands, a side's bridges lifted `share` of the slab's
    /// height from its slice. Where contours without a partner joined the
    /// group (holes opening into the gaps between branches), each stays a
    /// ring of its own and the other side gets as many more rings from
    /// bridges that close cycles (the void between branches, ringed), so
    /// that outer ring meets outer ring and hole meets hole; a side that
    /// cannot close enough cycles falls back to one ring per side with every
    /// contour bridged in. The bridges' tree grows from the contour `turn`
    /// places into a side's list.
    fn branch(&mut self, s: usize, g: &Group, share: f64, turn: usize) -> Result<()> {
        let (z0, z1) = (self.slices[s].position, self.slices[s + 1].position);
        let dip = share * (z1 - z0);
        let turned = |list: &[usize]| {
            let mut v = list.to_vec();
            if !v.is_empty() {
                let n = v.len();
                v.rotate_left(turn % n);
            }
            v
        };
        let [low, up] = &g.sides;
        let (low_main, up_main) = (turned(&low.main), turned(&up.main));
        let (faces, points) = (self.faces.len(), self.points.len());
        if !low.absorbed.is_empty() || !up.absorbed.is_empty() {
            let (nl, nu) = (low.absorbed.len(), up.absorbed.len());
            let lower = self.rings(
                s,
                &low_main,
                &low.absorbed,
                nu.saturating_sub(nl),
                z0 + dip,
                false,
            )?;
            let upper = self.rings(
                s + 1,
                &up_main,
                &up.absorbed,
                nl.saturating_sub(nu),
                z1 - dip,
                true,
            )?;
            if let (Some(lower), Some(upper)) = (lower, upper) {
                let outer = self.slices[s].contours[low.main[0]].is_outer();
                if let Some(pairs) = self.match_rings(&lower, &upper, outer) {
                    for (l, u) in pairs {
                        self.band_between(&lower[l], &upper[u])?;
                    }
                    return Ok(());
                }
            }
            self.faces.truncate(faces);
            self.points.truncate(points);
        }
        let all = |side: &GroupSide| turned(&[&side.main[..], &side.absorbed[..]].concat());
        let lower = self.rings(s, &all(low), &[], 0, z0 + dip, false)?;
        let upper = self.rings(s + 1, &all(up), &[], 0, z1 - dip, true)?;
        match (lower, upper) {
            (Some(l), Some(u)) => self.band_between(&l[0], &u[0]),
            _ => Err(Error::invalid(format!(
                "slices {s} and {}: the branching contours cannot be bridged into one ring",
                s + 1
            ))),
        }
    }

    /// The least-area band between two rings of vertex ids.
    fn band_between(&mut self, lower: &[u32], upper: &[u32]) -> Result<()> {
        let at = |ring: &[u32]| ring.iter().map(|&v| self.position(v)).collect::<Vec<_>>();
        for t in band(&at(lower), &at(upper))? {
            self.face(t.map(|c| match c {
                Corner::Lower(k) => lower[k],
                Corner::Upper(k) => upper[k],
            }))?;
        }
        Ok(())
    }

    /// Pairs the rings of the two sides: the one ring bounding the group's
    /// kind of region (outer boundaries when `outer`) with its like, the
    /// others (turning the other way) each with the nearest left by
    /// centroid. None when the counts differ.
    fn match_rings(
        &self,
        lower: &[Vec<u32>],
        upper: &[Vec<u32>],
        outer: bool,
    ) -> Option<Vec<(usize, usize)>> {
        let [u, v, _] = self.layout.frame;
        let shape = |ring: &Vec<u32>| {
            let p: Vec<[f64; 3]> = ring.iter().map(|&i| self.position(i)).collect();
            let flat: Vec<Point> = p.iter().map(|x| [x[u], x[v]]).collect();
            let n = flat.len() as f64;
            let c = flat
                .iter()
                .fold([0.0, 0.0], |a, q| [a[0] + q[0] / n, a[1] + q[1] / n]);
            (super::planar::twice_area(&flat) > 0.0, c)
        };
        let (l, r): (Vec<_>, Vec<_>) = (
            lower.iter().map(shape).collect(),
            upper.iter().map(shape).collect(),
        );
        let main = |side: &[(bool, Point)]| -> Vec<usize> {
            (0..side.len()).filter(|&k| side[k].0 == outer).collect()
        };
        let (ml, mu) = (main(&l), main(&r));
        if ml.len() != 1 || mu.len() != 1 || l.len() != r.len() {
            return None;
        }
        let mut pairs = vec![(ml[0], mu[0])];
        let mut free: Vec<usize> = (0..r.len()).filter(|&k| k != mu[0]).collect();
        for a in (0..l.len()).filter(|&k| k != ml[0]) {
            let d = |b: &usize| (l[a].1[0] - r[*b].1[0]).hypot(l[a].1[1] - r[*b].1[1]);
            let best = (0..free.len()).min_by(|&x, &y| d(&free[x]).total_cmp(&d(&free[y])))?;
            pairs.push((a, free.swap_remove(best)));
        }
        Some(pairs)
    }

    /// The rings of vertex ids through the contours `main` of slice `s`
    /// and, each a ring of its own, `apart`: `main` joined by bridges (a
    /// tree and `cycles` more), whose midpoints are added at `height` and
    /// whose saddle patches are added facing the slab (`upper`: the slice is
    /// the slab's upper one). None when fewer cycles could be closed.
    fn rings(
        &mut self,
        s: usize,
        main: &[usize],
        apart: &[usize],
        cycles: usize,
        height: f64,
        upper: bool,
    ) -> Result<Option<Vec<Vec<u32>>>> {
        let mut rings = Vec::with_capacity(1 + cycles + apart.len());
        if let ([c], 0) = (main, cycles) {
            rings.push(self.contour_ring(s, *c)?);
        } else {
            if main.len() < 2 {
                return Ok(None);
            }
            let contours = &self.slices[s].contours;
            let joined = join(
                &main.iter().map(|&c| &contours[c]).collect::<Vec<_>>(),
                cycles,
            )?;
            if joined.rings.len() != 1 + cycles {
                return Ok(None);
            }
            let mut mids = Vec::with_capacity(joined.mids.len());
            for &m in &joined.mids {
                mids.push(self.add(self.lift(m, height))?);
            }
            let node = |b: &Self, n: bridge::Node| match n {
                bridge::Node::On(k, v) => b.layout.first[s][main[k]] + v as u32,
                bridge::Node::Mid(m) => mids[m],
            };
            for p in &joined.patches {
                let [a, b, c] = p.map(|n| node(self, n));
                self.face(if upper { [a, c, b] } else { [a, b, c] })?;
            }
            for ring in &joined.rings {
                let mut ids = buffer(ring.len(), "band ring")?;
                ids.extend(ring.iter().map(|&n| node(self, n)));
                rings.push(ids);
            }
        }
        for &c in apart {
            rings.push(self.contour_ring(s, c)?);
        }
        Ok(Some(rings))
    }

    /// Roofs over the regions of slice `s` formed by the contours marked
    /// `open` (those with no partner on the side being closed): each open
    /// contour whose parent is not itself such a region's outline, less
    /// its open children. The roofs rise to `height` in the slab above the
    /// slice (`up`) or below it; with `height` None they are flat caps.
    fn roofs(&mut self, s: usize, open: &[bool], height: Option<f64>, up: bool) -> Result<()> {
        let slice = &self.slices[s];
        let contours = &slice.contours;
        let mut by_depth: Vec<usize> = (0..contours.len()).collect();
        by_depth.sort_by_key(|&c| contours[c].depth);
        let mut outline = vec![false; contours.len()];
        for &c in &by_depth {
            outline[c] = open[c] && !contours[c].parent.is_some_and(|p| outline[p]);
        }
        for c in (0..contours.len()).filter(|&c| outline[c]) {
            let mut members = vec![c];
            members
                .extend((0..contours.len()).filter(|&h| open[h] && contours[h].parent == Some(c)));
            // The cap wants its outline counter-clockwise: a hole's region
            // (a void, bounded clockwise) is walked reversed.
            let hole = !contours[c].is_outer();
            let mut rings = Vec::with_capacity(members.len());
            let mut ids = Vec::new();
            for &m in &members {
                let mut ring = crate::memory::try_copy(&contours[m].points, "roof ring")?;
                let mut ring_ids: Vec<u32> = self.contour_ids(s, m).collect();
                if hole {
                    ring.reverse();
                    ring_ids.reverse();
                }
                rings.push(ring);
                ids.extend(ring_ids);
            }
            let refs: Vec<&[Point]> = rings.iter().map(|r| &r[..]).collect();
            let r = roof(&refs, height.is_some())?;
            let mut new = buffer(r.points.len(), "roof vertices")?;
            for &p in &r.points {
                new.push(self.add(self.lift(p, height.unwrap_or(slice.position)))?);
            }
            // Contour edges run forward in the triangles of the slab above
            // their slice and backward below; the cap's triangles run its
            // outline forward.
            let flip = hole == up;
            for t in &r.triangles {
                let [a, b, c] = t.map(|n| match n {
                    roof::Node::Ring(k) => ids[k],
                    roof::Node::New(k) => new[k],
                });
                self.face(if flip { [a, c, b] } else { [a, b, c] })?;
            }
        }
        Ok(())
    }
}

/// One side of a group of corresponding contours: those with partners
/// across the slab, and those without that reach past the other side's
/// contours and so belong to the group (see [`absorb`]).
#[derive(Debug, Default)]
struct GroupSide {
    main: Vec<usize>,
    absorbed: Vec<usize>,
}

impl GroupSide {
    fn len(&self) -> usize {
        self.main.len() + self.absorbed.len()
    }
}

/// A group of contours connected by correspondence: its lower and upper
/// side.
#[derive(Debug, Default)]
struct Group {
    sides: [GroupSide; 2],
}

/// Adds to `mine` (a group's side on `slice`) each contour without a
/// partner (`open`) whose parent is on that side and that no contour of
/// `theirs` (the group's contours of the `other` slice) encloses.
fn absorb(
    mine: &mut GroupSide,
    theirs: &[usize],
    open: &mut [bool],
    slice: &Section,
    other: &Section,
) {
    if theirs.is_empty() {
        return;
    }
    for (c, contour) in slice.contours.iter().enumerate() {
        let reaches_out = open[c]
            && contour
                .parent
                .is_some_and(|p| mine.main.contains(&p) || mine.absorbed.contains(&p))
            && !theirs
                .iter()
                .any(|&t| encloses(&other.contours[t], contour));
        if reaches_out {
            open[c] = false;
            mine.absorbed.push(c);
        }
    }
}

fn too_many(n: usize) -> Error {
    Error::invalid(format!(
        "{n} surface vertices: at most {} can be numbered",
        u32::MAX
    ))
}
