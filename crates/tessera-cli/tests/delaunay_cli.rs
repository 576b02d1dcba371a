//! The `tessera delaunay` command: TetGen output (every input point in
//! .node, the tets in .ele, the convex hull outward in .face), VTK output,
//! the report, and errors (the library's message, exit status 1).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use tessera::io::read_tetmesh;
use tessera::tet::{delaunay, TetMesh};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("delaunay-cli-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tessera(args: &[&Path]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_tessera"));
    c.arg("delaunay").arg(args[0]).arg("-o").arg(args[1]);
    c.output().expect("run tessera")
}

fn det(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> f64 {
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let w = [d[0] - a[0], d[1] - a[1], d[2] - a[2]];
    u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
        + u[2] * (v[0] * w[1] - v[1] * w[0])
}

/// 200 pseudo-random points in the unit cube, then copies of points 7, 3, 7.
fn points() -> Vec<[f64; 3]> {
    let mut s = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut p: Vec<[f64; 3]> = (0..200).map(|_| [next(), next(), next()]).collect();
    p.extend([p[7], p[3], p[7]]);
    p
}

#[test]
fn writes_tetgen_files_with_the_hull_and_reports() {
    let dir = scratch("tetgen");
    let pts = points();
    let text: String = pts
        .iter()
        .map(|p| format!("{:?} {:?} {:?} 0 0 1\n", p[0], p[1], p[2]))
        .collect();
    let input = dir.join("cloud.xyz");
    std::fs::write(&input, text).unwrap();
    let out = tessera(&[&input, &dir.join("mesh.ele")]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let expected = delaunay(pts.clone()).unwrap();
    let data = read_tetmesh(&dir.join("mesh.ele")).unwrap();
    assert_eq!(
        data.points, pts,
        "every input point, in input order, bit for bit"
    );
    assert_eq!(data.tets, expected.mesh.tets());
    let hull = expected.mesh.boundary_faces();
    assert_eq!(data.faces.len(), hull.len());
    assert_eq!(data.face_markers, None);
    // Outward: the interior point (the centroid) is behind every hull face.
    let n = pts.len() as f64;
    let c = [0, 1, 2].map(|a| pts.iter().map(|p| p[a]).sum::<f64>() / n);
    for f in &data.faces {
        let [a, b, d] = f.map(|v| pts[v as usize]);
        assert!(det(a, b, d, c) < 0.0, "face {f:?} faces inward");
    }
    for line in [
        "points 203 (read from",
        &format!("tets {}", expected.mesh.num_tets()),
        &format!("hull triangles {}", hull.len()),
        "duplicates merged 3: 200 = 7, 201 = 3, 202 = 7",
        "delaunay time ",
        "mesh.node, ",
    ] {
        assert!(stdout.contains(line), "missing {line:?} in\n{stdout}");
    }
    // The files form a valid mesh.
    assert!(TetMesh::from_data(data, Default::default()).is_ok());
}

#[test]
fn writes_vtk_from_binary_ply_and_lists_the_first_duplicates() {
    let dir = scratch("vtk");
    let mut pts = points();
    pts.extend([pts[0]; 4]);
    let mut ply = format!(
        "ply\nformat binary_big_endian 1.0\nelement vertex {}\nproperty double x\n\
         property double y\nproperty double z\nelement face 0\n\
         property list uchar int vertex_indices\nend_header\n",
        pts.len()
    )
    .into_bytes();
    for p in &pts {
        for c in p {
            ply.extend(c.to_be_bytes());
        }
    }
    let input = dir.join("cloud.ply");
    std::fs::write(&input, ply).unwrap();
    let output = dir.join("mesh.VTK");
    let out = tessera(&[&input, &output]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = "duplicates merged 7: 200 = 7, 201 = 3, 202 = 7, 203 = 0, 204 = 0, … (2 more)";
    assert!(stdout.contains(line), "{stdout}");
    let data = read_tetmesh(&output).unwrap();
    assert_eq!(data.points, pts);
    assert_eq!(data.tets, delaunay(pts).unwrap().mesh.tets());
}

#[test]
fn errors_print_the_library_message_and_exit_1() {
    let dir = scratch("errors");
    let flat = dir.join("flat.obj");
    std::fs::write(&flat, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 3 0\n").unwrap();
    let bad = dir.join("bad.xyz");
    std::fs::write(&bad, "0 0 0\n1 1\n").unwrap();
    let far = dir.join("far.txt");
    std::fs::write(&far, "0 0 0\n1 0 0\n0 1 0\n0 0 2e307\n").unwrap();
    let mesh = dir.join("m.ele");
    for (input, output, message) in [
        (
            &flat,
            &mesh,
            "no tetrahedralization exists: all points are coplanar",
        ),
        (&bad, &mesh, "bad.xyz: line 2: expected x y z"),
        (&far, &mesh, "point 3 [0.0, 0.0, 2e307]"),
        (&dir.join("none.ply"), &mesh, "none.ply"),
        (&flat, &dir.join("m.stl"), "m.stl: unknown output format"),
    ] {
        let out = tessera(&[input, output]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains(message), "{stderr}\nexpected {message}");
    }
    assert!(!mesh.with_extension("node").exists());
}
