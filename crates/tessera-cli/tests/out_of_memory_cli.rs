//! Running out of memory is an error, never an abort, a panic or a hang
//! (issue 22, item 1): the reproducers, each under the address-space limit
//! it was found with (`ulimit -v 4000000`), and a sweep of level counts
//! under smaller limits, where some runs fit, some are refused by the
//! estimate before any work and the rest must fail cleanly when an
//! allocation does.

use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use tessera::contour::{marching_cubes, IsosurfaceOptions};
use tessera::grid::marschner_lobb;
use tessera::io::write_surface;
use tessera::surface::shapes::{cube, icosahedron};

#[path = "../../../tests/common/mod.rs"]
mod common;

/// What a limited run left: exit code (None for a signal), stderr, seconds.
struct Run {
    code: Option<i32>,
    signal: Option<i32>,
    stderr: String,
    seconds: f64,
}

/// Runs `tessera args` under `ulimit -v limit_kib` with extra environment
/// `env`, killing it after `timeout` (a hang fails the test).
fn limited(limit_kib: u64, env: &[(&str, &str)], args: &[&str], timeout: Duration) -> Run {
    let start = Instant::now();
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {limit_kib} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_tessera"))
        .args(args)
        .envs(env.iter().copied())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sh runs");
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > timeout {
            child.kill().ok();
            panic!("tessera {args:?} under {limit_kib} KiB hung for {timeout:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().expect("output");
    Run {
        code: out.status.code(),
        signal: out.status.signal(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        seconds: start.elapsed().as_secs_f64(),
    }
}

/// Asserts `run` was refused as out of memory: exit status 1, the
/// estimate's message, no panic text.
fn assert_refused(run: &Run, what: &str) {
    assert_eq!(run.code, Some(1), "{what}: {:?} {}", run.signal, run.stderr);
    assert!(
        run.stderr.contains("this process can still allocate")
            || run.stderr.contains("cannot allocate"),
        "{what}: {}",
        run.stderr
    );
    assert!(!run.stderr.contains("panicked"), "{what}: {}", run.stderr);
}

fn written(dir: &Path, name: &str, mesh: &tessera::surface::SurfaceMesh) -> PathBuf {
    let path = dir.join(name);
    write_surface(mesh, &path).unwrap();
    path
}

const FOUR_GB: u64 = 4_000_000;
const SECONDS: Duration = Duration::from_secs(60);

#[test]
fn issue_reproducers_are_refused_cleanly() {
    let dir = common::scratch("oom-cli", "reproducers");
    let cube = written(&dir, "cube.off", &cube());
    let ico = written(&dir, "ico.off", &icosahedron());
    let (out, hex_out) = (dir.join("out.off"), dir.join("out.vtk"));
    // The issue's iso.ply: an isosurface (of Marschner–Lobb 10³ here, small
    // enough that 9 levels stay within 32-bit indices).
    let iso = marching_cubes(
        &marschner_lobb(10).unwrap(),
        0.5,
        &IsosurfaceOptions::default(),
    )
    .unwrap();
    let iso = written(&dir, "iso.ply", &iso);
    let (cube, ico, iso) = (
        cube.to_str().unwrap(),
        ico.to_str().unwrap(),
        iso.to_str().unwrap(),
    );
    let (o, h) = (out.to_str().unwrap(), hex_out.to_str().unwrap());
    let cases: [&[&str]; 10] = [
        &["subdivide", cube, "--levels", "11", "-o", o],
        &["subdivide", cube, "--levels", "12", "-o", o],
        &[
            "subdivide",
            cube,
            "--scheme",
            "centroid",
            "--levels",
            "11",
            "-o",
            o,
        ],
        &[
            "subdivide",
            cube,
            "--scheme",
            "centroid",
            "--levels",
            "12",
            "-o",
            o,
        ],
        &[
            "subdivide",
            ico,
            "--scheme",
            "loop",
            "--levels",
            "12",
            "-o",
            o,
        ],
        &[
            "subdivide",
            iso,
            "--scheme",
            "loop",
            "--levels",
            "9",
            "-o",
            o,
        ],
        &[
            "subdivide",
            ico,
            "--scheme",
            "butterfly",
            "--levels",
            "12",
            "-o",
            o,
        ],
        &["hex-subdivide", "block:2x2x2", "--levels", "8", "-o", h],
        &[
            "hex-subdivide",
            "block:2x2x2",
            "--levels",
            "4294967295",
            "-o",
            h,
        ],
        &["hex-subdivide", "block:300x300x300", "-o", h],
    ];
    for args in cases {
        let run = limited(FOUR_GB, &[("RUST_BACKTRACE", "1")], args, SECONDS);
        let what = format!("{args:?}");
        if args.contains(&"4294967295") {
            // Refused for its level count before any estimate.
            assert_eq!(run.code, Some(1), "{what}: {}", run.stderr);
            assert!(!run.stderr.contains("panicked"), "{what}: {}", run.stderr);
        } else {
            assert_refused(&run, &what);
        }
        assert!(
            run.seconds < 10.0,
            "{what} took {} s to refuse",
            run.seconds
        );
    }
}

/// Levels 1 to 11 of Catmull–Clark, Loop and butterfly under limits where
/// the estimate passes for some levels that then cannot be allocated in
/// full: every run ends with status 0 or a clean out-of-memory error, none
/// by a signal.
#[test]
fn level_sweep_under_small_limits_never_aborts() {
    let dir = common::scratch("oom-cli", "sweep");
    let cube = written(&dir, "cube.off", &cube());
    let ico = written(&dir, "ico.off", &icosahedron());
    let out = dir.join("out.off");
    let (cube, ico, out) = (
        cube.to_str().unwrap(),
        ico.to_str().unwrap(),
        out.to_str().unwrap(),
    );
    let mut outcomes = [0usize; 2];
    for limit in [450_000, 500_000] {
        for (input, scheme) in [(cube, "catmark"), (ico, "loop"), (ico, "butterfly")] {
            for levels in 5..=11 {
                let l = levels.to_string();
                let args = [
                    "subdivide",
                    input,
                    "--scheme",
                    scheme,
                    "--levels",
                    &l,
                    "-o",
                    out,
                ];
                let run = limited(limit, &[("RUST_BACKTRACE", "1")], &args, SECONDS);
                let what = format!("{args:?} under {limit} KiB");
                assert!(
                    run.signal.is_none(),
                    "{what}: signal {:?} {}",
                    run.signal,
                    run.stderr
                );
                eprintln!(
                    "{what}: {:?} in {:.1} s {}",
                    run.code,
                    run.seconds,
                    run.stderr.trim()
                );
                match run.code {
                    Some(0) => outcomes[0] += 1,
                    _ => {
                        assert_refused(&run, &what);
                        outcomes[1] += 1;
                        // Higher levels need more: refused too, skip them.
                        break;
                    }
                }
            }
        }
    }
    // The sweep spans both sides of the limit.
    assert!(outcomes[0] > 0 && outcomes[1] > 0, "{outcomes:?}");
}
