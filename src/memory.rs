//! Allocation: the one module for buffers whose size comes from input.
//! [`try_vec`], [`try_copy`] and [`buffer`] return `OutOfMemory` when a
//! reservation fails; [`reserved`], [`filled`], [`collected`], [`flat`],
//! [`zeroed`] and [`reserve_or_unwind`] are for buffers made inside parallel
//! work, where a failure unwinds (see below); [`advise_huge_pages`] asks for
//! 2 MiB pages for large, freshly allocated arrays; [`budget`] and [`check`]
//! estimate before work starts.
//!
//! Memory budgets: operations whose output grows with a level count or an
//! input size estimate their peak bytes up front and refuse, with an
//! `OutOfMemory` error, work that cannot fit, instead of letting an
//! allocation fail deep inside (which aborts the host process).
//!
//! The budget is the smaller of the machine's physical memory and the
//! address space left under the process's `RLIMIT_AS` (`ulimit -v`), the
//! latter less 64 MiB per worker thread and one more (glibc reserves that
//! much address space for each thread's malloc arena when the thread first
//! allocates), and the whole less an eighth for allocator overhead, thread
//! stacks and fragmentation.
//!
//! The large arrays a refinement fills are reserved with
//! [`reserve_or_unwind`]: should one fail although the budget admitted the
//! work (the estimate is an upper bound, but other threads of the host
//! allocate too), it unwinds with an [`AllocFailure`] that
//! [`crate::parallel::install`] and the C ABI's guard turn into an
//! `OutOfMemory` error, instead of the abort an infallible allocation
//! ends in.

use rayon::prelude::*;

use crate::{Error, Result};

/// Bytes an operation may still allocate (see the module documentation);
/// `u128::MAX` where neither limit is known.
pub fn budget() -> u128 {
    let arenas = (crate::parallel::num_threads() as u128 + 1) * ARENA_RESERVE;
    let avail = physical_memory().min(address_space_left().saturating_sub(arenas));
    if avail == u128::MAX {
        avail
    } else {
        avail - avail / 8
    }
}

/// Errors with `OutOfMemory` when `bytes` exceeds [`budget`]; `what`
/// describes the operation for the message ("9 levels of Loop subdivision
/// of 1,000 triangles").
pub fn check(bytes: u128, what: impl FnOnce() -> String) -> Result<()> {
    let limit = budget();
    if bytes > limit {
        return Err(Error::out_of_memory(format!(
            "{} needs about {} MiB, more than the {} MiB this process can still allocate \
             (physical memory, address-space limit, per-thread malloc arenas)",
            what(),
            bytes >> 20,
            limit >> 20
        )));
    }
    Ok(())
}

/// Address space glibc reserves for one thread's malloc arena.
const ARENA_RESERVE: u128 = 64 << 20;

/// The payload of the unwind [`reserve_or_unwind`] starts: the message of
/// the `OutOfMemory` error it becomes.
pub struct AllocFailure(pub String);

/// An empty vector with room for `len` items. When the allocation fails it
/// unwinds with an [`AllocFailure`] (without running the panic hook, so
/// nothing is printed); see the module documentation.
pub(crate) fn reserve_or_unwind<T>(len: usize) -> Vec<T> {
    let mut v = Vec::new();
    if v.try_reserve_exact(len).is_err() {
        let size = std::mem::size_of::<T>();
        std::panic::resume_unwind(Box::new(AllocFailure(format!(
            "cannot allocate {len} items of {size} bytes ({} MiB)",
            (len as u128 * size as u128) >> 20
        ))));
    }
    v
}

/// The `OutOfMemory` error an unwind from [`reserve_or_unwind`] carries,
/// or the payload back for any other unwind.
pub fn alloc_failure(
    payload: Box<dyn std::any::Any + Send>,
) -> std::result::Result<Error, Box<dyn std::any::Any + Send>> {
    payload
        .downcast::<AllocFailure>()
        .map(|f| Error::out_of_memory(f.0))
}

/// Physical memory in bytes (unbounded where unknown).
fn physical_memory() -> u128 {
    #[cfg(unix)]
    {
        // SAFETY: sysconf has no preconditions.
        let (pages, size) = unsafe {
            (
                libc::sysconf(libc::_SC_PHYS_PAGES),
                libc::sysconf(libc::_SC_PAGESIZE),
            )
        };
        if pages > 0 && size > 0 {
            return pages as u128 * size as u128;
        }
    }
    u128::MAX
}

/// Address space left under `RLIMIT_AS`: the soft limit less the process's
/// current virtual size (unbounded where there is no limit).
fn address_space_left() -> u128 {
    #[cfg(target_os = "linux")]
    {
        let mut lim = libc::rlimit {
            rlim_cur: 0,
            rlim_max: 0,
        };
        // SAFETY: `lim` is a valid out-pointer for getrlimit.
        if unsafe { libc::getrlimit(libc::RLIMIT_AS, &mut lim) } != 0
            || lim.rlim_cur == libc::RLIM_INFINITY
        {
            return u128::MAX;
        }
        let used = std::fs::read_to_string("/proc/self/statm")
            .ok()
            .and_then(|s| s.split_whitespace().next()?.parse::<u128>().ok())
            .map_or(0, |pages| {
                // SAFETY: sysconf has no preconditions.
                pages * unsafe { libc::sysconf(libc::_SC_PAGESIZE) }.max(1) as u128
            });
        (lim.rlim_cur as u128).saturating_sub(used)
    }
    #[cfg(not(target_os = "linux"))]
    u128::MAX
}

// ---- Buffers sized from input: every one fallible ----

