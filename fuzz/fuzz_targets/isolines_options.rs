//! Isoline and net options (spacing, offset, offset_v, axis) and small uv meshes through
//! `isolines::isolines`, `isolines::net` and their C functions `weft_isolines_from_uv`,
//! `weft_net_from_uv`. Never a panic, hang or huge allocation; a refusal is
//! `InvalidArgument` with a message naming the vertex it carries, and the C functions
//! refuse exactly what Rust refuses, leaving `*out` untouched. A success keeps the
//! promises of the docs:
//! - every line has ≥ 2 points (a closed one ≥ 3), one edge and parameter t ∈ [0, 1] per
//!   point, its level coordinate exactly `level`, and `level == k·h + level_offset(h, c)`;
//! - a huge offset gives exactly the lines of its reduced offset;
//! - the net's edges join existing nodes whose labels differ by at most one step along the
//!   line's other coordinate;
//! - the C results are the Rust ones.
//!
//! Work: options whose lines or nodes certainly exceed the limit (10⁷) must be refused; those
//! between 2·10³ and certainly-refused are skipped (legal, but too slow to fuzz).
#![no_main]

#[path = "common.rs"]
mod common;

use arbitrary::Arbitrary;
use common::{build, names_elements, MeshSpec};
use libfuzzer_sys::fuzz_target;
use std::ptr::null_mut;
use weft::ffi::*;
use weft::isolines::{self, level_offset, Axis, Isoline, MAX_SEGMENTS};
use weft::{ErrorKind, Mesh};

#[derive(Arbitrary, Debug)]
enum UvSpec {
    /// uv = (x, y) of the positions, times 2^scale, plus shift.
    FromPositions { scale: i8, shift: [f64; 2] },
    /// Rows cycled over the vertices.
    Raw(Vec<[f64; 2]>),
}

#[derive(Arbitrary, Debug)]
enum Spacing {
    /// (1 + m/256)·2^(e mod 9 − 5): 1/32 … 16, against pieces of up to 12 units.
    Useful {
        m: u8,
        e: u8,
    },
    Raw(f64),
}

#[derive(Arbitrary, Debug)]
enum Offset {
    /// (turns + phase/256)·h: ordinary when turns is small, huge otherwise.
    Turns {
        turns: i64,
        phase: u8,
    },
    /// ±10^e (e ≤ 310: beyond f64's range gives infinities).
    Power {
        e: u16,
        negative: bool,
    },
    Raw(f64),
}

#[derive(Arbitrary, Debug)]
struct Input {
    mesh: MeshSpec,
    uv: UvSpec,
    spacing: Spacing,
    offset: Offset,
    offset_v: Option<Offset>,
    axis: u8,
    /// Rows passed to the C functions beyond (or short of) the vertex count.
    extra_rows: i8,
}

fn spacing(s: &Spacing) -> f64 {
    match *s {
        Spacing::Useful { m, e } => (1.0 + m as f64 / 256.0) * 2f64.powi(e as i32 % 9 - 5),
        Spacing::Raw(x) => x,
    }
}

fn offset(o: &Offset, h: f64) -> f64 {
    match *o {
        Offset::Turns { turns, phase } => (turns as f64 + phase as f64 / 256.0) * h,
        Offset::Power { e, negative } => {
            let x = 10f64.powi((e % 311) as i32);
            if negative {
                -x
            } else {
                x
            }
        }
        Offset::Raw(x) => x,
    }
}

fn uv_of(spec: &UvSpec, positions: &[[f64; 3]]) -> Vec<[f64; 2]> {
    match spec {
        UvSpec::FromPositions { scale, shift } => {
            let s = 2f64.powi(*scale as i32 % 64);
            positions
                .iter()
                .map(|p| [p[0] * s + shift[0], p[1] * s + shift[1]])
                .collect()
        }
        UvSpec::Raw(rows) if rows.is_empty() => vec![[0.0, 0.0]; positions.len()],
        UvSpec::Raw(rows) => (0..positions.len()).map(|i| rows[i % rows.len()]).collect(),
    }
}

/// Bounds on the library's work estimate for one axis: (lower, upper) segments, summed over
/// faces from the range r of each, r/h − 1 ≤ levels ≤ r/h + 1.
fn segment_bounds(mesh: &Mesh, uv: &[[f64; 2]], a: usize, h: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (0.0, 0.0);
    for t in mesh.triangles() {
        let s = t.map(|v| uv[v as usize][a]);
        let r = (s[0].max(s[1]).max(s[2]) - s[0].min(s[1]).min(s[2])) / h;
        lo += (r - 1.0).max(0.0);
        hi += r + 1.0;
    }
    (lo, hi)
}

