//! Hex-mesh files: exact round trips, hand-written files in both VTK cell
//! layouts and in binary, wrong cell types, inverted hexes, tags.

use super::*;
use crate::attributes::NamedArray;
use crate::error::expect_error;
use crate::hex::{hex_block, hex_l_block};
use crate::io::surface::obj::read_obj;
use crate::io::testutil::scratch;
use crate::ErrorKind;

const HEAD: &str = "# vtk DataFile Version 4.2\nh\nASCII\nDATASET UNSTRUCTURED_GRID\n";
const HEAD5: &str = "# vtk DataFile Version 5.1\nh\nASCII\nDATASET UNSTRUCTURED_GRID\n";
/// The unit cube in VTK_HEXAHEDRON order: lines 5–6.
const POINTS: &str = "POINTS 8 double\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n";
const CUBE: [[f64; 3]; 8] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [1.0, 0.0, 1.0],
    [1.0, 1.0, 1.0],
    [0.0, 1.0, 1.0],
];

fn write_read(dir: &Path, name: &str, bytes: &[u8]) -> Result<HexMesh> {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    read_hex_vtk(&p)
}

/// `head` made BINARY, then [`CUBE`] as `POINTS 8 {ty}`, each coordinate
/// written by `encode`.
fn binary_points<const N: usize>(head: &str, ty: &str, encode: impl Fn(f64) -> [u8; N]) -> Vec<u8> {
    let mut b = head.replace("ASCII", "BINARY").into_bytes();
    b.extend(format!("POINTS 8 {ty}\n").into_bytes());
    b.extend(CUBE.iter().flatten().flat_map(|&c| encode(c)));
    b
}

/// The unit cube with one attribute `s` = 0..8.
fn cube() -> HexMesh {
    let mut m = HexMesh::new(CUBE.to_vec(), vec![[0, 1, 2, 3, 4, 5, 6, 7]]).unwrap();
    let values = (0..8).map(f64::from).collect();
    m.add_attribute(NamedArray {
        name: "s".into(),
        values,
    })
    .unwrap();
    m
}

/// An L block with perturbed positions whose decimal forms are long, and
/// two attributes (one with a name VTK must escape).
fn awkward() -> HexMesh {
    let l = hex_l_block(3, 1, 2).unwrap();
    let positions: Vec<[f64; 3]> = l
        .positions()
        .iter()
        .enumerate()
        .map(|(i, p)| p.map(|c| c + 0.1 / (3.0 + i as f64) - 1e-17 * c))
        .collect();
    let mut m = HexMesh::new(positions, l.hexes().to_vec()).unwrap();
    let n = m.num_vertices();
    for (name, f) in [("u", 1.0 / 3.0), ("heat flux %", -2.5e-300)] {
        let values = (0..n).map(|i| f * (i as f64 + 0.7)).collect();
        m.add_attribute(NamedArray {
            name: name.into(),
            values,
        })
        .unwrap();
    }
    m
}

#[test]
fn round_trips_bit_for_bit_in_ascii_and_binary() {
    let dir = scratch("hex-round-trip");
    let m = awkward();
    let p = dir.join("a.vtk");
    write_hex_vtk(&m, &p).unwrap();
    assert_eq!(read_hex_vtk(&p).unwrap(), m);
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains("\nCELL_TYPES 16\n12\n12\n"), "{text}");
    assert!(text.contains("\nSCALARS u double 1\n"), "{text}");
    assert!(text.contains("heat%20flux%20%25 1 "), "{text}");
    let b = dir.join("b.vtk");
    ugrid::write_hex_ugrid(&b, &m, true).unwrap();
    assert_eq!(read_hex_vtk(&b).unwrap(), m);
    // Without attributes: no POINT_DATA at all.
    let plain = hex_block([2, 1, 1], [0.5, 1.0, 2.0]).unwrap();
    write_hex_vtk(&plain, &p).unwrap();
    assert!(!std::fs::read_to_string(&p).unwrap().contains("POINT_DATA"));
    assert_eq!(read_hex_vtk(&p).unwrap(), plain);
}

