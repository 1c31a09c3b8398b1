//! Isolines and the Chebyshev net (src/isolines.rs), through the Rust API, the C ABI and the
//! CLI: points on their level to 1e-12 and on the mesh, no branching, full coverage, exact
//! nets on planes, robustness to levels through vertices.

use std::collections::HashMap;
use weft::isolines::{self, Axis, Isoline};
use weft::{generate, Constraints, Mesh, Solver, SolverOptions};

fn flatten(mesh: &Mesh) -> Vec<[f64; 2]> {
    let mut solver = Solver::new(mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
    solver.flatten().unwrap();
    solver.uv().to_vec()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Distance of `x` to the plane of face `f` and its smallest barycentric coordinate.
fn on_face(mesh: &Mesh, f: usize, x: [f64; 3]) -> (f64, f64) {
    let t = mesh.triangles()[f];
    let p = |k: usize| mesh.positions()[t[k] as usize];
    let n = cross(sub(p(1), p(0)), sub(p(2), p(0)));
    let area2 = dot(n, n).sqrt();
    let plane = dot(sub(x, p(0)), n).abs() / area2;
    let bary: Vec<f64> = (0..3)
        .map(|k| dot(cross(sub(p((k + 1) % 3), x), sub(p((k + 2) % 3), x)), n) / (area2 * area2))
        .collect();
    (plane, bary.into_iter().fold(f64::INFINITY, f64::min))
}

fn faces_of_edges(mesh: &Mesh) -> HashMap<(u32, u32), Vec<usize>> {
    let mut map: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (f, t) in mesh.triangles().iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            map.entry((a.min(b), a.max(b))).or_default().push(f);
        }
    }
    map
}

/// Checks every point of every line: level coordinate exactly on the level (to 1e-12),
/// the 3D point on the plane of a face holding its edge and inside it; returns the worst
/// level error, plane distance and barycentric undershoot.
fn check_points(mesh: &Mesh, uv: &[[f64; 2]], lines: &[Isoline], h: f64) -> (f64, f64, f64) {
    let faces = faces_of_edges(mesh);
    let (mut level_err, mut plane_err, mut bary_min) = (0.0f64, 0.0f64, f64::INFINITY);
    for line in lines {
        let a = line.axis.index();
        assert!((line.level - line.k as f64 * h).abs() <= 1e-12 * h.max(1.0));
        for i in 0..line.len() {
            level_err = level_err.max((line.uv[i][a] - line.k as f64 * h).abs());
            let [e0, e1] = line.edges[i];
            let t = line.t[i];
            let other = (1.0 - t) * uv[e0 as usize][1 - a] + t * uv[e1 as usize][1 - a];
            assert_eq!(line.uv[i][1 - a], other);
            let f = &faces[&(e0.min(e1), e0.max(e1))];
            let (plane, bary) = on_face(mesh, f[0], line.xyz[i]);
            plane_err = plane_err.max(plane);
            bary_min = bary_min.min(bary);
        }
    }
    (level_err, plane_err, bary_min)
}

#[test]
fn u_and_v_isolines_lie_on_their_levels_and_on_the_saddle() {
    let mesh = generate::saddle(24, 2.0, 0.8);
    let uv = flatten(&mesh);
    let h = 0.1;
    for axis in [Axis::U, Axis::V] {
        let lines = isolines::isolines(&mesh, &uv, axis, h, 0.0).unwrap();
        assert!(lines.len() >= 15, "{} lines", lines.len());
        let (level_err, plane_err, bary_min) = check_points(&mesh, &uv, &lines, h);
        eprintln!(
            "saddle {axis:?}: {} lines, level error {level_err:e}, plane distance {plane_err:e}, \
             min barycentric {bary_min:e}",
            lines.len()
        );
        assert!(level_err <= 1e-12, "{level_err:e}");
        assert!(plane_err <= 1e-12, "{plane_err:e}");
        assert!(bary_min >= -1e-12, "{bary_min:e}");
    }
}

/// The edges a level crosses, computed independently: one endpoint below, one at or above,
/// with the crossing strictly inside the edge (t < 1) so that no two edges give one point.
fn crossed_edges(mesh: &Mesh, uv: &[[f64; 2]], a: usize, level: f64) -> Vec<(u32, u32)> {
    let mut out: Vec<(u32, u32)> = faces_of_edges(mesh)
        .keys()
        .copied()
        .filter(|&(p, q)| {
            let (sp, sq) = (uv[p as usize][a], uv[q as usize][a]);
            (sp >= level) != (sq >= level) && sp != level && sq != level
        })
        .collect();
    out.sort_unstable();
    out
}

