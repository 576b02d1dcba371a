//! C functions for limit evaluation of subdivision surfaces: limit
//! positions and tangents at the vertices of a refined level (OpenSubdiv's
//! `Limit`), and an evaluator of the Catmull–Clark or Loop limit surface
//! with derivatives at ptex (face, u, v).

use super::subdiv::{
    mesh_from_c, tsr_subdiv_options, tsr_subdiv_refiner, tsr_subdiv_tags, BaseArgs, RefineCall,
    Scheme, SchemeOptions,
};
use super::{arg_groups, arg_mut, arg_ref, arg_slice, arg_slice_mut, guard, tsr_status};
use crate::handle::{free_function, Handle};
use tessera::subdiv::{limit_stencils_catmark, limit_stencils_loop_refined, LimitEvaluator};
use tessera::{Error, Result};

fn count(n: usize, components: usize, what: &str) -> Result<usize> {
    n.checked_mul(components)
        .ok_or_else(|| Error::invalid(format!("{what}: components overflows")))
}

/// Catmull–Clark limit positions and tangents at the vertices of level
/// `level` of a refiner, as OpenSubdiv's `PrimvarRefinerReal<double>::Limit`
/// computes them there (for a refiner from `tsr_subdiv_refine_loop`, Loop's,
/// with each vertex's ring in OpenSubdiv's refined order): `base`
/// (n_vertices·components doubles of the base
/// mesh) is interpolated to the level and the limit masks applied. Writes
/// level-vertices·components doubles to each of `out_positions`,
/// `out_tangents1`, `out_tangents2`. Errors: `TSR_ERROR_NULL_ARGUMENT`,
/// `TSR_ERROR_INVALID_ARGUMENT` (`components` 0, level beyond the
/// refinement); the outputs are untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_subdiv_limit(
    refiner: *const tsr_subdiv_refiner,
    level: u32,
    base: *const f64,
    components: usize,
    out_positions: *mut f64,
    out_tangents1: *mut f64,
    out_tangents2: *mut f64,
) -> tsr_status {
    guard(|| {
        let r = arg_ref(refiner, "refiner")?.inner();
        if components == 0 {
            return Err(Error::invalid("components is 0"));
        }
        let l = level as usize;
        if l > r.max_level() {
            return Err(Error::invalid(format!(
                "level {level}: refined to {} levels",
                r.max_level()
            )));
        }
        let base = arg_slice(
            base,
            count(r.level(0).num_vertices(), components, "base")?,
            "base",
        )?;
        let n = count(r.level(l).num_vertices(), components, "out")?;
        let p = arg_slice_mut(out_positions, n, "out_positions")?;
        let t1 = arg_slice_mut(out_tangents1, n, "out_tangents1")?;
        let t2 = arg_slice_mut(out_tangents2, n, "out_tangents2")?;
        let limit = tessera::parallel::install(|| {
            let stencils = match r.is_loop() {
                true => limit_stencils_loop_refined(r, l)?,
                false => limit_stencils_catmark(r, l)?,
            };
            stencils.apply(&r.interpolate(base, components, l)?, components)
        })??;
        p.copy_from_slice(&limit.positions);
        t1.copy_from_slice(&limit.tangents1);
        t2.copy_from_slice(&limit.tangents2);
        Ok(())
    })
}

/// An evaluator of the Catmull–Clark or Loop limit surface of one
/// attribute.
#[allow(non_camel_case_types)]
pub struct tsr_subdiv_evaluator(LimitEvaluator);

