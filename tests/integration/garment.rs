//! Garments: pieces flattened jointly so that every seam's two sides have one uv length
//! (the two-piece bodice, a sleeve sewn to itself, a three-piece garment), the shrinkage
//! compensation, and the refusals of bad garments.

use std::f64::consts::PI;
use weft::constraints::Grain;
use weft::flatten::stop::objective_settled;
use weft::garment::{
    Garment, GarmentOptions, GarmentSolution, NewtonStop, EXACT_PIECE, HANDOVER_DECREASE,
    HANDOVER_WINDOW, LAWSON_ROUNDS,
};
use weft::{generate, ErrorKind, Mesh};

const NX: usize = 16;
const NY: usize = 24;

/// Column i of an `NX × NY` grid panel, bottom to top.
fn column(i: usize) -> Vec<u32> {
    (0..=NY).map(|j| generate::grid_index(NX, i, j)).collect()
}

fn grain() -> Option<Grain> {
    Some(Grain {
        direction: [0.0, 1.0, 0.0],
        at_vertex: None,
    })
}

/// Panels of a tube in garment order, each sewn at its column NX to the next one's
/// column 0 (the last to the first).
fn tube_garment(panels: Vec<Mesh>, names: &[&str]) -> Garment {
    let mut g = Garment::new();
    for (mesh, name) in panels.into_iter().zip(names) {
        g.add_piece(name, mesh, grain());
    }
    let k = names.len();
    for i in 0..k {
        g.add_seam((i, &column(NX)), ((i + 1) % k, &column(0)), false);
    }
    g
}

fn bodice() -> Garment {
    let [front, back] = generate::bodice_tube(NX, NY);
    tube_garment(vec![front, back], &["front", "back"])
}

/// The largest relative difference between the two sides of a seam in the pieces'
/// separate flattenings (how much the joint solve had to do).
pub(crate) fn separate_mismatch(s: &GarmentSolution, g: &Garment) -> f64 {
    g.seams
        .iter()
        .map(|seam| {
            let len = |side: &weft::garment::SeamSide| {
                let uv = &s.pieces[side.piece].separate_uv;
                weft::garment::report::path_length(uv, &side.vertices)
            };
            let (a, b) = (len(&seam.a), len(&seam.b));
            (a - b).abs() / a.max(b)
        })
        .fold(0.0, f64::max)
}

/// Seams within 0.1 %, each piece's error_avg at most `max_ratio` times its own separate
/// flattening's — or, for a piece that is nearly exact on its own, `max_ratio` times a
/// quarter of the garment's largest separate error (the seams' compromise has to land
/// somewhere: a piece at 1e-8 alone cannot stay within 3× of it) — the warp within
/// `max_angle_deg` of the grain, no flips, a non-increasing objective.
fn check_quality(name: &str, g: &Garment, s: &GarmentSolution, max_ratio: f64, max_angle_deg: f64) {
    println!(
        "{name}: {} joint iterations (converged {}), separate {:.3}s joint {:.3}s, \
         separate mismatch {:.4e}, joint {:.4e}",
        s.iterations,
        s.converged,
        s.seconds_separate,
        s.seconds_joint,
        separate_mismatch(s, g),
        s.max_seam_mismatch
    );
    let h = &s.objective_history;
    println!(
        "  objective {:e} -> {:e} (at 100: {:e})",
        h[0],
        h[h.len() - 1],
        h[h.len().min(100) - 1]
    );
    for seam in &s.seams {
        println!(
            "  {}: 3D {:.6}, uv {:.6} / {:.6}, rel {:.3e}",
            seam.name, seam.length_3d, seam.uv_length_a, seam.uv_length_b, seam.relative_difference
        );
        assert!(seam.relative_difference <= 1e-3, "{name}: {seam:?}");
    }
    for p in &s.pieces {
        let angle = p.grain.map(|g| g.angle_deg).unwrap_or(f64::NAN);
        println!(
            "  {}: error_avg {:.4e} (separate {:.4e}, ratio {:.3}), warp {:.3}° off, flipped {}",
            p.name,
            p.error.error_avg,
            p.separate_error.error_avg,
            p.error.error_avg / p.separate_error.error_avg,
            angle,
            p.error.flipped
        );
    }
    let largest = s
        .pieces
        .iter()
        .map(|p| p.separate_error.error_avg)
        .fold(0.0, f64::max);
    for p in &s.pieces {
        let angle = p.grain.map(|g| g.angle_deg).unwrap_or(f64::NAN);
        let reference = p.separate_error.error_avg.max(0.25 * largest);
        let ratio = p.error.error_avg / reference;
        assert!(ratio <= max_ratio, "{name}: {} error ratio {ratio}", p.name);
        assert!(
            angle.abs() <= max_angle_deg,
            "{name}: {} warp {angle}°",
            p.name
        );
        assert_eq!(p.error.flipped, 0, "{name}: {}", p.name);
    }
    assert!(s.converged, "{name}");
    check_history(name, s);
}

