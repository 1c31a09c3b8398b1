//! Rust API: every bad input of the catalogue (tests/support/robustness_common.rs) is refused
//! with its specific `ErrorKind` and a message naming the element at fault; unreferenced
//! vertices are ignored; contradictory constraints, bad options and bad warm starts are
//! refused; extreme but valid inputs never come back as NaN.

use crate::robustness_common::*;
use weft::{Constraints, Error, ErrorKind, Mesh, Method, Solver, SolverOptions};

fn mesh(p: &[[f64; 3]], t: &[[u32; 3]]) -> Mesh {
    Mesh::new(p.to_vec(), t.to_vec()).unwrap()
}

/// `None` when `e` has `kind` and every needle; otherwise what is wrong.
fn mismatch(e: &Error, kind: ErrorKind, needles: &[&str]) -> Option<String> {
    let missing: Vec<&&str> = needles
        .iter()
        .filter(|n| !e.message.contains(**n))
        .collect();
    (e.kind != kind || !missing.is_empty()).then(|| {
        format!(
            "got {:?} {:?} (vertex {:?}, face {:?}); expected {kind:?} naming {missing:?}",
            e.kind, e.message, e.vertex, e.face
        )
    })
}

fn assert_refused<T>(r: Result<T, Error>, kind: ErrorKind, needles: &[&str]) {
    match r {
        Ok(_) => panic!("accepted; expected {kind:?} naming {needles:?}"),
        Err(e) => {
            if let Some(m) = mismatch(&e, kind, needles) {
                panic!("{m}");
            }
        }
    }
}

