//! Marching squares on grid slices and polygon stacks: against analytic
//! circles and annuli (area and perimeter converge as O(h²)), open level
//! sets, the asymptotic decider on saddles, the axis frames, interpolation
//! to iso, and the text format.

mod common;
use common::slope;

use std::f64::consts::PI;
use std::path::PathBuf;

use tessera::contour::{contour_slice, slice_frame, PolygonStack, Polyline};
use tessera::grid::{Grid, MarschnerLobb};
use tessera::io::polygon_stack;
use tessera::ErrorKind;

/// An n×n×3 grid on [−1, 1]² × [−1, 1] of `f(x, y)` (the same on every z-slice).
fn planar(n: usize, f: impl Fn(f64, f64) -> f64) -> Grid {
    let h = 2.0 / (n - 1) as f64;
    let mut v = Vec::with_capacity(n * n * 3);
    for _k in 0..3 {
        for j in 0..n {
            for i in 0..n {
                v.push(f(-1.0 + i as f64 * h, -1.0 + j as f64 * h) as f32);
            }
        }
    }
    Grid::new([n, n, 3], [-1.0; 3], [h, h, 1.0], v).unwrap()
}

fn signed_area(p: &[[f64; 2]]) -> f64 {
    (0..p.len())
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            a[0] * b[1] - a[1] * b[0]
        })
        .sum::<f64>()
        / 2.0
}

fn perimeter(p: &[[f64; 2]]) -> f64 {
    (0..p.len())
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            (b[0] - a[0]).hypot(b[1] - a[1])
        })
        .sum()
}

/// Bilinear interpolation of slice `index` normal to `axis` at `(u, v)`.
fn slice_value(g: &Grid, axis: usize, index: usize, p: [f64; 2]) -> f64 {
    let (ua, va) = slice_frame(axis).unwrap();
    let (d, o, s) = (g.dims(), g.origin(), g.spacing());
    let cell = |a: usize, x: f64| {
        let f = (x - o[a]) / s[a];
        let i = (f.floor().max(0.0) as usize).min(d[a] - 2);
        (i, f - i as f64)
    };
    let (i, a) = cell(ua, p[0]);
    let (j, b) = cell(va, p[1]);
    let at = |di: usize, dj: usize| {
        let mut ijk = [0; 3];
        ijk[ua] = i + di;
        ijk[va] = j + dj;
        ijk[axis] = index;
        g.value(ijk[0], ijk[1], ijk[2]) as f64
    };
    (1.0 - b) * ((1.0 - a) * at(0, 0) + a * at(1, 0)) + b * ((1.0 - a) * at(0, 1) + a * at(1, 1))
}

/// Every vertex lies on a grid edge where the linear interpolant is iso.
fn check_on_iso(g: &Grid, axis: usize, index: usize, iso: f64, lines: &[Polyline]) {
    let [lo, hi] = g.range();
    let scale = (lo.abs().max(hi.abs()) as f64).max(iso.abs());
    for p in lines.iter().flat_map(|l| &l.points) {
        let v = slice_value(g, axis, index, *p);
        assert!(
            (v - iso).abs() <= 1e-12 * scale,
            "vertex {p:?}: value {v}, iso {iso}"
        );
    }
}

#[test]
fn circle_converges_quadratically() {
    let (c, r) = ([0.013, -0.021], 0.6);
    let mut hs = Vec::new();
    let (mut ea, mut ep) = (Vec::new(), Vec::new());
    for n in [21, 41, 81, 161] {
        let g = planar(n, |x, y| r - (x - c[0]).hypot(y - c[1]));
        let lines = contour_slice(&g, 2, 1, 0.0).unwrap();
        assert_eq!(lines.len(), 1, "n = {n}");
        assert!(lines[0].closed);
        check_on_iso(&g, 2, 1, 0.0, &lines);
        let a = signed_area(&lines[0].points);
        assert!(a > 0.0, "counter-clockwise around the inside");
        hs.push(g.spacing()[0]);
        ea.push((a - PI * r * r).abs());
        ep.push((perimeter(&lines[0].points) - 2.0 * PI * r).abs());
    }
    let (sa, sp) = (slope(&hs, &ea), slope(&hs, &ep));
    eprintln!("area errors {ea:?} slope {sa:.3}; perimeter errors {ep:?} slope {sp:.3}");
    assert!((sa - 2.0).abs() <= 0.3, "area slope {sa}");
    assert!((sp - 2.0).abs() <= 0.3, "perimeter slope {sp}");
}

