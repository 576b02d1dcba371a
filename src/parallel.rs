//! Tessera's thread pool. The host chooses its size (`tsr_set_num_threads`);
//! Tessera never uses rayon's global pool, so it cannot over-subscribe a host
//! that runs its own.

use std::sync::{Arc, RwLock};

use rayon::{ThreadPool, ThreadPoolBuilder};

use crate::{Error, Result};

static POOL: RwLock<Option<(usize, Arc<ThreadPool>)>> = RwLock::new(None);

fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

fn build(threads: usize) -> Result<Arc<ThreadPool>> {
    ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("tessera-{i}"))
        .build()
        .map(Arc::new)
        .map_err(|e| Error::new(crate::ErrorKind::Internal, format!("thread pool: {e}")))
}

/// Sets the number of worker threads; 0 restores the default (one per core).
/// Work already running finishes on the old pool.
pub fn set_num_threads(threads: usize) -> Result<()> {
    let n = if threads == 0 {
        default_threads()
    } else {
        threads
    };
    if n > 4096 {
        return Err(Error::invalid(format!(
            "thread count {threads} exceeds the limit of 4096"
        )));
    }
    let pool = build(n)?;
    *POOL.write().unwrap_or_else(|e| e.into_inner()) = Some((n, pool));
    Ok(())
}

/// The number of worker threads parallel operations use.
pub fn num_threads() -> usize {
    match &*POOL.read().unwrap_or_else(|e| e.into_inner()) {
        Some((n, _)) => *n,
        None => default_threads(),
    }
}

fn pool() -> Result<Arc<ThreadPool>> {
    if let Some((_, p)) = &*POOL.read().unwrap_or_else(|e| e.into_inner()) {
        return Ok(p.clone());
    }
    let mut slot = POOL.write().unwrap_or_else(|e| e.into_inner());
    if slot.is_none() {
        let n = default_threads();
        *slot = Some((n, build(n)?));
    }
    Ok(slot
        .as_ref()
        .map(|(_, p)| p.clone())
        .expect("pool was just set"))
}

/// Runs `f` inside Tessera's pool, so rayon iterators in it use that pool.
/// A large allocation that fails inside (see [`crate::memory`]) comes back
/// as an `OutOfMemory` error; any other panic continues to unwind.
pub fn install<R: Send>(f: impl FnOnce() -> R + Send) -> Result<R> {
    let pool = pool()?;
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| pool.install(f))).or_else(|payload| {
        match crate::memory::alloc_failure(payload) {
            Ok(e) => Err(e),
            Err(other) => std::panic::resume_unwind(other),
        }
    })
}
