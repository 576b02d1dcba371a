//! The C ABI. Every entry point runs through [`guard`], which catches panics,
//! maps [`Error`] kinds to `tsr_status` and records the message for
//! `tsr_last_error_message()`. Arguments are validated before anything is
//! written, so a failing call leaves every out-argument untouched.
//!
//! Entry points that take pointers are `unsafe`: their one safety contract,
//! stated once in the header's preamble, is that every non-NULL pointer points
//! to the number of elements the function's documentation gives.
#![allow(clippy::missing_safety_doc)]

mod args;
mod attributes;
pub mod bilateral;
pub mod contour;
pub mod curvilinear;
pub mod enums;
pub mod filter;
pub mod grid;
mod handle;
pub mod hexmesh;
pub mod io;
pub mod isosurface;
pub mod recon;
pub mod render;
pub mod subdiv;
pub mod subdiv_curve;
pub mod subdiv_features;
pub mod subdiv_limit;
pub mod surface;
pub mod tet;
pub mod tiling;

use std::cell::RefCell;
use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

pub(crate) use args::*;

use tessera::{Error, ErrorKind, Result};

/// Status returned by every fallible function. `TSR_OK` is 0; values are never
/// reused. On failure `tsr_last_error_message()` describes what went wrong.
#[allow(non_camel_case_types)]
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum tsr_status {
    /// Success.
    TSR_OK = 0,
    /// A required pointer argument was NULL.
    TSR_ERROR_NULL_ARGUMENT = 1,
    /// An argument was out of range, inconsistent, misaligned or not finite.
    TSR_ERROR_INVALID_ARGUMENT = 2,
    /// Memory could not be allocated (or the request would overflow memory).
    TSR_ERROR_OUT_OF_MEMORY = 3,
    /// The operating system reported an I/O error (e.g. a file does not exist).
    TSR_ERROR_IO = 4,
    /// A file was malformed; the message names the line or field.
    TSR_ERROR_PARSE = 5,
    /// The input is geometrically degenerate for the operation.
    TSR_ERROR_DEGENERATE = 6,
    /// No suitable GPU device is available.
    TSR_ERROR_NO_DEVICE = 7,
    /// An internal error (a bug in Tessera); the message has details.
    TSR_ERROR_INTERNAL = 8,
    /// The progress callback returned 0: the operation stopped, nothing was written.
    TSR_ERROR_CANCELLED = 9,
}

use tsr_status::*;

impl From<ErrorKind> for tsr_status {
    fn from(kind: ErrorKind) -> Self {
        match kind {
            ErrorKind::NullArgument => TSR_ERROR_NULL_ARGUMENT,
            ErrorKind::InvalidArgument => TSR_ERROR_INVALID_ARGUMENT,
            ErrorKind::OutOfMemory => TSR_ERROR_OUT_OF_MEMORY,
            ErrorKind::Io => TSR_ERROR_IO,
            ErrorKind::Parse => TSR_ERROR_PARSE,
            ErrorKind::Degenerate => TSR_ERROR_DEGENERATE,
            ErrorKind::NoDevice => TSR_ERROR_NO_DEVICE,
            ErrorKind::Internal => TSR_ERROR_INTERNAL,
            ErrorKind::Cancelled => TSR_ERROR_CANCELLED,
        }
    }
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_last_error(message: &str) {
    let c = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = c);
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("unknown panic")
}

/// Runs the body of an entry point: catches panics, records errors.
pub(crate) fn guard(f: impl FnOnce() -> Result<()>) -> tsr_status {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => TSR_OK,
        Ok(Err(e)) => {
            set_last_error(&e.message);
            e.kind.into()
        }
        Err(payload) => match tessera::memory::alloc_failure(payload) {
            Ok(e) => {
                set_last_error(&e.message);
                TSR_ERROR_OUT_OF_MEMORY
            }
            Err(payload) => {
                set_last_error(&format!(
                    "internal error (please report): {}",
                    panic_message(payload.as_ref())
                ));
                TSR_ERROR_INTERNAL
            }
        },
    }
}

