//! VTK legacy reader and writer tests on hand-written files.

use super::*;
use crate::error::expect_error;
use crate::grid::{Grid, ScalarType};
use crate::io::testutil::{assert_parse_case, scratch};
use crate::ErrorKind;

fn file(dir: &Path, name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

#[test]
fn reads_loose_ascii_with_trailing_sections() {
    let dir = scratch("vtk-ascii");
    let text = "# vtk DataFile Version 2.0\r\n\r\nascii\r\ndataset structured_points\r\n\
                aspect_ratio 2 3\n 4\nDIMENSIONS 3 1 1 origin -1 0 0\n\npoint_data 3\n\
                scalars density short 1 lookup_table default\n-1 0\n   32767\n\
                VECTORS v float\n1 2 3 4 5 6 7 8 9\n";
    let g = read(&file(&dir, "a.vtk", text.as_bytes())).unwrap();
    assert_eq!(g.dims(), [3, 1, 1]);
    assert_eq!(
        (g.origin(), g.spacing()),
        ([-1.0, 0.0, 0.0], [2.0, 3.0, 4.0])
    );
    assert_eq!(
        (g.values(), g.scalar_type()),
        (&[-1.0, 0.0, 32767.0][..], ScalarType::I16)
    );
}

#[test]
fn reads_binary_big_endian_and_flips_negative_spacing() {
    let dir = scratch("vtk-binary");
    let mut bytes = b"# vtk DataFile Version 3.0\nt\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 1\n\
                      SPACING -0.5 1 1\nORIGIN 0 0 0\nPOINT_DATA 2\nSCALARS s double\nLOOKUP_TABLE default\n"
        .to_vec();
    bytes.extend(1.25f64.to_be_bytes());
    bytes.extend(2.5f64.to_be_bytes());
    bytes.extend(b"\nFIELD FieldData 1\n");
    let g = read(&file(&dir, "b.vtk", &bytes)).unwrap();
    assert_eq!(
        (g.origin(), g.spacing()),
        ([-0.5, 0.0, 0.0], [0.5, 1.0, 1.0])
    );
    assert_eq!(
        (g.values(), g.scalar_type()),
        (&[2.5, 1.25][..], ScalarType::F32)
    );
}

#[test]
fn reads_color_scalars_as_unsigned_char() {
    let dir = scratch("vtk-color");
    let head = "# vtk DataFile Version 5.1\nvtk output\nFORMAT\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 1 1\n\
                POINT_DATA 3\nCOLOR_SCALARS c 1\n";
    let ascii = head.replace("FORMAT", "ASCII") + "0 0.00392157 1\n";
    let g = read(&file(&dir, "a.vtk", ascii.as_bytes())).unwrap();
    assert_eq!(
        (g.values(), g.scalar_type()),
        (&[0.0, 1.0, 255.0][..], ScalarType::U8)
    );
    let mut binary = head.replace("FORMAT", "BINARY").into_bytes();
    binary.extend([0, 128, 255, b'\n']);
    assert_eq!(
        read(&file(&dir, "b.vtk", &binary)).unwrap().values(),
        &[0.0, 128.0, 255.0]
    );
    let bad = head.replace("FORMAT", "ASCII") + "0 1.5 1\n";
    let e = read(&file(&dir, "c.vtk", bad.as_bytes())).unwrap_err();
    assert!(
        e.message
            .contains("line 8: sample 1 is '1.5', expected a color fraction in [0, 1]"),
        "{}",
        e.message
    );
}

#[test]
fn errors_name_file_and_line() {
    let dir = scratch("vtk-errors");
    let head = "# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET STRUCTURED_POINTS\n";
    let good = "DIMENSIONS 2 1 1\nPOINT_DATA 2\nSCALARS s float\nLOOKUP_TABLE default\n";
    let cases: Vec<(String, &str)> = vec![
        (
            "# vtk DataFile\n".into(),
            "line 2: unexpected end of file: expected the title line",
        ),
        ("P5\n".into(), "line 1: not a VTK legacy file"),
        (
            "# vtk DataFile Version 3.0\nt\nTEXT\n".into(),
            "line 3: expected ASCII or BINARY, found \"text\"",
        ),
        (
            "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n".into(),
            "line 4: dataset type \"polydata\" is not supported",
        ),
        (
            "# vtk DataFile Version 3.0\nt\nASCII\nPOINTS 3 float\n".into(),
            "line 4: expected DATASET, found \"points\"",
        ),
        (
            format!("{head}FIELD FieldData 1\n"),
            "line 5: unexpected \"field\" in the STRUCTURED_POINTS header",
        ),
        (
            format!("{head}DIMENSIONS 2 0 1\n"),
            "line 5: \"0\" is not a dimension >= 1",
        ),
        (
            format!("{head}DIMENSIONS 2 1\n"),
            "line 6: unexpected end of file: expected a dimension >= 1",
        ),
        (
            format!("{head}SPACING 1 0 1\n"),
            "line 5: \"0\" is not a finite, non-zero spacing",
        ),
        (
            format!("{head}ORIGIN 1 nan 1\n"),
            "\"nan\" is not a finite number",
        ),
        (
            format!("{head}POINT_DATA 2\n"),
            "line 5: POINT_DATA before DIMENSIONS",
        ),
        (
            format!("{head}DIMENSIONS 2 1 1\nPOINT_DATA 3\n"),
            "line 6: POINT_DATA 3 does not match DIMENSIONS [2, 1, 1]",
        ),
        (
            format!("{head}DIMENSIONS 2 1 1\nPOINT_DATA 2\nVECTORS v float\n"),
            "line 7: expected SCALARS or COLOR_SCALARS",
        ),
        (
            format!("{head}DIMENSIONS 2 1 1\nPOINT_DATA 2\nSCALARS s int\n"),
            "line 7: scalar type \"int\" is not supported",
        ),
        (
            format!("{head}DIMENSIONS 2 1 1\nPOINT_DATA 2\nSCALARS s float 3\n"),
            "line 7: \"3\" components per sample",
        ),
        (
            format!("{head}DIMENSIONS 2 1 1\nPOINT_DATA 2\nSCALARS s float\n1 2\n"),
            "line 8: expected LOOKUP_TABLE, found \"2\"",
        ),
        (
            format!("{head}DIMENSIONS 2 1 1\nPOINT_DATA 2\nCOLOR_SCALARS c 4\n"),
            "line 7: \"4\" components",
        ),
        (
            format!("{head}{good}1\n"),
            "line 10: data ends after 1 of 2 samples",
        ),
        (
            format!("{head}{good}1\n2e99\n"),
            "line 10: sample 1 is '2e99', expected a finite float32 number",
        ),
        (format!("{head}{good}1 nan\n"), "line 9: sample 1 is 'nan'"),
        (
            format!("{head}{good}").replace("ASCII", "BINARY") + "abcdefg",
            "line 9: truncated data: expected 8 bytes (2 float32 samples), found 7",
        ),
    ];
    for (i, (text, expected)) in cases.iter().enumerate() {
        let p = file(&dir, &format!("e{i}.vtk"), text.as_bytes());
        let e = read(&p).unwrap_err();
        assert_parse_case(i, &e, &p.display().to_string(), expected);
    }
    expect_error(read(&dir.join("absent.vtk")), ErrorKind::Io, "absent.vtk");
}

#[test]
fn writes_the_documented_header() {
    let dir = scratch("vtk-write");
    let g = Grid::with_type(
        [2, 1, 1],
        [0.5, 0.0, -2.0],
        [1.0, 0.1, 3.0],
        vec![1.0, 65535.0],
        ScalarType::U16,
    )
    .unwrap();
    let p = dir.join("w.vtk");
    write(&g, &p, false).unwrap();
    assert_eq!(
        std::fs::read_to_string(&p).unwrap(),
        "# vtk DataFile Version 3.0\ntessera grid\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 1\n\
         ORIGIN 0.5 0 -2\nSPACING 1 0.1 3\nPOINT_DATA 2\nSCALARS scalars unsigned_short 1\n\
         LOOKUP_TABLE default\n1 65535\n"
    );
    write(&g, &p, true).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    assert!(bytes.ends_with(b"LOOKUP_TABLE default\n\x00\x01\xff\xff\n"));
    let bad = Grid::with_type([1, 1, 1], [0.0; 3], [1.0; 3], vec![-1.0], ScalarType::U8).unwrap();
    assert_eq!(
        write(&bad, &p, true).unwrap_err().kind,
        ErrorKind::InvalidArgument
    );
}
