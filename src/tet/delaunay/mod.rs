//! Delaunay tetrahedralization by incremental Bowyer–Watson insertion in
//! BRIO/Hilbert order, with exact predicates and a symbolic perturbation for
//! degenerate (cospherical, coplanar) input: a regular grid of points gets a
//! valid tetrahedralization with no flat tet. The result is a [`TetMesh`]
//! whose boundary is the convex hull.

mod order;
mod predicates;
mod triangulation;

pub use predicates::{in_sphere, sphere_conflict};

use std::sync::atomic::Ordering::Relaxed;

use rayon::prelude::*;

use triangulation::{initial_tet, reset_store, Inserted, Store, Worker, INF};

use super::mesh::{TetMesh, BOUNDARY};
use crate::{Error, ErrorKind, Result};

/// Largest accepted coordinate magnitude: beyond it the in-sphere
/// determinant (degree 5) could overflow doubles.
pub const MAX_COORDINATE: f64 = 1e60;

/// A Delaunay tetrahedralization: the mesh (all input points, duplicates
/// unused) and the duplicates found.
#[derive(Debug)]
pub struct Delaunay {
    pub mesh: TetMesh,
    /// (duplicate, kept): input point `duplicate` equals point `kept`, which
    /// is the one the tets use.
    pub duplicates: Vec<[u32; 2]>,
}

/// Tetrahedralizes `points` (finite, |x| ≤ [`MAX_COORDINATE`]). Errors:
/// `InvalidArgument` for non-finite or too large coordinates or more than
/// 2³² − 3 points, `Degenerate` when fewer than 4 distinct points or all
/// points coplanar leave no tetrahedralization.
pub fn delaunay(points: Vec<[f64; 3]>) -> Result<Delaunay> {
    if points.len() > (u32::MAX - 2) as usize {
        return Err(Error::invalid(format!(
            "{} points: at most {} are supported",
            points.len(),
            u32::MAX - 2
        )));
    }
    if let Some(i) = points
        .iter()
        .position(|p| !p.iter().all(|c| c.is_finite() && c.abs() <= MAX_COORDINATE))
    {
        return Err(Error::invalid(format!(
            "point {i} {:?} has a coordinate that is not finite or exceeds {MAX_COORDINATE:e} in magnitude",
            points[i]
        )));
    }
    let (order, rounds) = crate::parallel::install(|| order::brio(&points))?;
    // Vertices are stored in insertion order: the points of neighbouring
    // tets were inserted close in time, so they are close in memory.
    let sorted: Vec<[f64; 3]> = order.iter().map(|&i| points[i as usize]).collect();
    let local: Vec<u32> = (0..sorted.len() as u32).collect();
    let Some(start) = initial_tet(&sorted, &local) else {
        let what = if points.len() < 4 {
            format!("{} points", points.len())
        } else {
            "all points are coplanar (or collinear, or equal)".to_owned()
        };
        return Err(Error::new(
            ErrorKind::Degenerate,
            format!("no tetrahedralization exists: {what}"),
        ));
    };
    let threads = crate::parallel::num_threads();
    let (mut store, mut duplicates) =
        crate::parallel::install(|| insert_all(&sorted, start, &rounds, threads))?;
    drop(sorted);
    store.drop_meta();
    for d in &mut duplicates {
        *d = d.map(|i| order[i as usize]);
    }
    let (mut tets, opposite) = crate::parallel::install(|| canonical_cells(&store, &order))?;
    drop(store);
    merge_to_lowest(&mut duplicates, &mut tets);
    Ok(Delaunay {
        mesh: TetMesh::from_linked(points, tets, opposite),
        duplicates,
    })
}

/// Rounds smaller than this are inserted on one thread: with few points
/// in flight the workers would keep meeting each other.
const PARALLEL_ROUND: usize = 1 << 13;

