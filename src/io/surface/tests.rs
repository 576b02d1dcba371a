use super::*;
use crate::attributes::NamedArray;
use crate::io::testutil::{expect_read_errors, position_bits, scratch};
use crate::surface::shapes::{cube, octahedron};
use crate::ErrorKind;

/// A cube with positions whose decimal forms are long (1/3, 0.1 …), normals
/// and two attributes, one of them NaN-free but negative and tiny.
fn decorated() -> SurfaceMesh {
    let c = cube();
    let positions: Vec<[f64; 3]> = c
        .positions()
        .iter()
        .map(|p| p.map(|x| x / 3.0 + 0.1))
        .collect();
    let normals = positions.iter().map(|p| p.map(|x| x - 0.5)).collect();
    let mut m = SurfaceMesh::from_faces(positions, c.faces())
        .unwrap()
        .with_normals(normals)
        .unwrap();
    for (name, scale) in [("temperature", 1.0 / 7.0), ("tiny", -1e-300)] {
        let values = (0..8).map(|i| i as f64 * scale).collect();
        m.add_attribute(NamedArray {
            name: name.into(),
            values,
        })
        .unwrap();
    }
    m
}

fn faces(m: &SurfaceMesh) -> Vec<Vec<u32>> {
    m.faces().map(<[u32]>::to_vec).collect()
}

#[test]
fn round_trips_keep_what_each_format_holds() {
    let dir = scratch("surface-round-trip");
    let m = decorated();
    // (extension, keeps normals, keeps attributes)
    for (ext, normals, attributes) in [
        ("obj", true, false),
        ("ply", true, true),
        ("off", false, false),
        ("vtk", true, true),
    ] {
        let path = dir.join(format!("m.{ext}"));
        write_surface(&m, &path).unwrap();
        let r = read_surface(&path).unwrap();
        assert_eq!(position_bits(&r), position_bits(&m), "{ext}");
        assert_eq!(faces(&r), faces(&m), "{ext}");
        assert_eq!(
            r.normals(),
            if normals { m.normals() } else { None },
            "{ext}"
        );
        let expected = if attributes { m.attributes() } else { &[] };
        assert_eq!(r.attributes(), expected, "{ext}");
    }
    let path = dir.join("ascii.ply");
    ply::write_ply(&m, &path, false).unwrap();
    assert_eq!(read_surface(&path).unwrap(), m);
    assert!(std::fs::read_to_string(&path)
        .unwrap()
        .contains("format ascii 1.0"));
}

#[test]
fn stl_round_trip_merges_corners_into_the_original_vertices() {
    let dir = scratch("surface-stl");
    let m = octahedron();
    let path = dir.join("o.stl");
    write_surface(&m, &path).unwrap();
    assert_eq!(std::fs::metadata(&path).unwrap().len(), 84 + 50 * 8);
    let r = read_surface(&path).unwrap();
    // Corners come in first-appearance order: the octahedron's are 0, 2, 4, 1, 3, 5.
    let order: [u32; 6] = [0, 2, 4, 1, 3, 5];
    assert_eq!(r.positions(), order.map(|v| m.positions()[v as usize]));
    let renumbered: Vec<[u32; 3]> = m
        .triangles()
        .iter()
        .map(|t| t.map(|v| order.iter().position(|&o| o == v).unwrap() as u32))
        .collect();
    assert_eq!(r.triangles(), renumbered);
    assert!(r.topology().is_closed());
    assert_eq!(r.volume(), m.volume());
}

#[test]
fn stl_ascii_is_read_with_shared_vertices() {
    let dir = scratch("surface-stl-ascii");
    let path = dir.join("t.stl");
    let facet = |a: &str, b: &str, c: &str| {
        format!(
            "facet normal 0 0 1\n outer loop\n  vertex {a}\n  vertex {b}\n  vertex {c}\n endloop\nendfacet\n"
        )
    };
    let text = format!(
        "solid two\n{}{}{}endsolid two\n",
        facet("0 0 0", "1 0 0", "0 1 0"),
        facet("1 0 0", "1 1 0", "0 1 -0"),
        facet("1 0 0", "1 0 0", "0 1 0"), // degenerate: dropped
    );
    std::fs::write(&path, text).unwrap();
    let r = read_surface(&path).unwrap();
    assert_eq!(r.num_vertices(), 4);
    assert_eq!(faces(&r), [[0, 1, 2], [1, 3, 2]]);
}