#[test]
fn isolines_never_branch_and_cover_the_uv_extent() {
    let mesh = generate::hemisphere(10, 1.0);
    let uv = flatten(&mesh);
    let h = 0.07;
    let boundary = faces_of_edges(&mesh);
    for axis in [Axis::U, Axis::V] {
        let a = axis.index();
        let lines = isolines::isolines(&mesh, &uv, axis, h, 0.013).unwrap();
        let (min, max) = uv
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), w| {
                (lo.min(w[a]), hi.max(w[a]))
            });
        let expected: Vec<i64> = isolines::level_indices(min, max, h, 0.013);
        let mut got: Vec<i64> = lines.iter().map(|l| l.k).collect();
        got.dedup();
        assert_eq!(got, expected, "every level in the extent has a line");
        assert!(
            (expected[0] as f64 * h + 0.013 - min) <= h
                && (max - (*expected.last().unwrap() as f64 * h + 0.013)) < h
        );
        for &k in &expected {
            let level = k as f64 * h + 0.013;
            let at: Vec<&Isoline> = lines.iter().filter(|l| l.k == k).collect();
            let mut used: Vec<(u32, u32)> = at
                .iter()
                .flat_map(|l| l.edges.iter().map(|e| (e[0].min(e[1]), e[0].max(e[1]))))
                .collect();
            let n_used = used.len();
            used.sort_unstable();
            used.dedup();
            assert_eq!(
                used.len(),
                n_used,
                "an edge is used twice at level {k}: a branch"
            );
            for e in crossed_edges(&mesh, &uv, a, level) {
                assert!(
                    used.binary_search(&e).is_ok(),
                    "crossed edge {e:?} missing at level {k}"
                );
            }
            for l in at.iter().filter(|l| !l.closed) {
                for end in [l.edges[0], l.edges[l.len() - 1]] {
                    let faces = &boundary[&(end[0].min(end[1]), end[0].max(end[1]))];
                    let t = if end == l.edges[0] {
                        l.t[0]
                    } else {
                        l.t[l.len() - 1]
                    };
                    assert!(
                        faces.len() == 1 || t == 1.0,
                        "open line ends inside the mesh"
                    );
                }
            }
        }
    }
}

#[test]
fn levels_through_vertices_and_along_edges_give_single_lines_on_a_plane() {
    // uv = the grid, h = the cell size: every level runs through a column of vertices and
    // along the vertical edges, the worst case for the perturbation.
    let (mesh, uv) = generate::plane(8, 8, 1.0, 1.0);
    let h = 0.125;
    for axis in [Axis::U, Axis::V] {
        let lines = isolines::isolines(&mesh, &uv, axis, h, 0.0).unwrap();
        // Level 0 is the minimum (no line, by the rule "equal counts as above"); 1..=8 remain.
        let ks: Vec<i64> = lines.iter().map(|l| l.k).collect();
        assert_eq!(ks, (1..=8).collect::<Vec<_>>(), "{axis:?}");
        for l in &lines {
            assert!(!l.closed);
            assert_eq!(
                l.len(),
                9,
                "{axis:?} k = {}: one point per grid vertex",
                l.k
            );
            for (w, x) in l.uv.iter().zip(&l.xyz) {
                assert_eq!(w[axis.index()], l.k as f64 * h);
                assert_eq!([w[0], w[1], 0.0], *x);
            }
        }
    }
}

#[test]
fn net_of_a_plane_is_the_exact_grid() {
    let (mesh, uv) = generate::plane(10, 10, 1.0, 1.0);
    let h = 0.25;
    let net = isolines::net(&mesh, &uv, h, 0.0, 0.0).unwrap();
    // i, j in 1..=4 (level 0 is the minimum): 16 nodes, 3 edges along each of 4 + 4 lines.
    assert_eq!(net.xyz.len(), 16);
    assert_eq!(net.edges.len(), 24);
    for ((w, x), ij) in net.uv.iter().zip(&net.xyz).zip(&net.ij) {
        let expect = [ij[0] as f64 * h, ij[1] as f64 * h];
        assert!((w[0] - expect[0]).abs() <= 1e-12 && (w[1] - expect[1]).abs() <= 1e-12);
        assert!((x[0] - expect[0]).abs() <= 1e-12 && (x[1] - expect[1]).abs() <= 1e-12);
    }
    for e in &net.edges {
        let (a, b) = (net.ij[e[0] as usize], net.ij[e[1] as usize]);
        assert_eq!(
            (a[0] - b[0]).abs() + (a[1] - b[1]).abs(),
            1,
            "neighbours differ by one step"
        );
    }
}

