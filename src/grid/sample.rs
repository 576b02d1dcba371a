//! Nearest and trilinear sampling of a [`Grid`], with the analytic gradient of
//! the trilinear interpolant, for single points and for batches.

use rayon::prelude::*;

use super::batch::BatchChunk;
use super::locate::{locate_axis, AxisLocation};
use super::Grid;
use crate::{parallel, Error, Result};

/// How values between samples are reconstructed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Reconstruction {
    /// The nearest sample; ties (α = ½, within 1e-9 voxel) go to the higher
    /// index, as in VTK. The gradient is zero.
    Nearest,
    /// Trilinear interpolation of the cell's 8 corners; the gradient is the
    /// analytic gradient of that interpolant (piecewise constant across cells,
    /// taken in the located cell; on a face between cells the higher cell is used,
    /// except at the far face of the domain).
    #[default]
    Linear,
}

/// What sampling returns at a point outside the domain.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Outside {
    /// The point is clamped to the nearest point of the domain (the border
    /// samples repeat outward). The gradient's components along the axes on which
    /// the point was clamped are zero, since the extended function is constant
    /// along them.
    #[default]
    Clamp,
    /// The given value, with a zero gradient.
    Constant(f32),
    /// NaN value and NaN gradient, and the point is reported as outside.
    Report,
}

/// Options for sampling a grid.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SampleOptions {
    pub reconstruction: Reconstruction,
    pub outside: Outside,
}

/// The result of sampling at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Reconstructed value.
    pub value: f32,
    /// Gradient in world units (value per unit length).
    pub gradient: [f32; 3],
    /// Whether the point lies in the closed domain.
    pub inside: bool,
}

/// Points per parallel task: large enough to amortise scheduling, small enough
/// to balance 2 to 64 threads on a few thousand points.
const CHUNK: usize = 2048;

/// Nearest reconstruction treats fractional positions within this distance
/// (in voxels) of ½ as ties and rounds them up, so that points computed as
/// `origin + (i + ½)·spacing` round up whatever the floating-point error.
pub const NEAREST_TIE: f64 = 1e-9;

/// Points located (and their cells prefetched) one block ahead of evaluation;
/// measured best among 4..64 on 256³ volumes (larger blocks overfill the
/// cache's miss queues).
const BLOCK: usize = 4;

/// Whether every coordinate is finite: a branch-free, vectorisable parallel
/// scan (the batch must be validated before any output is written).
fn all_finite(points: &[[f64; 3]]) -> bool {
    /// The exponent bits of an f64: all set for ±∞ and NaN.
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    points.as_flattened().par_chunks(3 * CHUNK).all(|coords| {
        coords.iter().fold(0u64, |bad, c| {
            bad | ((c.to_bits() & EXPONENT == EXPONENT) as u64)
        }) == 0
    })
}

/// Checks that every point of a batch is finite; the error names the first
/// offending point.
pub fn check_batch_finite(points: &[[f64; 3]]) -> Result<()> {
    if parallel::install(|| all_finite(points))? {
        return Ok(());
    }
    let bad = crate::vec3::first_non_finite(points).expect("a non-finite coordinate was found");
    Err(Error::invalid(format!(
        "point {bad} of the batch has a non-finite coordinate {:?}",
        points[bad]
    )))
}

/// `p` itself if all its coordinates are finite, else an `InvalidArgument` error.
pub fn finite_point(p: [f64; 3]) -> Result<[f64; 3]> {
    if p.iter().all(|c| c.is_finite()) {
        Ok(p)
    } else {
        Err(Error::invalid(format!(
            "point {p:?} has a non-finite coordinate"
        )))
    }
}

impl Grid {
    /// Samples the grid at world point `p`. Fails only for a non-finite `p`.
    pub fn sample(&self, p: [f64; 3], options: &SampleOptions) -> Result<Sample> {
        Ok(self.sample_unchecked(finite_point(p)?, options))
    }

