//! The `tessera slices` command: every slice or one, the file it writes
//! (equal to the library's stack), the summary line, and errors.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use tessera::contour::PolygonStack;
use tessera::grid::marschner_lobb;
use tessera::io::{nrrd, polygon_stack};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("slices-cli-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tessera(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tessera"))
        .arg("slices")
        .args(args)
        .output()
        .expect("run tessera")
}

#[test]
fn writes_the_stack_and_a_summary() {
    let dir = scratch("ok");
    let g = marschner_lobb(21).unwrap();
    let volume = dir.join("ml.nrrd");
    nrrd::write(&g, &volume, &Default::default()).unwrap();
    let out = dir.join("c.txt");
    let (v, o) = (volume.to_str().unwrap(), out.to_str().unwrap());

    let run = tessera(&[v, "--axis", "z", "--iso", "0.5", "-o", o]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let want = PolygonStack::from_grid(&g, 2, 0.5).unwrap();
    assert_eq!(polygon_stack::read(&out).unwrap(), want);
    let c = want.counts();
    let line = format!(
        "wrote {o}: 21 slices, {} contours ({} closed, {} open), {} points\n",
        c.closed + c.open,
        c.closed,
        c.open,
        c.points
    );
    assert_eq!(stdout, line);

    let run = tessera(&[v, "--axis", "y", "--iso", "0.5", "--index", "10", "-o", o]);
    assert!(run.status.success());
    assert_eq!(
        polygon_stack::read(&out).unwrap(),
        PolygonStack::from_slice(&g, 1, 10, 0.5).unwrap()
    );
    assert!(String::from_utf8_lossy(&run.stdout).contains(": 1 slice, "));
}

#[test]
fn errors_exit_1_with_the_message() {
    let dir = scratch("err");
    let g = marschner_lobb(5).unwrap();
    let volume = dir.join("ml.nrrd");
    nrrd::write(&g, &volume, &Default::default()).unwrap();
    let (v, o) = (volume.to_str().unwrap(), dir.join("c.txt"));
    let run = tessera(&[v, "--iso", "0.5", "--index", "5", "-o", o.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("slice index 5 is out of range"), "{stderr}");
    assert!(!o.exists(), "nothing is written on error");
    let run = tessera(&[v, "--iso", "nan", "-o", o.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("not finite"));
    let missing = dir.join("missing.nrrd");
    let run = tessera(&[missing.to_str().unwrap(), "--iso", "0.5", "-o", "x.txt"]);
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("missing.nrrd"));
}