#[test]
fn net_of_a_flattened_saddle_is_a_quad_net_on_the_surface() {
    let mesh = generate::saddle(24, 2.0, 0.8);
    let uv = flatten(&mesh);
    let h = 0.2;
    let net = isolines::net(&mesh, &uv, h, 0.05, 0.05).unwrap();
    let mut degree = vec![0usize; net.xyz.len()];
    let mut worst_v = 0.0f64;
    for e in &net.edges {
        degree[e[0] as usize] += 1;
        degree[e[1] as usize] += 1;
        let (a, b) = (net.ij[e[0] as usize], net.ij[e[1] as usize]);
        assert_eq!((a[0] - b[0]).abs() + (a[1] - b[1]).abs(), 1);
    }
    for (w, ij) in net.uv.iter().zip(&net.ij) {
        assert_eq!(
            w[0],
            ij[0] as f64 * h + 0.05,
            "u of a node is its level exactly"
        );
        worst_v = worst_v.max((w[1] - (ij[1] as f64 * h + 0.05)).abs());
    }
    let interior = degree.iter().filter(|&&d| d == 4).count();
    eprintln!(
        "saddle net: {} nodes ({interior} of degree 4), {} edges, worst |v - level| {worst_v:e}",
        net.xyz.len(),
        net.edges.len()
    );
    assert!(worst_v <= 1e-12);
    assert!(degree.iter().all(|&d| (1..=4).contains(&d)));
    assert!(
        interior * 2 > net.xyz.len(),
        "most nodes are interior quads"
    );
    // Edge lengths on the surface are close to h: the net is (nearly) Chebyshev.
    let mean: f64 = net
        .edges
        .iter()
        .map(|e| sub(net.xyz[e[0] as usize], net.xyz[e[1] as usize]))
        .map(|d| dot(d, d).sqrt())
        .sum::<f64>()
        / net.edges.len() as f64;
    eprintln!("saddle net: mean edge length {mean} for h = {h}");
    assert!((mean - h).abs() < 0.02 * h, "mean edge {mean}");
}

#[test]
fn bad_arguments_are_refused() {
    let (mesh, uv) = generate::plane(2, 2, 1.0, 1.0);
    for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(isolines::isolines(&mesh, &uv, Axis::U, h, 0.0).is_err());
    }
    assert!(
        isolines::isolines(&mesh, &uv, Axis::U, 1e-9, 0.0).is_err(),
        "too many levels"
    );
    assert!(isolines::isolines(&mesh, &uv[..3], Axis::U, 0.1, 0.0).is_err());
    let mut bad = uv.clone();
    bad[4][1] = f64::NAN;
    let e = isolines::isolines(&mesh, &bad, Axis::V, 0.1, 0.0).unwrap_err();
    assert_eq!(e.vertex, Some(4));
}

/// Every line, bit for bit: the isolines as a scan of every face at every level makes them
/// (each level visits only the faces it crosses, in mesh order, which must not change them).
#[test]
fn isolines_are_those_of_a_scan_of_every_face_at_every_level() {
    let saddle = generate::saddle(16, 2.0, 0.8);
    let saddle_uv = flatten(&saddle);
    let (plane, plane_uv) = generate::plane(8, 8, 1.0, 1.0);
    let mut compared = 0;
    for (mesh, uv) in [(&saddle, &saddle_uv), (&plane, &plane_uv)] {
        for h in [0.125, 0.07] {
            for offset in [0.0, 0.3 * h, -2.7 * h, 12.5] {
                for axis in [Axis::U, Axis::V] {
                    let a = axis.index();
                    let (min, max) = uv
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), w| {
                            (lo.min(w[a]), hi.max(w[a]))
                        });
                    let scan: Vec<Isoline> = isolines::level_indices(min, max, h, offset)
                        .into_iter()
                        .flat_map(|k| {
                            isolines::isolines_at(mesh, uv, axis, k as f64 * h + offset, k)
                        })
                        .collect();
                    let lines = isolines::isolines(mesh, uv, axis, h, offset).unwrap();
                    assert!(!lines.is_empty());
                    assert_eq!(lines, scan, "h {h}, offset {offset}, {axis:?}");
                    compared += lines.len();
                }
            }
        }
    }
    eprintln!("{compared} lines identical to the full scan");
}

