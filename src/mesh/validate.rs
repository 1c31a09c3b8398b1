//! Mesh checks: the structural ones [`Mesh::new`] relies on ([`check_arrays`]) and the full
//! topological/geometric report ([`validate`]) the solvers enforce.
//!
//! Inputs: positions `#V by 3` (f64), triangles `#F by 3` (u32 vertex indices). `validate`
//! needs a constructed [`Mesh`] (so indices are in range and coordinates finite). It is
//! linear in the mesh size: every test runs over the half-edge buckets of [`Topology`] or
//! over faces/vertices with tiny local sorts, never over pairs of faces.
//!
//! Unreferenced vertices are a warning, not a problem: the solvers ignore them.

use super::topology::{find, half_edge_ends, union, Topology};
use super::Mesh;
use crate::error::{Error, ErrorKind, Result};
use crate::linalg::{join_if, PARALLEL_SETUP_FROM_FACES};
use std::fmt;

/// Largest accepted |coordinate|: squared lengths of differences must stay finite.
const MAX_COORDINATE: f64 = 1e150;
/// Twice the area ≤ this × (longest edge)² counts as zero area (scale-free, catches needles).
const ZERO_AREA_RATIO: f64 = 1e-10;
/// Problems listed per kind before a summary line.
const LISTED_PER_KIND: usize = 20;

/// The checks `Mesh::new` relies on: non-empty, sizes fit u32 corner ids, finite and not
/// absurdly large coordinates, indices in range. Errors name the vertex or face.
pub(crate) fn check_arrays(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Result<()> {
    if positions.is_empty() || triangles.is_empty() {
        return Err(Error::invalid_mesh(format!(
            "the mesh is empty ({} vertices, {} triangles)",
            positions.len(),
            triangles.len()
        )));
    }
    if positions.len() > super::MAX_VERTICES || triangles.len() > super::MAX_TRIANGLES {
        return Err(Error::invalid_mesh(format!(
            "the mesh is too large ({} vertices, {} triangles)",
            positions.len(),
            triangles.len()
        )));
    }
    check_coordinates(positions)?;
    check_indices(triangles, positions.len())
}

fn check_coordinates(positions: &[[f64; 3]]) -> Result<()> {
    for (v, p) in positions.iter().enumerate() {
        if let Some(c) = p
            .iter()
            .find(|c| !c.is_finite() || c.abs() > MAX_COORDINATE)
        {
            let what = if c.is_finite() {
                "too large (|x| > 1e150)"
            } else {
                "not finite"
            };
            return Err(Error::invalid_mesh(format!(
                "vertex {v} has a coordinate that is {what}: ({}, {}, {})",
                p[0], p[1], p[2]
            ))
            .at_vertex(v as u32));
        }
    }
    Ok(())
}

fn check_indices(triangles: &[[u32; 3]], nv: usize) -> Result<()> {
    for (f, t) in triangles.iter().enumerate() {
        if let Some(k) = (0..3).find(|&k| t[k] as usize >= nv) {
            return Err(Error::invalid_mesh(format!(
                "face {f} corner {k} refers to vertex {}, but the mesh has only {nv} vertices",
                t[k]
            ))
            .at_face(f as u32));
        }
    }
    Ok(())
}

/// What kind of defect a [`Problem`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ProblemKind {
    RepeatedCorner,
    ZeroAreaFace,
    DuplicateFace,
    NonManifoldEdge,
    NonManifoldVertex,
    InconsistentOrientation,
    NotDisk,
    SeveralComponents,
}

const ALL_KINDS: [ProblemKind; 8] = [
    ProblemKind::RepeatedCorner,
    ProblemKind::ZeroAreaFace,
    ProblemKind::DuplicateFace,
    ProblemKind::NonManifoldEdge,
    ProblemKind::NonManifoldVertex,
    ProblemKind::InconsistentOrientation,
    ProblemKind::NotDisk,
    ProblemKind::SeveralComponents,
];

