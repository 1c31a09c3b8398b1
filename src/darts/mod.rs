//! Darts: slits cut from the outline into a piece where the fabric cannot follow the
//! surface, the way a pattern maker takes in fullness.
//!
//! A piece whose flattening is out of limits — the average Chebyshev error above
//! [`DartOptions::max_error`], the shear above [`DartOptions::shear_limit_deg`], flipped
//! faces, or an outline that crosses itself — gets a dart: an edge path from the interior
//! vertex where the flattening is worst (its *point*, the vertex whose incident faces have
//! the highest area-weighted mean error, or shear excess) to the nearest outline vertex (the
//! *opening*), by Dijkstra over the 3-D edge lengths (ties to the lower vertex index). The
//! mesh is cut open along it ([`crate::mesh::cut_along`], as `--seams` does: the point
//! stays one vertex, the others split into the two sides), flattened again from scratch,
//! and so on until the limits hold, [`DartOptions::max_darts`] darts are cut, or a dart
//! does not improve the piece (the error or shear it was cut for no lower, or another limit
//! newly broken: that dart is not kept and the round before it is the result). This is how
//! darts are placed in pattern making: the point at the peak of curvature (where the
//! fabric must stretch or shear most), the opening on the seam line.
//!
//! Anchors: OptCuts (Li, Kaufman, Kim, Sorkine-Hornung, Sheffer 2018, "OptCuts: joint
//! optimization of surface cuts and parameterization") alternates a parameterisation with
//! topology steps that open (or close) boundary-to-interior edge paths where the distortion
//! is highest; Autocuts (Poranne, Tarini, Huber, Panozzo, Sorkine-Hornung 2017) optimises
//! the cuts and the map jointly. The simplification here: greedy, error-driven path cuts
//! only (OptCuts' boundary-split topology step without its merges, its interior splits or
//! its energy-balanced acceptance test): a dart is never closed again, each is the shortest
//! path to the outline, and each round re-flattens from the solver's own start.
//!
//! Default target ([`DEFAULT_MAX_ERROR`] = 1e-4): D² = (s_u − 1)² + (s_v − 1)² per face, so
//! an average of 1e-4 is an RMS yarn strain of 1% when one yarn takes it all (√1e-4), 0.71%
//! on each when both share it. That is below what a woven cloth gives under its own weight
//! and handling (crimp interchange lets plain weaves extend a few percent along the yarns
//! before the yarns themselves stretch), so a piece within it hangs as cut; 1e-3 (3.2%)
//! would already show as puckering on a stiff cloth.
//!
//! Outputs ([`DartedPiece`]): the cut mesh ([`CutMesh`]: the original vertices plus one copy
//! per dart side, written back with per-corner vt by [`to_obj_string`], the format of
//! [`crate::io::obj::write_obj_cut`] plus comments naming the vt of each dart side), its
//! uv, and per dart its vertex path in original indices (point first), its 3-D length and
//! the uv lengths of its two sides. Sewn back together they must match: when a dart's sides
//! differ by more than a seam may (0.1 %), [`flatten_with_darts`] sews them to equal length
//! with the garment's joint solve ([`match_sides`], in `sides.rs`).
//!
//! Errors: the options are checked (`InvalidArgument`); the mesh and the solver errors pass
//! through. No printing; the result is a pure function of the inputs (deterministic ties
//! and the solver's bit-identical results).

use crate::error::{Error, Result};
use crate::geometry::{norm3, sub3, FaceGeometry};
use crate::mesh::heap::HeapItem;
use crate::mesh::{cut_along, CutMesh, Mesh, Topology};
use crate::metrics::{face_metrics, summarize, ErrorSummary, FaceMetrics};
use crate::outline::outline_edges;
use crate::{Constraints, Report, Solver, SolverOptions};
use std::collections::BinaryHeap;

mod sides;
pub use sides::{match_sides, side_mismatch, SIDE_TOLERANCE};

/// The default error target of [`DartOptions::max_error`] (see the module docs).
pub const DEFAULT_MAX_ERROR: f64 = 1e-4;

