//! Delaunay tetrahedralization by incremental Bowyer–Watson insertion in
//! BRIO/Hilbert order, with exact predicates and a symbolic perturbation for
//! degenerate (cospherical, coplanar) input: a regular grid of points gets a
//! valid tetrahedralization with no flat tet. The result is a [`TetMesh`]
//! whose boundary is the convex hull.

mod order;
mod predicates;
mod triangulation;

pub use predicates::{in_sphere, sphere_conflict};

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
    let (store, mut duplicates) =
        crate::parallel::install(|| insert_all(&sorted, start, &rounds, threads))?;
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
const PARALLEL_ROUND: usize = 1 << 15;

/// Inserts every point (indices into `points`, in BRIO order) and returns
/// the cell store and the (duplicate, kept) pairs found, in local indices.
fn insert_all(
    points: &[[f64; 3]],
    start: [u32; 4],
    rounds: &[usize],
    threads: usize,
) -> (Store, Vec<[u32; 2]>) {
    let n = points.len();
    let mut store = Store::with_capacity(7 * n + 1024);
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
            }
        }
        *last = w.last;
        *free = w.into_free();
        // Full or stamps used up: grow, forget the stamps, go on.
        let spare = 2 * (todo.len() - k) + 1024;
        store.reserve(spare.max(store.len() / 4));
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
    // About 6.8 cells per point in the end: 7 per point to come suffices.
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
                    Inserted::Retry | Inserted::Full => later.push(i),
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

/// Sorts canonical tets by their vertices: a counting sort on the first
/// (lowest) vertex, then a sort of each vertex's few tets by the others.
fn sort_by_first_vertex(tets: &mut Vec<([u32; 4], u32, [u8; 4])>, n_points: usize) {
    let mut start = vec![0usize; n_points + 1];
    for t in tets.iter() {
        start[t.0[0] as usize + 1] += 1;
    }
    for i in 1..start.len() {
        start[i] += start[i - 1];
    }
    let mut cursor = start.clone();
    let mut sorted = vec![([0u32; 4], 0u32, [0u8; 4]); tets.len()];
    for t in tets.iter() {
        let c = &mut cursor[t.0[0] as usize];
        sorted[*c] = *t;
        *c += 1;
    }
    let mut rest = sorted.as_mut_slice();
    let mut buckets = Vec::with_capacity(n_points);
    for v in 0..n_points {
        let (bucket, tail) = rest.split_at_mut(start[v + 1] - start[v]);
        buckets.push(bucket);
        rest = tail;
    }
    buckets
        .par_iter_mut()
        .with_min_len(4096)
        .for_each(|b| b.sort_unstable_by_key(|t| t.0));
    *tets = sorted;
}

/// The finite cells in a canonical form that depends only on the set of
/// tets (so on the points), not on the insertion's schedule: each tet turned
/// by an even permutation (orientation kept) so its lowest local vertex
/// comes first and the lowest of the others second, tets ordered by their
/// local vertices (spatially coherent: local indices follow the insertion
/// order), then mapped to input indices; links to infinite cells become
/// boundary markers.
fn canonical_cells(store: &Store, order: &[u32]) -> (Vec<[u32; 4]>, Vec<u32>) {
    // Even permutations bringing local slot `first` to position 0.
    const LEAD: [[usize; 4]; 4] = [[0, 1, 2, 3], [1, 0, 3, 2], [2, 3, 0, 1], [3, 2, 1, 0]];
    let cells = store.len();
    // (canonical local vertices, old cell, slot permutation new→old).
    let mut finite: Vec<([u32; 4], u32, [u8; 4])> = (0..cells)
        .into_par_iter()
        .with_min_len(4096)
        .filter_map(|c| {
            let cell = store.get(c);
            let v = cell.v;
            if cell.is_dead() || v.contains(&INF) {
                return None;
            }
            let lo = (0..4).min_by_key(|&k| v[k]).expect("4 slots");
            let mut perm = LEAD[lo];
            // Rotate slots 1..3 (an even permutation) to put the lowest second.
            let r = (1..4).min_by_key(|&k| v[perm[k]]).expect("3 slots");
            let tail = [perm[1], perm[2], perm[3]];
            for k in 0..3 {
                perm[1 + k] = tail[(r - 1 + k) % 3];
            }
            Some((perm.map(|k| v[k]), c as u32, perm.map(|k| k as u8)))
        })
        .collect();
    sort_by_first_vertex(&mut finite, order.len());
    let mut id = vec![u32::MAX; cells];
    // new slot of old slot k, per old cell
    let mut slot_of = vec![[0u8; 4]; cells];
    for (t, (_, c, perm)) in finite.iter().enumerate() {
        id[*c as usize] = t as u32;
        for (new, &old) in perm.iter().enumerate() {
            slot_of[*c as usize][old as usize] = new as u8;
        }
    }
    let opposite: Vec<u32> = finite
        .par_iter()
        .with_min_len(4096)
        .flat_map_iter(|(_, c, perm)| {
            let n = store.get(*c as usize).n;
            let id = &id;
            let slot_of = &slot_of;
            perm.map(move |old| {
                let g = n[old as usize];
                let (d, f) = (g as usize / 4, g as usize % 4);
                match id[d] {
                    u32::MAX => BOUNDARY,
                    t => 4 * t + u32::from(slot_of[d][f]),
                }
            })
        })
        .collect();
    let tets = finite
        .into_par_iter()
        .with_min_len(4096)
        .map(|(v, _, _)| v.map(|i| order[i as usize]))
        .collect();
    (tets, opposite)
}
