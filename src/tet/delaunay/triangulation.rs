//! The incremental Delaunay triangulation: compact cell storage with the
//! infinite vertex closing the convex hull, visibility-walk location and
//! Bowyer–Watson cavity insertion with the perturbed predicates.
//!
//! The same code inserts on one thread and on several: a [`Worker`] locks
//! every cell it reads or writes (an atomic owner per cell; with `PAR`
//! false the locks compile away). A worker that meets a cell locked by
//! another releases everything and reports [`Inserted::Retry`]; nothing has
//! been modified at that point, so the point can simply be inserted later.

use std::cell::UnsafeCell;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

use super::predicates::{circle_conflict, projection, sphere_conflict};
use crate::tet::predicates::orient;
use crate::tet::FACE_VERTICES;

/// The vertex "at infinity": every hull face has an infinite cell beyond it.
pub(crate) const INF: u32 = u32::MAX;
/// A cell index meaning "none".
const NONE: u32 = u32::MAX;

/// A cell: vertices (positive orientation, INF allowed in any slot) and, per
/// face f, the neighbour's half-face 4·c' + f'. Aligned to half a cache line.
/// A deleted (or never used, all-zero) cell has `v[0] == v[1]`.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(32))]
pub struct Cell {
    pub v: [u32; 4],
    pub n: [u32; 4],
}

impl Cell {
    pub fn is_dead(&self) -> bool {
        self.v[0] == self.v[1]
    }
}

/// Owner (high 32 bits: 0 = unlocked, else a worker's id) and visit stamp
/// (low 32 bits) of a cell.
type Meta = AtomicU64;

/// Preallocated cell storage; `used` slots have been handed out.
pub struct Store {
    cells: Vec<UnsafeCell<Cell>>,
    meta: Vec<Meta>,
    used: AtomicUsize,
}

// SAFETY: a cell is read or written only by the worker holding its lock
// (owner in `meta`, acquired with Acquire and released with Release
// ordering), or by the single worker of a sequential phase.
unsafe impl Sync for Store {}

impl Store {
    pub fn with_capacity(capacity: usize) -> Self {
        // SAFETY: Cell, AtomicU64 and UnsafeCell<Cell> are valid all-zero.
        Store {
            cells: unsafe { crate::memory::zeroed(capacity) },
            meta: unsafe { crate::memory::zeroed(capacity) },
            used: AtomicUsize::new(0),
        }
    }

    /// Makes room for at least `extra` more cells (needs exclusive access).
    pub fn reserve(&mut self, extra: usize) {
        let want = self.used.load(Ordering::Relaxed) + extra;
        if want > self.cells.len() {
            let grow = want.max(self.cells.len() + self.cells.len() / 2);
            self.cells.resize_with(grow, || {
                UnsafeCell::new(Cell {
                    v: [0; 4],
                    n: [0; 4],
                })
            });
            self.meta.resize_with(grow, || AtomicU64::new(0));
        }
    }

    /// Frees the locks and stamps once insertion is over (they are an
    /// eighth of the store; the output is built after).
    pub fn drop_meta(&mut self) {
        self.meta = Vec::new();
    }

    /// Number of slots handed out (some may be dead).
    pub fn len(&self) -> usize {
        self.used.load(Ordering::Relaxed).min(self.cells.len())
    }

    /// The cell in slot c (no other thread may be writing it).
    pub fn get(&self, c: usize) -> Cell {
        // SAFETY: see `Store`; callers hold exclusive access between phases.
        unsafe { *self.cells[c].get() }
    }

    /// The cell in slot c, to modify between phases.
    pub fn get_mut(&mut self, c: usize) -> &mut Cell {
        self.cells[c].get_mut()
    }
}

/// Clears all stamps and locks (between phases).
pub fn reset_store(store: &mut Store) {
    // Slots past `len` were never touched (and keep their zero pages).
    let used = store.len();
    for m in &mut store.meta[..used] {
        *m.get_mut() = 0;
    }
}

/// What inserting a point did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inserted {
    Yes,
    /// The point equals this vertex (already in the triangulation).
    Duplicate(u32),
    /// Another worker holds a cell this insertion needs; nothing changed.
    Retry,
    /// The store has no room for the new cells; nothing changed.
    Full,
    /// The walk did not arrive (a broken triangulation: a bug).
    Stuck,
}