/// `tsr_subdiv_evaluator_create` and `tsr_subdiv_evaluator_create_loop`.
///
/// # Safety
/// As for `tsr_subdiv_evaluator_create`'s arguments.
#[allow(clippy::too_many_arguments)]
unsafe fn create_c(
    scheme: Scheme,
    base: BaseArgs,
    tags: *const tsr_subdiv_tags,
    options: *const tsr_subdiv_options,
    values: *const f64,
    components: usize,
    out: *mut *mut tsr_subdiv_evaluator,
    n_ptex_faces: *mut usize,
) -> Result<()> {
    // SAFETY: the caller's arguments, as documented.
    let call = unsafe { RefineCall::from_c(scheme, base, tags, options) }?;
    if components == 0 {
        return Err(Error::invalid("components is 0"));
    }
    let b = &call.base;
    let values = arg_slice(values, count(b.n_vertices, components, "values")?, "values")?;
    let out = arg_mut(out, "out")?;
    let n_ptex = super::arg_opt_mut(n_ptex_faces, "n_ptex_faces")?;
    let (n, offsets, indices, tags) = (b.n_vertices, b.offsets, b.indices, &call.tags);
    let ev = match &call.options {
        SchemeOptions::Catmark(o) => {
            LimitEvaluator::new(n, offsets, indices, tags, o, values, components)
        }
        SchemeOptions::Loop(o) => {
            LimitEvaluator::loop_(n, offsets, indices, tags, o, values, components)
        }
    }?;
    if let Some(n) = n_ptex {
        *n = ev.num_ptex_faces();
    }
    *out = Handle::into_raw(tsr_subdiv_evaluator(ev));
    Ok(())
}

