//! The weights that make one level's vertices from the previous level's:
//! refined once with the topology, applied to any number of per-vertex
//! attributes.

use rayon::prelude::*;

use crate::{Error, Result};

/// For each child vertex, the parent vertices and weights it is made of
/// (weights sum to 1).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stencils {
    offsets: Vec<u32>,
    sources: Vec<u32>,
    weights: Vec<f64>,
}

impl Stencils {
    pub(crate) fn new() -> Self {
        Stencils {
            offsets: vec![0],
            ..Default::default()
        }
    }

    /// Appends a child vertex made of `terms` (parent, weight), sorted by
    /// parent with repeated parents merged.
    pub(crate) fn push(&mut self, terms: &mut [(u32, f64)]) {
        terms.sort_unstable_by_key(|t| t.0);
        let start = self.sources.len();
        for &(v, w) in terms.iter() {
            if self.sources.len() > start && self.sources.last() == Some(&v) {
                *self.weights.last_mut().expect("a weight") += w;
            } else {
                self.sources.push(v);
                self.weights.push(w);
            }
        }
        self.offsets.push(self.sources.len() as u32);
    }

    /// The number of child vertices.
    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Child vertex `c`'s parent vertices and weights.
    pub fn stencil(&self, c: usize) -> (&[u32], &[f64]) {
        let r = self.offsets[c] as usize..self.offsets[c + 1] as usize;
        (&self.sources[r.clone()], &self.weights[r])
    }

    /// The child values of an attribute with `components` values per
    /// parent vertex (`parent.len()` a multiple of it, one group per
    /// parent vertex), in parallel.
    pub fn apply(&self, parent: &[f64], components: usize) -> Result<Vec<f64>> {
        let max = self.sources.iter().max().map_or(0, |&m| m as usize + 1);
        if components == 0
            || !parent.len().is_multiple_of(components)
            || parent.len() / components < max
        {
            return Err(Error::invalid(format!(
                "{} values do not make {max} vertices of {components} components",
                parent.len()
            )));
        }
        let mut out = vec![0.0; self.len() * components];
        out.par_chunks_mut(components)
            .enumerate()
            .with_min_len(256)
            .for_each(|(c, o)| {
                let (src, w) = self.stencil(c);
                for (&s, &w) in src.iter().zip(w) {
                    let p = &parent[s as usize * components..][..components];
                    for (o, &p) in o.iter_mut().zip(p) {
                        *o += w * p;
                    }
                }
            });
        Ok(out)
    }
}
