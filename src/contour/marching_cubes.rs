//! Marching cubes on regular grids: one shared vertex per crossed grid
//! edge, faces cut consistently between neighbouring cells (asymptotic
//! decider), so the isosurface of a level set that stays inside the grid
//! is closed, edge-manifold and consistently oriented.
//!
//! The work runs in two passes in the manner of flying edges (Schroeder,
//! Maynard and Geveci 2015), each parallel over chunks of z-layers. Pass 1
//! classifies the samples against iso one layer at a time into 64-bit
//! words of above and missing bits (two layers per task, AVX2 or SSE2
//! compares), finds the crossed edges and the non-empty cells a word at a
//! time, and keeps them as lists: each crossed edge's x position, each
//! non-empty cell's crossed edges and triangulation (ambiguous faces
//! resolved there), with counts per row. A prefix sum gives each row's
//! first vertex number and each chunk's first triangle. Pass 2 needs no
//! classification: it computes the listed vertices and writes the
//! triangles straight into the output, finding vertex numbers by running
//! counters along the rows. Memory beyond the input and output is
//! proportional to the output (a few bytes per vertex and cell) plus three
//! counters per grid row, and the result is the same for every thread
//! count.

use crate::attributes::NamedArray;
use std::mem::MaybeUninit;
use std::ops::Range;

use rayon::prelude::*;

use super::cube_cases::{cube_cases, CENTRE, EDGES, FACES};
use super::decider::above_joined;
use super::layer_bits::{cuts_between, nonempty_cells, x_cuts, LayerBits, Threshold};
use crate::grid::{check_geometry, Grid};
use crate::memory::buffer;
use crate::progress::{Callback, Progress};
use crate::surface::SurfaceMesh;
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
/// crack-free; they differ in which corners the surface connects and, for
/// [`AmbiguousFaces::Vtk`], in how loops are split into triangles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AmbiguousFaces {
    /// The asymptotic decider: join the above corners when the bilinear
    /// interpolant's saddle is above iso (the topology of the trilinear
    /// field on the face). The default.
    #[default]
    Decider,
    /// Always join the two above corners.
    JoinAbove,
    /// Always separate the two above corners: the connectivity of VTK's
    /// case table, triangulated Tessera's way (edge-manifold).
    SeparateAbove,
    /// VTK's surface, triangle for triangle (vtkFlyingEdges3D,
    /// vtkMarchingCubes and vtkSynchronizedTemplates3D share its case
    /// table): a sample at or above iso is above (VTK's `>=`, where the
    /// other rules use `>`), every ambiguous face separates the above
    /// corners, and each case is triangulated as VTK 9.1 does, as measured
    /// (see `vtk_cube_cases`). The triangles are VTK's up to their order;
    /// where a sample equals iso some have zero area, as in
    /// vtkFlyingEdges3D (vtkMarchingCubes drops those). No centre vertices
    /// are added. VTK's diagonals are not coordinated between neighbouring
    /// cells, so edge-manifoldness is not promised, though no field tested
    /// (random and real) has given an edge more than two triangles.
    Vtk,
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
/// below (above with [`AmbiguousFaces::Vtk`]), so the surface passes
/// through it (its crossings coincide there and the triangles around it
/// may have zero area, but the mesh stays manifold, except that
/// `AmbiguousFaces::Vtk` gives VTK's triangles as they are). Vertices are numbered by grid row (k, then j) and within a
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
    marching_cubes_with_progress(volume, iso, options, None)
}

/// [`marching_cubes`], reporting to `progress` (see [`crate::progress`])
/// the fraction of its two passes over chunks of layers done; when it asks
/// to cancel, the work stops and the call fails with `Cancelled`.
pub fn marching_cubes_with_progress<'a>(
    volume: impl Into<Volume<'a>>,
    iso: f64,
    options: &IsosurfaceOptions<'_>,
    progress: Option<Callback<'_>>,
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
        threshold: match options.ambiguous_faces {
            AmbiguousFaces::Vtk => Threshold::at_least(iso),
            _ => Threshold::new(iso),
        },
        ambiguous_faces: options.ambiguous_faces,
        spacing: unit_spacing(volume.spacing),
        half_inv_spacing: unit_spacing(volume.spacing).map(|h| 0.5 / h),
    };
    crate::parallel::install(|| c.run(options, progress))?
}

