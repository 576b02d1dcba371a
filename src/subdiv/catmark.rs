//! Catmull–Clark values of one level from the previous level's, with
//! OpenSubdiv's Catmark rules (docs/opensubdiv-rules.md §1): face points,
//! smooth / sharp / semi-sharp edge points, smooth (dart) / crease / corner
//! vertex points with the transitional blend when sharpness runs out, and
//! the optional smooth-triangle edge weights. The masks are applied
//! straight from the topology of the two levels (edge and vertex points
//! reuse the face points just made), in parallel, in OpenSubdiv's order of
//! accumulation; the child level's sharpness decides the child rules, so
//! uniform and Chaikin creasing share one code path.

use rayon::prelude::*;

use super::topology::{Level, VertexRings};

/// How triangles refine: OpenSubdiv's `TRI_SUB_CATMARK` (the plain rules)
/// or `TRI_SUB_SMOOTH` (modified edge weights next to triangles, for a
/// smoother surface over triangles).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TriangleRule {
    #[default]
    Catmark,
    Smooth,
}

use super::vertex_point::{edge_is_crease, semi_sharp, vertex_point, Star};

/// How many items ahead the passes prefetch the values they will gather:
/// interpolation is bound by the latency of these scattered reads.
pub(crate) const AHEAD: usize = 16;

/// Asks the CPU to bring `x`'s cache line in (a no-op off x86-64).
#[inline(always)]
pub(crate) fn prefetch<T>(x: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: prefetching is a hint; it never faults, even on bad addresses.
    #[allow(unused_unsafe)]
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
            (x as *const T).cast::<i8>(),
        );
    }
}

/// `o += w · p`, component by component; `C` components (`C = 0`: as
/// many as `o` has), so that common counts compile to straight-line code.
#[inline(always)]
pub(crate) fn add<const C: usize>(o: &mut [f64], w: f64, p: &[f64]) {
    match (<&mut [f64; C]>::try_from(&mut *o), <&[f64; C]>::try_from(p)) {
        (Ok(o), Ok(p)) if C > 0 => {
            for i in 0..C {
                o[i] += w * p[i];
            }
        }
        _ => {
            for (o, &p) in o.iter_mut().zip(p) {
                *o += w * p;
            }
        }
    }
}

/// Per-vertex values, `c` components each, with the count a constant when
/// `C > 0`: the passes run in closures that rayon calls out of line, and a
/// count read from their captures would make every index a multiply and
/// every clear a `memset` call.
#[derive(Clone, Copy)]
pub(crate) struct Values<'a, const C: usize> {
    data: &'a [f64],
    c: usize,
}

impl<'a, const C: usize> Values<'a, C> {
    pub(crate) fn new(data: &'a [f64], c: usize) -> Self {
        Values { data, c }
    }

    /// The number of components.
    #[inline(always)]
    pub(crate) fn width(&self) -> usize {
        if C == 0 {
            self.c
        } else {
            C
        }
    }

    /// The values of vertex `v`.
    #[inline(always)]
    pub(crate) fn at(&self, v: u32) -> &'a [f64] {
        let c = self.width();
        &self.data[v as usize * c..][..c]
    }

    /// Asks for vertex `v`'s values ahead of their use.
    #[inline(always)]
    pub(crate) fn prefetch(&self, v: u32) {
        if let Some(x) = self.data.get(v as usize * self.width()) {
            prefetch(x);
        }
    }
}

/// One output group as a slice of constant length when `C > 0`.
#[inline(always)]
pub(crate) fn group<const C: usize>(o: &mut [f64]) -> &mut [f64] {
    match C {
        0 => o,
        _ => &mut o[..C],
    }
}

/// One refinement step (Catmark or Loop) as interpolation sees it: the
/// parent level, its vertex rings, and the child level's sharpness.
pub(crate) struct Step<'a> {
    pub parent: &'a Level,
    pub rings: &'a VertexRings,
    /// Of the halves of each parent edge (towards its first, then its
    /// second vertex); the child edges inside the faces are smooth.
    pub child_half_sharpness: &'a [f32],
    /// Of the vertex children; the new vertices have none.
    pub child_vertex_sharpness: &'a [f32],
}

impl Step<'_> {
    /// The sharpness of the child of parent edge `e` next to its end `v`.
    #[inline]
    pub(crate) fn half_sharpness(&self, e: u32, v: u32) -> f32 {
        let i = usize::from(self.parent.edges[e as usize][0] != v);
        self.child_half_sharpness[2 * e as usize + i]
    }
}

/// A scheme's rule ([`TriangleRule`], [`LoopWeights`]) interpolating values
/// from a parent level to its child.
///
/// [`LoopWeights`]: super::LoopWeights
pub(crate) trait Interpolate: Copy {
    /// [`Interpolate::interpolate`] for `C` components (`C = 0`: `c`
    /// components).
    fn interpolate_n<const C: usize>(self, step: &Step, src: &[f64], dst: &mut [f64], c: usize);

