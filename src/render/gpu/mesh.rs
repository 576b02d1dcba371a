//! Triangle meshes rasterised in the renderer's camera (`shaders/mesh.wgsl`):
//! pixel-centre coverage, so a pixel shows the triangle its ray hits first.

use super::{check_image_size, read_image_and_distances, Gpu};
use crate::render::cpu::MeshRender;
use crate::render::Image;
use crate::{Error, Result};

const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The formats of the colour and ray-distance render targets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum MeshTargets {
    /// Rgba32Float and R32Float.
    Float,
    /// Rgba32Uint and R32Uint holding the f32 bits (`fs_bits`): lossless
    /// where 32-bit float targets are not renderable (Mesa's GL lacks
    /// GL_ARB_color_buffer_float); read back unchanged as f32.
    Bits,
}

impl MeshTargets {
    /// The first kind whose two formats `renderable` accepts, or `None`.
    pub(crate) fn choose(renderable: impl Fn(wgpu::TextureFormat) -> bool) -> Option<MeshTargets> {
        [MeshTargets::Float, MeshTargets::Bits]
            .into_iter()
            .find(|t| t.formats().into_iter().all(&renderable))
    }

    /// The colour and distance formats.
    pub(crate) fn formats(self) -> [wgpu::TextureFormat; 2] {
        use wgpu::TextureFormat as F;
        match self {
            MeshTargets::Float => [F::Rgba32Float, F::R32Float],
            MeshTargets::Bits => [F::Rgba32Uint, F::R32Uint],
        }
    }

    /// The clear value of a target holding `c`: the values, or their f32
    /// bits as integers (exact in f64, converted `as u32` by the backends).
    fn clear(self, c: [f32; 4]) -> wgpu::Color {
        let v = c.map(|x| match self {
            MeshTargets::Float => f64::from(x),
            MeshTargets::Bits => f64::from(x.to_bits()),
        });
        wgpu::Color {
            r: v[0],
            g: v[1],
            b: v[2],
            a: v[3],
        }
    }
}

/// The render pipeline and its bind group layout, built once per [`Gpu`].
pub(crate) struct MeshPipeline {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    pub(crate) targets: MeshTargets,
}

impl MeshPipeline {
    pub(crate) fn new(device: &wgpu::Device, targets: MeshTargets) -> MeshPipeline {
        let buffer = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let storage = wgpu::BufferBindingType::Storage { read_only: true };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("mesh"),
            entries: &[
                buffer(0, wgpu::BufferBindingType::Uniform),
                buffer(1, storage),
                buffer(2, storage),
                buffer(3, storage),
            ],
        });
        let (module, pipeline_layout) = super::shader(
            device,
            "mesh.wgsl",
            include_str!("../../../shaders/mesh.wgsl"),
            &layout,
        );
        let target = |format| {
            Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("mesh"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(match targets {
                    MeshTargets::Float => "fs",
                    MeshTargets::Bits => "fs_bits",
                }),
                compilation_options: Default::default(),
                targets: &targets.formats().map(target),
            }),
            multiview_mask: None,
            cache: None,
        });
        MeshPipeline {
            layout,
            pipeline,
            targets,
        }
    }
}