/// The default number of darts at most.
pub const DEFAULT_MAX_DARTS: usize = 8;

/// When a piece is within limits, and how many darts may be cut.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DartOptions {
    /// Largest accepted error_avg (Σ A D² / Σ A); default [`DEFAULT_MAX_ERROR`].
    pub max_error: f64,
    /// Smallest accepted yarn angle α0 in degrees (as `SolverOptions::shear_limit_deg`):
    /// the shear may be at most 90° − α0; 0 = no shear limit (the default).
    pub shear_limit_deg: f64,
    /// Most darts cut; 0 cuts none (the piece is flattened once).
    pub max_darts: usize,
}

impl Default for DartOptions {
    fn default() -> DartOptions {
        DartOptions {
            max_error: DEFAULT_MAX_ERROR,
            shear_limit_deg: 0.0,
            max_darts: DEFAULT_MAX_DARTS,
        }
    }
}

impl DartOptions {
    /// `InvalidArgument` naming the field for a target that is not a finite positive
    /// error, or a yarn angle outside [0, 90).
    pub fn check(&self) -> Result<()> {
        if !(self.max_error.is_finite() && self.max_error > 0.0) {
            return Err(Error::invalid_argument(format!(
                "the dart error target (max_error) must be positive and finite, got {}",
                self.max_error
            )));
        }
        if !(self.shear_limit_deg.is_finite() && (0.0..90.0).contains(&self.shear_limit_deg)) {
            return Err(Error::invalid_argument(format!(
                "the dart shear limit (smallest yarn angle, degrees) must be in [0, 90), got {}",
                self.shear_limit_deg
            )));
        }
        Ok(())
    }

    /// The largest accepted shear angle |90° − α| in degrees (90 without a limit).
    pub fn max_shear_deg(&self) -> f64 {
        90.0 - self.shear_limit_deg
    }
}

/// Which limit a dart was cut for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DartReason {
    /// error_avg above the target: the point is the vertex of highest mean error.
    Error,
    /// Shear above the limit: the point is the vertex of highest mean shear excess.
    Shear,
    /// Flipped faces: the point is where the flipped area (then the error) is highest.
    Flipped,
    /// The outline crosses itself: the point is where the error is highest.
    Overlap,
}

/// One dart.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Dart {
    /// Original vertex indices along the dart, from its point (apex) to its opening on the
    /// outline.
    pub path: Vec<u32>,
    /// Its length on the surface.
    pub length_3d: f64,
    /// The uv lengths of its two sides (left, right as in [`crate::mesh::SeamEdge`]).
    pub uv_lengths: [f64; 2],
    /// Why it was cut.
    pub reason: DartReason,
}

/// The quality of one flattening of the loop.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DartRound {
    /// Darts cut before this flattening.
    pub darts: usize,
    pub error_avg: f64,
    pub max_shear_deg: f64,
    pub flipped: u32,
    /// Pairs of outline edges that cross in uv.
    pub overlaps: usize,
    pub iterations: u32,
}

/// The result of [`flatten_with_darts`].
#[derive(Debug, Clone)]
pub struct DartedPiece {
    /// The mesh cut open along the darts (identity when none was cut).
    pub cut: CutMesh,
    /// The flattening of `cut.mesh()`, `#V_cut by 2`.
    pub uv: Vec<[f64; 2]>,
    /// The darts, in the order they were cut (seam i of `cut` is dart i).
    pub darts: Vec<Dart>,
    /// The last flattening's report and error.
    pub report: Report,
    pub error: ErrorSummary,
    /// Pairs of outline edges of the final uv that cross.
    pub overlaps: usize,
    /// Whether the final flattening is within the limits.
    pub within_limits: bool,
    /// Every flattening of the loop, first (no dart) to last.
    pub rounds: Vec<DartRound>,
}

impl DartedPiece {
    /// The two sides of dart `i` in uv (left, right), each from the point to the opening.
    pub fn dart_sides(&self, i: usize) -> [Vec<[f64; 2]>; 2] {
        dart_sides(&self.cut, &self.uv, i)
    }
}

