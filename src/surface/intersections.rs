//! Self-intersection of triangle surfaces, decided exactly: two triangles
//! intersect when they share a point that is not a vertex or edge they
//! have in common. Candidate pairs come from a uniform grid over the
//! triangles' bounding boxes; each pair is decided by exact 3D and 2D
//! orientation (`tet::predicates::orient`, `robust::orient2d`), so touching,
//! coplanar and folded-over triangles are reported as the geometry says.

use robust::{orient2d, Coord};

use super::SurfaceMesh;
use crate::memory::buffer;
use crate::tet::predicates::orient;
use crate::vec3::{empty_box, union};
use crate::Result;

type P = [f64; 3];

impl SurfaceMesh {
    /// The pairs of faces `(i, j)`, `i < j`, of this triangle mesh that
    /// intersect other than along the vertices and edge they share, at most
    /// `limit` of them (in no particular order): empty when the surface is
    /// free of self-intersections. A repeated triangle counts; faces that
    /// are not triangles are fanned from their first vertex first.
    /// Errors: `OutOfMemory`.
    pub fn self_intersections(&self, limit: usize) -> Result<Vec<(usize, usize)>> {
        intersecting_pairs(self.positions(), &self.triangles(), limit)
    }
}

/// [`SurfaceMesh::self_intersections`] over the triangles `tris` of the
/// points `p` (indices in range).
pub(crate) fn intersecting_pairs(
    p: &[P],
    tris: &[[u32; 3]],
    limit: usize,
) -> Result<Vec<(usize, usize)>> {
    let corner = |t: [u32; 3]| t.map(|v| p[v as usize]);
    let mut boxes = buffer(tris.len(), "triangle boxes")?;
    boxes.extend(
        tris.iter()
            .map(|&t| corner(t).iter().fold(empty_box(), |b, &q| union(b, [q, q]))),
    );
    let mut found = Vec::new();
    Cells::new(&boxes)?.each_pair(&boxes, |i, j| {
        if found.len() < limit && intersect(tris[i], tris[j], corner(tris[i]), corner(tris[j])) {
            found.push((i.min(j), i.max(j)));
        }
        found.len() < limit
    });
    found.sort_unstable();
    Ok(found)
}

fn boxes_meet(a: &[P; 2], b: &[P; 2]) -> bool {
    (0..3).all(|k| a[0][k] <= b[1][k] && b[0][k] <= a[1][k])
}

/// A uniform grid of cells about as large as the mean triangle box, each
/// listing the triangles whose box meets it.
struct Cells {
    lo: P,
    size: P,
    dims: [usize; 3],
    /// The triangles of cell `c` are `items[start[c]..start[c + 1]]`.
    start: Vec<usize>,
    items: Vec<u32>,
}

impl Cells {
    fn new(boxes: &[[P; 2]]) -> Result<Self> {
        let [lo, hi] = boxes.iter().fold(empty_box(), |a, &b| union(a, b));
        let mut mean = [0.0; 3];
        for b in boxes {
            for k in 0..3 {
                mean[k] += (b[1][k] - b[0][k]) / boxes.len() as f64;
            }
        }
        // About one cell per triangle, none thinner than the mean box.
        let cap = (boxes.len().max(1) as f64).cbrt().ceil() as usize * 2;
        let mut dims = [1; 3];
        let mut size = [1.0; 3];
        for k in 0..3 {
            let extent = hi[k] - lo[k];
            if boxes.is_empty() || extent <= 0.0 || !extent.is_finite() {
                continue;
            }
            let n = (extent / (2.0 * mean[k]).max(extent / cap as f64)).floor();
            dims[k] = (n as usize).clamp(1, cap);
            size[k] = extent / dims[k] as f64;
        }
        let mut cells = Cells {
            lo,
            size,
            dims,
            start: Vec::new(),
            items: Vec::new(),
        };
        let total = dims[0] * dims[1] * dims[2];
        let mut count = crate::memory::try_vec::<usize>(total + 1, "intersection cells")?;
        for b in boxes {
            cells.each_cell(b, |c| count[c + 1] += 1);
        }
        for c in 0..total {
            count[c + 1] += count[c];
        }
        let mut items = crate::memory::try_vec::<u32>(count[total], "intersection cell lists")?;
        let mut fill = crate::memory::try_copy(&count, "intersection cells")?;
        for (t, b) in boxes.iter().enumerate() {
            cells.each_cell(b, |c| {
                items[fill[c]] = t as u32;
                fill[c] += 1;
            });
        }
        cells.start = count;
        cells.items = items;
        Ok(cells)
    }

    fn range(&self, b: &[P; 2], k: usize) -> (usize, usize) {
        let at = |x: f64| {
            (((x - self.lo[k]) / self.size[k]).floor().max(0.0) as usize).min(self.dims[k] - 1)
        };
        (at(b[0][k]), at(b[1][k]))
    }

