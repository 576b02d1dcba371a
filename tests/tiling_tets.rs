//! Tetrahedra between slices (Meshing II) on stacks small enough to reason
//! about: prisms, twisted prisms, a cone-like taper, and the edge cases of
//! the advancing front.

use tessera::contour::{PolygonStack, Polyline, StackSlice};
use tessera::tiling::{check_tets, tetrahedralize, tile, Orientation, Sections};

/// A stack of regular polygons: per slice (position, centre, radius,
/// rotation in turns), `n` points each.
fn polygons(slices: &[(f64, [f64; 2], f64, f64)], n: usize) -> PolygonStack {
    let slices = slices
        .iter()
        .map(|&(z, c, r, turn)| StackSlice {
            position: z,
            contours: vec![Polyline {
                closed: true,
                points: (0..n)
                    .map(|k| {
                        let t = std::f64::consts::TAU * (k as f64 / n as f64 + turn);
                        [c[0] + r * t.cos(), c[1] + r * t.sin()]
                    })
                    .collect(),
            }],
        })
        .collect();
    PolygonStack::new(2, slices).unwrap()
}

fn tets_of(stack: &PolygonStack) -> tessera::tiling::TetChecks {
    let sections = Sections::new(stack, Orientation::Checked).unwrap();
    let s = tile(&sections).unwrap();
    let start = std::time::Instant::now();
    let t = tetrahedralize(&sections, &s).unwrap();
    let c = check_tets(&s, &t.mesh).unwrap();
    eprintln!("{c:?} in {:.3} s", start.elapsed().as_secs_f64());
    assert!(c.passed(), "{c:?}");
    c
}

#[test]
fn a_prism_fills_without_steiner_points() {
    // A convex prism's band splits its quads alternately (the band breaks
    // ties with the row), so it is no twisted Schönhardt prism: 3 (n − 2)
    // tets, no Steiner point, up to 32 sides; at 128 the tall, thin side
    // faces leave Schönhardt-like pockets the front fills with a few.
    for n in [3, 4, 8, 32] {
        let c = tets_of(&polygons(
            &[(0.0, [0.0; 2], 1.0, 0.0), (0.5, [0.0; 2], 1.0, 0.0)],
            n,
        ));
        assert_eq!((c.tets, c.steiner_points), (3 * (n - 2), 0), "n = {n}");
    }
    let c = tets_of(&polygons(
        &[(0.0, [0.0; 2], 1.0, 0.0), (0.5, [0.0; 2], 1.0, 0.0)],
        128,
    ));
    assert!(c.steiner_points <= 16, "{c:?}");
}

#[test]
fn a_twisted_tapering_stack_fills_the_same_on_any_thread_count() {
    // Each slice turned by a fifth of a side and shrunk: correspondence
    // under rotation, bands that are not prisms.
    let slices: Vec<(f64, [f64; 2], f64, f64)> = (0..6)
        .map(|k| {
            (
                0.3 * k as f64,
                [0.05 * k as f64, 0.0],
                1.0 - 0.1 * k as f64,
                0.01 * k as f64,
            )
        })
        .collect();
    let stack = polygons(&slices, 20);
    let c = tets_of(&stack);
    // Measured: 8 Steiner points over the 5 slabs (Schönhardt-like pockets
    // between twisted bands).
    assert!(c.steiner_points <= 12, "{c:?}");
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    let s = tile(&sections).unwrap();
    tessera::parallel::set_num_threads(1).unwrap();
    let one = tetrahedralize(&sections, &s).unwrap();
    tessera::parallel::set_num_threads(3).unwrap();
    let three = tetrahedralize(&sections, &s).unwrap();
    tessera::parallel::set_num_threads(0).unwrap();
    assert_eq!(one.mesh.points(), three.mesh.points());
    assert_eq!(one.mesh.tets(), three.mesh.tets());
}

#[test]
fn a_surface_that_is_not_the_tiling_is_refused() {
    let stack = polygons(&[(0.0, [0.0; 2], 1.0, 0.0), (0.5, [0.0; 2], 1.0, 0.0)], 8);
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    let other = polygons(&[(0.0, [0.0; 2], 2.0, 0.0), (0.5, [0.0; 2], 2.0, 0.0)], 8);
    let s = tile(&Sections::new(&other, Orientation::Checked).unwrap()).unwrap();
    let e = tetrahedralize(&sections, &s).unwrap_err();
    assert_eq!(e.kind, tessera::ErrorKind::InvalidArgument);
    assert!(e.message.contains("not the tiling"), "{}", e.message);
}
