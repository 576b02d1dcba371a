//! The reference mesh renderer: triangles z-buffered at pixel centres in
//! the volume renderer's camera, depth = ray distance.

use rayon::prelude::*;

use super::{premultiplied, shade};
use crate::progress::{Callback, Progress};
use crate::render::{Camera, Frame, Image, Phong};
use crate::surface::SurfaceMesh;
use crate::vec3::{cross, dot, sub};
use crate::{parallel, Error, Result};

/// Everything a mesh render needs besides the mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshRender {
    pub width: usize,
    pub height: usize,
    pub camera: Camera,
    /// The surface's straight colour, in [0, 1].
    pub color: [f32; 3],
    /// Headlight shading of the surface (two-sided: |n·l|).
    pub phong: Phong,
    /// Straight RGBA behind the mesh.
    pub background: [f32; 4],
}

impl MeshRender {
    /// Defaults: 512 × 512, light grey, default Phong, a black opaque
    /// background.
    pub fn new(camera: Camera) -> Self {
        MeshRender {
            width: 512,
            height: 512,
            camera,
            color: [0.8, 0.8, 0.8],
            phong: Phong::default(),
            background: [0.0, 0.0, 0.0, 1.0],
        }
    }

    /// Checks the parameters; returns the camera frame.
    pub fn validate(&self) -> Result<Frame> {
        let frame = self.camera.frame(self.width, self.height)?;
        self.check_shading()?;
        Ok(frame)
    }

    /// Checks the colours and the Phong coefficients.
    pub(crate) fn check_shading(&self) -> Result<()> {
        let unit = |c: &[f32]| c.iter().all(|x| (0.0..=1.0).contains(x));
        if !unit(&self.color) || !unit(&self.background) {
            return Err(Error::invalid("colours must be in [0, 1]"));
        }
        let p = self.phong;
        if ![p.ambient, p.diffuse, p.specular, p.shininess]
            .iter()
            .all(|x| x.is_finite() && *x >= 0.0)
        {
            return Err(Error::invalid(
                "shading coefficients must be finite and >= 0",
            ));
        }
        Ok(())
    }
}

/// Rows per band of the rasteriser's work split.
const BAND: usize = 8;

/// Renders the mesh's triangles (polygons fan-triangulated): a pixel shows
/// the nearest triangle its centre's ray meets (t > 0; on a tie the lower
/// triangle index), coloured `color` shaded by headlight Phong with the
/// barycentric interpolation of the vertex normals (the face normal where
/// the mesh has none); alpha 1. Uncovered pixels show the background,
/// premultiplied. Returns the image and per pixel the ray distance to the
/// surface (world units; `f32::INFINITY` where uncovered), ready for
/// [`super::render_volume_with_depth`]. Deterministic.
pub fn render_mesh(mesh: &SurfaceMesh, params: &MeshRender) -> Result<(Image, Vec<f32>)> {
    render_mesh_with_progress(mesh, params, None)
}

/// [`render_mesh`], reporting the fraction of image rows done to
/// `progress` (see [`crate::progress`]); when it asks to cancel, the work
/// stops and the call fails with `Cancelled`.
pub fn render_mesh_with_progress(
    mesh: &SurfaceMesh,
    params: &MeshRender,
    progress: Option<Callback<'_>>,
) -> Result<(Image, Vec<f32>)> {
    render_mesh_rows(mesh, params, &Progress::new(params.height as u64, progress))
}

