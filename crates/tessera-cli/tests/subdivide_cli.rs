//! The `tessera subdivide` command: a creased cube from OBJ `t` tags and
//! from a crease file (counts, exact vertices, the library's result bit for
//! bit through OBJ), feature tagging, the centroid scheme, and errors (the
//! library's message, exit status 1).

use std::path::{Path, PathBuf};

use tessera::io::read_shape;
use tessera::io::read_surface;
use tessera::subdiv::{
    subdivide_centroid, CatmarkOptions, Creasing, Refiner, Tags, INFINITELY_SHARP,
};
use tessera::surface::shapes::{cube, torus};
use tessera::surface::SurfaceMesh;

mod cli;
#[path = "../../../tests/common/mod.rs"]
mod common;

use cli::{failure, stdout, tessera};

fn scratch(name: &str) -> PathBuf {
    common::scratch("subdivide-cli", name)
}

/// The unit cube (vertex x + 2y + 4z at (x, y, z)) as OBJ, corners with
/// texture coordinates and normals, then `tags`.
fn cube_obj(dir: &Path, name: &str, tags: &str) -> String {
    let mut s = String::new();
    for p in cube().positions() {
        s += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    s += "vt 0 0\nvn 0 0 1\n";
    for f in cube().faces() {
        s += "f";
        for &v in f {
            s += &format!(" {}/1/1", v + 1);
        }
        s += "\n";
    }
    let path = dir.join(name);
    std::fs::write(&path, s + tags).unwrap();
    path.to_str().unwrap().to_owned()
}

const TAGS: &str = "t crease 2/1/0 0 1 1\nt crease 2/1/0 2 3 2.5\nt crease 2/1/0 4 5 10\n\
                    t corner 1/1/0 7 10\n";

fn reference(tags: &Tags, levels: usize) -> SurfaceMesh {
    reference_with(tags, &CatmarkOptions::default(), levels)
}

fn reference_with(tags: &Tags, options: &CatmarkOptions, levels: usize) -> SurfaceMesh {
    let c = cube();
    Refiner::catmark(8, c.offsets(), c.indices(), tags, options, levels)
        .unwrap()
        .surface(levels, c.positions())
        .unwrap()
}

fn creased() -> Tags {
    Tags {
        creases: vec![([0, 1], 1.0), ([2, 3], 2.5), ([4, 5], INFINITELY_SHARP)],
        corners: vec![(7, INFINITELY_SHARP)],
        holes: vec![],
    }
}

#[test]
fn subdivides_a_creased_cube_from_obj_tags_and_from_a_crease_file() {
    let dir = scratch("cube");
    let input = cube_obj(&dir, "cube.obj", TAGS);
    assert_eq!(read_shape(Path::new(&input)).unwrap().tags, creased());
    let out = dir.join("l1.obj");
    let text = stdout(&tessera(&[
        "subdivide",
        &input,
        "--levels",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]));
    assert!(
        text.contains("1 levels from 8 vertices, 6 faces (3 creases, 1 corners, 0 holes): 26 vertices, 24 faces, closed true"),
        "{text}"
    );
    let l1 = read_surface(&out).unwrap();
    // The corner stays; the first face point is the face's centroid; the
    // infinitely sharp edge (4, 5), base edge 4, gives its midpoint.
    assert_eq!(l1.positions()[7], [1.0, 1.0, 1.0]);
    assert_eq!(l1.positions()[8], [0.5, 0.5, 0.0]);
    assert_eq!(l1.positions()[8 + 6 + 4], [0.5, 0.0, 1.0]);
    assert_eq!(
        l1,
        reference(&creased(), 1),
        "the library's surface, bit for bit"
    );
    // The same tags from a crease file on an untagged PLY, to PLY.
    let ply = dir.join("cube.ply");
    tessera::io::write_surface(&cube(), &ply).unwrap();
    let creases = dir.join("creases.txt");
    std::fs::write(
        &creases,
        "# the demo's creases\ncrease 0 1 1\ncrease 2 3 2.5\ncrease 4 5 inf\ncorner 7 10\n",
    )
    .unwrap();
    let out = dir.join("l3.ply");
    stdout(&tessera(&[
        "subdivide",
        ply.to_str().unwrap(),
        "--scheme",
        "catmark",
        "--levels",
        "3",
        "--creases",
        creases.to_str().unwrap(),
        "--boundary",
        "edge-and-corner",
        "-o",
        out.to_str().unwrap(),
    ]));
    let l3 = read_surface(&out).unwrap();
    assert_eq!((l3.num_vertices(), l3.num_faces()), (386, 384));
    assert_eq!(l3.positions(), reference(&creased(), 3).positions());
    assert_eq!(l3.positions()[7], [1.0, 1.0, 1.0]);
}

#[test]
fn a_feature_angle_keeps_the_cube_a_cube() {
    let dir = scratch("features");
    let input = cube_obj(&dir, "cube.obj", "");
    let out = dir.join("l2.obj");
    let o = out.to_str().unwrap();
    let text = stdout(&tessera(&[
        "subdivide",
        &input,
        "--levels",
        "2",
        "--feature-angle",
        "30",
        "-o",
        o,
    ]));
    assert!(text.contains("(12 creases, 8 corners, 0 holes)"), "{text}");
    let m = read_surface(&out).unwrap();
    assert_eq!(m.num_vertices(), 98);
    for p in m.positions() {
        assert!(
            p.iter().all(|x| (4.0 * x).fract() == 0.0),
            "{p:?} is off the quarter grid"
        );
        assert!(
            p.iter().any(|&x| x == 0.0 || x == 1.0),
            "{p:?} is inside the cube"
        );
    }
}

#[test]
fn the_centroid_scheme_matches_catmark_on_a_torus() {
    let dir = scratch("centroid");
    let t = torus(2.0, 0.5, 8, 6).unwrap();
    let input = dir.join("torus.obj");
    tessera::io::write_surface(&t, &input).unwrap();
    let i = input.to_str().unwrap();
    let (a, b) = (dir.join("a.obj"), dir.join("b.obj"));
    for (scheme, out) in [("centroid", &a), ("catmark", &b)] {
        stdout(&tessera(&[
            "subdivide",
            i,
            "--scheme",
            scheme,
            "--levels",
            "2",
            "-o",
            out.to_str().unwrap(),
        ]));
    }
    let (a, b) = (read_surface(&a).unwrap(), read_surface(&b).unwrap());
    assert_eq!(a, subdivide_centroid(&t, 2).unwrap());
    assert_eq!(a.indices(), b.indices());
    let d = a
        .positions()
        .iter()
        .zip(b.positions())
        .flat_map(|(p, q)| (0..3).map(move |k| (p[k] - q[k]).abs()))
        .fold(0.0, f64::max);
    assert!(d <= 1e-14, "{d:e}");
}

#[test]
fn bad_input_names_the_file_and_line() {
    let dir = scratch("errors");
    let o = dir.join("out.obj");
    let o = o.to_str().unwrap();
    let bad_tag = cube_obj(&dir, "badtag.obj", "t crease 2/1/0 0 6 1\n");
    let message = failure(&tessera(&["subdivide", &bad_tag, "-o", o]));
    assert!(
        message.contains("badtag.obj: line 17: t: crease (0, 6) is not an edge of the mesh"),
        "{message}"
    );
    let bad_face = dir.join("badface.obj");
    std::fs::write(&bad_face, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 5\n").unwrap();
    let message = failure(&tessera(&[
        "subdivide",
        bad_face.to_str().unwrap(),
        "-o",
        o,
    ]));
    assert!(
        message.contains(
            "badface.obj: line 4: vertex index 5 is out of range (there are 3 vertices, numbered 1 to 3)"
        ),
        "{message}"
    );
    let good = cube_obj(&dir, "cube.obj", "");
    let creases = dir.join("creases.txt");
    std::fs::write(&creases, "crease 0 1 1\ncrest 0 1 1\n").unwrap();
    let message = failure(&tessera(&[
        "subdivide",
        &good,
        "--creases",
        creases.to_str().unwrap(),
        "-o",
        o,
    ]));
    assert!(
        message.contains("creases.txt: line 2: unknown keyword \"crest\""),
        "{message}"
    );
    let message = failure(&tessera(&[
        "subdivide",
        &good,
        "--feature-angle",
        "200",
        "-o",
        o,
    ]));
    assert!(
        message.contains("feature angle 200 degrees: expected a number in [0, 180]"),
        "{message}"
    );
    let tagged = cube_obj(&dir, "tagged.obj", TAGS);
    let message = failure(&tessera(&[
        "subdivide",
        &tagged,
        "--scheme",
        "centroid",
        "-o",
        o,
    ]));
    assert!(
        message.contains("the centroid scheme takes no creases"),
        "{message}"
    );
    let missing = dir.join("missing.obj");
    let message = failure(&tessera(&["subdivide", missing.to_str().unwrap(), "-o", o]));
    assert!(message.contains("missing.obj"), "{message}");
    let message = failure(&tessera(&["subdivide", &good, "--levels", "20", "-o", o]));
    assert!(message.contains("more than 2^32 - 1"), "{message}");
    let message = failure(&tessera(&[
        "subdivide",
        &good,
        "-o",
        dir.join("out.xyz").to_str().unwrap(),
    ]));
    assert!(message.contains("unknown surface mesh format"), "{message}");
}

/// `t creasemethod 0/0/1 chaikin` selects Chaikin creasing, which differs
/// from uniform creasing where semi-sharp creases of different sharpness
/// meet (vertex 1 here).
#[test]
fn chaikin_creasing_from_obj_tags() {
    let dir = scratch("chaikin");
    let tags = "t crease 2/1/0 0 1 2.0\nt crease 2/1/0 1 3 0.5\nt creasemethod 0/0/1 chaikin\n";
    let input = cube_obj(&dir, "chaikin.obj", tags);
    let out = dir.join("l3.obj");
    stdout(&tessera(&[
        "subdivide",
        &input,
        "--levels",
        "2",
        "-o",
        out.to_str().unwrap(),
    ]));
    let got = read_surface(&out).unwrap();
    let creases = Tags {
        creases: vec![([0, 1], 2.0), ([1, 3], 0.5)],
        ..Tags::default()
    };
    let chaikin = CatmarkOptions {
        creasing: Creasing::Chaikin,
        ..CatmarkOptions::default()
    };
    assert_eq!(got, reference_with(&creases, &chaikin, 2));
    assert_ne!(got, reference(&creases, 2));
}

/// `--scheme butterfly` on a tetrahedron (OFF) equals the library's
/// butterfly, and refuses tags.
#[test]
fn butterfly_scheme_from_the_cli() {
    let dir = scratch("butterfly");
    let input = dir.join("tet.off");
    std::fs::write(
        &input,
        "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
    )
    .unwrap();
    let out = dir.join("tet2.ply");
    stdout(&tessera(&[
        "subdivide",
        input.to_str().unwrap(),
        "--scheme",
        "butterfly",
        "--levels",
        "2",
        "-o",
        out.to_str().unwrap(),
    ]));
    let got = read_surface(&out).unwrap();
    let base = read_surface(&input).unwrap();
    let want = tessera::subdiv::butterfly(&base, 2).unwrap();
    assert_eq!(got.num_vertices(), 34);
    assert_eq!(got.positions(), want.positions());
    let message = failure(&tessera(&[
        "subdivide",
        input.to_str().unwrap(),
        "--scheme",
        "butterfly",
        "--creasing",
        "chaikin",
        "-o",
        out.to_str().unwrap(),
    ]));
    assert!(
        message.contains("the butterfly scheme takes no creases"),
        "{message}"
    );
}

/// `tessera subdivide-curve`: a closed square by the B-spline (with its
/// limit positions) and an open polyline by the 4-point scheme equal the
/// library's results to the last bit; ragged input is refused.
#[test]
fn subdivide_curve_from_the_cli() {
    use tessera::subdiv::{bspline_limit, subdivide_curve, CurveScheme};
    let dir = scratch("curve");
    let read = |p: &Path| -> Vec<f64> {
        std::fs::read_to_string(p)
            .unwrap()
            .split_whitespace()
            .map(|t| t.parse().unwrap())
            .collect()
    };
    let square = dir.join("square.txt");
    std::fs::write(&square, "# a square\n0 0\n1 0\n1 1\n0 1\n").unwrap();
    let out = dir.join("square3.txt");
    let o = out.to_str().unwrap();
    let args = [
        "subdivide-curve",
        square.to_str().unwrap(),
        "--closed",
        "--levels",
        "3",
    ];
    stdout(&tessera(&[&args[..], &["--limit", "-o", o]].concat()));
    let pts = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
    let refined = subdivide_curve(&pts, 2, true, CurveScheme::BSpline, 3).unwrap();
    assert_eq!(read(&out), bspline_limit(&refined, 2, true).unwrap());
    assert_eq!(read(&out).len(), 2 * 32);
    let line = dir.join("line.txt");
    std::fs::write(&line, "0 0 0\n1 2 0\n2 1 1\n3 3 0\n4 0 2\n").unwrap();
    let args = [
        "subdivide-curve",
        line.to_str().unwrap(),
        "--scheme",
        "four-point",
    ];
    stdout(&tessera(&[&args[..], &["--levels", "2", "-o", o]].concat()));
    let pts = [0., 0., 0., 1., 2., 0., 2., 1., 1., 3., 3., 0., 4., 0., 2.];
    let want = subdivide_curve(&pts, 3, false, CurveScheme::four_point(), 2).unwrap();
    assert_eq!(read(&out), want);
    let ragged = dir.join("ragged.txt");
    std::fs::write(&ragged, "0 0\n1 0 3\n").unwrap();
    let message = failure(&tessera(&[
        "subdivide-curve",
        ragged.to_str().unwrap(),
        "-o",
        o,
    ]));
    assert!(message.contains("line 2: 3 values"), "{message}");
}

#[test]
fn the_loop_scheme_matches_the_library_and_refuses_quads() {
    use tessera::subdiv::{LoopOptions, LoopWeights};
    let dir = scratch("loop");
    // The octahedron, with a crease from an OBJ tag.
    let mut obj = String::new();
    for p in [
        [1, 0, 0],
        [-1, 0, 0],
        [0, 1, 0],
        [0, -1, 0],
        [0, 0, 1],
        [0, 0, -1],
    ] {
        obj += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    let faces = [
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    for f in faces {
        obj += &format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    obj += "t crease 2/1/0 0 2 1.5\n";
    let input = dir.join("octahedron.obj");
    std::fs::write(&input, obj).unwrap();
    let base = read_shape(&input).unwrap();
    for (name, weights) in [("loop", LoopWeights::Loop), ("warren", LoopWeights::Warren)] {
        let out = dir.join(format!("{name}.obj"));
        let text = stdout(&tessera(&[
            "subdivide",
            input.to_str().unwrap(),
            "--scheme",
            "loop",
            "--loop-weights",
            name,
            "--levels",
            "2",
            "-o",
            out.to_str().unwrap(),
        ]));
        assert!(text.contains("1 creases"), "{text}");
        let options = LoopOptions {
            weights,
            ..LoopOptions::default()
        };
        let m = &base.mesh;
        let want = Refiner::loop_(
            m.num_vertices(),
            m.offsets(),
            m.indices(),
            &base.tags,
            &options,
            2,
        )
        .unwrap()
        .surface(2, m.positions())
        .unwrap();
        assert_eq!(read_surface(&out).unwrap(), want, "{name}");
    }
    let cube = cube_obj(&dir, "cube.obj", "");
    let message = failure(&tessera(&[
        "subdivide",
        &cube,
        "--scheme",
        "loop",
        "-o",
        dir.join("x.obj").to_str().unwrap(),
    ]));
    assert!(message.contains("needs triangles"), "{message}");
}

/// Faces that list a vertex twice (a pyramid whose sides are quads
/// collapsed at the apex, `f 1 2 5 5`, as OpenSubdiv's quad-pole shapes
/// have them) subdivide from OBJ and OFF as the library refines them (bit
/// for bit), with the apex a fixed corner; Loop reads a triangle
/// `3 0 3 3` from OFF; the schemes and options that cannot read such faces
/// say which face; the plain surface reader still rejects them.
#[test]
fn faces_listing_a_vertex_twice_subdivide_as_the_library_does() {
    let dir = scratch("repeated");
    let o = dir.join("out.obj");
    let positions = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.5, 0.5, 1.0],
    ];
    let faces: [&[u32]; 5] = [
        &[0, 1, 4, 4],
        &[1, 2, 4, 4],
        &[2, 3, 4, 4],
        &[3, 0, 4, 4],
        &[3, 2, 1, 0],
    ];
    let mut obj = String::new();
    let mut off = String::from("OFF\n5 5 0\n");
    for p in positions {
        obj += &format!("v {} {} {}\n", p[0], p[1], p[2]);
        off += &format!("{} {} {}\n", p[0], p[1], p[2]);
    }
    for f in faces {
        obj += "f";
        off += &format!("{}", f.len());
        for &v in f {
            obj += &format!(" {}", v + 1);
            off += &format!(" {v}");
        }
        obj += "\n";
        off += "\n";
    }
    let pole_obj = dir.join("pole.obj");
    let pole_off = dir.join("pole.off");
    std::fs::write(&pole_obj, obj).unwrap();
    std::fs::write(&pole_off, off).unwrap();
    let flat: Vec<u32> = faces.iter().flat_map(|f| f.iter().copied()).collect();
    let offsets = [0, 4, 8, 12, 16, 20];
    let want = Refiner::catmark(
        5,
        &offsets,
        &flat,
        &Tags::default(),
        &CatmarkOptions::default(),
        2,
    )
    .unwrap()
    .surface(2, &positions)
    .unwrap();
    for input in [&pole_obj, &pole_off] {
        let text = stdout(&tessera(&[
            "subdivide",
            input.to_str().unwrap(),
            "--levels",
            "2",
            "-o",
            o.to_str().unwrap(),
        ]));
        let got = read_surface(&o).unwrap();
        assert_eq!((got.num_vertices(), got.num_faces()), (86, 80), "{text}");
        assert_eq!(got.positions(), want.positions(), "{}", input.display());
        assert_eq!(got.indices(), want.indices());
        assert_eq!(got.positions()[4], [0.5, 0.5, 1.0]);
    }
    // Loop on a tetrahedron with the triangle 0 3 3 on its edge 3–0.
    let tet = dir.join("tet.off");
    std::fs::write(
        &tet,
        "OFF\n4 5 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n3 0 3 3\n",
    )
    .unwrap();
    let args = ["subdivide", tet.to_str().unwrap(), "--scheme", "loop", "-o"];
    stdout(&tessera(&[&args[..], &[o.to_str().unwrap()]].concat()));
    let got = read_surface(&o).unwrap();
    assert_eq!((got.num_vertices(), got.num_faces()), (12, 20));
    assert_eq!(got.positions()[1], [0.4375, 0.1875, 0.1875]);
    // What cannot read such faces names the face.
    for (extra, what) in [
        (&["--scheme", "centroid"][..], "centroid subdivision"),
        (&["--feature-angle", "30"][..], "feature tagging"),
    ] {
        let args = [
            &["subdivide", pole_obj.to_str().unwrap()][..],
            extra,
            &["-o", o.to_str().unwrap()],
        ];
        let message = failure(&tessera(&args.concat()));
        assert!(
            message.contains(&format!("face 0 [0, 1, 4, 4] repeats vertex 4: {what}")),
            "{message}"
        );
    }
    let e = read_surface(&pole_obj).unwrap_err();
    assert!(
        e.message.contains("line 6: the face repeats vertex"),
        "{}",
        e.message
    );
}
