//! The wgpu renderer (docs/render-gpu.md): a headless [`Gpu`], volumes
//! uploaded as 3D textures ([`GpuVolume`]), ray casting in a WGSL compute
//! shader ([`render_volume`]) and a depth-tested mesh pipeline
//! ([`render_mesh`]) whose per-pixel ray distances stop the volume's rays,
//! and slice planes coloured by the transfer function ([`render_slice`]).
//!
//! It follows the conventions of [`crate::render`] exactly, so that its
//! images match the CPU reference renderer's.

mod bricks;
mod device;
mod mesh;
mod raycast;
mod slice;
mod volume;

pub use device::Gpu;
pub use mesh::render_mesh;
pub use raycast::{render_volume, render_volume_over};
pub use slice::render_slice;
pub use volume::GpuVolume;

use crate::error::ErrorKind;
use crate::{Error, Result};

/// A buffer initialised with `contents` (little-endian bytes, as WGSL
/// reads them).
fn buffer_with(
    device: &wgpu::Device,
    label: &str,
    contents: &[u8],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    use wgpu::util::DeviceExt;
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents,
        usage,
    })
}

/// The little-endian bytes of `values`, for a storage buffer.
/// A bind group of `layout` binding `resources` in order: the first at
/// binding 0.
fn bind_group<'a>(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    resources: impl IntoIterator<Item = wgpu::BindingResource<'a>>,
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = (0..)
        .zip(resources)
        .map(|(binding, resource)| wgpu::BindGroupEntry { binding, resource })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries,
    })
}

/// A compute shader's uniform buffer.
fn uniform_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

fn texture_entry(
    binding: u32,
    dimension: wgpu::TextureViewDimension,
    filterable: bool,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable },
            view_dimension: dimension,
            multisampled: false,
        },
        count: None,
    }
}

fn storage_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only: true },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

fn output_entry(binding: u32, format: wgpu::TextureFormat) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::StorageTexture {
            access: wgpu::StorageTextureAccess::WriteOnly,
            format,
            view_dimension: wgpu::TextureViewDimension::D2,
        },
        count: None,
    }
}

fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// A `width` × `height` 2D texture of one mip level and sample, for a
/// pass's output (`usage`: how the pass writes it, plus the readback copy).
fn image_texture(
    device: &wgpu::Device,
    label: &str,
    (width, height): (usize, usize),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: width as u32,
            height: height as u32,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: usage | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// A WGSL shader module and the pipeline layout of its one bind group.
fn shader(
    device: &wgpu::Device,
    label: &str,
    source: &'static str,
    layout: &wgpu::BindGroupLayout,
) -> (wgpu::ShaderModule, wgpu::PipelineLayout) {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    (module, pipeline_layout)
}

/// The f16 bits nearest to `x` (round to nearest even; overflow to ±inf).
fn f16_bits(x: f32) -> u16 {
    let b = x.to_bits();
    let sign = ((b >> 16) & 0x8000) as u16;
    let exp = ((b >> 23) & 0xff) as i32;
    let man = b & 0x7f_ffff;
    if exp == 0xff {
        return sign | 0x7c00 | if man != 0 { 0x200 } else { 0 };
    }
    let e = exp - 127 + 15;
    if e >= 0x1f {
        return sign | 0x7c00;
    }
    // Mantissa with the implicit bit, shifted to 10 bits (more for subnormals).
    let (m, shift) = if e <= 0 {
        if e < -10 {
            return sign;
        }
        (man | 0x80_0000, (14 - e) as u32)
    } else {
        (man, 13)
    };
    let half = 1u32 << (shift - 1);
    let rest = m & ((1 << shift) - 1);
    let mut out = m >> shift;
    if rest > half || (rest == half && out & 1 == 1) {
        out += 1;
    }
    let bits = if e <= 0 {
        out
    } else {
        ((e as u32) << 10) + out
    };
    sign | bits as u16
}

/// A filterable float format for `channels` (1 or 4) components: 32-bit
/// where the device filters it, else 16-bit.
fn float_format(gpu: &Gpu, channels: usize) -> wgpu::TextureFormat {
    match (channels, gpu.float32_filterable()) {
        (1, true) => wgpu::TextureFormat::R32Float,
        (1, false) => wgpu::TextureFormat::R16Float,
        (_, true) => wgpu::TextureFormat::Rgba32Float,
        (_, false) => wgpu::TextureFormat::Rgba16Float,
    }
}

/// The bytes of f32 `values` in `format` (a 32- or 16-bit float format).
fn float_bytes(values: &[f32], format: wgpu::TextureFormat) -> Vec<u8> {
    match format {
        wgpu::TextureFormat::R32Float | wgpu::TextureFormat::Rgba32Float => {
            values.iter().flat_map(|v| v.to_le_bytes()).collect()
        }
        _ => values
            .iter()
            .flat_map(|&v| f16_bits(v).to_le_bytes())
            .collect(),
    }
}

/// Creates a texture of `size` in `format` holding `bytes` (rows of
/// `size.width` texels, tightly packed).
fn texture_with_data(
    gpu: &Gpu,
    label: &str,
    dimension: wgpu::TextureDimension,
    size: wgpu::Extent3d,
    format: wgpu::TextureFormat,
    bytes: &[u8],
) -> wgpu::Texture {
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let texel = format.block_copy_size(None).unwrap_or(4);
    gpu.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(size.width * texel),
            rows_per_image: Some(size.height),
        },
        size,
    );
    texture
}

