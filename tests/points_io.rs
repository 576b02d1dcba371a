//! Point-cloud files (`tessera::io::read_points`): the same points written by
//! hand in every format (TetGen .node, .xyz/.pts/.txt, OBJ, ASCII and binary
//! PLY in both byte orders, with faces before and after the vertices) read
//! back bit for bit, dispatch by extension in any case, and malformed files
//! giving `Parse` errors that name the file and the line or byte offset.

use std::path::{Path, PathBuf};

use tessera::io::read_points;
use tessera::tet::delaunay;
use tessera::ErrorKind;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("points-io-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The unit cube's corners and an off-centre interior point; every value is
/// exact in f32 and in i16 after scaling by 4, so each PLY type holds it.
const POINTS: [[f64; 3]; 9] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [1.0, 0.0, 1.0],
    [0.0, 1.0, 1.0],
    [1.0, 1.0, 1.0],
    [0.25, 0.5, 0.75],
];

fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

fn text_rows(prefix: &str, suffix: &str) -> String {
    POINTS
        .iter()
        .map(|p| format!("{prefix}{} {} {}{suffix}\n", p[0], p[1], p[2]))
        .collect()
}

#[test]
fn text_formats_read_the_same_points() {
    let dir = scratch("text");
    let xyz = format!(
        "# x y z nx ny nz\n\n{}",
        text_rows("  ", " 0 0 1 # with a normal")
    );
    let pts = format!("{}\n{}", POINTS.len(), text_rows("", " -1204 87 90 112"));
    let node = format!(
        "# TetGen\n{} 3 1 1\n{}",
        POINTS.len(),
        POINTS
            .iter()
            .enumerate()
            .map(|(i, p)| format!("{} {} {} {} 0.5 {}\n", i + 1, p[0], p[1], p[2], i % 2))
            .collect::<String>()
    );
    let obj = format!(
        "# OBJ\nmtllib none.mtl\no cloud\n{}vn 0 0 1\nvt 0 1\nf 1 2 3\nf 4/1 5/1 6/1\n",
        text_rows("v ", " 1.0")
    );
    for (name, text) in [
        ("a.xyz", &xyz),
        ("b.XYZ", &xyz),
        ("c.txt", &xyz),
        ("d.pts", &pts),
        ("e.Pts", &pts),
        ("f.node", &node),
        ("g.obj", &obj),
        ("h.OBJ", &obj),
    ] {
        let path = write(&dir, name, text);
        assert_eq!(read_points(&path).unwrap(), POINTS, "{name}");
    }
    // Windows line endings.
    let path = write(&dir, "crlf.xyz", xyz.replace('\n', "\r\n"));
    assert_eq!(read_points(&path).unwrap(), POINTS);
}

/// PLY bytes: a `face` element (list uchar int) before the vertices and an
/// `edge` element after them; each vertex carries x as `x_type`, y as
/// float, z as double, a colour and a list of normals.
fn ply(format: &str, x_type: &str, x_scale: f64) -> Vec<u8> {
    let mut b = format!(
        "ply\nformat {format} 1.0\ncomment written by tests/points_io.rs\n\
         element face 2\nproperty list uchar int vertex_indices\nproperty uchar flag\n\
         element vertex {}\nproperty {x_type} x\nproperty uchar red\nproperty float y\n\
         property list uint8 float32 normal\nproperty double z\n\
         element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n",
        POINTS.len()
    )
    .into_bytes();
    let big = format == "binary_big_endian";
    macro_rules! put {
        ($v:expr) => {
            if big {
                b.extend($v.to_be_bytes())
            } else {
                b.extend($v.to_le_bytes())
            }
        };
    }
    if format == "ascii" {
        b.extend(b"3 0 1 2 0\n4 0 1 2 3 1\n");
        for (i, p) in POINTS.iter().enumerate() {
            let normals = if i % 2 == 1 { "3 0 0 1" } else { "0" };
            let row = format!("{} 255 {} {normals} {}\n", p[0] * x_scale, p[1], p[2]);
            b.extend(row.as_bytes());
        }
        b.extend(b"0 1\n");
        return b;
    }
    b.push(3);
    for v in [0i32, 1, 2] {
        put!(v);
    }
    b.push(0);
    b.push(4);
    for v in [0i32, 1, 2, 3] {
        put!(v);
    }
    b.push(1);
    for (i, p) in POINTS.iter().enumerate() {
        let x = p[0] * x_scale;
        match x_type {
            "char" | "int8" => put!(x as i8),
            "uchar" | "uint8" => put!(x as u8),
            "short" | "int16" => put!(x as i16),
            "ushort" | "uint16" => put!(x as u16),
            "int" | "int32" => put!(x as i32),
            "uint" | "uint32" => put!(x as u32),
            "float" | "float32" => put!(x as f32),
            "double" | "float64" => put!(x),
            _ => unreachable!(),
        }
        b.push(255);
        put!(p[1] as f32);
        b.push((i % 3) as u8);
        for _ in 0..i % 3 {
            put!(1.0f32);
        }
        put!(p[2]);
    }
    put!(0i32);
    put!(1i32);
    b
}

