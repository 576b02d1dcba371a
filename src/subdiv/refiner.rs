//! The refiner: a base mesh's topology refined into levels, once, and the
//! options, tags and checks (level count, 32-bit indices, memory) it takes.

use super::catmark::{Interpolate, Step};
use super::quad_split::{self, ChildFaces};
use super::topology::{self, Level, Rows, VertexRings, INFINITELY_SHARP};
use super::{tri_split, Creasing, LoopWeights, TriangleRule};
use crate::progress::{Callback, Progress};
use std::sync::{Mutex, OnceLock};

use crate::surface::SurfaceMesh;
use crate::{Error, Result};

/// How boundaries are interpolated (OpenSubdiv's
/// `VtxBoundaryInterpolation`). Boundary edges are infinitely sharp under
/// all three; edge-only and edge-and-corner differ at a corner with one
/// face and two edges.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Boundary {
    /// A valence-2 corner follows the crease rule (1/8, 3/4, 1/8) and the
    /// boundary curve is a smooth cubic B-spline through it.
    #[default]
    EdgeOnly,
    /// A valence-2 corner is infinitely sharp: it stays where it is.
    EdgeAndCorner,
    /// No boundary surface (`VTX_BOUNDARY_NONE`): every face at a vertex
    /// on a boundary edge not tagged infinitely sharp becomes a hole, which
    /// still shapes its neighbours but is not output.
    None,
}

/// Catmull–Clark options; the defaults are OpenSubdiv's regression
/// defaults (edge-only boundaries, uniform creasing, `TRI_SUB_CATMARK`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CatmarkOptions {
    pub boundary: Boundary,
    pub triangles: TriangleRule,
    pub creasing: Creasing,
}

/// Loop options; the defaults are OpenSubdiv's regression defaults
/// (edge-only boundaries, uniform creasing) with Loop's original weights.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LoopOptions {
    pub boundary: Boundary,
    pub creasing: Creasing,
    pub weights: LoopWeights,
}

/// The scheme of a refiner, with the options interpolation needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scheme {
    Catmark(TriangleRule),
    Loop(LoopWeights),
}

/// Sharpness tags of a base mesh: edges given by their two vertices
/// (sharpness ≥ 0, [`INFINITELY_SHARP`] and above infinitely sharp,
/// fractional values allowed), vertices (corners), and hole faces.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tags {
    pub creases: Vec<([u32; 2], f32)>,
    pub corners: Vec<(u32, f32)>,
    pub holes: Vec<u32>,
}

/// A uniformly refined hierarchy: level 0 is the base mesh, level `l + 1`
/// one step of the scheme from level `l`. As with OpenSubdiv's default
/// (`fullTopologyInLastLevel = false`), the last level is kept as faces and
/// sharpness only; its full incidences are derived the first time
/// [`Refiner::level`] asks for them.
#[derive(Debug, Clone, PartialEq)]
pub struct Refiner {
    /// Every level but the last (all of them when nothing was refined).
    levels: Vec<Level>,
    /// The last level's faces and sharpness, when refined at least once.
    last: Option<ChildFaces>,
    /// The last level with its incidences, made on demand.
    last_full: OnceLock<Level>,
    /// For every level in `levels`, what its vertex masks read.
    rings: Vec<VertexRings>,
    scheme: Scheme,
    boundary: Boundary,
    creasing: Creasing,
    /// The intermediate levels' buffer of the last interpolation, kept so
    /// that interpolating again (the next attribute, the next frame)
    /// neither allocates nor faults pages in.
    scratch: Scratch,
}

/// A reusable buffer; not part of a refiner's value (clones start empty,
/// and it never makes two refiners unequal).
#[derive(Debug, Default)]
struct Scratch(Mutex<Vec<f64>>);

impl Clone for Scratch {
    fn clone(&self) -> Self {
        Scratch::default()
    }
}

