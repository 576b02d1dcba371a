//! Shape quality of tetrahedra: signed volume, radius ratio, radius–edge
//! ratio and dihedral angles, per tet and as mesh statistics.
//!
//! All measures but the volume are independent of orientation, translation
//! and scale (positions are rescaled by a power of two first, so scaling by a
//! power of two changes them not even in the last bit).
//!
//! Relation to VTK 9.1 (`vtkMeshQuality`, Verdict's `v_tet_*`):
//! * VTK's tet `RadiusRatio` is R/(3r), the reciprocal of
//!   [`TetQuality::radius_ratio`]; for |V| below `DBL_MIN` VTK returns 1e30
//!   where we give 0.
//! * VTK's tet `MinAngle` takes the angles between 4 face normals of fixed
//!   orientation, 2 of which point inwards and 2 outwards; on edges 0–2 and
//!   1–3 it therefore measures 180° minus the dihedral angle. It agrees with
//!   [`TetQuality::min_dihedral`] only when the smallest dihedral angle is not
//!   on one of those edges (or their supplements are not smaller).
//! * VTK 9.1 has no maximum dihedral angle for tets (`MaxAngle` is for
//!   triangles and quads only).
//! * VTK's tet `AspectRatio` (longest edge / (2√6·inradius), 1 for the
//!   regular tet) is not computed here.

use rayon::prelude::*;

use crate::{parallel, Error, Result};

use crate::vec3::{cross, dot, sub, Vec3};
fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// Quality measures of one tet.
///
/// A degenerate tet (a determinant that rounds to exactly 0, or two
/// coincident vertices) has
/// `radius_ratio` 0, `radius_edge_ratio` +∞ and dihedral angles of 0° or
/// 180° each (0° where a face has collapsed to a segment or a point); no
/// measure is ever NaN for finite input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TetQuality {
    /// Signed volume det[x1−x0, x2−x0, x3−x0] / 6, world units cubed, its
    /// sign exact. Right to rounding wherever it is a normal double; ±∞ when
    /// it overflows doubles (tets with edges beyond about 1e102), a
    /// subnormal or ±0 when it underflows (edges below about 1e-102): never
    /// a number of another magnitude.
    pub volume: f64,
    /// 3·inradius / circumradius, in [0, 1]: 1 for the regular tet.
    pub radius_ratio: f64,
    /// Circumradius / shortest edge, ≥ √6/4 ≈ 0.6124 (the regular tet).
    pub radius_edge_ratio: f64,
    /// Smallest of the 6 interior dihedral angles, degrees.
    pub min_dihedral: f64,
    /// Largest of the 6 interior dihedral angles, degrees.
    pub max_dihedral: f64,
}

impl TetQuality {
    /// The measures in field order, as [`QualityStats`] lists them.
    fn measures(&self) -> [f64; 5] {
        [
            self.volume,
            self.radius_ratio,
            self.radius_edge_ratio,
            self.min_dihedral,
            self.max_dihedral,
        ]
    }
}

/// The 6 edges (i, j) of a tet with the other two vertices (k, l).
const EDGES: [[usize; 4]; 6] = [
    [0, 1, 2, 3],
    [0, 2, 1, 3],
    [0, 3, 1, 2],
    [1, 2, 0, 3],
    [1, 3, 0, 2],
    [2, 3, 0, 1],
];

