//! Marching cubes on regular grids: closed, edge-manifold, consistently
//! oriented surfaces for every level set inside the grid (random fields
//! full of ambiguous faces included), O(h²) convergence of a sphere's area
//! and volume, the genus of a torus, determinism across thread counts, and
//! the edge cases (missing samples, empty and tiny grids, bad arguments).

mod common;
use common::{mayavi_file, slope};

use tessera::contour::{marching_cubes, IsosurfaceOptions, Volume};
use tessera::grid::Grid;
use tessera::surface::SurfaceMesh;

/// A grid of `n` samples per axis over [−1, 1]³.
fn sampled(n: usize, f: impl Fn([f64; 3]) -> f64) -> Grid {
    let h = 2.0 / (n - 1) as f64;
    let mut v = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let p = [i, j, k].map(|c| -1.0 + h * c as f64);
                v.push(f(p) as f32);
            }
        }
    }
    Grid::new([n; 3], [-1.0; 3], [h; 3], v).unwrap()
}

fn norm(p: [f64; 3]) -> f64 {
    (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()
}

fn assert_closed(s: &SurfaceMesh, euler: i64) {
    let t = s.topology();
    assert!(t.is_edge_manifold(), "{t:?}");
    assert!(t.is_closed(), "{t:?}");
    assert!(t.is_consistently_oriented(), "{t:?}");
    assert_eq!(t.euler_characteristic(), euler, "{t:?}");
}

#[test]
fn sphere_converges_at_second_order() {
    // f = −|x| (inside above): a sphere of radius r at iso −r.
    let r: f64 = 0.71;
    let (mut hs, mut area_err, mut volume_err) = (vec![], vec![], vec![]);
    for n in [16, 32, 64] {
        let g = sampled(n, |p| -norm(p));
        let s = marching_cubes(&g, -r, &IsosurfaceOptions::default()).unwrap();
        assert_closed(&s, 2);
        // Vertices lie on the sphere up to the linear interpolation error,
        // and normals point outward.
        let h = 2.0 / (n - 1) as f64;
        for (p, nrm) in s.positions().iter().zip(s.normals().unwrap()) {
            assert!((norm(*p) - r).abs() < h * h, "{p:?}");
            let d = (p[0] * nrm[0] + p[1] * nrm[1] + p[2] * nrm[2]) / norm(*p);
            assert!(d > 0.99, "normal {nrm:?} at {p:?}");
        }
        hs.push(h);
        area_err.push((s.area() - 4.0 * std::f64::consts::PI * r * r).abs());
        volume_err.push((s.volume() - 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)).abs());
    }
    let (sa, sv) = (slope(&hs, &area_err), slope(&hs, &volume_err));
    assert!((sa - 2.0).abs() < 0.3, "area slope {sa}: {area_err:?}");
    assert!((sv - 2.0).abs() < 0.3, "volume slope {sv}: {volume_err:?}");
    assert!(area_err[2] / (4.0 * std::f64::consts::PI * r * r) < 2e-3);
}

#[test]
fn torus_has_genus_one() {
    let (big, small) = (0.6, 0.25);
    let g = sampled(40, |p| {
        let q = (p[0] * p[0] + p[1] * p[1]).sqrt() - big;
        -(q * q + p[2] * p[2]).sqrt()
    });
    let s = marching_cubes(&g, -small, &IsosurfaceOptions::default()).unwrap();
    assert_closed(&s, 0);
    let area = 4.0 * std::f64::consts::PI.powi(2) * big * small;
    assert!(
        (s.area() / area - 1.0).abs() < 0.01,
        "{} vs {area}",
        s.area()
    );
}

/// A small deterministic generator (SplitMix64).
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// Random samples inside, a below-iso border around them: every level set
/// is closed, whatever the ambiguities.
fn random_grid(n: usize, seed: u64, levels: Option<u32>) -> Grid {
    let mut state = seed;
    let mut v = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let border = [i, j, k].iter().any(|&c| c == 0 || c == n - 1);
                let x = splitmix(&mut state);
                let x = match levels {
                    Some(l) => (x * f64::from(l)).floor(),
                    None => x,
                };
                v.push(if border { -1.0 } else { x as f32 });
            }
        }
    }
    Grid::new([n; 3], [0.0; 3], [1.0; 3], v).unwrap()
}

