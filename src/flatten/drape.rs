//! The draped start: a compass (fishnet, kinematic-draping) Chebyshev net walked on the mesh
//! from a seed along the user's grain, turned into a start uv.
//!
//! Construction (Chebyshev 1878; Mack & Taylor 1956; van West et al. 1990; Aono et al.
//! 1994, 2001): two crossing yarns through the seed vertex V — the warp along the unit
//! tangent g, the weft across it — are laid on the surface and dropped a node every chord
//! h; every further node X(i, j) is the point of the surface at chord h from both X(i−1, j)
//! and X(i, j−1) (the rhombus rule), on the far side from X(i−1, j−1). So every net edge
//! has length exactly h, and a net triangulated from its own nodes is an exact discrete
//! Chebyshev net with uv = h (i, j).
//!
//! - Generators: straightest geodesics (Polthier & Schmies 1998) traced across the faces:
//!   a direction crossing an edge keeps its angle to the edge; one through a vertex leaves
//!   it with half the vertex's total angle on either side; the weft leaves the seed a
//!   quarter of the total angle from the warp. A vertex path (a grain curve, or a same-u /
//!   same-v line when it seeds the start) replaces the warp (or weft) geodesic.
//! - Rhombus rule: the circle {|X − A| = |X − B| = h} (in the bisector plane of AB) cut
//!   with the plane of each face near the parallelogram guess A + B − C (a walk over the
//!   faces from those of A and B, bounded by a ball of radius 1.5 h), solving
//!   α cos φ + β sin φ = γ per face and keeping roots inside the face; the root nearest the
//!   guess wins.
//! - A branch stops where the circles do not meet the surface, a yarn angle of the new
//!   cell leaves [α_min, 180° − α_min] (α_min = the larger of the solver's smallest yarn
//!   angle and [`MIN_DRAPE_YARN_ANGLE_DEG`]; a negative angle is a fold), or the point
//!   leaves the mesh. Nodes are made in a fixed order, so the net is deterministic.
//! - Every mesh vertex in a net cell gets uv = h (i + s, j + t), (s, t) the bilinear
//!   coordinates of its nearest point on the cell (Gauss–Newton); the vertices no cell
//!   reaches are filled by LSCM with the reached ones pinned (in `grain`).
//!
//! Shapes: `uv` is `#V by 2`; net indices are `(i, j)` in `i32`. Preconditions: a
//! validated, consistently oriented disk mesh; `g` a unit vector tangent at the seed.
//! Yarn length h: the mean edge length by default ([`default_yarn_length`]): cells about
//! the size of the faces, so that a cell's bilinear interpolation follows the mesh, at a
//! cost of about one node per vertex.

use crate::error::{Error, Result};
use crate::geometry::{cross3, dot3, norm3, scale3, sub3, FaceGeometry};
use crate::mesh::{Mesh, Topology};
use crate::parallel::prelude::*;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A multiply–xor hasher for small integer keys (net indices, voxels): the standard
/// SipHash made the net's lookups the larger part of the drape's time.
#[derive(Default)]
pub struct IndexHasher(u64);

impl Hasher for IndexHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        bytes.iter().for_each(|&b| self.write_u64(b as u64));
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(26) ^ x).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
    fn write_u32(&mut self, x: u32) {
        self.write_u64(x as u64);
    }
    fn write_i32(&mut self, x: i32) {
        self.write_u64(x as u32 as u64);
    }
    fn write_i64(&mut self, x: i64) {
        self.write_u64(x as u64);
    }
}

type IndexMap<K, V> = HashMap<K, V, BuildHasherDefault<IndexHasher>>;

/// The drape stops a branch at yarn angles below this (degrees) even without a shear limit:
/// past it the cells are so thin that their bilinear inverse is ill-conditioned, and LSCM
/// fills the rest better.
pub const MIN_DRAPE_YARN_ANGLE_DEG: f64 = 30.0;

/// The default yarn length over the mean edge length: measured against 0.5 on the shared
/// and generated pieces, the same errors after the iterations at a quarter of the nodes.
pub const YARN_FACTOR: f64 = 1.0;

/// The mean edge length times [`YARN_FACTOR`] (see the module docs).
pub fn default_yarn_length(mesh: &Mesh, topology: &Topology) -> f64 {
    let p = mesh.positions();
    let e = &topology.edges;
    let sum = crate::linalg::deterministic_sum(e.len(), |k| {
        norm3(sub3(p[e[k][0] as usize], p[e[k][1] as usize]))
    });
    YARN_FACTOR * sum / e.len().max(1) as f64
}

/// What the drape starts from: the seed vertex, the warp's unit tangent there, and
/// optionally vertex paths that are the warp (same v) or the weft (same u) yarn.
#[derive(Debug, Clone)]
pub struct Seed {
    pub vertex: u32,
    pub direction: [f64; 3],
    pub warp_path: Option<Vec<u32>>,
    pub weft_path: Option<Vec<u32>>,
}

/// One net node: its position and a face containing it.
#[derive(Debug, Clone, Copy)]
struct Node {
    p: [f64; 3],
    face: u32,
}

/// The mesh's face adjacency and per-face frames, built once per drape.
struct Surface<'a> {
    mesh: &'a Mesh,
    topology: &'a Topology,
    geometry: &'a FaceGeometry,
    /// Per half-edge 3f + k (corner k to k + 1): the face across it, or `u32::MAX`.
    across: Vec<u32>,
    normal: Vec<[f64; 3]>,
}

const NONE: u32 = u32::MAX;

impl<'a> Surface<'a> {
    fn new(mesh: &'a Mesh, topology: &'a Topology, geometry: &'a FaceGeometry) -> Self {
        let tris = mesh.triangles();
        let mut across = vec![NONE; 3 * tris.len()];
        for e in 0..topology.edges.len() {
            if let [a, b] = *topology.half_edges_of_edge(e) {
                across[a as usize] = b / 3;
                across[b as usize] = a / 3;
            }
        }
        let p = mesh.positions();
        let normal = tris
            .iter()
            .map(|t| {
                let n = cross3(
                    sub3(p[t[1] as usize], p[t[0] as usize]),
                    sub3(p[t[2] as usize], p[t[0] as usize]),
                );
                scale3(n, 1.0 / norm3(n))
            })
            .collect();
        Surface {
            mesh,
            topology,
            geometry,
            across,
            normal,
        }
    }

    fn corner(&self, f: u32, k: usize) -> [f64; 3] {
        self.mesh.positions()[self.mesh.triangles()[f as usize][k] as usize]
    }

