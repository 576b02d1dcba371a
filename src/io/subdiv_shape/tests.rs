use super::*;
use crate::error::expect_error;
use crate::io::testutil::{position_bits, scratch};
use crate::surface::shapes::cube;
use crate::ErrorKind;

/// The unit cube as OBJ text with texture coordinates and normals on the
/// face corners, followed by `tags`.
fn cube_obj(tags: &str) -> String {
    let mut s = String::from("# cube\n");
    for p in cube().positions() {
        s += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    s += "vt 0 0\nvt 1 0\nvt 1 1 0\nvn 0 0 1\n";
    for (k, f) in cube().faces().enumerate() {
        s += "f";
        for (j, &v) in f.iter().enumerate() {
            s += &match (k + j) % 3 {
                0 => format!(" {}/{}/1", v + 1, j % 3 + 1),
                1 => format!(" {}//1", v + 1),
                _ => format!(" {}/{}", v + 1, j % 3 + 1),
            };
        }
        s += "\n";
    }
    s + tags
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn reads_the_tags_and_options_of_a_creased_cube() {
    let dir = scratch("shape-read");
    let tags = "t crease 2/1/0 0 1 1\nt crease 3/1/0 2 3 7 2.5 # a chain\n\
                t crease 3/2/0 0 4 6 10 12\nt corner 1/1/0 7 3\nt corner 2/2/0 5 6 0.5 inf\n\
                t hole 1/0/0 5\nt interpolateboundary 1/0/0 1\nt creasemethod 0/0/1 chaikin\n\
                t smoothtriangles 1/0/0 1\nt facevaryinginterpolateboundary 1/0/0 3\n";
    let shape = read_shape(&write(&dir, "c.obj", &cube_obj(tags))).unwrap();
    assert_eq!(shape.mesh.positions(), cube().positions());
    let faces: Vec<&[u32]> = shape.mesh.faces().collect();
    assert_eq!(faces, cube().faces().collect::<Vec<_>>());
    assert_eq!(
        shape.tags,
        Tags {
            creases: vec![
                ([0, 1], 1.0),
                ([2, 3], 2.5),
                ([3, 7], 2.5),
                ([0, 4], 10.0),
                ([4, 6], 10.0)
            ],
            corners: vec![(7, 3.0), (5, 0.5), (6, 10.0)],
            holes: vec![5],
        }
    );
    assert_eq!(shape.boundary, Boundary::EdgeAndCorner);
    assert_eq!(shape.crease_method, Creasing::Chaikin);
    assert_eq!(shape.triangles, TriangleRule::Smooth);
    // Without tags: the defaults; other formats read untagged.
    let plain = read_shape(&write(&dir, "p.obj", &cube_obj(""))).unwrap();
    assert_eq!(plain, SubdivShape::new(cube()));
    let ply = dir.join("p.ply");
    crate::io::write_surface(&cube(), &ply).unwrap();
    assert_eq!(read_shape(&ply).unwrap(), SubdivShape::new(cube()));
}

#[test]
fn writes_shapes_that_read_back_bit_for_bit() {
    let dir = scratch("shape-roundtrip");
    let awkward = [
        0.1 + 0.2,
        1.0 / 3.0,
        -2.0f64.sqrt(),
        1e-300,
        -4.9e-324,
        123456789.12345679,
        -1.7976931348623157e308,
        std::f64::consts::PI * 1e17,
    ];
    let positions: Vec<[f64; 3]> = (0..8)
        .map(|i| std::array::from_fn(|a| awkward[(i + 3 * a) % 8] + i as f64))
        .collect();
    let mesh = SurfaceMesh::from_parts(
        positions,
        cube().offsets().to_vec(),
        cube().indices().to_vec(),
    )
    .unwrap();
    let mut shape = SubdivShape::new(mesh);
    shape.tags = Tags {
        creases: vec![([0, 2], 0.3), ([1, 5], 10.0)],
        corners: vec![(3, 2.7)],
        holes: vec![1],
    };
    shape.boundary = Boundary::EdgeAndCorner;
    shape.triangles = TriangleRule::Smooth;
    shape.crease_method = Creasing::Chaikin;
    let path = dir.join("s.obj");
    write_shape(&shape, &path).unwrap();
    let back = read_shape(&path).unwrap();
    assert_eq!(position_bits(&back.mesh), position_bits(&shape.mesh));
    assert_eq!(back, shape);
    shape.boundary = Boundary::None;
    write_shape(&shape, &path).unwrap();
    assert_eq!(read_shape(&path).unwrap().boundary, Boundary::None);
    let e = write_shape(&shape, &dir.join("s.ply")).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
}

#[test]
fn bad_tags_are_parse_errors_naming_the_line() {
    let dir = scratch("shape-bad");
    let line = cube_obj("").lines().count() + 1;
    for (tag, message) in [
        (
            "t crease 2/1/0 0 7 1",
            "crease (0, 7) is not an edge of the mesh",
        ),
        (
            "t crease 2/1/0 0 8 1",
            "crease vertex 8 is out of range (there are 8",
        ),
        (
            "t crease 2/1/0 0 1",
            "counts 2/1/0 call for 3 arguments, found 2",
        ),
        ("t crease 2/1/0 0 1 -1", "crease sharpness -1 is not ≥ 0"),
        ("t crease 2/1/0 0 1 x", "crease: \"x\" is not a number"),
        ("t crease 1/1/0 0 1", "expected n/1/0 or n/(n-1)/0"),
        ("t crease 3/2/1 0 1 3 1 2 x", "expected n/1/0"),
        (
            "t crease 3/3/0 0 1 3 1 2 3",
            "3 sharpness values for 2 items",
        ),
        (
            "t crease 2/1 0 1 1",
            "counts \"2/1\" are not ints/floats/strings",
        ),
        ("t crease", "crease: expected the counts"),
        ("t corner 1/1/0 -1 1", "corner vertex -1 is out of range"),
        ("t hole 1/0/0 6", "hole face 6 is out of range (there are 6"),
        ("t hole 1/0/0 1.5", "hole: \"1.5\" is not an integer"),
        (
            "t interpolateboundary 1/0/0 3",
            "interpolateboundary 3: expected 0 (none)",
        ),
        (
            "t interpolateboundary 0/0/1 edge",
            "interpolateboundary: expected counts 1/0/0, found 0/0/1",
        ),
        (
            "t creasemethod 0/0/1 sharp",
            "creasemethod \"sharp\": expected uniform or chaikin",
        ),
        ("t smoothtriangles 1/0/0 2", "smoothtriangles: expected"),
        ("t vertexedit 1/0/0 2", "unknown tag \"vertexedit\""),
        ("t", "t: expected a tag name"),
    ] {
        let path = write(&dir, "bad.obj", &cube_obj(&format!("{tag}\n")));
        let e = read_shape(&path).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Parse, "{tag}: {}", e.message);
        assert!(
            e.message.contains(&format!("bad.obj: line {line}: t: "))
                && e.message.contains(message),
            "{tag}: {}",
            e.message
        );
    }
    // Texture coordinates are checked even though they are dropped.
    for (text, message) in [
        ("vt\n", "line 1: vt: expected u [v [w]]"),
        (
            "vt 0 0 0 0\n",
            "line 1: vt: \"0\" is not the 1 to 3 finite numbers",
        ),
        ("vt 0 nan\n", "line 1: vt: \"nan\" is not"),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n",
            "line 5: face corner \"2/2\": texture coordinate 2 is not defined (there are 1 so far)",
        ),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/x 2 3\n",
            "texture coordinate index \"x\" is not an integer",
        ),
    ] {
        let e = read_shape(&write(&dir, "vt.obj", text)).unwrap_err();
        assert!(e.message.contains(message), "{text:?}: {}", e.message);
    }
}

