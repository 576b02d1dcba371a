//! Named per-vertex attributes behind the C functions of the mesh handles
//! (surfaces, tet meshes, hex meshes): each handle keeps its attributes'
//! names as C strings beside the mesh, so that a borrowed name lives as long
//! as the mesh.

use std::ffi::{c_char, CString};
use tessera::attributes::NamedArray;
use tessera::memory::try_copy;

use crate::handle::Handle;
use crate::{arg_mut, arg_opt_mut, arg_slice};
use tessera::{Error, Result};

/// A name as a C string (interior NULs become spaces).
fn c_name(name: &str) -> CString {
    CString::new(name.replace('\0', " ")).unwrap_or_default()
}

/// The C names of `attributes`, in order, for a handle to cache.
pub(crate) fn c_names(attributes: &[NamedArray]) -> Vec<CString> {
    attributes.iter().map(|a| c_name(&a.name)).collect()
}

/// The NUL-terminated UTF-8 argument `name`.
pub(crate) fn arg_name<'a>(name: *const c_char) -> Result<&'a str> {
    crate::arg_str(name, "name")
}

/// Attribute `index` of `attributes`, or an error naming how many there are.
pub(crate) fn attribute_at(attributes: &[NamedArray], index: u32) -> Result<&NamedArray> {
    attributes.get(index as usize).ok_or_else(|| {
        Error::invalid(format!(
            "attribute index {index} is out of range (the mesh has {})",
            attributes.len()
        ))
    })
}

/// A mesh handle with named per-vertex attributes; it keeps their C names
/// beside the mesh, in the same order, so a borrowed name lives as long as
/// the mesh. [`attribute_functions!`] gives such a handle its four C
/// functions.
pub(crate) trait AttributeHandle: Handle {
    /// The mesh's attributes.
    fn attributes(&self) -> &[NamedArray];
    /// Their cached C names.
    fn names(&self) -> &[CString];
    /// The cache, for appending.
    fn names_mut(&mut self) -> &mut Vec<CString>;
    /// Validates `values` against the mesh and appends them as `name`,
    /// leaving the mesh unchanged on error.
    fn append(&mut self, name: &str, values: Vec<f64>) -> Result<()>;
}

/// Adds the attribute `name` with `count` copied `values` to `mesh`, caches
/// its C name and writes its index to the optional out-pointer `index`. All
/// arguments are checked before the mesh changes.
pub(crate) fn add<H: AttributeHandle>(
    mesh: *mut H,
    name: *const c_char,
    values: *const f64,
    count: usize,
    index: *mut u32,
) -> Result<()> {
    let m = H::borrow_mut(mesh, "mesh")?;
    let name = arg_name(name)?;
    let values = try_copy(arg_slice(values, count, "values")?, "values")?;
    let index = arg_opt_mut(index, "index")?;
    m.append(name, values)?;
    let names = m.names_mut();
    names.push(c_name(name));
    if let Some(out) = index {
        *out = (names.len() - 1) as u32;
    }
    Ok(())
}

/// Writes the number of attributes of `mesh` to the out-pointer `count`.
pub(crate) fn count<H: AttributeHandle>(mesh: *const H, count: *mut u32) -> Result<()> {
    let m = H::borrow(mesh, "mesh")?;
    *arg_mut(count, "count")? = m.attributes().len() as u32;
    Ok(())
}

/// Lends attribute `index` of `mesh`: its cached C name and its values to
/// the optional out-pointers `name_out` and `values_out`, both checked
/// before either is written.
pub(crate) fn lend<H: AttributeHandle>(
    mesh: *const H,
    index: u32,
    name_out: *mut *const c_char,
    values_out: *mut *const f64,
) -> Result<()> {
    let m = H::borrow(mesh, "mesh")?;
    let values = attribute_at(m.attributes(), index)?.values.as_ptr();
    let name = m.names()[index as usize].as_ptr();
    let name_out = arg_opt_mut(name_out, "name")?;
    let values_out = arg_opt_mut(values_out, "values")?;
    if let Some(n) = name_out {
        *n = name;
    }
    if let Some(v) = values_out {
        *v = values;
    }
    Ok(())
}

