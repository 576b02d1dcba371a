//! The issue-22 reproducers through the CLI: `tessera tet-info` reports
//! volumes in world units (a number where that is a normal double,
//! "overflow" / "underflow" where it is not, never 1/6 of a unit),
//! `tessera locate` finds the tets and interpolates finite values on meshes
//! scaled by 1e-110 (once a 4 GiB allocation and an abort), subnormal
//! coordinates and 1e110 (once NaN), and `tessera delaunay` triangulates
//! points scaled by 1e-300 (once "all points are coplanar").

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use tessera::attributes::NamedArray;

use tessera::io::write_tetmesh;
use tessera::tet::TetData;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("coordinate-range-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tessera(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tessera"))
        .args(args)
        .output()
        .expect("run tessera")
}

fn ok(run: &Output) -> String {
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    stdout
}

/// The two tets of the issue (volumes 1/6 and 1/3 at scale 1) scaled by s,
/// with f = x + 2y + 3z in scale-1 units, written as a VTK file.
fn two_tets(dir: &Path, s: f64) -> PathBuf {
    let unit = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 1.0, 1.0],
    ];
    let data = TetData {
        points: unit.iter().map(|p| p.map(|x| x * s)).collect(),
        tets: vec![[0, 1, 2, 3], [1, 2, 3, 4]],
        point_attributes: vec![NamedArray {
            name: "f".into(),
            values: unit
                .iter()
                .map(|p| p[0] + 2.0 * p[1] + 3.0 * p[2])
                .collect(),
        }],
        ..TetData::default()
    };
    let path = dir.join(format!("two-{s:e}.vtk"));
    write_tetmesh(&path, &data).unwrap();
    path
}

/// The value after `label` on the report's line starting with `line`.
fn field<'a>(report: &'a str, line: &str) -> Vec<&'a str> {
    report
        .lines()
        .find(|l| l.starts_with(line))
        .unwrap_or_else(|| panic!("no line `{line}` in\n{report}"))[line.len()..]
        .split_whitespace()
        .collect()
}

/// A volume cell of the report: "overflow", "underflow" or a number within
/// `rel` of `want` (printed with 10 or 7 significant digits).
fn volume_cell(text: &str, want: f64, rel: f64) -> bool {
    match text {
        "overflow" => want.is_infinite(),
        "underflow" => want == 0.0,
        number => number
            .parse::<f64>()
            .is_ok_and(|x| want.is_finite() && (x - want).abs() <= rel * want),
    }
}

#[test]
fn tetinfo_reports_world_volumes_or_overflow_and_underflow() {
    let dir = scratch("tet-info");
    let unit = ok(&tessera(&[
        "tet-info",
        two_tets(&dir, 1.0).to_str().unwrap(),
    ]));
    // (scale, s³ as the report must give it: ∞ for overflow, 0 for
    // underflow; relative tolerance: the printed digits, or the precision
    // of subnormals, 2⁻¹⁰⁷⁴ / 1.7e-316 ≈ 3e-8, at 1e-105).
    let cases = [
        (1.0, 1.0, 1e-9),
        (1e100, 1e300, 1e-9),
        (1e-102, 1e-306, 1e-9),
        (1e-105, 1e-315, 1e-7),
        (1e110, f64::INFINITY, 0.0),
        (1e-110, 0.0, 0.0),
        (1e-310, 0.0, 0.0),
        (1e300, f64::INFINITY, 0.0),
    ];
    for (s, cube, rel) in cases {
        let mesh = two_tets(&dir, s);
        let report = ok(&tessera(&["tet-info", mesh.to_str().unwrap()]));
        let total = field(&report, "total volume");
        assert!(
            total.len() == 1 && volume_cell(total[0], 0.5 * cube, rel),
            "scale {s:e}:\n{report}"
        );
        // min, mean, max: 1/6, 1/4, 1/3 of s³, printed with 7 digits.
        let columns = field(&report, "volume ");
        for (text, unit) in columns.iter().zip([1.0 / 6.0, 0.25, 1.0 / 3.0]) {
            assert!(
                volume_cell(text, unit * cube, rel.max(1e-6)),
                "scale {s:e}:\n{report}"
            );
        }
        // The shape measures are those of scale 1, to the printed digits.
        for line in [
            "radius ratio 3r/R",
            "min dihedral (deg)",
            "max dihedral (deg)",
        ] {
            assert_eq!(field(&report, line), field(&unit, line), "scale {s:e}");
        }
    }
}