#[test]
fn random_fields_give_watertight_manifold_oriented_surfaces() {
    for seed in 0..20 {
        let g = random_grid(12, seed, None);
        let s = marching_cubes(&g, 0.5, &IsosurfaceOptions::default()).unwrap();
        let t = s.topology();
        assert!(
            t.is_edge_manifold() && t.is_closed() && t.is_consistently_oriented(),
            "seed {seed}: {t:?}"
        );
        // The enclosed volume is positive (faces point out of the above
        // region) and below the volume of the grid's interior.
        assert!(s.volume() > 0.0 && s.volume() < 1000.0);
    }
    // Integer samples with iso on a sample value: crossings meet at grid
    // points, zero-area triangles appear, the topology stays sound.
    for seed in 0..20 {
        let g = random_grid(10, 100 + seed, Some(3));
        let s = marching_cubes(&g, 1.0, &IsosurfaceOptions::default()).unwrap();
        let t = s.topology();
        assert!(
            t.is_edge_manifold() && t.is_closed() && t.is_consistently_oriented(),
            "seed {seed}: {t:?}"
        );
    }
}

/// The triangles of a mesh as sorted position triples (bit patterns), for
/// comparing meshes whose vertex numbering differs.
fn triangle_set(s: &SurfaceMesh) -> Vec<[[u64; 3]; 3]> {
    let p = s.positions();
    let mut t: Vec<_> = (0..s.num_faces())
        .map(|f| {
            let v = s.face(f);
            let mut tri = [0, 1, 2].map(|c| p[v[c] as usize].map(f64::to_bits));
            // Rotate the smallest corner first: same triangle, same facing.
            let m = (0..3).min_by_key(|&c| tri[c]).unwrap();
            tri.rotate_left(m);
            tri
        })
        .collect();
    t.sort_unstable();
    t
}

/// Rows longer than a machine word, of lengths around multiples of 64, with
/// missing samples next to word boundaries: the same triangles as the
/// volume moved along x inside a wider grid (a different split of the rows
/// into words), one vertex per crossed edge, and watertight where no
/// sample is missing.
#[test]
fn long_rows_agree_with_shifted_copies() {
    let (ny, nz) = (7, 6);
    for (case, nx) in [63usize, 64, 65, 130].into_iter().enumerate() {
        let mut state = 40 + case as u64;
        let mut values: Vec<f32> = (0..nx * ny * nz)
            .map(|n| {
                let (i, j, k) = (n % nx, n / nx % ny, n / (nx * ny));
                let border =
                    i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1;
                if border {
                    -1.0
                } else {
                    splitmix(&mut state) as f32
                }
            })
            .collect();
        let closed = Grid::new([nx, ny, nz], [0.0; 3], [1.0; 3], values.clone()).unwrap();
        let t = marching_cubes(&closed, 0.5, &IsosurfaceOptions::default())
            .unwrap()
            .topology();
        assert!(
            t.is_closed() && t.is_edge_manifold() && t.is_consistently_oriented(),
            "nx {nx}: {t:?}"
        );
        for i in [62, 63, 64, 65].into_iter().filter(|&i| i + 1 < nx) {
            values[i + nx * (2 + ny * 3)] = f32::NAN;
        }
        let options = IsosurfaceOptions::default();
        let volume = Volume {
            dims: [nx, ny, nz],
            origin: [0.0; 3],
            spacing: [1.0; 3],
            values: &values,
        };
        let s = marching_cubes(volume, 0.5, &options).unwrap();
        // One vertex per crossed edge (both ends present, one above), on
        // that edge; the rest are centre vertices off the grid lines.
        let above = |n: usize| values[n] > 0.5;
        let present = |n: usize| values[n].is_finite();
        let dims = [nx, ny, nz];
        for (axis, step) in [1, nx, nx * ny].into_iter().enumerate() {
            let crossed = (0..values.len())
                .filter(|&n| {
                    let c = [n % nx, n / nx % ny, n / (nx * ny)];
                    c[axis] + 1 < dims[axis]
                        && present(n)
                        && present(n + step)
                        && above(n) != above(n + step)
                })
                .count();
            let on_edges = s
                .positions()
                .iter()
                .filter(|p| (0..3).all(|d| (d == axis) != (p[d].fract() == 0.0)))
                .count();
            assert_eq!(on_edges, crossed, "nx {nx} axis {axis}");
        }
        for shift in [1usize, 37] {
            let wide = nx + shift;
            let mut moved = vec![-1.0f32; wide * ny * nz];
            for (row, src) in values.chunks_exact(nx).enumerate() {
                moved[row * wide + shift..][..nx].copy_from_slice(src);
            }
            let m = marching_cubes(
                Volume {
                    dims: [wide, ny, nz],
                    origin: [-(shift as f64), 0.0, 0.0],
                    spacing: [1.0; 3],
                    values: &moved,
                },
                0.5,
                &options,
            )
            .unwrap();
            assert!(
                triangle_set(&m) == triangle_set(&s),
                "nx {nx} shift {shift}: {} against {} triangles",
                m.num_faces(),
                s.num_faces()
            );
        }
    }
}

