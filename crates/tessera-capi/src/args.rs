//! Checked conversions of raw C arguments into Rust references.

use std::ffi::{c_char, CStr};
use std::path::Path;

use tessera::{Error, Result};

/// A shared reference from a pointer that must not be NULL.
pub(crate) fn arg_ref<'a, T>(p: *const T, name: &str) -> Result<&'a T> {
    check_pointer(p, name)?;
    // SAFETY: non-NULL and aligned; the caller guarantees it points to a T.
    Ok(unsafe { &*p })
}

/// A mutable reference from an out-pointer that must not be NULL.
pub(crate) fn arg_mut<'a, T>(p: *mut T, name: &str) -> Result<&'a mut T> {
    check_pointer(p, name)?;
    // SAFETY: as for `arg_ref`; the caller grants exclusive access.
    Ok(unsafe { &mut *p })
}

/// Writes `value` to the out-pointer `p` (NULL: `NullArgument` naming `name`).
pub(crate) fn write_out<T>(p: *mut T, value: T, name: &str) -> Result<()> {
    *arg_mut(p, name)? = value;
    Ok(())
}

/// Writes `values` to the out-array `p` of `N` elements (NULL:
/// `NullArgument` naming `name`).
pub(crate) fn write_array<T: Copy, const N: usize>(
    p: *mut T,
    values: [T; N],
    name: &str,
) -> Result<()> {
    arg_slice_mut(p, N, name)?.copy_from_slice(&values);
    Ok(())
}

/// An optional out-pointer: NULL gives `None`.
pub(crate) fn arg_opt_mut<'a, T>(p: *mut T, name: &str) -> Result<Option<&'a mut T>> {
    if p.is_null() {
        Ok(None)
    } else {
        arg_mut(p, name).map(Some)
    }
}

/// A slice of `len` elements; NULL is accepted only when `len` is 0.
pub(crate) fn arg_slice<'a, T>(p: *const T, len: usize, name: &str) -> Result<&'a [T]> {
    if len == 0 && p.is_null() {
        return Ok(&[]);
    }
    check_pointer(p, name)?;
    check_len::<T>(len, name)?;
    // SAFETY: non-NULL, aligned, size checked; the caller guarantees `len` elements.
    Ok(unsafe { std::slice::from_raw_parts(p, len) })
}

/// A mutable slice of `len` elements; NULL is accepted only when `len` is 0.
pub(crate) fn arg_slice_mut<'a, T>(p: *mut T, len: usize, name: &str) -> Result<&'a mut [T]> {
    if len == 0 && p.is_null() {
        return Ok(&mut []);
    }
    check_pointer(p, name)?;
    check_len::<T>(len, name)?;
    // SAFETY: as for `arg_slice`, with exclusive access granted by the caller.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, len) })
}

/// An optional mutable slice: NULL gives `None`.
pub(crate) fn arg_opt_slice_mut<'a, T>(
    p: *mut T,
    len: usize,
    name: &str,
) -> Result<Option<&'a mut [T]>> {
    if p.is_null() {
        Ok(None)
    } else {
        arg_slice_mut(p, len, name).map(Some)
    }
}

/// `n` points of 3 doubles each, x y z interleaved.
pub(crate) fn arg_points<'a>(p: *const f64, n: usize, name: &str) -> Result<&'a [[f64; 3]]> {
    n.checked_mul(3)
        .ok_or_else(|| Error::invalid(format!("`{name}`: {n} points overflow")))?;
    arg_slice(p.cast::<[f64; 3]>(), n, name)
}

/// `n` cells of `K` vertex indices each, `K`·n indices in a row; `name`
/// (plural, e.g. "tets") also names them in the overflow message.
pub(crate) fn arg_cells<'a, const K: usize>(
    p: *const u32,
    n: usize,
    name: &str,
) -> Result<&'a [[u32; K]]> {
    arg_groups(p, n, name)
}

/// `n` groups of `K` values each, `K`·n values in a row (cells, pairs,
/// RGBA entries); `name` also names them in the overflow message.
pub(crate) fn arg_groups<'a, T, const K: usize>(
    p: *const T,
    n: usize,
    name: &str,
) -> Result<&'a [[T; K]]> {
    n.checked_mul(K)
        .ok_or_else(|| Error::invalid(format!("{n} {name} of {K} overflows")))?;
    arg_slice(p.cast::<[T; K]>(), n, name)
}

/// Three values, e.g. a point or dims (finiteness is checked by the caller
/// where it matters).
pub(crate) fn arg_vec3<T: Copy>(p: *const T, name: &str) -> Result<[T; 3]> {
    let v: [T; 3] = arg_slice(p, 3, name)?.try_into().expect("length 3");
    Ok(v)
}

