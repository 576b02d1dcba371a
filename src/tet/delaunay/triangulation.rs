//! The incremental Delaunay triangulation: compact tet storage with the
//! infinite vertex closing the convex hull, visibility-walk location and
//! Bowyer–Watson cavity insertion with the perturbed predicates.

use super::predicates::{circle_conflict, projection, sphere_conflict};
use crate::tet::predicates::orient;
use crate::tet::FACE_VERTICES;

/// The vertex "at infinity": every hull face has an infinite tet beyond it.
pub(crate) const INF: u32 = u32::MAX;
/// Marks a deleted tet (its slot is on the free list).
const DEAD: u32 = u32::MAX - 1;

/// A tet: vertices (positive orientation, INF allowed in any slot) and, per
/// face f, the neighbour's half-face 4·t' + f'.
#[derive(Clone, Copy, Debug)]
pub struct Cell {
    pub v: [u32; 4],
    pub n: [u32; 4],
    /// The insertion stamp that last visited this cell.
    mark: u32,
}

/// What inserting a point did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inserted {
    Yes,
    /// The point equals this vertex (already in the triangulation).
    Duplicate(u32),
}

pub struct Triangulation<'p> {
    pub points: &'p [[f64; 3]],
    pub cells: Vec<Cell>,
    free: Vec<u32>,
    epoch: u32,
    /// A finite cell near the last insertion: where the next walk starts.
    last: u32,
    rng: u64,
    // Scratch, reused between insertions.
    stack: Vec<u32>,
    cavity: Vec<u32>,
    boundary: Vec<([u32; 3], u32)>,
    edges: EdgeTable,
}

impl<'p> Triangulation<'p> {
    /// Starts from the positive tet (a, b, c, d) and its 4 infinite neighbours.
    pub fn new(points: &'p [[f64; 3]], mut t: [u32; 4], capacity: usize) -> Self {
        let p = |i: u32| points[i as usize];
        if orient(p(t[0]), p(t[1]), p(t[2]), p(t[3])) < 0.0 {
            t.swap(2, 3);
        }
        let mut tri = Triangulation {
            points,
            cells: Vec::with_capacity(capacity),
            free: Vec::new(),
            epoch: 0,
            last: 0,
            rng: 0x9E37_79B9_7F4A_7C15,
            stack: Vec::new(),
            cavity: Vec::new(),
            boundary: Vec::new(),
            edges: EdgeTable::default(),
        };
        tri.cells.push(Cell {
            v: t,
            n: [0; 4],
            mark: 0,
        });
        // Infinite tets beyond each face (x, y, z) (outward order): [x, y, z, INF].
        let mut new = Vec::new();
        for (f, face) in FACE_VERTICES.iter().enumerate() {
            let [x, y, z] = face.map(|l| t[l]);
            let c = tri.alloc(Cell {
                v: [x, y, z, INF],
                n: [0, 0, 0, f as u32],
                mark: 0,
            });
            tri.cells[0].n[f] = 4 * c + 3;
            new.push(c);
        }
        tri.link_star(&new);
        tri
    }

    fn alloc(&mut self, cell: Cell) -> u32 {
        if let Some(c) = self.free.pop() {
            self.cells[c as usize] = cell;
            c
        } else {
            self.cells.push(cell);
            (self.cells.len() - 1) as u32
        }
    }

    pub fn is_dead(&self, c: usize) -> bool {
        self.cells[c].v[0] == DEAD
    }

    pub fn is_infinite(&self, c: usize) -> bool {
        self.cells[c].v.contains(&INF)
    }

    #[inline]
    fn pt(&self, i: u32) -> [f64; 3] {
        self.points[i as usize]
    }

    /// Links faces 0, 1, 2 of new cells that share apex local vertex 3:
    /// face k contains the apex and the edge {v0, v1, v2} ∖ {vk}, and two
    /// new cells sharing that edge are neighbours across it.
    fn link_star(&mut self, new: &[u32]) {
        self.edges.reset(new.len() * 3);
        for &c in new {
            let v = self.cells[c as usize].v;
            for k in 0..3 {
                let (a, b) = match k {
                    0 => (v[1], v[2]),
                    1 => (v[0], v[2]),
                    _ => (v[0], v[1]),
                };
                let h = 4 * c + k as u32;
                if let Some(g) = self.edges.take_or_put(a, b, h) {
                    self.cells[c as usize].n[k] = g;
                    self.cells[g as usize / 4].n[g as usize % 4] = h;
                }
            }
        }
    }

    /// Whether point p conflicts with cell c (p strictly inside its perturbed
    /// circumsphere; for an infinite cell, beyond its hull face or inside the
    /// face's circumcircle when coplanar).
    fn conflict(&self, c: u32, p: [f64; 3]) -> bool {
        let v = self.cells[c as usize].v;
        match v.iter().position(|&x| x == INF) {
            None => sphere_conflict(v.map(|i| self.pt(i)), p),
            Some(i) => {
                let mut q = v.map(|x| if x == INF { [0.0; 3] } else { self.pt(x) });
                q[i] = p;
                let o = orient(q[0], q[1], q[2], q[3]);
                if o != 0.0 {
                    return o > 0.0;
                }
                let face = FACE_VERTICES[i].map(|l| self.pt(v[l]));
                circle_conflict(face, p)
            }
        }
    }

