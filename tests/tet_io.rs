//! Tetrahedral-mesh file formats: bit-exact round trips through the TetGen
//! and VTK unstructured-grid writers, hand-written files in the layouts VTK
//! 4.2 and VTK 9 (5.1) write, and malformed files. (Agreement with the VTK
//! library itself is checked by the C++ tests in tests/compare.)

use std::path::{Path, PathBuf};
use tessera::attributes::NamedArray;

use tessera::io::tetgen::{read_tetgen, write_tetgen};
use tessera::io::vtk::ugrid::{read_ugrid, write_ugrid};
use tessera::io::{read_tetmesh, write_tetmesh};
use tessera::tet::TetData;
use tessera::ErrorKind;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("tet-io-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `base` with `.ext` appended.
fn with(base: &Path, ext: &str) -> PathBuf {
    PathBuf::from(format!("{}.{ext}", base.display()))
}

fn array(name: &str, values: Vec<f64>) -> NamedArray {
    NamedArray {
        name: name.into(),
        values,
    }
}

/// Values whose shortest decimal forms are long, tiny (subnormal), huge or
/// signed zeros: text must carry every bit of them.
const HARD: [f64; 8] = [
    1.0 / 3.0,
    std::f64::consts::PI,
    -0.0,
    5e-324,
    1.7976931348623157e308,
    -2.2250738585072014e-308,
    0.1,
    123456789.00000001,
];

/// Two tets sharing a face, with coordinates from [`HARD`], two point
/// attributes, one tet attribute, markers and boundary faces.
fn mesh(point_names: [&str; 2], tet_name: &str) -> TetData {
    let points: Vec<[f64; 3]> = (0..5)
        .map(|i| [HARD[i], HARD[(i + 3) % 8], HARD[(i + 6) % 8]])
        .collect();
    TetData {
        points,
        tets: vec![[0, 1, 2, 3], [1, 2, 3, 4]],
        point_attributes: vec![
            array(point_names[0], HARD[..5].to_vec()),
            array(point_names[1], HARD[3..].to_vec()),
        ],
        point_markers: Some(vec![1, 0, -3, i32::MAX, i32::MIN]),
        tet_attributes: vec![array(tet_name, vec![HARD[7], HARD[2]])],
        faces: vec![[0, 2, 1], [1, 2, 4], [2, 3, 4]],
        face_markers: Some(vec![5, 6, 7]),
    }
}

/// `PartialEq` on f64 takes -0 for 0; these checks compare bits.
fn assert_bit_exact(a: &TetData, b: &TetData) {
    assert_eq!(a, b);
    let bits = |d: &TetData| -> Vec<u64> {
        let coords = d.points.iter().flatten();
        let attrs = d.point_attributes.iter().chain(&d.tet_attributes);
        coords
            .chain(attrs.flat_map(|a| &a.values))
            .map(|v| v.to_bits())
            .collect()
    };
    assert_eq!(bits(a), bits(b));
}

#[test]
fn tetgen_round_trips_are_bit_exact_in_both_numberings() {
    let dir = scratch("tetgen-round-trip");
    let full = mesh(["attribute0", "attribute1"], "region0");
    let bare = TetData {
        point_attributes: vec![],
        point_markers: None,
        tet_attributes: vec![],
        faces: vec![],
        face_markers: None,
        ..full.clone()
    };
    let unmarked_faces = TetData {
        face_markers: None,
        ..full.clone()
    };
    for (i, data) in [full, bare, unmarked_faces].iter().enumerate() {
        for one_based in [false, true] {
            let base = dir.join(format!("m{i}-{one_based}"));
            write_tetgen(&base, data, one_based).unwrap();
            let node = std::fs::read_to_string(with(&base, "node")).unwrap();
            let first = node.lines().nth(1).unwrap().split(' ').next().unwrap();
            assert_eq!(first, if one_based { "1" } else { "0" });
            assert_eq!(with(&base, "face").exists(), !data.faces.is_empty());
            assert_bit_exact(&read_tetgen(&base).unwrap(), data);
        }
    }
}

#[test]
fn vtk_round_trips_are_bit_exact_in_ascii_and_binary() {
    let dir = scratch("vtk-round-trip");
    let mut data = mesh(["temperature (K)", "100% é"], "region id");
    data.point_markers = None; // VTK files carry neither markers nor faces
    data.faces.clear();
    data.face_markers = None;
    data.point_attributes
        .push(array("NULL_ARRAY", vec![1.0, 2.0, 3.0, 4.0, 5.0]));
    data.tet_attributes.push(array("quality", vec![0.5, 0.25]));
    for binary in [false, true] {
        let p = dir.join(format!("m-{binary}.vtk"));
        write_ugrid(&p, &data, binary).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        assert!(bytes.starts_with(b"# vtk DataFile Version 4.2\n"));
        assert_bit_exact(&read_ugrid(&p).unwrap(), &data);
    }
    // NaN survives binary files bit for bit; text files refuse it.
    let mut nan = data.clone();
    nan.point_attributes[0].values[1] = f64::from_bits(0x7ff8_0000_dead_beef);
    let p = dir.join("nan.vtk");
    write_ugrid(&p, &nan, true).unwrap();
    let back = read_ugrid(&p).unwrap();
    assert_eq!(
        back.point_attributes[0].values[1].to_bits(),
        0x7ff8_0000_dead_beef
    );
    let e = write_ugrid(&p, &nan, false).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    assert!(e.message.contains("non-finite"), "{}", e.message);
    // Names VTK could not keep apart are refused.
    let mut twice = data.clone();
    twice.tet_attributes[1].name = "region id".into();
    let e = write_ugrid(&p, &twice, false).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    assert!(e.message.contains("repeats"), "{}", e.message);
}

#[test]
fn writes_the_documented_vtk_layout() {
    let dir = scratch("vtk-layout");
    let data = TetData {
        points: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.5]],
        tets: vec![[0, 1, 2, 3]],
        point_attributes: vec![
            array("t", vec![1.0, 2.0, 3.0, 4.0]),
            array("u v", vec![0.0; 4]),
        ],
        tet_attributes: vec![array("r", vec![7.0])],
        ..Default::default()
    };
    let p = dir.join("a.vtk");
    write_ugrid(&p, &data, false).unwrap();
    assert_eq!(
        std::fs::read_to_string(&p).unwrap(),
        "# vtk DataFile Version 4.2\ntessera tetrahedral mesh\nASCII\nDATASET UNSTRUCTURED_GRID\n\
         POINTS 4 double\n0 0 0\n1 0 0\n0 1 0\n0 0 0.5\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n\
         CELL_DATA 1\nSCALARS r double 1\nLOOKUP_TABLE default\n7\n\
         POINT_DATA 4\nSCALARS t double 1\nLOOKUP_TABLE default\n1 2 3 4\n\
         FIELD FieldData 1\nu%20v 1 4 double\n0 0 0 0\n"
    );
    write_ugrid(&p, &data, true).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    let mut cells = b"CELLS 1 5\n".to_vec();
    cells.extend([4i32, 0, 1, 2, 3].iter().flat_map(|v| v.to_be_bytes()));
    cells.extend(b"\nCELL_TYPES 1\n\0\0\0\x0a\n");
    assert!(
        bytes.windows(cells.len()).any(|w| w == cells),
        "binary cells as VTK reads them"
    );
}