#[test]
fn ambiguous_face_follows_the_decider() {
    // Two diagonal above corners on the face z = 0 of a 2×2×2 cell stack.
    // Joined (saddle above): one surface component; separated: two.
    let make = |centre: f32| {
        // 2×2×3 grid: values on layers k = 0 and 1 (the face between them
        // ambiguous on layer 1 too), below everywhere on layer 2.
        let layer = [2.0, -1.0, -1.0, 2.0];
        let mut v: Vec<f32> = layer.iter().map(|&x| x * centre).collect();
        v.extend(layer.iter().map(|&x| x * centre));
        v.extend([-1.0f32; 4]);
        Grid::new([2, 2, 3], [0.0; 3], [1.0; 3], v).unwrap()
    };
    let g = make(1.0);
    let s = marching_cubes(&g, 0.0, &IsosurfaceOptions::default()).unwrap();
    // Saddle of 2, −1, 2, −1 (cyclic): (4 − 1) / 6 > 0 → joined: the
    // corners (0,0) and (1,1) are connected, so each cell has one loop.
    let t = s.topology();
    assert!(
        t.is_edge_manifold() && t.is_consistently_oriented(),
        "{t:?}"
    );
    let joined_faces = s.num_faces();
    let v: Vec<f32> = [1.0, -2.0, -2.0, 1.0, 1.0, -2.0, -2.0, 1.0]
        .into_iter()
        .chain([-1.0; 4])
        .collect();
    let g = Grid::new([2, 2, 3], [0.0; 3], [1.0; 3], v).unwrap();
    let s = marching_cubes(&g, 0.0, &IsosurfaceOptions::default()).unwrap();
    let t = s.topology();
    assert!(
        t.is_edge_manifold() && t.is_consistently_oriented(),
        "{t:?}"
    );
    assert_ne!(s.num_faces(), joined_faces);
    // Separated: two quads through the lower cell layer and two triangles
    // closing them in the upper, i.e. two components.
    assert_eq!(s.num_faces(), 4 + 2);
}

#[test]
fn every_ambiguous_face_rule_is_watertight() {
    use tessera::contour::AmbiguousFaces;
    let mut faces = Vec::new();
    for rule in [
        AmbiguousFaces::Decider,
        AmbiguousFaces::JoinAbove,
        AmbiguousFaces::SeparateAbove,
    ] {
        let options = IsosurfaceOptions {
            ambiguous_faces: rule,
            ..Default::default()
        };
        let mut total = 0;
        for seed in 0..5 {
            let s = marching_cubes(&random_grid(10, 300 + seed, None), 0.5, &options).unwrap();
            let t = s.topology();
            assert!(
                t.is_edge_manifold() && t.is_closed() && t.is_consistently_oriented(),
                "{rule:?} seed {seed}: {t:?}"
            );
            total += s.num_faces();
        }
        faces.push(total);
    }
    // The rules connect differently: joining makes tunnels, separating
    // more components.
    assert!(faces[0] != faces[1] && faces[1] != faces[2], "{faces:?}");
}

#[test]
fn same_result_for_every_thread_count() {
    let g = random_grid(24, 7, None);
    let run = |threads| {
        tessera::parallel::set_num_threads(threads).unwrap();
        marching_cubes(&g, 0.5, &IsosurfaceOptions::default()).unwrap()
    };
    let one = run(1);
    let four = run(4);
    tessera::parallel::set_num_threads(0).unwrap();
    assert_eq!(one, four);
}