impl PartialEq for Scratch {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Refiner {
    /// Refines a polygon mesh (faces as `offsets` into `indices` over
    /// `num_vertices` vertices) `levels` times by Catmull–Clark. A face
    /// may list a vertex more than once (a quad collapsed into a triangle
    /// at a pole); it refines as OpenSubdiv refines it (see [`Level::new`]
    /// and docs/opensubdiv-rules.md §9). Errors (`InvalidArgument`): faces
    /// with fewer than three vertices, indices out of range, tags naming
    /// non-edges or bad sharpness, more than 15 levels, and output too
    /// large to index with 32 bits (checked before refining);
    /// `OutOfMemory` when the estimate exceeds [`crate::memory::budget`].
    pub fn catmark(
        num_vertices: usize,
        offsets: &[usize],
        indices: &[u32],
        tags: &Tags,
        options: &CatmarkOptions,
        levels: usize,
    ) -> Result<Self> {
        Self::catmark_with_progress(num_vertices, offsets, indices, tags, options, levels, None)
    }

    /// [`Refiner::catmark`], reporting the fraction of levels refined to
    /// `progress` (see [`crate::progress`]); when it asks to cancel, the
    /// refinement stops at the next level with `Cancelled`.
    pub fn catmark_with_progress(
        num_vertices: usize,
        offsets: &[usize],
        indices: &[u32],
        tags: &Tags,
        options: &CatmarkOptions,
        levels: usize,
        progress: Option<Callback<'_>>,
    ) -> Result<Self> {
        let base = base_level(num_vertices, offsets, indices, tags, options.boundary)?;
        // Each face corner becomes a quad; each edge two, and each face
        // corner one more inside its face.
        check_refinement("Catmull–Clark", levels, Counts::of(&base), |c| Counts {
            v: c.v + c.f + c.e,
            f: c.n,
            e: 2 * c.e + c.n,
            n: 4 * c.n,
        })?;
        Self::refine(
            base,
            Scheme::Catmark(options.triangles),
            options.boundary,
            options.creasing,
            levels,
            progress,
        )
    }

    /// Refines a triangle mesh (faces as `offsets` into `indices` over
    /// `num_vertices` vertices) `levels` times by Loop. Errors
    /// (`InvalidArgument`): as for [`Refiner::catmark`], and a face that is
    /// not a triangle.
    pub fn loop_(
        num_vertices: usize,
        offsets: &[usize],
        indices: &[u32],
        tags: &Tags,
        options: &LoopOptions,
        levels: usize,
    ) -> Result<Self> {
        Self::loop_with_progress(num_vertices, offsets, indices, tags, options, levels, None)
    }

    /// [`Refiner::loop_`] with progress and cancellation, as
    /// [`Refiner::catmark_with_progress`].
    pub fn loop_with_progress(
        num_vertices: usize,
        offsets: &[usize],
        indices: &[u32],
        tags: &Tags,
        options: &LoopOptions,
        levels: usize,
        progress: Option<Callback<'_>>,
    ) -> Result<Self> {
        let base = base_level(num_vertices, offsets, indices, tags, options.boundary)?;
        if let Some(f) = (0..base.num_faces()).find(|&f| base.face(f).len() != 3) {
            return Err(Error::invalid(format!(
                "Loop subdivision needs triangles: face {f} has {} vertices",
                base.face(f).len()
            )));
        }
        // Each level splits every triangle into four.
        check_refinement("Loop", levels, Counts::of(&base), |c| Counts {
            v: c.v + c.e,
            f: 4 * c.f,
            e: 2 * c.e + 3 * c.f,
            n: 12 * c.f,
        })?;
        Self::refine(
            base,
            Scheme::Loop(options.weights),
            options.boundary,
            options.creasing,
            levels,
            progress,
        )
    }

