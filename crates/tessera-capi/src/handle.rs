//! The one pattern of every opaque handle (in the way rustls-ffi's
//! `Castable` ties each C type to how it is owned): a Rust value boxed and
//! handed to C as `*mut` its `tsr_` type, borrowed back with a NULL check
//! that names the argument, and released by its `tsr_<type>_free`, whose
//! body is [`Handle::free`] (NULL ignored, nothing unwinds into C). A handle
//! type opts in with `impl Handle for tsr_x {}`.

use tessera::Result;

use crate::{arg_mut, arg_ref, guard};

pub(crate) trait Handle: Sized {
    /// Moves `self` to the heap and hands it out; C owns it until its
    /// `_free`.
    fn into_raw(self) -> *mut Self {
        Box::into_raw(Box::new(self))
    }

    /// The handle `p`, or `NullArgument` naming `name`.
    fn borrow<'a>(p: *const Self, name: &str) -> Result<&'a Self> {
        arg_ref(p, name)
    }

    /// The handle `p` for changing, or `NullArgument` naming `name`.
    fn borrow_mut<'a>(p: *mut Self, name: &str) -> Result<&'a mut Self> {
        arg_mut(p, name)
    }

    /// Releases `p`; NULL is ignored.
    ///
    /// # Safety
    /// `p` is NULL or came from [`Handle::into_raw`] and is not used after.
    unsafe fn free(p: *mut Self) {
        let _ = guard(|| {
            if !p.is_null() {
                // SAFETY: the caller passes a pointer from into_raw, once.
                drop(unsafe { Box::from_raw(p) });
            }
            Ok(())
        });
    }
}

impl Handle for crate::contour::tsr_polygon_stack {}
impl Handle for crate::curvilinear::tsr_curvilinear_grid {}
impl Handle for crate::grid::tsr_grid {}
impl Handle for crate::hexmesh::tsr_hex_tagset {}
impl Handle for crate::hexmesh::tsr_hexmesh {}
impl Handle for crate::recon::tsr_sampler {}
impl Handle for crate::render::tsr_renderer {}
impl Handle for crate::subdiv::tsr_subdiv_refiner {}
impl Handle for crate::subdiv_limit::tsr_subdiv_evaluator {}
impl Handle for crate::surface::tsr_surface {}
impl Handle for crate::tet::tsr_tetmesh {}

/// A getter of a mesh handle: `$fn(mesh, out…)` writes each value, computed
/// from the handle's `mesh`, to its out-pointer; any may be NULL, and all
/// are checked before any is written. One pattern for the counts and array
/// getters of every mesh type.
macro_rules! mesh_getter {
    (
        $(#[$doc:meta])*
        fn $fn:ident($mesh:ident: $handle:ident) {
            $($out:ident: $ty:ty = $value:expr),+ $(,)?
        }
    ) => {
        $(#[$doc])*
        #[no_mangle]
        pub unsafe extern "C" fn $fn(
            $mesh: *const $handle,
            $($out: *mut $ty),+
        ) -> $crate::tsr_status {
            $crate::guard(|| {
                let $mesh = &<$handle as $crate::handle::Handle>::borrow($mesh, "mesh")?.mesh;
                $crate::args::write_optional!($($out = $value),+);
                Ok(())
            })
        }
    };
}
pub(crate) use mesh_getter;

/// The `_free` function of a handle type: [`Handle::free`] behind the C name.
macro_rules! free_function {
    ($(#[$doc:meta])* fn $fn:ident($p:ident: $handle:ident)) => {
        $(#[$doc])*
        #[no_mangle]
        pub unsafe extern "C" fn $fn($p: *mut $handle) {
            // SAFETY: the caller passes NULL or a handle of this library, once.
            unsafe { <$handle as $crate::handle::Handle>::free($p) }
        }
    };
}
pub(crate) use free_function;

/// A C function that reads a new handle from the file `path` (UTF-8,
/// NUL-terminated): `read(path)` gives the value, `give(out, value)` hands
/// it to `*out`, which is untouched on error.
macro_rules! load_function {
    ($(#[$doc:meta])* fn $fn:ident() -> $handle:ident = $read:expr, $give:expr;) => {
        $(#[$doc])*
        #[no_mangle]
        pub unsafe extern "C" fn $fn(
            path: *const std::ffi::c_char,
            out: *mut *mut $handle,
        ) -> $crate::tsr_status {
            $crate::guard(|| {
                let path = $crate::args::arg_path(path, "path")?;
                let out = $crate::args::arg_mut(out, "out")?;
                $give(out, $read(path)?);
                Ok(())
            })
        }
    };
}
pub(crate) use load_function;

/// A C function that writes a handle to the file `path` (UTF-8,
/// NUL-terminated), with the format's own arguments after it: `borrow`
/// checks the handle argument, `write(value, path, arguments…)` writes it.
macro_rules! save_function {
    (
        $(#[$doc:meta])*
        fn $fn:ident($arg:ident: $handle:ident = $borrow:expr $(, $extra:ident: $extra_ty:ty)*)
            = $write:expr;
    ) => {
        $(#[$doc])*
        #[no_mangle]
        pub unsafe extern "C" fn $fn(
            $arg: *const $handle,
            path: *const std::ffi::c_char,
            $($extra: $extra_ty),*
        ) -> $crate::tsr_status {
            $crate::guard(|| {
                let $arg = $borrow($arg)?;
                let path = $crate::args::arg_path(path, "path")?;
                $write($arg, path $(, $extra)*)
            })
        }
    };
}
pub(crate) use save_function;