/// The same for the net's nodes: Σ levels_u · levels_v.
fn node_bounds(mesh: &Mesh, uv: &[[f64; 2]], h: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (0.0, 0.0);
    for t in mesh.triangles() {
        let r = |a: usize| {
            let s = t.map(|v| uv[v as usize][a]);
            (s[0].max(s[1]).max(s[2]) - s[0].min(s[1]).min(s[2])) / h
        };
        let (ru, rv) = (r(0), r(1));
        lo += (ru - 1.0).max(0.0) * (rv - 1.0).max(0.0);
        hi += (ru + 1.0) * (rv + 1.0);
    }
    (lo, hi)
}

const FUZZ_WORK: f64 = 2e3;

/// What to do with options whose work is within `(lo, hi)`: run, skip, or expect a refusal.
#[derive(PartialEq)]
enum Plan {
    Run,
    Skip,
    Refused,
}

fn plan((lo, hi): (f64, f64)) -> Plan {
    if lo > 2.0 * MAX_SEGMENTS as f64 {
        Plan::Refused
    } else if hi <= FUZZ_WORK {
        Plan::Run
    } else {
        // Also NaN bounds (infinite values cannot occur: uv is checked finite first, but
        // a range can overflow to infinity): the library decides, the fuzzer skips.
        Plan::Skip
    }
}

fn check_refusal(e: &weft::Error, what: &str) {
    assert_eq!(e.kind, ErrorKind::InvalidArgument, "{what}: {e:?}");
    assert!(!e.message.is_empty());
    assert!(
        names_elements(&e.message, e.vertex, e.face),
        "{what}: {e:?}"
    );
}

fn check_lines(mesh: &Mesh, lines: &[Isoline], axis: Axis, h: f64, c: f64) {
    let nv = mesh.vertex_count() as u32;
    let reduced = level_offset(h, c);
    assert!(lines.len() <= MAX_SEGMENTS);
    for l in lines {
        assert_eq!(l.axis, axis);
        assert_eq!(l.level, l.k as f64 * h + reduced, "level of k = {}", l.k);
        let n = l.len();
        assert!(
            n >= if l.closed { 3 } else { 2 },
            "{n} points, closed {}",
            l.closed
        );
        assert_eq!((l.xyz.len(), l.edges.len(), l.t.len()), (n, n, n));
        for i in 0..n {
            assert_eq!(l.uv[i][axis.index()], l.level, "point off its level");
            assert!(l.edges[i].iter().all(|&v| v < nv));
            assert!((0.0..=1.0).contains(&l.t[i]), "t = {}", l.t[i]);
            assert!(l.xyz[i].iter().chain(&l.uv[i]).all(|x| x.is_finite()));
        }
    }
}

/// The C functions on the same input: `expected` is the Rust answer for the axes asked.
unsafe fn c_isolines(
    m: *mut weft_mesh,
    uv: &[f64],
    rows: usize,
    axis: u32,
    h: f64,
    c: f64,
    expected: Option<&[Isoline]>,
) {
    let mut out = null_mut();
    let status = unsafe { weft_isolines_from_uv(m, uv.as_ptr(), rows, axis, h, c, &mut out) };
    assert_ne!(status, weft_status::WEFT_ERR_PANIC);
    match expected {
        Some(lines) => {
            assert_eq!(status, weft_status::WEFT_OK);
            unsafe {
                assert_eq!(weft_polylines_count(out), lines.len());
                for (i, l) in lines.iter().enumerate() {
                    assert_eq!(weft_polylines_level(out, i).to_bits(), l.level.to_bits());
                    assert_eq!(weft_polylines_length(out, i), l.len());
                    assert_eq!(weft_polylines_is_closed(out, i), l.closed);
                }
                weft_polylines_free(out);
            }
        }
        None => {
            assert_eq!(status, weft_status::WEFT_ERR_INVALID_ARGUMENT);
            assert!(out.is_null(), "out written on failure");
        }
    }
}

