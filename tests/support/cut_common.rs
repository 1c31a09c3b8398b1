//! Closed and tubular test meshes for the `cut_*` tests, and the consistency check every
//! cut must pass.
#![allow(dead_code)]

use std::collections::HashMap;
use std::f64::consts::TAU;
use weft::mesh::CutMesh;
use weft::Mesh;

/// An open tube (two boundary loops): radius `r`, height `h`, `n` around, `m` rings of
/// cells. Every cell is a planar rectangle: exactly developable.
pub fn tube(n: usize, m: usize, r: f64, h: f64) -> Mesh {
    let (p, t) = tube_arrays(n, m, r, h);
    Mesh::new(p, t).unwrap()
}

fn tube_arrays(n: usize, m: usize, r: f64, h: f64) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let mut p = Vec::new();
    for j in 0..=m {
        for i in 0..n {
            let a = i as f64 * TAU / n as f64;
            p.push([r * a.cos(), r * a.sin(), h * j as f64 / m as f64]);
        }
    }
    let id = |i: usize, j: usize| (j * n + i % n) as u32;
    let mut t = Vec::new();
    for j in 0..m {
        for i in 0..n {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    (p, t)
}

/// The tube closed by a fan cap at each end (closed, genus 0), outward normals.
pub fn capped_cylinder(n: usize, m: usize, r: f64, h: f64) -> Mesh {
    let (mut p, mut t) = tube_arrays(n, m, r, h);
    let id = |i: usize, j: usize| (j * n + i % n) as u32;
    let (c0, c1) = (p.len() as u32, p.len() as u32 + 1);
    p.push([0.0, 0.0, 0.0]);
    p.push([0.0, 0.0, h]);
    for i in 0..n {
        t.push([c0, id(i + 1, 0), id(i, 0)]);
        t.push([c1, id(i, m), id(i + 1, m)]);
    }
    Mesh::new(p, t).unwrap()
}

/// An icosphere of radius `r`: the icosahedron subdivided `levels` times, outward normals.
pub fn icosphere(levels: usize, r: f64) -> Mesh {
    let g = (1.0 + 5f64.sqrt()) / 2.0;
    let mut p: Vec<[f64; 3]> = vec![
        [-1.0, g, 0.0],
        [1.0, g, 0.0],
        [-1.0, -g, 0.0],
        [1.0, -g, 0.0],
        [0.0, -1.0, g],
        [0.0, 1.0, g],
        [0.0, -1.0, -g],
        [0.0, 1.0, -g],
        [g, 0.0, -1.0],
        [g, 0.0, 1.0],
        [-g, 0.0, -1.0],
        [-g, 0.0, 1.0],
    ];
    let mut t: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut next = Vec::with_capacity(t.len() * 4);
        for tri in &t {
            let mut m = [0u32; 3];
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                let key = (a.min(b), a.max(b));
                m[k] = *mid.entry(key).or_insert_with(|| {
                    let (x, y) = (p[a as usize], p[b as usize]);
                    p.push([
                        (x[0] + y[0]) / 2.0,
                        (x[1] + y[1]) / 2.0,
                        (x[2] + y[2]) / 2.0,
                    ]);
                    (p.len() - 1) as u32
                });
            }
            next.push([tri[0], m[0], m[2]]);
            next.push([tri[1], m[1], m[0]]);
            next.push([tri[2], m[2], m[1]]);
            next.push(m);
        }
        t = next;
    }
    for q in &mut p {
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
        *q = q.map(|x| x * r / n);
    }
    Mesh::new(p, t).unwrap()
}