/// Like [`guard`] for entry points that cannot fail but must not unwind;
/// returns `fallback` on a panic.
pub(crate) fn guard_value<T>(fallback: T, f: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(fallback)
}

/// The human-readable message of the most recent failed call on the calling
/// thread ("" if none has failed). Successful calls leave it unchanged. The
/// pointer stays valid until the next failing call on this thread or until
/// the thread exits; never NULL.
#[no_mangle]
pub extern "C" fn tsr_last_error_message() -> *const c_char {
    guard_value(c"".as_ptr(), || LAST_ERROR.with(|e| e.borrow().as_ptr()))
}

/// A static name for a status value, e.g. "TSR_ERROR_PARSE"; unknown values
/// give "unknown status". Never NULL.
#[no_mangle]
pub extern "C" fn tsr_status_string(status: u32) -> *const c_char {
    let s: &'static std::ffi::CStr = match status {
        0 => c"TSR_OK",
        1 => c"TSR_ERROR_NULL_ARGUMENT",
        2 => c"TSR_ERROR_INVALID_ARGUMENT",
        3 => c"TSR_ERROR_OUT_OF_MEMORY",
        4 => c"TSR_ERROR_IO",
        5 => c"TSR_ERROR_PARSE",
        6 => c"TSR_ERROR_DEGENERATE",
        7 => c"TSR_ERROR_NO_DEVICE",
        8 => c"TSR_ERROR_INTERNAL",
        9 => c"TSR_ERROR_CANCELLED",
        _ => c"unknown status",
    };
    s.as_ptr()
}

/// Version of the C ABI; it changes only on incompatible changes. Compare it
/// with `TSR_ABI_VERSION` from the header you compiled against.
#[no_mangle]
pub extern "C" fn tsr_abi_version() -> u32 {
    TSR_ABI_VERSION
}

/// The ABI version this header describes; it grows only on incompatible changes.
pub const TSR_ABI_VERSION: u32 = 1;

/// The library version as a static NUL-terminated string, e.g. "0.1.0".
#[no_mangle]
pub extern "C" fn tsr_version_string() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// Sets the number of worker threads Tessera's parallel functions use, for
/// the whole process; 0 means one per core (the default). Calls already
/// running finish on the previous pool. Not meant to be called concurrently
/// with itself.
///
/// Errors: `TSR_ERROR_INVALID_ARGUMENT` above 4096 threads.
#[no_mangle]
pub extern "C" fn tsr_set_num_threads(threads: u32) -> tsr_status {
    guard(|| tessera::parallel::set_num_threads(threads as usize))
}

/// The number of worker threads Tessera's parallel functions use.
#[no_mangle]
pub extern "C" fn tsr_get_num_threads() -> u32 {
    guard_value(1, || tessera::parallel::num_threads() as u32)
}

/// Progress callback for long operations: receives `user` and the finished
/// fraction in [0, 1] (about 100 calls, one at a time, possibly from a worker
/// thread); returns nonzero to continue, 0 to cancel (the operation then
/// returns `TSR_ERROR_CANCELLED` and writes no output).
#[allow(non_camel_case_types)]
pub type tsr_progress_fn =
    Option<unsafe extern "C" fn(user: *mut std::ffi::c_void, fraction: f64) -> i32>;

/// Wraps a C progress callback as a Rust one (`None` when `f` is NULL).
pub(crate) struct CProgress {
    f: unsafe extern "C" fn(*mut std::ffi::c_void, f64) -> i32,
    user: *mut std::ffi::c_void,
}

// SAFETY: the caller of an entry point taking a callback promises that it may
// be called from any thread (documented on every such function); calls are
// serialised by `Progress`.
unsafe impl Sync for CProgress {}