/// The lattice of a regular grid: `dims` (3 size_t), `origin` and
/// `spacing` (3 doubles each), checked for NULL in that order.
pub(crate) fn arg_lattice(
    dims: *const usize,
    origin: *const f64,
    spacing: *const f64,
) -> Result<([usize; 3], [f64; 3], [f64; 3])> {
    Ok((
        arg_vec3(dims, "dims")?,
        arg_vec3(origin, "origin")?,
        arg_vec3(spacing, "spacing")?,
    ))
}

/// `n + 1` offsets into an array (`n` items, item `i` from `o[i]` to
/// `o[i + 1]`) from `p`, `[0]` for NULL with `n` 0, checked to start at 0;
/// the caller checks how they grow before anything they index is touched
/// ([`offsets_grow`], or its own rule).
pub(crate) fn arg_offsets<'a>(p: *const usize, n: usize, name: &str) -> Result<&'a [usize]> {
    if n == 0 && p.is_null() {
        return Ok(&[0]);
    }
    let len = n
        .checked_add(1)
        .ok_or_else(|| Error::invalid(format!("`{name}`: {n} entries overflow")))?;
    let o = arg_slice(p, len, name)?;
    if o[0] != 0 {
        return Err(Error::invalid(format!("{name}[0] is {}, expected 0", o[0])));
    }
    Ok(o)
}

/// Errors unless the offsets `o` (named `name`) never decrease.
pub(crate) fn offsets_grow(o: &[usize], name: &str) -> Result<()> {
    match (1..o.len()).find(|&i| o[i] < o[i - 1]) {
        None => Ok(()),
        Some(i) => Err(Error::invalid(format!(
            "{name}[{i}] = {} is less than {name}[{}] = {}: offsets must not decrease",
            o[i],
            i - 1,
            o[i - 1]
        ))),
    }
}

/// A NUL-terminated UTF-8 string.
pub(crate) fn arg_str<'a>(p: *const c_char, name: &str) -> Result<&'a str> {
    check_pointer(p, name)?;
    // SAFETY: non-NULL; the caller guarantees a NUL-terminated string.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| Error::invalid(format!("`{name}` is not valid UTF-8")))
}

/// A NUL-terminated UTF-8 path.
pub(crate) fn arg_path<'a>(p: *const c_char, name: &str) -> Result<&'a Path> {
    let s = arg_str(p, name)?;
    if s.is_empty() {
        return Err(Error::invalid(format!("`{name}` is an empty path")));
    }
    Ok(Path::new(s))
}

/// Reads an options struct whose first field is `uint32_t struct_size`; NULL
/// gives the defaults. Callers built against an older, smaller struct are
/// accepted as long as they cover `min_size` (the first released layout);
/// fields beyond their `struct_size` take default values.
pub(crate) fn arg_options<T: Copy>(
    p: *const T,
    defaults: T,
    min_size: usize,
    name: &str,
) -> Result<T> {
    if p.is_null() {
        return Ok(defaults);
    }
    check_pointer(p, name)?;
    // SAFETY: non-NULL and aligned; every options struct starts with a u32 size.
    let size = unsafe { *p.cast::<u32>() } as usize;
    if size < min_size || size > std::mem::size_of::<T>() {
        return Err(Error::invalid(format!(
            "`{name}`: struct_size is {size}, expected {} (fill it with the _default() function)",
            std::mem::size_of::<T>()
        )));
    }
    let mut out = defaults;
    // SAFETY: copies the `size` bytes the caller declared, over a valid T.
    unsafe {
        std::ptr::copy_nonoverlapping(p.cast::<u8>(), (&mut out as *mut T).cast::<u8>(), size);
    }
    Ok(out)
}

/// An options struct of the ABI: its defaults (its `_default()` function)
/// and the size of its first released layout, the smallest `struct_size`
/// accepted.
pub(crate) trait COptions: Copy {
    fn defaults() -> Self;
    const FIRST_SIZE: usize = std::mem::size_of::<Self>();
}

/// Reads the options struct `p` (NULL: the defaults) with [`arg_options`].
pub(crate) fn read_options<T: COptions>(p: *const T, name: &str) -> Result<T> {
    arg_options(p, T::defaults(), T::FIRST_SIZE, name)
}

