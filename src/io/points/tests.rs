//! Point-cloud reader tests on in-memory files (dispatch by extension and
//! files on disk: tests/points_io.rs).

use super::*;
use crate::error::expect_error;
use crate::io::testutil::scratch;
use crate::ErrorKind;

fn f() -> &'static Path {
    Path::new("c.ply")
}

/// The message of a `Parse` error.
fn parse_error(r: Result<Vec<[f64; 3]>>) -> String {
    let e = r.unwrap_err();
    assert_eq!(e.kind, ErrorKind::Parse, "{}", e.message);
    e.message
}

#[test]
fn xyz_lines_ignore_extra_columns_comments_and_blank_lines() {
    let text = b"# x y z nx ny nz\n\n 1 2 3 0 0 1\r\n-1.5e-3\t4 5e10 # tab\n  \n7 8 9 255 0 x\n";
    let p = parse_xyz(Path::new("a.xyz"), text, false).unwrap();
    assert_eq!(p, [[1.0, 2.0, 3.0], [-1.5e-3, 4.0, 5e10], [7.0, 8.0, 9.0]]);
    assert!(parse_xyz(Path::new("e.xyz"), b"", false)
        .unwrap()
        .is_empty());
}

#[test]
fn xyz_errors_name_file_line_and_field() {
    let cases: [(&[u8], &str); 5] = [
        (
            b"1 2 3\n\n4 5\n",
            "a.xyz: line 3: expected x y z, found 2 number(s): z is missing",
        ),
        (
            b"1 2 3\n1\n",
            "a.xyz: line 2: expected x y z, found 1 number(s): y is missing",
        ),
        (
            b"1 2,5 3\n",
            "a.xyz: line 1: y is \"2,5\", expected a finite number",
        ),
        (
            b"1 2 nan\n",
            "a.xyz: line 1: z is \"nan\", expected a finite number",
        ),
        (
            b"# ok\ninf 0 0\n",
            "a.xyz: line 2: x is \"inf\", expected a finite number",
        ),
    ];
    for (text, expected) in cases {
        assert_eq!(
            parse_error(parse_xyz(Path::new("a.xyz"), text, false)),
            expected
        );
    }
    // A count line is a point only in .pts files, where it is skipped.
    let text = b"2\n0 0 0 10 255 0 0\n1 1 1 12 0 255 0\n1\n2 2 2 9 0 0 255\n";
    let p = parse_xyz(Path::new("a.pts"), text, true).unwrap();
    assert_eq!(p, [[0.0; 3], [1.0; 3], [2.0; 3]]);
    let e = parse_error(parse_xyz(Path::new("a.xyz"), text, false));
    assert!(e.starts_with("a.xyz: line 1: expected x y z"), "{e}");
    let e = parse_error(parse_xyz(Path::new("a.pts"), b"1.5\n", true));
    assert!(e.starts_with("a.pts: line 1: expected x y z"), "{e}");
}

