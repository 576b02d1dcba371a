//! Gradient operators on a grid's vertices, in world units (per unit length).
//!
//! Every operator is a 3×3×3 stencil: the difference s[+1] − s[−1] along the
//! derivative axis, smoothed across it by a 3×3 mask, scaled by
//! 1 / (2 · mask sum · spacing) so that a linear ramp gives its exact slope:
//!
//! | operator | mask centre, edge, corner | sum | factor |
//! | --- | --- | --- | --- |
//! | central differences | 1, 0, 0 | 1 | 1/2 |
//! | Sobel 1/44 | 6, 3, 1 | 22 | 1/44 |
//! | Sobel 1/32 ([1 2 1]⊗[1 2 1]) | 4, 2, 1 | 16 | 1/32 |
//! | `vtkImageSobel3D` | 2, 1, 0.586 | 8.344 | 0.060445 (VTK's constant) |
//! | cubic B-spline derivative | 16, 4, 1 on the coefficients | 36 | 1/72 |
//!
//! VTK's Sobel factor is not 1/(2·8.344) = 0.059923: its gradients are
//! 0.060445 · 16.688 = 1.00871 times the slope of a ramp (0.87 % too large),
//! and its mask 2 : 1 : 0.586 is not proportional to 6 : 3 : 1.
//!
//! The B-spline operator differentiates the interpolating cubic B-spline at the
//! vertices: β₃′(±1) = ∓½ along the axis, β₃(0) = ⅔ and β₃(±1) = ⅙ across it,
//! applied to the prefiltered coefficients (mirror border, as in
//! [`crate::recon`]), which is the 16 : 4 : 1 mask above. Keys' cubic h(x; v)
//! has h(0) = 1, h(±1) = 0 and h′(±1) = ±v, so its gradient at a vertex is
//! −v·(s[i+1] − s[i−1]): for Catmull-Rom (v = −½) exactly the central difference.
//!
//! `vtkImageGradient` with HandleBoundaries repeats the edge sample and still
//! divides by 2h, i.e. central differences with [`Border::Clamp`].

use rayon::prelude::*;

use super::stencil::{self, Stencil};
use super::Border;
use crate::grid::{sample_buffer, Grid};
use crate::progress::Callback;
use crate::recon::prefilter::bspline_coefficients;
use crate::{parallel, Error, Result};

/// A gradient operator (see the module documentation for the weights).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GradientOperator {
    /// (s[i+1] − s[i−1]) / 2h; `vtkImageGradient` with [`Border::Clamp`].
    CentralDifference,
    /// 3×3×3 Sobel, cross mask [1 3 1; 3 6 3; 1 3 1], normalised by 1/44.
    Sobel44,
    /// 3×3×3 Sobel, cross mask [1 2 1]⊗[1 2 1], normalised by 1/32.
    Sobel32,
    /// `vtkImageSobel3D`'s weights and scale (0.87 % above the true slope).
    VtkSobel,
    /// The derivative of the interpolating cubic B-spline at the vertices.
    BSpline,
}

impl GradientOperator {
    fn stencil(self) -> Stencil {
        let (centre, edge, corner, scale) = match self {
            GradientOperator::CentralDifference => (1.0, 0.0, 0.0, 0.5),
            GradientOperator::Sobel44 => (6.0, 3.0, 1.0, 1.0 / 44.0),
            GradientOperator::Sobel32 => (4.0, 2.0, 1.0, 1.0 / 32.0),
            GradientOperator::VtkSobel => (2.0, 1.0, 0.586, 0.060445),
            GradientOperator::BSpline => (16.0, 4.0, 1.0, 1.0 / 72.0),
        };
        Stencil {
            centre,
            edge,
            corner,
            scale,
        }
    }
}

/// The gradient at every vertex of `grid`, x-fastest, in value units per world
/// unit. `border` gives the samples beyond the border (not `Renormalize`);
/// [`GradientOperator::BSpline`] always mirrors. Along an axis with one sample
/// the component is 0. `progress` sees one unit per z-slice.
pub fn gradient(
    grid: &Grid,
    operator: GradientOperator,
    border: Border,
    progress: Option<Callback<'_>>,
) -> Result<Vec<[f32; 3]>> {
    let mut out = Vec::new();
    out.try_reserve_exact(grid.len())
        .map_err(|_| Error::out_of_memory(format!("cannot allocate {} gradients", grid.len())))?;
    parallel::install(|| out.par_extend(rayon::iter::repeat_n([0.0; 3], grid.len())))?;
    gradient_into(grid, operator, border, &mut out, progress)?;
    Ok(out)
}

/// [`gradient`] into a caller buffer of at least `grid.len()` entries; only the
/// first `grid.len()` are written, and nothing on error (cancellation may
/// leave it partly written).
pub fn gradient_into(
    grid: &Grid,
    operator: GradientOperator,
    border: Border,
    out: &mut [[f32; 3]],
    progress: Option<Callback<'_>>,
) -> Result<()> {
    if border == Border::Renormalize {
        return Err(Error::invalid(
            "gradients take a clamp, mirror or constant border, not renormalize",
        ));
    }
    if out.len() < grid.len() {
        return Err(Error::invalid(format!(
            "gradient buffer holds {} vectors, the grid has {} samples",
            out.len(),
            grid.len()
        )));
    }
    let out = &mut out[..grid.len()];
    let st = operator.stencil();
    if operator == GradientOperator::BSpline {
        let coefficients = bspline_coefficients(grid)?;
        stencil::apply(
            coefficients.values(),
            grid.dims(),
            grid.spacing(),
            &st,
            Border::Mirror,
            out,
            progress,
        )
    } else {
        stencil::apply(
            grid.values(),
            grid.dims(),
            grid.spacing(),
            &st,
            border,
            out,
            progress,
        )
    }
}

/// |∇| at every vertex, as a float grid of the same geometry.
pub fn gradient_magnitude(
    grid: &Grid,
    operator: GradientOperator,
    border: Border,
    progress: Option<Callback<'_>>,
) -> Result<Grid> {
    let g = gradient(grid, operator, border, progress)?;
    let mut values = sample_buffer(grid.len())?;
    parallel::install(|| values.par_extend(rayon::iter::repeat_n(0.0, grid.len())))?;
    parallel::install(|| {
        values
            .par_chunks_mut(1 << 16)
            .zip(g.par_chunks(1 << 16))
            .for_each(|(m, g)| {
                for (m, v) in m.iter_mut().zip(g) {
                    *m = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                }
            })
    })?;
    Grid::new(grid.dims(), grid.origin(), grid.spacing(), values)
}
