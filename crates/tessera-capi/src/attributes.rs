//! Named per-vertex attributes behind the C functions of the mesh handles
//! (surfaces, tet meshes, hex meshes): each handle keeps its attributes'
//! names as C strings beside the mesh, so that a borrowed name lives as long
//! as the mesh.

use std::ffi::{c_char, CStr, CString};
use tessera::attributes::NamedArray;
use tessera::memory::try_copy;

use super::{arg_mut, arg_opt_mut, arg_slice};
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
    if name.is_null() {
        return Err(crate::null_error("name"));
    }
    // SAFETY: non-NULL; the caller guarantees a NUL-terminated string.
    unsafe { CStr::from_ptr(name) }
        .to_str()
        .map_err(|_| Error::invalid("`name` is not valid UTF-8"))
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

/// Lends an attribute's cached C name and its values to the optional
/// out-pointers `name` and `values`; both are checked before either is
/// written.
pub(crate) fn lend_attribute(
    c_name: &CStr,
    values: &[f64],
    name_out: *mut *const c_char,
    values_out: *mut *const f64,
) -> Result<()> {
    let name_out = arg_opt_mut(name_out, "name")?;
    let values_out = arg_opt_mut(values_out, "values")?;
    if let Some(n) = name_out {
        *n = c_name.as_ptr();
    }
    if let Some(v) = values_out {
        *v = values.as_ptr();
    }
    Ok(())
}

/// Writes the number of attributes to the out-pointer `count`.
pub(crate) fn write_num_attributes(attributes: &[NamedArray], count: *mut u32) -> Result<()> {
    *arg_mut(count, "count")? = attributes.len() as u32;
    Ok(())
}

/// Writes the index of the first attribute called `name` to `index`; when
/// there is none the message lists the names there are.
pub(crate) fn write_attribute_index(
    attributes: &[NamedArray],
    name: *const c_char,
    index: *mut u32,
) -> Result<()> {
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

/// Adds the attribute `name` with `count` copied `values` through `add`
/// (which validates it against the mesh and appends it, leaving the mesh
/// unchanged on error), caches its C name in `names` and writes its index
/// to the optional out-pointer `index`. All arguments are checked before
/// the mesh changes.
pub(crate) fn add_attribute(
    names: &mut Vec<CString>,
    name: *const c_char,
    values: *const f64,
    count: usize,
    index: *mut u32,
    add: impl FnOnce(&str, Vec<f64>) -> Result<()>,
) -> Result<()> {
    let name = arg_name(name)?;
    let values = try_copy(arg_slice(values, count, "values")?, "values")?;
    let index = arg_opt_mut(index, "index")?;
    add(name, values)?;
    names.push(c_name(name));
    if let Some(out) = index {
        *out = (names.len() - 1) as u32;
    }
    Ok(())
}