impl ProblemKind {
    /// The error kind a solver reports for this problem.
    pub fn error_kind(self) -> ErrorKind {
        match self {
            ProblemKind::NotDisk | ProblemKind::SeveralComponents => ErrorKind::NotDisk,
            _ => ErrorKind::InvalidMesh,
        }
    }

    /// snake_case name, as printed in reports.
    pub fn name(self) -> &'static str {
        match self {
            ProblemKind::RepeatedCorner => "repeated_corner",
            ProblemKind::ZeroAreaFace => "zero_area_face",
            ProblemKind::DuplicateFace => "duplicate_face",
            ProblemKind::NonManifoldEdge => "non_manifold_edge",
            ProblemKind::NonManifoldVertex => "non_manifold_vertex",
            ProblemKind::InconsistentOrientation => "inconsistent_orientation",
            ProblemKind::NotDisk => "not_disk",
            ProblemKind::SeveralComponents => "several_components",
        }
    }
}

/// One defect, naming the offending vertex and/or face when there is one. A summary entry
/// ("... and N more <kind>") names neither.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub kind: ProblemKind,
    pub message: String,
    pub vertex: Option<u32>,
    pub face: Option<u32>,
}

impl Problem {
    fn new(kind: ProblemKind, message: String) -> Problem {
        Problem {
            kind,
            message,
            vertex: None,
            face: None,
        }
    }
    fn at_vertex(mut self, v: u32) -> Problem {
        self.vertex = Some(v);
        self
    }
    fn at_face(mut self, f: u32) -> Problem {
        self.face = Some(f);
        self
    }
}

/// The result of [`validate`]: counts, topology numbers, problems (grouped by kind in
/// declaration order, at most 20 listed per kind plus a summary entry) and unreferenced
/// vertices (a warning only).
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationReport {
    pub vertex_count: usize,
    pub face_count: usize,
    pub problems: Vec<Problem>,
    pub unreferenced_vertices: Vec<u32>,
    pub euler_characteristic: i64,
    pub boundary_loops: usize,
    pub components: usize,
}

impl ValidationReport {
    /// No problems (unreferenced vertices do not count).
    pub fn is_valid(&self) -> bool {
        self.problems.is_empty()
    }

    /// The first problem as an [`Error`] of the matching kind, naming its vertex/face.
    pub fn first_error(&self) -> Option<Error> {
        self.problems.first().map(|p| Error {
            kind: p.kind.error_kind(),
            message: p.message.clone(),
            vertex: p.vertex,
            face: p.face,
        })
    }

    fn disk_undecided(&self) -> bool {
        self.problems
            .iter()
            .any(|p| p.kind == ProblemKind::NonManifoldEdge)
    }
}

impl fmt::Display for ValidationReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "mesh: {} vertices, {} faces",
            self.vertex_count, self.face_count
        )?;
        writeln!(
            f,
            "Euler characteristic {}, {} boundary loop(s), {} component(s)",
            self.euler_characteristic, self.boundary_loops, self.components
        )?;
        if self.problems.is_empty() {
            writeln!(f, "no problems")?;
        } else {
            writeln!(f, "problems:")?;
        }
        for p in &self.problems {
            writeln!(f, "  {}: {}", p.kind.name(), p.message)?;
        }
        if self.disk_undecided() {
            writeln!(
                f,
                "  disk-ness not decided: the mesh has non-manifold edges"
            )?;
        }
        write_unreferenced(f, &self.unreferenced_vertices)
    }
}

fn write_unreferenced(f: &mut fmt::Formatter<'_>, unref: &[u32]) -> fmt::Result {
    if unref.is_empty() {
        return Ok(());
    }
    let shown: Vec<String> = unref.iter().take(10).map(|v| v.to_string()).collect();
    let more = if unref.len() > 10 { ", ..." } else { "" };
    writeln!(
        f,
        "warning: {} unreferenced vertices (ignored by the solvers): {}{more}",
        unref.len(),
        shown.join(", ")
    )
}

/// Collects problems per kind, keeping the first few of each and counting the rest.
struct Collector {
    listed: Vec<Vec<Problem>>,
    counts: Vec<usize>,
}

