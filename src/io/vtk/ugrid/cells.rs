//! `CELLS` in both layouts and `CELL_TYPES`: only cells of the reader's
//! type pass.

use super::num::{self, Num};
use super::Ugrid;
use crate::io::tetdata::reserve;
use crate::io::text::at;
use crate::{Error, Result};

/// What `CELLS` said, for `CELL_TYPES` to check.
pub(super) struct Cells {
    pub count: usize,
    pub line: usize,
    /// The first cell without the reader's point count: (cell, points, line).
    odd: Option<(usize, usize, usize)>,
    pub typed: bool,
}

impl Ugrid<'_> {
    /// `CELLS` in either layout; sets `out` to the `N`-point cells after
    /// checking their indices against the `np` points.
    pub(super) fn cells<const N: usize>(
        &mut self,
        line: usize,
        offsets: bool,
        np: usize,
        out: &mut Vec<[u32; N]>,
    ) -> Result<Cells> {
        let path = self.r.path;
        let outside = move |cell: usize, v: f64, line: usize| {
            let message = format!("cell {cell} refers to point {v}, outside the {np} points");
            at(path, line, message)
        };
        if !offsets {
            return self.legacy_cells(line, np, out, outside);
        }
        let n_offsets = self.count("the number of offsets")?;
        let n_conn = self.count("the connectivity size")?;
        let mut cells = Cells {
            count: n_offsets.saturating_sub(1),
            line,
            odd: None,
            typed: false,
        };
        if n_offsets == 0 {
            return Ok(cells); // VTK: an empty cell array, no arrays follow
        }
        self.r.expect("OFFSETS")?;
        let ty = self.num_type()?;
        let mut starts: Vec<usize> = reserve(n_offsets, self.len, self.min_bytes(ty), "offsets")?;
        self.values(n_offsets, ty, "offsets", |k, v, line| {
            let o = num::whole(v).filter(|&o| o <= n_conn as u64);
            let prev = starts.last().copied();
            let message = match (o, prev) {
                (None, _) => format!("offset {k} is {v}, outside 0..={n_conn}"),
                (Some(o), None) if o != 0 => format!("the first offset is {o}, expected 0"),
                (Some(o), Some(p)) if (o as usize) < p => {
                    format!("offset {k} ({o}) is below offset {} ({p})", k - 1)
                }
                (Some(o), _) => {
                    let o = o as usize;
                    if let Some(p) = prev.filter(|&p| o - p != N && cells.odd.is_none()) {
                        cells.odd = Some((k - 1, o - p, line));
                    }
                    starts.push(o);
                    return Ok(());
                }
            };
            Err(at(path, line, message))
        })?;
        if starts.last() != Some(&n_conn) {
            let last = starts.last().copied().unwrap_or(0);
            let message =
                format!("the last offset is {last}, but CONNECTIVITY has {n_conn} entries");
            return Err(self.r.err(line, message));
        }
        self.r.skip_metadata();
        self.r.expect("CONNECTIVITY")?;
        let ty = self.num_type()?;
        let mut conn: Vec<u32> = reserve(n_conn, self.len, self.min_bytes(ty), "indices")?;
        self.values(
            n_conn,
            ty,
            "connectivity entries",
            |k, v, line| match num::whole(v).filter(|&i| i < np as u64) {
                Some(i) => {
                    conn.push(i as u32);
                    Ok(())
                }
                None => Err(outside(starts.partition_point(|&o| o <= k) - 1, v, line)),
            },
        )?;
        self.r.skip_metadata();
        *out = reserve(cells.count, self.len, 1, self.kind.plural)?;
        for w in starts.windows(2) {
            if let Ok(cell) = <[u32; N]>::try_from(&conn[w[0]..w[1]]) {
                out.push(cell);
            }
        }
        Ok(cells)
    }

    /// Version ≤ 4.2 `CELLS n size`: `size` int32 values, each cell's point
    /// count followed by its indices.
    fn legacy_cells<const N: usize>(
        &mut self,
        line: usize,
        np: usize,
        out: &mut Vec<[u32; N]>,
        outside: impl Fn(usize, f64, usize) -> Error,
    ) -> Result<Cells> {
        let n = self.count("the number of cells")?;
        let size = self.count("the cell list size")?;
        let path = self.r.path;
        let min_bytes = (N + 1) * self.min_bytes(Num::I32);
        let mut list = reserve(n, self.len, min_bytes, self.kind.plural)?;
        let mut odd = None;
        // Cells begun, indices left in the current one, its point count, the cell so far.
        let (mut cell, mut left, mut points, mut current) = (0, 0, 0, [0u32; N]);
        self.values(size, Num::I32, "cell list entries", |_, v, line| {
            if left == 0 {
                if cell == n {
                    return Err(at(
                        path,
                        line,
                        format!("the cell list holds more than the {n} cells declared"),
                    ));
                }
                if v < 0.0 {
                    return Err(at(path, line, format!("cell {cell} has {v} points")));
                }
                (points, left) = (v as usize, v as usize);
                if points != N && odd.is_none() {
                    odd = Some((cell, points, line));
                }
                cell += 1;
                return Ok(());
            }
            let i = num::whole(v).filter(|&i| i < np as u64);
            let i = i.ok_or_else(|| outside(cell - 1, v, line))?;
            if points == N {
                current[N - left] = i as u32;
            }
            left -= 1;
            if left == 0 && points == N {
                list.push(current);
            }
            Ok(())
        })?;
        if cell != n || left != 0 {
            let message = format!("CELLS {n} {size}: the list holds {cell} cells, the last with {left} indices missing");
            return Err(self.r.err(line, message));
        }
        *out = list;
        Ok(Cells {
            count: n,
            line,
            odd,
            typed: false,
        })
    }

    /// `CELL_TYPES n`: one per cell, all of the reader's type with its
    /// `N` points. Reports the first offending cell.
    pub(super) fn cell_types<const N: usize>(&mut self, line: usize, cells: &Cells) -> Result<()> {
        let kind = self.kind;
        let n = self.count("the number of cell types")?;
        if n != cells.count {
            let message = format!("CELL_TYPES {n} does not match the {} cells", cells.count);
            return Err(self.r.err(line, message));
        }
        let mut other = None;
        self.values(n, Num::I32, "cell types", |k, v, line| {
            if v != f64::from(kind.vtk) && other.is_none() {
                other = Some((k, v, line));
            }
            Ok(())
        })?;
        match (other, cells.odd) {
            (Some((k, ty, line)), odd) if odd.is_none_or(|(c, ..)| k <= c) => Err(self.r.err(
                line,
                format!(
                    "cell {k} has VTK type {ty}: only {} (VTK type {}) are supported",
                    kind.plural, kind.vtk
                ),
            )),
            (_, Some((c, points, line))) => Err(self.r.err(
                line,
                format!(
                    "cell {c} is a {} (VTK type {}) with {points} points instead of {N}",
                    kind.name, kind.vtk
                ),
            )),
            _ => Ok(()),
        }
    }
}
