//! Sharp features tagged from a dihedral-angle threshold, so that a mesh
//! with hard edges (a CAD part, a cube) keeps them under subdivision
//! without sharpening every edge by hand.
//!
//! * An interior edge (two faces running along it in opposite directions)
//!   is a feature when the angle between its faces' normals (Newell's
//!   method, so non-planar polygons have a well-defined normal) exceeds the
//!   threshold; it gets infinite sharpness. Boundary and non-manifold edges
//!   are left alone: the refiner makes them sharp anyway. Edges next to a
//!   face without a normal (zero area) are never features.
//! * A vertex gets infinite corner sharpness where three or more feature
//!   edges meet (OpenSubdiv's rules would treat it as a corner anyway; the
//!   tag makes that explicit for every scheme), and where exactly two meet
//!   and the feature line turns there by more than the threshold (the
//!   angle between one edge and the other's continuation), e.g. the corner
//!   of an L-shaped ridge, which the crease rule would otherwise round
//!   off. The end of a feature line (one feature edge, a dart) is not
//!   tagged: the dart rule lets the crease fade into the smooth surface.

use super::{Tags, INFINITELY_SHARP};
use crate::surface::SurfaceMesh;
use crate::vec3::{cross, dot, sub};
use crate::{Error, Result};

/// The feature creases and corners of `mesh` for a dihedral-angle
/// threshold in degrees (module documentation), creases ordered by their
/// (smaller, larger) vertex pair and corners by vertex. Errors
/// (`InvalidArgument`): a threshold that is not a number in [0, 180]; a
/// face that lists a vertex twice.
pub fn tag_features(mesh: &SurfaceMesh, angle_degrees: f64) -> Result<Tags> {
    if !(0.0..=180.0).contains(&angle_degrees) {
        return Err(Error::invalid(format!(
            "feature angle {angle_degrees} degrees: expected a number in [0, 180]"
        )));
    }
    mesh.reject_repeated_vertices("feature tagging")?;
    let p = mesh.positions();
    let normals: Vec<[f64; 3]> = mesh.faces().map(|f| newell(f, p)).collect();
    let edges = mesh.edges();
    let mut tags = Tags::default();
    let mut around: Vec<Vec<u32>> = vec![Vec::new(); mesh.num_vertices()];
    for e in 0..edges.len() {
        let uses = edges.uses(e);
        if uses.len() != 2 || uses[0].forward == uses[1].forward {
            continue;
        }
        let (a, b) = (normals[uses[0].face], normals[uses[1].face]);
        if a == [0.0; 3] || b == [0.0; 3] {
            continue;
        }
        if angle(a, b) > angle_degrees {
            let [v, w] = edges.edge(e);
            tags.creases.push(([v, w], INFINITELY_SHARP));
            around[v as usize].push(w);
            around[w as usize].push(v);
        }
    }
    for (v, ends) in around.iter().enumerate() {
        let corner = match ends.as_slice() {
            [a, b] => {
                let x = p[v];
                // The turn: 180° less the angle between the two edges.
                180.0 - angle(sub(p[*a as usize], x), sub(p[*b as usize], x)) > angle_degrees
            }
            ends => ends.len() >= 3,
        };
        if corner {
            tags.corners.push((v as u32, INFINITELY_SHARP));
        }
    }
    Ok(tags)
}

/// The angle between two non-zero vectors, in degrees (accurate near 0
/// and 180 as well).
fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let c = cross(a, b);
    dot(c, c).sqrt().atan2(dot(a, b)).to_degrees()
}

