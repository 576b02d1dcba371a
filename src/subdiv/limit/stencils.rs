//! Limit stencils (positions and tangents as weights of a level's
//! vertices) and the limit of every vertex of a level.

use super::*;

/// Per-vertex limit stencils of one level: for vertex v, vertex indices of
/// that level with `[position, tangent1, tangent2]` weights, applied in
/// stored order (face-opposite vertices, edge ends, the vertex itself, as
/// OpenSubdiv accumulates them).
#[derive(Debug, Clone, PartialEq)]
pub struct LimitStencils {
    pub(super) offsets: Vec<usize>,
    pub(super) indices: Vec<u32>,
    pub(super) weights: Vec<[f64; 3]>,
}

/// Limit values at the vertices of a level, `components` per vertex:
/// positions and the two tangents as OpenSubdiv's `Limit` scales them.
#[derive(Debug, Clone, PartialEq)]
pub struct Limit {
    pub components: usize,
    pub positions: Vec<f64>,
    pub tangents1: Vec<f64>,
    pub tangents2: Vec<f64>,
}

/// The edges and faces of a vertex whose faces do not form one fan, in
/// OpenSubdiv's order (which it keeps as the refinement lists them).
pub(super) struct Unordered {
    pub(super) edges: Vec<u32>,
    /// `None`: faces in level order, for masks without face weights.
    pub(super) faces: Option<Vec<u32>>,
}

impl LimitStencils {
    /// `first`: the face each interior vertex's ring starts at;
    /// `sharpness`: each vertex's sharpness; `unordered`: the edges and
    /// faces, in OpenSubdiv's order, of a vertex whose faces do not form
    /// one fan (`None`: level order); `catmark`: Catmark masks, else Loop
    /// masks.
    pub(super) fn build(
        level: &Level,
        first: &[u32],
        sharpness: impl Fn(u32) -> f32 + Sync,
        unordered: impl Fn(u32) -> Option<Unordered> + Sync,
        catmark: bool,
    ) -> Self {
        let inc = Incidence::new(level);
        let rows: Vec<(Vec<u32>, Vec<[f64; 3]>)> = (0..level.num_vertices() as u32)
            .into_par_iter()
            .map(|v| {
                let mut r = ring(level, &inc, v, first.get(v as usize).copied());
                if let Some(u) = (!r.fan).then(|| unordered(v)).flatten() {
                    r.edges = u
                        .edges
                        .iter()
                        .map(|&e| {
                            let [a, b] = level.edge(e as usize);
                            (if a == v { b } else { a }, level.edge_sharpness(e as usize))
                        })
                        .collect();
                    if let Some(faces) = u.faces {
                        r.faces = faces.iter().map(|&f| (f, corner_of(level, f, v))).collect();
                    }
                }
                if r.edges.is_empty() {
                    return (vec![v], vec![[1.0, 0.0, 0.0]]);
                }
                let rule = rule_of(sharpness(v), &r);
                let m = if catmark {
                    catmark_masks(&r, rule)
                } else {
                    loop_masks(&r, rule, LoopWeights::Loop)
                };
                let mut idx = Vec::with_capacity(1 + m.e.len() + m.f.len());
                let mut w = Vec::with_capacity(idx.capacity());
                for (&(f, j), &fw) in r.faces.iter().zip(&m.f) {
                    let face = level.face(f as usize);
                    idx.push(face[(j as usize + 2) % face.len()]);
                    w.push(fw);
                }
                for (&(e, _), &ew) in r.edges.iter().zip(&m.e) {
                    idx.push(e);
                    w.push(ew);
                }
                idx.push(v);
                w.push(m.v);
                (idx, w)
            })
            .collect();
        let mut offsets = Vec::with_capacity(rows.len() + 1);
        offsets.push(0);
        let (mut indices, mut weights) = (Vec::new(), Vec::new());
        for (i, w) in rows {
            indices.extend(i);
            weights.extend(w);
            offsets.push(indices.len());
        }
        LimitStencils {
            offsets,
            indices,
            weights,
        }
    }

    /// The number of vertices (stencils).
    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Vertex `v`'s stencil: source vertices and their
    /// `[position, tangent1, tangent2]` weights.
    pub fn stencil(&self, v: usize) -> (&[u32], &[[f64; 3]]) {
        let r = self.offsets[v]..self.offsets[v + 1];
        (&self.indices[r.clone()], &self.weights[r])
    }

