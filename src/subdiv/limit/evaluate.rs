//! Exact evaluation of the limit surface at (ptex face, u, v) with first
//! derivatives: descent through local refinements to a regular patch.

use super::*;

/// Levels the evaluator descends at most: below 2⁻⁶⁰ of a ptex face from
/// an irregular vertex the vertex's limit is used.
pub(super) const MAX_DEPTH: usize = 60;

/// Limit-surface value of an attribute and its derivatives along the ptex
/// face's u and v.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitSample {
    pub value: Vec<f64>,
    pub du: Vec<f64>,
    pub dv: Vec<f64>,
}

/// The subdivision scheme of a [`LimitEvaluator`] and its options (the
/// crease method is shared).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum EvalScheme {
    Catmark(TriangleRule),
    Loop(LoopWeights),
}

/// Exact evaluation of the Catmull–Clark or Loop limit surface of an
/// attribute at ptex coordinates (see the module documentation and
/// `docs/subdiv-limit.md`). Ptex faces are numbered as OpenSubdiv's
/// `Far::PtexIndices` numbers them: base faces in order.
///
/// Catmull–Clark: one ptex face per quad ((0, 0) at its vertex 0, u
/// towards vertex 1, v towards vertex 3), n per n-gon (sub-face j at
/// corner j: (0, 0) at vertex j, u towards the midpoint of edge j, v
/// towards that of edge j − 1, (1, 1) at the centre). As in OpenSubdiv's
/// patch evaluation, derivatives on an n-gon's sub-faces are taken as if
/// the sub-face were a quadrant of a unit domain: twice the derivatives
/// along its ptex (u, v).
///
/// Loop: one ptex face per triangle, u, v ≥ 0, u + v ≤ 1, with (0, 0) at
/// vertex 0, (1, 0) at vertex 1 and (0, 1) at vertex 2.
#[derive(Debug)]
pub struct LimitEvaluator {
    pub(super) base: Refiner,
    pub(super) incidence: Incidence,
    pub(super) scheme: EvalScheme,
    pub(super) creasing: Creasing,
    pub(super) values: Vec<f64>,
    pub(super) components: usize,
    pub(super) ptex_offsets: Vec<u32>,
}

impl std::fmt::Debug for Incidence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Incidence({} vertices)", self.face_offsets.len() - 1)
    }
}

/// Checks an attribute of `components` finite values per vertex.
pub(super) fn check_values(num_vertices: usize, values: &[f64], components: usize) -> Result<()> {
    if components == 0 || values.len() != components * num_vertices {
        return Err(Error::invalid(format!(
            "{} values for {num_vertices} vertices of {components} components",
            values.len()
        )));
    }
    if let Some(i) = values.iter().position(|x| !x.is_finite()) {
        return Err(Error::invalid(format!(
            "value {i} (vertex {}) is not finite",
            i / components
        )));
    }
    Ok(())
}

/// Where the descent is: `None` on the base mesh, else a local refiner
/// whose level 1 holds the current face, with its values and incidences.
pub(super) type Local = Option<(Refiner, Vec<f64>, Incidence)>;

impl LimitEvaluator {
    /// A Catmull–Clark evaluator for the mesh (as for [`Refiner::catmark`])
    /// and an attribute of `components` finite values per base vertex.
    pub fn new(
        num_vertices: usize,
        offsets: &[usize],
        indices: &[u32],
        tags: &Tags,
        options: &CatmarkOptions,
        values: &[f64],
        components: usize,
    ) -> Result<Self> {
        check_values(num_vertices, values, components)?;
        let base = Refiner::catmark(num_vertices, offsets, indices, tags, options, 0)?;
        Self::build(
            base,
            EvalScheme::Catmark(options.triangles),
            options.creasing,
            values,
            components,
        )
    }

    /// A Loop evaluator for the triangle mesh (as for [`Refiner::loop_`])
    /// and an attribute of `components` finite values per base vertex.
    pub fn loop_(
        num_vertices: usize,
        offsets: &[usize],
        indices: &[u32],
        tags: &Tags,
        options: &LoopOptions,
        values: &[f64],
        components: usize,
    ) -> Result<Self> {
        check_values(num_vertices, values, components)?;
        let base = Refiner::loop_(num_vertices, offsets, indices, tags, options, 0)?;
        Self::build(
            base,
            EvalScheme::Loop(options.weights),
            options.creasing,
            values,
            components,
        )
    }

