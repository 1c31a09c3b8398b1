//! Where LSCM puts its two pins: two boundary vertices far apart, at their distance along
//! mesh edges (Dijkstra; an upper bound of the geodesic distance, exact on straight edge
//! paths). The distance only sets LSCM's scale, which is then normalised to the 3-D area.

use crate::geometry::{norm3, sub3};
use crate::mesh::heap::HeapItem;
use crate::mesh::{Mesh, Topology};
use std::collections::BinaryHeap;

/// Edge-path distances from `source` to every vertex (infinite where unreachable).
pub fn edge_distances(mesh: &Mesh, topology: &Topology, source: u32) -> Vec<f64> {
    let p = mesh.positions();
    let mut dist = vec![f64::INFINITY; mesh.vertex_count()];
    let mut heap = BinaryHeap::new();
    dist[source as usize] = 0.0;
    heap.push(HeapItem(0.0, source));
    while let Some(HeapItem(d, v)) = heap.pop() {
        if d > dist[v as usize] {
            continue;
        }
        for &w in topology.neighbors(v) {
            let nd = d + norm3(sub3(p[v as usize], p[w as usize]));
            if nd < dist[w as usize] {
                dist[w as usize] = nd;
                heap.push(HeapItem(nd, w));
            }
        }
    }
    dist
}

/// The boundary vertex farthest from `source`, with its distance (lowest index on ties).
pub fn farthest_boundary_vertex(mesh: &Mesh, topology: &Topology, source: u32) -> (u32, f64) {
    let dist = edge_distances(mesh, topology, source);
    let mut best = (source, 0.0);
    for v in topology.boundary_loops.iter().flatten().copied() {
        let d = dist[v as usize];
        if d.is_finite() && (d > best.1 || (d == best.1 && v < best.0)) {
            best = (v, d);
        }
    }
    best
}

/// The boundary vertex farthest from the vertex centroid (lowest index on ties): a vertex
/// chosen by the geometry, not by how the vertices are numbered. It starts the pin search
/// and anchors the translation of the global step, so relabelling a mesh does not change
/// the iterations.
pub fn geometric_anchor(mesh: &Mesh, topology: &Topology) -> u32 {
    let p = mesh.positions();
    let used: Vec<usize> = (0..p.len()).filter(|&v| topology.referenced[v]).collect();
    let mut centroid = [0.0; 3];
    for &v in &used {
        for k in 0..3 {
            centroid[k] += p[v][k] / used.len() as f64;
        }
    }
    let mut best = (used.first().copied().unwrap_or(0) as u32, -1.0);
    for v in topology.boundary_loops.iter().flatten().copied() {
        let d = norm3(sub3(p[v as usize], centroid));
        if d > best.1 || (d == best.1 && v < best.0) {
            best = (v, d);
        }
    }
    best.0
}

/// Two boundary vertices far apart (a double sweep from [`geometric_anchor`]) and their
/// edge-path distance.
pub fn far_boundary_pair(mesh: &Mesh, topology: &Topology) -> (u32, u32, f64) {
    let (a, _) = farthest_boundary_vertex(mesh, topology, geometric_anchor(mesh, topology));
    let (b, d) = farthest_boundary_vertex(mesh, topology, a);
    (a, b, d)
}