/// The two sides of seam `i` of `cut` in `uv` (left, right), each a polyline along the
/// seam's direction.
pub fn dart_sides(cut: &CutMesh, uv: &[[f64; 2]], i: usize) -> [Vec<[f64; 2]>; 2] {
    side_vertices(cut, i).map(|side| side.iter().map(|&v| uv[v as usize]).collect())
}

/// The cut vertices along both sides of seam `i` (left, right).
fn side_vertices(cut: &CutMesh, i: usize) -> [Vec<u32>; 2] {
    let edges = &cut.seam_edges()[cut.seams()[i].edges.clone()];
    let side = |pick: fn(&crate::mesh::SeamEdge) -> [u32; 2]| {
        let mut line = Vec::with_capacity(edges.len() + 1);
        for (k, e) in edges.iter().enumerate() {
            let [a, b] = pick(e);
            if k == 0 {
                line.push(a);
            }
            line.push(b);
        }
        line
    };
    [side(|e| e.left), side(|e| e.right)]
}

/// The start of the comment line naming one side of a dart in [`to_obj_string`].
const DART_COMMENT: &str = "# dart ";

/// The OBJ text of a darted piece: [`crate::io::obj::to_obj_cut_string`] (per-corner vt) with,
/// after the header comments, one comment per dart side, `# dart I left vt A B C ...` and
/// `# dart I right vt ...` (1-based vt indices from the point to the opening), so that
/// readers of the flattened OBJ ([`read_dart_sides`], `weft export`) can draw the darts.
pub fn to_obj_string(piece: &DartedPiece) -> Result<String> {
    let text = crate::io::obj::to_obj_cut_string(&piece.cut, &piece.uv)?;
    let header_end = text
        .lines()
        .take_while(|l| l.starts_with('#'))
        .map(|l| l.len() + 1)
        .sum::<usize>();
    let mut comments = String::new();
    for i in 0..piece.darts.len() {
        for (name, side) in ["left", "right"].iter().zip(side_vertices(&piece.cut, i)) {
            comments += &format!("{DART_COMMENT}{i} {name} vt");
            for v in side {
                comments += &format!(" {}", v as u64 + 1);
            }
            comments.push('\n');
        }
    }
    Ok(format!(
        "{}{comments}{}",
        &text[..header_end],
        &text[header_end..]
    ))
}

/// The dart sides of an OBJ text written by [`to_obj_string`], in uv (from its `vt` lines):
/// per dart (left, right). Comment lines that are not well-formed dart sides, or that
/// name a missing vt, are `InvalidArgument` naming the line; a text without darts gives
/// none.
pub fn read_dart_sides(text: &str) -> Result<Vec<[Vec<[f64; 2]>; 2]>> {
    let mut vt: Vec<[f64; 2]> = Vec::new();
    let mut sides: Vec<(usize, usize, Vec<usize>, usize)> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if let Some(rest) = line.strip_prefix("vt ") {
            let w: Vec<f64> = rest
                .split_whitespace()
                .take(2)
                .filter_map(|x| x.parse().ok())
                .collect();
            vt.push([
                w.first().copied().unwrap_or(0.0),
                w.get(1).copied().unwrap_or(0.0),
            ]);
        } else if let Some(rest) = line.strip_prefix(DART_COMMENT) {
            let bad = || {
                Error::invalid_argument(format!(
                    "line {}: {line:?} is not a dart side (`# dart I left|right vt A B ...`)",
                    n + 1
                ))
            };
            let words: Vec<&str> = rest.split_whitespace().collect();
            let dart: usize = words.first().and_then(|w| w.parse().ok()).ok_or_else(bad)?;
            let side = match words.get(1) {
                Some(&"left") => 0,
                Some(&"right") => 1,
                _ => return Err(bad()),
            };
            if words.get(2) != Some(&"vt") || words.len() < 5 {
                return Err(bad());
            }
            let indices = words[3..]
                .iter()
                .map(|w| w.parse::<usize>().ok().filter(|&k| k > 0))
                .collect::<Option<Vec<usize>>>()
                .ok_or_else(bad)?;
            sides.push((dart, side, indices, n + 1));
        }
    }
    let count = sides.iter().map(|s| s.0 + 1).max().unwrap_or(0);
    let mut out = vec![[Vec::new(), Vec::new()]; count];
    for (dart, side, indices, line) in sides {
        let mut points = Vec::with_capacity(indices.len());
        for k in indices {
            let p = vt.get(k - 1).ok_or_else(|| {
                Error::invalid_argument(format!(
                    "line {line}: dart {dart} names vt {k}, the file has {}",
                    vt.len()
                ))
            })?;
            points.push(*p);
        }
        out[dart][side] = points;
    }
    Ok(out)
}