    pub(super) fn build(
        base: Refiner,
        scheme: EvalScheme,
        creasing: Creasing,
        values: &[f64],
        components: usize,
    ) -> Result<Self> {
        let level = base.level(0);
        level.reject_repeated_vertices("limit evaluation")?;
        let mut ptex_offsets = Vec::with_capacity(level.num_faces() + 1);
        ptex_offsets.push(0u32);
        for f in 0..level.num_faces() {
            let n = level.face(f).len();
            let per_face = match scheme {
                EvalScheme::Catmark(_) if n != 4 => n as u64,
                _ => 1,
            };
            let last = ptex_offsets[f] as u64 + per_face;
            if last >= u64::from(u32::MAX) {
                return Err(Error::invalid("more than 2^32 - 1 ptex faces"));
            }
            ptex_offsets.push(last as u32);
        }
        Ok(LimitEvaluator {
            incidence: Incidence::new(level),
            base,
            scheme,
            creasing,
            values: values.to_vec(),
            components,
            ptex_offsets,
        })
    }

    pub fn components(&self) -> usize {
        self.components
    }

    /// Whether this evaluator evaluates Loop's limit surface (else
    /// Catmull–Clark's).
    pub fn is_loop(&self) -> bool {
        matches!(self.scheme, EvalScheme::Loop(_))
    }

    /// The number of ptex faces.
    pub fn num_ptex_faces(&self) -> usize {
        *self.ptex_offsets.last().expect("offsets") as usize
    }

    /// The first ptex face of base face `f` (a quad or a Loop triangle has
    /// one, a Catmull–Clark n-gon n).
    pub fn ptex_face(&self, f: usize) -> Result<usize> {
        if f + 1 >= self.ptex_offsets.len() {
            return Err(Error::invalid(format!(
                "face {f}: there are {} faces",
                self.ptex_offsets.len() - 1
            )));
        }
        Ok(self.ptex_offsets[f] as usize)
    }

    pub(super) fn check(&self, ptex: usize, u: f64, v: f64) -> Result<(usize, usize)> {
        if ptex >= self.num_ptex_faces() {
            return Err(Error::invalid(format!(
                "ptex face {ptex}: there are {}",
                self.num_ptex_faces()
            )));
        }
        if !(0.0..=1.0).contains(&u) || !(0.0..=1.0).contains(&v) {
            return Err(Error::invalid(format!(
                "(u, v) = ({u}, {v}) is not in [0, 1]²"
            )));
        }
        if self.is_loop() && u + v > 1.0 {
            return Err(Error::invalid(format!(
                "(u, v) = ({u}, {v}): u + v > 1 on a Loop triangle"
            )));
        }
        let f = self.ptex_offsets.partition_point(|&o| o as usize <= ptex) - 1;
        if self.base.level(0).is_hole(f) {
            return Err(Error::invalid(format!(
                "ptex face {ptex} lies in hole face {f}"
            )));
        }
        Ok((f, ptex - self.ptex_offsets[f] as usize))
    }

    /// The limit value and its u and v derivatives at ptex face `ptex`,
    /// (u, v) ∈ [0, 1]² (Loop: also u + v ≤ 1). Errors: ptex face out of
    /// range or in a hole, (u, v) outside the domain or NaN.
    pub fn evaluate(&self, ptex: usize, u: f64, v: f64) -> Result<LimitSample> {
        let c = self.components;
        let mut out = vec![0.0; 3 * c];
        self.evaluate_into(ptex, u, v, &mut out)?;
        Ok(LimitSample {
            value: out[..c].to_vec(),
            du: out[c..2 * c].to_vec(),
            dv: out[2 * c..].to_vec(),
        })
    }

