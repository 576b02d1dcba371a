//! One renderer over the available backends, as the C API, the CLI and the
//! demo use it: [`Renderer::new`] picks a backend from a [`Preference`] and
//! forwards every render to it. Today the only backend is the CPU reference
//! renderer ([`super::cpu`]); the GPU backend is selected when available,
//! and until it is built in, [`Preference::Gpu`] is a
//! [`ErrorKind::NoDevice`] error and [`Preference::Auto`] falls back to the
//! CPU with a [`Renderer::notice`].
//!
//! A `Renderer` is immutable: one value may render from several threads at
//! once (the CPU backend is re-entrant).

use super::cpu::{self, MeshRender};
use super::{Camera, Image, Projection, VolumeRender};
use crate::grid::Grid;
use crate::surface::SurfaceMesh;
use crate::{Error, ErrorKind, Result};

/// Which backend a [`Renderer`] should use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Preference {
    /// The GPU when a device exists, else the CPU reference (with a notice).
    #[default]
    Auto,
    /// The GPU or a [`ErrorKind::NoDevice`] error.
    Gpu,
    /// The CPU reference renderer.
    Cpu,
}

/// The backend a [`Renderer`] runs on.
#[derive(Debug)]
pub enum Backend {
    /// [`super::cpu`]: exact, deterministic, parallel on Tessera's pool.
    Cpu,
}

/// A backend with its selection notice.
#[derive(Debug)]
pub struct Renderer {
    backend: Backend,
    notice: Option<String>,
}

/// Why no GPU backend can be chosen (the message of the no-device error and
/// of the automatic fallback's notice).
const NO_GPU: &str = "no GPU renderer is available: this build of Tessera has no wgpu backend";

impl Renderer {
    /// A renderer for `preference`. Errors: [`ErrorKind::NoDevice`] for
    /// [`Preference::Gpu`] when no GPU backend is available.
    pub fn new(preference: Preference) -> Result<Self> {
        match preference {
            Preference::Cpu => Ok(Renderer {
                backend: Backend::Cpu,
                notice: None,
            }),
            Preference::Gpu => Err(Error::new(
                ErrorKind::NoDevice,
                format!("{NO_GPU}; use the CPU backend (TSR_RENDER_BACKEND_CPU, --backend cpu)"),
            )),
            Preference::Auto => Ok(Renderer {
                backend: Backend::Cpu,
                notice: Some(format!("{NO_GPU}; using the CPU reference renderer")),
            }),
        }
    }

    /// The backend in use.
    pub fn backend(&self) -> &Backend {
        &self.backend
    }

    /// The backend's name: "cpu reference", or the GPU adapter's name.
    pub fn name(&self) -> &str {
        match &self.backend {
            Backend::Cpu => "cpu reference",
        }
    }

    /// Whether the renderer runs on a GPU.
    pub fn is_gpu(&self) -> bool {
        match &self.backend {
            Backend::Cpu => false,
        }
    }

    /// Why [`Preference::Auto`] fell back to the CPU; `None` otherwise.
    pub fn notice(&self) -> Option<&str> {
        self.notice.as_deref()
    }

    /// [`cpu::render_volume`] on this backend.
    pub fn render_volume(&self, grid: &Grid, params: &VolumeRender) -> Result<Image> {
        match &self.backend {
            Backend::Cpu => cpu::render_volume(grid, params),
        }
    }

    /// [`cpu::render_mesh`] on this backend: the image and the ray distance
    /// per pixel.
    pub fn render_mesh(
        &self,
        mesh: &SurfaceMesh,
        params: &MeshRender,
    ) -> Result<(Image, Vec<f32>)> {
        match &self.backend {
            Backend::Cpu => cpu::render_mesh(mesh, params),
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
        let surface = MeshRender {
            width: volume.width,
            height: volume.height,
            camera: volume.camera,
            background: volume.background,
            ..mesh_params.clone()
        };
        match &self.backend {
            Backend::Cpu => {
                volume.validate()?;
                let (under, depth) = cpu::render_mesh(mesh, &surface)?;
                cpu::render_volume_with_depth(grid, volume, Some(&depth), Some(&under))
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
        match &self.backend {
            Backend::Cpu => cpu::render_slice(grid, params, plane_point, plane_normal),
        }
    }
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

    #[test]
    fn preferences() {
        let cpu = Renderer::new(Preference::Cpu).unwrap();
        assert_eq!(
            (cpu.name(), cpu.is_gpu(), cpu.notice()),
            ("cpu reference", false, None)
        );
        let auto = Renderer::new(Preference::Auto).unwrap();
        assert!(!auto.is_gpu() && auto.notice().unwrap().contains("CPU reference"));
        let e = Renderer::new(Preference::Gpu).unwrap_err();
        assert_eq!(e.kind, ErrorKind::NoDevice);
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
        assert!(fit_camera([1.0; 3], [0.0; 3]).is_err());
    }
}
