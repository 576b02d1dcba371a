//! C functions for subdivision surfaces: Catmull–Clark and Loop with
//! OpenSubdiv's Catmark and Loop rules.

use super::surface::{give_surface, tsr_surface};
use super::{
    arg_mut, arg_opt_mut, arg_ref, arg_slice, arg_slice_mut, guard, read_options, tsr_progress_fn,
    tsr_status, CProgress,
};
use crate::args::WithProgress;
use crate::c_options;
use crate::enums::{
    boundary_from_c, creasing_from_c, loop_weights_from_c, triangles_from_c,
    TSR_BOUNDARY_EDGE_ONLY, TSR_CREASING_UNIFORM, TSR_LOOP_WEIGHTS_LOOP, TSR_TRIANGLES_CATMARK,
};
use crate::handle::{free_function, Handle};
use crate::{arg_groups, arg_points};
use tessera::subdiv::{CatmarkOptions, LoopOptions, Refiner, Tags};
use tessera::{Error, Result};

c_options! {
    /// Options for `tsr_subdivide_catmark` and `tsr_subdivide_loop`. Fill with
    /// `tsr_subdiv_options_default()`.
    pub struct tsr_subdiv_options;
    /// The default subdivision options (OpenSubdiv's regression defaults).
    fn tsr_subdiv_options_default;
    first 12;
    {
        /// `TSR_BOUNDARY_EDGE_ONLY` (default), `TSR_BOUNDARY_EDGE_AND_CORNER` or
        /// `TSR_BOUNDARY_NONE` (OpenSubdiv's VTX_BOUNDARY_EDGE_ONLY /
        /// _EDGE_AND_CORNER / _NONE).
        boundary: u32 = TSR_BOUNDARY_EDGE_ONLY,
        /// `TSR_TRIANGLES_CATMARK` (default) or `TSR_TRIANGLES_SMOOTH`
        /// (OpenSubdiv's TRI_SUB_CATMARK / TRI_SUB_SMOOTH).
        triangles: u32 = TSR_TRIANGLES_CATMARK,
        /// `TSR_CREASING_UNIFORM` (default) or `TSR_CREASING_CHAIKIN`
        /// (OpenSubdiv's CREASE_UNIFORM / CREASE_CHAIKIN).
        creasing: u32 = TSR_CREASING_UNIFORM,
        /// Loop only: `TSR_LOOP_WEIGHTS_LOOP` (default, Loop's original β(n),
        /// as OpenSubdiv) or `TSR_LOOP_WEIGHTS_WARREN` (β = 3/(8n)).
        loop_weights: u32 = TSR_LOOP_WEIGHTS_LOOP,
    }
    /// Called (when not NULL) with `progress_user` and the fraction of
    /// levels refined, from any thread, one call at a time; returning 0
    /// cancels: the call fails with `TSR_ERROR_CANCELLED` and writes
    /// nothing. Structs from before this field (a smaller `struct_size`)
    /// get no progress.
    progress;
}

/// Crease and corner sharpness at or above which an edge or vertex is
/// infinitely sharp (OpenSubdiv's SHARPNESS_INFINITE).
pub const TSR_SHARPNESS_INFINITE: f32 = 10.0;
const _: () = assert!(TSR_SHARPNESS_INFINITE == tessera::subdiv::INFINITELY_SHARP);

/// Sharpness tags of a base mesh. Any array may be NULL when its count is
/// 0. Sharpness is ≥ 0; `TSR_SHARPNESS_INFINITE` (10) and above is
/// infinitely sharp; fractional
/// values blend, decreasing by one per level.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct tsr_subdiv_tags {
    /// Creases: `2·n_creases` vertex indices (each pair an edge of the
    /// mesh) and `n_creases` sharpness values.
    pub n_creases: usize,
    pub crease_vertices: *const u32,
    pub crease_sharpness: *const f32,
    /// Corners: `n_corners` vertex indices and sharpness values.
    pub n_corners: usize,
    pub corner_vertices: *const u32,
    pub corner_sharpness: *const f32,
    /// Hole faces: refined for their neighbours, left out of the output.
    pub n_holes: usize,
    pub holes: *const u32,
}

