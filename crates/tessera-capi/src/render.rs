//! C functions for rendering: a renderer handle over the available backends
//! (the GPU when available, else the CPU reference renderer), and images of
//! volumes (DVR, MIP, isosurfaces), meshes, volumes in front of meshes and
//! slice planes, read back as RGBA floats or 8-bit RGBA.

use crate::arg_groups;
use crate::args::WithProgress;
use crate::c_options;
use crate::enums::{
    backend_from_c, filter_from_c, gradients_from_c, tsr_projection, tsr_render_backend,
    tsr_render_filter, tsr_render_gradients, tsr_render_mode, TSR_PROJECTION_ORTHOGRAPHIC,
    TSR_PROJECTION_PERSPECTIVE, TSR_RENDER_BACKEND_AUTO, TSR_RENDER_FILTER_LINEAR,
    TSR_RENDER_GRADIENTS_ON_THE_FLY, TSR_RENDER_MODE_DVR, TSR_RENDER_MODE_ISO, TSR_RENDER_MODE_MIP,
};
use crate::handle::{free_function, Handle};
use std::ffi::{c_char, CString};

use super::grid::{grid_ref, tsr_grid};
use super::surface::{surface_ref, tsr_surface};
use super::{arg_mut, arg_ref, arg_slice_mut, read_options};
use super::{arg_vec3, guard, guard_value, tsr_progress_fn, tsr_status, CProgress};
use tessera::grid::Grid;
use tessera::render::backend::{fit_camera, Backend, Renderer};
use tessera::render::cpu::MeshRender;
use tessera::render::{Camera, Image, Mode, Phong, Projection, TransferFunction, VolumeRender};
use tessera::{Error, Result};

c_options! {
    /// Options for `tsr_renderer_create`. Fill with
    /// `tsr_render_device_options_default()`.
    pub struct tsr_render_device_options;
    /// Default device options: automatic backend choice.
    fn tsr_render_device_options_default;
    {
        /// `TSR_RENDER_BACKEND_*`; default `TSR_RENDER_BACKEND_AUTO`.
        backend: tsr_render_backend = TSR_RENDER_BACKEND_AUTO,
    }
}

/// Opaque handle to a renderer: one backend (GPU or CPU reference) that
/// renders any number of images. Create with `tsr_renderer_create`, release
/// with `tsr_renderer_free`.
///
/// Thread safety: the functions taking a `const tsr_renderer *` may be
/// called concurrently on one renderer (the CPU backend is re-entrant).
///
/// Volume cache (GPU backend): the renderer keeps the last volume it
/// uploaded to the device and reuses it while a render's grid has the same
/// dims, origin, spacing, scalar type and values (compared through a 64-bit
/// checksum of all values, computed on every render; any single changed
/// value changes it) and the same filter; a volume uploaded with
/// precomputed gradients also serves renders without them. Another grid,
/// changed values, another filter or newly needed gradients re-upload and
/// replace it; `tsr_renderer_free` releases it.
#[allow(non_camel_case_types)]
pub struct tsr_renderer {
    renderer: Renderer,
    name: CString,
    notice: CString,
}

/// Creates a renderer on the backend `options` asks for (NULL: automatic).
/// With `TSR_RENDER_BACKEND_AUTO` the GPU backend is selected when
/// available; otherwise the CPU reference renderer is used and
/// `tsr_renderer_notice` says why.
///
/// On success `*out` receives a renderer to release with
/// `tsr_renderer_free`. Errors: `TSR_ERROR_NULL_ARGUMENT`;
/// `TSR_ERROR_INVALID_ARGUMENT` (bad `struct_size` or backend);
/// `TSR_ERROR_NO_DEVICE` (`TSR_RENDER_BACKEND_GPU` without a GPU backend or
/// device; the message says what is missing). `*out` is untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_renderer_create(
    options: *const tsr_render_device_options,
    out: *mut *mut tsr_renderer,
) -> tsr_status {
    guard(|| {
        let o = read_options(options, "options")?;
        let preference = backend_from_c(o.backend, "unknown backend")?;
        let out = arg_mut(out, "out")?;
        let renderer = Renderer::new(preference)?;
        let text = |s: &str| CString::new(s.replace('\0', " ")).unwrap_or_default();
        *out = Handle::into_raw(tsr_renderer {
            name: text(renderer.name()),
            notice: text(renderer.notice().unwrap_or("")),
            renderer,
        });
        Ok(())
    })
}

free_function! {
    /// Releases a renderer. NULL is accepted and ignored.
    fn tsr_renderer_free(renderer: tsr_renderer)
}

/// The backend's name: "cpu reference", or the GPU adapter's name. Owned by
/// the renderer (valid until it is freed); "" for NULL; never NULL.
#[no_mangle]
pub unsafe extern "C" fn tsr_renderer_backend_name(renderer: *const tsr_renderer) -> *const c_char {
    guard_value(c"".as_ptr(), || {
        arg_ref(renderer, "renderer").map_or(c"".as_ptr(), |r| r.name.as_ptr())
    })
}

/// The graphics API the renderer runs on: "vulkan", "gl" (the EGL
/// fallback), "other" (another wgpu backend) or "cpu" (the CPU reference
/// renderer); "" for NULL. A static NUL-terminated string (valid for the
/// program's lifetime); never NULL. `WGPU_BACKEND=gl` in the environment
/// makes GPU renderers open GL only.
#[no_mangle]
pub unsafe extern "C" fn tsr_renderer_backend_api(renderer: *const tsr_renderer) -> *const c_char {
    guard_value(c"".as_ptr(), || {
        arg_ref(renderer, "renderer").map_or(c"".as_ptr(), |r| match r.renderer.backend() {
            Backend::Cpu => c"cpu".as_ptr(),
            Backend::Gpu(g) => match g.backend() {
                "vulkan" => c"vulkan".as_ptr(),
                "gl" => c"gl".as_ptr(),
                _ => c"other".as_ptr(),
            },
        })
    })
}

