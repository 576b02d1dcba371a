//! Errors from reading files, as a user of the `tessera` command sees them
//! (issue 22, items 3 to 5): each names the file (and the line where there
//! is one), ends the run with status 1, and comes quickly even when a
//! header points at an endless device; help lists only the inputs that are
//! read; a render on a machine without a Wayland session prints no error.

mod cli;
#[path = "../../../tests/common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};
use std::time::Instant;

use cli::{failure, stdout, tessera};

fn scratch(name: &str) -> PathBuf {
    common::scratch("files-cli", name)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The message of a failed run, asserted to name `file` and hold `expected`.
fn error_naming(args: &[&str], file: &Path, expected: &str) -> String {
    let err = failure(&tessera(args));
    let named = format!("tessera: {}: ", file.display());
    assert!(err.starts_with(&named), "{args:?}: {err}");
    assert!(err.contains(expected), "{args:?}: {err}");
    err
}

#[cfg(unix)]
#[test]
fn a_header_pointing_at_dev_zero_fails_fast() {
    let dir = scratch("dev-zero");
    let header = dir.join("z.nhdr");
    std::fs::write(
        &header,
        "NRRD0004\ntype: float\ndimension: 3\nsizes: 12 12 12\nendian: little\n\
         encoding: raw\ndata file: /dev/zero\n",
    )
    .unwrap();
    let start = Instant::now();
    error_naming(
        &["info", s(&header)],
        Path::new("/dev/zero"),
        "too much data: expected 6912 bytes (1728 float32 samples), found more than 6912",
    );
    // 2.1 GB were read before; 6,913 bytes now. Generous for a loaded machine.
    assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
}

#[test]
fn random_bytes_named_obj_fail_with_the_line() {
    let dir = scratch("noise");
    let path = dir.join("noise.obj");
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let bytes: Vec<u8> = (0..4096)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 56) as u8
        })
        .collect();
    std::fs::write(&path, bytes).unwrap();
    error_naming(&["surf-info", s(&path)], &path, ": line ");
}

#[test]
fn obj_messages_use_the_files_own_indices() {
    let dir = scratch("obj-indices");
    let path = dir.join("t.obj");
    std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999\n").unwrap();
    error_naming(
        &["surf-info", s(&path)],
        &path,
        "line 4: vertex index 99999 is out of range (there are 3 vertices, numbered 1 to 3)",
    );
}

#[test]
fn mesh_validation_errors_name_the_mesh_file() {
    let dir = scratch("tet-validation");
    let node = "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 2 2 0\n";
    std::fs::write(dir.join("flat.node"), node).unwrap();
    std::fs::write(dir.join("flat.ele"), "1 4 0\n1 1 2 3 4\n").unwrap();
    let ele = dir.join("flat.ele");
    error_naming(&["tet-info", s(&ele)], &ele, "tet 0");
    let err = failure(&tessera(&["tet-info", s(&ele)]));
    assert!(err.contains("has zero volume"), "{err}");
    std::fs::write(dir.join("none.node"), node).unwrap();
    std::fs::write(dir.join("none.ele"), "0 4 0\n").unwrap();
    let ele = dir.join("none.ele");
    error_naming(&["tet-info", s(&ele)], &ele, "the mesh has no tets");
}

#[test]
fn tags_that_name_no_vertex_name_the_tags_file() {
    let dir = scratch("hex-tags");
    let tags = dir.join("t.tags");
    std::fs::write(&tags, "corner 100000\n").unwrap();
    let out = dir.join("o.vtk");
    error_naming(
        &[
            "hex-subdivide",
            "block:1x1x1",
            "--creases",
            s(&tags),
            "-o",
            s(&out),
        ],
        &tags,
        "tagged corner 100000 is not a vertex of the mesh (8 vertices)",
    );
}

#[test]
fn text_inputs_that_are_not_numbers_or_utf8_give_the_line() {
    let dir = scratch("text");
    let points = dir.join("p.txt");
    std::fs::write(&points, "0 0\n1 NaN\n2 0\n").unwrap();
    let out = dir.join("o.txt");
    error_naming(
        &["subdivide-curve", s(&points), "-o", s(&out)],
        &points,
        "line 2: value 2 is \"NaN\", expected a finite number",
    );
    std::fs::write(&points, b"0 0\n1 \xff\n").unwrap();
    error_naming(
        &["subdivide-curve", s(&points), "-o", s(&out)],
        &points,
        "line 2: not UTF-8 text (invalid byte at column 3",
    );
    let mesh = dir.join("q.obj");
    std::fs::write(&mesh, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").unwrap();
    let creases = dir.join("c.txt");
    std::fs::write(&creases, b"crease 0 1 2\n\xc3\x28\n").unwrap();
    let out = dir.join("o.obj");
    error_naming(
        &[
            "subdivide",
            s(&mesh),
            "--creases",
            s(&creases),
            "-o",
            s(&out),
        ],
        &creases,
        "line 2: not UTF-8 text (invalid byte at column 1",
    );
}

#[test]
fn help_lists_raw_only_where_it_is_written() {
    for command in ["isosurface", "render"] {
        let help = stdout(&tessera(&[command, "--help"]));
        assert!(!help.contains(".raw"), "{command}: {help}");
    }
    let help = stdout(&tessera(&["convert", "--help"]));
    assert!(
        help.contains("reads .nrrd, .nhdr or .vtk; writes .nrrd, .nhdr, .vtk or .raw"),
        "{help}"
    );
    let dir = scratch("raw");
    let raw = dir.join("v.raw");
    std::fs::write(&raw, [0u8; 8]).unwrap();
    error_naming(
        &["info", s(&raw)],
        &raw,
        "a .raw file holds samples without dims or type",
    );
}

#[test]
fn render_without_a_wayland_session_prints_no_error() {
    let dir = scratch("render-quiet");
    let volume = dir.join("ml.nrrd");
    stdout(&tessera(&["marschner-lobb", "-n", "8", "-o", s(&volume)]));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tessera"))
        .args(["render", s(&volume), "-o", s(&dir.join("ml.png"))])
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("NODEVICE_SELECT")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        !stderr.contains("XDG_RUNTIME_DIR"),
        "the device probe printed: {stderr}"
    );
}

