//! The CPU reference renderer: the volume rendering integral of
//! [`super`]'s conventions evaluated in f64 geometry and f32 colour, one
//! ray per pixel, rows in parallel on Tessera's pool. The wgpu renderer is
//! tested against its images (docs/render.md, "CPU reference renderer").
//!
//! - [`render_volume`] and [`render_volume_with_depth`]: DVR (point-sampled
//!   or pre-integrated), MIP and isosurfaces, optionally stopped by opaque
//!   geometry's depth and composited over its image.
//! - [`render_mesh`]: z-buffered triangles in the same camera, returning the
//!   ray distance per pixel as the depth the volume renderer takes.
//! - [`render_slice`]: a plane through the volume coloured by the transfer
//!   function.
//!
//! Reconstruction reuses [`crate::recon::Sampler`]: trilinear, the
//! interpolating cubic B-spline (coefficients from
//! [`crate::recon::prefilter::bspline_coefficients`], whose border is the
//! whole-sample mirror c[−1] = c[1], c[n] = c[n−2]; sample positions
//! themselves clamp to the box) and Catmull–Rom (Keys a = −½, edge samples
//! repeated).

mod mesh;
mod volume;

#[cfg(test)]
mod tests;

use crate::vec3::{dot, sub};
use rayon::prelude::*;

use super::{ray_box, Frame, Gradients, Image, Mode, Phong, TransferFunction, VolumeRender};
use crate::grid::Grid;
use crate::progress::{Callback, Progress};
use crate::{parallel, Error, Result};
use volume::Volume;

pub(crate) use mesh::render_mesh_rows;
pub use mesh::{render_mesh, render_mesh_with_progress, MeshRender};

/// Entries per axis of the pre-integration table (front × back scalar).
pub const PREINTEGRATION_SIZE: usize = 256;

/// Sub-steps per segment with which the pre-integration table is
/// integrated ([`super::preintegrated`]).
pub const PREINTEGRATION_SUBSTEPS: usize = 32;

/// Renders `grid` with `params` (every [`Mode`], [`super::Filter`] and
/// shading option). Errors: invalid parameters ([`VolumeRender::validate`]),
/// an invalid transfer function, or a grid too small for the filter (cubic
/// filters need 4 samples on every axis that has more than one).
pub fn render_volume(grid: &Grid, params: &VolumeRender) -> Result<Image> {
    render_volume_with_progress(grid, params, None)
}

/// [`render_volume`], reporting the fraction of image rows done to
/// `progress` (see [`crate::progress`]); when it asks to cancel, the work
/// stops and the call fails with `Cancelled`.
pub fn render_volume_with_progress(
    grid: &Grid,
    params: &VolumeRender,
    progress: Option<Callback<'_>>,
) -> Result<Image> {
    let progress = Progress::new(params.height as u64, progress);
    volume_rows(grid, params, None, None, &progress)
}

/// [`render_volume`] in front of opaque geometry: pixel p's ray stops at
/// distance `depth[p]` (world units along the ray, as [`render_mesh`]
/// returns; `f32::INFINITY` where there is none) and the volume is
/// composited over `under` (an image of the same size, e.g.
/// [`render_mesh`]'s, whose pixels already hold the background) instead of
/// the background: rgb = C + (1 − A)·under.rgb, a = A + (1 − A)·under.a.
/// Errors as [`render_volume`], and for a depth buffer or image of another
/// size or a NaN or negative depth.
pub fn render_volume_with_depth(
    grid: &Grid,
    params: &VolumeRender,
    depth: Option<&[f32]>,
    under: Option<&Image>,
) -> Result<Image> {
    volume_rows(grid, params, depth, under, &Progress::silent())
}