#[test]
fn fields_are_interpolated_and_normals_optional() {
    let g = sampled(12, |p| -norm(p));
    let x: Vec<f32> = (0..12 * 12 * 12)
        .map(|n| (-1.0 + 2.0 / 11.0 * (n % 12) as f64) as f32)
        .collect();
    let options = IsosurfaceOptions {
        normals: false,
        fields: &[("x", &x)],
        ..Default::default()
    };
    let s = marching_cubes(&g, -0.6, &options).unwrap();
    assert!(s.normals().is_none());
    let a = s.attribute("x").unwrap();
    for (p, v) in s.positions().iter().zip(&a.values) {
        // x is linear along x and constant along y and z: exact up to f32.
        assert!((p[0] - v).abs() < 1e-6, "{p:?} {v}");
    }
    let bad = IsosurfaceOptions {
        normals: true,
        fields: &[("short", &x[1..])],
        ..Default::default()
    };
    assert!(marching_cubes(&g, -0.6, &bad).is_err());
}

#[test]
fn missing_samples_skip_their_cells() {
    let n = 16;
    let g = sampled(n, |p| -norm(p));
    let mut values = g.values().to_vec();
    // A NaN sample on the sphere's path and an infinite one inside it.
    let at = |i: usize, j: usize, k: usize| i + n * (j + n * k);
    values[at(2, 8, 8)] = f32::NAN;
    values[at(8, 8, 8)] = f32::INFINITY;
    let volume = Volume {
        values: &values,
        ..Volume::from(&g)
    };
    let s = marching_cubes(volume, -0.71, &IsosurfaceOptions::default()).unwrap();
    let t = s.topology();
    assert!(
        t.is_edge_manifold() && t.is_consistently_oriented(),
        "{t:?}"
    );
    assert!(t.boundary_edges > 0, "the NaN cells leave a hole");
    assert!(s
        .normals()
        .unwrap()
        .iter()
        .all(|n| n.iter().all(|c| c.is_finite())));
    let full = marching_cubes(&g, -0.71, &IsosurfaceOptions::default()).unwrap();
    assert!(s.num_faces() < full.num_faces());
}

#[test]
fn empty_tiny_and_bad_input() {
    let g = sampled(8, |p| -norm(p));
    let o = IsosurfaceOptions::default();
    // Outside the range: empty, not an error.
    for iso in [-10.0, 10.0] {
        let s = marching_cubes(&g, iso, &o).unwrap();
        assert_eq!((s.num_vertices(), s.num_faces()), (0, 0));
    }
    // Tiny grids: no cells, an empty mesh.
    for dims in [[1, 1, 1], [5, 5, 1], [1, 4, 4]] {
        let n = dims.iter().product();
        let g = Grid::new(dims, [0.0; 3], [1.0; 3], (0..n).map(|x| x as f32).collect()).unwrap();
        let s = marching_cubes(&g, 0.5, &o).unwrap();
        assert_eq!((s.num_vertices(), s.num_faces()), (0, 0));
    }
    // A single cell with one corner above: one triangle facing away from it.
    let mut v = vec![0.0f32; 8];
    v[0] = 1.0;
    let one = Grid::new([2, 2, 2], [0.0; 3], [1.0; 3], v).unwrap();
    let s = marching_cubes(&one, 0.5, &o).unwrap();
    assert_eq!((s.num_vertices(), s.num_faces()), (3, 1));
    assert!(s.volume() > 0.0);
    // Bad arguments.
    assert!(marching_cubes(&g, f64::NAN, &o).is_err());
    let short = Volume {
        values: &g.values()[1..],
        ..Volume::from(&g)
    };
    assert!(marching_cubes(short, 0.0, &o).is_err());
    let zero = Volume {
        dims: [0, 8, 8],
        ..Volume::from(&g)
    };
    assert!(marching_cubes(zero, 0.0, &o).is_err());
}

