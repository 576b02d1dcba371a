//! Tiling against analytic truth: shapes whose slices branch, nest, appear
//! and disappear. Each stack is the marching-squares contours of a signed
//! distance function on a fine grid in every slice plane; the surface is
//! checked with `tiling::check_surface` (closed, manifold, oriented out,
//! free of self-intersections, every contour edge kept, no triangle across
//! a slice plane), its Euler characteristic against the shape's, its
//! distance to the analytic surface and its volume against the analytic
//! volume between the first and last slice.

use tessera::contour::{PolygonStack, Polyline, StackSlice};
use tessera::grid::Grid;
use tessera::surface::SurfaceMesh;
use tessera::tiling::{
    check_surface, check_tets, correspondences, tetrahedralize, tile, Orientation, Sections,
};

type P = [f64; 3];

/// Grid points per side of the square [-2, 2]² each slice is contoured on.
const RES: usize = 161;

/// The contours of `{sdf > 0}` (sdf positive inside) on the slice planes
/// `z`, from marching squares on the grid RES × RES over [-2, 2]².
fn implicit_stack(sdf: &dyn Fn(P) -> f64, z: &[f64], res: usize) -> PolygonStack {
    let d = 4.0 / (res - 1) as f64;
    let slices = z
        .iter()
        .map(|&z| {
            let mut v = Vec::with_capacity(res * res);
            for j in 0..res {
                for i in 0..res {
                    v.push(sdf([-2.0 + i as f64 * d, -2.0 + j as f64 * d, z]) as f32);
                }
            }
            let g = Grid::new([res, res, 1], [-2.0, -2.0, z], [d, d, 1.0], v).unwrap();
            let one = PolygonStack::from_slice(&g, 2, 0, 0.0).unwrap();
            StackSlice {
                position: z,
                contours: one.into_slices().remove(0).contours,
            }
        })
        .collect();
    PolygonStack::new(2, slices).unwrap()
}

/// `n` slice positions evenly spaced strictly inside (lo, hi), half a
/// spacing from either end.
fn planes(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let h = (hi - lo) / n as f64;
    (0..n).map(|k| lo + (k as f64 + 0.5) * h).collect()
}