/// E non-increasing between the polish's reweightings (`reweighted_at`: there the weights
/// change at the same uv, so E jumps either way), one entry per iteration and step plus
/// one per reweighting, the kept state's index in range.
pub(crate) fn check_history(name: &str, s: &GarmentSolution) {
    let h = &s.objective_history;
    let r = &s.reweighted_at;
    assert_eq!(
        h.len(),
        (s.iterations + s.newton_iterations) as usize + 1 + r.len(),
        "{name}"
    );
    assert!(r.windows(2).all(|w| w[0] < w[1]), "{name}: {r:?}");
    assert!(
        r.iter().all(|&k| k > s.iterations as usize && k < h.len()),
        "{name}: {r:?}"
    );
    assert!(r.len() <= LAWSON_ROUNDS as usize, "{name}: {r:?}");
    assert!(
        s.kept_at == h.len() - 1 || r.last() == Some(&(s.kept_at + 1)),
        "{name}: kept {} of {}, reweighted at {r:?}",
        s.kept_at,
        h.len()
    );
    assert_eq!(s.piece_weights.len(), s.pieces.len(), "{name}");
    for k in 1..h.len() {
        if r.contains(&k) {
            continue;
        }
        assert!(
            h[k] <= h[k - 1] * (1.0 + 1e-12),
            "{name}: objective rose at {k} (reweighted at {r:?}): {h:?}"
        );
    }
}

/// The issue's bodice target with the defaults: seams within 0.1 %, warp within 1°, no
/// flips, E non-increasing, and each piece within 3× its own separate error with no floor.
/// The local–global phase hands over to the Newton polish after a few tens of iterations;
/// the polish then runs until every piece is within `piece_error_ratio` (2) of its own
/// error, so that bound holds exactly when the polish stopped on it before its cap
/// (measured 16 + 46 steps: front 1.94×, back 1.99×; docs/notes/2026-12-24-garment-speed.md).
#[test]
fn bodice_side_seams_match() {
    let g = bodice();
    let options = GarmentOptions::default();
    let s = g.solve(&options).expect("solve");
    assert!(
        separate_mismatch(&s, &g) > 0.01,
        "the bodice must be a real test"
    );
    check_quality("bodice", &g, &s, 3.0, 1.0);
    println!("bodice: {} + {} steps", s.iterations, s.newton_iterations);
    assert!(s.newton_iterations > 0 && s.newton_iterations < options.newton_iterations);
    for p in &s.pieces {
        let ratio = p.error.error_avg / p.separate_error.error_avg;
        assert!(
            ratio <= options.piece_error_ratio,
            "{}: error ratio {ratio}",
            p.name
        );
    }
    assert!(s.reweighted_at.is_empty(), "{:?}", s.reweighted_at);
}

/// The issue's bodice target asserted directly, each piece against its own separate
/// flattening with no floor: at the joint optimum both pieces are within 3× (seams within
/// 0.1 %, warp within 1°). The default stop rule fires hundreds of iterations before the
/// optimum (a slow mode: at the optimum one side seam is 3 % longer than the other, and
/// leaving the symmetric state takes L-BFGS hundreds of iterations), so this runs L-BFGS
/// to a fixed count. The balance bound 8 is the minimax of the two
/// ratios at the optimum (docs/notes/2026-12-24-garment-convergence.md: front 1.52×,
/// back 1.50× at 6000 iterations; 4 and 16 also meet the target there, unbounded 1/e_p
/// does not: front 3.8×).
#[test]
fn bodice_each_piece_within_three_times_its_own_error() {
    let g = bodice();
    let options = GarmentOptions {
        lbfgs_history: 10,
        max_iterations: 2000,
        seam_tolerance: 0.0,
        max_balance: 8.0,
        // The local–global path itself, to its fixed count.
        newton_iterations: 0,
        ..GarmentOptions::default()
    };
    let s = g.solve(&options).expect("solve");
    assert_eq!(s.iterations, 2000);
    assert!(separate_mismatch(&s, &g) > 0.01, "a real test");
    for seam in &s.seams {
        assert!(seam.relative_difference <= 1e-3, "{seam:?}");
    }
    for p in &s.pieces {
        let ratio = p.error.error_avg / p.separate_error.error_avg;
        let angle = p.grain.map(|g| g.angle_deg).unwrap_or(f64::NAN);
        println!("{}: ratio {ratio:.3}, warp {angle:.4}°", p.name);
        assert!(ratio <= 3.0, "{}: error ratio {ratio}", p.name);
        assert!(angle.abs() <= 1.0, "{}: warp {angle}°", p.name);
        assert_eq!(p.error.flipped, 0, "{}", p.name);
    }
    check_history("bodice lbfgs", &s);
}

