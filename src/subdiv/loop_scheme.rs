//! Loop values of one level from the previous level's, with OpenSubdiv's
//! Loop rules (`Sdc::Scheme<SCHEME_LOOP>`, docs/opensubdiv-rules.md §2):
//! smooth / sharp / semi-sharp edge points (3/8 on the ends and 1/8 on the
//! vertex opposite the edge in each of its two triangles), smooth (dart) /
//! crease / corner vertex points with the transitional blend when
//! sharpness runs out. The rules for sharpness are Catmark's (shared in
//! `crease.rs`); the masks are applied straight from the parent's
//! topology, in parallel, in OpenSubdiv's order of accumulation.

use rayon::prelude::*;

use super::catmark::{add, group, Interpolate, Step, Values};

use super::vertex_point::{edge_is_crease, semi_sharp, vertex_point, Star};

/// The smooth vertex weights β(n) of Loop's scheme: the weight of each of
/// the n neighbours of an interior vertex (the vertex keeps 1 − n·β).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LoopWeights {
    /// Loop's original β(n) = (5/8 − (3/8 + ¼ cos 2π/n)²)/n, as OpenSubdiv,
    /// CGAL and VTK use it (1/16 at n = 6).
    #[default]
    Loop,
    /// Warren's simpler β(n) = 3/(8n) for n > 3 and 3/16 for n ≤ 3 (equal
    /// to Loop's at n = 3 and 6).
    Warren,
}

impl LoopWeights {
    /// The (neighbour, vertex) weights of the smooth mask at valence `n`,
    /// computed as OpenSubdiv computes them for [`LoopWeights::Loop`].
    pub(crate) fn smooth(self, n: usize) -> (f64, f64) {
        if n == 6 {
            return (0.0625, 0.625);
        }
        let dn = n as f64;
        let e = match self {
            LoopWeights::Loop => {
                let inv = 1.0 / dn;
                let beta = 0.25 * (std::f64::consts::PI * 2.0 * inv).cos() + 0.375;
                (0.625 - beta * beta) * inv
            }
            LoopWeights::Warren if n <= 3 => 0.1875,
            LoopWeights::Warren => 3.0 / (8.0 * dn),
        };
        (e, 1.0 - e * dn)
    }
}

/// Smooth masks up to this valence are computed once per step.
const TABLE: usize = 32;

/// Loop: vertex children, then edge points.
impl Interpolate for LoopWeights {
    fn interpolate_n<const C: usize>(self, step: &Step, src: &[f64], dst: &mut [f64], c: usize) {
        let weights = self;
        let &Step { parent, rings, .. } = step;
        let c = if C == 0 { c } else { C };
        let nv = parent.num_vertices();
        let src = Values::<C>::new(src, c);
        let at = |v: u32| src.at(v);
        let (vdst, edst) = dst.split_at_mut(nv * c);
        const MIN: usize = 512;
        let table: Vec<(f64, f64)> = (0..TABLE).map(|n| weights.smooth(n)).collect();
        let smooth_weights = |n: usize| match table.get(n) {
            Some(&w) => w,
            None => weights.smooth(n),
        };

        // An edge point with weight vw on the ends and fw on each face's
        // opposite corner, and a smooth vertex point with weight w, in
        // OpenSubdiv's order of accumulation.
        let edge_mask = |o: &mut [f64], a: u32, b: u32, faces: &[u32], vw: f64, fw: f64| {
            add::<C>(o, vw, at(a));
            add::<C>(o, vw, at(b));
            for &f in faces {
                // All faces are triangles: face f's corners are 3f … 3f + 2.
                // The corner that is neither end: the corners' sum less the
                // ends (no search, no branch to mispredict).
                let t = &parent.faces.items[3 * f as usize..][..3];
                let opposite = t[0]
                    .wrapping_add(t[1])
                    .wrapping_add(t[2])
                    .wrapping_sub(a)
                    .wrapping_sub(b);
                add::<C>(o, fw, at(opposite));
            }
        };
        let smooth_vertex = |o: &mut [f64], v: u32, far: &[u32], w: f64| {
            // OpenSubdiv takes the valence from the face count, which under
            // the smooth rule (an interior manifold vertex) is the edge count.
            let (ew, vw) = smooth_weights(far.len());
            for &x in far {
                add::<C>(o, w * ew, at(x));
            }
            add::<C>(o, w * vw, at(v));
        };
        edst.par_chunks_mut(c)
            .enumerate()
            .with_min_len(MIN)
            .for_each(|(e, o)| {
                let o = group::<C>(o);
                let [a, b] = parent.edges[e];
                let faces = parent.edge_faces.row(e);
                o.fill(0.0);
                if !rings.sharp {
                    // No sharpness anywhere: two faces at every edge, and no
                    // tag to read.
                    edge_mask(o, a, b, faces, 0.375, 0.125);
                    return;
                }
                if edge_is_crease(step, e) {
                    add::<C>(o, 0.5, at(a));
                    add::<C>(o, 0.5, at(b));
                    return;
                }
                let fw = match faces.len() {
                    2 => 0.125,
                    n => 0.125 * 2.0 / n as f64,
                };
                let (vw, fw) = semi_sharp(parent.edge_sharpness[e], (0.375, fw));
                edge_mask(o, a, b, faces, vw, fw);
            });

        vdst.par_chunks_mut(c)
            .enumerate()
            .with_min_len(MIN)
            .for_each(|(v, o)| {
                let o = group::<C>(o);
                let star = Star::new(parent, rings, v);
                if star.far.is_empty() {
                    o.copy_from_slice(at(v as u32));
                    return;
                }
                o.fill(0.0);
                if !rings.sharp {
                    // No sharpness anywhere: every vertex takes the smooth rule.
                    smooth_vertex(o, v as u32, star.far, 1.0);
                    return;
                }
                vertex_point::<C>(o, step, &star, at, |o, w| {
                    smooth_vertex(o, v as u32, star.far, w)
                });
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// β(n) by hand: 3/16 at n = 3 under both; Loop's at n = 4 is
    /// (5/8 − (3/8)²)/4 = 31/256, Warren's 3/32; 1/16 at n = 6 under both.
    #[test]
    fn smooth_weights_by_hand() {
        let close = |a: f64, b: f64| (a - b).abs() < 1e-15;
        for w in [LoopWeights::Loop, LoopWeights::Warren] {
            let (e, v) = w.smooth(3);
            assert!(close(e, 3.0 / 16.0) && close(v, 7.0 / 16.0), "{w:?}");
            assert_eq!(w.smooth(6), (1.0 / 16.0, 5.0 / 8.0));
        }
        assert!(close(LoopWeights::Loop.smooth(4).0, 31.0 / 256.0));
        assert!(close(LoopWeights::Warren.smooth(4).0, 3.0 / 32.0));
        assert!(close(LoopWeights::Warren.smooth(7).0, 3.0 / 56.0));
    }
}
