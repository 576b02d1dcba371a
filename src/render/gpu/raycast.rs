//! Volume ray casting in a compute shader (`shaders/raycast.wgsl`), one
//! invocation per pixel in 8 × 8 workgroups, one pipeline per combination
//! of mode, filter, shading, gradients, backdrop and brick skipping.

use super::bricks::BRICK;
use super::{
    bind_group, check_image_size, float_bytes, float_format, output_entry,
    read_image_and_distances, storage_entry, texture_entry, texture_with_data, uniform_entry, Gpu,
    GpuVolume,
};
use crate::grid::Grid;
use crate::render::cpu::{PREINTEGRATION_SIZE, PREINTEGRATION_SUBSTEPS};
use crate::render::{preintegrated, Filter, Frame, Gradients, Image, Mode, VolumeRender};
use crate::{Error, Result};
use std::collections::HashMap;
use std::sync::Mutex;

/// Distances at or beyond this are "no geometry" in the shader.
const NEVER: f32 = 3.0e38;

/// What a ray-casting pipeline is specialized for (the shader's
/// `override` constants): mode (0 DVR, 1 pre-integrated DVR, 2 MIP,
/// 3 iso), filter (0 linear, 1 B-spline, 2 Catmull-Rom), shading,
/// precomputed gradients, a backdrop, brick skipping, the linear filter's
/// cell or the B-spline's footprint from `textureLoad`s.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct Variant {
    mode: u32,
    filter: u32,
    shading: bool,
    precomputed: bool,
    backdrop: bool,
    skip: bool,
    loads: bool,
}

/// The shader module and bind group layout, built once per [`Gpu`], and
/// the pipelines, compiled on first use of each [`Variant`].
pub(crate) struct RaycastPipeline {
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    pipelines: Mutex<HashMap<Variant, wgpu::ComputePipeline>>,
}

/// The transfer function's texture row length (the shader's `TF_ROW`).
const TF_ROW: usize = 256;

impl RaycastPipeline {
    pub(crate) fn new(device: &wgpu::Device) -> RaycastPipeline {
        use wgpu::TextureViewDimension as D;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("raycast"),
            entries: &[
                uniform_entry(0),
                texture_entry(1, D::D3, true),
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
                // Read with textureLoad only: RGBA32Float on every device.
                texture_entry(3, D::D2, false),
                texture_entry(4, D::D2, true),
                texture_entry(5, D::D3, true),
                storage_entry(6),
                storage_entry(7),
                output_entry(8, wgpu::TextureFormat::Rgba32Float),
                output_entry(9, wgpu::TextureFormat::R32Float),
                storage_entry(10),
                texture_entry(11, D::D3, false),
            ],
        });
        let (module, pipeline_layout) = super::shader(
            device,
            "raycast.wgsl",
            concat!(
                include_str!("../../../shaders/camera.wgsl"),
                include_str!("../../../shaders/raycast.wgsl")
            ),
            &layout,
        );
        RaycastPipeline {
            layout,
            pipeline_layout,
            module,
            pipelines: Mutex::new(HashMap::new()),
        }
    }

    /// The pipeline for `v`, compiled the first time it is asked for.
    fn get(&self, device: &wgpu::Device, v: Variant) -> wgpu::ComputePipeline {
        let mut pipelines = self.pipelines.lock().unwrap_or_else(|e| e.into_inner());
        pipelines
            .entry(v)
            .or_insert_with(|| {
                let flag = |b: bool| if b { 1.0 } else { 0.0 };
                let constants = [
                    ("MODE", f64::from(v.mode)),
                    ("FILTER", f64::from(v.filter)),
                    ("SHADING", flag(v.shading)),
                    ("PRECOMPUTED", flag(v.precomputed)),
                    ("BACKDROP", flag(v.backdrop)),
                    ("SKIP", flag(v.skip)),
                    ("LOADS", flag(v.loads)),
                ];
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some("raycast"),
                    layout: Some(&self.pipeline_layout),
                    module: &self.module,
                    entry_point: Some("main"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        ..Default::default()
                    },
                    cache: None,
                })
            })
            .clone()
    }
}

