//! The 3×3×3 derivative stencil behind every gradient operator: along the
//! derivative axis the difference s[+1] − s[−1]; across it a symmetric 3×3
//! smoothing mask with weight `centre` at (0, 0), `edge` at the 4 positions
//! with one zero offset and `corner` at the 4 with none.
//!
//! Each output z-slice is a task: it pads the 3 input slices it reads by one
//! sample on each side of x and y (per the border mode) and then works on
//! whole contiguous rows of them. Arithmetic is f32 in a fixed order, so
//! results are bit-identical for any thread count.

use rayon::prelude::*;

use super::simd::{interleave3, store_fence};
use super::Border;
use crate::progress::{Callback, Progress};
use crate::{parallel, Result};

/// A smoothing mask and the factor applied per world unit: the gradient along
/// axis a is `scale / spacing[a]` times the masked sum of differences.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Stencil {
    pub centre: f32,
    pub edge: f32,
    pub corner: f32,
    pub scale: f64,
}

impl Stencil {
    fn weight(&self, a: isize, b: isize) -> f32 {
        match (a == 0) as u8 + (b == 0) as u8 {
            2 => self.centre,
            1 => self.edge,
            _ => self.corner,
        }
    }
}

/// One z-slice of input padded by one sample on each side of x and y.
struct Padded {
    w: usize,
    data: Vec<f32>,
}

impl Padded {
    fn row(&self, r: usize) -> &[f32] {
        &self.data[r * self.w..(r + 1) * self.w]
    }
}

/// Fills `p` with slice `k` (None: the border constant) padded per `border`.
fn pad(values: &[f32], dims: [usize; 3], k: Option<usize>, border: Border, p: &mut Padded) {
    let [nx, ny, _] = dims;
    let c = border.constant();
    let Some(k) = k else {
        p.data.fill(c);
        return;
    };
    for (pr, row) in p.data.chunks_exact_mut(nx + 2).enumerate() {
        let Some(j) = border.index(pr as isize - 1, ny) else {
            row.fill(c);
            continue;
        };
        let src = &values[(k * ny + j) * nx..(k * ny + j + 1) * nx];
        row[1..=nx].copy_from_slice(src);
        row[0] = border.index(-1, nx).map_or(c, |i| src[i]);
        row[nx + 1] = border.index(nx as isize, nx).map_or(c, |i| src[i]);
    }
}

/// Outputs at least this large are written with streaming stores: they cannot
/// stay in cache, and streaming saves reading every line before writing it.
const STREAM_BYTES: usize = 64 << 20;

/// The stencil gradient of `values` (dims, spacing) into `out`, one
/// `[f32; 3]` per sample. `border` must not be `Renormalize`.
pub(crate) fn apply(
    values: &[f32],
    dims: [usize; 3],
    spacing: [f64; 3],
    stencil: &Stencil,
    border: Border,
    out: &mut [[f32; 3]],
    progress: Option<Callback<'_>>,
) -> Result<()> {
    let [nx, ny, nz] = dims;
    let progress = Progress::new(nz as u64, progress);
    let scale: [f32; 3] = std::array::from_fn(|a| (stencil.scale / spacing[a]) as f32);
    let stream = std::mem::size_of_val(out) >= STREAM_BYTES;
    let new_padded = || Padded {
        w: nx + 2,
        data: vec![0.0; (nx + 2) * (ny + 2)],
    };
    parallel::install(|| {
        out.par_chunks_mut(nx * ny).enumerate().try_for_each_init(
            || {
                (
                    [new_padded(), new_padded(), new_padded()],
                    [vec![0.0f32; nx], vec![0.0f32; nx], vec![0.0f32; nx]],
                )
            },
            |(slices, g), (k, out)| {
                progress.check()?;
                if stencil.edge == 0.0 && stencil.corner == 0.0 && stencil.centre == 1.0 {
                    central_slice(values, dims, k, border, &scale, out, stream);
                    store_fence();
                    return progress.advance(1);
                }
                for (m, p) in slices.iter_mut().enumerate() {
                    let kk = border.index(k as isize + m as isize - 1, nz);
                    pad(values, dims, kk, border, p);
                }
                for (j, out_row) in out.chunks_exact_mut(nx).enumerate() {
                    row_gradient(slices, j, nx, stencil, &scale, g);
                    interleave3(&g[0], &g[1], &g[2], out_row, stream);
                }
                store_fence();
                progress.advance(1)
            },
        )
    })?
}