#[test]
fn real_ct_heart_is_watertight_inside_the_grid() {
    let Some(p) = mayavi_file("/usr/share/doc/mayavi2/examples/mayavi/data/heart.vtk") else {
        return;
    };
    let g = tessera::io::read_grid(&p).unwrap();
    let [nx, ny, nz] = g.dims();
    let hi = [nx, ny, nz].map(|n| (n - 1) as f64);
    // Integer levels hit u8 samples exactly (zero-area triangles around
    // them); the half-integer one does not.
    for iso in [60.0, 128.0, 127.5] {
        let s = marching_cubes(&g, iso, &IsosurfaceOptions::default()).unwrap();
        let t = s.topology();
        assert!(
            t.is_edge_manifold() && t.is_consistently_oriented(),
            "{iso}: {t:?}"
        );
        assert!(s.num_faces() > 1000 && s.volume() > 0.0, "{iso}");
        // Every open edge lies on a face of the grid box (in index units).
        let edges = s.edges();
        for e in 0..edges.len() {
            if edges.uses(e).len() == 1 {
                let [a, b] = edges.edge(e).map(|v| {
                    let p = s.positions()[v as usize];
                    [
                        p[0] / g.spacing()[0],
                        p[1] / g.spacing()[1],
                        p[2] / g.spacing()[2],
                    ]
                });
                let on_box = (0..3).any(|d| {
                    [0.0, hi[d]]
                        .iter()
                        .any(|&w| (a[d] - w).abs() < 1e-9 && (b[d] - w).abs() < 1e-9)
                });
                assert!(on_box, "{iso}: open edge {a:?}-{b:?} inside the grid");
            }
        }
    }
}

/// One cell whose corner c (numbered as in the case table: offset
/// (c & 1 ^ c >> 1 & 1, c >> 1 & 1, c >> 2)) has the sample `values[c]`.
fn cell(values: [f32; 8]) -> Grid {
    let mut v = [0.0; 8];
    for (c, &x) in values.iter().enumerate() {
        v[(c & 1 ^ c >> 1 & 1) + 2 * (c >> 1 & 1) + 4 * (c >> 2)] = x;
    }
    Grid::new([2; 3], [0.0; 3], [1.0; 3], v.to_vec()).unwrap()
}

/// Cell edges as corner pairs, the case table's numbering.
const CELL_EDGES: [(usize, usize); 12] = [
    (0, 1),
    (3, 2),
    (4, 5),
    (7, 6),
    (0, 3),
    (1, 2),
    (4, 7),
    (5, 6),
    (0, 4),
    (1, 5),
    (3, 7),
    (2, 6),
];

/// The midpoint of cell edge `e` of the unit cell.
fn edge_midpoint(e: usize) -> [f64; 3] {
    let corner = |c: usize| [c & 1 ^ c >> 1 & 1, c >> 1 & 1, c >> 2].map(|x| x as f64);
    let (a, b) = CELL_EDGES[e];
    let (p, q) = (corner(a), corner(b));
    [0, 1, 2].map(|d| 0.5 * (p[d] + q[d]))
}

fn vtk_options() -> IsosurfaceOptions<'static> {
    IsosurfaceOptions {
        normals: false,
        ambiguous_faces: tessera::contour::AmbiguousFaces::Vtk,
        ..Default::default()
    }
}

/// Single cells (corners above 1, below 0, iso 0.5) give the triangles
/// vtkFlyingEdges3D gives for them, with its winding (listed as VTK 9.1
/// emits them, cell edges per corner): cases with one, two and three
/// ambiguous faces, their complements, and a tunnel (126).
#[test]
fn vtk_mode_gives_vtks_triangles_for_single_cells() {
    let vtk: [(usize, &[[usize; 3]]); 10] = [
        (1, &[[0, 4, 8]]),
        (5, &[[0, 4, 8], [5, 11, 1]]),
        (23, &[[1, 9, 11], [1, 6, 9], [1, 4, 6], [6, 2, 9]]),
        (60, &[[9, 8, 7], [8, 6, 7], [11, 4, 5], [11, 10, 4]]),
        (105, &[[0, 1, 8], [1, 10, 8], [2, 11, 9], [2, 3, 11]]),
        (126, &[[6, 0, 8], [6, 3, 0], [4, 0, 10], [10, 0, 3]]),
        (129, &[[4, 8, 0], [10, 3, 6]]),
        (150, &[[2, 8, 10], [2, 10, 3], [0, 9, 1], [1, 9, 11]]),
        (232, &[[1, 11, 9], [1, 9, 6], [1, 6, 4], [6, 9, 2]]),
        (250, &[[1, 8, 4], [1, 11, 8], [0, 8, 5], [5, 8, 11]]),
    ];
    let mut differs = 0;
    for (case, triangles) in vtk {
        let g = cell(std::array::from_fn(|c| (case >> c & 1) as f32));
        let s = marching_cubes(&g, 0.5, &vtk_options()).unwrap();
        let n = triangles.len();
        let expected = SurfaceMesh::from_parts(
            triangles
                .iter()
                .flatten()
                .map(|&e| edge_midpoint(e))
                .collect(),
            (0..=n).map(|t| 3 * t).collect(),
            (0..3 * n as u32).collect(),
        )
        .unwrap();
        assert_eq!(triangle_set(&s), triangle_set(&expected), "case {case}");
        // The same loops as separating the above corners, some split by
        // other diagonals.
        let separate = IsosurfaceOptions {
            ambiguous_faces: tessera::contour::AmbiguousFaces::SeparateAbove,
            ..vtk_options()
        };
        let other = marching_cubes(&g, 0.5, &separate).unwrap();
        assert_eq!(other.num_faces(), s.num_faces(), "case {case}");
        differs += usize::from(triangle_set(&other) != triangle_set(&s));
    }
    assert!(
        differs > 0,
        "VTK's diagonals differ from Tessera's somewhere"
    );
}