/// [`render_mesh`], one unit of `progress` per image row.
pub(crate) fn render_mesh_rows(
    mesh: &SurfaceMesh,
    params: &MeshRender,
    progress: &Progress<'_>,
) -> Result<(Image, Vec<f32>)> {
    let frame = params.validate()?;
    let (w, h) = (params.width, params.height);
    let pixels = w
        .checked_mul(h)
        .filter(|n| n.checked_mul(16).is_some())
        .ok_or_else(|| Error::invalid(format!("image of {w} x {h} pixels overflows")))?;
    let triangles = mesh.triangles();
    let pos = mesh.positions();
    // Each triangle's pixel bounding box, and the triangles of each band.
    let boxes: Vec<Option<[usize; 4]>> = triangles
        .iter()
        .map(|t| pixel_box(&frame, w, h, t.map(|v| pos[v as usize])))
        .collect();
    let mut bands = vec![Vec::new(); h.div_ceil(BAND)];
    for (k, b) in boxes.iter().enumerate() {
        if let Some([_, _, j0, j1]) = *b {
            for band in &mut bands[j0 / BAND..=j1 / BAND] {
                band.push(k as u32);
            }
        }
    }
    let mut rgba = vec![0.0f32; 4 * pixels];
    let mut depth = vec![f32::INFINITY; pixels];
    let bg = premultiplied(params.background);
    parallel::install(|| {
        rgba.par_chunks_mut(4 * w * BAND)
            .zip(depth.par_chunks_mut(w * BAND))
            .zip(bands.par_iter())
            .enumerate()
            .try_for_each(|(b, ((rgba, depth), band))| {
                progress.check()?;
                let j_start = b * BAND;
                let mut best: Vec<Option<(f64, u32, [f64; 2])>> = vec![None; depth.len()];
                for &k in band {
                    let [i0, i1, j0, j1] = boxes[k as usize].expect("banded triangles have boxes");
                    let tri = triangles[k as usize].map(|v| pos[v as usize]);
                    for j in j0.max(j_start)..=j1.min(j_start + depth.len() / w - 1) {
                        for i in i0..=i1 {
                            let (o, d) = frame.ray(w, h, i, j);
                            let Some((t, uv)) = intersect(o, d, tri) else {
                                continue;
                            };
                            let slot = &mut best[(j - j_start) * w + i];
                            if slot.is_none_or(|(bt, _, _)| t < bt) {
                                *slot = Some((t, k, uv));
                            }
                        }
                    }
                }
                for (p, hit) in best.iter().enumerate() {
                    let px = &mut rgba[4 * p..4 * p + 4];
                    let Some((t, k, [u, v])) = *hit else {
                        px.copy_from_slice(&bg);
                        continue;
                    };
                    let (i, j) = (p % w, j_start + p / w);
                    let (_, d) = frame.ray(w, h, i, j);
                    let tri = triangles[k as usize];
                    let n = match mesh.normals() {
                        Some(nrm) => {
                            let [n0, n1, n2] = tri.map(|x| nrm[x as usize]);
                            std::array::from_fn(|a| (1.0 - u - v) * n0[a] + u * n1[a] + v * n2[a])
                        }
                        None => {
                            let [a, b, c] = tri.map(|x| pos[x as usize]);
                            cross(sub(b, a), sub(c, a))
                        }
                    };
                    let [r, g, bl] = shade(params.color, n, d, &params.phong);
                    px.copy_from_slice(&[r, g, bl, 1.0]);
                    depth[p] = t as f32;
                }
                progress.advance((depth.len() / w) as u64)
            })
    })??;
    Ok((
        Image {
            width: w,
            height: h,
            rgba,
        },
        depth,
    ))
}

/// The ray parameter t > 0 and barycentrics (u, v) of vertices 1 and 2
/// where `o + t·d` meets the triangle (edges included), Möller–Trumbore.
fn intersect(o: [f64; 3], d: [f64; 3], [a, b, c]: [[f64; 3]; 3]) -> Option<(f64, [f64; 2])> {
    let (e1, e2) = (sub(b, a), sub(c, a));
    let p = cross(d, e2);
    let det = dot(e1, p);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let s = sub(o, a);
    let u = dot(s, p) / det;
    let q = cross(s, e1);
    let v = dot(d, q) / det;
    let t = dot(e2, q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some((t, [u, v]))
}

/// The pixels [i0, i1] × [j0, j1] whose centres the triangle can cover,
/// with a one-pixel margin; the whole image where a vertex is not in front
/// of a perspective eye; `None` off screen.
fn pixel_box(frame: &Frame, w: usize, h: usize, tri: [[f64; 3]; 3]) -> Option<[usize; 4]> {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for v in tri {
        let r = sub(v, frame.eye);
        let (mut x, mut y) = (dot(r, frame.right), dot(r, frame.up));
        if frame.perspective {
            let z = dot(r, frame.forward);
            if z <= 0.0 {
                return Some([0, w - 1, 0, h - 1]);
            }
            (x, y) = (x / z, y / z);
        }
        // Continuous pixel coordinates: pixel (i, j)'s centre is at (i, j).
        let px = [
            (x / frame.half_width + 1.0) * 0.5 * w as f64 - 0.5,
            (1.0 - y / frame.half_height) * 0.5 * h as f64 - 0.5,
        ];
        for a in 0..2 {
            lo[a] = lo[a].min(px[a]);
            hi[a] = hi[a].max(px[a]);
        }
    }
    let range = |a: usize, n: usize| -> Option<(usize, usize)> {
        let (l, r) = ((lo[a] - 1.0).floor(), (hi[a] + 1.0).ceil());
        (r >= 0.0 && l <= (n - 1) as f64).then(|| (l.max(0.0) as usize, (r as usize).min(n - 1)))
    };
    let ((i0, i1), (j0, j1)) = (range(0, w)?, range(1, h)?);
    Some([i0, i1, j0, j1])
}
