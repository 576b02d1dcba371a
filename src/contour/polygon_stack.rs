//! A stack of slice contours: the slices of a grid normal to one axis, each
//! with its position along the axis and its polylines in the slice's
//! in-plane frame (see [`slice_frame`]). The input of contour tiling; read
//! and written by [`crate::io::polygon_stack`].

use rayon::prelude::*;

#[cfg(doc)]
use super::marching_squares::slice_frame;
use super::marching_squares::{check_args, contour_slice, contour_slice_with, Polyline, Scratch};
use crate::grid::Grid;
use crate::progress::{Callback, Progress};
use crate::vec3::first_non_finite;
use crate::{Error, Result};

/// One slice of a [`PolygonStack`].
#[derive(Debug, Clone, PartialEq)]
pub struct StackSlice {
    /// Position along the stack's axis, world units.
    pub position: f64,
    /// The contours, `(u, v)` points in world units.
    pub contours: Vec<Polyline>,
}

/// Contours on parallel slices normal to `axis` (0, 1, 2 = x, y, z).
#[derive(Debug, Clone, PartialEq)]
pub struct PolygonStack {
    axis: usize,
    slices: Vec<StackSlice>,
}

/// Totals over a stack: slices, closed and open contours, points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StackCounts {
    pub slices: usize,
    pub closed: usize,
    pub open: usize,
    pub points: usize,
}

impl PolygonStack {
    /// A stack from its parts, validated: `axis ≤ 2`, finite positions and
    /// points, closed contours of at least 3 points and open ones of at
    /// least 2. Errors: `InvalidArgument` naming the first offending slice
    /// or contour.
    pub fn new(axis: usize, slices: Vec<StackSlice>) -> Result<Self> {
        super::marching_squares::slice_frame(axis)?;
        for (s, slice) in slices.iter().enumerate() {
            if !slice.position.is_finite() {
                return Err(Error::invalid(format!(
                    "slice {s}: position {} is not finite",
                    slice.position
                )));
            }
            for (c, line) in slice.contours.iter().enumerate() {
                let min = if line.closed { 3 } else { 2 };
                if line.points.len() < min {
                    return Err(Error::invalid(format!(
                        "slice {s} contour {c}: {} {} points, at least {min} needed",
                        if line.closed { "closed," } else { "open," },
                        line.points.len()
                    )));
                }
                if let Some(p) = first_non_finite(&line.points) {
                    return Err(Error::invalid(format!(
                        "slice {s} contour {c}: point {p} {:?} is not finite",
                        line.points[p]
                    )));
                }
            }
        }
        Ok(PolygonStack { axis, slices })
    }

    /// Contours every slice of `grid` normal to `axis` at `iso`, in
    /// parallel on Tessera's pool; slice `i` of the stack is grid slice `i`
    /// (every slice is listed, with no contours where the level set misses
    /// it). Each slice is ordered as [`contour_slice`] documents, so the
    /// result is the same whatever the thread count. Errors:
    /// `InvalidArgument` for `axis > 2` or a non-finite `iso`.
    pub fn from_grid(grid: &Grid, axis: usize, iso: f64) -> Result<Self> {
        Self::from_grid_with_progress(grid, axis, iso, None)
    }

    /// [`PolygonStack::from_grid`], reporting the fraction of slices
    /// contoured to `progress` (see [`crate::progress`]); when it asks to
    /// cancel, the work stops and the call fails with `Cancelled`.
    pub fn from_grid_with_progress(
        grid: &Grid,
        axis: usize,
        iso: f64,
        progress: Option<Callback<'_>>,
    ) -> Result<Self> {
        check_args(axis, iso)?;
        let n = grid.dims()[axis];
        let progress = Progress::new(n as u64, progress);
        let slices = crate::parallel::install(|| {
            (0..n)
                .into_par_iter()
                .map_init(Scratch::default, |scratch, i| {
                    progress.check()?;
                    let slice = StackSlice {
                        position: slice_position(grid, axis, i),
                        contours: contour_slice_with(grid, axis, i, iso, scratch),
                    };
                    progress.advance(1).map(|()| slice)
                })
                .collect::<Result<_>>()
        })??;
        Ok(PolygonStack { axis, slices })
    }