fn tags_from_c(p: *const tsr_subdiv_tags) -> Result<Tags> {
    if p.is_null() {
        return Ok(Tags::default());
    }
    let t = arg_ref(p, "tags")?;
    let pairs = arg_groups::<u32, 2>(t.crease_vertices, t.n_creases, "tags.crease_vertices")?;
    let sharp = arg_slice(t.crease_sharpness, t.n_creases, "tags.crease_sharpness")?;
    let corners = arg_slice(t.corner_vertices, t.n_corners, "tags.corner_vertices")?;
    let corner_sharp = arg_slice(t.corner_sharpness, t.n_corners, "tags.corner_sharpness")?;
    Ok(Tags {
        creases: pairs.iter().copied().zip(sharp.iter().copied()).collect(),
        corners: corners
            .iter()
            .copied()
            .zip(corner_sharp.iter().copied())
            .collect(),
        holes: arg_slice(t.holes, t.n_holes, "tags.holes")?.to_vec(),
    })
}

fn options_from_c(p: *const tsr_subdiv_options) -> Result<CatmarkOptions> {
    let o = read_options(p, "options")?;
    catmark_options(&o)
}

/// The Catmull–Clark options of a checked options struct.
fn catmark_options(o: &tsr_subdiv_options) -> Result<CatmarkOptions> {
    let boundary = boundary_from_c(o.boundary, "options.boundary is")?;
    let triangles = triangles_from_c(o.triangles, "options.triangles is")?;
    let creasing = creasing_from_c(o.creasing, "options.creasing is")?;
    Ok(CatmarkOptions {
        boundary,
        triangles,
        creasing,
    })
}

/// The Loop options of a checked options struct (`triangles` ignored).
fn loop_options(mut o: tsr_subdiv_options) -> Result<LoopOptions> {
    o.triangles = TSR_TRIANGLES_CATMARK;
    let CatmarkOptions {
        boundary, creasing, ..
    } = catmark_options(&o)?;
    let weights = loop_weights_from_c(o.loop_weights, "options.loop_weights is")?;
    Ok(LoopOptions {
        boundary,
        creasing,
        weights,
    })
}

/// A refined subdivision hierarchy: the topology of every level and the
/// masks between them, for interpolating any number of attributes.
#[allow(non_camel_case_types)]
pub struct tsr_subdiv_refiner(Refiner);

/// The base mesh of a C call, read and checked.
pub(crate) struct BaseMesh<'a> {
    pub n_vertices: usize,
    pub offsets: &'a [usize],
    pub indices: &'a [u32],
}

/// # Safety
/// As for `tsr_subdivide_catmark`'s arguments.
pub(crate) unsafe fn base_from_c<'a>(
    n_vertices: usize,
    offsets: *const usize,
    n_faces: usize,
    indices: *const u32,
) -> Result<BaseMesh<'a>> {
    let offsets = arg_slice(
        offsets,
        n_faces
            .checked_add(1)
            .ok_or_else(|| Error::invalid("n_faces overflows"))?,
        "offsets",
    )?;
    if offsets.first() != Some(&0) || offsets.windows(2).any(|w| w[1] < w[0]) {
        return Err(Error::invalid("offsets must start at 0 and never decrease"));
    }
    let n_indices = *offsets.last().expect("n_faces + 1 offsets");
    Ok(BaseMesh {
        n_vertices,
        offsets,
        indices: arg_slice(indices, n_indices, "indices")?,
    })
}

/// The scheme a C call asked for.
#[derive(Clone, Copy)]
pub(crate) enum Scheme {
    Catmark,
    Loop,
}

/// The options of a C call, read for its scheme.
pub(crate) enum SchemeOptions {
    Catmark(CatmarkOptions),
    Loop(LoopOptions),
}

/// A refinement's arguments, read and checked.
pub(crate) struct RefineCall<'a> {
    pub base: BaseMesh<'a>,
    pub tags: Tags,
    pub options: SchemeOptions,
    progress: Option<CProgress>,
}

