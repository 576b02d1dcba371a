//! Every C enumeration of the ABI, in one place and each declared once: its
//! 32-bit type, its documented `TSR_*` constants and, where every constant
//! stands for one Rust value, the conversion from C, whose error names the
//! valid constants. The functions that take them live with their families.

use tessera::contour::AmbiguousFaces;
use tessera::filter::bilateral::BilateralMethod;
use tessera::filter::{GradientOperator, SigmaUnits};
use tessera::grid::{Reconstruction, ScalarType};
use tessera::io::nrrd::NrrdEncoding;
use tessera::io::Endian;
use tessera::recon::{Evaluation, Kernel};
use tessera::render::backend::Preference;
use tessera::render::{Filter, Gradients};
use tessera::subdiv::{Boundary, Creasing, LoopWeights, TriangleRule};
use tessera::tet::CellSplit;
use tessera::tiling::Orientation;

/// Declares `pub type $name = u32` (with `u32` in its place: plain `u32`
/// constants, for the older fields typed so), its constants, and with `=> $from_c` the
/// function `$from_c(value, what) -> Result<$rust>` over the constants' Rust
/// values (`what` is the phrase before the value in the error message, e.g.
/// "unknown scalar type").
macro_rules! c_enum {
    (
        u32 => $from_c:ident -> $rust:ty {
            $($(#[$vdoc:meta])* $c:ident = $v:literal => $r:expr),+ $(,)?
        }
    ) => {
        $($(#[$vdoc])* pub const $c: u32 = $v;)+

        /// The Rust value of the C constant `value`; `what` leads the error
        /// message.
        pub(crate) fn $from_c(value: u32, what: &str) -> tessera::Result<$rust> {
            $crate::enums::choose(value, what, [$((stringify!($c), $c, $r)),+])
        }
    };
    (
        $(#[$doc:meta])*
        $name:ident {
            $($(#[$vdoc:meta])* $c:ident = $v:literal),+ $(,)?
        }
    ) => {
        $(#[$doc])*
        #[allow(non_camel_case_types)]
        pub type $name = u32;
        $($(#[$vdoc])* pub const $c: $name = $v;)+
    };
    (
        $(#[$doc:meta])*
        $name:ident => $from_c:ident -> $rust:ty {
            $($(#[$vdoc:meta])* $c:ident = $v:literal => $r:expr),+ $(,)?
        }
    ) => {
        $crate::enums::c_enum! {
            $(#[$doc])*
            $name { $($(#[$vdoc])* $c = $v),+ }
        }

        /// The Rust value of the C constant `value`; `what` leads the error
        /// message.
        pub(crate) fn $from_c(value: $name, what: &str) -> tessera::Result<$rust> {
            $crate::enums::choose(value, what, [$((stringify!($c), $c, $r)),+])
        }
    };
}
pub(crate) use c_enum;

/// The value paired with `value` in `table` of (name, constant, value), or an
/// error "`what` `value` (expected …)" naming the constants.
pub(crate) fn choose<T, const N: usize>(
    value: u32,
    what: &str,
    table: [(&str, u32, T); N],
) -> tessera::Result<T> {
    let names: Vec<&str> = table.iter().map(|(name, _, _)| *name).collect();
    let expected = match names.split_last() {
        Some((last, [])) => last.to_string(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    };
    table
        .into_iter()
        .find(|(_, c, _)| *c == value)
        .map(|(_, _, r)| r)
        .ok_or_else(|| tessera::Error::invalid(format!("{what} {value} (expected {expected})")))
}

c_enum! {
    /// How `tsr_grid_bilateral` evaluates the filter (a 32-bit value).
    tsr_bilateral_method => method_from_c -> BilateralMethod {
        /// The direct sum over the box of ceil(radius_factor·σ) voxels per axis,
        /// clipped to the domain (only existing samples contribute), in double.
        TSR_BILATERAL_BRUTE = 1 => BilateralMethod::Brute,
        /// The permutohedral lattice (Adams, Baek & Davis 2010) in the 4D space
        /// (x/σx, y/σy, z/σz, v/σr): a fast approximation of the untruncated
        /// filter.
        TSR_BILATERAL_LATTICE = 2 => BilateralMethod::Lattice,
    }
}

c_enum! {
    /// Values beyond the border of the volume (a 32-bit value).
    tsr_border {
        /// The filter's own default: `TSR_BORDER_RENORMALIZE` for the Gaussian
        /// (VTK's behaviour), `TSR_BORDER_CLAMP` for convolution and gradients.
        TSR_BORDER_DEFAULT = 0,
        /// Repeat the edge sample (vtkImageGradient, vtkImageSobel3D).
        TSR_BORDER_CLAMP = 1,
        /// Whole-sample mirror: s[−k] = s[k], s[n−1+k] = s[n−1−k].
        TSR_BORDER_MIRROR = 2,
        /// The constant `border_value`.
        TSR_BORDER_CONSTANT = 3,
        /// Drop taps beyond the border and rescale the others to the kernel's
        /// sum (vtkImageGaussianSmooth). Kernels with non-negative weights
        /// only; not for gradients.
        TSR_BORDER_RENORMALIZE = 4,
    }
}

c_enum! {
    /// Units of Gaussian σ (a 32-bit value).
    tsr_sigma_units => sigma_units_from_c -> SigmaUnits {
        /// σ in samples (VTK's convention).
        TSR_SIGMA_VOXELS = 1 => SigmaUnits::Voxels,
        /// σ in world units (divided by each axis's spacing).
        TSR_SIGMA_WORLD = 2 => SigmaUnits::World,
    }
}

c_enum! {
    /// Gradient operator (a 32-bit value). All give value units per world unit
    /// and the exact slope on a linear ramp, except `TSR_GRADIENT_VTK_SOBEL`.
    tsr_gradient_operator => operator_from_c -> GradientOperator {
        /// (s[i+1] − s[i−1]) / 2h; with `TSR_BORDER_CLAMP` identical to
        /// vtkImageGradient (HandleBoundaries on).
        TSR_GRADIENT_CENTRAL_DIFFERENCE = 1 => GradientOperator::CentralDifference,
        /// 3×3×3 Sobel: [−1 0 1] along the axis, [1 3 1; 3 6 3; 1 3 1] across,
        /// ÷ 44h.
        TSR_GRADIENT_SOBEL44 = 2 => GradientOperator::Sobel44,
        /// 3×3×3 Sobel: [−1 0 1] along the axis, [1 2 1]⊗[1 2 1] across, ÷ 32h.
        TSR_GRADIENT_SOBEL32 = 3 => GradientOperator::Sobel32,
        /// vtkImageSobel3D's weights: [−1 0 1] along, [0.586 1 0.586; 1 2 1;
        /// 0.586 1 0.586] across, × 0.060445/h: 1.00871 × the slope of a ramp.
        TSR_GRADIENT_VTK_SOBEL = 4 => GradientOperator::VtkSobel,
        /// Derivative of the interpolating cubic B-spline at the vertices
        /// (prefiltered coefficients, mirror border whatever the option says).
        TSR_GRADIENT_BSPLINE = 5 => GradientOperator::BSpline,
    }
}

c_enum! {
    /// Scalar type of grid samples (a 32-bit value).
    tsr_scalar_type => scalar_type_from_c -> ScalarType {
        /// uint8_t samples.
        TSR_SCALAR_U8 = 1 => ScalarType::U8,
        /// uint16_t samples.
        TSR_SCALAR_U16 = 2 => ScalarType::U16,
        /// int16_t samples.
        TSR_SCALAR_I16 = 3 => ScalarType::I16,
        /// float samples.
        TSR_SCALAR_F32 = 4 => ScalarType::F32,
    }
}

c_enum! {
    /// Reconstruction used between samples (a 32-bit value).
    tsr_reconstruction => reconstruction_from_c -> Reconstruction {
        /// The nearest sample (ties at α = ½ go to the higher index); gradient 0.
        TSR_RECON_NEAREST = 1 => Reconstruction::Nearest,
        /// Trilinear interpolation; the gradient is that of the trilinear interpolant.
        TSR_RECON_LINEAR = 2 => Reconstruction::Linear,
    }
}

c_enum! {
    /// Behaviour at points outside the grid's closed domain (a 32-bit value).
    tsr_outside {
        /// Clamp the point to the domain (border samples repeat outward); gradient components along
        /// clamped axes are 0.
        TSR_OUTSIDE_CLAMP = 1,
        /// Return `outside_value` with a zero gradient.
        TSR_OUTSIDE_CONSTANT = 2,
        /// Return NaN (value and gradient) and flag the point as outside.
        TSR_OUTSIDE_REPORT = 3,
    }
}

c_enum! {
    /// Byte order of multi-byte samples in a file (a 32-bit value).
    tsr_endian => endian_from_c -> Endian {
        /// Least significant byte first (x86, ARM).
        TSR_ENDIAN_LITTLE = 1 => Endian::Little,
        /// Most significant byte first.
        TSR_ENDIAN_BIG = 2 => Endian::Big,
    }
}

c_enum! {
    /// NRRD data encoding (a 32-bit value).
    tsr_nrrd_encoding => encoding_from_c -> NrrdEncoding {
        /// Uncompressed binary samples.
        TSR_NRRD_RAW = 1 => NrrdEncoding::Raw,
        /// gzip-compressed binary samples.
        TSR_NRRD_GZIP = 2 => NrrdEncoding::Gzip,
        /// Whitespace-separated decimal text.
        TSR_NRRD_ASCII = 3 => NrrdEncoding::Ascii,
    }
}

c_enum! {
    u32 => ambiguous_faces_from_c -> AmbiguousFaces {
        /// `tsr_isosurface_options.ambiguous_faces`: the asymptotic decider.
        TSR_AMBIGUOUS_DECIDER = 0 => AmbiguousFaces::Decider,
        /// `tsr_isosurface_options.ambiguous_faces`: always join the above
        /// corners.
        TSR_AMBIGUOUS_JOIN_ABOVE = 1 => AmbiguousFaces::JoinAbove,
        /// `tsr_isosurface_options.ambiguous_faces`: always separate them (the
        /// connectivity of VTK's case table).
        TSR_AMBIGUOUS_SEPARATE_ABOVE = 2 => AmbiguousFaces::SeparateAbove,
        /// `tsr_isosurface_options.ambiguous_faces`: VTK's surface, triangle
        /// for triangle (its case table, as measured on VTK 9.1; a sample
        /// equal to iso is inside).
        TSR_AMBIGUOUS_VTK = 3 => AmbiguousFaces::Vtk,
    }
}

c_enum! {
    /// Kernel family (a 32-bit value).
    tsr_kernel_type {
        /// Nearest sample (ties go up); derivatives 0.
        TSR_KERNEL_NEAREST = 1,
        /// Linear (tent); trilinear in 3D.
        TSR_KERNEL_LINEAR = 2,
        /// Keys' interpolating cubic h(x; v), parameter `v` (−0.5:
        /// Catmull-Rom).
        TSR_KERNEL_KEYS = 3,
        /// Mitchell–Netravali BC-spline, parameters `b`, `c`.
        TSR_KERNEL_BC = 4,
        /// Cubic B-spline on prefiltered coefficients: interpolates the
        /// samples; C².
        TSR_KERNEL_INTERPOLATING_BSPLINE = 5,
    }
}

c_enum! {
    /// Named kernels for `tsr_kernel_preset` (a 32-bit value).
    tsr_preset => preset_from_c -> Kernel {
        /// Keys v = −0.5, i.e. BC (0, 0.5): what VTK's cubic interpolation
        /// uses.
        TSR_PRESET_CATMULL_ROM = 1 => Kernel::CATMULL_ROM,
        /// The approximating cubic B-spline, BC (1, 0).
        TSR_PRESET_B_SPLINE = 2 => Kernel::B_SPLINE,
        /// The notch filter, BC (1.5, −0.25).
        TSR_PRESET_NOTCH = 3 => Kernel::NOTCH,
        /// Mitchell–Netravali's BC (1/3, 1/3).
        TSR_PRESET_MITCHELL = 4 => Kernel::MITCHELL,
        /// The interpolating cubic B-spline.
        TSR_PRESET_INTERPOLATING_BSPLINE = 5 => Kernel::InterpolatingBSpline,
        /// Trilinear.
        TSR_PRESET_LINEAR = 6 => Kernel::Linear,
        /// Nearest.
        TSR_PRESET_NEAREST = 7 => Kernel::Nearest,
    }
}

c_enum! {
    /// How cubic sums are evaluated (a 32-bit value).
    tsr_evaluation => evaluation_from_c -> Evaluation {
        /// The direct sum over all 4ⁿ taps.
        TSR_EVAL_DIRECT = 1 => Evaluation::Direct,
        /// Weighted linear fetches (Sigg & Hadwiger; Ruijters et al.): 2 per
        /// axis where both weight pairs keep one sign, else 3 or 4; always
        /// exact.
        TSR_EVAL_LINEAR_FETCH = 2 => Evaluation::LinearFetch,
        /// Always 2 fetches per axis with offsets clamped to [0, 1], as texture
        /// hardware does: exact for B-spline and notch, wrong for
        /// Catmull-Rom/Mitchell.
        TSR_EVAL_TWO_FETCHES_PER_AXIS = 3 => Evaluation::TwoFetchesPerAxis,
    }
}

c_enum! {
    /// Which backend `tsr_renderer_create` picks (a 32-bit value).
    tsr_render_backend => backend_from_c -> Preference {
        /// The GPU backend when it is available and a device exists; otherwise
        /// the CPU reference renderer, with a notice (`tsr_renderer_notice`).
        TSR_RENDER_BACKEND_AUTO = 1 => Preference::Auto,
        /// The GPU backend, or `TSR_ERROR_NO_DEVICE` when none is available.
        TSR_RENDER_BACKEND_GPU = 2 => Preference::Gpu,
        /// The CPU reference renderer (exact, deterministic, parallel on
        /// Tessera's pool).
        TSR_RENDER_BACKEND_CPU = 3 => Preference::Cpu,
    }
}

c_enum! {
    /// How a camera projects (a 32-bit value).
    tsr_projection {
        /// A pinhole at the eye with vertical field of view `fov_y_degrees`.
        TSR_PROJECTION_PERSPECTIVE = 1,
        /// Parallel rays; the image spans `ortho_height` world units
        /// vertically.
        TSR_PROJECTION_ORTHOGRAPHIC = 2,
    }
}

c_enum! {
    /// What a volume ray computes (a 32-bit value).
    tsr_render_mode {
        /// Direct volume rendering: front-to-back compositing of the transfer
        /// function's colours.
        TSR_RENDER_MODE_DVR = 1,
        /// Maximum-intensity projection: the transfer function at the largest
        /// sample.
        TSR_RENDER_MODE_MIP = 2,
        /// The first crossing of `isovalue`, refined by bisection, shaded,
        /// opaque.
        TSR_RENDER_MODE_ISO = 3,
    }
}

c_enum! {
    /// The volume's reconstruction filter (a 32-bit value).
    tsr_render_filter => filter_from_c -> Filter {
        /// Trilinear.
        TSR_RENDER_FILTER_LINEAR = 1 => Filter::Linear,
        /// Interpolating cubic B-spline (on prefiltered coefficients).
        TSR_RENDER_FILTER_CUBIC_BSPLINE = 2 => Filter::CubicBSpline,
        /// Catmull–Rom (Keys, a = −½).
        TSR_RENDER_FILTER_CATMULL_ROM = 3 => Filter::CatmullRom,
    }
}

c_enum! {
    /// Where shading gradients come from (a 32-bit value).
    tsr_render_gradients => gradients_from_c -> Gradients {
        /// The reconstruction filter's derivative at each sample.
        TSR_RENDER_GRADIENTS_ON_THE_FLY = 1 => Gradients::OnTheFly,
        /// Central differences on the grid, reconstructed with the filter.
        TSR_RENDER_GRADIENTS_PRECOMPUTED = 2 => Gradients::Precomputed,
    }
}

c_enum! {
    u32 => boundary_from_c -> Boundary {
        /// `tsr_subdiv_options.boundary`: boundary edges sharp, valence-2
        /// corners smooth along the boundary.
        TSR_BOUNDARY_EDGE_ONLY = 0 => Boundary::EdgeOnly,
        /// `tsr_subdiv_options.boundary`: valence-2 corners sharp as well.
        TSR_BOUNDARY_EDGE_AND_CORNER = 1 => Boundary::EdgeAndCorner,
        /// `tsr_subdiv_options.boundary`: no boundary surface; the faces at
        /// vertices on boundary edges not tagged infinitely sharp are holes.
        TSR_BOUNDARY_NONE = 2 => Boundary::None,
    }
}

c_enum! {
    u32 => triangles_from_c -> TriangleRule {
        /// `tsr_subdiv_options.triangles`: the plain Catmark rules.
        TSR_TRIANGLES_CATMARK = 0 => TriangleRule::Catmark,
        /// `tsr_subdiv_options.triangles`: smoother edge weights next to
        /// triangles.
        TSR_TRIANGLES_SMOOTH = 1 => TriangleRule::Smooth,
    }
}

c_enum! {
    u32 => creasing_from_c -> Creasing {
        /// `tsr_subdiv_options.creasing`: semi-sharp creases lose one per
        /// level.
        TSR_CREASING_UNIFORM = 0 => Creasing::Uniform,
        /// `tsr_subdiv_options.creasing`: Chaikin's rule, sharpness averaged
        /// along crease chains.
        TSR_CREASING_CHAIKIN = 1 => Creasing::Chaikin,
    }
}

c_enum! {
    u32 => loop_weights_from_c -> LoopWeights {
        /// `tsr_subdiv_options.loop_weights`: β(n) = (5/8 − (3/8 + ¼ cos
        /// 2π/n)²)/n.
        TSR_LOOP_WEIGHTS_LOOP = 0 => LoopWeights::Loop,
        /// `tsr_subdiv_options.loop_weights`: Warren's β(n) = 3/(8n) (3/16 at
        /// n = 3).
        TSR_LOOP_WEIGHTS_WARREN = 1 => LoopWeights::Warren,
    }
}

c_enum! {
    /// How grid cells are split into tets (a 32-bit value).
    tsr_cell_split => cell_split_from_c -> CellSplit {
        /// 5 tets per cell: a central tet and 4 corners, mirrored in a
        /// checkerboard so neighbouring cells share face diagonals.
        TSR_CELL_SPLIT_FIVE = 5 => CellSplit::Five,
        /// 6 tets per cell around the diagonal from vertex (i,j,k) to
        /// (i+1,j+1,k+1).
        TSR_CELL_SPLIT_SIX = 6 => CellSplit::Six,
    }
}

c_enum! {
    u32 => orientation_from_c -> Orientation {
        /// `tsr_tile_options.orientation`: the contours' winding must agree
        /// with their nesting (outer boundaries counter-clockwise, holes
        /// clockwise), as marching squares writes them.
        TSR_TILE_ORIENTATION_CHECKED = 0 => Orientation::Checked,
        /// `tsr_tile_options.orientation`: the nesting alone decides; a
        /// contour whose winding disagrees is reversed (unoriented sources).
        TSR_TILE_ORIENTATION_FROM_NESTING = 1 => Orientation::FromNesting,
    }
}
