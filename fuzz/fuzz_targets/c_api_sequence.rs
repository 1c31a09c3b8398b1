//! Arbitrary call sequences through the extern "C" API, as a C program would make them:
//! handles from a small pool (or NULL), buffers of arbitrary (short, exact, long) capacity,
//! arbitrary option bits, progress callbacks that cancel. Checked after every call:
//! - the status is a known value and never WEFT_ERR_PANIC;
//! - a failure leaves its outputs (handle slot, buffer) untouched and sets a non-empty,
//!   NUL-terminated last-error message;
//! - a successful step/flatten leaves finite uv on every referenced vertex;
//! - a failed step (WEFT_ERR_SOLVE_FAILED) leaves the previous uv intact.
//!
//! Every handle still alive at the end is freed, so LeakSanitizer sees any leak.
#![no_main]

#[path = "common.rs"]
mod common;

use arbitrary::Arbitrary;
use common::{build, MeshSpec};
use libfuzzer_sys::fuzz_target;
use std::ffi::{c_int, c_void, CStr};
use std::ptr::{null, null_mut};
use weft::ffi::*;

const POOL: usize = 4;
const SENTINEL: f64 = -12345.678;

#[derive(Arbitrary, Debug)]
enum Op {
    MeshNew {
        spec: MeshSpec,
        slot: u8,
        null_positions: bool,
        null_triangles: bool,
        null_out: bool,
    },
    MeshFromText {
        text: Vec<u8>,
        off: bool,
        slot: u8,
    },
    MeshFree {
        slot: u8,
    },
    MeshValidate {
        slot: u8,
    },
    MeshCounts {
        slot: u8,
    },
    MeshGetPositions {
        slot: u8,
        capacity: u8,
    },
    MeshGetTriangles {
        slot: u8,
        capacity: u8,
    },
    ConstraintsNew {
        slot: u8,
    },
    ConstraintsFree {
        slot: u8,
    },
    PinUv {
        slot: u8,
        vertex: u32,
        u: f64,
        v: f64,
    },
    SameU {
        slot: u8,
        vertices: Vec<u16>,
        null_ptr: bool,
    },
    SameV {
        slot: u8,
        vertices: Vec<u16>,
        null_ptr: bool,
    },
    SolverNew {
        mesh: u8,
        constraints: u8,
        options: Option<RawOptions>,
        slot: u8,
    },
    SolverFree {
        slot: u8,
    },
    SetProgress {
        slot: u8,
        cancel_after: Option<u8>,
    },
    InitLscm {
        slot: u8,
    },
    SetUv {
        slot: u8,
        uv: Vec<f64>,
        extra_rows: i8,
    },
    Step {
        slot: u8,
        iterations: u8,
        report: bool,
    },
    Flatten {
        slot: u8,
        report: bool,
    },
    GetUv {
        slot: u8,
        capacity_delta: i8,
    },
    Error {
        slot: u8,
        null_out: bool,
    },
    PerFace {
        slot: u8,
        which: u8,
        capacity_delta: i8,
    },
    History {
        slot: u8,
        capacity_delta: i8,
    },
    StatusName {
        raw: u32,
    },
}

#[derive(Arbitrary, Debug, Clone, Copy)]
struct RawOptions {
    method: u32,
    max_iterations: u8,
    tolerance: f64,
    energy_tolerance: f64,
    shear_limit_deg: f64,
    lscm_weighting: u32,
    anderson_history: u8,
    cancel_after: Option<u8>,
}

/// Progress callback: user_data points to the number of iterations still allowed.
unsafe extern "C" fn cancel_after(
    _iteration: u32,
    objective: f64,
    user_data: *mut c_void,
) -> c_int {
    assert!(!objective.is_nan(), "progress reported a NaN objective");
    let left = unsafe { &mut *(user_data as *mut u32) };
    if *left == 0 {
        return 1;
    }
    *left -= 1;
    0
}

struct State {
    meshes: [*mut weft_mesh; POOL],
    constraints: [*mut weft_constraints; POOL],
    solvers: [*mut weft_solver; POOL],
    /// Per solver slot: the callback budget (boxed so its address is stable) and which
    /// vertices are referenced.
    budgets: [Box<u32>; POOL],
    referenced: [Vec<bool>; POOL],
}

fn slot(s: u8) -> Option<usize> {
    // One value in POOL + 1 means NULL.
    let i = s as usize % (POOL + 1);
    (i < POOL).then_some(i)
}