/// [`render_volume_with_depth`], one unit of `progress` per image row.
pub(crate) fn volume_rows(
    grid: &Grid,
    params: &VolumeRender,
    depth: Option<&[f32]>,
    under: Option<&Image>,
    progress: &Progress<'_>,
) -> Result<Image> {
    let frame = check(params)?;
    let pixels = params.width * params.height;
    if let Some(d) = depth {
        if d.len() != pixels {
            return Err(Error::invalid(format!(
                "depth buffer has {} entries, the image {pixels} pixels",
                d.len()
            )));
        }
        if d.iter().any(|x| x.is_nan() || *x < 0.0) {
            return Err(Error::invalid(
                "depths must be >= 0 (infinity: no geometry)",
            ));
        }
    }
    if let Some(u) = under {
        if (u.width, u.height) != (params.width, params.height) || u.rgba.len() != 4 * pixels {
            return Err(Error::invalid(format!(
                "image under the volume is {} x {}, the render {} x {}",
                u.width, u.height, params.width, params.height
            )));
        }
    }
    params.check_samples_per_ray(&frame, grid)?;
    let shaded = params.shading.is_some() || matches!(params.mode, Mode::Iso { .. });
    let precomputed = shaded && params.gradients == Gradients::Precomputed;
    let volume = Volume::new(grid, params.filter, precomputed)?;
    let table = (params.preintegrated && params.mode == Mode::Dvr).then(|| {
        super::preintegrated(
            &params.tf,
            params.step,
            PREINTEGRATION_SIZE,
            PREINTEGRATION_SUBSTEPS,
        )
    });
    let caster = Caster {
        volume: &volume,
        params,
        box_lo: grid.origin(),
        box_hi: grid.bounds()[1],
        delta: params.step as f64 * grid.spacing().iter().cloned().fold(f64::INFINITY, f64::min),
        table: table.as_deref(),
    };
    let background = premultiplied(params.background);
    render_rows(params.width, params.height, progress, |i, j, p| {
        let (o, d) = frame.ray(params.width, params.height, i, j);
        let t_max = depth.map_or(f64::INFINITY, |d| d[p] as f64);
        let [c0, c1, c2, a] = caster.trace(o, d, t_max);
        let bg = under.map_or(background, |u| [0, 1, 2, 3].map(|k| u.rgba[4 * p + k]));
        let keep = 1.0 - a;
        [
            c0 + keep * bg[0],
            c1 + keep * bg[1],
            c2 + keep * bg[2],
            a + keep * bg[3],
        ]
    })
}

/// The plane through `plane_point` with normal `plane_normal` (world
/// units, any length > 0), seen through `params`' camera: where a pixel's
/// ray meets the plane inside the volume's box, the volume is reconstructed
/// with `params.filter` and coloured by `params.tf` without opacity
/// correction, c composited over the background: rgb = c.rgb·c.a + (1 −
/// c.a)·bg.rgb·bg.a, a = c.a + (1 − c.a)·bg.a. Elsewhere the background.
/// Mode, step, shading and pre-integration are ignored.
pub fn render_slice(
    grid: &Grid,
    params: &VolumeRender,
    plane_point: [f64; 3],
    plane_normal: [f64; 3],
) -> Result<Image> {
    render_slice_with_progress(grid, params, plane_point, plane_normal, None)
}