#[test]
fn obj_reads_every_corner_form_and_relative_indices() {
    let dir = scratch("surface-obj");
    let path = dir.join("q.obj");
    let text = "# a quad and a triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0 0.5 0.5 0.5\n\
                vt 0 0\nvn 0 0 1\ng part\nf 1 2/1 3//1 4/1/1\nf -4 -3 -1 # relative\nl 1 2\n";
    std::fs::write(&path, text).unwrap();
    let r = read_surface(&path).unwrap();
    assert_eq!(faces(&r), [vec![0, 1, 2, 3], vec![0, 1, 3]]);
    assert_eq!(r.normals(), None, "corners without normals drop them");
    std::fs::write(
        &path,
        text.replace("f 1 2/1 3//1 4/1/1", "f 1//1 2//1 3//1 4//1")
            .replace("f -4 -3 -1", "f -4//-1 -3//1 -1//1"),
    )
    .unwrap();
    assert_eq!(
        read_surface(&path).unwrap().normals(),
        Some(&[[0.0, 0.0, 1.0]; 4][..])
    );
}

/// Writes `text` as `name` and returns the message of the error reading it.
fn parse_error(dir: &Path, name: &str, text: &[u8]) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let e = read_surface(&path).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Parse, "{}", e.message);
    assert!(e.message.contains(name), "{}", e.message);
    e.message
}

#[test]
fn random_bytes_named_obj_are_an_error_not_an_empty_mesh() {
    let dir = scratch("surface-random-obj");
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let bytes: Vec<u8> = (0..4096)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 56) as u8
        })
        .collect();
    let message = parse_error(&dir, "noise.obj", &bytes);
    assert!(message.contains(": line "), "{message}");
    assert!(
        message.contains("not UTF-8 text") || message.contains("is not an OBJ record keyword"),
        "{message}"
    );
    let message = parse_error(&dir, "binary.obj", b"v 0 0 0\n\x8f\xff\x00 binary\n");
    assert!(
        message.ends_with(
            "binary.obj: line 2: not UTF-8 text (invalid byte at column 1; is this a binary file?)"
        ),
        "{message}"
    );
}

