//! `weft_garment_report` (what one joint solve did) and `weft_piece_report` (one piece of
//! the solved garment against its own separate flattening).

use crate::garment::{GarmentSolution, NewtonStop, PieceSolution, EXACT_PIECE};

/// Why the joint Newton polish stopped (`weft_garment_report.newton_stop`).
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum weft_newton_stop {
    /// It did not run (`newton_iterations` 0, or not `WEFT_METHOD_CHEBYSHEV`).
    #[default]
    Off = 0,
    /// Every piece within `piece_error_ratio` of its reference.
    Quality = 1,
    /// A step lowered the objective by less than a 1e-12 fraction, or none descended.
    Stalled = 2,
    /// `newton_iterations` steps were taken.
    Cap = 3,
    /// The next step would have exceeded `newton_work`.
    Budget = 4,
}

impl From<NewtonStop> for weft_newton_stop {
    fn from(s: NewtonStop) -> weft_newton_stop {
        match s {
            NewtonStop::Off => weft_newton_stop::Off,
            NewtonStop::Quality => weft_newton_stop::Quality,
            NewtonStop::Stalled => weft_newton_stop::Stalled,
            NewtonStop::Cap => weft_newton_stop::Cap,
            NewtonStop::Budget => weft_newton_stop::Budget,
        }
    }
}

/// What `weft_garment_solve_with` did.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct weft_garment_report {
    /// Joint local-global iterations run.
    pub iterations: u32,
    /// Joint Newton steps accepted after them (0 with `newton_iterations` 0).
    pub newton_iterations: u32,
    /// Whether the local-global phase met its stop rule (seams within `seam_tolerance`,
    /// the objective settled) before `max_iterations`.
    pub converged: bool,
    /// The largest relative seam length difference |a - b| / max(a, b) of the result.
    pub max_seam_mismatch: f64,
    /// The joint objective at the end (seams and faces, see the Rust `garment::joint`).
    pub objective: f64,
    /// Wall time in seconds of the separate flattenings and of the joint phase.
    pub seconds_separate: f64,
    pub seconds_joint: f64,
    /// Why the Newton polish stopped.
    pub newton_stop: weft_newton_stop,
}

/// One piece of a solved garment: its Chebyshev error at finished size (paper Eq. 12, 3-D
/// areas), against that of the same piece flattened on its own (the joint solve's start).
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct weft_piece_report {
    /// sum(A_t D_t^2) / sum(A_t) of the piece in the garment.
    pub error_avg: f64,
    /// Largest per-face D^2 of the piece in the garment.
    pub face_max: f64,
    /// Largest shear angle |90 deg - yarn angle| over its faces not flipped, degrees.
    pub max_shear_deg: f64,
    /// Faces whose uv triangle is inverted or collapsed.
    pub flipped: u32,
    /// Pairs of outline edges that cross or touch in uv (the piece overlaps itself).
    pub overlaps: u32,
    /// The same four measures of the piece's own flattening.
    pub separate_error_avg: f64,
    pub separate_max_shear_deg: f64,
    pub separate_flipped: u32,
    pub separate_overlaps: u32,
    /// Iterations of the piece's own flattening (the joint iterations are the garment's:
    /// `weft_garment_report`).
    pub separate_iterations: u32,
    /// The error the Newton polish measures the piece against: its separate error_avg, but
    /// at least 1e-3 of the largest separate error_avg of the garment (a piece exact to
    /// rounding on its own is not held to a multiple of its rounding error).
    pub reference_error_avg: f64,
    /// error_avg / reference_error_avg: the polish runs while some piece's ratio is above
    /// `piece_error_ratio` (0 when the reference is 0).
    pub error_ratio: f64,
    /// Whether the piece was given a grain; the two grain fields are meaningful only then.
    pub has_grain: bool,
    /// Degrees between the grain and the warp yarn through `grain_vertex` in the result
    /// (as `weft_grain_report.angle_deg`); NaN without a grain or when the uv is degenerate
    /// there.
    pub grain_angle_deg: f64,
    /// The grain's seed vertex (given, else the one nearest the area centroid); 0 without.
    pub grain_vertex: u32,
    /// The shrinkage applied to the cut uv, percent.
    pub shrinkage_warp_pct: f64,
    pub shrinkage_weft_pct: f64,
}

impl From<&GarmentSolution> for weft_garment_report {
    fn from(s: &GarmentSolution) -> weft_garment_report {
        weft_garment_report {
            iterations: s.iterations,
            newton_iterations: s.newton_iterations,
            converged: s.converged,
            max_seam_mismatch: s.max_seam_mismatch,
            objective: s.objective_history.last().copied().unwrap_or(0.0),
            seconds_separate: s.seconds_separate,
            seconds_joint: s.seconds_joint,
            newton_stop: s.newton_stop.into(),
        }
    }
}

/// The report of piece `k` of `s` (in range).
pub(super) fn piece_report(s: &GarmentSolution, k: usize) -> weft_piece_report {
    let p: &PieceSolution = &s.pieces[k];
    // The reference of `GarmentOptions::piece_error_ratio`, as the polish computes it.
    let largest = s
        .pieces
        .iter()
        .map(|q| q.separate_error.error_avg)
        .fold(0.0, f64::max);
    let reference = p.separate_error.error_avg.max(largest * EXACT_PIECE);
    let (e, se) = (&p.error, &p.separate_error);
    weft_piece_report {
        error_avg: e.error_avg,
        face_max: e.face_max,
        max_shear_deg: e.max_shear_deg,
        flipped: e.flipped,
        overlaps: e.overlaps,
        separate_error_avg: se.error_avg,
        separate_max_shear_deg: se.max_shear_deg,
        separate_flipped: se.flipped,
        separate_overlaps: se.overlaps,
        separate_iterations: p.separate_report.iterations,
        reference_error_avg: reference,
        error_ratio: if reference > 0.0 {
            e.error_avg / reference
        } else {
            0.0
        },
        has_grain: p.grain.is_some(),
        grain_angle_deg: p.grain.as_ref().map_or(f64::NAN, |g| g.angle_deg),
        grain_vertex: p.grain.as_ref().map_or(0, |g| g.vertex),
        shrinkage_warp_pct: p.shrinkage[0],
        shrinkage_weft_pct: p.shrinkage[1],
    }
}
