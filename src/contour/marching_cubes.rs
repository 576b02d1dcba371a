//! Marching cubes on regular grids: one shared vertex per crossed grid
//! edge, faces cut consistently between neighbouring cells (asymptotic
//! decider), so the isosurface of a level set that stays inside the grid
//! is closed, edge-manifold and consistently oriented.
//!
//! The work runs in three passes in the manner of flying edges (Schroeder,
//! Maynard and Geveci 2015), each parallel over z-layers: count the
//! crossed edges of every grid row, give each row its range of vertex
//! numbers by a prefix sum and compute the vertices, then triangulate the
//! cells with vertex numbers found by running counters along the rows.
//! Memory beyond the input is three counters per grid row plus the output,
//! and the result is the same for every thread count.

use rayon::prelude::*;

use super::cube_cases::{cube_cases, CENTRE, FACES};
use super::decider::above_joined;
use crate::grid::{check_geometry, Grid};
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
    };
    crate::parallel::install(|| c.run(options))?
}

/// The volume and level being contoured.
struct Contour<'a> {
    volume: Volume<'a>,
    iso: f64,
    threshold: Threshold,
    ambiguous_faces: AmbiguousFaces,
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

    /// The class of a sample: below (0), [`ABOVE`] or [`MISSING`].
    #[inline]
    fn class(self, v: f32) -> u8 {
        let above = if self.inclusive {
            v >= self.t
        } else {
            v > self.t
        };
        if v.is_finite() {
            u8::from(above)
        } else {
            MISSING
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
        // Pass 1: crossed edges per row, then their vertex numbers.
        let counts: Vec<[u32; 3]> = (0..nz)
            .into_par_iter()
            .flat_map_iter(|k| self.layer_counts(k))
            .collect();
        let mut bases: Vec<RowBase> = Vec::with_capacity(counts.len() + 1);
        let mut total = 0u64;
        for c in &counts {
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
        let layer_start = |k: usize| match k {
            _ if k == nz => n,
            _ => bases[k * ny][0] as usize,
        };
        let bounds: Vec<usize> = (0..=nz).map(layer_start).collect();

        // Pass 2: vertices, layer by layer into disjoint slices.
        let mut positions = vec![[0.0; 3]; n];
        let mut normals = vec![[0.0; 3]; if options.normals { n } else { 0 }];
        let mut fields: Vec<Vec<f64>> = options.fields.iter().map(|_| vec![0.0; n]).collect();
        {
            let pos = split(&mut positions, &bounds);
            let mut nrm = match options.normals {
                true => split(&mut normals, &bounds).into_iter().map(Some).collect(),
                false => (0..nz).map(|_| None).collect::<Vec<_>>(),
            };
            let mut per_field: Vec<Vec<&mut [f64]>> =
                fields.iter_mut().map(|f| split(f, &bounds)).collect();
            let layers: Vec<Layer> = pos
                .into_iter()
                .enumerate()
                .map(|(k, positions)| Layer {
                    k,
                    positions,
                    normals: nrm[k].take(),
                    fields: per_field
                        .iter_mut()
                        .map(|f| std::mem::take(&mut f[k]))
                        .collect(),
                })
                .collect();
            layers
                .into_par_iter()
                .for_each(|layer| self.layer_vertices(layer, options.fields));
        }

        // Pass 3: triangles, cell layer by cell layer; centre vertices of
        // the rare loops that need one are numbered after the edge
        // vertices, layer by layer.
        let layers: Vec<(Vec<u32>, Vec<Vec<u32>>)> = (0..nz - 1)
            .into_par_iter()
            .map(|k| self.layer_triangles(k, &bases))
            .collect();
        let mut indices = Vec::with_capacity(layers.iter().map(|l| l.0.len()).sum());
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
        let offsets = (0..=indices.len() / 3).map(|f| 3 * f).collect();
        let mut mesh = SurfaceMesh::from_parts(positions, offsets, indices)?;
        if options.normals {
            mesh = mesh.with_normals(normals)?;
        }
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

    /// The classes of grid layer `k` (empty past the last layer).
    fn classes(&self, k: usize) -> Vec<u8> {
        let [nx, ny, nz] = self.volume.dims;
        if k >= nz {
            return Vec::new();
        }
        let layer = &self.volume.values[nx * ny * k..][..nx * ny];
        layer.iter().map(|&v| self.threshold.class(v)).collect()
    }

    /// Crossed x-, y- and z-edges starting on each row of layer `k`.
    fn layer_counts(&self, k: usize) -> Vec<[u32; 3]> {
        let [nx, ny, _] = self.volume.dims;
        let (here, up) = (self.classes(k), self.classes(k + 1));
        let count =
            |a: &[u8], b: &[u8]| a.iter().zip(b).filter(|&(&a, &b)| cut(a, b)).count() as u32;
        (0..ny)
            .map(|j| {
                let row = &here[nx * j..][..nx];
                let x = count(row, &row[1..]);
                let y = match j + 1 < ny {
                    true => count(row, &here[nx * (j + 1)..][..nx]),
                    false => 0,
                };
                let z = match up.is_empty() {
                    true => 0,
                    false => count(row, &up[nx * j..][..nx]),
                };
                [x, y, z]
            })
            .collect()
    }

    /// Fills the vertices of grid layer `k`: rows by j, each row's x-, y-,
    /// z-edge crossings by i (the numbering of pass 1).
    fn layer_vertices(&self, mut layer: Layer<'_>, fields: &[(&str, &[f32])]) {
        let [nx, ny, nz] = self.volume.dims;
        let k = layer.k;
        let stride = [1, nx, nx * ny];
        let v = self.volume.values;
        let (here, up) = (self.classes(k), self.classes(k + 1));
        let mut at = 0;
        for j in 0..ny {
            let row = &here[nx * j..][..nx];
            for axis in 0..3 {
                let other = match axis {
                    0 => &row[1..],
                    1 if j + 1 < ny => &here[nx * (j + 1)..][..nx],
                    2 if k + 1 < nz => &up[nx * j..][..nx],
                    _ => continue,
                };
                let crossed = row.iter().zip(other).enumerate();
                for (i, _) in crossed.filter(|(_, (&a, &b))| cut(a, b)) {
                    let p = self.index(i, j, k);
                    let q = p + stride[axis];
                    let (a, b) = (v[p], v[q]);
                    let t = (self.iso - f64::from(a)) / (f64::from(b) - f64::from(a));
                    let mut x = [i as f64, j as f64, k as f64];
                    x[axis] += t;
                    layer.positions[at] = std::array::from_fn(|d| {
                        self.volume.origin[d] + self.volume.spacing[d] * x[d]
                    });
                    if let Some(normals) = layer.normals.as_deref_mut() {
                        let (gp, gq) = (self.gradient([i, j, k]), {
                            let mut c = [i, j, k];
                            c[axis] += 1;
                            self.gradient(c)
                        });
                        let g: [f64; 3] = std::array::from_fn(|d| gp[d] + t * (gq[d] - gp[d]));
                        let len = crate::vec3::dot(g, g).sqrt();
                        normals[at] = match len > 0.0 {
                            true => g.map(|c| -c / len),
                            false => [0.0; 3],
                        };
                    }
                    for (out, (_, f)) in layer.fields.iter_mut().zip(fields) {
                        let (fa, fb) = (f64::from(f[p]), f64::from(f[q]));
                        out[at] = fa + t * (fb - fa);
                    }
                    at += 1;
                }
            }
        }
        debug_assert_eq!(at, layer.positions.len());
    }

    /// The central-difference gradient at grid point `c` (per world unit),
    /// one-sided where a neighbour is outside the grid or missing, zero
    /// along an axis with no usable neighbour.
    fn gradient(&self, c: [usize; 3]) -> [f64; 3] {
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
    fn layer_triangles(&self, k: usize, bases: &[RowBase]) -> (Vec<u32>, Vec<Vec<u32>>) {
        let [nx, ny, _] = self.volume.dims;
        let table = cube_cases();
        let v = self.volume.values;
        let iso = self.iso;
        let (here, up) = (self.classes(k), self.classes(k + 1));
        let mut signature = vec![0u8; nx];
        let (mut out, mut rings) = (Vec::new(), Vec::<Vec<u32>>::new());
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
            for (i, s) in signature.iter_mut().enumerate() {
                *s = class[0][i] | class[1][i] << 2 | class[2][i] << 4 | class[3][i] << 6;
            }
            let bx = rows.map(|r| bases[r][0]);
            let (by, bz) = (
                [bases[rows[0]][1], bases[rows[2]][1]],
                [bases[rows[0]][2], bases[rows[1]][2]],
            );
            let (mut cx, mut cy, mut cz) = ([0u32; 4], [0u32; 2], [0u32; 2]);
            for i in 0..nx - 1 {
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
                        for t in triangles {
                            out.extend(t.iter().map(|&e| ids[e as usize]));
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
        (out, rings)
    }
}

/// Marks a centre vertex's number within its layer in pass 3.
const CENTRE_FLAG: u32 = 1 << 31;

/// The output slices of one grid layer.
struct Layer<'a> {
    k: usize,
    positions: &'a mut [[f64; 3]],
    normals: Option<&'a mut [[f64; 3]]>,
    fields: Vec<&'a mut [f64]>,
}

/// `v` cut at the ascending `bounds` (first 0, last `v.len()`).
fn split<'a, T>(mut v: &'a mut [T], bounds: &[usize]) -> Vec<&'a mut [T]> {
    let mut out = Vec::with_capacity(bounds.len().saturating_sub(1));
    for w in bounds.windows(2) {
        let (head, tail) = std::mem::take(&mut v).split_at_mut(w[1] - w[0]);
        out.push(head);
        v = tail;
    }
    out
}