fn last_error() -> String {
    let p = weft_last_error_message();
    assert!(!p.is_null());
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// Checks a status; returns whether it is WEFT_OK.
fn ok(status: weft_status, what: &str) -> bool {
    assert!(weft_status::ALL.contains(&status), "{what}: unknown status");
    assert_ne!(
        status,
        weft_status::WEFT_ERR_PANIC,
        "{what}: panic: {}",
        last_error()
    );
    if status != weft_status::WEFT_OK {
        assert!(
            !last_error().is_empty(),
            "{what}: {status:?} without a message"
        );
        return false;
    }
    true
}

fn capacity(needed: usize, delta: i8) -> usize {
    (needed as isize + delta as isize / 32).max(0) as usize
}

impl State {
    fn mesh(&self, s: u8) -> *mut weft_mesh {
        slot(s).map_or(null_mut(), |i| self.meshes[i])
    }
    fn cons(&self, s: u8) -> *mut weft_constraints {
        slot(s).map_or(null_mut(), |i| self.constraints[i])
    }
    fn solver(&self, s: u8) -> (*mut weft_solver, Option<usize>) {
        match slot(s) {
            Some(i) => (self.solvers[i], Some(i)),
            None => (null_mut(), None),
        }
    }

    fn put_mesh(&mut self, s: u8, m: *mut weft_mesh) {
        let i = s as usize % POOL;
        unsafe { weft_mesh_free(self.meshes[i]) };
        self.meshes[i] = m;
    }

    fn uv_of(&self, solver: *mut weft_solver) -> Vec<f64> {
        let n = unsafe { weft_solver_vertex_count(solver) };
        let mut uv = vec![SENTINEL; 2 * n];
        // Before any start the solver has no uv: an error that leaves the buffer untouched.
        let status = unsafe { weft_solver_get_uv(solver, uv.as_mut_ptr(), n) };
        if status != weft_status::WEFT_OK {
            assert!(
                uv.iter().all(|x| x.to_bits() == SENTINEL.to_bits()),
                "get_uv wrote on failure"
            );
        }
        uv
    }

    fn run(&mut self, op: &Op) {
        unsafe { self.run_unsafe(op) }
    }

    unsafe fn run_unsafe(&mut self, op: &Op) {
        match op {
            Op::MeshNew {
                spec,
                slot: s,
                null_positions,
                null_triangles,
                null_out,
            } => {
                let (p, t) = build(spec);
                let (pp, tp) = (p.as_flattened(), t.as_flattened());
                let mut out: *mut weft_mesh = std::ptr::dangling_mut(); // sentinel, never dereferenced
                let status = weft_mesh_new(
                    if *null_positions { null() } else { pp.as_ptr() },
                    p.len(),
                    if *null_triangles { null() } else { tp.as_ptr() },
                    t.len(),
                    if *null_out { null_mut() } else { &mut out },
                );
                if ok(status, "mesh_new") {
                    assert!(!*null_positions && !*null_triangles && !*null_out);
                    assert_eq!(weft_mesh_vertex_count(out), p.len());
                    self.put_mesh(*s, out);
                } else {
                    assert_eq!(out, std::ptr::dangling_mut(), "out written on failure");
                }
            }
            Op::MeshFromText { text, off, slot: s } => {
                let dir = std::env::temp_dir();
                let path = dir.join(format!(
                    "weft-fuzz-{}.{}",
                    std::process::id(),
                    if *off { "off" } else { "obj" }
                ));
                std::fs::write(&path, text).unwrap();
                let cpath = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
                let mut out = null_mut();
                let status = weft_mesh_from_file(cpath.as_ptr(), &mut out);
                if ok(status, "mesh_from_file") {
                    self.put_mesh(*s, out);
                } else {
                    assert!(out.is_null());
                    assert!(
                        matches!(status, weft_status::WEFT_ERR_INVALID_MESH),
                        "{status:?}"
                    );
                }
            }
            Op::MeshFree { slot: s } => {
                if let Some(i) = slot(*s) {
                    weft_mesh_free(self.meshes[i]);
                    self.meshes[i] = null_mut();
                } else {
                    weft_mesh_free(null_mut());
                }
            }
            Op::MeshValidate { slot: s } => {
                let m = self.mesh(*s);
                let status = weft_mesh_validate(m);
                if !ok(status, "validate") {
                    let expected: &[weft_status] = if m.is_null() {
                        &[weft_status::WEFT_ERR_NULL_ARGUMENT]
                    } else {
                        &[
                            weft_status::WEFT_ERR_INVALID_MESH,
                            weft_status::WEFT_ERR_NOT_DISK,
                        ]
                    };
                    assert!(expected.contains(&status), "{status:?}");
                }
            }
            Op::MeshCounts { slot: s } => {
                let m = self.mesh(*s);
                let (nv, nt) = (weft_mesh_vertex_count(m), weft_mesh_triangle_count(m));
                assert_eq!(m.is_null(), nv == 0);
                assert_eq!(m.is_null(), nt == 0);
            }
            Op::MeshGetPositions {
                slot: s,
                capacity: cap,
            } => {
                let m = self.mesh(*s);
                let cap = *cap as usize % 300;
                let mut buf = vec![SENTINEL; 3 * cap];
                let status = weft_mesh_get_positions(m, buf.as_mut_ptr(), cap);
                if !ok(status, "get_positions") {
                    assert!(buf.iter().all(|&x| x == SENTINEL), "written on failure");
                } else {
                    assert!(cap >= weft_mesh_vertex_count(m));
                }
            }
            Op::MeshGetTriangles {
                slot: s,
                capacity: cap,
            } => {
                let m = self.mesh(*s);
                let cap = *cap as usize % 300;
                let mut buf = vec![u32::MAX; 3 * cap];
                let status = weft_mesh_get_triangles(m, buf.as_mut_ptr(), cap);
                if !ok(status, "get_triangles") {
                    assert!(buf.iter().all(|&x| x == u32::MAX), "written on failure");
                } else {
                    let nv = weft_mesh_vertex_count(m) as u32;
                    let nt = weft_mesh_triangle_count(m);
                    assert!(buf[..3 * nt].iter().all(|&i| i < nv));
                }
            }
            Op::ConstraintsNew { slot: s } => {
                let i = *s as usize % POOL;
                let mut out = null_mut();
                assert!(ok(weft_constraints_new(&mut out), "constraints_new"));
                weft_constraints_free(self.constraints[i]);
                self.constraints[i] = out;
            }
            Op::ConstraintsFree { slot: s } => {
                if let Some(i) = slot(*s) {
                    weft_constraints_free(self.constraints[i]);
                    self.constraints[i] = null_mut();
                }
            }
            Op::PinUv {
                slot: s,
                vertex,
                u,
                v,
            } => {
                let c = self.cons(*s);
                let status = weft_constraints_pin_uv(c, *vertex % 300, *u, *v);
                let expect_ok = !c.is_null() && u.is_finite() && v.is_finite();
                assert_eq!(ok(status, "pin_uv"), expect_ok, "{status:?}");
            }
            Op::SameU {
                slot: s,
                vertices,
                null_ptr,
            }
            | Op::SameV {
                slot: s,
                vertices,
                null_ptr,
            } => {
                let c = self.cons(*s);
                let l: Vec<u32> = vertices.iter().take(8).map(|&v| v as u32 % 300).collect();
                let ptr = if *null_ptr { null() } else { l.as_ptr() };
                let status = if matches!(op, Op::SameU { .. }) {
                    weft_constraints_same_u(c, ptr, l.len())
                } else {
                    weft_constraints_same_v(c, ptr, l.len())
                };
                let expect_ok = !c.is_null() && !*null_ptr && !l.is_empty();
                assert_eq!(ok(status, "same_u/v"), expect_ok, "{status:?}");
            }
            Op::SolverNew {
                mesh,
                constraints,
                options,
                slot: s,
            } => {
                let i = *s as usize % POOL;
                let m = self.mesh(*mesh);
                let c = self.cons(*constraints);
                let mut o = weft_solver_options_default();
                if let Some(r) = options {
                    o.method = RawMethod(r.method % 4);
                    o.max_iterations = r.max_iterations as u32 % 10;
                    o.tolerance = r.tolerance;
                    o.energy_tolerance = r.energy_tolerance;
                    o.shear_limit_deg = r.shear_limit_deg;
                    o.lscm_weighting = RawLscmWeighting(r.lscm_weighting % 3);
                    o.anderson_history = r.anderson_history as u32 % 60;
                    if let Some(k) = r.cancel_after {
                        *self.budgets[i] = k as u32 % 5;
                        o.progress = Some(cancel_after);
                        o.user_data = (&mut *self.budgets[i]) as *mut u32 as *mut c_void;
                    }
                } else {
                    o.max_iterations = 5;
                }
                let mut out: *mut weft_solver = std::ptr::dangling_mut();
                let status = weft_solver_new(m, c, &o, &mut out);
                if ok(status, "solver_new") {
                    assert_eq!(weft_mesh_validate(m), weft_status::WEFT_OK);
                    weft_solver_free(self.solvers[i]);
                    self.solvers[i] = out;
                    let nv = weft_mesh_vertex_count(m);
                    let nt = weft_mesh_triangle_count(m);
                    let mut tris = vec![0u32; 3 * nt];
                    assert!(ok(
                        weft_mesh_get_triangles(m, tris.as_mut_ptr(), nt),
                        "tris"
                    ));
                    let mut r = vec![false; nv];
                    tris.iter().for_each(|&v| r[v as usize] = true);
                    self.referenced[i] = r;
                } else {
                    assert_eq!(out, std::ptr::dangling_mut(), "out written on failure");
                }
            }
            Op::SolverFree { slot: s } => {
                if let Some(i) = slot(*s) {
                    weft_solver_free(self.solvers[i]);
                    self.solvers[i] = null_mut();
                }
            }
            Op::SetProgress {
                slot: s,
                cancel_after: k,
            } => {
                let (sv, i) = self.solver(*s);
                let status = match (k, i) {
                    (Some(k), Some(i)) => {
                        *self.budgets[i] = *k as u32 % 5;
                        let ud = (&mut *self.budgets[i]) as *mut u32 as *mut c_void;
                        weft_solver_set_progress(sv, Some(cancel_after), ud)
                    }
                    _ => weft_solver_set_progress(sv, None, null_mut()),
                };
                assert_eq!(ok(status, "set_progress"), !sv.is_null());
            }
            Op::InitLscm { slot: s } => {
                let (sv, _) = self.solver(*s);
                let status = weft_solver_init_lscm(sv);
                if !ok(status, "init_lscm") {
                    if sv.is_null() {
                        assert_eq!(status, weft_status::WEFT_ERR_NULL_ARGUMENT);
                    } else {
                        // Constraints that force a fold are refused when the injective
                        // global step is first built.
                        assert!(
                            matches!(
                                status,
                                weft_status::WEFT_ERR_SOLVE_FAILED
                                    | weft_status::WEFT_ERR_INVALID_CONSTRAINTS
                            ),
                            "init_lscm returned {status:?}"
                        );
                    }
                }
            }
            Op::SetUv {
                slot: s,
                uv,
                extra_rows,
            } => {
                let (sv, _) = self.solver(*s);
                let n = weft_solver_vertex_count(sv);
                let rows = (n as isize + (*extra_rows as isize) / 64).max(0) as usize;
                let mut buf: Vec<f64> = uv.iter().copied().take(2 * rows).collect();
                while buf.len() < 2 * rows {
                    buf.push(buf.len() as f64 * 0.25);
                }
                let before = if sv.is_null() { vec![] } else { self.uv_of(sv) };
                let status = weft_solver_set_uv(sv, buf.as_ptr(), rows);
                if !ok(status, "set_uv") {
                    if !sv.is_null() {
                        assert_eq!(
                            self.uv_of(sv)
                                .iter()
                                .map(|x| x.to_bits())
                                .collect::<Vec<_>>(),
                            before.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                            "uv changed by a refused set_uv"
                        );
                    }
                } else {
                    assert_eq!(rows, n);
                }
            }
            Op::Step {
                slot: s,
                iterations,
                report,
            } => {
                let (sv, i) = self.solver(*s);
                self.stepped(
                    sv,
                    i,
                    |sv, r| weft_solver_step(sv, *iterations as u32 % 6, r),
                    *report,
                );
            }
            Op::Flatten { slot: s, report } => {
                let (sv, i) = self.solver(*s);
                self.stepped(sv, i, |sv, r| weft_solver_flatten(sv, r), *report);
            }
            Op::GetUv {
                slot: s,
                capacity_delta,
            } => {
                let (sv, _) = self.solver(*s);
                let n = weft_solver_vertex_count(sv);
                let cap = capacity(n, *capacity_delta);
                let mut buf = vec![SENTINEL; 2 * cap];
                if !ok(weft_solver_get_uv(sv, buf.as_mut_ptr(), cap), "get_uv") {
                    assert!(buf.iter().all(|&x| x == SENTINEL));
                } else {
                    assert!(
                        buf[2 * n..].iter().all(|&x| x == SENTINEL),
                        "wrote past the uv"
                    );
                }
            }
            Op::Error { slot: s, null_out } => {
                let (sv, _) = self.solver(*s);
                let mut e = weft_error_summary::default();
                let out = if *null_out {
                    null_mut()
                } else {
                    &mut e as *mut _
                };
                let status = weft_solver_error(sv, out);
                assert_eq!(ok(status, "error"), !sv.is_null() && !*null_out);
            }
            Op::PerFace {
                slot: s,
                which,
                capacity_delta,
            } => {
                let (sv, _) = self.solver(*s);
                let n = weft_solver_triangle_count(sv);
                let cap = capacity(n, *capacity_delta);
                let good = !sv.is_null() && cap >= n;
                match which % 3 {
                    0 => {
                        let mut buf = vec![SENTINEL; cap];
                        assert_eq!(
                            ok(
                                weft_solver_face_errors(sv, buf.as_mut_ptr(), cap),
                                "face_errors"
                            ),
                            good
                        );
                        assert!(buf[n.min(cap)..].iter().all(|&x| x == SENTINEL));
                        if good {
                            assert!(buf[..n].iter().all(|x| !x.is_nan()), "NaN face error");
                        }
                    }
                    1 => {
                        let mut buf = vec![SENTINEL; cap];
                        assert_eq!(
                            ok(weft_solver_shear_angles(sv, buf.as_mut_ptr(), cap), "shear"),
                            good
                        );
                    }
                    _ => {
                        let mut buf = vec![weft_face_metrics::default(); cap];
                        assert_eq!(
                            ok(
                                weft_solver_face_metrics(sv, buf.as_mut_ptr(), cap),
                                "metrics"
                            ),
                            good
                        );
                    }
                }
            }
            Op::History {
                slot: s,
                capacity_delta,
            } => {
                let (sv, _) = self.solver(*s);
                let n = weft_solver_objective_history_length(sv);
                let cap = capacity(n, *capacity_delta);
                let mut buf = vec![SENTINEL; cap.max(1)];
                let status = weft_solver_objective_history(sv, buf.as_mut_ptr(), cap);
                assert_eq!(ok(status, "history"), !sv.is_null() && (cap >= n || n == 0));
                if status == weft_status::WEFT_OK {
                    // Non-increasing up to rounding: relative 1e-12, plus an absolute floor
                    // for perfect fits whose objective is pure rounding noise (~1e-28).
                    let floor = 1e-20 * buf[0].abs().max(1.0);
                    for w in buf[..n].windows(2) {
                        assert!(
                            w[1] <= w[0] * (1.0 + 1e-12) + floor,
                            "objective history increases: {:?}",
                            &buf[..n]
                        );
                    }
                }
            }
            Op::StatusName { raw } => {
                let p = weft_status_name(RawStatus(*raw));
                let name = CStr::from_ptr(p).to_str().unwrap();
                assert!(name.starts_with("WEFT_"));
            }
        }
    }

    unsafe fn stepped(
        &mut self,
        sv: *mut weft_solver,
        i: Option<usize>,
        call: impl FnOnce(*mut weft_solver, *mut weft_report) -> weft_status,
        with_report: bool,
    ) {
        let before = if sv.is_null() { vec![] } else { self.uv_of(sv) };
        let mut report = weft_report {
            iterations: 777,
            ..Default::default()
        };
        let rp = if with_report {
            &mut report as *mut _
        } else {
            null_mut()
        };
        let status = call(sv, rp);
        if ok(status, "step") {
            let uv = self.uv_of(sv);
            let r = &self.referenced[i.unwrap()];
            for (v, w) in uv.chunks_exact(2).enumerate() {
                assert!(
                    !r[v] || (w[0].is_finite() && w[1].is_finite()),
                    "non-finite uv at vertex {v}: {w:?}"
                );
            }
            if with_report {
                assert!(
                    !report.objective.is_nan() && report.iterations != 777,
                    "{report:?}"
                );
            }
        } else {
            assert_eq!(report.iterations, 777, "report written on failure");
            match status {
                weft_status::WEFT_ERR_NULL_ARGUMENT => assert!(sv.is_null()),
                weft_status::WEFT_ERR_CANCELLED => {}
                weft_status::WEFT_ERR_SOLVE_FAILED | weft_status::WEFT_ERR_INVALID_CONSTRAINTS => {
                    let after = self.uv_of(sv);
                    assert_eq!(
                        after.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                        before.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                        "uv changed by a failed solve"
                    );
                }
                other => panic!("step returned {other:?}: {}", last_error()),
            }
        }
    }
}

impl Drop for State {
    fn drop(&mut self) {
        unsafe {
            self.meshes.iter().for_each(|&m| weft_mesh_free(m));
            self.constraints
                .iter()
                .for_each(|&c| weft_constraints_free(c));
            self.solvers.iter().for_each(|&s| weft_solver_free(s));
        }
    }
}

fuzz_target!(|ops: Vec<Op>| {
    let mut state = State {
        meshes: [null_mut(); POOL],
        constraints: [null_mut(); POOL],
        solvers: [null_mut(); POOL],
        budgets: std::array::from_fn(|_| Box::new(0)),
        referenced: std::array::from_fn(|_| Vec::new()),
    };
    for op in ops.iter().take(64) {
        state.run(op);
    }
});