/// The lines of u and v together (as the CLI writes them) for one offset.
fn both_axes(mesh: &Mesh, uv: &[[f64; 2]], h: f64, offset: f64) -> Vec<Isoline> {
    let mut lines = isolines::isolines(mesh, uv, Axis::U, h, offset).unwrap();
    lines.extend(isolines::isolines(mesh, uv, Axis::V, h, offset).unwrap());
    lines
}

#[test]
fn huge_offsets_give_the_lines_of_their_remainder_modulo_the_spacing() {
    let mesh = generate::saddle(16, 2.0, 0.8);
    let uv = flatten(&mesh);
    let h = 0.1;
    let at_zero = both_axes(&mesh, &uv, h, 0.0).len();
    // 1e20 first: it gave no line at all, -1e20 looped forever.
    for offset in [1e20, -1e20, 1e300, -1e300, 9.3e18 * h, -9.3e18 * h] {
        let r = offset.rem_euclid(h);
        assert_eq!(isolines::level_offset(h, offset), r);
        let lines = both_axes(&mesh, &uv, h, offset);
        assert!(
            lines.len().abs_diff(at_zero) <= 2,
            "offset {offset:e}: {} lines, {at_zero} at offset 0",
            lines.len()
        );
        assert_eq!(lines, both_axes(&mesh, &uv, h, r), "offset {offset:e}");
        for l in &lines {
            assert_eq!(l.level, l.k as f64 * h + r);
        }
    }
    // Offsets within 2^20 spacings are used as given: the labels count from them.
    let lines = isolines::isolines(&mesh, &uv, Axis::U, h, -2.7 * h).unwrap();
    assert!(lines.iter().all(|l| l.level == l.k as f64 * h - 2.7 * h));
    let net = isolines::net(&mesh, &uv, h, -1e20, 1e20).unwrap();
    let reduced = isolines::net(
        &mesh,
        &uv,
        h,
        (-1e20f64).rem_euclid(h),
        1e20f64.rem_euclid(h),
    );
    assert!(net.xyz.len() > 50);
    assert_eq!(net, reduced.unwrap());
}

#[test]
fn an_offset_plus_many_spacings_gives_the_same_lines_up_to_its_rounding() {
    let mesh = generate::saddle(16, 2.0, 0.8);
    let uv = flatten(&mesh);
    let h = 0.1;
    let base = 0.03;
    let reference = both_axes(&mesh, &uv, h, base);
    for shift in [
        (1u64 << 21) as f64,
        (1u64 << 30) as f64,
        (1u64 << 40) as f64,
    ] {
        let offset = base + shift * h;
        // The level set is only as precise as the offset's float value.
        let precision = 2.0 * (offset * f64::EPSILON);
        let lines = both_axes(&mesh, &uv, h, offset);
        assert_eq!(lines.len(), reference.len(), "shift {shift:e}");
        for (l, m) in lines.iter().zip(&reference) {
            assert_eq!(
                (l.axis, l.k, l.closed, l.len()),
                (m.axis, m.k, m.closed, m.len())
            );
            assert!(
                (l.level - m.level).abs() <= precision,
                "shift {shift:e}: level {} against {}",
                l.level,
                m.level
            );
        }
    }
}

