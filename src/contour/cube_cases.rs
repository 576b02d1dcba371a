//! The marching-cubes case table, derived rather than typed in: for each of
//! the 256 above/below patterns of a cell's corners and each resolution of
//! its ambiguous faces, the contour segments on the six faces are chained
//! into loops and each loop is fanned into triangles.
//!
//! Corner `c` of a cell sits at offset `(c & 1 ^ c >> 1 & 1, c >> 1 & 1, c
//! >> 2)`, the classic numbering: 0 (0,0,0), 1 (1,0,0), 2 (1,1,0), 3
//! (0,1,0), 4–7 the same one layer up. Edges are grouped by axis: 0–3 run
//! along x, 4–7 along y, 8–11 along z (see [`EDGES`]).
//!
//! Because every face's segments are fixed by that face's own corners (and
//! by the asymptotic decider where it is ambiguous), the two cells sharing
//! a face always cut it the same way, so the surface has no cracks; every
//! crossed edge of a cell ends one segment and starts another, so loops
//! close, and each loop becomes a disc: the surface is edge-manifold.

use std::sync::OnceLock;

use super::vtk_cube_cases::VTK_TRIANGLES;
use crate::cube::HEX_FACES;

/// The twelve cell edges as (corner, corner), lower corner first, and the
/// axis each runs along.
pub(crate) const EDGES: [(usize, usize, usize); 12] = [
    (0, 1, 0),
    (3, 2, 0),
    (4, 5, 0),
    (7, 6, 0),
    (0, 3, 1),
    (1, 2, 1),
    (4, 7, 1),
    (5, 6, 1),
    (0, 4, 2),
    (1, 5, 2),
    (3, 7, 2),
    (2, 6, 2),
];

/// The six faces by their corners, counter-clockwise seen from inside the
/// cell: x−, x+, y−, y+, z−, z+ ([`HEX_FACES`] reversed).
pub(crate) const FACES: [[usize; 4]; 6] = inward(HEX_FACES);

const fn inward(faces: [[usize; 4]; 6]) -> [[usize; 4]; 6] {
    let mut out = faces;
    let mut f = 0;
    while f < 6 {
        let [a, b, c, d] = faces[f];
        out[f] = [a, d, c, b];
        f += 1;
    }
    out
}

/// One case: which faces are ambiguous (in decision-bit order) and where
/// its sub-cases start in [`CubeCases::spans`].
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Case {
    /// Bit f set when face f (of [`FACES`]) is ambiguous.
    pub ambiguous: u8,
    /// Index of sub-case 0 in `spans`; sub-case `s` (bit b of `s`: whether
    /// the above corners of the b-th ambiguous face are joined) is at
    /// `first + s`.
    pub first: u16,
    /// Index in `spans` of VTK's triangulation of the case (see
    /// [`super::vtk_cube_cases`]).
    pub vtk: u16,
}

/// One sub-case: its triangles and the loops that need a centre vertex.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Span {
    pub triangles: u16,
    pub num_triangles: u8,
    pub centres: u16,
    pub num_centres: u8,
}

/// Vertex code of a triangle corner: cell edges 0–11, then centre `c` of
/// the sub-case as `CENTRE + c`.
pub(crate) const CENTRE: u8 = 12;

/// The derived table.
pub(crate) struct CubeCases {
    pub cases: [Case; 256],
    /// The sub-cases.
    pub spans: Vec<Span>,
    /// Triangles as triples of vertex codes, facing out of the region above
    /// the iso-value.
    pub triangles: Vec<[u8; 3]>,
    /// Loops that have no triangulation without a forbidden chord (see
    /// [`triangulate`]) and are fanned around a centre vertex instead: the
    /// range of the loop's edges in `rings`. Rare: they pass three
    /// ambiguous faces.
    pub centres: Vec<(u16, u8)>,
    pub rings: Vec<u8>,
    /// Per case, the crossed edges as a bit mask (bit e: edge e).
    pub crossed: [u16; 256],
}

/// The table, built on first use (a few microseconds).
pub(crate) fn cube_cases() -> &'static CubeCases {
    static TABLE: OnceLock<CubeCases> = OnceLock::new();
    TABLE.get_or_init(build)
}

fn edge_of(a: usize, b: usize) -> usize {
    EDGES
        .iter()
        .position(|&(p, q, _)| (p, q) == (a, b) || (p, q) == (b, a))
        .expect("adjacent corners")
}

/// Whether face `f` of case `case` is ambiguous (its corners alternate).
pub(crate) fn is_ambiguous(case: usize, f: usize) -> bool {
    let up = FACES[f].map(|c| case >> c & 1);
    up[0] == up[2] && up[1] == up[3] && up[0] != up[1]
}

