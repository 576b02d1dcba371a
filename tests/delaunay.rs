//! Delaunay tetrahedralization: validity (orientation, links, the empty
//! sphere property with exact predicates, the convex hull) on random and on
//! degenerate input, duplicates and errors.

mod common;

use tessera::tet::delaunay::in_sphere;
use tessera::tet::predicates::orient;
use tessera::tet::{delaunay, link_half_faces, TetMesh, BOUNDARY};
use tessera::ErrorKind;

fn rng(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Checks everything a Delaunay tetrahedralization of `points` must satisfy
/// and returns (tets, hull faces).
fn check_valid(points: &[[f64; 3]], mesh: &TetMesh, unused: usize) -> (usize, usize) {
    let p = |i: u32| points[i as usize];
    for (t, tet) in mesh.tets().iter().enumerate() {
        assert!(
            orient(p(tet[0]), p(tet[1]), p(tet[2]), p(tet[3])) > 0.0,
            "tet {t} not positive"
        );
    }
    // Links equal an independent linking of the same tets.
    assert_eq!(
        link_half_faces(mesh.tets(), points.len()).unwrap(),
        mesh.opposite()
    );
    // Local Delaunay on every interior face (equivalent to global): the
    // neighbour's apex is not strictly inside the sphere.
    for (h, &g) in mesh.opposite().iter().enumerate() {
        if g == BOUNDARY {
            continue;
        }
        let t = mesh.tets()[h / 4];
        let apex = mesh.tets()[g as usize / 4][g as usize % 4];
        let s = in_sphere(p(t[0]), p(t[1]), p(t[2]), p(t[3]), p(apex));
        assert!(s <= 0.0, "apex {apex} inside the sphere of tet {}", h / 4);
    }
    // The boundary is convex (no point beyond a hull face) and closed.
    let hull = mesh.boundary_faces();
    for &h in &hull {
        let [a, b, c] = mesh.half_face(h as usize).map(p);
        for (i, &q) in points.iter().enumerate().step_by(1 + points.len() / 500) {
            assert!(orient(a, b, c, q) <= 0.0, "point {i} beyond hull face {h}");
        }
    }
    let used: std::collections::HashSet<u32> = mesh.tets().iter().flatten().copied().collect();
    assert_eq!(
        used.len(),
        points.len() - unused,
        "every distinct point is a vertex"
    );
    (mesh.num_tets(), hull.len())
}

#[test]
fn random_points() {
    let mut r = rng(3);
    let pts: Vec<[f64; 3]> = (0..3000).map(|_| [r(), r(), r()]).collect();
    let d = delaunay(pts.clone()).unwrap();
    assert!(d.duplicates.is_empty());
    let (tets, _) = check_valid(&pts, &d.mesh, 0);
    // About 6.5 tets per point for uniform points.
    assert!(tets > 5 * 3000 && tets < 7 * 3000, "{tets}");
    // Deterministic.
    let again = delaunay(pts.clone()).unwrap();
    assert_eq!(again.mesh.tets(), d.mesh.tets());
}

#[test]
fn grid_points_are_cospherical_everywhere() {
    let n = 8;
    let mut pts = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                pts.push([i as f64, j as f64, k as f64]);
            }
        }
    }
    let d = delaunay(pts.clone()).unwrap();
    let (tets, hull) = check_valid(&pts, &d.mesh, 0);
    // Every cube is split into tets without flat ones: the volume is the box's.
    let volume: f64 = (0..tets).map(|t| d.mesh.volume(t)).sum();
    let cube = ((n - 1) * (n - 1) * (n - 1)) as f64;
    assert!((volume - cube).abs() <= 1e-12 * cube, "{volume}");
    assert_eq!(hull, 6 * 2 * (n - 1) * (n - 1));
}

#[test]
fn sphere_points_with_centre_and_duplicates() {
    let mut r = rng(11);
    let mut pts = vec![[0.0, 0.0, 0.0]];
    // Points on the unit sphere (rounded, so nearly but not exactly cospherical)
    // plus exact ones on the axes, which are exactly cospherical.
    for _ in 0..400 {
        let (u, v) = (2.0 * r() - 1.0, 2.0 * std::f64::consts::PI * r());
        let s = (1.0 - u * u).sqrt();
        pts.push([s * v.cos(), s * v.sin(), u]);
    }
    for a in 0..3 {
        for s in [-1.0, 1.0] {
            let mut p = [0.0; 3];
            p[a] = s;
            pts.push(p);
        }
    }
    pts.push(pts[5]);
    pts.push(pts[0]);
    let d = delaunay(pts.clone()).unwrap();
    let n = pts.len() as u32;
    assert_eq!(
        d.duplicates,
        vec![[n - 2, 5], [n - 1, 0]],
        "merged into the lowest index"
    );
    check_valid(&pts, &d.mesh, 2);
}