    /// Many points at once, in parallel: `ptex[i]` with `uv[i]`; values
    /// and derivatives `components` per point, in point order. Every point
    /// is checked before any is evaluated.
    pub fn evaluate_many(&self, ptex: &[u32], uv: &[[f64; 2]]) -> Result<LimitSamples> {
        if ptex.len() != uv.len() {
            return Err(Error::invalid(format!(
                "{} ptex faces for {} (u, v) pairs",
                ptex.len(),
                uv.len()
            )));
        }
        for (&p, &[u, v]) in ptex.iter().zip(uv) {
            self.check(p as usize, u, v)?;
        }
        let c = self.components;
        let mut out = vec![0.0; 3 * c * ptex.len()];
        out.par_chunks_mut(3 * c)
            .zip(ptex.par_iter().zip(uv))
            .try_for_each(|(o, (&p, &[u, v]))| self.evaluate_into(p as usize, u, v, o))?;
        let mut s = LimitSamples {
            values: Vec::with_capacity(c * ptex.len()),
            du: Vec::with_capacity(c * ptex.len()),
            dv: Vec::with_capacity(c * ptex.len()),
        };
        for o in out.chunks_exact(3 * c) {
            s.values.extend_from_slice(&o[..c]);
            s.du.extend_from_slice(&o[c..2 * c]);
            s.dv.extend_from_slice(&o[2 * c..]);
        }
        Ok(s)
    }

    /// Writes value, du, dv (`components` each) to `out`.
    pub(super) fn evaluate_into(&self, ptex: usize, u: f64, v: f64, out: &mut [f64]) -> Result<()> {
        let (f, sub) = self.check(ptex, u, v)?;
        let base = self.base.level(0);
        let base_inc = &self.incidence;
        // `scale` turns derivatives along the current face's (s, t) into
        // derivatives along the ptex (u, v); its sign records Loop's
        // rotated middle children.
        let (mut s, mut t, mut scale) = (u, v, 1.0);
        let mut local: Local = None;
        let mut face = f;
        if matches!(self.scheme, EvalScheme::Catmark(_)) && base.face(f).len() != 4 {
            let (r, vals, lf) = self.one_ring(base, base_inc, &self.values, f)?;
            face = self.child_offset(r.level(0), lf) + sub;
            // OpenSubdiv scales an n-gon sub-face's derivatives as a
            // quadrant of its base face (twice the ptex-coordinate ones).
            scale = 2.0;
            let inc = Incidence::new(r.level(1));
            local = Some((r, vals, inc));
        }
        let c = self.components;
        let mut depth = 0;
        loop {
            let (level, vals, inc) = match &local {
                None => (base, &self.values[..], base_inc),
                Some((r, vals, inc)) => (r.level(1), &vals[..], inc),
            };
            match self.scheme {
                EvalScheme::Catmark(_) => {
                    if let Some(grid) = regular_patch(level, inc, face) {
                        bspline(&grid, vals, c, s, t, scale, out);
                        return Ok(());
                    }
                }
                EvalScheme::Loop(_) => {
                    if let Some(patch) = loop_patch::regular(level, inc, face) {
                        loop_patch::box_spline(&patch, vals, c, s, t, scale, out);
                        return Ok(());
                    }
                }
            }
            let corner = self.corner_at(s, t);
            if depth >= MAX_DEPTH {
                let k = self.nearest_corner(s, t);
                self.corner_limit(level, inc, vals, face, k, scale, out);
                return Ok(());
            }
            if let Some(k) = corner {
                let p = level.face(face)[k];
                if limit_mask_is_exact(level, inc, p, self.face_size()) {
                    self.corner_limit(level, inc, vals, face, k, scale, out);
                    return Ok(());
                }
            }
            let (r, nvals, lf) = self.one_ring(level, inc, vals, face)?;
            let (q, a, b, sign) = self.child_at(s, t);
            face = self.child_offset(r.level(0), lf) + q;
            s = sign * (2.0 * s - a);
            t = sign * (2.0 * t - b);
            scale *= 2.0 * sign;
            let ninc = Incidence::new(r.level(1));
            local = Some((r, nvals, ninc));
            depth += 1;
        }
    }

    /// The number of vertices of the scheme's faces below the base.
    pub(super) fn face_size(&self) -> usize {
        match self.scheme {
            EvalScheme::Catmark(_) => 4,
            EvalScheme::Loop(_) => 3,
        }
    }