impl Collector {
    fn new() -> Collector {
        Collector {
            listed: vec![Vec::new(); ALL_KINDS.len()],
            counts: vec![0; ALL_KINDS.len()],
        }
    }

    fn push(&mut self, p: Problem) {
        let i = p.kind as usize;
        self.counts[i] += 1;
        if self.listed[i].len() < LISTED_PER_KIND {
            self.listed[i].push(p);
        }
    }

    /// Adds what `other` collected, as if its problems had been pushed here.
    fn absorb(&mut self, other: Collector) {
        for (i, listed) in other.listed.into_iter().enumerate() {
            let room = LISTED_PER_KIND.saturating_sub(self.listed[i].len());
            self.listed[i].extend(listed.into_iter().take(room));
            self.counts[i] += other.counts[i];
        }
    }

    fn count(&self, kind: ProblemKind) -> usize {
        self.counts[kind as usize]
    }

    fn finish(self) -> Vec<Problem> {
        let mut out = Vec::new();
        for (i, listed) in self.listed.into_iter().enumerate() {
            let extra = self.counts[i] - listed.len();
            out.extend(listed);
            if extra > 0 {
                let kind = ALL_KINDS[i];
                out.push(Problem::new(
                    kind,
                    format!("... and {extra} more {}", kind.name()),
                ));
            }
        }
        out
    }
}

/// Full report: repeated corners, zero-area (and needle) faces, duplicate faces,
/// non-manifold edges and vertices, inconsistent orientation, several components and
/// non-disk topology (the last two only when all edges are manifold).
pub fn validate(mesh: &Mesh) -> ValidationReport {
    validate_with(mesh, &Topology::new(mesh))
}

/// [`validate`] with an already built topology (the solvers need it anyway).
pub fn validate_with(mesh: &Mesh, topo: &Topology) -> ValidationReport {
    let tris = mesh.triangles();
    // The checks are independent and each reports kinds of its own, which the report
    // lists by kind: run side by side, merged in this fixed order, they give the same
    // report as one after the other.
    let run = |check: &(dyn Fn(&mut Collector) + Sync)| {
        let mut c = Collector::new();
        check(&mut c);
        c
    };
    let parallel = tris.len() >= PARALLEL_SETUP_FROM_FACES;
    let ((corners, areas), (duplicates, (edges, fans))) = join_if(
        parallel,
        || {
            join_if(
                parallel,
                || run(&|c| check_repeated_corners(tris, c)),
                || run(&|c| check_zero_area(mesh, c)),
            )
        },
        || {
            join_if(
                parallel,
                || run(&|c| check_duplicates(topo, tris, c)),
                || {
                    join_if(
                        parallel,
                        || run(&|c| check_edges(topo, tris, c)),
                        || run(&|c| check_vertex_fans(topo, tris, c)),
                    )
                },
            )
        },
    );
    let mut c = Collector::new();
    for part in [corners, areas, duplicates, edges, fans] {
        c.absorb(part);
    }
    if c.count(ProblemKind::NonManifoldEdge) == 0 {
        check_global(topo, &mut c);
    }
    ValidationReport {
        vertex_count: mesh.vertex_count(),
        face_count: tris.len(),
        problems: c.finish(),
        unreferenced_vertices: (0..mesh.vertex_count() as u32)
            .filter(|&v| !topo.referenced[v as usize])
            .collect(),
        euler_characteristic: topo.euler_characteristic,
        boundary_loops: topo.boundary_loops.len(),
        components: topo.components,
    }
}

fn has_repeated_corner(t: &[u32; 3]) -> bool {
    t[0] == t[1] || t[1] == t[2] || t[0] == t[2]
}

fn check_repeated_corners(tris: &[[u32; 3]], c: &mut Collector) {
    for (f, t) in tris
        .iter()
        .enumerate()
        .filter(|(_, t)| has_repeated_corner(t))
    {
        let v = if t[0] == t[1] || t[0] == t[2] {
            t[0]
        } else {
            t[1]
        };
        c.push(
            Problem::new(
                ProblemKind::RepeatedCorner,
                format!(
                    "face {f} uses vertex {v} more than once ({}, {}, {})",
                    t[0], t[1], t[2]
                ),
            )
            .at_face(f as u32)
            .at_vertex(v),
        );
    }
}

