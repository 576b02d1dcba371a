//! Surface meshes against analytic ground truth, and through every file format.

use tessera::attributes::NamedArray;
use tessera::io::{read_surface, write_surface};
use tessera::surface::shapes::cube;
use tessera::surface::SurfaceMesh;

/// The icosahedron of edge 2 centred at the origin: vertices are the cyclic
/// permutations of (0, ±1, ±φ), faces the triples at mutual distance 2,
/// oriented outward.
fn icosahedron() -> SurfaceMesh {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let mut p = Vec::new();
    for s in [[1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], [-1.0, -1.0]] {
        let (a, b) = (s[0], s[1] * phi);
        p.extend([[0.0, a, b], [a, b, 0.0], [b, 0.0, a]]);
    }
    let d2 = |i: usize, j: usize| (0..3).map(|k| (p[i][k] - p[j][k]).powi(2)).sum::<f64>();
    let edge = |i, j| (d2(i, j) - 4.0).abs() < 1e-9;
    let mut faces = Vec::new();
    for i in 0..12 {
        for j in i + 1..12 {
            for k in j + 1..12 {
                if edge(i, j) && edge(j, k) && edge(i, k) {
                    let (u, v) = (
                        [0, 1, 2].map(|c| p[j][c] - p[i][c]),
                        [0, 1, 2].map(|c| p[k][c] - p[i][c]),
                    );
                    let n = [
                        u[1] * v[2] - u[2] * v[1],
                        u[2] * v[0] - u[0] * v[2],
                        u[0] * v[1] - u[1] * v[0],
                    ];
                    let outward = (0..3).map(|c| n[c] * p[i][c]).sum::<f64>() > 0.0;
                    faces.push(if outward {
                        [i as u32, j as u32, k as u32]
                    } else {
                        [i as u32, k as u32, j as u32]
                    });
                }
            }
        }
    }
    assert_eq!(faces.len(), 20);
    SurfaceMesh::from_faces(p, faces).unwrap()
}

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol * b.abs().max(1.0), "{a} vs {b}");
}

#[test]
fn closed_solids_have_their_analytic_area_volume_and_topology() {
    let s5 = 5f64.sqrt();
    // Icosahedron of edge a = 2: area 5√3 a², volume 5 (3 + √5) a³ / 12.
    let cases = [
        ("cube", cube(), 6.0, 1.0),
        ("triangulated cube", cube().triangulated(), 6.0, 1.0),
        (
            "icosahedron",
            icosahedron(),
            20.0 * 3f64.sqrt(),
            10.0 * (3.0 + s5) / 3.0,
        ),
    ];
    for (name, m, area, volume) in cases {
        // Sums of a few dozen products of O(1) terms: a few ulps of the total.
        close(m.area(), area, 1e-12);
        close(m.volume(), volume, 1e-12);
        let t = m.topology();
        assert!(t.is_closed(), "{name}");
        assert!(t.is_edge_manifold(), "{name}");
        assert!(t.is_consistently_oriented(), "{name}");
        assert_eq!(t.euler_characteristic(), 2, "{name}");
    }
    assert_eq!(cube().triangulated().num_faces(), 12);
    // Turning the icosahedron inside out negates its volume.
    let ico = icosahedron();
    let inside_out: Vec<Vec<u32>> = ico
        .faces()
        .map(|f| f.iter().rev().copied().collect())
        .collect();
    let flipped = SurfaceMesh::from_faces(ico.positions().to_vec(), inside_out).unwrap();
    close(flipped.volume(), -ico.volume(), 1e-15);
    assert!(flipped.topology().is_consistently_oriented());
}

#[test]
fn defects_are_detected() {
    let c = cube();
    let open = SurfaceMesh::from_faces(c.positions().to_vec(), c.faces().take(5)).unwrap();
    let t = open.topology();
    assert!(!t.is_closed() && t.is_edge_manifold() && t.is_consistently_oriented());
    assert_eq!((t.boundary_edges, t.euler_characteristic()), (4, 1));

    let mut faces: Vec<Vec<u32>> = c.faces().map(<[u32]>::to_vec).collect();
    faces[4].reverse();
    let t = SurfaceMesh::from_faces(c.positions().to_vec(), faces)
        .unwrap()
        .topology();
    assert!(t.is_closed() && !t.is_consistently_oriented());
    assert_eq!(t.inconsistent_edges, 4);

    // Bow-tie: two tetrahedra touching along the edge 0–1, which four faces use.
    let p = vec![
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
    ];
    let tet = |a: u32, b: u32, c: u32, d: u32| [[a, c, b], [a, b, d], [a, d, c], [b, c, d]];
    let faces: Vec<[u32; 3]> = tet(0, 1, 2, 3).into_iter().chain(tet(0, 1, 4, 5)).collect();
    let bowtie = SurfaceMesh::from_faces(p, faces).unwrap();
    let t = bowtie.topology();
    assert_eq!(t.non_manifold_edges, 1);
    assert!(!t.is_edge_manifold() && !t.is_closed());
    let e = bowtie.edges();
    assert_eq!(e.uses(e.find(1, 0).unwrap()).len(), 4);
}

