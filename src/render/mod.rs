//! Volume and mesh rendering: a headless wgpu renderer ([`gpu`]) and a CPU
//! reference renderer ([`cpu`]) that compute the same volume rendering
//! integral with the same rays and the same samples (docs/render.md).
//!
//! Conventions shared by both renderers:
//! - Pixel (i, j), i left to right and j top to bottom, is the ray through
//!   its centre ([`Camera::ray`]); directions are unit vectors, distances
//!   are world units.
//! - The volume's world box is `[origin, origin + spacing · (dims − 1)]`;
//!   a world point p has continuous voxel coordinates `(p − origin) /
//!   spacing` (0 at the first sample), reconstructed with clamp-to-edge.
//! - Samples lie at `t = t_enter + (k + ½) Δ` for k = 0, 1, … while
//!   `t < t_exit`, with `Δ = step · min(spacing)` (the step is given in
//!   voxels).
//! - A transfer function's opacity is per voxel of length (`min(spacing)`);
//!   a sample's opacity is corrected to `1 − (1 − α)^step`.

pub mod backend;
pub mod cpu;
pub mod gpu;

use crate::filter::{gradient, Border, GradientOperator};
use crate::grid::Grid;
use crate::vec3::{cross, length, sub, unit};
use crate::{Error, Result};

/// The precomputed shading gradients of both renderers: central differences
/// (world units, clamped border) of `grid`, one sample vector per component.
fn gradient_components(grid: &Grid) -> Result<[Vec<f32>; 3]> {
    let g = gradient(
        grid,
        GradientOperator::CentralDifference,
        Border::Clamp,
        None,
    )?;
    Ok(std::array::from_fn(|a| g.iter().map(|v| v[a]).collect()))
}

/// How rays leave the camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// A pinhole at the eye with this vertical field of view (degrees, in
    /// (0, 180)).
    Perspective { fov_y_degrees: f64 },
    /// Parallel rays; the image spans this world height.
    Orthographic { height: f64 },
}

/// A camera looking from `eye` at `target`, `up` giving the image's
/// vertical direction (it need not be orthogonal to the view, only not
/// parallel to it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub eye: [f64; 3],
    pub target: [f64; 3],
    pub up: [f64; 3],
    pub projection: Projection,
}

/// A camera's orthonormal frame: unit `forward`, `right` and `up`, and the
/// half extents of the image plane at distance 1 (perspective) or in world
/// units (orthographic).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub eye: [f64; 3],
    pub forward: [f64; 3],
    pub right: [f64; 3],
    pub up: [f64; 3],
    pub half_width: f64,
    pub half_height: f64,
    pub perspective: bool,
}

impl Frame {
    /// An upper bound on the ray parameter t of any sample in `grid`'s box,
    /// world units: the farthest box corner from the eye, plus the image
    /// half-diagonal for orthographic rays (which start off the eye).
    pub fn reach(&self, grid: &Grid) -> f64 {
        let [lo, hi] = grid.bounds();
        let corners =
            (0..8).map(|c| std::array::from_fn(|a| if c >> a & 1 == 1 { hi[a] } else { lo[a] }));
        let farthest = corners
            .map(|p: [f64; 3]| length(sub(p, self.eye)))
            .fold(0.0, f64::max);
        let offset = if self.perspective {
            0.0
        } else {
            length([self.half_width, self.half_height, 0.0])
        };
        farthest + offset
    }
}