/// Newell's normal of a polygon (twice its vector area; zero when the
/// polygon has no area).
fn newell(face: &[u32], p: &[[f64; 3]]) -> [f64; 3] {
    let mut n = [0.0; 3];
    for (k, &i) in face.iter().enumerate() {
        let (a, b) = (p[i as usize], p[face[(k + 1) % face.len()] as usize]);
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdiv::{CatmarkOptions, Refiner};
    use crate::surface::shapes::cube;

    #[test]
    fn a_cube_keeps_every_edge_and_corner_and_stays_a_cube() {
        let c = cube();
        let tags = tag_features(&c, 30.0).unwrap();
        assert_eq!(tags.creases.len(), 12);
        assert!(tags.creases.iter().all(|&(_, s)| s == INFINITELY_SHARP));
        assert_eq!(
            tags.corners,
            (0..8).map(|v| (v, INFINITELY_SHARP)).collect::<Vec<_>>()
        );
        assert!(tags.holes.is_empty());
        // Catmull–Clark of the tagged cube is bilinear: level 2 is the
        // 5 × 5 grid of quarter steps on every face, exactly.
        let r = Refiner::catmark(
            8,
            c.offsets(),
            c.indices(),
            &tags,
            &CatmarkOptions::default(),
            2,
        )
        .unwrap();
        let s = r.surface(2, c.positions()).unwrap();
        assert_eq!(s.num_vertices(), 6 * 16 + 2);
        let mut seen: Vec<[i64; 3]> = s
            .positions()
            .iter()
            .map(|p| {
                let q = p.map(|x| 4.0 * x);
                assert!(q.iter().all(|x| x.fract() == 0.0), "{p:?}");
                assert!(q.iter().any(|&x| x == 0.0 || x == 4.0), "{p:?} is inside");
                q.map(|x| x as i64)
            })
            .collect();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), 98, "every grid point once");
        // At 90° and above nothing is a feature.
        assert_eq!(tag_features(&c, 90.0).unwrap(), Tags::default());
    }

    #[test]
    fn a_fine_sphere_has_no_features() {
        let (around, rings) = (48usize, 24usize);
        let tau = std::f64::consts::TAU;
        let mut positions = vec![[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
        for i in 1..rings {
            let t = std::f64::consts::PI * i as f64 / rings as f64;
            for j in 0..around {
                let a = tau * j as f64 / around as f64;
                positions.push([t.sin() * a.cos(), t.sin() * a.sin(), t.cos()]);
            }
        }
        let at = |i: usize, j: usize| (2 + (i - 1) * around + j % around) as u32;
        let mut faces: Vec<Vec<u32>> = Vec::new();
        for j in 0..around {
            faces.push(vec![0, at(1, j), at(1, j + 1)]);
            faces.push(vec![1, at(rings - 1, j + 1), at(rings - 1, j)]);
            for i in 1..rings - 1 {
                faces.push(vec![at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
            }
        }
        let sphere = SurfaceMesh::from_faces(positions, faces).unwrap();
        assert!(sphere.topology().is_closed() && sphere.topology().is_consistently_oriented());
        assert_eq!(tag_features(&sphere, 30.0).unwrap(), Tags::default());
        // Its dihedral angles are 7.5° at most, and none is 0.
        assert!(tag_features(&sphere, 7.6).unwrap().creases.is_empty());
        let all = tag_features(&sphere, 0.0).unwrap();
        assert_eq!(all.creases.len(), sphere.topology().edges);
    }

    #[test]
    fn a_feature_line_turning_sharply_gets_a_corner() {
        // A 2 × 2 grid of quads with the far corner lifted: the lifted quad
        // tilts by 35.26° (normal (−1, −1, 2)), so its two interior edges
        // are features meeting at right angles at vertex 4.
        let positions = (0..9)
            .map(|k| {
                [
                    (k % 3) as f64,
                    (k / 3) as f64,
                    if k == 8 { 1.0 } else { 0.0 },
                ]
            })
            .collect();
        let grid = SurfaceMesh::from_faces(
            positions,
            [[0, 1, 4, 3], [1, 2, 5, 4], [3, 4, 7, 6], [4, 5, 8, 7]],
        )
        .unwrap();
        let tags = tag_features(&grid, 30.0).unwrap();
        assert_eq!(
            tags.creases,
            vec![([4, 5], INFINITELY_SHARP), ([4, 7], INFINITELY_SHARP)]
        );
        assert_eq!(tags.corners, vec![(4, INFINITELY_SHARP)]);
        assert_eq!(tag_features(&grid, 35.0).unwrap().corners.len(), 1);
        assert_eq!(tag_features(&grid, 35.3).unwrap(), Tags::default());
    }

    #[test]
    fn thresholds_outside_0_to_180_degrees_are_refused() {
        for bad in [f64::NAN, -1.0, 180.5, f64::INFINITY] {
            let e = tag_features(&cube(), bad).unwrap_err();
            assert_eq!(e.kind, crate::ErrorKind::InvalidArgument);
            assert!(
                e.message.contains("expected a number in [0, 180]"),
                "{}",
                e.message
            );
        }
        assert_eq!(tag_features(&cube(), 180.0).unwrap(), Tags::default());
        assert_eq!(tag_features(&cube(), 0.0).unwrap().creases.len(), 12);
    }
}