/// 1 when the renderer runs on a GPU, 0 on the CPU reference (and for NULL).
#[no_mangle]
pub unsafe extern "C" fn tsr_renderer_is_gpu(renderer: *const tsr_renderer) -> u32 {
    guard_value(0, || {
        arg_ref(renderer, "renderer").map_or(0, |r| r.renderer.is_gpu() as u32)
    })
}

/// Why `TSR_RENDER_BACKEND_AUTO` fell back to the CPU reference renderer
/// ("" when it did not, or for NULL). Owned by the renderer; never NULL.
#[no_mangle]
pub unsafe extern "C" fn tsr_renderer_notice(renderer: *const tsr_renderer) -> *const c_char {
    guard_value(c"".as_ptr(), || {
        arg_ref(renderer, "renderer").map_or(c"".as_ptr(), |r| r.notice.as_ptr())
    })
}

/// A camera looking from `eye` at `target` (world units), `up` giving the
/// image's vertical direction (not parallel to the view; it need not be
/// orthogonal to it). Pixel (i, j), i left to right and j top to bottom, is
/// the ray through its centre.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct tsr_camera {
    /// The eye position.
    pub eye: [f64; 3],
    /// The point the camera looks at (must differ from `eye`).
    pub target: [f64; 3],
    /// The up direction (non-zero, not parallel to target − eye).
    pub up: [f64; 3],
    /// `TSR_PROJECTION_*`.
    pub projection: tsr_projection,
    /// Vertical field of view in degrees, in (0, 180) (perspective).
    pub fov_y_degrees: f64,
    /// World height the image spans, > 0 (orthographic).
    pub ortho_height: f64,
}

fn camera_to_c(c: &Camera) -> tsr_camera {
    let (projection, fov_y_degrees, ortho_height) = match c.projection {
        Projection::Perspective { fov_y_degrees } => {
            (TSR_PROJECTION_PERSPECTIVE, fov_y_degrees, 2.0)
        }
        Projection::Orthographic { height } => (TSR_PROJECTION_ORTHOGRAPHIC, 30.0, height),
    };
    tsr_camera {
        eye: c.eye,
        target: c.target,
        up: c.up,
        projection,
        fov_y_degrees,
        ortho_height,
    }
}

fn camera_from_c(c: &tsr_camera) -> Result<Camera> {
    let projection = match c.projection {
        TSR_PROJECTION_PERSPECTIVE => Projection::Perspective {
            fov_y_degrees: c.fov_y_degrees,
        },
        TSR_PROJECTION_ORTHOGRAPHIC => Projection::Orthographic {
            height: c.ortho_height,
        },
        p => {
            return Err(Error::invalid(format!(
                "unknown camera projection {p} (expected TSR_PROJECTION_*)"
            )))
        }
    };
    Ok(Camera {
        eye: c.eye,
        target: c.target,
        up: c.up,
        projection,
    })
}

/// The default camera: `tsr_camera_fit_box` of [−1, 1]³ (the Marschner–Lobb
/// domain).
fn default_camera() -> tsr_camera {
    camera_to_c(&fit_camera([-1.0; 3], [1.0; 3]).expect("a finite box"))
}

