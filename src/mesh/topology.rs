//! Combinatorial structure of a [`Mesh`]: unique edges, boundary loops, connected components,
//! Euler characteristic and per-vertex adjacency in CSR form.
//!
//! Shapes: `edges` is `#E by 2` (a < b, sorted); `referenced` has `#V` entries; the CSR
//! accessors return slices into arrays of `3 #F` corners and `2 #E` neighbour entries.
//! A half-edge `h = 3 f + k` runs from corner `k` of face `f` to corner `(k + 1) % 3`.
//!
//! Preconditions: only those of [`Mesh`] (indices in range). Construction never fails; on
//! non-manifold or inconsistently oriented input the boundary loops are best effort.
//! Everything is built by counting sorts over vertex buckets, so it is linear in the mesh
//! size apart from tiny per-vertex sorts, and deterministic.

use super::Mesh;
use crate::linalg::{join_if, PARALLEL_SETUP_FROM_FACES};

/// Edges, boundary loops, components and adjacency of a mesh (see the module docs).
#[derive(Debug, Clone)]
pub struct Topology {
    /// Unique undirected edges `[a, b]` with a < b, sorted.
    pub edges: Vec<[u32; 2]>,
    /// Each boundary loop as ordered vertices following the boundary half-edges in face
    /// orientation, rotated to start at its smallest vertex; loops sorted by first vertex.
    pub boundary_loops: Vec<Vec<u32>>,
    /// Connected components (through shared vertices) of the referenced vertices.
    pub components: usize,
    /// Referenced vertices − edges + faces.
    pub euler_characteristic: i64,
    /// Per vertex: does any face use it?
    pub referenced: Vec<bool>,
    corner_offsets: Vec<u32>,
    corner_list: Vec<u32>,
    neighbor_offsets: Vec<u32>,
    neighbor_list: Vec<u32>,
    boundary_vertex: Vec<bool>,
    /// CSR from edge index into `edge_half_edges`.
    pub(crate) edge_offsets: Vec<u32>,
    /// The half-edges of each edge, ascending within an edge.
    pub(crate) edge_half_edges: Vec<u32>,
    /// Smallest vertex of each component, ascending.
    pub(crate) component_representatives: Vec<u32>,
}

/// Marks an item that a CSR bucket key leaves out.
const SKIP: u32 = u32::MAX;

impl Topology {
    /// Builds the topology; never fails (best effort on non-manifold input).
    pub fn new(mesh: &Mesh) -> Topology {
        let tris = mesh.triangles();
        let nv = mesh.vertex_count();
        // Two independent halves, side by side on large meshes: vertex corners and
        // components; edges and what follows from them (the larger half).
        let parallel = tris.len() >= PARALLEL_SETUP_FROM_FACES;
        let ((corner_offsets, corner_list, referenced, component_representatives), edge_parts) =
            join_if(
                parallel,
                || {
                    let (offsets, list) = csr(nv, tris.len() * 3, |c| tris[c / 3][c % 3]);
                    let referenced: Vec<bool> = offsets.windows(2).map(|w| w[0] < w[1]).collect();
                    let representatives = components(tris, &referenced);
                    (offsets, list, referenced, representatives)
                },
                || {
                    let (edges, edge_offsets, edge_half_edges) = build_edges(tris, nv);
                    let (neighbors, boundary) = join_if(
                        parallel,
                        || build_neighbors(&edges, nv),
                        || boundary_half_edges(tris, &edge_offsets, &edge_half_edges, nv),
                    );
                    (edges, edge_offsets, edge_half_edges, neighbors, boundary)
                },
            );
        let (edges, edge_offsets, edge_half_edges, (neighbor_offsets, neighbor_list), boundary) =
            edge_parts;
        let (boundary_vertex, boundary_loops) = boundary;
        let used = referenced.iter().filter(|&&r| r).count() as i64;
        Topology {
            boundary_loops,
            components: component_representatives.len(),
            euler_characteristic: used - edges.len() as i64 + tris.len() as i64,
            edges,
            referenced,
            corner_offsets,
            corner_list,
            neighbor_offsets,
            neighbor_list,
            boundary_vertex,
            edge_offsets,
            edge_half_edges,
            component_representatives,
        }
    }