impl RefineCall<'_> {
    /// # Safety
    /// As for `tsr_subdiv_refine_catmark`'s arguments.
    pub(crate) unsafe fn from_c(
        scheme: Scheme,
        (n_vertices, offsets, n_faces, indices): BaseArgs,
        tags: *const tsr_subdiv_tags,
        options: *const tsr_subdiv_options,
    ) -> Result<Self> {
        // SAFETY: the caller's arguments, as documented.
        let base = unsafe { base_from_c(n_vertices, offsets, n_faces, indices) }?;
        let tags = tags_from_c(tags)?;
        let raw = read_options(options, "options")?;
        let options = match scheme {
            Scheme::Catmark => SchemeOptions::Catmark(catmark_options(&raw)?),
            Scheme::Loop => SchemeOptions::Loop(loop_options(raw)?),
        };
        Ok(RefineCall {
            base,
            tags,
            options,
            progress: raw.callback(),
        })
    }

    fn refine(&self, levels: u32) -> Result<Refiner> {
        let (b, tags, levels) = (&self.base, &self.tags, levels as usize);
        CProgress::lend(self.progress.as_ref(), |p| match &self.options {
            SchemeOptions::Catmark(o) => Refiner::catmark_with_progress(
                b.n_vertices,
                b.offsets,
                b.indices,
                tags,
                o,
                levels,
                p,
            ),
            SchemeOptions::Loop(o) => {
                Refiner::loop_with_progress(b.n_vertices, b.offsets, b.indices, tags, o, levels, p)
            }
        })
    }
}

/// The base mesh arguments of a C call: `n_vertices`, `offsets`, `n_faces`,
/// `indices`.
pub(crate) type BaseArgs = (usize, *const usize, usize, *const u32);

/// `tsr_subdiv_refine_catmark` and `tsr_subdiv_refine_loop`.
///
/// # Safety
/// As for `tsr_subdiv_refine_catmark`'s arguments.
unsafe fn refine_c(
    scheme: Scheme,
    base: BaseArgs,
    tags: *const tsr_subdiv_tags,
    options: *const tsr_subdiv_options,
    levels: u32,
    out: *mut *mut tsr_subdiv_refiner,
) -> Result<()> {
    // SAFETY: the caller's arguments, as documented.
    let call = unsafe { RefineCall::from_c(scheme, base, tags, options) }?;
    let out = arg_mut(out, "out")?;
    let refiner = tessera::parallel::install(|| call.refine(levels))??;
    *out = Handle::into_raw(tsr_subdiv_refiner(refiner));
    Ok(())
}

/// `tsr_subdivide_catmark` and `tsr_subdivide_loop`.
///
/// # Safety
/// As for `tsr_subdivide_catmark`'s arguments.
unsafe fn subdivide_c(
    scheme: Scheme,
    positions: *const f64,
    (n_vertices, offsets, n_faces, indices): BaseArgs,
    tags: *const tsr_subdiv_tags,
    options: *const tsr_subdiv_options,
    levels: u32,
    out: *mut *mut tsr_surface,
) -> Result<()> {
    let positions = arg_points(positions, n_vertices, "positions")?;
    let base = (n_vertices, offsets, n_faces, indices);
    // SAFETY: the caller's arguments, as documented.
    let call = unsafe { RefineCall::from_c(scheme, base, tags, options) }?;
    let out = arg_mut(out, "out")?;
    if let Some(v) = positions
        .iter()
        .position(|p| p.iter().any(|c| !c.is_finite()))
    {
        return Err(Error::invalid(format!("position {v} is not finite")));
    }
    let mesh =
        tessera::parallel::install(|| call.refine(levels)?.surface(levels as usize, positions))??;
    give_surface(out, mesh);
    Ok(())
}