/// Inserts points into a shared [`Store`]; one per thread. `PAR` selects
/// locking.
pub struct Worker<'s, const PAR: bool> {
    store: &'s Store,
    points: &'s [[f64; 3]],
    /// This worker's owner id (≥ 1) and the number of workers.
    me: u32,
    workers: u32,
    /// Slots this worker deleted: dead, still owned, reused first.
    free: Vec<u32>,
    /// Fresh slots reserved for this worker.
    fresh: Vec<u32>,
    /// Cells locked by the insertion in progress.
    held: Vec<u32>,
    /// A cell near the last insertion: where the next walk starts.
    pub last: u32,
    attempts: u32,
    rng: u64,
    stack: Vec<u32>,
    cavity: Vec<u32>,
    boundary: Vec<([u32; 3], u32)>,
    new: Vec<u32>,
    edges: EdgeTable,
}

impl<'s, const PAR: bool> Worker<'s, PAR> {
    pub fn new(store: &'s Store, points: &'s [[f64; 3]], me: u32, workers: u32, last: u32) -> Self {
        Worker {
            store,
            points,
            me,
            workers,
            free: Vec::new(),
            fresh: Vec::new(),
            held: Vec::new(),
            last,
            attempts: 0,
            rng: 0x9E37_79B9_7F4A_7C15 ^ u64::from(me),
            stack: Vec::new(),
            cavity: Vec::new(),
            boundary: Vec::new(),
            new: Vec::new(),
            edges: EdgeTable::default(),
        }
    }

    #[inline]
    fn pt(&self, i: u32) -> [f64; 3] {
        self.points[i as usize]
    }

    /// Locks cell c for this insertion; false when another worker has it.
    #[inline]
    fn lock(&mut self, c: u32) -> bool {
        if !PAR {
            return true;
        }
        let meta = &self.store.meta[c as usize];
        let cur = meta.load(Ordering::Relaxed);
        match (cur >> 32) as u32 {
            0 => {
                let mine = (u64::from(self.me) << 32) | (cur & 0xFFFF_FFFF);
                if meta
                    .compare_exchange(cur, mine, Ordering::Acquire, Ordering::Relaxed)
                    .is_ok()
                {
                    self.held.push(c);
                    true
                } else {
                    false
                }
            }
            o => o == self.me,
        }
    }

    /// Unlocks cell c (keeping its stamp).
    #[inline]
    fn unlock(&self, c: u32) {
        let meta = &self.store.meta[c as usize];
        meta.store(
            meta.load(Ordering::Relaxed) & 0xFFFF_FFFF,
            Ordering::Release,
        );
    }

    /// Gives back the lock on c taken by this insertion (walk steps).
    fn drop_lock(&mut self, c: u32) {
        if PAR {
            if let Some(pos) = self.held.iter().position(|&h| h == c) {
                self.held.swap_remove(pos);
                self.unlock(c);
            }
        }
    }

    /// Releases the cells locked by this insertion, except dead ones
    /// (those stay with their worker's free list).
    fn release(&mut self) {
        if PAR {
            for k in 0..self.held.len() {
                let c = self.held[k];
                if !self.cell(c).is_dead() {
                    self.unlock(c);
                }
            }
        }
        self.held.clear();
    }

    #[inline]
    fn stamp(&self, c: u32) -> u32 {
        self.store.meta[c as usize].load(Ordering::Relaxed) as u32
    }

    #[inline]
    fn set_stamp(&self, c: u32, stamp: u32) {
        let owner = if PAR { u64::from(self.me) << 32 } else { 0 };
        self.store.meta[c as usize].store(owner | u64::from(stamp), Ordering::Relaxed);
    }

