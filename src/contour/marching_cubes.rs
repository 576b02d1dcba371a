//! Marching cubes on regular grids: one shared vertex per crossed grid
//! edge, faces cut consistently between neighbouring cells (asymptotic
//! decider), so the isosurface of a level set that stays inside the grid
//! is closed, edge-manifold and consistently oriented.
//!
//! The work runs in two passes in the manner of flying edges (Schroeder,
//! Maynard and Geveci 2015), each parallel over chunks of z-layers whose
//! samples are classified against iso one layer at a time (a byte per
//! sample of two layers per task): compute the vertex of every crossed edge
//! with its count per grid row and axis, and gather them in row order with
//! each row's first vertex number from a prefix sum; then triangulate the
//! cells, finding vertex numbers by running counters along the rows and
//! skipping the empty ends of rows a word at a time. Memory beyond the
//! input is three counters per grid row plus the output (held twice while
//! it is gathered), and the result is the same for every thread count.

use std::ops::Range;

use rayon::prelude::*;

use super::cube_cases::{cube_cases, CENTRE, FACES};
use super::decider::above_joined;
use crate::grid::{check_geometry, output_buffer, Grid};
use crate::surface::{NamedArray, SurfaceMesh};
use crate::{Error, Result};

/// Samples to contour: `values[i + nx·(j + ny·k)]` at `origin + (i, j, k)
/// · spacing` (world units). Unlike a [`Grid`], samples may be NaN or
/// infinite (missing data): cells with such a corner are skipped, leaving
/// a hole bounded by open edges in the surface.
#[derive(Debug, Clone, Copy)]
pub struct Volume<'a> {
    pub dims: [usize; 3],
    pub origin: [f64; 3],
    pub spacing: [f64; 3],
    pub values: &'a [f32],
}

impl<'a> From<&'a Grid> for Volume<'a> {
    fn from(g: &'a Grid) -> Self {
        Volume {
            dims: g.dims(),
            origin: g.origin(),
            spacing: g.spacing(),
            values: g.values(),
        }
    }
}

/// What [`marching_cubes`] computes besides positions and triangles.
#[derive(Debug, Clone, Copy)]
pub struct IsosurfaceOptions<'a> {
    /// Per-vertex unit normals: minus the central-difference gradient
    /// (one-sided at the grid boundary and next to missing samples),
    /// interpolated along the edge, so they point the way the triangles
    /// face. Zero where the gradient vanishes.
    pub normals: bool,
    /// Further scalar fields on the same grid (name, samples x-fastest),
    /// interpolated linearly along the crossed edges to per-vertex
    /// attributes.
    pub fields: &'a [(&'a str, &'a [f32])],
    /// How faces whose corners alternate above and below are cut.
    pub ambiguous_faces: AmbiguousFaces,
}

/// The rule for ambiguous faces (corners alternating above, below, above,
/// below). Every rule depends on the face alone, so each keeps the surface
/// crack-free and manifold; they differ in which corners the surface
/// connects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AmbiguousFaces {
    /// The asymptotic decider: join the above corners when the bilinear
    /// interpolant's saddle is above iso (the topology of the trilinear
    /// field on the face). The default.
    #[default]
    Decider,
    /// Always join the two above corners: the connectivity of VTK's
    /// marching-cubes case table (vtkMarchingCubes, vtkFlyingEdges3D), for
    /// results comparable with VTK's.
    JoinAbove,
    /// Always separate the two above corners.
    SeparateAbove,
}

impl Default for IsosurfaceOptions<'_> {
    fn default() -> Self {
        IsosurfaceOptions {
            normals: true,
            fields: &[],
            ambiguous_faces: AmbiguousFaces::Decider,
        }
    }
}