/// Checks an image size against the device's 2D texture limit.
fn check_image_size(gpu: &Gpu, width: usize, height: usize) -> Result<()> {
    let max = gpu.limits().max_texture_dimension_2d as usize;
    if width > max || height > max {
        return Err(Error::invalid(format!(
            "image of {width} x {height} pixels exceeds the device's 2D texture limit {max}"
        )));
    }
    Ok(())
}

/// Submits `encoder` and reads back an RGBA `color` texture and an R
/// `distance` texture of `w` × `h` f32 texels (or u32 texels holding f32
/// bits): the image and each pixel's ray distance (negative texels,
/// "nothing here", become infinite).
fn read_image_and_distances(
    gpu: &Gpu,
    encoder: wgpu::CommandEncoder,
    color: &wgpu::Texture,
    distance: &wgpu::Texture,
    w: usize,
    h: usize,
) -> Result<(crate::render::Image, Vec<f32>)> {
    let mut out = submit_and_read(
        gpu,
        encoder,
        &[(color, 4), (distance, 1)],
        w as u32,
        h as u32,
    )?;
    let distances = out
        .pop()
        .unwrap_or_default()
        .into_iter()
        .map(|t| if t < 0.0 { f32::INFINITY } else { t })
        .collect();
    let rgba = out.pop().unwrap_or_default();
    let image = crate::render::Image {
        width: w,
        height: h,
        rgba,
    };
    Ok((image, distances))
}

/// Encodes copies of the 2D textures (1 or 4 channels of 32-bit floats, or
/// of 32-bit unsigned integers holding f32 bits) into row-padded buffers
/// (rows of a multiple of 256 bytes), submits `encoder`, waits, and returns
/// each texture's texels as f32, rows packed.
fn submit_and_read(
    gpu: &Gpu,
    mut encoder: wgpu::CommandEncoder,
    textures: &[(&wgpu::Texture, u32)],
    width: u32,
    height: u32,
) -> Result<Vec<Vec<f32>>> {
    let buffers: Vec<(wgpu::Buffer, u32, u32)> = textures
        .iter()
        .map(|&(texture, channels)| {
            let row = width * channels * 4;
            let padded = row.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
            let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: u64::from(padded) * u64::from(height),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            encoder.copy_texture_to_buffer(
                texture.as_image_copy(),
                wgpu::TexelCopyBufferInfo {
                    buffer: &buffer,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(padded),
                        rows_per_image: Some(height),
                    },
                },
                wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
            );
            (buffer, row, padded)
        })
        .collect();
    gpu.queue.submit([encoder.finish()]);
    for (buffer, _, _) in &buffers {
        buffer.slice(..).map_async(wgpu::MapMode::Read, |_| ());
    }
    gpu.wait()?;
    buffers
        .iter()
        .map(|(buffer, row, padded)| {
            let view = buffer.slice(..).get_mapped_range().map_err(|e| {
                Error::new(ErrorKind::Internal, format!("reading the image back: {e}"))
            })?;
            let mut out = Vec::with_capacity((row / 4 * height) as usize);
            for r in 0..height as usize {
                let start = r * *padded as usize;
                let bytes = &view[start..start + *row as usize];
                out.extend(
                    bytes
                        .chunks_exact(4)
                        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])),
                );
            }
            Ok(out)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::f16_bits;

    #[test]
    fn half_precision_bits() {
        assert_eq!(f16_bits(1.0), 0x3c00);
        assert_eq!(f16_bits(-2.0), 0xc000);
        assert_eq!(f16_bits(65504.0), 0x7bff);
        assert_eq!(f16_bits(1e6), 0x7c00);
        assert_eq!(f16_bits(2049.0), 0x6800); // ties to even: 2048
        assert_eq!(f16_bits(5.960_464_5e-8), 0x0001); // smallest subnormal
        assert_eq!(f16_bits(0.0), 0);
    }
}