    /// The corners of `v` in counter-clockwise order around it, as (face, corner index);
    /// the first one starts at the boundary for a boundary vertex. Returns whether `v` is
    /// interior (the fan closes).
    fn fan(&self, v: u32) -> (Vec<(u32, usize)>, bool) {
        let tris = self.mesh.triangles();
        let corners = self.topology.corners_of_vertex(v);
        let interior = !self.topology.is_boundary_vertex(v);
        // Start at the corner whose incoming edge (previous face clockwise) is missing.
        let mut start = corners[0];
        if !interior {
            for &c in corners {
                let (f, k) = (c / 3, c % 3);
                let h_out = 3 * f + k; // v -> next corner: the clockwise neighbour shares it
                if self.across[h_out as usize] == NONE {
                    start = c;
                    break;
                }
            }
        }
        let mut fan = Vec::with_capacity(corners.len());
        let (mut f, mut k) = (start / 3, (start % 3) as usize);
        for _ in 0..corners.len() {
            fan.push((f, k));
            // The next face counter-clockwise shares the edge (corner k + 2) -> v.
            let h_in = 3 * f as usize + (k + 2) % 3;
            let g = self.across[h_in];
            if g == NONE {
                break;
            }
            let kg = tris[g as usize].iter().position(|&w| w == v);
            match kg {
                Some(kg) if g != start / 3 => (f, k) = (g, kg),
                _ => break,
            }
        }
        (fan, interior)
    }

    /// The corner angle of face `f` at its corner `k`.
    fn corner_angle(&self, f: u32, k: usize) -> f64 {
        let o = self.corner(f, k);
        let a = sub3(self.corner(f, (k + 1) % 3), o);
        let b = sub3(self.corner(f, (k + 2) % 3), o);
        norm3(cross3(a, b)).atan2(dot3(a, b))
    }
}

/// The polar chart of a vertex's 1-ring (its fan with cumulative corner angles).
struct Polar {
    fan: Vec<(u32, usize)>,
    /// Polar angle where each fan corner starts; the last entry is the total angle.
    start: Vec<f64>,
    interior: bool,
}

impl Polar {
    fn new(s: &Surface, v: u32) -> Polar {
        let (fan, interior) = s.fan(v);
        let mut start = Vec::with_capacity(fan.len() + 1);
        start.push(0.0);
        for &(f, k) in &fan {
            start.push(start.last().unwrap() + s.corner_angle(f, k));
        }
        Polar {
            fan,
            start,
            interior,
        }
    }

    fn total(&self) -> f64 {
        *self.start.last().unwrap()
    }

    /// The polar angle of a 3-D direction `d` at the vertex: in the fan corner whose sector
    /// contains d's projection onto the corner's plane, else the corner it misses least.
    fn angle_of(&self, s: &Surface, d: [f64; 3]) -> f64 {
        let mut best = (f64::INFINITY, 0.0);
        for (m, &(f, k)) in self.fan.iter().enumerate() {
            let n = s.normal[f as usize];
            let o = s.corner(f, k);
            let e = unit(sub3(s.corner(f, (k + 1) % 3), o));
            let w = cross3(n, e);
            let psi = dot3(d, w).atan2(dot3(d, e));
            let width = self.start[m + 1] - self.start[m];
            let miss = if psi < 0.0 {
                -psi
            } else if psi > width {
                psi - width
            } else {
                0.0
            };
            if miss < best.0 {
                best = (miss, self.start[m] + psi.clamp(0.0, width));
            }
        }
        best.1
    }