/// The two entry points of a scheme: `$subdivide` (positions in, the last
/// level out as a surface) and `$refine` (topology in, a refiner out), one
/// pattern for Catmull–Clark and Loop.
macro_rules! scheme_functions {
    (
        $scheme:expr,
        $(#[$subdivide_doc:meta])* $subdivide:ident,
        $(#[$refine_doc:meta])* $refine:ident $(,)?
    ) => {
        $(#[$subdivide_doc])*
        #[no_mangle]
        pub unsafe extern "C" fn $subdivide(
            positions: *const f64,
            n_vertices: usize,
            offsets: *const usize,
            n_faces: usize,
            indices: *const u32,
            tags: *const tsr_subdiv_tags,
            options: *const tsr_subdiv_options,
            levels: u32,
            out: *mut *mut tsr_surface,
        ) -> tsr_status {
            guard(|| {
                let base = (n_vertices, offsets, n_faces, indices);
                // SAFETY: the caller's arguments, as documented.
                unsafe { subdivide_c($scheme, positions, base, tags, options, levels, out) }
            })
        }

        $(#[$refine_doc])*
        #[no_mangle]
        pub unsafe extern "C" fn $refine(
            n_vertices: usize,
            offsets: *const usize,
            n_faces: usize,
            indices: *const u32,
            tags: *const tsr_subdiv_tags,
            options: *const tsr_subdiv_options,
            levels: u32,
            out: *mut *mut tsr_subdiv_refiner,
        ) -> tsr_status {
            guard(|| {
                let base = (n_vertices, offsets, n_faces, indices);
                // SAFETY: the caller's arguments, as documented.
                unsafe { refine_c($scheme, base, tags, options, levels, out) }
            })
        }
    };
}

scheme_functions! {
    Scheme::Catmark,
    /// Catmull–Clark subdivision of a polygon mesh, `levels` times, with
    /// OpenSubdiv's Catmark rules.
    ///
    /// - `positions`: 3·`n_vertices` doubles (finite).
    /// - `offsets`: `n_faces + 1` entries from 0: face f is
    ///   `indices[offsets[f] .. offsets[f + 1]]` (at least 3 vertices,
    ///   counter-clockwise seen from outside). A face may list a vertex more
    ///   than once (a quad collapsed into a triangle, 4 3 5 5): it is refined
    ///   as OpenSubdiv's Far refines it (a step from a vertex to itself is an
    ///   infinitely sharp edge of its own and the vertex a sharp corner;
    ///   docs/opensubdiv-rules.md §9).
    /// - `tags`, `options`: may be NULL (no creases, corners or holes; the
    ///   defaults).
    ///
    /// On success `*out` receives the last level as a surface (release with
    /// `tsr_surface_free`): all its vertices, numbered as OpenSubdiv's
    /// `Far::TopologyRefiner` numbers them (children of vertices, then of
    /// faces, then of edges; a base vertex keeps its number), and its faces
    /// in OpenSubdiv's order with those of hole faces left out. Errors:
    /// `TSR_ERROR_NULL_ARGUMENT`; `TSR_ERROR_INVALID_ARGUMENT` (bad faces,
    /// offsets, tags or options, non-finite positions, more than 15 levels,
    /// output beyond 2³² − 1 vertices or indices, checked before refining);
    /// `TSR_ERROR_OUT_OF_MEMORY`. `*out` is untouched on error.
    tsr_subdivide_catmark,
    /// Refines a polygon mesh's topology `levels` times by Catmull–Clark
    /// (OpenSubdiv's Catmark rules), keeping every level and the masks
    /// between them; attributes are then interpolated with
    /// `tsr_subdiv_interpolate`. Arguments as for `tsr_subdivide_catmark`
    /// (without positions). On success `*out` receives a refiner to release
    /// with `tsr_subdiv_refiner_free`. Errors as for `tsr_subdivide_catmark`;
    /// `*out` is untouched on error.
    tsr_subdiv_refine_catmark,
}

scheme_functions! {
    Scheme::Loop,
    /// Loop subdivision of a triangle mesh, `levels` times, with OpenSubdiv's
    /// Loop rules. Arguments as for `tsr_subdivide_catmark`; every face must
    /// be a triangle; `options.triangles` is ignored and `options.loop_weights`
    /// picks β(n).
    ///
    /// On success `*out` receives the last level as a surface (release with
    /// `tsr_surface_free`): all its vertices, numbered as OpenSubdiv's
    /// `Far::TopologyRefiner` numbers them (children of vertices, then of
    /// edges; a base vertex keeps its number), and its triangles in
    /// OpenSubdiv's order (four per parent: the three corners, then the
    /// middle) with those of hole faces left out. Errors as for
    /// `tsr_subdivide_catmark`, and `TSR_ERROR_INVALID_ARGUMENT` for a face
    /// that is not a triangle. `*out` is untouched on error.
    tsr_subdivide_loop,
    /// Refines a triangle mesh's topology `levels` times by Loop (OpenSubdiv's
    /// Loop rules), keeping every level and the masks between them, as
    /// `tsr_subdiv_refine_catmark` does; the refiner works with
    /// `tsr_subdiv_level_counts`, `tsr_subdiv_interpolate`, `tsr_subdiv_limit`
    /// and `tsr_subdiv_refiner_free`. Arguments and errors as for
    /// `tsr_subdivide_loop` (without positions); `*out` is untouched on error.
    tsr_subdiv_refine_loop,
}

/// The vertex and face counts of level `level` of a refiner (0 is the base
/// mesh; hole faces included). Any out-pointer may be NULL. Errors:
/// `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (level beyond
/// the refinement).
#[no_mangle]
pub unsafe extern "C" fn tsr_subdiv_level_counts(
    refiner: *const tsr_subdiv_refiner,
    level: u32,
    n_vertices: *mut usize,
    n_faces: *mut usize,
) -> tsr_status {
    guard(|| {
        let r = &arg_ref(refiner, "refiner")?.0;
        if level as usize > r.max_level() {
            return Err(Error::invalid(format!(
                "level {level}: refined to {} levels",
                r.max_level()
            )));
        }
        let l = level as usize;
        if let Some(n) = arg_opt_mut(n_vertices, "n_vertices")? {
            *n = r.num_vertices(l);
        }
        if let Some(n) = arg_opt_mut(n_faces, "n_faces")? {
            *n = r.num_faces(l);
        }
        Ok(())
    })
}

/// Interpolates a per-vertex attribute of `components` doubles per base
/// vertex (`base`: n_vertices·components values) to the last level,
/// writing its vertices' values to `out` (last-level vertices·components
/// doubles), in parallel. Errors: `TSR_ERROR_NULL_ARGUMENT`,
/// `TSR_ERROR_INVALID_ARGUMENT` (`components` 0); `out` is untouched on
/// error.
#[no_mangle]
pub unsafe extern "C" fn tsr_subdiv_interpolate(
    refiner: *const tsr_subdiv_refiner,
    base: *const f64,
    components: usize,
    out: *mut f64,
) -> tsr_status {
    guard(|| {
        let r = &arg_ref(refiner, "refiner")?.0;
        if components == 0 {
            return Err(Error::invalid("components is 0"));
        }
        let count = |n: usize| {
            n.checked_mul(components)
                .ok_or_else(|| Error::invalid("components overflows"))
        };
        let base = arg_slice(base, count(r.num_vertices(0))?, "base")?;
        let out = arg_slice_mut(out, count(r.num_vertices(r.max_level()))?, "out")?;
        tessera::parallel::install(|| r.interpolate_into(base, components, r.max_level(), out))?
    })
}

free_function! {
    /// Releases a refiner. NULL is accepted and ignored.
    fn tsr_subdiv_refiner_free(refiner: tsr_subdiv_refiner)
}

impl tsr_subdiv_refiner {
    /// The refiner inside the handle, for the other subdivision C modules.
    pub(crate) fn inner(&self) -> &Refiner {
        &self.0
    }
}

/// Reads the base mesh, tags and options of a C call (as for
/// `tsr_subdiv_refine_catmark`) for the other subdivision C modules.
///
/// # Safety
/// As for `tsr_subdiv_refine_catmark`'s arguments.
pub(crate) unsafe fn mesh_from_c<'a>(
    n_vertices: usize,
    offsets: *const usize,
    n_faces: usize,
    indices: *const u32,
    tags: *const tsr_subdiv_tags,
    options: *const tsr_subdiv_options,
) -> Result<(&'a [usize], &'a [u32], Tags, CatmarkOptions)> {
    // SAFETY: the caller's arguments, as documented.
    let base = unsafe { base_from_c(n_vertices, offsets, n_faces, indices) }?;
    Ok((
        base.offsets,
        base.indices,
        tags_from_c(tags)?,
        options_from_c(options)?,
    ))
}