    /// Samples at many points, in parallel on Tessera's pool. `values` has one
    /// entry per point; `gradients` and `inside` (1 inside, 0 outside) are
    /// filled when given. Returns the number of points outside the domain.
    /// On error (a non-finite point, a length mismatch) nothing is written.
    /// The result does not depend on the number of threads.
    pub fn sample_batch(
        &self,
        points: &[[f64; 3]],
        options: &SampleOptions,
        values: &mut [f32],
        gradients: Option<&mut [[f32; 3]]>,
        inside: Option<&mut [u8]>,
    ) -> Result<usize> {
        super::batch::run_batch(points, values, gradients, inside, CHUNK, |mut c| {
            if c.gradients.is_some() {
                self.sample_run::<true>(&mut c, options)
            } else {
                self.sample_run::<false>(&mut c, options)
            }
        })
    }

    /// Samples at a point known to be finite.
    #[inline(always)]
    fn sample_unchecked(&self, p: [f64; 3], options: &SampleOptions) -> Sample {
        self.evaluate::<true>(&self.locate_point(p), options)
    }

    #[inline(always)]
    fn locate_point(&self, p: [f64; 3]) -> [AxisLocation; 3] {
        std::array::from_fn(|a| locate_axis(p[a], self.origin[a], self.spacing[a], self.dims[a]))
    }

    /// Reconstructs the value (and, if `GRAD`, the gradient; else it is left 0)
    /// at a located point.
    #[inline(always)]
    fn evaluate<const GRAD: bool>(&self, l: &[AxisLocation; 3], options: &SampleOptions) -> Sample {
        let inside = !(l[0].clamped || l[1].clamped || l[2].clamped);
        if !inside {
            match options.outside {
                Outside::Clamp => {}
                Outside::Constant(c) => {
                    return Sample {
                        value: c,
                        gradient: [0.0; 3],
                        inside,
                    }
                }
                Outside::Report => {
                    return Sample {
                        value: f32::NAN,
                        gradient: [f32::NAN; 3],
                        inside,
                    }
                }
            }
        }
        match options.reconstruction {
            Reconstruction::Nearest => {
                let [i, j, k] =
                    std::array::from_fn(|a| l[a].cell + (l[a].alpha >= 0.5 - NEAREST_TIE) as usize);
                Sample {
                    value: self.values[self.index(i, j, k)],
                    gradient: [0.0; 3],
                    inside,
                }
            }
            Reconstruction::Linear => self.trilinear::<GRAD>(l, inside),
        }
    }

    /// Samples a run of points, locating and prefetching the cells of the next
    /// `BLOCK` points before evaluating the current ones, so that the memory
    /// latency of random cells overlaps with computation instead of adding up.
    /// `GRAD` says whether the chunk wants gradients.
    #[inline(always)]
    fn sample_run<const GRAD: bool>(
        &self,
        c: &mut BatchChunk<'_>,
        options: &SampleOptions,
    ) -> usize {
        let mut outside = 0;
        // Software pipeline: block b + 1 is located and prefetched before block b
        // is evaluated, so its cells arrive while block b computes.
        let mut current = [[AxisLocation::default(); 3]; BLOCK];
        let mut next = current;
        let blocks: Vec<&[[f64; 3]]> = c.points.chunks(BLOCK).collect();
        let locate_block = |block: &[[f64; 3]], locs: &mut [[AxisLocation; 3]; BLOCK]| {
            for (k, p) in block.iter().enumerate() {
                locs[k] = self.locate_point(*p);
                self.prefetch_cell(&locs[k]);
            }
        };
        if let Some(first) = blocks.first() {
            locate_block(first, &mut current);
        }
        for (b, block) in blocks.iter().enumerate() {
            if let Some(following) = blocks.get(b + 1) {
                locate_block(following, &mut next);
            }
            for (k, l) in current[..block.len()].iter().enumerate() {
                outside += c.store(b * BLOCK + k, self.evaluate::<GRAD>(l, options));
            }
            std::mem::swap(&mut current, &mut next);
        }
        outside
    }