#[test]
fn a_too_fine_spacing_is_refused_naming_the_lines_and_the_limit() {
    // A 1 m square at 1e-12: 1e12 lines, each crossing 4 of the 8 faces.
    let (mesh, uv) = generate::plane(2, 2, 1.0, 1.0);
    let e = isolines::isolines(&mesh, &uv, Axis::U, 1e-12, 0.0).unwrap_err();
    assert_eq!(e.kind, weft::ErrorKind::InvalidArgument);
    assert_eq!(
        e.message,
        "isoline spacing 1e-12 is too fine for this piece: u from 0 to 1 would make \
         1000000000000 u-isolines with about 4000000000000 segments, more than the limit of \
         10000000 segments"
    );
    // Few levels (1e5, which used to be accepted) over many faces: 2e7 segments.
    let (mesh, uv) = generate::plane(100, 100, 1.0, 1.0);
    let e = isolines::isolines(&mesh, &uv, Axis::V, 1e-5, 0.0).unwrap_err();
    assert_eq!(
        e.message,
        "isoline spacing 1e-5 is too fine for this piece: v from 0 to 1 would make 99999 \
         v-isolines with about 19999800 segments, more than the limit of 10000000 segments"
    );
    // The lines fit, their crossings do not: 2e4 lines on 8 faces, about 2e8 nodes.
    let (mesh, uv) = generate::plane(2, 2, 1.0, 1.0);
    assert!(isolines::isolines(&mesh, &uv, Axis::U, 1e-4, 0.0).is_ok());
    let e = isolines::net(&mesh, &uv, 1e-4, 0.0, 0.0).unwrap_err();
    assert_eq!(e.kind, weft::ErrorKind::InvalidArgument);
    assert!(
        e.message
            .starts_with("isoline spacing 0.0001 is too fine for a net of this piece")
            && e.message
                .ends_with("nodes, more than the limit of 10000000 nodes"),
        "{}",
        e.message
    );
    // Values too far from 0 for the spacing: levels there would not be distinct.
    let far: Vec<[f64; 2]> = uv.iter().map(|w| [w[0] * 1e-6 + 1e6, w[1]]).collect();
    let e = isolines::isolines(&mesh, &far, Axis::U, 1e-7, 0.0).unwrap_err();
    assert!(
        e.message
            .starts_with("isoline spacing 1e-7 is too fine for u values from 1000000 to")
            && e.message.ends_with("not resolved in double precision"),
        "{}",
        e.message
    );
    assert_eq!(isolines::MAX_SEGMENTS, 10_000_000);
}

#[test]
fn level_indices_of_unresolvable_values_are_empty_not_endless() {
    assert_eq!(
        isolines::level_indices(0.0, 1.0, 0.25, 0.0),
        vec![1, 2, 3, 4]
    );
    // Offsets and values beyond 2^40 spacings: levels that round to one value (this range
    // gave 9830400 indices for 6 distinct levels), an index that overflowed (and looped).
    assert!(isolines::level_indices(1e20, 1e20 + 1e5, 0.01, 1e20).is_empty());
    assert!(isolines::level_indices(0.0, 1.0, 0.01, 1e20).is_empty());
    assert!(isolines::level_indices(0.0, 1.0, 0.01, -1e20).is_empty());
    assert!(isolines::level_indices(0.0, 1.0, 0.01, f64::INFINITY).is_empty());
    assert!(isolines::level_indices(f64::NAN, 1.0, 0.01, 0.0).is_empty());
}

mod ffi {
    use super::*;
    use weft::ffi::*;

    fn mesh_handle(mesh: &Mesh) -> *mut weft_mesh {
        let p: Vec<f64> = mesh.positions().iter().flatten().copied().collect();
        let t: Vec<u32> = mesh.triangles().iter().flatten().copied().collect();
        let mut out = std::ptr::null_mut();
        let s = unsafe {
            weft_mesh_new(
                p.as_ptr(),
                mesh.vertex_count(),
                t.as_ptr(),
                mesh.triangle_count(),
                &mut out,
            )
        };
        assert_eq!(s, weft_status::WEFT_OK);
        out
    }