impl Camera {
    /// The camera's frame for an image of `width` × `height` pixels.
    /// Errors: non-finite values, eye = target, `up` parallel to the view,
    /// a field of view outside (0°, 180°), a non-positive orthographic
    /// height, or a zero-sized image.
    pub fn frame(&self, width: usize, height: usize) -> Result<Frame> {
        if width == 0 || height == 0 {
            return Err(Error::invalid(format!(
                "image of {width} x {height} pixels"
            )));
        }
        let finite = |v: [f64; 3]| v.iter().all(|x| x.is_finite());
        if !finite(self.eye) || !finite(self.target) || !finite(self.up) {
            return Err(Error::invalid("camera eye, target and up must be finite"));
        }
        let forward = unit(sub(self.target, self.eye))
            .ok_or_else(|| Error::invalid("camera eye equals its target: it looks nowhere"))?;
        let right = unit(cross(forward, self.up))
            .filter(|_| {
                let u = unit(self.up).unwrap_or([0.0; 3]);
                let c = cross(forward, u);
                (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt() > 1e-9
            })
            .ok_or_else(|| Error::invalid("camera up is zero or parallel to the view"))?;
        let up = cross(right, forward);
        let aspect = width as f64 / height as f64;
        let (half_height, perspective) = match self.projection {
            Projection::Perspective { fov_y_degrees: f }
                if f.is_finite() && f > 0.0 && f < 180.0 =>
            {
                ((0.5 * f.to_radians()).tan(), true)
            }
            Projection::Orthographic { height: h } if h.is_finite() && h > 0.0 => (0.5 * h, false),
            p => {
                return Err(Error::invalid(format!(
                    "camera projection {p:?} is invalid"
                )))
            }
        };
        Ok(Frame {
            eye: self.eye,
            forward,
            right,
            up,
            half_width: half_height * aspect,
            half_height,
            perspective,
        })
    }
}

impl Frame {
    /// The ray (origin, unit direction) through pixel (i, j) of a
    /// `width` × `height` image.
    pub fn ray(&self, width: usize, height: usize, i: usize, j: usize) -> ([f64; 3], [f64; 3]) {
        let x = (2.0 * (i as f64 + 0.5) / width as f64 - 1.0) * self.half_width;
        let y = (1.0 - 2.0 * (j as f64 + 0.5) / height as f64) * self.half_height;
        let offset = |k: usize| x * self.right[k] + y * self.up[k];
        if self.perspective {
            let d = [
                self.forward[0] + offset(0),
                self.forward[1] + offset(1),
                self.forward[2] + offset(2),
            ];
            (self.eye, unit(d).expect("a finite frame"))
        } else {
            (
                [
                    self.eye[0] + offset(0),
                    self.eye[1] + offset(1),
                    self.eye[2] + offset(2),
                ],
                self.forward,
            )
        }
    }
}

/// The parameter interval `[t_enter, t_exit]` (t ≥ 0) where the ray
/// `origin + t · dir` lies inside the box `[lo, hi]`, if it meets it.
pub fn ray_box(origin: [f64; 3], dir: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> Option<(f64, f64)> {
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for k in 0..3 {
        if dir[k] == 0.0 {
            if origin[k] < lo[k] || origin[k] > hi[k] {
                return None;
            }
            continue;
        }
        let (a, b) = ((lo[k] - origin[k]) / dir[k], (hi[k] - origin[k]) / dir[k]);
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    (t0 < t1).then_some((t0, t1))
}

/// A 1D transfer function: RGBA entries (straight, not premultiplied, in
/// [0, 1]) spread evenly over the scalar `range`; scalars between entries
/// interpolate linearly, scalars outside the range clamp to the ends. The
/// opacity is per voxel length (`min(spacing)`).
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    pub rgba: Vec<[f32; 4]>,
    pub range: [f32; 2],
}

impl TransferFunction {
    /// A table of at least two entries over a finite range with lo < hi,
    /// every component finite and in [0, 1].
    pub fn new(rgba: Vec<[f32; 4]>, range: [f32; 2]) -> Result<Self> {
        if rgba.len() < 2 {
            return Err(Error::invalid(format!(
                "a transfer function needs at least 2 entries, got {}",
                rgba.len()
            )));
        }
        if !(range[0].is_finite() && range[1].is_finite() && range[0] < range[1]) {
            return Err(Error::invalid(format!(
                "transfer function range [{}, {}] must be finite and increasing",
                range[0], range[1]
            )));
        }
        if let Some(i) = rgba
            .iter()
            .position(|c| c.iter().any(|x| !(0.0..=1.0).contains(x)))
        {
            return Err(Error::invalid(format!(
                "transfer function entry {i} has a component outside [0, 1]"
            )));
        }
        Ok(TransferFunction { rgba, range })
    }

    /// A grey ramp: colour and opacity rise linearly from 0 at `lo` to
    /// `opacity` (colour 1) at `hi`, in `n` entries.
    pub fn ramp(lo: f32, hi: f32, opacity: f32, n: usize) -> Result<Self> {
        let rgba = (0..n)
            .map(|k| {
                let x = k as f32 / (n.max(2) - 1) as f32;
                [x, x, x, x * opacity]
            })
            .collect();
        Self::new(rgba, [lo, hi])
    }

    /// The straight RGBA at scalar `s`.
    pub fn lookup(&self, s: f32) -> [f32; 4] {
        let n = self.rgba.len();
        let x = ((s - self.range[0]) / (self.range[1] - self.range[0])).clamp(0.0, 1.0);
        let p = x * (n - 1) as f32;
        let i = (p as usize).min(n - 2);
        let f = p - i as f32;
        let (a, b) = (self.rgba[i], self.rgba[i + 1]);
        [0, 1, 2, 3].map(|k| a[k] + f * (b[k] - a[k]))
    }
}

/// The pre-integrated transfer function for segments of `step` voxels: an
/// `n` × `n` table, entry `[back · n + front]` the premultiplied RGBA of a
/// segment whose scalar runs linearly from front value `s_f` to back value
/// `s_b` (table positions k ↦ `lo + k (hi − lo) / (n − 1)`). It integrates
/// the point-sampled rule over `sub` sub-steps, so that it converges to
/// the exact integral as `sub` grows and equals point sampling at `sub = 1`
/// (with the sample at the segment's middle).
pub fn preintegrated(tf: &TransferFunction, step: f32, n: usize, sub: usize) -> Vec<[f32; 4]> {
    let (lo, hi) = (tf.range[0], tf.range[1]);
    let at = |k: usize| lo + (hi - lo) * k as f32 / (n - 1) as f32;
    let h = step / sub as f32;
    let mut table = vec![[0.0f32; 4]; n * n];
    for b in 0..n {
        for f in 0..n {
            let (sf, sb) = (at(f), at(b));
            let mut acc = [0.0f32; 4];
            for m in 0..sub {
                let s = sf + (sb - sf) * (m as f32 + 0.5) / sub as f32;
                let c = tf.lookup(s);
                let alpha = 1.0 - (1.0 - c[3]).powf(h);
                let w = (1.0 - acc[3]) * alpha;
                for k in 0..3 {
                    acc[k] += w * c[k];
                }
                acc[3] += w;
            }
            table[b * n + f] = acc;
        }
    }
    table
}

/// The volume's reconstruction filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Filter {
    /// Trilinear.
    #[default]
    Linear,
    /// Interpolating cubic B-spline: the uniform cubic B-spline on
    /// prefiltered coefficients (`recon::prefilter`), evaluated on the GPU
    /// with 8 trilinear fetches (Sigg and Hadwiger).
    CubicBSpline,
    /// Catmull–Rom (Keys, a = −½): 64 taps, valid for its negative weights.
    CatmullRom,
}

/// What a ray computes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Mode {
    /// Direct volume rendering: front-to-back compositing.
    #[default]
    Dvr,
    /// Maximum-intensity projection: the transfer function at the largest
    /// sample.
    Mip,
    /// The first crossing of `value`, refined by bisection and shaded.
    Iso { value: f32 },
}

