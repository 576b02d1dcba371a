use super::shapes::hex_block as block;
use super::*;
use crate::error::expect_error;

#[test]
fn block_topology_counts() {
    let m = block([3, 2, 4], [1.0; 3]).unwrap();
    let (level, face_cells) = link(m.num_vertices(), m.hexes()).unwrap();
    let [a, b, c] = [3usize, 2, 4];
    let edges = a * (b + 1) * (c + 1) + (a + 1) * b * (c + 1) + (a + 1) * (b + 1) * c;
    let faces = (a + 1) * b * c + a * (b + 1) * c + a * b * (c + 1);
    assert_eq!(level.edges.len(), edges);
    assert_eq!(level.faces.len(), faces);
    let boundary = face_cells.iter().filter(|c| c[1] == NONE).count();
    assert_eq!(boundary, 2 * (a * b + b * c + a * c));
    // Each face's edges join its consecutive vertices.
    for (f, q) in level.faces.iter().enumerate() {
        for k in 0..4 {
            let e = level.edges[level.face_edges[f][k] as usize];
            let mut want = [q[k], q[(k + 1) % 4]];
            want.sort_unstable();
            assert_eq!(e, want);
        }
    }
}

#[test]
fn boundary_is_outward_and_closed() {
    let m = block([2, 2, 2], [1.0, 2.0, 0.5]).unwrap();
    let (s, original) = m.boundary().unwrap();
    assert_eq!(s.num_faces(), 24);
    assert_eq!(original.len(), 27 - 1);
    // Outward: the signed volume of the closed surface is the block's.
    let p = s.positions();
    let volume: f64 = s
        .faces()
        .map(|q| {
            let t = |a: usize, b: usize, c: usize| {
                let (a, b, c) = (p[q[a] as usize], p[q[b] as usize], p[q[c] as usize]);
                a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                    + a[2] * (b[0] * c[1] - b[1] * c[0])
            };
            (t(0, 1, 2) + t(0, 2, 3)) / 6.0
        })
        .sum();
    assert!((volume - 2.0 * 4.0 * 1.0).abs() < 1e-12, "{volume}");
}

#[test]
fn bad_hexes_are_refused() {
    let m = block([1, 1, 1], [1.0; 3]).unwrap();
    let p = m.positions().to_vec();
    let h = m.hexes()[0];
    // Mirrored: every corner Jacobian negative.
    let mirrored = [h[4], h[5], h[6], h[7], h[0], h[1], h[2], h[3]];
    let e = HexMesh::new(p.clone(), vec![mirrored]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Degenerate);
    assert!(
        e.message.contains("hex 0") && e.message.contains("inverted"),
        "{}",
        e.message
    );
    // Flattened: the top face on the bottom one.
    let mut flat = p.clone();
    for v in &h[4..] {
        flat[*v as usize][2] = 0.0;
    }
    let e = HexMesh::new(flat, vec![h]).unwrap_err();
    assert!(e.message.contains("degenerate"), "{}", e.message);
    expect_error(
        HexMesh::new(p.clone(), vec![[0, 1, 2, 3, 4, 5, 6, 8]]),
        ErrorKind::InvalidArgument,
        "vertex 8",
    );
    let e = HexMesh::new(p.clone(), vec![[0, 1, 2, 3, 4, 5, 6, 6]]).unwrap_err();
    assert!(e.message.contains("repeats vertex 6"), "{}", e.message);
    let mut nan = p.clone();
    nan[3][1] = f64::NAN;
    assert!(HexMesh::new(nan, vec![h]).is_err());
    // Three hexes on one face: a 2 × 1 × 1 block and a third hex.
    let two = block([2, 1, 1], [1.0; 3]).unwrap();
    let mut p = two.positions().to_vec();
    let mut hexes = two.hexes().to_vec();
    let shared: Vec<u32> = (0..p.len() as u32)
        .filter(|&v| p[v as usize][0] == 1.0)
        .collect();
    assert_eq!(shared.len(), 4);
    let face_of = |hx: &[u32; 8]| -> Option<usize> {
        HEX_FACES
            .iter()
            .position(|q| q.iter().all(|&c| shared.contains(&hx[c])))
    };
    // A third hex on the shared face, overlapping hex 0 (its other corners
    // halfway into hex 0): valid on its own, one use too many for the face.
    let f = face_of(&hexes[0]).unwrap();
    let mut third = hexes[0];
    for c in 0..8 {
        if !HEX_FACES[f].contains(&c) {
            let q = p[third[c] as usize];
            p.push([q[0] + 0.5, q[1], q[2]]);
            third[c] = p.len() as u32 - 1;
        }
    }
    hexes.push(third);
    expect_error(
        HexMesh::new(p, hexes),
        ErrorKind::Degenerate,
        "non-manifold face",
    );
}