#[test]
fn annulus_has_ccw_outer_and_cw_inner() {
    let (r1, r2) = (0.3, 0.7);
    let g = planar(81, |x, y| {
        let r = (x - 0.01).hypot(y + 0.02);
        (r - r1).min(r2 - r)
    });
    let lines = contour_slice(&g, 2, 0, 0.0).unwrap();
    assert_eq!(lines.len(), 2);
    assert!(lines.iter().all(|l| l.closed));
    check_on_iso(&g, 2, 0, 0.0, &lines);
    let mut areas: Vec<f64> = lines.iter().map(|l| signed_area(&l.points)).collect();
    areas.sort_by(f64::total_cmp);
    assert!((areas[0] + PI * r1 * r1).abs() < 2e-3, "inner {}", areas[0]);
    assert!((areas[1] - PI * r2 * r2).abs() < 2e-3, "outer {}", areas[1]);
    // The enclosed area is the annulus.
    let total: f64 = areas.iter().sum();
    assert!((total - PI * (r2 * r2 - r1 * r1)).abs() < 3e-3);
}

#[test]
fn level_sets_leaving_the_domain_are_open() {
    // A disc centred on the right edge: an arc from the boundary to the boundary.
    let g = planar(41, |x, y| 0.5 - (x - 1.0).hypot(y - 0.1));
    let lines = contour_slice(&g, 2, 2, 0.0).unwrap();
    assert_eq!(lines.len(), 1);
    let l = &lines[0];
    assert!(!l.closed);
    check_on_iso(&g, 2, 2, 0.0, &lines);
    // Boundary samples sit at exactly ±1 (−1 + 40·0.05 rounds to 1).
    let on_boundary = |p: [f64; 2]| p.iter().any(|&x| x.abs() == 1.0);
    let (first, last) = (l.points[0], *l.points.last().unwrap());
    assert!(
        on_boundary(first) && on_boundary(last),
        "{first:?} {last:?}"
    );
    assert!(
        l.points[1..l.points.len() - 1]
            .iter()
            .all(|&p| !on_boundary(p)),
        "{:?}",
        l.points
    );
    // Counter-clockwise around the disc's centre (1, 0.1): from the top
    // (y = 0.6) through the left to the bottom (y = −0.4).
    assert_eq!([first, last], [[1.0, 0.6], [1.0, -0.4]]);
    // A straight level set crosses the whole slice: one open line.
    let g = planar(11, |x, y| x + 0.3 * y + 0.05);
    let lines = contour_slice(&g, 2, 0, 0.0).unwrap();
    assert_eq!(lines.len(), 1);
    assert!(!lines[0].closed);
    check_on_iso(&g, 2, 0, 0.0, &lines);
    // Above is x + 0.3y > −0.05, to the right: the line runs down.
    let p = &lines[0].points;
    assert!(p[0][1] == 1.0 && p.last().unwrap()[1] == -1.0, "{p:?}");
}

/// One ambiguous square: corners (0,0), (1,0), (1,1), (0,1) get `c`.
fn saddle(c: [f32; 4]) -> Vec<Polyline> {
    // x-fastest storage: (0,0), (1,0), (0,1), (1,1).
    let g = Grid::new([2, 2, 1], [0.0; 3], [1.0; 3], vec![c[0], c[1], c[3], c[2]]).unwrap();
    contour_slice(&g, 2, 0, 0.0).unwrap()
}

/// Which sides of the unit square (0 bottom, 1 right, 2 top, 3 left) an open
/// segment runs from and to.
fn sides(l: &Polyline) -> (u8, u8) {
    let side = |p: [f64; 2]| {
        if p[1] == 0.0 {
            0
        } else if p[0] == 1.0 {
            1
        } else if p[1] == 1.0 {
            2
        } else {
            3
        }
    };
    assert_eq!(l.points.len(), 2);
    (side(l.points[0]), side(l.points[1]))
}

#[test]
fn saddles_follow_the_decider() {
    // The decider joins the above corners a, c when a·c > b·d.
    let joined = |c: [f32; 4], first: usize| {
        let r = |m: usize| c[(first + m) % 4] as f64;
        r(0) * r(2) > r(1) * r(3)
    };
    let cases: [([f32; 4], usize, bool); 6] = [
        ([2.0, -1.0, 2.0, -1.0], 0, true),
        ([1.0, -2.0, 1.0, -2.0], 0, false),
        ([1.0, -1.0, 1.0, -1.0], 0, false),
        ([-1.0, 2.0, -1.0, 2.0], 1, true),
        ([-2.0, 1.0, -2.0, 1.0], 1, false),
        ([-1.0, 3.0, -4.0, 1.0], 1, false),
    ];
    for (c, first, expect) in cases {
        assert_eq!(joined(c, first), expect, "{c:?}");
        let mut got: Vec<(u8, u8)> = saddle(c).iter().map(sides).collect();
        got.sort();
        // Each segment runs with the above corners on its left.
        let want = match (first, expect) {
            (0, true) => vec![(0, 1), (2, 3)], // below corners (1,0), (0,1) cut off
            (0, false) => vec![(0, 3), (2, 1)], // above corners (0,0), (1,1) cut off
            (1, true) => vec![(1, 2), (3, 0)],
            (_, _) => vec![(1, 0), (3, 2)],
        };
        let mut want = want;
        want.sort();
        assert_eq!(got, want, "{c:?}");
    }
}