    /// Refines `base` `levels` times by `scheme`, the last level faces
    /// only, one unit of `progress` per level.
    fn refine(
        base: Level,
        scheme: Scheme,
        boundary: Boundary,
        creasing: Creasing,
        levels: usize,
        progress: Option<Callback<'_>>,
    ) -> Result<Self> {
        let progress = Progress::new(levels as u64, progress);
        let mut refined = vec![base];
        for _ in 1..levels {
            let parent = refined.last().expect("base");
            let child = match scheme {
                Scheme::Catmark(_) => quad_split::split(parent, creasing),
                Scheme::Loop(_) => tri_split::split(parent, creasing),
            };
            refined.push(child);
            progress.advance(1)?;
        }
        let last = (levels > 0).then(|| {
            let parent = refined.last().expect("base");
            match scheme {
                Scheme::Catmark(_) => quad_split::split_faces(parent, creasing),
                Scheme::Loop(_) => tri_split::split_faces(parent, creasing),
            }
        });
        if levels > 0 {
            progress.advance(1)?;
        }
        let rings = refined.iter().map(VertexRings::new).collect();
        Ok(Refiner {
            levels: refined,
            last,
            last_full: OnceLock::new(),
            rings,
            scheme,
            boundary,
            creasing,
            scratch: Scratch::default(),
        })
    }

    /// Whether this refiner applies Loop's scheme (else Catmull–Clark).
    pub fn is_loop(&self) -> bool {
        matches!(self.scheme, Scheme::Loop(_))
    }

    /// The boundary interpolation this refiner was made with.
    pub fn boundary(&self) -> Boundary {
        self.boundary
    }

    /// The number of refinements (the last level's index).
    pub fn max_level(&self) -> usize {
        self.levels.len() - usize::from(self.last.is_none())
    }

    /// Level `l` with its full topology (for the last level, derived on
    /// the first call).
    pub fn level(&self, l: usize) -> &Level {
        match &self.last {
            Some(_) if l == self.levels.len() => self.last_full.get_or_init(|| {
                let parent = self.levels.last().expect("base");
                match self.scheme {
                    Scheme::Catmark(_) => quad_split::split(parent, self.creasing),
                    Scheme::Loop(_) => tri_split::split(parent, self.creasing),
                }
            }),
            _ => &self.levels[l],
        }
    }

    /// The number of vertices of level `l`.
    pub fn num_vertices(&self, l: usize) -> usize {
        match (l, &self.last) {
            (l, Some(last)) if l == self.levels.len() => last.num_vertices,
            _ => self.levels[l].num_vertices(),
        }
    }

    /// The faces of level `l` (hole faces included) as rows.
    pub(super) fn faces(&self, l: usize) -> (&Rows, &[bool]) {
        match (l, &self.last) {
            (l, Some(last)) if l == self.levels.len() => (&last.faces, &last.holes),
            _ => (&self.levels[l].faces, &self.levels[l].holes),
        }
    }

    /// The number of faces of level `l`, hole faces included.
    pub fn num_faces(&self, l: usize) -> usize {
        self.faces(l).0.len()
    }