    /// Limit positions and tangents of an attribute with `components`
    /// values per vertex of the stencils' level, in parallel.
    pub fn apply(&self, values: &[f64], components: usize) -> Result<Limit> {
        if components == 0 || values.len() != components * self.len() {
            return Err(Error::invalid(format!(
                "{} values for {} vertices of {components} components",
                values.len(),
                self.len()
            )));
        }
        let n = values.len();
        let (mut p, mut t1, mut t2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        p.par_chunks_mut(components)
            .zip(t1.par_chunks_mut(components))
            .zip(t2.par_chunks_mut(components))
            .enumerate()
            .for_each(|(v, ((p, t1), t2))| {
                let (idx, w) = self.stencil(v);
                for (&i, w) in idx.iter().zip(w) {
                    let src = &values[i as usize * components..][..components];
                    for c in 0..components {
                        p[c] += w[0] * src[c];
                        t1[c] += w[1] * src[c];
                        t2[c] += w[2] * src[c];
                    }
                }
            });
        Ok(Limit {
            components,
            positions: p,
            tangents1: t1,
            tangents2: t2,
        })
    }
}

/// For every vertex of level `l`, the face OpenSubdiv's refinement lists
/// first around it (used to start the rings of interior vertices): at the
/// base the lowest-numbered face; a vertex's child starts at its first
/// face's child at that corner, a face's child at the face's child 0, an
/// edge's child at child j + 1 of the edge's first face (j: the edge's
/// place in it). An edge's first face is, at the base, the lowest-numbered
/// face using it; for an edge's half, the child of the edge's first face at
/// that half's end; for an edge inside face f from its point to edge j's
/// point, f's child j.
pub(super) fn first_faces(refiner: &Refiner, l: usize) -> Vec<u32> {
    let base = refiner.level(0);
    let mut vertex_first = vec![u32::MAX; base.num_vertices()];
    for f in (0..base.num_faces()).rev() {
        for &v in base.face(f) {
            vertex_first[v as usize] = f as u32;
        }
    }
    let inc = Incidence::new(base);
    let mut edge_first = vec![u32::MAX; base.num_edges()];
    for f in (0..base.num_faces()).rev() {
        let face = base.face(f);
        for j in 0..face.len() {
            if let Some(e) = inc.edge_between(base, face[j], face[(j + 1) % face.len()]) {
                edge_first[e] = f as u32;
            }
        }
    }
    for k in 1..=l {
        let (parent, child) = (refiner.level(k - 1), refiner.level(k));
        let (nv, nf) = (parent.num_vertices(), parent.num_faces());
        let mut child_offset = Vec::with_capacity(nf + 1);
        child_offset.push(0u32);
        for f in 0..nf {
            child_offset.push(child_offset[f] + parent.face(f).len() as u32);
        }
        let corner = |f: u32, v: u32| {
            parent
                .face(f as usize)
                .iter()
                .position(|&x| x == v)
                .expect("vertex in face") as u32
        };
        // Place j of edge e in face f: f[j] → f[j + 1] runs along e.
        let edge_place = |f: u32, e: usize| {
            let face = parent.face(f as usize);
            let [a, b] = parent.edge(e);
            (0..face.len())
                .find(|&j| {
                    let (x, y) = (face[j], face[(j + 1) % face.len()]);
                    (x, y) == (a, b) || (x, y) == (b, a)
                })
                .expect("edge in face") as u32
        };
        let mut vf = vec![u32::MAX; child.num_vertices()];
        for v in 0..nv {
            let f = vertex_first[v];
            if f != u32::MAX {
                vf[v] = child_offset[f as usize] + corner(f, v as u32);
            }
        }
        vf[nv..nv + nf].copy_from_slice(&child_offset[..nf]);
        for (e, &f) in edge_first.iter().enumerate() {
            if f != u32::MAX {
                let n = parent.face(f as usize).len() as u32;
                vf[nv + nf + e] = child_offset[f as usize] + (edge_place(f, e) + 1) % n;
            }
        }
        let mut ef = vec![u32::MAX; child.num_edges()];
        for (c, first) in ef.iter_mut().enumerate() {
            let [a, b] = child.edge(c);
            let (x, y) = if a as usize >= nv + nf {
                (a, b)
            } else {
                (b, a)
            };
            let e = x as usize - nv - nf;
            let f = edge_first[e];
            if f == u32::MAX {
                continue;
            }
            *first = if (y as usize) < nv {
                child_offset[f as usize] + corner(f, y)
            } else {
                let g = y - nv as u32;
                child_offset[g as usize] + edge_place(g, e)
            };
        }
        vertex_first = vf;
        edge_first = ef;
    }
    vertex_first
}

/// Refuses a base mesh with repeated vertices, a refiner of the other
/// scheme than the stencils' (Loop when `is_loop`) and a level `l` beyond
/// the refined ones.
fn check_refiner(refiner: &Refiner, l: usize, is_loop: bool) -> Result<()> {
    refiner.level(0).reject_repeated_vertices("the limit")?;
    if refiner.is_loop() != is_loop {
        return Err(Error::invalid(match is_loop {
            true => "Loop limit of a Catmull-Clark refiner: use limit_stencils_catmark",
            false => "Catmull-Clark limit of a Loop refiner: use limit_stencils_loop",
        }));
    }
    if l > refiner.max_level() {
        return Err(Error::invalid(format!(
            "level {l}: refined to {} levels",
            refiner.max_level()
        )));
    }
    Ok(())
}

/// Catmull–Clark limit stencils for the vertices of level `l` of a
/// refiner, as OpenSubdiv's `PrimvarRefinerReal<double>::Limit` computes
/// them at that level (semi-sharp features count as sharp), except where
/// OpenSubdiv 3.5 overruns its mask buffer: a crease vertex with more faces
/// than the level's max valence gets the intended first tangent here.
pub fn limit_stencils_catmark(refiner: &Refiner, l: usize) -> Result<LimitStencils> {
    check_refiner(refiner, l, false)?;
    let first = first_faces(refiner, l);
    let level = refiner.level(l);
    Ok(LimitStencils::build(
        level,
        &first,
        |v| level.vertex_sharpness(v as usize),
        |v| Some(catmark_unordered(refiner, l, v)),
        true,
    ))
}

/// Vertex `w`'s edges and faces at level `l` of a Catmull–Clark refiner in
/// the order of `Vtr::QuadRefinement`, for a vertex whose faces do not
/// form one fan (OpenSubdiv orders only fans, and at the base only):
/// - at the base, edges and faces in index order;
/// - a vertex's child takes the halves of its parent's edges at it and
///   the children of its parent's faces at it, in the parent's order;
/// - a face's child takes the face's inner edges from that of its last
///   edge on, and the face's children in order;
/// - an edge's child takes the half towards the next corner of the edge's
///   first face, that face's inner edge to it, the other half, then the
///   inner edges of the other faces; and, for each face of the edge, the
///   face's child at the edge's second corner in it, then at its first.
///
/// An edge's faces are listed as OpenSubdiv lists them for every edge
/// with non-manifold children: at the base and for the halves of edges,
/// in index order.
pub(super) fn catmark_unordered(refiner: &Refiner, l: usize, w: u32) -> Unordered {
    if l == 0 {
        let base = refiner.level(0);
        let mut edges = base.vertex_edges.row(w as usize).to_vec();
        let mut faces = base.vertex_faces.row(w as usize).to_vec();
        edges.sort_unstable();
        faces.sort_unstable();
        return Unordered {
            edges,
            faces: Some(faces),
        };
    }
    let parent = refiner.level(l - 1);
    let (nv, nf) = (parent.num_vertices() as u32, parent.num_faces() as u32);
    let fo = &parent.faces.offsets;
    let inner = parent.faces.items.len() as u32;
    let half = |e: u32, v: u32| inner + 2 * e + u32::from(parent.edge(e as usize)[0] != v);
    if w < nv {
        let p = catmark_unordered(refiner, l - 1, w);
        return Unordered {
            edges: p.edges.into_iter().map(|e| half(e, w)).collect(),
            faces: p.faces.map(|faces| {
                faces
                    .into_iter()
                    .map(|f| fo[f as usize] + corner_of(parent, f, w))
                    .collect()
            }),
        };
    }
    if w < nv + nf {
        let (a, b) = (fo[(w - nv) as usize], fo[(w - nv) as usize + 1]);
        return Unordered {
            edges: std::iter::once(b - 1).chain(a..b - 1).collect(),
            faces: Some((a..b).collect()),
        };
    }
    let e = w - nv - nf;
    let faces = parent.edge_faces.row(e as usize);
    let mut edges = Vec::with_capacity(faces.len() + 2);
    let mut children = Vec::with_capacity(2 * faces.len());
    for (i, &f) in faces.iter().enumerate() {
        let (face, j) = (parent.face(f as usize), place_of(parent, f, e));
        let next = (j + 1) % face.len() as u32;
        if i == 0 {
            edges.push(half(e, face[next as usize]));
        }
        edges.push(fo[f as usize] + j);
        if i == 0 {
            edges.push(half(e, face[j as usize]));
        }
        children.extend([fo[f as usize] + next, fo[f as usize] + j]);
    }
    Unordered {
        edges,
        faces: Some(children),
    }
}

/// Catmull–Clark limit positions and tangents of an attribute given at the
/// vertices of level `l` (`values`: `components` per vertex, e.g. from
/// [`Refiner::interpolate`]).
pub fn limit_catmark(
    refiner: &Refiner,
    l: usize,
    values: &[f64],
    components: usize,
) -> Result<Limit> {
    limit_stencils_catmark(refiner, l)?.apply(values, components)
}

/// Loop limit stencils for the vertices of a triangle level (as OpenSubdiv
/// computes them at level 0: rings start at each interior vertex's
/// lowest-numbered face, a non-manifold vertex keeps its edges in level
/// order). Under [`Boundary::EdgeAndCorner`] a vertex with one face and
/// two edges is a corner. Errors: a face that is not a triangle.
pub fn limit_stencils_loop(level: &Level, boundary: Boundary) -> Result<LimitStencils> {
    loop_stencils(
        level,
        boundary,
        &[],
        |v| level.vertex_sharpness(v as usize),
        |_| None,
    )
}

/// Loop limit stencils for the vertices of level `l` of a Loop refiner,
/// exactly as OpenSubdiv's `PrimvarRefinerReal<double>::Limit` computes
/// them at that level: rings and tangent pairs start where
/// `Vtr::TriRefinement` orders each vertex's faces and edges.
pub fn limit_stencils_loop_refined(refiner: &Refiner, l: usize) -> Result<LimitStencils> {
    check_refiner(refiner, l, true)?;
    let first = loop_first_faces(refiner, l);
    let level = refiner.level(l);
    loop_stencils(
        level,
        refiner.boundary(),
        &first,
        |v| level.vertex_sharpness(v as usize),
        |v| {
            Some(Unordered {
                edges: loop_unordered_edges(refiner, l, v),
                faces: None,
            })
        },
    )
}

/// Loop stencils of `level` with rings starting at `first` (interior
/// vertices), vertex sharpness `sharpness` (made infinite at
/// [`Boundary::EdgeAndCorner`] corners) and the `unordered` edge orders of
/// vertices whose faces do not form one fan.
pub(super) fn loop_stencils(
    level: &Level,
    boundary: Boundary,
    first: &[u32],
    sharpness: impl Fn(u32) -> f32 + Sync,
    unordered: impl Fn(u32) -> Option<Unordered> + Sync,
) -> Result<LimitStencils> {
    level.reject_repeated_vertices("the limit")?;
    if let Some(f) = (0..level.num_faces()).find(|&f| level.face(f).len() != 3) {
        return Err(Error::invalid(format!(
            "Loop limit: face {f} has {} vertices, not 3",
            level.face(f).len()
        )));
    }
    let inc = Incidence::new(level);
    let sharpness = |v: u32| {
        let corner = boundary == Boundary::EdgeAndCorner
            && inc.faces(v).len() == 1
            && inc.edges(v).len() == 2;
        if corner {
            INFINITELY_SHARP
        } else {
            sharpness(v)
        }
    };
    Ok(LimitStencils::build(
        level, first, sharpness, unordered, false,
    ))
}

/// Loop limit positions and tangents of an attribute on a triangle level.
pub fn limit_loop(
    level: &Level,
    boundary: Boundary,
    values: &[f64],
    components: usize,
) -> Result<Limit> {
    limit_stencils_loop(level, boundary)?.apply(values, components)
}

/// Loop limit positions and tangents of an attribute given at the vertices
/// of level `l` of a Loop refiner (`values`: `components` per vertex, e.g.
/// from [`Refiner::interpolate`]).
pub fn limit_loop_refined(
    refiner: &Refiner,
    l: usize,
    values: &[f64],
    components: usize,
) -> Result<Limit> {
    limit_stencils_loop_refined(refiner, l)?.apply(values, components)
}

/// The place of `v` in face `f`.
pub(super) fn corner_of(level: &Level, f: u32, v: u32) -> u32 {
    level
        .face(f as usize)
        .iter()
        .position(|&x| x == v)
        .expect("vertex of face") as u32
}

/// The place of edge `e` in face `f` (edge j runs from corner j to
/// j + 1).
pub(super) fn place_of(level: &Level, f: u32, e: u32) -> u32 {
    level
        .face_edge_row(f as usize)
        .iter()
        .position(|&x| x == e)
        .expect("edge of face") as u32
}

/// For every vertex of level `l` of a Loop refiner, the face
/// `Vtr::TriRefinement` lists first around it (where the rings of interior
/// vertices start): at the base its lowest-numbered face; a vertex's child
/// starts at its first face's child at that corner; an edge's child at
/// child j + 1 of the edge's lowest-numbered face (j: the edge's place in
/// it). OpenSubdiv lists each edge's faces in index order at every level,
/// as the children of a face are numbered together and in parent order.
pub(super) fn loop_first_faces(refiner: &Refiner, l: usize) -> Vec<u32> {
    let base = refiner.level(0);
    let mut first: Vec<u32> = (0..base.num_vertices())
        .into_par_iter()
        .map(|v| {
            let faces = base.vertex_faces.row(v);
            faces.iter().copied().min().unwrap_or(u32::MAX)
        })
        .collect();
    for k in 1..=l {
        let parent = refiner.level(k - 1);
        let mut next = Vec::with_capacity(parent.num_vertices() + parent.num_edges());
        next.par_extend(first.par_iter().enumerate().map(|(v, &f)| match f {
            u32::MAX => f,
            f => 4 * f + corner_of(parent, f, v as u32),
        }));
        next.par_extend((0..parent.num_edges() as u32).into_par_iter().map(|e| {
            let faces = parent.edge_faces.row(e as usize);
            match faces.iter().copied().min() {
                Some(f) => 4 * f + (place_of(parent, f, e) + 1) % 3,
                None => u32::MAX,
            }
        }));
        first = next;
    }
    first
}

/// Vertex `w`'s edges at level `l` of a Loop refiner in OpenSubdiv's order,
/// for a vertex whose faces do not form one fan (OpenSubdiv orders only
/// fans, and at the base only): at the base in edge order; a vertex's child
/// takes the halves of its parent's edges at it, in the parent's order; an
/// edge's child takes, for each face of the edge in index order, the
/// face's two middle edges at it (the one towards the face's next corner
/// first), the first face's pair between the edge's halves (the half
/// towards that next corner first).
pub(super) fn loop_unordered_edges(refiner: &Refiner, l: usize, w: u32) -> Vec<u32> {
    if l == 0 {
        let mut edges = refiner.level(0).vertex_edges.row(w as usize).to_vec();
        edges.sort_unstable();
        return edges;
    }
    let parent = refiner.level(l - 1);
    let nv = parent.num_vertices() as u32;
    let inner = 3 * parent.num_faces() as u32;
    let half = |e: u32, v: u32| inner + 2 * e + u32::from(parent.edge(e as usize)[0] != v);
    if w < nv {
        let edges = loop_unordered_edges(refiner, l - 1, w);
        return edges.into_iter().map(|e| half(e, w)).collect();
    }
    let e = w - nv;
    let mut faces = parent.edge_faces.row(e as usize).to_vec();
    faces.sort_unstable();
    let mut edges = Vec::with_capacity(2 * faces.len() + 2);
    for (i, &f) in faces.iter().enumerate() {
        let j = place_of(parent, f, e);
        let (t, lead) = (parent.face(f as usize), (j + 1) % 3);
        if i == 0 {
            edges.push(half(e, t[lead as usize]));
        }
        edges.extend([3 * f + lead, 3 * f + j]);
        if i == 0 {
            edges.push(half(e, t[j as usize]));
        }
    }
    edges
}