/// Where shading gradients come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Gradients {
    /// Derivatives of the reconstruction filter, evaluated at each sample.
    #[default]
    OnTheFly,
    /// Central differences computed once on the grid (`filter::gradient`)
    /// and reconstructed with the volume's filter.
    Precomputed,
}

/// Blinn–Phong shading with a headlight (the light is at the eye, so the
/// half vector equals the view vector): the shaded colour is colour ·
/// (ambient + diffuse |n·l|) plus specular · |n·h|^shininess, n the
/// normalised gradient. Where the gradient vanishes the sample keeps its
/// unshaded colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phong {
    pub ambient: f32,
    pub diffuse: f32,
    pub specular: f32,
    pub shininess: f32,
}

impl Default for Phong {
    fn default() -> Self {
        Phong {
            ambient: 0.3,
            diffuse: 0.7,
            specular: 0.3,
            shininess: 32.0,
        }
    }
}

/// Everything a volume render needs besides the volume.
#[derive(Debug, Clone, PartialEq)]
pub struct VolumeRender {
    pub width: usize,
    pub height: usize,
    pub camera: Camera,
    pub mode: Mode,
    pub filter: Filter,
    pub tf: TransferFunction,
    /// Sampling distance in voxels (of `min(spacing)`), > 0.
    pub step: f32,
    /// Rays stop once their opacity reaches this (in (0, 1]; 1: never).
    pub early_termination: f32,
    pub shading: Option<Phong>,
    pub gradients: Gradients,
    /// Use the pre-integrated transfer function (DVR only).
    pub preintegrated: bool,
    /// Composited behind the volume; straight RGBA.
    pub background: [f32; 4],
    /// The colour of the isosurface in [`Mode::Iso`].
    pub iso_color: [f32; 3],
}

