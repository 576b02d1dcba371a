//! Sharpness and vertex rules shared by the schemes (OpenSubdiv's
//! `Sdc::Crease`): uniform and Chaikin decay of crease sharpness, the
//! smooth / crease / corner classification of a vertex on the parent and
//! the child level, and the fractional weight that blends the two masks
//! when a vertex's rule changes. Sharpness arithmetic is f32, as there.

use super::topology::{Level, INFINITELY_SHARP};

/// How semi-sharp creases lose sharpness from one level to the next
/// (OpenSubdiv's `Sdc::Options::CreasingMethod`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Creasing {
    /// Every child edge has its parent's sharpness minus one.
    #[default]
    Uniform,
    /// Chaikin's rule: at each end, the child edge's sharpness is ¾ its own
    /// plus ¼ the average of the other semi-sharp edges there, minus one,
    /// so sharpness varies smoothly along a crease chain.
    Chaikin,
}

/// The sharpness of a child edge or vertex under uniform decay
/// (`SubdivideUniformSharpness`; vertices decay this way under both
/// methods).
pub(crate) fn decay(s: f32) -> f32 {
    match s {
        s if s >= INFINITELY_SHARP => INFINITELY_SHARP,
        s if s > 1.0 => s - 1.0,
        _ => 0.0,
    }
}

/// The child sharpness of edge `e` next to its end `v`
/// (`SubdivideEdgeSharpnessAtVertex`).
pub(crate) fn child_edge_sharpness(parent: &Level, creasing: Creasing, e: u32, v: u32) -> f32 {
    let s = parent.edge_sharpness[e as usize];
    let edges = parent.vertex_edges.row(v as usize);
    if creasing == Creasing::Uniform || edges.len() < 2 || s <= 0.0 || s >= INFINITELY_SHARP {
        return decay(s);
    }
    let (mut sum, mut count) = (0.0f32, 0u32);
    for &x in edges {
        let t = parent.edge_sharpness[x as usize];
        if t > 0.0 && t < INFINITELY_SHARP {
            sum += t;
            count += 1;
        }
    }
    let blended = if count > 1 {
        ((sum - s) / (count - 1) as f32) * 0.25 + s * 0.75
    } else {
        s
    };
    (blended - 1.0).max(0.0)
}

/// A vertex rule (`Sdc::Crease::Rule`), dart folded into smooth (they
/// share a mask).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Rule {
    Smooth,
    Crease,
    Corner,
}

/// The rule of a vertex with `vertex_sharpness` and `sharp_edges`
/// incident edges of sharpness > 0.
pub(crate) fn rule(vertex_sharpness: f32, sharp_edges: usize) -> Rule {
    match (vertex_sharpness > 0.0, sharp_edges) {
        (true, _) => Rule::Corner,
        (false, 0 | 1) => Rule::Smooth,
        (false, 2) => Rule::Crease,
        _ => Rule::Corner,
    }
}

/// How a vertex point is made: its parent rule, and when the rule changes
/// on the child level, the child rule and the parent mask's weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct VertexRules {
    pub parent: Rule,
    pub child: Rule,
    /// The weight of the parent mask (`ComputeFractionalWeightAtVertex`);
    /// 1 when the rules agree.
    pub parent_weight: f64,
}

/// The rules of parent vertex `v`, whose child has sharpness `cvs`;
/// `child_sharpness(e)` is the sharpness of the child of incident edge `e`
/// next to `v`.
pub(crate) fn vertex_rules(
    parent: &Level,
    cvs: f32,
    v: usize,
    child_sharpness: impl Fn(u32) -> f32,
) -> VertexRules {
    let edges = parent.vertex_edges.row(v);
    let vs = parent.vertex_sharpness[v];
    let sharp = edges
        .iter()
        .filter(|&&e| parent.edge_sharpness[e as usize] > 0.0)
        .count();
    let p = rule(vs, sharp);
    if p == Rule::Smooth {
        return VertexRules {
            parent: p,
            child: p,
            parent_weight: 1.0,
        };
    }
    let child_sharp = edges.iter().filter(|&&e| child_sharpness(e) > 0.0).count();
    let c = rule(cvs, child_sharp);
    if c == p {
        return VertexRules {
            parent: p,
            child: c,
            parent_weight: 1.0,
        };
    }
    let (mut count, mut sum) = (0u32, 0.0f32);
    if vs > 0.0 && cvs <= 0.0 {
        count = 1;
        sum = vs;
    }
    for &e in edges {
        let s = parent.edge_sharpness[e as usize];
        if s > 0.0 && child_sharpness(e) <= 0.0 {
            sum += s;
            count += 1;
        }
    }
    let w = match count {
        0 => 0.0,
        _ => (sum / count as f32).min(1.0),
    };
    VertexRules {
        parent: p,
        child: c,
        parent_weight: f64::from(w),
    }
}