#[test]
fn reads_hand_written_files_in_both_layouts_and_binary() {
    let dir = scratch("hex-hand");
    let data = "POINT_DATA 8\nSCALARS s int\nLOOKUP_TABLE default\n0 1 2 3 4 5 6 7\n";
    let old = format!("{HEAD}{POINTS}CELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n{data}");
    assert_eq!(write_read(&dir, "a.vtk", old.as_bytes()).unwrap(), cube());
    // 5.x layout, the attribute in a FIELD, a cell array (dropped).
    let new = format!(
        "{HEAD5}{POINTS}CELLS 2 8\nOFFSETS vtktypeint64\n0 8\n\
         CONNECTIVITY vtktypeint64\n0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n\
         CELL_DATA 1\nSCALARS c float 1\nLOOKUP_TABLE default\n9\n\
         POINT_DATA 8\nFIELD FieldData 1\ns 1 8 double\n0 1 2 3 4 5 6 7\n"
    );
    assert_eq!(write_read(&dir, "b.vtk", new.as_bytes()).unwrap(), cube());
    let mut b = binary_points(HEAD5, "float", |c| (c as f32).to_be_bytes());
    b.extend(b"\nCELLS 2 8\nOFFSETS vtktypeint64\n");
    b.extend([0i64, 8].iter().flat_map(|o| o.to_be_bytes()));
    b.extend(b"\nCONNECTIVITY vtktypeint64\n");
    b.extend((0..8i64).flat_map(|i| i.to_be_bytes()));
    b.extend(b"\nCELL_TYPES 1\n");
    b.extend(12i32.to_be_bytes());
    b.extend(b"\nPOINT_DATA 8\nSCALARS s unsigned_char 1\nLOOKUP_TABLE default\n");
    b.extend(0..8u8);
    b.extend(b"\n");
    assert_eq!(write_read(&dir, "c.vtk", &b).unwrap(), cube());
}

#[test]
fn wrong_cell_types_name_the_cell_type_and_line() {
    let dir = scratch("hex-types");
    let tet = format!("{HEAD}{POINTS}CELLS 1 5\n4 0 1 2 4\nCELL_TYPES 1\n10\n");
    let hex = "CELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n";
    let cases = [
        (
            tet.clone(),
            "line 10: cell 0 has VTK type 10: only hexahedra (VTK type 12) are supported",
        ),
        (
            format!(
                "{HEAD}{POINTS}CELLS 2 14\n8 0 1 2 3 4 5 6 7\n4 0 1 2 4\nCELL_TYPES 2\n12\n10\n"
            ),
            "line 12: cell 1 has VTK type 10: only hexahedra (VTK type 12) are supported",
        ),
        (
            format!("{HEAD}{POINTS}CELLS 1 5\n4 0 1 2 4\nCELL_TYPES 1\n12\n"),
            "line 8: cell 0 is a hexahedron (VTK type 12) with 4 points instead of 8",
        ),
        (
            format!(
                "{HEAD5}{POINTS}CELLS 2 7\nOFFSETS int\n0 7\nCONNECTIVITY int\n\
                 0 1 2 3 4 5 6\nCELL_TYPES 1\n12\n"
            ),
            "line 9: cell 0 is a hexahedron (VTK type 12) with 7 points instead of 8",
        ),
    ];
    for (i, (text, expected)) in cases.iter().enumerate() {
        let e = write_read(&dir, &format!("e{i}.vtk"), text.as_bytes()).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Parse, "case {i}: {}", e.message);
        assert!(
            e.message.contains(&format!("e{i}.vtk: {expected}")),
            "case {i}: {}",
            e.message
        );
    }
    // And the tetrahedral reader refuses hexes.
    let p = dir.join("h.vtk");
    std::fs::write(&p, format!("{HEAD}{POINTS}{hex}")).unwrap();
    let e = ugrid::read_ugrid(&p).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Parse);
    assert!(
        e.message.contains(
            "h.vtk: line 10: cell 0 has VTK type 12: only tetrahedra (VTK type 10) are supported"
        ),
        "{}",
        e.message
    );
    assert_eq!(
        ugrid::read_ugrid(&dir.join("e0.vtk")).unwrap().tets.len(),
        1
    );
}