/// VTK counts a sample equal to iso as inside: a lone corner at iso gives
/// vtkFlyingEdges3D's zero-area triangle at that corner, and a corner at
/// iso among above corners gives nothing; the default rule (> iso) does
/// the opposite.
#[test]
fn vtk_mode_counts_a_sample_at_iso_as_inside() {
    let lone = cell([0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let among = cell([0.5, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]);
    let vtk = marching_cubes(&lone, 0.5, &vtk_options()).unwrap();
    assert_eq!(vtk.num_faces(), 1);
    assert!(vtk.positions().iter().all(|p| *p == [0.0; 3]));
    assert_eq!(
        marching_cubes(&among, 0.5, &vtk_options())
            .unwrap()
            .num_faces(),
        0
    );
    let default = IsosurfaceOptions {
        normals: false,
        ..Default::default()
    };
    assert_eq!(marching_cubes(&lone, 0.5, &default).unwrap().num_faces(), 0);
    let cut = marching_cubes(&among, 0.5, &default).unwrap();
    assert_eq!(cut.num_faces(), 1);
    assert!(cut.positions().iter().all(|p| *p == [0.0; 3]));
}

/// On random fields VTK's mode has the vertices of separating the above
/// corners and the same loops, each of k crossings split into k − 2
/// triangles (separate-above needs no centre vertex there either); only the
/// diagonals differ. On these fields VTK's diagonals never meet across a
/// face, so its surface is closed, edge-manifold and oriented too (not a
/// guarantee: the table does not coordinate diagonals between cells).
#[test]
fn vtk_mode_has_the_loops_of_separate_above() {
    let separate = IsosurfaceOptions {
        ambiguous_faces: tessera::contour::AmbiguousFaces::SeparateAbove,
        ..vtk_options()
    };
    for seed in 0..10 {
        let g = random_grid(12, 500 + seed, None);
        let v = marching_cubes(&g, 0.5, &vtk_options()).unwrap();
        let s = marching_cubes(&g, 0.5, &separate).unwrap();
        assert_eq!(s.positions(), v.positions(), "seed {seed}");
        assert_eq!(s.num_faces(), v.num_faces(), "seed {seed}");
        assert_ne!(triangle_set(&s), triangle_set(&v), "seed {seed}");
        let t = v.topology();
        assert!(
            t.is_closed() && t.is_consistently_oriented(),
            "seed {seed}: {t:?}"
        );
    }
}

/// Marching cubes reports its two passes (increasing fractions ending at 1),
/// gives the same surface with a callback as without, and stops with
/// `Cancelled` when asked.
#[test]
fn marching_cubes_reports_progress_and_can_be_cancelled() {
    let g = sampled(40, |p| 0.7 - norm(p));
    let options = IsosurfaceOptions::default();
    let with = common::check_progress(|p| {
        tessera::contour::marching_cubes_with_progress(&g, 0.0, &options, p)
    });
    let without = marching_cubes(&g, 0.0, &options).unwrap();
    assert_eq!(with.positions(), without.positions());
    assert_eq!(with.triangles(), without.triangles());
    // A grid without cells reports its end too.
    let flat = Grid::new([4, 4, 1], [0.0; 3], [1.0; 3], vec![0.0; 16]).unwrap();
    common::check_progress(|p| {
        tessera::contour::marching_cubes_with_progress(&flat, 0.0, &options, p)
    });
}
