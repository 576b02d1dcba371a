//! Tetrahedralization of regular and curvilinear grids: each hexahedral cell
//! is split into 5 or 6 tets whose diagonals agree on every shared face, so
//! the result is a conforming mesh on the grid's own vertices.
//!
//! Cell corner `n` is the vertex at offset `(n & 1, (n >> 1) & 1, n >> 2)`
//! along (i, j, k). Tets are emitted cell by cell in x-fastest cell order,
//! the tets of one cell consecutively, all positively oriented.

use crate::attributes::NamedArray;
use rayon::prelude::*;

use super::quality::tet_quality;
use super::TetData;
use crate::grid::{CurvilinearGrid, Grid};
use crate::{parallel, Error, Result};

/// How each cell is split.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellSplit {
    /// A central tet (volume 1/3 of the cell) and 4 corner tets. The central
    /// tet joins the 4 corners whose global i + j + k is even, so cells of
    /// even and odd i + j + k use mirror patterns (a checkerboard) and every
    /// face diagonal joins two even vertices.
    Five,
    /// Freudenthal–Kuhn split: 6 tets of equal volume sharing the diagonal
    /// from corner (0,0,0) to (1,1,1); every face diagonal joins the face's
    /// lowest and highest corners.
    Six,
}

impl CellSplit {
    /// Tets per cell.
    pub fn tets_per_cell(self) -> usize {
        match self {
            CellSplit::Five => 5,
            CellSplit::Six => 6,
        }
    }
}

/// Kuhn tets: paths 000 → 111 along the 6 axis permutations, ordered positively.
const SIX: [[usize; 4]; 6] = [
    [0, 1, 3, 7],
    [0, 5, 1, 7],
    [0, 3, 2, 7],
    [0, 2, 6, 7],
    [0, 4, 5, 7],
    [0, 6, 4, 7],
];

/// Five tets of a cell with even i + j + k: the central tet on the even
/// corners 0, 3, 5, 6, then the corner tets at 1, 2, 4, 7.
const FIVE_EVEN: [[usize; 4]; 5] = [
    [0, 5, 3, 6],
    [1, 0, 5, 3],
    [2, 0, 3, 6],
    [4, 0, 6, 5],
    [7, 3, 5, 6],
];

/// The mirror image of [`FIVE_EVEN`] in x, for cells with odd i + j + k
/// (two vertices swapped to keep the tets positive).
const FIVE_ODD: [[usize; 4]; 5] = mirror_x(FIVE_EVEN);

const fn mirror_x(tets: [[usize; 4]; 5]) -> [[usize; 4]; 5] {
    let mut out = [[0; 4]; 5];
    let mut t = 0;
    while t < 5 {
        let [a, b, c, d] = tets[t];
        out[t] = [b ^ 1, a ^ 1, c ^ 1, d ^ 1];
        t += 1;
    }
    out
}

/// Largest number of tets a grid may produce.
const MAX_TETS: usize = 1 << 30;

/// Checks the index limits; returns the number of vertices and of tets.
fn mesh_sizes(dims: [usize; 3], split: CellSplit) -> Result<(usize, usize)> {
    let vertices = crate::grid::vertex_count(dims).ok_or_else(|| {
        Error::invalid(format!(
            "grid {dims:?} has more than {} vertices, the limit of u32 mesh indices",
            u32::MAX
        ))
    })?;
    let tets = dims
        .iter()
        .try_fold(split.tets_per_cell(), |n, &d| {
            n.checked_mul(d.saturating_sub(1))
        })
        .filter(|&n| n <= MAX_TETS)
        .ok_or_else(|| {
            Error::invalid(format!(
                "grid {dims:?} split into {} tets per cell gives more than 2^30 tets",
                split.tets_per_cell()
            ))
        })?;
    Ok((vertices, tets))
}

/// `f(0), …, f(n − 1)` computed in parallel on Tessera's pool.
fn par_collect<T: Send>(
    n: usize,
    what: &str,
    f: impl Fn(usize) -> T + Sync + Send,
) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| Error::out_of_memory(format!("cannot allocate {n} {what}")))?;
    parallel::install(|| v.par_extend((0..n).into_par_iter().map(f)))?;
    Ok(v)
}

