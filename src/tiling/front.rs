//! The advancing front of Meshing II: a closed polyhedron, given by its
//! boundary triangles facing inward, is carved into tetrahedra whose
//! fourth vertex is another vertex of the front, best first, until nothing
//! remains; Steiner points are added only where no front vertex can close
//! any face (Schönhardt-like remainders), and counted.
//!
//! A candidate tet (face, apex) is scored by the notes' metric, volume over
//! longest edge cubed (scaled to 1 for the regular tet), times the weight
//! factor w(d, h) for faces lying in a slice plane (d: how far the apex
//! lies horizontally from the face, h: the slab height), which favours
//! apexes over the face and keeps the cap triangles joined to the other
//! slice; each face of the tet that closes a front face adds one to the
//! factor (the notes' grouping: tets that close the front go first, so no
//! thin remainder is left behind). A candidate is accepted only if the tet
//! lies inside what remains, decided exactly: no front vertex strictly
//! inside it, and none of its new faces meeting a front face other than
//! where they share vertices (`surface::triangles_meet`). The shelling of
//! the non-prismatoid parts of a slab (bridge saddles and roofs, whose
//! vertices lie between the slices) is the same step: their faces are
//! closed by the vertices around them like any other.

use std::cmp::{Ordering, Reverse};
use std::collections::{BinaryHeap, HashMap};

use crate::surface::triangles_meet;
use crate::tet::predicates::orient;
use crate::vec3::{cross, dot, empty_box, length, sub, union};
use crate::{Error, ErrorKind, Result};

type P = [f64; 3];

/// What carving one polyhedron gives: its tets over the input points and
/// the Steiner points after them.
pub(super) struct Carved {
    pub tets: Vec<[u32; 4]>,
    pub steiner: Vec<P>,
}

/// The polyhedron to carve: `faces` over `points`, each facing into it
/// (a point p is inside near face (a, b, c) when `orient(a, b, c, p) > 0`),
/// together closed and free of self-intersections; `on_slice` marks the
/// faces that lie in a slice plane, `height` is the slab's thickness along
/// world axis `axis`.
pub(super) struct Polyhedron<'a> {
    pub points: &'a [P],
    pub faces: &'a [[u32; 3]],
    pub on_slice: &'a [bool],
    pub axis: usize,
    pub height: f64,
}

/// Bytes of front state per input face, checked against the memory budget
/// first (faces, keys, incidences, grid entries, the heap).
const BYTES_PER_FACE: u128 = 512;

/// How many of a face's best-scored apexes within its own size are tested
/// before the face waits for the front to change.
const TRIED: usize = 6;

/// Once no face advances: how far (in face sizes) and how many apexes each
/// face tries before a Steiner point is added.
const WIDE: f64 = 8.0;
const WIDE_TRIED: usize = 48;

/// Carves `poly` into positively oriented tets. Errors: `OutOfMemory`;
/// `Internal` when even Steiner points cannot finish (a front that is not
/// a closed, non-self-intersecting polyhedron).
pub(super) fn carve(poly: &Polyhedron) -> Result<Carved> {
    crate::memory::check(poly.faces.len() as u128 * BYTES_PER_FACE, || {
        format!("the advancing front of {} faces", poly.faces.len())
    })?;
    let mut front = Front::new(poly);
    front.run()?;
    let n = poly.points.len();
    let tets = front
        .tets
        .iter()
        .zip(&front.dead)
        .filter(|(_, &dead)| !dead)
        .map(|(t, _)| *t)
        .collect();
    Ok(Carved {
        tets,
        steiner: front.p.split_off(n),
    })
}

/// A score with a total order (for the heap).
#[derive(Clone, Copy, PartialEq)]
struct Score(f64);