    /// Starts loading the cells (and their stamps) around cavity cell c,
    /// which are tested when c is popped: the search is bound by memory
    /// latency, not arithmetic.
    #[inline]
    fn prefetch_neighbours(&self, c: u32) {
        #[cfg(target_arch = "x86_64")]
        for g in self.cell(c).n {
            let d = g as usize / 4;
            // SAFETY: prefetching has no effect on memory; both pointers are
            // in bounds (d is a valid cell index).
            unsafe {
                use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
                _mm_prefetch::<_MM_HINT_T0>(self.store.cells.as_ptr().add(d) as *const i8);
                _mm_prefetch::<_MM_HINT_T0>(self.store.meta.as_ptr().add(d) as *const i8);
            }
        }
    }

    #[inline]
    fn cell(&self, c: u32) -> Cell {
        // SAFETY: the cell is locked by this worker (or the phase is sequential).
        unsafe { *self.store.cells[c as usize].get() }
    }

    #[inline]
    #[allow(clippy::mut_from_ref)]
    fn cell_mut(&self, c: u32) -> &mut Cell {
        // SAFETY: locked by this worker; no reference outlives the statement.
        unsafe { &mut *self.store.cells[c as usize].get() }
    }

    /// Makes sure `count` cells can be allocated (free or reserved fresh
    /// slots); false when the store is full.
    fn reserve(&mut self, count: usize) -> bool {
        let have = self.free.len() + self.fresh.len();
        if count <= have {
            return true;
        }
        // Reserve a batch, so workers rarely touch the shared counter.
        let need = (count - have).max(64);
        let start = self.store.used.fetch_add(need, Ordering::Relaxed);
        if start + need > self.store.cells.len() {
            // The slots past the end stay unused (dead) and are skipped.
            return false;
        }
        self.fresh
            .extend((start..start + need).rev().map(|c| c as u32));
        true
    }

    /// A new cell (locked by this worker) from a slot `reserve` provided.
    fn alloc(&mut self, cell: Cell) -> u32 {
        let c = match self.free.pop() {
            Some(c) => c,
            None => {
                let c = self.fresh.pop().expect("reserved before allocating");
                if PAR {
                    self.store.meta[c as usize].store(u64::from(self.me) << 32, Ordering::Relaxed);
                }
                c
            }
        };
        if PAR {
            self.held.push(c);
        }
        *self.cell_mut(c) = cell;
        c
    }

    fn is_infinite(cell: &Cell) -> bool {
        cell.v.contains(&INF)
    }

    /// Creates the first positive tet (a, b, c, d) and its 4 infinite
    /// neighbours in an empty store.
    pub fn start(&mut self, mut t: [u32; 4]) {
        assert!(self.reserve(5), "the store holds at least 5 cells");
        let p = |i: u32| self.points[i as usize];
        if orient(p(t[0]), p(t[1]), p(t[2]), p(t[3])) < 0.0 {
            t.swap(2, 3);
        }
        let first = self.alloc(Cell { v: t, n: [0; 4] });
        // Infinite cells beyond each face (x, y, z) (outward order): [x, y, z, INF].
        self.new.clear();
        for (f, face) in FACE_VERTICES.iter().enumerate() {
            let [x, y, z] = face.map(|l| t[l]);
            let c = self.alloc(Cell {
                v: [x, y, z, INF],
                n: [0, 0, 0, 4 * first + f as u32],
            });
            self.cell_mut(first).n[f] = 4 * c + 3;
            self.new.push(c);
        }
        self.link_star();
        self.release();
        self.last = first;
    }

    /// Links faces 0, 1, 2 of the new cells (apex at local vertex 3): face
    /// k holds the apex and an edge of the cavity's boundary, directed as in
    /// [`star_edges`]. The boundary is a closed oriented surface, so each of
    /// its edges appears once in each direction: the neighbour across the
    /// face with edge a→b is the face with edge b→a. All edges go into the
    /// table first, then every lookup succeeds (no unpredictable branch).
    fn link_star(&mut self) {
        self.edges.reset(self.new.len() * 3);
        for &c in &self.new {
            for (f, (a, b)) in star_edges(self.cell(c).v).into_iter().enumerate() {
                self.edges.put(a, b, 4 * c + f as u32);
            }
        }
        for &c in &self.new {
            let cell = self.cell_mut(c);
            for (f, (a, b)) in star_edges(cell.v).into_iter().enumerate() {
                cell.n[f] = self.edges.get(b, a);
            }
        }
    }