/// Inserts every point (indices into `points`, in BRIO order) and returns
/// the cell store and the (duplicate, kept) pairs found, in local indices.
fn insert_all(
    points: &[[f64; 3]],
    start: [u32; 4],
    rounds: &[usize],
    threads: usize,
) -> (Store, Vec<[u32; 2]>) {
    let n = points.len();
    // Uniform points end with about 6.8 cells each; the slots are zero pages,
    // so capacity that is never used costs address space, not memory, and
    // the store rarely has to grow (a copy of everything).
    let mut store = Store::with_capacity(8 * n + 4096);
    let mut duplicates = Vec::new();
    let mut free = Vec::new();
    let mut last;
    {
        let mut w = Worker::<false>::new(&store, points, 1, 1, 0);
        w.start(start);
        last = w.last;
        free.append(&mut w.into_free());
    }
    let is_start = |i: u32| start.contains(&i);
    let mut begin = 0;
    for &end in rounds {
        let round: Vec<u32> = (begin as u32..end as u32)
            .filter(|&i| !is_start(i))
            .collect();
        begin = end;
        let pending = if threads > 1 && round.len() >= PARALLEL_ROUND {
            parallel_round(
                &mut store,
                points,
                &round,
                threads,
                &mut free,
                &mut last,
                &mut duplicates,
            )
        } else {
            round
        };
        sequential(
            &mut store,
            points,
            &pending,
            &mut free,
            &mut last,
            &mut duplicates,
        );
    }
    (store, duplicates)
}

/// Inserts `todo` on this thread, growing the store when it fills up.
fn sequential(
    store: &mut Store,
    points: &[[f64; 3]],
    todo: &[u32],
    free: &mut Vec<u32>,
    last: &mut u32,
    duplicates: &mut Vec<[u32; 2]>,
) {
    let mut k = 0;
    while k < todo.len() {
        let mut w = Worker::<false>::new(store, points, 1, 1, *last);
        w.adopt_free(std::mem::take(free));
        while k < todo.len() && !w.stamps_exhausted() {
            match w.insert(todo[k]) {
                Inserted::Yes => k += 1,
                Inserted::Duplicate(v) => {
                    duplicates.push([todo[k], v]);
                    k += 1;
                }
                Inserted::Full => break,
                Inserted::Retry => unreachable!("no locks on one thread"),
                Inserted::Stuck => {
                    panic!("Delaunay insertion: a walk did not terminate (internal error)")
                }
            }
        }
        *last = w.last;
        *free = w.into_free();
        if k < todo.len() {
            // Full: grow, go on.
            store.reserve((7 * (todo.len() - k) + 1024).max(store.len() / 4));
        }
        // The next worker counts its stamps from zero again.
        reset_store(store);
    }
}

/// What a worker of a parallel round leaves behind.
struct WorkerResult {
    /// A cell near its last insertion.
    last: u32,
    /// Its unused slots.
    free: Vec<u32>,
    /// Points it could not insert (another worker's locks, a full store).
    later: Vec<u32>,
    duplicates: Vec<[u32; 2]>,
}

/// Inserts a round on `threads` workers, each taking a contiguous stretch of
/// the Hilbert-sorted round (so they work far apart); returns the points
/// that met another worker's locks (or a full store), to insert afterwards.
fn parallel_round(
    store: &mut Store,
    points: &[[f64; 3]],
    round: &[u32],
    threads: usize,
    free: &mut Vec<u32>,
    last: &mut u32,
    duplicates: &mut Vec<[u32; 2]>,
) -> Vec<u32> {
    // Room for 7 new cells per point of the round (about 6.8 are needed).
    store.reserve(7 * round.len() + 1024);
    reset_store(store);
    let chunk = round.len().div_ceil(threads);
    // Each worker starts where a walk from the last insertion meets its
    // first point (found on this thread, before the workers start).
    let starts: Vec<u32> = {
        let mut w = Worker::<false>::new(store, points, 1, 1, *last);
        round.chunks(chunk).map(|c| w.walk_to(c[0])).collect()
    };
    let mut shares: Vec<Vec<u32>> = (0..threads).map(|_| Vec::new()).collect();
    for (k, c) in std::mem::take(free).into_iter().enumerate() {
        shares[k % threads].push(c);
    }
    let store_ref: &Store = store;
    let results: Vec<WorkerResult> = round
        .par_chunks(chunk)
        .zip(shares.into_par_iter())
        .zip(starts.into_par_iter())
        .enumerate()
        .map(|(k, ((todo, share), start))| {
            let mut w = Worker::<true>::new(store_ref, points, k as u32 + 1, threads as u32, start);
            w.adopt_free(share);
            let mut later = Vec::new();
            let mut dups = Vec::new();
            for (j, &i) in todo.iter().enumerate() {
                if w.stamps_exhausted() {
                    later.extend_from_slice(&todo[j..]);
                    break;
                }
                match w.insert(i) {
                    Inserted::Yes => {}
                    Inserted::Duplicate(v) => dups.push([i, v]),
                    Inserted::Retry | Inserted::Full | Inserted::Stuck => later.push(i),
                }
            }
            WorkerResult {
                last: w.last,
                free: w.into_free(),
                later,
                duplicates: dups,
            }
        })
        .collect();
    let mut pending = Vec::new();
    for r in results {
        free.extend(r.free);
        pending.extend(r.later);
        duplicates.extend(r.duplicates);
        *last = r.last;
    }
    reset_store(store);
    pending
}