    /// The corner of the current face at exactly (s, t), if any.
    pub(super) fn corner_at(&self, s: f64, t: f64) -> Option<usize> {
        match (self.scheme, s, t) {
            (_, a, b) if a == 0.0 && b == 0.0 => Some(0),
            (_, a, b) if a == 1.0 && b == 0.0 => Some(1),
            (EvalScheme::Catmark(_), a, b) if a == 1.0 && b == 1.0 => Some(2),
            (EvalScheme::Catmark(_), a, b) if a == 0.0 && b == 1.0 => Some(3),
            (EvalScheme::Loop(_), a, b) if a == 0.0 && b == 1.0 => Some(2),
            _ => None,
        }
    }

    /// The corner of the current face nearest (s, t).
    pub(super) fn nearest_corner(&self, s: f64, t: f64) -> usize {
        match self.scheme {
            EvalScheme::Catmark(_) => match (s >= 0.5, t >= 0.5) {
                (false, false) => 0,
                (true, false) => 1,
                (true, true) => 2,
                (false, true) => 3,
            },
            EvalScheme::Loop(_) => {
                let w = 1.0 - s - t;
                if w >= s && w >= t {
                    0
                } else if s >= t {
                    1
                } else {
                    2
                }
            }
        }
    }

    /// The child of the current face holding (s, t): its number among the
    /// face's children, and (a, b, σ) with the child's coordinates
    /// σ (2s − a, 2t − b). Catmull–Clark child q covers quadrant q. Loop
    /// (OpenSubdiv's triangle parameterisation) has children 0, 1, 2 at
    /// corners 0, 1, 2 and child 3 in the middle, rotated by 180° in
    /// parameter space: (0, 0) at the midpoint of edge 1, σ = −1.
    pub(super) fn child_at(&self, s: f64, t: f64) -> (usize, f64, f64, f64) {
        match self.scheme {
            EvalScheme::Catmark(_) => match (s >= 0.5, t >= 0.5) {
                (false, false) => (0, 0.0, 0.0, 1.0),
                (true, false) => (1, 1.0, 0.0, 1.0),
                (true, true) => (2, 1.0, 1.0, 1.0),
                (false, true) => (3, 0.0, 1.0, 1.0),
            },
            EvalScheme::Loop(_) => {
                if s >= 0.5 {
                    (1, 1.0, 0.0, 1.0)
                } else if t >= 0.5 {
                    (2, 0.0, 1.0, 1.0)
                } else if s + t <= 0.5 {
                    (0, 0.0, 0.0, 1.0)
                } else {
                    (3, 1.0, 1.0, -1.0)
                }
            }
        }
    }

    /// The number of face `f`'s first child in the next level.
    pub(super) fn child_offset(&self, level: &Level, f: usize) -> usize {
        match self.scheme {
            EvalScheme::Catmark(_) => (0..f).map(|g| level.face(g).len()).sum(),
            EvalScheme::Loop(_) => 4 * f,
        }
    }