/// Writes the index of the first attribute of `mesh` called `name` to
/// `index`; when there is none the message lists the names there are.
pub(crate) fn find<H: AttributeHandle>(
    mesh: *const H,
    name: *const c_char,
    index: *mut u32,
) -> Result<()> {
    let attributes = H::borrow(mesh, "mesh")?.attributes();
    let name = arg_name(name)?;
    let index = arg_mut(index, "index")?;
    let i = attributes
        .iter()
        .position(|a| a.name == name)
        .ok_or_else(|| {
            let names: Vec<&str> = attributes.iter().map(|a| a.name.as_str()).collect();
            Error::invalid(format!(
                "no attribute `{name}` (the mesh has: {})",
                names.join(", ")
            ))
        })?;
    *index = i as u32;
    Ok(())
}

/// The C functions of a mesh handle's attributes, one pattern for every mesh
/// type: `$add` (documented by the caller: what the mesh accepts), `$num`,
/// `$get` and `$find`, and the handle's [`AttributeHandle`] impl over its
/// fields `mesh` and `names`, `append` adding to the mesh.
macro_rules! attribute_functions {
    (
        $handle:ident,
        append($mesh:ident, $name:ident, $values:ident) => $append:expr,
        $(#[$add_doc:meta])* $add:ident,
        $num:ident,
        $get:ident,
        $find:ident $(,)?
    ) => {
        impl $crate::attributes::AttributeHandle for $handle {
            fn attributes(&self) -> &[tessera::attributes::NamedArray] {
                self.mesh.attributes()
            }

            fn names(&self) -> &[::std::ffi::CString] {
                &self.names
            }

            fn names_mut(&mut self) -> &mut Vec<::std::ffi::CString> {
                &mut self.names
            }

            fn append(&mut self, $name: &str, $values: Vec<f64>) -> tessera::Result<()> {
                let $mesh = &mut self.mesh;
                $append
            }
        }

        $(#[$add_doc])*
        #[no_mangle]
        pub unsafe extern "C" fn $add(
            mesh: *mut $handle,
            name: *const ::std::ffi::c_char,
            values: *const f64,
            count: usize,
            index: *mut u32,
        ) -> $crate::tsr_status {
            $crate::guard(|| $crate::attributes::add(mesh, name, values, count, index))
        }

        /// Writes the number of per-vertex attributes to `*count`.
        ///
        /// Errors: `TSR_ERROR_NULL_ARGUMENT`.
        #[no_mangle]
        pub unsafe extern "C" fn $num(mesh: *const $handle, count: *mut u32) -> $crate::tsr_status {
            $crate::guard(|| $crate::attributes::count(mesh, count))
        }

        /// Borrows attribute `index` (in the order attributes were added or
        /// read): its NUL-terminated name (`name`, may be NULL) and its values,
        /// one per vertex (`values`, may be NULL), owned by the mesh and valid
        /// until it is freed.
        ///
        /// Errors: `TSR_ERROR_NULL_ARGUMENT` (mesh), `TSR_ERROR_INVALID_ARGUMENT`
        /// (index out of range).
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            mesh: *const $handle,
            index: u32,
            name: *mut *const ::std::ffi::c_char,
            values: *mut *const f64,
        ) -> $crate::tsr_status {
            $crate::guard(|| $crate::attributes::lend(mesh, index, name, values))
        }

        /// Finds the first attribute called `name` and writes its index.
        ///
        /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (no
        /// such attribute; the message lists the names there are).
        #[no_mangle]
        pub unsafe extern "C" fn $find(
            mesh: *const $handle,
            name: *const ::std::ffi::c_char,
            index: *mut u32,
        ) -> $crate::tsr_status {
            $crate::guard(|| $crate::attributes::find(mesh, name, index))
        }
    };
}
pub(crate) use attribute_functions;