/// The isosurface at `iso` of a volume (a [`Grid`] or a [`Volume`] view).
///
/// Conventions are the [module's](super): samples > iso are above and
/// inside, triangles face out of that region; a sample equal to iso is
/// below, so the surface passes through it (its crossings coincide there
/// and the triangles around it may have zero area, but the mesh stays
/// manifold). Vertices are numbered by grid row (k, then j) and within a
/// row x-edges, y-edges, z-edges by i; triangles by cell. A loop through
/// three ambiguous faces of a cell that cannot be triangulated without a
/// chord its neighbour might share gets a centre vertex (the mean of the
/// loop's vertices, normals and fields), numbered after all edge vertices;
/// this is rare in smooth data. An iso-value
/// outside the samples' range, or a grid with fewer than two samples on an
/// axis, gives an empty mesh. Errors: `InvalidArgument` for a non-finite
/// iso-value, inconsistent dims or field lengths, or more than 2³² − 1
/// vertices.
pub fn marching_cubes<'a>(
    volume: impl Into<Volume<'a>>,
    iso: f64,
    options: &IsosurfaceOptions<'_>,
) -> Result<SurfaceMesh> {
    let volume = volume.into();
    let count = check_geometry(volume.dims, volume.origin, volume.spacing)?;
    if volume.values.len() != count {
        return Err(Error::invalid(format!(
            "volume {:?} needs {count} samples, got {}",
            volume.dims,
            volume.values.len()
        )));
    }
    if !iso.is_finite() {
        return Err(Error::invalid(format!("iso-value {iso} is not finite")));
    }
    if let Some((name, f)) = options.fields.iter().find(|(_, f)| f.len() != count) {
        return Err(Error::invalid(format!(
            "field {name:?} has {} samples, the volume {count}",
            f.len()
        )));
    }
    let c = Contour {
        volume,
        iso,
        threshold: Threshold::new(iso),
        ambiguous_faces: options.ambiguous_faces,
        half_inv_spacing: volume.spacing.map(|h| 0.5 / h),
    };
    crate::parallel::install(|| c.run(options))?
}

/// The volume and level being contoured.
struct Contour<'a> {
    volume: Volume<'a>,
    iso: f64,
    threshold: Threshold,
    ambiguous_faces: AmbiguousFaces,
    /// 1 / (2 · spacing), for central differences.
    half_inv_spacing: [f64; 3],
}

/// `v > iso` for f32 samples as one f32 comparison: `iso` rounded to the
/// nearest f32 `t`, and `v ≥ t` where rounding went up (no f32 lies in
/// between), `v > t` otherwise. Beyond the f32 range `t` is infinite and
/// the rule still holds for finite samples.
#[derive(Debug, Clone, Copy)]
struct Threshold {
    t: f32,
    inclusive: bool,
}

impl Threshold {
    fn new(iso: f64) -> Self {
        let t = iso as f32;
        Threshold {
            t,
            inclusive: f64::from(t) > iso,
        }
    }

    /// The classes of `values` (below 0, [`ABOVE`] or [`MISSING`]) into
    /// `out`, branch-free on the bits so the loop vectorises.
    fn classify(self, values: &[f32], out: &mut Vec<u8>) {
        #[inline(always)]
        fn class(above: bool, v: f32) -> u8 {
            // Not finite: all exponent bits set.
            let missing = u8::from(v.to_bits() & 0x7f80_0000 == 0x7f80_0000);
            (u8::from(above) & (missing ^ 1)) | missing << 1
        }
        let t = self.t;
        out.clear();
        out.resize(values.len(), 0);
        match self.inclusive {
            true => out
                .iter_mut()
                .zip(values)
                .for_each(|(o, &v)| *o = class(v >= t, v)),
            false => out
                .iter_mut()
                .zip(values)
                .for_each(|(o, &v)| *o = class(v > t, v)),
        }
    }
}

const ABOVE: u8 = 1;
const MISSING: u8 = 2;

/// Whether the edge between two sample classes crosses the level: both
/// present and on different sides (MISSING xor anything is never 1).
#[inline]
fn cut(a: u8, b: u8) -> bool {
    a ^ b == 1
}