#[test]
fn obj_reads_only_vertex_records() {
    let text = b"# cube corner\nmtllib a.mtl\no thing\nv 0 0 0\nvn 0 0 1\nvt 0.5 0.5\n\
                 v 1 0 0 1.0\nv 0 1 0 0.5 0.25 0.125\nvp 0.1\nf 1 2 3\nv\t0 0 1 # last\n";
    let p = parse_obj(Path::new("m.obj"), text).unwrap();
    assert_eq!(
        p,
        [[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    );
    let e = parse_error(parse_obj(
        Path::new("m.obj"),
        b"v 0 0 0\nf 1 1 1\nv 1 x 0\n",
    ));
    assert_eq!(e, "m.obj: line 3: y is \"x\", expected a finite number");
    let e = parse_error(parse_obj(Path::new("m.obj"), b"v 1 2\n"));
    assert!(
        e.starts_with("m.obj: line 1: expected x y z, found 2"),
        "{e}"
    );
}

#[test]
fn scalar_types_decode_exactly_in_both_byte_orders() {
    let names = [
        ("char", "int8", Num::I8),
        ("uchar", "uint8", Num::U8),
        ("short", "int16", Num::I16),
        ("ushort", "uint16", Num::U16),
        ("int", "int32", Num::I32),
        ("uint", "uint32", Num::U32),
        ("float", "float32", Num::F32),
        ("double", "float64", Num::F64),
    ];
    for (old, new, s) in names {
        assert_eq!(Num::from_ply_name(old), Some(s));
        assert_eq!(Num::from_ply_name(new), Some(s));
    }
    assert_eq!(Num::from_ply_name("int64"), None);
    assert_eq!(Num::I8.decode(&[0xff], false), -1.0);
    assert_eq!(Num::U8.decode(&[0xff], true), 255.0);
    assert_eq!(Num::I16.decode(&[0xfe, 0xff], false), -2.0);
    assert_eq!(Num::I16.decode(&[0xff, 0xfe], true), -2.0);
    assert_eq!(Num::U16.decode(&[0x01, 0x02], true), 258.0);
    assert_eq!(Num::I32.decode(&(-7i32).to_be_bytes(), true), -7.0);
    assert_eq!(
        Num::U32.decode(&u32::MAX.to_le_bytes(), false),
        4294967295.0
    );
    assert_eq!(
        Num::F32.decode(&0.1f32.to_be_bytes(), true),
        f64::from(0.1f32)
    );
    assert_eq!(Num::F64.decode(&0.1f64.to_le_bytes(), false), 0.1);
}

/// A binary PLY: faces (list uchar int) before the vertices, each vertex
/// `double x, uchar red, float y, list uchar ushort junk, int z`, then an
/// edge element after.
fn binary_ply(big: bool, points: &[[f64; 3]]) -> Vec<u8> {
    let order = if big { "big" } else { "little" };
    let mut b = format!(
        "ply\r\nformat binary_{order}_endian 1.0\r\ncomment test\r\nelement face 2\r\n\
         property list uchar int vertex_indices\r\nelement nothing 1000000000000\r\n\
         element vertex {}\r\nproperty double x\r\nproperty uchar red\r\nproperty float y\r\n\
         property list uchar ushort junk\r\nproperty int z\r\nelement edge 1\r\n\
         property int a\r\nproperty int b\r\nend_header\r\n",
        points.len()
    )
    .into_bytes();
    let i32b = |v: i32| {
        if big {
            v.to_be_bytes()
        } else {
            v.to_le_bytes()
        }
    };
    // Faces: a triangle and a quad.
    b.push(3);
    for v in [0, 1, 2] {
        b.extend(i32b(v));
    }
    b.push(4);
    for v in [0, 1, 2, 3] {
        b.extend(i32b(v));
    }
    for (i, p) in points.iter().enumerate() {
        b.extend(if big {
            p[0].to_be_bytes()
        } else {
            p[0].to_le_bytes()
        });
        b.push(200);
        let y = p[1] as f32;
        b.extend(if big {
            y.to_be_bytes()
        } else {
            y.to_le_bytes()
        });
        b.push(i as u8 % 3);
        for k in 0..i as u16 % 3 {
            b.extend(if big {
                k.to_be_bytes()
            } else {
                k.to_le_bytes()
            });
        }
        b.extend(i32b(p[2] as i32));
    }
    b.extend(i32b(0));
    b.extend(i32b(1));
    b
}

#[test]
fn binary_ply_in_both_byte_orders_skips_lists_and_other_elements() {
    let points = [
        [0.1, 0.5, -3.0],
        [-2.0, 0.25, 7.0],
        [1e300, -1.5, 123456.0],
        [0.0; 3],
    ];
    for big in [false, true] {
        let got = parse_ply(f(), &binary_ply(big, &points)).unwrap();
        assert_eq!(got, points, "big endian {big}");
    }
}

#[test]
fn ascii_ply_with_faces_before_and_after() {
    let text = b"ply\nformat ascii 1.0\nobj_info x\nelement face 1\n\
                 property list uchar int vertex_indices\nproperty uchar flags\n\
                 element vertex 3\nproperty float32 nx\nproperty int8 z\n\
                 property list int32 float64 extra\nproperty float64 y\nproperty float64 x\n\
                 element face 1\nproperty list uchar int vertex_indices\nend_header\n\
                 3 0 1 2 7\n\
                 0.5 1 2 9 9 2.5 -1\n\
                 0 2 0 0.25 3\n\
                 0 -3 1 1e1 1e-300 4e4\n\
                 3 0 1 2\n";
    let got = parse_ply(f(), text).unwrap();
    assert_eq!(
        got,
        [[-1.0, 2.5, 1.0], [3.0, 0.25, 2.0], [4e4, 1e-300, -3.0]]
    );
}

#[test]
fn ply_header_errors_name_the_line() {
    let head = "ply\nformat ascii 1.0\n";
    let cases: Vec<(String, &str)> = vec![
        ("PLY\n".into(), "line 1: not a PLY file"),
        ("ply\nformat ascii 1.0\nelement vertex 1\n".into(), "line 4: the file ends before \"end_header\""),
        ("ply\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n".into(), "line 6: the header has no format line"),
        ("ply\nformat binary_middle_endian 1.0\n".into(), "line 2: format \"binary_middle_endian\""),
        (format!("{head}format ascii 1.0\n"), "line 3: a second format line"),
        (format!("{head}property float x\n"), "line 3: a property before any element"),
        (format!("{head}element vertex -1\n"), "line 3: element vertex: the count is \"-1\""),
        (format!("{head}element vertex 1\nproperty int64 x\n"), "line 4: unknown property type \"int64\""),
        (format!("{head}element vertex 1\nproperty list float int x\n"), "line 4: list x: the count type must be an integer type"),
        (format!("{head}element vertex 1\nproperty float\n"), "line 4: expected \"property <type> <name>\""),
        (format!("{head}elephant\n"), "line 3: unexpected header line \"elephant\""),
        (format!("{head}element face 0\nend_header\n"), "line 4: the header declares no vertex element"),
        (format!("{head}comment\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n"), "line 4: element vertex has no property z"),
        (format!("{head}element vertex 1\nproperty float x\nproperty list uchar float y\nproperty float z\nend_header\n"), "line 3: property y of element vertex is a list"),
    ];
    for (text, expected) in cases {
        let e = parse_error(parse_ply(f(), text.as_bytes()));
        assert!(
            e.starts_with("c.ply: ") && e.contains(expected),
            "{e}\nexpected {expected}"
        );
    }
}

#[test]
fn ply_data_errors_name_line_or_byte_offset() {
    let head = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n\
                property float z\nproperty list uchar int l\nend_header\n";
    let cases = [
        (
            "0 0 0 0\n1 1\n",
            "line 11: the file ends in vertex 1 of 2, property z",
        ),
        (
            "0 0 0 0\n1 1 x 0\n",
            "line 10: vertex 1 of 2, property z is \"x\", expected a number",
        ),
        (
            "0 0 0 0\n1 inf 1 0\n",
            "line 10: vertex 1 of 2, property y is \"inf\", expected a finite number",
        ),
        (
            "0 0 0 -1\n",
            "line 9: vertex 0 of 2, property l: the list count is \"-1\"",
        ),
        (
            "0 0 0 2.5\n",
            "list count is \"2.5\", expected a non-negative integer",
        ),
        (
            "0 0 0 3 1 2\n",
            "line 10: the file ends in vertex 0 of 2, property l",
        ),
    ];
    for (data, expected) in cases {
        let e = parse_error(parse_ply(f(), format!("{head}{data}").as_bytes()));
        assert!(e.contains(expected), "{e}\nexpected {expected}");
    }

    let points = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]];
    let full = binary_ply(false, &points);
    let header_end = full
        .windows(12)
        .position(|w| w == b"end_header\r\n")
        .unwrap()
        + 12;
    let data_len = full.len() - header_end;
    // Cut inside the second vertex's z (the last 8 bytes are the edge).
    let cut = &full[..full.len() - 8 - 2];
    let e = parse_error(parse_ply(f(), cut));
    assert!(
        e.contains(&format!(
            "byte offset {}: the file ends in vertex 1 of 2, property z (4 bytes needed, 2 left)",
            cut.len() - 2
        )),
        "{e}"
    );
    // Cut inside the faces.
    let e = parse_error(parse_ply(f(), &full[..header_end + 5]));
    assert!(
        e.contains("the file ends in element face 0 of 2, property vertex_indices"),
        "{e}"
    );
    assert!(data_len > 5);
    // A NaN coordinate names its offset: x of vertex 0 follows the faces.
    let mut nan = full.clone();
    let x0 = header_end + 1 + 12 + 1 + 16;
    nan[x0..x0 + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    let e = parse_error(parse_ply(f(), &nan));
    assert!(
        e.contains(&format!(
            "byte offset {x0}: vertex 0 of 2, property x is NaN, expected a finite number"
        )),
        "{e}"
    );
    // A negative list count.
    let mut neg = full.clone();
    let text =
        String::from_utf8_lossy(&neg[..header_end]).replace("list uchar int", "list char int ");
    neg.splice(..header_end, text.into_bytes());
    neg[header_end] = 0xff;
    let e = parse_error(parse_ply(f(), &neg));
    assert!(e.contains(&format!("byte offset {header_end}: element face 0 of 2, property vertex_indices: the list count is -1")), "{e}");
}

#[test]
fn absurd_counts_allocate_no_more_than_the_file_allows() {
    let text = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty double x\n\
         property double y\nproperty double z\nend_header\n",
        usize::MAX
    );
    let mut bytes = text.into_bytes();
    bytes.extend([0u8; 24 * 2 + 5]);
    let e = parse_error(parse_ply(f(), &bytes));
    assert!(e.contains("the file ends in vertex 2 of"), "{e}");
    let ascii = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty double x\nproperty double y\n\
         property double z\nelement face {}\nproperty list uint uint v\nend_header\n0 0 0\n",
        usize::MAX,
        usize::MAX
    );
    let e = parse_error(parse_ply(f(), ascii.as_bytes()));
    assert!(e.contains("line 11: the file ends in vertex 1 of"), "{e}");
    // A huge list in a skipped element ends with the file, whatever its count.
    let mut b = b"ply\nformat binary_big_endian 1.0\nelement face 1\nproperty list uint double v\n\
                  element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
        .to_vec();
    b.extend(u32::MAX.to_be_bytes());
    b.extend([0u8; 100]);
    let e = parse_error(parse_ply(f(), &b));
    assert!(
        e.contains("the file ends in element face 0 of 1, property v"),
        "{e}"
    );
}

#[test]
fn unknown_extensions_and_missing_files() {
    expect_error(
        read_points(Path::new("cloud.las")),
        ErrorKind::InvalidArgument,
        "cloud.las: unknown point-cloud format",
    );
    let dir = scratch("points-missing");
    expect_error(
        read_points(&dir.join("none.XYZ")),
        ErrorKind::Io,
        "none.XYZ",
    );
}