    /// The direction at polar angle `a`: (face, corner index, 3-D unit direction, whether
    /// it runs along the corner's first edge, second edge or neither). `None` outside a
    /// boundary vertex's fan.
    fn direction(&self, s: &Surface, a: f64) -> Option<(u32, usize, [f64; 3], Along)> {
        let total = self.total();
        let a = if self.interior {
            a.rem_euclid(total)
        } else if (-ANGLE_EPS..=total + ANGLE_EPS).contains(&a) {
            a.clamp(0.0, total)
        } else {
            return None;
        };
        let m = (self.start.partition_point(|&x| x <= a).max(1) - 1).min(self.fan.len() - 1);
        let (f, k) = self.fan[m];
        let (psi, width) = (a - self.start[m], self.start[m + 1] - self.start[m]);
        let along = if psi <= ANGLE_EPS {
            Along::First
        } else if psi >= width - ANGLE_EPS {
            Along::Second
        } else {
            Along::Neither
        };
        let o = s.corner(f, k);
        let e = unit(sub3(s.corner(f, (k + 1) % 3), o));
        let w = cross3(s.normal[f as usize], e);
        let d = add3(scale3(e, psi.cos()), scale3(w, psi.sin()));
        Some((f, k, d, along))
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Along {
    First,
    Second,
    Neither,
}

/// Angles closer than this (radians) to an edge follow the edge.
const ANGLE_EPS: f64 = 1e-9;
/// Exit points closer than this (in edge parameter) to a corner pass through the corner.
const CORNER_EPS: f64 = 1e-9;

/// A piece of a traced curve inside one face: (face, from, to).
pub type Piece = (u32, [f64; 3], [f64; 3]);

/// Drops nodes at chord h along a polyline that is being traced.
struct Dropper {
    h: f64,
    last: [f64; 3],
    nodes: Vec<Node>,
    max_nodes: usize,
    /// When kept: every piece (face, from, to) of the trace, face by face.
    pieces: Option<Vec<Piece>>,
}

impl Dropper {
    /// Extends the trace by the segment p → q lying in `face`; returns false once enough
    /// nodes are dropped.
    fn segment(&mut self, p: [f64; 3], q: [f64; 3], face: u32) -> bool {
        if let Some(pieces) = &mut self.pieces {
            pieces.push((face, p, q));
        }
        let mut p = p;
        while norm3(sub3(q, self.last)) >= self.h {
            // |p + s (q − p) − last| = h with |p − last| < h: one root in (0, 1].
            let d = sub3(q, p);
            let w = sub3(p, self.last);
            let (a, b, c) = (dot3(d, d), 2.0 * dot3(d, w), dot3(w, w) - self.h * self.h);
            let disc = (b * b - 4.0 * a * c).max(0.0);
            let s = ((-b + disc.sqrt()) / (2.0 * a)).clamp(0.0, 1.0);
            let x = add3(p, scale3(d, s));
            self.nodes.push(Node { p: x, face });
            if self.nodes.len() >= self.max_nodes {
                return false;
            }
            self.last = x;
            p = x;
        }
        true
    }
}

/// Traces the straightest geodesic leaving vertex `v` at polar angle `a` and returns its
/// nodes at chord h (the seed excluded), in order.
fn trace_geodesic(s: &Surface, v: u32, a: f64, h: f64) -> Vec<Node> {
    let drop = Dropper {
        h,
        last: s.mesh.positions()[v as usize],
        nodes: Vec::new(),
        max_nodes: 4 * s.mesh.triangle_count() + 16,
        pieces: None,
    };
    trace_geodesic_with(s, v, a, drop).nodes
}

/// Traces as [`trace_geodesic`] with `drop`, which it returns.
fn trace_geodesic_with(s: &Surface, v: u32, a: f64, mut drop: Dropper) -> Dropper {
    let p = s.mesh.positions();
    let tris = s.mesh.triangles();
    let mut steps = 0usize;
    let max_steps = 8 * s.mesh.triangle_count() + 64;
    // Either at a vertex with an outgoing polar angle, or inside a face with a point on
    // its entry edge and a direction.
    let mut at_vertex = Some((v, a));
    let mut state: Option<(u32, [f64; 3], [f64; 3], usize)> = None; // face, point, dir, entry edge
    while steps < max_steps {
        steps += 1;
        if let Some((w, angle)) = at_vertex.take() {
            let polar = Polar::new(s, w);
            let Some((f, k, d, along)) = polar.direction(s, angle) else {
                break;
            };
            let o = p[w as usize];
            match along {
                Along::First | Along::Second => {
                    let kk = if along == Along::First { 1 } else { 2 };
                    let next = tris[f as usize][(k + kk) % 3];
                    if !drop.segment(o, p[next as usize], f) {
                        break;
                    }
                    // Arriving at `next` along the edge from w: continue straight.
                    let back = polar_of_edge(s, next, w);
                    let Some(back) = back else { break };
                    let pn = Polar::new(s, next);
                    if !pn.interior {
                        break;
                    }
                    at_vertex = Some((next, back + 0.5 * pn.total()));
                }
                Along::Neither => {
                    // The ray leaves the corner through the opposite edge (k + 1, k + 2).
                    state = Some((f, o, d, k));
                }
            }
            if at_vertex.is_some() {
                continue;
            }
        }
        let Some((f, x, d, entry)) = state.take() else {
            break;
        };
        let Some((edge, tau)) = exit_edge(s, f, x, d, entry) else {
            break;
        };
        let t = tris[f as usize];
        let (ia, ib) = (edge, (edge + 1) % 3);
        let (pa, pb) = (p[t[ia] as usize], p[t[ib] as usize]);
        if tau <= CORNER_EPS || tau >= 1.0 - CORNER_EPS {
            let w = if tau <= CORNER_EPS { t[ia] } else { t[ib] };
            if !drop.segment(x, p[w as usize], f) {
                break;
            }
            let pw = Polar::new(s, w);
            if !pw.interior {
                break;
            }
            // Incoming direction d: the way back is −d in face f at corner w.
            let back = pw.angle_in_face(s, f, scale3(d, -1.0));
            let Some(back) = back else { break };
            at_vertex = Some((w, back + 0.5 * pw.total()));
            continue;
        }
        let q = add3(pa, scale3(sub3(pb, pa), tau));
        if !drop.segment(x, q, f) {
            break;
        }
        let g = s.across[3 * f as usize + edge];
        if g == NONE {
            break;
        }
        let e = unit(sub3(pb, pa));
        let mf = cross3(s.normal[f as usize], e);
        let ng = s.normal[g as usize];
        let d2 = unit(add3(
            scale3(e, dot3(d, e)),
            scale3(cross3(ng, e), dot3(d, mf)),
        ));
        let tg = tris[g as usize];
        // The entry edge of g is the one running b -> a.
        let entry_g = (0..3)
            .find(|&k| tg[k] == t[ib] && tg[(k + 1) % 3] == t[ia])
            .unwrap_or(usize::MAX);
        state = Some((g, q, d2, entry_g));
    }
    drop
}

impl Polar {
    /// The polar angle of direction `d` (in the plane of face `f`, one of the fan's faces).
    fn angle_in_face(&self, s: &Surface, f: u32, d: [f64; 3]) -> Option<f64> {
        let m = self.fan.iter().position(|&(g, _)| g == f)?;
        let (_, k) = self.fan[m];
        let o = s.corner(f, k);
        let e = unit(sub3(s.corner(f, (k + 1) % 3), o));
        let w = cross3(s.normal[f as usize], e);
        let width = self.start[m + 1] - self.start[m];
        let psi = dot3(d, w).atan2(dot3(d, e)).clamp(0.0, width);
        Some(self.start[m] + psi)
    }
}

/// The polar angle at `v` of the edge towards `w`.
fn polar_of_edge(s: &Surface, v: u32, w: u32) -> Option<f64> {
    let polar = Polar::new(s, v);
    let tris = s.mesh.triangles();
    for (m, &(f, k)) in polar.fan.iter().enumerate() {
        let t = tris[f as usize];
        if t[(k + 1) % 3] == w {
            return Some(polar.start[m]);
        }
        if t[(k + 2) % 3] == w {
            return Some(polar.start[m + 1]);
        }
    }
    None
}

/// Where the ray x + s d (in face f, x on edge `entry` or at a corner) leaves f: the edge
/// index k (corner k to k + 1) and the parameter along it.
fn exit_edge(s: &Surface, f: u32, x: [f64; 3], d: [f64; 3], entry: usize) -> Option<(usize, f64)> {
    let q = &s.geometry.local[f as usize];
    let o = s.corner(f, 0);
    let t1 = unit(sub3(s.corner(f, 1), o));
    let t2 = cross3(s.normal[f as usize], t1);
    let xo = sub3(x, o);
    let x2 = [dot3(xo, t1), dot3(xo, t2)];
    let d2 = [dot3(d, t1), dot3(d, t2)];
    let scale = q[1][0].abs().max(q[2][0].abs()).max(q[2][1].abs());
    let mut best: Option<(f64, usize, f64)> = None;
    for k in 0..3 {
        if k == entry {
            continue;
        }
        let (a, b) = (q[k], q[(k + 1) % 3]);
        let e = [b[0] - a[0], b[1] - a[1]];
        let denom = cross2(d2, e);
        if denom.abs() < 1e-300 {
            continue;
        }
        let ax = [a[0] - x2[0], a[1] - x2[1]];
        let sr = cross2(ax, e) / denom;
        let tau = cross2(ax, d2) / denom;
        if sr > 1e-12 * scale
            && (-1e-9..=1.0 + 1e-9).contains(&tau)
            && best.map_or(true, |b| sr < b.0)
        {
            best = Some((sr, k, tau.clamp(0.0, 1.0)));
        }
    }
    best.map(|b| (b.1, b.2))
}

/// The drape itself: nodes by net index, in the order they were made.
pub struct Net {
    pub h: f64,
    nodes: IndexMap<(i32, i32), Node>,
    order: Vec<(i32, i32)>,
}

/// Walks the compass net from `seed` (see the module docs); `min_yarn_angle` in radians.
/// With `max_index` = Some(n) only the nodes (i, j) with |i|, |j| ≤ n are made: each node
/// depends only on the nodes of the index rectangle between it and the seed, so those are
/// the whole net's nodes bit for bit, made and ordered as in the whole net.
pub fn drape(
    mesh: &Mesh,
    topology: &Topology,
    geometry: &FaceGeometry,
    seed: &Seed,
    h: f64,
    min_yarn_angle: f64,
    max_index: Option<usize>,
) -> Net {
    let s = Surface::new(mesh, topology, geometry);
    let v = seed.vertex;
    let polar = Polar::new(&s, v);
    let a0 = polar.angle_of(&s, seed.direction);
    let quarter = 0.25 * polar.total();
    let seed_face = polar.fan[0].0;
    let mut net = Net {
        h,
        nodes: IndexMap::default(),
        order: Vec::new(),
    };
    net.insert(
        (0, 0),
        Node {
            p: mesh.positions()[v as usize],
            face: seed_face,
        },
    );
    // Generators: +u, −u (warp), +v, −v (weft).
    // (index step, polar angle, vertex path, whether the path is walked forwards)
    type Arm<'p> = ((i32, i32), f64, Option<&'p Vec<u32>>, bool);
    let arms: [Arm; 4] = [
        ((1, 0), a0, seed.warp_path.as_ref(), true),
        ((-1, 0), a0 + 2.0 * quarter, seed.warp_path.as_ref(), false),
        ((0, 1), a0 + quarter, seed.weft_path.as_ref(), true),
        ((0, -1), a0 + 3.0 * quarter, seed.weft_path.as_ref(), false),
    ];
    for (step, angle, path, forward) in arms {
        let nodes = match path {
            Some(path) => trace_path(&s, path, v, forward, h),
            None => trace_geodesic(&s, v, angle, h),
        };
        let kept = max_index.unwrap_or(usize::MAX);
        for (k, node) in nodes.into_iter().take(kept).enumerate() {
            let k = k as i32 + 1;
            net.insert((step.0 * k, step.1 * k), node);
        }
    }
    let extent = |di: i32, dj: i32| {
        let mut k = 0;
        while net.nodes.contains_key(&(di * (k + 1), dj * (k + 1))) {
            k += 1;
        }
        k
    };
    let (up, um, vp, vm) = (extent(1, 0), extent(-1, 0), extent(0, 1), extent(0, -1));
    let cos_limit = min_yarn_angle.cos();
    // The four quadrants depend only on the generators: made side by side, each in its
    // fixed order, and added in quadrant order.
    let quadrants = [
        (1, 1, up, vp),
        (-1, 1, um, vp),
        (-1, -1, um, vm),
        (1, -1, up, vm),
    ];
    let made: Vec<Vec<((i32, i32), Node)>> = crate::parallel::install(|| {
        quadrants
            .par_iter()
            .map(|&(si, sj, ni, nj)| quadrant(&s, &net.nodes, (si, sj), (ni, nj), h, cos_limit))
            .collect()
    });
    for (key, node) in made.into_iter().flatten() {
        net.insert(key, node);
    }
    net
}

/// The nodes of the quadrant of signs (si, sj) up to the generators' extents (ni, nj), row
/// by row, by the rhombus rule from the generator nodes in `generators`.
fn quadrant(
    s: &Surface,
    generators: &IndexMap<(i32, i32), Node>,
    (si, sj): (i32, i32),
    (ni, nj): (i32, i32),
    h: f64,
    cos_limit: f64,
) -> Vec<((i32, i32), Node)> {
    let mut search = Search {
        stamp: vec![0; s.mesh.triangle_count()],
        round: 0,
        queue: Vec::new(),
    };
    let mut own: IndexMap<(i32, i32), Node> = IndexMap::default();
    let mut order = Vec::new();
    for j in 1..=nj {
        for i in 1..=ni {
            let key = (si * i, sj * j);
            let node = |k: (i32, i32)| own.get(&k).or_else(|| generators.get(&k)).copied();
            let a = node((si * (i - 1), sj * j));
            let b = node((si * i, sj * (j - 1)));
            let c = node((si * (i - 1), sj * (j - 1)));
            let (Some(a), Some(b), Some(c)) = (a, b, c) else {
                continue;
            };
            let Some(x) = rhombus(s, &mut search, a, b, c, h) else {
                continue;
            };
            // The cell's corners in index order: P00 = (min i, min j).
            let lo = (key.0.min(key.0 - si), key.1.min(key.1 - sj));
            let get = |ci: i32, cj: i32| {
                if (ci, cj) == key {
                    x
                } else {
                    node((ci, cj)).expect("a, b and c are the other corners")
                }
            };
            let corners = [
                get(lo.0, lo.1),
                get(lo.0 + 1, lo.1),
                get(lo.0, lo.1 + 1),
                get(lo.0 + 1, lo.1 + 1),
            ];
            if cell_is_good(s, corners, cos_limit) {
                own.insert(key, x);
                order.push((key, x));
            }
        }
    }
    order
}

/// All four yarn angles of the cell P00, P10, P01, P11 within [α_min, π − α_min], measured
/// with the sign of the surface normal (a fold gives a negative sine).
fn cell_is_good(s: &Surface, c: [Node; 4], cos_limit: f64) -> bool {
    let [p00, p10, p01, p11] = c;
    // (corner, u-edge, v-edge) at each corner.
    let corners = [
        (p00, sub3(p10.p, p00.p), sub3(p01.p, p00.p)),
        (p10, sub3(p10.p, p00.p), sub3(p11.p, p10.p)),
        (p01, sub3(p11.p, p01.p), sub3(p01.p, p00.p)),
        (p11, sub3(p11.p, p01.p), sub3(p11.p, p10.p)),
    ];
    corners.iter().all(|(node, eu, ev)| {
        let n = s.normal[node.face as usize];
        let (lu, lv) = (norm3(*eu), norm3(*ev));
        let sin = dot3(cross3(*eu, *ev), n) / (lu * lv);
        let cos = dot3(*eu, *ev) / (lu * lv);
        sin > 0.0 && cos.abs() <= cos_limit
    })
}

/// The face walk of [`rhombus`]: faces stamped with the current round are seen.
struct Search {
    stamp: Vec<u32>,
    round: u32,
    queue: Vec<u32>,
}

/// The rhombus rule: the point X of the surface with |X − A| = |X − B| = h nearest the
/// parallelogram guess A + B − C.
fn rhombus(s: &Surface, search: &mut Search, a: Node, b: Node, c: Node, h: f64) -> Option<Node> {
    let ab = sub3(b.p, a.p);
    let l = norm3(ab);
    if l.is_nan() || l <= 0.0 || l >= 2.0 * h {
        return None;
    }
    let m = scale3(add3(a.p, b.p), 0.5);
    let r = (h * h - 0.25 * l * l).sqrt();
    let axis = scale3(ab, 1.0 / l);
    let guess = sub3(add3(a.p, b.p), c.p);
    // e1 towards the guess (away from C) in the bisector plane, e2 = axis × e1.
    let toward = sub3(guess, m);
    let mut e1 = sub3(toward, scale3(axis, dot3(toward, axis)));
    if norm3(e1) < 1e-12 * h {
        e1 = any_perpendicular(axis);
    }
    let e1 = unit(e1);
    let e2 = cross3(axis, e1);
    let tris = s.mesh.triangles();
    let p = s.mesh.positions();
    // X is within h of A and of B, so the faces between them and X are within h of the
    // guess (up to the curvature's O(h²) offset of X from the guess).
    let radius = 1.1 * h;
    let mut best: Option<(f64, Node)> = None;
    search.round = search.round.wrapping_add(1);
    if search.round == 0 {
        search.stamp.iter_mut().for_each(|x| *x = u32::MAX);
        search.round = 1;
    }
    let round = search.round;
    search.queue.clear();
    for f in [a.face, b.face] {
        if search.stamp[f as usize] != round {
            search.stamp[f as usize] = round;
            search.queue.push(f);
        }
    }
    let mut head = 0;
    while head < search.queue.len() && head < MAX_FACES_PER_NODE {
        let f = search.queue[head];
        head += 1;
        let t = tris[f as usize];
        let n = s.normal[f as usize];
        let p0 = p[t[0] as usize];
        let (alpha, beta, gamma) = (r * dot3(n, e1), r * dot3(n, e2), dot3(n, sub3(p0, m)));
        let big_r = alpha.hypot(beta);
        if big_r > 0.0 && gamma.abs() <= big_r {
            // (cos φ, sin φ) = k (c0, s0) ± √(1 − k²) (−s0, c0), (c0, s0) = (α, β) / R.
            let (c0, s0, k) = (alpha / big_r, beta / big_r, gamma / big_r);
            let w = (1.0 - k * k).max(0.0).sqrt();
            for sign in [-1.0, 1.0] {
                let (cos, sin) = (k * c0 - sign * w * s0, k * s0 + sign * w * c0);
                let x = add3(m, add3(scale3(e1, r * cos), scale3(e2, r * sin)));
                if inside(s, f, x) {
                    let d = norm3(sub3(x, guess));
                    if best.map_or(true, |b| d < b.0) {
                        best = Some((d, Node { p: x, face: f }));
                    }
                }
            }
        }
        for k in 0..3 {
            let g = s.across[3 * f as usize + k];
            if g == NONE || search.stamp[g as usize] == round {
                continue;
            }
            // The face's bounding sphere (about its centroid) meets the search ball.
            let tg = tris[g as usize];
            let o = centroid(p, tg);
            let spread = tg
                .iter()
                .map(|&w| norm3(sub3(p[w as usize], o)))
                .fold(0.0, f64::max);
            if norm3(sub3(o, guess)) <= radius + spread {
                search.stamp[g as usize] = round;
                search.queue.push(g);
            }
        }
    }
    // The root must be the far one: C itself lies on the circle.
    best.filter(|b| norm3(sub3(b.1.p, c.p)) > 1e-3 * h)
        .map(|b| b.1)
}

/// Faces one rhombus step may search.
const MAX_FACES_PER_NODE: usize = 4096;

fn centroid(p: &[[f64; 3]], t: [u32; 3]) -> [f64; 3] {
    let s = add3(add3(p[t[0] as usize], p[t[1] as usize]), p[t[2] as usize]);
    scale3(s, 1.0 / 3.0)
}

/// Is x (in the plane of face f) inside f, with a relative tolerance?
fn inside(s: &Surface, f: u32, x: [f64; 3]) -> bool {
    let n = s.normal[f as usize];
    (0..3).all(|k| {
        let a = s.corner(f, k);
        let b = s.corner(f, (k + 1) % 3);
        let e = sub3(b, a);
        dot3(cross3(e, sub3(x, a)), n) >= -1e-10 * dot3(e, e)
    })
}

/// Nodes at chord h along the vertex path from the seed (which must be on it) forwards or
/// backwards.
fn trace_path(s: &Surface, path: &[u32], seed: u32, forward: bool, h: f64) -> Vec<Node> {
    let p = s.mesh.positions();
    let Some(at) = path.iter().position(|&w| w == seed) else {
        return Vec::new();
    };
    let walk: Vec<u32> = if forward {
        path[at..].to_vec()
    } else {
        path[..=at].iter().rev().copied().collect()
    };
    let mut drop = Dropper {
        h,
        last: p[seed as usize],
        nodes: Vec::new(),
        max_nodes: usize::MAX,
        pieces: None,
    };
    for w in walk.windows(2) {
        let f = edge_face(s, w[0], w[1]);
        drop.segment(p[w[0] as usize], p[w[1] as usize], f);
    }
    drop.nodes
}

/// A face containing the edge (a, b) (the lowest-numbered of the fan order).
fn edge_face(s: &Surface, a: u32, b: u32) -> u32 {
    let tris = s.mesh.triangles();
    s.topology
        .corners_of_vertex(a)
        .iter()
        .map(|&c| c / 3)
        .find(|&f| tris[f as usize].contains(&b))
        .unwrap_or(s.topology.corners_of_vertex(a)[0] / 3)
}

impl Net {
    fn insert(&mut self, key: (i32, i32), node: Node) {
        self.nodes.insert(key, node);
        self.order.push(key);
    }