#[test]
fn ply_in_every_encoding_and_scalar_type() {
    let dir = scratch("ply");
    let types = [
        "char", "uchar", "short", "ushort", "int", "uint", "float", "double", "int8", "uint8",
        "int16", "uint16", "int32", "uint32", "float32", "float64",
    ];
    for format in ["ascii", "binary_little_endian", "binary_big_endian"] {
        for x_type in types {
            // Integer x types hold 4·x; the points are compared unscaled.
            let scale = if x_type.contains("float") || x_type == "double" {
                1.0
            } else {
                4.0
            };
            let path = write(&dir, "cloud.ply", ply(format, x_type, scale));
            let got = read_points(&path).unwrap();
            let want: Vec<[f64; 3]> = POINTS.iter().map(|p| [p[0] * scale, p[1], p[2]]).collect();
            assert_eq!(got, want, "{format} {x_type}");
        }
    }
    // The extension in capitals, and the same points tetrahedralized as from
    // the .xyz text: 9 points, the cube's hull of 12 triangles.
    let path = write(&dir, "CLOUD.PLY", ply("binary_big_endian", "double", 1.0));
    let d = delaunay(read_points(&path).unwrap()).unwrap();
    assert_eq!(d.mesh.boundary_faces().len(), 12);
    assert!(d.duplicates.is_empty());
}

#[test]
fn malformed_files_are_parse_errors_naming_file_and_place() {
    let dir = scratch("errors");
    let le = ply("binary_little_endian", "float", 1.0);
    let end = |b: &[u8]| b.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let header_end = end(&le);
    let ascii = ply("ascii", "float", 1.0);
    let ascii_end = end(&ascii);
    let mut cases: Vec<(&str, Vec<u8>, String)> = vec![
        (
            "short.xyz",
            b"0 0 0\n1 1\n".to_vec(),
            "short.xyz: line 2: expected x y z, found 2 number(s)".into(),
        ),
        (
            "word.txt",
            b"# header\nx y z\n".to_vec(),
            "word.txt: line 2: x is \"x\", expected a finite number".into(),
        ),
        (
            "nan.pts",
            b"1\n0 nan 0\n".to_vec(),
            "nan.pts: line 2: y is \"nan\"".into(),
        ),
        (
            "bad.obj",
            b"v 0 0 0\nv 1 1\n".to_vec(),
            "bad.obj: line 2: expected x y z".into(),
        ),
        (
            "bad.node",
            b"2 3 0 0\n1 0 0 0\n".to_vec(),
            "bad.node: line 3: the file ends before point 1 of 2".into(),
        ),
        (
            "magic.ply",
            b"PLY\n".to_vec(),
            "magic.ply: line 1: not a PLY file".into(),
        ),
        (
            "novertex.ply",
            b"ply\nformat ascii 1.0\nelement face 0\nend_header\n".to_vec(),
            "novertex.ply: line 4: the header declares no vertex element".into(),
        ),
        (
            "noz.ply",
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n"
                .to_vec(),
            "noz.ply: line 3: element vertex has no property z".into(),
        ),
        (
            "ascii.ply",
            ascii[..ascii_end + 30].to_vec(),
            "ascii.ply: line 19: the file ends in vertex 0 of 9, property normal".into(),
        ),
        // Cut inside the faces, then inside the last vertex.
        (
            "faces.ply",
            le[..header_end + 7].to_vec(),
            format!(
                "faces.ply: byte offset {}: the file ends in element face 0 of 2, property vertex_indices",
                header_end + 1
            ),
        ),
        (
            "vertex.ply",
            le[..le.len() - 8 - 3].to_vec(),
            format!(
                "vertex.ply: byte offset {}: the file ends in vertex 8 of 9, property z",
                le.len() - 8 - 8
            ),
        ),
    ];
    // An absurd vertex count in a small file: an error, not an allocation.
    let mut huge = le.clone();
    let text = String::from_utf8_lossy(&huge[..header_end]).replace(
        "element vertex 9\n",
        &format!("element vertex {}\n", u64::MAX),
    );
    huge.splice(..header_end, text.into_bytes());
    cases.push((
        "huge.ply",
        huge,
        format!("the file ends in vertex 9 of {}, property y", u64::MAX),
    ));
    for (name, bytes, expected) in cases {
        let path = write(&dir, name, &bytes);
        let e = read_points(&path).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Parse, "{name}: {}", e.message);
        assert!(
            e.message.contains(&expected),
            "{name}: {}\nexpected {expected}",
            e.message
        );
    }
    let e = read_points(&dir.join("cloud.stl")).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    let e = read_points(&dir.join("missing.ply")).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io);
    assert!(e.message.contains("missing.ply"), "{}", e.message);
}
