//! The entries of `POINT_DATA` and `CELL_DATA` sections: one-component
//! arrays are kept, everything else is read past.

use super::num::{self, Num};
use super::Ugrid;
use crate::attributes::NamedArray;
use crate::io::tetdata::reserve;
use crate::Result;

impl Ugrid<'_> {
    /// One entry of a `POINT_DATA` or `CELL_DATA` section of `n` tuples
    /// (keyword `k`, lower-cased); one-component `SCALARS` and `FIELD`
    /// arrays go to `out`.
    pub(super) fn attribute(
        &mut self,
        k: &str,
        line: usize,
        n: usize,
        out: &mut Vec<NamedArray>,
    ) -> Result<()> {
        let components = match k {
            "scalars" => {
                let name = self.name()?;
                let ty = self.num_type()?;
                let (mut w, mut l) = self.r.keyword("LOOKUP_TABLE")?;
                let mut components = 1;
                if w != "lookup_table" {
                    let message =
                        format!("expected the number of components or LOOKUP_TABLE, found {w:?}");
                    components = w
                        .parse()
                        .ok()
                        .filter(|&c| c > 0)
                        .ok_or_else(|| self.r.err(l, message))?;
                    (w, l) = self.r.keyword("LOOKUP_TABLE")?;
                }
                if w != "lookup_table" {
                    return Err(self.r.err(l, format!("expected LOOKUP_TABLE, found {w:?}")));
                }
                self.word("the lookup table name")?;
                return self.array(&name, n, components, ty, Some(out));
            }
            "color_scalars" => {
                let name = self.name()?;
                let components = self.count("the number of components")?;
                let ty = if self.binary { Num::U8 } else { Num::F32 };
                return self.array(&name, n, components, ty, None);
            }
            "lookup_table" => {
                self.word("the lookup table name")?;
                let size = self.count("the lookup table size")?;
                let ty = if self.binary { Num::U8 } else { Num::F32 };
                let total = size
                    .checked_mul(4)
                    .ok_or_else(|| self.r.err(line, "lookup table too large"))?;
                return self.values(total, ty, "lookup table entries", |_, _, _| Ok(()));
            }
            "field" => return self.field(Some(n), Some(out)),
            "texture_coordinates" => {
                let name = self.name()?;
                let dim = self.count("the texture dimension")?;
                let ty = self.num_type()?;
                return self.array(&name, n, dim, ty, None);
            }
            "vectors" | "normals" => 3,
            "tensors" => 9,
            "tensors6" => 6,
            "global_ids" | "pedigree_ids" | "edge_flags" => 1,
            _ => {
                let message = format!("unsupported attribute {k:?} in POINT_DATA or CELL_DATA");
                return Err(self.r.err(line, message));
            }
        };
        let name = self.name()?;
        let ty = self.num_type()?;
        self.array(&name, n, components, ty, None)
    }

    /// `FIELD name count` and its arrays, each `name components tuples type`
    /// (or `NULL_ARRAY`); in a data section of `tuples`, one-component arrays
    /// go to `out`.
    pub(super) fn field(
        &mut self,
        tuples: Option<usize>,
        mut out: Option<&mut Vec<NamedArray>>,
    ) -> Result<()> {
        self.word("the field name")?;
        let count = self.count("the number of field arrays")?;
        for _ in 0..count {
            let (raw, line) = self.word("a field array name")?;
            if raw == "NULL_ARRAY" {
                continue;
            }
            let name = num::decode_name(raw);
            let components = self.count("the number of components")?;
            let n = self.count("the number of tuples")?;
            let ty = self.num_type()?;
            if let Some(t) = tuples.filter(|&t| t != n) {
                return Err(self.r.err(
                    line,
                    format!("array {name:?} has {n} tuples for {t} in its section"),
                ));
            }
            self.array(&name, n, components, ty, out.as_deref_mut())?;
        }
        Ok(())
    }

    /// The values of one array and its metadata; kept in `out` when it has
    /// one component.
    fn array(
        &mut self,
        name: &str,
        tuples: usize,
        components: usize,
        ty: Num,
        out: Option<&mut Vec<NamedArray>>,
    ) -> Result<()> {
        let line = self.r.t.line();
        let total = tuples.checked_mul(components).ok_or_else(|| {
            self.r.err(
                line,
                format!("array {name:?}: {tuples} × {components} values overflow"),
            )
        })?;
        let what = format!("values of {name:?}");
        match out.filter(|_| components == 1) {
            Some(out) => {
                let mut values = reserve(tuples, self.len, self.min_bytes(ty), "attribute values")?;
                self.values(total, ty, &what, |_, v, _| {
                    values.push(v);
                    Ok(())
                })?;
                out.push(NamedArray {
                    name: name.to_owned(),
                    values,
                });
            }
            None => self.values(total, ty, &what, |_, _, _| Ok(()))?,
        }
        self.r.skip_metadata();
        Ok(())
    }
}