    /// Makes the child values `dst` (one group of `c` values per child
    /// vertex, in the child level's order) of one step from the parent
    /// values `src`.
    fn interpolate(self, step: &Step, src: &[f64], dst: &mut [f64], c: usize) {
        // Common component counts get their own code with the count constant.
        match c {
            1 => self.interpolate_n::<1>(step, src, dst, c),
            2 => self.interpolate_n::<2>(step, src, dst, c),
            3 => self.interpolate_n::<3>(step, src, dst, c),
            4 => self.interpolate_n::<4>(step, src, dst, c),
            _ => self.interpolate_n::<0>(step, src, dst, c),
        }
    }
}

/// Catmull–Clark: vertex children, face points, edge points.
impl Interpolate for TriangleRule {
    fn interpolate_n<const C: usize>(self, step: &Step, src: &[f64], dst: &mut [f64], c: usize) {
        let triangles = self;
        let &Step { parent, rings, .. } = step;
        let c = if C == 0 { c } else { C };
        let (nv, nf, ne) = parent.sizes();
        let src = Values::<C>::new(src, c);
        let at = |v: u32| src.at(v);
        let (vdst, rest) = dst.split_at_mut(nv * c);
        let (fdst, edst) = rest.split_at_mut(nf * c);
        const MIN: usize = 512;

        fdst.par_chunks_mut(c)
            .enumerate()
            .with_min_len(MIN)
            .for_each(|(f, o)| {
                if let Some(ahead) = (f + AHEAD < nf).then(|| parent.face(f + AHEAD)) {
                    for &v in ahead {
                        src.prefetch(v);
                    }
                }
                let o = group::<C>(o);
                let face = parent.face(f);
                let w = 1.0 / face.len() as f64;
                o.fill(0.0);
                for &v in face {
                    add::<C>(o, w, at(v));
                }
            });
        let fdst = Values::<C>::new(fdst, c);
        let face_point = |f: u32| fdst.at(f);

        edst.par_chunks_mut(c)
            .enumerate()
            .with_min_len(MIN)
            .for_each(|(e, o)| {
                if e + AHEAD < ne {
                    let [a, b] = parent.edges[e + AHEAD];
                    src.prefetch(a);
                    src.prefetch(b);
                    for &f in parent.edge_faces.row(e + AHEAD) {
                        fdst.prefetch(f);
                    }
                }
                let o = group::<C>(o);
                let [a, b] = parent.edges[e];
                let faces = parent.edge_faces.row(e);
                o.fill(0.0);
                if edge_is_crease(step, e) {
                    add::<C>(o, 0.5, at(a));
                    add::<C>(o, 0.5, at(b));
                    return;
                }
                let smooth = match (triangles, faces) {
                    (TriangleRule::Smooth, &[f0, f1])
                        if parent.face(f0 as usize).len() == 3
                            || parent.face(f1 as usize).len() == 3 =>
                    {
                        let wf = |f: u32| match parent.face(f as usize).len() {
                            3 => 0.470,
                            _ => 0.25,
                        };
                        let fw = 0.5 * (wf(f0) + wf(f1));
                        (0.5 * (1.0 - 2.0 * fw), fw)
                    }
                    _ => (0.25, 0.5 / faces.len().max(1) as f64),
                };
                let (vw, fw) = semi_sharp(parent.edge_sharpness[e], smooth);
                add::<C>(o, vw, at(a));
                add::<C>(o, vw, at(b));
                for &f in faces {
                    add::<C>(o, fw, face_point(f));
                }
            });

        vdst.par_chunks_mut(c)
            .enumerate()
            .with_min_len(MIN)
            .for_each(|(v, o)| {
                if v + AHEAD < nv {
                    let vo = &parent.vertex_edges.offsets;
                    for &x in &rings.far[vo[v + AHEAD] as usize..vo[v + AHEAD + 1] as usize] {
                        src.prefetch(x);
                    }
                    for &f in parent.vertex_faces.row(v + AHEAD) {
                        fdst.prefetch(f);
                    }
                }
                let o = group::<C>(o);
                let edges = parent.vertex_edges.row(v);
                let faces = parent.vertex_faces.row(v);
                if faces.is_empty() {
                    o.copy_from_slice(at(v as u32));
                    return;
                }
                let star = Star::new(parent, rings, v);
                o.fill(0.0);
                vertex_point::<C>(o, step, &star, at, |o, w| {
                    let n = edges.len() as f64;
                    let (ew, vw) = (w / (n * n), w * (n - 2.0) / n);
                    for &f in faces {
                        add::<C>(o, ew, face_point(f));
                    }
                    for &x in star.far {
                        add::<C>(o, ew, at(x));
                    }
                    add::<C>(o, vw, at(v as u32));
                });
            });
    }
}