/// One CLI convention: hyphenated names (the old joined ones still work as
/// hidden aliases) and outputs only through `-o/--output` (a second
/// positional path is clap's usage error, exit status 2).
#[test]
fn command_names_and_outputs_follow_one_convention() {
    let list = stdout(&tessera(&["--help"]));
    for (old, new) in [
        ("tetinfo", "tet-info"),
        ("surfinfo", "surf-info"),
        ("surfconvert", "surf-convert"),
        ("hexsubdivide", "hex-subdivide"),
    ] {
        assert!(list.contains(&format!("  {new} ")), "{new} listed");
        assert!(!list.contains(&format!("  {old} ")), "{old} hidden");
        assert_eq!(
            stdout(&tessera(&[old, "--help"])),
            stdout(&tessera(&[new, "--help"]))
        );
    }
    for command in [
        "marschner-lobb",
        "resample",
        "bilateral",
        "smooth",
        "gradient",
        "surf-convert",
        "convert",
        "tile",
    ] {
        let help = stdout(&tessera(&[command, "--help"]));
        assert!(help.contains("-o, --output <OUTPUT>"), "{command}: {help}");
    }
    let out = tessera(&["convert", "a.nrrd", "b.nrrd"]);
    assert_eq!(out.status.code(), Some(2));
}

/// A progress bar is drawn only on a terminal: with stderr captured (a log,
/// a pipe) a long command prints its summary line and nothing else.
#[test]
fn progress_bars_stay_off_pipes() {
    let dir = scratch("progress");
    let volume = dir.join("ml.nrrd");
    let smooth = dir.join("smooth.nrrd");
    stdout(&tessera(&["marschner-lobb", "-n", "16", "-o", s(&volume)]));
    let out = tessera(&["smooth", s(&volume), "-o", s(&smooth), "--sigma", "1"]);
    assert!(stdout(&out).contains("wrote"));
    assert_eq!(String::from_utf8_lossy(&out.stderr), "");
    // The commands that report progress since issue 23: Delaunay,
    // isosurfaces, slices, point location, rendering.
    let points = dir.join("points.xyz");
    let xyz: String = (0..200)
        .map(|i| {
            let f = |k: u64| ((i * k) % 97) as f64 / 97.0;
            format!("{} {} {}\n", f(13), f(29), f(53))
        })
        .collect();
    std::fs::write(&points, xyz).unwrap();
    let (mesh, surf, stack, located, png) = (
        dir.join("tets.vtk"),
        dir.join("iso.ply"),
        dir.join("stack.txt"),
        dir.join("located.txt"),
        dir.join("ml.png"),
    );
    let runs: [&[&str]; 7] = [
        &["delaunay", s(&points), "-o", s(&mesh)],
        &["isosurface", s(&volume), "--iso", "0.5", "-o", s(&surf)],
        &["slices", s(&volume), "--iso", "0.5", "-o", s(&stack)],
        &["tetrahedralize-grid", s(&volume), "-o", s(&mesh)],
        &[
            "isosurface",
            s(&mesh),
            "--attribute",
            "scalars",
            "--iso",
            "0.5",
            "-o",
            s(&surf),
        ],
        &["locate", s(&mesh), s(&points), "-o", s(&located)],
        &[
            "render",
            s(&volume),
            "-o",
            s(&png),
            "--size",
            "32x24",
            "--backend",
            "cpu",
        ],
    ];
    for args in runs {
        let out = tessera(args);
        let text = stdout(&out);
        assert!(!text.is_empty(), "{args:?}: no summary line");
        assert_eq!(String::from_utf8_lossy(&out.stderr), "", "{args:?}");
    }
}

/// `sample --outside` is a choice (clamp, report, constant) with the
/// constant in --outside-value; a number given to --outside is clap's usage
/// error.
#[test]
fn sample_outside_is_a_choice() {
    let dir = scratch("sample-outside");
    let volume = dir.join("ml.nrrd");
    stdout(&tessera(&["marschner-lobb", "-n", "8", "-o", s(&volume)]));
    let far = ["sample", s(&volume), "5", "5", "5", "--kernel", "linear"];
    let run = |extra: &[&str]| stdout(&tessera(&[&far[..], extra].concat()));
    assert!(run(&[]).contains("inside false"));
    assert!(run(&["--outside", "report"]).contains("value NaN"));
    let constant = run(&["--outside", "constant", "--outside-value", "-2.5"]);
    assert!(constant.contains("value -2.5"), "{constant}");
    let out = tessera(&[&far[..], &["--outside", "7"]].concat());
    assert_eq!(out.status.code(), Some(2));
}
