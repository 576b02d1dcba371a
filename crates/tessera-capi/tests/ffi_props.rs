//! Property tests of the C ABI with fixed seeds: random argument tuples for
//! each entry family (NULLs, zero and huge sizes, NaN, infinities, extreme
//! magnitudes, mismatched lengths, out-of-range indices, huge level
//! counts) must give a status other than `TSR_ERROR_INTERNAL` (a caught
//! panic), a non-empty message on failure, and outputs left untouched on
//! failure. Buffers are always as long as the count passed with them
//! (a C caller that lies about a length is outside any API's reach); huge
//! counts go with NULL pointers or with arguments that are not lengths
//! (dimensions, levels, cell counts).

use std::ffi::CStr;
use std::ptr::{null, null_mut};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use tessera_capi::enums::*;
use tessera_capi::grid::*;
use tessera_capi::hexmesh::*;
use tessera_capi::isosurface::*;
use tessera_capi::recon::{tsr_grid_resample, tsr_kernel_default, tsr_sampler_options_default};
use tessera_capi::subdiv::*;
use tessera_capi::subdiv_curve::*;
use tessera_capi::surface::*;
use tessera_capi::tet::*;
use tessera_capi::{tsr_last_error_message, tsr_status};

/// A sentinel an out-pointer holds before the call: it must still hold it
/// after a failure.
const SENTINEL: usize = 0x5e47_1e00;

fn message() -> String {
    // SAFETY: the library returns a valid NUL-terminated thread-local string.
    unsafe { CStr::from_ptr(tsr_last_error_message()) }
        .to_string_lossy()
        .into_owned()
}

/// The checks every call gets: no caught panic, a message on failure, and
/// `untouched` (the outputs as they were) on failure.
fn check(what: &str, status: tsr_status, untouched: bool) -> Result<(), TestCaseError> {
    prop_assert_ne!(
        status,
        tsr_status::TSR_ERROR_INTERNAL,
        "{}: internal error {}",
        what,
        message()
    );
    if status != tsr_status::TSR_OK {
        prop_assert!(
            !message().is_empty(),
            "{}: {:?} without a message",
            what,
            status
        );
        prop_assert!(untouched, "{}: {:?} changed an output", what, status);
    }
    Ok(())
}

/// Runs `cases` cases of `strategy` through `test` with a fixed seed.
fn run<S: Strategy>(
    seed: u8,
    cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{e}");
    }
}

/// Doubles of every kind: ordinary, zero, extreme, subnormal, non-finite.
fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0..10.0f64,
        1 => Just(0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-1e-300),
        1 => Just(4e-320),
        1 => Just(f64::MAX),
    ]
}

/// Coordinates: mostly ordinary, at one common scale 10^k for the case.
fn coords(n: std::ops::Range<usize>) -> impl Strategy<Value = Vec<f64>> {
    (
        prop::collection::vec(
            prop_oneof![8 => -1.0..1.0f64, 1 => any_f64()],
            n.start * 3..n.end * 3,
        ),
        prop_oneof![4 => Just(0i32), 1 => -320..320i32],
    )
        .prop_map(|(mut v, k)| {
            v.truncate(v.len() / 3 * 3);
            let s = 10f64.powi(k);
            v.iter_mut().for_each(|x| *x *= s);
            v
        })
}

/// Counts that are not buffer lengths: small, or huge.
fn any_count() -> impl Strategy<Value = usize> {
    prop_oneof![
        6 => 0..6usize,
        1 => Just(1usize << 40),
        1 => Just(usize::MAX),
        1 => Just(usize::MAX / 3 + 1),
    ]
}

fn any_levels() -> impl Strategy<Value = u32> {
    prop_oneof![6 => 0..4u32, 1 => Just(40), 1 => Just(1_000_000), 1 => Just(u32::MAX)]
}

fn any_index(n: u32) -> impl Strategy<Value = u32> {
    prop_oneof![8 => 0..n.max(1), 1 => Just(n), 1 => Just(u32::MAX)]
}