impl VolumeRender {
    /// Defaults: 512 × 512, DVR, linear, a ramp over the grid's range
    /// (opacity 0.5 per voxel), step 0.5 voxel, early termination at 0.99,
    /// shading off, a black opaque background, a white isosurface.
    pub fn new(camera: Camera, grid: &Grid) -> Result<Self> {
        let [lo, hi] = grid.range();
        let hi = if hi > lo { hi } else { lo + 1.0 };
        Ok(VolumeRender {
            width: 512,
            height: 512,
            camera,
            mode: Mode::Dvr,
            filter: Filter::Linear,
            tf: TransferFunction::ramp(lo, hi, 0.5, 256)?,
            step: 0.5,
            early_termination: 0.99,
            shading: None,
            gradients: Gradients::OnTheFly,
            preintegrated: false,
            background: [0.0, 0.0, 0.0, 1.0],
            iso_color: [1.0, 1.0, 1.0],
        })
    }

    /// Checks the parameters; returns the camera frame.
    pub fn validate(&self) -> Result<Frame> {
        let frame = self.camera.frame(self.width, self.height)?;
        if !(self.step.is_finite() && self.step > 0.0) {
            return Err(Error::invalid(format!("step {} must be > 0", self.step)));
        }
        if !(self.early_termination > 0.0 && self.early_termination <= 1.0) {
            return Err(Error::invalid(format!(
                "early termination {} must be in (0, 1]",
                self.early_termination
            )));
        }
        if let Mode::Iso { value } = self.mode {
            if !value.is_finite() {
                return Err(Error::invalid("isovalue must be finite"));
            }
        }
        let unit = |c: &[f32]| c.iter().all(|x| (0.0..=1.0).contains(x));
        if !unit(&self.background) || !unit(&self.iso_color) {
            return Err(Error::invalid("colours must be in [0, 1]"));
        }
        if let Some(p) = self.shading {
            let ok = [p.ambient, p.diffuse, p.specular, p.shininess]
                .iter()
                .all(|x| x.is_finite() && *x >= 0.0);
            if !ok {
                return Err(Error::invalid(
                    "shading coefficients must be finite and >= 0",
                ));
            }
        }
        Ok(frame)
    }