/// Allocates a zero-filled vector, reporting failure instead of aborting.
pub fn try_vec<T: Clone + Default>(len: usize, what: &str) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| {
        Error::out_of_memory(format!(
            "cannot allocate {what}: {len} elements of {} bytes",
            std::mem::size_of::<T>()
        ))
    })?;
    v.resize(len, T::default());
    Ok(v)
}

/// A copy of `data` (`what` names it in the error), reporting an
/// allocation failure instead of aborting.
pub fn try_copy<T: Copy>(data: &[T], what: &str) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(data.len())
        .map_err(|_| Error::out_of_memory(format!("cannot allocate {} {what}", data.len())))?;
    v.extend_from_slice(data);
    Ok(v)
}

/// An empty vector with room for `count` items, advised to be huge pages
/// ([`advise_huge_pages`]) before it is first written: large outputs then
/// fault in 2 MiB at a time. `OutOfMemory` names `what` when the
/// reservation fails.
pub fn buffer<T>(count: usize, what: &str) -> Result<Vec<T>> {
    let mut v: Vec<T> = Vec::new();
    v.try_reserve_exact(count)
        .map_err(|_| Error::out_of_memory(format!("cannot allocate {count} {what}")))?;
    #[cfg(target_os = "linux")]
    advise_huge_pages(v.as_mut_ptr() as usize, count * std::mem::size_of::<T>());
    Ok(v)
}

/// Advises the kernel to back the 2 MiB-aligned part of `[addr, addr +
/// len)`, which the caller owns, with transparent huge pages from its next
/// page faults on.
#[cfg(target_os = "linux")]
pub fn advise_huge_pages(addr: usize, len: usize) {
    const HUGE: usize = 1 << 21;
    let start = addr.next_multiple_of(HUGE);
    let end = (addr + len) & !(HUGE - 1);
    if end > start {
        // SAFETY: the range lies inside an allocation we own; madvise only
        // changes paging behaviour and its failure is harmless.
        unsafe { libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE) };
    }
}

// ---- Buffers inside parallel work: a failure unwinds to `parallel::install` ----

/// `n` copies of `x` in memory advised (on Linux) to be transparent huge
/// pages: a refined level's arrays are large and freshly allocated, and
/// faulting them in 4 KiB at a time costs about as much as filling them.
/// The advice comes before any write. The arrays here are reserved with
/// [`reserve_or_unwind`].
pub fn filled<T: Clone>(n: usize, x: T) -> Vec<T> {
    let mut v = reserved(n);
    v.resize(n, x);
    v
}

/// An empty vector with room for `n` items, advised as for [`filled`].
pub fn reserved<T>(n: usize) -> Vec<T> {
    let v = reserve_or_unwind(n);
    #[cfg(target_os = "linux")]
    advise_huge_pages(v.as_ptr() as usize, n * std::mem::size_of::<T>());
    v
}

/// `head` followed by the items of `tail`, in memory advised to be huge
/// pages as for [`filled`].
pub fn collected<T: Copy + Send>(
    head: &[T],
    tail: impl IndexedParallelIterator<Item = T>,
) -> Vec<T> {
    let mut v = reserved(head.len() + tail.len());
    v.extend_from_slice(head);
    v.par_extend(tail);
    v
}

/// One value of type `[T; N]` per index below `n`, made in parallel and
/// laid out flat, written straight into fresh memory (advised as for
/// [`filled`]) with no zero-fill first.
pub fn flat<T: Copy + Send, const N: usize>(
    n: usize,
    f: impl Fn(usize) -> [T; N] + Sync + Send,
) -> Vec<T> {
    collected(&[], (0..n).into_par_iter().with_min_len(256).map(f)).into_flattened()
}

/// A vector of `n` zero bytes viewed as `T`s, from the allocator's zeroed
/// pages (untouched pages cost nothing until used). A failed or oversized
/// allocation unwinds as [`reserve_or_unwind`] does.
///
/// # Safety
/// `T` must be valid when all its bytes are zero.
pub unsafe fn zeroed<T>(n: usize) -> Vec<T> {
    if n == 0 || std::mem::size_of::<T>() == 0 {
        return Vec::new();
    }
    let unwind = || -> ! {
        std::panic::resume_unwind(Box::new(AllocFailure(format!(
            "cannot allocate {n} zeroed items of {} bytes",
            std::mem::size_of::<T>()
        ))))
    };
    let Ok(layout) = std::alloc::Layout::array::<T>(n) else {
        unwind()
    };
    // SAFETY: the layout is nonzero; the caller promises that an all-zero T
    // is valid; capacity and length match the layout the Vec frees with.
    unsafe {
        let p = std::alloc::alloc_zeroed(layout) as *mut T;
        if p.is_null() {
            unwind();
        }
        Vec::from_raw_parts(p, n, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_beyond_the_budget() {
        let b = budget();
        assert!(b > 1 << 20, "budget {b}");
        assert!(check(1 << 20, || "a small step".into()).is_ok());
        let e = check(u128::MAX, || "a huge step".into()).unwrap_err();
        assert_eq!(e.kind, crate::ErrorKind::OutOfMemory);
        assert!(e.message.starts_with("a huge step needs about"), "{e}");
    }

    #[test]
    fn a_failed_reservation_becomes_an_error() {
        let r = crate::parallel::install(|| reserve_or_unwind::<u64>(usize::MAX / 4).len());
        let e = r.unwrap_err();
        assert_eq!(e.kind, crate::ErrorKind::OutOfMemory);
        assert!(e.message.contains("cannot allocate"), "{e}");
    }
}
