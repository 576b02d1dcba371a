//! Unstructured-grid reader tests: parse errors name the file and the line.

use super::*;
use crate::error::expect_error;
use crate::io::testutil::{assert_parse_case, scratch};
use crate::ErrorKind;

const HEAD: &str = "# vtk DataFile Version 4.2\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n";
/// Lines 5–6.
const POINTS: &str = "POINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\n";
/// Lines 7–10.
const CELLS: &str = "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n";
const HEAD5: &str = "# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n";

fn read_text(dir: &Path, name: &str, bytes: &[u8]) -> Result<TetData> {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    read_ugrid(&p)
}

#[test]
fn reads_the_minimal_file_in_both_layouts() {
    let dir = scratch("ugrid-minimal");
    let old = read_text(&dir, "a.vtk", format!("{HEAD}{POINTS}{CELLS}").as_bytes()).unwrap();
    assert_eq!(old.tets, [[0, 1, 2, 3]]);
    assert_eq!(old.points[3], [0.0, 0.0, 1.0]);
    let cells = "CELLS 2 4\nOFFSETS vtktypeint64\n0 4\nCONNECTIVITY vtktypeint64\n0 1 2 3\n\
                 CELL_TYPES 1\n10\n";
    let new = read_text(&dir, "b.vtk", format!("{HEAD5}{POINTS}{cells}").as_bytes()).unwrap();
    assert_eq!(new, old);
    let empty = format!("{HEAD5}POINTS 0 float\nCELLS 0 0\nCELL_TYPES 0\n");
    assert_eq!(
        read_text(&dir, "c.vtk", empty.as_bytes()).unwrap(),
        TetData::default()
    );
}

#[test]
fn binary_values_and_metadata_after_them() {
    let dir = scratch("ugrid-binary");
    let mut b =
        b"# vtk DataFile Version 5.1\nt\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n"
            .to_vec();
    // A coordinate whose bytes are newlines must not disturb the parse.
    let newlines = f32::from_be_bytes([0x41, b'\n', b'\n', b'\n']);
    for c in [
        0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, newlines, 0.0, 0.0, 0.0, 0.1,
    ] {
        b.extend(c.to_be_bytes());
    }
    b.extend(b"\nMETADATA\nINFORMATION 0\n\nCELLS 2 4\nOFFSETS vtktypeint64\n");
    for o in [0i64, 4] {
        b.extend(o.to_be_bytes());
    }
    b.extend(b"\nCONNECTIVITY vtktypeint64\n");
    for i in [0i64, 1, 2, 3] {
        b.extend(i.to_be_bytes());
    }
    b.extend(b"\nCELL_TYPES 1\n");
    b.extend(10i32.to_be_bytes());
    b.extend(b"\nCELL_DATA 1\nSCALARS r unsigned_char 1\nLOOKUP_TABLE default\n");
    let mut good = b.clone();
    good.extend(b"\n\n"); // the value 10 (a newline byte) and a line ending
    let d = read_text(&dir, "a.vtk", &good).unwrap();
    assert_eq!(d.points[2], [0.0, newlines as f64, 0.0]);
    assert_eq!(d.points[3], [0.0, 0.0, 0.1f32 as f64]);
    assert_eq!(d.tets, [[0, 1, 2, 3]]);
    assert_eq!(d.tet_attributes[0].values, [10.0]);
    expect_error(
        read_text(&dir, "b.vtk", &b),
        ErrorKind::Parse,
        "truncated binary data: 1 values of \"r\" of 1 bytes each, 0 bytes left",
    );
}