/// Twice the area relative to the longest edge squared. Edges are scaled by the longest
/// one first so the cross product cannot overflow; 0 for a face whose corners coincide.
fn relative_area(p: &[[f64; 3]], t: &[u32; 3]) -> f64 {
    let [a, b, c] = t.map(|i| p[i as usize]);
    let sub = |x: [f64; 3], y: [f64; 3]| [x[0] - y[0], x[1] - y[1], x[2] - y[2]];
    let norm = |x: [f64; 3]| (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
    let (e1, e2, e3) = (sub(b, a), sub(c, a), sub(c, b));
    let longest = norm(e1).max(norm(e2)).max(norm(e3));
    if longest == 0.0 {
        return 0.0;
    }
    let (u, w) = (e1.map(|x| x / longest), e2.map(|x| x / longest));
    norm([
        u[1] * w[2] - u[2] * w[1],
        u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0],
    ])
}

fn check_zero_area(mesh: &Mesh, c: &mut Collector) {
    let p = mesh.positions();
    for (f, t) in mesh.triangles().iter().enumerate() {
        if has_repeated_corner(t) {
            continue; // already reported as a repeated corner
        }
        let r = relative_area(p, t);
        if r <= ZERO_AREA_RATIO {
            c.push(
                Problem::new(
                    ProblemKind::ZeroAreaFace,
                    format!(
                        "face {f} ({}, {}, {}) has (near) zero area: twice its area is {r:.3e} \
                         x its longest edge squared (limit 1e-10; collinear or needle face)",
                        t[0], t[1], t[2]
                    ),
                )
                .at_face(f as u32),
            );
        }
    }
}

fn sorted3(t: &[u32; 3]) -> [u32; 3] {
    let mut s = *t;
    s.sort_unstable();
    s
}

/// Duplicates share all three edges; each face is examined only in the bucket of its
/// two smallest vertices, where copies are adjacent once sorted by the third vertex.
fn check_duplicates(topo: &Topology, tris: &[[u32; 3]], c: &mut Collector) {
    let mut third: Vec<(u32, u32)> = Vec::new();
    for (e, edge) in topo.edges.iter().enumerate() {
        let hes = topo.half_edges_of_edge(e);
        if hes.len() < 2 {
            continue;
        }
        third.clear();
        for &h in hes {
            let f = h / 3;
            let s = sorted3(&tris[f as usize]);
            if s[0] != s[1] && s[1] != s[2] && [s[0], s[1]] == *edge {
                third.push((s[2], f));
            }
        }
        third.sort_unstable();
        report_duplicate_runs(&third, edge, c);
    }
}

fn report_duplicate_runs(third: &[(u32, u32)], edge: &[u32; 2], c: &mut Collector) {
    let mut first = 0;
    for i in 1..third.len() {
        if third[i].0 != third[first].0 {
            first = i;
            continue;
        }
        let (z, orig, dup) = (third[i].0, third[first].1, third[i].1);
        c.push(
            Problem::new(
                ProblemKind::DuplicateFace,
                format!(
                    "face {dup} repeats face {orig} (same vertices {}, {}, {z})",
                    edge[0], edge[1]
                ),
            )
            .at_face(dup),
        );
    }
}