/// Quality of the tet with vertices `p` (finite positions, world units).
pub fn tet_quality(p: &[Vec3; 4]) -> TetQuality {
    // The exact predicate's sign (a plain determinant can come out ≤ 0 for
    // a valid tet whose coordinates span many magnitudes) with the magnitude
    // from rescaled edges, in world units at any scale.
    let volume = crate::tet::mesh::signed_volume(p);
    // Vertices relative to p[0], rescaled by a power of two: q[0] is the origin.
    let ([a, b, c], _) = crate::tet::mesh::scaled_edges(p);
    let q: [Vec3; 4] = [[0.0; 3], a, b, c];
    let det = dot(a, cross(b, c));

    let mut min_dihedral = f64::INFINITY;
    let mut max_dihedral = 0.0f64;
    let mut shortest = f64::INFINITY;
    for [i, j, k, l] in EDGES {
        let e = sub(q[j], q[i]);
        let (u, v) = (sub(q[k], q[i]), sub(q[l], q[i]));
        // The normals e×u and e×v of the two faces at the edge enclose the
        // interior angle; |(e×u)×(e×v)| = |det[e, u, v]|·|e|.
        let len = norm(e);
        // `+ 0.0` turns a −0 cosine (collapsed faces) into +0, so atan2 gives 0°.
        let cosine = dot(cross(e, u), cross(e, v)) + 0.0;
        let theta = (det.abs() * len).atan2(cosine).to_degrees();
        min_dihedral = min_dihedral.min(theta);
        max_dihedral = max_dihedral.max(theta);
        shortest = shortest.min(len);
    }

    let (radius_ratio, radius_edge_ratio) = if det == 0.0 || shortest == 0.0 {
        (0.0, f64::INFINITY)
    } else {
        // Circumcentre relative to q[0] is n / (2·det).
        let (ab, bc, ca) = (cross(a, b), cross(b, c), cross(c, a));
        let n: Vec3 =
            std::array::from_fn(|i| dot(a, a) * bc[i] + dot(b, b) * ca[i] + dot(c, c) * ab[i]);
        let circumradius = norm(n) / (2.0 * det.abs());
        // Twice the total face area.
        let area2 = norm(ab) + norm(bc) + norm(ca) + norm(cross(sub(b, a), sub(c, a)));
        let inradius = det.abs() / area2;
        (3.0 * inradius / circumradius, circumradius / shortest)
    };
    TetQuality {
        volume,
        radius_ratio,
        radius_edge_ratio,
        min_dihedral,
        max_dihedral,
    }
}

/// Minimum, maximum, sum and mean of one measure over a mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    pub min: f64,
    pub max: f64,
    /// Sum over the tets (for the volume: the total signed volume).
    pub sum: f64,
    /// `sum / count`; NaN for an empty mesh.
    pub mean: f64,
}

impl Stats {
    const EMPTY: Stats = Stats {
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
        sum: 0.0,
        mean: f64::NAN,
    };

    fn add(&mut self, x: f64) {
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        self.sum += x;
    }

    fn merge(&mut self, o: &Stats) {
        self.min = self.min.min(o.min);
        self.max = self.max.max(o.max);
        self.sum += o.sum;
    }
}

/// Statistics of every [`TetQuality`] measure over a mesh. An empty mesh has
/// `count` 0, min +∞, max −∞, sum 0 and mean NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QualityStats {
    pub count: usize,
    pub volume: Stats,
    pub radius_ratio: Stats,
    pub radius_edge_ratio: Stats,
    pub min_dihedral: Stats,
    pub max_dihedral: Stats,
}

impl QualityStats {
    const EMPTY: QualityStats = QualityStats {
        count: 0,
        volume: Stats::EMPTY,
        radius_ratio: Stats::EMPTY,
        radius_edge_ratio: Stats::EMPTY,
        min_dihedral: Stats::EMPTY,
        max_dihedral: Stats::EMPTY,
    };

    fn stats(&self) -> [Stats; 5] {
        [
            self.volume,
            self.radius_ratio,
            self.radius_edge_ratio,
            self.min_dihedral,
            self.max_dihedral,
        ]
    }

    fn stats_mut(&mut self) -> [&mut Stats; 5] {
        [
            &mut self.volume,
            &mut self.radius_ratio,
            &mut self.radius_edge_ratio,
            &mut self.min_dihedral,
            &mut self.max_dihedral,
        ]
    }

    fn add(&mut self, q: &TetQuality) {
        self.count += 1;
        for (s, x) in self.stats_mut().into_iter().zip(q.measures()) {
            s.add(x);
        }
    }

    fn merge(&mut self, o: &QualityStats) {
        self.count += o.count;
        for (s, t) in self.stats_mut().into_iter().zip(o.stats()) {
            s.merge(&t);
        }
    }
}

/// Tets per chunk of the parallel reduction: a fixed size, so the summation
/// order, and the result, do not depend on the thread count.
const CHUNK: usize = 4096;