/// A version 4.2 file exercising every section the reader must skip.
const VTK42: &str = "# vtk DataFile Version 4.2
hand written
ASCII
DATASET UNSTRUCTURED_GRID
FIELD FieldData 2
TIME 1 1 double
2.5
CYCLE 1 1 int
7
POINTS 5 float
0 0 0  1 0 0  0 1 0
0 0 1  0.1 0.2 0.3
CELLS 2 10
4 0 1 2 3
4 1 2 3 4
CELL_TYPES 2
10
10
CELL_DATA 2
SCALARS material int
LOOKUP_TABLE default
3 4
FIELD FieldData 3
gradient 3 2 double
1 2 3 4 5 6
NULL_ARRAY
quality%20score 1 2 float
0.5 0.25
POINT_DATA 5
SCALARS pressure double 1
LOOKUP_TABLE my_table
1 2 3 4 5
LOOKUP_TABLE my_table 2
0 0 0 1  1 1 1 1
VECTORS velocity float
1 0 0  0 1 0  0 0 1  1 1 1  0 0 0
NORMALS n double
1 0 0  0 1 0  0 0 1  1 0 0  0 1 0
TENSORS stress float
1 0 0 0 1 0 0 0 1  1 0 0 0 1 0 0 0 1  1 0 0 0 1 0 0 0 1  1 0 0 0 1 0 0 0 1  1 0 0 0 1 0 0 0 1
TEXTURE_COORDINATES uv 2 float
0 0  1 0  0 1  1 1  0.5 0.5
COLOR_SCALARS rgb 3
0 0 0  1 1 1  0.5 0.5 0.5  0 0 1  1 0 0
SCALARS color3 unsigned_char 3
LOOKUP_TABLE default
0 0 0  1 1 1  2 2 2  3 3 3  4 4 4
GLOBAL_IDS ids vtkidtype
10 11 12 13 14
SCALARS level unsigned_short 1
LOOKUP_TABLE default
0 1 2 3 65535
";