#[test]
fn malformed_text_files_name_the_line_and_the_problem() {
    let dir = scratch("surface-malformed");
    let ply = |format: &str, body: &str| {
        format!(
            "ply\nformat {format} 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
             property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n{body}"
        )
    };
    let vtk =
        |body: &str| format!("# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n{body}");
    let cases: Vec<(&str, String, &str)> = vec![
        ("a.obj", "v 0 0 0\nv 1 0 x\n".into(), "line 2: v: z is \"x\", expected a finite number"),
        ("b.obj", "v 0 0 0\nf 1 2\n".into(), "line 2: a face of 2 vertices"),
        ("c.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n".into(), "line 4: vertex index 4 is out of range (there are 3 vertices, numbered 1 to 3)"),
        ("d.obj", "v 0 0 0\nf 1 0 1\n".into(), "line 2: face corner \"0\": vertex index \"0\" is 0"),
        ("e.obj", "v 0 0 0\nf -2 1 1\n".into(), "reaches before the first of the 1 vertices so far"),
        ("f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1\n".into(), "line 4: the face repeats vertex 1"),
        ("g.obj", "v 0 0 0\nvn 0 0 1\nf 1//a 1 1\n".into(), "line 3: face corner \"1//a\": normal index \"a\" is not an integer"),
        ("h.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n".into(), "normal 1 is not defined (there are 0 so far)"),
        ("i.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999\n".into(), "line 4: vertex index 99999 is out of range (there are 3 vertices, numbered 1 to 3)"),
        ("j.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 2 2 2\n".into(), "line 5: the face repeats vertex 2"),
        ("k.obj", "v 0 0 0\nvertex 1 0 0\n".into(), "line 2: \"vertex\" is not an OBJ record keyword"),
        ("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n".into(), "the file ends after 2 of 3 vertices"),
        ("b.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n".into(), "line 6: face 0: vertex index 3 is out of range"),
        ("c.off", "OFF\nthree 1 0\n".into(), "line 2: the vertex count is \"three\""),
        ("d.off", "PLY\n".into(), "line 1: expected \"OFF\""),
        ("e.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n".into(), "line 5: face 0: index 3 of 4 is \"\""),
        ("a.ply", ply("ascii", "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n"), "line 13: element face 0 of 1, property vertex_indices: vertex index 5 is out of range"),
        ("b.ply", ply("ascii", "0 0 0\n1 0 nan\n"), "line 11: vertex 1 of 3, property z is \"nan\", expected a finite number"),
        ("c.ply", ply("ascii", "0 0 0\n1 0 0\n0 1 0\n3 0 1\n"), "the file ends in element face 0 of 1"),
        ("d.ply", ply("ascii", "0 0 0\n1 0 0\n0 1 0\n2.5 0 1\n"), "line 13: element face 0 of 1, property vertex_indices is \"2.5\", expected a vertex count"),
        ("e.ply", ply("binary_big_endian", ""), "the file ends in vertex 0 of 3"),
        ("f.ply", ply("ascii", "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").replace("vertex_indices", "colors"), "line 7: element face has no vertex_indices"),
        ("a.vtk", vtk("POINTS 3 float\n0 0 0 1 0 0 0 1\n"), "the file ends after 8 of 9 point coordinates"),
        ("b.vtk", vtk("POINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 7\n"), "line 8: POLYGONS values: value 3: cell 0: vertex index 7 is out of range"),
        ("c.vtk", vtk("POINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 2 4\n3 0 1 2\n"), "line 7: POLYGONS 2 4: the 4 values hold 1 cells"),
        ("d.vtk", vtk("POLYGONS 1 4\n3 0 1 2\n"), "line 5: POLYGONS before POINTS"),
        ("e.vtk", vtk("POINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOINT_DATA 4\n"), "line 7: POINT_DATA 4 does not match the 3 points"),
        ("f.vtk", vtk("POINTS 1 float\n0 0 0\nTRIANGLE_STRIPS 1 4\n3 0 0 1\n"), "line 8: TRIANGLE_STRIPS values: value 3: cell 0: vertex index 1 is out of range"),
        ("i.vtk", vtk("POINTS 1 float\n0 0 0\nCELL_DATA 1\n"), "line 7: unexpected \"CELL_DATA\""),
        ("f.off", "COFF\n3 1 0\n".into(), "line 1: \"COFF\" files are not supported: only plain \"OFF\""),
        ("g.off", "4OFF\n".into(), "line 1: \"4OFF\" files are not supported"),
        ("h.off", "\n# c\nNOFF 3 1 0\n".into(), "line 3: \"NOFF\" files are not supported"),
        ("i.off", "OFF BINARY\n".into(), "line 1: binary OFF is not supported"),
        ("g.vtk", vtk("POINTS 1 quaternion\n"), "line 5: unknown data type \"quaternion\""),
        ("h.vtk", vtk("POINTS 1 float\n0 0 0\nPOINT_DATA 1\nSCALARS s float 3\n"), "SCALARS s has 3 components, expected 1"),
        ("a.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\nendloop\n".into(), "line 6: facet 0: \"endloop\" is not a number"),
        ("b.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n".into(), "line 9: the file ends before \"endsolid\""),
        ("c.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 inf\nendloop\nendfacet\nendsolid\n".into(), "line 3: facet 0: a corner coordinate is inf"),
    ];
    for (name, text, expected) in cases {
        let message = parse_error(&dir, name, text.as_bytes());
        assert!(message.contains(expected), "{name}: {message}");
    }
    expect_read_errors(
        &dir,
        read_surface,
        &[
            (
                "m.xyz",
                ErrorKind::InvalidArgument,
                "unknown surface mesh format",
            ),
            ("missing.obj", ErrorKind::Io, "missing.obj"),
        ],
    );
}

