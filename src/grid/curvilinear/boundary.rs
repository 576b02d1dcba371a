//! The boundary surface of a curvilinear grid, made of the bilinear faces of
//! its boundary cells, with a bounding-volume hierarchy for nearest-point
//! queries (the `Clamp` outside mode).

use super::patch::{closest, Closest, Foot};
use crate::vec3::{box_dist2, empty_box, union, Vec3};
use crate::{Error, Result};

/// Faces per leaf of the hierarchy.
const LEAF: usize = 4;
/// Subtrees with more faces than this are built in parallel.
const PARALLEL: usize = 8192;

#[derive(Clone)]
pub(super) struct Boundary {
    /// Vertex ids of each face in patch corner order (u along the first and
    /// v along the second of the face's two axes), in hierarchy order.
    faces: Vec<[u32; 4]>,
    /// Depth-first: an inner node's left child follows it.
    nodes: Vec<Node>,
}

#[derive(Clone, Copy)]
struct Node {
    bounds: [Vec3; 2],
    /// Leaves: `faces[first..first + count]`; inner nodes have `count` 0.
    first: u32,
    count: u32,
    /// Inner nodes: index of the right child.
    right: u32,
}

struct Item {
    face: [u32; 4],
    bounds: [Vec3; 2],
    centroid: Vec3,
}

/// The face of the boundary nearest to a point.
pub(super) struct Nearest {
    /// Vertex ids, patch corner order.
    pub face: [u32; 4],
    pub closest: Closest,
}

impl Boundary {
    pub(super) fn build(dims: [usize; 3], points: &[Vec3]) -> Result<Boundary> {
        let mut items = faces(dims)?
            .into_iter()
            .map(|face| {
                let q = face.map(|v| points[v as usize]);
                let bounds = q.iter().fold(empty_box(), |b, p| union(b, [*p, *p]));
                let centroid = std::array::from_fn(|a| 0.25 * q.iter().map(|p| p[a]).sum::<f64>());
                Item {
                    face,
                    bounds,
                    centroid,
                }
            })
            .collect::<Vec<_>>();
        let nodes = build(&mut items, 0);
        Ok(Boundary {
            faces: items.into_iter().map(|i| i.face).collect(),
            nodes,
        })
    }

    /// The nearest point of the boundary to `p` (the first found on ties).
    pub(super) fn nearest(&self, points: &[Vec3], p: Vec3) -> Nearest {
        // A placeholder: the first face examined replaces it.
        let mut best = Nearest {
            face: self.faces[0],
            closest: Closest {
                uv: [0.0; 2],
                foot: Foot::Corner,
                dist2: f64::INFINITY,
            },
        };
        // Depth-first; the stack holds at most one entry per level (≤ 33 for
        // the at most 2³² faces of a grid).
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let index = stack[top] as usize;
            let node = &self.nodes[index];
            if box_dist2(&node.bounds, p) >= best.closest.dist2 {
                continue;
            }
            if node.count > 0 {
                for f in node.first as usize..(node.first + node.count) as usize {
                    let q = self.corners(points, f);
                    // The patch lies in its corners' box.
                    let bounds = q.iter().fold(empty_box(), |b, x| union(b, [*x, *x]));
                    if box_dist2(&bounds, p) >= best.closest.dist2 {
                        continue;
                    }
                    let c = closest(&q, p);
                    if c.dist2 < best.closest.dist2 {
                        best = Nearest {
                            face: self.faces[f],
                            closest: c,
                        };
                    }
                }
                continue;
            }
            let (left, right) = (index + 1, node.right as usize);
            let dl = box_dist2(&self.nodes[left].bounds, p);
            let dr = box_dist2(&self.nodes[right].bounds, p);
            // The nearer child is popped first.
            let (near, far) = if dl <= dr {
                (left, right)
            } else {
                (right, left)
            };
            stack[top] = far as u32;
            stack[top + 1] = near as u32;
            top += 2;
        }
        best
    }

    fn corners(&self, points: &[Vec3], f: usize) -> [Vec3; 4] {
        self.faces[f].map(|v| points[v as usize])
    }
}

/// The boundary faces: per axis a, the sides at index 0 and n_a − 1.
pub(super) fn faces(dims: [usize; 3]) -> Result<Vec<[u32; 4]>> {
    let mut faces = Vec::new();
    let count: usize = (0..3)
        .map(|a| 2 * (dims[(a + 1) % 3] - 1) * (dims[(a + 2) % 3] - 1))
        .sum();
    faces
        .try_reserve_exact(count)
        .map_err(|_| Error::out_of_memory(format!("cannot allocate {count} boundary faces")))?;
    for a in 0..3 {
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        let (b, c) = (b.min(c), b.max(c));
        for side in [0, dims[a] - 1] {
            for ic in 0..dims[c] - 1 {
                for ib in 0..dims[b] - 1 {
                    let vertex = |db: usize, dc: usize| {
                        let mut ijk = [0; 3];
                        ijk[a] = side;
                        ijk[b] = ib + db;
                        ijk[c] = ic + dc;
                        (ijk[0] + dims[0] * (ijk[1] + dims[1] * ijk[2])) as u32
                    };
                    faces.push([vertex(0, 0), vertex(1, 0), vertex(0, 1), vertex(1, 1)]);
                }
            }
        }
    }
    Ok(faces)
}

/// Builds the hierarchy over `items` (which it reorders), splitting at the
/// median centroid along the longest axis of the centroids' box. `base` is
/// the position of `items` in the whole array. Deterministic: the split
/// order is total (ties on the centroid are broken by the faces' vertex ids,
/// which are unique) and parallel subtrees are joined in a fixed order.
fn build(items: &mut [Item], base: usize) -> Vec<Node> {
    let bounds = items.iter().fold(empty_box(), |b, i| union(b, i.bounds));
    if items.len() <= LEAF {
        return vec![Node {
            bounds,
            first: base as u32,
            count: items.len() as u32,
            right: 0,
        }];
    }
    let cb = items
        .iter()
        .fold(empty_box(), |b, i| union(b, [i.centroid, i.centroid]));
    let axis = (0..3)
        .max_by(|&x, &y| (cb[1][x] - cb[0][x]).total_cmp(&(cb[1][y] - cb[0][y])))
        .unwrap_or(0);
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |x, y| {
        x.centroid[axis]
            .total_cmp(&y.centroid[axis])
            .then_with(|| x.face.cmp(&y.face))
    });
    let large = items.len() > PARALLEL;
    let (l, r) = items.split_at_mut(mid);
    let (left, right) = if large {
        rayon::join(|| build(l, base), || build(r, base + mid))
    } else {
        (build(l, base), build(r, base + mid))
    };
    let shift = |n: Node, by: usize| Node {
        right: if n.count == 0 { n.right + by as u32 } else { 0 },
        ..n
    };
    let mut nodes = Vec::with_capacity(1 + left.len() + right.len());
    nodes.push(Node {
        bounds,
        first: 0,
        count: 0,
        right: (1 + left.len()) as u32,
    });
    let offset = 1 + left.len();
    nodes.extend(left.into_iter().map(|n| shift(n, 1)));
    nodes.extend(right.into_iter().map(|n| shift(n, offset)));
    nodes
}