fn sub(a: P, b: P) -> P {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: P, b: P) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Distance from `p` to triangle (a, b, c) (Ericson's closest point).
fn point_triangle(p: P, a: P, b: P, c: P) -> f64 {
    let (ab, ac, ap) = (sub(b, a), sub(c, a), sub(p, a));
    let at = |u: f64, v: f64| {
        let q = [
            a[0] + u * ab[0] + v * ac[0],
            a[1] + u * ab[1] + v * ac[1],
            a[2] + u * ab[2] + v * ac[2],
        ];
        dot(sub(p, q), sub(p, q)).sqrt()
    };
    let (d1, d2) = (dot(ab, ap), dot(ac, ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return at(0.0, 0.0);
    }
    let bp = sub(p, b);
    let (d3, d4) = (dot(ab, bp), dot(ac, bp));
    if d3 >= 0.0 && d4 <= d3 {
        return at(1.0, 0.0);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return at(d1 / (d1 - d3), 0.0);
    }
    let cp = sub(p, c);
    let (d5, d6) = (dot(ab, cp), dot(ac, cp));
    if d6 >= 0.0 && d5 <= d6 {
        return at(0.0, 1.0);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return at(0.0, d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return at(1.0 - w, w);
    }
    let denom = 1.0 / (va + vb + vc);
    at(vb * denom, vc * denom)
}

/// The two-sided distance between the tiled surface and the analytic one,
/// sampled: from the surface's vertices, edge midpoints and centroids to
/// the truth (|sdf|), and from the truth's contours at every mid-slab
/// plane (where interpolation errs most) to the surface.
fn hausdorff(s: &SurfaceMesh, sdf: &dyn Fn(P) -> f64, z: &[f64]) -> f64 {
    // The truth is the solid cut off by the first and last slice planes
    // (where the flat caps close it).
    let (first, last) = (z[0], z[z.len() - 1]);
    let truth = |q: P| sdf(q).min(q[2] - first).min(last - q[2]);
    let p = s.positions();
    let tris = s.triangles();
    let mut worst: f64 = 0.0;
    for t in &tris {
        let [a, b, c] = t.map(|v| p[v as usize]);
        let mix = |u: f64, v: f64, w: f64| {
            [
                u * a[0] + v * b[0] + w * c[0],
                u * a[1] + v * b[1] + w * c[1],
                u * a[2] + v * b[2] + w * c[2],
            ]
        };
        for q in [
            a,
            mix(0.5, 0.5, 0.0),
            mix(0.0, 0.5, 0.5),
            mix(0.5, 0.0, 0.5),
            mix(1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0),
        ] {
            worst = worst.max(truth(q).abs());
        }
    }
    let mids: Vec<f64> = z.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    let truth = implicit_stack(sdf, &mids, 2 * RES);
    for (k, slice) in truth.slices().iter().enumerate() {
        let (lo, hi) = (z[k], z[k + 1]);
        let near: Vec<[P; 3]> = tris
            .iter()
            .map(|t| t.map(|v| p[v as usize]))
            .filter(|t| t.iter().all(|q| q[2] >= lo && q[2] <= hi))
            .collect();
        for c in &slice.contours {
            for &[x, y] in c.points.iter().step_by(2) {
                let q = [x, y, slice.position];
                let d = near
                    .iter()
                    .map(|t| point_triangle(q, t[0], t[1], t[2]))
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(d);
            }
        }
    }
    worst
}

/// The volume of `{sdf > 0}` between the planes z[0] and z[last], by the
/// midpoint rule on a grid of `n` cells per unit.
fn volume_between(sdf: &dyn Fn(P) -> f64, z0: f64, z1: f64, n: usize) -> f64 {
    let h = 1.0 / n as f64;
    let (nx, nz) = (4 * n, ((z1 - z0) / h).ceil() as usize);
    let hz = (z1 - z0) / nz as f64;
    let mut count = 0usize;
    for k in 0..nz {
        let z = z0 + (k as f64 + 0.5) * hz;
        for j in 0..nx {
            for i in 0..nx {
                let (x, y) = (-2.0 + (i as f64 + 0.5) * h, -2.0 + (j as f64 + 0.5) * h);
                if sdf([x, y, z]) > 0.0 {
                    count += 1;
                }
            }
        }
    }
    count as f64 * h * h * hz
}

struct Outcome {
    spacing: f64,
    distance: f64,
    volume_error: f64,
}

/// Tetrahedralizes the tiling `s` of `sections` between its slices and
/// checks the mesh: no inverted tet, its boundary the surface itself, its
/// volume the surface's to rounding.
fn tets_pass(name: &str, sections: &Sections, s: &SurfaceMesh) {
    let start = std::time::Instant::now();
    let tets = tetrahedralize(sections, s).unwrap_or_else(|e| panic!("{name} tets: {}", e.message));
    let seconds = start.elapsed().as_secs_f64();
    let t = check_tets(s, &tets.mesh).unwrap();
    assert_eq!(t.steiner_points, tets.steiner_points);
    assert!(t.passed(), "{name} tets: {t:?}");
    eprintln!(
        "{name}: {} tets in {seconds:.3} s, {} Steiner points, volume {:.6} vs surface {:.6}, dihedral {:.2}..{:.2} deg",
        t.tets,
        t.steiner_points,
        t.volume,
        t.surface_volume,
        t.quality.min_dihedral.min,
        t.quality.max_dihedral.max
    );
}

/// Tiles `sdf` sliced at `z`, checks the tiling and its Euler
/// characteristic, and measures it against the truth.
fn tile_shape(name: &str, sdf: &dyn Fn(P) -> f64, z: &[f64], euler: i64, exact: f64) -> Outcome {
    let stack = implicit_stack(sdf, z, RES);
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    let s = tile(&sections).unwrap_or_else(|e| panic!("{name}: {}", e.message));
    let c = check_surface(&s, &sections).unwrap();
    assert!(c.passed(), "{name}: {c:?}");
    assert_eq!(c.euler_characteristic, euler, "{name}");
    let outcome = Outcome {
        spacing: z[1] - z[0],
        distance: hausdorff(&s, sdf, z),
        volume_error: (c.volume - exact).abs() / exact,
    };
    eprintln!(
        "{name}: {} slices, h = {:.4}: {} triangles, distance {:.4} (h/{:.1}), volume {:.5} vs {exact:.5} ({:.2}%)",
        z.len(),
        outcome.spacing,
        c.triangles,
        outcome.distance,
        outcome.spacing / outcome.distance,
        c.volume,
        100.0 * outcome.volume_error
    );
    outcome
}

/// The tiling of `sdf` on `n` slices between `lo` and `hi`, contoured on a
/// 41 × 41 grid.
fn coarse(sdf: &dyn Fn(P) -> f64, (lo, hi): (f64, f64), n: usize) -> (Sections, SurfaceMesh) {
    let stack = implicit_stack(sdf, &planes(lo, hi, n), 41);
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    let s = tile(&sections).unwrap();
    assert!(
        check_surface(&s, &sections).unwrap().passed(),
        "coarse tiling"
    );
    (sections, s)
}

/// Tiles `sdf` on `levels` refinements of the slices (doubling their
/// number from `n`) between `lo` and `hi`, and checks that the distance to
/// the surface stays below `max_distance` spacings and that distance and
/// volume error shrink as slices refine; first, that the tets between the
/// coarsest slices pass [`tets_pass`].
fn converges(
    name: &str,
    sdf: &dyn Fn(P) -> f64,
    (lo, hi): (f64, f64),
    n: usize,
    euler: i64,
    max_distance: f64,
) {
    // The tets between slices, on the coarsest slices contoured on a coarser
    // grid (the advancing front's cost grows with the contour length).
    let (sections, s) = coarse(sdf, (lo, hi), n);
    tets_pass(name, &sections, &s);
    let mut last: Option<Outcome> = None;
    for level in 0..3 {
        let z = planes(lo, hi, n << level);
        let exact = volume_between(sdf, z[0], z[z.len() - 1], 100);
        let o = tile_shape(name, sdf, &z, euler, exact);
        assert!(
            o.distance < max_distance * o.spacing,
            "{name}: distance {} ≥ {max_distance} spacings of {}",
            o.distance,
            o.spacing
        );
        if let Some(prev) = last {
            assert!(
                o.distance < prev.distance,
                "{name}: distance does not shrink"
            );
            assert!(
                o.volume_error < prev.volume_error.max(3e-3),
                "{name}: volume error does not shrink"
            );
        }
        last = Some(o);
    }
}

fn length(p: P) -> f64 {
    dot(p, p).sqrt()
}

#[test]
fn a_torus_across_its_axis_branches_one_two_one() {
    // Axis along x, tube radius 0.4 about the circle of radius 1 in the
    // y-z plane: slices z = c cut two tube sections for |c| < 0.6, one
    // beyond.
    let torus = |p: P| 0.4 - ((p[1].hypot(p[2]) - 1.0).hypot(p[0]));
    let stack = implicit_stack(&torus, &planes(-1.4, 1.4, 14), RES);
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    let counts: Vec<usize> = sections.slices().iter().map(|s| s.contours.len()).collect();
    assert_eq!(counts, [1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 1, 1, 1, 1]);
    let branching = correspondences(&sections)[3].clone();
    assert_eq!(branching, vec![(0, 0), (0, 1)]);
    // Slabs are tiled in parallel; the surface does not depend on how many
    // threads share them.
    tessera::parallel::set_num_threads(1).unwrap();
    let one = tile(&sections).unwrap();
    tessera::parallel::set_num_threads(3).unwrap();
    let three = tile(&sections).unwrap();
    tessera::parallel::set_num_threads(0).unwrap();
    assert_eq!(one, three);
    converges("torus", &torus, (-1.4, 1.4), 14, 0, 0.25);
}

#[test]
fn two_spheres_merge_and_part() {
    // Unit spheres about (±0.6, 0, 0): two discs for |z| > 0.8, one between.
    let spheres = |p: P| {
        let d = |c: f64| 1.0 - length([p[0] - c, p[1], p[2]]);
        d(0.6).max(d(-0.6))
    };
    converges("two spheres", &spheres, (-1.0, 1.0), 10, 2, 0.25);
}

#[test]
fn a_hollow_sphere_opens_and_closes_its_cavity() {
    // Material between radii 0.5 and 1: the hole appears and disappears.
    let hollow = |p: P| (1.0 - length(p)).min(length(p) - 0.5);
    // The planes avoid the cavity's poles (z = ±0.5) at every refinement.
    let stack = implicit_stack(&hollow, &planes(-0.97, 0.95, 10), RES);
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    let counts: Vec<usize> = sections.slices().iter().map(|s| s.contours.len()).collect();
    assert_eq!(counts, [1, 1, 2, 2, 2, 2, 2, 2, 1, 1]);
    converges("hollow sphere", &hollow, (-0.97, 0.95), 10, 4, 0.6);
}

/// The inside distance of the capsule of radius `r` about segment (a, b).
fn capsule(p: P, a: P, b: P, r: f64) -> f64 {
    let (ab, ap) = (sub(b, a), sub(p, a));
    let t = (dot(ap, ab) / dot(ab, ab)).clamp(0.0, 1.0);
    r - length(sub(ap, [t * ab[0], t * ab[1], t * ab[2]]))
}

#[test]
fn a_y_shaped_tube_branches_one_to_two() {
    let y = |p: P| {
        let fork = [0.0, 0.0, 0.0];
        capsule(p, [0.0, 0.0, -1.5], fork, 0.35)
            .max(capsule(p, fork, [0.9, 0.0, 1.5], 0.3))
            .max(capsule(p, fork, [-0.9, 0.0, 1.5], 0.3))
    };
    converges("Y tube", &y, (-1.2, 1.2), 12, 2, 0.3);
}

#[test]
fn one_to_three_branching() {
    let legs = |p: P| {
        let fork = [0.0, 0.0, 0.0];
        let mut d = capsule(p, [0.0, 0.0, -1.5], fork, 0.45);
        for k in 0..3 {
            let t = std::f64::consts::TAU * k as f64 / 3.0;
            d = d.max(capsule(p, fork, [t.cos(), t.sin(), 1.5], 0.28));
        }
        d
    };
    converges("1 → 3", &legs, (-1.2, 1.2), 12, 2, 0.7);
}

/// A circle: centre and radius.
type Circle = ([f64; 2], f64);

/// A stack of explicit contours: circles per slice, `n` points each.
fn circle_stack(slices: &[(f64, Vec<Circle>)], n: usize) -> PolygonStack {
    let slices = slices
        .iter()
        .map(|(z, circles)| StackSlice {
            position: *z,
            contours: circles
                .iter()
                .map(|&(c, r)| Polyline {
                    closed: true,
                    points: (0..n)
                        .map(|k| {
                            let t = std::f64::consts::TAU * k as f64 / n as f64;
                            [c[0] + r * t.cos(), c[1] + r * t.sin()]
                        })
                        .collect(),
                })
                .collect(),
        })
        .collect();
    PolygonStack::new(2, slices).unwrap()
}

#[test]
fn three_to_two_in_one_slab() {
    // Three discs below, two above: the middle one overlaps both above, so
    // the whole slab is one many-to-many group.
    let lower = vec![([-1.0, 0.0], 0.4), ([0.0, 0.0], 0.4), ([1.0, 0.0], 0.4)];
    let upper = vec![([-0.5, 0.0], 0.45), ([0.5, 0.0], 0.45)];
    let stack = circle_stack(
        &[
            (0.0, lower.clone()),
            (0.5, lower),
            (1.0, upper.clone()),
            (1.5, upper),
        ],
        48,
    );
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    assert_eq!(
        correspondences(&sections)[1],
        vec![(0, 0), (1, 0), (1, 1), (2, 1)]
    );
    let s = tile(&sections).unwrap();
    let c = check_surface(&s, &sections).unwrap();
    assert!(c.passed(), "{c:?}");
    assert_eq!(c.euler_characteristic, 2);
    // The prisms below and above hold 0.5·(their areas) each; the branching
    // slab holds about the smaller prism, 0.5·min(a, b), a little less where
    // the bridged gaps cut corners (measured 0.977 of it), and at most the
    // larger one.
    let area = |circles: &[Circle]| -> f64 {
        let n = 48.0;
        circles
            .iter()
            .map(|c| 0.5 * n * c.1 * c.1 * (std::f64::consts::TAU / n).sin())
            .sum()
    };
    let (a, b) = (area(&[([0.0; 2], 0.4); 3]), area(&[([0.0; 2], 0.45); 2]));
    let prisms = 0.5 * (a + b);
    let slab = c.volume - prisms;
    assert!(
        slab > 0.9 * 0.5 * a.min(b) && slab < 0.5 * a.max(b),
        "{} vs {a}, {b}",
        slab
    );
}

#[test]
fn a_ring_closes_into_a_disc() {
    // An annulus (1, 0.5) on three slices, then the disc: the hole's roof
    // closes it from above at mid-slab, a cup.
    let stack = {
        let mut s = circle_stack(
            &[
                (0.0, vec![([0.0; 2], 1.0), ([0.0; 2], 0.5)]),
                (0.5, vec![([0.0; 2], 1.0), ([0.0; 2], 0.5)]),
                (1.0, vec![([0.0; 2], 1.0), ([0.0; 2], 0.5)]),
                (1.5, vec![([0.0; 2], 1.0)]),
                (2.0, vec![([0.0; 2], 1.0)]),
            ],
            64,
        )
        .into_slices();
        for slice in s.iter_mut().take(3) {
            slice.contours[1].points.reverse();
        }
        PolygonStack::new(2, s).unwrap()
    };
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    let s = tile(&sections).unwrap();
    let c = check_surface(&s, &sections).unwrap();
    assert!(c.passed(), "{c:?}");
    assert_eq!(c.euler_characteristic, 2);
    // The 64-gon cylinder of height 2 less the hole up to z = 1 and its
    // roof, which closes the hole between z = 1 and 1.25.
    let gon = |r: f64| 32.0 * r * r * (std::f64::consts::TAU / 64.0).sin();
    let full = 2.0 * gon(1.0);
    let (least, most) = (full - 1.25 * gon(0.5), full - gon(0.5));
    assert!(
        c.volume > least && c.volume < most,
        "{} not in ({least}, {most})",
        c.volume
    );
}

#[test]
fn partners_numbered_half_a_turn_apart_tile_as_a_prism() {
    // The same 40-gon on three slices, its vertex numbering turned half
    // way on the middle slice: the band must still join each vertex to the
    // one above it (no "vertical sheets").
    let mut slices = circle_stack(
        &[
            (0.0, vec![([0.0; 2], 1.0)]),
            (1.0, vec![([0.0; 2], 1.0)]),
            (2.0, vec![([0.0; 2], 1.0)]),
        ],
        40,
    )
    .into_slices();
    slices[1].contours[0].points.rotate_left(20);
    let stack = PolygonStack::new(2, slices).unwrap();
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    let s = tile(&sections).unwrap();
    let c = check_surface(&s, &sections).unwrap();
    assert!(c.passed(), "{c:?}");
    let exact = 2.0 * 20.0 * (std::f64::consts::TAU / 40.0).sin();
    assert!(
        (c.volume - exact).abs() < 1e-12 * exact,
        "{} vs {exact}",
        c.volume
    );
    // Every band triangle is vertical: its normal has no z part.
    for t in s.triangles() {
        let p = t.map(|v| s.positions()[v as usize]);
        let (u, v) = (sub(p[1], p[0]), sub(p[2], p[0]));
        let nz = u[0] * v[1] - u[1] * v[0];
        let flat = p.iter().all(|q| q[2] == p[0][2]);
        assert!(flat || nz.abs() < 1e-12, "{p:?}");
    }
}

#[test]
fn checks_catch_what_is_wrong() {
    // A tiled cylinder with one triangle reversed, and with one removed.
    let stack = circle_stack(
        &[(0.0, vec![([0.0; 2], 1.0)]), (1.0, vec![([0.0; 2], 1.0)])],
        16,
    );
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    let s = tile(&sections).unwrap();
    let mut tris = s.triangles();
    tris[0].swap(1, 2);
    let flipped = SurfaceMesh::from_faces(s.positions().to_vec(), &tris).unwrap();
    let c = check_surface(&flipped, &sections).unwrap();
    assert!(c.closed && !c.oriented && !c.passed());
    let fewer = SurfaceMesh::from_faces(s.positions().to_vec(), &s.triangles()[1..]).unwrap();
    let c = check_surface(&fewer, &sections).unwrap();
    assert!(!c.closed && !c.passed());
    // A vertex pushed through the opposite wall: self-intersection; and
    // lifted past the upper slice: a triangle crosses its plane.
    let mut p = s.positions().to_vec();
    p[0] = [-1.5, 0.0, 0.0];
    let pierced = SurfaceMesh::from_faces(p, s.triangles()).unwrap();
    let c = check_surface(&pierced, &sections).unwrap();
    assert!(c.self_intersections > 0 && !c.passed(), "{c:?}");
    assert_eq!(c.missing_contour_edges, 2, "the moved vertex's two edges");
    // Slices at 0 and 1 plus a plane in between that the cylinder's band
    // crosses.
    let three = circle_stack(
        &[
            (0.0, vec![([0.0; 2], 1.0)]),
            (0.5, vec![([0.0; 2], 1.0)]),
            (1.0, vec![([0.0; 2], 1.0)]),
        ],
        16,
    );
    let c = check_surface(&s, &Sections::new(&three, Orientation::Checked).unwrap()).unwrap();
    assert_eq!(c.crossing_triangles, 32);
    assert_eq!(c.missing_contour_edges, 16);
}

#[test]
fn a_single_slice_tiles_into_a_lens_with_roofed_ends() {
    use tessera::tiling::{tile_with_progress, TileOptions};
    let roofed = TileOptions { end_roof: 0.25 };
    // A disc, and an annulus (its hole reversed: clockwise).
    let disc = circle_stack(&[(0.0, vec![([0.0; 2], 1.0)])], 64);
    let mut ring = circle_stack(&[(0.0, vec![([0.0; 2], 1.0), ([0.0; 2], 0.5)])], 64).into_slices();
    ring[0].contours[1].points.reverse();
    let ring = PolygonStack::new(2, ring).unwrap();
    for (stack, euler, area) in [
        (disc, 2, 32.0 * (std::f64::consts::TAU / 64.0).sin()),
        (ring, 0, 32.0 * 0.75 * (std::f64::consts::TAU / 64.0).sin()),
    ] {
        let sections = Sections::new(&stack, Orientation::Checked).unwrap();
        let e = tile(&sections).unwrap_err();
        assert!(e.message.contains("end_roof > 0"), "{}", e.message);
        let s = tile_with_progress(&sections, &roofed, None).unwrap();
        let c = check_surface(&s, &sections).unwrap();
        assert!(c.passed(), "{c:?}");
        assert_eq!(c.euler_characteristic, euler);
        // Only the contours lie in the slice plane: every triangle has a
        // vertex off it, and the lens is 0.25 thick on either side at most.
        for t in s.triangles() {
            assert!(t.iter().any(|&v| s.positions()[v as usize][2] != 0.0));
        }
        let [lo, hi] = s.bounding_box().unwrap();
        assert_eq!((lo[2], hi[2]), (-0.25, 0.25));
        // Each roof rises to 0.25 at its centroids and split diagonals and
        // slopes to the contour: measured 0.67 (disc) and 0.56 (annulus) of
        // area × 0.25 on each side; asserted within 0.45 and 0.8 of it.
        let (least, most) = (0.45 * 2.0 * area * 0.25, 0.8 * 2.0 * area * 0.25);
        assert!(
            c.volume > least && c.volume < most,
            "{} not in ({least}, {most})",
            c.volume
        );
    }
    let bad = TileOptions { end_roof: -1.0 };
    let stack = circle_stack(&[(0.0, vec![([0.0; 2], 1.0)])], 8);
    let e = tile_with_progress(
        &Sections::new(&stack, Orientation::Checked).unwrap(),
        &bad,
        None,
    )
    .unwrap_err();
    assert_eq!(e.message, "end_roof -1 must be finite and at least 0");
}

#[test]
fn four_tubes_merge_around_a_hole_and_part() {
    // Discs of radius 0.5 about (±a, ±a) with a = 0.65 − 0.5 cos(πz): four
    // sections near z = ±1, one with a hole in the middle while
    // 0.5/√2 < a < 0.5, one solid section about z = 0: 4 → 1 with a hole
    // (the void between the tubes, open below) → 1 → 1 with a hole → 4.
    // The distance is in-plane (an upper bound of the 3D one).
    let tubes = |p: P| {
        let a = 0.65 - 0.5 * (std::f64::consts::PI * p[2]).cos();
        let mut d = f64::NEG_INFINITY;
        for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            d = d.max(0.5 - (p[0] - sx * a).hypot(p[1] - sy * a));
        }
        d
    };
    let stack = implicit_stack(&tubes, &planes(-1.0, 1.0, 20), RES);
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    let kinds: Vec<(usize, usize)> = sections
        .slices()
        .iter()
        .map(|s| {
            let holes = s.contours.iter().filter(|c| !c.is_outer()).count();
            (s.contours.len() - holes, holes)
        })
        .collect();
    assert!(
        kinds.contains(&(4, 0)) && kinds.contains(&(1, 1)) && kinds.contains(&(1, 0)),
        "{kinds:?}"
    );
    converges("four tubes", &tubes, (-1.0, 1.0), 10, 2, 1.0);
}