/// Flattens `mesh` (a disk) with `options`, cutting darts until the flattening is within
/// `darts`' limits or `darts.max_darts` are cut, then sews the darts' sides to equal length
/// where they differ ([`match_sides`]; see the module docs). `constraints` name vertices of
/// `mesh`; the cut keeps their numbers.
pub fn flatten_with_darts(
    mesh: &Mesh,
    constraints: &Constraints,
    options: &SolverOptions,
    darts: &DartOptions,
) -> Result<DartedPiece> {
    let mut piece = flatten_with_darts_by(mesh, darts, &mut |m: &Mesh| {
        let mut solver = Solver::new(m, constraints, options)?;
        let report = solver.flatten()?;
        Ok((solver.uv().to_vec(), report))
    })?;
    match_sides(&mut piece, constraints, options, darts)?;
    Ok(piece)
}

/// One flattening of the dart loop: the uv of the given (cut) mesh and its report.
pub type FlattenFn<'a> = dyn FnMut(&Mesh) -> Result<(Vec<[f64; 2]>, Report)> + 'a;

/// [`flatten_with_darts`] with the flattening done by `flatten(mesh)` (returning the uv
/// and its report), e.g. to time it or keep more of the solver's output. `flatten` is
/// called once per round, on the cut mesh of that round. The darts' sides are left as
/// flattened: call [`match_sides`] on the result to sew them to equal length.
pub fn flatten_with_darts_by(
    mesh: &Mesh,
    options: &DartOptions,
    flatten: &mut FlattenFn<'_>,
) -> Result<DartedPiece> {
    options.check()?;
    let mut paths: Vec<Vec<u32>> = Vec::new();
    let mut reasons: Vec<DartReason> = Vec::new();
    let mut rounds = Vec::new();
    let mut cut = cut_along(mesh, &[])?;
    // The round before the last dart, kept to fall back to.
    let mut kept: Option<Flattened> = None;
    loop {
        let current = cut.mesh();
        let (uv, report) = flatten(current)?;
        let geometry = FaceGeometry::new(current);
        let faces = face_metrics(current, &geometry, &uv);
        let error = summarize(&geometry, &faces);
        let topology = Topology::new(current);
        let overlaps =
            crate::outline::edge_crossings(&outline_edges(current, &topology), &uv).count as usize;
        rounds.push(DartRound {
            darts: paths.len(),
            error_avg: error.error_avg,
            max_shear_deg: error.max_shear_deg,
            flipped: error.flipped,
            overlaps,
            iterations: report.iterations,
        });
        let worse = match (&kept, rounds.as_slice(), reasons.last()) {
            (Some(_), [.., before, after], Some(&reason)) => {
                !improves(options, reason, before, after)
            }
            _ => false,
        };
        if worse {
            if let Some(before) = kept.take() {
                // The last dart made the piece worse: a pattern maker would not keep it.
                paths.pop();
                reasons.pop();
                let still = violated(options, &before.error, before.overlaps);
                return Ok(finish(before, paths, reasons, still, rounds));
            }
        }
        let reason = violated(options, &error, overlaps);
        let point = match reason {
            Some(r) if paths.len() < options.max_darts => {
                worst_vertex(&topology, &geometry, &faces, options, r).map(|v| (v, r))
            }
            _ => None,
        };
        let Some((apex, reason)) = point else {
            let last = Flattened {
                cut,
                uv,
                report,
                error,
                overlaps,
            };
            return Ok(finish(last, paths, reasons, reason, rounds));
        };
        let path = path_to_outline(current, &topology, apex);
        paths.push(path.iter().map(|&v| cut.vertex_map()[v as usize]).collect());
        reasons.push(reason);
        let next = cut_along(mesh, &paths)?;
        kept = Some(Flattened {
            cut: std::mem::replace(&mut cut, next),
            uv,
            report,
            error,
            overlaps,
        });
    }
}