    /// Checks that the step keeps every ray through `grid`'s box within
    /// [`MAX_SAMPLES_PER_RAY`] samples. A ray crosses at most the box's
    /// diagonal |(dims − 1)·spacing|, which takes diagonal / Δ samples with
    /// Δ = step·min(spacing); a smaller step is an `InvalidArgument` error that names the smallest step accepted for
    /// this volume (rather than a render that runs for hours, or forever on
    /// a GPU whose f32 ray parameter stops advancing).
    ///
    /// The count includes the samples a ray parameter t = t_enter + (k + ½)Δ
    /// in f64 can repeat before it advances: ulp(reach) / Δ, with reach the
    /// farthest the box is from the camera (negligible unless the camera is
    /// some 1e11 box diagonals away).
    pub fn check_samples_per_ray(&self, frame: &Frame, grid: &Grid) -> Result<()> {
        let spacing = grid.spacing();
        let min_spacing = spacing.iter().cloned().fold(f64::INFINITY, f64::min);
        let diagonal = (0..3)
            .map(|a| ((grid.dims()[a] - 1) as f64 * spacing[a] / min_spacing).powi(2))
            .sum::<f64>()
            .sqrt();
        let delta = f64::from(self.step) * min_spacing;
        let samples = diagonal / f64::from(self.step) + frame.reach(grid) * f64::EPSILON / delta;
        if samples > MAX_SAMPLES_PER_RAY {
            return Err(Error::invalid(format!(
                "step {} voxels takes up to {samples:.3e} samples per ray through this {:?} volume \
                 (diagonal {diagonal:.4} voxels); at most {MAX_SAMPLES_PER_RAY} are allowed: \
                 use a step of at least {:.3e}",
                self.step,
                grid.dims(),
                diagonal / MAX_SAMPLES_PER_RAY
            )));
        }
        Ok(())
    }
}

/// The most samples one ray may take through a volume: 2¹⁷, the box
/// diagonal of a 1024³ volume at 1/74 voxel or of a 4096³ one at 1/18
/// voxel, far finer than the image changes with (docs/render.md: the
/// renders converge by step 1/32). It bounds a render's work to
/// 2¹⁷ samples per pixel.
pub const MAX_SAMPLES_PER_RAY: f64 = 131072.0;

/// An RGBA image, f32 per channel, rows top to bottom: `rgba[(j · width +
/// i) · 4 + c]`. Colours are composited over the background (so
/// premultiplied by nothing further: what a display shows).
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub rgba: Vec<f32>,
}

impl Image {
    /// The image quantised to 8 bits per channel (round to nearest).
    pub fn to_rgba8(&self) -> Vec<u8> {
        self.rgba
            .iter()
            .map(|&x| (x.clamp(0.0, 1.0) * 255.0 + 0.5) as u8)
            .collect()
    }

