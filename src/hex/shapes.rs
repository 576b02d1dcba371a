//! Standard hex meshes for tests, benchmarks and the demo.

use super::topology::LINK_BYTES_PER_HEX;
use super::HexMesh;
use crate::memory::try_vec;
use crate::{Error, Result};

/// The hexes of an `n[0] × n[1] × n[2]` grid of unit cells kept by `keep(i,
/// j, k)`, on the used grid points renumbered in grid order (x fastest),
/// cell size `size`.
///
/// Errors: `InvalidArgument` when the grid has more points than 32-bit
/// indices hold; `OutOfMemory` when the block does not fit in memory
/// (checked before allocating).
pub fn hex_grid_block(
    n: [usize; 3],
    size: [f64; 3],
    keep: impl Fn(usize, usize, usize) -> bool,
) -> Result<HexMesh> {
    let total = n
        .iter()
        .try_fold(1usize, |v, &d| v.checked_mul(d.checked_add(1)?))
        .filter(|&t| t < u32::MAX as usize)
        .ok_or_else(|| {
            Error::invalid(format!(
                "a block of {} × {} × {} cells has more vertices than 32-bit indices hold",
                n[0], n[1], n[2]
            ))
        })?;
    let cells = n[0] * n[1] * n[2];
    // The block's hexes, positions and renumbering, then its links.
    crate::memory::check(
        cells as u128 * (32 + LINK_BYTES_PER_HEX) + total as u128 * (24 + 4),
        || format!("a block of {} × {} × {} hexes", n[0], n[1], n[2]),
    )?;
    let id = |x: usize, y: usize, z: usize| (x + (n[0] + 1) * (y + (n[1] + 1) * z)) as u32;
    let mut hexes = Vec::new();
    hexes
        .try_reserve_exact(cells)
        .map_err(|_| Error::out_of_memory(format!("cannot allocate {cells} hexes")))?;
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                if keep(i, j, k) {
                    hexes.push(
                        super::CORNER_BITS
                            .map(|b| id(i + b[0] as usize, j + b[1] as usize, k + b[2] as usize)),
                    );
                }
            }
        }
    }
    let mut new_id: Vec<u32> = try_vec(total, "block vertex ids")?;
    for h in &hexes {
        for &v in h {
            new_id[v as usize] = 1;
        }
    }
    let used = new_id.iter().filter(|&&u| u == 1).count();
    let mut positions = Vec::new();
    positions
        .try_reserve_exact(used)
        .map_err(|_| Error::out_of_memory(format!("cannot allocate {used} vertices")))?;
    for (v, slot) in new_id.iter_mut().enumerate() {
        if *slot == 1 {
            *slot = positions.len() as u32;
            let (x, y, z) = (
                v % (n[0] + 1),
                v / (n[0] + 1) % (n[1] + 1),
                v / ((n[0] + 1) * (n[1] + 1)),
            );
            positions.push([x as f64 * size[0], y as f64 * size[1], z as f64 * size[2]]);
        }
    }
    for h in &mut hexes {
        *h = h.map(|v| new_id[v as usize]);
    }
    HexMesh::new(positions, hexes)
}

/// An `n[0] × n[1] × n[2]` block of cells of size `size` from the origin
/// (errors as [`hex_grid_block`]).
pub fn hex_block(n: [usize; 3], size: [f64; 3]) -> Result<HexMesh> {
    hex_grid_block(n, size, |_, _, _| true)
}

/// An L-shaped block: an `n × n × layers` block of unit cells without its
/// `m × m` corner quadrant at large x and y (m < n).
pub fn hex_l_block(n: usize, m: usize, layers: usize) -> Result<HexMesh> {
    hex_grid_block([n, n, layers], [1.0; 3], |i, j, _| i < n - m || j < n - m)
}

/// A ring of `sectors` hexes around the z axis, `layers` high (unit
/// layers): every hex has the axis segment of its layer as an edge, so the
/// axis is an extraordinary edge of valence `sectors` (3 or more). Each
/// cross-section is a kite: centre, the unit circle at angle 2πi/n, the
/// unit circle halfway to the next, the unit circle at 2π(i + 1)/n.
///
/// Errors as [`hex_grid_block`].
pub fn hex_ring(sectors: usize, layers: usize) -> Result<HexMesh> {
    let n = sectors;
    let per_layer = 1 + 2 * n;
    let cells = (n as u128) * layers as u128;
    let total = per_layer as u128 * (layers as u128 + 1);
    if total >= u32::MAX as u128 {
        return Err(Error::invalid(format!(
            "a ring of {n} × {layers} hexes has more vertices than 32-bit indices hold"
        )));
    }
    crate::memory::check(cells * (32 + LINK_BYTES_PER_HEX) + total * 24, || {
        format!("a ring of {n} × {layers} hexes")
    })?;
    let mut positions = Vec::with_capacity(per_layer * (layers + 1));
    for z in 0..=layers {
        positions.push([0.0, 0.0, z as f64]);
        for k in 0..2 * n {
            let a = std::f64::consts::PI * k as f64 / n as f64;
            positions.push([a.cos(), a.sin(), z as f64]);
        }
    }
    let mut hexes = Vec::with_capacity(n * layers);
    for z in 0..layers {
        let at = |v: usize, up: usize| ((z + up) * per_layer + v) as u32;
        for i in 0..n {
            let (a, m, b) = (1 + 2 * i, 2 + 2 * i, 1 + (2 * i + 2) % (2 * n));
            hexes.push([
                at(0, 0),
                at(a, 0),
                at(m, 0),
                at(b, 0),
                at(0, 1),
                at(a, 1),
                at(m, 1),
                at(b, 1),
            ]);
        }
    }
    HexMesh::new(positions, hexes)
}
