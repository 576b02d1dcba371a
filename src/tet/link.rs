//! Opposite half-face matching in O(n_v + n_t): every half-face is put in
//! the bucket of its smallest vertex by a counting sort; a bucket holds only
//! faces incident to one vertex (at most its degree), so sorting each bucket
//! by the two remaining vertices is bounded work, and equal triples are
//! neighbours. Buckets are independent and processed in parallel.

use std::sync::atomic::{AtomicU32, Ordering::Relaxed};

use rayon::prelude::*;

use super::mesh::{BOUNDARY, FACE_VERTICES};
use crate::memory::try_vec;
use crate::{Error, ErrorKind, Result};

/// Vertices of half-face `f` of `tet` in half-face order.
#[inline]
fn face(tet: &[u32; 4], f: usize) -> [u32; 3] {
    let l = FACE_VERTICES[f];
    [tet[l[0]], tet[l[1]], tet[l[2]]]
}

/// The face's vertices sorted, and whether sorting took an odd permutation.
#[inline]
fn sorted(v: [u32; 3]) -> ([u32; 3], bool) {
    let [mut a, mut b, mut c] = v;
    let mut odd = false;
    if a > b {
        std::mem::swap(&mut a, &mut b);
        odd = !odd;
    }
    if b > c {
        std::mem::swap(&mut b, &mut c);
        odd = !odd;
    }
    if a > b {
        std::mem::swap(&mut a, &mut b);
        odd = !odd;
    }
    ([a, b, c], odd)
}

/// Views a `u32` slice as atomics for disjoint parallel writes.
pub(crate) fn as_atomic(v: &mut [u32]) -> &[AtomicU32] {
    // SAFETY: AtomicU32 has the size and alignment of u32, and the exclusive
    // borrow guarantees no other access for the returned lifetime.
    unsafe { &*(v as *mut [u32] as *const [AtomicU32]) }
}

/// Links every half-face `4·t + f` to its opposite half-face in the
/// neighbouring tet, or [`BOUNDARY`]. Vertex indices must be below
/// `n_points` and tets must have 4 distinct vertices (the caller checks).
///
/// Errors (kind `Degenerate`, message naming tets and vertices): a face
/// shared by three or more tets (non-manifold), two tets with the same four
/// vertices (duplicates), two tets on the same side of a shared face
/// (overlapping, or inconsistently oriented).
pub fn link_half_faces(tets: &[[u32; 4]], n_points: usize) -> Result<Vec<u32>> {
    let n_faces = tets.len() * 4;
    if n_faces >= BOUNDARY as usize {
        return Err(Error::invalid(format!(
            "{} tets: at most {} are supported",
            tets.len(),
            (BOUNDARY as usize - 1) / 4
        )));
    }
    // Counting sort of half-faces by smallest vertex.
    let mut start: Vec<u32> = try_vec(n_points + 1, "half-face buckets")?;
    {
        let counts = as_atomic(&mut start[1..]);
        tets.par_iter().with_min_len(4096).for_each(|t| {
            for f in 0..4 {
                let min = face(t, f).into_iter().min().unwrap_or(0);
                counts[min as usize].fetch_add(1, Relaxed);
            }
        });
    }
    for i in 1..start.len() {
        start[i] += start[i - 1];
    }
    let mut bucket: Vec<u32> = try_vec(n_faces, "half-face buckets")?;
    {
        let mut cursor: Vec<u32> = try_vec(n_points, "half-face buckets")?;
        cursor.copy_from_slice(&start[..n_points]);
        let cursor = as_atomic(&mut cursor);
        let slots = as_atomic(&mut bucket);
        tets.par_iter()
            .enumerate()
            .with_min_len(4096)
            .for_each(|(t, tet)| {
                for f in 0..4 {
                    let min = face(tet, f).into_iter().min().unwrap_or(0);
                    let slot = cursor[min as usize].fetch_add(1, Relaxed);
                    slots[slot as usize].store((4 * t + f) as u32, Relaxed);
                }
            });
    }
    let mut opposite: Vec<u32> = try_vec(n_faces, "opposite half-faces")?;
    opposite.fill(BOUNDARY);
    let error = {
        let links = as_atomic(&mut opposite);
        let chunk = 2048;
        (0..n_points.div_ceil(chunk))
            .into_par_iter()
            .map(|c| {
                let mut keys: Vec<(u32, u32, u32)> = Vec::new();
                let vertices = c * chunk..((c + 1) * chunk).min(n_points);
                for v in vertices {
                    let entries = &bucket[start[v] as usize..start[v + 1] as usize];
                    keys.clear();
                    keys.extend(entries.iter().map(|&hf| {
                        let (s, _) = sorted(face(&tets[hf as usize / 4], hf as usize % 4));
                        (s[1], s[2], hf)
                    }));
                    keys.sort_unstable();
                    let mut i = 0;
                    while i < keys.len() {
                        let mut j = i + 1;
                        while j < keys.len() && keys[j].0 == keys[i].0 && keys[j].1 == keys[i].1 {
                            j += 1;
                        }
                        if j - i == 2 {
                            if let Err(e) = pair(tets, keys[i].2, keys[i + 1].2) {
                                return Some(e);
                            }
                            links[keys[i].2 as usize].store(keys[i + 1].2, Relaxed);
                            links[keys[i + 1].2 as usize].store(keys[i].2, Relaxed);
                        } else if j - i > 2 {
                            let ts: Vec<String> =
                                keys[i..j].iter().map(|k| (k.2 / 4).to_string()).collect();
                            return Some(Error::new(
                                ErrorKind::Degenerate,
                                format!(
                                    "non-manifold face ({v}, {}, {}): shared by {} tets ({})",
                                    keys[i].0,
                                    keys[i].1,
                                    j - i,
                                    ts.join(", ")
                                ),
                            ));
                        }
                        i = j;
                    }
                }
                None
            })
            .find_first(Option::is_some)
            .flatten()
    };
    match error {
        Some(e) => Err(e),
        None => Ok(opposite),
    }
}