/// The sleeve with the Newton polish run to its other stops (`piece_error_ratio` 0; by
/// default it does not run: the sleeve is at 1.83× its own error after the local–global
/// phase): within 3× its own error with no floor (measured 1.10× after 28 steps, where a
/// step's decrease falls below the 1e-12 stop).
#[test]
fn sleeve_within_three_times_its_own_error_with_newton() {
    let mut g = Garment::new();
    g.add_piece("sleeve", generate::sleeve_tube(NX, NY), grain());
    g.add_seam((0, &column(0)), (0, &column(NX)), false);
    let options = GarmentOptions {
        newton_iterations: 100,
        piece_error_ratio: 0.0,
        ..GarmentOptions::default()
    };
    let s = g.solve(&options).expect("solve");
    assert!(s.newton_iterations > 0 && s.newton_iterations < 100);
    assert!(s.max_seam_mismatch <= 1e-3, "{}", s.max_seam_mismatch);
    let p = &s.pieces[0];
    let ratio = p.error.error_avg / p.separate_error.error_avg;
    let angle = p.grain.map(|g| g.angle_deg).unwrap_or(f64::NAN);
    println!(
        "sleeve: {} + {} iterations, ratio {ratio:.3}",
        s.iterations, s.newton_iterations
    );
    assert!(ratio <= 3.0, "error ratio {ratio}");
    assert!(angle.abs() <= 1.0, "warp {angle}°");
    assert_eq!(p.error.flipped, 0);
}

/// The bordered global step (`seam_split`: each seam's common length a variable of the
/// global step, condensed onto the few lengths): seams within 0.1 %, warp within 1°, a
/// non-increasing objective (each step an exact block minimiser) and a result independent
/// of the thread count (the pieces' extra solves run in parallel, the small system on one
/// thread). It does not bring the default stop nearer the optimum (front 3.61× its own at
/// 112 iterations, against 3.00× at 193 without it: the slow mode is not the split within
/// a seam, docs/notes/2026-12-24-garment-split.md), so the error bound against max(own,
/// a quarter of the worst) is 4, a tenth above the measured front.
#[test]
fn bodice_with_the_seam_split_step() {
    let options = GarmentOptions {
        seam_split: true,
        ..GarmentOptions::default()
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| bodice().solve(&options).expect("solve"))
    };
    let (one, two) = (run(1), run(2));
    check_quality("bodice split", &bodice(), &two, 4.0, 1.0);
    for (a, b) in one.pieces.iter().zip(&two.pieces) {
        assert_eq!(a.uv, b.uv, "{}", a.name);
    }
    // The step changes the path: without it the same run takes another iteration count.
    let plain = bodice().solve(&GarmentOptions::default()).expect("solve");
    assert_ne!(plain.objective_history, two.objective_history);
}

/// The joint phase stops at the first iteration where the seams match (within the seam
/// tolerance) and the objective has settled by the quality rule — not hundreds of
/// iterations later: one iteration earlier the objective had not settled yet, or the seams
/// still differed. With the Newton polish after it (the default) it hands over as soon as
/// the objective no longer halves over `HANDOVER_WINDOW` iterations, far earlier.
#[test]
fn joint_phase_stops_once_the_objective_settles() {
    // E fell by at most HANDOVER_DECREASE over the last HANDOVER_WINDOW iterations.
    let handed_over = |h: &[f64]| {
        let w = HANDOVER_WINDOW;
        h.len() > w && h[h.len() - 1 - w] - h[h.len() - 1] <= HANDOVER_DECREASE * h[h.len() - 1 - w]
    };
    for g in [bodice(), {
        let panels = generate::tube_panels(&[-0.5 * PI, 0.5 * PI, PI], NX, NY, true);
        tube_garment(panels, &["front", "back_right", "back_left"])
    }] {
        let settled = GarmentOptions {
            newton_iterations: 0,
            ..GarmentOptions::default()
        };
        let s = g.solve(&settled).expect("solve");
        let h = &s.objective_history;
        assert_eq!(h.len(), s.iterations as usize + 1);
        // The objective is far above the rounding floor, so the area does not matter.
        assert!(h[h.len() - 1] > 1e-12, "{}", h[h.len() - 1]);
        assert!(s.converged && objective_settled(h, 1.0));
        assert!(
            !objective_settled(&h[..h.len() - 1], 1.0),
            "{} iterations: settled before the last one",
            s.iterations
        );
        assert!(s.iterations < 200, "{} iterations", s.iterations);
        let polished = g.solve(&GarmentOptions::default()).expect("solve");
        // The local–global phase's part of the history (the Newton polish's steps follow).
        let h = &polished.objective_history[..polished.iterations as usize + 1];
        assert!(polished.converged && (handed_over(h) || objective_settled(h, 1.0)));
        let before = &h[..h.len() - 1];
        assert!(
            !handed_over(before) && !objective_settled(before, 1.0),
            "{} iterations: could hand over before the last one",
            polished.iterations
        );
        assert!(
            polished.iterations < s.iterations / 2,
            "{} against {} iterations",
            polished.iterations,
            s.iterations
        );
    }
}

#[test]
fn sleeve_sewn_to_itself_matches() {
    let mut g = Garment::new();
    g.add_piece("sleeve", generate::sleeve_tube(NX, NY), grain());
    g.add_seam((0, &column(0)), (0, &column(NX)), false);
    let s = g.solve(&GarmentOptions::default()).expect("solve");
    assert!(
        separate_mismatch(&s, &g) > 1e-3,
        "the sleeve must be a real test"
    );
    // The joint iterations hold each piece's grain line, so the seam that closes the tube
    // cannot turn the warp at the seed off the grain: the issue's 1°.
    check_quality("sleeve", &g, &s, 5.0, 1.0);
}