/// Writes to `*camera` a perspective camera that sees the whole box from
/// `lo` to `hi` (3 doubles each, world units): it looks at the box's centre
/// from the direction (2, −3, 2) (in front, right, above), +z up, with a 30°
/// field of view, far enough that the box's bounding sphere fills the
/// view's height with a 5 % margin (a square image's corners show the
/// background).
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (a
/// non-finite corner, `hi < lo` on an axis). `*camera` is untouched on
/// error.
#[no_mangle]
pub unsafe extern "C" fn tsr_camera_fit_box(
    lo: *const f64,
    hi: *const f64,
    camera: *mut tsr_camera,
) -> tsr_status {
    guard(|| {
        let (lo, hi) = (arg_vec3(lo, "lo")?, arg_vec3(hi, "hi")?);
        let out = arg_mut(camera, "camera")?;
        *out = camera_to_c(&fit_camera(lo, hi)?);
        Ok(())
    })
}

c_options! {
    /// Options of a volume render. Fill with
    /// `tsr_volume_render_options_default()`. Every float must be finite;
    /// colours are straight (not premultiplied) RGB(A) in [0, 1].
    pub struct tsr_volume_render_options;
    /// The default volume render options (see each field).
    fn tsr_volume_render_options_default;
    first std::mem::offset_of!(tsr_volume_render_options, progress);
    {
        /// Image width in pixels, > 0; default 512.
        width: usize = 512,
        /// Image height in pixels, > 0; default 512.
        height: usize = 512,
        /// Default: `tsr_camera_fit_box` of [−1, 1]³.
        camera: tsr_camera = default_camera(),
        /// `TSR_RENDER_MODE_*`; default DVR.
        mode: tsr_render_mode = TSR_RENDER_MODE_DVR,
        /// The isovalue of `TSR_RENDER_MODE_ISO`; default 0.5.
        isovalue: f32 = 0.5,
        /// `TSR_RENDER_FILTER_*`; default linear. Cubic filters need 4 samples
        /// on every axis that has more than one.
        filter: tsr_render_filter = TSR_RENDER_FILTER_LINEAR,
        /// The transfer function: `tf_count` RGBA entries (4·tf_count floats,
        /// each in [0, 1]; opacity per voxel length) spread evenly over
        /// `tf_range`, interpolated linearly, clamped outside; copied during
        /// the call. NULL (default, with `tf_count` 0): a grey ramp from 0 to
        /// colour 1, opacity 0.5 over `tf_range`, or over the grid's value
        /// range when `tf_range[0] >= tf_range[1]`.
        tf_rgba: *const f32 = std::ptr::null(),
        /// Entries in `tf_rgba`: at least 2 (0 with NULL).
        tf_count: usize = 0,
        /// Scalar range of the transfer function (lo < hi with a table);
        /// default {0, 0}.
        tf_range: [f32; 2] = [0.0, 0.0],
        /// Sampling distance in voxels of the smallest spacing, > 0; default 0.5.
        /// At most 131072 (2¹⁷) samples per ray are taken: a step below
        /// diagonal / 131072, with diagonal = |(dims − 1)·spacing| / min(spacing)
        /// the box diagonal in voxels, is `TSR_ERROR_INVALID_ARGUMENT` (the
        /// message names the smallest step accepted for the grid).
        step: f32 = 0.5,
        /// Rays stop once their opacity reaches this, in (0, 1]; default 0.99.
        early_termination: f32 = 0.99,
        /// Nonzero: headlight Blinn–Phong shading by the gradient; default 0.
        /// The isosurface is always shaded (with these coefficients).
        shading: u32 = 0,
        /// Ambient coefficient, >= 0; default 0.3.
        ambient: f32 = Phong::default().ambient,
        /// Diffuse coefficient, >= 0; default 0.7.
        diffuse: f32 = Phong::default().diffuse,
        /// Specular coefficient, >= 0; default 0.3.
        specular: f32 = Phong::default().specular,
        /// Specular exponent, >= 0; default 32.
        shininess: f32 = Phong::default().shininess,
        /// `TSR_RENDER_GRADIENTS_*`; default on the fly.
        gradients: tsr_render_gradients = TSR_RENDER_GRADIENTS_ON_THE_FLY,
        /// Nonzero: the pre-integrated transfer function (DVR only); default 0.
        preintegrated: u32 = 0,
        /// Straight RGBA behind the volume; default opaque black {0, 0, 0, 1}.
        background: [f32; 4] = [0.0, 0.0, 0.0, 1.0],
        /// Colour of the isosurface; default white.
        iso_color: [f32; 3] = [1.0, 1.0, 1.0],
    }
    /// Called (when not NULL) with `progress_user` and the fraction done
    /// (image rows on the CPU; the end of the frame on a GPU), from any
    /// thread, one call at a time; returning 0 cancels
    /// (`TSR_ERROR_CANCELLED`, nothing written). Default NULL. Structs from
    /// before this field (`struct_size` = `offsetof(progress)`) get no
    /// progress.
    progress;
}

c_options! {
    /// Options of a mesh render. Fill with `tsr_mesh_render_options_default()`.
    pub struct tsr_mesh_render_options;
    /// The default mesh render options (see each field).
    fn tsr_mesh_render_options_default;
    first std::mem::offset_of!(tsr_mesh_render_options, progress);
    {
        /// Image width in pixels, > 0; default 512.
        width: usize = 512,
        /// Image height in pixels, > 0; default 512.
        height: usize = 512,
        /// Default: `tsr_camera_fit_box` of [−1, 1]³.
        camera: tsr_camera = default_camera(),
        /// The surface's straight colour in [0, 1]; default light grey 0.8.
        color: [f32; 3] = [0.8, 0.8, 0.8],
        /// Two-sided headlight Blinn–Phong: ambient, >= 0; default 0.3.
        ambient: f32 = Phong::default().ambient,
        /// Diffuse coefficient, >= 0; default 0.7.
        diffuse: f32 = Phong::default().diffuse,
        /// Specular coefficient, >= 0; default 0.3.
        specular: f32 = Phong::default().specular,
        /// Specular exponent, >= 0; default 32.
        shininess: f32 = Phong::default().shininess,
        /// Straight RGBA behind the mesh; default opaque black.
        background: [f32; 4] = [0.0, 0.0, 0.0, 1.0],
    }
    /// `tsr_render_mesh` only (`tsr_render_volume_over_mesh` reports
    /// through its volume options): called (when not NULL) with
    /// `progress_user` and the fraction done, as in
    /// `tsr_volume_render_options`. Default NULL. Structs from before this
    /// field (`struct_size` = `offsetof(progress)`) get no progress.
    progress;
}

fn check_finite(values: &[f32], what: &str) -> Result<()> {
    match values.iter().find(|x| !x.is_finite()) {
        Some(x) => Err(Error::invalid(format!("{what} must be finite, got {x}"))),
        None => Ok(()),
    }
}

/// The shading coefficients are ≥ 0, as the header documents, whether or not
/// shading is on: a negative value is refused even where it would be unused.
fn check_shading_coefficients(
    ambient: f32,
    diffuse: f32,
    specular: f32,
    shininess: f32,
) -> Result<()> {
    let named = [
        ("ambient", ambient),
        ("diffuse", diffuse),
        ("specular", specular),
        ("shininess", shininess),
    ];
    match named.iter().find(|(_, v)| *v < 0.0) {
        Some((name, v)) => Err(Error::invalid(format!(
            "options.{name} is {v}, must be >= 0"
        ))),
        None => Ok(()),
    }
}

/// The volume render `p` (NULL: defaults) describes for `grid`, validated.
#[cfg(test)]
fn volume_from_c(p: *const tsr_volume_render_options, grid: &Grid) -> Result<VolumeRender> {
    volume_params(&read_options(p, "options")?, grid)
}

/// The volume render a checked options struct describes for `grid`,
/// validated.
fn volume_params(o: &tsr_volume_render_options, grid: &Grid) -> Result<VolumeRender> {
    check_image_size(o.width, o.height)?;
    check_finite(&[o.isovalue], "options.isovalue")?;
    check_finite(
        &[o.ambient, o.diffuse, o.specular, o.shininess],
        "options' shading coefficients",
    )?;
    check_shading_coefficients(o.ambient, o.diffuse, o.specular, o.shininess)?;
    check_finite(&o.tf_range, "options.tf_range")?;
    let mode = match o.mode {
        TSR_RENDER_MODE_DVR => Mode::Dvr,
        TSR_RENDER_MODE_MIP => Mode::Mip,
        TSR_RENDER_MODE_ISO => Mode::Iso { value: o.isovalue },
        m => {
            return Err(Error::invalid(format!(
                "options.mode is {m} (expected TSR_RENDER_MODE_*)"
            )))
        }
    };
    let filter = filter_from_c(o.filter, "options.filter is")?;
    let gradients = gradients_from_c(o.gradients, "options.gradients is")?;
    let mut params = VolumeRender::new(camera_from_c(&o.camera)?, grid)?;
    if o.tf_rgba.is_null() {
        if o.tf_count != 0 {
            return Err(crate::null_error("options.tf_rgba"));
        }
        let [lo, hi] = o.tf_range;
        if lo < hi {
            params.tf = TransferFunction::ramp(lo, hi, 0.5, 256)?;
        }
    } else {
        if o.tf_count < 2 {
            return Err(Error::invalid(format!(
                "options.tf_count is {}: a transfer function needs at least 2 entries",
                o.tf_count
            )));
        }
        let rgba = arg_groups::<f32, 4>(o.tf_rgba, o.tf_count, "options.tf_rgba")?.to_vec();
        params.tf = TransferFunction::new(rgba, o.tf_range)?;
    }
    params.width = o.width;
    params.height = o.height;
    params.mode = mode;
    params.filter = filter;
    params.step = o.step;
    params.early_termination = o.early_termination;
    let phong = Phong {
        ambient: o.ambient,
        diffuse: o.diffuse,
        specular: o.specular,
        shininess: o.shininess,
    };
    // The isosurface is shaded with these coefficients even when shading is
    // off; other modes ignore them then.
    params.shading = (o.shading != 0 || matches!(mode, Mode::Iso { .. })).then_some(phong);
    params.gradients = gradients;
    params.preintegrated = o.preintegrated != 0;
    params.background = o.background;
    params.iso_color = o.iso_color;
    params.validate()?;
    Ok(params)
}

/// The mesh render `p` (NULL: defaults) describes, validated.
fn mesh_from_c(p: *const tsr_mesh_render_options) -> Result<MeshRender> {
    mesh_params(&read_options(p, "mesh_options")?)
}

/// The mesh render a checked options struct describes, validated.
fn mesh_params(o: &tsr_mesh_render_options) -> Result<MeshRender> {
    check_image_size(o.width, o.height)?;
    let params = MeshRender {
        width: o.width,
        height: o.height,
        camera: camera_from_c(&o.camera)?,
        color: o.color,
        phong: Phong {
            ambient: o.ambient,
            diffuse: o.diffuse,
            specular: o.specular,
            shininess: o.shininess,
        },
        background: o.background,
    };
    params.validate()?;
    Ok(params)
}

fn check_image_size(width: usize, height: usize) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(Error::invalid(format!(
            "image of {width} x {height} pixels: width and height must be > 0"
        )));
    }
    Ok(())
}

