//! Slice planes through the volume in a compute shader
//! (`shaders/slice.wgsl`), one invocation per pixel in 8 × 8 workgroups,
//! with the conventions of [`crate::render::cpu::render_slice`].

use super::{
    bind_group, check_image_size, output_entry, storage_entry, submit_and_read, texture_entry,
    uniform_entry, Gpu, GpuVolume,
};
use crate::grid::Grid;
use crate::render::{Filter, Image, TransferFunction, VolumeRender};
use crate::{Error, Result};

/// The compute pipeline and its bind group layout, built once per [`Gpu`].
pub(crate) struct SlicePipeline {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

impl SlicePipeline {
    pub(crate) fn new(device: &wgpu::Device) -> SlicePipeline {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("slice"),
            entries: &[
                uniform_entry(0),
                // Texel loads only, so any float format binds.
                texture_entry(1, wgpu::TextureViewDimension::D3, false),
                storage_entry(2),
                output_entry(3, wgpu::TextureFormat::Rgba32Float),
            ],
        });
        let (module, pipeline_layout) = super::shader(
            device,
            "slice.wgsl",
            concat!(
                include_str!("../../../shaders/camera.wgsl"),
                include_str!("../../../shaders/slice.wgsl")
            ),
            &layout,
        );
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("slice"),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            cache: None,
        });
        SlicePipeline { layout, pipeline }
    }
}

/// [`crate::render::cpu::render_slice`] on the GPU: the plane through
/// `plane_point` with normal `plane_normal` (world units, any length > 0)
/// through `grid`, uploaded as `volume`, coloured by `params.tf` with
/// `params.filter` (precomputed gradients are not needed). Errors: invalid
/// parameters or transfer function, a degenerate plane, a volume uploaded
/// from another grid or for another filter, an image or table beyond the
/// device's limits, a device error.
pub fn render_slice(
    gpu: &Gpu,
    volume: &GpuVolume,
    grid: &Grid,
    params: &VolumeRender,
    plane_point: [f64; 3],
    plane_normal: [f64; 3],
) -> Result<Image> {
    let frame = params.validate()?;
    TransferFunction::new(params.tf.rgba.clone(), params.tf.range)?;
    let len = plane_normal.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(len > 0.0 && len.is_finite()) || plane_point.iter().any(|x| !x.is_finite()) {
        return Err(Error::invalid(
            "slice plane needs a finite point and a finite, non-zero normal",
        ));
    }
    let (w, h) = (params.width, params.height);
    check_image_size(gpu, w, h)?;
    if volume.dims != grid.dims() || volume.filter != params.filter {
        return Err(Error::invalid(format!(
            "the volume was uploaded from a {:?} grid for the {:?} filter, the slice asks for \
             a {:?} grid and {:?}",
            volume.dims,
            volume.filter,
            grid.dims(),
            params.filter
        )));
    }
    let limit = gpu.limits().max_storage_buffer_binding_size as usize;
    if params.tf.rgba.len().saturating_mul(16) > limit {
        return Err(Error::invalid(format!(
            "transfer function of {} entries exceeds the device's buffer limit of {limit} bytes",
            params.tf.rgba.len()
        )));
    }
    let f = |v: [f64; 3], w: f64| [v[0] as f32, v[1] as f32, v[2] as f32, w as f32];
    let [lo, hi] = grid.bounds();
    let filter = match params.filter {
        Filter::Linear => 0u32,
        Filter::CubicBSpline => 1,
        Filter::CatmullRom => 2,
    };
    let vectors: [[f32; 4]; 10] = [
        f(frame.eye, if frame.perspective { 1.0 } else { 0.0 }),
        f(frame.forward, frame.half_width),
        f(frame.right, frame.half_height),
        f(frame.up, f64::from(volume.scale)),
        f(lo, f64::from(params.tf.range[0])),
        f(hi, f64::from(params.tf.range[1])),
        f(grid.spacing().map(|s| 1.0 / s), params.tf.rgba.len() as f64),
        f(plane_point, 0.0),
        f(plane_normal.map(|x| x / len), 0.0),
        params.background,
    ];
    let mut uniform: Vec<u8> = vectors
        .iter()
        .flatten()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    for u in [w as u32, h as u32, filter, 0] {
        uniform.extend(u.to_le_bytes());
    }
    let tf_bytes: Vec<u8> = params
        .tf
        .rgba
        .iter()
        .flatten()
        .flat_map(|x| x.to_le_bytes())
        .collect();

    let mut out = gpu.scoped("rendering the slice", || {
        let device = &gpu.device;
        let buffer =
            |label, contents: &[u8], usage| super::buffer_with(device, label, contents, usage);
        let uniform = buffer("slice parameters", &uniform, wgpu::BufferUsages::UNIFORM);
        let tf = buffer("tf", &tf_bytes, wgpu::BufferUsages::STORAGE);
        let out_color = super::image_texture(
            device,
            "slice output",
            (w, h),
            wgpu::TextureFormat::Rgba32Float,
            wgpu::TextureUsages::STORAGE_BINDING,
        );
        let views = [&volume.texture, &out_color].map(|t| t.create_view(&Default::default()));
        let bind_group = bind_group(
            device,
            "slice",
            &gpu.slice.layout,
            [
                uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(&views[0]),
                tf.as_entire_binding(),
                wgpu::BindingResource::TextureView(&views[1]),
            ],
        );
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&gpu.slice.pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            pass.dispatch_workgroups((w as u32).div_ceil(8), (h as u32).div_ceil(8), 1);
        }
        submit_and_read(gpu, encoder, &[(&out_color, 4)], w as u32, h as u32)
    })?;
    Ok(Image {
        width: w,
        height: h,
        rgba: out.pop().unwrap_or_default(),
    })
}