    /// Whether point p conflicts with cell v (p strictly inside its perturbed
    /// circumsphere; for an infinite cell, beyond its hull face or inside the
    /// face's circumcircle when coplanar).
    fn conflict(&self, v: [u32; 4], p: [f64; 3]) -> bool {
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

    /// Walks from `last` towards p: a cell in conflict with p (the finite
    /// cell containing it, or the infinite cell beyond the hull face it
    /// crossed), the vertex p duplicates, or `Retry`. The final cell stays
    /// locked; cells passed are released.
    fn locate(&mut self, p: [f64; 3]) -> Result<u32, Inserted> {
        let Some(mut c) = self.start_cell() else {
            return Err(Inserted::Retry);
        };
        let mut cell = self.cell(c);
        let mut came = NONE;
        // A walk in a valid triangulation ends (with probability 1, being
        // randomised); the cap only turns a bug into an error, not a hang.
        let cap = self.store.len() + 1024;
        'walk: for _ in 0..cap {
            self.rng ^= self.rng << 13;
            self.rng ^= self.rng >> 7;
            self.rng ^= self.rng << 17;
            let first = (self.rng >> 40) as usize;
            let q = cell.v.map(|i| self.pt(i));
            for k in 0..4 {
                let f = (first + k) & 3;
                if 4 * c + f as u32 == came {
                    continue;
                }
                let [a, b, d] = FACE_VERTICES[f];
                if orient(q[a], q[b], q[d], p) > 0.0 {
                    let g = cell.n[f];
                    let next = g / 4;
                    if !self.lock(next) {
                        return Err(Inserted::Retry);
                    }
                    // Keep only the cell the walk is in.
                    self.drop_lock(c);
                    let n = self.cell(next);
                    if Self::is_infinite(&n) {
                        return Ok(next);
                    }
                    came = g;
                    c = next;
                    cell = n;
                    continue 'walk;
                }
            }
            if let Some(l) = q.iter().position(|&x| x == p) {
                return Err(Inserted::Duplicate(cell.v[l]));
            }
            return Ok(c);
        }
        Err(Inserted::Stuck)
    }

    /// Locks a live finite cell to start a walk from: `last`, or failing
    /// that (deleted or locked by another worker since) one of the next
    /// slots, which are this worker's recent allocations.
    fn start_cell(&mut self) -> Option<u32> {
        let n = self.store.len() as u32;
        let from = if self.last == NONE { 0 } else { self.last };
        for k in 0..256.min(n) {
            let c = (from + k) % n;
            if !self.lock(c) {
                continue;
            }
            let cell = self.cell(c);
            if !cell.is_dead() && !Self::is_infinite(&cell) {
                self.last = c;
                return Some(c);
            }
            self.drop_lock(c);
        }
        None
    }

    /// A live finite cell near point `i` (where a worker starts).
    pub fn walk_to(&mut self, i: u32) -> u32 {
        let found = match self.locate(self.pt(i)) {
            Ok(c) => {
                let cell = self.cell(c);
                match cell.v.iter().position(|&x| x == INF) {
                    // Across the hull face from the infinite cell.
                    Some(k) => cell.n[k] / 4,
                    None => c,
                }
            }
            Err(_) => self.last,
        };
        self.release();
        found
    }

    /// Inserts point `i`.
    pub fn insert(&mut self, i: u32) -> Inserted {
        let result = self.try_insert(i);
        self.release();
        result
    }