impl Eq for Score {}
impl PartialOrd for Score {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Score {
    fn cmp(&self, o: &Self) -> Ordering {
        self.0.total_cmp(&o.0)
    }
}

/// A uniform grid of cells listing ids (faces or vertices); removed ids
/// stay listed and are skipped by the caller.
struct Grid {
    lo: P,
    size: P,
    dims: [usize; 3],
    cells: Vec<Vec<u32>>,
}

impl Grid {
    fn new(lo: P, hi: P, cell: f64, most: usize) -> Self {
        let mut cell = cell.max(f64::MIN_POSITIVE);
        let count = |c: f64| -> [usize; 3] {
            std::array::from_fn(|k| (((hi[k] - lo[k]) / c).ceil() as usize).clamp(1, 1 << 20))
        };
        let mut dims = count(cell);
        while dims.iter().product::<usize>() > most.max(1) {
            cell *= 1.5;
            dims = count(cell);
        }
        Grid {
            lo,
            size: std::array::from_fn(|k| {
                ((hi[k] - lo[k]) / dims[k] as f64).max(f64::MIN_POSITIVE)
            }),
            dims,
            cells: vec![Vec::new(); dims.iter().product()],
        }
    }

    fn span(&self, b: &[P; 2], k: usize) -> (usize, usize) {
        let at = |x: f64| {
            (((x - self.lo[k]) / self.size[k]).floor().max(0.0) as usize).min(self.dims[k] - 1)
        };
        (at(b[0][k]), at(b[1][k]))
    }

    fn each(&self, b: &[P; 2], mut f: impl FnMut(usize)) {
        let r = [self.span(b, 0), self.span(b, 1), self.span(b, 2)];
        for z in r[2].0..=r[2].1 {
            for y in r[1].0..=r[1].1 {
                for x in r[0].0..=r[0].1 {
                    f(x + self.dims[0] * (y + self.dims[1] * z));
                }
            }
        }
    }