#[test]
fn corner_jacobians_of_a_box_are_its_volume() {
    let m = block([1, 1, 1], [2.0, 3.0, 0.5]).unwrap();
    let j = corner_jacobians(&m.corners(0));
    assert!(j.iter().all(|&x| (x - 3.0).abs() < 1e-12), "{j:?}");
    assert!((m.min_jacobian() - 3.0).abs() < 1e-12);
}

#[test]
fn smoke_subdivide() {
    use crate::subdiv::{subdivide_hex, HexTags, MlcsOptions};
    let m = block([2, 2, 2], [1.0; 3]).unwrap();
    let r = subdivide_hex(&m, 2, &HexTags::default(), &MlcsOptions::default()).unwrap();
    assert_eq!(r.num_hexes(), 8 * 64);
    assert!(r.min_jacobian() > 0.0);
    HexMesh::new(r.positions().to_vec(), r.hexes().to_vec()).unwrap();
}

/// `mesh` with hex `h`'s corners relabelled by rotation `h mod 24` of
/// the cube (orientation kept), so neighbours see their shared faces and
/// edges from every corner and in both directions.
pub(super) fn rotated(mesh: &HexMesh) -> HexMesh {
    let corner = |b: [u8; 3]| CORNER_BITS.iter().position(|&c| c == b).unwrap();
    // Quarter turns about z and x generate the 24 rotations.
    let turns: [fn([u8; 3]) -> [u8; 3]; 2] = [|[x, y, z]| [1 - y, x, z], |[x, y, z]| [x, 1 - z, y]];
    let mut rotations: Vec<[usize; 8]> = vec![std::array::from_fn(|i| i)];
    let mut k = 0;
    while k < rotations.len() {
        for t in turns {
            let r: [usize; 8] = std::array::from_fn(|i| corner(t(CORNER_BITS[rotations[k][i]])));
            if !rotations.contains(&r) {
                rotations.push(r);
            }
        }
        k += 1;
    }
    assert_eq!(rotations.len(), 24);
    let hexes = mesh
        .hexes()
        .iter()
        .enumerate()
        .map(|(h, q)| rotations[h % 24].map(|i| q[i]))
        .collect();
    HexMesh::new(mesh.positions().to_vec(), hexes).unwrap()
}

#[test]
fn refining_twice_numbers_as_two_refines() {
    // An extraordinary edge (ring), an L-shape and hexes seeing their
    // neighbours in every orientation.
    for m in [
        shapes::hex_ring(5, 2).unwrap(),
        shapes::hex_l_block(3, 2, 2).unwrap(),
        rotated(&block([3, 3, 3], [1.0; 3]).unwrap()),
    ] {
        let (level, _) = link(m.num_vertices(), m.hexes()).unwrap();
        let twice = refine::refine_twice(&level);
        let child = refine(&level, true);
        assert_eq!(twice, refine(&child, false).hexes);
        assert_eq!(twice.len(), 64 * m.num_hexes());
    }
}
