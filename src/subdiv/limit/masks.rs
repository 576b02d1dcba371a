//! Limit-position and tangent masks of a vertex (Catmark and Loop) and the
//! rule (smooth, crease, corner) that picks them.

use super::*;

/// A vertex rule (OpenSubdiv's `Sdc::Crease::Rule`, dart folded into
/// smooth); a crease carries its first and last sharp edge in ring order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Rule {
    Smooth,
    Crease(usize, usize),
    Corner,
}

pub(super) fn rule_of(vertex_sharpness: f32, ring: &Ring) -> Rule {
    let sharp: Vec<usize> = (0..ring.edges.len())
        .filter(|&i| ring.edges[i].1 > 0.0)
        .collect();
    match (vertex_sharpness > 0.0, sharp.len()) {
        (true, _) => Rule::Corner,
        (false, 0 | 1) => Rule::Smooth,
        (false, 2) => Rule::Crease(sharp[0], sharp[1]),
        _ => Rule::Corner,
    }
}

/// Position, first-tangent and second-tangent weights of one vertex
/// (`[pos, t1, t2]`) on the vertex, each edge's far end and (Catmark)
/// each face's opposite vertex.
pub(super) struct Masks {
    pub(super) v: [f64; 3],
    pub(super) e: Vec<[f64; 3]>,
    pub(super) f: Vec<[f64; 3]>,
}

impl Masks {
    pub(super) fn zero(ne: usize, nf: usize) -> Self {
        Masks {
            v: [0.0; 3],
            e: vec![[0.0; 3]; ne],
            f: vec![[0.0; 3]; nf],
        }
    }

    /// The crease masks both schemes share, for crease edges `c0` < `c1`:
    /// the position (1/6, 2/3, 1/6 along the crease), T1 along it (±`t1`
    /// on the crease edges), and T2 when no edge lies between them.
    fn crease(&mut self, c0: usize, c1: usize, t1: f64) {
        self.v[0] = 2.0 / 3.0;
        self.e[c0][0] = 1.0 / 6.0;
        self.e[c1][0] = 1.0 / 6.0;
        self.e[c0][1] = t1;
        self.e[c1][1] = -t1;
        if c1 == c0 + 1 {
            self.v[2] = -6.0;
            self.e[c0][2] = 3.0;
            self.e[c1][2] = 3.0;
        }
    }

    /// The position and the two tangents at vertex `p` with ring `r`
    /// (`3 · c` values: position, T1, T2) from per-vertex `values` of `c`
    /// components: faces' opposite corners, then ring edges, then `p`.
    pub(super) fn apply(
        &self,
        level: &Level,
        r: &Ring,
        p: u32,
        values: &[f64],
        c: usize,
    ) -> Vec<f64> {
        let mut acc = vec![0.0; 3 * c];
        let mut add = |v: u32, w: [f64; 3]| {
            for x in 0..c {
                let val = values[v as usize * c + x];
                for (q, wq) in w.iter().enumerate() {
                    acc[q * c + x] += wq * val;
                }
            }
        };
        for (&(f, j), &w) in r.faces.iter().zip(&self.f) {
            let face = level.face(f as usize);
            add(face[(j as usize + 2) % face.len()], w);
        }
        for (&(e, _), &w) in r.edges.iter().zip(&self.e) {
            add(e, w);
        }
        add(p, self.v);
        acc
    }

    pub(super) fn corner(&mut self, scale: f64) {
        self.v = [1.0, -scale, -scale];
        if self.e.len() >= 2 {
            self.e[0][1] = scale;
            self.e[1][2] = scale;
        }
    }
}