    /// The least distance from the seed's node to a node (i, j) with max(|i|, |j|) = n
    /// (infinite when the net has none).
    pub fn nearest_on_ring(&self, n: usize) -> f64 {
        let o = self.nodes.get(&(0, 0)).map_or([0.0; 3], |node| node.p);
        self.nodes
            .iter()
            .filter(|(&(i, j), _)| i.unsigned_abs().max(j.unsigned_abs()) as usize == n)
            .map(|(_, node)| norm3(sub3(node.p, o)))
            .fold(f64::INFINITY, f64::min)
    }

    /// uv of every vertex that lies in a net cell (`None` elsewhere and for unreferenced
    /// vertices): h (i + s, j + t) with (s, t) the bilinear coordinates of its nearest point
    /// on the nearest cell within a quarter of h.
    pub fn vertex_uv(&self, mesh: &Mesh, referenced: &[bool]) -> Vec<Option<[f64; 2]>> {
        let h = self.h;
        // Each cell in the voxel of its centre; a vertex searches the 27 voxels around its
        // own, which hold every centre within one voxel side (≥ the 1.25 h below).
        let side = 1.25 * h;
        let voxel = |x: [f64; 3]| {
            (
                (x[0] / side).floor() as i64,
                (x[1] / side).floor() as i64,
                (x[2] / side).floor() as i64,
            )
        };
        // (index of P00, the corners P00, P10, P01, P11)
        type Cell = ((i32, i32), [[f64; 3]; 4]);
        let mut cells: Vec<Cell> = Vec::new();
        let mut centres: Vec<[f64; 3]> = Vec::new();
        let mut grid: IndexMap<(i64, i64, i64), Vec<u32>> = IndexMap::default();
        for &(i, j) in &self.order {
            let get = |a: i32, b: i32| self.nodes.get(&(i + a, j + b)).map(|n| n.p);
            let (Some(p00), Some(p10), Some(p01), Some(p11)) =
                (get(0, 0), get(1, 0), get(0, 1), get(1, 1))
            else {
                continue;
            };
            let id = cells.len() as u32;
            let centre = scale3(add3(add3(p00, p10), add3(p01, p11)), 0.25);
            cells.push(((i, j), [p00, p10, p01, p11]));
            centres.push(centre);
            grid.entry(voxel(centre)).or_default().push(id);
        }
        let empty = Vec::new();
        crate::parallel::install(|| {
            mesh.positions()
                .par_iter()
                .enumerate()
                .map(|(v, &x)| {
                    if !referenced[v] {
                        return None;
                    }
                    let mut best: Option<((f64, f64), [f64; 2])> = None;
                    let (cx, cy, cz) = voxel(x);
                    let near = (0..27).flat_map(|k| {
                        let key = (cx + k % 3 - 1, cy + (k / 3) % 3 - 1, cz + k / 9 - 1);
                        grid.get(&key).unwrap_or(&empty).iter().copied()
                    });
                    for id in near {
                        // A point of a cell (sides h, yarn angles of 30° or more) is within
                        // h cos 15° < 0.97 h of its centre, and the vertex within h/4 of it.
                        if norm3(sub3(x, centres[id as usize])) > 1.25 * h {
                            continue;
                        }
                        let ((i, j), q) = &cells[id as usize];
                        let Some((st, dist)) = bilinear_inverse(q, x) else {
                            continue;
                        };
                        // How far the nearest point falls outside the cell, in cell units: a
                        // vertex on a curved yarn between two cells can fall just outside both
                        // (the cells' sides are chords), so up to a quarter is accepted, the
                        // least outside cell first, then the nearest.
                        let out = [-st[0], st[0] - 1.0, -st[1], st[1] - 1.0]
                            .into_iter()
                            .fold(0.0, f64::max);
                        let key = (if out <= 1e-9 { 0.0 } else { out }, dist);
                        let better = best.map_or(true, |b| {
                            key.0 < b.0 .0 || (key.0 == b.0 .0 && key.1 < b.0 .1)
                        });
                        if out <= 0.25 && dist <= 0.25 * h && better {
                            let uv = [h * (*i as f64 + st[0]), h * (*j as f64 + st[1])];
                            best = Some((key, uv));
                        }
                    }
                    best.map(|b| b.1)
                })
                .collect()
        })
    }
}

/// The bilinear coordinates (s, t) of the point of the patch q (P00, P10, P01, P11)
/// nearest x, by Gauss–Newton from the centre, and the distance; `None` if it diverges.
fn bilinear_inverse(q: &[[f64; 3]; 4], x: [f64; 3]) -> Option<([f64; 2], f64)> {
    let [p00, p10, p01, p11] = *q;
    let (mut s, mut t) = (0.5, 0.5);
    let at = |s: f64, t: f64| {
        let mut r = [0.0; 3];
        for k in 0..3 {
            r[k] = (1.0 - s) * (1.0 - t) * p00[k]
                + s * (1.0 - t) * p10[k]
                + (1.0 - s) * t * p01[k]
                + s * t * p11[k];
        }
        r
    };
    for _ in 0..12 {
        let r = sub3(at(s, t), x);
        let mut xs = [0.0; 3];
        let mut xt = [0.0; 3];
        for k in 0..3 {
            xs[k] = (1.0 - t) * (p10[k] - p00[k]) + t * (p11[k] - p01[k]);
            xt[k] = (1.0 - s) * (p01[k] - p00[k]) + s * (p11[k] - p10[k]);
        }
        let (a, b, c) = (dot3(xs, xs), dot3(xs, xt), dot3(xt, xt));
        let det = a * c - b * b;
        if det.is_nan() || det <= 0.0 {
            return None;
        }
        let (gs, gt) = (dot3(xs, r), dot3(xt, r));
        let ds = (c * gs - b * gt) / det;
        let dt = (a * gt - b * gs) / det;
        s -= ds;
        t -= dt;
        if !(s.is_finite() && t.is_finite()) || s.abs() > 4.0 || t.abs() > 4.0 {
            return None;
        }
        if ds.abs() + dt.abs() < 1e-14 {
            break;
        }
    }
    Some(([s, t], norm3(sub3(at(s, t), x))))
}

fn add3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    scale3(a, 1.0 / norm3(a))
}