    /// The corners `3 f + k` using vertex `v`, ascending.
    pub fn corners_of_vertex(&self, v: u32) -> &[u32] {
        let v = v as usize;
        &self.corner_list[self.corner_offsets[v] as usize..self.corner_offsets[v + 1] as usize]
    }

    /// The vertices sharing an edge with `v`, ascending.
    pub fn neighbors(&self, v: u32) -> &[u32] {
        let v = v as usize;
        &self.neighbor_list
            [self.neighbor_offsets[v] as usize..self.neighbor_offsets[v + 1] as usize]
    }

    /// Is `v` on an edge used by exactly one face?
    pub fn is_boundary_vertex(&self, v: u32) -> bool {
        self.boundary_vertex[v as usize]
    }

    /// One component, χ = 1 and exactly one boundary loop.
    pub fn is_disk(&self) -> bool {
        self.components == 1 && self.euler_characteristic == 1 && self.boundary_loops.len() == 1
    }

    /// The half-edges of edge `e` (ascending).
    pub(crate) fn half_edges_of_edge(&self, e: usize) -> &[u32] {
        &self.edge_half_edges[self.edge_offsets[e] as usize..self.edge_offsets[e + 1] as usize]
    }
}

/// The boundary (edges with one half-edge): which vertices lie on it, and its loops.
fn boundary_half_edges(
    tris: &[[u32; 3]],
    edge_offsets: &[u32],
    edge_half_edges: &[u32],
    nv: usize,
) -> (Vec<bool>, Vec<Vec<u32>>) {
    let boundary: Vec<u32> = (0..edge_offsets.len() - 1)
        .filter(|&e| edge_offsets[e + 1] - edge_offsets[e] == 1)
        .map(|e| edge_half_edges[edge_offsets[e] as usize])
        .collect();
    let mut boundary_vertex = vec![false; nv];
    for &h in &boundary {
        let (a, b) = half_edge_ends(tris, h);
        boundary_vertex[a as usize] = true;
        boundary_vertex[b as usize] = true;
    }
    (boundary_vertex, boundary_loops(tris, &boundary, nv))
}

/// Start and end vertex of half-edge `h`.
pub(crate) fn half_edge_ends(tris: &[[u32; 3]], h: u32) -> (u32, u32) {
    let t = &tris[h as usize / 3];
    let k = h as usize % 3;
    (t[k], t[(k + 1) % 3])
}

/// Stable counting sort of items `0..len` into `buckets` buckets by `key` (SKIP leaves an
/// item out): returns offsets (`buckets + 1`) and the items, ascending within each bucket.
fn csr(buckets: usize, len: usize, key: impl Fn(usize) -> u32) -> (Vec<u32>, Vec<u32>) {
    let mut offsets = vec![0u32; buckets + 1];
    for i in 0..len {
        let k = key(i);
        if k != SKIP {
            offsets[k as usize + 1] += 1;
        }
    }
    for b in 0..buckets {
        offsets[b + 1] += offsets[b];
    }
    let mut cursor = offsets.clone();
    let mut items = vec![0u32; offsets[buckets] as usize];
    for i in 0..len {
        let k = key(i);
        if k != SKIP {
            items[cursor[k as usize] as usize] = i as u32;
            cursor[k as usize] += 1;
        }
    }
    (offsets, items)
}

/// Unique edges plus, per edge, its half-edges. Half-edges are bucketed by their smaller
/// vertex and each (small) bucket sorted by the larger one: linear, unlike a global sort.
/// Self-loops (faces repeating a corner) are left out: they are not edges.
fn build_edges(tris: &[[u32; 3]], nv: usize) -> (Vec<[u32; 2]>, Vec<u32>, Vec<u32>) {
    let (offsets, mut hes) = csr(nv, tris.len() * 3, |h| {
        let (a, b) = half_edge_ends(tris, h as u32);
        if a == b {
            SKIP
        } else {
            a.min(b)
        }
    });
    let larger = |h: u32| {
        let (a, b) = half_edge_ends(tris, h);
        a.max(b)
    };
    let mut edges = Vec::with_capacity(hes.len() / 2 + 1);
    let mut edge_offsets = Vec::with_capacity(hes.len() / 2 + 2);
    for v in 0..nv {
        let bucket = &mut hes[offsets[v] as usize..offsets[v + 1] as usize];
        bucket.sort_unstable_by_key(|&h| (larger(h), h));
        let mut prev = SKIP;
        for (i, &h) in bucket.iter().enumerate() {
            let w = larger(h);
            if w != prev {
                edges.push([v as u32, w]);
                edge_offsets.push(offsets[v] + i as u32);
                prev = w;
            }
        }
    }
    edge_offsets.push(hes.len() as u32);
    (edges, edge_offsets, hes)
}