/// OpenSubdiv's Catmark limit masks (Sdc/catmarkScheme.h).
pub(super) fn catmark_masks(ring: &Ring, rule: Rule) -> Masks {
    let (ne, nf) = (ring.edges.len(), ring.faces.len());
    let mut m = Masks::zero(ne, nf);
    match rule {
        Rule::Smooth if nf > 2 => {
            let n = nf as f64;
            if nf == 4 {
                m.v[0] = 4.0 / 9.0;
                m.e.iter_mut().for_each(|w| w[0] = 1.0 / 9.0);
                m.f.iter_mut().for_each(|w| w[0] = 1.0 / 36.0);
            } else {
                let fw = 1.0 / (n * (n + 5.0));
                m.v[0] = 1.0 - n * (4.0 * fw + fw);
                m.e.iter_mut().for_each(|w| w[0] = 4.0 * fw);
                m.f.iter_mut().for_each(|w| w[0] = fw);
            }
            let (et, ft): (Vec<f64>, Vec<f64>) = if nf == 4 {
                (vec![4.0, 0.0, -4.0, 0.0], vec![1.0, -1.0, -1.0, 1.0])
            } else {
                let theta = 2.0 * std::f64::consts::PI / n;
                let lambda = 5.0 / 16.0
                    + (theta.cos() + (theta * 0.5).cos() * (2.0 * (9.0 + theta.cos())).sqrt())
                        / 16.0;
                let fs = 1.0 / (4.0 * lambda - 1.0);
                (0..nf)
                    .map(|i| {
                        let (c0, c1) = ((i as f64 * theta).cos(), ((i + 1) as f64 * theta).cos());
                        (4.0 * c0, fs * (c0 + c1))
                    })
                    .unzip()
            };
            for i in 0..nf {
                m.e[i][1] = et[i];
                m.f[i][1] = ft[i];
                m.e[i][2] = et[(i + nf - 1) % nf];
                m.f[i][2] = ft[(i + nf - 1) % nf];
            }
        }
        Rule::Smooth | Rule::Corner => m.corner(1.0),
        Rule::Crease(c0, c1) => {
            m.crease(c0, c1, 0.5);
            match c1 - c0 - 1 {
                0 => {}
                1 => {
                    m.v[2] = -4.0 / 6.0;
                    m.e[c0][2] = -1.0 / 6.0;
                    m.e[c0 + 1][2] = 4.0 / 6.0;
                    m.e[c1][2] = -1.0 / 6.0;
                    m.f[c0][2] = 1.0 / 6.0;
                    m.f[c0 + 1][2] = 1.0 / 6.0;
                }
                interior => {
                    // Biermann et al., as OpenSubdiv scales it.
                    let k = (interior + 1) as f64;
                    let theta = std::f64::consts::PI / k;
                    let (c, s) = (theta.cos(), theta.sin());
                    let d = 1.0 / (k * (3.0 + c));
                    let r = (c + 1.0) / s;
                    m.v[2] = 4.0 * r * (c - 1.0) * d;
                    m.e[c0][2] = -r * (1.0 + 2.0 * c) * d;
                    m.e[c1][2] = -r * (1.0 + 2.0 * c) * d;
                    m.f[c0][2] = s * d;
                    for i in 1..=interior {
                        let (si, si1) = ((i as f64 * theta).sin(), ((i + 1) as f64 * theta).sin());
                        m.e[c0 + i][2] = 4.0 * si * d;
                        m.f[c0 + i][2] = (si + si1) * d;
                    }
                }
            }
        }
    }
    m
}

/// OpenSubdiv's Loop limit masks (Sdc/loopScheme.h); no face weights.
pub(super) fn loop_masks(ring: &Ring, rule: Rule, weights: LoopWeights) -> Masks {
    let ne = ring.edges.len();
    let mut m = Masks::zero(ne, 0);
    const ROOT3: f64 = 1.732_050_807_568_877_2;
    match rule {
        Rule::Smooth => {
            let nf = ring.faces.len();
            let n = nf as f64;
            if nf == 6 {
                m.v[0] = 0.5;
                let t1 = [1.0, 0.5, -0.5, -1.0, -0.5, 0.5];
                let h = ROOT3 * 0.5;
                let t2 = [0.0, h, h, 0.0, -h, -h];
                for i in 0..6 {
                    m.e[i] = [1.0 / 12.0, t1[i], t2[i]];
                }
            } else {
                let inv = 1.0 / n;
                let gamma = match weights {
                    LoopWeights::Loop => {
                        let beta = 0.25 * (std::f64::consts::PI * 2.0 * inv).cos() + 0.375;
                        (0.625 - beta * beta) * inv
                    }
                    LoopWeights::Warren => weights.smooth(nf).0,
                };
                let e = 1.0 / (n + 3.0 / (8.0 * gamma));
                m.v[0] = 1.0 - e * n;
                let alpha = 2.0 * std::f64::consts::PI / n;
                for (i, w) in m.e.iter_mut().enumerate().take(nf) {
                    let a = alpha * i as f64;
                    *w = [e, a.cos(), a.sin()];
                }
            }
        }
        Rule::Corner => m.corner(3.0),
        Rule::Crease(c0, c1) => {
            m.crease(c0, c1, 1.5);
            match c1 - c0 - 1 {
                0 => {}
                1 => {
                    m.v[2] = -3.0;
                    m.e[c0 + 1][2] = 3.0;
                }
                2 => {
                    m.v[2] = -ROOT3;
                    m.e[c0][2] = -ROOT3 * 0.5;
                    m.e[c1][2] = -ROOT3 * 0.5;
                    m.e[c0 + 1][2] = ROOT3;
                    m.e[c0 + 2][2] = ROOT3;
                }
                interior => {
                    let theta = std::f64::consts::PI / (interior + 1) as f64;
                    let cw = -3.0 * theta.sin();
                    m.e[c0][2] = cw;
                    m.e[c1][2] = cw;
                    let coeff = -3.0 * 2.0 * (theta.cos() - 1.0);
                    for i in 1..=interior {
                        m.e[c0 + i][2] = coeff * (i as f64 * theta).sin();
                    }
                }
            }
        }
    }
    m
}