/// The volume and level being contoured.
struct Contour<'a> {
    volume: Volume<'a>,
    iso: f64,
    threshold: Threshold,
    ambiguous_faces: AmbiguousFaces,
    /// The spacing times the power of two that brings its largest
    /// component into [1, 2): gradients in these units have the world
    /// gradient's direction (all the normals need) without overflowing for
    /// a spacing of 1e-310 or underflowing for one of 1e300.
    spacing: [f64; 3],
    /// 1 / (2 · spacing), for central differences.
    half_inv_spacing: [f64; 3],
}

/// `spacing` rescaled by the power of two that brings its largest
/// component into [1, 2).
fn unit_spacing(spacing: [f64; 3]) -> [f64; 3] {
    let k = crate::pow2::normalising(crate::vec3::norm_inf(spacing));
    crate::pow2::ldexp3(spacing, k)
}

/// Whether the edge between two corner classes (above 1, missing 2)
/// crosses the level: both present and on different sides.
#[inline]
fn cut(a: u8, b: u8) -> bool {
    a ^ b == 1
}

/// The case bits (corner n: bit n) of a cell from its corner rows' bit
/// pairs (bit 0 at i, bit 1 at i + 1, no other bits) in the order (j, k), (j+1, k),
/// (j, k+1), (j+1, k+1): corners 0, 1 | 3, 2 | 4, 5 | 7, 6.
#[inline]
fn corner_bits(p: [u8; 4]) -> u8 {
    p[0] | (p[1] & 1) << 3 | (p[1] >> 1) << 2 | p[2] << 4 | (p[3] & 1) << 7 | (p[3] >> 1) << 6
}

/// Vertex numbering of one grid row: where its x-, y- and z-edge vertices
/// start.
type RowBase = [u32; 3];