/// Renders `grid`, uploaded as `volume`, with `params` over the background.
/// Errors: invalid parameters ([`VolumeRender::validate`]), a volume
/// uploaded from another grid, for another filter or without the
/// gradients `params` asks for, an image or table beyond the device's
/// limits, or a device error.
pub fn render_volume(
    gpu: &Gpu,
    volume: &GpuVolume,
    grid: &Grid,
    params: &VolumeRender,
) -> Result<Image> {
    render_volume_over(gpu, volume, grid, params, None).map(|(image, _)| image)
}

/// [`render_volume`] over opaque geometry: `backdrop` is an image (what is
/// behind the volume, e.g. from [`super::render_mesh`]) and its per-pixel
/// ray distances (infinite where nothing is); rays stop at that distance
/// and the result is composited over the backdrop's colour instead of the
/// background. Also returns each pixel's isosurface distance in
/// [`Mode::Iso`] (infinite elsewhere and in the other modes).
pub fn render_volume_over(
    gpu: &Gpu,
    volume: &GpuVolume,
    grid: &Grid,
    params: &VolumeRender,
    backdrop: Option<(&Image, &[f32])>,
) -> Result<(Image, Vec<f32>)> {
    let frame = params.validate()?;
    params.check_samples_per_ray(&frame, grid)?;
    check_f32_rays(&frame, grid, params)?;
    let (w, h) = (params.width, params.height);
    check_image_size(gpu, w, h)?;
    if volume.dims != grid.dims() {
        return Err(Error::invalid(format!(
            "the volume was uploaded from a {:?} grid, not this {:?} one",
            volume.dims,
            grid.dims()
        )));
    }
    if volume.filter != params.filter {
        return Err(Error::invalid(format!(
            "the volume was uploaded for the {:?} filter, the render asks for {:?}",
            volume.filter, params.filter
        )));
    }
    // Isosurfaces are always shaded (with the default Phong when shading
    // is off), as the CPU reference.
    let shaded = params.shading.is_some() || matches!(params.mode, Mode::Iso { .. });
    let precomputed = params.gradients == Gradients::Precomputed && shaded;
    if precomputed && volume.gradients.is_none() {
        return Err(Error::invalid(
            "precomputed gradients asked for, but the volume was uploaded without them",
        ));
    }
    if let Some((image, depth)) = backdrop {
        if image.width != w
            || image.height != h
            || image.rgba.len() != 4 * w * h
            || depth.len() != w * h
        {
            return Err(Error::invalid(format!(
                "the backdrop is {} x {} with {} colour values and {} distances, the render \
                 {w} x {h}",
                image.width,
                image.height,
                image.rgba.len(),
                depth.len()
            )));
        }
    }
    let max_2d = gpu.limits().max_texture_dimension_2d as usize;
    let tf_rows = params.tf.rgba.len().div_ceil(TF_ROW);
    if tf_rows > max_2d {
        return Err(Error::invalid(format!(
            "transfer function of {} entries exceeds the device's 2D texture limit of \
             {max_2d} rows of {TF_ROW}",
            params.tf.rgba.len()
        )));
    }
    let preint = params.preintegrated && params.mode == Mode::Dvr;

    let f = |v: [f64; 3], w: f64| [v[0] as f32, v[1] as f32, v[2] as f32, w as f32];
    let [lo, hi] = grid.bounds();

    let spacing = grid.spacing();
    let min_spacing = spacing.iter().cloned().fold(f64::INFINITY, f64::min);
    let dims = grid.dims();
    let phong = params.shading.unwrap_or_default();
    let (mode, iso) = match params.mode {
        Mode::Dvr if preint => (1u32, 0.0),
        Mode::Dvr => (0, 0.0),
        Mode::Mip => (2, 0.0),
        Mode::Iso { value } => (3, value),
    };
    let filter = match params.filter {
        Filter::Linear => 0u32,
        Filter::CubicBSpline => 1,
        Filter::CatmullRom => 2,
    };
    // Brick skipping: DVR with point-sampled transfer functions, for the
    // filters whose values stay within their texels' range.
    let bricks = volume
        .bricks
        .as_ref()
        .filter(|_| params.mode == Mode::Dvr && !preint);
    // The B-spline's buffer footprint (64 loads) costs twice its 8
    // sampler fetches for a value alone on llvmpipe, and half the 32 for
    // a value and on-the-fly gradient: DVR with shading only.
    let spline_footprint =
        params.mode == Mode::Dvr && !preint && params.shading.is_some() && !precomputed;
    let variant = Variant {
        mode,
        filter,
        shading: shaded,
        precomputed,
        backdrop: backdrop.is_some(),
        skip: bricks.is_some(),
        loads: filter == 0 || (filter == 1 && spline_footprint),
    };
    let empty = match bricks {
        Some(b) => b.empty(&params.tf),
        None => vec![0],
    };
    let counts = bricks.map_or([1; 3], |b| b.counts);
    let vectors: [[f32; 4]; 12] = [
        f(frame.eye, if frame.perspective { 1.0 } else { 0.0 }),
        f(frame.forward, frame.half_width),
        f(frame.right, frame.half_height),
        f(frame.up, f64::from(params.step) * min_spacing),
        f(lo, f64::from(params.step)),
        f(hi, f64::from(params.early_termination)),
        f(spacing.map(|s| 1.0 / s), f64::from(volume.scale)),
        f(dims.map(|d| d as f64), f64::from(iso)),
        [
            params.tf.range[0],
            params.tf.range[1],
            params.tf.rgba.len() as f32,
            PREINTEGRATION_SIZE as f32,
        ],
        [
            phong.ambient,
            phong.diffuse,
            phong.specular,
            phong.shininess,
        ],
        params.background,
        [
            params.iso_color[0],
            params.iso_color[1],
            params.iso_color[2],
            1.0,
        ],
    ];
    let mut uniform: Vec<u8> = vectors
        .iter()
        .flatten()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    for u in [w as u32, h as u32, 0, 0]
        .into_iter()
        .chain(counts.map(|c| c as u32))
        .chain([BRICK as u32])
    {
        uniform.extend(u.to_le_bytes());
    }
    let preint_table = preint.then(|| {
        let table = preintegrated(
            &params.tf,
            params.step,
            PREINTEGRATION_SIZE,
            PREINTEGRATION_SUBSTEPS,
        );
        table.into_iter().flatten().collect::<Vec<f32>>()
    });

    gpu.scoped("rendering the volume", || {
        let device = &gpu.device;
        let rgba4 = float_format(gpu, 4);
        let table_2d = |label: &str, width: usize, height: usize, values: &[f32]| {
            texture_with_data(
                gpu,
                label,
                wgpu::TextureDimension::D2,
                wgpu::Extent3d {
                    width: width as u32,
                    height: height as u32,
                    depth_or_array_layers: 1,
                },
                rgba4,
                &float_bytes(values, rgba4),
            )
        };
        // Rows of TF_ROW entries (one shorter row for a short table), the
        // last padded with zeros.
        let tf_width = params.tf.rgba.len().min(TF_ROW);
        let mut tf_values: Vec<f32> = params.tf.rgba.iter().flatten().copied().collect();
        tf_values.resize(4 * tf_width * tf_rows, 0.0);
        let tf = texture_with_data(
            gpu,
            "tf",
            wgpu::TextureDimension::D2,
            wgpu::Extent3d {
                width: tf_width as u32,
                height: tf_rows as u32,
                depth_or_array_layers: 1,
            },
            wgpu::TextureFormat::Rgba32Float,
            &float_bytes(&tf_values, wgpu::TextureFormat::Rgba32Float),
        );
        let pre = match &preint_table {
            Some(t) => table_2d(
                "preintegrated tf",
                PREINTEGRATION_SIZE,
                PREINTEGRATION_SIZE,
                t,
            ),
            None => table_2d("unused", 1, 1, &[0.0; 4]),
        };
        let dummy_gradients;
        let gradients = match &volume.gradients {
            Some(g) => g,
            None => {
                dummy_gradients = texture_with_data(
                    gpu,
                    "unused",
                    wgpu::TextureDimension::D3,
                    wgpu::Extent3d {
                        width: 1,
                        height: 1,
                        depth_or_array_layers: 1,
                    },
                    rgba4,
                    &float_bytes(&[0.0; 4], rgba4),
                );
                &dummy_gradients
            }
        };
        let (colors, depths): (Vec<f32>, Vec<f32>) = match backdrop {
            Some((image, depth)) => (
                image.rgba.clone(),
                depth.iter().map(|&t| t.min(NEVER)).collect(),
            ),
            None => (vec![0.0; 4], vec![NEVER]),
        };
        let storage = |label: &str, values: &[f32]| {
            super::buffer_with(
                device,
                label,
                &super::f32_bytes(values),
                wgpu::BufferUsages::STORAGE,
            )
        };
        let empty_bytes: Vec<u8> = empty.iter().flat_map(|x| x.to_le_bytes()).collect();
        let empty = super::buffer_with(
            device,
            "empty bricks",
            &empty_bytes,
            wgpu::BufferUsages::STORAGE,
        );
        let backdrop_colors = storage("backdrop colours", &colors);
        let backdrop_depths = storage("backdrop distances", &depths);
        let uniform = super::buffer_with(
            device,
            "raycast parameters",
            &uniform,
            wgpu::BufferUsages::UNIFORM,
        );
        let output = |format| {
            super::image_texture(
                device,
                "raycast output",
                (w, h),
                format,
                wgpu::TextureUsages::STORAGE_BINDING,
            )
        };
        let out_color = output(wgpu::TextureFormat::Rgba32Float);
        let out_depth = output(wgpu::TextureFormat::R32Float);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("trilinear clamp"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            address_mode_w: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let view = |t: &wgpu::Texture| t.create_view(&Default::default());
        let views = [
            view(&volume.texture),
            view(&tf),
            view(&pre),
            view(gradients),
            view(&out_color),
            view(&out_depth),
            view(volume.texels.as_ref().unwrap_or(&volume.texture)),
        ];
        let texture = wgpu::BindingResource::TextureView;
        let bind_group = bind_group(
            device,
            "raycast",
            &gpu.raycast.layout,
            [
                uniform.as_entire_binding(),
                texture(&views[0]),
                wgpu::BindingResource::Sampler(&sampler),
                texture(&views[1]),
                texture(&views[2]),
                texture(&views[3]),
                backdrop_colors.as_entire_binding(),
                backdrop_depths.as_entire_binding(),
                texture(&views[4]),
                texture(&views[5]),
                empty.as_entire_binding(),
                texture(&views[6]),
            ],
        );
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&gpu.raycast.get(device, variant));
            pass.set_bind_group(0, &bind_group, &[]);
            pass.dispatch_workgroups((w as u32).div_ceil(8), (h as u32).div_ceil(8), 1);
        }
        read_image_and_distances(gpu, encoder, &out_color, &out_depth, w, h)
    })
}

