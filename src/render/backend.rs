//! One renderer over the available backends, as the C API, the CLI and the
//! demo use it: [`Renderer::new`] picks a backend from a [`Preference`] and
//! forwards every render to it: the wgpu renderer ([`super::gpu`]) when a
//! device exists, else the CPU reference renderer ([`super::cpu`]).
//! [`Preference::Gpu`] without a device is an [`crate::ErrorKind::NoDevice`]
//! error; [`Preference::Auto`] then falls back to the CPU with a
//! [`Renderer::notice`]. Slice planes are drawn by the backend's own slice
//! renderer.
//!
//! The GPU backend keeps the last volume it uploaded (one [`GpuVolume`],
//! no copy of the caller's grid) and reuses it while the grid's contents
//! are the same: the cache key is the grid's dims, origin, spacing, scalar
//! type and a 64-bit checksum of all its values (read on every render, far
//! cheaper than an upload; any single changed value changes it), with the
//! filter; a volume uploaded with precomputed gradients also serves renders
//! without them. Any other grid, filter or gradient need uploads anew and
//! replaces the cached volume ([`Renderer::volume_uploads`] counts uploads).
//!
//! One `Renderer` may render from several threads at once (the CPU backend
//! is re-entrant; GPU renders serialize on the device's queue, uploads on
//! the cache's lock).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use rayon::prelude::*;

use super::cpu::{self, MeshRender};
use super::gpu::{self, Gpu, GpuVolume};
use super::{Camera, Filter, Gradients, Image, Mode, Projection, VolumeRender};
use crate::grid::{Grid, ScalarType};
use crate::progress::{Callback, Progress};
use crate::surface::SurfaceMesh;
use crate::vec3::{cross, sub};
use crate::{parallel, Error, Result};

/// Which backend a [`Renderer`] should use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Preference {
    /// The GPU when a device exists, else the CPU reference (with a notice).
    #[default]
    Auto,
    /// The GPU or a [`crate::ErrorKind::NoDevice`] error.
    Gpu,
    /// The CPU reference renderer.
    Cpu,
}

/// The backend a [`Renderer`] runs on.
#[derive(Debug)]
pub enum Backend {
    /// [`super::cpu`]: exact, deterministic, parallel on Tessera's pool.
    Cpu,
    /// [`super::gpu`]: a headless wgpu device.
    Gpu(Box<Gpu>),
}

/// A backend with its selection notice and, on the GPU, the cached volume.
#[derive(Debug)]
pub struct Renderer {
    backend: Backend,
    notice: Option<String>,
    cache: Mutex<Option<Cached>>,
    uploads: AtomicU64,
}

/// What a cached volume was uploaded from (see the module doc).
#[derive(Debug, Clone, PartialEq, Eq)]
struct VolumeKey {
    dims: [usize; 3],
    origin: [u64; 3],
    spacing: [u64; 3],
    scalar_type: ScalarType,
    checksum: u64,
    filter: Filter,
}

impl VolumeKey {
    fn new(grid: &Grid, filter: Filter) -> Result<Self> {
        Ok(VolumeKey {
            dims: grid.dims(),
            origin: grid.origin().map(f64::to_bits),
            spacing: grid.spacing().map(f64::to_bits),
            scalar_type: grid.scalar_type(),
            checksum: checksum(grid.values())?,
            filter,
        })
    }
}

/// The uploaded volume and its key.
struct Cached {
    key: VolumeKey,
    volume: Arc<GpuVolume>,
}

impl std::fmt::Debug for Cached {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Cached({:?})", self.key)
    }
}

/// FNV-1a over the values' bits in chunks (in parallel), then over the
/// chunks' hashes in order. Each step is a bijection of the running hash,
/// so changing any one value always changes the result.
fn checksum(values: &[f32]) -> Result<u64> {
    const CHUNK: usize = 1 << 16;
    const BASIS: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    let fold = |words: &mut dyn Iterator<Item = u64>| {
        words.fold(BASIS, |h, x| (h ^ x).wrapping_mul(PRIME))
    };
    let chunks: Vec<u64> = parallel::install(|| {
        values
            .par_chunks(CHUNK)
            .map(|c| fold(&mut c.iter().map(|x| u64::from(x.to_bits()))))
            .collect()
    })?;
    Ok(fold(&mut chunks.into_iter()))
}