/// The gradient of output row j into `g` (x, y, z components, nx each).
fn row_gradient(
    s: &[Padded; 3],
    j: usize,
    nx: usize,
    st: &Stencil,
    scale: &[f32; 3],
    g: &mut [Vec<f32>; 3],
) {
    for c in g.iter_mut() {
        c.fill(0.0);
    }
    let offsets = [-1isize, 0, 1];
    let at = |d: isize| (1 + d) as usize;
    for a in offsets {
        for b in offsets {
            let w = st.weight(a, b);
            if w == 0.0 {
                continue;
            }
            // x: rows at (y, z) offsets (a, b), difference along x.
            let wx = w * scale[0];
            let r = s[at(b)].row(j + at(a));
            for (o, (hi, lo)) in g[0].iter_mut().zip(r[2..].iter().zip(&r[..nx])) {
                *o += wx * (hi - lo);
            }
            // y: x offset a, z offset b, difference along y.
            let wy = w * scale[1];
            let (hi, lo) = (s[at(b)].row(j + 2), s[at(b)].row(j));
            let x0 = at(a);
            for (o, (h, l)) in g[1]
                .iter_mut()
                .zip(hi[x0..x0 + nx].iter().zip(&lo[x0..x0 + nx]))
            {
                *o += wy * (h - l);
            }
            // z: x offset a, y offset b, difference along z.
            let wz = w * scale[2];
            let (hi, lo) = (s[2].row(j + at(b)), s[0].row(j + at(b)));
            for (o, (h, l)) in g[2]
                .iter_mut()
                .zip(hi[x0..x0 + nx].iter().zip(&lo[x0..x0 + nx]))
            {
                *o += wz * (h - l);
            }
        }
    }
}

/// Central differences on output slice k, straight from the input rows (no
/// padding): the same arithmetic as the general stencil with mask 1, 0, 0.
fn central_slice(
    values: &[f32],
    dims: [usize; 3],
    k: usize,
    border: Border,
    scale: &[f32; 3],
    out: &mut [[f32; 3]],
    stream: bool,
) {
    let [nx, ny, nz] = dims;
    let nxy = nx * ny;
    let constant_row = vec![border.constant(); nx];
    let row = |kk: Option<usize>, jj: Option<usize>| match (kk, jj) {
        (Some(kk), Some(jj)) => &values[kk * nxy + jj * nx..kk * nxy + (jj + 1) * nx],
        _ => &constant_row[..],
    };
    let (back, front) = (
        border.index(k as isize - 1, nz),
        border.index(k as isize + 1, nz),
    );
    let mut g = [vec![0.0f32; nx], vec![0.0f32; nx], vec![0.0f32; nx]];
    for (j, o) in out.chunks_exact_mut(nx).enumerate() {
        let here = row(Some(k), Some(j));
        let down = row(Some(k), border.index(j as isize - 1, ny));
        let up = row(Some(k), border.index(j as isize + 1, ny));
        let (bk, fr) = (row(back, Some(j)), row(front, Some(j)));
        let [gx, gy, gz] = &mut g;
        let at = |i: isize| border.index(i, nx).map_or(border.constant(), |i| here[i]);
        for i in [0, nx - 1] {
            gx[i] = scale[0] * (at(i as isize + 1) - at(i as isize - 1));
        }
        if nx > 2 {
            for (o, (h, l)) in gx[1..nx - 1].iter_mut().zip(here[2..].iter().zip(here)) {
                *o = scale[0] * (h - l);
            }
        }
        for (o, (h, l)) in gy.iter_mut().zip(up.iter().zip(down)) {
            *o = scale[1] * (h - l);
        }
        for (o, (h, l)) in gz.iter_mut().zip(fr.iter().zip(bk)) {
            *o = scale[2] * (h - l);
        }
        interleave3(gx, gy, gz, o, stream);
    }
}