    /// An attribute with `components` values per base vertex, refined to
    /// level `l`.
    pub fn interpolate(&self, base: &[f64], components: usize, l: usize) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.num_vertices(l.min(self.max_level())) * components];
        self.interpolate_into(base, components, l, &mut out)?;
        Ok(out)
    }

    /// [`Refiner::interpolate`] into `out` (level `l`'s vertices ×
    /// `components` values); only two levels' values are held at a time.
    pub fn interpolate_into(
        &self,
        base: &[f64],
        components: usize,
        l: usize,
        out: &mut [f64],
    ) -> Result<()> {
        if components == 0 {
            return Err(Error::invalid("an attribute needs at least one component"));
        }
        if l > self.max_level() {
            return Err(Error::invalid(format!(
                "level {l}: refined to {} levels",
                self.max_level()
            )));
        }
        let nv0 = self.levels[0].num_vertices();
        if base.len() != components * nv0 {
            return Err(Error::invalid(format!(
                "{} values for {nv0} vertices of {components} components",
                base.len()
            )));
        }
        if out.len() != components * self.num_vertices(l) {
            return Err(Error::invalid(format!(
                "{} output values for {} vertices of {components} components",
                out.len(),
                self.num_vertices(l)
            )));
        }
        if l == 0 {
            out.copy_from_slice(base);
            return Ok(());
        }
        // Levels alternate between `out` and one scratch buffer so that
        // level l lands in `out`.
        // The cached buffer, unless another thread is using it.
        let mut cached = self.scratch.0.try_lock().ok();
        let mut scratch = cached
            .as_deref_mut()
            .map(std::mem::take)
            .unwrap_or_default();
        if l > 1 {
            // Read at scattered places: 2 MiB pages spare most TLB misses.
            let n = components * self.num_vertices(l - 1);
            match scratch.capacity() < n {
                true => scratch = crate::memory::filled(n, 0.0),
                false => scratch.resize(n, 0.0),
            }
        }
        for k in 1..=l {
            let (n, np) = (
                components * self.num_vertices(k),
                components * self.num_vertices(k - 1),
            );
            let (src, dst): (&[f64], &mut [f64]) = match (k, (l - k).is_multiple_of(2)) {
                (1, true) => (base, &mut out[..n]),
                (1, false) => (base, &mut scratch[..n]),
                (_, true) => (&scratch[..np], &mut out[..n]),
                (_, false) => (&out[..np], &mut scratch[..n]),
            };
            let (parent, rings) = (&self.levels[k - 1], &self.rings[k - 1]);
            let (child_half_sharpness, child_vertex_sharpness) = match &self.last {
                Some(last) if k == self.levels.len() => {
                    (&last.half_sharpness[..], &last.vertex_sharpness[..])
                }
                _ => {
                    // The child edges inside the parent's faces come first.
                    let child = &self.levels[k];
                    let inner = parent.faces.items.len();
                    (&child.edge_sharpness[inner..], &child.vertex_sharpness[..])
                }
            };
            let step = Step {
                parent,
                rings,
                child_half_sharpness,
                child_vertex_sharpness,
            };
            match self.scheme {
                Scheme::Catmark(triangles) => triangles.interpolate(&step, src, dst, components),
                Scheme::Loop(weights) => weights.interpolate(&step, src, dst, components),
            }
        }
        if let Some(cached) = cached.as_deref_mut() {
            *cached = scratch;
        }
        Ok(())
    }

    /// The surface of level `l` (holes left out) with positions refined from
    /// the base `positions`.
    pub fn surface(&self, l: usize, positions: &[[f64; 3]]) -> Result<SurfaceMesh> {
        let flat: Vec<f64> = positions.iter().flatten().copied().collect();
        let p = self.interpolate(&flat, 3, l)?;
        let (faces, holes) = self.faces(l);
        let (offsets, indices) = topology::surface_faces(faces, holes);
        SurfaceMesh::from_parts(
            p.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            offsets,
            indices,
        )
    }
}

/// The base level of a refinement, with valence-2 corners made infinitely
/// sharp under [`Boundary::EdgeAndCorner`], and the faces at open
/// boundaries made holes under [`Boundary::None`] (as OpenSubdiv does: a
/// vertex counts when one of its boundary edges has no infinitely sharp
/// tag of its own).
fn base_level(
    num_vertices: usize,
    offsets: &[usize],
    indices: &[u32],
    tags: &Tags,
    boundary: Boundary,
) -> Result<Level> {
    let mut base = Level::new(
        num_vertices,
        offsets,
        indices,
        &tags.creases,
        &tags.corners,
        &tags.holes,
    )?;
    match boundary {
        Boundary::EdgeOnly => {}
        Boundary::EdgeAndCorner => {
            for v in 0..base.num_vertices() {
                if base.vertex_faces.row(v).len() == 1 && base.vertex_edges.row(v).len() == 2 {
                    base.vertex_sharpness[v] = INFINITELY_SHARP;
                }
            }
        }
        Boundary::None => {
            // The edges tagged infinitely sharp (a pair joined by several
            // edges tags the first).
            let tagged: std::collections::HashSet<usize> = tags
                .creases
                .iter()
                .filter(|&&(_, s)| s >= INFINITELY_SHARP)
                .filter_map(|&([a, b], _)| base.find_edge(a, b))
                .collect();
            let open = |e: u32| {
                base.edge_faces.row(e as usize).len() == 1 && !tagged.contains(&(e as usize))
            };
            let mut holes = base.holes.clone();
            for v in 0..base.num_vertices() {
                if base.vertex_edges.row(v).iter().any(|&e| open(e)) {
                    for &f in base.vertex_faces.row(v) {
                        holes[f as usize] = true;
                    }
                }
            }
            base.holes = holes;
        }
    }
    Ok(base)
}