/// A small valid grid (for the families that take one).
fn small_grid(dims: [usize; 3], values: &[f32]) -> *mut tsr_grid {
    let mut g = null_mut();
    let s = unsafe {
        tsr_grid_create(
            dims.as_ptr(),
            [0.0; 3].as_ptr(),
            [1.0; 3].as_ptr(),
            TSR_SCALAR_F32,
            values.as_ptr().cast(),
            values.len(),
            &mut g,
        )
    };
    assert_eq!(s, tsr_status::TSR_OK, "{}", message());
    g
}

#[test]
fn grid_creation() {
    let strategy = (
        [any_count(), any_count(), any_count()],
        [any_f64(), any_f64(), any_f64()],
        [any_f64(), any_f64(), any_f64()],
        0..7u32,
        prop::collection::vec(any_f64(), 0..80),
        any::<bool>(),
    );
    run(
        1,
        400,
        strategy,
        |(dims, origin, spacing, ty, data, null_data)| {
            let bytes: Vec<u8> = data
                .iter()
                .flat_map(|&x| (x as f32).to_ne_bytes())
                .collect();
            let width = match ty {
                1 => 1,
                2 | 3 => 2,
                _ => 4,
            };
            let count = bytes.len() / width;
            let mut out = SENTINEL as *mut tsr_grid;
            let s = unsafe {
                tsr_grid_create(
                    dims.as_ptr(),
                    origin.as_ptr(),
                    spacing.as_ptr(),
                    ty,
                    if null_data {
                        null()
                    } else {
                        bytes.as_ptr().cast()
                    },
                    count,
                    &mut out,
                )
            };
            check("tsr_grid_create", s, out as usize == SENTINEL)?;
            if s == tsr_status::TSR_OK {
                unsafe { tsr_grid_free(out) };
            }
            Ok(())
        },
    );
}

#[test]
fn grid_operations() {
    let strategy = (
        [1..5usize, 1..5usize, 1..5usize],
        any_f64(),
        coords(0..6),
        [any_count(), any_count(), any_count()],
        [any_f64(), any_f64(), any_f64()],
        0..8u32,
    );
    run(
        2,
        200,
        strategy,
        |(dims, x, points, rdims, spacing, which)| {
            let n = dims.iter().product::<usize>();
            let values: Vec<f32> = (0..n).map(|i| (i as f32 * 0.37).sin()).collect();
            let g = small_grid(dims, &values);
            let result = (|| {
                match which {
                    0..=2 => {
                        let mut out = SENTINEL as *mut tsr_surface;
                        let options = tsr_isosurface_options_default();
                        let s = unsafe { tsr_isosurface(g, x, &options, &mut out) };
                        check("tsr_isosurface", s, out as usize == SENTINEL)?;
                        if s == tsr_status::TSR_OK {
                            unsafe { tsr_surface_free(out) };
                        }
                    }
                    3 | 4 => {
                        let k = points.len() / 3;
                        let mut values = vec![-7.0f32; k];
                        let mut outside = SENTINEL;
                        let options = tsr_sample_options_default();
                        let s = unsafe {
                            tsr_grid_sample_batch(
                                g,
                                &options,
                                points.as_ptr(),
                                k,
                                values.as_mut_ptr(),
                                null_mut(),
                                null_mut(),
                                &mut outside,
                            )
                        };
                        let untouched = values.iter().all(|&v| v == -7.0) && outside == SENTINEL;
                        check("tsr_grid_sample_batch", s, untouched)?;
                    }
                    5 | 6 => {
                        let mut out = SENTINEL as *mut tsr_grid;
                        let kernel = tsr_kernel_default();
                        let options = tsr_sampler_options_default();
                        let s = unsafe {
                            tsr_grid_resample(
                                g,
                                &kernel,
                                rdims.as_ptr(),
                                [x, 0.0, 0.0].as_ptr(),
                                spacing.as_ptr(),
                                &options,
                                &mut out,
                            )
                        };
                        check("tsr_grid_resample", s, out as usize == SENTINEL)?;
                        if s == tsr_status::TSR_OK {
                            unsafe { tsr_grid_free(out) };
                        }
                    }
                    _ => {
                        let mut out = SENTINEL as *mut tsr_tetmesh;
                        let s = unsafe { tsr_tetmesh_from_grid(g, rdims[0] as u32, &mut out) };
                        check("tsr_tetmesh_from_grid", s, out as usize == SENTINEL)?;
                        if s == tsr_status::TSR_OK {
                            unsafe { tsr_tetmesh_free(out) };
                        }
                    }
                }
                Ok(())
            })();
            unsafe { tsr_grid_free(g) };
            result
        },
    );
}

