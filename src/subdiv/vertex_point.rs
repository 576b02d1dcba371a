//! What the Catmull–Clark and Loop masks share (OpenSubdiv's Sdc): the
//! crease rule of an edge point, and a vertex point's rules, its crease
//! (3/4, 1/8, 1/8) and corner masks, and the blend of the parent and child
//! masks when the rule changes; only the smooth vertex mask is the
//! scheme's own.

use super::catmark::{add, Step};
use super::crease::{rule, vertex_rules, Rule, VertexRules};
use super::topology::{Level, VertexRings, INFINITELY_SHARP};

/// Whether the point of parent edge `e` of `step` takes the crease mask:
/// its child vertex (new, so of sharpness 0) is a crease vertex on the
/// child level (Far's edge rule); otherwise it blends the smooth mask by
/// [`semi_sharp`]. The child edges' sharpness is read only for a semi-sharp
/// edge, so smooth edges touch no child-level tags.
#[inline(always)]
pub(crate) fn edge_is_crease(step: &Step, e: usize) -> bool {
    let s = step.parent.edge_sharpness[e];
    s > 0.0
        && (s >= INFINITELY_SHARP || {
            let sharp = |v: u32| usize::from(step.half_sharpness(e as u32, v) > 0.0);
            let [a, b] = step.parent.edges[e];
            rule(0.0, sharp(a) + sharp(b)) == Rule::Crease
        })
}

/// The end and face weights `(vw, fw)` of a smooth edge mask blended with
/// the crease mask (½ on each end) by the edge's sharpness `s`, which for
/// Chaikin creasing may exceed 1.
#[inline(always)]
pub(crate) fn semi_sharp(s: f32, (vw, fw): (f64, f64)) -> (f64, f64) {
    if s > 0.0 {
        let p = f64::from(s);
        (p * 0.5 + (1.0 - p) * vw, fw * (1.0 - p))
    } else {
        (vw, fw)
    }
}

/// A parent vertex as its masks see it.
pub(crate) struct Star<'a> {
    pub v: usize,
    pub edges: &'a [u32],
    /// The far end of each edge.
    pub far: &'a [u32],
}

impl<'a> Star<'a> {
    pub(crate) fn new(parent: &'a Level, rings: &'a VertexRings, v: usize) -> Self {
        let o = &parent.vertex_edges.offsets;
        let r = o[v] as usize..o[v + 1] as usize;
        Star {
            v,
            edges: &parent.vertex_edges.items[r.clone()],
            far: &rings.far[r],
        }
    }
}

/// Adds the point of `step`'s parent vertex `star.v` to `o` (zeroed):
/// `smooth(o, w)` adds the scheme's smooth mask with weight w; `at(x)`
/// gives a parent vertex's values.
pub(crate) fn vertex_point<'s, const C: usize>(
    o: &mut [f64],
    step: &Step,
    star: &Star,
    at: impl Fn(u32) -> &'s [f64],
    mut smooth: impl FnMut(&mut [f64], f64),
) {
    let (parent, v) = (step.parent, star.v);
    // The sharpness of the child of incident edge `e` next to the vertex.
    let half = |e: u32| step.half_sharpness(e, v as u32);
    let cvs = step.child_vertex_sharpness[v];
    let rules = match step.rings.smooth[v] {
        true => VertexRules {
            parent: Rule::Smooth,
            child: Rule::Smooth,
            parent_weight: 1.0,
        },
        false => vertex_rules(parent, cvs, v, half),
    };
    let mut apply = |o: &mut [f64], r: Rule, w: f64, sharp: &dyn Fn(u32) -> bool| match r {
        Rule::Smooth => smooth(o, w),
        Rule::Crease => {
            for (_, &x) in star.edges.iter().zip(star.far).filter(|(&e, _)| sharp(e)) {
                add::<C>(o, w * 0.125, at(x));
            }
            add::<C>(o, w * 0.75, at(v as u32));
        }
        Rule::Corner => add::<C>(o, w, at(v as u32)),
    };
    let parent_sharp = |e: u32| parent.edge_sharpness[e as usize] > 0.0;
    if rules.parent_weight == 1.0 {
        apply(o, rules.parent, 1.0, &parent_sharp);
    } else {
        let child_sharp = |e: u32| half(e) > 0.0;
        apply(o, rules.child, 1.0 - rules.parent_weight, &child_sharp);
        apply(o, rules.parent, rules.parent_weight, &parent_sharp);
    }
}