#[test]
fn every_bad_file_is_refused_with_its_kind_and_the_element_at_fault() {
    let dir = TempDir::new("catalogue");
    let mut failures = Vec::new();
    for case in file_cases() {
        let path = dir.write(case.file, &case.bytes);
        let outcome = match Mesh::from_file(&path) {
            Err(e) => Err(e),
            Ok(m) => {
                // Construction accepts what only validation can judge; the solver refuses it
                // with the report's first error.
                let first = m.validate().first_error();
                let solver = Solver::new(&m, &Constraints::new(), &SolverOptions::default());
                match (first, solver) {
                    (Some(a), Err(b)) if a == b => Err(b),
                    (first, Err(b)) => {
                        failures.push(format!(
                            "{}: validate() says {first:?}, Solver::new {b:?}",
                            case.name
                        ));
                        continue;
                    }
                    (_, Ok(_)) => Ok(()),
                }
            }
        };
        match outcome {
            Ok(()) => failures.push(format!("{}: accepted", case.name)),
            Err(e) => {
                if let Some(m) = mismatch(&e, case.kind, &case.needles) {
                    failures.push(format!("{}: {m}", case.name));
                }
                if e.message.contains("NaN") && !case.name.contains("NaN") {
                    failures.push(format!(
                        "{}: message mentions NaN: {}",
                        case.name, e.message
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} case(s) wrong:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn bad_arrays_are_refused_naming_the_vertex_or_face() {
    let (p, t) = grid3();
    assert_refused(
        Mesh::new(vec![], vec![]),
        ErrorKind::InvalidMesh,
        &["empty"],
    );
    assert_refused(
        Mesh::new(p.clone(), vec![]),
        ErrorKind::InvalidMesh,
        &["empty", "0 triangles"],
    );
    let mut t2 = t.clone();
    t2[7][1] = 16;
    let e = Mesh::new(p.clone(), t2).unwrap_err();
    assert_eq!((e.kind, e.face), (ErrorKind::InvalidMesh, Some(7)), "{e:?}");
    assert!(
        e.message.contains("face 7") && e.message.contains("vertex 16"),
        "{e:?}"
    );
    for value in [f64::NAN, f64::INFINITY, -1e300, 1e151] {
        let mut p2 = p.clone();
        p2[9][2] = value;
        let e = Mesh::new(p2, t.clone()).unwrap_err();
        assert_eq!(
            (e.kind, e.vertex),
            (ErrorKind::InvalidMesh, Some(9)),
            "{value}: {e:?}"
        );
        assert!(e.message.contains("vertex 9"), "{e:?}");
    }
    assert_refused(
        Mesh::from_flat(&[0.0; 7], &[0, 1, 2]),
        ErrorKind::InvalidArgument,
        &["multiples of 3"],
    );
    // Validation problems carry the element in the fields too, not only in the text.
    let mut t2 = t.clone();
    t2.push(t[4]);
    let e = mesh(&p, &t2).validate().first_error().unwrap();
    assert_eq!(
        (e.kind, e.face),
        (ErrorKind::InvalidMesh, Some(18)),
        "{e:?}"
    );
}

type Positions = Vec<[f64; 3]>;

/// The curved grid with three unreferenced vertices appended (far away, huge, inside):
/// (positions without them, positions with them, triangles).
fn with_unreferenced_tail() -> (Positions, Positions, Vec<[u32; 3]>) {
    let (p, t) = curved_grid();
    let mut p2 = p.clone();
    p2.extend([[1e6, -1e6, 3.0], [0.25, 0.25, 0.0], [1e149, 0.0, 0.0]]);
    (p, p2, t)
}

fn flattened(p: &[[f64; 3]], t: &[[u32; 3]], options: &SolverOptions) -> (Vec<[f64; 2]>, u32) {
    let mut s = Solver::new(&mesh(p, t), &Constraints::new(), options).unwrap();
    let r = s.flatten().unwrap();
    (s.uv().to_vec(), r.iterations)
}

fn max_abs_diff(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x[0] - y[0]).abs().max((x[1] - y[1]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn unreferenced_vertices_are_accepted_ignored_and_get_uv_zero() {
    let (p, p2, t) = with_unreferenced_tail();
    let m2 = mesh(&p2, &t);
    assert!(m2.validate().is_valid());
    assert_eq!(m2.validate().unreferenced_vertices, vec![42, 43, 44]);
    // A fixed number of iterations (no stop rule): the referenced part is bit-identical.
    let options = SolverOptions {
        max_iterations: 40,
        tolerance: 0.0,
        ..SolverOptions::default()
    };
    let (reference, _) = flattened(&p, &t, &options);
    let (uv2, _) = flattened(&p2, &t, &options);
    assert_eq!(
        bits(&uv2[..p.len()]),
        bits(&reference),
        "referenced part changed"
    );
    assert_eq!(&uv2[p.len()..], &[[0.0; 2]; 3]);
    // Interleaved (every referenced vertex renumbered): the same piece up to rounding.
    let mut p3 = vec![[7.0, 7.0, 7.0]];
    p3.extend(p.iter().copied());
    p3.insert(20, [-3.0, 2.0, 1.0]);
    let renumber = |v: u32| if v < 19 { v + 1 } else { v + 2 };
    let t3: Vec<[u32; 3]> = t.iter().map(|f| f.map(renumber)).collect();
    let (uv3, _) = flattened(&p3, &t3, &options);
    assert_eq!((uv3[0], uv3[20]), ([0.0; 2], [0.0; 2]));
    let moved: Vec<[f64; 2]> = (0..p.len() as u32)
        .map(|v| uv3[renumber(v) as usize])
        .collect();
    assert!(
        max_abs_diff(&moved, &reference) <= 1e-9,
        "{:e}",
        max_abs_diff(&moved, &reference)
    );
}

/// Core bug: the stop rule's relative change is measured over all vertices, including
/// unreferenced ones parked at uv (0, 0), so they change the centroid and the spread, hence
/// when the run stops (7 vs 6 iterations on this mesh) and the result (by ~1e-3).
#[test]
fn unreferenced_vertices_do_not_change_the_default_solution() {
    let (p, p2, t) = with_unreferenced_tail();
    let options = SolverOptions::default();
    let (reference, n_ref) = flattened(&p, &t, &options);
    let (uv2, n2) = flattened(&p2, &t, &options);
    assert_eq!(n2, n_ref, "iterations differ");
    assert_eq!(
        bits(&uv2[..p.len()]),
        bits(&reference),
        "referenced part changed by up to {:e}",
        max_abs_diff(&uv2[..p.len()], &reference)
    );
}

fn solver_with(c: &Constraints) -> Result<Solver, Error> {
    let (p, t) = grid3();
    Solver::new(&mesh(&p, &t), c, &SolverOptions::default())
}

#[test]
fn contradictory_constraints_are_refused_naming_the_vertices() {
    use ErrorKind::InvalidArgument;
    let mut c = Constraints::new();
    c.pin_uv(3, 0.0, 0.0).pin_uv(3, 1.0, 0.0);
    assert_refused(
        solver_with(&c),
        InvalidArgument,
        &["vertex 3", "pinned twice"],
    );
    let mut c = Constraints::new();
    c.pin_uv(3, 0.0, 0.0).pin_uv(3, 0.0, 2.0);
    assert_refused(
        solver_with(&c),
        InvalidArgument,
        &["vertex 3", "pinned twice", "v = 2"],
    );
    // The same pin twice is no contradiction.
    let mut c = Constraints::new();
    c.pin_uv(3, 0.5, 0.5).pin_uv(3, 0.5, 0.5);
    assert!(solver_with(&c).is_ok());
    // same-u over vertices pinned to different u, directly and through a chain of lines.
    let mut c = Constraints::new();
    c.pin_uv(2, 0.0, 0.0).pin_uv(9, 1.0, 1.0).same_u(&[2, 9]);
    assert_refused(
        solver_with(&c),
        InvalidArgument,
        &["vertex 9", "vertex 2", "same-u"],
    );
    let mut c = Constraints::new();
    c.pin_uv(0, 0.0, 0.0)
        .pin_uv(15, 0.0, 3.0)
        .same_u(&[0, 5])
        .same_u(&[5, 10])
        .same_u(&[10, 15]);
    assert!(solver_with(&c).is_ok(), "same u, different v: consistent");
    c.same_v(&[0, 7, 15]);
    assert_refused(
        solver_with(&c),
        InvalidArgument,
        &["vertex 15", "vertex 0", "same-v"],
    );
    let mut c = Constraints::new();
    c.pin_uv(16, 0.0, 0.0);
    assert_refused(
        solver_with(&c),
        InvalidArgument,
        &["vertex 16", "16 vertices"],
    );
    let mut c = Constraints::new();
    c.same_v(&[1, 2, 400]);
    assert_refused(solver_with(&c), InvalidArgument, &["vertex 400", "same-v"]);
    for bad in [f64::NAN, f64::INFINITY] {
        let mut c = Constraints::new();
        c.pin_uv(4, 0.0, bad);
        assert_refused(
            solver_with(&c),
            InvalidArgument,
            &["vertex 4", "non-finite"],
        );
    }
}

#[test]
fn invalid_options_are_refused_naming_the_option() {
    let (p, t) = grid3();
    let m = mesh(&p, &t);
    let d = SolverOptions::default;
    let cases: Vec<(SolverOptions, &str)> = vec![
        (
            SolverOptions {
                tolerance: -1e-4,
                ..d()
            },
            "tolerance",
        ),
        (
            SolverOptions {
                tolerance: f64::NAN,
                ..d()
            },
            "tolerance",
        ),
        (
            SolverOptions {
                tolerance: f64::INFINITY,
                ..d()
            },
            "tolerance",
        ),
        (
            SolverOptions {
                energy_tolerance: -1.0,
                ..d()
            },
            "energy tolerance",
        ),
        (
            SolverOptions {
                energy_tolerance: f64::NAN,
                ..d()
            },
            "energy tolerance",
        ),
        (
            SolverOptions {
                shear_limit_deg: f64::NAN,
                ..d()
            },
            "shear limit",
        ),
        (
            SolverOptions {
                shear_limit_deg: -5.0,
                ..d()
            },
            "shear limit",
        ),
        (
            SolverOptions {
                shear_limit_deg: 90.5,
                ..d()
            },
            "shear limit",
        ),
        (
            SolverOptions {
                max_iterations: 0,
                ..d()
            },
            "max_iterations",
        ),
        (
            SolverOptions {
                max_iterations: 0,
                method: Method::Arap,
                ..d()
            },
            "max_iterations",
        ),
        (
            SolverOptions {
                anderson_history: 51,
                ..d()
            },
            "anderson_history",
        ),
    ];
    for (o, needle) in cases {
        let r = Solver::new(&m, &Constraints::new(), &o);
        match r {
            Ok(_) => panic!("{o:?} accepted"),
            Err(e) => assert!(
                e.kind == ErrorKind::InvalidArgument && e.message.contains(needle),
                "{o:?}: {e:?}"
            ),
        }
    }
    // Zero iterations is the documented way to ask for LSCM only.
    let o = SolverOptions {
        max_iterations: 0,
        method: Method::Lscm,
        ..d()
    };
    assert!(Solver::new(&m, &Constraints::new(), &o).is_ok());
}

#[test]
fn bad_warm_starts_are_refused_and_keep_the_previous_uv() {
    let (p, t) = curved_grid();
    let mut s = Solver::new(
        &mesh(&p, &t),
        &Constraints::new(),
        &SolverOptions::default(),
    )
    .unwrap();
    s.step(3).unwrap();
    let before = s.uv().to_vec();
    let mut uv = before.clone();
    uv[7][1] = f64::NAN;
    assert_refused(
        s.set_uv(&uv),
        ErrorKind::InvalidArgument,
        &["vertex 7", "not finite"],
    );
    uv[7][1] = f64::NEG_INFINITY;
    assert_refused(s.set_uv(&uv), ErrorKind::InvalidArgument, &["vertex 7"]);
    assert_refused(
        s.set_uv(&before[1..]),
        ErrorKind::InvalidArgument,
        &["41 rows", "42 vertices"],
    );
    assert_eq!(bits(s.uv()), bits(&before));
    assert_eq!(
        s.iterations(),
        3,
        "a refused warm start must not restart the solver"
    );
}

/// Numerical failure through the public API: extreme but accepted inputs (coordinates near
/// the 1e150 limit, tiny pieces, warm starts up to f64::MAX). Each run either succeeds with
/// finite uv and a non-NaN objective, or fails with `SolveFailed` leaving the previous uv
/// intact — never NaN in the output.
#[test]
fn extreme_inputs_never_give_nan() {
    let (p, t) = curved_grid();
    let mut outcomes = Vec::new();
    for scale in [1e-150, 1e-100, 1e-20, 1.0, 1e20, 1e100, 1e149] {
        let ps: Vec<[f64; 3]> = p.iter().map(|q| q.map(|c| c * scale)).collect();
        let m = mesh(&ps, &t);
        assert!(m.validate().is_valid(), "scale {scale}");
        let mut s = Solver::new(&m, &Constraints::new(), &SolverOptions::default()).unwrap();
        for warm in [None, Some(1e200), Some(1e300), Some(f64::MAX)] {
            if let Some(w) = warm {
                let uv: Vec<[f64; 2]> = (0..ps.len())
                    .map(|v| [w * ((v % 7) as f64 / 7.0), -w * ((v % 3) as f64 / 3.0)])
                    .collect();
                // A warm start that overflows in the solver's normalised units (a tiny
                // piece with a huge uv) is refused up front and leaves the solver as it was.
                let kept = s.uv().to_vec();
                if let Err(e) = s.set_uv(&uv) {
                    assert_eq!(e.kind, ErrorKind::InvalidArgument, "scale {scale}: {e:?}");
                    assert!(e.message.contains("overflows"), "{e:?}");
                    assert!(e.vertex.is_some(), "{e:?}");
                    assert_eq!(bits(s.uv()), bits(&kept), "uv changed by a refused set_uv");
                    outcomes.push(format!("scale {scale:e} warm {warm:?}: refused"));
                    continue;
                }
            }
            let before = s.uv().to_vec();
            match s.step(5) {
                Ok(r) => {
                    assert!(
                        s.uv().iter().flatten().all(|x| x.is_finite()),
                        "scale {scale} warm {warm:?}: non-finite uv"
                    );
                    assert!(
                        !r.objective.is_nan() && !r.error_avg.is_nan(),
                        "scale {scale} warm {warm:?}: {r:?}"
                    );
                    outcomes.push(format!(
                        "scale {scale:e} warm {warm:?}: ok objective {:e}",
                        r.objective
                    ));
                }
                Err(e) => {
                    assert_eq!(
                        e.kind,
                        ErrorKind::SolveFailed,
                        "scale {scale} warm {warm:?}: {e:?}"
                    );
                    assert_eq!(bits(s.uv()), bits(&before), "uv changed by a failed solve");
                    outcomes.push(format!(
                        "scale {scale:e} warm {warm:?}: SolveFailed {}",
                        e.message
                    ));
                }
            }
        }
    }
    eprintln!("{}", outcomes.join("\n"));
}

/// The numerical-failure path is reachable: a warm start at f64::MAX makes the first
/// global solve non-finite; the call fails with `SolveFailed` and the uv is left as set.
#[test]
fn non_finite_solve_is_solve_failed_and_keeps_the_previous_uv() {
    let (p, t) = curved_grid();
    let mut s = Solver::new(
        &mesh(&p, &t),
        &Constraints::new(),
        &SolverOptions::default(),
    )
    .unwrap();
    let uv: Vec<[f64; 2]> = (0..p.len())
        .map(|v| {
            [
                f64::MAX * ((v % 7) as f64 / 7.0),
                -f64::MAX * ((v % 3) as f64 / 3.0),
            ]
        })
        .collect();
    s.set_uv(&uv).unwrap();
    let e = s.step(5).unwrap_err();
    assert_eq!(e.kind, ErrorKind::SolveFailed, "{e:?}");
    assert!(e.message.contains("non-finite"), "{e:?}");
    assert_eq!(bits(s.uv()), bits(&uv), "uv changed by a failed solve");
    assert_eq!(s.iterations(), 0);
    // The solver stays usable: a fresh LSCM start flattens normally.
    s.init_lscm().unwrap();
    s.step(5).unwrap();
    assert!(s.uv().iter().flatten().all(|x| x.is_finite()));
}

/// Core bug: validation accepts a valid disk at any scale (its checks are scale-free), but
/// the solver cannot factor the system once the piece is scaled by 1e-100 or 1e100 (an
/// absolute pivot threshold?), and the message blames connectivity.
#[test]
fn valid_meshes_flatten_at_any_accepted_scale() {
    let (p, t) = curved_grid();
    for scale in [1e-100, 1e-20, 1e20, 1e100] {
        let ps: Vec<[f64; 3]> = p.iter().map(|q| q.map(|c| c * scale)).collect();
        let m = mesh(&ps, &t);
        assert!(m.validate().is_valid());
        let mut s = Solver::new(&m, &Constraints::new(), &SolverOptions::default()).unwrap();
        let r = s.flatten();
        assert!(r.is_ok(), "scale {scale:e}: {r:?}");
    }
}

/// Regression (found by the `validator` fuzz target on f870896): one huge warm-start value
/// made the Anderson Gram matrix non-finite and nalgebra's SVD panicked ("Singular value
/// was NaN", src/flatten/anderson.rs `coefficients`). Since 38c4b80 this input no longer
/// reaches the SVD with a non-finite matrix; the step must not panic and never give NaN.
#[test]
fn huge_warm_start_value_does_not_panic() {
    let (p, t) = grid(10, 6);
    let options = SolverOptions {
        anderson_history: 49,
        max_iterations: 4,
        tolerance: 7.06344548459477e-304,
        shear_limit_deg: 8.545187379609876e-72,
        lscm_weighting: weft::LscmWeighting::AreaSquared,
        ..SolverOptions::default()
    };
    let mut s = Solver::new(&mesh(&p, &t), &Constraints::new(), &options).unwrap();
    let mut uv = vec![[0.0; 2]; p.len()];
    uv[0] = [2.586647128303961e-231, -9.376608854473028e217];
    s.set_uv(&uv).unwrap();
    let before = s.uv().to_vec();
    for _ in 0..2 {
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| s.step(2))) {
            Err(_) => panic!("Solver::step panicked"),
            Ok(Ok(_)) => assert!(s.uv().iter().flatten().all(|x| x.is_finite())),
            Ok(Err(e)) => {
                assert_eq!(e.kind, ErrorKind::SolveFailed, "{e:?}");
                assert_eq!(bits(s.uv()), bits(&before));
                return;
            }
        }
    }
}

/// Core bug (found by the `obj_off_reader` fuzz target): tobj computes `vn * 3 + 2` for a
/// normal index without overflow checks. With overflow checks on (debug builds, and the
/// fuzz build) a relative normal index below the first normal panics inside tobj
/// ("attempt to multiply with overflow", tobj-4.0.5/src/lib.rs:1096); in release builds the
/// product wraps, so a crafted index can pass tobj's bounds check. Fix: check vt/vn
/// references in `scan_face` (src/mesh/io.rs) before handing the text to tobj.
#[test]
fn out_of_range_normal_index_is_refused_without_panic() {
    let fuzz = include_bytes!("../support/tobj_normal_index_overflow.obj");
    let crafted = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 1\n\
                   f 1//6148914691236517207 2//1 3//1\n";
    for text in [
        String::from_utf8_lossy(fuzz).into_owned(),
        crafted.to_string(),
    ] {
        let r = std::panic::catch_unwind(|| weft::io::read_obj_str(&text));
        match r {
            Err(_) => panic!("read_obj_str panicked on {text:?}"),
            Ok(r) => assert_refused(r, ErrorKind::InvalidMesh, &["line", "normal"]),
        }
    }
}

/// Core bug (found by the `validator` fuzz target on da0db66): an ARAP step from a warm
/// start with one coordinate at -8.2e306 returns `Ok` (objective inf) with non-finite uv;
/// the next step then fails. The solved values are checked, but not what is written back
/// afterwards (anchor / centroid shift, or an accepted Anderson point). Fix: check the
/// final uv of an iteration before committing it; `SolveFailed` with the previous uv.
#[test]
fn a_successful_step_never_leaves_non_finite_uv() {
    let (p, t) = grid(4, 9);
    let options = SolverOptions {
        method: Method::Arap,
        max_iterations: 11,
        anderson_history: 27,
        ..SolverOptions::default()
    };
    let mut s = Solver::new(&mesh(&p, &t), &Constraints::new(), &options).unwrap();
    let mut uv = vec![[0.0; 2]; p.len()];
    uv[0] = [-8.15992400077669e306, -3.720322554653625e-103];
    s.set_uv(&uv).unwrap();
    for _ in 0..3 {
        let before = s.uv().to_vec();
        match s.step(1) {
            Ok(r) => {
                assert!(
                    s.uv().iter().flatten().all(|x| x.is_finite()),
                    "Ok with non-finite uv ({r:?})"
                );
                assert!(r.objective.is_finite(), "{r:?}");
            }
            Err(e) => {
                assert_eq!(e.kind, ErrorKind::SolveFailed, "{e:?}");
                assert_eq!(bits(s.uv()), bits(&before), "uv changed by a failed solve");
                return;
            }
        }
    }
}

/// Core bug (found by the `validator` fuzz target on f870896 and again on da0db66): a pin
/// at a huge finite value (-5.5e303) makes the Anderson Gram matrix non-finite and
/// nalgebra's SVD panics ("Singular value was NaN", src/flatten/anderson.rs
/// `coefficients`, `gram.svd(..)`): a panic through the Rust API, WEFT_ERR_PANIC through C.
/// Fix: if the Gram matrix or rhs is not finite, return zero coefficients (plain step).
#[test]
fn huge_pin_does_not_panic_in_anderson() {
    let (p, t) = grid(1, 1);
    let mut c = Constraints::new();
    c.pin_uv(0, -5.486124068793689e303, 4.0329466105261387e-308);
    let options = SolverOptions {
        max_iterations: 1,
        tolerance: 1.57536976973676e-310,
        shear_limit_deg: 5.55139380506994e-310,
        anderson_history: 49,
        lscm_weighting: weft::LscmWeighting::AreaSquared,
        ..SolverOptions::default()
    };
    let mut s = Solver::new(&mesh(&p, &t), &c, &options).unwrap();
    s.set_uv(&vec![[0.0; 2]; p.len()]).unwrap();
    for _ in 0..3 {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| s.step(2)));
        match r {
            Err(_) => panic!("Solver::step panicked"),
            Ok(Err(e)) => {
                assert_eq!(e.kind, ErrorKind::SolveFailed, "{e:?}");
                return;
            }
            Ok(Ok(_)) => assert!(s.uv().iter().flatten().all(|x| x.is_finite())),
        }
    }
}
