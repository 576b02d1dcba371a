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

use triangulation::{initial_tet, reset_store, Cell, Inserted, Store, Worker, INF};

use super::mesh::{TetMesh, BOUNDARY};
use crate::progress::{Callback, Progress};
use crate::{Error, ErrorKind, Result};

pub use super::mesh::MAX_COORDINATE;

/// A Delaunay tetrahedralization: the mesh (all input points, duplicates
/// unused) and the duplicates found.
#[derive(Debug)]
pub struct Delaunay {
    pub mesh: TetMesh,
    /// (duplicate, kept): input point `duplicate` equals point `kept`, which
    /// is the one the tets use.
    pub duplicates: Vec<[u32; 2]>,
}

/// Tetrahedralizes `points` (finite, |x| ≤ [`MAX_COORDINATE`], no lower
/// limit: subnormal coordinates are fine). The predicates see the points
/// rescaled by one power of two when their largest coordinate is outside
/// [2^−100, 2^100] (the in-sphere determinant is of degree 5), so the result
/// is the same at any scale: scaling the input by a power of two leaves the
/// tets unchanged. (Scaling down rounds coordinates below 2^−1022 of the
/// scale, i.e. more than 300 decimal orders below the largest.) Errors:
/// `InvalidArgument` for non-finite or too large coordinates or more than
/// 2³² − 3 points, `Degenerate` when fewer than 4 distinct points or all
/// points coplanar leave no tetrahedralization.
///
/// The set of tets depends on the points only (not on the thread count);
/// the tets are in storage order, reproducible with one thread.
pub fn delaunay(points: Vec<[f64; 3]>) -> Result<Delaunay> {
    delaunay_with_progress(points, None)
}

/// [`delaunay`], reporting the fraction of points inserted to `progress`
/// (see [`crate::progress`]; the last report, 1, follows the compaction of
/// the result); when it asks to cancel, the insertion stops and the call
/// fails with `Cancelled`.
pub fn delaunay_with_progress(
    points: Vec<[f64; 3]>,
    progress: Option<Callback<'_>>,
) -> Result<Delaunay> {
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
    let scaled = predicate_coordinates(&points);
    let scaled: &[[f64; 3]] = scaled.as_deref().unwrap_or(&points);
    let (order, rounds) = crate::parallel::install(|| order::brio(scaled))?;
    // Vertices are stored in insertion order: the points of neighbouring
    // tets were inserted close in time, so they are close in memory.
    let sorted: Vec<[f64; 3]> = order.iter().map(|&i| scaled[i as usize]).collect();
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
    // One unit per point, and a last one for the compaction.
    let total = sorted.len() as u64 + 1;
    let progress = Progress::new(total, progress);
    let (mut store, mut duplicates) =
        crate::parallel::install(|| insert_all(&sorted, start, &rounds, threads, &progress))??;
    drop(sorted);
    store.drop_meta();
    for d in &mut duplicates {
        *d = d.map(|i| order[i as usize]);
    }
    let (mut tets, opposite) = crate::parallel::install(|| compact_cells(&mut store, &order))?;
    drop(store);
    merge_to_lowest(&mut duplicates, &mut tets);
    progress.advance(total)?;
    Ok(Delaunay {
        mesh: TetMesh::from_linked(points, tets, opposite),
        duplicates,
    })
}

/// The points as the predicates see them: rescaled by the power of two that
/// brings the largest coordinate into [1, 2) when it lies outside
/// [2^−100, 2^100] (where products of degree 5 stay normal doubles), else
/// `None` (the points themselves).
fn predicate_coordinates(points: &[[f64; 3]]) -> Option<Vec<[f64; 3]>> {
    let largest = points.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    let e = crate::pow2::exponent(largest);
    if largest == 0.0 || (-100..100).contains(&e) {
        return None;
    }
    let k = crate::pow2::normalising(largest);
    Some(points.iter().map(|&p| crate::pow2::ldexp3(p, k)).collect())
}

/// Rounds smaller than this are inserted on one thread: with few points
/// in flight the workers would keep meeting each other.
const PARALLEL_ROUND: usize = 1 << 13;

/// Points inserted between two progress reports of one worker.
const PROGRESS_POINTS: usize = 1024;

/// Inserts every point (indices into `points`, in BRIO order) and returns
/// the cell store and the (duplicate, kept) pairs found, in local indices.
/// Each inserted point (or duplicate) is a unit of `progress`; fails with
/// `Cancelled` when it asks to stop.
fn insert_all(
    points: &[[f64; 3]],
    start: [u32; 4],
    rounds: &[usize],
    threads: usize,
    progress: &Progress<'_>,
) -> Result<(Store, Vec<[u32; 2]>)> {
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
    progress.advance(4)?;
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
                progress,
            )?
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
            progress,
        )?;
    }
    Ok((store, duplicates))
}