/// Makes the lowest index of each group of equal points the one the tets
/// use, and lists every other as (duplicate, kept), sorted.
fn merge_to_lowest(duplicates: &mut Vec<[u32; 2]>, tets: &mut [[u32; 4]]) {
    use std::collections::HashMap;
    let mut lowest: HashMap<u32, u32> = HashMap::new();
    for &[d, k] in duplicates.iter() {
        let m = lowest.entry(k).or_insert(k);
        *m = (*m).min(d);
    }
    let relabel: HashMap<u32, u32> = lowest
        .iter()
        .filter(|(k, m)| k != m)
        .map(|(&k, &m)| (k, m))
        .collect();
    if !relabel.is_empty() {
        for v in tets.iter_mut().flatten() {
            if let Some(&m) = relabel.get(v) {
                *v = m;
            }
        }
    }
    let mut out: Vec<[u32; 2]> = Vec::with_capacity(duplicates.len());
    for &[d, k] in duplicates.iter() {
        let m = lowest[&k];
        out.push(if d == m { [k, m] } else { [d, m] });
    }
    out.sort_unstable();
    *duplicates = out;
}

/// Even permutations bringing local slot `k` to position 0.
const LEAD: [[usize; 4]; 4] = [[0, 1, 2, 3], [1, 0, 3, 2], [2, 3, 0, 1], [3, 2, 1, 0]];

/// The canonical form of a live finite cell: the slot permutation (new
/// position → old slot) of the even permutation that puts its lowest vertex
/// first and the lowest of the others second; `None` for dead or infinite
/// cells.
#[inline]
fn canonical_perm(cell: &triangulation::Cell) -> Option<[usize; 4]> {
    let v = cell.v;
    if cell.is_dead() || v.contains(&INF) {
        return None;
    }
    let lo = (0..4).min_by_key(|&k| v[k]).expect("4 slots");
    let mut perm = LEAD[lo];
    // A rotation of slots 1..3 (even) puts the lowest of them second.
    let r = (1..4).min_by_key(|&k| v[perm[k]]).expect("3 slots");
    let tail = [perm[1], perm[2], perm[3]];
    for k in 0..3 {
        perm[1 + k] = tail[(r - 1 + k) % 3];
    }
    Some(perm)
}

/// Drops the cell numbers from (tet, cell) pairs in place, so the output
/// never coexists with a copy of itself (it is the peak of memory use).
fn into_tets(keyed: Vec<([u32; 4], u32)>) -> Vec<[u32; 4]> {
    let len = keyed.len();
    if len == 0 {
        return Vec::new();
    }
    let mut keyed = std::mem::ManuallyDrop::new(keyed);
    let (pairs, cap) = (keyed.as_mut_ptr(), keyed.capacity());
    let tets = pairs as *mut [u32; 4];
    // SAFETY: entry i moves from byte 20·i to byte 16·i; going forward, no
    // write reaches an entry not yet read. The allocation is then shrunk to
    // exactly `len` tets (same alignment, 4) and owned by the new vector.
    unsafe {
        for i in 0..len {
            let (t, _) = pairs.add(i).read();
            tets.add(i).write(t);
        }
        let old = std::alloc::Layout::array::<([u32; 4], u32)>(cap).expect("layout of the pairs");
        let new = std::alloc::Layout::array::<[u32; 4]>(len).expect("layout of the tets");
        let p = std::alloc::realloc(pairs as *mut u8, old, new.size()) as *mut [u32; 4];
        if p.is_null() {
            std::alloc::handle_alloc_error(new);
        }
        Vec::from_raw_parts(p, len, len)
    }
}