    fn try_insert(&mut self, i: u32) -> Inserted {
        let p = self.pt(i);
        let seed = match self.locate(p) {
            Ok(c) => c,
            Err(e) => return e,
        };
        // Stamps unique across workers: `hit` for conflict cells, `miss` for
        // cells tested clear.
        self.attempts += 1;
        let hit = 2 * (self.attempts * self.workers + self.me);
        let miss = hit + 1;
        self.stack.clear();
        self.cavity.clear();
        self.boundary.clear();
        self.stack.push(seed);
        self.set_stamp(seed, hit);
        self.prefetch_neighbours(seed);
        while let Some(c) = self.stack.pop() {
            self.cavity.push(c);
            let cell = self.cell(c);
            for (f, face) in FACE_VERTICES.iter().enumerate() {
                let g = cell.n[f];
                let d = g / 4;
                if !self.lock(d) {
                    return Inserted::Retry;
                }
                let mark = self.stamp(d);
                if mark == hit {
                    continue;
                }
                if mark != miss && self.conflict(self.cell(d).v, p) {
                    self.set_stamp(d, hit);
                    self.stack.push(d);
                    self.prefetch_neighbours(d);
                } else {
                    self.set_stamp(d, miss);
                    self.boundary.push((face.map(|l| cell.v[l]), g));
                }
            }
        }
        if self.boundary.len() > self.cavity.len()
            && !self.reserve(self.boundary.len() - self.cavity.len())
        {
            return Inserted::Full;
        }
        // Every cell to change is locked: delete the cavity, fan its
        // boundary to p.
        for k in 0..self.cavity.len() {
            let c = self.cavity[k];
            let cell = self.cell_mut(c);
            cell.v[1] = cell.v[0];
            self.free.push(c);
        }
        self.new.clear();
        for k in 0..self.boundary.len() {
            let ([x, y, z], g) = self.boundary[k];
            let c = self.alloc(Cell {
                v: [y, x, z, i],
                n: [0, 0, 0, g],
            });
            self.cell_mut(g / 4).n[g as usize % 4] = 4 * c + 3;
            self.new.push(c);
        }
        self.link_star();
        if let Some(&c) = self
            .new
            .iter()
            .find(|&&c| !Self::is_infinite(&self.cell(c)))
        {
            self.last = c;
        }
        Inserted::Yes
    }

    /// Whether the visit stamps are close to wrapping.
    pub fn stamps_exhausted(&self) -> bool {
        self.attempts >= (u32::MAX / 2) / self.workers - 2
    }

    /// This worker's unused slots (free and reserved), for the next phase.
    pub fn into_free(mut self) -> Vec<u32> {
        // Fresh slots are all-zero, hence dead, until written.
        self.free.append(&mut self.fresh);
        self.free
    }

    /// Takes over free slots (dead, owned by a finished worker) as its own.
    pub fn adopt_free(&mut self, free: Vec<u32>) {
        if PAR {
            for &c in &free {
                self.store.meta[c as usize].store(u64::from(self.me) << 32, Ordering::Relaxed);
            }
        }
        self.free.extend(free);
    }
}

/// The edges of faces 0, 1, 2 of a new cell [v0, v1, v2, apex], directed
/// so that the edges of the cavity boundary face (v1, v0, v2) the cell was
/// built on run the same way round (for every new cell alike).
#[inline]
fn star_edges(v: [u32; 4]) -> [(u32, u32); 3] {
    [(v[2], v[1]), (v[0], v[2]), (v[1], v[0])]
}

/// A small open-addressing table from a directed edge to a half-face,
/// cleared per insertion.
#[derive(Default)]
struct EdgeTable {
    keys: Vec<u64>,
    values: Vec<u32>,
    mask: usize,
}

impl EdgeTable {
    /// An empty slot (no edge runs from the infinite vertex to itself).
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

    #[inline]
    fn slot(&self, key: u64) -> usize {
        (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 32) as usize & self.mask
    }

    /// Stores half-face h for edge a→b (not yet stored).
    #[inline]
    fn put(&mut self, a: u32, b: u32, h: u32) {
        let key = (u64::from(a) << 32) | u64::from(b);
        let mut s = self.slot(key);
        while self.keys[s] != Self::EMPTY {
            s = (s + 1) & self.mask;
        }
        self.keys[s] = key;
        self.values[s] = h;
    }

    /// The half-face stored for edge a→b, which must be present.
    #[inline]
    fn get(&self, a: u32, b: u32) -> u32 {
        let key = (u64::from(a) << 32) | u64::from(b);
        let mut s = self.slot(key);
        loop {
            match self.keys[s] {
                k if k == key => return self.values[s],
                Self::EMPTY => {
                    panic!("Delaunay insertion: an open cavity boundary (internal error)")
                }
                _ => s = (s + 1) & self.mask,
            }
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
