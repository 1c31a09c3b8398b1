//! The local step over all faces (paper Sec. 4.1): per face t, the target Jacobian
//! Y_t closest to B_t(uv) in the method's target set, with ‖B_t − Y_t‖².
//!
//! Chebyshev: batches of [`LANES`] faces go through the branch-free Newton of
//! [`super::chebyshev_batch`]; faces it does not settle (the first iteration, shear-limit
//! contacts, degenerate Jacobians) go through the safeguarded scalar
//! [`super::chebyshev::project`]. Either way the result is never worse than the warm start.
//! ARAP: the closest rotation. Faces are split into fixed chunks of [`CHUNK`] run in
//! parallel, so the result does not depend on the number of threads.

use super::chebyshev::{project, project_cold, project_rotation, ScanGrid};
use super::chebyshev_batch::{project_batch, Batch, Settled, LANES};
use super::injective::{chunk_max_step_and_width, min_pair};
use super::options::Method;
use crate::geometry::FaceGeometry;
use crate::linalg::{Mat2, CHUNK};
use crate::parallel::prelude::*;

/// The per-face yarn angle carried between iterations as (cos α, sin α); NaN before the
/// first local step.
pub type YarnAngle = [f64; 2];

/// Per-face outputs of a local step; all slices have one entry per face.
pub struct LocalOutputs<'a> {
    pub targets: &'a mut [Mat2],
    pub yarn: &'a mut [YarnAngle],
    pub distance_sq: &'a mut [f64],
}

/// Runs the local step of `method` for the flattening `uv` (`#V by 2`) with yarn angles
/// restricted to `[lo, hi]` (symmetric about π/2); `outputs.yarn` holds the warm starts on
/// entry. Returns the number of faces whose uv triangle is inverted or collapsed.
pub fn local_step(
    method: Method,
    geometry: &FaceGeometry,
    triangles: &[[u32; 3]],
    uv: &[[f64; 2]],
    range: (f64, f64),
    outputs: LocalOutputs<'_>,
) -> u32 {
    let per_chunk = |_: &[[u32; 3]]| ();
    chunked_pass(
        method,
        geometry,
        triangles,
        uv,
        range,
        outputs,
        per_chunk,
        |_, _| (),
    )
    .0
}

/// [`local_step`] at `to` and, from the same pass over the faces, the smallest face max
/// step (exact below `horizon`) and squared width of the motion from `from` to `to`, as
/// `injective::faces_max_step_and_width` gives them (the same per-chunk code, combined by
/// a minimum, so the same bits).
///
/// The line search needs the max step before it knows the point to run the local step at,
/// so the local step here is speculative: it is the local step of the line search's point
/// whenever that point is `to` itself (the step not cut). One round trip to the pool then
/// does the work of two: on a loaded machine each round trip costs about as much as the
/// face test, and a worker left idle for a serial pass has to be woken for the next one.
/// Shapes as [`local_step`]; returns (flipped faces at `to`, (max step, width²)).
pub(crate) fn local_step_and_max_step(
    method: Method,
    geometry: &FaceGeometry,
    triangles: &[[u32; 3]],
    (from, to, horizon): (&[[f64; 2]], &[[f64; 2]], f64),
    range: (f64, f64),
    outputs: LocalOutputs<'_>,
) -> (u32, (f64, f64)) {
    let per_chunk = |chunk: &[[u32; 3]]| chunk_max_step_and_width(chunk, from, to, horizon);
    chunked_pass(
        method, geometry, triangles, to, range, outputs, per_chunk, min_pair,
    )
}