/// The caller's output of `per_pixel` values per pixel for a `width` ×
/// `height` image: `out` must hold at least that many (`capacity`).
fn output<'a, T>(
    out: *mut T,
    capacity: usize,
    width: usize,
    height: usize,
    per_pixel: usize,
    name: &str,
    unit: &str,
) -> Result<&'a mut [T]> {
    let need = width
        .checked_mul(height)
        .and_then(|n| n.checked_mul(per_pixel))
        .ok_or_else(|| {
            Error::invalid(format!(
                "a {width} x {height} image of {per_pixel} {unit} per pixel overflows size_t"
            ))
        })?;
    if capacity < need {
        return Err(Error::invalid(format!(
            "`{name}` holds {capacity} {unit}, a {width} x {height} image needs {need} {unit}"
        )));
    }
    arg_slice_mut(out, need, name)
}

fn copy_image(image: &Image, out: &mut [f32]) {
    out.copy_from_slice(&image.rgba);
}

/// Renders `grid` as `options` asks (NULL: defaults) into `rgba_out`:
/// width·height·4 floats, rows top to bottom, pixel (i, j) at
/// `4·(j·width + i)`, RGBA composited over the background (colour
/// premultiplied by coverage: what a display shows). `capacity_floats` is
/// the number of floats `rgba_out` holds; only width·height·4 are written.
/// Safe to call concurrently on one renderer and grid.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (zero
/// width or height, a camera looking nowhere (eye = target) or with `up`
/// along the view, a bad field of view or height, non-finite values, a
/// transfer function of fewer than 2 entries or with entries outside
/// [0, 1] or NaN, a bad range, step <= 0 or so small that a ray through
/// the grid would take more than 131072 samples, early termination outside (0, 1],
/// unknown enum values, bad `struct_size`, width·height·4 overflowing, a
/// `capacity_floats` below width·height·4 (the message names the size
/// needed), a grid too small for a cubic filter); `TSR_ERROR_CANCELLED`
/// (by `options.progress`); `TSR_ERROR_OUT_OF_MEMORY`. `rgba_out` is
/// untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_render_volume(
    renderer: *const tsr_renderer,
    grid: *const tsr_grid,
    options: *const tsr_volume_render_options,
    rgba_out: *mut f32,
    capacity_floats: usize,
) -> tsr_status {
    guard(|| {
        let r = &arg_ref(renderer, "renderer")?.renderer;
        let g = grid_ref(grid)?;
        let o = read_options(options, "options")?;
        let params = volume_params(&o, g)?;
        let (w, h) = (params.width, params.height);
        let out = output(rgba_out, capacity_floats, w, h, 4, "rgba_out", "floats")?;
        let progress = o.callback();
        let image = CProgress::lend(progress.as_ref(), |p| {
            r.render_volume_with_progress(g, &params, p)
        })?;
        copy_image(&image, out);
        Ok(())
    })
}