    /// Peak signal-to-noise ratio against `other` (dB, peak 1), over all
    /// four channels; infinite for equal images.
    pub fn psnr(&self, other: &Image) -> f64 {
        assert_eq!(self.rgba.len(), other.rgba.len(), "images of one size");
        let mse = self
            .rgba
            .iter()
            .zip(&other.rgba)
            .map(|(&a, &b)| (f64::from(a) - f64::from(b)).powi(2))
            .sum::<f64>()
            / self.rgba.len() as f64;
        -10.0 * mse.log10()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(projection: Projection) -> Camera {
        Camera {
            eye: [0.0, 0.0, 5.0],
            target: [0.0, 0.0, 0.0],
            up: [0.0, 1.0, 0.0],
            projection,
        }
    }

    /// The centre ray looks at the target; corner rays of an orthographic
    /// camera are offset by half the image extent; bad cameras are errors.
    #[test]
    fn camera_rays() {
        let f = camera(Projection::Orthographic { height: 2.0 })
            .frame(4, 2)
            .unwrap();
        let (o, d) = f.ray(4, 2, 0, 0);
        assert_eq!(d, [0.0, 0.0, -1.0]);
        assert!(
            (o[0] + 1.5).abs() < 1e-12 && (o[1] - 0.5).abs() < 1e-12,
            "{o:?}"
        );
        let f = camera(Projection::Perspective {
            fov_y_degrees: 90.0,
        })
        .frame(3, 3)
        .unwrap();
        let (o, d) = f.ray(3, 3, 1, 1);
        assert_eq!(o, [0.0, 0.0, 5.0]);
        assert!((d[2] + 1.0).abs() < 1e-12);
        let mut bad = camera(Projection::Perspective {
            fov_y_degrees: 90.0,
        });
        bad.target = bad.eye;
        assert!(bad.frame(8, 8).is_err());
        let mut bad = camera(Projection::Perspective {
            fov_y_degrees: 180.0,
        });
        assert!(bad.frame(8, 8).is_err());
        bad.projection = Projection::Orthographic { height: f64::NAN };
        assert!(bad.frame(8, 8).is_err());
        bad.up = [0.0, 0.0, 1.0];
        bad.projection = Projection::Orthographic { height: 1.0 };
        assert!(bad.frame(8, 8).is_err());
        assert!(camera(Projection::Orthographic { height: 1.0 })
            .frame(0, 8)
            .is_err());
    }

    #[test]
    fn ray_box_interval() {
        let (t0, t1) = ray_box([0.5, 0.5, 5.0], [0.0, 0.0, -1.0], [0.0; 3], [1.0; 3]).unwrap();
        assert_eq!((t0, t1), (4.0, 5.0));
        assert!(ray_box([2.0, 0.5, 5.0], [0.0, 0.0, -1.0], [0.0; 3], [1.0; 3]).is_none());
        // From inside, the interval starts at the origin.
        assert_eq!(
            ray_box([0.5; 3], [1.0, 0.0, 0.0], [0.0; 3], [1.0; 3]),
            Some((0.0, 0.5))
        );
    }

    #[test]
    fn transfer_function_lookup() {
        let tf = TransferFunction::ramp(0.0, 1.0, 0.5, 3).unwrap();
        assert_eq!(tf.lookup(-1.0), [0.0; 4]);
        assert_eq!(tf.lookup(0.25), [0.25, 0.25, 0.25, 0.125]);
        assert_eq!(tf.lookup(2.0), [1.0, 1.0, 1.0, 0.5]);
        assert!(TransferFunction::new(vec![[0.0; 4]], [0.0, 1.0]).is_err());
        assert!(TransferFunction::new(vec![[0.0; 4]; 2], [1.0, 1.0]).is_err());
        assert!(TransferFunction::new(vec![[2.0, 0.0, 0.0, 0.0]; 2], [0.0, 1.0]).is_err());
    }

    /// A constant segment integrates exactly (1 − (1 − α)^step, colour
    /// premultiplied) whatever the sub-steps; a varying one converges.
    #[test]
    fn preintegration() {
        let tf = TransferFunction::ramp(0.0, 1.0, 0.5, 256).unwrap();
        let n = 16;
        let t = preintegrated(&tf, 0.5, n, 64);
        let k = 12;
        let s = k as f32 / (n - 1) as f32;
        let c = tf.lookup(s);
        let alpha = 1.0 - (1.0 - c[3]).powf(0.5);
        let e = t[k * n + k];
        assert!((e[3] - alpha).abs() < 1e-5, "{e:?} vs {alpha}");
        assert!((e[0] - alpha * c[0]).abs() < 1e-5);
        let coarse = preintegrated(&tf, 2.0, n, 4)[n * (n - 1)];
        let fine = preintegrated(&tf, 2.0, n, 256)[n * (n - 1)];
        let finer = preintegrated(&tf, 2.0, n, 1024)[n * (n - 1)];
        assert!((fine[3] - finer[3]).abs() < 0.1 * (coarse[3] - finer[3]).abs());
    }
}