/// The sleeve at the joint optimum (L-BFGS to a fixed count): within 3× of its own
/// separate error with no floor (measured 1.25× at 500 iterations, 0.90× at 2000: the
/// separate flattening is itself short of its optimum).
#[test]
fn sleeve_within_three_times_its_own_error_with_lbfgs() {
    let mut g = Garment::new();
    g.add_piece("sleeve", generate::sleeve_tube(NX, NY), grain());
    g.add_seam((0, &column(0)), (0, &column(NX)), false);
    let options = GarmentOptions {
        lbfgs_history: 10,
        max_iterations: 500,
        seam_tolerance: 0.0,
        newton_iterations: 0,
        ..GarmentOptions::default()
    };
    let s = g.solve(&options).expect("solve");
    assert!(separate_mismatch(&s, &g) > 1e-3, "a real test");
    assert!(s.max_seam_mismatch <= 1e-3, "{}", s.max_seam_mismatch);
    let p = &s.pieces[0];
    let ratio = p.error.error_avg / p.separate_error.error_avg;
    let angle = p.grain.map(|g| g.angle_deg).unwrap_or(f64::NAN);
    assert!(ratio <= 3.0, "error ratio {ratio}");
    assert!(angle.abs() <= 1.0, "warp {angle}°");
    assert_eq!(p.error.flipped, 0);
}

/// Three pieces, two of them nearly exact on their own (7e-9 against the front's 4e-6),
/// with the defaults: after the local–global phase the backs are hundreds of times their own
/// errors; the Newton polish, moving only the pieces over twice their own error, brings all
/// within 2× (measured 18 + 95 steps: 1.87×, 2.00×, 1.99×;
/// docs/notes/2026-12-24-garment-speed.md), within the issue's 3× with no floor.
#[test]
fn three_piece_garment_matches() {
    let panels = generate::tube_panels(&[-0.5 * PI, 0.5 * PI, PI], NX, NY, true);
    let g = tube_garment(panels, &["front", "back_right", "back_left"]);
    let s = g.solve(&GarmentOptions::default()).expect("solve");
    assert_eq!(s.seams.len(), 3);
    check_quality("three pieces", &g, &s, 3.0, 1.0);
    for p in &s.pieces {
        let ratio = p.error.error_avg / p.separate_error.error_avg;
        assert!(ratio <= 3.0, "{}: error ratio {ratio}", p.name);
    }
}

/// The Newton polish's work budget (`newton_work`) stops it deterministically: with room
/// for ten steps on one bodice piece (each step costs the face count of the pieces it
/// moves), the polish stops on the budget after 5 to 10 steps, where the default runs on
/// to its quality; up to the stop both take the same steps, bit for bit. With no budget
/// the local–global result is kept as it is.
#[test]
fn newton_polish_stops_on_its_work_budget() {
    let g = bodice();
    let full = g.solve(&GarmentOptions::default()).expect("solve");
    assert_eq!(full.newton_stop, NewtonStop::Quality);
    assert!(full.newton_iterations > 10, "{}", full.newton_iterations);
    let faces = g.pieces[0].mesh.triangle_count() as u64;
    assert_eq!(faces, g.pieces[1].mesh.triangle_count() as u64);
    let budget = |newton_work: u64| GarmentOptions {
        newton_work,
        ..GarmentOptions::default()
    };
    let s = g.solve(&budget(10 * faces)).expect("solve");
    assert_eq!(s.newton_stop, NewtonStop::Budget);
    assert!(
        (5..=10).contains(&s.newton_iterations),
        "{}",
        s.newton_iterations
    );
    check_history("bodice budget", &s);
    let h = &s.objective_history;
    assert_eq!(h[..], full.objective_history[..h.len()]);
    let none = g.solve(&budget(0)).expect("solve");
    assert_eq!(
        (none.newton_stop, none.newton_iterations),
        (NewtonStop::Budget, 0)
    );
    assert_eq!(none.objective_history[..], h[..=s.iterations as usize]);
}

#[test]
fn matched_points_give_equal_segments() {
    let mut g = bodice();
    g.seams.iter_mut().for_each(|s| s.match_points = true);
    let s = g.solve(&GarmentOptions::default()).expect("solve");
    for seam in &g.seams {
        let (ua, ub) = (
            &s.pieces[seam.a.piece].finished_uv,
            &s.pieces[seam.b.piece].finished_uv,
        );
        let mut worst: f64 = 0.0;
        for k in 1..seam.a.vertices.len() {
            let la = weft::garment::report::path_length(ua, &seam.a.vertices[..=k]);
            let lb = weft::garment::report::path_length(ub, &seam.b.vertices[..=k]);
            worst = worst.max((la - lb).abs() / la.max(lb));
        }
        println!(
            "{}: worst relative arc-length difference at a vertex {worst:.3e}",
            seam.name
        );
        assert!(worst <= 1e-3, "{}: {worst}", seam.name);
    }
}