/// [`render_slice`], reporting the fraction of image rows done to
/// `progress` (see [`crate::progress`]); when it asks to cancel, the work
/// stops and the call fails with `Cancelled`.
pub fn render_slice_with_progress(
    grid: &Grid,
    params: &VolumeRender,
    plane_point: [f64; 3],
    plane_normal: [f64; 3],
    progress: Option<Callback<'_>>,
) -> Result<Image> {
    let frame = check(params)?;
    let len = dot(plane_normal, plane_normal).sqrt();
    if !(len > 0.0 && len.is_finite()) || plane_point.iter().any(|x| !x.is_finite()) {
        return Err(Error::invalid(
            "slice plane needs a finite point and a finite, non-zero normal",
        ));
    }
    let volume = Volume::new(grid, params.filter, false)?;
    let [lo, hi] = grid.bounds();
    // Points within this distance of a face count as inside (rounding).
    let tol: [f64; 3] = std::array::from_fn(|a| 1e-9 * (hi[a] - lo[a]).max(grid.spacing()[a]));
    let bg = premultiplied(params.background);
    let progress = Progress::new(params.height as u64, progress);
    render_rows(params.width, params.height, &progress, |i, j, _| {
        let (o, d) = frame.ray(params.width, params.height, i, j);
        let denom = dot(d, plane_normal);
        let t = dot(sub(plane_point, o), plane_normal) / denom;
        if denom == 0.0 || !(t >= 0.0 && t.is_finite()) {
            return bg;
        }
        let p: [f64; 3] = std::array::from_fn(|a| o[a] + t * d[a]);
        if (0..3).any(|a| p[a] < lo[a] - tol[a] || p[a] > hi[a] + tol[a]) {
            return bg;
        }
        let c = params.tf.lookup(volume.value(p));
        let keep = 1.0 - c[3];
        [
            c[0] * c[3] + keep * bg[0],
            c[1] * c[3] + keep * bg[1],
            c[2] * c[3] + keep * bg[2],
            c[3] + keep * bg[3],
        ]
    })
}

/// Validates the parameters and the transfer function (whose fields are
/// public, so it may not have come from [`TransferFunction::new`]).
fn check(params: &VolumeRender) -> Result<Frame> {
    let frame = params.validate()?;
    TransferFunction::new(params.tf.rgba.clone(), params.tf.range)?;
    Ok(frame)
}

/// An image whose pixel (i, j), index p = j·width + i, is `pixel(i, j, p)`,
/// rows in parallel, one unit of `progress` each.
fn render_rows(
    width: usize,
    height: usize,
    progress: &Progress<'_>,
    pixel: impl Fn(usize, usize, usize) -> [f32; 4] + Sync,
) -> Result<Image> {
    let len = width
        .checked_mul(height)
        .and_then(|n| n.checked_mul(4))
        .ok_or_else(|| Error::invalid(format!("image of {width} x {height} pixels overflows")))?;
    let mut rgba = Vec::new();
    rgba.try_reserve_exact(len)
        .map_err(|_| Error::out_of_memory(format!("cannot allocate a {width} x {height} image")))?;
    rgba.resize(len, 0.0f32);
    parallel::install(|| {
        rgba.par_chunks_mut(4 * width)
            .enumerate()
            .try_for_each(|(j, row)| {
                progress.check()?;
                for (i, px) in row.chunks_exact_mut(4).enumerate() {
                    px.copy_from_slice(&pixel(i, j, j * width + i));
                }
                progress.advance(1)
            })
    })??;
    Ok(Image {
        width,
        height,
        rgba,
    })
}

/// A straight RGBA colour as the premultiplied pixel it contributes.
fn premultiplied(c: [f32; 4]) -> [f32; 4] {
    [c[0] * c[3], c[1] * c[3], c[2] * c[3], c[3]]
}

/// Headlight Blinn–Phong ([`Phong`]) of straight colour `rgb` with gradient
/// `g` for a ray of direction `dir`: l = h = −dir, n = g/|g|, colour ·
/// (ambient + diffuse |n·l|) + specular |n·h|^shininess, clamped to [0, 1].
/// A zero gradient leaves the colour unshaded.
pub(crate) fn shade(rgb: [f32; 3], g: [f64; 3], dir: [f64; 3], phong: &Phong) -> [f32; 3] {
    let norm = dot(g, g).sqrt();
    if !(norm > 0.0 && norm.is_finite()) {
        return rgb;
    }
    let ndl = (dot(g, dir) / norm).abs() as f32;
    let diffuse = phong.ambient + phong.diffuse * ndl;
    let specular = phong.specular * ndl.powf(phong.shininess);
    rgb.map(|c| (c * diffuse + specular).clamp(0.0, 1.0))
}