fn build() -> CubeCases {
    let mut cases = [Case::default(); 256];
    let mut spans = Vec::new();
    let mut triangles = Vec::new();
    let (mut centres, mut rings) = (Vec::new(), Vec::new());
    let mut crossed = [0u16; 256];
    for case in 0..256 {
        let ambiguous: Vec<usize> = (0..6).filter(|&f| is_ambiguous(case, f)).collect();
        cases[case] = Case {
            ambiguous: ambiguous.iter().map(|&f| 1u8 << f).sum(),
            first: spans.len() as u16,
            vtk: 0,
        };
        crossed[case] = EDGES
            .iter()
            .enumerate()
            .filter(|(_, &(a, b, _))| (case >> a & 1) != (case >> b & 1))
            .map(|(e, _)| 1u16 << e)
            .sum();
        for sub in 0..1usize << ambiguous.len() {
            let joined = |f: usize| {
                let b = ambiguous.iter().position(|&g| g == f).expect("ambiguous");
                sub >> b & 1 == 1
            };
            let (start, first_centre) = (triangles.len(), centres.len());
            let lower: Vec<usize> = ambiguous.iter().copied().filter(|f| f % 2 == 0).collect();
            for ring in loops(case, &joined) {
                if !triangulate(&ring, &lower, &mut triangles) {
                    let c = CENTRE + (centres.len() - first_centre) as u8;
                    let k = ring.len();
                    triangles.extend((0..k).map(|i| [ring[i], ring[(i + 1) % k], c]));
                    centres.push((rings.len() as u16, k as u8));
                    rings.extend_from_slice(&ring);
                }
            }
            spans.push(Span {
                triangles: start as u16,
                num_triangles: (triangles.len() - start) as u8,
                centres: first_centre as u16,
                num_centres: (centres.len() - first_centre) as u8,
            });
        }
    }
    for (case, vtk) in cases.iter_mut().zip(VTK_TRIANGLES) {
        case.vtk = spans.len() as u16;
        spans.push(Span {
            triangles: triangles.len() as u16,
            num_triangles: vtk.len() as u8,
            centres: centres.len() as u16,
            num_centres: 0,
        });
        triangles.extend_from_slice(vtk);
    }
    CubeCases {
        cases,
        spans,
        triangles,
        centres,
        rings,
        crossed,
    }
}

/// The contour loops of a cell as sequences of crossed edges, each starting
/// at its lowest edge, in order of that edge.
///
/// On a face, walking its corners counter-clockwise from inside, a segment
/// runs from an edge that leaves the above region to one that enters it,
/// keeping the above corners on its left; that makes every loop wind so its
/// fan triangles face out of the above region.
fn loops(case: usize, joined: &dyn Fn(usize) -> bool) -> Vec<Vec<u8>> {
    let up = |c: usize| case >> c & 1 == 1;
    let mut next = [None::<usize>; 12];
    for (f, q) in FACES.iter().enumerate() {
        // Edge k of the face joins q[k] and q[k+1].
        let edge = |k: usize| edge_of(q[k % 4], q[(k + 1) % 4]);
        let leaves = |k: usize| up(q[k % 4]) && !up(q[(k + 1) % 4]);
        let enters = |k: usize| !up(q[k % 4]) && up(q[(k + 1) % 4]);
        if is_ambiguous(case, f) {
            // Exits at k and k+2; joined above corners: each exit turns to
            // the next entry around the below corner between them,
            // otherwise back to the entry before, around the above corner.
            for k in (0..4).filter(|&k| leaves(k)) {
                let to = if joined(f) { k + 1 } else { k + 3 };
                next[edge(k)] = Some(edge(to));
            }
        } else if let (Some(a), Some(b)) =
            ((0..4).find(|&k| leaves(k)), (0..4).find(|&k| enters(k)))
        {
            next[edge(a)] = Some(edge(b));
        }
    }
    let mut seen = [false; 12];
    let mut rings = Vec::new();
    for e in 0..12 {
        if seen[e] || next[e].is_none() {
            continue;
        }
        let mut ring = Vec::new();
        let mut at = e;
        while !seen[at] {
            seen[at] = true;
            ring.push(at as u8);
            at = next[at].expect("every crossed edge starts a segment");
        }
        debug_assert_eq!(at, e, "segments chain into loops");
        rings.push(ring);
    }
    rings
}

/// Whether cell edges `a` and `b` lie on a common face among `faces`.
fn share_face(a: u8, b: u8, faces: &[usize]) -> bool {
    let on = |e: u8, q: &[usize; 4]| {
        let (p, r, _) = EDGES[e as usize];
        q.contains(&p) && q.contains(&r)
    };
    faces.iter().any(|&f| on(a, &FACES[f]) && on(b, &FACES[f]))
}