/// One round's flattening of the dart loop.
struct Flattened {
    cut: CutMesh,
    uv: Vec<[f64; 2]>,
    report: Report,
    error: ErrorSummary,
    overlaps: usize,
}

fn finish(
    last: Flattened,
    paths: Vec<Vec<u32>>,
    reasons: Vec<DartReason>,
    violated: Option<DartReason>,
    rounds: Vec<DartRound>,
) -> DartedPiece {
    let Flattened {
        cut,
        uv,
        report,
        error,
        overlaps,
    } = last;
    let lengths = crate::seams::seam_report(&cut, &uv).expect("the uv is the cut mesh's");
    let darts = paths
        .into_iter()
        .zip(reasons)
        .zip(lengths)
        .map(|((path, reason), s)| Dart {
            path,
            length_3d: s.length_3d,
            uv_lengths: [s.left_uv, s.right_uv],
            reason,
        })
        .collect();
    DartedPiece {
        cut,
        uv,
        darts,
        report,
        error,
        overlaps,
        within_limits: violated.is_none(),
        rounds,
    }
}

/// Whether the round `after` a dart cut for `reason` is better than the round `before`
/// it: it breaks no limit that `before` kept, and, for a dart cut for the error or the
/// shear, that measure went down.
fn improves(
    options: &DartOptions,
    reason: DartReason,
    before: &DartRound,
    after: &DartRound,
) -> bool {
    let broken = |r: &DartRound| {
        [
            r.flipped > 0,
            r.error_avg.is_nan() || r.error_avg > options.max_error,
            options.shear_limit_deg > 0.0 && r.max_shear_deg > options.max_shear_deg(),
            r.overlaps > 0,
        ]
    };
    let newly_broken = broken(after)
        .iter()
        .zip(broken(before))
        .any(|(&now, was)| now && !was);
    let better = match reason {
        DartReason::Error => after.error_avg < before.error_avg,
        DartReason::Shear => after.max_shear_deg < before.max_shear_deg,
        // Folds and crossings are counts that a first dart may not lower yet (a frill
        // needs several before its outline clears): such a dart is judged by the other
        // limits only.
        DartReason::Flipped | DartReason::Overlap => true,
    };
    better && !newly_broken
}

/// The first limit the flattening breaks, if any.
fn violated(options: &DartOptions, e: &ErrorSummary, overlaps: usize) -> Option<DartReason> {
    if e.flipped > 0 {
        Some(DartReason::Flipped)
    } else if e.error_avg.is_nan() || e.error_avg > options.max_error {
        Some(DartReason::Error)
    } else if options.shear_limit_deg > 0.0 && e.max_shear_deg > options.max_shear_deg() {
        Some(DartReason::Shear)
    } else if overlaps > 0 {
        Some(DartReason::Overlap)
    } else {
        None
    }
}