/// The evaluator constructor of a scheme, one pattern for Catmull–Clark
/// and Loop.
macro_rules! evaluator_function {
    ($scheme:expr, $(#[$doc:meta])* $name:ident $(,)?) => {
        $(#[$doc])*
        #[no_mangle]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            n_vertices: usize,
            offsets: *const usize,
            n_faces: usize,
            indices: *const u32,
            tags: *const tsr_subdiv_tags,
            options: *const tsr_subdiv_options,
            values: *const f64,
            components: usize,
            out: *mut *mut tsr_subdiv_evaluator,
            n_ptex_faces: *mut usize,
        ) -> tsr_status {
            guard(|| {
                let base = (n_vertices, offsets, n_faces, indices);
                // SAFETY: the caller's arguments, as documented.
                unsafe {
                    create_c($scheme, base, tags, options, values, components, out, n_ptex_faces)
                }
            })
        }
    };
}

evaluator_function! {
    Scheme::Catmark,
    /// Builds an evaluator for a polygon mesh (arguments as for
    /// `tsr_subdiv_refine_catmark`) and an attribute of `components` finite
    /// doubles per vertex (`values`: n_vertices·components). On success
    /// `*out` receives the evaluator (release with
    /// `tsr_subdiv_evaluator_free`) and `*n_ptex_faces`, if not NULL, the
    /// number of ptex faces (one per quad, n per n-gon, numbered as
    /// OpenSubdiv's `Far::PtexIndices`). Errors: `TSR_ERROR_NULL_ARGUMENT`,
    /// `TSR_ERROR_INVALID_ARGUMENT` (as for `tsr_subdiv_refine_catmark`;
    /// `components` 0; non-finite values); the outputs are untouched on error.
    tsr_subdiv_evaluator_create,
}

evaluator_function! {
    Scheme::Loop,
    /// Builds an evaluator of the Loop limit surface of a triangle mesh
    /// (arguments as for `tsr_subdiv_refine_loop`) and an attribute of
    /// `components` finite doubles per vertex (`values`: n_vertices·components).
    /// On success `*out` receives the evaluator (release with
    /// `tsr_subdiv_evaluator_free`) and `*n_ptex_faces`, if not NULL, the
    /// number of ptex faces (one per triangle, in face order; (u, v) with
    /// u, v ≥ 0, u + v ≤ 1, (0, 0) at the triangle's vertex 0, (1, 0) at
    /// vertex 1, (0, 1) at vertex 2, as OpenSubdiv parameterises Loop patches).
    /// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (as for
    /// `tsr_subdiv_refine_loop`, e.g. a face that is not a triangle;
    /// `components` 0; non-finite values); the outputs are untouched on error.
    tsr_subdiv_evaluator_create_loop,
}

/// Evaluates the limit surface at `n_points` points, in parallel: point i
/// is ptex face `ptex_faces[i]` at (u, v) = (`uv[2i]`, `uv[2i+1]`) in
/// [0, 1]² (for a Loop evaluator also u + v ≤ 1). Writes components
/// doubles per point to `out_values`, and the derivatives along u and v to `out_du` and `out_dv` (either may be NULL).
/// Errors: `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (ptex
/// face out of range or in a hole, u or v outside [0, 1] or NaN, Loop:
/// u + v > 1); the outputs are untouched on error.
#[no_mangle]
pub unsafe extern "C" fn tsr_subdiv_evaluate(
    evaluator: *const tsr_subdiv_evaluator,
    n_points: usize,
    ptex_faces: *const u32,
    uv: *const f64,
    out_values: *mut f64,
    out_du: *mut f64,
    out_dv: *mut f64,
) -> tsr_status {
    guard(|| {
        let ev = &arg_ref(evaluator, "evaluator")?.0;
        let c = ev.components();
        let ptex = arg_slice(ptex_faces, n_points, "ptex_faces")?;
        let uv = arg_groups::<f64, 2>(uv, n_points, "uv")?;
        let n = count(n_points, c, "out")?;
        let values = arg_slice_mut(out_values, n, "out_values")?;
        let du = super::arg_opt_slice_mut(out_du, n, "out_du")?;
        let dv = super::arg_opt_slice_mut(out_dv, n, "out_dv")?;
        let s = tessera::parallel::install(|| ev.evaluate_many(ptex, uv))??;
        values.copy_from_slice(&s.values);
        if let Some(du) = du {
            du.copy_from_slice(&s.du);
        }
        if let Some(dv) = dv {
            dv.copy_from_slice(&s.dv);
        }
        Ok(())
    })
}

free_function! {
    /// Releases an evaluator. NULL is accepted and ignored.
    fn tsr_subdiv_evaluator_free(evaluator: tsr_subdiv_evaluator)
}

/// Loop limit positions and tangents at the vertices of a triangle mesh
/// (as OpenSubdiv's `Limit` at level 0 of a Loop refiner): mesh, tags
/// (holes ignored) and options (`boundary` only) as for
/// `tsr_subdiv_refine_catmark`, `values` n_vertices·components doubles;
/// writes n_vertices·components doubles to each output. Errors:
/// `TSR_ERROR_NULL_ARGUMENT`, `TSR_ERROR_INVALID_ARGUMENT` (bad mesh or
/// tags, a face that is not a triangle, `components` 0); the outputs are
/// untouched on error.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn tsr_subdiv_limit_loop(
    n_vertices: usize,
    offsets: *const usize,
    n_faces: usize,
    indices: *const u32,
    tags: *const tsr_subdiv_tags,
    options: *const tsr_subdiv_options,
    values: *const f64,
    components: usize,
    out_positions: *mut f64,
    out_tangents1: *mut f64,
    out_tangents2: *mut f64,
) -> tsr_status {
    guard(|| {
        // SAFETY: the caller's arguments, as documented.
        let (offsets, indices, tags, options) =
            unsafe { mesh_from_c(n_vertices, offsets, n_faces, indices, tags, options) }?;
        if components == 0 {
            return Err(Error::invalid("components is 0"));
        }
        let n = count(n_vertices, components, "values")?;
        let values = arg_slice(values, n, "values")?;
        let p = arg_slice_mut(out_positions, n, "out_positions")?;
        let t1 = arg_slice_mut(out_tangents1, n, "out_tangents1")?;
        let t2 = arg_slice_mut(out_tangents2, n, "out_tangents2")?;
        let level = tessera::subdiv::Level::new(
            n_vertices,
            offsets,
            indices,
            &tags.creases,
            &tags.corners,
            &[],
        )?;
        let limit = tessera::parallel::install(|| {
            tessera::subdiv::limit_loop(&level, options.boundary, values, components)
        })??;
        p.copy_from_slice(&limit.positions);
        t1.copy_from_slice(&limit.tangents1);
        t2.copy_from_slice(&limit.tangents2);
        Ok(())
    })
}