/// Triangulates a loop (k − 2 triangles, winding kept) without a diagonal
/// between two vertices on one of the `forbidden` faces: the cell's
/// ambiguous x−, y− and z− faces. A loop that passes an ambiguous face
/// twice may draw a chord across it, and if the neighbour across the face
/// drew the same chord, that edge would have four triangles; so only the
/// cell below a face (for which it is x+, y+ or z+) may. The two vertices
/// on an unambiguous face are joined by a segment, and a chord between
/// vertices on no common face belongs to this cell alone. A fan from the
/// first vertex is taken when it qualifies, else the first valid
/// triangulation of a search over split vertices. Returns false (adding
/// nothing) when there is none.
fn triangulate(ring: &[u8], forbidden: &[usize], out: &mut Vec<[u8; 3]>) -> bool {
    let k = ring.len();
    let chord = |i: usize, j: usize| {
        j == i + 1 || (i, j) == (0, k - 1) || !share_face(ring[i], ring[j], forbidden)
    };
    // ok[i][j]: the chain i..=j closed by chord (i, j) can be triangulated.
    let mut ok = vec![vec![false; k]; k];
    let mut split = vec![vec![0; k]; k];
    for len in 2..k {
        for i in 0..k - len {
            let j = i + len;
            // Prefer the split nearest the fan from i (m = i + 1 first).
            if let Some(m) = (i + 1..j).find(|&m| {
                (m == i + 1 || chord(i, m) && ok[i][m]) && (m + 1 == j || chord(m, j) && ok[m][j])
            }) {
                ok[i][j] = true;
                split[i][j] = m;
            }
        }
    }
    if !ok[0][k - 1] {
        return false;
    }
    let mut stack = vec![(0, k - 1)];
    while let Some((i, j)) = stack.pop() {
        if j < i + 2 {
            continue;
        }
        let m = split[i][j];
        out.push([ring[i], ring[m], ring[j]]);
        stack.push((i, m));
        stack.push((m, j));
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_crossed_edge_is_on_exactly_one_loop() {
        for case in 0..256 {
            let n = (0..6).filter(|&f| is_ambiguous(case, f)).count();
            for sub in 0..1usize << n {
                let amb: Vec<usize> = (0..6).filter(|&f| is_ambiguous(case, f)).collect();
                let joined = |f: usize| sub >> amb.iter().position(|&g| g == f).unwrap() & 1 == 1;
                let mut mask = 0u16;
                for ring in loops(case, &joined) {
                    assert!(ring.len() >= 3, "case {case}: {ring:?}");
                    for &e in &ring {
                        assert_eq!(mask & 1 << e, 0, "case {case}: edge {e} twice");
                        mask |= 1 << e;
                    }
                }
                assert_eq!(mask, cube_cases().crossed[case], "case {case}");
            }
        }
    }

    /// VTK's measured triangulations are discs spanning exactly the loops
    /// of separating every ambiguous face's above corners, wound the same
    /// way: its connectivity is `SeparateAbove`, only the diagonals differ.
    #[test]
    fn vtk_triangles_span_the_separate_above_loops() {
        for (case, vtk) in VTK_TRIANGLES.iter().enumerate() {
            let mut sides: Vec<(u8, u8)> = vtk
                .iter()
                .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
                .collect();
            let inner: Vec<(u8, u8)> = sides
                .iter()
                .copied()
                .filter(|&(a, b)| sides.contains(&(b, a)))
                .collect();
            sides.retain(|s| !inner.contains(s));
            sides.sort_unstable();
            let rings = loops(case, &|_| false);
            let mut expected: Vec<(u8, u8)> = rings
                .iter()
                .flat_map(|r| (0..r.len()).map(move |i| (r[i], r[(i + 1) % r.len()])))
                .collect();
            expected.sort_unstable();
            assert_eq!(sides, expected, "case {case}: boundary of VTK's triangles");
            let discs: usize = rings.iter().map(|r| r.len() - 2).sum();
            assert_eq!(vtk.len(), discs, "case {case}: one disc per loop");
            let span = cube_cases().spans[cube_cases().cases[case].vtk as usize];
            let t = &cube_cases().triangles[span.triangles as usize..];
            assert_eq!(&t[..span.num_triangles as usize], *vtk, "case {case}");
        }
    }

    #[test]
    fn table_sizes() {
        let t = cube_cases();
        let span = |case: usize| t.spans[t.cases[case].first as usize];
        assert_eq!(span(0).num_triangles, 0);
        assert_eq!(span(255).num_triangles, 0);
        // A single corner: one triangle; a face's worth (4 corners): a quad.
        assert_eq!(span(1).num_triangles, 1);
        assert_eq!(span(0x0f).num_triangles, 2);
        // Case 1 faces away from corner 0: edges x (0), y (4), z (8) of
        // corner 0 in the order x, y, z.
        assert_eq!(t.triangles[span(1).triangles as usize], [0, 4, 8]);
        // Offsets fit the u16 fields, and span u16::MAX stays free (it
        // marks cells with a missing corner).
        assert!(
            t.triangles.len() <= usize::from(u16::MAX),
            "{}",
            t.triangles.len()
        );
        assert!(t.spans.len() < usize::from(u16::MAX), "{}", t.spans.len());
        // Centre vertices are rare: count the sub-cases needing one.
        let with_centre = t.spans.iter().filter(|s| s.num_centres > 0).count();
        assert!(
            with_centre > 0 && with_centre * 20 < t.spans.len(),
            "{with_centre} of {}",
            t.spans.len()
        );
    }
}
