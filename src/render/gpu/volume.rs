//! Volumes as 3D textures in a filterable format chosen from the grid's
//! scalar type, so that integer CT and MRI values survive the upload.

use super::bricks::Bricks;
use super::{float_bytes, float_format, texture_with_data, Gpu};
use crate::grid::{Grid, ScalarType};
use crate::recon::prefilter::{bspline_coefficients, mirror_index};
use crate::render::{gradient_components, Filter, Gradients};
use crate::{Error, Result};

/// A grid uploaded for ray casting with one filter.
///
/// The texture holds the samples (or, for [`Filter::CubicBSpline`], their
/// interpolating B-spline coefficients with a mirrored border); the shader maps a texel `x`
/// back to the scalar `x · scale + offset`. The precomputed gradients
/// (central differences, world units, clamped border) are uploaded only
/// when asked for, reconstructed with the same filter.
pub struct GpuVolume {
    pub(super) texture: wgpu::Texture,
    pub(super) gradients: Option<wgpu::Texture>,
    pub(super) format: wgpu::TextureFormat,
    pub(super) scale: f32,
    pub(super) filter: Filter,
    pub(super) dims: [usize; 3],
    /// The value ranges for empty-space skipping; none for Catmull-Rom,
    /// whose negative weights overshoot its texels' range.
    pub(super) bricks: Option<Bricks>,
    /// Where `texture` is R16Float (a device without filterable 32-bit
    /// floats, e.g. Mesa's GL) for the linear filter or the B-spline: the
    /// same texels as R32Float, which the shader's `textureLoad` footprints
    /// read exactly (loads need no filtering).
    pub(super) texels: Option<wgpu::Texture>,
}

impl GpuVolume {
    /// Uploads `grid` for `filter`, with precomputed gradients when
    /// `gradients` is [`Gradients::Precomputed`].
    ///
    /// Formats: u8 → R8Unorm; u16 → R16Unorm and i16 → R16Snorm where the
    /// device has `TEXTURE_FORMAT_16BIT_NORM`, else R32Float where it
    /// filters 32-bit floats, else an error (R16Float would round integers
    /// above 2048); f32 and B-spline coefficients → R32Float, else
    /// R16Float (about 3 significant digits), plus an R32Float copy for
    /// the shader's exact loads with the linear filter and the B-spline
    /// (no filtering needed). Errors: a dimension above
    /// the device's `max_texture_dimension_3d`, or a 16-bit integer volume
    /// on a device with neither 16-bit normalized nor filterable 32-bit
    /// float textures.
    pub fn new(gpu: &Gpu, grid: &Grid, filter: Filter, gradients: Gradients) -> Result<GpuVolume> {
        let dims = grid.dims();
        let max = gpu.limits().max_texture_dimension_3d as usize;
        if dims.iter().any(|&d| d > max) {
            return Err(Error::invalid(format!(
                "volume {}x{}x{} exceeds the device's 3D texture limit of {max} per axis \
                 (volumes are not split into bricks)",
                dims[0], dims[1], dims[2]
            )));
        }
        let bspline = filter == Filter::CubicBSpline;
        if bspline && dims.iter().any(|&d| d + 2 > max) {
            return Err(Error::invalid(format!(
                "volume {}x{}x{} with its B-spline border exceeds the device's 3D texture \
                 limit of {max} per axis",
                dims[0], dims[1], dims[2]
            )));
        }
        let padded;
        let (format, scale, bytes, bricks, floats) = if bspline {
            let c = bspline_coefficients(grid)?;
            let format = float_format(gpu, 1);
            padded = mirror_padded(c.values(), dims, 1);
            (
                format,
                1.0,
                float_bytes(&padded, format),
                Some(Bricks::new(c.values(), dims, 2)),
                &padded[..],
            )
        } else {
            let (format, scale, bytes) = encode(gpu, grid)?;
            let bricks = (filter == Filter::Linear).then(|| Bricks::new(grid.values(), dims, 1));
            (format, scale, bytes, bricks, grid.values())
        };
        let size = extent(texture_dims(dims, filter));
        let texture = gpu.scoped("uploading the volume", || {
            Ok(texture_with_data(
                gpu,
                "volume",
                wgpu::TextureDimension::D3,
                size,
                format,
                &bytes,
            ))
        })?;
        let texels = (format == wgpu::TextureFormat::R16Float && filter != Filter::CatmullRom)
            .then(|| {
                gpu.scoped("uploading the volume", || {
                    Ok(texture_with_data(
                        gpu,
                        "volume texels",
                        wgpu::TextureDimension::D3,
                        size,
                        wgpu::TextureFormat::R32Float,
                        &float_bytes(floats, wgpu::TextureFormat::R32Float),
                    ))
                })
            })
            .transpose()?;
        let gradients = match gradients {
            Gradients::OnTheFly => None,
            Gradients::Precomputed => Some(upload_gradients(gpu, grid, filter)?),
        };
        Ok(GpuVolume {
            texture,
            gradients,
            format,
            scale,
            filter,
            dims,
            bricks,
            texels,
        })
    }