    fn each_cell(&self, b: &[P; 2], mut f: impl FnMut(usize)) {
        let r = [self.range(b, 0), self.range(b, 1), self.range(b, 2)];
        for z in r[2].0..=r[2].1 {
            for y in r[1].0..=r[1].1 {
                for x in r[0].0..=r[0].1 {
                    f(x + self.dims[0] * (y + self.dims[1] * z));
                }
            }
        }
    }

    /// Calls `f` on every pair of triangles whose boxes meet, once: in the
    /// cell that holds the low corner of the boxes' intersection; stops
    /// when `f` returns false.
    fn each_pair(&self, boxes: &[[P; 2]], mut f: impl FnMut(usize, usize) -> bool) {
        for c in 0..self.start.len() - 1 {
            let list = &self.items[self.start[c]..self.start[c + 1]];
            for (n, &i) in list.iter().enumerate() {
                for &j in &list[n + 1..] {
                    let (a, b) = (&boxes[i as usize], &boxes[j as usize]);
                    if !boxes_meet(a, b) {
                        continue;
                    }
                    let low: P = std::array::from_fn(|k| a[0][k].max(b[0][k]));
                    let mut home = 0;
                    self.each_cell(&[low, low], |h| home = h);
                    if home == c && !f(i as usize, j as usize) {
                        return;
                    }
                }
            }
        }
    }
}

/// Whether triangles `s` and `t` (vertex ids, corners `a` and `b`) meet
/// outside what they share (identical triangles always do).
pub(crate) fn intersect(s: [u32; 3], t: [u32; 3], a: [P; 3], b: [P; 3]) -> bool {
    // Quick exit: the unshared corners of one triangle strictly on one side
    // of the other's plane leave them nothing in common but what they share.
    let (in_t, in_s) = (s.map(|v| t.contains(&v)), t.map(|v| s.contains(&v)));
    if in_t.contains(&false) && (one_side(a, b, in_s) || one_side(b, a, in_t)) {
        return false;
    }
    let shared: Vec<(usize, usize)> = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .filter(|&(i, j)| s[i] == t[j])
        .collect();
    match shared.len() {
        0 => {
            (0..3).any(|e| segment_meets_triangle(a[e], a[(e + 1) % 3], b))
                || (0..3).any(|e| segment_meets_triangle(b[e], b[(e + 1) % 3], a))
        }
        1 => {
            let (i, j) = shared[0];
            // The edges opposite the shared vertex, and the edges through it
            // where they run in the other triangle's plane into it.
            segment_meets_triangle(a[(i + 1) % 3], a[(i + 2) % 3], b)
                || segment_meets_triangle(b[(j + 1) % 3], b[(j + 2) % 3], a)
                || (1..3).any(|k| enters(a[i], a[(i + k) % 3], b, j))
                || (1..3).any(|k| enters(b[j], b[(j + k) % 3], a, i))
        }
        2 => {
            // Folded onto each other: the far vertices coplanar and on the
            // same side of the shared edge.
            let far_a = (0..3)
                .find(|&i| !shared.iter().any(|s| s.0 == i))
                .unwrap_or(0);
            let far_b = (0..3)
                .find(|&j| !shared.iter().any(|s| s.1 == j))
                .unwrap_or(0);
            let (e0, e1) = (a[shared[0].0], a[shared[1].0]);
            orient(a[0], a[1], a[2], b[far_b]) == 0.0 && {
                let axis = drop_axis(a);
                let q = |p: P| flat(p, axis);
                let side = |p: P| orient2d(q(e0), q(e1), q(p)).signum();
                side(a[far_a]) == side(b[far_b])
            }
        }
        _ => true,
    }
}

/// Whether the corners of `pts` not marked `skip` all lie strictly on one
/// side of the plane of `plane`.
fn one_side(plane: [P; 3], pts: [P; 3], skip: [bool; 3]) -> bool {
    let mut side = 0.0;
    for (&x, &skip) in pts.iter().zip(&skip) {
        if skip {
            continue;
        }
        let o = orient(plane[0], plane[1], plane[2], x);
        if o == 0.0 || o * side < 0.0 {
            return false;
        }
        side = o;
    }
    true
}

/// Whether the segment from `v` (vertex `j` of triangle `t`) to `x` runs
/// into `t` beyond `v`: `x` in `t`'s plane and the direction inside the
/// closed angle of `t` at `v`.
fn enters(v: P, x: P, t: [P; 3], j: usize) -> bool {
    if orient(t[0], t[1], t[2], x) != 0.0 {
        return false;
    }
    let axis = drop_axis(t);
    let q = |p: P| flat(p, axis);
    let (w1, w2) = (t[(j + 1) % 3], t[(j + 2) % 3]);
    let s = orient2d(q(v), q(w1), q(w2)).signum();
    orient2d(q(v), q(w1), q(x)) * s >= 0.0 && orient2d(q(v), q(x), q(w2)) * s >= 0.0
}

/// The coordinate to drop so that triangle `t` projects without
/// degenerating (exactly: its projected orientation is nonzero), if any.
fn drop_axis(t: [P; 3]) -> usize {
    (0..3)
        .rev()
        .find(|&k| orient2d(flat(t[0], k), flat(t[1], k), flat(t[2], k)) != 0.0)
        .unwrap_or(2)
}