impl Renderer {
    /// A renderer for `preference`. Errors: [`crate::ErrorKind::NoDevice`] for
    /// [`Preference::Gpu`] when no GPU device exists (the message says
    /// what to install).
    pub fn new(preference: Preference) -> Result<Self> {
        let with = |backend, notice| Renderer {
            backend,
            notice,
            cache: Mutex::new(None),
            uploads: AtomicU64::new(0),
        };
        match preference {
            Preference::Cpu => Ok(with(Backend::Cpu, None)),
            Preference::Gpu => Ok(with(Backend::Gpu(Box::new(Gpu::new()?)), None)),
            Preference::Auto => Ok(match Gpu::new() {
                Ok(g) => with(Backend::Gpu(Box::new(g)), None),
                Err(e) => with(
                    Backend::Cpu,
                    Some(format!("{e}; using the CPU reference renderer")),
                ),
            }),
        }
    }

    /// How many volumes the GPU backend has uploaded (0 on the CPU): one
    /// per render whose grid, filter or gradients differ from the cached
    /// volume's (see the module doc).
    pub fn volume_uploads(&self) -> u64 {
        self.uploads.load(Ordering::Relaxed)
    }

    /// `grid` on the device for `filter`, with precomputed gradients when
    /// `gradients` asks for them: the cached volume where it fits, else a
    /// fresh upload that replaces it.
    fn volume(
        &self,
        g: &Gpu,
        grid: &Grid,
        filter: Filter,
        gradients: Gradients,
    ) -> Result<Arc<GpuVolume>> {
        let key = VolumeKey::new(grid, filter)?;
        // The cache is replaced whole, so a panic elsewhere cannot leave it
        // half-written: a poisoned lock is still consistent.
        let mut cache = self.cache.lock().unwrap_or_else(|e| e.into_inner());
        let fits = |c: &Cached| {
            c.key == key && (gradients == Gradients::OnTheFly || c.volume.has_gradients())
        };
        if let Some(c) = cache.as_ref().filter(|c| fits(c)) {
            return Ok(c.volume.clone());
        }
        let volume = Arc::new(GpuVolume::new(g, grid, filter, gradients)?);
        self.uploads.fetch_add(1, Ordering::Relaxed);
        *cache = Some(Cached {
            key,
            volume: volume.clone(),
        });
        Ok(volume)
    }

    /// [`Renderer::volume`] for the filter and gradients `params` need.
    fn volume_for(&self, g: &Gpu, grid: &Grid, params: &VolumeRender) -> Result<Arc<GpuVolume>> {
        let gradients = match params.shading.is_some() || matches!(params.mode, Mode::Iso { .. }) {
            true => params.gradients,
            false => Gradients::OnTheFly,
        };
        self.volume(g, grid, params.filter, gradients)
    }

    /// The backend in use.
    pub fn backend(&self) -> &Backend {
        &self.backend
    }

    /// The backend's name: "cpu reference", or the GPU adapter's name.
    pub fn name(&self) -> &str {
        match &self.backend {
            Backend::Cpu => "cpu reference",
            Backend::Gpu(g) => g.adapter_name(),
        }
    }

    /// Whether the renderer runs on a GPU.
    pub fn is_gpu(&self) -> bool {
        matches!(self.backend, Backend::Gpu(_))
    }

    /// Why [`Preference::Auto`] fell back to the CPU; `None` otherwise.
    pub fn notice(&self) -> Option<&str> {
        self.notice.as_deref()
    }

    /// [`cpu::render_volume`] on this backend.
    pub fn render_volume(&self, grid: &Grid, params: &VolumeRender) -> Result<Image> {
        self.render_volume_with_progress(grid, params, None)
    }