#[test]
fn parse_errors_name_file_and_line() {
    let dir = scratch("ugrid-errors");
    let geometry = format!("{HEAD}{POINTS}{CELLS}");
    let binary = HEAD.replace("ASCII", "BINARY");
    let cases: Vec<(String, &str)> = vec![
        (HEAD.replace("UNSTRUCTURED_GRID", "POLYDATA"), "line 4: dataset type \"polydata\" is not supported (only UNSTRUCTURED_GRID)"),
        (format!("{HEAD}POLYGONS 1 4\n"), "line 5: unexpected \"POLYGONS\" in the UNSTRUCTURED_GRID geometry"),
        (format!("{HEAD}POINTS -1 double\n"), "line 5: the number of points is \"-1\", expected a non-negative integer"),
        (format!("{HEAD}POINTS 4 int64\n"), "line 5: data type \"int64\" is not supported"),
        (format!("{HEAD}POINTS 4 double\n0 0 0 1\n"), "line 7: the file ends after 4 of 12 point coordinates"),
        (format!("{HEAD}POINTS 2 double\n0 0 x\n"), "line 6: point coordinates: value 2 is \"x\", expected a finite number"),
        (format!("{HEAD}POINTS 1 double\n0\n0 nan\n"), "line 7: point coordinates: value 2 is \"nan\""),
        (format!("{HEAD}POINTS 1 int\n0 0 3000000000\n"), "line 6: point coordinates: value 2 is \"3000000000\", expected an integer in"),
        (format!("{HEAD}POINTS 1000000000 double\n0 0 0\n"), "line 7: the file ends after 3 of 3000000000"),
        (format!("{HEAD}CELLS 1 5\n"), "line 5: CELLS before POINTS"),
        (format!("{HEAD}{POINTS}CELLS 1 5\n4 0 1 2 4\n"), "line 8: cell 0 refers to point 4, outside the 4 points"),
        (format!("{HEAD}{POINTS}CELLS 1 5\n4 0 -1 2 3\n"), "line 8: cell 0 refers to point -1"),
        (format!("{HEAD}{POINTS}CELLS 1 5\n-4 0 1 2 3\n"), "line 8: cell 0 has -4 points"),
        (format!("{HEAD}{POINTS}CELLS 1 4\n4 0 1 2\n"), "line 7: CELLS 1 4: the list holds 1 cells, the last with 1 indices missing"),
        (format!("{HEAD}{POINTS}CELLS 1 10\n4 0 1 2 3\n4 0 1 2 3\n"), "line 9: the cell list holds more than the 1 cells declared"),
        (format!("{HEAD}{POINTS}CELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 2\n10\n5\n"), "line 12: cell 1 has VTK type 5: only tetrahedra (VTK type 10) are supported"),
        (format!("{HEAD}{POINTS}CELLS 2 10\n4 0 1 2 3\n4 0 1 2 3\nCELL_TYPES 2\n12\n10\n"), "line 11: cell 0 has VTK type 12"),
        (format!("{HEAD}{POINTS}CELLS 2 11\n5 0 1 2 3 0\n4 0 1 2 3\nCELL_TYPES 2\n10 5\n"), "line 8: cell 0 is a tetrahedron (VTK type 10) with 5 points instead of 4"),
        (format!("{HEAD}{POINTS}CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 2\n10 10\n"), "line 9: CELL_TYPES 2 does not match the 1 cells"),
        (format!("{HEAD}{POINTS}CELLS 1 5\n4 0 1 2 3\n"), "line 7: CELLS without CELL_TYPES"),
        (format!("{HEAD}{POINTS}CELL_TYPES 1\n10\n"), "line 7: CELL_TYPES before CELLS"),
        (format!("{geometry}CELL_TYPES 1\n10\n"), "line 11: a second CELL_TYPES"),
        (format!("{geometry}POINT_DATA 3\n"), "line 11: POINT_DATA 3 does not match the 4 points"),
        (format!("{geometry}CELL_DATA -1\n"), "line 11: the CELL_DATA count is \"-1\""),
        (format!("{geometry}POINT_DATA 4\nSCALARS s float\n1 2 3 4\n"), "line 13: expected LOOKUP_TABLE, found \"2\""),
        (format!("{geometry}POINT_DATA 4\nSCALARS s float x\n"), "line 12: expected the number of components or LOOKUP_TABLE, found \"x\""),
        (format!("{geometry}POINT_DATA 4\nBOGUS x\n"), "line 12: unsupported attribute \"bogus\""),
        (format!("{geometry}POINT_DATA 4\nPOINTS 4 float\n"), "line 12: unsupported attribute \"points\""),
        (format!("{geometry}POINT_DATA 4\nFIELD f 1\na 1 3 double\n1 2 3\n"), "line 13: array \"a\" has 3 tuples for 4 in its section"),
        (format!("{geometry}POINT_DATA 4\nVECTORS v float\n1 2 3\n"), "line 14: the file ends after 3 of 12 values of \"v\""),
        (format!("{geometry}CELL_DATA 1\nSCALARS s bit 1\n"), "line 12: data type \"bit\" is not supported"),
        (format!("{HEAD5}{POINTS}CELLS 2 4\nOFFSETS vtktypeint64\n0 5\n"), "line 9: offset 1 is 5, outside 0..=4"),
        (format!("{HEAD5}{POINTS}CELLS 2 4\nOFFSETS vtktypeint64\n1 4\n"), "line 9: the first offset is 1, expected 0"),
        (format!("{HEAD5}{POINTS}CELLS 3 4\nOFFSETS int\n0 4\n2\n"), "line 10: offset 2 (2) is below offset 1 (4)"),
        (format!("{HEAD5}{POINTS}CELLS 2 8\nOFFSETS int\n0 4\n"), "line 7: the last offset is 4, but CONNECTIVITY has 8 entries"),
        (format!("{HEAD5}{POINTS}CELLS 2 4\nCONNECTIVITY int\n"), "line 8: expected OFFSETS, found \"connectivity\""),
        (format!("{HEAD5}{POINTS}CELLS 3 8\nOFFSETS int\n0 4 8\nCONNECTIVITY int\n0 1 2 3\n0 1 2 9\n"), "line 12: cell 1 refers to point 9"),
        (format!("{HEAD5}{POINTS}CELLS 2 3\nOFFSETS int\n0 3\nCONNECTIVITY int\n0 1 2\nCELL_TYPES 1 5\n"), "line 12: cell 0 has VTK type 5"),
        (format!("{binary}POINTS 4 double\n") + "12345678901234567890", "line 6: truncated binary data: 12 point coordinates of 8 bytes each, 20 bytes left"),
        (format!("{binary}POINTS 1000000000 float\n\0\0"), "line 6: truncated binary data: 3000000000 point coordinates"),
        (format!("{binary}POINTS 5000000000 float\n"), "line 5: 5000000000 points do not fit 32-bit indices"),
    ];
    for (i, (text, expected)) in cases.iter().enumerate() {
        let p = dir.join(format!("e{i}.vtk"));
        std::fs::write(&p, text).unwrap();
        let e = read_ugrid(&p).unwrap_err();
        assert_parse_case(i, &e, &format!("{}: ", p.display()), expected);
    }
    let mut nan = format!("{binary}POINTS 1 double\n").into_bytes();
    nan.extend([0.0, f64::NAN, 0.0].iter().flat_map(|v| v.to_be_bytes()));
    expect_error(
        read_text(&dir, "nan.vtk", &nan),
        ErrorKind::Parse,
        "line 6: point 0 has the non-finite coordinate NaN",
    );
    expect_error(
        read_ugrid(&dir.join("absent.vtk")),
        ErrorKind::Io,
        "absent.vtk",
    );
}