    #[test]
    fn c_polylines_match_the_rust_isolines() {
        let mesh = generate::saddle(12, 2.0, 0.8);
        let uv = flatten(&mesh);
        let flat: Vec<f64> = uv.iter().flatten().copied().collect();
        let m = mesh_handle(&mesh);
        let mut p = std::ptr::null_mut();
        let s = unsafe {
            weft_isolines_from_uv(m, flat.as_ptr(), uv.len(), WEFT_AXIS_BOTH, 0.2, 0.0, &mut p)
        };
        assert_eq!(s, weft_status::WEFT_OK);
        let mut rust = isolines::isolines(&mesh, &uv, Axis::U, 0.2, 0.0).unwrap();
        rust.extend(isolines::isolines(&mesh, &uv, Axis::V, 0.2, 0.0).unwrap());
        unsafe {
            assert_eq!(weft_polylines_count(p), rust.len());
            for (i, line) in rust.iter().enumerate() {
                let n = weft_polylines_length(p, i);
                assert_eq!(n, line.len());
                assert_eq!(weft_polylines_is_closed(p, i), line.closed);
                assert_eq!(weft_polylines_level(p, i), line.level);
                assert_eq!(weft_polylines_axis(p, i), line.axis.index() as u32);
                let mut buf = vec![0.0; 3 * n];
                assert_eq!(
                    weft_polylines_points_3d(p, i, buf.as_mut_ptr(), n),
                    weft_status::WEFT_OK
                );
                assert_eq!(buf, line.xyz.iter().flatten().copied().collect::<Vec<_>>());
                assert_eq!(
                    weft_polylines_points_uv(p, i, buf.as_mut_ptr(), n),
                    weft_status::WEFT_OK
                );
                assert_eq!(
                    &buf[..2 * n],
                    &line.uv.iter().flatten().copied().collect::<Vec<_>>()[..]
                );
                let short = weft_polylines_points_uv(p, i, buf.as_mut_ptr(), n - 1);
                assert_eq!(short, weft_status::WEFT_ERR_BUFFER_TOO_SMALL);
            }
            let mut buf = [0.0; 4];
            let out_of_range = weft_polylines_points_uv(p, rust.len(), buf.as_mut_ptr(), 2);
            assert_eq!(out_of_range, weft_status::WEFT_ERR_INVALID_ARGUMENT);
            assert_eq!(weft_polylines_length(p, rust.len()), 0);
            assert_eq!(weft_polylines_count(std::ptr::null()), 0);
            weft_polylines_free(p);
            weft_polylines_free(std::ptr::null_mut());
            // Outputs untouched on failure.
            let mut untouched = std::ptr::null_mut();
            let bad =
                weft_isolines_from_uv(m, flat.as_ptr(), uv.len(), 7, 0.2, 0.0, &mut untouched);
            assert_eq!(bad, weft_status::WEFT_ERR_INVALID_ARGUMENT);
            assert!(untouched.is_null());
            let bad = weft_isolines_from_uv(
                m,
                flat.as_ptr(),
                uv.len(),
                WEFT_AXIS_U,
                0.0,
                0.0,
                &mut untouched,
            );
            assert_eq!(bad, weft_status::WEFT_ERR_INVALID_ARGUMENT);
            assert!(untouched.is_null());
            weft_mesh_free(m);
        }
    }

    fn last_error() -> String {
        let p = weft_last_error_message();
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_string_lossy()
            .into_owned()
    }

    #[test]
    fn c_isolines_and_nets_with_huge_offsets_are_those_of_the_remainder() {
        let mesh = generate::saddle(12, 2.0, 0.8);
        let uv = flatten(&mesh);
        let flat: Vec<f64> = uv.iter().flatten().copied().collect();
        let m = mesh_handle(&mesh);
        let h = 0.1;
        // 1e20 first: it gave no line, -1e20 looped forever.
        for offset in [1e20f64, -1e20] {
            let r = offset.rem_euclid(h);
            let rust = super::both_axes(&mesh, &uv, h, r);
            unsafe {
                let mut p = std::ptr::null_mut();
                let s = weft_isolines_from_uv(
                    m,
                    flat.as_ptr(),
                    uv.len(),
                    WEFT_AXIS_BOTH,
                    h,
                    offset,
                    &mut p,
                );
                assert_eq!(s, weft_status::WEFT_OK, "{}", last_error());
                assert!(rust.len() > 20);
                assert_eq!(weft_polylines_count(p), rust.len(), "offset {offset:e}");
                for (i, line) in rust.iter().enumerate() {
                    assert_eq!(weft_polylines_level(p, i), line.level);
                    assert_eq!(weft_polylines_length(p, i), line.len());
                }
                weft_polylines_free(p);
                let rust_net = isolines::net(&mesh, &uv, h, r, (-offset).rem_euclid(h)).unwrap();
                let mut net = std::ptr::null_mut();
                let s = weft_net_from_uv(m, flat.as_ptr(), uv.len(), h, offset, -offset, &mut net);
                assert_eq!(s, weft_status::WEFT_OK, "{}", last_error());
                let n = weft_net_node_count(net);
                assert!(n > 20);
                assert_eq!(n, rust_net.xyz.len());
                let mut ij = vec![0i64; 2 * n];
                assert_eq!(
                    weft_net_node_labels(net, ij.as_mut_ptr(), n),
                    weft_status::WEFT_OK
                );
                assert_eq!(
                    ij,
                    rust_net.ij.iter().flatten().copied().collect::<Vec<_>>()
                );
                weft_net_free(net);
            }
        }
        unsafe { weft_mesh_free(m) };
    }

