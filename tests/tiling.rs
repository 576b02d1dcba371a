//! Tiling input: stacks from label volumes, checked and nested sections,
//! correspondence between adjacent slices.

use tessera::contour::PolygonStack;
use tessera::grid::Grid;
use tessera::tiling::{correspondences, Orientation, Sections};

/// A 40³ label volume (spacing 1, origin 0): label 3 is the ball of radius
/// 10 about (20, 20, 20), label 5 the box x ≤ 5, y ≤ 9 (on the volume's
/// border), label 8 the thick ring 4 ≤ ρ ≤ 8 about the axis x = y = 30.
fn labels() -> Grid {
    let n = 40;
    let mut v = vec![0.0f32; n * n * n];
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let (x, y, z) = (i as f64, j as f64, k as f64);
                let r2 = (x - 20.0).powi(2) + (y - 20.0).powi(2) + (z - 20.0).powi(2);
                let rho = ((x - 30.0).powi(2) + (y - 30.0).powi(2)).sqrt();
                v[i + n * (j + n * k)] = if r2 <= 100.0 {
                    3.0
                } else if i <= 5 && j <= 9 {
                    5.0
                } else if (4.0..=8.0).contains(&rho) && !(12..28).contains(&k) {
                    8.0
                } else {
                    0.0
                };
            }
        }
    }
    Grid::new([n; 3], [0.0; 3], [1.0; 3], v).unwrap()
}

fn twice_area(points: &[[f64; 2]]) -> f64 {
    (0..points.len())
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % points.len()]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum()
}

#[test]
fn a_ball_label_gives_one_closed_disc_per_slice_it_crosses() {
    let g = labels();
    let stack = PolygonStack::from_label(&g, 3.0, 2, 1).unwrap();
    assert_eq!(stack.slices().len(), 40);
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    for (k, s) in sections.slices().iter().enumerate() {
        assert_eq!(s.position, k as f64);
        let dz: f64 = k as f64 - 20.0;
        if dz.abs() >= 10.0 {
            // Only the poles' single voxels (|dz| = 10) are labelled there.
            assert!(s.contours.len() <= 1, "slice {k}");
            continue;
        }
        assert_eq!(s.contours.len(), 1, "slice {k}");
        let c = &s.contours[0];
        assert!(c.is_outer() && c.parent.is_none());
        // The contour passes half-way between labelled and unlabelled
        // samples: within a voxel of the circle ρ² = 100 − dz², so its area
        // is within a perimeter's width of πρ².
        let rho = (100.0 - dz * dz).sqrt();
        let area = 0.5 * twice_area(&c.points);
        let exact = std::f64::consts::PI * rho * rho;
        assert!(
            (area - exact).abs() <= 2.0 * std::f64::consts::PI * (rho + 1.0),
            "slice {k}: area {area}, disc {exact}"
        );
    }
    // Every slab between two discs pairs them.
    for (s, pairs) in correspondences(&sections).iter().enumerate() {
        let (a, b) = (&sections.slices()[s], &sections.slices()[s + 1]);
        if !a.contours.is_empty() && !b.contours.is_empty() {
            assert_eq!(pairs, &vec![(0, 0)], "slab {s}");
        } else {
            assert!(pairs.is_empty());
        }
    }
}

#[test]
fn labels_on_the_border_close_and_rings_nest() {
    let g = labels();
    // Every 4th slice: 0, 4, …, 36.
    let boxes = PolygonStack::from_label(&g, 5.0, 2, 4).unwrap();
    assert_eq!(boxes.slices().len(), 10);
    let sections = Sections::new(&boxes, Orientation::Checked).unwrap();
    for s in sections.slices() {
        assert_eq!(s.contours.len(), 1);
        let b = s.contours[0].bounds;
        // Half a voxel outside the labelled samples, through the border.
        assert_eq!((b[0], b[1]), ([-0.5, -0.5], [5.5, 9.5]));
    }
    // The ring: an outer contour and its hole where present; the slabs
    // across its gap in z pair nothing.
    let rings = PolygonStack::from_label(&g, 8.0, 2, 2).unwrap();
    let sections = Sections::new(&rings, Orientation::Checked).unwrap();
    for (s, slice) in sections.slices().iter().enumerate() {
        let k = 2 * s;
        if (12..28).contains(&k) {
            assert!(slice.contours.is_empty(), "slice {k}");
            continue;
        }
        let c = &slice.contours;
        assert_eq!(c.len(), 2, "slice {k}");
        let (outer, hole) = if c[0].is_outer() { (0, 1) } else { (1, 0) };
        assert_eq!((c[hole].depth, c[hole].parent), (1, Some(outer)));
        assert!(c[outer].twice_area > 0.0 && c[hole].twice_area < 0.0);
    }
    let pairs = correspondences(&sections);
    assert_eq!(pairs[0].len(), 2, "outer with outer, hole with hole");
    assert!(pairs[5].is_empty() && pairs[6].is_empty());
    // Along x the same ball is cut into discs too.
    for axis in [0, 1] {
        let across = PolygonStack::from_label(&g, 3.0, axis, 5).unwrap();
        let sections = Sections::new(&across, Orientation::Checked).unwrap();
        assert_eq!(sections.slices()[4].contours.len(), 1, "axis {axis}");
    }
}