/// Inserts `todo` on this thread, growing the store when it fills up.
fn sequential(
    store: &mut Store,
    points: &[[f64; 3]],
    todo: &[u32],
    free: &mut Vec<u32>,
    last: &mut u32,
    duplicates: &mut Vec<[u32; 2]>,
    progress: &Progress<'_>,
) -> Result<()> {
    let (mut k, mut reported) = (0, 0);
    while k < todo.len() {
        let mut w = Worker::<false>::new(store, points, 1, 1, *last);
        w.adopt_free(std::mem::take(free));
        while k < todo.len() && !w.stamps_exhausted() {
            if k - reported >= PROGRESS_POINTS {
                progress.advance((k - reported) as u64)?;
                reported = k;
            }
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
    progress.advance((todo.len() - reported) as u64)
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
/// The points inserted are units of `progress`; fails with `Cancelled` when
/// it asks to stop (the workers stop at their next report).
#[allow(clippy::too_many_arguments)]
fn parallel_round(
    store: &mut Store,
    points: &[[f64; 3]],
    round: &[u32],
    threads: usize,
    free: &mut Vec<u32>,
    last: &mut u32,
    duplicates: &mut Vec<[u32; 2]>,
    progress: &Progress<'_>,
) -> Result<Vec<u32>> {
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
            let mut done = 0u64;
            for (j, &i) in todo.iter().enumerate() {
                if w.stamps_exhausted() {
                    later.extend_from_slice(&todo[j..]);
                    break;
                }
                if j % PROGRESS_POINTS == 0 && j > 0 {
                    if progress.advance(done).is_err() {
                        break;
                    }
                    done = 0;
                }
                match w.insert(i) {
                    Inserted::Yes => done += 1,
                    Inserted::Duplicate(v) => {
                        dups.push([i, v]);
                        done += 1;
                    }
                    Inserted::Retry | Inserted::Full | Inserted::Stuck => later.push(i),
                }
            }
            // A cancelled worker's count no longer matters.
            let _ = progress.advance(done);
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
    progress.check()?;
    Ok(pending)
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

/// The finite cells as tets (input indices) and their links, in storage
/// order after compaction: the few live cells stored past the first
/// `live` slots move into the dead or infinite slots below, so almost
/// every cell keeps its index and both outputs are written in one
/// streaming pass (storage order follows the insertion, so it is spatially
/// coherent). Links to infinite cells become [`BOUNDARY`].
fn compact_cells(store: &mut Store, order: &[u32]) -> (Vec<[u32; 4]>, Vec<u32>) {
    let len = store.len();
    let finite = |cell: &Cell| !cell.is_dead() && !cell.v.contains(&INF);
    // Slots that are not finite cells (in increasing order), infinite cells.
    let (mut empty, mut infinite) = (Vec::new(), Vec::new());
    for c in 0..len {
        let cell = store.get(c);
        if !finite(&cell) {
            empty.push(c as u32);
            if !cell.is_dead() {
                infinite.push(c as u32);
            }
        }
    }
    let live = len - empty.len();
    // Each infinite cell links its hull face to the finite cell beyond it.
    for &i in &infinite {
        let cell = store.get(i as usize);
        let k = cell
            .v
            .iter()
            .position(|&x| x == INF)
            .expect("an infinite cell");
        let g = cell.n[k];
        store.get_mut(g as usize / 4).n[g as usize % 4] = BOUNDARY;
    }
    // Holes below `live` take the finite cells above it; their neighbours'
    // links follow (a neighbour moved later carries its updated links).
    let holes = empty.iter().take_while(|&&c| (c as usize) < live);
    let mut above = empty
        .iter()
        .skip_while(|&&c| (c as usize) < live)
        .peekable();
    let mut movers = (live..len).filter(move |&c| {
        while above.next_if(|&&e| (e as usize) < c).is_some() {}
        above.peek().is_none_or(|&&e| e as usize != c)
    });
    for &h in holes {
        let m = movers
            .next()
            .expect("as many finite cells above as holes below");
        let cell = store.get(m);
        *store.get_mut(h as usize) = cell;
        for (f, &g) in cell.n.iter().enumerate() {
            if g != BOUNDARY {
                store.get_mut(g as usize / 4).n[g as usize % 4] = 4 * h + f as u32;
            }
        }
    }
    let store: &Store = store;
    let tets: Vec<[u32; 4]> = (0..live)
        .into_par_iter()
        .with_min_len(4096)
        .map(|c| store.get(c).v.map(|v| order[v as usize]))
        .collect();
    let opposite: Vec<[u32; 4]> = (0..live)
        .into_par_iter()
        .with_min_len(4096)
        .map(|c| store.get(c).n)
        .collect();
    (tets, opposite.into_flattened())
}