/// `tsr_render_volume` quantised to 8 bits per channel (round to nearest
/// after clamping to [0, 1]) into `rgba_out`: width·height·4 bytes,
/// `capacity` the bytes it holds. Errors as `tsr_render_volume`.
#[no_mangle]
pub unsafe extern "C" fn tsr_render_volume_rgba8(
    renderer: *const tsr_renderer,
    grid: *const tsr_grid,
    options: *const tsr_volume_render_options,
    rgba_out: *mut u8,
    capacity: usize,
) -> tsr_status {
    guard(|| {
        let r = &arg_ref(renderer, "renderer")?.renderer;
        let g = grid_ref(grid)?;
        let o = read_options(options, "options")?;
        let params = volume_params(&o, g)?;
        let (w, h) = (params.width, params.height);
        let out = output(rgba_out, capacity, w, h, 4, "rgba_out", "bytes")?;
        let progress = o.callback();
        let image = CProgress::lend(progress.as_ref(), |p| {
            r.render_volume_with_progress(g, &params, p)
        })?;
        out.copy_from_slice(&image.to_rgba8());
        Ok(())
    })
}

/// Renders the triangles of `mesh` (polygons fan-triangulated) as `options`
/// asks (NULL: defaults): per pixel the nearest surface its centre's ray
/// meets, shaded by two-sided headlight Phong with the interpolated vertex
/// normals (face normals without), alpha 1; the background elsewhere.
/// `rgba_out` receives width·height·4 floats (layout as
/// `tsr_render_volume`; `capacity_floats` it holds); `depth_out` (NULL, or
/// `depth_capacity` >= width·height floats) the ray distance to the surface
/// per pixel in world units, +infinity where uncovered.
///
/// Errors: `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (bad
/// size, camera, colours or coefficients as for `tsr_render_volume`,
/// capacities too small); `TSR_ERROR_CANCELLED` (by `options.progress`);
/// `TSR_ERROR_OUT_OF_MEMORY`. Nothing is written on error.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn tsr_render_mesh(
    renderer: *const tsr_renderer,
    mesh: *const tsr_surface,
    options: *const tsr_mesh_render_options,
    rgba_out: *mut f32,
    capacity_floats: usize,
    depth_out: *mut f32,
    depth_capacity: usize,
) -> tsr_status {
    guard(|| {
        let r = &arg_ref(renderer, "renderer")?.renderer;
        let m = surface_ref(mesh)?;
        let o = read_options(options, "mesh_options")?;
        let params = mesh_params(&o)?;
        let (w, h) = (params.width, params.height);
        let out = output(rgba_out, capacity_floats, w, h, 4, "rgba_out", "floats")?;
        let depth = match depth_out.is_null() {
            true => None,
            false => Some(output(
                depth_out,
                depth_capacity,
                w,
                h,
                1,
                "depth_out",
                "floats",
            )?),
        };
        let progress = o.callback();
        let (image, d) = CProgress::lend(progress.as_ref(), |p| {
            r.render_mesh_with_progress(m, &params, p)
        })?;
        copy_image(&image, out);
        if let Some(depth) = depth {
            depth.copy_from_slice(&d);
        }
        Ok(())
    })
}

/// The volume in front of the opaque mesh: each pixel's ray stops where it
/// meets the mesh and the volume is composited over the mesh's image
/// (rgb = C + (1 − A)·mesh.rgb, a = A + (1 − A)·mesh.a). Image size, camera
/// and background come from `volume_options` (NULL: defaults);
/// `mesh_options` (NULL: defaults) gives the surface's colour and shading
/// (its size, camera and background are ignored). `rgba_out` as for
/// `tsr_render_volume`. `volume_options.progress` sees the mesh frame, then
/// the volume's (`mesh_options.progress` is not called).
///
/// Errors: as `tsr_render_volume` and `tsr_render_mesh`. `rgba_out` is
/// untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_render_volume_over_mesh(
    renderer: *const tsr_renderer,
    grid: *const tsr_grid,
    volume_options: *const tsr_volume_render_options,
    mesh: *const tsr_surface,
    mesh_options: *const tsr_mesh_render_options,
    rgba_out: *mut f32,
    capacity_floats: usize,
) -> tsr_status {
    guard(|| {
        let r = &arg_ref(renderer, "renderer")?.renderer;
        let g = grid_ref(grid)?;
        let m = surface_ref(mesh)?;
        let o = read_options(volume_options, "options")?;
        let volume = volume_params(&o, g)?;
        let surface = mesh_from_c(mesh_options)?;
        let (w, h) = (volume.width, volume.height);
        let out = output(rgba_out, capacity_floats, w, h, 4, "rgba_out", "floats")?;
        let progress = o.callback();
        let image = CProgress::lend(progress.as_ref(), |p| {
            r.render_volume_over_mesh_with_progress(g, &volume, m, &surface, p)
        })?;
        copy_image(&image, out);
        Ok(())
    })
}

