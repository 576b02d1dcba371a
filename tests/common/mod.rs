//! Helpers shared by the integration tests (each test file that uses them
//! declares `mod common;`).
#![allow(dead_code)]

use std::path::PathBuf;

/// Least-squares slope of log(err) against log(h): the observed order of
/// convergence.
pub fn slope(h: &[f64], err: &[f64]) -> f64 {
    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// A file from Debian's mayavi2 package: under TSR_REAL_DATA_ROOT when set
/// (./scripts/test fetches the package; then the file must exist), else at
/// its installed path, else None (the caller skips, with a note).
pub fn mayavi_file(path: &str) -> Option<PathBuf> {
    if let Some(root) = std::env::var_os("TSR_REAL_DATA_ROOT") {
        let p = PathBuf::from(root).join(path.trim_start_matches('/'));
        assert!(
            p.exists(),
            "{} missing under TSR_REAL_DATA_ROOT",
            p.display()
        );
        return Some(p);
    }
    let p = PathBuf::from(path);
    if !p.exists() {
        eprintln!(
            "skipped: {path} not found (install Debian's mayavi2 package, or run ./scripts/test)"
        );
    }
    p.exists().then_some(p)
}

/// The wgpu device (lavapipe where there is no GPU), or `None` with a
/// message when the machine has none: the GPU tests then skip.
pub fn gpu() -> Option<tessera::render::gpu::Gpu> {
    match tessera::render::gpu::Gpu::new() {
        Ok(g) => {
            eprintln!("GPU: {} ({})", g.adapter_name(), g.backend());
            Some(g)
        }
        Err(e) => {
            eprintln!("no GPU device, test skipped: {e}");
            None
        }
    }
}

/// A perspective view of the unit box [−1, 1]³ from a diagonal (the render
/// tests' camera).
pub fn diagonal_camera() -> tessera::render::Camera {
    tessera::render::Camera {
        eye: [2.2, 1.6, 3.0],
        target: [0.0, 0.0, 0.0],
        up: [0.0, 1.0, 0.0],
        projection: tessera::render::Projection::Perspective {
            fov_y_degrees: 40.0,
        },
    }
}

/// A fresh scratch directory `<prefix>-<name>` under the test target's
/// temporary directory.
pub fn scratch(prefix: &str, name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{prefix}-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `op` with a progress callback that records every fraction, checks
/// that they increase and end at 1, then with callbacks that cancel at the
/// first report and half way, which must fail with `Cancelled`. Returns the
/// result of the run that went through.
pub fn check_progress<T>(
    op: impl Fn(Option<tessera::progress::Callback<'_>>) -> tessera::Result<T>,
) -> T {
    let seen = std::sync::Mutex::new(Vec::new());
    let record = |f: f64| {
        seen.lock().unwrap().push(f);
        true
    };
    let out = op(Some(&record)).expect("the run with progress succeeds");
    let seen = seen.into_inner().unwrap();
    assert!(!seen.is_empty(), "no progress reported");
    assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
    assert!(seen.iter().all(|f| (0.0..=1.0).contains(f)), "{seen:?}");
    assert_eq!(seen.last(), Some(&1.0), "{seen:?}");
    for stop_at in [0.0, 0.5] {
        let stop = |f: f64| f < stop_at;
        let e = op(Some(&stop)).err().map(|e| e.kind);
        assert_eq!(
            e,
            Some(tessera::ErrorKind::Cancelled),
            "cancel at {stop_at}"
        );
    }
    out
}

/// The tets as sorted vertex quadruples, sorted (orientation and rotation
/// aside, the combinatorial triangulation).
pub fn tet_set(m: &tessera::tet::TetMesh) -> Vec<[u32; 4]> {
    let mut t: Vec<[u32; 4]> = m
        .tets()
        .iter()
        .map(|t| {
            let mut t = *t;
            t.sort_unstable();
            t
        })
        .collect();
    t.sort_unstable();
    t
}