/// One ray's evaluation of the volume.
struct Caster<'a> {
    volume: &'a Volume,
    params: &'a VolumeRender,
    box_lo: [f64; 3],
    box_hi: [f64; 3],
    /// Sample spacing Δ in world units.
    delta: f64,
    /// The pre-integration table, for pre-integrated DVR.
    table: Option<&'a [[f32; 4]]>,
}

impl Caster<'_> {
    /// The premultiplied (C, A) of the ray `o + t·d` for t < `t_max`,
    /// before compositing over what lies behind.
    fn trace(&self, o: [f64; 3], d: [f64; 3], t_max: f64) -> [f32; 4] {
        let Some((t0, t1)) = ray_box(o, d, self.box_lo, self.box_hi) else {
            return [0.0; 4];
        };
        let ray = Ray {
            o,
            d,
            t0,
            t1: t1.min(t_max),
        };
        match (self.params.mode, self.table) {
            (Mode::Dvr, None) => self.dvr(&ray),
            (Mode::Dvr, Some(table)) => self.dvr_preintegrated(&ray, table),
            (Mode::Mip, _) => self.mip(&ray),
            (Mode::Iso { value }, _) => match self.iso_hit(&ray, value) {
                Some(t) => {
                    let p = ray.at(t);
                    let phong = self.params.shading.unwrap_or_default();
                    let [r, g, b] =
                        shade(self.params.iso_color, self.volume.gradient(p), d, &phong);
                    [r, g, b, 1.0]
                }
                None => [0.0; 4],
            },
        }
    }

    /// Shades a straight colour at `p` when shading is on.
    fn shaded(&self, rgb: [f32; 3], p: [f64; 3], d: [f64; 3]) -> [f32; 3] {
        match &self.params.shading {
            Some(phong) => shade(rgb, self.volume.gradient(p), d, phong),
            None => rgb,
        }
    }

    /// Point-sampled DVR: per sample c = tf(s), α = 1 − (1 − c.a)^step,
    /// C += (1 − A)·α·shaded(c.rgb), A += (1 − A)·α.
    fn dvr(&self, ray: &Ray) -> [f32; 4] {
        let (step, stop) = (self.params.step, self.params.early_termination);
        let mut acc = [0.0f32; 4];
        for k in 0.. {
            let t = ray.sample(k, self.delta);
            if t >= ray.t1 || acc[3] >= stop {
                break;
            }
            let p = ray.at(t);
            let c = self.params.tf.lookup(self.volume.value(p));
            if c[3] <= 0.0 {
                continue;
            }
            let alpha = 1.0 - (1.0 - c[3]).powf(step);
            let rgb = self.shaded([c[0], c[1], c[2]], p, ray.d);
            let w = (1.0 - acc[3]) * alpha;
            for (a, c) in acc.iter_mut().zip(rgb) {
                *a += w * c;
            }
            acc[3] += w;
        }
        acc
    }

    /// Pre-integrated DVR: segment k, centred on sample k, runs from
    /// t_enter + kΔ to t_enter + (k + 1)Δ; its premultiplied colour is the
    /// table's at (s(front), s(back)), shaded at the front end (straight
    /// colour = premultiplied / α, shaded, premultiplied again).
    fn dvr_preintegrated(&self, ray: &Ray, table: &[[f32; 4]]) -> [f32; 4] {
        let stop = self.params.early_termination;
        let mut acc = [0.0f32; 4];
        let mut front_p = ray.at(ray.t0);
        let mut front = self.volume.value(front_p);
        for k in 0.. {
            let t = ray.sample(k, self.delta);
            if t >= ray.t1 || acc[3] >= stop {
                break;
            }
            let back_p = ray.at(ray.t0 + (k + 1) as f64 * self.delta);
            let back = self.volume.value(back_p);
            let c = table_lookup(table, &self.params.tf, front, back);
            if c[3] > 0.0 {
                let straight = [c[0] / c[3], c[1] / c[3], c[2] / c[3]];
                let rgb = self.shaded(straight, front_p, ray.d);
                let w = 1.0 - acc[3];
                for (a, s) in acc.iter_mut().zip(rgb) {
                    *a += w * s * c[3];
                }
                acc[3] += w * c[3];
            }
            (front_p, front) = (back_p, back);
        }
        acc
    }

    /// MIP: the transfer function at the largest sample, premultiplied.
    fn mip(&self, ray: &Ray) -> [f32; 4] {
        let mut max = None::<f32>;
        for k in 0.. {
            let t = ray.sample(k, self.delta);
            if t >= ray.t1 {
                break;
            }
            let s = self.volume.value(ray.at(t));
            max = Some(max.map_or(s, |m| m.max(s)));
        }
        max.map_or([0.0; 4], |s| premultiplied(self.params.tf.lookup(s)))
    }

    /// The ray parameter of the first crossing of `iso`: the first pair of
    /// consecutive samples k, k + 1 where s − iso changes sign or is zero,
    /// refined by [`ISO_BISECTIONS`] bisections; the midpoint of the final
    /// interval.
    fn iso_hit(&self, ray: &Ray, iso: f32) -> Option<f64> {
        let f = |t: f64| self.volume.value(ray.at(t)) - iso;
        let mut lo = ray.sample(0, self.delta);
        if lo >= ray.t1 {
            return None;
        }
        let mut f_lo = f(lo);
        for k in 1.. {
            let hi = ray.sample(k, self.delta);
            if hi >= ray.t1 {
                return None;
            }
            let f_hi = f(hi);
            if crosses(f_lo, f_hi) {
                let mut hi = hi;
                for _ in 0..ISO_BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    let f_mid = f(mid);
                    if crosses(f_lo, f_mid) {
                        hi = mid;
                    } else {
                        (lo, f_lo) = (mid, f_mid);
                    }
                }
                return Some(0.5 * (lo + hi));
            }
            (lo, f_lo) = (hi, f_hi);
        }
        None
    }
}