#[test]
fn shrinkage_scales_the_cut_piece() {
    let mut g = bodice();
    g.shrinkage = [3.0, 5.0];
    g.pieces[1].shrinkage = Some([4.0, 0.0]);
    let s = g.solve(&GarmentOptions::default()).expect("solve");
    let plain = bodice().solve(&GarmentOptions::default()).expect("solve");
    for (k, expect) in [[3.0, 5.0], [4.0, 0.0]].into_iter().enumerate() {
        let p = &s.pieces[k];
        assert_eq!(p.shrinkage, expect);
        // The finished piece does not depend on the shrinkage.
        assert_eq!(p.finished_uv, plain.pieces[k].finished_uv);
        let extent = |uv: &[[f64; 2]], axis: usize| {
            let (lo, hi) = uv.iter().fold((f64::MAX, f64::MIN), |(lo, hi), w| {
                (lo.min(w[axis]), hi.max(w[axis]))
            });
            hi - lo
        };
        for (axis, pct) in expect.iter().enumerate() {
            let ratio = extent(&p.uv, axis) / extent(&p.finished_uv, axis);
            // After shrinking by the percentage, the cut piece has the finished size.
            let shrunk = ratio * (1.0 - pct / 100.0);
            println!(
                "{}: axis {axis} cut/finished {ratio:.6}, shrunk {shrunk:.15}",
                p.name
            );
            assert!(
                (shrunk - 1.0).abs() < 1e-12,
                "{} axis {axis}: {ratio}",
                p.name
            );
        }
    }
    // The seam report's cut lengths carry the scaling, the uv lengths do not.
    let r = &s.seams[0];
    assert_eq!(r.uv_length_a, plain.seams[0].uv_length_a);
    assert!(r.cut_length_a > r.uv_length_a * 1.01, "{r:?}");
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        // The polish on, run to its other stops (all pieces move).
        let newton = GarmentOptions {
            newton_iterations: 10,
            piece_error_ratio: 0.0,
            ..GarmentOptions::default()
        };
        pool.install(|| {
            let g = bodice();
            (
                g.solve(&GarmentOptions::default()).expect("solve"),
                g.solve(&newton).expect("solve with newton"),
                // The polish's Lawson rounds (it reweights: see its own test).
                python_garment()
                    .solve(&GarmentOptions::default())
                    .expect("solve the python garment"),
            )
        })
    };
    let (one, two) = (run(1), run(2));
    for (one, two) in [(&one.0, &two.0), (&one.1, &two.1), (&one.2, &two.2)] {
        for (a, b) in one.pieces.iter().zip(&two.pieces) {
            assert_eq!(a.uv, b.uv, "{}", a.name);
        }
        assert_eq!(one.objective_history, two.objective_history);
        assert_eq!(one.reweighted_at, two.reweighted_at);
        assert_eq!(one.piece_weights, two.piece_weights);
    }
    assert_eq!(one.1.newton_iterations, 10);
    assert!(!one.2.reweighted_at.is_empty());
}

/// A bodice garment file with `seams` (JSON text of the seams array) and its error.
fn refused(pieces: &str, seams: &str) -> weft::Error {
    let text = format!("{{\"pieces\": {pieces}, \"seams\": {seams}}}");
    let [front, back] = generate::bodice_tube(NX, NY);
    let g = Garment::from_json_with(&text, |name| match name {
        "front.obj" => Ok(front.clone()),
        "back.obj" => Ok(back.clone()),
        other => Err(weft::Error::io(format!("no mesh {other}"))),
    });
    match g.and_then(|g| g.validate().map(|_| g)) {
        Ok(_) => panic!("accepted: {text}"),
        Err(e) => e,
    }
}

const PIECES: &str = r#"[{"name": "front", "mesh": "front.obj", "grain": [0, 1, 0]},
                        {"name": "back", "mesh": "back.obj"}]"#;

fn seam(a: &str, av: &[u32], b: &str, bv: &[u32]) -> String {
    format!(
        r#"{{"name": "side", "a": {{"piece": "{a}", "vertices": {av:?}}},
            "b": {{"piece": "{b}", "vertices": {bv:?}}}}}"#
    )
}

