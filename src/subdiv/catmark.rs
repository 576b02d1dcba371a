//! One level of Catmull–Clark refinement with OpenSubdiv's Catmark rules
//! (docs/opensubdiv-rules.md §1): face points, smooth / sharp /
//! semi-sharp edge points, smooth (dart) / crease / corner vertex points
//! with the transitional blend when sharpness runs out, uniform sharpness
//! decay, and the optional smooth-triangle edge weights.
//!
//! Child vertices are numbered as OpenSubdiv numbers them: the children of
//! the parent's vertices first (same numbers), then one per face, then one
//! per edge. Face `f` of n vertices gives n child quads in a row; child j
//! holds corner j's vertex child, the children of edges j and j − 1 and
//! the face point, with a quad parent's child rotated so the corner sits
//! at position j (as OpenSubdiv keeps each quad's parameterisation).

use super::stencils::Stencils;
use super::topology::{Level, Rows, INFINITELY_SHARP};

/// How triangles refine: OpenSubdiv's `TRI_SUB_CATMARK` (the plain rules)
/// or `TRI_SUB_SMOOTH` (modified edge weights next to triangles, for a
/// smoother surface over triangles).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TriangleRule {
    #[default]
    Catmark,
    Smooth,
}

/// The sharpness of a child edge or vertex under uniform decay.
pub(crate) fn decay(s: f32) -> f32 {
    match s {
        s if s >= INFINITELY_SHARP => INFINITELY_SHARP,
        s if s > 1.0 => s - 1.0,
        _ => 0.0,
    }
}

/// A vertex rule (OpenSubdiv's Sdc::Crease::Rule), dart folded into
/// smooth (they share a mask).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rule {
    Smooth,
    Crease,
    Corner,
}

fn rule(vertex_sharpness: f32, sharp_edges: usize) -> Rule {
    match (vertex_sharpness > 0.0, sharp_edges) {
        (true, _) => Rule::Corner,
        (false, 0 | 1) => Rule::Smooth,
        (false, 2) => Rule::Crease,
        _ => Rule::Corner,
    }
}