/// h(a, b) summed cyclically, the three terms added in sorted order, so
/// f(x, y, z) = f(y, z, x) bit for bit.
fn cyclic(x: f64, y: f64, z: f64) -> f64 {
    let h = |a: f64, b: f64| (3.0 * a + 1.0).sin() * (2.0 * b - 0.5).cos() + 0.3 * a * b * b;
    let mut t = [h(x, y), h(y, z), h(z, x)];
    t.sort_by(f64::total_cmp);
    t[0] + t[1] + t[2]
}

#[test]
fn every_axis_gives_the_same_contours_for_a_cyclic_field() {
    let n = 24;
    let h = 2.0 / (n - 1) as f64;
    let c = |i: usize| -1.0 + i as f64 * h;
    let mut v = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                v.push(cyclic(c(i), c(j), c(k)) as f32);
            }
        }
    }
    let g = Grid::new([n; 3], [-1.0; 3], [h; 3], v).unwrap();
    let iso = 0.2;
    let stacks: Vec<PolygonStack> = (0..3)
        .map(|a| PolygonStack::from_grid(&g, a, iso).unwrap())
        .collect();
    let counts = stacks[0].counts();
    assert!(counts.closed > 0 && counts.open > 0, "{counts:?}");
    for s in &stacks[1..] {
        assert_eq!(s.slices(), stacks[0].slices());
    }
    for (a, stack) in stacks.iter().enumerate() {
        for (i, s) in stack.slices().iter().enumerate() {
            assert_eq!(s.position, c(i));
            check_on_iso(&g, a, i, iso, &s.contours);
        }
    }
}

#[test]
fn stacks_match_single_slices_and_marschner_lobb_is_on_iso() {
    let g = MarschnerLobb::default().grid(41).unwrap();
    for axis in 0..3 {
        let stack = PolygonStack::from_grid(&g, axis, 0.5).unwrap();
        assert_eq!(stack.axis(), axis);
        assert_eq!(stack.slices().len(), 41);
        for (i, s) in stack.slices().iter().enumerate() {
            let one = PolygonStack::from_slice(&g, axis, i, 0.5).unwrap();
            assert_eq!(one.slices(), std::slice::from_ref(s));
            check_on_iso(&g, axis, i, 0.5, &s.contours);
            // Closed contours do not touch the boundary; open ones end on it.
            for l in &s.contours {
                let on = |p: [f64; 2]| p.iter().any(|&x| x.abs() == 1.0);
                if !l.closed {
                    assert!(on(l.points[0]) && on(*l.points.last().unwrap()));
                } else {
                    assert!(l.points.len() >= 4);
                }
            }
        }
    }
}