#[test]
fn reads_a_hand_written_version_4_2_file() {
    let dir = scratch("vtk42");
    let p = dir.join("a.vtk");
    std::fs::write(&p, VTK42).unwrap();
    let d = read_ugrid(&p).unwrap();
    assert_eq!(d.points.len(), 5);
    // float points are read as VTK holds them: rounded to f32.
    assert_eq!(d.points[4], [0.1f32 as f64, 0.2f32 as f64, 0.3f32 as f64]);
    assert_eq!(d.tets, [[0, 1, 2, 3], [1, 2, 3, 4]]);
    let names = |a: &[NamedArray]| a.iter().map(|a| a.name.clone()).collect::<Vec<_>>();
    assert_eq!(names(&d.tet_attributes), ["material", "quality score"]);
    assert_eq!(d.tet_attributes[0].values, [3.0, 4.0]);
    assert_eq!(d.tet_attributes[1].values, [0.5, 0.25]);
    assert_eq!(names(&d.point_attributes), ["pressure", "level"]);
    assert_eq!(d.point_attributes[0].values, [1.0, 2.0, 3.0, 4.0, 5.0]);
    assert_eq!(d.point_attributes[1].values, [0.0, 1.0, 2.0, 3.0, 65535.0]);
    assert!(d.point_markers.is_none() && d.faces.is_empty());
    // The binary twin of the first sections reads the same.
    let mut b =
        b"# vtk DataFile Version 4.2\nb\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 float\n"
            .to_vec();
    let coords = d.points.iter().flatten().map(|&c| c as f32);
    b.extend(coords.flat_map(f32::to_be_bytes));
    b.extend(b"\nCELLS 2 10\n");
    b.extend(
        [4i32, 0, 1, 2, 3, 4, 1, 2, 3, 4]
            .iter()
            .flat_map(|v| v.to_be_bytes()),
    );
    b.extend(b"\nCELL_TYPES 2\n");
    b.extend([10i32, 10].iter().flat_map(|v| v.to_be_bytes()));
    b.extend(b"\nCELL_DATA 2\nCOLOR_SCALARS c 4\n\x01\x02\x03\x04\x05\x06\x07\x08\n");
    b.extend(b"LOOKUP_TABLE lut 1\n\x00\x0a\x0a\x0a\nSCALARS m short 1\nLOOKUP_TABLE default\n");
    b.extend([3i16, -4].iter().flat_map(|v| v.to_be_bytes()));
    b.extend(b"\n");
    let p = dir.join("b.vtk");
    std::fs::write(&p, &b).unwrap();
    let e = read_ugrid(&p).unwrap();
    assert_eq!((&e.points, &e.tets), (&d.points, &d.tets));
    assert_eq!(e.tet_attributes, [array("m", vec![3.0, -4.0])]);
}

/// What VTK 9.1's `vtkUnstructuredGridWriter` writes by default (file
/// version 5.1): offsets and connectivity arrays, and METADATA blocks with
/// INFORMATION keys and component names after arrays.
const VTK51: &str = "# vtk DataFile Version 5.1
vtk output
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 5 double
0 0 0 1 0 0 0 1 0 
0 0 1 1 1 1 
METADATA
INFORMATION 2
NAME L2_NORM_RANGE LOCATION vtkDataArray
DATA 2 0 1.73205 
NAME L2_NORM_FINITE_RANGE LOCATION vtkDataArray
DATA 2 0 1.73205 

CELLS 3 8
OFFSETS vtktypeint64
0 4 8 
CONNECTIVITY vtktypeint64
0 1 2 3 1 2 3 4 
CELL_TYPES 2
10
10

CELL_DATA 2
FIELD FieldData 2
region 1 2 int
1 2 
METADATA
INFORMATION 1
NAME L2_NORM_RANGE LOCATION vtkDataArray
DATA 2 1 2 