/// Defines an options struct of the ABI and its `_default()` function
/// from one list: the struct is `#[repr(C)]` with `struct_size` first, then
/// the fields, each given with its default; `first N;` is the size of its
/// first released layout for a struct that grew (older callers keep
/// working); a trailing `progress;` (with that field's documentation)
/// appends the progress callback and its `progress_user`.
macro_rules! c_options {
    (
        $(#[$meta:meta])*
        pub struct $ty:ident;
        $(#[$default_meta:meta])*
        fn $default:ident;
        $(first $first:expr;)?
        {
            $($(#[$field_meta:meta])* $field:ident: $field_ty:ty = $value:expr),* $(,)?
        }
        $($(#[$progress_meta:meta])* $progress:ident;)?
    ) => {
        $(#[$meta])*
        #[allow(non_camel_case_types)]
        #[repr(C)]
        #[derive(Debug, Clone, Copy)]
        pub struct $ty {
            #[doc = concat!(" `sizeof(", stringify!($ty), ")`.")]
            pub struct_size: u32,
            $($(#[$field_meta])* pub $field: $field_ty,)*
            $(
                $(#[$progress_meta])*
                pub $progress: tsr_progress_fn,
                /// Passed to `progress`.
                pub progress_user: *mut std::ffi::c_void,
            )?
        }

        $(#[$default_meta])*
        #[no_mangle]
        pub extern "C" fn $default() -> $ty {
            $ty {
                struct_size: std::mem::size_of::<$ty>() as u32,
                $($field: $value,)*
                $($progress: None, progress_user: std::ptr::null_mut(),)?
            }
        }

        impl $crate::args::COptions for $ty {
            fn defaults() -> Self {
                $default()
            }
            $(const FIRST_SIZE: usize = $first;)?
        }

        $(
            impl $crate::args::WithProgress for $ty {
                fn callback(&self) -> Option<$crate::CProgress> {
                    $crate::CProgress::new(self.$progress, self.progress_user)
                }
            }
        )?
    };
}
pub(crate) use c_options;

/// An options struct that carries a progress callback (`progress` with
/// `progress_user`).
pub(crate) trait WithProgress: COptions {
    /// The callback as a Rust one; `None` when it is NULL.
    fn callback(&self) -> Option<crate::CProgress>;
}

/// Reads an options struct with [`read_options`], and its progress callback.
pub(crate) fn read_progress_options<T: WithProgress>(
    p: *const T,
    name: &str,
) -> Result<(T, Option<crate::CProgress>)> {
    let o = read_options(p, name)?;
    let callback = o.callback();
    Ok((o, callback))
}

fn check_pointer<T>(p: *const T, name: &str) -> Result<()> {
    if p.is_null() {
        return Err(crate::null_error(name));
    }
    if !(p as usize).is_multiple_of(std::mem::align_of::<T>()) {
        return Err(Error::invalid(format!(
            "`{name}` is not aligned to {} bytes",
            std::mem::align_of::<T>()
        )));
    }
    Ok(())
}

fn check_len<T>(len: usize, name: &str) -> Result<()> {
    match len.checked_mul(std::mem::size_of::<T>()) {
        Some(b) if b <= isize::MAX as usize => Ok(()),
        _ => Err(Error::invalid(format!("`{name}`: length {len} overflows"))),
    }
}

/// The arguments every batch-sampling entry point shares, checked: `n` points
/// (3n doubles), `values` (n floats, required), `gradients` (3n floats or
/// NULL), `inside` (n bytes or NULL) and `n_outside` (or NULL).
pub(crate) struct BatchArgs<'a> {
    pub points: &'a [[f64; 3]],
    pub values: &'a mut [f32],
    pub gradients: Option<&'a mut [[f32; 3]]>,
    pub inside: Option<&'a mut [u8]>,
    pub n_outside: Option<&'a mut usize>,
}

impl BatchArgs<'_> {
    pub(crate) fn new(
        points: *const f64,
        n: usize,
        values: *mut f32,
        gradients: *mut f32,
        inside: *mut u8,
        n_outside: *mut usize,
    ) -> Result<Self> {
        Ok(BatchArgs {
            points: arg_points(points, n, "points")?,
            values: arg_slice_mut(values, n, "values")?,
            gradients: arg_opt_slice_mut(gradients.cast::<[f32; 3]>(), n, "gradients")?,
            inside: arg_opt_slice_mut(inside, n, "inside")?,
            n_outside: arg_opt_mut(n_outside, "n_outside")?,
        })
    }
}

/// Writes optional outputs: every out-pointer is checked first (NULL skips
/// it), then each gets its value, so that a bad pointer leaves all of them
/// unwritten. `write_optional!(n_vertices = m.num_vertices(), …)` for
/// out-pointer arguments named as the values they receive.
macro_rules! write_optional {
    ($($out:ident = $value:expr),+ $(,)?) => {{
        $(let $out = $crate::args::arg_opt_mut($out, stringify!($out))?;)+
        $(if let Some(out) = $out {
            *out = $value;
        })+
    }};
}
pub(crate) use write_optional;
