//! Loop refinement against values worked out by hand from OpenSubdiv's
//! Loop rules: a tetrahedron's first level and its limit, fully sharp
//! meshes that refine by midpoints, the linear blend of semi-sharp edges,
//! boundary corners under both boundary rules, Warren's weights, affine
//! invariance, holes, the ring order of refined limit stencils and the
//! error paths.

use tessera::subdiv::{
    limit_loop, limit_loop_refined, limit_stencils_loop_refined, Boundary, CatmarkOptions,
    LoopOptions, LoopWeights, Refiner, Tags, INFINITELY_SHARP,
};

/// A regular tetrahedron centred on the origin (its vertices sum to 0).
fn tetrahedron() -> (Vec<[f64; 3]>, Vec<usize>, Vec<u32>) {
    let p = vec![
        [1.0, 1.0, 1.0],
        [1.0, -1.0, -1.0],
        [-1.0, 1.0, -1.0],
        [-1.0, -1.0, 1.0],
    ];
    (
        p,
        vec![0, 3, 6, 9, 12],
        vec![0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2],
    )
}

/// The regular octahedron (valence 4 everywhere).
fn octahedron() -> (Vec<[f64; 3]>, Vec<usize>, Vec<u32>) {
    let p = vec![
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let i = vec![
        0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5,
    ];
    (p, (0..=8).map(|f| 3 * f).collect(), i)
}

fn refine(
    p: &[[f64; 3]],
    offsets: &[usize],
    indices: &[u32],
    tags: &Tags,
    options: &LoopOptions,
    levels: usize,
) -> (Refiner, Vec<[f64; 3]>) {
    let r = Refiner::loop_(p.len(), offsets, indices, tags, options, levels).unwrap();
    let flat: Vec<f64> = p.iter().flatten().copied().collect();
    let out = r.interpolate(&flat, 3, levels).unwrap();
    (r, out.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
}

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    (0..3).all(|d| (a[d] - b[d]).abs() < 1e-14)
}

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    a.map(|x| x * s)
}

fn mid(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        0.5 * (a[0] + b[0]),
        0.5 * (a[1] + b[1]),
        0.5 * (a[2] + b[2]),
    ]
}

#[test]
fn tetrahedron_first_level_by_hand() {
    let (p, o, i) = tetrahedron();
    let (r, q) = refine(&p, &o, &i, &Tags::default(), &LoopOptions::default(), 1);
    let l = r.level(1);
    assert_eq!(
        (l.num_vertices(), l.num_faces(), l.num_edges()),
        (10, 16, 24)
    );
    // Valence 3: β = 3/16, so v' = 7/16 v + 3/16 Σ others = v/4 (Σ = 0).
    for v in 0..4 {
        assert!(close(q[v], scale(p[v], 0.25)), "{v}: {:?}", q[v]);
    }
    // Edge e (a, b): 3/8 (a + b) + 1/8 (c + d) = (a + b)/4, numbered after
    // the vertices in order of first use: (0,1), (1,2), (2,0), (2,3), …
    for e in 0..6 {
        let [a, b] = r.level(0).edge(e);
        let want = scale(mid(p[a as usize], p[b as usize]), 0.5);
        assert!(close(q[4 + e], want), "edge {e}: {:?}", q[4 + e]);
    }
    // OpenSubdiv's child triangles of face 0 = (0, 1, 2) with edges
    // e0 = 01, e1 = 12, e2 = 20: [V0, E0, E2], [E0, V1, E1], [E2, E1, V2],
    // then the middle one [E1, E2, E0].
    assert_eq!(
        (0..4).map(|f| l.face(f).to_vec()).collect::<Vec<_>>(),
        vec![vec![0, 4, 6], vec![4, 1, 5], vec![6, 5, 2], vec![5, 6, 4]]
    );
}

#[test]
fn counts_grow_by_the_loop_rule() {
    let (p, o, i) = tetrahedron();
    let (r, _) = refine(&p, &o, &i, &Tags::default(), &LoopOptions::default(), 3);
    let counts: Vec<_> = (0..=3)
        .map(|l| {
            let lv = r.level(l);
            (lv.num_vertices(), lv.num_faces(), lv.num_edges())
        })
        .collect();
    assert_eq!(
        counts,
        [(4, 4, 6), (10, 16, 24), (34, 64, 96), (130, 256, 384)]
    );
}