    /// [`Renderer::render_volume`], reporting to `progress` (see
    /// [`crate::progress`]): the fraction of rows done on the CPU, the end
    /// of the frame (1) on a GPU; when it asks to cancel, the call fails
    /// with `Cancelled` (a GPU frame is cancelled after it is drawn, its
    /// image dropped).
    pub fn render_volume_with_progress(
        &self,
        grid: &Grid,
        params: &VolumeRender,
        progress: Option<Callback<'_>>,
    ) -> Result<Image> {
        match &self.backend {
            Backend::Cpu => cpu::render_volume_with_progress(grid, params, progress),
            Backend::Gpu(g) => {
                let image =
                    gpu::render_volume(g, &*self.volume_for(g, grid, params)?, grid, params)?;
                Progress::new(1, progress).advance(1)?;
                Ok(image)
            }
        }
    }

    /// [`cpu::render_mesh`] on this backend: the image and the ray distance
    /// per pixel.
    pub fn render_mesh(
        &self,
        mesh: &SurfaceMesh,
        params: &MeshRender,
    ) -> Result<(Image, Vec<f32>)> {
        self.render_mesh_with_progress(mesh, params, None)
    }

    /// [`Renderer::render_mesh`], reporting to `progress` as
    /// [`Renderer::render_volume_with_progress`] does.
    pub fn render_mesh_with_progress(
        &self,
        mesh: &SurfaceMesh,
        params: &MeshRender,
        progress: Option<Callback<'_>>,
    ) -> Result<(Image, Vec<f32>)> {
        self.mesh_frame(mesh, params, &Progress::new(params.height as u64, progress))
    }

    /// The mesh frame, one unit of `progress` per row (on a GPU all of
    /// them at the end).
    fn mesh_frame(
        &self,
        mesh: &SurfaceMesh,
        params: &MeshRender,
        progress: &Progress<'_>,
    ) -> Result<(Image, Vec<f32>)> {
        match &self.backend {
            Backend::Cpu => cpu::render_mesh_rows(mesh, params, progress),
            Backend::Gpu(g) => {
                let normals = mesh_normals(mesh);
                let frame =
                    gpu::render_mesh(g, mesh.positions(), &normals, &mesh.triangles(), params)?;
                progress.advance(params.height as u64)?;
                Ok(frame)
            }
        }
    }

    /// The volume in front of the opaque mesh: rays stop at the mesh's
    /// depth and composite over its image. Size, camera and background come
    /// from `volume`; `mesh_params` gives the surface's colour and shading
    /// (its size, camera and background are ignored).
    pub fn render_volume_over_mesh(
        &self,
        grid: &Grid,
        volume: &VolumeRender,
        mesh: &SurfaceMesh,
        mesh_params: &MeshRender,
    ) -> Result<Image> {
        self.render_volume_over_mesh_with_progress(grid, volume, mesh, mesh_params, None)
    }

    /// [`Renderer::render_volume_over_mesh`], reporting to `progress` (the
    /// mesh frame's rows, then the volume's; on a GPU the end of each
    /// frame) as [`Renderer::render_volume_with_progress`] does.
    pub fn render_volume_over_mesh_with_progress(
        &self,
        grid: &Grid,
        volume: &VolumeRender,
        mesh: &SurfaceMesh,
        mesh_params: &MeshRender,
        progress: Option<Callback<'_>>,
    ) -> Result<Image> {
        let progress = Progress::new(2 * volume.height as u64, progress);
        let surface = MeshRender {
            width: volume.width,
            height: volume.height,
            camera: volume.camera,
            background: volume.background,
            ..mesh_params.clone()
        };
        volume.validate()?;
        let (under, depth) = self.mesh_frame(mesh, &surface, &progress)?;
        match &self.backend {
            Backend::Cpu => cpu::volume_rows(grid, volume, Some(&depth), Some(&under), &progress),
            Backend::Gpu(g) => {
                let uploaded = self.volume_for(g, grid, volume)?;
                let backdrop = Some((&under, &depth[..]));
                let (image, _) = gpu::render_volume_over(g, &uploaded, grid, volume, backdrop)?;
                progress.advance(volume.height as u64)?;
                Ok(image)
            }
        }
    }