fn flat(p: P, axis: usize) -> Coord<f64> {
    let (u, v) = match axis {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    Coord { x: p[u], y: p[v] }
}

/// Whether the closed segment (p, q) meets the closed triangle `t`.
fn segment_meets_triangle(p: P, q: P, t: [P; 3]) -> bool {
    let (op, oq) = (orient(t[0], t[1], t[2], p), orient(t[0], t[1], t[2], q));
    if op * oq > 0.0 {
        return false;
    }
    if op == 0.0 && oq == 0.0 {
        let axis = drop_axis(t);
        let f = |x: P| flat(x, axis);
        let inside = |x: P| {
            let s = orient2d(f(t[0]), f(t[1]), f(t[2])).signum();
            (0..3).all(|e| orient2d(f(t[e]), f(t[(e + 1) % 3]), f(x)) * s >= 0.0)
        };
        return inside(p)
            || inside(q)
            || (0..3).any(|e| segments_meet_2d(f(p), f(q), f(t[e]), f(t[(e + 1) % 3])));
    }
    let s = [
        orient(p, q, t[0], t[1]),
        orient(p, q, t[1], t[2]),
        orient(p, q, t[2], t[0]),
    ];
    s.iter().all(|&x| x >= 0.0) || s.iter().all(|&x| x <= 0.0)
}

fn segments_meet_2d(a: Coord<f64>, b: Coord<f64>, c: Coord<f64>, d: Coord<f64>) -> bool {
    let (o1, o2) = (orient2d(a, b, c), orient2d(a, b, d));
    let (o3, o4) = (orient2d(c, d, a), orient2d(c, d, b));
    let within = |a: Coord<f64>, b: Coord<f64>, p: Coord<f64>| {
        p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
    };
    (o1 * o2 < 0.0 && o3 * o4 < 0.0)
        || (o1 == 0.0 && within(a, b, c))
        || (o2 == 0.0 && within(a, b, d))
        || (o3 == 0.0 && within(c, d, a))
        || (o4 == 0.0 && within(c, d, b))
}

#[cfg(test)]
mod tests {
    use super::intersect;

    const A: [f64; 3] = [0.0, 0.0, 1.0];
    const B: [f64; 3] = [4.0, 0.0, 1.0];
    const C: [f64; 3] = [0.0, 4.0, 1.0];

    /// Triangles sharing an edge: coplanar and folded onto each other they
    /// meet; opened out, or tilted off the plane by any amount, they do not
    /// (the quick one-side exit must not take an exact zero for a side).
    #[test]
    fn shared_edges_meet_only_when_folded() {
        let s = [0, 1, 2];
        let folded = [1.0, 1.0, 1.0];
        let opened = [2.0, -3.0, 1.0];
        let tilted = [1.0, 1.0, 1.0 + 1e-12];
        assert!(intersect(s, [1, 0, 3], [A, B, C], [B, A, folded]));
        assert!(!intersect(s, [1, 0, 3], [A, B, C], [B, A, opened]));
        assert!(!intersect(s, [1, 0, 3], [A, B, C], [B, A, tilted]));
    }

    /// Triangles sharing a vertex meet where one passes through the other,
    /// not where they only touch at the vertex, coplanar or not.
    #[test]
    fn shared_vertices_meet_only_beyond_the_vertex() {
        let s = [0, 1, 2];
        let through = [A, [1.0, 1.0, 0.0], [1.0, 1.0, 2.0]];
        let away = [A, [-1.0, -1.0, 0.0], [-1.0, -2.0, 2.0]];
        let flat_inside = [A, [1.0, 1.0, 1.0], [2.0, 1.0, 1.0]];
        let flat_outside = [A, [-1.0, -1.0, 1.0], [-2.0, -1.0, 1.0]];
        assert!(intersect(s, [0, 3, 4], [A, B, C], through));
        assert!(!intersect(s, [0, 3, 4], [A, B, C], away));
        assert!(intersect(s, [0, 3, 4], [A, B, C], flat_inside));
        assert!(!intersect(s, [0, 3, 4], [A, B, C], flat_outside));
    }

    /// Unrelated triangles: crossing, parallel apart, coplanar overlapping.
    #[test]
    fn disjoint_ids_meet_where_the_triangles_do() {
        let s = [0, 1, 2];
        let t = [3, 4, 5];
        let crossing = [[1.0, 1.0, 0.0], [1.0, 1.0, 2.0], [1.5, -3.0, 1.0]];
        let parallel = [[0.0, 0.0, 2.0], [4.0, 0.0, 2.0], [0.0, 4.0, 2.0]];
        let overlapping = [[1.0, 1.0, 1.0], [5.0, 1.0, 1.0], [1.0, 5.0, 1.0]];
        assert!(intersect(s, t, [A, B, C], crossing));
        assert!(!intersect(s, t, [A, B, C], parallel));
        assert!(intersect(s, t, [A, B, C], overlapping));
    }
}
