//! The `tessera surf-info` and `tessera surf-convert` commands: the report of
//! a closed cube and of an open box, conversion between formats, and errors
//! (the library's message, exit status 1).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use tessera::io::{read_surface, write_surface};
use tessera::surface::shapes::cube;
use tessera::surface::SurfaceMesh;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("surface-cli-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tessera(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tessera"))
        .args(args)
        .output()
        .expect("run tessera")
}

fn stdout(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn surfinfo_reports_the_cube_and_an_open_box() {
    let dir = scratch("info");
    let path = dir.join("cube.ply");
    write_surface(&cube(), &path).unwrap();
    let text = stdout(&tessera(&["surf-info".as_ref(), path.as_os_str()]));
    for line in [
        "vertices 8, faces 6 (0 triangles, 6 quads, 0 other polygons), indices 24",
        "normals no, attributes: none",
        "edges 12, boundary edges 0, non-manifold edges 0, inconsistently oriented edges 0",
        "edge-manifold yes, closed yes, consistently oriented yes, Euler characteristic 2",
        "area 6.000000000e0",
        "volume 1.000000000e0\n",
        "bounding box min 0.000000000e0 0.000000000e0 0.000000000e0, max 1.000000000e0 \
         1.000000000e0 1.000000000e0",
    ] {
        assert!(text.contains(line), "missing {line:?} in\n{text}");
    }
    // The box without its top: 4 boundary edges, χ = 1, open.
    let c = cube();
    let faces: Vec<&[u32]> = c.faces().filter(|f| f != &[4, 5, 7, 6]).collect();
    let open = SurfaceMesh::from_faces(c.positions().to_vec(), faces).unwrap();
    let path = dir.join("box.obj");
    write_surface(&open, &path).unwrap();
    let text = stdout(&tessera(&["surf-info".as_ref(), path.as_os_str()]));
    assert!(text.contains("boundary edges 4,"), "{text}");
    assert!(
        text.contains(
            "edge-manifold yes, closed no, consistently oriented yes, Euler characteristic 1"
        ),
        "{text}"
    );
    assert!(text.contains("depends on the origin"), "{text}");
}

#[test]
fn surf_convert_converts_by_extension_and_reports_errors() {
    let dir = scratch("convert");
    let input = dir.join("cube.off");
    write_surface(&cube(), &input).unwrap();
    for ext in ["ply", "obj", "vtk", "stl"] {
        let output = dir.join(format!("cube.{ext}"));
        let text = stdout(&tessera(&[
            "surf-convert".as_ref(),
            input.as_os_str(),
            "-o".as_ref(),
            output.as_os_str(),
        ]));
        assert!(text.contains("wrote"), "{text}");
        let m = read_surface(&output).unwrap();
        if ext == "stl" {
            assert_eq!((m.num_vertices(), m.num_faces()), (8, 12));
        } else {
            assert_eq!(m, cube(), "{ext}");
        }
    }
    // Errors: the library's message on stderr, exit status 1.
    let out = tessera(&["surf-info".as_ref(), dir.join("missing.ply").as_os_str()]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("tessera: ") && err.contains("missing.ply"),
        "{err}"
    );
    let bad = dir.join("bad.off");
    std::fs::write(&bad, "COFF\n").unwrap();
    let out = tessera(&[
        "surf-convert".as_ref(),
        bad.as_os_str(),
        "-o".as_ref(),
        dir.join("x.ply").as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("\"COFF\" files are not supported"), "{err}");
    let out = tessera(&[
        "surf-convert".as_ref(),
        input.as_os_str(),
        "-o".as_ref(),
        dir.join("x.dxf").as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown surface mesh format"));
}