#[test]
fn binary_files_fail_cleanly_when_truncated_or_inconsistent() {
    let dir = scratch("surface-binary");
    let m = decorated();
    for ext in ["ply", "stl"] {
        let path = dir.join(format!("m.{ext}"));
        write_surface(&m, &path).unwrap();
        let full = std::fs::read(&path).unwrap();
        for len in (0..full.len()).step_by(7) {
            let cut = dir.join(format!("cut.{ext}"));
            std::fs::write(&cut, &full[..len]).unwrap();
            assert!(
                read_surface(&cut).is_err(),
                "{ext} cut at {len} of {}",
                full.len()
            );
        }
    }
    // A binary PLY face index out of range, and a count past the data.
    let path = dir.join("m.ply");
    let mut bytes = std::fs::read(&path).unwrap();
    let n = bytes.len();
    bytes[n - 4..].copy_from_slice(&100i32.to_le_bytes());
    let message = parse_error(&dir, "index.ply", &bytes);
    assert!(message.contains(&format!("byte offset {n}: element face 5 of 6, property vertex_indices: vertex index 100 is out of range")), "{message}");
    let mut stl = std::fs::read(dir.join("m.stl")).unwrap();
    // A count below the triangles the file holds is an error too, not a
    // silent truncation to the first triangles.
    for (count, expected) in [
        (13u32, "the header promises 13 triangles (650 bytes), the file holds fewer than that: 600 bytes"),
        (3, "the header promises 3 triangles (150 bytes), the file holds more than that: 600 bytes"),
    ] {
        stl[80..84].copy_from_slice(&count.to_le_bytes());
        let message = parse_error(&dir, &format!("count{count}.stl"), &stl);
        assert!(message.contains(expected), "{message}");
    }
}

#[test]
fn text_files_never_panic_when_truncated() {
    let dir = scratch("surface-text-cut");
    let m = decorated();
    for ext in ["obj", "off", "vtk"] {
        let path = dir.join(format!("m.{ext}"));
        write_surface(&m, &path).unwrap();
        let full = std::fs::read(&path).unwrap();
        let mut errors = 0;
        for len in 0..full.len() {
            let cut = dir.join(format!("cut.{ext}"));
            std::fs::write(&cut, &full[..len]).unwrap();
            errors += read_surface(&cut).is_err() as usize;
        }
        // Most cuts end inside a record or before a count is met.
        assert!(errors > full.len() / 2, "{ext}: {errors} of {}", full.len());
    }
}

#[test]
fn writers_refuse_what_the_format_cannot_hold() {
    let dir = scratch("surface-refuse");
    let mut m = cube();
    m.add_attribute(NamedArray {
        name: "two words".into(),
        values: vec![0.0; 8],
    })
    .unwrap();
    let e = write_surface(&m, &dir.join("m.ply")).unwrap_err();
    assert!(
        e.message
            .contains("\"two words\" cannot be a PLY property name"),
        "{}",
        e.message
    );
    let e = write_surface(&m, &dir.join("m.vtk")).unwrap_err();
    assert!(
        e.message.contains("not printable ASCII without spaces"),
        "{}",
        e.message
    );
    let mut m = cube();
    m.add_attribute(NamedArray {
        name: "t".into(),
        values: vec![f64::NAN; 8],
    })
    .unwrap();
    let e = write_surface(&m, &dir.join("m.vtk")).unwrap_err();
    assert!(e.message.contains("non-finite value NaN"), "{}", e.message);
    // Binary PLY carries NaN.
    write_surface(&m, &dir.join("m.ply")).unwrap();
    assert!(read_surface(&dir.join("m.ply"))
        .unwrap()
        .attribute("t")
        .unwrap()
        .values[0]
        .is_nan());
    let e = write_surface(&m, &dir.join("m.3ds")).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
}