#[test]
fn label_errors() {
    let g = labels();
    let message = |label: f64, axis: usize, every: usize| {
        PolygonStack::from_label(&g, label, axis, every)
            .unwrap_err()
            .message
    };
    assert_eq!(message(7.0, 2, 1), "label 7 is absent from the volume");
    assert_eq!(
        message(3.0, 2, 40),
        "label 3 is in none of the chosen slices (every 40)"
    );
    assert_eq!(
        message(3.0, 2, 0),
        "every must be at least 1 (every k-th slice)"
    );
    assert_eq!(message(2.5, 2, 1), "label 2.5 is not an integer");
    assert_eq!(
        message(3.0, 3, 1),
        "slice axis 3 is out of range (0 = x, 1 = y, 2 = z)"
    );
}

/// A stack of circles of radius `r(z)` (n points each) on the slices `z`.
fn circles(z: &[f64], r: impl Fn(f64) -> f64, n: usize) -> PolygonStack {
    use tessera::contour::{Polyline, StackSlice};
    let slices = z
        .iter()
        .map(|&z| StackSlice {
            position: z,
            contours: vec![Polyline {
                closed: true,
                points: (0..n)
                    .map(|k| {
                        let t = std::f64::consts::TAU * k as f64 / n as f64;
                        [r(z) * t.cos(), r(z) * t.sin()]
                    })
                    .collect(),
            }],
        })
        .collect();
    PolygonStack::new(2, slices).unwrap()
}

#[test]
fn one_to_one_stacks_tile_into_closed_outward_surfaces() {
    use tessera::tiling::tile;
    // A cylinder of radius 1 and height 2 on 5 unequally spaced slices.
    let z = [0.0, 0.3, 1.0, 1.1, 2.0];
    let stack = circles(&z, |_| 1.0, 64);
    let s = tile(&Sections::new(&stack, Orientation::Checked).unwrap()).unwrap();
    let t = s.topology();
    assert!(t.is_closed() && t.is_consistently_oriented(), "{t:?}");
    assert_eq!(t.euler_characteristic(), 2);
    // The inscribed 64-gon prism: volume 2·(64/2)·sin(2π/64), exactly up to
    // rounding; positive, so the faces point out.
    let exact = 2.0 * 32.0 * (std::f64::consts::TAU / 64.0).sin();
    assert!(
        (s.volume() - exact).abs() < 1e-12 * exact,
        "{} vs {exact}",
        s.volume()
    );
    // A sphere of radius 1 from 21 slices (poles excluded): the volume of the
    // stacked frusta approaches 4π/3 minus the polar caps as slices refine.
    let z: Vec<f64> = (1..20).map(|k| -1.0 + k as f64 / 10.0).collect();
    let stack = circles(&z, |z| (1.0 - z * z).sqrt(), 128);
    let s = tile(&Sections::new(&stack, Orientation::Checked).unwrap()).unwrap();
    assert!(s.topology().is_closed() && s.topology().is_consistently_oriented());
    // Between z = ±0.9 the sphere holds π(z − z³/3) |±0.9 = 2π·0.657.
    let truncated = 2.0 * std::f64::consts::PI * (0.9 - 0.9f64.powi(3) / 3.0);
    let v = s.volume();
    assert!(v < truncated && v > 0.98 * truncated, "{v} vs {truncated}");
    // The ring label: outer and hole bands, caps with a hole: a torus-like
    // solid of Euler characteristic 0.
    let g = labels();
    let rings = PolygonStack::from_label(&g, 8.0, 2, 1).unwrap();
    let lower: Vec<_> = rings.slices()[..12].to_vec();
    let part = PolygonStack::new(2, lower).unwrap();
    let s = tile(&Sections::new(&part, Orientation::Checked).unwrap()).unwrap();
    let t = s.topology();
    assert!(t.is_closed() && t.is_consistently_oriented(), "{t:?}");
    assert_eq!(t.euler_characteristic(), 0);
    assert!(s.volume() > 0.0);
}

#[test]
fn a_gap_in_the_stack_roofs_both_parts() {
    use tessera::tiling::{check_surface, tile};
    let g = labels();
    // The ring's two parts in z are separated by empty slices: the contours
    // next to the gap have no partner and are roofed at mid-slab, so the
    // two tori-like parts are closed apart: χ = 0 + 0.
    let rings = PolygonStack::from_label(&g, 8.0, 2, 1).unwrap();
    let sections = Sections::new(&rings, Orientation::Checked).unwrap();
    let s = tile(&sections).unwrap();
    let c = check_surface(&s, &sections).unwrap();
    assert!(c.passed(), "{c:?}");
    assert_eq!(c.euler_characteristic, 0);
    // A single slice has no thickness to tile.
    let one = circles(&[0.0], |_| 1.0, 8);
    let e = tile(&Sections::new(&one, Orientation::Checked).unwrap()).unwrap_err();
    assert!(e.message.starts_with("only slice 0 has contours"));
}

