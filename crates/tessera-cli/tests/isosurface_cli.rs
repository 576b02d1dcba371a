//! The `tessera isosurface` command: the surface it writes equals the
//! library's, the summary line, the VTK face rule, and errors.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use tessera::contour::{marching_cubes, AmbiguousFaces, IsosurfaceOptions};
use tessera::grid::marschner_lobb;
use tessera::io::{self, nrrd};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("isosurface-cli-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tessera(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tessera"))
        .arg("isosurface")
        .args(args)
        .output()
        .expect("run tessera")
}

#[test]
fn writes_the_library_surface() {
    let dir = scratch("ok");
    let g = marschner_lobb(24).unwrap();
    let volume = dir.join("ml.nrrd");
    nrrd::write(&g, &volume, &Default::default()).unwrap();
    let out = dir.join("s.ply");
    let (v, o) = (volume.to_str().unwrap(), out.to_str().unwrap());
    let run = tessera(&[v, "--iso", "0.5", "-o", o]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let expected = marching_cubes(&g, 0.5, &IsosurfaceOptions::default()).unwrap();
    let written = io::read_surface(&out).unwrap();
    assert_eq!(written.positions(), expected.positions());
    assert_eq!(written.indices(), expected.indices());
    assert_eq!(written.normals(), expected.normals());
    assert!(
        stdout.contains(&format!("{} faces", expected.num_faces())),
        "{stdout}"
    );
    assert!(stdout.contains("edge-manifold true"), "{stdout}");

    // Each face rule by name, without normals; a negative iso-value parses.
    for (name, rule) in [
        ("join-above", AmbiguousFaces::JoinAbove),
        ("separate-above", AmbiguousFaces::SeparateAbove),
        ("vtk", AmbiguousFaces::Vtk),
    ] {
        let run = tessera(&[
            v,
            "--iso",
            "0.5",
            "-o",
            o,
            "--no-normals",
            "--ambiguous",
            name,
        ]);
        assert!(run.status.success(), "{name}");
        let options = IsosurfaceOptions {
            normals: false,
            ambiguous_faces: rule,
            ..Default::default()
        };
        let expected = marching_cubes(&g, 0.5, &options).unwrap();
        let written = io::read_surface(&out).unwrap();
        assert!(written.normals().is_none());
        assert_eq!(written.indices(), expected.indices(), "{name}");
    }
    let run = tessera(&[v, "--iso", "-3", "-o", o]);
    assert!(run.status.success());
    assert_eq!(io::read_surface(&out).unwrap().num_faces(), 0);
}

#[test]
fn contours_a_tet_mesh_attribute() {
    let dir = scratch("tets");
    let g = marschner_lobb(12).unwrap();
    let mesh = tessera::tet::tetrahedralize_grid(&g, tessera::tet::CellSplit::Five).unwrap();
    let path = dir.join("m.vtk");
    io::write_tetmesh(&path, &mesh).unwrap();
    let out = dir.join("t.ply");
    let (m, o) = (path.to_str().unwrap(), out.to_str().unwrap());
    let run = tessera(&[m, "--attribute", "scalars", "--iso", "0.5", "-o", o]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let mesh = tessera::tet::TetMesh::from_data(mesh, Default::default()).unwrap();
    let expected = tessera::contour::marching_tetrahedra(&mesh, 0, 0.5).unwrap();
    assert_eq!(
        io::read_surface(&out).unwrap().num_faces(),
        expected.num_faces()
    );
    let run = tessera(&[m, "--attribute", "nope", "--iso", "0.5", "-o", o]);
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("nope"));
}

#[test]
fn reports_errors() {
    let dir = scratch("err");
    let out = dir.join("s.ply");
    let run = tessera(&[
        dir.join("missing.nrrd").to_str().unwrap(),
        "--iso",
        "0.5",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("missing.nrrd"));
    assert!(!out.exists());
}