    /// The texture format the samples were uploaded in (e.g. "R16Unorm").
    pub fn format_name(&self) -> String {
        format!("{:?}", self.format)
    }

    /// The filter the volume was uploaded for.
    pub fn filter(&self) -> Filter {
        self.filter
    }

    /// Whether precomputed gradients were uploaded.
    pub fn has_gradients(&self) -> bool {
        self.gradients.is_some()
    }
}

/// The texture's size for `filter`: B-spline coefficients carry a border
/// of one mirrored texel per side, so that the 8-fetch evaluation sees the
/// whole-sample mirror the prefilter assumes (c[−1] = c[1]) rather than a
/// clamped edge.
fn texture_dims(dims: [usize; 3], filter: Filter) -> [usize; 3] {
    match filter {
        Filter::CubicBSpline => dims.map(|d| d + 2),
        _ => dims,
    }
}

/// `values` (`channels` per voxel of a `dims` grid) with one mirrored
/// voxel added on each side of each axis.
fn mirror_padded(values: &[f32], dims: [usize; 3], channels: usize) -> Vec<f32> {
    let [px, py, pz] = dims.map(|d| d + 2);
    let source = |i: usize, n: usize| match n {
        1 => 0,
        _ => mirror_index(i as isize - 1, n),
    };
    let mut out = Vec::with_capacity(px * py * pz * channels);
    for k in 0..pz {
        let z = source(k, dims[2]);
        for j in 0..py {
            let y = source(j, dims[1]);
            for i in 0..px {
                let x = source(i, dims[0]);
                let at = ((z * dims[1] + y) * dims[0] + x) * channels;
                out.extend_from_slice(&values[at..at + channels]);
            }
        }
    }
    out
}

fn extent(dims: [usize; 3]) -> wgpu::Extent3d {
    wgpu::Extent3d {
        width: dims[0] as u32,
        height: dims[1] as u32,
        depth_or_array_layers: dims[2] as u32,
    }
}

/// The format, the texel-to-scalar scale and the texel bytes of `grid`.
fn encode(gpu: &Gpu, grid: &Grid) -> Result<(wgpu::TextureFormat, f32, Vec<u8>)> {
    let v = grid.values();
    let integer_16 = matches!(grid.scalar_type(), ScalarType::U16 | ScalarType::I16);
    if integer_16 && !gpu.norm16() && !gpu.float32_filterable() {
        return Err(Error::invalid(
            "16-bit integer volumes need R16Unorm/R16Snorm or filterable R32Float textures; \
             this device has neither (R16Float would round values above 2048)",
        ));
    }
    Ok(match grid.scalar_type() {
        ScalarType::U8 => (
            wgpu::TextureFormat::R8Unorm,
            255.0,
            v.iter().map(|&x| x as u8).collect(),
        ),
        ScalarType::U16 if gpu.norm16() => (
            wgpu::TextureFormat::R16Unorm,
            65535.0,
            v.iter().flat_map(|&x| (x as u16).to_le_bytes()).collect(),
        ),
        // snorm maps −32768 and −32767 both to −1: −32768 reads back as −32767.
        ScalarType::I16 if gpu.norm16() => (
            wgpu::TextureFormat::R16Snorm,
            32767.0,
            v.iter().flat_map(|&x| (x as i16).to_le_bytes()).collect(),
        ),
        _ => {
            let format = float_format(gpu, 1);
            (format, 1.0, float_bytes(v, format))
        }
    })
}

/// Central-difference gradients (world units, clamped border) as an RGBA
/// float texture, as B-spline coefficients per component for the cubic
/// B-spline filter.
fn upload_gradients(gpu: &Gpu, grid: &Grid, filter: Filter) -> Result<wgpu::Texture> {
    let mut rgba = vec![0.0f32; 4 * grid.len()];
    for (a, component) in gradient_components(grid)?.into_iter().enumerate() {
        let component = if filter == Filter::CubicBSpline {
            let c = Grid::new(grid.dims(), grid.origin(), grid.spacing(), component)?;
            bspline_coefficients(&c)?.into_values()
        } else {
            component
        };
        for (k, x) in component.into_iter().enumerate() {
            rgba[4 * k + a] = x;
        }
    }
    let format = float_format(gpu, 4);
    let rgba = match filter {
        Filter::CubicBSpline => mirror_padded(&rgba, grid.dims(), 4),
        _ => rgba,
    };
    let bytes = float_bytes(&rgba, format);
    gpu.scoped("uploading the gradients", || {
        Ok(texture_with_data(
            gpu,
            "gradients",
            wgpu::TextureDimension::D3,
            extent(texture_dims(grid.dims(), filter)),
            format,
            &bytes,
        ))
    })
}