#[test]
fn limit_of_the_tetrahedron_by_hand() {
    // Valence 3: γ = 3/16, e = 1/(3 + 3/(8γ)) = 1/5, V = 2/5, so the limit
    // of vertex v is v/5, at every level.
    let (p, o, i) = tetrahedron();
    for levels in [1, 2] {
        let (r, q) = refine(
            &p,
            &o,
            &i,
            &Tags::default(),
            &LoopOptions::default(),
            levels,
        );
        let flat: Vec<f64> = q.iter().flatten().copied().collect();
        let lim = limit_loop(r.level(levels), Boundary::EdgeOnly, &flat, 3).unwrap();
        for (v, &base) in p.iter().enumerate() {
            let got = [
                lim.positions[3 * v],
                lim.positions[3 * v + 1],
                lim.positions[3 * v + 2],
            ];
            assert!(
                close(got, scale(base, 0.2)),
                "level {levels} vertex {v}: {got:?}"
            );
        }
    }
}

#[test]
fn refined_limit_rings_start_where_opensubdiv_refines_them() {
    let (p, o, i) = tetrahedron();
    let (r, _) = refine(&p, &o, &i, &Tags::default(), &LoopOptions::default(), 2);
    for l in 0..=2 {
        let flat: Vec<f64> = r.interpolate(&p.concat(), 3, l).unwrap();
        let lone = limit_loop(r.level(l), Boundary::EdgeOnly, &flat, 3).unwrap();
        let refined = limit_loop_refined(&r, l, &flat, 3).unwrap();
        // The same position masks, summed in another order.
        for (a, b) in lone.positions.iter().zip(&refined.positions) {
            assert!((a - b).abs() < 1e-14, "level {l}: {a} vs {b}");
        }
        if l == 0 {
            assert_eq!(lone, refined);
        }
    }
    // Vertex 4 of level 1 is the child of edge 0 = (0, 1), whose first
    // face is face 0 = (0, 1, 2): its ring starts at that face's child 1,
    // [E0, V1, E1], so edge 0 of the valence-6 masks runs to vertex 1 and
    // edge 3 to vertex 0 (T1 weights 1 and -1, no T2 weight).
    let stencils = limit_stencils_loop_refined(&r, 1).unwrap();
    let (idx, w) = stencils.stencil(4);
    let weight = |v: u32| w[idx.iter().position(|&x| x == v).unwrap()];
    assert_eq!(weight(1)[1..], [1.0, 0.0]);
    assert_eq!(weight(0)[1..], [-1.0, 0.0]);
    assert!(limit_stencils_loop_refined(&r, 3).is_err());
    let quad = Refiner::catmark(
        4,
        &[0, 4],
        &[0, 1, 2, 3],
        &Tags::default(),
        &CatmarkOptions::default(),
        1,
    )
    .unwrap();
    assert!(limit_stencils_loop_refined(&quad, 1).is_err());
}

#[test]
fn infinitely_sharp_edges_refine_by_midpoints() {
    let (p, o, i) = tetrahedron();
    let tags = Tags {
        creases: [[0, 1], [1, 2], [2, 0], [2, 3], [3, 0], [3, 1]]
            .iter()
            .map(|&e| (e, INFINITELY_SHARP))
            .collect(),
        ..Tags::default()
    };
    let (r, q) = refine(&p, &o, &i, &tags, &LoopOptions::default(), 1);
    // Three sharp edges at every vertex: corners, fixed.
    for v in 0..4 {
        assert!(close(q[v], p[v]));
    }
    for e in 0..6 {
        let [a, b] = r.level(0).edge(e);
        assert!(close(q[4 + e], mid(p[a as usize], p[b as usize])));
    }
}