#[test]
fn crease_files_give_tags_or_errors_naming_the_line() {
    let dir = scratch("shape-creases");
    let text = "# creases of the cube\ncrease 0 1 1\n\ncrease 2 3 2.5 # semi-sharp\n\
                crease 3 7 inf\ncorner 7 10\nhole 5\n";
    let tags = read_creases(&write(&dir, "c.txt", text), &cube()).unwrap();
    assert_eq!(
        tags,
        Tags {
            creases: vec![([0, 1], 1.0), ([2, 3], 2.5), ([3, 7], 10.0)],
            corners: vec![(7, 10.0)],
            holes: vec![5],
        }
    );
    for (text, message) in [
        (
            "crease 0 7 1\n",
            "line 1: crease (0, 7) is not an edge of the mesh",
        ),
        (
            "\ncrease 0 1\n",
            "line 2: crease: expected `crease v0 v1 sharpness`",
        ),
        (
            "corner 8 1\n",
            "line 1: vertex 8 is out of range (there are 8",
        ),
        ("corner 1 -2\n", "line 1: corner sharpness -2 is not ≥ 0"),
        ("hole six\n", "line 1: \"six\" is not an integer"),
        ("hole 6\n", "line 1: face 6 is out of range (there are 6"),
        ("dart 1\n", "line 1: unknown keyword \"dart\""),
    ] {
        let e = read_creases(&write(&dir, "bad.txt", text), &cube()).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Parse);
        assert!(
            e.message.contains("bad.txt") && e.message.contains(message),
            "{text:?}: {}",
            e.message
        );
    }
    expect_error(
        read_creases(&dir.join("missing.txt"), &cube()),
        ErrorKind::Io,
        "missing.txt",
    );
}