    /// [`cpu::render_slice`] on this backend.
    pub fn render_slice(
        &self,
        grid: &Grid,
        params: &VolumeRender,
        plane_point: [f64; 3],
        plane_normal: [f64; 3],
    ) -> Result<Image> {
        self.render_slice_with_progress(grid, params, plane_point, plane_normal, None)
    }

    /// [`Renderer::render_slice`], reporting to `progress` as
    /// [`Renderer::render_volume_with_progress`] does.
    pub fn render_slice_with_progress(
        &self,
        grid: &Grid,
        params: &VolumeRender,
        plane_point: [f64; 3],
        plane_normal: [f64; 3],
        progress: Option<Callback<'_>>,
    ) -> Result<Image> {
        match &self.backend {
            Backend::Cpu => {
                cpu::render_slice_with_progress(grid, params, plane_point, plane_normal, progress)
            }
            Backend::Gpu(g) => {
                let volume = self.volume(g, grid, params.filter, Gradients::OnTheFly)?;
                let image = gpu::render_slice(g, &volume, grid, params, plane_point, plane_normal)?;
                Progress::new(1, progress).advance(1)?;
                Ok(image)
            }
        }
    }
}

/// The mesh's vertex normals, or the area-weighted average of its
/// triangles' normals where it has none (the CPU reference's face normals
/// differ from these only inside curved faces).
fn mesh_normals(mesh: &SurfaceMesh) -> Vec<[f64; 3]> {
    if let Some(n) = mesh.normals() {
        return n.to_vec();
    }
    let p = mesh.positions();
    let mut n = vec![[0.0f64; 3]; p.len()];
    for t in mesh.triangles() {
        let [a, b, c] = t.map(|v| p[v as usize]);
        let f = cross(sub(b, a), sub(c, a));
        for v in t {
            for k in 0..3 {
                n[v as usize][k] += f[k];
            }
        }
    }
    n
}

/// The direction from a fitted camera's target to its eye, before
/// normalisation: in front (−y), to the right (+x) and above (+z).
pub const FIT_DIRECTION: [f64; 3] = [2.0, -3.0, 2.0];

/// Vertical field of view of a fitted camera, degrees.
pub const FIT_FOV_DEGREES: f64 = 30.0;