/// Checks that half-faces `h` and `g` (same vertex set) can be neighbours.
fn pair(tets: &[[u32; 4]], h: u32, g: u32) -> Result<()> {
    let (th, tg) = (h as usize / 4, g as usize / 4);
    let (a, b) = (&tets[th], &tets[tg]);
    let (s, odd_h) = sorted(face(a, h as usize % 4));
    let (_, odd_g) = sorted(face(b, g as usize % 4));
    if a[h as usize % 4] == b[g as usize % 4] {
        return Err(Error::new(
            ErrorKind::Degenerate,
            format!("tets {th} and {tg} are duplicates (same four vertices)"),
        ));
    }
    if odd_h == odd_g {
        return Err(Error::new(
            ErrorKind::Degenerate,
            format!(
                "tets {th} and {tg} lie on the same side of their shared face ({}, {}, {}): \
                 they overlap or are inconsistently oriented",
                s[0], s[1], s[2]
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_tet_example() {
        // T = {(0,1,2,3), (0,3,2,4), (3,2,4,6), (3,6,4,5)}: pairs 1↔7, 4↔B, 9↔F.
        let tets = [[0, 1, 2, 3], [0, 3, 2, 4], [3, 2, 4, 6], [3, 6, 4, 5]];
        let opp = link_half_faces(&tets, 7).unwrap();
        let mut expect = [BOUNDARY; 16];
        for (a, b) in [(0x1u32, 0x7u32), (0x4, 0xB), (0x9, 0xF)] {
            expect[a as usize] = b;
            expect[b as usize] = a;
        }
        assert_eq!(opp, expect);
    }

    #[test]
    fn defects_are_reported() {
        let e = link_half_faces(&[[0, 1, 2, 3], [0, 1, 2, 3]], 4).unwrap_err();
        assert!(e.message.contains("duplicates"), "{}", e.message);
        // Three tets on face (0,1,2).
        let e = link_half_faces(&[[0, 1, 2, 3], [1, 0, 2, 4], [1, 0, 2, 5]], 6).unwrap_err();
        assert!(
            e.message.contains("non-manifold face (0, 1, 2)"),
            "{}",
            e.message
        );
        // Same side: (0,1,2,3) and (0,1,2,4) both have 3 and 4 above (0,1,2).
        let e = link_half_faces(&[[0, 1, 2, 3], [0, 1, 2, 4]], 5).unwrap_err();
        assert!(e.message.contains("same side"), "{}", e.message);
    }

    #[test]
    fn parity_of_sorting() {
        assert_eq!(sorted([0, 1, 2]), ([0, 1, 2], false));
        assert_eq!(sorted([0, 2, 1]), ([0, 1, 2], true));
        assert_eq!(sorted([2, 0, 1]), ([0, 1, 2], false));
        assert_eq!(sorted([2, 1, 0]), ([0, 1, 2], true));
    }
}
