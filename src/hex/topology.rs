//! A hex mesh's faces and edges, linked in O(n): every half-face (half-edge)
//! goes to the bucket of its smallest vertex by a counting sort, and each
//! bucket, bounded by that vertex's degree, is sorted by the remaining
//! vertices, so equal faces (edges) are neighbours.

use super::tables::{HEX_EDGES, HEX_FACES, SPLIT};
use crate::memory::try_vec;
use crate::{Error, ErrorKind, Result};

/// No hex on this side of a face.
pub const NONE: u32 = u32::MAX;

/// One level's topology. Faces keep the vertex order of their first hex
/// (outward for it); edges run from the smaller vertex index on level 0 and
/// as the split makes them on refined levels.
#[derive(Debug, Clone, Default)]
pub(crate) struct HexLevel {
    pub num_vertices: usize,
    pub hexes: Vec<[u32; 8]>,
    pub cell_edges: Vec<[u32; 12]>,
    pub cell_faces: Vec<[u32; 6]>,
    pub edges: Vec<[u32; 2]>,
    pub faces: Vec<[u32; 4]>,
    /// Edge `k` of face `f` joins its vertices `k` and `k + 1`.
    pub face_edges: Vec<[u32; 4]>,
}

/// Equal keys grouped: group `g`'s use ids are
/// `members[offsets[g]..offsets[g + 1]]`; `id` is each use's group.
struct Groups {
    id: Vec<u32>,
    offsets: Vec<u32>,
    members: Vec<u32>,
}

impl Groups {
    fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    fn get(&self, g: usize) -> &[u32] {
        &self.members[self.offsets[g] as usize..self.offsets[g + 1] as usize]
    }
}

/// Groups `uses` (a sorted key and a use id each) by equal keys, in the
/// order of their smallest vertex.
fn group<const K: usize>(num_vertices: usize, uses: &[([u32; K], u32)]) -> Result<Groups> {
    let mut start: Vec<u32> = try_vec(num_vertices + 1, "buckets")?;
    for (k, _) in uses {
        start[k[0] as usize + 1] += 1;
    }
    for i in 1..start.len() {
        start[i] += start[i - 1];
    }
    let mut cursor = start.clone();
    let mut bucket: Vec<u32> = try_vec(uses.len(), "buckets")?;
    for (i, (k, _)) in uses.iter().enumerate() {
        bucket[cursor[k[0] as usize] as usize] = i as u32;
        cursor[k[0] as usize] += 1;
    }
    let mut id: Vec<u32> = try_vec(uses.len(), "element ids")?;
    let mut offsets = vec![0u32];
    for v in 0..num_vertices {
        let b = &mut bucket[start[v] as usize..start[v + 1] as usize];
        b.sort_unstable_by_key(|&i| uses[i as usize].0);
        for (j, &i) in b.iter().enumerate() {
            if j > 0 && uses[i as usize].0 != uses[b[j - 1] as usize].0 {
                offsets.push(start[v] + j as u32);
            }
            id[i as usize] = offsets.len() as u32 - 1;
        }
        if !b.is_empty() {
            offsets.push(start[v + 1]);
        }
    }
    let members = bucket.iter().map(|&i| uses[i as usize].1).collect();
    Ok(Groups {
        id,
        offsets,
        members,
    })
}

/// Peak bytes [`link`] holds per hex: its half-edges (12 × 12 bytes) and
/// their groups (12 × 8), the cells' edges (48), half-faces (6 × 20) and
/// their groups (6 × 8), and the faces, edges and incidences it returns
/// (about 3 faces and 3 edges a hex, 40 and 8 bytes each).
pub(crate) const LINK_BYTES_PER_HEX: u128 = 144 + 96 + 48 + 120 + 48 + 3 * 40 + 3 * 8;

