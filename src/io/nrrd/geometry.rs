//! Grid geometry from a NRRD header: `space directions` and `space origin`
//! (axis-aligned only), else `spacings` and `axis mins`.

use super::fields::{Field, Fields};
use crate::Result;

/// Names of the 3-D spaces; the same names with "-time" (or a trailing "T")
/// have a fourth, time, coordinate.
const SPACES: [&str; 9] = [
    "right-anterior-superior",
    "ras",
    "left-anterior-superior",
    "las",
    "left-posterior-superior",
    "lps",
    "scanner-xyz",
    "3d-right-handed",
    "3d-left-handed",
];

impl Fields<'_> {
    /// The number of world coordinates, from `space` or `space dimension`.
    fn space_dimension(&self) -> Result<Option<usize>> {
        match (self.get(Field::Space), self.get(Field::SpaceDimension)) {
            (Some(_), Some(_)) => Err(self.err(
                Field::SpaceDimension,
                "only one of 'space' and 'space dimension' may be given",
            )),
            (Some(value), None) => {
                let name = value.to_ascii_lowercase();
                let base = name
                    .strip_suffix("-time")
                    .or_else(|| name.strip_suffix('t'));
                if SPACES.contains(&name.as_str()) {
                    Ok(Some(3))
                } else if base.is_some_and(|b| SPACES.contains(&b)) {
                    Err(self.err(
                        Field::Space,
                        format!("{value:?} has a time axis, which is not supported"),
                    ))
                } else {
                    Err(self.err(Field::Space, format!("unknown space {value:?}")))
                }
            }
            (None, Some(value)) => match value.parse::<usize>() {
                Ok(d @ 1..=3) => Ok(Some(d)),
                _ => Err(self.err(
                    Field::SpaceDimension,
                    format!("{value:?} is not supported (1, 2 or 3)"),
                )),
            },
            (None, None) => Ok(None),
        }
    }

    /// The `space directions`: one vector of `sdim` components or `None` per axis.
    fn directions(&self, dim: usize, sdim: Option<usize>) -> Result<Option<Vec<Option<Vec<f64>>>>> {
        let f = Field::SpaceDirections;
        let Some(value) = self.get(f) else {
            return Ok(None);
        };
        let sdim = sdim.ok_or_else(|| self.err(f, "needs a 'space' or 'space dimension' field"))?;
        let dirs =
            vectors(value).ok_or_else(|| self.err(f, "expected '(x,y,z)' vectors or 'none'"))?;
        if dirs.len() != dim {
            let found = dirs.len();
            return Err(self.err(
                f,
                format!("expected {dim} entries (one per axis), found {found}"),
            ));
        }
        if let Some(v) = dirs.iter().flatten().find(|v| v.len() != sdim) {
            return Err(self.err(f, format!("vector {v:?} does not have {sdim} components")));
        }
        Ok(Some(dirs))
    }

    /// Signed spacing and origin per axis.
    pub fn geometry(&self, dim: usize) -> Result<([f64; 3], [f64; 3])> {
        let sdim = self.space_dimension()?;
        let number = |w: &str| w.parse::<f64>().ok();
        let spacings = self.list(Field::Spacings, dim, "a number", number)?;
        let mins = self.list(Field::AxisMins, dim, "a number", number)?;
        let directions = self.directions(dim, sdim)?;
        let mut spacing = [1.0; 3];
        for (a, s) in spacing.iter_mut().enumerate().take(dim) {
            let direction = directions.as_ref().and_then(|d| d[a].as_ref());
            *s = match (direction, spacings.as_ref().map(|s| s[a])) {
                (Some(v), _) => {
                    let aligned =
                        a < v.len() && v.iter().enumerate().all(|(j, &c)| (j == a) == (c != 0.0));
                    if !(aligned && v[a].is_finite()) {
                        return Err(self.err(
                            Field::SpaceDirections,
                            format!(
                                "axis {a} points along {v:?}; only axis-aligned grids are \
                                 supported (axis i must point along world axis i)"
                            ),
                        ));
                    }
                    v[a]
                }
                (None, s) if directions.is_some() && s.is_none_or(f64::is_nan) => {
                    return Err(self.err(
                        Field::SpaceDirections,
                        format!(
                            "axis {a} has direction 'none' and no spacing: 'none' marks a \
                             non-spatial axis, yet every axis of a scalar grid is spatial \
                             (give its vector, or its spacing in 'spacings')"
                        ),
                    ))
                }
                (None, Some(s)) if s.is_nan() => 1.0,
                (None, Some(s)) if s.is_finite() && s != 0.0 => s,
                (None, Some(s)) => {
                    return Err(self.err(
                        Field::Spacings,
                        format!("spacing {s} of axis {a} must be finite and non-zero"),
                    ))
                }
                (None, None) => 1.0,
            };
        }
        let mut origin = [0.0; 3];
        if let Some(value) = self.get(Field::SpaceOrigin) {
            let f = Field::SpaceOrigin;
            let sdim =
                sdim.ok_or_else(|| self.err(f, "needs a 'space' or 'space dimension' field"))?;
            match vectors(value).as_deref() {
                Some([Some(v)]) if v.len() == sdim && v.iter().all(|c| c.is_finite()) => {
                    origin[..sdim].copy_from_slice(v)
                }
                _ => {
                    return Err(self.err(f, format!("expected one vector of {sdim} finite numbers")))
                }
            }
        } else if let Some(mins) = mins {
            for (o, m) in origin.iter_mut().zip(mins).filter(|(_, m)| !m.is_nan()) {
                *o = m;
            }
        }
        Ok((spacing, origin))
    }
}

/// Parses a sequence of `(a,b,c)` vectors and `none` entries.
fn vectors(text: &str) -> Option<Vec<Option<Vec<f64>>>> {
    let mut out = Vec::new();
    let mut rest = text.trim_start();
    while !rest.is_empty() {
        if let Some(inner) = rest.strip_prefix('(') {
            let end = inner.find(')')?;
            let v = inner[..end]
                .split(',')
                .map(|c| c.trim().parse().ok())
                .collect::<Option<Vec<f64>>>()?;
            out.push(Some(v));
            rest = inner[end + 1..].trim_start();
        } else {
            let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
            if !rest[..end].eq_ignore_ascii_case("none") {
                return None;
            }
            out.push(None);
            rest = rest[end..].trim_start();
        }
    }
    Some(out)
}