/// A torus (genus 1): tube radius `r` around a circle of radius `big_r`, `n × m` cells.
pub fn torus(n: usize, m: usize, big_r: f64, r: f64) -> Mesh {
    let mut p = Vec::new();
    for j in 0..m {
        let b = j as f64 * TAU / m as f64;
        for i in 0..n {
            let a = i as f64 * TAU / n as f64;
            let rr = big_r + r * b.cos();
            p.push([rr * a.cos(), rr * a.sin(), r * b.sin()]);
        }
    }
    let id = |i: usize, j: usize| ((j % m) * n + i % n) as u32;
    let mut t = Vec::new();
    for j in 0..m {
        for i in 0..n {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Mesh::new(p, t).unwrap()
}

/// The torus with its first two faces (one cell) removed: genus 1 with one boundary loop
/// (χ = −1), the case that needs both the loop-joining and the handle cuts.
pub fn torus_with_hole(n: usize, m: usize) -> Mesh {
    let full = torus(n, m, 3.0, 1.0);
    let keep: Vec<[u32; 3]> = full.triangles()[2..].to_vec();
    Mesh::new(full.positions().to_vec(), keep).unwrap()
}

/// Asserts everything a cut promises about `cut` of `original`: numbering, positions,
/// faces, seam sides, and that exactly the seam edges became new boundary.
pub fn assert_consistent(original: &Mesh, cut: &CutMesh) {
    let n0 = original.vertex_count();
    let m = cut.mesh();
    let map = cut.vertex_map();
    assert_eq!(cut.original_vertex_count(), n0);
    assert_eq!(map.len(), m.vertex_count());
    for (v, &o) in map.iter().enumerate() {
        assert!(
            (o as usize) < n0,
            "cut vertex {v} maps to {o}, out of range"
        );
        assert_eq!(m.positions()[v], original.positions()[o as usize]);
        if v < n0 {
            assert_eq!(o as usize, v, "the first copies keep their numbers");
        }
    }
    assert_eq!(cut.original_triangles(), original.triangles().to_vec());
    assert_eq!(m.triangle_count(), original.triangle_count());
    let tris = m.triangles();
    let at = |h: u32, d: usize| tris[h as usize / 3][(h as usize % 3 + d) % 3];
    let uses = edge_uses(m);
    let boundary_edge = |a: u32, b: u32| uses.get(&(a.min(b), a.max(b))) == Some(&1);
    for e in cut.seam_edges() {
        for i in 0..2 {
            assert_eq!(map[e.left[i] as usize], e.original[i]);
            assert_eq!(map[e.right[i] as usize], e.original[i]);
        }
        assert_eq!([at(e.left_half_edge, 0), at(e.left_half_edge, 1)], e.left);
        assert_eq!(
            [at(e.right_half_edge, 1), at(e.right_half_edge, 0)],
            e.right
        );
        assert_ne!(e.left_half_edge / 3, e.right_half_edge / 3);
        assert_ne!(e.left, e.right, "the two sides must be different edges");
        assert!(boundary_edge(e.left[0], e.left[1]), "left side {:?}", e);
        assert!(boundary_edge(e.right[0], e.right[1]), "right side {:?}", e);
    }
    // New boundary = exactly the two sides of every seam edge.
    let before = boundary_edge_count(original);
    let after = boundary_edge_count(m);
    assert_eq!(after, before + 2 * cut.seam_edges().len());
    for s in cut.seams() {
        assert!(s.vertices.len() >= 2);
        for e in &cut.seam_edges()[s.edges.clone()] {
            assert!(
                s.vertices
                    .windows(2)
                    .any(|w| w == e.original || (w[0] == e.original[1] && w[1] == e.original[0])),
                "seam edge {:?} is not on its seam's path",
                e.original
            );
        }
    }
}

/// How many faces use each edge (a < b).
pub fn edge_uses(mesh: &Mesh) -> HashMap<(u32, u32), u32> {
    let mut count: HashMap<(u32, u32), u32> = HashMap::new();
    for t in mesh.triangles() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *count.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    count
}

pub fn boundary_edge_count(mesh: &Mesh) -> usize {
    edge_uses(mesh).values().filter(|&&c| c == 1).count()
}

/// χ and the boundary loop count of a mesh, and whether it validates.
pub fn shape(mesh: &Mesh) -> (i64, usize, bool) {
    let r = mesh.validate();
    (r.euler_characteristic, r.boundary_loops, r.is_valid())
}