impl Contour<'_> {
    fn run(
        &self,
        options: &IsosurfaceOptions<'_>,
        progress: Option<Callback<'_>>,
    ) -> Result<SurfaceMesh> {
        let [nx, ny, nz] = self.volume.dims;
        if nx < 2 || ny < 2 || nz < 2 {
            // No cells.
            Progress::new(1, progress).advance(1)?;
            return SurfaceMesh::from_parts(Vec::new(), vec![0], Vec::new());
        }
        // Pass 1, in parallel over chunks of layers: the crossed edges of
        // every row and the non-empty cells, triangulated; then each row's
        // first vertex numbers.
        let chunks = layer_chunks(nz);
        // One unit per chunk and pass.
        let progress = Progress::new(2 * chunks.len() as u64, progress);
        let scans: Vec<ChunkScan> = chunks
            .par_iter()
            .map(|range| {
                let scan = self.scan_chunk(range);
                progress.advance(1).map(|()| scan)
            })
            .collect::<Result<_>>()?;
        let mut bases: Vec<RowBase> = Vec::with_capacity(ny * nz);
        let mut total = 0u64;
        for c in scans.iter().flat_map(|s| &s.row_counts) {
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
        let rows_per_chunk = chunks[0].len() * ny;
        let chunk_triangles: Vec<usize> = scans.iter().map(|s| s.triangles).collect();
        // Each chunk's vertices are a contiguous run of numbers.
        let ends: Vec<usize> = (1..chunks.len())
            .map(|c| bases[c * rows_per_chunk][0] as usize)
            .chain([n])
            .collect();

        // Pass 2: each chunk writes its vertices and triangles in place;
        // centre vertices of the rare loops that need one are numbered after
        // the edge vertices, chunk by chunk.
        let num_indices = 3 * chunk_triangles.iter().sum::<usize>();
        let index_ends: Vec<usize> = chunk_triangles
            .iter()
            .scan(0, |end, &t| {
                *end += 3 * t;
                Some(*end)
            })
            .collect();
        let mut positions = buffer(n, "isosurface values")?;
        let mut normals = buffer(if options.normals { n } else { 0 }, "isosurface normals")?;
        let mut indices = buffer(num_indices, "isosurface indices")?;
        let mut fields = options
            .fields
            .iter()
            .map(|_| buffer(n, "isosurface field values"))
            .collect::<Result<Vec<Vec<f64>>>>()?;
        let mut sinks: Vec<VertexSink> = split_spare(&mut positions, &ends)
            .into_iter()
            .zip(split_spare(&mut indices, &index_ends))
            .map(|(positions, triangles)| VertexSink {
                positions,
                normals: &mut [],
                fields: Vec::new(),
                len: 0,
                triangles,
                num_indices: 0,
            })
            .collect();
        if options.normals {
            for (sink, part) in sinks.iter_mut().zip(split_spare(&mut normals, &ends)) {
                sink.normals = part;
            }
        }
        for field in &mut fields {
            for (sink, part) in sinks.iter_mut().zip(split_spare(field, &ends)) {
                sink.fields.push(part);
            }
        }
        let rings: Vec<Vec<Vec<u32>>> = sinks
            .into_par_iter()
            .zip(&chunks)
            .zip(&scans)
            .map(|((mut sink, range), scan)| {
                let rings = self.emit_chunk(range, scan, &bases, options.fields, &mut sink);
                assert_eq!(sink.len, sink.positions.len(), "vertices as counted");
                assert_eq!(
                    sink.num_indices,
                    sink.triangles.len(),
                    "triangles as counted"
                );
                progress.advance(1).map(|()| rings)
            })
            .collect::<Result<_>>()?;
        // SAFETY: the chunks' parts partition the first n (num_indices)
        // spare slots of each buffer, and every chunk wrote all of its parts
        // (asserted).
        unsafe {
            positions.set_len(n);
            if options.normals {
                normals.set_len(n);
            }
            for f in &mut fields {
                f.set_len(n);
            }
            indices.set_len(num_indices);
        }
        let mut first_centre = n;
        for (c, chunk_rings) in rings.iter().enumerate() {
            if !chunk_rings.is_empty() {
                let start = index_ends[c] - 3 * chunk_triangles[c];
                for v in &mut indices[start..index_ends[c]] {
                    if *v & CENTRE_FLAG != 0 {
                        *v = (first_centre + (*v & !CENTRE_FLAG) as usize) as u32;
                    }
                }
            }
            first_centre += chunk_rings.len();
        }
        if first_centre >= CENTRE_FLAG as usize {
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
        for ring in rings.iter().flatten() {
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
        drop((rings, scans));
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

    /// The bits of grid layer `k` into `out` (empty past the last layer).
    fn classify_layer(&self, k: usize, out: &mut LayerBits) {
        let [nx, ny, nz] = self.volume.dims;
        let layer = match k < nz {
            true => &self.volume.values[nx * ny * k..][..nx * ny],
            false => &[],
        };
        out.classify(self.threshold, layer, nx);
    }

    /// Calls `f(k, here, up)` for the layers of `range` in order, with the
    /// bits of layers k and k + 1 (empty past the last): each layer is
    /// classified once per range.
    fn for_layers(&self, range: Range<usize>, mut f: impl FnMut(usize, &LayerBits, &LayerBits)) {
        let (mut here, mut up) = (LayerBits::default(), LayerBits::default());
        self.classify_layer(range.start, &mut here);
        for k in range {
            self.classify_layer(k + 1, &mut up);
            f(k, &here, &up);
            std::mem::swap(&mut here, &mut up);
        }
    }

    /// The words of crossed `axis` edges from grid row `j` of a layer
    /// (`here`, `up` the layer above, empty past the grid); `None` past the
    /// grid.
    #[inline]
    fn edge_cuts<'c>(
        &self,
        axis: usize,
        j: usize,
        here: &'c LayerBits,
        up: &'c LayerBits,
    ) -> Option<impl Iterator<Item = u64> + 'c> {
        let [nx, ny, _] = self.volume.dims;
        let row = here.row(j);
        let other = match axis {
            0 => None,
            1 if j + 1 < ny => Some(here.row(j + 1)),
            2 if !up.is_empty() => Some(up.row(j)),
            _ => return None,
        };
        Some((0..here.words).map(move |w| match other {
            None => x_cuts(row, nx, w),
            Some(o) => cuts_between(row, o, w),
        }))
    }

    /// Pass 1 over a chunk of grid layers: its crossed edges and
    /// non-empty cells.
    fn scan_chunk(&self, range: &Range<usize>) -> ChunkScan {
        let mut scan = ChunkScan::default();
        self.for_layers(range.clone(), |k, here, up| {
            self.scan_edges(here, up, &mut scan);
            if !up.is_empty() {
                self.scan_cells(k, here, up, &mut scan);
            }
        });
        scan
    }

    /// Appends the crossed edges of a grid layer's rows to `scan`: their
    /// x positions, per row x-, y-, then z-edges, with their counts.
    fn scan_edges(&self, here: &LayerBits, up: &LayerBits, scan: &mut ChunkScan) {
        let ny = self.volume.dims[1];
        for j in 0..ny {
            let mut counts = [0; 3];
            for (axis, count) in counts.iter_mut().enumerate() {
                let Some(cuts) = self.edge_cuts(axis, j, here, up) else {
                    continue;
                };
                let before = scan.edges.len();
                for (w, mut m) in cuts.enumerate() {
                    while m != 0 {
                        scan.edges.push((64 * w) as u32 + m.trailing_zeros());
                        m &= m - 1;
                    }
                }
                *count = (scan.edges.len() - before) as u32;
            }
            scan.row_counts.push(counts);
        }
    }

    /// Appends the non-empty cells of cell layer `k` to `scan`, cell row by
    /// cell row, with their crossed edges and triangulation, and counts
    /// their triangles.
    fn scan_cells(&self, k: usize, here: &LayerBits, up: &LayerBits, scan: &mut ChunkScan) {
        let ny = self.volume.dims[1];
        let table = cube_cases();
        for j in 0..ny - 1 {
            let row = self.cell_row(j, k, here, up);
            let before = scan.cells.len();
            self.for_each_cell(&row, |i, case, gone| {
                let cell = match gone {
                    0 => {
                        let span = self.span(case, row.rows, i);
                        scan.triangles += usize::from(table.spans[span].num_triangles);
                        Cell {
                            crossed: table.crossed[case],
                            span: span as u16,
                        }
                    }
                    _ => {
                        let class = |n: usize| (case >> n & 1) as u8 | (gone >> n & 1) << 1;
                        Cell {
                            crossed: EDGES
                                .iter()
                                .enumerate()
                                .filter(|(_, &(a, b, _))| cut(class(a), class(b)))
                                .map(|(e, _)| 1u16 << e)
                                .sum(),
                            span: NO_SPAN,
                        }
                    }
                };
                scan.cells.push(cell);
            });
            scan.cells_per_row.push((scan.cells.len() - before) as u32);
        }
    }

    /// Pass 2 over a chunk of grid layers: the vertices and triangles that
    /// pass 1 found into `sink`; returns the loops that get a centre vertex.
    fn emit_chunk(
        &self,
        range: &Range<usize>,
        scan: &ChunkScan,
        bases: &[RowBase],
        fields: &[(&str, &[f32])],
        sink: &mut VertexSink,
    ) -> Vec<Vec<u32>> {
        let [nx, ny, nz] = self.volume.dims;
        let mut rings = Vec::new();
        let (mut edges, mut counts) = (scan.edges.iter(), scan.row_counts.iter());
        let (mut cells, mut per_row) = (scan.cells.as_slice(), scan.cells_per_row.iter());
        for k in range.clone() {
            for j in 0..ny {
                let c = counts.next().expect("a count per row");
                let start = nx * (j + ny * k);
                for (axis, &n) in c.iter().enumerate() {
                    for &i in edges.by_ref().take(n as usize) {
                        self.vertex(start, [i as usize, j, k], axis, fields, sink);
                    }
                }
            }
            if k + 1 < nz {
                for j in 0..ny - 1 {
                    let n = *per_row.next().expect("a count per cell row") as usize;
                    let (row, rest) = cells.split_at(n);
                    cells = rest;
                    self.cell_row_triangles(j, k, row, bases, sink, &mut rings);
                }
            }
        }
        rings
    }

    /// Writes the vertex of the `axis` edge from grid point `c` (sample
    /// index `start + c[0]`) to `out`.
    #[inline]
    fn vertex(
        &self,
        start: usize,
        c: [usize; 3],
        axis: usize,
        fields: &[(&str, &[f32])],
        out: &mut VertexSink,
    ) {
        let [nx, ny, _] = self.volume.dims;
        let v = self.volume.values;
        let [i, j, k] = c;
        let p = start + i;
        let q = p + [1, nx, nx * ny][axis];
        let (a, b) = (f64::from(v[p]), f64::from(v[q]));
        let t = (self.iso - a) / (b - a);
        let [ox, oy, oz] = self.volume.origin;
        let [hx, hy, hz] = self.volume.spacing;
        let (x, y, z) = (ox + hx * i as f64, oy + hy * j as f64, oz + hz * k as f64);
        let at = out.len;
        out.positions[at].write(match axis {
            0 => [x + hx * t, y, z],
            1 => [x, y + hy * t, z],
            _ => [x, y, z + hz * t],
        });
        if !out.normals.is_empty() {
            let gp = self.gradient(p, c);
            let mut d = c;
            d[axis] += 1;
            let gq = self.gradient(q, d);
            let g: [f64; 3] = std::array::from_fn(|d| gp[d] + t * (gq[d] - gp[d]));
            // Rescaled so that the squared length can neither overflow
            // nor underflow, whatever the anisotropy and the values.
            let largest = crate::vec3::norm_inf(g);
            out.normals[at].write(match largest > 0.0 {
                true => {
                    let g = crate::pow2::ldexp3(g, crate::pow2::normalising(largest));
                    let scale = -1.0 / crate::vec3::dot(g, g).sqrt();
                    g.map(|c| c * scale)
                }
                false => [0.0; 3],
            });
        }
        for (values, (_, f)) in out.fields.iter_mut().zip(fields) {
            let (fa, fb) = (f64::from(f[p]), f64::from(f[q]));
            values[at].write(fa + t * (fb - fa));
        }
        out.len += 1;
    }

    /// The central-difference gradient at grid point `c` (sample index `p`,
    /// per unit of the rescaled `spacing`: the world gradient's direction),
    /// one-sided where a neighbour is outside the grid or
    /// missing, zero along an axis with no usable neighbour.
    #[inline(always)]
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
            let h = self.spacing[a];
            match (sample(false), sample(true)) {
                (Some(lo), Some(hi)) => (hi - lo) / (2.0 * h),
                (Some(lo), None) => (here - lo) / h,
                (None, Some(hi)) => (hi - here) / h,
                (None, None) => 0.0,
            }
        })
    }

    /// The bits of cell row `j` of cell layer `k` (grid layers `here`,
    /// `up`).
    fn cell_row<'b>(
        &self,
        j: usize,
        k: usize,
        here: &'b LayerBits,
        up: &'b LayerBits,
    ) -> CellRow<'b> {
        let ny = self.volume.dims[1];
        let bits = [here.row(j), here.row(j + 1), up.row(j), up.row(j + 1)];
        let missing = bits.map(|b| b.1);
        CellRow {
            rows: [
                j + ny * k,
                j + 1 + ny * k,
                j + ny * (k + 1),
                j + 1 + ny * (k + 1),
            ],
            above: bits.map(|b| b.0),
            missing,
            complete: missing.iter().all(|m| m.iter().all(|&w| w == 0)),
        }
    }

    /// Calls `f(i, case, gone)` for each non-empty cell of a cell row in
    /// order, with its case bits (corner n above: bit n) and missing
    /// corners.
    #[inline(always)]
    fn for_each_cell(&self, row: &CellRow, mut f: impl FnMut(usize, usize, u8)) {
        let nx = self.volume.dims[0];
        for w in 0..row.above[0].len() {
            let mut cells = nonempty_cells(row.above, nx, w);
            if cells == 0 {
                continue;
            }
            // Words w and w + 1 of each row: bits b and b + 1 are a cell's
            // corners along x.
            let window =
                |r: &[u64]| u128::from(r[w]) | u128::from(r.get(w + 1).map_or(0, |&x| x)) << 64;
            let pairs = |rows: [u128; 4], b: u32| corner_bits(rows.map(|x| (x >> b) as u8 & 3));
            let above = row.above.map(window);
            let missing = match row.complete {
                true => [0; 4],
                false => row.missing.map(window),
            };
            while cells != 0 {
                let b = cells.trailing_zeros();
                f(
                    64 * w + b as usize,
                    usize::from(pairs(above, b)),
                    pairs(missing, b),
                );
                cells &= cells - 1;
            }
        }
    }

    /// The triangulation of complete cell `i` of case `case` in a cell row
    /// (grid rows `rows`), its ambiguous faces resolved: an index into the
    /// table's spans.
    #[inline(always)]
    fn span(&self, case: usize, rows: [usize; 4], i: usize) -> usize {
        let c = cube_cases().cases[case];
        let sub = match self.ambiguous_faces {
            AmbiguousFaces::Vtk => return usize::from(c.vtk),
            _ if c.ambiguous == 0 => 0,
            AmbiguousFaces::JoinAbove => (1 << c.ambiguous.count_ones()) - 1,
            AmbiguousFaces::SeparateAbove => 0,
            AmbiguousFaces::Decider => self.decide(c.ambiguous, rows, i),
        };
        c.first as usize + sub
    }

    /// Writes the triangles (flat vertex triples) of the non-empty `cells`
    /// of cell row `j` of cell layer `k` to `out`, and appends the loops
    /// fanned around a centre vertex to `rings`; a centre's number in the
    /// triangles is `CENTRE_FLAG` plus its index in `rings`.
    fn cell_row_triangles(
        &self,
        j: usize,
        k: usize,
        cells: &[Cell],
        bases: &[RowBase],
        out: &mut VertexSink,
        rings: &mut Vec<Vec<u32>>,
    ) {
        let ny = self.volume.dims[1];
        let table = cube_cases();
        // Rows of the cell row: (j, k), (j+1, k), (j, k+1), (j+1, k+1).
        let rows = [
            j + ny * k,
            j + 1 + ny * k,
            j + ny * (k + 1),
            j + 1 + ny * (k + 1),
        ];
        let bx = rows.map(|r| bases[r][0]);
        let (by, bz) = (
            [bases[rows[0]][1], bases[rows[2]][1]],
            [bases[rows[0]][2], bases[rows[1]][2]],
        );
        // Vertex numbers of the row's crossed edges so far; empty cells
        // have none, so skipping them leaves the counters right.
        let (mut cx, mut cy, mut cz) = ([0u32; 4], [0u32; 2], [0u32; 2]);
        for cell in cells {
            let mask = cell.crossed;
            let bit = |e: usize| u32::from(mask >> e & 1);
            if cell.span != NO_SPAN {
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
                let span = table.spans[cell.span as usize];
                let triangles =
                    &table.triangles[span.triangles as usize..][..span.num_triangles as usize];
                let first = CENTRE_FLAG | rings.len() as u32;
                if span.num_centres != 0 {
                    for &(start, len) in
                        &table.centres[span.centres as usize..][..span.num_centres as usize]
                    {
                        let ring = &table.rings[start as usize..][..len as usize];
                        rings.push(ring.iter().map(|&e| ids[e as usize]).collect());
                    }
                }
                for &e in triangles.iter().flatten() {
                    out.triangles[out.num_indices].write(match e < CENTRE {
                        true => ids[e as usize],
                        false => first + u32::from(e - CENTRE),
                    });
                    out.num_indices += 1;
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

    /// The sub-case of a cell with ambiguous faces `ambiguous` (bit f for
    /// face f): bit b set where the asymptotic decider joins the above
    /// corners of the b-th ambiguous face. `rows` are the cell row's grid
    /// rows as in [`Self::layer_triangles`], `i` the cell.
    #[cold]
    fn decide(&self, ambiguous: u8, rows: [usize; 4], i: usize) -> usize {
        let nx = self.volume.dims[0];
        let at =
            |r: usize, di: usize| f64::from(self.volume.values[rows[r] * nx + i + di]) - self.iso;
        // Corner values relative to iso, in corner order.
        let d = [
            at(0, 0),
            at(0, 1),
            at(1, 1),
            at(1, 0),
            at(2, 0),
            at(2, 1),
            at(3, 1),
            at(3, 0),
        ];
        let (mut sub, mut b, mut faces) = (0, 0, ambiguous);
        while faces != 0 {
            let q = FACES[faces.trailing_zeros() as usize].map(|n| d[n]);
            let joined = match q[0] > 0.0 {
                true => above_joined(q[0], q[1], q[2], q[3]),
                false => above_joined(q[1], q[2], q[3], q[0]),
            };
            sub |= usize::from(joined) << b;
            b += 1;
            faces &= faces - 1;
        }
        sub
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

/// Where a chunk of layers writes its output: its parts of the output
/// buffers (positions, normals if computed, fields; triangles) and how
/// much of them it wrote.
struct VertexSink<'a> {
    positions: &'a mut [MaybeUninit<[f64; 3]>],
    normals: &'a mut [MaybeUninit<[f64; 3]>],
    fields: Vec<&'a mut [MaybeUninit<f64>]>,
    len: usize,
    triangles: &'a mut [MaybeUninit<u32>],
    num_indices: usize,
}

/// What pass 1 found in a chunk of layers, in output order.
#[derive(Default)]
struct ChunkScan {
    /// Crossed edges by the x position of their lower end: rows by layer
    /// and j, each row's x-, y-, then z-edges.
    edges: Vec<u32>,
    /// The number of crossed x-, y-, z-edges of each row.
    row_counts: Vec<[u32; 3]>,
    /// Non-empty cells, by cell row and i.
    cells: Vec<Cell>,
    /// The number of cells of each cell row.
    cells_per_row: Vec<u32>,
    /// The triangles of all cells.
    triangles: usize,
}

/// A non-empty cell of a cell row.
#[derive(Clone, Copy)]
struct Cell {
    /// Bit e: cell edge e is crossed.
    crossed: u16,
    /// Index of its triangulation in the table's spans, or [`NO_SPAN`] for
    /// a cell with a missing corner (skipped).
    span: u16,
}

const NO_SPAN: u16 = u16::MAX;

/// The bits of a cell row's four grid rows (j, k), (j+1, k), (j, k+1),
/// (j+1, k+1), their row numbers, and whether none is missing a sample.
struct CellRow<'b> {
    rows: [usize; 4],
    above: [&'b [u64]; 4],
    missing: [&'b [u64]; 4],
    complete: bool,
}

/// The spare capacity of `v` up to `ends.last()`, split at `ends`.
fn split_spare<'a, T>(v: &'a mut Vec<T>, ends: &[usize]) -> Vec<&'a mut [MaybeUninit<T>]> {
    let mut rest = &mut v.spare_capacity_mut()[..*ends.last().unwrap_or(&0)];
    let mut start = 0;
    ends.iter()
        .map(|&end| {
            let (part, tail) = std::mem::take(&mut rest).split_at_mut(end - start);
            rest = tail;
            start = end;
            part
        })
        .collect()
}