    /// The contours of one label of a label volume (a segmentation): on
    /// every `every`-th slice of `grid` normal to `axis` (slices 0, every,
    /// 2·every, …), marching squares at 0.5 of the label's indicator (1
    /// where the sample equals `label`, else 0), with one background sample
    /// added around the slice so that every contour closes, also where the
    /// label touches the volume's border. Contours run counter-clockwise
    /// around the label (holes clockwise), as [`contour_slice`] writes
    /// them. Errors: `InvalidArgument` for `axis > 2`, `every` 0, a label
    /// that is not an integer, or one no chosen slice holds (the message
    /// says whether the volume holds it at all); `OutOfMemory`.
    pub fn from_label(grid: &Grid, label: f64, axis: usize, every: usize) -> Result<Self> {
        let (ua, va) = check_args(axis, 0.5)?;
        if every == 0 {
            return Err(Error::invalid(
                "every must be at least 1 (every k-th slice)",
            ));
        }
        if !(label.is_finite() && label.fract() == 0.0) {
            return Err(Error::invalid(format!("label {label} is not an integer")));
        }
        let is_label = |v: f32| f64::from(v) == label;
        let chosen: Vec<usize> = (0..grid.dims()[axis]).step_by(every).collect();
        let slices = crate::parallel::install(|| {
            chosen
                .par_iter()
                .map_init(Scratch::default, |scratch, &i| {
                    let indicator = label_slice(grid, (ua, va, axis), i, &is_label)?;
                    Ok(StackSlice {
                        position: slice_position(grid, axis, i),
                        contours: contour_slice_with(&indicator, axis, 0, 0.5, scratch),
                    })
                })
                .collect::<Result<Vec<_>>>()
        })??;
        if slices.iter().all(|s| s.contours.is_empty()) {
            let held = grid.values().iter().any(|&v| is_label(v));
            return Err(Error::invalid(if held {
                format!("label {label} is in none of the chosen slices (every {every})")
            } else {
                format!("label {label} is absent from the volume")
            }));
        }
        Ok(PolygonStack { axis, slices })
    }

    /// A stack of the one slice `index` of `grid` normal to `axis`; errors
    /// as [`contour_slice`].
    pub fn from_slice(grid: &Grid, axis: usize, index: usize, iso: f64) -> Result<Self> {
        let contours = contour_slice(grid, axis, index, iso)?;
        Ok(PolygonStack {
            axis,
            slices: vec![StackSlice {
                position: slice_position(grid, axis, index),
                contours,
            }],
        })
    }

    /// The axis the slices are normal to (0, 1, 2 = x, y, z).
    pub fn axis(&self) -> usize {
        self.axis
    }

    /// The slices in order.
    pub fn slices(&self) -> &[StackSlice] {
        &self.slices
    }

    /// Consumes the stack and returns its slices.
    pub fn into_slices(self) -> Vec<StackSlice> {
        self.slices
    }

    /// Totals of slices, closed and open contours and points.
    pub fn counts(&self) -> StackCounts {
        let mut c = StackCounts {
            slices: self.slices.len(),
            ..Default::default()
        };
        for line in self.slices.iter().flat_map(|s| &s.contours) {
            if line.closed {
                c.closed += 1;
            } else {
                c.open += 1;
            }
            c.points += line.points.len();
        }
        c
    }
}

/// World position of slice `i` along `axis`.
/// Slice `i` normal to `axis` of the indicator of a label (1 inside, 0
/// outside), with a border of one background sample in-plane: a grid of
/// one slice, `(ua, va, axis)` its frame, in the same world frame.
fn label_slice(
    grid: &Grid,
    (ua, va, axis): (usize, usize, usize),
    i: usize,
    is_label: &(impl Fn(f32) -> bool + Sync),
) -> Result<Grid> {
    let d = grid.dims();
    let (nu, nv) = (d[ua] + 2, d[va] + 2);
    let (mut dims, mut origin, spacing) = ([1; 3], grid.origin(), grid.spacing());
    (dims[ua], dims[va]) = (nu, nv);
    origin[ua] -= spacing[ua];
    origin[va] -= spacing[va];
    // The slice grid's own x-fastest layout.
    let stride = [1, dims[0], dims[0] * dims[1]];
    let mut values = crate::memory::try_vec(nu * nv, "label slice")?;
    for b in 0..d[va] {
        for a in 0..d[ua] {
            let mut at = [0; 3];
            (at[ua], at[va], at[axis]) = (a, b, i);
            if is_label(grid.values()[grid.index(at[0], at[1], at[2])]) {
                values[(a + 1) * stride[ua] + (b + 1) * stride[va]] = 1.0;
            }
        }
    }
    Grid::new(dims, origin, spacing, values)
}

fn slice_position(grid: &Grid, axis: usize, i: usize) -> f64 {
    grid.origin()[axis] + i as f64 * grid.spacing()[axis]
}