#[test]
fn bad_input() {
    let g = planar(5, |x, y| x + y);
    let e = contour_slice(&g, 3, 0, 0.0).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    assert!(e.message.contains("slice axis 3"), "{}", e.message);
    let e = contour_slice(&g, 2, 3, 0.0).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    assert!(e.message.contains("slice index 3"), "{}", e.message);
    for iso in [f64::NAN, f64::INFINITY] {
        let e = contour_slice(&g, 2, 0, iso).unwrap_err();
        assert_eq!(e.kind, ErrorKind::InvalidArgument);
        assert!(e.message.contains("not finite"), "{}", e.message);
        assert!(PolygonStack::from_grid(&g, 0, iso).is_err());
    }
    assert!(PolygonStack::from_grid(&g, 5, 0.0).is_err());
    // Outside the range: no contours, every slice still listed.
    assert!(contour_slice(&g, 2, 0, 10.0).unwrap().is_empty());
    assert!(contour_slice(&g, 0, 0, -10.0).unwrap().is_empty());
    let s = PolygonStack::from_grid(&g, 2, 2.0).unwrap();
    assert_eq!(s.counts().slices, 3);
    assert_eq!(s.counts().points, 0);
    // 1×1 and 1×n slices have no squares.
    let line = Grid::new([1, 1, 4], [0.0; 3], [1.0; 3], vec![0.0, 1.0, 0.0, 1.0]).unwrap();
    assert!(contour_slice(&line, 2, 1, 0.5).unwrap().is_empty());
    assert!(contour_slice(&line, 0, 0, 0.5).unwrap().is_empty());
    // A value equal to iso counts as below.
    let g = Grid::new([2, 2, 1], [0.0; 3], [1.0; 3], vec![0.5, 0.5, 0.5, 0.5]).unwrap();
    assert!(contour_slice(&g, 2, 0, 0.5).unwrap().is_empty());
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tessera-msq-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn text_round_trip_is_exact() {
    let dir = scratch("round-trip");
    let g = MarschnerLobb::default().grid(33).unwrap();
    for axis in 0..3 {
        let stack = PolygonStack::from_grid(&g, axis, 0.5).unwrap();
        let path = dir.join(format!("s{axis}.txt"));
        polygon_stack::write(&path, &stack).unwrap();
        let back = polygon_stack::read(&path).unwrap();
        assert_eq!(back, stack);
        // Bitwise, not just ==.
        for (a, b) in back.slices().iter().zip(stack.slices()) {
            assert_eq!(a.position.to_bits(), b.position.to_bits());
            for (p, q) in a
                .contours
                .iter()
                .flat_map(|c| &c.points)
                .zip(b.contours.iter().flat_map(|c| &c.points))
            {
                assert_eq!(p.map(f64::to_bits), q.map(f64::to_bits));
            }
        }
    }
}

#[test]
fn malformed_files_name_the_line() {
    let dir = scratch("malformed");
    let head = "tessera-polygon-stack 1\naxis z\nslices 1\n";
    let cases = [
        (
            "magic.txt",
            "polygons 1\n".to_string(),
            1,
            "not a polygon stack",
        ),
        (
            "axis.txt",
            "tessera-polygon-stack 1\naxis 3\n".into(),
            2,
            "axis is '3'",
        ),
        (
            "slices.txt",
            "tessera-polygon-stack 1\naxis z\nslices -1\n".into(),
            3,
            "count is '-1'",
        ),
        (
            "slice.txt",
            format!("{head}slice 0.5\n"),
            4,
            "expected `slice <position> <contours>`",
        ),
        (
            "pos.txt",
            format!("{head}slice inf 0\n"),
            4,
            "slice position is 'inf'",
        ),
        (
            "kind.txt",
            format!("{head}slice 0 1\ncontour shut 3\n"),
            5,
            "expected `contour closed|open",
        ),
        (
            "point.txt",
            format!("{head}slice 0 1\ncontour open 2\n1 2\n3\n"),
            7,
            "two numbers",
        ),
        (
            "num.txt",
            format!("{head}slice 0 1\ncontour open 2\n1 2\n3 4x\n"),
            7,
            "v coordinate is '4x'",
        ),
        (
            "short.txt",
            format!("{head}slice 0 2\ncontour open 2\n1 2\n3 4\n"),
            8,
            "the file ends",
        ),
        (
            "extra.txt",
            format!("{head}slice 0 0\n\nslice 1 0\n"),
            6,
            "unexpected content",
        ),
    ];
    for (name, text, line, what) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let e = polygon_stack::read(&path).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Parse, "{name}");
        let prefix = format!("{}: line {line}: ", path.display());
        assert!(
            e.message.starts_with(&prefix) && e.message.contains(what),
            "{name}: {}",
            e.message
        );
    }
    let e = polygon_stack::read(&dir.join("missing.txt")).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io);
}

#[test]
fn stacks_do_not_depend_on_the_thread_count() {
    let g = MarschnerLobb::default().grid(48).unwrap();
    let run = |threads: usize| {
        tessera::parallel::set_num_threads(threads).unwrap();
        // The text form: the shortest round-trip digits, so equal text is
        // equal bits (−0 included).
        let mut text = Vec::new();
        for a in 0..3 {
            let s = PolygonStack::from_grid(&g, a, 0.5).unwrap();
            polygon_stack::write_to(&mut text, &s).unwrap();
        }
        text
    };
    let one = run(1);
    let four = run(4);
    tessera::parallel::set_num_threads(0).unwrap();
    assert!(one == four, "1 and 4 threads give different stacks");
}

/// A stack of slices reports one unit per slice (increasing fractions
/// ending at 1), gives the same stack with a callback as without, and stops
/// with `Cancelled` when asked.
#[test]
fn slices_report_progress_and_can_be_cancelled() {
    let g = tessera::grid::marschner_lobb(24).unwrap();
    for axis in 0..3 {
        let with =
            common::check_progress(|p| PolygonStack::from_grid_with_progress(&g, axis, 0.5, p));
        assert_eq!(with, PolygonStack::from_grid(&g, axis, 0.5).unwrap());
    }
}