/// Vertex adjacency from the sorted edges. Filling in edge order yields ascending lists:
/// for vertex v the edges (u, v), u < v, all precede the edges (v, w).
fn build_neighbors(edges: &[[u32; 2]], nv: usize) -> (Vec<u32>, Vec<u32>) {
    let (offsets, items) = csr(nv, edges.len() * 2, |i| edges[i / 2][i % 2]);
    let list = items
        .iter()
        .map(|&i| edges[i as usize / 2][1 - i as usize % 2])
        .collect();
    (offsets, list)
}

/// Smallest vertex of each connected component (union-find over face corners).
fn components(tris: &[[u32; 3]], referenced: &[bool]) -> Vec<u32> {
    let mut parent: Vec<u32> = (0..referenced.len() as u32).collect();
    for t in tris {
        union(&mut parent, t[0], t[1]);
        union(&mut parent, t[0], t[2]);
    }
    let mut seen = vec![false; referenced.len()];
    let mut reps = Vec::new();
    for v in 0..referenced.len() as u32 {
        if referenced[v as usize] {
            let r = find(&mut parent, v) as usize;
            if !seen[r] {
                seen[r] = true;
                reps.push(v);
            }
        }
    }
    reps
}

pub(crate) fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        // Path halving keeps the trees shallow without recursion.
        let grand = parent[parent[x as usize] as usize];
        parent[x as usize] = grand;
        x = grand;
    }
    x
}

pub(crate) fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        // Smaller root wins so the result does not depend on union order more than needed.
        parent[ra.max(rb) as usize] = ra.min(rb);
    }
}

/// Chains boundary half-edges into loops. At each vertex the walk prefers an unused
/// half-edge leaving it (face orientation) and otherwise takes one arriving at it, so a
/// flipped face does not break a loop into pieces; a loop closes when it returns to its
/// start vertex, which splits figure-eights at pinched vertices into separate loops.
fn boundary_loops(tris: &[[u32; 3]], boundary: &[u32], nv: usize) -> Vec<Vec<u32>> {
    let ends: Vec<(u32, u32)> = boundary.iter().map(|&h| half_edge_ends(tris, h)).collect();
    let (offsets, incident) = csr(nv, ends.len() * 2, |i| {
        if i % 2 == 0 {
            ends[i / 2].0
        } else {
            ends[i / 2].1
        }
    });
    let mut used = vec![false; ends.len()];
    let mut loops = Vec::new();
    for start in 0..ends.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let (first, mut at) = ends[start];
        let mut verts = vec![first];
        while at != first {
            verts.push(at);
            let around =
                &incident[offsets[at as usize] as usize..offsets[at as usize + 1] as usize];
            let Some(next) = pick_next(around, &ends, &used, at) else {
                break;
            };
            used[next] = true;
            let (a, b) = ends[next];
            at = if a == at { b } else { a };
        }
        let min_pos = (0..verts.len()).min_by_key(|&i| verts[i]).unwrap_or(0);
        verts.rotate_left(min_pos);
        loops.push(verts);
    }
    loops.sort_by_key(|l| l[0]);
    loops
}

/// The next unused boundary half-edge at `at`: one leaving `at` if any, else one arriving.
fn pick_next(around: &[u32], ends: &[(u32, u32)], used: &[bool], at: u32) -> Option<usize> {
    let free = || around.iter().map(|&i| i as usize / 2).filter(|&e| !used[e]);
    free().find(|&e| ends[e].0 == at).or_else(|| free().next())
}
