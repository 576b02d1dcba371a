//! Validation of a curvilinear grid's inputs and cells.

use rayon::prelude::*;

use super::{cell_ijk, corner_ids, degenerate};
use crate::vec3::{add, cross, dot, scale, sub, Vec3};
use crate::{Error, Result};

/// Cells whose scaled Jacobian (the determinant over the product of the three
/// edge lengths, 1 for a cube) is below this in magnitude are flat.
const MIN_SCALED_JACOBIAN: f64 = 1e-10;

/// Checks dims, lengths, the vertex limit and finiteness.
pub(super) fn check_inputs(dims: [usize; 3], points: &[Vec3], values: &[f32]) -> Result<()> {
    if let Some(a) = (0..3).find(|&a| dims[a] < 2) {
        return Err(Error::invalid(format!(
            "curvilinear grid dims must be at least 2 on every axis, got {dims:?} (axis {a})"
        )));
    }
    let count = crate::grid::vertex_count(dims).ok_or_else(|| {
        Error::invalid(format!(
            "curvilinear grid dims {dims:?} exceed the limit of 2^32 - 1 vertices"
        ))
    })?;
    if points.len() != count || values.len() != count {
        return Err(Error::invalid(format!(
            "curvilinear grid {}x{}x{} needs {count} points and values, got {} points and {} values",
            dims[0],
            dims[1],
            dims[2],
            points.len(),
            values.len()
        )));
    }
    if let Some(i) = points
        .par_iter()
        .position_first(|p| !p.iter().all(|c| c.is_finite()))
    {
        return Err(Error::invalid(format!(
            "point {i} of the curvilinear grid is not finite: {:?}",
            points[i]
        )));
    }
    if let Some(i) = values.par_iter().position_first(|v| !v.is_finite()) {
        return Err(Error::invalid(format!(
            "sample {i} is not finite ({}); grids hold finite values only",
            values[i]
        )));
    }
    Ok(())
}

/// Orientation of a valid cell, or why it is invalid.
#[derive(Clone, Copy, PartialEq)]
enum Cell {
    Positive,
    Negative,
    Folded,
    Flat,
}

/// Checks that every cell is valid and that all have the same orientation.
/// Runs on the caller's pool; the cell an error names is the first in
/// x-fastest order, whatever the thread count.
pub(super) fn check_cells(dims: [usize; 3], points: &[Vec3]) -> Result<()> {
    let ijk = |c: usize| cell_ijk(dims, c);
    let classify = |c: usize| classify(&corner_ids(dims, ijk(c)).map(|v| points[v]));
    let n = dims.iter().map(|d| d - 1).product();
    let bad = (0..n)
        .into_par_iter()
        .map(classify)
        .position_first(|k| matches!(k, Cell::Folded | Cell::Flat));
    if let Some(c) = bad {
        let [i, j, k] = ijk(c);
        let what = match classify(c) {
            Cell::Folded => "is folded (its Jacobian determinant changes sign)",
            _ => "is flat (its Jacobian determinant vanishes)",
        };
        return Err(degenerate(format!("cell ({i}, {j}, {k}) {what}")));
    }
    let negative = (0..n)
        .into_par_iter()
        .filter(|&c| classify(c) == Cell::Negative)
        .count();
    if negative != 0 && negative != n {
        // Name the first cell of the minority orientation (ties: negative).
        let minority = if 2 * negative <= n {
            Cell::Negative
        } else {
            Cell::Positive
        };
        let c = (0..n)
            .into_par_iter()
            .position_first(|c| classify(c) == minority)
            .expect("both orientations occur");
        let [i, j, k] = ijk(c);
        return Err(degenerate(format!(
            "cell ({i}, {j}, {k}) is inverted: {negative} of {n} cells are negatively \
             oriented, the others positively (the grid folds over itself)"
        )));
    }
    Ok(())
}

/// Classifies a cell by the signs of its Jacobian determinant at the 8 corners
/// and the centre. At a corner the Jacobian's columns are the cell's three
/// edges leaving it along +i, +j, +k; at the centre, the mean edges.
fn classify(x: &[Vec3; 8]) -> Cell {
    // Edge along axis a starting at corner n (bit a of n clear).
    let edge = |n: usize, a: usize| sub(x[n | 1 << a], x[n]);
    let scaled = |e: [Vec3; 3]| {
        let det = dot(e[0], cross(e[1], e[2]));
        let lengths = e.iter().map(|v| dot(*v, *v).sqrt()).product::<f64>();
        det / lengths
    };
    let at_corner = (0..8).map(|n| scaled(std::array::from_fn(|a| edge(n & !(1 << a), a))));
    let mean_edge = |a: usize| {
        let sum = (0..8)
            .filter(|n| n & (1 << a) == 0)
            .fold([0.0; 3], |s, n| add(s, edge(n, a)));
        scale(sum, 0.25)
    };
    let centre = scaled(std::array::from_fn(mean_edge));
    let (mut pos, mut neg, mut flat) = (false, false, false);
    for s in at_corner.chain(std::iter::once(centre)) {
        // NaN (a zero-length edge) counts as flat.
        if s > MIN_SCALED_JACOBIAN {
            pos = true;
        } else if s < -MIN_SCALED_JACOBIAN {
            neg = true;
        } else {
            flat = true;
        }
    }
    match (pos, neg, flat) {
        (true, true, _) => Cell::Folded,
        (_, _, true) => Cell::Flat,
        (true, false, false) => Cell::Positive,
        _ => Cell::Negative,
    }
}