impl CProgress {
    pub(crate) fn new(f: tsr_progress_fn, user: *mut std::ffi::c_void) -> Option<Self> {
        f.map(|f| CProgress { f, user })
    }
    /// Runs `f` with `c` as a Rust progress callback (or none).
    pub(crate) fn lend<R>(
        c: Option<&CProgress>,
        f: impl FnOnce(Option<tessera::progress::Callback<'_>>) -> R,
    ) -> R {
        let cb = c.map(|c| move |fraction: f64| c.call(fraction));
        f(cb.as_ref().map(|cb| cb as tessera::progress::Callback<'_>))
    }

    pub(crate) fn call(&self, fraction: f64) -> bool {
        // SAFETY: a valid C function pointer supplied by the caller.
        unsafe { (self.f)(self.user, fraction) != 0 }
    }
}

/// Runs `f` with the C callback as a Rust progress callback (or none).
pub(crate) fn with_progress<R>(
    progress: tsr_progress_fn,
    user: *mut std::ffi::c_void,
    f: impl FnOnce(Option<tessera::progress::Callback<'_>>) -> R,
) -> R {
    CProgress::lend(CProgress::new(progress, user).as_ref(), f)
}

/// The `NullArgument` error for the argument `name`.
pub(crate) fn null_error(name: &str) -> Error {
    Error::new(
        ErrorKind::NullArgument,
        format!("argument `{name}` is NULL"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    fn last_message() -> String {
        // SAFETY: tsr_last_error_message never returns NULL.
        unsafe { CStr::from_ptr(tsr_last_error_message()) }
            .to_string_lossy()
            .into_owned()
    }

    #[test]
    fn panics_become_internal_errors() {
        let status = guard(|| panic!("boom {}", 42));
        assert_eq!(status, TSR_ERROR_INTERNAL);
        assert!(last_message().contains("boom 42"), "{}", last_message());
    }

    #[test]
    fn errors_map_to_status_and_message() {
        let status = guard(|| Err(Error::parse("line 3: bad field")));
        assert_eq!(status, TSR_ERROR_PARSE);
        assert_eq!(last_message(), "line 3: bad field");
        // Success leaves the last failure's message in place.
        assert_eq!(guard(|| Ok(())), TSR_OK);
        assert_eq!(last_message(), "line 3: bad field");
        let status = guard(|| Err(Error::invalid("nul \0 inside")));
        assert_eq!(status, TSR_ERROR_INVALID_ARGUMENT);
        assert_eq!(last_message(), "nul   inside");
    }

    #[test]
    fn messages_are_per_thread() {
        guard(|| Err(Error::io("main thread")));
        std::thread::spawn(|| {
            assert_eq!(last_message(), "");
            guard(|| Err(Error::io("other thread")));
        })
        .join()
        .unwrap();
        assert_eq!(last_message(), "main thread");
    }

    #[test]
    fn status_names_and_versions() {
        // SAFETY: static strings.
        let name = |s| {
            unsafe { CStr::from_ptr(tsr_status_string(s)) }
                .to_str()
                .unwrap()
        };
        assert_eq!(name(TSR_ERROR_PARSE as u32), "TSR_ERROR_PARSE");
        assert_eq!(name(999), "unknown status");
        assert_eq!(tsr_abi_version(), TSR_ABI_VERSION);
        let v = unsafe { CStr::from_ptr(tsr_version_string()) };
        assert_eq!(v.to_str().unwrap(), tessera::VERSION);
    }

    #[test]
    fn options_struct_size_is_checked() {
        #[derive(Clone, Copy)]
        #[repr(C)]
        struct Opts {
            struct_size: u32,
            a: u32,
            b: u32,
        }
        let defaults = Opts {
            struct_size: 12,
            a: 1,
            b: 2,
        };
        let old = Opts {
            struct_size: 8,
            a: 5,
            b: 99,
        };
        let got = arg_options(&old, defaults, 8, "o").unwrap();
        assert_eq!(
            (got.a, got.b),
            (5, 2),
            "fields past struct_size keep defaults"
        );
        let bad = Opts {
            struct_size: 4,
            a: 0,
            b: 0,
        };
        assert!(arg_options(&bad, defaults, 8, "o").is_err());
        let too_big = Opts {
            struct_size: 64,
            a: 0,
            b: 0,
        };
        assert!(arg_options(&too_big, defaults, 8, "o").is_err());
        assert_eq!(
            arg_options(std::ptr::null(), defaults, 8, "o").unwrap().a,
            1
        );
    }
}