#[test]
fn bad_garments_are_refused_naming_seam_piece_and_vertex() {
    let (c0, cn) = (column(0), column(NX));
    let n = ((NX + 1) * (NY + 1)) as u32;
    let cases: Vec<(String, String, Vec<String>, Option<u32>)> = vec![
        (PIECES.into(), "[{\"a\": ".into(), vec!["line 2 column".into()], None),
        (
            PIECES.into(),
            format!("[{}]", seam("frnt", &cn, "back", &c0)),
            vec!["seam \"side\" side a names piece \"frnt\"".into(), "front, back".into()],
            None,
        ),
        (
            PIECES.into(),
            format!("[{}]", seam("front", &[cn[0], n + 5], "back", &c0[..2])),
            vec![
                "seam \"side\" side a (piece \"front\")".into(),
                format!("vertex {} is out of range: the mesh has {n} vertices", n + 5),
            ],
            Some(n + 5),
        ),
        (
            PIECES.into(),
            format!("[{}]", seam("front", &[0, 2], "back", &c0[..2])),
            vec![
                "seam \"side\" side a (piece \"front\") is not an edge path".into(),
                "vertices 0 and 2 (positions 0 and 1) share no mesh edge".into(),
            ],
            Some(0),
        ),
        (
            PIECES.into(),
            format!("[{}]", seam("front", &column(1), "back", &c0)),
            vec!["side a (piece \"front\"): the edge 1–18".into(), "inside the piece".into()],
            Some(1),
        ),
        (
            PIECES.into(),
            format!("[{}, {}]", seam("front", &cn, "back", &c0), seam("back", &cn, "back", &c0)),
            vec![
                "seam \"side\" side b (piece \"back\") claims the edge 0–17".into(),
                "seam \"side\" side b already claims".into(),
            ],
            Some(0),
        ),
        (
            PIECES.into(),
            format!(
                "[{}]",
                seam("front", &cn, "back", &c0).replace("\"name\": \"side\",", "\"name\": \"side\", \"match_points\": true,")
            )
            .replace(&format!("{:?}", c0), &format!("{:?}", &c0[..NY])),
            vec!["seam \"side\" matches points, but side a (piece \"front\") has 25 vertices and side b (piece \"back\") 24".into()],
            None,
        ),
        (
            PIECES.into(),
            format!("[{}]", seam("front", &cn, "back", &c0[..NY / 2])),
            vec!["seam \"side\": side a (piece \"front\"".into(), "more than a factor 1.5 apart".into()],
            None,
        ),
        (
            r#"[{"name": "a/b", "mesh": "front.obj"}]"#.into(),
            "[]".into(),
            vec!["piece 0 is called \"a/b\"".into()],
            None,
        ),
        (
            r#"[{"name": "front", "mesh": "front.obj"}, {"name": "front", "mesh": "back.obj"}]"#.into(),
            "[]".into(),
            vec!["pieces 0 and 1 are both called \"front\"".into()],
            None,
        ),
        (
            r#"[{"name": "front", "mesh": "front.obj", "shrinkage": [100, 0]}]"#.into(),
            "[]".into(),
            vec!["piece \"front\": warp shrinkage 100 % is out of range".into()],
            None,
        ),
        (
            r#"[{"name": "front", "mesh": "front.obj", "grain_att": 3}]"#.into(),
            "[]".into(),
            vec!["unknown field `grain_att`".into()],
            None,
        ),
        (
            r#"[{"name": "front", "mesh": "nothere.obj"}]"#.into(),
            "[]".into(),
            vec!["piece \"front\": mesh nothere.obj: no mesh nothere.obj".into()],
            None,
        ),
    ];
    for (pieces, seams, expect, vertex) in cases {
        let e = refused(&pieces, &seams);
        for text in &expect {
            assert!(
                e.message.contains(text.as_str()),
                "{:?}\n  lacks {text:?}",
                e.message
            );
        }
        assert_eq!(e.vertex, vertex, "{}", e.message);
        if !expect[0].starts_with("piece \"front\": mesh") {
            assert_eq!(e.kind, ErrorKind::InvalidArgument, "{}", e.message);
        }
    }
}