volume 1 2 double
0.16666666666666666 0.16666666666666666 
POINT_DATA 5
SCALARS temperature double 1
LOOKUP_TABLE default
0 0.25 0.5 0.75 1 
VECTORS velocity float
1 0 0 0 1 0 0 0 1 
0 0 0 1 1 1 
METADATA
COMPONENT_NAMES
vx
vy
vz

FIELD FieldData 1
distance 1 5 float
0 1 1 1 1.7320508 
";

#[test]
fn reads_version_5_1_files_as_vtk_9_writes_them() {
    let dir = scratch("vtk51");
    let p = dir.join("a.vtk");
    std::fs::write(&p, VTK51).unwrap();
    let d = read_ugrid(&p).unwrap();
    let expected_points = [
        [0.0; 3],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0; 3],
    ];
    assert_eq!(d.points, expected_points);
    assert_eq!(d.tets, [[0, 1, 2, 3], [1, 2, 3, 4]]);
    assert_eq!(
        d.tet_attributes,
        [
            array("region", vec![1.0, 2.0]),
            array("volume", vec![1.0 / 6.0; 2])
        ]
    );
    assert_eq!(
        d.point_attributes,
        [
            array("temperature", vec![0.0, 0.25, 0.5, 0.75, 1.0]),
            array("distance", vec![0.0, 1.0, 1.0, 1.0, 1.7320508f32 as f64]),
        ]
    );

    // The binary file VTK 9 writes for the same grid (big endian, each block
    // followed by a newline, METADATA as text after it).
    let mut b = b"# vtk DataFile Version 5.1\nvtk output\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 double\n".to_vec();
    b.extend(
        expected_points
            .iter()
            .flatten()
            .flat_map(|c| c.to_be_bytes()),
    );
    b.extend(
        b"\nMETADATA\nINFORMATION 2\nNAME L2_NORM_RANGE LOCATION vtkDataArray\nDATA 2 0 1.73205 \n",
    );
    b.extend(b"NAME L2_NORM_FINITE_RANGE LOCATION vtkDataArray\nDATA 2 0 1.73205 \n\n");
    b.extend(b"CELLS 3 8\nOFFSETS vtktypeint64\n");
    b.extend([0i64, 4, 8].iter().flat_map(|v| v.to_be_bytes()));
    b.extend(b"\nCONNECTIVITY vtktypeint64\n");
    b.extend(
        [0i64, 1, 2, 3, 1, 2, 3, 4]
            .iter()
            .flat_map(|v| v.to_be_bytes()),
    );
    b.extend(b"\nCELL_TYPES 2\n");
    b.extend([10i32, 10].iter().flat_map(|v| v.to_be_bytes()));
    b.extend(b"\nCELL_DATA 2\nFIELD FieldData 2\nregion 1 2 int\n");
    b.extend([1i32, 2].iter().flat_map(|v| v.to_be_bytes()));
    b.extend(
        b"\nMETADATA\nINFORMATION 1\nNAME L2_NORM_RANGE LOCATION vtkDataArray\nDATA 2 1 2 \n\n",
    );
    b.extend(b"volume 1 2 double\n");
    b.extend([1.0f64 / 6.0; 2].iter().flat_map(|v| v.to_be_bytes()));
    b.extend(b"\nPOINT_DATA 5\nSCALARS temperature double 1\nLOOKUP_TABLE default\n");
    b.extend(
        [0.0f64, 0.25, 0.5, 0.75, 1.0]
            .iter()
            .flat_map(|v| v.to_be_bytes()),
    );
    b.extend(b"\nVECTORS velocity float\n");
    b.extend([0.0f32; 15].iter().flat_map(|v| v.to_be_bytes()));
    b.extend(b"\nMETADATA\nCOMPONENT_NAMES\nvx\nvy\nvz\n\nFIELD FieldData 1\ndistance 1 5 float\n");
    b.extend(
        [0.0f32, 1.0, 1.0, 1.0, 1.7320508]
            .iter()
            .flat_map(|v| v.to_be_bytes()),
    );
    b.extend(b"\n");
    let p = dir.join("b.vtk");
    std::fs::write(&p, &b).unwrap();
    assert_eq!(read_ugrid(&p).unwrap(), d);
}