/// The tets of a grid of `dims` vertices; `flip` swaps the first two
/// vertices of each (for left-handed grids).
fn grid_tets(dims: [usize; 3], split: CellSplit, flip: bool) -> Result<Vec<[u32; 4]>> {
    let (_, count) = mesh_sizes(dims, split)?;
    let [nx, ny, _] = dims;
    let (cx, cy) = (nx - 1, ny - 1);
    let (sy, sz) = (nx, nx * ny);
    let offsets = [0, 1, sy, sy + 1, sz, sz + 1, sz + sy, sz + sy + 1];
    let per = split.tets_per_cell();
    par_collect(count, "tets", |t| {
        let cell = t / per;
        let (i, j, k) = (cell % cx, (cell / cx) % cy, cell / (cx * cy));
        let corners = match split {
            CellSplit::Six => SIX[t % per],
            CellSplit::Five if (i + j + k) % 2 == 0 => FIVE_EVEN[t % per],
            CellSplit::Five => FIVE_ODD[t % per],
        };
        let base = i + sy * j + sz * k;
        // Fits: every vertex index is below the vertex count ≤ u32::MAX.
        let mut tet = corners.map(|c| (base + offsets[c]) as u32);
        if flip {
            tet.swap(0, 1);
        }
        tet
    })
}

fn mesh(points: Vec<[f64; 3]>, tets: Vec<[u32; 4]>, samples: &[f32]) -> Result<TetData> {
    let values = par_collect(samples.len(), "vertex samples", |v| samples[v] as f64)?;
    Ok(TetData {
        points,
        tets,
        point_attributes: vec![NamedArray {
            name: "scalars".into(),
            values,
        }],
        ..TetData::default()
    })
}

/// Splits every cell of a regular grid into tets. The vertices are the grid's
/// vertices in grid order (world units), with the samples as the point
/// attribute "scalars" (f64). A grid that is flat (one vertex on some axis)
/// gives no tets.
///
/// Errors: `InvalidArgument` for more than u32::MAX vertices or 2^30 tets;
/// `OutOfMemory`; `Internal` if the thread pool cannot be built.
pub fn tetrahedralize_grid(grid: &Grid, split: CellSplit) -> Result<TetData> {
    let dims = grid.dims();
    let (n, _) = mesh_sizes(dims, split)?;
    let tets = grid_tets(dims, split, false)?;
    let [nx, ny, _] = dims;
    let points = par_collect(n, "vertices", |v| {
        grid.position(v % nx, (v / nx) % ny, v / (nx * ny))
    })?;
    mesh(points, tets, grid.values())
}