const BYTES_01: u64 = 0x0101_0101_0101_0101;

/// Eight classes as one word, byte `j` from `c[j]`.
#[inline]
fn word(c: &[u8]) -> u64 {
    u64::from_le_bytes(c[..8].try_into().expect("8 bytes"))
}

/// Bit 8j set where `cut(a[j], b[j])`, for eight pairs at once.
#[inline]
fn cut_bits(a: u64, b: u64) -> u64 {
    let x = a ^ b;
    x & !(x >> 1) & BYTES_01
}

/// Calls `f(i)` for every `i` with `cut(a[i], b[i])`, in increasing order.
fn for_each_cut(a: &[u8], b: &[u8], mut f: impl FnMut(usize)) {
    let n = a.len().min(b.len());
    let mut i = 0;
    while i + 8 <= n {
        let mut m = cut_bits(word(&a[i..]), word(&b[i..]));
        while m != 0 {
            f(i + m.trailing_zeros() as usize / 8);
            m &= m - 1;
        }
        i += 8;
    }
    (i..n).filter(|&j| cut(a[j], b[j])).for_each(f);
}

/// The first index whose byte differs from `v`.
fn first_other(s: &[u8], v: u8) -> Option<usize> {
    let splat = u64::from(v) * BYTES_01;
    let mut i = 0;
    while i + 8 <= s.len() {
        let x = word(&s[i..]) ^ splat;
        if x != 0 {
            return Some(i + x.trailing_zeros() as usize / 8);
        }
        i += 8;
    }
    (i..s.len()).find(|&j| s[j] != v)
}

/// The last index whose byte differs from `v`.
fn last_other(s: &[u8], v: u8) -> Option<usize> {
    let splat = u64::from(v) * BYTES_01;
    let mut end = s.len();
    while end >= 8 {
        let x = word(&s[end - 8..]) ^ splat;
        if x != 0 {
            return Some(end - 1 - x.leading_zeros() as usize / 8);
        }
        end -= 8;
    }
    (0..end).rev().find(|&j| s[j] != v)
}

/// Vertex numbering of one grid row: where its x-, y- and z-edge vertices
/// start.
type RowBase = [u32; 3];