#[test]
fn every_format_round_trips_positions_and_faces() {
    let dir = std::env::temp_dir().join(format!("tessera-surface-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ico = icosahedron();
    let mut m = SurfaceMesh::from_faces(ico.positions().to_vec(), ico.faces()).unwrap();
    m.add_attribute(NamedArray {
        name: "height".into(),
        values: m.positions().iter().map(|p| p[2] / 3.0).collect(),
    })
    .unwrap();
    let bits = |m: &SurfaceMesh| -> Vec<u64> {
        m.positions()
            .iter()
            .flatten()
            .map(|x| x.to_bits())
            .collect()
    };
    let faces = |m: &SurfaceMesh| -> Vec<Vec<u32>> { m.faces().map(<[u32]>::to_vec).collect() };
    for ext in ["obj", "ply", "off", "vtk"] {
        let path = dir.join(format!("ico.{ext}"));
        write_surface(&m, &path).unwrap();
        let r = read_surface(&path).unwrap();
        assert_eq!(bits(&r), bits(&m), "{ext}");
        assert_eq!(faces(&r), faces(&m), "{ext}");
    }
    // STL holds f32 corners: the cube's are exact; vertices are renumbered.
    let path = dir.join("cube.stl");
    write_surface(&cube(), &path).unwrap();
    let r = read_surface(&path).unwrap();
    assert_eq!(r.num_vertices(), 8);
    assert_eq!(r.num_faces(), 12);
    let corners = |m: &SurfaceMesh| {
        let mut t: Vec<[[u64; 3]; 3]> = m
            .triangles()
            .iter()
            .map(|t| t.map(|v| m.positions()[v as usize].map(f64::to_bits)))
            .collect();
        t.sort();
        t
    };
    assert_eq!(corners(&r), corners(&cube()));
    assert!(r.topology().is_closed() && r.topology().is_consistently_oriented());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A scratch folder for one test.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("surface-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn face_lists(m: &SurfaceMesh) -> Vec<Vec<u32>> {
    m.faces().map(<[u32]>::to_vec).collect()
}

fn read_bytes(dir: &std::path::Path, name: &str, bytes: &[u8]) -> tessera::Result<SurfaceMesh> {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    read_surface(&path)
}

/// A big-endian binary PLY as vtkPLYWriter writes it by default: float
/// positions, a double and a uchar vertex property, an unused list, faces
/// with a uchar count and int indices, and a trailing element.
#[test]
fn reads_binary_big_endian_ply() {
    let dir = scratch("ply-be");
    let positions: [[f32; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.1, 1.0, 0.0],
        [0.0, 0.3, -2.5e7],
    ];
    let mut b = b"ply\nformat binary_big_endian 1.0\ncomment made by hand\nelement vertex 4\n\
        property float x\nproperty float y\nproperty float z\nproperty double w\n\
        property uchar c\nproperty list uchar short extra\n\
        element face 2\nproperty list uchar int vertex_indices\nproperty int flag\n\
        element edge 1\nproperty int a\nend_header\n"
        .to_vec();
    for (i, p) in positions.iter().enumerate() {
        for c in p {
            b.extend(c.to_be_bytes());
        }
        b.extend((i as f64 / 3.0).to_be_bytes());
        b.push(200 + i as u8);
        b.push(2); // the list: two shorts
        b.extend(7i16.to_be_bytes());
        b.extend((-7i16).to_be_bytes());
    }
    for f in [&[0u32, 1, 2][..], &[0, 2, 3, 1][..]] {
        b.push(f.len() as u8);
        for &v in f {
            b.extend((v as i32).to_be_bytes());
        }
        b.extend(1i32.to_be_bytes());
    }
    b.extend(5i32.to_be_bytes());
    let m = read_bytes(&dir, "be.ply", &b).unwrap();
    let expected: Vec<[f64; 3]> = positions.iter().map(|p| p.map(f64::from)).collect();
    assert_eq!(m.positions(), &expected[..]);
    assert_eq!(face_lists(&m), [vec![0, 1, 2], vec![0, 2, 3, 1]]);
    let w: Vec<f64> = (0..4).map(|i| i as f64 / 3.0).collect();
    assert_eq!(m.attribute("w").unwrap().values, w);
    assert_eq!(
        m.attribute("c").unwrap().values,
        [200.0, 201.0, 202.0, 203.0]
    );
    // Little endian bytes under a big-endian header are read as big endian:
    // an index out of range is named with its byte offset.
    let n = b.len();
    b[n - 12..n - 8].copy_from_slice(&9i32.to_be_bytes());
    let e = read_bytes(&dir, "bad.ply", &b).unwrap_err();
    assert_eq!(e.kind, tessera::ErrorKind::Parse);
    assert!(
        e.message.contains(
            "element face 1 of 2, property vertex_indices: vertex index 9 is out of range"
        ),
        "{}",
        e.message
    );
    // Truncated inside the faces.
    let e = read_bytes(&dir, "cut.ply", &b[..n - 10]).unwrap_err();
    assert!(
        e.message.contains("the file ends in element face 1 of 2"),
        "{}",
        e.message
    );
}

/// Big-endian values for hand-made binary VTK files.
fn be_f32(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_be_bytes()).collect()
}
fn be_i32(values: &[i32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_be_bytes()).collect()
}
fn be_i64(values: &[i64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_be_bytes()).collect()
}
fn be_f64(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_be_bytes()).collect()
}

/// Five points: a square 0 1 2 3 in z = 0 and an apex 4.
const VTK_POINTS: [f32; 15] = [
    0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.5, 0.5, 0.1,
];

/// The faces the test files hold: the polygons (a triangle and the square),
/// then the triangles of the strip (0 1 4 2 3): (0 1 4), (4 1 2) flipped,
/// (4 2 3).
fn vtk_faces() -> Vec<Vec<u32>> {
    vec![
        vec![0, 1, 4],
        vec![0, 1, 2, 3],
        vec![0, 1, 4],
        vec![4, 1, 2],
        vec![4, 2, 3],
    ]
}

/// The body of a BINARY polydata file after the points, version ≤ 4.2
/// layout, with the strip section before the polygons (VTK puts strips
/// after polygons whatever the order), a LINES section and point data.
fn vtk_binary_legacy() -> Vec<u8> {
    let mut b =
        b"# vtk DataFile Version 4.2\nhand made\nBINARY\nDATASET POLYDATA\nPOINTS 5 float\n"
            .to_vec();
    b.extend(be_f32(&VTK_POINTS));
    b.extend(b"\nLINES 1 3\n");
    b.extend(be_i32(&[2, 0, 4]));
    b.extend(b"\nTRIANGLE_STRIPS 1 6\n");
    b.extend(be_i32(&[5, 0, 1, 4, 2, 3]));
    b.extend(b"\nPOLYGONS 2 9\n");
    b.extend(be_i32(&[3, 0, 1, 4, 4, 0, 1, 2, 3]));
    b.extend(b"\nPOINT_DATA 5\nSCALARS height double 1\nLOOKUP_TABLE default\n");
    b.extend(be_f64(&[0.0, 0.25, 1.0 / 3.0, -1e-300, 0.1]));
    b.extend(b"\nNORMALS Normals float\n");
    b.extend(be_f32(&[0.0, 0.0, 1.0].repeat(5)));
    b.push(b'\n');
    b
}

/// The same mesh in the VTK ≥ 5.1 layout, as VTK 9.1's vtkPolyDataWriter
/// writes it: OFFSETS and CONNECTIVITY of vtktypeint64, METADATA after the
/// points.
fn vtk_binary_5() -> Vec<u8> {
    let mut b =
        b"# vtk DataFile Version 5.1\nvtk output\nBINARY\nDATASET POLYDATA\nPOINTS 5 float\n"
            .to_vec();
    b.extend(be_f32(&VTK_POINTS));
    b.extend(b"\nMETADATA\nINFORMATION 0\n\n");
    b.extend(b"POLYGONS 3 7\nOFFSETS vtktypeint64\n");
    b.extend(be_i64(&[0, 3, 7]));
    b.extend(b"\nCONNECTIVITY vtktypeint64\n");
    b.extend(be_i64(&[0, 1, 4, 0, 1, 2, 3]));
    b.extend(b"\nTRIANGLE_STRIPS 2 5\nOFFSETS vtktypeint64\n");
    b.extend(be_i64(&[0, 5]));
    b.extend(b"\nCONNECTIVITY vtktypeint64\n");
    b.extend(be_i64(&[0, 1, 4, 2, 3]));
    b.extend(b"\nPOINT_DATA 5\nSCALARS height double 1\nLOOKUP_TABLE default\n");
    b.extend(be_f64(&[0.0, 0.25, 1.0 / 3.0, -1e-300, 0.1]));
    b.extend(b"\nNORMALS Normals float\n");
    b.extend(be_f32(&[0.0, 0.0, 1.0].repeat(5)));
    b.push(b'\n');
    b
}

#[test]
fn reads_binary_vtk_polydata_in_both_layouts_with_strips() {
    let dir = scratch("vtk-binary");
    let points: Vec<[f64; 3]> = VTK_POINTS
        .chunks(3)
        .map(|c| [c[0] as f64, c[1] as f64, c[2] as f64])
        .collect();
    for (name, bytes) in [
        ("legacy.vtk", vtk_binary_legacy()),
        ("v5.vtk", vtk_binary_5()),
    ] {
        let m = read_bytes(&dir, name, &bytes).unwrap();
        assert_eq!(m.positions(), &points[..], "{name}");
        assert_eq!(face_lists(&m), vtk_faces(), "{name}");
        assert_eq!(
            m.attribute("height").unwrap().values,
            [0.0, 0.25, 1.0 / 3.0, -1e-300, 0.1],
            "{name}"
        );
        assert_eq!(m.normals(), Some(&[[0.0, 0.0, 1.0]; 5][..]), "{name}");
        // Cut anywhere: an error, or (cut between sections) a mesh with
        // less in it; never a panic.
        let full = m;
        for len in (0..bytes.len() - 1).step_by(3) {
            if let Ok(m) = read_bytes(&dir, "cut.vtk", &bytes[..len]) {
                assert_ne!(m, full, "{name} cut at {len}");
            }
        }
    }
    // An index out of range names the section, the cell and the line where
    // its binary block starts.
    let mut b = vtk_binary_legacy();
    let at = b
        .windows(14)
        .position(|w| w == b"POLYGONS 2 9\n\0")
        .unwrap()
        + 13;
    b[at + 4..at + 8].copy_from_slice(&7i32.to_be_bytes());
    let e = read_bytes(&dir, "index.vtk", &b).unwrap_err();
    assert_eq!(e.kind, tessera::ErrorKind::Parse);
    assert!(
        e.message
            .contains("POLYGONS values: value 3: cell 0: vertex index 7 is out of range"),
        "{}",
        e.message
    );
    // A NaN coordinate.
    let mut b = vtk_binary_5();
    let at = b
        .windows(16)
        .position(|w| w == b"POINTS 5 float\n\0")
        .unwrap()
        + 15;
    b[at + 8..at + 12].copy_from_slice(&f32::NAN.to_be_bytes());
    let e = read_bytes(&dir, "nan.vtk", &b).unwrap_err();
    assert!(
        e.message.contains(
            "line 6: point coordinates: value 2: point 0 has the non-finite coordinate NaN"
        ),
        "{}",
        e.message
    );
}

#[test]
fn ascii_triangle_strips_keep_the_orientation_and_drop_joins() {
    let dir = scratch("vtk-strips");
    // Strip 0 1 2 3 4 5 over a 2 × 3 ribbon, then a second strip joined by
    // repeating 5 and 6 (degenerate triangles dropped).
    let text = "# vtk DataFile Version 3.0\nstrips\nASCII\nDATASET POLYDATA\nPOINTS 9 double\n\
                0 0 0 0 1 0 1 0 0 1 1 0 2 0 0 2 1 0 5 1 0 5 0 0 6 0 0\n\
                TRIANGLE_STRIPS 1 10\n9 0 1 2 3 4 5 5 6 7\n";
    let m = read_bytes(&dir, "s.vtk", text.as_bytes()).unwrap();
    assert_eq!(
        face_lists(&m),
        [
            vec![0, 1, 2],
            vec![2, 1, 3],
            vec![2, 3, 4],
            vec![4, 3, 5],
            vec![5, 6, 7]
        ]
    );
    // Every triangle faces +z or −z alike: an oriented open ribbon.
    let t = m.topology();
    assert!(t.is_consistently_oriented() && !t.is_closed(), "{t:?}");
    let normal_z = |f: &[u32]| {
        let p = |i: usize| m.positions()[f[i] as usize];
        let (a, b, c) = (p(0), p(1), p(2));
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    let signs: Vec<bool> = m.faces().map(|f| normal_z(f) > 0.0).collect();
    assert!(signs.iter().all(|&s| s == signs[0]), "{signs:?}");
}

#[test]
fn off_variants_are_refused_by_name() {
    let dir = scratch("off-variants");
    for (magic, name) in [
        ("COFF", "COFF"),
        ("NOFF", "NOFF"),
        ("STCNOFF", "STCNOFF"),
        ("4OFF", "4OFF"),
        ("nOFF", "nOFF"),
    ] {
        let text =
            format!("{magic}\n3 1 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n");
        let e = read_bytes(&dir, "v.off", text.as_bytes()).unwrap_err();
        assert_eq!(e.kind, tessera::ErrorKind::Parse);
        assert!(
            e.message.contains(&format!(
                "line 1: \"{name}\" files are not supported: only plain \"OFF\""
            )),
            "{}",
            e.message
        );
    }
    let e = read_bytes(&dir, "b.off", b"OFF BINARY\n\0\0\0\x03").unwrap_err();
    assert!(
        e.message.contains("binary OFF is not supported"),
        "{}",
        e.message
    );
}