    /// Hints the CPU to load the cache lines holding a cell's corners.
    #[inline(always)]
    fn prefetch_cell(&self, l: &[AxisLocation; 3]) {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
            let [nx, ny, _] = self.dims;
            let base = self.index(l[0].cell, l[1].cell, l[2].cell);
            let ptr = self.values.as_ptr();
            for offset in [0, nx, nx * ny, nx * ny + nx] {
                // Prefetching never faults; wrapping_add keeps the pointer
                // arithmetic defined even for an offset past the end.
                let p = ptr.wrapping_add(base + offset);
                // SAFETY: _mm_prefetch only hints the cache; SSE is baseline on x86_64.
                unsafe { _mm_prefetch(p.cast::<i8>(), _MM_HINT_T0) };
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = l;
    }

    #[inline(always)]
    fn trilinear<const GRAD: bool>(&self, l: &[AxisLocation; 3], inside: bool) -> Sample {
        let [nx, ny, nz] = self.dims;
        let sx = (nx > 1) as usize;
        let sy = if ny > 1 { nx } else { 0 };
        let sz = if nz > 1 { nx * ny } else { 0 };
        let base = self.index(l[0].cell, l[1].cell, l[2].cell);
        let v = &self.values;
        let (v000, v100) = (v[base], v[base + sx]);
        let (v010, v110) = (v[base + sy], v[base + sx + sy]);
        let (v001, v101) = (v[base + sz], v[base + sx + sz]);
        let (v011, v111) = (v[base + sy + sz], v[base + sx + sy + sz]);
        let [ax, ay, az] = [l[0].alpha as f32, l[1].alpha as f32, l[2].alpha as f32];
        // Differences along x on the four x-edges, then blends.
        let d00 = v100 - v000;
        let d10 = v110 - v010;
        let d01 = v101 - v001;
        let d11 = v111 - v011;
        let c00 = v000 + ax * d00;
        let c10 = v010 + ax * d10;
        let c01 = v001 + ax * d01;
        let c11 = v011 + ax * d11;
        let c0 = c00 + ay * (c10 - c00);
        let c1 = c01 + ay * (c11 - c01);
        let value = c0 + az * (c1 - c0);
        if !GRAD {
            return Sample {
                value,
                gradient: [0.0; 3],
                inside,
            };
        }
        let dx0 = d00 + ay * (d10 - d00);
        let dx1 = d01 + ay * (d11 - d01);
        let gx = dx0 + az * (dx1 - dx0);
        let gy = (c10 - c00) + az * ((c11 - c01) - (c10 - c00));
        let gz = c1 - c0;
        let g = [gx, gy, gz];
        let gradient = std::array::from_fn(|a| {
            if l[a].clamped || self.dims[a] == 1 {
                0.0
            } else {
                (g[a] as f64 / self.spacing[a]) as f32
            }
        });
        Sample {
            value,
            gradient,
            inside,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn linear_grid() -> Grid {
        // f = 1 + 2x − 3y + 0.5z on a 4×3×5 grid with anisotropic spacing.
        let (dims, origin, spacing) = ([4, 3, 5], [-1.0, 0.5, 2.0], [0.5, 0.25, 1.5]);
        let mut v = Vec::new();
        for k in 0..5 {
            for j in 0..3 {
                for i in 0..4 {
                    let p = [
                        origin[0] + i as f64 * spacing[0],
                        origin[1] + j as f64 * spacing[1],
                        origin[2] + k as f64 * spacing[2],
                    ];
                    v.push((1.0 + 2.0 * p[0] - 3.0 * p[1] + 0.5 * p[2]) as f32);
                }
            }
        }
        Grid::new(dims, origin, spacing, v).unwrap()
    }

    #[test]
    fn trilinear_reproduces_linear_functions_and_gradients() {
        let g = linear_grid();
        let o = SampleOptions::default();
        for p in [
            [-0.3, 0.61, 3.3],
            [0.5, 1.0, 8.0],
            [-1.0, 0.5, 2.0],
            [0.1, 0.9, 7.9],
        ] {
            let s = g.sample(p, &o).unwrap();
            let exact = 1.0 + 2.0 * p[0] - 3.0 * p[1] + 0.5 * p[2];
            assert!(
                (s.value as f64 - exact).abs() < 1e-5,
                "{p:?}: {} vs {exact}",
                s.value
            );
            for (a, e) in [2.0, -3.0, 0.5].iter().enumerate() {
                assert!((s.gradient[a] as f64 - e).abs() < 1e-5, "{:?}", s.gradient);
            }
            assert!(s.inside);
        }
    }

    #[test]
    fn outside_modes() {
        let g = linear_grid();
        let p = [0.75, 0.7, 3.0]; // x beyond x_max = 0.5
        let clamp = g.sample(p, &SampleOptions::default()).unwrap();
        let on_face = g
            .sample([0.5, 0.7, 3.0], &SampleOptions::default())
            .unwrap();
        assert_eq!(clamp.value, on_face.value);
        assert_eq!(clamp.gradient[0], 0.0);
        assert!((clamp.gradient[1] + 3.0).abs() < 1e-5);
        assert!(!clamp.inside && on_face.inside);
        let c = SampleOptions {
            outside: Outside::Constant(-7.0),
            ..Default::default()
        };
        assert_eq!(g.sample(p, &c).unwrap().value, -7.0);
        let r = SampleOptions {
            outside: Outside::Report,
            ..Default::default()
        };
        assert!(g.sample(p, &r).unwrap().value.is_nan());
    }

    #[test]
    fn nearest_ties_go_up() {
        let g = Grid::new([3, 1, 1], [0.0; 3], [1.0; 3], vec![10.0, 20.0, 30.0]).unwrap();
        let o = SampleOptions {
            reconstruction: Reconstruction::Nearest,
            ..Default::default()
        };
        assert_eq!(g.sample([0.5, 0.0, 0.0], &o).unwrap().value, 20.0);
        assert_eq!(g.sample([0.49, 0.0, 0.0], &o).unwrap().value, 10.0);
        assert_eq!(g.sample([2.0, 0.0, 0.0], &o).unwrap().value, 30.0);
    }

    #[test]
    fn batch_matches_single_and_rejects_nan() {
        let g = linear_grid();
        let o = SampleOptions {
            outside: Outside::Report,
            ..Default::default()
        };
        let pts: Vec<[f64; 3]> = (0..5000)
            .map(|i| {
                let t = i as f64 / 5000.0;
                [
                    -1.2 + 1.9 * t,
                    0.4 + (7.0 * t).fract() * 0.7,
                    1.8 + (13.0 * t).fract() * 6.3,
                ]
            })
            .collect();
        let mut vals = vec![0.0; pts.len()];
        let mut grads = vec![[0.0; 3]; pts.len()];
        let mut flags = vec![9u8; pts.len()];
        let outside = g
            .sample_batch(&pts, &o, &mut vals, Some(&mut grads), Some(&mut flags))
            .unwrap();
        let mut expected_outside = 0;
        for (k, p) in pts.iter().enumerate() {
            let s = g.sample(*p, &o).unwrap();
            assert_eq!(vals[k].to_bits(), s.value.to_bits());
            assert_eq!(grads[k].map(f32::to_bits), s.gradient.map(f32::to_bits));
            assert_eq!(flags[k], s.inside as u8);
            expected_outside += !s.inside as usize;
        }
        assert_eq!(outside, expected_outside);
        assert!(outside > 0 && outside < pts.len());

        let mut bad = pts.clone();
        bad[4321][1] = f64::NAN;
        let mut vals2 = vec![1.5; pts.len()];
        let e = g
            .sample_batch(&bad, &o, &mut vals2, None, None)
            .unwrap_err();
        assert!(e.message.contains("point 4321"), "{}", e.message);
        assert!(
            vals2.iter().all(|&v| v == 1.5),
            "outputs must stay untouched"
        );
    }

    #[test]
    fn two_dimensional_grid() {
        let g = Grid::new([2, 2, 1], [0.0; 3], [1.0; 3], vec![0.0, 1.0, 2.0, 3.0]).unwrap();
        let s = g
            .sample([0.5, 0.5, 0.0], &SampleOptions::default())
            .unwrap();
        assert_eq!(s.value, 1.5);
        assert_eq!(s.gradient, [1.0, 2.0, 0.0]);
        assert!(s.inside);
    }
}