    fn insert(&mut self, b: &[P; 2], id: u32) {
        let mut hit = Vec::new();
        self.each(b, |c| hit.push(c));
        for c in hit {
            self.cells[c].push(id);
        }
    }
}

fn bbox(pts: &[P]) -> [P; 2] {
    pts.iter().fold(empty_box(), |b, &p| union(b, [p, p]))
}

fn boxes_meet(a: &[P; 2], b: &[P; 2]) -> bool {
    (0..3).all(|k| a[0][k] <= b[1][k] && b[0][k] <= a[1][k])
}

/// The sorted ids of a triangle: its key regardless of orientation.
fn key(t: [u32; 3]) -> [u32; 3] {
    let mut k = t;
    k.sort_unstable();
    k
}

/// Whether `a` and `b` list the same vertices in the same cyclic order.
fn same_turn(a: [u32; 3], b: [u32; 3]) -> bool {
    (0..3).any(|r| (0..3).all(|i| a[i] == b[(i + r) % 3]))
}

/// The notes' weight factor w(d, h): 2(1 − d/h) up to d = h/2, 1 up to
/// d = h, h/d beyond.
fn weight(d: f64, h: f64) -> f64 {
    if d <= 0.5 * h {
        2.0 * (1.0 - d / h)
    } else if d < h {
        1.0
    } else {
        h / d
    }
}

/// The distance from 2D point `q` to the triangle `t` (0 inside).
fn distance_2d(q: [f64; 2], t: [[f64; 2]; 3]) -> f64 {
    let o = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    let s = o(t[0], t[1], t[2]).signum();
    if (0..3).all(|e| o(t[e], t[(e + 1) % 3], q) * s >= 0.0) {
        return 0.0;
    }
    (0..3)
        .map(|e| {
            let (a, b) = (t[e], t[(e + 1) % 3]);
            let ab = [b[0] - a[0], b[1] - a[1]];
            let aq = [q[0] - a[0], q[1] - a[1]];
            let len2 = ab[0] * ab[0] + ab[1] * ab[1];
            let u = if len2 > 0.0 {
                ((aq[0] * ab[0] + aq[1] * ab[1]) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (aq[0] - u * ab[0]).hypot(aq[1] - u * ab[1])
        })
        .fold(f64::INFINITY, f64::min)
}

struct Front<'a> {
    poly: &'a Polyhedron<'a>,
    /// The input points, then the Steiner points.
    p: Vec<P>,
    faces: Vec<[u32; 3]>,
    slice: Vec<bool>,
    alive: Vec<bool>,
    live: usize,
    by_key: HashMap<[u32; 3], u32>,
    incident: Vec<Vec<u32>>,
    degree: Vec<u32>,
    face_grid: Grid,
    vertex_grid: Grid,
    vertex_mark: Vec<u32>,
    face_mark: Vec<u32>,
    stamp: u32,
    /// The chunk's diagonal: the widest search radius.
    diameter: f64,
    heap: BinaryHeap<(Score, Reverse<u32>, u32)>,
    tets: Vec<[u32; 4]>,
    /// Faces that found no apex, until the front near them changes.
    waiting: Vec<bool>,
    /// Tets taken out again to widen a pocket (see [`Front::widened_kernel`]).
    dead: Vec<bool>,
}

impl<'a> Front<'a> {
    fn new(poly: &'a Polyhedron<'a>) -> Self {
        let [lo, hi] = bbox(poly.points);
        let n = poly.faces.len().max(1);
        let mean_edge = poly
            .faces
            .iter()
            .map(|f| length(sub(poly.points[f[1] as usize], poly.points[f[0] as usize])))
            .sum::<f64>()
            / n as f64;
        let face_grid = Grid::new(lo, hi, 2.0 * mean_edge, 2 * n);
        let vertex_grid = Grid::new(lo, hi, 2.0 * mean_edge, 2 * n);
        let np = poly.points.len();
        let mut f = Front {
            poly,
            p: poly.points.to_vec(),
            faces: Vec::with_capacity(2 * n),
            slice: Vec::with_capacity(2 * n),
            alive: Vec::with_capacity(2 * n),
            live: 0,
            by_key: HashMap::with_capacity(2 * n),
            incident: vec![Vec::new(); np],
            degree: vec![0; np],
            face_grid,
            vertex_grid,
            vertex_mark: vec![0; np],
            face_mark: Vec::with_capacity(2 * n),
            stamp: 0,
            diameter: length(sub(hi, lo)),
            heap: BinaryHeap::new(),
            tets: Vec::new(),
            dead: Vec::new(),
            waiting: Vec::with_capacity(2 * n),
        };
        for v in 0..np {
            let x = f.p[v];
            f.vertex_grid.insert(&[x, x], v as u32);
        }
        for (t, &face) in poly.faces.iter().enumerate() {
            f.add_face(face, poly.on_slice[t]);
        }
        f
    }

    /// The ids of the faces on the front, ascending.
    fn alive_faces(&self) -> Vec<u32> {
        (0..self.faces.len() as u32)
            .filter(|&f| self.alive[f as usize])
            .collect()
    }

    /// `faces` with twice their areas, largest first (ties by id).
    fn by_area(&self, faces: &[u32]) -> Vec<(f64, u32)> {
        let mut order: Vec<(f64, u32)> = faces
            .iter()
            .map(|&f| {
                let [a, b, c] = self.corners(self.faces[f as usize]);
                (length(cross(sub(b, a), sub(c, a))), f)
            })
            .collect();
        order.sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
        order
    }

    fn corners(&self, t: [u32; 3]) -> [P; 3] {
        t.map(|v| self.p[v as usize])
    }

    fn add_face(&mut self, t: [u32; 3], slice: bool) -> u32 {
        let id = self.faces.len() as u32;
        self.faces.push(t);
        self.slice.push(slice);
        self.alive.push(true);
        self.waiting.push(false);
        self.face_mark.push(0);
        self.live += 1;
        self.by_key.insert(key(t), id);
        for v in t {
            self.incident[v as usize].push(id);
            self.degree[v as usize] += 1;
        }
        let b = bbox(&self.corners(t));
        self.face_grid.insert(&b, id);
        id
    }

    fn remove_face(&mut self, id: u32) {
        self.alive[id as usize] = false;
        self.live -= 1;
        let t = self.faces[id as usize];
        self.by_key.remove(&key(t));
        for v in t {
            self.degree[v as usize] -= 1;
        }
    }

    fn add_point(&mut self, x: P) -> u32 {
        let id = self.p.len() as u32;
        self.p.push(x);
        self.incident.push(Vec::new());
        self.degree.push(0);
        self.vertex_mark.push(0);
        id
    }

    fn next_stamp(&mut self) -> u32 {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.vertex_mark.fill(0);
            self.face_mark.fill(0);
            self.stamp = 1;
        }
        self.stamp
    }

    /// The three faces a tet on face `t` with apex `q` adds, each facing
    /// away from the tet.
    fn new_faces(t: [u32; 3], q: u32) -> [[u32; 3]; 3] {
        let [a, b, c] = t;
        [[a, b, q], [b, c, q], [c, a, q]]
    }

    /// For each new face: the front face it closes (the same triangle facing
    /// the other way), or `None`; `Err(())` where one faces the same way.
    fn partners(&self, new: &[[u32; 3]; 3]) -> std::result::Result<[Option<u32>; 3], ()> {
        let mut out = [None; 3];
        for (k, &g) in new.iter().enumerate() {
            if let Some(&id) = self.by_key.get(&key(g)) {
                if same_turn(g, self.faces[id as usize]) {
                    return Err(());
                }
                out[k] = Some(id);
            }
        }
        Ok(out)
    }

    /// The score of the tet on face `f` with apex `q` (positively oriented).
    fn score(&self, f: u32, q: u32) -> f64 {
        let t = self.faces[f as usize];
        let [a, b, c] = self.corners(t);
        let x = self.p[q as usize];
        let volume = dot(cross(sub(b, a), sub(c, a)), sub(x, a)).abs() / 6.0;
        let pts = [a, b, c, x];
        let mut longest: f64 = 0.0;
        for i in 0..4 {
            for j in i + 1..4 {
                longest = longest.max(length(sub(pts[i], pts[j])));
            }
        }
        let mut s = 6.0 * std::f64::consts::SQRT_2 * volume / longest.powi(3);
        if self.slice[f as usize] && self.poly.height > 0.0 {
            let (u, v) = match self.poly.axis {
                0 => (1, 2),
                1 => (2, 0),
                _ => (0, 1),
            };
            let flat = |p: P| [p[u], p[v]];
            let d = distance_2d(flat(x), [flat(a), flat(b), flat(c)]);
            s *= weight(d, self.poly.height);
        }
        let closes = Self::new_faces(t, q)
            .iter()
            .filter(|g| self.by_key.contains_key(&key(**g)))
            .count();
        s * (1.0 + closes as f64)
    }

    /// Whether the tet on face `f` with apex `q` lies inside what remains.
    fn valid(&mut self, f: u32, q: u32) -> bool {
        let t = self.faces[f as usize];
        let [a, b, c] = self.corners(t);
        let x = self.p[q as usize];
        if t.contains(&q) || orient(a, b, c, x) <= 0.0 {
            return false;
        }
        let new = Self::new_faces(t, q);
        let Ok(partner) = self.partners(&new) else {
            return false;
        };
        let tet = [t[0], t[1], t[2], q];
        let corners = [a, b, c, x];
        let new_corners = new.map(|g| self.corners(g));
        let stamp = self.next_stamp();
        let mut hits = Vec::new();
        let tet_box = bbox(&corners);
        self.face_grid.each(&tet_box, |cell| hits.push(cell));
        for cell in hits {
            for n in 0..self.face_grid.cells[cell].len() {
                let g = self.face_grid.cells[cell][n];
                let gi = g as usize;
                if !self.alive[gi] || g == f || self.face_mark[gi] == stamp {
                    continue;
                }
                self.face_mark[gi] = stamp;
                if partner.contains(&Some(g)) {
                    continue;
                }
                let ids = self.faces[gi];
                let pts = self.corners(ids);
                if !boxes_meet(&bbox(&pts), &tet_box) {
                    continue;
                }
                for k in 0..3 {
                    if partner[k].is_none() && triangles_meet(new[k], ids, new_corners[k], pts) {
                        return false;
                    }
                }
                for (&v, &y) in ids.iter().zip(&pts) {
                    if !tet.contains(&v)
                        && boxes_meet(&[y, y], &tet_box)
                        && orient(y, b, c, x) > 0.0
                        && orient(a, y, c, x) > 0.0
                        && orient(a, b, y, x) > 0.0
                        && orient(a, b, c, y) > 0.0
                    {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// The best valid apex for face `f` among the front vertices around it
    /// and those within `reach` × its size: the first valid one of the
    /// `tried` best by score.
    fn best(&mut self, f: u32, reach: f64, tried: usize) -> Option<(f64, u32)> {
        let t = self.faces[f as usize];
        let pts = self.corners(t);
        let mut size: f64 = 0.0;
        for e in 0..3 {
            size = size.max(length(sub(pts[(e + 1) % 3], pts[e])));
        }
        if self.slice[f as usize] {
            size = size.max(self.poly.height);
        }
        let r = (reach * size).min(self.diameter);
        let [lo, hi] = bbox(&pts);
        let b = [lo.map(|x| x - r), hi.map(|x| x + r)];
        let stamp = self.next_stamp();
        let mut candidates = Vec::new();
        for v in t {
            self.vertex_mark[v as usize] = stamp;
        }
        for &v in &t {
            for &g in &self.incident[v as usize] {
                if !self.alive[g as usize] {
                    continue;
                }
                for w in self.faces[g as usize] {
                    if self.vertex_mark[w as usize] != stamp {
                        self.vertex_mark[w as usize] = stamp;
                        candidates.push(w);
                    }
                }
            }
        }
        let grid = &self.vertex_grid;
        grid.each(&b, |cell| {
            for &w in &grid.cells[cell] {
                if self.degree[w as usize] > 0 && self.vertex_mark[w as usize] != stamp {
                    self.vertex_mark[w as usize] = stamp;
                    candidates.push(w);
                }
            }
        });
        let mut scored: Vec<(f64, u32)> = candidates
            .into_iter()
            .filter(|&w| {
                // A slice face's own plane holds no apex (and its exact
                // orientation test is the slow, degenerate one).
                let x = self.p[w as usize];
                let axis = self.poly.axis;
                !(self.slice[f as usize] && x[axis] == pts[0][axis])
                    && orient(pts[0], pts[1], pts[2], x) > 0.0
            })
            .map(|w| (self.score(f, w), w))
            .collect();
        scored.sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
        scored
            .into_iter()
            .take(tried)
            .find(|&(_, w)| self.valid(f, w))
    }

    /// Adds the tet on face `f` with apex `q` and updates the front.
    fn build(&mut self, f: u32, q: u32) {
        let t = self.faces[f as usize];
        self.tets.push([t[0], t[1], t[2], q]);
        self.dead.push(false);
        let new = Self::new_faces(t, q);
        let partner = self.partners(&new).unwrap_or([None; 3]);
        self.remove_face(f);
        for (k, g) in new.into_iter().enumerate() {
            match partner[k] {
                Some(id) => self.remove_face(id),
                None => {
                    let id = self.add_face(g, false);
                    self.push(id, 1.0, TRIED);
                }
            }
        }
        // Faces that found no apex look again once the front near them
        // has changed.
        let mut near = Vec::new();
        for v in [t[0], t[1], t[2], q] {
            for &g in &self.incident[v as usize] {
                if self.alive[g as usize] && self.waiting[g as usize] {
                    self.waiting[g as usize] = false;
                    near.push(g);
                }
            }
        }
        for g in near {
            self.push(g, 1.0, TRIED);
        }
    }

    /// Queues face `f` with its best apex, or marks it waiting.
    fn push(&mut self, f: u32, reach: f64, tried: usize) -> bool {
        match self.best(f, reach, tried) {
            Some((s, q)) => {
                self.heap.push((Score(s), Reverse(f), q));
                true
            }
            None => {
                self.waiting[f as usize] = true;
                false
            }
        }
    }

    fn run(&mut self) -> Result<()> {
        let budget = 8 + self.faces.len() / 4;
        for f in 0..self.faces.len() as u32 {
            self.push(f, 1.0, TRIED);
        }
        loop {
            while let Some((_, Reverse(f), q)) = self.heap.pop() {
                if !self.alive[f as usize] {
                    continue;
                }
                if self.valid(f, q) {
                    self.build(f, q);
                } else {
                    self.push(f, 1.0, TRIED);
                }
            }
            if self.live == 0 {
                return Ok(());
            }
            // Every remaining face found no apex among its best nearby: try
            // more of them, further out, then add a Steiner point and cone
            // what it sees from it.
            let remaining = self.alive_faces();
            let mut found = false;
            for &f in &remaining {
                found |= self.push(f, WIDE, WIDE_TRIED);
            }
            if found {
                continue;
            }
            if self.p.len() - self.poly.points.len() >= budget {
                return Err(Error::new(
                    ErrorKind::Internal,
                    format!(
                        "slab tetrahedralization: {} faces remain after {budget} Steiner points",
                        self.live
                    ),
                ));
            }
            let Some(q) = self.steiner(&remaining) else {
                return Err(Error::new(
                    ErrorKind::Internal,
                    format!(
                        "slab tetrahedralization: no Steiner point closes any of {} remaining faces \
                         (enclosing {:.3e} of volume, {} open edges, {} crossing pairs)",
                        self.live,
                        self.remaining_volume(),
                        self.open_edges(),
                        self.crossing_faces()
                    ),
                ));
            };
            self.cone(q);
        }
    }

    /// Directed front edges without their reverse (0 for a closed front).
    fn open_edges(&self) -> usize {
        let mut e: HashMap<(u32, u32), i32> = HashMap::new();
        for f in self.alive_faces() {
            let t = self.faces[f as usize];
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                *e.entry((a.min(b), a.max(b))).or_insert(0) += if a < b { 1 } else { -1 };
            }
        }
        e.values().filter(|&&c| c != 0).count()
    }

    /// Pairs of front faces that meet other than where they share vertices.
    fn crossing_faces(&self) -> usize {
        let tris: Vec<[u32; 3]> = self
            .alive_faces()
            .iter()
            .map(|&f| self.faces[f as usize])
            .collect();
        crate::surface::intersecting_pairs(&self.p, &tris, 100).map_or(0, |v| v.len())
    }

    /// The volume the front encloses (its faces face in).
    fn remaining_volume(&self) -> f64 {
        self.alive_faces()
            .iter()
            .map(|&f| {
                let [a, b, c] = self.corners(self.faces[f as usize]);
                -dot(a, cross(b, c)) / 6.0
            })
            .sum()
    }

    /// Closes every face that apex `q` sees with a valid tet, until none
    /// does: a Steiner point at the kernel of what remains fills it.
    fn cone(&mut self, q: u32) {
        loop {
            let mut built = false;
            for f in 0..self.faces.len() as u32 {
                if self.alive[f as usize] && self.valid(f, q) {
                    self.build(f, q);
                    built = true;
                }
            }
            if !built {
                return;
            }
        }
    }

    /// Adds one Steiner point (listed in the vertex grid once it is used):
    /// at the vertex centroid of the pocket of remaining faces a face is in,
    /// or just inside the face, as the apex of a valid tet, trying the
    /// largest faces first; returns its id.
    fn steiner(&mut self, remaining: &[u32]) -> Option<u32> {
        let order = self.by_area(remaining);
        // The remaining faces fall into pockets (joined by shared
        // vertices); each pocket's vertex centroid is tried first.
        let mut verts: Vec<u32> = remaining
            .iter()
            .flat_map(|&f| self.faces[f as usize])
            .collect();
        verts.sort_unstable();
        verts.dedup();
        let at = |v: u32| verts.binary_search(&v).unwrap_or(0);
        fn root(parent: &mut [usize], mut x: usize) -> usize {
            while parent[x] != x {
                parent[x] = parent[parent[x]];
                x = parent[x];
            }
            x
        }
        let mut parent: Vec<usize> = (0..verts.len()).collect();
        for &f in remaining {
            let t = self.faces[f as usize].map(at);
            for &v in &t[1..] {
                let (r0, r) = (root(&mut parent, t[0]), root(&mut parent, v));
                parent[r] = r0;
            }
        }
        let mut sums = vec![([0.0; 3], 0.0); verts.len()];
        for (i, &v) in verts.iter().enumerate() {
            let r = root(&mut parent, i);
            for k in 0..3 {
                sums[r].0[k] += self.p[v as usize][k];
            }
            sums[r].1 += 1.0;
        }
        let mut pockets: Vec<Vec<u32>> = vec![Vec::new(); verts.len()];
        for &f in remaining {
            let r = root(&mut parent, at(self.faces[f as usize][0]));
            pockets[r].push(f);
        }
        // A pocket whose kernel is empty is widened by the tets behind its
        // faces until it has one (Schönhardt-like pockets do at once).
        let mut seen = vec![false; verts.len()];
        for &(_, f) in &order {
            let r = root(&mut parent, at(self.faces[f as usize][0]));
            if std::mem::replace(&mut seen[r], true) {
                continue;
            }
            if let Some(x) = self.widened_kernel(pockets[r].clone()) {
                let q = self.add_point(x);
                self.vertex_grid.insert(&[x, x], q);
                return Some(q);
            }
        }
        // Widening changed the front: every face alive now is a candidate.
        let order = self.by_area(&self.alive_faces());
        for &(area, f) in &order {
            let [a, b, c] = self.corners(self.faces[f as usize]);
            let mid: P = std::array::from_fn(|k| (a[k] + b[k] + c[k]) / 3.0);
            let normal = cross(sub(b, a), sub(c, a)).map(|x| x / area);
            let r = root(&mut parent, at(self.faces[f as usize][0]));
            let (sum, count) = sums[r];
            let centre = sum.map(|x| x / count);
            let perimeter = length(sub(b, a)) + length(sub(c, b)) + length(sub(a, c));
            let inradius = area / perimeter;
            // The kernel of the faces around this one: a point all of them
            // see, if any.
            let mut around: Vec<u32> = self.faces[f as usize]
                .iter()
                .flat_map(|&v| self.incident[v as usize].iter().copied())
                .filter(|&g| self.alive[g as usize])
                .collect();
            around.sort_unstable();
            around.dedup();
            let mut tries: Vec<P> = [centre].into_iter().chain(self.kernel(&around)).collect();
            tries.extend(
                [2.0, 1.0, 0.5, 0.25, 0.1, 0.03, 0.01, 1e-3, 1e-4, 1e-5, 1e-6]
                    .iter()
                    .map(|t| std::array::from_fn(|k| mid[k] + normal[k] * t * inradius)),
            );
            for x in tries {
                let q = self.add_point(x);
                if self.valid(f, q) {
                    self.vertex_grid.insert(&[x, x], q);
                    self.build(f, q);
                    return Some(q);
                }
                self.p.pop();
                self.incident.pop();
                self.degree.pop();
                self.vertex_mark.pop();
            }
        }
        None
    }

    /// A kernel point of the pocket bounded by the front faces `pocket`,
    /// widened (up to [`WIDENINGS`] times) by taking out the tets behind
    /// its faces while it has none; `None` if it still has none.
    fn widened_kernel(&mut self, mut pocket: Vec<u32>) -> Option<P> {
        for round in 0..=WIDENINGS {
            if let Some(x) = self.kernel(&pocket) {
                return Some(x);
            }
            if round == WIDENINGS {
                break;
            }
            // The tet behind a front face has it as an outward face.
            let mut behind: HashMap<[u32; 3], usize> = HashMap::new();
            for (t, tet) in self.tets.iter().enumerate() {
                if !self.dead[t] {
                    let [a, b, c, d] = *tet;
                    for g in [[a, c, b], [a, b, d], [b, c, d], [c, a, d]] {
                        behind.insert(key(g), t);
                    }
                }
            }
            let mut out: Vec<usize> = pocket
                .iter()
                .filter_map(|&f| behind.get(&key(self.faces[f as usize])).copied())
                .collect();
            out.sort_unstable();
            out.dedup();
            if out.is_empty() {
                return None;
            }
            let mut added = Vec::new();
            for t in out {
                self.dead[t] = true;
                let [a, b, c, d] = self.tets[t];
                for g in [[a, c, b], [a, b, d], [b, c, d], [c, a, d]] {
                    match self.by_key.get(&key(g)) {
                        Some(&id) if same_turn(g, self.faces[id as usize]) => self.remove_face(id),
                        _ => added.push(self.add_face([g[0], g[2], g[1]], false)),
                    }
                }
            }
            pocket.retain(|&f| self.alive[f as usize]);
            pocket.extend(added.into_iter().filter(|&f| self.alive[f as usize]));
        }
        None
    }

    /// A point strictly inside the kernel of the pocket bounded by `faces`
    /// (the intersection of their inner half-spaces, from which a cone
    /// fills it), the one farthest from the nearest face plane: the best
    /// vertex of that 4-variable linear programme, found by enumerating
    /// the vertices of small pockets. `None` for an empty kernel or a
    /// pocket of more than [`KERNEL_FACES`].
    fn kernel(&self, faces: &[u32]) -> Option<P> {
        if faces.len() > KERNEL_FACES || faces.len() < 4 {
            return None;
        }
        // Constraint i: n_i · x − t ≥ n_i · a_i, n_i the unit inward normal.
        let rows: Vec<([f64; 4], f64)> = faces
            .iter()
            .filter_map(|&f| {
                let [a, b, c] = self.corners(self.faces[f as usize]);
                let n = cross(sub(b, a), sub(c, a));
                let l = length(n);
                (l > 0.0).then(|| {
                    let n = n.map(|x| x / l);
                    ([n[0], n[1], n[2], -1.0], dot(n, a))
                })
            })
            .collect();
        let m = rows.len();
        let scale = self.diameter.max(f64::MIN_POSITIVE);
        let mut best: Option<([f64; 4], f64)> = None;
        for i in 0..m {
            for j in i + 1..m {
                for k in j + 1..m {
                    for l in k + 1..m {
                        let Some(x) = solve4([rows[i], rows[j], rows[k], rows[l]]) else {
                            continue;
                        };
                        let feasible = rows.iter().all(|(r, rhs)| {
                            r[0] * x[0] + r[1] * x[1] + r[2] * x[2] + r[3] * x[3]
                                >= rhs - 1e-12 * scale
                        });
                        if feasible && x[3] > 0.0 && best.is_none_or(|b| x[3] > b.1) {
                            best = Some((x, x[3]));
                        }
                    }
                }
            }
        }
        let (x, _) = best?;
        let x = [x[0], x[1], x[2]];
        faces
            .iter()
            .all(|&f| {
                let [a, b, c] = self.corners(self.faces[f as usize]);
                orient(a, b, c, x) > 0.0
            })
            .then_some(x)
    }
}

/// Pockets of at most this many faces get a kernel point (the linear
/// programme is solved by enumerating its vertices).
const KERNEL_FACES: usize = 32;

/// How many times a pocket without a kernel is widened.
const WIDENINGS: usize = 3;

/// The solution of the 4 × 4 system `rows` (coefficients, right-hand
/// side) by Gaussian elimination with partial pivoting; `None` when
/// singular.
fn solve4(rows: [([f64; 4], f64); 4]) -> Option<[f64; 4]> {
    let mut a: [[f64; 5]; 4] = rows.map(|(r, rhs)| [r[0], r[1], r[2], r[3], rhs]);
    for col in 0..4 {
        let pivot = (col..4).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if a[pivot][col].abs() < 1e-12 {
            return None;
        }
        a.swap(col, pivot);
        let pivot_row = a[col];
        for (r, row) in a.iter_mut().enumerate() {
            if r != col {
                let f = row[col] / pivot_row[col];
                for (x, p) in row.iter_mut().zip(pivot_row).skip(col) {
                    *x -= f * p;
                }
            }
        }
    }
    Some(std::array::from_fn(|i| a[i][4] / a[i][i]))
}