/// A perspective camera seeing the whole box `[lo, hi]`: it looks at the
/// box's centre from [`FIT_DIRECTION`], +z up, with a [`FIT_FOV_DEGREES`]
/// field of view, far enough that the box's bounding sphere fits the view's
/// height with a 5 % margin (so a square image's corners show background).
/// Errors: a non-finite box or `hi < lo`.
pub fn fit_camera(lo: [f64; 3], hi: [f64; 3]) -> Result<Camera> {
    if lo.iter().chain(&hi).any(|x| !x.is_finite()) || (0..3).any(|a| hi[a] < lo[a]) {
        return Err(Error::invalid(format!(
            "cannot fit a camera to the box {lo:?} .. {hi:?}"
        )));
    }
    let centre: [f64; 3] = std::array::from_fn(|a| 0.5 * (lo[a] + hi[a]));
    let radius = (0..3)
        .map(|a| (0.5 * (hi[a] - lo[a])).powi(2))
        .sum::<f64>()
        .sqrt();
    // A point (a zero box) still gets a camera at a unit distance.
    let radius = if radius > 0.0 { radius } else { 0.5 };
    let distance = 1.05 * radius / (0.5 * FIT_FOV_DEGREES.to_radians()).sin();
    let d = FIT_DIRECTION;
    let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    Ok(Camera {
        eye: std::array::from_fn(|a| centre[a] + distance * d[a] / len),
        target: centre,
        up: [0.0, 0.0, 1.0],
        projection: Projection::Perspective {
            fov_y_degrees: FIT_FOV_DEGREES,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::marschner_lobb;
    use crate::ErrorKind;

    #[test]
    fn preferences() {
        let cpu = Renderer::new(Preference::Cpu).unwrap();
        assert_eq!(
            (cpu.name(), cpu.is_gpu(), cpu.notice()),
            ("cpu reference", false, None)
        );
        // Auto takes the GPU where one exists, else falls back with a notice;
        // Gpu is the GPU or a no-device error.
        let auto = Renderer::new(Preference::Auto).unwrap();
        match Renderer::new(Preference::Gpu) {
            Ok(g) => {
                assert!(g.is_gpu() && auto.is_gpu() && auto.notice().is_none());
                assert_eq!(g.name(), auto.name());
            }
            Err(e) => {
                assert_eq!(e.kind, ErrorKind::NoDevice);
                assert!(!auto.is_gpu() && auto.notice().unwrap().contains("CPU reference"));
            }
        }
    }

    /// The fitted camera's corner rays miss the box, its centre ray hits the
    /// box centre; the CPU backend gives the reference image.
    #[test]
    fn fitted_view_and_forwarding() {
        let g = marschner_lobb(9).unwrap();
        let [lo, hi] = g.bounds();
        let cam = fit_camera(lo, hi).unwrap();
        let frame = cam.frame(16, 16).unwrap();
        for (i, j) in [(0, 0), (15, 0), (0, 15), (15, 15)] {
            let (o, d) = frame.ray(16, 16, i, j);
            assert!(
                super::super::ray_box(o, d, lo, hi).is_none(),
                "corner {i} {j}"
            );
        }
        let mut params = VolumeRender::new(cam, &g).unwrap();
        (params.width, params.height) = (16, 16);
        let r = Renderer::new(Preference::Cpu).unwrap();
        assert_eq!(
            r.render_volume(&g, &params).unwrap(),
            cpu::render_volume(&g, &params).unwrap()
        );
        assert!(fit_camera([0.0; 3], [f64::NAN; 3]).is_err());
        assert_eq!(r.volume_uploads(), 0);
    }

    /// The GPU backend uploads a grid once for repeated renders, again for
    /// changed values, another filter or newly needed gradients, and the
    /// cached renders equal fresh ones.
    #[test]
    fn volume_cache() {
        let Ok(r) = Renderer::new(Preference::Gpu) else {
            eprintln!("no GPU device, volume cache test skipped");
            return;
        };
        let g = marschner_lobb(9).unwrap();
        let [lo, hi] = g.bounds();
        let mut params = VolumeRender::new(fit_camera(lo, hi).unwrap(), &g).unwrap();
        (params.width, params.height) = (16, 16);
        let first = r.render_volume(&g, &params).unwrap();
        assert_eq!(r.render_volume(&g, &params).unwrap(), first);
        r.render_slice(&g, &params, [0.0; 3], [0.0, 0.0, 1.0])
            .unwrap();
        assert_eq!(r.volume_uploads(), 1);
        // One value changed, everything else equal: a new upload.
        let mut values = g.values().to_vec();
        values[4 * 81 + 4 * 9 + 4] += 0.25;
        let changed = Grid::new(g.dims(), g.origin(), g.spacing(), values).unwrap();
        assert_ne!(r.render_volume(&changed, &params).unwrap(), first);
        assert_eq!(r.volume_uploads(), 2);
        // The same values in another grid share the cached upload.
        let copy = Grid::new(g.dims(), g.origin(), g.spacing(), g.values().to_vec()).unwrap();
        assert_eq!(r.render_volume(&copy, &params).unwrap(), first);
        assert_eq!(r.volume_uploads(), 3);
        assert_eq!(r.render_volume(&g, &params).unwrap(), first);
        assert_eq!(r.volume_uploads(), 3);
        params.filter = Filter::CatmullRom;
        r.render_volume(&g, &params).unwrap();
        assert_eq!(r.volume_uploads(), 4);
        // Precomputed gradients need a new upload, which then also serves
        // renders without them.
        params.mode = Mode::Iso { value: 0.5 };
        params.gradients = Gradients::Precomputed;
        r.render_volume(&g, &params).unwrap();
        params.mode = Mode::Dvr;
        r.render_volume(&g, &params).unwrap();
        assert_eq!(r.volume_uploads(), 5);
        assert_ne!(
            checksum(&[0.0, 1.0]).unwrap(),
            checksum(&[1.0, 0.0]).unwrap()
        );
        assert!(fit_camera([1.0; 3], [0.0; 3]).is_err());
    }
}