/// The finite cells in a canonical form that depends only on the set of
/// tets (so on the points), not on the insertion's schedule: each tet turned
/// by an even permutation (orientation kept) so its lowest local vertex
/// comes first and the lowest of the others second, tets ordered by their
/// local vertices (spatially coherent: local indices follow the insertion
/// order), then mapped to input indices; links to infinite cells become
/// boundary markers. A counting sort on the first vertex, then a sort of
/// each vertex's few tets.
fn canonical_cells(store: &Store, order: &[u32]) -> (Vec<[u32; 4]>, Vec<u32>) {
    use crate::tet::link::as_atomic;
    let cells = store.len();
    let n = order.len();
    // Passes in storage order read the store sequentially; only the
    // scatter into buckets and the link lookups are random.
    let key = |c: usize| {
        let cell = store.get(c);
        canonical_perm(&cell).map(|p| p.map(|k| cell.v[k]))
    };
    let mut start = vec![0u32; n + 1];
    {
        let count = as_atomic(&mut start[1..]);
        (0..cells).into_par_iter().with_min_len(4096).for_each(|c| {
            if let Some(k) = key(c) {
                count[k[0] as usize].fetch_add(1, Relaxed);
            }
        });
    }
    for v in 1..start.len() {
        start[v] += start[v - 1];
    }
    let total = start[n] as usize;
    // (canonical vertices, old cell), bucketed by first vertex.
    let mut keyed: Vec<([u32; 4], u32)> = Vec::with_capacity(total);
    {
        let mut cursor = start[..n].to_vec();
        let cursor = as_atomic(&mut cursor);
        let base = keyed.as_mut_ptr() as usize;
        (0..cells).into_par_iter().with_min_len(4096).for_each(|c| {
            if let Some(k) = key(c) {
                let at = cursor[k[0] as usize].fetch_add(1, Relaxed) as usize;
                // SAFETY: every `at` is distinct (one cursor increment each)
                // and below `total`, the length of `keyed`.
                unsafe { (base as *mut ([u32; 4], u32)).add(at).write((k, c as u32)) };
            }
        });
        // SAFETY: the cursors started at the bucket starts and every bucket
        // received exactly its count, so all `total` entries are written.
        unsafe { keyed.set_len(total) };
    }
    // Sort each vertex's bucket (a few tets) by the canonical vertices.
    let chunk = 1024;
    let mut rest = keyed.as_mut_slice();
    let mut pieces = Vec::with_capacity(n.div_ceil(chunk));
    for b in (0..n).step_by(chunk) {
        let e = (b + chunk).min(n);
        let (piece, tail) = rest.split_at_mut((start[e] - start[b]) as usize);
        pieces.push((b, piece));
        rest = tail;
    }
    pieces.par_iter_mut().for_each(|(b, piece)| {
        let mut at = 0;
        for v in *b..(*b + chunk).min(n) {
            let len = (start[v + 1] - start[v]) as usize;
            piece[at..at + len].sort_unstable();
            at += len;
        }
    });
    drop(start);
    let mut new_id = vec![u32::MAX; cells];
    {
        let ids = as_atomic(&mut new_id);
        keyed
            .par_iter()
            .enumerate()
            .with_min_len(4096)
            .for_each(|(t, (_, c))| ids[*c as usize].store(t as u32, Relaxed));
    }
    keyed
        .par_iter_mut()
        .with_min_len(4096)
        .for_each(|(k, _)| *k = k.map(|v| order[v as usize]));
    let tets = into_tets(keyed);
    // New slot of each old slot (2 bits each) of every finite cell.
    let new_slot: Vec<u8> = (0..cells)
        .into_par_iter()
        .with_min_len(4096)
        .map(|c| match canonical_perm(&store.get(c)) {
            Some(perm) => perm
                .iter()
                .enumerate()
                .fold(0u8, |bits, (k, &o)| bits | (k as u8) << (2 * o)),
            None => 0,
        })
        .collect();
    // Links: for old half-face (c, o), the neighbour's cell d and face f
    // give the new half-face 4·new_id[d] + (f's new slot in d).
    let mut opposite: Vec<u32> = Vec::with_capacity(4 * total);
    {
        let base = opposite.as_mut_ptr() as usize;
        (0..cells).into_par_iter().with_min_len(4096).for_each(|c| {
            let t = new_id[c];
            if t == u32::MAX {
                return;
            }
            let cell = store.get(c);
            let perm = canonical_perm(&cell).expect("a finite cell");
            for (k, &o) in perm.iter().enumerate() {
                let g = cell.n[o] as usize;
                let d = g / 4;
                let link = match new_id[d] {
                    u32::MAX => BOUNDARY,
                    u => 4 * u + u32::from(new_slot[d] >> (2 * (g % 4)) & 3),
                };
                // SAFETY: (t, k) runs over 0..total × 0..4 once each.
                unsafe { (base as *mut u32).add(4 * t as usize + k).write(link) };
            }
        });
        // SAFETY: every entry was written exactly once above.
        unsafe { opposite.set_len(4 * total) };
    }
    (tets, opposite)
}