#[test]
fn degenerate_and_bad_input() {
    let e = delaunay(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Degenerate);
    let plane: Vec<[f64; 3]> = (0..50)
        .map(|i| [(i % 7) as f64, (i / 7) as f64, 0.0])
        .collect();
    let e = delaunay(plane).unwrap_err();
    assert!(
        e.kind == ErrorKind::Degenerate && e.message.contains("coplanar"),
        "{}",
        e.message
    );
    let same = vec![[1.0, 2.0, 3.0]; 10];
    assert_eq!(delaunay(same).unwrap_err().kind, ErrorKind::Degenerate);
    let mut bad = vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    bad[2][1] = f64::NAN;
    let e = delaunay(bad).unwrap_err();
    assert!(
        e.kind == ErrorKind::InvalidArgument && e.message.contains("point 2"),
        "{}",
        e.message
    );
}

#[test]
fn coordinates_spanning_many_magnitudes() {
    let mut r = rng(5);
    let mut pts: Vec<[f64; 3]> = (0..200)
        .map(|_| [r() * 1e-12, r() * 1e-12, r() * 1e-12])
        .collect();
    pts.extend((0..200).map(|_| [r() * 1e12, r() * 1e12, r() * 1e12]));
    let d = delaunay(pts.clone()).unwrap();
    check_valid(&pts, &d.mesh, 0);
}

#[test]
fn parallel_insertion_gives_the_sequential_tets() {
    // 80,000 points: the last BRIO rounds are large enough to run on workers.
    let mut r = rng(21);
    let pts: Vec<[f64; 3]> = (0..80_000).map(|_| [r(), r(), r()]).collect();
    let mut grid = Vec::new();
    for k in 0..44 {
        for j in 0..44 {
            for i in 0..44 {
                grid.push([i as f64, j as f64, k as f64]);
            }
        }
    }
    for input in [pts, grid] {
        tessera::parallel::set_num_threads(1).unwrap();
        let one = delaunay(input.clone()).unwrap();
        tessera::parallel::set_num_threads(3).unwrap();
        let three = delaunay(input.clone()).unwrap();
        tessera::parallel::set_num_threads(0).unwrap();
        // The same set of tets (each as its sorted vertices); the order and
        // each tet's rotation follow the schedule.
        assert_eq!(common::tet_set(&one.mesh), common::tet_set(&three.mesh));
        check_valid(&input, &three.mesh, 0);
        // One thread is reproducible to the bit.
        tessera::parallel::set_num_threads(1).unwrap();
        let again = delaunay(input.clone()).unwrap();
        tessera::parallel::set_num_threads(0).unwrap();
        assert_eq!(one.mesh.tets(), again.mesh.tets());
        assert_eq!(one.mesh.opposite(), again.mesh.opposite());
    }
}

/// Delaunay reports increasing fractions of the points inserted, ending at
/// 1, gives the same tets with a callback as without, and stops with
/// `Cancelled` when the callback asks (at the start or half way).
#[test]
fn delaunay_reports_progress_and_can_be_cancelled() {
    let mut r = rng(5);
    // 20,000 points: the last BRIO round is large enough for the workers.
    let pts: Vec<[f64; 3]> = (0..20_000).map(|_| [r(), r(), r()]).collect();
    let seen = std::sync::Mutex::new(Vec::new());
    let record = |f: f64| {
        seen.lock().unwrap().push(f);
        true
    };
    let with = tessera::tet::delaunay_with_progress(pts.clone(), Some(&record)).unwrap();
    let seen = seen.into_inner().unwrap();
    assert!(seen.len() > 10, "{seen:?}");
    assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
    assert_eq!(seen.last(), Some(&1.0));
    // The same set of tets (the order may follow the schedule, and another
    // test changes the thread count).
    assert_eq!(
        common::tet_set(&with.mesh),
        common::tet_set(&delaunay(pts.clone()).unwrap().mesh)
    );
    for stop_at in [0.0, 0.5] {
        let stop = |f: f64| f < stop_at;
        let e = tessera::tet::delaunay_with_progress(pts.clone(), Some(&stop)).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Cancelled);
    }
}
