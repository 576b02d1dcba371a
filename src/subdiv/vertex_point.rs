//! What the Catmull–Clark and Loop masks share (OpenSubdiv's Sdc): the
//! crease rule of an edge point, and a vertex point's rules, its crease
//! (3/4, 1/8, 1/8) and corner masks, and the blend of the parent and child
//! masks when the rule changes; only the smooth vertex mask is the
//! scheme's own.

use super::catmark::add;
use super::crease::{rule, vertex_rules, Rule, VertexRules};
use super::topology::{Level, VertexRings, INFINITELY_SHARP};

/// Whether the point of an edge of sharpness `s` takes the crease mask:
/// its child vertex is a crease vertex on the child level (Far's edge
/// rule); otherwise it blends the smooth mask with weight s, which for
/// Chaikin creasing may exceed 1. `child()` gives the child vertex's
/// sharpness and its two child edges' sharpness; it is read only for a
/// semi-sharp edge, so smooth edges touch no child-level tags.
pub(crate) fn edge_is_crease(s: f32, child: impl FnOnce() -> (f32, f32, f32)) -> bool {
    s > 0.0
        && (s >= INFINITELY_SHARP || {
            let (cvs, h0, h1) = child();
            rule(cvs, usize::from(h0 > 0.0) + usize::from(h1 > 0.0)) == Rule::Crease
        })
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

/// Adds vertex `star.v`'s point to `o` (zeroed): `smooth(o, w)` adds the
/// scheme's smooth mask with weight w; `half(e)` is the sharpness of the
/// child of incident edge `e` next to the vertex, `cvs` the child vertex's
/// sharpness; `at(x)` gives a parent vertex's values.
#[allow(clippy::too_many_arguments)]
pub(crate) fn vertex_point<'s, const C: usize>(
    o: &mut [f64],
    parent: &Level,
    smooth_vertex: bool,
    star: &Star,
    cvs: f32,
    half: impl Fn(u32) -> f32,
    at: impl Fn(u32) -> &'s [f64],
    mut smooth: impl FnMut(&mut [f64], f64),
) {
    let v = star.v;
    let rules = match smooth_vertex {
        true => VertexRules {
            parent: Rule::Smooth,
            child: Rule::Smooth,
            parent_weight: 1.0,
        },
        false => vertex_rules(parent, cvs, v, &half),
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