/// The plane through `plane_point` with normal `plane_normal` (3 doubles
/// each, world units; the normal of any non-zero length) through the
/// volume, seen by `options`' camera (NULL: defaults): where a pixel's ray
/// meets the plane inside the volume's box, the reconstructed value
/// (`options.filter`) coloured by the transfer function without opacity
/// correction, composited over the background; the background elsewhere.
/// Mode, step, shading and pre-integration are ignored. `rgba_out` as for
/// `tsr_render_volume`, and so is `options.progress`.
///
/// Errors: as `tsr_render_volume`, and `TSR_ERROR_INVALID_ARGUMENT` for a
/// non-finite point or a zero or non-finite normal. `rgba_out` is
/// untouched on error.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn tsr_render_slice(
    renderer: *const tsr_renderer,
    grid: *const tsr_grid,
    options: *const tsr_volume_render_options,
    plane_point: *const f64,
    plane_normal: *const f64,
    rgba_out: *mut f32,
    capacity_floats: usize,
) -> tsr_status {
    guard(|| {
        let r = &arg_ref(renderer, "renderer")?.renderer;
        let g = grid_ref(grid)?;
        let o = read_options(options, "options")?;
        let params = volume_params(&o, g)?;
        let point = arg_vec3(plane_point, "plane_point")?;
        let normal = arg_vec3(plane_normal, "plane_normal")?;
        let (w, h) = (params.width, params.height);
        let out = output(rgba_out, capacity_floats, w, h, 4, "rgba_out", "floats")?;
        let progress = o.callback();
        let image = CProgress::lend(progress.as_ref(), |p| {
            r.render_slice_with_progress(g, &params, point, normal, p)
        })?;
        copy_image(&image, out);
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::enums::{TSR_RENDER_BACKEND_CPU, TSR_RENDER_BACKEND_GPU};
    use crate::grid::{tsr_grid_create_marschner_lobb, tsr_grid_free};
    use crate::surface::{tsr_surface_create_triangles, tsr_surface_free};
    use crate::tsr_last_error_message;
    use crate::tsr_status::*;
    use std::ffi::CStr;
    use std::ptr::{null, null_mut};

    fn message() -> String {
        // SAFETY: never NULL.
        unsafe { CStr::from_ptr(tsr_last_error_message()) }
            .to_string_lossy()
            .into_owned()
    }

    /// Asserts `status` and that the message mentions `needle`.
    fn expect(status: tsr_status, want: tsr_status, needle: &str) {
        assert_eq!(status, want, "{}", message());
        assert!(
            message().contains(needle),
            "{:?} lacks {needle:?}",
            message()
        );
    }

    #[test]
    fn negative_shading_coefficients_are_refused_even_with_shading_off() {
        let g = Grid::with_type(
            [2, 2, 2],
            [0.0; 3],
            [1.0; 3],
            vec![0.0; 8],
            tessera::grid::ScalarType::F32,
        )
        .unwrap();
        let mut o = tsr_volume_render_options_default();
        assert_eq!(o.shading, 0);
        assert!(volume_from_c(&o, &g).is_ok());
        o.shininess = -1.0;
        let e = volume_from_c(&o, &g).unwrap_err();
        assert_eq!(e.kind, tessera::ErrorKind::InvalidArgument);
        assert_eq!(e.message, "options.shininess is -1, must be >= 0");
        o.shininess = 0.0;
        o.ambient = -0.5;
        let e = volume_from_c(&o, &g).unwrap_err();
        assert_eq!(e.message, "options.ambient is -0.5, must be >= 0");
    }

    struct Fixture {
        renderer: *mut tsr_renderer,
        grid: *mut tsr_grid,
        mesh: *mut tsr_surface,
    }

    impl Fixture {
        fn new() -> Self {
            let (mut renderer, mut grid, mut mesh) = (null_mut(), null_mut(), null_mut());
            let o = tsr_render_device_options {
                backend: TSR_RENDER_BACKEND_CPU,
                ..tsr_render_device_options_default()
            };
            // A square in the plane z = 0 covering [−1, 1]².
            let pos = [
                -1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0,
            ];
            let tris = [0u32, 1, 2, 0, 2, 3];
            unsafe {
                assert_eq!(tsr_renderer_create(&o, &mut renderer), TSR_OK);
                assert_eq!(tsr_grid_create_marschner_lobb(9, &mut grid), TSR_OK);
                assert_eq!(
                    tsr_surface_create_triangles(pos.as_ptr(), 4, tris.as_ptr(), 2, &mut mesh),
                    TSR_OK
                );
            }
            Fixture {
                renderer,
                grid,
                mesh,
            }
        }
    }

    impl Drop for Fixture {
        fn drop(&mut self) {
            unsafe {
                tsr_renderer_free(self.renderer);
                tsr_grid_free(self.grid);
                tsr_surface_free(self.mesh);
            }
        }
    }

    fn small() -> tsr_volume_render_options {
        tsr_volume_render_options {
            width: 8,
            height: 6,
            background: [0.0; 4],
            ..tsr_volume_render_options_default()
        }
    }

    #[test]
    fn backends() {
        let mut r = null_mut();
        let mut o = tsr_render_device_options_default();
        unsafe {
            // Automatic: the GPU where a device exists, else the CPU with a
            // notice.
            assert_eq!(tsr_renderer_create(null(), &mut r), TSR_OK);
            let gpu = tsr_renderer_is_gpu(r) != 0;
            let name = CStr::from_ptr(tsr_renderer_backend_name(r));
            let notice = CStr::from_ptr(tsr_renderer_notice(r)).to_str().unwrap();
            let api = CStr::from_ptr(tsr_renderer_backend_api(r)).to_bytes();
            if gpu {
                assert!(name.to_bytes() != b"cpu reference" && notice.is_empty());
                assert!(api == b"vulkan" || api == b"gl", "{api:?}");
            } else {
                assert_eq!(name.to_str().unwrap(), "cpu reference");
                assert!(notice.contains("CPU reference"));
                assert_eq!(api, b"cpu");
            }
            tsr_renderer_free(r);
            o.backend = TSR_RENDER_BACKEND_CPU;
            assert_eq!(tsr_renderer_create(&o, &mut r), TSR_OK);
            assert_eq!(CStr::from_ptr(tsr_renderer_notice(r)).to_bytes(), b"");
            tsr_renderer_free(r);
            tsr_renderer_free(null_mut());
            assert_eq!(
                CStr::from_ptr(tsr_renderer_backend_name(null())).to_bytes(),
                b""
            );
            assert_eq!(
                CStr::from_ptr(tsr_renderer_backend_api(null())).to_bytes(),
                b""
            );

            let sentinel = 0x40 as *mut tsr_renderer;
            let mut out = sentinel;
            o.backend = TSR_RENDER_BACKEND_GPU;
            if gpu {
                assert_eq!(tsr_renderer_create(&o, &mut r), TSR_OK);
                assert_eq!(tsr_renderer_is_gpu(r), 1);
                tsr_renderer_free(r);
            } else {
                expect(
                    tsr_renderer_create(&o, &mut out),
                    TSR_ERROR_NO_DEVICE,
                    "GPU",
                );
            }
            o.backend = 9;
            expect(
                tsr_renderer_create(&o, &mut out),
                TSR_ERROR_INVALID_ARGUMENT,
                "backend",
            );
            o.backend = TSR_RENDER_BACKEND_CPU;
            o.struct_size = 2;
            expect(
                tsr_renderer_create(&o, &mut out),
                TSR_ERROR_INVALID_ARGUMENT,
                "struct_size",
            );
            expect(
                tsr_renderer_create(null(), null_mut()),
                TSR_ERROR_NULL_ARGUMENT,
                "out",
            );
            assert_eq!(out, sentinel);
        }
    }

    /// Every bad argument is a status with a message, and the output keeps
    /// its sentinel values.
    #[test]
    fn volume_error_paths() {
        let f = Fixture::new();
        let mut buf = vec![7.0f32; 8 * 6 * 4];
        let cap = buf.len();
        let run = |o: &tsr_volume_render_options, buf: &mut [f32], cap: usize| unsafe {
            tsr_render_volume(f.renderer, f.grid, o, buf.as_mut_ptr(), cap)
        };
        unsafe {
            expect(
                tsr_render_volume(null(), f.grid, &small(), buf.as_mut_ptr(), cap),
                TSR_ERROR_NULL_ARGUMENT,
                "renderer",
            );
            expect(
                tsr_render_volume(f.renderer, null(), &small(), buf.as_mut_ptr(), cap),
                TSR_ERROR_NULL_ARGUMENT,
                "grid",
            );
            expect(
                tsr_render_volume(f.renderer, f.grid, &small(), null_mut(), cap),
                TSR_ERROR_NULL_ARGUMENT,
                "rgba_out",
            );
        }
        let bad: Vec<(tsr_volume_render_options, &str)> = vec![
            (
                tsr_volume_render_options {
                    width: 0,
                    ..small()
                },
                "0 x 6",
            ),
            (
                tsr_volume_render_options {
                    camera: tsr_camera {
                        target: small().camera.eye,
                        ..small().camera
                    },
                    ..small()
                },
                "looks nowhere",
            ),
            (
                tsr_volume_render_options {
                    camera: tsr_camera {
                        fov_y_degrees: f64::NAN,
                        ..small().camera
                    },
                    ..small()
                },
                "projection",
            ),
            (
                tsr_volume_render_options {
                    step: f32::NAN,
                    ..small()
                },
                "step",
            ),
            (
                tsr_volume_render_options {
                    isovalue: f32::NAN,
                    ..small()
                },
                "isovalue",
            ),
            (
                tsr_volume_render_options {
                    early_termination: 0.0,
                    ..small()
                },
                "early termination",
            ),
            (tsr_volume_render_options { mode: 0, ..small() }, "mode"),
            (
                tsr_volume_render_options {
                    filter: 7,
                    ..small()
                },
                "filter",
            ),
            (
                tsr_volume_render_options {
                    tf_range: [f32::NAN, 1.0],
                    ..small()
                },
                "tf_range",
            ),
            (
                tsr_volume_render_options {
                    background: [0.0, 0.0, 2.0, 1.0],
                    ..small()
                },
                "colours",
            ),
            (
                tsr_volume_render_options {
                    struct_size: 3,
                    ..small()
                },
                "struct_size",
            ),
        ];
        for (o, needle) in &bad {
            expect(run(o, &mut buf, cap), TSR_ERROR_INVALID_ARGUMENT, needle);
        }
        let no_table = tsr_volume_render_options {
            tf_count: 3,
            ..small()
        };
        expect(
            run(&no_table, &mut buf, cap),
            TSR_ERROR_NULL_ARGUMENT,
            "tf_rgba",
        );
        let one = [0.5f32, 0.5, 0.5, 0.5];
        let nan = [0.0f32, 0.0, 0.0, 0.0, f32::NAN, 1.0, 1.0, 1.0];
        let tf = |p: *const f32, n: usize| tsr_volume_render_options {
            tf_rgba: p,
            tf_count: n,
            tf_range: [0.0, 1.0],
            ..small()
        };
        expect(
            run(&tf(one.as_ptr(), 1), &mut buf, cap),
            TSR_ERROR_INVALID_ARGUMENT,
            "at least 2",
        );
        expect(
            run(&tf(nan.as_ptr(), 2), &mut buf, cap),
            TSR_ERROR_INVALID_ARGUMENT,
            "entry 1",
        );
        expect(
            run(&tf(one.as_ptr(), usize::MAX), &mut buf, cap),
            TSR_ERROR_INVALID_ARGUMENT,
            "overflows",
        );
        expect(
            run(&small(), &mut buf, cap - 1),
            TSR_ERROR_INVALID_ARGUMENT,
            "needs 192",
        );
        let huge = tsr_volume_render_options {
            width: usize::MAX / 2,
            height: 3,
            ..small()
        };
        expect(
            run(&huge, &mut buf, cap),
            TSR_ERROR_INVALID_ARGUMENT,
            "overflows",
        );
        let mut bytes = vec![9u8; cap - 1];
        unsafe {
            expect(
                tsr_render_volume_rgba8(f.renderer, f.grid, &small(), bytes.as_mut_ptr(), cap - 1),
                TSR_ERROR_INVALID_ARGUMENT,
                "needs 192 bytes",
            );
        }
        assert!(buf.iter().all(|&x| x == 7.0) && bytes.iter().all(|&b| b == 9));
    }

    /// The C call gives the Rust renderer's image, in floats and in bytes;
    /// with the fitted camera the corners show the (transparent) background.
    #[test]
    fn volume_matches_rust() {
        let f = Fixture::new();
        let o = small();
        let mut buf = vec![0.0f32; 8 * 6 * 4 + 3];
        let mut bytes = vec![0u8; 8 * 6 * 4];
        unsafe {
            assert_eq!(
                tsr_render_volume(f.renderer, f.grid, &o, buf.as_mut_ptr(), buf.len()),
                TSR_OK
            );
            assert_eq!(
                tsr_render_volume_rgba8(f.renderer, f.grid, &o, bytes.as_mut_ptr(), bytes.len()),
                TSR_OK
            );
        }
        let g = unsafe { &*(*f.grid).0 };
        let params = volume_from_c(&o, g).unwrap();
        let want = tessera::render::cpu::render_volume(g, &params).unwrap();
        assert_eq!(&buf[..want.rgba.len()], &want.rgba[..]);
        assert_eq!(&buf[want.rgba.len()..], &[0.0; 3], "only w·h·4 written");
        assert_eq!(bytes, want.to_rgba8());
        assert_eq!(&buf[..4], &[0.0; 4], "corner is background");
        let centre = 4 * (3 * 8 + 4);
        assert!(buf[centre + 3] > 0.0, "the centre ray meets the volume");
    }

    #[test]
    fn mesh_composite_and_slice() {
        let f = Fixture::new();
        let m = tsr_mesh_render_options {
            width: 8,
            height: 6,
            ..tsr_mesh_render_options_default()
        };
        let mut rgba = vec![5.0f32; 8 * 6 * 4];
        let mut depth = vec![5.0f32; 8 * 6];
        unsafe {
            expect(
                tsr_render_mesh(
                    f.renderer,
                    null(),
                    &m,
                    rgba.as_mut_ptr(),
                    rgba.len(),
                    null_mut(),
                    0,
                ),
                TSR_ERROR_NULL_ARGUMENT,
                "mesh",
            );
            expect(
                tsr_render_mesh(
                    f.renderer,
                    f.mesh,
                    &m,
                    rgba.as_mut_ptr(),
                    rgba.len(),
                    depth.as_mut_ptr(),
                    depth.len() - 1,
                ),
                TSR_ERROR_INVALID_ARGUMENT,
                "depth_out",
            );
            let no_eye = tsr_mesh_render_options {
                camera: tsr_camera {
                    eye: m.camera.target,
                    ..m.camera
                },
                ..m
            };
            expect(
                tsr_render_mesh(
                    f.renderer,
                    f.mesh,
                    &no_eye,
                    rgba.as_mut_ptr(),
                    rgba.len(),
                    null_mut(),
                    0,
                ),
                TSR_ERROR_INVALID_ARGUMENT,
                "looks nowhere",
            );
            assert!(rgba.iter().chain(&depth).all(|&x| x == 5.0));
            assert_eq!(
                tsr_render_mesh(
                    f.renderer,
                    f.mesh,
                    &m,
                    rgba.as_mut_ptr(),
                    rgba.len(),
                    depth.as_mut_ptr(),
                    depth.len(),
                ),
                TSR_OK
            );
        }
        // The square is seen at the centre, at the ray's distance to the
        // plane z = 0; the corners miss it.
        let centre = 3 * 8 + 4;
        let frame = camera_from_c(&m.camera).unwrap().frame(8, 6).unwrap();
        let (o, d) = frame.ray(8, 6, 4, 3);
        let t = (-o[2] / d[2]) as f32;
        assert!(
            (depth[centre] - t).abs() < 1e-5 * t,
            "{} vs {t}",
            depth[centre]
        );
        assert_eq!(rgba[4 * centre + 3], 1.0);
        assert_eq!(depth[0], f32::INFINITY);

        // In front of the mesh the volume only adds to it: the composite's
        // opacity is 1 at the centre, and behind the mesh nothing shows.
        let o = small();
        let mut over = vec![0.0f32; 8 * 6 * 4];
        let mut slice = vec![0.0f32; 8 * 6 * 4];
        let (p, n) = ([0.0f64; 3], [0.0f64, 0.0, 1.0]);
        unsafe {
            assert_eq!(
                tsr_render_volume_over_mesh(
                    f.renderer,
                    f.grid,
                    &o,
                    f.mesh,
                    &m,
                    over.as_mut_ptr(),
                    over.len()
                ),
                TSR_OK
            );
            let zero = [0.0f64; 3];
            expect(
                tsr_render_slice(
                    f.renderer,
                    f.grid,
                    &o,
                    p.as_ptr(),
                    zero.as_ptr(),
                    slice.as_mut_ptr(),
                    slice.len(),
                ),
                TSR_ERROR_INVALID_ARGUMENT,
                "normal",
            );
            assert!(slice.iter().all(|&x| x == 0.0));
            assert_eq!(
                tsr_render_slice(
                    f.renderer,
                    f.grid,
                    &o,
                    p.as_ptr(),
                    n.as_ptr(),
                    slice.as_mut_ptr(),
                    slice.len()
                ),
                TSR_OK
            );
        }
        assert!((over[4 * centre + 3] - 1.0).abs() < 1e-6);
        let g = unsafe { &*(*f.grid).0 };
        let params = volume_from_c(&o, g).unwrap();
        let want = tessera::render::cpu::render_slice(g, &params, p, n).unwrap();
        assert_eq!(slice, want.rgba);
    }
}