#[test]
fn mesh_validation_errors_name_the_file() {
    let dir = scratch("hex-invalid");
    let inverted = format!("{HEAD}{POINTS}CELLS 1 9\n8 4 5 6 7 0 1 2 3\nCELL_TYPES 1\n12\n");
    let e = write_read(&dir, "inv.vtk", inverted.as_bytes()).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Degenerate, "{}", e.message);
    let prefix = format!("{}: hex 0 ", dir.join("inv.vtk").display());
    assert!(
        e.message.starts_with(&prefix) && e.message.contains("is inverted"),
        "{}",
        e.message
    );
    let repeated = format!("{HEAD}{POINTS}CELLS 1 9\n8 0 1 2 3 4 5 6 6\nCELL_TYPES 1\n12\n");
    let e = write_read(&dir, "rep.vtk", repeated.as_bytes()).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument, "{}", e.message);
    assert!(e.message.contains("rep.vtk: hex 0"), "{}", e.message);
    let mut nan = binary_points(HEAD, "int", |c| (c as i32).to_be_bytes());
    nan.extend(b"\nCELLS 1 9\n");
    nan.extend((8..9).chain(0..8i32).flat_map(|i| i.to_be_bytes()));
    nan.extend(b"\nCELL_TYPES 1\n");
    nan.extend(12i32.to_be_bytes());
    nan.extend(b"\nPOINT_DATA 8\nSCALARS s double 1\nLOOKUP_TABLE default\n");
    nan.extend((0..8).flat_map(|i| [0.0, f64::NAN][i / 7].to_be_bytes()));
    let e = write_read(&dir, "nan.vtk", &nan).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument, "{}", e.message);
    assert!(
        e.message
            .contains("nan.vtk: attribute \"s\" is not finite at vertex 7"),
        "{}",
        e.message
    );
}

#[test]
fn boundary_obj_holds_the_outward_quads() {
    let dir = scratch("hex-boundary");
    let m = hex_l_block(3, 1, 1).unwrap();
    let p = dir.join("b.obj");
    write_hex_boundary_obj(&m, &p).unwrap();
    let s = read_obj(&p).unwrap();
    let (expected, _) = m.boundary().unwrap();
    assert_eq!(s.positions(), expected.positions());
    assert_eq!(s.faces().count(), expected.faces().count());
    assert!(s.faces().zip(expected.faces()).all(|(a, b)| a == b));
    // 8 cells of an L: 2·8 caps, 12 outer side quads.
    assert_eq!(s.faces().count(), 28);
}

#[test]
fn reads_tags_and_names_file_and_line_on_errors() {
    let dir = scratch("hex-tags");
    let p = dir.join("t.txt");
    let text = "# creases\ncorner 3\n\nedge 0 1 # the first\n  face 4 5 6 7\r\nedge 1 2\n";
    std::fs::write(&p, text).unwrap();
    let t = read_hex_tags(&p).unwrap();
    assert_eq!(
        t,
        HexTags {
            corners: vec![3],
            edges: vec![[0, 1], [1, 2]],
            faces: vec![[4, 5, 6, 7]],
        }
    );
    std::fs::write(&p, "").unwrap();
    assert_eq!(read_hex_tags(&p).unwrap(), HexTags::default());
    let cases = [
        (
            "corner 1\ncrease 0 1\n",
            "line 2: unknown record \"crease\"",
        ),
        ("edge 0\n", "line 1: edge takes 2 vertex indices, found 1"),
        (
            "\n\nface 0 1 2 3 4\n",
            "line 3: face takes 4 vertex indices, found 5",
        ),
        (
            "corner -1\n",
            "line 1: corner: \"-1\" is not a vertex index",
        ),
        (
            "edge 0 1.5\n",
            "line 1: edge: \"1.5\" is not a vertex index",
        ),
        ("corner 4294967296\n", "line 1: corner: \"4294967296\""),
    ];
    for (i, (text, expected)) in cases.iter().enumerate() {
        let p = dir.join(format!("e{i}.txt"));
        std::fs::write(&p, text).unwrap();
        let e = read_hex_tags(&p).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Parse, "case {i}: {}", e.message);
        assert!(
            e.message.contains(&format!("e{i}.txt: {expected}")),
            "case {i}: {}",
            e.message
        );
    }
    expect_error(
        read_hex_tags(&dir.join("absent.txt")),
        ErrorKind::Io,
        "absent.txt",
    );
}