#[test]
fn locate_finds_tets_and_finite_values_at_every_scale() {
    let dir = scratch("locate");
    // 2^-1070: coordinates of 4 significant bits, the smallest subnormals.
    let tiny = f64::from_bits(1) * 16.0;
    for s in [
        tiny, 1e-310, 1e-300, 1e-120, 1e-110, 1.0, 1e100, 1e110, 1e300,
    ] {
        let mesh = two_tets(&dir, s);
        let points = dir.join(format!("points-{s:e}.xyz"));
        let queries = [[0.25, 0.25, 0.25], [0.5, 0.5, 0.5], [2.0, 2.0, 2.0]];
        let text: String = queries
            .iter()
            .map(|q| format!("{:?} {:?} {:?}\n", q[0] * s, q[1] * s, q[2] * s))
            .collect();
        std::fs::write(&points, text).unwrap();
        let out = dir.join(format!("located-{s:e}.txt"));
        ok(&tessera(&[
            "locate",
            mesh.to_str().unwrap(),
            points.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]));
        let lines: Vec<String> = std::fs::read_to_string(&out)
            .unwrap()
            .lines()
            .skip(1)
            .map(str::to_owned)
            .collect();
        let parsed: Vec<(i64, f64)> = lines
            .iter()
            .map(|l| {
                let mut w = l.split_whitespace();
                (
                    w.next().unwrap().parse().unwrap(),
                    w.next().unwrap().parse().unwrap(),
                )
            })
            .collect();
        assert_eq!(parsed[0].0, 0, "scale {s:e}: {lines:?}");
        assert_eq!(parsed[1].0, 1, "scale {s:e}: {lines:?}");
        assert_eq!(parsed[2].0, -1, "scale {s:e}: {lines:?}");
        // f = 1.5 and 3 at the centroids; 1e-12 allows for the rounding of
        // 0.25·s where s is subnormal (4 bits at 2^-1070 are exact).
        assert!((parsed[0].1 - 1.5).abs() < 1e-12, "scale {s:e}: {lines:?}");
        assert!((parsed[1].1 - 3.0).abs() < 1e-12, "scale {s:e}: {lines:?}");
        assert!(parsed[2].1.is_nan());
    }
}

#[test]
fn delaunay_triangulates_points_at_every_scale() {
    let dir = scratch("delaunay");
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let cloud: Vec<[f64; 3]> = (0..100).map(|_| [next(), next(), next()]).collect();
    let mut reports = Vec::new();
    for s in [1.0, 1e-300, 1e-120, 1e300] {
        let input = dir.join(format!("cloud-{s:e}.xyz"));
        let text: String = cloud
            .iter()
            .map(|p| format!("{:?} {:?} {:?}\n", p[0] * s, p[1] * s, p[2] * s))
            .collect();
        std::fs::write(&input, text).unwrap();
        let out = dir.join(format!("mesh-{s:e}.ele"));
        let report = ok(&tessera(&[
            "delaunay",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]));
        reports.push(field(&report, "tets").join(" "));
    }
    // The same triangulation at every scale (the same tet count).
    assert!(reports.iter().all(|r| *r == reports[0]), "{reports:?}");
}

#[test]
fn coordinates_beyond_1e307_are_an_error() {
    let dir = scratch("limit");
    let mesh = two_tets(&dir, 1e300);
    let text = std::fs::read_to_string(&mesh)
        .unwrap()
        .replace("1e300 1e300 1e300", "1e300 1e300 2e307");
    assert!(
        text.contains("2e307"),
        "the VTK file spells coordinates as Rust does"
    );
    std::fs::write(&mesh, text).unwrap();
    let run = tessera(&["tet-info", mesh.to_str().unwrap()]);
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("1e307") && stderr.contains("vertex 4"),
        "{stderr}"
    );
}
