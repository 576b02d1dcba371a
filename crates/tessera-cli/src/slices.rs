//! The `slices` subcommand: marching-squares contours of a volume's slices.

use std::path::Path;

use clap::ValueEnum;
use tessera::contour::PolygonStack;
use tessera::grid::Grid;
use tessera::io::{self, polygon_stack};
use tessera::progress::Callback;
use tessera::Result;

/// A slice axis on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum AxisName {
    X,
    Y,
    Z,
}

impl AxisName {
    fn index(self) -> usize {
        self as usize
    }
}

/// Contours every slice of `grid` normal to `axis` (or only `index`) at
/// `iso`, reporting the slices of a whole stack to `progress`.
pub fn contours(
    grid: &Grid,
    axis: AxisName,
    iso: f64,
    index: Option<usize>,
    progress: Option<Callback<'_>>,
) -> Result<PolygonStack> {
    match index {
        Some(i) => PolygonStack::from_slice(grid, axis.index(), i, iso),
        None => PolygonStack::from_grid_with_progress(grid, axis.index(), iso, progress),
    }
}

/// One line: slices, closed and open contours, points.
pub fn summary(stack: &PolygonStack) -> String {
    let c = stack.counts();
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    format!(
        "{}, {} ({} closed, {} open), {}",
        plural(c.slices, "slice"),
        plural(c.closed + c.open, "contour"),
        c.closed,
        c.open,
        plural(c.points, "point")
    )
}

/// Reads `input`, contours it and writes `output` (the polygon-stack text
/// format); returns the summary line.
pub fn run(
    input: &Path,
    axis: AxisName,
    iso: f64,
    index: Option<usize>,
    output: &Path,
) -> Result<String> {
    let grid = io::read_grid(input)?;
    let bar = crate::progress_bar("slices");
    let stack = contours(&grid, axis, iso, index, Some(&bar))?;
    polygon_stack::write(output, &stack)?;
    Ok(format!("wrote {}: {}\n", output.display(), summary(&stack)))
}