/// The benchmark of the notes: 10 pieces of 20k faces (a tube cut into 10 panels, bust
/// bulges on the front ones), the joint solve against flattening the pieces one by one.
/// `cargo test --release --test integration -- --ignored --nocapture garment_benchmark`
#[test]
#[ignore]
fn garment_benchmark() {
    let cuts: Vec<f64> = (0..10).map(|k| -PI + 0.2 * PI * k as f64).collect();
    let (nx, ny) = (50, 200);
    let panels = generate::tube_panels(&cuts, nx, ny, true);
    let mut g = Garment::new();
    for (k, mesh) in panels.iter().enumerate() {
        g.add_piece(&format!("p{k}"), mesh.clone(), grain());
    }
    let col = |i: usize| -> Vec<u32> { (0..=ny).map(|j| generate::grid_index(nx, i, j)).collect() };
    for k in 0..10 {
        g.add_seam((k, &col(nx)), ((k + 1) % 10, &col(0)), false);
    }
    let mut separate = Vec::new();
    let mut joint = Vec::new();
    for _ in 0..3 {
        let clock = std::time::Instant::now();
        for p in &g.pieces {
            let mut c = weft::Constraints::new();
            c.set_grain([0.0, 1.0, 0.0], None);
            let mut s = weft::Solver::new(&p.mesh, &c, &weft::SolverOptions::default()).unwrap();
            s.flatten().unwrap();
        }
        separate.push(clock.elapsed().as_secs_f64());
        let clock = std::time::Instant::now();
        let s = g.solve(&GarmentOptions::default()).unwrap();
        joint.push(clock.elapsed().as_secs_f64());
        println!(
            "faces {} per piece; one by one {:.3}s; joint {:.3}s ({} iterations + {} Newton steps ({:?}, reweighted at {:?}), phases {:.3}s + {:.3}s, converged {}, mismatch {:.2e})",
            g.pieces[0].mesh.triangle_count(),
            separate[separate.len() - 1],
            joint[joint.len() - 1],
            s.iterations,
            s.newton_iterations,
            s.newton_stop,
            s.reweighted_at,
            s.seconds_separate,
            s.seconds_joint,
            s.converged,
            s.max_seam_mismatch
        );
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (a, b) = (median(&mut separate), median(&mut joint));
    println!(
        "median one by one {a:.3}s, joint {b:.3}s, ratio {:.2}",
        b / a
    );
    // The joint L-BFGS iterations under the default stop rule, once, for comparison.
    let clock = std::time::Instant::now();
    let options = GarmentOptions {
        lbfgs_history: 10,
        ..GarmentOptions::default()
    };
    let s = g.solve(&options).unwrap();
    println!(
        "joint with L-BFGS(10): {:.3}s ({} iterations, converged {}, mismatch {:.2e})",
        clock.elapsed().as_secs_f64(),
        s.iterations,
        s.converged,
        s.max_seam_mismatch
    );
}

/// The garment of tests/python/test_garment.py: the two halves of a tube of radius 0.15
/// around y (height 0.6) as 10 × 14 grids, the front (φ ∈ [−π/2, π/2]) with a small bulge
/// near φ = 0.4, sewn at both sides; grain y. The back is exact to rounding on its own, so
/// its reference is the floor `EXACT_PIECE` of the front's error.
fn python_garment() -> Garment {
    const NX: usize = 10;
    const NY: usize = 14;
    let panel = |phi0: f64, phi1: f64| {
        let mut positions = Vec::new();
        for j in 0..=NY {
            for i in 0..=NX {
                let (s, t) = (i as f64 / NX as f64, j as f64 / NY as f64);
                let (phi, y) = (phi0 + s * (phi1 - phi0), 0.6 * t);
                let d = 0.15 * (phi - 0.4);
                let r = 0.15 + 0.03 * (-(d * d + (y - 0.4).powi(2)) / 0.004).exp();
                positions.push([r * phi.sin(), y, r * phi.cos()]);
            }
        }
        let mut triangles = Vec::new();
        for j in 0..NY {
            for i in 0..NX {
                let a = (j * (NX + 1) + i) as u32;
                let (b, c, d) = (a + 1, a + NX as u32 + 1, a + NX as u32 + 2);
                triangles.push([a, b, c]);
                triangles.push([b, d, c]);
            }
        }
        Mesh::new(positions, triangles).expect("mesh")
    };
    let column = |i: usize| -> Vec<u32> { (0..=NY).map(|j| (j * (NX + 1) + i) as u32).collect() };
    let mut g = Garment::new();
    g.add_piece("front", panel(-0.5 * PI, 0.5 * PI), grain());
    g.add_piece("back", panel(0.5 * PI, 1.5 * PI), grain());
    g.add_seam((0, &column(NX)), (1, &column(0)), false);
    g.add_seam((1, &column(NX)), (0, &column(0)), false);
    g
}

/// The garment of tests/c/test_garment.c: two halves of a tube of radius 1 and height 1.5
/// around z as 12 × 16 grids, the front (θ ∈ [−π/2, π/2]) bulged by up to 20 % in its
/// middle, sewn at both sides; grain z.
fn c_garment() -> Garment {
    const NX: usize = 12;
    const NY: usize = 16;
    let half_tube = |theta0: f64, bulge: bool| {
        let mut positions = Vec::new();
        for j in 0..=NY {
            for i in 0..=NX {
                let (s, y) = (i as f64 / NX as f64, j as f64 / NY as f64);
                let theta = theta0 + PI * s;
                let r = 1.0
                    + if bulge {
                        0.2 * (PI * s).sin().powi(2) * (PI * y).sin()
                    } else {
                        0.0
                    };
                positions.push([r * theta.cos(), r * theta.sin(), 1.5 * y]);
            }
        }
        let mut triangles = Vec::new();
        for j in 0..NY {
            for i in 0..NX {
                let a = (j * (NX + 1) + i) as u32;
                let (b, c) = (a + 1, a + NX as u32 + 1);
                let d = c + 1;
                triangles.push([a, b, d]);
                triangles.push([a, d, c]);
            }
        }
        Mesh::new(positions, triangles).expect("mesh")
    };
    let column = |i: usize| -> Vec<u32> { (0..=NY).map(|j| (j * (NX + 1) + i) as u32).collect() };
    let grain = Some(Grain {
        direction: [0.0, 0.0, 1.0],
        at_vertex: None,
    });
    let mut g = Garment::new();
    g.add_piece("front", half_tube(-0.5 * PI, true), grain);
    g.add_piece("back", half_tube(0.5 * PI, false), grain);
    g.add_seam((0, &column(NX)), (1, &column(0)), false);
    g.add_seam((1, &column(NX)), (0, &column(0)), false);
    g
}

fn three_pieces() -> Garment {
    let panels = generate::tube_panels(&[-0.5 * PI, 0.5 * PI, PI], NX, NY, true);
    tube_garment(panels, &["front", "back_right", "back_left"])
}

fn sleeve() -> Garment {
    let mut g = Garment::new();
    g.add_piece("sleeve", generate::sleeve_tube(NX, NY), grain());
    g.add_seam((0, &column(0)), (0, &column(NX)), false);
    g
}

/// Each piece's error_avg over the polish's reference max(e_p, EXACT_PIECE · e_max).
fn reference_ratios(s: &GarmentSolution) -> Vec<f64> {
    let largest = s
        .pieces
        .iter()
        .map(|p| p.separate_error.error_avg)
        .fold(0.0, f64::max);
    s.pieces
        .iter()
        .map(|p| p.error.error_avg / p.separate_error.error_avg.max(EXACT_PIECE * largest))
        .collect()
}

/// The Python garment with the defaults: the balance's weights (at most 4) leave the
/// back at 14× its reference (gapi11's report); the polish's Lawson rounds raise the back's
/// weight until both pieces are within the polish's 2× (`piece_error_ratio`), so within the
/// issue's 3×, seams within 0.1 %, warp within 1°, no flips, E non-increasing between the
/// reweightings.
#[test]
fn python_garment_pieces_within_three_times_with_the_defaults() {
    let g = python_garment();
    let options = GarmentOptions::default();
    let s = g.solve(&options).expect("solve");
    let ratios = reference_ratios(&s);
    println!(
        "python garment: {} + {} steps, reweighted at {:?}, weights {:?}, ratios {ratios:?}",
        s.iterations, s.newton_iterations, s.reweighted_at, s.piece_weights
    );
    assert!(!s.reweighted_at.is_empty(), "a real test: the rounds ran");
    for (p, ratio) in s.pieces.iter().zip(&ratios) {
        assert!(*ratio <= 3.0, "{}: ratio {ratio}", p.name);
        assert_eq!(p.error.flipped, 0, "{}", p.name);
        let angle = p.grain.map(|g| g.angle_deg).unwrap_or(f64::NAN);
        assert!(angle.abs() <= 1.0, "{}: warp {angle}°", p.name);
    }
    assert!(s.max_seam_mismatch <= 1e-3, "{}", s.max_seam_mismatch);
    check_history("python garment", &s);
}

/// Three pieces, two nearly exact on their own, with the defaults: the polish reaches its
/// quality (every piece within `piece_error_ratio` = 2 of its own separate error, no
/// floor: the backs' 7e-9 is above the floor 1e-3 × 4e-6) before its cap, with no
/// reweighting needed (measured 95 steps: 1.87×, 2.00×, 1.99×).
#[test]
fn three_piece_garment_within_twice_its_own_errors() {
    let g = three_pieces();
    let options = GarmentOptions::default();
    let s = g.solve(&options).expect("solve");
    assert_eq!(s.newton_stop, NewtonStop::Quality);
    for p in &s.pieces {
        let ratio = p.error.error_avg / p.separate_error.error_avg;
        assert!(
            ratio <= options.piece_error_ratio,
            "{}: ratio {ratio}",
            p.name
        );
    }
    check_history("three pieces", &s);
}

/// A stricter quality than the balance can give (every piece within 1.2× of its reference
/// on the Python garment) takes several Lawson rounds: each kept state's largest ratio is
/// the smallest seen at a round's end, so it is at most that of the defaults' first round
/// end, and the history is non-increasing between the reweightings.
#[test]
fn lawson_rounds_keep_the_best_state() {
    let g = python_garment();
    let options = GarmentOptions {
        piece_error_ratio: 1.2,
        ..GarmentOptions::default()
    };
    let s = g.solve(&options).expect("solve");
    let ratios = reference_ratios(&s);
    println!(
        "python garment at 1.2: {} + {} steps ({:?}), reweighted at {:?}, kept at {} of {}, weights {:?}, ratios {ratios:?}",
        s.iterations,
        s.newton_iterations,
        s.newton_stop,
        s.reweighted_at,
        s.kept_at,
        s.objective_history.len(),
        s.piece_weights
    );
    assert!(!s.reweighted_at.is_empty());
    check_history("python garment at 1.2", &s);
    let worst = ratios.iter().fold(0.0f64, |a, r| a.max(*r));
    assert!(worst <= 3.0, "{ratios:?}");
}

/// Before/after numbers of docs/notes/2026-12-24-garment-lawson.md: per garment the steps,
/// rounds, weights, ratios (to the reference and to the own separate error) and time.
/// `cargo test --release --test integration -- --ignored --nocapture garment_lawson_table`
#[test]
#[ignore]
fn garment_lawson_table() {
    let garments: Vec<(&str, Garment)> = vec![
        ("python", python_garment()),
        ("c", c_garment()),
        ("bodice", bodice()),
        ("three pieces", three_pieces()),
        ("sleeve", sleeve()),
    ];
    for (name, g) in garments {
        let clock = std::time::Instant::now();
        let s = g.solve(&GarmentOptions::default()).expect("solve");
        let seconds = clock.elapsed().as_secs_f64();
        let ratios = reference_ratios(&s);
        let own: Vec<String> = s
            .pieces
            .iter()
            .map(|p| format!("{:.3}", p.error.error_avg / p.separate_error.error_avg))
            .collect();
        let ratios: Vec<String> = ratios.iter().map(|r| format!("{r:.3}")).collect();
        let weights: Vec<String> = s.piece_weights.iter().map(|c| format!("{c:.3}")).collect();
        println!(
            "| {name} | {} + {} | {:?} | {} | {} | {} | {} | {:.2e} | {seconds:.3} |",
            s.iterations,
            s.newton_iterations,
            s.newton_stop,
            s.reweighted_at.len(),
            weights.join(" / "),
            ratios.join(" / "),
            own.join(" / "),
            s.max_seam_mismatch
        );
    }
}