#[test]
fn ply_properties_become_attributes_and_other_data_is_skipped() {
    let dir = scratch("surface-ply-props");
    let header = |format: &str| {
        format!(
            "ply\nformat {format} 1.0\ncomment extra\nelement vertex 3\nproperty float x\n\
             property list uchar int ids\nproperty double y\nproperty float z\nproperty int label\n\
             element edge 1\nproperty int a\nproperty int b\nelement face 1\nproperty uchar flag\n\
             property list int uint vertex_index\nend_header\n"
        )
    };
    let ascii = header("ascii") + "0 1 9 0 0 -1\n1 0 0 0 7\n0 2 5 6 1 0 3\n0 1\n1 3 0 1 2\n";
    std::fs::write(dir.join("a.ply"), ascii).unwrap();
    let mut binary = header("binary_little_endian").into_bytes();
    for (x, ids, y, z, label) in [
        (0f32, &[9][..], 0f64, 0f32, -1i32),
        (1.0, &[], 0.0, 0.0, 7),
        (0.0, &[5, 6], 1.0, 0.0, 3),
    ] {
        binary.extend(x.to_le_bytes());
        binary.push(ids.len() as u8);
        ids.iter()
            .for_each(|i: &i32| binary.extend(i.to_le_bytes()));
        binary.extend(y.to_le_bytes());
        binary.extend(z.to_le_bytes());
        binary.extend(label.to_le_bytes());
    }
    binary.extend([0i32, 1].iter().flat_map(|v| v.to_le_bytes()));
    binary.push(1);
    binary.extend([3i32, 0, 1, 2].iter().flat_map(|v| v.to_le_bytes()));
    std::fs::write(dir.join("b.ply"), binary).unwrap();
    for name in ["a.ply", "b.ply"] {
        let m = read_surface(&dir.join(name)).unwrap();
        assert_eq!(
            m.positions(),
            [[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            "{name}"
        );
        assert_eq!(faces(&m), [[0, 1, 2]], "{name}");
        assert_eq!(m.normals(), None);
        assert_eq!(m.attributes().len(), 1, "{name}");
        assert_eq!(
            m.attribute("label").unwrap().values,
            [-1.0, 7.0, 3.0],
            "{name}"
        );
    }
}

#[test]
fn vtk_5_polydata_uses_offsets_and_connectivity() {
    let dir = scratch("surface-vtk5");
    let text = "# vtk DataFile Version 5.1\nvtk output\nASCII\nDATASET POLYDATA\n\
                POINTS 4 float\n0 0 0 1 0 0 1 1 0 0 1 0\n\
                METADATA\nINFORMATION 0\n\n\
                LINES 2 2\nOFFSETS vtktypeint64\n0 2\nCONNECTIVITY vtktypeint64\n0 2\n\
                POLYGONS 3 7\nOFFSETS vtktypeint64\n0 3 7\nCONNECTIVITY vtktypeint64\n0 1 2 0 1 2 3\n\
                POINT_DATA 4\nNORMALS Normals float\n0 0 1 0 0 1 0 0 1 0 0 1\n\
                SCALARS s double\nLOOKUP_TABLE default\n1 2 3 4\n";
    std::fs::write(dir.join("v.vtk"), text).unwrap();
    let m = read_surface(&dir.join("v.vtk")).unwrap();
    assert_eq!(faces(&m), [vec![0, 1, 2], vec![0, 1, 2, 3]]);
    assert_eq!(m.normals(), Some(&[[0.0, 0.0, 1.0]; 4][..]));
    assert_eq!(m.attribute("s").unwrap().values, [1.0, 2.0, 3.0, 4.0]);
    let bad = text.replace("0 3 7\n", "0 4 3\n");
    let message = parse_error(&dir, "bad.vtk", bad.as_bytes());
    assert!(
        message.contains("line 17: offsets: value 2: 3, expected an offset in 4..=7"),
        "{message}"
    );
}