#[test]
fn a_twisted_star_prism_tiles_without_losing_volume() {
    use tessera::contour::{Polyline, StackSlice};
    use tessera::tiling::tile;
    // A 5-pointed star (radii 1 and 0.5, 20 vertices), turned 9° a slice
    // over 11 slices 0.1 apart: each slab joins a star to a turned copy.
    let star = |turn: f64| Polyline {
        closed: true,
        points: (0..20)
            .map(|k| {
                let t = turn + std::f64::consts::TAU * k as f64 / 20.0;
                let r = if k % 4 < 2 { 1.0 } else { 0.5 };
                [r * t.cos(), r * t.sin()]
            })
            .collect(),
    };
    let slices = (0..11)
        .map(|k| StackSlice {
            position: 0.1 * k as f64,
            contours: vec![star(k as f64 * 9f64.to_radians())],
        })
        .collect();
    let stack = PolygonStack::new(2, slices).unwrap();
    let sections = Sections::new(&stack, Orientation::Checked).unwrap();
    let area = 0.5 * sections.slices()[0].contours[0].twice_area;
    let s = tile(&sections).unwrap();
    let t = s.topology();
    assert!(t.is_closed() && t.is_consistently_oriented(), "{t:?}");
    assert_eq!(t.euler_characteristic(), 2);
    // Each slab of the swept star holds its area times the spacing, to the
    // twist's second order; the tiling's bands cut corners a little.
    let v = s.volume();
    assert!((v - area).abs() < 0.03 * area, "{v} vs {area}");
}

/// CGAL's segmented liver (libcgal-demo's data.tar.gz, unpacked by
/// ./scripts/test): under TSR_REAL_DATA_ROOT when set, else None.
fn liver() -> Option<Grid> {
    let root = std::env::var_os("TSR_REAL_DATA_ROOT")?;
    let p =
        std::path::PathBuf::from(root).join("usr/share/doc/libcgal-dev/data/images/liver.inr.gz");
    assert!(p.exists(), "{} missing", p.display());
    Some(tessera::io::read_grid(&p).unwrap())
}

#[test]
fn a_real_segmentation_tiles_close_to_its_voxel_volume() {
    use tessera::tiling::{check_surface, tile};
    let Some(g) = liver() else {
        eprintln!("skipped: TSR_REAL_DATA_ROOT is not set (./scripts/test unpacks liver.inr.gz)");
        return;
    };
    // 438 × 353 × 165 u8 samples, 0.617 × 0.617 × 1.333 mm: labels 255
    // (3,160,496 voxels, one section per slice) and 127 (314,086 voxels,
    // many small pieces).
    assert_eq!(g.dims(), [438, 353, 165]);
    let voxel = g.spacing().iter().product::<f64>();
    for (label, count) in [(255.0, 3_160_496.0), (127.0, 314_086.0)] {
        for every in [1, 2, 4] {
            let stack = PolygonStack::from_label(&g, label, 2, every).unwrap();
            let sections = Sections::new(&stack, Orientation::Checked).unwrap();
            let s = tile(&sections).unwrap();
            let c = check_surface(&s, &sections).unwrap();
            // Closed, manifold, outward, every contour edge kept, nothing
            // across a slice plane. Self-intersections are recorded: the
            // least-area band between dissimilar neighbours (the liver's
            // concave rims) can fold, which the multi-pass tiling of the
            // notes (steps 4–7, not built) would avoid.
            assert!(
                c.closed && c.edge_manifold && c.oriented,
                "{label} every {every}: {c:?}"
            );
            assert_eq!((c.missing_contour_edges, c.crossing_triangles), (0, 0));
            eprintln!(
                "label {label} every {every}: {} triangles, {} self-intersecting pairs, volume {:.0} mm³ \
                 vs {:.0} mm³ of voxels",
                c.triangles,
                c.self_intersections,
                c.volume,
                count * voxel
            );
            // The contours run half-way to the unlabelled samples, so the
            // tiled volume is the voxels' up to the corners cut in-plane and
            // the half voxel beyond the end slices; with every k-th slice,
            // what the skipped slices held. Measured −0.06% at k = 1 (both
            // labels), −0.20% and −0.15% at k = 2, −0.99% and −0.30% at
            // k = 4: asserted within 0.2%, 0.4% and 1.5%.
            let tolerance = match every {
                1 => 0.002,
                2 => 0.004,
                _ => 0.015,
            };
            let voxels = count * voxel;
            assert!(
                (c.volume - voxels).abs() < tolerance * voxels,
                "label {label} every {every}: {} vs {voxels}",
                c.volume
            );
        }
    }
}