fn corners(points: &[Vec3], t: &[u32; 4]) -> [Vec3; 4] {
    t.map(|v| points[v as usize])
}

/// Quality statistics of the tets `tets` (valid indices into `points`),
/// computed in parallel on Tessera's pool; bit for bit the same result for
/// any thread count. Errors: `Internal` if the pool cannot be built.
pub fn quality_stats(points: &[Vec3], tets: &[[u32; 4]]) -> Result<QualityStats> {
    let partials: Vec<QualityStats> = parallel::install(|| {
        tets.par_chunks(CHUNK)
            .map(|chunk| {
                let mut acc = QualityStats::EMPTY;
                for t in chunk {
                    acc.add(&tet_quality(&corners(points, t)));
                }
                acc
            })
            .collect()
    })?;
    let mut total = QualityStats::EMPTY;
    for p in &partials {
        total.merge(p);
    }
    if total.count > 0 {
        let n = total.count as f64;
        for s in total.stats_mut() {
            s.mean = s.sum / n;
        }
    }
    Ok(total)
}

/// The quality of every tet of `tets` (valid indices into `points`), in
/// order, computed in parallel. Errors: `OutOfMemory`, `Internal`.
pub fn qualities(points: &[Vec3], tets: &[[u32; 4]]) -> Result<Vec<TetQuality>> {
    let mut out = Vec::new();
    out.try_reserve_exact(tets.len()).map_err(|_| {
        Error::out_of_memory(format!(
            "cannot allocate the quality of {} tets",
            tets.len()
        ))
    })?;
    parallel::install(|| {
        out.par_extend(tets.par_iter().map(|t| tet_quality(&corners(points, t))))
    })?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// |a − b| ≤ rel·max(|b|, 1).
    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1.0)
    }

    fn assert_close(q: &TetQuality, want: &TetQuality, rel: f64) {
        for (a, b) in q.measures().into_iter().zip(want.measures()) {
            assert!(close(a, b, rel), "{q:?}\n  vs {want:?}");
        }
    }

    /// A regular tet with exactly representable vertices (edge 2√2).
    const REGULAR: [Vec3; 4] = [
        [1.0, 1.0, 1.0],
        [-1.0, 1.0, -1.0],
        [1.0, -1.0, -1.0],
        [-1.0, -1.0, 1.0],
    ];

    #[test]
    fn regular_tet() {
        // det = 16; every dihedral angle is acos(1/3); R = √6/4 · edge.
        let dihedral = (1.0f64 / 3.0).acos().to_degrees();
        let want = TetQuality {
            volume: 16.0 / 6.0,
            radius_ratio: 1.0,
            radius_edge_ratio: 6f64.sqrt() / 4.0,
            min_dihedral: dihedral,
            max_dihedral: dihedral,
        };
        assert_close(&tet_quality(&REGULAR), &want, 1e-14);
    }

    #[test]
    fn right_corner_tet() {
        // (0, e1, e2, e3): V = 1/6; R = √3/2 (half the cube diagonal);
        // faces 3·½ + √3/2, so r = 3V/A = 1/(3 + √3) and 3r/R = √3 − 1;
        // shortest edge 1. Dihedral angles: 90° at the 3 edges through the
        // origin; at the others, between a coordinate plane and the face
        // x + y + z = 1: acos(1/√3) ≈ 54.7356°, which is the minimum.
        let p = [[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let want = TetQuality {
            volume: 1.0 / 6.0,
            radius_ratio: 3f64.sqrt() - 1.0,
            radius_edge_ratio: 3f64.sqrt() / 2.0,
            min_dihedral: (1.0 / 3f64.sqrt()).acos().to_degrees(),
            max_dihedral: 90.0,
        };
        assert_close(&tet_quality(&p), &want, 1e-14);
    }

    #[test]
    fn sliver() {
        // Four points near the unit circle, alternately raised and lowered by
        // ε: circumcentre at the origin, R = √(1 + ε²); shortest edge
        // √(2 + 4ε²); V = 4ε/3 and 4 faces of area √(1 + 4ε²). Dihedral
        // angles: 180° − 2·atan(2ε) at the edges 0–1 and 2–3,
        // atan(2ε·√(2 + 4ε²)) at the 4 others.
        for eps in [1e-2, 1e-4, 1e-7] {
            let p = [
                [1.0, 0.0, eps],
                [-1.0, 0.0, eps],
                [0.0, 1.0, -eps],
                [0.0, -1.0, -eps],
            ];
            let e2 = eps * eps;
            let want = TetQuality {
                volume: 4.0 * eps / 3.0,
                radius_ratio: 3.0 * eps / ((1.0 + 4.0 * e2) * (1.0 + e2)).sqrt(),
                radius_edge_ratio: ((1.0 + e2) / (2.0 + 4.0 * e2)).sqrt(),
                min_dihedral: (2.0 * eps * (2.0 + 4.0 * e2).sqrt()).atan().to_degrees(),
                max_dihedral: 180.0 - 2.0 * (2.0 * eps).atan().to_degrees(),
            };
            let q = tet_quality(&p);
            // The volume cancels 1 ± ε: relative error ~1e-16/ε.
            assert!(close(q.volume, want.volume, 1e-15 / eps));
            assert_close(
                &TetQuality {
                    volume: want.volume,
                    ..q
                },
                &want,
                1e-9,
            );
            // A sliver: radius ratio → 0 while the radius–edge ratio stays good.
            assert!(q.radius_ratio < 4.0 * eps && q.radius_edge_ratio < 0.71);
        }
    }

    #[test]
    fn needle() {
        // Equilateral base of circumradius 1 (edge √3) in z = 0, apex at
        // height h above its centre: R = (h² + 1)/(2h); the base edges have
        // the dihedral angle atan(2h) (inradius ½), the long edges → 60°.
        let h = 1000.0;
        let s = 3f64.sqrt() / 2.0;
        let p = [
            [1.0, 0.0, 0.0],
            [-0.5, s, 0.0],
            [-0.5, -s, 0.0],
            [0.0, 0.0, h],
        ];
        let q = tet_quality(&p);
        assert!(close(q.volume, 3.0 * s / 2.0 * h / 3.0, 1e-14));
        assert!(close(
            q.radius_edge_ratio,
            (h * h + 1.0) / (2.0 * h * 3f64.sqrt()),
            1e-13
        ));
        assert!(close(q.max_dihedral, (2.0 * h).atan().to_degrees(), 1e-13));
        assert!((q.min_dihedral - 60.0).abs() < 1e-4, "{q:?}");
        // A needle: bad radius ratio, large radius–edge ratio, fair angles.
        assert!(q.radius_ratio < 0.01 && q.radius_edge_ratio > 250.0);
    }

    #[test]
    fn smallest_angle_on_an_edge_vtk_measures_as_supplement() {
        // The dihedral angle at edge 0–2 (along y) is the angle between
        // (10, 0) and (5, 0.3) in the xz plane. VTK 9.1's TetMinAngle gives
        // 63.445° here: it takes 180° − θ on the edges 0–2 and 1–3.
        let p = [[0.0; 3], [10.0, 0.0, 0.0], [0.0, 0.3, 0.0], [5.0, 0.0, 0.3]];
        let q = tet_quality(&p);
        assert!(close(q.min_dihedral, 0.06f64.atan().to_degrees(), 1e-14));
    }

    #[test]
    fn invariant_under_similarity_and_orientation() {
        let p = [
            [0.1, 0.2, -0.3],
            [1.3, 0.1, 0.2],
            [0.4, 1.1, 0.5],
            [0.2, 0.3, 0.9],
        ];
        let q = tet_quality(&p);
        assert!(q.volume > 0.0);
        // Scaling by a power of two changes nothing but the volume, exactly.
        let scaled = tet_quality(&p.map(|v| v.map(|x| x * 1024.0)));
        assert_eq!(
            scaled,
            TetQuality {
                volume: q.volume * 1024f64.powi(3),
                ..q
            }
        );
        // Another scale and a translation change the last bits only.
        let moved = p.map(|v| [3.7 * v[0] + 1e3, 3.7 * v[1] - 2e3, 3.7 * v[2] + 5e2]);
        let m = tet_quality(&moved);
        let want = TetQuality {
            volume: q.volume * 3.7f64.powi(3),
            ..q
        };
        assert_close(&m, &want, 1e-11);
        // Swapping two vertices negates the volume only.
        let swapped = tet_quality(&[p[1], p[0], p[2], p[3]]);
        assert_close(
            &swapped,
            &TetQuality {
                volume: -q.volume,
                ..q
            },
            1e-14,
        );
    }

    #[test]
    fn degenerate_tets_give_limits_not_nan() {
        let cases: [([Vec3; 4], f64, f64); 4] = [
            // Flat square: the diagonals are folded (180°), the sides flat (0°).
            (
                [[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]],
                0.0,
                180.0,
            ),
            // Collinear: every face is a segment.
            (
                [[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 0.0, 0.0]],
                0.0,
                0.0,
            ),
            // Two coincident vertices of an otherwise fine tet: the faces
            // through both collapse (0°), the two others coincide (0°).
            (
                [[0.0; 3], [0.0; 3], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                0.0,
                0.0,
            ),
            // A single point.
            ([[2.5; 3]; 4], 0.0, 0.0),
        ];
        for (p, min_dihedral, max_dihedral) in cases {
            let want = TetQuality {
                volume: 0.0,
                radius_ratio: 0.0,
                radius_edge_ratio: f64::INFINITY,
                min_dihedral,
                max_dihedral,
            };
            assert_eq!(tet_quality(&p), want, "{p:?}");
        }
    }

    /// `n` tets of random shape over random points.
    fn random_mesh(n: usize) -> (Vec<Vec3>, Vec<[u32; 4]>) {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) as usize
        };
        let points = (0..1000)
            .map(|_| std::array::from_fn(|_| (next() % 10_000) as f64 / 1e3))
            .collect();
        let tets = (0..n)
            .map(|_| std::array::from_fn(|_| (next() % 1000) as u32))
            .collect();
        (points, tets)
    }

    #[test]
    fn stats_match_the_per_tet_values() {
        let (points, tets) = random_mesh(3 * CHUNK + 17);
        let all = qualities(&points, &tets).unwrap();
        for (q, t) in all.iter().zip(&tets) {
            assert_eq!(*q, tet_quality(&corners(&points, t)));
        }
        let s = quality_stats(&points, &tets).unwrap();
        assert_eq!(s.count, tets.len());
        let n = tets.len() as f64;
        for (m, stats) in s.stats().into_iter().enumerate() {
            let v: Vec<f64> = all.iter().map(|q| q.measures()[m]).collect();
            assert_eq!(stats.min, v.iter().copied().fold(f64::INFINITY, f64::min));
            assert_eq!(
                stats.max,
                v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            );
            // Only the summation order differs from the sequential sum.
            // (Degenerate tets make the radius–edge sum +∞.)
            let sum: f64 = v.iter().sum();
            let scale: f64 = v.iter().map(|x| x.abs()).sum();
            assert!(stats.sum == sum || (stats.sum - sum).abs() <= 1e-12 * scale);
            assert_eq!(stats.mean, stats.sum / n);
        }
        assert!(s.volume.min < 0.0 && s.volume.max > 0.0);
        assert!(s.radius_ratio.max <= 1.0 && s.max_dihedral.max <= 180.0);
    }

    #[test]
    fn stats_are_bit_identical_for_any_thread_count() {
        let (points, tets) = random_mesh(10 * CHUNK + 5);
        let run = |threads| {
            parallel::set_num_threads(threads).unwrap();
            quality_stats(&points, &tets).unwrap()
        };
        let (one, three) = (run(1), run(3));
        parallel::set_num_threads(0).unwrap();
        let bits = |s: &QualityStats| {
            s.stats()
                .map(|m| [m.min, m.max, m.sum, m.mean].map(f64::to_bits))
        };
        assert_eq!(bits(&one), bits(&three));
    }

    #[test]
    fn empty_mesh_stats() {
        let s = quality_stats(&[], &[]).unwrap();
        assert_eq!(s.count, 0);
        assert!(s.volume.min == f64::INFINITY && s.volume.max == f64::NEG_INFINITY);
        assert!(s.volume.sum == 0.0 && s.volume.mean.is_nan());
        assert!(qualities(&[], &[]).unwrap().is_empty());
    }
}
