//! The `tessera tile` command: a label volume and a polygon-stack file in,
//! a closed surface out, the checks printed; errors name what is wrong.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use tessera::grid::Grid;
use tessera::io::{self, nrrd, polygon_stack};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("tile-cli-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tessera(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tessera"))
        .arg("tile")
        .args(args)
        .output()
        .expect("run tessera")
}

/// A 24³ volume whose label 2 is the ball of radius 8 about its centre.
fn ball_labels() -> Grid {
    let n = 24;
    let mut v = vec![0.0f32; n * n * n];
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let d = |c: usize| c as f64 - 11.5;
                if d(i).powi(2) + d(j).powi(2) + d(k).powi(2) <= 64.0 {
                    v[i + n * (j + n * k)] = 2.0;
                }
            }
        }
    }
    Grid::new([n; 3], [0.0; 3], [1.0; 3], v).unwrap()
}

#[test]
fn a_label_and_its_stack_tile_to_the_same_closed_surface() {
    let dir = scratch("ok");
    let volume = dir.join("labels.nrrd");
    nrrd::write(&ball_labels(), &volume, &Default::default()).unwrap();
    let (surface, v) = (dir.join("ball.ply"), volume.to_str().unwrap());
    let run = tessera(&[
        v,
        "--label",
        "2",
        "--every",
        "2",
        "-o",
        surface.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(
        stdout.contains(
            "checks passed: closed yes, edge-manifold yes, oriented yes, self-intersections 0, \
             contour edges missing 0, triangles across slice planes 0; Euler characteristic 2"
        ),
        "{stdout}"
    );
    let mesh = io::read_surface(&surface).unwrap();
    let t = mesh.topology();
    assert!(t.is_closed() && t.is_consistently_oriented());
    let ball = 4.0 / 3.0 * std::f64::consts::PI * 512.0;
    assert!(
        mesh.volume() > 0.7 * ball && mesh.volume() < 1.1 * ball,
        "{}",
        mesh.volume()
    );
    // The same stack through a file gives the same surface.
    let stack = tessera::contour::PolygonStack::from_label(&ball_labels(), 2.0, 2, 2).unwrap();
    let text = dir.join("ball.txt");
    polygon_stack::write(&text, &stack).unwrap();
    let again = dir.join("again.ply");
    let run = tessera(&[text.to_str().unwrap(), "-o", again.to_str().unwrap()]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let same = io::read_surface(&again).unwrap();
    assert_eq!(same.positions(), mesh.positions());
    assert_eq!(same.indices(), mesh.indices());
    // One slice alone tiles only with roofed ends.
    let single = dir.join("single.txt");
    let one = tessera::contour::PolygonStack::new(2, vec![stack.slices()[5].clone()]).unwrap();
    polygon_stack::write(&single, &one).unwrap();
    let lens = dir.join("lens.ply");
    let (single, lens_path) = (single.to_str().unwrap(), lens.to_str().unwrap());
    let run = tessera(&[single, "-o", lens_path]);
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("end_roof > 0"));
    let run = tessera(&[single, "--end-roof", "0.5", "-o", lens_path]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success() && stdout.contains("checks passed"),
        "{stdout}"
    );
}

#[test]
fn errors_name_the_problem() {
    let dir = scratch("errors");
    let volume = dir.join("labels.nrrd");
    nrrd::write(&ball_labels(), &volume, &Default::default()).unwrap();
    let (v, o) = (volume.to_str().unwrap(), dir.join("s.ply"));
    let o = o.to_str().unwrap();
    let run = tessera(&[v, "--label", "5", "-o", o]);
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("label 5 is absent from the volume"),
        "{stderr}"
    );
    // --every needs --label.
    assert_eq!(
        tessera(&[v, "--every", "2", "-o", o]).status.code(),
        Some(2)
    );
    // Marching squares of the Marschner–Lobb volume leaves open contours.
    let ml = dir.join("ml.txt");
    let stack = tessera::contour::PolygonStack::from_grid(
        &tessera::grid::marschner_lobb(21).unwrap(),
        2,
        0.5,
    )
    .unwrap();
    polygon_stack::write(&ml, &stack).unwrap();
    let run = tessera(&[ml.to_str().unwrap(), "-o", o]);
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("open (tiling needs closed contours)"),
        "{stderr}"
    );
}

#[test]
fn a_structure_set_lists_its_rois_and_tiles_one() {
    let Some(root) = std::env::var_os("TSR_REAL_DATA_ROOT") else {
        eprintln!("skipped: TSR_REAL_DATA_ROOT is not set (./scripts/test fetches rtstruct.dcm)");
        return;
    };
    let rs = PathBuf::from(root).join("pydicom/data/test_files/rtstruct.dcm");
    let rs = rs.to_str().unwrap();
    let run = tessera(&[rs, "--list"]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert_eq!(
        stdout,
        "ROI 1 \"patient\": 3 contours, 3 closed planar, ROIVolume 49200\n\
         ROI 2 \"Isocenter 1\": 1 contours, 0 closed planar\n\
         ROI 3 \"Isocenter 2\": 1 contours, 0 closed planar\n"
    );
    let dir = scratch("rtstruct");
    let out = dir.join("patient.stl");
    let run = tessera(&[rs, "--roi", "patient", "-o", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success() && stdout.contains("checks passed"),
        "{stdout}"
    );
    assert!(stdout.contains("volume 2400000.000000"), "{stdout}");
    let run = tessera(&[rs, "--roi", "Lung", "-o", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("no ROI is named \"Lung\""));
}

#[test]
fn tets_fill_the_tiled_surface_and_are_written() {
    let dir = scratch("tets");
    let volume = dir.join("labels.nrrd");
    nrrd::write(&ball_labels(), &volume, &Default::default()).unwrap();
    let (surface, mesh) = (dir.join("ball.ply"), dir.join("ball.vtk"));
    let v = volume.to_str().unwrap();
    let args = [
        v,
        "--label",
        "2",
        "--every",
        "2",
        "-o",
        surface.to_str().unwrap(),
    ];
    let mut with_tets = args.to_vec();
    with_tets.extend(["--tets", mesh.to_str().unwrap()]);
    let run = tessera(&with_tets);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(
        stdout.contains("tet checks passed: inverted 0, boundary is the surface yes"),
        "{stdout}"
    );
    let data = io::read_tetmesh(&mesh).unwrap();
    let s = io::read_surface(&surface).unwrap();
    assert!(data.points.len() >= s.num_vertices());
    // An unknown mesh format is refused before anything is written.
    let (surface2, bad) = (dir.join("again.ply"), dir.join("ball.msh"));
    let mut wrong = args.to_vec();
    wrong[6] = surface2.to_str().unwrap();
    wrong.extend(["--tets", bad.to_str().unwrap()]);
    let run = tessera(&wrong);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        !run.status.success() && stderr.contains("unknown tetrahedral mesh format"),
        "{stderr}"
    );
    assert!(!surface2.exists() && !bad.exists());
}