/// Refines `parent` once: the child level and the stencils of its
/// vertices.
pub(crate) fn refine(parent: &Level, triangles: TriangleRule) -> (Level, Stencils) {
    let (nv, nf, ne) = (
        parent.num_vertices(),
        parent.num_faces(),
        parent.num_edges(),
    );
    let mut stencils = Stencils::new();
    let mut terms: Vec<(u32, f64)> = Vec::new();
    // Face points spread over the face's vertices.
    let face_point = |f: usize, w: f64, terms: &mut Vec<(u32, f64)>| {
        let face = parent.face(f);
        let share = w / face.len() as f64;
        terms.extend(face.iter().map(|&v| (v, share)));
    };
    let far_end = |e: u32, v: usize| {
        let [a, b] = parent.edges[e as usize];
        if a as usize == v {
            b
        } else {
            a
        }
    };

    // Vertex points.
    for v in 0..nv {
        terms.clear();
        let edges = parent.vertex_edges.row(v);
        let faces = parent.vertex_faces.row(v);
        let vs = parent.vertex_sharpness[v];
        let sharp: Vec<u32> = edges
            .iter()
            .copied()
            .filter(|&e| parent.edge_sharpness[e as usize] > 0.0)
            .collect();
        let p_rule = rule(vs, sharp.len());
        let mask = |r: Rule, sharp: &[u32], w: f64, terms: &mut Vec<(u32, f64)>| match r {
            Rule::Smooth => {
                let n = edges.len() as f64;
                terms.push((v as u32, w * (n - 2.0) / n));
                for &e in edges {
                    terms.push((far_end(e, v), w / (n * n)));
                }
                for &f in faces {
                    face_point(f as usize, w / (n * n), terms);
                }
            }
            Rule::Crease => {
                terms.push((v as u32, w * 0.75));
                for &e in [sharp[0], sharp[sharp.len() - 1]].iter() {
                    terms.push((far_end(e, v), w * 0.125));
                }
            }
            Rule::Corner => terms.push((v as u32, w)),
        };
        if faces.is_empty() {
            terms.push((v as u32, 1.0));
        } else if p_rule == Rule::Smooth {
            mask(Rule::Smooth, &sharp, 1.0, &mut terms);
        } else {
            let child_sharp: Vec<u32> = sharp
                .iter()
                .copied()
                .filter(|&e| decay(parent.edge_sharpness[e as usize]) > 0.0)
                .collect();
            let c_rule = rule(decay(vs), child_sharp.len());
            if c_rule == p_rule {
                mask(p_rule, &sharp, 1.0, &mut terms);
            } else {
                let w = fractional_weight(parent, v);
                mask(c_rule, &child_sharp, 1.0 - f64::from(w), &mut terms);
                mask(p_rule, &sharp, f64::from(w), &mut terms);
            }
        }
        stencils.push(&mut terms);
    }
    // Face points.
    for f in 0..nf {
        terms.clear();
        face_point(f, 1.0, &mut terms);
        stencils.push(&mut terms);
    }
    // Edge points.
    for e in 0..ne {
        terms.clear();
        let [a, b] = parent.edges[e];
        let faces = parent.edge_faces.row(e);
        let s = parent.edge_sharpness[e];
        let (vertex_w, face_w) = match (triangles, faces) {
            (TriangleRule::Smooth, &[f0, f1])
                if parent.face(f0 as usize).len() == 3 || parent.face(f1 as usize).len() == 3 =>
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
        if s <= 0.0 {
            terms.extend([(a, vertex_w), (b, vertex_w)]);
            for &f in faces {
                face_point(f as usize, face_w, &mut terms);
            }
        } else if decay(s) > 0.0 {
            terms.extend([(a, 0.5), (b, 0.5)]);
        } else {
            let p = f64::from(s);
            let vw = p * 0.5 + (1.0 - p) * vertex_w;
            terms.extend([(a, vw), (b, vw)]);
            for &f in faces {
                face_point(f as usize, (1.0 - p) * face_w, &mut terms);
            }
        }
        stencils.push(&mut terms);
    }

    // Child topology. Child edges in OpenSubdiv's order: each face's
    // interior edges (face point to the children of its edges), then both
    // halves of each edge (towards its first, then its second vertex).
    let (face_child, edge_child) = (|f: usize| (nv + f) as u32, |e: u32| (nv + nf) as u32 + e);
    let corners = parent.faces.row_items();
    let mut edges = Vec::with_capacity(corners + 2 * ne);
    for f in 0..nf {
        edges.extend(
            parent
                .face_edge_row(f)
                .iter()
                .map(|&e| [face_child(f), edge_child(e)]),
        );
    }
    for (e, &[a, b]) in parent.edges.iter().enumerate() {
        let c = edge_child(e as u32);
        edges.extend([[c, a], [c, b]]);
    }
    let half = |e: u32, v: u32| {
        (corners + 2 * e as usize + usize::from(parent.edges[e as usize][0] != v)) as u32
    };
    let mut offsets = Vec::with_capacity(corners + 1);
    offsets.push(0u32);
    let mut items = Vec::with_capacity(4 * corners);
    let mut face_edges = Vec::with_capacity(4 * corners);
    let mut holes = Vec::with_capacity(corners);
    let mut first_interior = 0;
    for f in 0..nf {
        let face = parent.face(f);
        let n = face.len();
        let fe = parent.face_edge_row(f);
        for j in 0..n {
            let prev = (j + n - 1) % n;
            let quad = [
                face[j],
                edge_child(fe[j]),
                face_child(f),
                edge_child(fe[prev]),
            ];
            let quad_edges = [
                half(fe[j], face[j]),
                (first_interior + j) as u32,
                (first_interior + prev) as u32,
                half(fe[prev], face[j]),
            ];
            // A quad's child is rotated so its corner sits at position j.
            let turn = if n == 4 { 4 - j } else { 0 };
            items.extend((0..4).map(|p| quad[(p + turn) % 4]));
            face_edges.extend((0..4).map(|p| quad_edges[(p + turn) % 4]));
            offsets.push(items.len() as u32);
            holes.push(parent.holes[f]);
        }
        first_interior += n;
    }
    let mut child = Level::from_edges(
        nv + nf + ne,
        Rows::from_parts(offsets, items),
        face_edges,
        edges,
        holes,
    );
    for (ce, &[a, b]) in child.edges.iter().enumerate() {
        let (lo, hi) = (a.min(b) as usize, a.max(b) as usize);
        if lo < nv && hi >= nv + nf {
            let s = decay(parent.edge_sharpness[hi - nv - nf]);
            child.edge_sharpness[ce] = child.edge_sharpness[ce].max(s);
        }
    }
    for v in 0..nv {
        child.vertex_sharpness[v] =
            child.vertex_sharpness[v].max(decay(parent.vertex_sharpness[v]));
    }
    (child, stencils)
}

/// OpenSubdiv's weight of the parent mask when a vertex's rule changes
/// between levels (Crease::ComputeFractionalWeightAtVertex, uniform
/// decay), computed in f32 as OpenSubdiv does.
fn fractional_weight(parent: &Level, v: usize) -> f32 {
    let vs = parent.vertex_sharpness[v];
    let (mut count, mut sum) = (0u32, 0.0f32);
    if vs > 0.0 && decay(vs) <= 0.0 {
        count = 1;
        sum = vs;
    }
    for &e in parent.vertex_edges.row(v) {
        let s = parent.edge_sharpness[e as usize];
        if s > 0.0 && s <= 1.0 {
            sum += s;
            count += 1;
        }
    }
    match count {
        0 => 0.0,
        _ => (sum / count as f32).min(1.0),
    }
}