/// Whether a function with values `a` and `b` at an interval's ends has a
/// zero in it (a sign change, or a zero at either end).
fn crosses(a: f32, b: f32) -> bool {
    (a <= 0.0 && b >= 0.0) || (a >= 0.0 && b <= 0.0)
}

/// Bisection steps refining an isosurface crossing (the interval shrinks to
/// Δ/1024).
pub const ISO_BISECTIONS: usize = 10;

/// A ray's samples inside the box: `o + t·d`, t in [t0, t1).
struct Ray {
    o: [f64; 3],
    d: [f64; 3],
    t0: f64,
    t1: f64,
}

impl Ray {
    /// The parameter of sample k: t0 + (k + ½)Δ.
    fn sample(&self, k: usize, delta: f64) -> f64 {
        self.t0 + (k as f64 + 0.5) * delta
    }

    fn at(&self, t: f64) -> [f64; 3] {
        std::array::from_fn(|a| self.o[a] + t * self.d[a])
    }
}

/// Bilinear lookup of the pre-integration table (entry `[back·n + front]`)
/// at the normalised positions of the front and back scalars (clamped to
/// the transfer function's range).
fn table_lookup(table: &[[f32; 4]], tf: &TransferFunction, front: f32, back: f32) -> [f32; 4] {
    let n = PREINTEGRATION_SIZE;
    let (lo, hi) = (tf.range[0], tf.range[1]);
    let pos = |s: f32| {
        let p = ((s - lo) / (hi - lo)).clamp(0.0, 1.0) * (n - 1) as f32;
        let i = (p as usize).min(n - 2);
        (i, p - i as f32)
    };
    let ((f, ff), (b, fb)) = (pos(front), pos(back));
    let e = |bb: usize, fr: usize| table[bb * n + fr];
    let (e00, e01, e10, e11) = (e(b, f), e(b, f + 1), e(b + 1, f), e(b + 1, f + 1));
    std::array::from_fn(|k| {
        let near = e00[k] + ff * (e01[k] - e00[k]);
        let far = e10[k] + ff * (e11[k] - e10[k]);
        near + fb * (far - near)
    })
}
