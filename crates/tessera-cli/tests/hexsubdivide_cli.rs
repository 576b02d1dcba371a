//! The `tessera hex-subdivide` command: a generated block and a VTK file
//! with a tags file, each giving the library's result bit for bit through
//! the ASCII VTK file (8^k hexes per input hex), the boundary OBJ, and
//! errors (the library's message, exit status 1).

use std::path::{Path, PathBuf};

use tessera::hex::{hex_block, hex_l_block, HexMesh};
use tessera::io::{read_hex_vtk, read_surface, write_hex_vtk};
use tessera::subdiv::{subdivide_hex, HexTags, MlcsOptions};

mod cli;
#[path = "../../../tests/common/mod.rs"]
mod common;

use cli::{failure, stdout, tessera};

fn scratch(name: &str) -> PathBuf {
    common::scratch("hexsubdivide-cli", name)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn block_input_gives_the_library_result_and_its_boundary() {
    let dir = scratch("block");
    let (vtk, obj) = (dir.join("a.vtk"), dir.join("a.obj"));
    let args = [
        "hex-subdivide",
        "block:3x2x1",
        "--levels",
        "2",
        "-o",
        s(&vtk),
        "--boundary",
        s(&obj),
    ];
    let text = stdout(&tessera(&args));
    assert!(text.contains("input: 6 hexes, 24 vertices"), "{text}");
    assert!(text.contains("output: 384 hexes"), "{text}");
    assert!(text.contains("min Jacobian: "), "{text}");
    assert!(text.contains("time: "), "{text}");
    let got = read_hex_vtk(&vtk).unwrap();
    assert_eq!(got.num_hexes(), 6 * 8usize.pow(2));
    let expected = subdivide_hex(
        &hex_block([3, 2, 1], [1.0; 3]).unwrap(),
        2,
        &HexTags::default(),
        &MlcsOptions::default(),
    )
    .unwrap();
    assert_eq!(got, expected);
    let boundary = read_surface(&obj).unwrap();
    // A 12 × 8 × 4 grid of cells: 2·(96 + 48 + 32) boundary quads.
    assert_eq!(boundary.num_faces(), 352);
    assert_eq!(
        boundary.positions(),
        expected.boundary().unwrap().0.positions()
    );

    let split = dir.join("split.vtk");
    let args = [
        "hex-subdivide",
        "block:3x2x1",
        "--levels",
        "1",
        "--split-only",
        "-o",
        s(&split),
    ];
    let text = stdout(&tessera(&args));
    assert!(text.contains("levels of multi-linear split"), "{text}");
    let split = read_hex_vtk(&split).unwrap();
    assert_eq!(split.num_hexes(), 48);
    // Splitting a grid of unit cells gives the grid of half cells.
    let mut p = split.positions().to_vec();
    p.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let mut q = hex_block([6, 4, 2], [0.5; 3]).unwrap().positions().to_vec();
    q.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(p, q);
}

#[test]
fn vtk_input_with_tags_and_feature_angle() {
    let dir = scratch("tags");
    // The L block, gently warped so that smoothing moves every vertex that
    // is not a corner (a flat, regular block would stay a regular grid).
    let l = hex_l_block(3, 1, 1).unwrap();
    let warped = l
        .positions()
        .iter()
        .map(|&[x, y, z]| {
            [
                x + 0.1 * (y * z).sin(),
                y + 0.07 * (x * x).sin(),
                z + 0.05 * x * y,
            ]
        })
        .collect();
    let base = HexMesh::new(warped, l.hexes().to_vec()).unwrap();
    let input = dir.join("l.vtk");
    write_hex_vtk(&base, &input).unwrap();
    let tags_path = dir.join("tags.txt");
    // Vertex 1 is (1, 0, 0), 5 is (1, 1, 0) and 20 is (1, 1, 1) in the L's
    // grid numbering: a crease across the bottom face, which makes vertex
    // 1 (on the 60° crease y = z = 0) a junction of three creases, a corner.
    std::fs::write(&tags_path, "# a crease and a corner\nedge 1 5\ncorner 20\n").unwrap();
    let output = dir.join("out.vtk");
    let args = [
        "hex-subdivide",
        s(&input),
        "--levels",
        "2",
        "--creases",
        s(&tags_path),
        "--feature-angle",
        "60",
        "-o",
        s(&output),
    ];
    let text = stdout(&tessera(&args));
    assert!(
        text.contains("input: 8 hexes, 30 vertices (1 corner, 1 edge, 0 face tags)"),
        "{text}"
    );
    let got = read_hex_vtk(&output).unwrap();
    assert_eq!(got.num_hexes(), 8 * 64);
    let tags = HexTags {
        corners: vec![20],
        edges: vec![[1, 5]],
        faces: Vec::new(),
    };
    let options = MlcsOptions {
        feature_angle: Some(60.0),
        smooth: true,
    };
    assert_eq!(got, subdivide_hex(&base, 2, &tags, &options).unwrap());
    let untagged = subdivide_hex(&base, 2, &HexTags::default(), &options).unwrap();
    // The input's vertices come first in the output: the tagged corner 20
    // and corner 1 made by the tagged edge stay put; untagged, they move.
    for v in [1, 20] {
        assert_eq!(got.positions()[v], base.positions()[v]);
        assert!(untagged.positions()[v] != base.positions()[v], "vertex {v}");
    }
}

#[test]
fn bad_input_fails_with_the_message() {
    let dir = scratch("bad");
    let out = dir.join("out.vtk");
    let tags = dir.join("bad.txt");
    // Vertices 0 and 5 of a 1 × 1 × 1 block are the ends of a face diagonal.
    std::fs::write(&tags, "edge 0 5\n").unwrap();
    let args = [
        "hex-subdivide",
        "block:1x1x1",
        "--creases",
        s(&tags),
        "-o",
        s(&out),
    ];
    let e = failure(&tessera(&args));
    assert!(
        e.contains("tagged crease edge [0, 5] is not an edge of the mesh"),
        "{e}"
    );
    std::fs::write(&tags, "corner 0\nedge 0\n").unwrap();
    let e = failure(&tessera(&args));
    assert!(
        e.contains("bad.txt: line 2: edge takes 2 vertex indices, found 1"),
        "{e}"
    );
    std::fs::write(&tags, "corner 8\n").unwrap();
    let e = failure(&tessera(&args));
    assert!(e.contains("tagged corner 8 is not a vertex"), "{e}");
    let e = failure(&tessera(&["hex-subdivide", "block:2x0x2", "-o", s(&out)]));
    assert!(e.contains("expected block:NXxNYxNZ"), "{e}");
    let args = [
        "hex-subdivide",
        "block:2x2x2",
        "--feature-angle",
        "180",
        "-o",
        s(&out),
    ];
    let e = failure(&tessera(&args));
    assert!(e.contains("feature angle 180° is not in"), "{e}");
    let e = failure(&tessera(&[
        "hex-subdivide",
        s(&dir.join("absent.vtk")),
        "-o",
        s(&out),
    ]));
    assert!(e.contains("absent.vtk"), "{e}");
    assert!(!out.exists());
}