    #[test]
    fn c_isolines_and_nets_refuse_a_too_fine_spacing_with_the_message() {
        let (mesh, uv) = generate::plane(2, 2, 1.0, 1.0);
        let flat: Vec<f64> = uv.iter().flatten().copied().collect();
        let m = mesh_handle(&mesh);
        unsafe {
            let mut p = std::ptr::null_mut();
            let s =
                weft_isolines_from_uv(m, flat.as_ptr(), uv.len(), WEFT_AXIS_V, 1e-12, 0.0, &mut p);
            assert_eq!(s, weft_status::WEFT_ERR_INVALID_ARGUMENT);
            assert!(p.is_null());
            let message = last_error();
            assert!(
                message.starts_with("isoline spacing 1e-12 is too fine for this piece: v from")
                    && message.ends_with("more than the limit of 10000000 segments"),
                "{message}"
            );
            let mut net = std::ptr::null_mut();
            let s = weft_net_from_uv(m, flat.as_ptr(), uv.len(), 1e-4, 0.0, 0.0, &mut net);
            assert_eq!(s, weft_status::WEFT_ERR_INVALID_ARGUMENT);
            assert!(net.is_null());
            assert!(
                last_error().ends_with("more than the limit of 10000000 nodes"),
                "{}",
                last_error()
            );
            for (spacing, offset) in [(f64::NAN, 0.0), (-0.1, 0.0), (0.1, f64::INFINITY)] {
                let s =
                    weft_net_from_uv(m, flat.as_ptr(), uv.len(), spacing, offset, 0.0, &mut net);
                assert_eq!(s, weft_status::WEFT_ERR_INVALID_ARGUMENT);
                assert!(net.is_null());
            }
            weft_mesh_free(m);
        }
    }

    #[test]
    fn c_net_from_a_solver_matches_the_rust_net() {
        let mesh = generate::saddle(12, 2.0, 0.8);
        let m = mesh_handle(&mesh);
        unsafe {
            let mut solver = std::ptr::null_mut();
            assert_eq!(
                weft_solver_new(m, std::ptr::null(), std::ptr::null(), &mut solver),
                weft_status::WEFT_OK
            );
            assert_eq!(
                weft_solver_flatten(solver, std::ptr::null_mut()),
                weft_status::WEFT_OK
            );
            let mut uv = vec![0.0; 2 * mesh.vertex_count()];
            weft_solver_get_uv(solver, uv.as_mut_ptr(), mesh.vertex_count());
            let rows: Vec<[f64; 2]> = uv.chunks_exact(2).map(|r| [r[0], r[1]]).collect();
            let rust = isolines::net(&mesh, &rows, 0.25, 0.1, 0.0).unwrap();
            let mut net = std::ptr::null_mut();
            assert_eq!(
                weft_net_from_solver(solver, 0.25, 0.1, 0.0, &mut net),
                weft_status::WEFT_OK
            );
            let (n, e) = (weft_net_node_count(net), weft_net_edge_count(net));
            assert_eq!((n, e), (rust.xyz.len(), rust.edges.len()));
            assert!(n > 20);
            let mut xyz = vec![0.0; 3 * n];
            assert_eq!(
                weft_net_nodes_3d(net, xyz.as_mut_ptr(), n),
                weft_status::WEFT_OK
            );
            assert_eq!(xyz, rust.xyz.iter().flatten().copied().collect::<Vec<_>>());
            let mut ij = vec![0i64; 2 * n];
            assert_eq!(
                weft_net_node_labels(net, ij.as_mut_ptr(), n),
                weft_status::WEFT_OK
            );
            assert_eq!(ij, rust.ij.iter().flatten().copied().collect::<Vec<_>>());
            let mut edges = vec![0u32; 2 * e];
            assert_eq!(
                weft_net_edges(net, edges.as_mut_ptr(), e),
                weft_status::WEFT_OK
            );
            assert_eq!(
                edges,
                rust.edges.iter().flatten().copied().collect::<Vec<_>>()
            );
            assert_eq!(
                weft_net_edges(net, edges.as_mut_ptr(), e - 1),
                weft_status::WEFT_ERR_BUFFER_TOO_SMALL
            );
            let mut w = vec![0.0; 2 * n];
            assert_eq!(
                weft_net_nodes_uv(net, w.as_mut_ptr(), n),
                weft_status::WEFT_OK
            );
            weft_net_free(net);
            weft_net_free(std::ptr::null_mut());
            // A NULL solver is refused and the output stays untouched.
            let mut untouched = std::ptr::null_mut();
            let s =
                weft_isolines_from_solver(std::ptr::null(), WEFT_AXIS_U, 0.2, 0.0, &mut untouched);
            assert_eq!(s, weft_status::WEFT_ERR_NULL_ARGUMENT);
            assert!(untouched.is_null());
            weft_solver_free(solver);
            weft_mesh_free(m);
        }
    }
}