/// Renders the triangles (indices into `positions`; `normals` per vertex,
/// any length, zero for unshaded) and returns the image composited over
/// the background and each pixel's ray distance to the mesh (world units,
/// infinite where no triangle is). Triangles are two-sided.
/// Errors: invalid camera or image size, mismatched normals, an index out
/// of range, non-finite coordinates, colours outside [0, 1], negative or
/// non-finite shading coefficients, a device limit or error.
pub fn render_mesh(
    gpu: &Gpu,
    positions: &[[f64; 3]],
    normals: &[[f64; 3]],
    triangles: &[[u32; 3]],
    params: &MeshRender,
) -> Result<(Image, Vec<f32>)> {
    let (w, h) = (params.width, params.height);
    let frame = params.camera.frame(w, h)?;
    check_image_size(gpu, w, h)?;
    if normals.len() != positions.len() {
        return Err(Error::invalid(format!(
            "{} normals for {} positions",
            normals.len(),
            positions.len()
        )));
    }
    if let Some(t) = triangles
        .iter()
        .position(|t| t.iter().any(|&i| i as usize >= positions.len()))
    {
        return Err(Error::invalid(format!(
            "triangle {t} indexes beyond the {} positions",
            positions.len()
        )));
    }
    let finite = |v: &[[f64; 3]]| v.iter().flatten().all(|x| x.is_finite());
    if !finite(positions) || !finite(normals) {
        return Err(Error::invalid("mesh positions and normals must be finite"));
    }
    params.check_shading()?;
    let p = params.phong;
    let limit = gpu.limits().max_storage_buffer_binding_size as usize;
    if positions.len().saturating_mul(16) > limit || triangles.len().saturating_mul(12) > limit {
        return Err(Error::invalid(format!(
            "a mesh of {} vertices and {} triangles exceeds the device's buffer limit of {limit} bytes",
            positions.len(),
            triangles.len()
        )));
    }

    // Near and far planes around the vertices in front of the camera.
    let depth_of = |q: &[f64; 3]| {
        (0..3)
            .map(|k| (q[k] - frame.eye[k]) * frame.forward[k])
            .sum::<f64>()
    };
    let z_max = positions.iter().map(depth_of).fold(0.0f64, f64::max);
    let far = z_max * 1.001 + 1e-6;
    let near = if frame.perspective {
        let z_min = positions
            .iter()
            .map(depth_of)
            .filter(|&z| z > 0.0)
            .fold(f64::INFINITY, f64::min);
        (z_min * 0.999).max(far * 1e-5).min(far * 0.5)
    } else {
        0.0
    };
    let f = |v: [f64; 3], w: f64| [v[0] as f32, v[1] as f32, v[2] as f32, w as f32];
    let vectors = [
        f(frame.eye, if frame.perspective { 1.0 } else { 0.0 }),
        f(frame.forward, frame.half_width),
        f(frame.right, frame.half_height),
        f(frame.up, near),
        [
            params.color[0],
            params.color[1],
            params.color[2],
            far as f32,
        ],
        [p.ambient, p.diffuse, p.specular, p.shininess],
    ];
    let bytes_f32 = |v: &mut dyn Iterator<Item = f32>| -> Vec<u8> {
        let mut b: Vec<u8> = v.flat_map(|x| x.to_le_bytes()).collect();
        b.resize(b.len().max(16), 0);
        b
    };
    let uniform = bytes_f32(&mut vectors.iter().flatten().copied());
    let padded = |v: &[[f64; 3]]| {
        bytes_f32(
            &mut v
                .iter()
                .flat_map(|q| [q[0] as f32, q[1] as f32, q[2] as f32, 0.0]),
        )
    };
    let (positions_bytes, normals_bytes) = (padded(positions), padded(normals));
    let mut index_bytes: Vec<u8> = triangles
        .iter()
        .flatten()
        .flat_map(|i| i.to_le_bytes())
        .collect();
    index_bytes.resize(index_bytes.len().max(16), 0);
    let bg = params.background;

    gpu.scoped("rendering the mesh", || {
        let device = &gpu.device;
        let buffer =
            |label, contents: &[u8], usage| super::buffer_with(device, label, contents, usage);
        let uniform = buffer("mesh parameters", &uniform, wgpu::BufferUsages::UNIFORM);
        let storage = wgpu::BufferUsages::STORAGE;
        let positions = buffer("positions", &positions_bytes, storage);
        let normals = buffer("normals", &normals_bytes, storage);
        let indices = buffer("indices", &index_bytes, storage);
        let bind_group = super::bind_group(
            device,
            "mesh",
            &gpu.mesh.layout,
            [&uniform, &positions, &normals, &indices].map(|b| b.as_entire_binding()),
        );
        let target = |format| {
            super::image_texture(
                device,
                "mesh target",
                (w, h),
                format,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            )
        };
        let kind = gpu.mesh.targets;
        let [color_format, distance_format] = kind.formats();
        let (color, distance, depth) =
            (target(color_format), target(distance_format), target(DEPTH));
        let views = [&color, &distance, &depth].map(|t| t.create_view(&Default::default()));
        let attachment = |view, clear| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        // The background as the volume renderer composites it.
        let a = bg[3];
        let clear = kind.clear([bg[0] * a, bg[1] * a, bg[2] * a, a]);
        let none = kind.clear([-1.0, 0.0, 0.0, 0.0]);
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("mesh"),
                color_attachments: &[attachment(&views[0], clear), attachment(&views[1], none)],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &views[2],
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&gpu.mesh.pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            pass.draw(0..3 * triangles.len() as u32, 0..1);
        }
        read_image_and_distances(gpu, encoder, &color, &distance, w, h)
    })
}