    /// Walks from the last insertion towards p: returns a cell in conflict
    /// with p (the finite cell containing it, or the infinite cell beyond the
    /// hull face it crossed), or the vertex p duplicates.
    fn locate(&mut self, p: [f64; 3]) -> Result<u32, u32> {
        let mut c = self.last;
        if self.is_dead(c as usize) || self.is_infinite(c as usize) {
            c = (0..self.cells.len() as u32)
                .find(|&c| !self.is_dead(c as usize) && !self.is_infinite(c as usize))
                .expect("a finite cell exists");
        }
        let mut came = u32::MAX;
        'walk: loop {
            self.rng ^= self.rng << 13;
            self.rng ^= self.rng >> 7;
            self.rng ^= self.rng << 17;
            let first = (self.rng >> 40) as usize;
            let cell = self.cells[c as usize];
            let q = cell.v.map(|i| self.pt(i));
            for k in 0..4 {
                let f = (first + k) & 3;
                if 4 * c + f as u32 == came {
                    continue;
                }
                let l = FACE_VERTICES[f];
                if orient(q[l[0]], q[l[1]], q[l[2]], p) > 0.0 {
                    let g = cell.n[f];
                    let next = g / 4;
                    if self.is_infinite(next as usize) {
                        return Ok(next);
                    }
                    came = g;
                    c = next;
                    continue 'walk;
                }
            }
            if let Some(l) = q.iter().position(|&x| x == p) {
                return Err(cell.v[l]);
            }
            return Ok(c);
        }
    }

    /// Inserts point `i`.
    pub fn insert(&mut self, i: u32) -> Inserted {
        let p = self.pt(i);
        let seed = match self.locate(p) {
            Ok(c) => c,
            Err(v) => return Inserted::Duplicate(v),
        };
        // Stamps: `hit` marks conflict cells, `miss` cells tested clear.
        if self.epoch >= u32::MAX - 2 {
            self.cells.iter_mut().for_each(|c| c.mark = 0);
            self.epoch = 0;
        }
        self.epoch += 2;
        let (hit, miss) = (self.epoch, self.epoch + 1);
        // Conflict region by search from the seed; the boundary faces are
        // those between a conflict cell and a non-conflict one.
        self.stack.clear();
        self.cavity.clear();
        self.boundary.clear();
        self.stack.push(seed);
        self.cells[seed as usize].mark = hit;
        while let Some(c) = self.stack.pop() {
            self.cavity.push(c);
            let cell = self.cells[c as usize];
            for (f, face) in FACE_VERTICES.iter().enumerate() {
                let g = cell.n[f];
                let d = g / 4;
                let m = self.cells[d as usize].mark;
                if m == hit {
                    continue;
                }
                if m != miss && self.conflict(d, p) {
                    self.cells[d as usize].mark = hit;
                    self.stack.push(d);
                } else {
                    self.cells[d as usize].mark = miss;
                    self.boundary.push((face.map(|l| cell.v[l]), g));
                }
            }
        }
        for k in 0..self.cavity.len() {
            let c = self.cavity[k];
            self.cells[c as usize].v[0] = DEAD;
            self.free.push(c);
        }
        let mut new = std::mem::take(&mut self.stack);
        new.clear();
        for k in 0..self.boundary.len() {
            let ([x, y, z], g) = self.boundary[k];
            let c = self.alloc(Cell {
                v: [y, x, z, i],
                n: [0, 0, 0, g],
                mark: 0,
            });
            self.cells[g as usize / 4].n[g as usize % 4] = 4 * c + 3;
            new.push(c);
        }
        self.link_star(&new);
        if let Some(&c) = new.iter().find(|&&c| !self.is_infinite(c as usize)) {
            self.last = c;
        }
        self.stack = new;
        Inserted::Yes
    }
}

/// A small open-addressing table from an unordered edge to a half-face,
/// cleared per insertion; each edge of a cavity's boundary is seen twice.
#[derive(Default)]
struct EdgeTable {
    keys: Vec<u64>,
    values: Vec<u32>,
    mask: usize,
}

impl EdgeTable {
    const EMPTY: u64 = u64::MAX;

    fn reset(&mut self, entries: usize) {
        let size = (2 * entries).next_power_of_two().max(16);
        if self.keys.len() < size {
            self.keys = vec![Self::EMPTY; size];
            self.values = vec![0; size];
        } else {
            self.keys[..size].fill(Self::EMPTY);
        }
        self.mask = size - 1;
    }

    /// Returns the half-face stored for edge {a, b} (and removes it), or
    /// stores `h` for it.
    fn take_or_put(&mut self, a: u32, b: u32, h: u32) -> Option<u32> {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        let key = (u64::from(lo) << 32) | u64::from(hi);
        let mut s = (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 32) as usize & self.mask;
        loop {
            let k = self.keys[s];
            if k == Self::EMPTY {
                self.keys[s] = key;
                self.values[s] = h;
                return None;
            }
            if k == key {
                // Tombstone that still probes on: a distinct never-used key.
                self.keys[s] = Self::EMPTY - 1;
                return Some(self.values[s]);
            }
            s = (s + 1) & self.mask;
        }
    }
}

/// The first four points of `order` that span a tet: the first point, the
/// next distinct one, the next not collinear, the next not coplanar.
/// `None` when all points are coplanar (or fewer than 4 distinct).
pub fn initial_tet(points: &[[f64; 3]], order: &[u32]) -> Option<[u32; 4]> {
    let p = |i: u32| points[i as usize];
    let a = *order.first()?;
    let b = *order.iter().find(|&&i| p(i) != p(a))?;
    let c = *order
        .iter()
        .find(|&&i| projection(p(a), p(b), p(i)).is_some())?;
    let d = *order
        .iter()
        .find(|&&i| orient(p(a), p(b), p(c), p(i)) != 0.0)?;
    Some([a, b, c, d])
}