/// Non-manifold edges (more than two faces) and orientation (two faces running their
/// shared edge the same way).
fn check_edges(topo: &Topology, tris: &[[u32; 3]], c: &mut Collector) {
    for (e, &[a, b]) in topo.edges.iter().enumerate() {
        let hes = topo.half_edges_of_edge(e);
        if hes.len() > 2 {
            let faces: Vec<String> = hes.iter().take(6).map(|h| (h / 3).to_string()).collect();
            let more = if hes.len() > 6 { ", ..." } else { "" };
            c.push(
                Problem::new(
                    ProblemKind::NonManifoldEdge,
                    format!(
                        "edge {a}-{b} is shared by {} faces ({}{more}); at most 2 allowed",
                        hes.len(),
                        faces.join(", ")
                    ),
                )
                .at_vertex(a)
                .at_face(hes[0] / 3),
            );
        } else if hes.len() == 2 {
            let (from0, to0) = half_edge_ends(tris, hes[0]);
            if from0 == half_edge_ends(tris, hes[1]).0 {
                let (f0, f1) = (hes[0] / 3, hes[1] / 3);
                c.push(
                    Problem::new(
                        ProblemKind::InconsistentOrientation,
                        format!(
                            "faces {f0} and {f1} both run their shared edge {from0}->{to0} in \
                             the same direction: their orientations disagree (flip one)"
                        ),
                    )
                    .at_face(f1),
                );
            }
        }
    }
}

/// A vertex is non-manifold when its faces fall into several fans: faces are linked
/// when they share an edge at the vertex; count the groups with a local union-find.
fn check_vertex_fans(topo: &Topology, tris: &[[u32; 3]], c: &mut Collector) {
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    let mut parent: Vec<u32> = Vec::new();
    for v in 0..topo.referenced.len() as u32 {
        let fans = count_fans(topo.corners_of_vertex(v), tris, &mut pairs, &mut parent);
        if fans > 1 {
            c.push(
                Problem::new(
                    ProblemKind::NonManifoldVertex,
                    format!(
                        "vertex {v}: its faces form {fans} separate fans (the surface is pinched \
                         there, e.g. two cones touching at a point)"
                    ),
                )
                .at_vertex(v),
            );
        }
    }
}

fn count_fans(
    corners: &[u32],
    tris: &[[u32; 3]],
    pairs: &mut Vec<(u32, u32)>,
    parent: &mut Vec<u32>,
) -> usize {
    pairs.clear();
    let mut n = 0u32;
    for &cn in corners {
        let t = &tris[cn as usize / 3];
        if has_repeated_corner(t) {
            continue;
        }
        let k = cn as usize % 3;
        pairs.push((t[(k + 1) % 3], n));
        pairs.push((t[(k + 2) % 3], n));
        n += 1;
    }
    if n <= 1 {
        return n as usize;
    }
    pairs.sort_unstable();
    parent.clear();
    parent.extend(0..n);
    for w in pairs.windows(2) {
        if w[0].0 == w[1].0 {
            union(parent, w[0].1, w[1].1);
        }
    }
    (0..n).filter(|&i| find(parent, i) == i).count()
}

fn check_global(topo: &Topology, c: &mut Collector) {
    if topo.components > 1 {
        let second = topo.component_representatives[1];
        c.push(
            Problem::new(
                ProblemKind::SeveralComponents,
                format!(
                    "the mesh has {} connected components (vertex {second} is in the second); \
                     flatten each piece separately",
                    topo.components
                ),
            )
            .at_vertex(second),
        );
        return;
    }
    let (chi, loops) = (topo.euler_characteristic, topo.boundary_loops.len());
    if chi != 1 || loops != 1 {
        c.push(Problem::new(
            ProblemKind::NotDisk,
            not_disk_message(chi, loops),
        ));
    }
}

fn not_disk_message(chi: i64, loops: usize) -> String {
    let why = match loops {
        0 => "a closed surface has no boundary".to_string(),
        1 => format!("one boundary but χ = {chi}: the surface has handles"),
        n => format!("{n} boundary loops: the piece has holes or is a tube"),
    };
    format!(
        "the mesh is not a topological disk: Euler characteristic χ = {chi}, {loops} boundary \
         loop(s) (a disk has χ = 1 and one loop); {why}; cut it open along seams first: \
         `weft flatten --auto-cut` (automatic cuts) or `--seams seams.txt` (your seams), \
         in the API cut_to_disk / cut_along (C: weft_mesh_cut_to_disk / weft_mesh_cut_along)"
    )
}