/// The GPU marches rays in f32 (t = t_enter + (k + ½)Δ from the eye, voxel
/// coordinates (p − origin)/spacing): every world quantity it is given must
/// be a normal f32, and Δ at least 2⁻²² of the farthest sample's t, so that
/// each step advances t (else a ray's loop never ends). Outside that range
/// (coordinates beyond about 1e38 or below 1e-38, or a camera more than
/// about 4·10⁶ steps from the far side of the box) the GPU refuses with
/// `InvalidArgument`; the CPU renderer, in f64, has no such limit.
fn check_f32_rays(frame: &Frame, grid: &Grid, params: &VolumeRender) -> Result<()> {
    let spacing = grid.spacing();
    let delta = f64::from(params.step) * spacing.iter().cloned().fold(f64::INFINITY, f64::min);
    let [lo, hi] = grid.bounds();
    let reach = frame.reach(grid);
    let normal = |x: f64| {
        x == 0.0 || (x.abs() >= f64::from(f32::MIN_POSITIVE) && x.abs() <= f64::from(f32::MAX))
    };
    let world = [frame.eye, lo, hi, spacing]
        .iter()
        .flatten()
        .chain(&[delta, reach, frame.half_width, frame.half_height])
        .chain(&spacing.map(|s| 1.0 / s))
        .all(|&x| normal(x));
    if !world || delta == 0.0 {
        return Err(Error::invalid(format!(
            "the GPU renderer computes in f32: the camera, the volume's box {lo:?}..{hi:?} \
             and the sampling distance {delta:e} must be normal f32 values \
             (magnitudes from 1.2e-38 to 3.4e38); use the CPU backend"
        )));
    }
    if reach * f64::from(f32::EPSILON) * 2.0 > delta {
        return Err(Error::invalid(format!(
            "the GPU renderer's f32 ray parameter cannot advance by the sampling distance \
             {delta:e}: the farthest sample is {reach:e} from the camera (at most 2^22 steps); \
             move the camera closer, use a larger step, or use the CPU backend"
        )));
    }
    Ok(())
}