#[test]
fn tet_meshes_and_delaunay() {
    let strategy = (
        coords(0..9),
        prop::collection::vec(any_index(9), 0..20),
        coords(1..2),
        any_index(4),
        any::<bool>(),
    );
    run(3, 300, strategy, |(points, tets, query, hint, delaunay)| {
        let n = points.len() / 3;
        let mut mesh = SENTINEL as *mut tsr_tetmesh;
        let s = if delaunay {
            let s = unsafe { tsr_delaunay(points.as_ptr(), n, &mut mesh) };
            check("tsr_delaunay", s, mesh as usize == SENTINEL)?;
            s
        } else {
            let options = tsr_tetmesh_options_default();
            let nt = tets.len() / 4;
            let s = unsafe {
                tsr_tetmesh_create(points.as_ptr(), n, tets.as_ptr(), nt, &options, &mut mesh)
            };
            check("tsr_tetmesh_create", s, mesh as usize == SENTINEL)?;
            s
        };
        if s != tsr_status::TSR_OK {
            return Ok(());
        }
        let (mut tet, mut w) = (SENTINEL as u32, [-7.0; 4]);
        let s = unsafe {
            tsr_tetmesh_locate_point(mesh, query.as_ptr(), hint, &mut tet, w.as_mut_ptr())
        };
        let r = check(
            "tsr_tetmesh_locate_point",
            s,
            tet == SENTINEL as u32 && w == [-7.0; 4],
        );
        if s == tsr_status::TSR_OK && tet != u32::MAX {
            // Inside: barycentric weights are finite and sum to 1.
            let sum: f64 = w.iter().sum();
            prop_assert!(w.iter().all(|x| x.is_finite()), "weights {:?}", w);
            prop_assert!((sum - 1.0).abs() < 1e-9, "weights {:?} sum to {}", w, sum);
        }
        let mut stats = std::mem::MaybeUninit::<tsr_tet_quality_stats>::zeroed();
        let s = unsafe { tsr_tetmesh_quality_stats(mesh, stats.as_mut_ptr()) };
        let r2 = check("tsr_tetmesh_quality_stats", s, true);
        unsafe { tsr_tetmesh_free(mesh) };
        r.and(r2)
    });
}

/// Faces as offsets into indices: a random partition, sometimes broken.
fn faces(nv: u32) -> impl Strategy<Value = (Vec<usize>, Vec<u32>)> {
    (
        prop::collection::vec(prop_oneof![8 => 3..5usize, 1 => 0..3usize], 0..8),
        prop::collection::vec(any_index(nv), 40),
        any::<bool>(),
    )
        .prop_map(|(sizes, pool, broken)| {
            let mut offsets = vec![0];
            for s in sizes {
                offsets.push(offsets[offsets.len() - 1] + s);
            }
            let total = offsets[offsets.len() - 1].min(pool.len());
            offsets.iter_mut().for_each(|o| *o = (*o).min(total));
            if broken && offsets.len() > 1 {
                offsets.swap(0, 1);
            }
            (offsets, pool[..total].to_vec())
        })
}