    /// The limit masks at corner k of `face`, with derivatives along the
    /// ptex u and v (times `scale`).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn corner_limit(
        &self,
        level: &Level,
        inc: &Incidence,
        vals: &[f64],
        face: usize,
        k: usize,
        scale: f64,
        out: &mut [f64],
    ) {
        let (c, corner) = (self.components, Corner::new(level, inc, face, k));
        let [pos, du, dv] = match self.scheme {
            EvalScheme::Catmark(_) => corner_limit(level, corner, vals, c),
            EvalScheme::Loop(w) => loop_patch::corner_limit(level, corner, vals, c, w),
        };
        write_corner(out, &pos, &du, &dv, scale);
    }

    /// The faces of `level` sharing a vertex with `face` (with Chaikin
    /// creasing, also those sharing a vertex with these), with their tags
    /// and values, refined once: the refiner, the values at its level 1,
    /// and `face`'s number in it. The limit surface over `face` and over
    /// its children's one-rings depends only on these faces.
    pub(super) fn one_ring(
        &self,
        level: &Level,
        inc: &Incidence,
        values: &[f64],
        face: usize,
    ) -> Result<(Refiner, Vec<f64>, usize)> {
        let mut faces: Vec<u32> = level
            .face(face)
            .iter()
            .flat_map(|&p| inc.faces(p).iter().map(|x| x.0))
            .collect();
        faces.sort_unstable();
        faces.dedup();
        if matches!(self.creasing, Creasing::Chaikin) {
            // Chaikin's child sharpness at a vertex averages all of its
            // semi-sharp edges, and the children's one-rings hold child
            // edges at every vertex of this one-ring: take their full stars.
            faces = faces
                .iter()
                .flat_map(|&g| level.face(g as usize))
                .flat_map(|&p| inc.faces(p).iter().map(|x| x.0))
                .collect();
            faces.sort_unstable();
            faces.dedup();
        }
        let mut map: HashMap<u32, u32> = HashMap::new();
        let mut verts = Vec::new();
        let mut offsets = vec![0usize];
        let mut indices = Vec::new();
        for &g in &faces {
            for &p in level.face(g as usize) {
                let id = *map.entry(p).or_insert_with(|| {
                    verts.push(p);
                    (verts.len() - 1) as u32
                });
                indices.push(id);
            }
            offsets.push(indices.len());
        }
        let mut tags = Tags::default();
        let mut seen = std::collections::HashSet::new();
        for &g in &faces {
            let fv = level.face(g as usize);
            for j in 0..fv.len() {
                let (a, b) = (fv[j], fv[(j + 1) % fv.len()]);
                let s = inc.sharpness_between(level, a, b);
                if s > 0.0 && seen.insert((a.min(b), a.max(b))) {
                    tags.creases.push(([map[&a], map[&b]], s));
                }
            }
        }
        for (i, &p) in verts.iter().enumerate() {
            let s = level.vertex_sharpness(p as usize);
            if s > 0.0 {
                tags.corners.push((i as u32, s));
            }
        }
        let c = self.components;
        let mut local = Vec::with_capacity(verts.len() * c);
        for &p in &verts {
            local.extend_from_slice(&values[p as usize * c..][..c]);
        }
        let n = verts.len();
        let r = match self.scheme {
            EvalScheme::Catmark(triangles) => {
                let options = CatmarkOptions {
                    boundary: Boundary::EdgeOnly,
                    triangles,
                    creasing: self.creasing,
                };
                Refiner::catmark(n, &offsets, &indices, &tags, &options, 1)?
            }
            EvalScheme::Loop(weights) => {
                let options = LoopOptions {
                    boundary: Boundary::EdgeOnly,
                    creasing: self.creasing,
                    weights,
                };
                Refiner::loop_(n, &offsets, &indices, &tags, &options, 1)?
            }
        };
        let refined = r.interpolate(&local, c, 1)?;
        let lf = faces
            .iter()
            .position(|&g| g as usize == face)
            .expect("face in its ring");
        Ok((r, refined, lf))
    }
}

/// Whether the limit masks give vertex `p`'s exact limit: its faces have
/// the scheme's `size` (the masks assume it), no semi-sharp
/// edge or vertex sharpness is left to decay, and `p` is not a dart (one
/// sharp edge: OpenSubdiv applies the smooth mask there, but the sharp
/// edge's midpoint rule changes the neighbourhood's eigenvectors; the
/// smooth mask's error shrinks by about half per level, so the descent
/// goes on to `MAX_DEPTH`).
pub(super) fn limit_mask_is_exact(level: &Level, inc: &Incidence, p: u32, size: usize) -> bool {
    let semi = |x: f32| x > 0.0 && x < INFINITELY_SHARP;
    let vs = level.vertex_sharpness(p as usize);
    let sharp = inc.sharp_edges(level, p);
    inc.faces(p)
        .iter()
        .all(|&(f, _)| level.face(f as usize).len() == size)
        && !semi(vs)
        && !sharp.iter().any(|&x| semi(x))
        && (vs > 0.0 || sharp.len() != 1)
}

/// Values, u derivatives and v derivatives of many points, `components`
/// each per point.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitSamples {
    pub values: Vec<f64>,
    pub du: Vec<f64>,
    pub dv: Vec<f64>,
}