/// Splits every cell of a curvilinear grid into tets, with the same topology
/// as [`tetrahedralize_grid`]. For a left-handed grid (negatively oriented
/// cells) two vertices of every tet are swapped, so the tets of undistorted
/// cells are positive; a strongly distorted cell may still give a flat or
/// inverted tet, which is emitted as it is (the mesh builder reports it).
///
/// Errors: as [`tetrahedralize_grid`].
pub fn tetrahedralize_curvilinear(grid: &CurvilinearGrid, split: CellSplit) -> Result<TetData> {
    let dims = grid.dims();
    let (n, _) = mesh_sizes(dims, split)?;
    let p = grid.points();
    // The grid's orientation: the sign of the Jacobian at corner 0 of cell 0
    // (the grid was validated to have one sign at every corner of every cell).
    let [nx, ny, _] = dims;
    let left_handed = tet_quality(&[p[0], p[1], p[nx], p[nx * ny]]).volume < 0.0;
    let tets = grid_tets(dims, split, left_handed)?;
    let points = par_collect(n, "vertices", |v| p[v])?;
    mesh(points, tets, grid.values())
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;
    use crate::tet::quality::quality_stats;

    const SPLITS: [CellSplit; 2] = [CellSplit::Five, CellSplit::Six];

    /// Face f of a tet, opposite vertex f, outward for a positive tet.
    const FACES: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [1, 0, 2]];

    /// Checks that the tets form a conforming mesh of the cells of a grid of
    /// `dims` vertices: every triangle is shared by two tets with opposite
    /// orientations, except 2 triangles per boundary quad, each lying in a
    /// boundary plane of the grid.
    fn assert_conforming(dims: [usize; 3], tets: &[[u32; 4]]) {
        // Sorted triple → orientations (parity of the sorting permutation).
        let mut faces: HashMap<[u32; 3], Vec<bool>> = HashMap::new();
        for t in tets {
            for f in FACES {
                let mut tri = f.map(|i| t[i]);
                let mut odd = false;
                for (a, b) in [(0, 1), (1, 2), (0, 1)] {
                    if tri[a] > tri[b] {
                        tri.swap(a, b);
                        odd = !odd;
                    }
                }
                faces.entry(tri).or_default().push(odd);
            }
        }
        let ijk = |v: u32| {
            let v = v as usize;
            [
                v % dims[0],
                (v / dims[0]) % dims[1],
                v / (dims[0] * dims[1]),
            ]
        };
        let mut boundary = 0;
        for (tri, sides) in &faces {
            match sides[..] {
                [a, b] => assert_ne!(a, b, "{tri:?} is not shared with opposite orientation"),
                [_] => {
                    boundary += 1;
                    let c = tri.map(ijk);
                    let on_plane = (0..3).any(|a| {
                        [0, dims[a] - 1]
                            .iter()
                            .any(|&e| c.iter().all(|p| p[a] == e))
                    });
                    assert!(on_plane, "boundary triangle {tri:?} is inside the grid");
                }
                _ => panic!("{tri:?} is shared by {} tets", sides.len()),
            }
        }
        let [cx, cy, cz] = dims.map(|d| d - 1);
        assert_eq!(boundary, 2 * 2 * (cx * cy + cy * cz + cz * cx));
    }

    fn regular(dims: [usize; 3], f: impl Fn([f64; 3]) -> f32) -> Grid {
        let (origin, spacing) = ([-1.5, 0.25, 3.0], [0.5, 0.25, 2.0]);
        let mut values = Vec::new();
        for k in 0..dims[2] {
            for j in 0..dims[1] {
                for i in 0..dims[0] {
                    let ijk = [i, j, k];
                    values.push(f(std::array::from_fn(|a| {
                        origin[a] + ijk[a] as f64 * spacing[a]
                    })));
                }
            }
        }
        Grid::new(dims, origin, spacing, values).unwrap()
    }

    #[test]
    fn templates_are_positive_and_fill_the_cube() {
        let cube: [[f64; 3]; 8] =
            std::array::from_fn(|n| [(n & 1) as f64, ((n >> 1) & 1) as f64, (n >> 2) as f64]);
        let volumes = |tets: &[[usize; 4]]| -> Vec<f64> {
            tets.iter()
                .map(|t| tet_quality(&t.map(|c| cube[c])).volume)
                .collect()
        };
        assert_eq!(volumes(&SIX), [1.0 / 6.0; 6]);
        for five in [FIVE_EVEN, FIVE_ODD] {
            assert_eq!(
                volumes(&five),
                [1.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0, 1.0 / 6.0, 1.0 / 6.0]
            );
        }
        // The central tets join the corners of even and of odd local parity.
        let parity = |c: usize| c.count_ones() % 2;
        assert!(FIVE_EVEN[0].iter().all(|&c| parity(c) == 0));
        assert!(FIVE_ODD[0].iter().all(|&c| parity(c) == 1));
    }

    #[test]
    fn regular_grid_gives_a_conforming_positive_mesh() {
        let dims = [4, 3, 5];
        let cells = 3 * 2 * 4;
        let grid = regular(dims, |_| 0.0);
        let cell_volume = 0.5 * 0.25 * 2.0;
        for split in SPLITS {
            let mesh = tetrahedralize_grid(&grid, split).unwrap();
            assert_eq!(mesh.tets.len(), split.tets_per_cell() * cells);
            assert_eq!(mesh.points.len(), 60);
            for (v, p) in mesh.points.iter().enumerate() {
                assert_eq!(*p, grid.position(v % 4, (v / 4) % 3, v / 12));
            }
            let s = quality_stats(&mesh.points, &mesh.tets).unwrap();
            // Each tet is 1/6 of a cell, or 1/3 for Five's central tets;
            // positions are exact binary fractions, so are the volumes.
            assert_eq!(s.volume.min, cell_volume / 6.0);
            let largest = if split == CellSplit::Six { 6.0 } else { 3.0 };
            assert_eq!(s.volume.max, cell_volume / largest);
            let total = cell_volume * cells as f64;
            assert!((s.volume.sum - total).abs() <= 1e-12 * total);
            assert_conforming(dims, &mesh.tets);
            // Cell by cell in grid order: tets c·n .. (c + 1)·n lie in cell c.
            for (t, tet) in mesh.tets.iter().enumerate() {
                let c = t / split.tets_per_cell();
                let cell = [c % 3, (c / 3) % 2, c / 6];
                for &v in tet {
                    let v = v as usize;
                    let ijk = [v % 4, (v / 4) % 3, v / 12];
                    assert!(
                        (0..3).all(|a| (cell[a]..=cell[a] + 1).contains(&ijk[a])),
                        "tet {t}"
                    );
                }
            }
        }
    }

    #[test]
    fn samples_become_the_scalars_and_a_linear_field_is_reproduced() {
        let f = |p: [f64; 3]| (2.0 * p[0] - 3.0 * p[1] + 0.25 * p[2] + 1.0) as f32;
        let grid = regular([5, 4, 3], f);
        for split in SPLITS {
            let mesh = tetrahedralize_grid(&grid, split).unwrap();
            let [attr] = &mesh.point_attributes[..] else {
                panic!("one attribute expected");
            };
            assert_eq!(attr.name, "scalars");
            let want: Vec<f64> = grid.values().iter().map(|&v| v as f64).collect();
            assert_eq!(attr.values, want);
            // Interpolate at an interior point of every tet.
            let w = [0.1, 0.2, 0.3, 0.4];
            for t in &mesh.tets {
                let p: [f64; 3] = std::array::from_fn(|a| {
                    (0..4).map(|c| w[c] * mesh.points[t[c] as usize][a]).sum()
                });
                let v: f64 = (0..4).map(|c| w[c] * attr.values[t[c] as usize]).sum();
                let exact = 2.0 * p[0] - 3.0 * p[1] + 0.25 * p[2] + 1.0;
                assert!((v - exact).abs() < 1e-12, "{v} vs {exact}");
            }
        }
    }

    #[test]
    fn flat_grid_gives_no_tets() {
        let grid = regular([1, 3, 3], |_| 1.0);
        let mesh = tetrahedralize_grid(&grid, CellSplit::Five).unwrap();
        assert!(mesh.tets.is_empty());
        assert_eq!(mesh.points.len(), 9);
    }

    #[test]
    fn size_limits() {
        // 1025·1025·200 vertices fit u32; 1024²·199 cells give 1.04e9 tets
        // split in 5 (below 2^30) but 1.25e9 split in 6.
        let dims = [1025, 1025, 200];
        assert_eq!(
            mesh_sizes(dims, CellSplit::Five).unwrap(),
            (1025 * 1025 * 200, 5 * 1024 * 1024 * 199)
        );
        let e = mesh_sizes(dims, CellSplit::Six).unwrap_err();
        assert!(e.kind == crate::ErrorKind::InvalidArgument && e.message.contains("2^30"));
        let e = mesh_sizes([65536, 65536, 2], CellSplit::Five).unwrap_err();
        assert!(e.message.contains("vertices"), "{e}");
        assert!(mesh_sizes([usize::MAX, 2, 2], CellSplit::Six).is_err());
    }

    fn curvilinear(dims: [usize; 3], map: impl Fn([f64; 3]) -> [f64; 3]) -> CurvilinearGrid {
        let n = dims.iter().product();
        let points = (0..n)
            .map(|v| {
                let ijk = [
                    v % dims[0],
                    (v / dims[0]) % dims[1],
                    v / (dims[0] * dims[1]),
                ];
                map(ijk.map(|x| x as f64))
            })
            .collect();
        let values = (0..n).map(|v| v as f32).collect();
        CurvilinearGrid::new(dims, points, values).unwrap()
    }

    #[test]
    fn left_handed_curvilinear_grid_gives_positive_tets() {
        // An affine map with determinant −0.994: every cell and every tet of
        // it scales by that factor.
        let a = [[-1.0, 0.3, 0.0], [0.0, 2.0, 0.1], [0.2, 0.0, 0.5]];
        let det = -0.994;
        let dims = [4, 5, 3];
        let grid = curvilinear(dims, |x| {
            std::array::from_fn(|r| (0..3).map(|c| a[r][c] * x[c]).sum::<f64>() + 10.0)
        });
        for split in SPLITS {
            let mesh = tetrahedralize_curvilinear(&grid, split).unwrap();
            assert_eq!(mesh.tets.len(), split.tets_per_cell() * 3 * 4 * 2);
            assert_eq!(mesh.points, grid.points());
            let s = quality_stats(&mesh.points, &mesh.tets).unwrap();
            assert!(s.volume.min > 0.0, "{split:?}: {:?}", s.volume);
            let total = -det * 24.0;
            assert!((s.volume.sum - total).abs() <= 1e-12 * total);
            assert_conforming(dims, &mesh.tets);
            let scalars = &mesh.point_attributes[0].values;
            assert!(scalars.iter().enumerate().all(|(v, &x)| x == v as f64));
        }
    }

    #[test]
    fn warped_curvilinear_grid_keeps_the_regular_topology() {
        let dims = [6, 5, 4];
        let grid = curvilinear(dims, |[i, j, k]| {
            [
                i + 0.1 * (j + k).sin(),
                j + 0.1 * (0.7 * i).cos(),
                k + 0.05 * i * j / 10.0,
            ]
        });
        let box_grid = regular(dims, |_| 0.0);
        for split in SPLITS {
            let mesh = tetrahedralize_curvilinear(&grid, split).unwrap();
            let s = quality_stats(&mesh.points, &mesh.tets).unwrap();
            assert!(s.volume.min > 0.0);
            assert_eq!(
                mesh.tets,
                tetrahedralize_grid(&box_grid, split).unwrap().tets
            );
        }
    }
}