/// The local step over fixed chunks of [`CHUNK`] faces in parallel, with `per_chunk` of
/// each chunk's triangles computed by the same task and combined by `combine` (which must
/// not depend on the grouping, like a minimum; the flipped counts are summed exactly).
#[allow(clippy::too_many_arguments)]
fn chunked_pass<R: Copy + Send + Sync>(
    method: Method,
    geometry: &FaceGeometry,
    triangles: &[[u32; 3]],
    uv: &[[f64; 2]],
    (lo, hi): (f64, f64),
    outputs: LocalOutputs<'_>,
    per_chunk: impl Fn(&[[u32; 3]]) -> R + Sync,
    combine: impl Fn(R, R) -> R + Sync + Send,
) -> (u32, R) {
    debug_assert!((lo + hi - std::f64::consts::PI).abs() < 1e-12);
    let LocalOutputs {
        targets,
        yarn,
        distance_sq,
    } = outputs;
    let identity = per_chunk(&[]);
    crate::parallel::install(|| {
        targets
            .par_chunks_mut(CHUNK)
            .zip(yarn.par_chunks_mut(CHUNK))
            .zip(distance_sq.par_chunks_mut(CHUNK))
            .enumerate()
            .map(|(c, ((targets, yarn), dist))| {
                let first = c * CHUNK;
                let extra = per_chunk(&triangles[first..first + targets.len()]);
                let jacobian = |i: usize| geometry.jacobian(first + i, &triangles[first + i], uv);
                let chunk = ChunkOutputs {
                    targets,
                    yarn,
                    dist,
                };
                let flipped = match method {
                    Method::Arap => rotation_chunk(jacobian, chunk),
                    _ => chebyshev_chunk(jacobian, chunk, (lo, hi)),
                };
                (flipped, extra)
            })
            .reduce(|| (0, identity), |a, b| (a.0 + b.0, combine(a.1, b.1)))
    })
}

struct ChunkOutputs<'a> {
    targets: &'a mut [Mat2],
    yarn: &'a mut [YarnAngle],
    dist: &'a mut [f64],
}

fn is_flipped(b: &Mat2) -> u32 {
    u32::from(b[0] * b[3] - b[1] * b[2] <= 0.0)
}

fn rotation_chunk(jacobian: impl Fn(usize) -> Mat2, out: ChunkOutputs<'_>) -> u32 {
    let mut flipped = 0;
    for i in 0..out.targets.len() {
        let b = jacobian(i);
        flipped += is_flipped(&b);
        (out.targets[i], out.dist[i]) = project_rotation(&b);
    }
    flipped
}

fn chebyshev_chunk(
    jacobian: impl Fn(usize) -> Mat2,
    out: ChunkOutputs<'_>,
    (lo, hi): (f64, f64),
) -> u32 {
    let len = out.targets.len();
    let mut flipped = 0;
    let mut batch = Batch::default();
    let mut settled = Settled::default();
    let mut jacobians = [[0.0; 4]; LANES];
    let mut grid = None; // built on the first face without a warm start
    let sin_min = lo.sin();
    for start in (0..len).step_by(LANES) {
        // The last batch of a chunk is padded with copies of its last face.
        for (lane, b) in jacobians.iter_mut().enumerate() {
            let i = (start + lane).min(len - 1);
            *b = jacobian(i);
            let [cos, sin] = out.yarn[i];
            batch.set(lane, b, cos, sin);
        }
        project_batch(&batch, sin_min, &mut settled);
        for (lane, b) in jacobians.iter().enumerate().take(len - start) {
            let i = start + lane;
            flipped += is_flipped(b);
            if settled.ok[lane] {
                out.targets[i] = std::array::from_fn(|k| settled.target[k][lane]);
                out.yarn[i] = [settled.cos[lane], settled.sin[lane]];
                out.dist[i] = settled.distance_sq[lane];
            } else {
                let [c, s] = out.yarn[i];
                let p = match c.is_nan() {
                    true => project_cold(b, grid.get_or_insert_with(|| ScanGrid::new(lo, hi))),
                    false => project(b, s.atan2(c), lo, hi),
                };
                out.targets[i] = p.target;
                out.yarn[i] = [p.cos_alpha, p.sin_alpha];
                out.dist[i] = p.distance_sq;
            }
        }
    }
    flipped
}
