//! Named per-element arrays: the scalar fields that travel with the
//! vertices (or cells) of tet, hex and surface meshes through files,
//! subdivision and contouring. Each mesh type checks lengths and values on
//! insertion; the array type and lookup by name are shared here.

/// A named array of f64 values, one per vertex (or per tet).
#[derive(Debug, Clone, PartialEq)]
pub struct NamedArray {
    pub name: String,
    pub values: Vec<f64>,
}

/// The first array in `list` called `name`, with its index.
pub fn find<'a>(list: &'a [NamedArray], name: &str) -> Option<(usize, &'a NamedArray)> {
    list.iter().enumerate().find(|(_, a)| a.name == name)
}