/// Links `hexes` (indices below `num_vertices`, eight distinct each):
/// edges, faces and each face's hexes (`6·hex + local face`, [`NONE`]).
///
/// Errors (`Degenerate`): a face shared by three or more hexes, two hexes
/// on the same side of a shared face (overlapping or inconsistently
/// oriented), two hexes with the same face set.
pub(crate) fn link(num_vertices: usize, hexes: &[[u32; 8]]) -> Result<(HexLevel, Vec<[u32; 2]>)> {
    crate::memory::check(hexes.len() as u128 * LINK_BYTES_PER_HEX, || {
        format!("linking {} hexes", hexes.len())
    })?;
    let mut half_edges: Vec<([u32; 2], u32)> = try_vec(hexes.len() * 12, "half-edges")?;
    for (h, hex) in hexes.iter().enumerate() {
        for (le, [a, b]) in HEX_EDGES.iter().enumerate() {
            let (a, b) = (hex[*a], hex[*b]);
            half_edges[12 * h + le] = ([a.min(b), a.max(b)], (12 * h + le) as u32);
        }
    }
    let edge_groups = group(num_vertices, &half_edges)?;
    let edges: Vec<[u32; 2]> = (0..edge_groups.len())
        .map(|g| half_edges[edge_groups.get(g)[0] as usize].0)
        .collect();
    let mut cell_edges = vec![[0u32; 12]; hexes.len()];
    for (u, &e) in edge_groups.id.iter().enumerate() {
        let (h, le) = (half_edges[u].1 as usize / 12, half_edges[u].1 as usize % 12);
        cell_edges[h][le] = e;
    }
    drop(half_edges);

    let mut half_faces: Vec<([u32; 4], u32)> = try_vec(hexes.len() * 6, "half-faces")?;
    for (h, hex) in hexes.iter().enumerate() {
        for (lf, q) in HEX_FACES.iter().enumerate() {
            let mut key = q.map(|c| hex[c]);
            key.sort_unstable();
            half_faces[6 * h + lf] = (key, (6 * h + lf) as u32);
        }
    }
    let face_groups = group(num_vertices, &half_faces)?;
    let quad = |u: u32| HEX_FACES[u as usize % 6].map(|c| hexes[u as usize / 6][c]);
    let mut faces = Vec::with_capacity(face_groups.len());
    let mut face_cells = Vec::with_capacity(face_groups.len());
    let mut face_edges = Vec::with_capacity(face_groups.len());
    for g in (0..face_groups.len()).map(|g| face_groups.get(g)) {
        let first = quad(g[0]);
        if g.len() > 2 {
            let hs: Vec<String> = g.iter().map(|u| (u / 6).to_string()).collect();
            return Err(Error::new(
                ErrorKind::Degenerate,
                format!(
                    "non-manifold face {first:?}: shared by {} hexes ({})",
                    g.len(),
                    hs.join(", ")
                ),
            ));
        }
        if g.len() == 2 {
            let (h0, h1) = (g[0] / 6, g[1] / 6);
            if h0 == h1 {
                return Err(Error::new(
                    ErrorKind::Degenerate,
                    format!("hex {h0} uses face {first:?} twice"),
                ));
            }
            let second = quad(g[1]);
            let s = second.iter().position(|&v| v == first[0]).unwrap_or(0);
            // Opposite sides traverse the face in opposite directions.
            if second[(s + 1) % 4] == first[1] {
                return Err(Error::new(
                    ErrorKind::Degenerate,
                    format!(
                        "hexes {h0} and {h1} lie on the same side of their shared face \
                         {first:?}: they overlap or are inconsistently oriented"
                    ),
                ));
            }
        }
        let (h, lf) = (g[0] as usize / 6, g[0] as usize % 6);
        faces.push(first);
        face_edges.push(SPLIT.face_edges[lf].map(|le| cell_edges[h][le as usize]));
        face_cells.push([g[0], g.get(1).copied().unwrap_or(NONE)]);
    }
    let mut cell_faces = vec![[0u32; 6]; hexes.len()];
    for (u, &f) in face_groups.id.iter().enumerate() {
        let w = half_faces[u].1 as usize;
        cell_faces[w / 6][w % 6] = f;
    }
    let level = HexLevel {
        num_vertices,
        hexes: hexes.to_vec(),
        cell_edges,
        cell_faces,
        edges,
        faces,
        face_edges,
    };
    Ok((level, face_cells))
}