/// The interior vertex whose incident faces have the highest area-weighted mean score
/// (ties to the lower index); `None` when every vertex is on the outline.
fn worst_vertex(
    topology: &Topology,
    geometry: &FaceGeometry,
    faces: &[FaceMetrics],
    options: &DartOptions,
    reason: DartReason,
) -> Option<u32> {
    let score = |t: usize| {
        let f = &faces[t];
        let error = if f.error.is_finite() {
            f.error
        } else {
            f64::MAX
        };
        match reason {
            DartReason::Shear if !f.flipped => (f.shear_deg() - options.max_shear_deg()).max(0.0),
            DartReason::Flipped => f.flipped as u8 as f64 * (1.0 + error),
            _ => error,
        }
    };
    let mut best: Option<(f64, u32)> = None;
    for v in 0..topology.referenced.len() as u32 {
        if !topology.referenced[v as usize] || topology.is_boundary_vertex(v) {
            continue;
        }
        let (mut weighted, mut area) = (0.0, 0.0);
        for &c in topology.corners_of_vertex(v) {
            let t = c as usize / 3;
            weighted += geometry.area[t] * score(t);
            area += geometry.area[t];
        }
        let mean = if area > 0.0 { weighted / area } else { 0.0 };
        if best.map_or(true, |(b, _)| mean > b) {
            best = Some((mean, v));
        }
    }
    best.map(|(_, v)| v)
}

/// The shortest edge path (3-D lengths, ties to the lower vertex index) from the interior
/// vertex `apex` to the nearest outline vertex, apex first; only its last vertex is on
/// the outline.
fn path_to_outline(mesh: &Mesh, topology: &Topology, apex: u32) -> Vec<u32> {
    let p = mesh.positions();
    let n = mesh.vertex_count();
    let mut dist = vec![f64::INFINITY; n];
    let mut prev = vec![u32::MAX; n];
    let mut heap = BinaryHeap::new();
    dist[apex as usize] = 0.0;
    heap.push(HeapItem(0.0, apex));
    while let Some(HeapItem(d, v)) = heap.pop() {
        if d > dist[v as usize] {
            continue;
        }
        if topology.is_boundary_vertex(v) {
            let mut path = vec![v];
            let mut w = v;
            while w != apex {
                w = prev[w as usize];
                path.push(w);
            }
            path.reverse();
            return path;
        }
        for &w in topology.neighbors(v) {
            let nd = d + norm3(sub3(p[v as usize], p[w as usize]));
            if nd < dist[w as usize] || (nd == dist[w as usize] && v < prev[w as usize]) {
                dist[w as usize] = nd;
                prev[w as usize] = v;
                heap.push(HeapItem(nd, w));
            }
        }
    }
    // A disk's interior vertex always reaches its outline.
    unreachable!("vertex {apex} of a disk does not reach the outline")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_are_checked_and_name_the_field() {
        assert!(DartOptions::default().check().is_ok());
        let bad = DartOptions {
            max_error: 0.0,
            ..DartOptions::default()
        };
        assert!(bad.check().unwrap_err().message.contains("max_error"));
        let bad = DartOptions {
            shear_limit_deg: 90.0,
            ..DartOptions::default()
        };
        assert!(bad.check().unwrap_err().message.contains("shear limit"));
    }

    #[test]
    fn the_dart_runs_from_the_worst_vertex_to_the_nearest_outline_vertex() {
        // A 4 x 4 plane with all the error at the centre vertex (2, 2): the point is the
        // centre, the path the two edges straight down to the outline (ties to the lower
        // index: the four directions are equally long).
        let (mesh, _) = crate::generate::plane(4, 4, 1.0, 1.0);
        let topology = Topology::new(&mesh);
        let geometry = FaceGeometry::new(&mesh);
        let centre = crate::generate::grid_index(4, 2, 2);
        let faces: Vec<FaceMetrics> = mesh
            .triangles()
            .iter()
            .map(|t| FaceMetrics {
                error: if t.contains(&centre) { 0.5 } else { 0.01 },
                stretch_u: 1.0,
                stretch_v: 1.0,
                yarn_angle: std::f64::consts::FRAC_PI_2,
                flipped: false,
            })
            .collect();
        let options = DartOptions::default();
        let apex = worst_vertex(&topology, &geometry, &faces, &options, DartReason::Error);
        assert_eq!(apex, Some(centre));
        let path = path_to_outline(&mesh, &topology, centre);
        let g = |i, j| crate::generate::grid_index(4, i, j);
        assert_eq!(path, vec![centre, g(2, 1), g(2, 0)]);
    }
}