#[test]
fn other_cell_types_are_refused_with_their_line() {
    let dir = scratch("vtk-cells");
    let p = dir.join("tri.vtk");
    let text = VTK51.replace(
        "CELLS 3 8\nOFFSETS vtktypeint64\n0 4 8 \nCONNECTIVITY vtktypeint64\n0 1 2 3 1 2 3 4 \nCELL_TYPES 2\n10\n10\n",
        "CELLS 3 7\nOFFSETS vtktypeint64\n0 4 7 \nCONNECTIVITY vtktypeint64\n0 1 2 3 1 2 3 \nCELL_TYPES 2\n10\n5\n",
    );
    std::fs::write(&p, text).unwrap();
    let e = read_ugrid(&p).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Parse);
    assert_eq!(
        e.message,
        format!(
            "{}: line 22: cell 1 has VTK type 5: only tetrahedra (VTK type 10) are supported",
            p.display()
        )
    );
}

#[test]
fn tetmesh_functions_choose_the_format_by_extension() {
    let dir = scratch("dispatch");
    let mut data = mesh(["attribute0", "attribute1"], "region0");
    write_tetmesh(&dir.join("m.ele"), &data).unwrap();
    assert!(std::fs::read_to_string(dir.join("m.node"))
        .unwrap()
        .contains("\n0 "));
    assert_bit_exact(&read_tetmesh(&dir.join("m.node")).unwrap(), &data);
    assert_bit_exact(&read_tetmesh(&dir.join("m.ele")).unwrap(), &data);
    write_tetmesh(&dir.join("n.node"), &data).unwrap();
    assert!(dir.join("n.ele").exists() && dir.join("n.face").exists());

    write_tetmesh(&dir.join("m.VTK"), &data).unwrap();
    assert!(std::fs::read(dir.join("m.VTK"))
        .unwrap()
        .starts_with(b"# vtk DataFile Version 4.2\ntessera tetrahedral mesh\nASCII\n"));
    (data.point_markers, data.face_markers) = (None, None);
    data.faces.clear();
    assert_bit_exact(&read_tetmesh(&dir.join("m.VTK")).unwrap(), &data);

    for name in ["m.msh", "m"] {
        let e = write_tetmesh(&dir.join(name), &data).unwrap_err();
        assert_eq!(e.kind, ErrorKind::InvalidArgument);
        let e = read_tetmesh(&dir.join(name)).unwrap_err();
        assert_eq!(e.kind, ErrorKind::InvalidArgument);
        assert!(
            e.message.contains("expected .ele, .node or .vtk"),
            "{}",
            e.message
        );
    }
}

#[test]
fn malformed_files_are_parse_errors_naming_file_and_line() {
    let dir = scratch("malformed");
    let data = mesh(["attribute0", "attribute1"], "region0");
    write_tetgen(&dir.join("m"), &data, true).unwrap();
    // A 0 in a 1-based .ele is out of range after conversion.
    let ele = std::fs::read_to_string(dir.join("m.ele"))
        .unwrap()
        .replace("\n2 2 3 4 5", "\n2 0 3 4 5");
    std::fs::write(dir.join("m.ele"), ele).unwrap();
    let e = read_tetgen(&dir.join("m")).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Parse);
    let ele = dir.join("m.ele").display().to_string();
    assert_eq!(
        e.message,
        format!("{ele}: line 3: vertex 1 is 0, outside the 5 points numbered from 1")
    );

    // Truncations of a binary VTK file, at every byte, fail cleanly.
    let p = dir.join("full.vtk");
    let mut vtk_data = data.clone();
    (vtk_data.point_markers, vtk_data.face_markers) = (None, None);
    vtk_data.faces.clear();
    write_ugrid(&p, &vtk_data, true).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    let cut = dir.join("cut.vtk");
    for len in 0..bytes.len() {
        std::fs::write(&cut, &bytes[..len]).unwrap();
        match read_ugrid(&cut) {
            Err(e) => {
                assert_eq!(e.kind, ErrorKind::Parse, "{len}: {}", e.message);
                assert!(
                    e.message.starts_with(&format!("{}: line ", cut.display())),
                    "{len}: {}",
                    e.message
                );
            }
            // A cut between sections leaves a complete, shorter file.
            Ok(d) => {
                assert!(d.points.is_empty() || d.points == vtk_data.points, "{len}");
                assert!(d.tets.is_empty() || d.tets == vtk_data.tets, "{len}");
            }
        }
    }
    // ...and so do truncations of the ASCII file.
    write_ugrid(&p, &vtk_data, false).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    for len in 0..text.len() {
        std::fs::write(&cut, &text[..len]).unwrap();
        if let Err(e) = read_ugrid(&cut) {
            assert_eq!(e.kind, ErrorKind::Parse, "{len}: {}", e.message);
            assert!(e.message.contains(": line "), "{len}: {}", e.message);
        }
    }
}