fn cross2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn any_perpendicular(a: [f64; 3]) -> [f64; 3] {
    let c = if a[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    unit(cross3(a, c))
}

/// Area-weighted unit normal at vertex `v`.
pub fn vertex_normal(mesh: &Mesh, topology: &Topology, v: u32) -> [f64; 3] {
    let p = mesh.positions();
    let tris = mesh.triangles();
    let mut n = [0.0; 3];
    for &c in topology.corners_of_vertex(v) {
        let t = tris[(c / 3) as usize];
        let w = cross3(
            sub3(p[t[1] as usize], p[t[0] as usize]),
            sub3(p[t[2] as usize], p[t[0] as usize]),
        );
        n = add3(n, w);
    }
    let l = norm3(n);
    if l > 0.0 {
        scale3(n, 1.0 / l)
    } else {
        n
    }
}

/// `d` projected onto the tangent plane at `v`, made unit; an error naming `v` when it is
/// not finite, zero, or (within 1e-6 rad) along the normal.
pub fn project_grain(mesh: &Mesh, topology: &Topology, v: u32, d: [f64; 3]) -> Result<[f64; 3]> {
    let l = norm3(d);
    if !(l.is_finite() && l > 0.0) {
        return Err(Error::invalid_argument(format!(
            "the grain direction ({}, {}, {}) must be finite and not zero",
            d[0], d[1], d[2]
        ))
        .at_vertex(v));
    }
    let n = vertex_normal(mesh, topology, v);
    let d = scale3(d, 1.0 / l);
    let t = sub3(d, scale3(n, dot3(d, n)));
    let lt = norm3(t);
    if lt.is_nan() || lt <= 1e-6 {
        return Err(Error::invalid_argument(format!(
            "the grain direction ({}, {}, {}) is along the surface normal at vertex {v}",
            d[0], d[1], d[2]
        ))
        .at_vertex(v));
    }
    Ok(scale3(t, 1.0 / lt))
}

/// The referenced vertex nearest the area centroid of the faces (lowest index on ties).
pub fn central_vertex(mesh: &Mesh, geometry: &FaceGeometry, referenced: &[bool]) -> u32 {
    let p = mesh.positions();
    let tris = mesh.triangles();
    let c: [f64; 3] = std::array::from_fn(|k| {
        crate::linalg::deterministic_sum(tris.len(), |t| geometry.area[t] * centroid(p, tris[t])[k])
            / geometry.total_area
    });
    let mut best = (0u32, f64::INFINITY);
    for (v, q) in p.iter().enumerate() {
        let d = norm3(sub3(*q, c));
        if referenced[v] && d < best.1 {
            best = (v as u32, d);
        }
    }
    best.0
}

/// The final warp direction at `v`: the 3-D image of ∂/∂u (the first column of J = B⁻¹)
/// averaged over the faces around v weighted by area, made unit; `None` when it vanishes.
pub fn warp_direction(
    mesh: &Mesh,
    topology: &Topology,
    geometry: &FaceGeometry,
    uv: &[[f64; 2]],
    v: u32,
) -> Option<[f64; 3]> {
    let p = mesh.positions();
    let tris = mesh.triangles();
    let mut sum = [0.0; 3];
    for &c in topology.corners_of_vertex(v) {
        let f = (c / 3) as usize;
        let t = tris[f];
        let b = geometry.jacobian(f, &t, uv);
        let j = crate::linalg::small::inverse(&b)?;
        let o = p[t[0] as usize];
        let t1 = unit(sub3(p[t[1] as usize], o));
        let n = cross3(t1, sub3(p[t[2] as usize], o));
        let t2 = unit(cross3(n, t1));
        let w = add3(scale3(t1, j[0]), scale3(t2, j[2]));
        sum = add3(sum, scale3(w, geometry.area[f]));
    }
    let l = norm3(sum);
    (l > 0.0 && l.is_finite()).then(|| scale3(sum, 1.0 / l))
}

/// How far the warp yarn through vertex `v` runs from the grain `d` (a unit tangent at
/// v), in radians: the larger of the deviations of the line v = v(`v`) of `uv` where it
/// leaves the vertex with u increasing (from the grain) and with u decreasing (from the
/// grain's straight continuation, half the vertex's total angle on), as angles on the
/// surface in the vertex's polar chart (the chart the draped start traces its generators
/// in). The yarn leaves the vertex inside one face each way; the faces around the vertex
/// that it does not enter carry the warp of the neighbouring yarns, not of this one.
/// `None` when the line leaves the vertex neither way (a degenerate uv).
pub fn yarn_deviation(
    mesh: &Mesh,
    topology: &Topology,
    geometry: &FaceGeometry,
    uv: &[[f64; 2]],
    v: u32,
    d: [f64; 3],
) -> Option<f64> {
    let s = Surface::new(mesh, topology, geometry);
    let polar = Polar::new(&s, v);
    let (a0, total) = (polar.angle_of(&s, d), polar.total());
    let p = mesh.positions();
    let tris = mesh.triangles();
    let o = p[v as usize];
    let w = uv[v as usize];
    // The deviation of polar angle `a` from `target`, the shorter way round an interior
    // vertex.
    let deviation = |a: f64, target: f64| {
        let x = a - target;
        if polar.interior {
            (x + 0.5 * total).rem_euclid(total) - 0.5 * total
        } else {
            x
        }
        .abs()
    };
    // The smallest deviation found each way: (u increasing, u decreasing).
    let mut best = [f64::INFINITY; 2];
    for (m, &(f, k)) in polar.fan.iter().enumerate() {
        let t = tris[f as usize];
        let (a, b) = (t[(k + 1) % 3] as usize, t[(k + 2) % 3] as usize);
        let (va, vb) = (uv[a][1] - w[1], uv[b][1] - w[1]);
        // The line crosses the opposite edge where v changes sign along it.
        if va == vb || va * vb > 0.0 {
            continue;
        }
        let lambda = va / (va - vb);
        let du = (1.0 - lambda) * (uv[a][0] - w[0]) + lambda * (uv[b][0] - w[0]);
        if du == 0.0 || du.is_nan() {
            continue;
        }
        let ea = sub3(p[a], o);
        let q = add3(ea, scale3(sub3(p[b], p[a]), lambda));
        let psi = norm3(cross3(ea, q)).atan2(dot3(ea, q));
        let angle = polar.start[m] + psi;
        let (way, target) = if du > 0.0 {
            (0, a0)
        } else {
            (1, a0 + 0.5 * total)
        };
        best[way] = best[way].min(deviation(angle, target));
    }
    let found: Vec<f64> = best.into_iter().filter(|x| x.is_finite()).collect();
    found.into_iter().reduce(f64::max)
}

/// The warp generator through the seed, as the draped start traces it, along +u and along
/// −u for at most `max_nodes` chords of `h` each way: its pieces (face, from, to), one per
/// face it crosses, in order from the seed.
pub fn warp_generator(
    mesh: &Mesh,
    topology: &Topology,
    geometry: &FaceGeometry,
    seed: &Seed,
    h: f64,
    max_nodes: usize,
) -> [Vec<Piece>; 2] {
    let s = Surface::new(mesh, topology, geometry);
    let polar = Polar::new(&s, seed.vertex);
    let a0 = polar.angle_of(&s, seed.direction);
    [a0, a0 + 0.5 * polar.total()].map(|a| {
        let drop = Dropper {
            h,
            last: mesh.positions()[seed.vertex as usize],
            nodes: Vec::new(),
            max_nodes: max_nodes.max(1),
            pieces: Some(Vec::new()),
        };
        trace_geodesic_with(&s, seed.vertex, a, drop)
            .pieces
            .unwrap_or_default()
    })
}

/// Checks that `path` is an edge path of distinct vertices (at least two).
pub fn check_edge_path(topology: &Topology, path: &[u32], n: usize, what: &str) -> Result<()> {
    if path.len() < 2 {
        return Err(Error::invalid_argument(format!(
            "the {what} needs at least two vertices, got {}",
            path.len()
        )));
    }
    let mut seen = std::collections::HashSet::new();
    for (k, &v) in path.iter().enumerate() {
        if v as usize >= n {
            return Err(Error::invalid_argument(format!(
                "the {what} names vertex {v}, but the mesh has {n} vertices"
            ))
            .at_vertex(v));
        }
        if !seen.insert(v) {
            return Err(
                Error::invalid_argument(format!("the {what} visits vertex {v} twice")).at_vertex(v),
            );
        }
        if k > 0 && topology.neighbors(path[k - 1]).binary_search(&v).is_err() {
            return Err(Error::invalid_argument(format!(
                "the {what} is not an edge path: vertices {} and {v} share no edge",
                path[k - 1]
            ))
            .at_vertex(v));
        }
    }
    Ok(())
}

/// Is `path` an edge path (consecutive vertices share an edge, all distinct)?
pub fn is_edge_path(topology: &Topology, path: &[u32]) -> bool {
    check_edge_path(topology, path, topology.referenced.len(), "line").is_ok()
}

/// The unit tangent of a vertex path at its vertex `at` (central difference of the
/// neighbouring path vertices).
pub fn path_tangent(mesh: &Mesh, path: &[u32], at: usize) -> [f64; 3] {
    let p = mesh.positions();
    let a = path[at.saturating_sub(1)];
    let b = path[(at + 1).min(path.len() - 1)];
    unit(sub3(p[b as usize], p[a as usize]))
}

/// The path vertex nearest its arc-length midpoint (its index in the path).
pub fn path_middle(mesh: &Mesh, path: &[u32]) -> usize {
    let p = mesh.positions();
    let mut acc = vec![0.0];
    for w in path.windows(2) {
        let l = norm3(sub3(p[w[1] as usize], p[w[0] as usize]));
        acc.push(acc.last().unwrap() + l);
    }
    let half = 0.5 * acc.last().unwrap();
    (0..path.len())
        .min_by(|&a, &b| (acc[a] - half).abs().total_cmp(&(acc[b] - half).abs()))
        .unwrap_or(0)
}

#[cfg(test)]
pub(crate) fn net_nodes(net: &Net) -> Vec<((i32, i32), [f64; 3])> {
    net.order.iter().map(|k| (*k, net.nodes[k].p)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate;

    fn net_on(mesh: &Mesh, seed: u32, g: [f64; 3], h: f64, min_deg: f64) -> Net {
        let topology = Topology::new(mesh);
        let geometry = FaceGeometry::new(mesh);
        let seed = Seed {
            vertex: seed,
            direction: g,
            warp_path: None,
            weft_path: None,
        };
        drape(
            mesh,
            &topology,
            &geometry,
            &seed,
            h,
            min_deg.to_radians(),
            None,
        )
    }

    /// On a flat irregular sheet the geodesics are straight lines (also through vertices
    /// and along edges) and the rhombus rule makes squares: node (i, j) sits at
    /// seed + h (i cos θ − j sin θ, i sin θ + j cos θ).
    #[test]
    fn on_a_plane_the_net_is_the_square_grid_along_the_grain() {
        let (mesh, _) = generate::irregular(16, 16, 0.3, 3, |s, t| [s, t, 0.0]);
        let centre = generate::grid_index(16, 8, 8);
        let o = mesh.positions()[centre as usize];
        for theta in [0.0f64, 0.3, -1.1] {
            let g = [theta.cos(), theta.sin(), 0.0];
            let h = 0.037;
            let net = net_on(&mesh, centre, g, h, 30.0);
            let nodes = net_nodes(&net);
            assert!(nodes.len() > 300, "θ {theta}: only {} nodes", nodes.len());
            for ((i, j), p) in nodes {
                let (i, j) = (i as f64, j as f64);
                let want = [
                    o[0] + h * (i * g[0] - j * g[1]),
                    o[1] + h * (i * g[1] + j * g[0]),
                ];
                let d = (p[0] - want[0]).hypot(p[1] - want[1]);
                assert!(d < 1e-12, "θ {theta}: node ({i}, {j}) {d:e} off the grid");
            }
            // Every reached vertex gets its exact coordinates along and across the grain.
            let topology = Topology::new(&mesh);
            let uv = net.vertex_uv(&mesh, &topology.referenced);
            let reached = uv.iter().flatten().count();
            assert!(reached > 150, "θ {theta}: {reached} vertices reached");
            for (v, w) in uv.iter().enumerate() {
                if let Some(w) = w {
                    let q = mesh.positions()[v];
                    let (x, y) = (q[0] - o[0], q[1] - o[1]);
                    let want = [x * g[0] + y * g[1], -x * g[1] + y * g[0]];
                    let d = (w[0] - want[0]).hypot(w[1] - want[1]);
                    assert!(d < 1e-12, "θ {theta}: vertex {v} off by {d:e}");
                }
            }
        }
    }

    /// The yarn through a vertex: on a flat irregular sheet with uv the positions turned by
    /// θ, the warp yarn through the centre runs at θ to the x axis, its deviation from a
    /// grain along x is |θ| (both ways), and along the warp itself 0.
    #[test]
    fn yarn_deviation_is_the_angle_of_the_line_of_constant_v() {
        let (mesh, _) = generate::irregular(16, 16, 0.3, 3, |s, t| [s, t, 0.0]);
        let topology = Topology::new(&mesh);
        let geometry = FaceGeometry::new(&mesh);
        let centre = generate::grid_index(16, 8, 8);
        for theta in [0.0f64, 0.2, -0.7, 2.5] {
            // uv = R(−θ) x: the warp (∂/∂u) is the 3-D direction (cos θ, sin θ).
            let (s, c) = theta.sin_cos();
            let uv: Vec<[f64; 2]> = mesh
                .positions()
                .iter()
                .map(|p| [c * p[0] + s * p[1], -s * p[0] + c * p[1]])
                .collect();
            let along_x =
                yarn_deviation(&mesh, &topology, &geometry, &uv, centre, [1.0, 0.0, 0.0]).unwrap();
            assert!(
                (along_x - theta.abs()).abs() < 1e-12,
                "θ {theta}: {along_x}"
            );
            let along =
                yarn_deviation(&mesh, &topology, &geometry, &uv, centre, [c, s, 0.0]).unwrap();
            assert!(along < 1e-12, "θ {theta}: {along}");
        }
    }

    /// On a curved mesh every net edge is a chord of length h, every node lies on the
    /// mesh, and no cell's yarn angle leaves the limit.
    #[test]
    fn on_a_sphere_net_edges_are_chords_h_and_shear_stays_in_the_limit() {
        let mesh = generate::hemisphere(24, 1.0);
        let h = 0.04;
        let limit = 60.0;
        let net = net_on(&mesh, 0, [1.0, 0.0, 0.0], h, limit);
        let nodes: HashMap<(i32, i32), [f64; 3]> = net_nodes(&net).into_iter().collect();
        assert!(nodes.len() > 1000, "{} nodes", nodes.len());
        let mut cells = 0;
        for (&(i, j), &p) in &nodes {
            assert!(
                (norm3(p) - 1.0).abs() < 2e-3,
                "node ({i}, {j}) off the sphere"
            );
            for q in [(i + 1, j), (i, j + 1)] {
                if let Some(&r) = nodes.get(&q) {
                    let l = norm3(sub3(r, p));
                    assert!((l - h).abs() < 1e-12 * h, "edge ({i}, {j})–{q:?}: {l}");
                }
            }
            let (Some(a), Some(b)) = (nodes.get(&(i + 1, j)), nodes.get(&(i, j + 1))) else {
                continue;
            };
            let (eu, ev) = (sub3(*a, p), sub3(*b, p));
            let angle = norm3(cross3(eu, ev)).atan2(dot3(eu, ev)).to_degrees();
            if nodes.contains_key(&(i + 1, j + 1)) {
                cells += 1;
                assert!(
                    (limit - 1e-9..=180.0 - limit + 1e-9).contains(&angle),
                    "cell ({i}, {j}): yarn angle {angle}°"
                );
            }
        }
        assert!(cells > 800, "{cells} cells");
    }
}