#[test]
fn cli_isolines_writes_obj_polylines_and_the_net() {
    let dir = std::env::temp_dir().join(format!("weft-isolines-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (mesh, uv) = generate::plane(4, 4, 1.0, 1.0);
    let flat = dir.join("flat.obj");
    weft::io::write_obj(&flat, &mesh, &uv).unwrap();
    let exe = env!("CARGO_BIN_EXE_weft");
    let out = dir.join("iso.obj");
    let run = |args: &[&str]| {
        let o = std::process::Command::new(exe).args(args).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    run(&[
        "isolines",
        flat.to_str().unwrap(),
        "--spacing",
        "0.5",
        "-o",
        out.to_str().unwrap(),
        "-q",
    ]);
    let text = std::fs::read_to_string(&out).unwrap();
    // u = 0.5, 1 and v = 0.5, 1: 4 lines of 5 points each.
    assert_eq!(text.lines().filter(|l| l.starts_with("l ")).count(), 4);
    assert_eq!(text.lines().filter(|l| l.starts_with("v ")).count(), 20);
    assert!(text.contains("\ng u\n") && text.contains("\ng v\n"));
    run(&[
        "isolines",
        flat.to_str().unwrap(),
        "--spacing",
        "0.5",
        "--offset",
        "0.25",
        "--net",
        "-o",
        out.to_str().unwrap(),
        "-q",
    ]);
    let text = std::fs::read_to_string(&out).unwrap();
    // Levels 0.25, 0.75: 4 nodes, 4 edges.
    assert_eq!(text.lines().filter(|l| l.starts_with("v ")).count(), 4);
    assert_eq!(text.lines().filter(|l| l.starts_with("l ")).count(), 4);
    let o = std::process::Command::new(exe)
        .args([
            "isolines",
            flat.to_str().unwrap(),
            "--spacing",
            "0",
            "-o",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}

/// Runs `weft ARGS`, killing it (and failing) when it has not finished within two minutes:
/// a hang must fail the test, not stall the run.
fn weft_within_deadline(args: &[&str]) -> std::process::Output {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_weft"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while child.try_wait().unwrap().is_none() {
        if std::time::Instant::now() > deadline {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("weft {} did not finish", args.join(" "));
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn cli_isolines_with_huge_offsets_finish_with_the_lines_of_offset_zero() {
    let dir = std::env::temp_dir().join(format!("weft-isolines-huge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (mesh, uv) = generate::plane(10, 10, 1.0, 1.0);
    let flat = dir.join("flat.obj");
    weft::io::write_obj(&flat, &mesh, &uv).unwrap();
    let out = dir.join("iso.obj");
    let (flat, out_s) = (flat.to_str().unwrap(), out.to_str().unwrap());
    let count = |offset: &str, net: bool| {
        let mut args = vec!["isolines", flat, "--spacing", "0.1", "--offset", offset];
        args.extend(["-o", out_s, "-q"]);
        if net {
            args.push("--net");
        }
        let o = weft_within_deadline(&args);
        assert_eq!(
            o.status.code(),
            Some(0),
            "--offset {offset}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let text = std::fs::read_to_string(&out).unwrap();
        let kind = if net { "v " } else { "l " };
        text.lines().filter(|l| l.starts_with(kind)).count()
    };
    // Levels 0.1 … 1 of u and v: 20 lines, 100 net nodes.
    assert_eq!(count("0", false), 20);
    assert_eq!(count("0", true), 100);
    for offset in ["-1e20", "1e20", "-1e300"] {
        // Another phase: one level more or less at either end of each axis.
        let lines = count(offset, false);
        assert!(lines.abs_diff(20) <= 2, "--offset {offset}: {lines} lines");
        let nodes = count(offset, true);
        assert!(
            nodes.abs_diff(100) <= 21,
            "--offset {offset}: {nodes} nodes"
        );
    }
    let o = weft_within_deadline(&["isolines", flat, "--spacing", "1e-12", "-o", out_s]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("isoline spacing 1e-12 is too fine for this piece: u from 0 to 1")
            && stderr.contains("more than the limit of 10000000 segments"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