/// Element counts of one level: vertices, faces, edges and face-vertex
/// items.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Counts {
    pub v: u128,
    pub f: u128,
    pub e: u128,
    pub n: u128,
}

impl Counts {
    fn of(level: &Level) -> Self {
        Counts {
            v: level.num_vertices() as u128,
            f: level.num_faces() as u128,
            e: level.num_edges() as u128,
            n: level.faces.items.len() as u128,
        }
    }

    /// Bytes of a level built whole: faces and their edges (8 a face
    /// corner), edges (8), edge–face, vertex–edge and vertex–face
    /// incidences with their offsets, sharpness, holes, and the vertex
    /// rings' far ends (8 an edge) and smooth flags.
    pub(crate) fn level_bytes(self) -> u128 {
        14 * self.v + 5 * self.f + 32 * self.e + 20 * self.n
    }
}

/// The most levels any refinement here takes: OpenSubdiv's uniform
/// refinement stops at 15 too, and 16 levels of a single face would make
/// at least 3·4^16 face indices, more than 32 bits hold.
pub(crate) const MAX_LEVELS: usize = 15;

/// Refuses more than [`MAX_LEVELS`] levels, so that a mesh with no faces
/// (which refines to itself) cannot make the work grow with `levels`.
pub(crate) fn check_levels(scheme: &str, levels: usize) -> Result<()> {
    if levels > MAX_LEVELS {
        return Err(Error::invalid(format!(
            "{levels} levels of {scheme} subdivision would make more than 2^32 - 1 face indices from any face, beyond 32-bit indices (at most {MAX_LEVELS} levels)"
        )));
    }
    Ok(())
}

/// Checks, before refining, that `levels` levels (each level's counts from
/// the previous by `next`) stay within 32-bit indices (`InvalidArgument`)
/// and that the refiner, with positions refined to its last level once,
/// fits in memory (`OutOfMemory`, see [`crate::memory`]). The refiner
/// holds every level but the last whole and the last as faces only;
/// refining positions holds two levels' values and copies the last into
/// its surface.
fn check_refinement(
    scheme: &str,
    levels: usize,
    base: Counts,
    next: impl Fn(Counts) -> Counts,
) -> Result<()> {
    check_levels(scheme, levels)?;
    let (mut prev, mut c, mut bytes) = (base, base, 0u128);
    for _ in 0..levels {
        bytes += c.level_bytes();
        (prev, c) = (c, next(c));
        if c.v >= u128::from(u32::MAX) || c.n >= u128::from(u32::MAX) {
            return Err(Error::invalid(format!(
                "{levels} levels would make {} vertices and {} face indices, more than 2^32 - 1",
                c.v, c.n
            )));
        }
    }
    bytes += 8 * c.n + 5 * c.f + 4 * c.v + 48 * c.v + 24 * prev.v + 4 * c.n + 8 * c.f;
    // Calibrated against the peak resident size of `tessera subdivide`
    // (refine, write, report): 1.14 times the sum above for 10 levels of
    // Catmull–Clark on a cube, 1.24 times for 11 levels of Loop on a
    // tetrahedron; half as much again covers both with room.
    bytes += bytes / 2;
    crate::memory::check(bytes, || {
        format!(
            "{levels} levels of {scheme} subdivision of {} faces",
            base.f
        )
    })
}
