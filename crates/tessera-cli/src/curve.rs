//! The `subdivide-curve` subcommand: polyline subdivision of a text file of
//! points.

use std::path::{Path, PathBuf};

use clap::ValueEnum;
use tessera::subdiv::{bspline_limit, subdivide_curve, CurveScheme, FOUR_POINT_TENSION};
use tessera::{Error, Result};

/// `--scheme`.
#[derive(Clone, Copy, ValueEnum)]
pub enum CurveSchemeName {
    /// Uniform cubic B-spline (approximating; open ends stay fixed).
    Bspline,
    /// The interpolating 4-point scheme (Dyn, Levin, Gregory).
    FourPoint,
}

#[derive(clap::Args)]
pub struct CurveArgs {
    /// Points, one per line, each the same number of whitespace-separated
    /// values (any dimension); `#` starts a comment.
    input: PathBuf,
    /// The curve scheme.
    #[arg(long, value_enum, default_value = "bspline")]
    scheme: CurveSchemeName,
    /// The 4-point scheme's tension w, 0 ≤ w < 1/4.
    #[arg(long, default_value_t = FOUR_POINT_TENSION)]
    tension: f64,
    /// Refinement levels.
    #[arg(long, default_value_t = 1)]
    levels: usize,
    /// The polyline is closed (its last point joins its first).
    #[arg(long)]
    closed: bool,
    /// Write the B-spline's limit positions of the refined points instead.
    #[arg(long)]
    limit: bool,
    /// The refined points, in the input's format, 17 significant digits.
    #[arg(short, long)]
    output: PathBuf,
}

/// The points of `path` and their number of components.
fn read_points(path: &Path) -> Result<(Vec<f64>, usize)> {
    let text = tessera::io::read_text(path)?;
    let (mut values, mut components) = (Vec::new(), 0);
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let row = line
            .split_whitespace()
            .enumerate()
            .map(|(k, t)| match t.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(Error::parse(format!(
                    "{}: line {}: value {} is {t:?}, expected a finite number",
                    path.display(),
                    n + 1,
                    k + 1
                ))),
            })
            .collect::<Result<Vec<_>>>()?;
        if components != 0 && row.len() != components {
            return Err(Error::parse(format!(
                "{}: line {}: {} values, the first point has {components}",
                path.display(),
                n + 1,
                row.len()
            )));
        }
        components = row.len();
        values.extend(row);
    }
    if components == 0 {
        return Err(Error::parse(format!("{}: no points", path.display())));
    }
    Ok((values, components))
}

/// Runs `tessera subdivide-curve`.
pub fn run(args: &CurveArgs) -> Result<()> {
    let (points, components) = read_points(&args.input)?;
    let scheme = match args.scheme {
        CurveSchemeName::Bspline => CurveScheme::BSpline,
        CurveSchemeName::FourPoint => CurveScheme::FourPoint(args.tension),
    };
    if args.limit && !matches!(scheme, CurveScheme::BSpline) {
        return Err(Error::invalid(
            "--limit needs --scheme bspline (the 4-point scheme interpolates)",
        ));
    }
    let mut out = subdivide_curve(&points, components, args.closed, scheme, args.levels)?;
    if args.limit {
        out = bspline_limit(&out, components, args.closed)?;
    }
    let mut text = String::with_capacity(out.len() * 25);
    for p in out.chunks_exact(components) {
        let row: Vec<String> = p.iter().map(|x| format!("{x:.16e}")).collect();
        text += &row.join(" ");
        text.push('\n');
    }
    std::fs::write(&args.output, text).map_err(|e| Error::io_at(&args.output, e))?;
    println!(
        "wrote {}: {} points of {components} values from {} ({} levels, {})",
        args.output.display(),
        out.len() / components,
        points.len() / components,
        args.levels,
        if args.closed { "closed" } else { "open" }
    );
    Ok(())
}