fuzz_target!(|input: Input| {
    let (positions, triangles) = build(&input.mesh);
    let Ok(mesh) = Mesh::new(positions, triangles) else {
        return;
    };
    let uv = uv_of(&input.uv, mesh.positions());
    let h = spacing(&input.spacing);
    let cu = offset(&input.offset, h);
    let cv = input.offset_v.as_ref().map_or(cu, |o| offset(o, h));
    let bad_spacing = !(h > 0.0 && h.is_finite());
    let bad_options = bad_spacing || !(cu.is_finite() && cv.is_finite());
    let bad_uv = mesh
        .triangles()
        .iter()
        .flatten()
        .any(|&v| !uv[v as usize].iter().all(|x| x.is_finite()));

    let nv = mesh.vertex_count();
    let p: Vec<f64> = mesh.positions().iter().flatten().copied().collect();
    let t: Vec<u32> = mesh.triangles().iter().flatten().copied().collect();
    let mut m = null_mut();
    let status =
        unsafe { weft_mesh_new(p.as_ptr(), nv, t.as_ptr(), mesh.triangle_count(), &mut m) };
    assert_eq!(status, weft_status::WEFT_OK);
    let rows = (nv as isize + input.extra_rows as isize / 16).max(0) as usize;
    // At least `rows` rows readable: the C side reads exactly what it is told.
    let mut flat: Vec<f64> = uv.iter().flatten().copied().collect();
    flat.resize(2 * rows.max(nv), 0.5);

    // Per axis: None when skipped, else the Rust answer (None inside for a refusal).
    let mut rust_lines: Vec<Option<Option<Vec<Isoline>>>> = Vec::new();
    for (axis, c) in [(Axis::U, cu), (Axis::V, cv)] {
        let bad_options = bad_spacing || !c.is_finite();
        let work = if bad_options || bad_uv {
            Plan::Run
        } else {
            plan(segment_bounds(&mesh, &uv, axis.index(), h))
        };
        if work == Plan::Skip {
            rust_lines.push(None);
            continue;
        }
        let result = isolines::isolines(&mesh, &uv, axis, h, c);
        match &result {
            Ok(lines) => {
                assert!(!bad_options && !bad_uv, "bad input accepted");
                assert!(work == Plan::Run, "more than the limit accepted");
                check_lines(&mesh, lines, axis, h, c);
                let reduced = level_offset(h, c);
                if reduced != c {
                    let again = isolines::isolines(&mesh, &uv, axis, h, reduced).unwrap();
                    assert_eq!(
                        lines, &again,
                        "offset {c:e} against its reduction {reduced}"
                    );
                }
            }
            Err(e) => check_refusal(e, "isolines"),
        }
        let lines = result.ok();
        let a = [WEFT_AXIS_U, WEFT_AXIS_V][axis.index()];
        let expected = lines.as_deref().filter(|_| rows == nv);
        unsafe { c_isolines(m, &flat, rows, a, h, c, expected) };
        rust_lines.push(Some(lines));
    }
    // Both axes in one call (one offset for both).
    if cu == cv {
        if let [Some(u), Some(v)] = &rust_lines[..] {
            let both: Option<Vec<Isoline>> = match (u, v) {
                (Some(u), Some(v)) => Some(u.iter().chain(v).cloned().collect()),
                _ => None,
            };
            let expected = both.as_deref().filter(|_| rows == nv);
            unsafe { c_isolines(m, &flat, rows, WEFT_AXIS_BOTH, h, cu, expected) };
        }
    }
    // An axis that does not exist.
    unsafe { c_isolines(m, &flat, rows, 3 + input.axis as u32, h, cu, None) };

    let work = if bad_options || bad_uv {
        Plan::Run
    } else {
        let (su, sv) = (
            segment_bounds(&mesh, &uv, 0, h),
            segment_bounds(&mesh, &uv, 1, h),
        );
        let nodes = node_bounds(&mesh, &uv, h);
        match [plan(su), plan(sv), plan(nodes)] {
            p if p.contains(&Plan::Refused) => Plan::Refused,
            p if p.contains(&Plan::Skip) => Plan::Skip,
            _ => Plan::Run,
        }
    };
    if work != Plan::Skip {
        let result = isolines::net(&mesh, &uv, h, cu, cv);
        match &result {
            Ok(net) => {
                assert!(!bad_options && !bad_uv && work == Plan::Run);
                let n = net.xyz.len();
                assert_eq!((net.uv.len(), net.ij.len()), (n, n));
                assert!(n <= MAX_SEGMENTS);
                for e in &net.edges {
                    assert!(e.iter().all(|&i| (i as usize) < n) && e[0] != e[1]);
                    let (a, b) = (net.ij[e[0] as usize], net.ij[e[1] as usize]);
                    let (di, dj) = ((a[0] - b[0]).abs(), (a[1] - b[1]).abs());
                    assert!(di.min(dj) == 0 && di.max(dj) <= 1, "edge {a:?}-{b:?}");
                }
                assert!(net
                    .xyz
                    .iter()
                    .flatten()
                    .chain(net.uv.iter().flatten())
                    .all(|x| x.is_finite()));
            }
            Err(e) => check_refusal(e, "net"),
        }
        let mut out = null_mut();
        let status = unsafe { weft_net_from_uv(m, flat.as_ptr(), rows, h, cu, cv, &mut out) };
        assert_ne!(status, weft_status::WEFT_ERR_PANIC);
        match (&result, rows == nv) {
            (Ok(net), true) => {
                assert_eq!(status, weft_status::WEFT_OK);
                unsafe {
                    assert_eq!(weft_net_node_count(out), net.xyz.len());
                    assert_eq!(weft_net_edge_count(out), net.edges.len());
                    weft_net_free(out);
                }
            }
            _ => {
                assert_eq!(status, weft_status::WEFT_ERR_INVALID_ARGUMENT);
                assert!(out.is_null());
            }
        }
    }
    unsafe { weft_mesh_free(m) };
});