#[test]
fn surfaces_and_subdivision() {
    let strategy = (coords(0..8), faces(8), any_levels(), 0..4u32);
    run(
        4,
        300,
        strategy,
        |(positions, (offsets, indices), levels, scheme)| {
            let nv = positions.len() / 3;
            let nf = offsets.len() - 1;
            let mut out = SENTINEL as *mut tsr_surface;
            let options = tsr_subdiv_options_default();
            let (name, s) = match scheme {
                0 => ("tsr_surface_create", unsafe {
                    tsr_surface_create(
                        positions.as_ptr(),
                        nv,
                        offsets.as_ptr(),
                        indices.as_ptr(),
                        nf,
                        &mut out,
                    )
                }),
                1 => ("tsr_subdivide_catmark", unsafe {
                    tsr_subdivide_catmark(
                        positions.as_ptr(),
                        nv,
                        offsets.as_ptr(),
                        nf,
                        indices.as_ptr(),
                        null(),
                        &options,
                        levels,
                        &mut out,
                    )
                }),
                2 => ("tsr_subdivide_loop", unsafe {
                    tsr_subdivide_loop(
                        positions.as_ptr(),
                        nv,
                        offsets.as_ptr(),
                        nf,
                        indices.as_ptr(),
                        null(),
                        &options,
                        levels,
                        &mut out,
                    )
                }),
                _ => ("tsr_subdivide_butterfly", unsafe {
                    tsr_subdivide_butterfly(
                        positions.as_ptr(),
                        nv,
                        indices.as_ptr(),
                        indices.len() / 3,
                        levels,
                        &mut out,
                    )
                }),
            };
            check(name, s, out as usize == SENTINEL)?;
            if s == tsr_status::TSR_OK {
                let mut area = -7.0;
                let sa = unsafe { tsr_surface_area(out, &mut area) };
                check("tsr_surface_area", sa, area == -7.0)?;
                unsafe { tsr_surface_free(out) };
            }
            Ok(())
        },
    );
}

#[test]
fn curves() {
    let strategy = (
        prop::collection::vec(any_f64(), 0..12),
        prop_oneof![4 => 1..4usize, 1 => Just(0usize), 1 => Just(usize::MAX)],
        0..3u32,
        0..4u32,
        any_f64(),
        any_levels(),
        prop_oneof![Just(0usize), 0..64usize, Just(4096usize)],
    );
    run(
        5,
        300,
        strategy,
        |(points, components, closed, scheme, tension, levels, capacity)| {
            let n = if components == 0 || components == usize::MAX {
                points.len()
            } else {
                points.len() / components
            };
            let mut out = vec![-7.0; capacity];
            let mut n_out = SENTINEL;
            let s = unsafe {
                tsr_subdivide_curve(
                    points.as_ptr(),
                    n,
                    components,
                    closed,
                    scheme,
                    tension,
                    levels,
                    if capacity == 0 {
                        null_mut()
                    } else {
                        out.as_mut_ptr()
                    },
                    capacity,
                    &mut n_out,
                )
            };
            // A size query (capacity too small) reports the size needed in
            // `n_out` with its error; every other failure leaves it.
            let untouched = out.iter().all(|&v| v == -7.0)
                && (n_out == SENTINEL || s == tsr_status::TSR_ERROR_INVALID_ARGUMENT);
            check("tsr_subdivide_curve", s, untouched)
        },
    );
}

#[test]
fn hex_meshes() {
    let strategy = (
        [any_count(), any_count(), any_count()],
        [any_f64(), any_f64(), any_f64()],
        any_levels(),
    );
    run(6, 200, strategy, |(n, size, levels)| {
        let mut mesh = SENTINEL as *mut tsr_hexmesh;
        let s =
            unsafe { tsr_hexmesh_block(n[0], n[1], n[2], size[0], size[1], size[2], &mut mesh) };
        check("tsr_hexmesh_block", s, mesh as usize == SENTINEL)?;
        if s != tsr_status::TSR_OK {
            return Ok(());
        }
        let mut out = SENTINEL as *mut tsr_hexmesh;
        let options = tsr_mlcs_options_default();
        // At most 3 levels on blocks of up to 5³ hexes (64 000 × 125):
        // larger level counts must be refused, not run.
        let levels = if levels <= 3 && n.iter().product::<usize>() <= 8 {
            levels
        } else {
            levels.max(12)
        };
        let s = unsafe { tsr_hexmesh_subdivide(mesh, levels, null(), &options, &mut out) };
        let r = check("tsr_hexmesh_subdivide", s, out as usize == SENTINEL);
        if s == tsr_status::TSR_OK {
            unsafe { tsr_hexmesh_free(out) };
        }
        unsafe { tsr_hexmesh_free(mesh) };
        r
    });
}