impl Contour<'_> {
    fn run(&self, options: &IsosurfaceOptions<'_>) -> Result<SurfaceMesh> {
        let [nx, ny, nz] = self.volume.dims;
        if nx < 2 || ny < 2 || nz < 2 {
            // No cells.
            return SurfaceMesh::from_parts(Vec::new(), vec![0], Vec::new());
        }
        // Pass 1: the vertices of every crossed edge, task by task over
        // chunks of layers, counted per row and axis; then their numbers.
        let chunks: Vec<Vertices> = layer_chunks(nz)
            .into_par_iter()
            .map(|range| {
                let mut out = Vertices::new(options);
                self.for_layers(range, |k, here, up| {
                    self.layer_vertices(k, here, up, options.fields, &mut out)
                });
                out
            })
            .collect();
        let mut bases: Vec<RowBase> = Vec::with_capacity(nx * ny);
        let mut total = 0u64;
        for c in chunks.iter().flat_map(|c| &c.counts) {
            let b = [0, 1, 2].map(|a| total + c[..a].iter().map(|&x| u64::from(x)).sum::<u64>());
            bases.push(b.map(|x| x as u32));
            total += c.iter().map(|&x| u64::from(x)).sum::<u64>();
        }
        if total >= u64::from(CENTRE_FLAG) {
            return Err(Error::invalid(format!(
                "the isosurface has {total} vertices, more than the 2^31 - 1 marching cubes numbers"
            )));
        }
        let n = total as usize;
        let mut positions = output_buffer(n)?;
        let mut normals = output_buffer(if options.normals { n } else { 0 })?;
        let mut fields: Vec<Vec<f64>> = options
            .fields
            .iter()
            .map(|_| Vec::with_capacity(n))
            .collect();
        for c in &chunks {
            positions.extend_from_slice(&c.positions);
            normals.extend_from_slice(&c.normals);
            for (f, cf) in fields.iter_mut().zip(&c.fields) {
                f.extend_from_slice(cf);
            }
        }
        drop(chunks);

        // Pass 3: triangles, cell layer by cell layer; centre vertices of
        // the rare loops that need one are numbered after the edge
        // vertices, layer by layer.
        let layers: Vec<(Vec<u32>, Vec<Vec<u32>>)> = layer_chunks(nz - 1)
            .into_par_iter()
            .map(|range| {
                let (mut triangles, mut rings) = (Vec::new(), Vec::new());
                self.for_layers(range, |k, here, up| {
                    self.layer_triangles(k, here, up, &bases, &mut triangles, &mut rings)
                });
                (triangles, rings)
            })
            .collect();
        let mut indices = output_buffer(layers.iter().map(|l| l.0.len()).sum())?;
        let mut centres = Vec::new();
        for (triangles, rings) in layers {
            let first = (n + centres.len()) as u32;
            match rings.is_empty() {
                true => indices.extend_from_slice(&triangles),
                false => indices.extend(triangles.iter().map(|&v| match v & CENTRE_FLAG {
                    0 => v,
                    _ => first + (v & !CENTRE_FLAG),
                })),
            }
            centres.extend(rings);
        }
        if n + centres.len() >= CENTRE_FLAG as usize {
            return Err(Error::invalid(
                "the isosurface has more than 2^31 - 1 vertices",
            ));
        }
        let mean = |ring: &[u32], at: &dyn Fn(usize) -> [f64; 3]| {
            let s = ring
                .iter()
                .fold([0.0; 3], |s, &v| crate::vec3::add(s, at(v as usize)));
            s.map(|c| c / ring.len() as f64)
        };
        for ring in &centres {
            positions.push(mean(ring, &|v| positions[v]));
            if options.normals {
                let m = mean(ring, &|v| normals[v]);
                let len = crate::vec3::dot(m, m).sqrt();
                normals.push(if len > 0.0 {
                    m.map(|c| c / len)
                } else {
                    [0.0; 3]
                });
            }
            for f in fields.iter_mut() {
                let m = ring.iter().map(|&v| f[v as usize]).sum::<f64>() / ring.len() as f64;
                f.push(m);
            }
        }
        let normals = options.normals.then_some(normals);
        let mut mesh = SurfaceMesh::from_valid_triangles(positions, indices, normals);
        for ((name, _), values) in options.fields.iter().zip(fields) {
            mesh.add_attribute(NamedArray {
                name: name.to_string(),
                values,
            })?;
        }
        Ok(mesh)
    }

    fn index(&self, i: usize, j: usize, k: usize) -> usize {
        let [nx, ny, _] = self.volume.dims;
        i + nx * (j + ny * k)
    }

    /// The classes of grid layer `k` into `out` (empty past the last layer).
    fn classify_layer(&self, k: usize, out: &mut Vec<u8>) {
        let [nx, ny, nz] = self.volume.dims;
        match k < nz {
            true => self
                .threshold
                .classify(&self.volume.values[nx * ny * k..][..nx * ny], out),
            false => out.clear(),
        }
    }

    /// Calls `f(k, here, up)` for the layers of `range` in order, with the
    /// classes of layers k and k + 1 (empty past the last): each layer is
    /// classified once per range.
    fn for_layers(&self, range: Range<usize>, mut f: impl FnMut(usize, &[u8], &[u8])) {
        let (mut here, mut up) = (Vec::new(), Vec::new());
        self.classify_layer(range.start, &mut here);
        for k in range {
            self.classify_layer(k + 1, &mut up);
            f(k, &here, &up);
            std::mem::swap(&mut here, &mut up);
        }
    }

    /// Appends the vertices of grid layer `k` to `out` in numbering order
    /// (rows by j, each row's x-, y-, z-edge crossings by i) with their
    /// count per row and axis.
    fn layer_vertices(
        &self,
        k: usize,
        here: &[u8],
        up: &[u8],
        fields: &[(&str, &[f32])],
        out: &mut Vertices,
    ) {
        let [nx, ny, nz] = self.volume.dims;
        let stride = [1, nx, nx * ny];
        let v = self.volume.values;
        for j in 0..ny {
            let row = &here[nx * j..][..nx];
            let mut counts = [0u32; 3];
            for (axis, count) in counts.iter_mut().enumerate() {
                let other = match axis {
                    0 => &row[1..],
                    1 if j + 1 < ny => &here[nx * (j + 1)..][..nx],
                    2 if k + 1 < nz => &up[nx * j..][..nx],
                    _ => continue,
                };
                let before = out.positions.len();
                for_each_cut(row, other, |i| {
                    let p = self.index(i, j, k);
                    let q = p + stride[axis];
                    let (a, b) = (v[p], v[q]);
                    let t = (self.iso - f64::from(a)) / (f64::from(b) - f64::from(a));
                    let mut x = [i as f64, j as f64, k as f64];
                    x[axis] += t;
                    out.positions.push(std::array::from_fn(|d| {
                        self.volume.origin[d] + self.volume.spacing[d] * x[d]
                    }));
                    if out.with_normals {
                        let mut c = [i, j, k];
                        let gp = self.gradient(p, c);
                        c[axis] += 1;
                        let gq = self.gradient(q, c);
                        let g: [f64; 3] = std::array::from_fn(|d| gp[d] + t * (gq[d] - gp[d]));
                        let len = crate::vec3::dot(g, g).sqrt();
                        out.normals.push(match len > 0.0 {
                            true => {
                                let scale = -1.0 / len;
                                g.map(|c| c * scale)
                            }
                            false => [0.0; 3],
                        });
                    }
                    for (values, (_, f)) in out.fields.iter_mut().zip(fields) {
                        let (fa, fb) = (f64::from(f[p]), f64::from(f[q]));
                        values.push(fa + t * (fb - fa));
                    }
                });
                *count = (out.positions.len() - before) as u32;
            }
            out.counts.push(counts);
        }
    }

    /// The central-difference gradient at grid point `c` (sample index `p`,
    /// per world unit), one-sided where a neighbour is outside the grid or
    /// missing, zero along an axis with no usable neighbour.
    #[inline]
    fn gradient(&self, p: usize, c: [usize; 3]) -> [f64; 3] {
        let [nx, ny, nz] = self.volume.dims;
        let v = self.volume.values;
        let inside = |a: usize, n: usize| a > 0 && a + 1 < n;
        if inside(c[0], nx) && inside(c[1], ny) && inside(c[2], nz) {
            let s = [1, nx, nx * ny];
            let g: [f64; 3] = std::array::from_fn(|a| {
                (f64::from(v[p + s[a]]) - f64::from(v[p - s[a]])) * self.half_inv_spacing[a]
            });
            if g.iter().all(|x| x.is_finite()) {
                return g;
            }
        }
        self.boundary_gradient(c)
    }

    /// [`Self::gradient`] near the boundary or missing samples.
    #[cold]
    fn boundary_gradient(&self, c: [usize; 3]) -> [f64; 3] {
        let v = self.volume.values;
        let at = |c: [usize; 3]| f64::from(v[self.index(c[0], c[1], c[2])]);
        let here = at(c);
        std::array::from_fn(|a| {
            let sample = |up: bool| {
                let mut n = c;
                match up {
                    true if c[a] + 1 < self.volume.dims[a] => n[a] += 1,
                    false if c[a] > 0 => n[a] -= 1,
                    _ => return None,
                }
                Some(at(n)).filter(|x| x.is_finite())
            };
            let h = self.volume.spacing[a];
            match (sample(false), sample(true)) {
                (Some(lo), Some(hi)) => (hi - lo) / (2.0 * h),
                (Some(lo), None) => (here - lo) / h,
                (None, Some(hi)) => (hi - here) / h,
                (None, None) => 0.0,
            }
        })
    }

    /// The triangles (flat vertex triples) of cell layer `k`, and the loops
    /// fanned around a centre vertex, whose number in the triangles is
    /// `CENTRE_FLAG` plus its index in the layer.
    fn layer_triangles(
        &self,
        k: usize,
        here: &[u8],
        up: &[u8],
        bases: &[RowBase],
        out: &mut Vec<u32>,
        rings: &mut Vec<Vec<u32>>,
    ) {
        let [nx, ny, _] = self.volume.dims;
        let table = cube_cases();
        let v = self.volume.values;
        let iso = self.iso;
        let mut signature = vec![0u8; nx];
        for j in 0..ny - 1 {
            // Rows of the cell row: (j, k), (j+1, k), (j, k+1), (j+1, k+1).
            let rows = [
                j + ny * k,
                j + 1 + ny * k,
                j + ny * (k + 1),
                j + 1 + ny * (k + 1),
            ];
            let row = rows.map(|r| &v[r * nx..][..nx]);
            let class = [
                &here[nx * j..][..nx],
                &here[nx * (j + 1)..][..nx],
                &up[nx * j..][..nx],
                &up[nx * (j + 1)..][..nx],
            ];
            // The classes of the four points of the cell row at i, two bits
            // each: a cell is empty when both its sides are all below or
            // all above.
            let quads = class[0]
                .iter()
                .zip(class[1])
                .zip(class[2].iter().zip(class[3]));
            for (s, ((&a, &b), (&c, &d))) in signature.iter_mut().zip(quads) {
                *s = a | b << 2 | c << 4 | d << 6;
            }
            // Cells left of the first change (right of the last) along the
            // row are empty when the row starts (ends) all below or above.
            let uniform = |s: u8| s == 0 || s == 0x55;
            let first = match uniform(signature[0]) {
                true => match first_other(&signature, signature[0]) {
                    Some(d) => d - 1,
                    None => continue,
                },
                false => 0,
            };
            let end = match uniform(signature[nx - 1]) {
                true => last_other(&signature, signature[nx - 1]).map_or(0, |d| d + 1),
                false => nx - 1,
            };
            let bx = rows.map(|r| bases[r][0]);
            let (by, bz) = (
                [bases[rows[0]][1], bases[rows[2]][1]],
                [bases[rows[0]][2], bases[rows[1]][2]],
            );
            let (mut cx, mut cy, mut cz) = ([0u32; 4], [0u32; 2], [0u32; 2]);
            for i in first..end.min(nx - 1) {
                let (left, right) = (signature[i], signature[i + 1]);
                if left == right && (left == 0 || left == 0x55) {
                    continue;
                }
                // Corners 0 (i,j,k), 3 (i,j+1,k), 4 (i,j,k+1), 7 (i,j+1,k+1)
                // on the left, 1, 2, 5, 6 on the right.
                let cls = [
                    left & 3,
                    right & 3,
                    right >> 2 & 3,
                    left >> 2 & 3,
                    left >> 4 & 3,
                    right >> 4 & 3,
                    right >> 6,
                    left >> 6,
                ];
                let case = cls
                    .iter()
                    .enumerate()
                    .fold(0usize, |c, (n, &x)| c | usize::from(x == ABOVE) << n);
                let complete = !cls.contains(&MISSING);
                let mask = match complete {
                    true => table.crossed[case],
                    false => super::cube_cases::EDGES
                        .iter()
                        .enumerate()
                        .filter(|(_, &(a, b, _))| cut(cls[a], cls[b]))
                        .map(|(e, _)| 1u16 << e)
                        .sum(),
                };
                if mask == 0 {
                    continue;
                }
                let bit = |e: usize| u32::from(mask >> e & 1);
                if complete {
                    let ids = [
                        bx[0] + cx[0],
                        bx[1] + cx[1],
                        bx[2] + cx[2],
                        bx[3] + cx[3],
                        by[0] + cy[0],
                        by[0] + cy[0] + bit(4),
                        by[1] + cy[1],
                        by[1] + cy[1] + bit(6),
                        bz[0] + cz[0],
                        bz[0] + cz[0] + bit(8),
                        bz[1] + cz[1],
                        bz[1] + cz[1] + bit(10),
                    ];
                    let c = table.cases[case];
                    let mut sub = match self.ambiguous_faces {
                        AmbiguousFaces::JoinAbove => (1 << c.ambiguous.count_ones()) - 1,
                        _ => 0usize,
                    };
                    let mut b = 0;
                    for (f, q) in FACES.iter().enumerate() {
                        if c.ambiguous >> f & 1 == 0
                            || self.ambiguous_faces != AmbiguousFaces::Decider
                        {
                            continue;
                        }
                        let val = [
                            row[0][i],
                            row[0][i + 1],
                            row[1][i + 1],
                            row[1][i],
                            row[2][i],
                            row[2][i + 1],
                            row[3][i + 1],
                            row[3][i],
                        ];
                        let d = q.map(|n| f64::from(val[n]) - iso);
                        let joined = match d[0] > 0.0 {
                            true => above_joined(d[0], d[1], d[2], d[3]),
                            false => above_joined(d[1], d[2], d[3], d[0]),
                        };
                        sub |= usize::from(joined) << b;
                        b += 1;
                    }
                    let span = table.spans[c.first as usize + sub];
                    let triangles =
                        &table.triangles[span.triangles as usize..][..span.num_triangles as usize];
                    if span.num_centres == 0 {
                        out.reserve(3 * triangles.len());
                        for t in triangles {
                            out.extend_from_slice(&t.map(|e| ids[e as usize]));
                        }
                    } else {
                        let first = CENTRE_FLAG | rings.len() as u32;
                        for &(start, len) in
                            &table.centres[span.centres as usize..][..span.num_centres as usize]
                        {
                            let ring = &table.rings[start as usize..][..len as usize];
                            rings.push(ring.iter().map(|&e| ids[e as usize]).collect());
                        }
                        for t in triangles {
                            out.extend(t.iter().map(|&e| match e < CENTRE {
                                true => ids[e as usize],
                                false => first + u32::from(e - CENTRE),
                            }));
                        }
                    }
                }
                for (n, c) in cx.iter_mut().enumerate() {
                    *c += bit(n);
                }
                cy[0] += bit(4);
                cy[1] += bit(6);
                cz[0] += bit(8);
                cz[1] += bit(10);
            }
        }
    }
}

/// The ranges of layers that parallel tasks process in order (a few
/// layers each, so classifying the layer above a task's last is cheap).
fn layer_chunks(n: usize) -> Vec<Range<usize>> {
    let size = (n / (8 * rayon::current_num_threads())).clamp(2, 16);
    (0..n).step_by(size).map(|s| s..(s + size).min(n)).collect()
}

/// Marks a centre vertex's number within its layer in pass 3.
const CENTRE_FLAG: u32 = 1 << 31;

/// The vertices of a chunk of layers, in numbering order, and their count
/// per row and edge axis.
struct Vertices {
    counts: Vec<[u32; 3]>,
    positions: Vec<[f64; 3]>,
    with_normals: bool,
    normals: Vec<[f64; 3]>,
    fields: Vec<Vec<f64>>,
}

impl Vertices {
    fn new(options: &IsosurfaceOptions<'_>) -> Self {
        Vertices {
            counts: Vec::new(),
            positions: Vec::new(),
            with_normals: options.normals,
            normals: Vec::new(),
            fields: options.fields.iter().map(|_| Vec::new()).collect(),
        }
    }
}