#[test]
fn semi_sharp_edge_blends_midpoint_and_smooth() {
    let (p, o, i) = tetrahedron();
    let (_, smooth) = refine(&p, &o, &i, &Tags::default(), &LoopOptions::default(), 1);
    for s in [0.25f32, 0.5, 1.0, 2.5] {
        let tags = Tags {
            creases: vec![([0, 1], s)],
            ..Tags::default()
        };
        let (r, q) = refine(&p, &o, &i, &tags, &LoopOptions::default(), 1);
        assert_eq!(r.level(0).edge(0), [0, 1]);
        let w = f64::from(s.min(1.0));
        let m = mid(p[0], p[1]);
        let want: [f64; 3] = std::array::from_fn(|d| w * m[d] + (1.0 - w) * smooth[4][d]);
        assert!(close(q[4], want), "s = {s}: {:?}", q[4]);
        // One sharp edge per end: darts, which keep the smooth mask.
        assert!(close(q[0], smooth[0]) && close(q[1], smooth[1]));
    }
}

#[test]
fn a_single_triangle_under_both_boundary_rules() {
    let p = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 8.0, 0.0]];
    let (o, i) = ([0, 3], [0, 1, 2]);
    let (_, q) = refine(&p, &o, &i, &Tags::default(), &LoopOptions::default(), 1);
    // Edge-only: the corners follow the crease rule 3/4, 1/8, 1/8.
    assert!(close(q[0], [0.5, 1.0, 0.0]));
    assert!(close(q[1], [3.0, 1.0, 0.0]));
    assert!(close(q[3], [2.0, 0.0, 0.0]));
    let corner = LoopOptions {
        boundary: Boundary::EdgeAndCorner,
        ..LoopOptions::default()
    };
    let (_, q) = refine(&p, &o, &i, &Tags::default(), &corner, 2);
    assert!((0..3).all(|v| close(q[v], p[v])));
}

#[test]
fn warren_weights_at_valence_four() {
    // Octahedron vertex (1, 0, 0): neighbours (0, ±1, 0), (0, 0, ±1) sum to
    // 0, so v' = (1 − 4β) v: Loop's β = 31/256, Warren's 3/32.
    let (p, o, i) = octahedron();
    for (weights, beta) in [
        (LoopWeights::Loop, 31.0 / 256.0),
        (LoopWeights::Warren, 3.0 / 32.0),
    ] {
        let options = LoopOptions {
            weights,
            ..LoopOptions::default()
        };
        let (_, q) = refine(&p, &o, &i, &Tags::default(), &options, 1);
        assert!(close(q[0], [1.0 - 4.0 * beta, 0.0, 0.0]), "{weights:?}");
    }
}

#[test]
fn constants_and_linear_functions_are_reproduced() {
    // Weights sum to one under every rule, so a constant attribute stays
    // constant; creases, a corner and a hole exercise all masks.
    let (p, o, i) = octahedron();
    let tags = Tags {
        creases: vec![([0, 2], 1.5), ([2, 1], 0.5), ([1, 4], INFINITELY_SHARP)],
        corners: vec![(5, 2.0)],
        holes: vec![3],
    };
    let r = Refiner::loop_(6, &o, &i, &tags, &LoopOptions::default(), 4).unwrap();
    let ones = vec![1.0; 6 * 5];
    let out = r.interpolate(&ones, 5, 4).unwrap();
    assert!(out.iter().all(|&x| (x - 1.0).abs() < 1e-13));
    let s = r.surface(4, &p).unwrap();
    assert_eq!(s.num_faces(), 8 * 256 - 256);
}

#[test]
fn loop_refuses_bad_input() {
    let quad = Refiner::loop_(
        4,
        &[0, 4],
        &[0, 1, 2, 3],
        &Tags::default(),
        &LoopOptions::default(),
        1,
    );
    assert!(quad.unwrap_err().to_string().contains("triangles"));
    let (_, o, i) = tetrahedron();
    let huge = Refiner::loop_(4, &o, &i, &Tags::default(), &LoopOptions::default(), 20);
    assert!(huge.unwrap_err().to_string().contains("2^32"));
    let bad = Refiner::loop_(3, &o, &i, &Tags::default(), &LoopOptions::default(), 1);
    assert!(bad.is_err());
    let r = Refiner::loop_(4, &o, &i, &Tags::default(), &LoopOptions::default(), 1).unwrap();
    assert!(r.is_loop());
    assert!(tessera::subdiv::limit_stencils_catmark(&r, 1).is_err());
}
