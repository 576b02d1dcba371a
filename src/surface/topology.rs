//! The edge table of a surface mesh and the topological checks built on it.

use super::SurfaceMesh;

/// One use of an edge by a face.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EdgeUse {
    /// The face using the edge.
    pub face: usize,
    /// Whether the face runs along the edge from its smaller vertex to its
    /// larger one.
    pub forward: bool,
}

/// The undirected edges of a mesh, sorted by (smaller vertex, larger vertex),
/// each with the faces using it. Built by sorting the directed edges of all
/// faces.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EdgeTable {
    edges: Vec<[u32; 2]>,
    /// Uses of edge `e` are `uses[starts[e]..starts[e + 1]]`, in face order.
    starts: Vec<usize>,
    uses: Vec<EdgeUse>,
}

impl EdgeTable {
    /// The edge table of `mesh` (see [`SurfaceMesh::edges`]).
    pub fn new(mesh: &SurfaceMesh) -> Self {
        let mut directed: Vec<([u32; 2], EdgeUse)> = Vec::with_capacity(mesh.indices().len());
        for (face, f) in mesh.faces().enumerate() {
            for (k, &a) in f.iter().enumerate() {
                let b = f[(k + 1) % f.len()];
                let forward = a < b;
                directed.push(([a.min(b), a.max(b)], EdgeUse { face, forward }));
            }
        }
        // Stable on equal keys: uses stay in face order.
        directed.sort_by_key(|&(e, _)| e);
        let mut edges = Vec::new();
        let mut starts = Vec::new();
        for (i, &(e, _)) in directed.iter().enumerate() {
            if edges.last() != Some(&e) {
                edges.push(e);
                starts.push(i);
            }
        }
        starts.push(directed.len());
        let uses = directed.into_iter().map(|(_, u)| u).collect();
        EdgeTable {
            edges,
            starts,
            uses,
        }
    }

    /// The number of undirected edges.
    pub fn len(&self) -> usize {
        self.edges.len()
    }

    pub fn is_empty(&self) -> bool {
        self.edges.is_empty()
    }

    /// Edge `e` as (smaller vertex, larger vertex).
    pub fn edge(&self, e: usize) -> [u32; 2] {
        self.edges[e]
    }

    /// The faces using edge `e`, in face order.
    pub fn uses(&self, e: usize) -> &[EdgeUse] {
        &self.uses[self.starts[e]..self.starts[e + 1]]
    }

    /// The index of the edge between `a` and `b` (either order), if any.
    pub fn find(&self, a: u32, b: u32) -> Option<usize> {
        self.edges.binary_search(&[a.min(b), a.max(b)]).ok()
    }

    /// The counts of [`Topology`] for `mesh`, whose table this is.
    pub fn topology(&self, mesh: &SurfaceMesh) -> Topology {
        let mut used = vec![false; mesh.num_vertices()];
        for &v in mesh.indices() {
            used[v as usize] = true;
        }
        let mut t = Topology {
            vertices: used.iter().filter(|&&u| u).count(),
            edges: self.len(),
            faces: mesh.num_faces(),
            boundary_edges: 0,
            non_manifold_edges: 0,
            inconsistent_edges: 0,
        };
        for e in 0..self.len() {
            let uses = self.uses(e);
            match uses.len() {
                1 => t.boundary_edges += 1,
                2 if uses[0].forward == uses[1].forward => t.inconsistent_edges += 1,
                2 => {}
                _ => t.non_manifold_edges += 1,
            }
        }
        t
    }
}

/// Counts describing the topology of a mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Topology {
    /// Vertices used by at least one face.
    pub vertices: usize,
    /// Undirected edges.
    pub edges: usize,
    pub faces: usize,
    /// Edges used by exactly one face.
    pub boundary_edges: usize,
    /// Edges used by three faces or more.
    pub non_manifold_edges: usize,
    /// Edges used by two faces running along it in the same direction.
    pub inconsistent_edges: usize,
}

impl Topology {
    /// Every edge is used by at most two faces.
    pub fn is_edge_manifold(&self) -> bool {
        self.non_manifold_edges == 0
    }

    /// Every edge is used by exactly two faces.
    pub fn is_closed(&self) -> bool {
        self.boundary_edges == 0 && self.non_manifold_edges == 0
    }

    /// Every edge shared by two faces is run in opposite directions by
    /// them, and no edge is shared by more (those cannot be oriented).
    pub fn is_consistently_oriented(&self) -> bool {
        self.inconsistent_edges == 0 && self.non_manifold_edges == 0
    }

    /// V − E + F over the vertices used by faces: 2 for a sphere, 0 for a
    /// torus, 1 for a disc.
    pub fn euler_characteristic(&self) -> i64 {
        self.vertices as i64 - self.edges as i64 + self.faces as i64
    }
}
