//! A catalogue of generated garments solved with `GarmentOptions::default()`, the way the
//! garment-CAD programs and cutting rooms of issue 22 run them, each asserted against the
//! issue's targets: every seam within 0.1 %, every piece within 3× its own separate
//! error, the warp within 1° of the grain, no folds, no outline self-crossing, finite uv,
//! a non-increasing objective. Then one garment through `weft garment --json` (report
//! fields, sheet layout, notches), and the bad or unusual inputs a CAD program may send.
//!
//! The garments (generators in `weft::generate`): a bodice whose front and back have
//! different resolutions (the two sides of a seam have different vertex counts); a
//! princess bodice (a front with a bust dart, a seam joining two parts of one piece, and a
//! back in two pieces joined by a curved seam; pieces with and without grain, grain_at,
//! shrinkage); a four-gore skirt on jittered triangulations with matched points; a set-in
//! sleeve (a curved armhole seam between pieces of different resolutions, both pieces sewn
//! to themselves at the underarm); a square cut along the mesh diagonals, once straight
//! along the diagonal edges and once as a zig-zag staircase with matched points.
//!
//! Numbers: docs/notes/2026-12-24-garment-catalogue.md.

use crate::cli_common::*;
use crate::temp_dir::TempDir;
use std::f64::consts::PI;
use weft::constraints::Grain;
use weft::garment::{Garment, GarmentOptions, GarmentSolution, EXACT_PIECE};
use weft::generate::{self, grid_index};
use weft::Mesh;

/// The bound on a piece's joint error_avg against its own separate flattening's.
const PIECE_RATIO: f64 = 3.0;
/// The bound on a seam's relative length difference.
const SEAM: f64 = 1e-3;
/// The bound on the warp's angle to the grain, degrees.
const GRAIN_DEG: f64 = 1.0;

fn warp() -> Option<Grain> {
    Some(Grain {
        direction: [0.0, 1.0, 0.0],
        at_vertex: None,
    })
}

fn warp_at(v: u32) -> Option<Grain> {
    Some(Grain {
        direction: [0.0, 1.0, 0.0],
        at_vertex: Some(v),
    })
}

fn column(nx: usize, ny: usize, i: usize) -> Vec<u32> {
    (0..=ny).map(|j| grid_index(nx, i, j)).collect()
}

fn row(nx: usize, j: usize) -> Vec<u32> {
    (0..=nx).map(|i| grid_index(nx, i, j)).collect()
}

/// A bodice cut at both side seams, the front (with the bust) at 20 × 30 cells and the back
/// at 12 × 18: each side seam joins 31 vertices to 19.
fn mixed_resolution() -> Garment {
    let cuts: [&dyn Fn(f64) -> f64; 2] = [&|_| -0.5 * PI, &|_| 0.5 * PI];
    let sizes = [[20, 30], [12, 18]];
    let panels = generate::torso_panels(&cuts, &sizes, true);
    let mut g = Garment::new();
    for (mesh, name) in panels.into_iter().zip(["front", "back"]) {
        g.add_piece(name, mesh, warp());
    }
    g.add_seam((0, &column(20, 30, 20)), (1, &column(12, 18, 0)), false);
    g.add_seam((1, &column(12, 18, 12)), (0, &column(20, 30, 0)), false);
    g.seams[0].name = "right side".into();
    g.seams[1].name = "left side".into();
    g
}

/// The princess bodice's front dart: column 10 of 16 (φ ≈ 0.39, under the bust apex) from
/// the waist up to row 14 of 24 (y = 0.35).
const DART: (usize, usize) = (10, 14);

/// A bodice in three pieces: the front (bust bulges, 16 × 24) with a dart sewn to itself
/// (see [`DART`]) and no grain (the catalogue's piece without one; the same front with a
/// grain is `darted_front_flattens_from_the_grain_as_well_as_without`); the back in two pieces
/// (10 × 24 each) joined at the centre back by a curved seam that bows out by 0.3 rad at
/// mid-height, the right one without grain, the left one with grain_at an interior vertex. Shrinkage 3 % warp / 1.5 % weft for the
/// garment, 5 / 2 % for the left back.
fn princess_bodice() -> Garment {
    let centre_back = |t: f64| PI + 0.3 * (PI * t).sin();
    let cuts: [&dyn Fn(f64) -> f64; 3] = [&|_| -0.5 * PI, &|_| 0.5 * PI, &centre_back];
    let sizes = [[16, 24], [10, 24], [10, 24]];
    let mut panels = generate::torso_panels(&cuts, &sizes, true);
    let (front, legs) = generate::dart(&panels[0], 16, 24, DART.0, DART.1);
    panels[0] = front;
    let mut g = Garment::new();
    let grains = [None, None, warp_at(grid_index(10, 4, 12))];
    for ((mesh, name), grain) in panels
        .into_iter()
        .zip(["front", "back_right", "back_left"])
        .zip(grains)
    {
        g.add_piece(name, mesh, grain);
    }
    g.add_seam((0, &column(16, 24, 16)), (1, &column(10, 24, 0)), false);
    g.add_seam((1, &column(10, 24, 10)), (2, &column(10, 24, 0)), false);
    g.add_seam((2, &column(10, 24, 10)), (0, &column(16, 24, 0)), false);
    g.add_seam((0, &legs[0]), (0, &legs[1]), false);
    for (s, name) in g
        .seams
        .iter_mut()
        .zip(["right side", "centre back", "left side", "dart"])
    {
        s.name = name.into();
    }
    g.shrinkage = [3.0, 1.5];
    g.pieces[2].shrinkage = Some([5.0, 2.0]);
    g
}

/// Four gores of 16 × 28 cells on jittered triangulations (0.3 cells): two with the warp
/// as grain, one with grain_at an interior vertex, one without; the seams at the centre
/// front and back with matched points.
fn skirt() -> Garment {
    let (nx, ny) = (16, 28);
    let gores = generate::skirt_gores(4, nx, ny, 0.3, 11);
    let mut g = Garment::new();
    let grains = [warp(), warp(), warp_at(grid_index(nx, 5, 20)), None];
    for (k, (mesh, grain)) in gores.into_iter().zip(grains).enumerate() {
        g.add_piece(&format!("gore{k}"), mesh, grain);
    }
    for k in 0..4 {
        let s = g.add_seam(
            (k, &column(nx, ny, nx)),
            ((k + 1) % 4, &column(nx, ny, 0)),
            k % 2 == 1,
        );
        g.seams[s].name = format!("gore{k}-gore{}", (k + 1) % 4);
    }
    g
}

/// A set-in sleeve: the sleeve (24 × 30) and its cap (20 × 10), joined by the curved
/// armhole seam (25 vertices against 21), each sewn to itself at the underarm.
fn set_in_sleeve() -> Garment {
    let [sleeve, cap] = generate::set_in_sleeve([24, 30], [20, 10]);
    let mut g = Garment::new();
    g.add_piece("sleeve", sleeve, warp());
    g.add_piece("cap", cap, warp());
    g.add_seam((0, &column(24, 30, 0)), (0, &column(24, 30, 24)), false);
    g.add_seam((1, &column(20, 10, 0)), (1, &column(20, 10, 20)), false);
    g.add_seam((0, &row(24, 30)), (1, &row(20, 0)), false);
    for (s, name) in g
        .seams
        .iter_mut()
        .zip(["underarm", "cap underarm", "armhole"])
    {
        s.name = name.into();
    }
    g
}

/// A doubly curved square (24 × 24, jittered 0.25 cells) in two halves along the
/// anti-diagonal: `staircase` false along the cells' diagonal edges, one half with grain;
/// true along a zig-zag of grid edges, with matched points, neither half with grain.
fn diagonal(staircase: bool) -> Garment {
    let (pieces, seams) = generate::diagonal_halves(24, staircase, 0.25, 7);
    assert_eq!(seams.len(), 1, "one cut");
    let mut g = Garment::new();
    let grain = if staircase { None } else { warp() };
    for (k, mesh) in pieces.into_iter().enumerate() {
        g.add_piece(&format!("half{k}"), mesh, if k == 0 { grain } else { None });
    }
    let s = &seams[0];
    g.add_seam(
        (s.pieces[0], &s.paths[0]),
        (s.pieces[1], &s.paths[1]),
        staircase,
    );
    g
}

/// The largest relative difference between the two sides of a seam in the pieces'
/// separate flattenings (how much the joint solve had to do).
fn separate_mismatch(g: &Garment, s: &GarmentSolution) -> f64 {
    super::garment::separate_mismatch(s, g)
}

/// A piece's joint error_avg over its reference: its own separate error_avg, floored at
/// [`EXACT_PIECE`] times the garment's largest separate error_avg — the reference the
/// Newton polish works towards (`GarmentOptions::piece_error_ratio`). The floor is needed
/// because a piece that is exact to rounding on its own (a developable gore: 1e-30) cannot
/// stay within 3× of its rounding error once sewn to a piece that is not: the seams'
/// compromise is a finite strain, and any finite strain is infinitely many times zero. The
/// floor is a thousandth of the worst piece, so it only applies to such pieces.
fn piece_ratio(s: &GarmentSolution, k: usize) -> f64 {
    let largest = s
        .pieces
        .iter()
        .map(|p| p.separate_error.error_avg)
        .fold(0.0, f64::max);
    let p = &s.pieces[k];
    p.error.error_avg / p.separate_error.error_avg.max(EXACT_PIECE * largest)
}

/// Solves `g` with the defaults, prints its numbers (the note's table) and asserts the
/// issue's targets.
fn solve_and_check(name: &str, g: &Garment) -> GarmentSolution {
    let clock = std::time::Instant::now();
    let s = g.solve(&GarmentOptions::default()).expect("solve");
    let seconds = clock.elapsed().as_secs_f64();
    let faces: Vec<usize> = g.pieces.iter().map(|p| p.mesh.triangle_count()).collect();
    println!(
        "{name}: faces {faces:?}, {} + {} newton steps (converged {}), {seconds:.2} s \
         ({:.2} separate + {:.2} joint); seams separate {:.3e} -> joint {:.3e}",
        s.iterations,
        s.newton_iterations,
        s.converged,
        s.seconds_separate,
        s.seconds_joint,
        separate_mismatch(g, &s),
        s.max_seam_mismatch
    );
    for r in &s.seams {
        println!(
            "  seam {:<14} 3D {:.5}/{:.5}, uv {:.6} / {:.6}, rel {:.2e}",
            r.name,
            r.length_3d_a,
            r.length_3d_b,
            r.uv_length_a,
            r.uv_length_b,
            r.relative_difference
        );
    }
    for (k, p) in s.pieces.iter().enumerate() {
        println!(
            "  piece {:<10} error_avg {:.3e} (alone {:.3e}) ratio {:.3}, warp {:.3}°, \
             flipped {}, overlaps {}, max shear {:.1}°",
            p.name,
            p.error.error_avg,
            p.separate_error.error_avg,
            piece_ratio(&s, k),
            p.grain.map_or(f64::NAN, |g| g.angle_deg),
            p.error.flipped,
            p.error.overlaps,
            p.error.max_shear_deg
        );
    }
    for r in &s.seams {
        assert!(r.relative_difference <= SEAM, "{name}: {r:?}");
    }
    for (k, p) in s.pieces.iter().enumerate() {
        let ratio = piece_ratio(&s, k);
        assert!(
            ratio <= PIECE_RATIO,
            "{name}: {} error ratio {ratio}",
            p.name
        );
        if let Some(grain) = p.grain {
            assert!(
                grain.angle_deg.abs() <= GRAIN_DEG,
                "{name}: {} warp {}° off the grain",
                p.name,
                grain.angle_deg
            );
        }
        assert_eq!(g.pieces[k].grain.is_some(), p.grain.is_some(), "{name}");
        assert_eq!(p.error.flipped, 0, "{name}: {} folds", p.name);
        assert_eq!(
            p.error.overlaps, 0,
            "{name}: {} outline crosses itself",
            p.name
        );
        for uv in [&p.uv, &p.finished_uv] {
            assert!(
                uv.iter().flatten().all(|x| x.is_finite()),
                "{name}: {} uv not finite",
                p.name
            );
        }
    }
    // Each step is an exact block minimiser or an accepted descent step: E never rises
    // between the polish's reweightings beyond the rounding of its own sum.
    super::garment::check_history(name, &s);
    s
}

/// The generators give what the garments rely on: every piece a valid disk (one component,
/// χ = 1, one boundary loop), no unreferenced vertex, the garment valid (seam sides are
/// boundary edge paths, no edge sewn twice), and the two sides of every seam on one 3-D
/// curve: vertex by vertex where the counts agree, else at both ends — to 1e-4: the torso's
/// bust bulges are not periodic in φ, so on the left side seam, φ = −π/2 on the front and
/// 3π/2 on the back, the front has the tail of the bulge at φ = −0.4 (at most
/// 0.03 e^(−(0.13 · 1.17)² / 0.004) ≈ 9e-5, `tube_panels`' "below 1e-4") and the back none.
#[test]
fn generated_garments_are_disks_sewn_along_one_curve() {
    let garments = [
        ("mixed resolution", mixed_resolution()),
        ("princess bodice", princess_bodice()),
        ("skirt", skirt()),
        ("set-in sleeve", set_in_sleeve()),
        ("diagonal", diagonal(false)),
        ("zig-zag", diagonal(true)),
    ];
    for (name, g) in &garments {
        g.validate().unwrap_or_else(|e| panic!("{name}: {e:?}"));
        for p in &g.pieces {
            let r = p.mesh.validate();
            assert!(r.is_valid(), "{name}: {}: {r}", p.name);
            assert_eq!(
                (r.components, r.euler_characteristic, r.boundary_loops),
                (1, 1, 1),
                "{name}: {} is not a disk",
                p.name
            );
            assert!(r.unreferenced_vertices.is_empty(), "{name}: {}", p.name);
        }
        for seam in &g.seams {
            let point = |side: &weft::garment::SeamSide, k: usize| {
                g.pieces[side.piece].mesh.positions()[side.vertices[k] as usize]
            };
            let (na, nb) = (seam.a.vertices.len(), seam.b.vertices.len());
            if na == nb {
                for k in 0..na {
                    let (a, b) = (point(&seam.a, k), point(&seam.b, k));
                    let d = (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
                    assert!(d <= 1e-4, "{name}: {} vertex {k} apart by {d}", seam.name);
                }
            } else {
                for k in [0, 1] {
                    let (a, b) = if k == 0 {
                        (point(&seam.a, 0), point(&seam.b, 0))
                    } else {
                        (point(&seam.a, na - 1), point(&seam.b, nb - 1))
                    };
                    let d = (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
                    assert!(d <= 1e-4, "{name}: {} ends apart by {d}", seam.name);
                }
            }
        }
    }
    // The dart's legs: the tip shared, the others copies; the slit mesh has the copies.
    let front = generate::tube_panels(&[-0.5 * PI, 0.5 * PI], NX, NY, true).remove(0);
    let (darted, legs) = generate::dart(&front, NX, NY, DART.0, DART.1);
    assert_eq!(darted.vertex_count(), front.vertex_count() + DART.1);
    assert_eq!(legs[0].last(), legs[1].last());
    assert!(legs[1][..DART.1]
        .iter()
        .all(|&v| v as usize >= front.vertex_count()));
}

#[test]
fn mixed_resolution_bodice() {
    let g = mixed_resolution();
    assert_ne!(g.seams[0].a.vertices.len(), g.seams[0].b.vertices.len());
    let s = solve_and_check("mixed resolution", &g);
    assert!(separate_mismatch(&g, &s) > 0.01, "a real test");
}

/// The bodice at pairs of resolutions: whenever the back is the coarse 12 × 18, the polish
/// used to stall with the front held within its quality and the back at 4.1–5.1× its own
/// error (the back alone cannot move the seams the held front fixes); it now moves both
/// pieces once a step on the back alone stalls.
#[test]
fn bodice_at_mixed_resolutions() {
    let cuts: [&dyn Fn(f64) -> f64; 2] = [&|_| -0.5 * PI, &|_| 0.5 * PI];
    for sizes in [
        [[12, 18], [12, 18]],
        [[16, 24], [12, 18]],
        [[12, 18], [20, 30]],
        [[20, 30], [16, 24]],
    ] {
        let panels = generate::torso_panels(&cuts, &sizes, true);
        let mut g = Garment::new();
        for (mesh, name) in panels.into_iter().zip(["front", "back"]) {
            g.add_piece(name, mesh, warp());
        }
        let [[fx, fy], [bx, by]] = sizes;
        g.add_seam((0, &column(fx, fy, fx)), (1, &column(bx, by, 0)), false);
        g.add_seam((1, &column(bx, by, bx)), (0, &column(fx, fy, 0)), false);
        solve_and_check(&format!("bodice {sizes:?}"), &g);
    }
}

/// The skirt at the top of the catalogue's sizes: four gores of 36 × 64 cells (4608 faces).
#[test]
fn fine_skirt() {
    let (nx, ny) = (36, 64);
    let gores = generate::skirt_gores(4, nx, ny, 0.3, 21);
    let mut g = Garment::new();
    for (k, mesh) in gores.into_iter().enumerate() {
        g.add_piece(
            &format!("gore{k}"),
            mesh,
            if k == 3 { None } else { warp() },
        );
    }
    for k in 0..4 {
        g.add_seam(
            (k, &column(nx, ny, nx)),
            ((k + 1) % 4, &column(nx, ny, 0)),
            false,
        );
    }
    solve_and_check("fine skirt", &g);
}

#[test]
fn princess_bodice_with_dart_and_curved_back_seam() {
    let g = princess_bodice();
    let s = solve_and_check("princess bodice", &g);
    assert!(separate_mismatch(&g, &s) > 1e-3, "a real test");
    // The dart opens: its legs, one curve in 3-D, end apart at the waist in uv.
    let uv = &s.pieces[0].finished_uv;
    let seam = &g.seams[3];
    let (a, b) = (
        uv[seam.a.vertices[0] as usize],
        uv[seam.b.vertices[0] as usize],
    );
    let opening = (a[0] - b[0]).hypot(a[1] - b[1]);
    println!("  dart opening at the waist {opening:.4}");
    assert!(opening > 1e-3, "the dart does not open: {opening}");
    // Shrinkage: the cut piece is the finished one scaled per axis by 1 / (1 − p/100).
    for (k, expect) in [[3.0, 1.5], [3.0, 1.5], [5.0, 2.0]].into_iter().enumerate() {
        let p = &s.pieces[k];
        assert_eq!(p.shrinkage, expect, "{}", p.name);
        for (c, f) in p.uv.iter().zip(&p.finished_uv) {
            for axis in 0..2 {
                let want = f[axis] / (1.0 - expect[axis] / 100.0);
                assert!((c[axis] - want).abs() <= 1e-12 * want.abs().max(1.0));
            }
        }
    }
}

#[test]
fn skirt_of_four_jittered_gores() {
    let g = skirt();
    let s = solve_and_check("skirt", &g);
    assert!(separate_mismatch(&g, &s) > 1e-3, "a real test");
    // The matched seams: every vertex at the same arc length on both sides.
    for seam in g.seams.iter().filter(|s| s.match_points) {
        let (ua, ub) = (
            &s.pieces[seam.a.piece].finished_uv,
            &s.pieces[seam.b.piece].finished_uv,
        );
        for k in 1..seam.a.vertices.len() {
            let la = weft::garment::report::path_length(ua, &seam.a.vertices[..=k]);
            let lb = weft::garment::report::path_length(ub, &seam.b.vertices[..=k]);
            assert!(
                (la - lb).abs() <= SEAM * la.max(lb),
                "{}: vertex {k}",
                seam.name
            );
        }
    }
}

#[test]
fn set_in_sleeve_with_curved_armhole() {
    let g = set_in_sleeve();
    assert_ne!(g.seams[2].a.vertices.len(), g.seams[2].b.vertices.len());
    solve_and_check("set-in sleeve", &g);
}

#[test]
fn square_cut_along_the_diagonal() {
    solve_and_check("diagonal", &diagonal(false));
}

#[test]
fn square_cut_along_a_zig_zag() {
    let g = diagonal(true);
    // The staircase alternates horizontal and vertical edges from (1, n) to (n, 1):
    // 2 (n − 1) edges.
    assert_eq!(g.seams[0].a.vertices.len(), 2 * (24 - 1) + 1);
    solve_and_check("zig-zag", &g);
}

/// The same garment on one thread and on two: the same bits.
#[test]
fn catalogue_results_do_not_depend_on_the_thread_count() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| princess_bodice().solve(&GarmentOptions::default()).unwrap())
    };
    let (one, two) = (run(1), run(2));
    for (a, b) in one.pieces.iter().zip(&two.pieces) {
        assert_eq!(a.uv, b.uv, "{}", a.name);
        assert_eq!(a.separate_uv, b.separate_uv, "{}", a.name);
        assert_eq!(a.error.error_avg, b.error.error_avg, "{}", a.name);
        assert_eq!(
            a.separate_error.error_avg, b.separate_error.error_avg,
            "{}",
            a.name
        );
    }
    assert_eq!(one.objective_history, two.objective_history);
    assert_eq!(one.seams, two.seams);
}

fn obj_text(mesh: &Mesh) -> String {
    let mut s = String::new();
    for p in mesh.positions() {
        s += &format!("v {:?} {:?} {:?}\n", p[0], p[1], p[2]);
    }
    for t in mesh.triangles() {
        s += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    s
}

/// `g` as a garment folder: NAME.obj per piece and garment.json.
fn garment_dir(g: &Garment) -> TempDir {
    let dir = TempDir::new("garment_catalogue");
    let mut pieces = Vec::new();
    for p in &g.pieces {
        dir.write(&format!("{}.obj", p.name), obj_text(&p.mesh));
        let mut entry = serde_json::json!({"name": p.name, "mesh": format!("{}.obj", p.name)});
        if let Some(grain) = p.grain {
            entry["grain"] = serde_json::json!(grain.direction);
            if let Some(v) = grain.at_vertex {
                entry["grain_at"] = serde_json::json!(v);
            }
        }
        if let Some(s) = p.shrinkage {
            entry["shrinkage"] = serde_json::json!(s);
        }
        pieces.push(entry);
    }
    let seams: Vec<serde_json::Value> = g
        .seams
        .iter()
        .map(|s| {
            serde_json::json!({
                "name": s.name,
                "match_points": s.match_points,
                "a": {"piece": g.pieces[s.a.piece].name, "vertices": s.a.vertices},
                "b": {"piece": g.pieces[s.b.piece].name, "vertices": s.b.vertices},
            })
        })
        .collect();
    let json = serde_json::json!({"shrinkage": g.shrinkage, "pieces": pieces, "seams": seams});
    dir.write("garment.json", json.to_string());
    dir
}

/// The `points` of an SVG polygon or polyline as (x, y).
fn svg_points(node: roxmltree::Node) -> Vec<[f64; 2]> {
    node.attribute("points")
        .unwrap()
        .split_whitespace()
        .map(|p| {
            let mut xy = p.split(',').map(|c| c.parse::<f64>().unwrap());
            [xy.next().unwrap(), xy.next().unwrap()]
        })
        .collect()
}

/// The princess bodice through `weft garment --json`, as a CAD program drives it: the
/// report's per-piece and per-seam fields against the library's own solve, and the sheet:
/// pieces whose bounding boxes are disjoint, each with notches on every seam side it has.
#[test]
fn princess_bodice_through_the_cli() {
    let g = princess_bodice();
    let dir = garment_dir(&g);
    // Metres on the drawing in millimetres, as a cutting room plots: notches every 100 mm.
    let o = weft(
        dir.path(),
        &[
            "garment",
            "garment.json",
            "-o",
            "out",
            "--json",
            "--scale",
            "1000",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", printed(&o));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
    // What the CLI read: the same meshes, bit for bit (the OBJ text carries every f64).
    let read = Garment::from_json_file(dir.path().join("garment.json")).unwrap();
    for (a, b) in read.pieces.iter().zip(&g.pieces) {
        assert_eq!(a.mesh.positions(), b.mesh.positions(), "{}", a.name);
        assert_eq!(a.mesh.triangles(), b.mesh.triangles(), "{}", a.name);
    }
    let s = read.solve(&GarmentOptions::default()).unwrap();
    // serde_json's default number parser is not correctly rounded (it may be an ulp off
    // without its `float_roundtrip` feature): the report's numbers match to 2 ulps.
    let same = |json: &serde_json::Value, want: f64| {
        let got = json
            .as_f64()
            .unwrap_or_else(|| panic!("not a number: {json}"));
        assert!(
            (got - want).abs() <= 2.0 * f64::EPSILON * want.abs(),
            "{got} != {want}"
        );
    };
    let pieces = report["pieces"].as_array().unwrap();
    assert_eq!(pieces.len(), 3);
    for (p, want) in pieces.iter().zip(&s.pieces) {
        assert_eq!(p["name"], want.name.as_str());
        same(&p["error_avg"], want.error.error_avg);
        same(&p["separate_error_avg"], want.separate_error.error_avg);
        for field in ["error_sum", "face_error_max", "max_shear_deg"] {
            assert!(p[field].as_f64().unwrap().is_finite(), "{field} in {p}");
        }
        assert_eq!(p["flipped"], 0);
        assert_eq!(p["overlaps"], 0);
        assert_eq!(p["shrinkage"], serde_json::json!(want.shrinkage));
        match want.grain {
            Some(grain) => same(&p["grain"]["angle_deg"], grain.angle_deg),
            None => assert!(p["grain"].is_null(), "{p}"),
        }
    }
    assert_eq!(pieces[2]["grain"]["vertex"], grid_index(10, 4, 12));
    assert_eq!(report["newton_iterations"], s.newton_iterations);
    let seams = report["seams"].as_array().unwrap();
    assert_eq!(seams.len(), 4);
    for (r, want) in seams.iter().zip(&s.seams) {
        let f = |k: &str| r[k].as_f64().unwrap_or_else(|| panic!("{k} in {r}"));
        assert_eq!(r["name"], want.name.as_str());
        same(&r["length_3d"], want.length_3d);
        same(&r["uv_length_a"], want.uv_length_a);
        same(&r["uv_length_b"], want.uv_length_b);
        same(&r["difference"], want.difference);
        assert!(f("difference").abs() <= SEAM * f("uv_length_a"), "{r}");
        // The two sides are one 3-D curve: equal 3-D lengths up to the sampling.
        assert!(
            (f("length_3d_a") - f("length_3d_b")).abs() <= 1e-3 * f("length_3d"),
            "{r}"
        );
    }
    let svg = std::fs::read_to_string(dir.path().join("out/garment.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    let groups: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("data-piece").is_some())
        .collect();
    assert_eq!(groups.len(), 3);
    let boxes: Vec<([f64; 2], [f64; 2])> = groups
        .iter()
        .map(|grp| {
            let cut = grp
                .descendants()
                .find(|n| n.attribute("class") == Some("cut_line"))
                .expect("a cut line");
            let pts = svg_points(cut);
            let lo = pts
                .iter()
                .fold([f64::MAX; 2], |m, p| [m[0].min(p[0]), m[1].min(p[1])]);
            let hi = pts
                .iter()
                .fold([f64::MIN; 2], |m, p| [m[0].max(p[0]), m[1].max(p[1])]);
            (lo, hi)
        })
        .collect();
    for i in 0..boxes.len() {
        for j in i + 1..boxes.len() {
            let (a, b) = (boxes[i], boxes[j]);
            let apart = a.1[0] < b.0[0] || b.1[0] < a.0[0] || a.1[1] < b.0[1] || b.1[1] < a.0[1];
            assert!(apart, "pieces {i} and {j} overlap: {a:?} {b:?}");
        }
    }
    // Notches: at both ends of every seam side at least; the front has four sides
    // (right, left, both dart legs), each back piece two.
    for (grp, sides) in groups.iter().zip([4, 2, 2]) {
        let notches = grp
            .descendants()
            .filter(|n| n.attribute("class") == Some("notches"))
            .flat_map(|n| n.children().filter(|c| c.has_tag_name("line")))
            .count();
        assert!(
            notches >= 2 * sides,
            "{:?}: {notches} notches",
            grp.attribute("data-piece")
        );
    }
    let dxf = std::fs::read_to_string(dir.path().join("out/garment.dxf")).unwrap();
    for p in &g.pieces {
        assert!(
            dxf.contains(&format!("Piece Name: {}", p.name)),
            "DXF lacks {}",
            p.name
        );
    }
    assert_eq!(dxf.matches("\n  0\nINSERT\n").count(), 3);
    // Notches on layer 4: per seam side both ends and one every 100 mm of the seam's
    // finished uv length (0.79, 0.62, 0.57, 0.45 m: 7, 6, 5, 4 inside), two sides a seam.
    let expected: usize = s
        .seams
        .iter()
        .map(|r| {
            let length = 0.5 * (r.uv_length_a + r.uv_length_b);
            2 * ((length / 0.1 * (1.0 - 1e-9)).ceil() as usize - 1 + 2)
        })
        .sum();
    let notches = dxf.matches("\n  0\nLINE\n  8\n4\n").count();
    assert_eq!(notches, expected, "notches on layer 4");
}

// ---------------------------------------------------------------------------------------
// Bad or unusual inputs a CAD program may send: each gets a specific error naming the piece
// (and the seam, vertex or face), or a correct result; never a panic, NaN or hang.
// ---------------------------------------------------------------------------------------

const NX: usize = 16;
const NY: usize = 24;

/// The two-piece bodice (16 × 24 per piece) with its two side seams.
fn bodice() -> Garment {
    let [front, back] = generate::bodice_tube(NX, NY);
    let mut g = Garment::new();
    g.add_piece("front", front, warp());
    g.add_piece("back", back, warp());
    g.add_seam((0, &column(NX, NY, NX)), (1, &column(NX, NY, 0)), false);
    g.add_seam((1, &column(NX, NY, NX)), (0, &column(NX, NY, 0)), false);
    g
}

/// A seam whose sides differ in 3-D by a factor within `MAX_SIDE_RATIO` (1.5) is ease:
/// accepted and sewn to one uv length; the report gives both 3-D lengths. Here the back's
/// side is cut 4 rows short (20 of 24 edges, its 3-D length 0.83 of the front's).
#[test]
fn eased_seam_is_sewn_to_one_length() {
    let mut g = bodice();
    g.seams[0].b.vertices.truncate(NY + 1 - 4);
    let s = g
        .solve(&GarmentOptions::default())
        .expect("ease is accepted");
    let r = &s.seams[0];
    println!("eased: {r:?}");
    assert!(
        (r.length_3d_b / r.length_3d_a - 20.0 / 24.0).abs() < 1e-3,
        "{r:?}"
    );
    assert!(r.relative_difference <= SEAM, "{r:?}");
    for p in &s.pieces {
        assert_eq!(p.error.flipped, 0, "{}", p.name);
        assert!(p.error.error_avg.is_finite(), "{}", p.name);
    }
}

/// A seam of one edge per side (two vertices) is sewn like any other.
#[test]
fn one_edge_seam() {
    let mut g = bodice();
    g.seams[0].a.vertices.truncate(2);
    g.seams[0].b.vertices.truncate(2);
    let s = solve_and_check("one-edge seam", &g);
    let p = g.pieces[0].mesh.positions();
    let [u, v] = [0, 1].map(|k| p[g.seams[0].a.vertices[k] as usize]);
    let edge = ((v[0] - u[0]).powi(2) + (v[1] - u[1]).powi(2) + (v[2] - u[2]).powi(2)).sqrt();
    assert!(
        (s.seams[0].length_3d_a - edge).abs() <= 1e-15 * edge,
        "{:?}",
        s.seams[0]
    );
}

/// A piece sewn to nothing (a patch pocket) comes out as flattened on its own: the joint
/// phase leaves it at its separate flattening's quality.
#[test]
fn piece_without_seams() {
    let mut g = bodice();
    let (pocket, _) = generate::cylinder_patch(14, 12, 0.2, 1.0, 0.15);
    g.add_piece("pocket", generate::noisy(&pocket, 0.002, 5), None);
    let s = solve_and_check("unsewn pocket", &g);
    let p = &s.pieces[2];
    println!(
        "pocket: {:.4e} alone {:.4e}",
        p.error.error_avg, p.separate_error.error_avg
    );
    assert!(p.error.error_avg <= 1.5 * p.separate_error.error_avg);
}

/// `piece` of the bodice replaced by `mesh`, the garment's solve error.
fn refused_piece(piece: usize, mesh: Mesh) -> weft::Error {
    let mut g = bodice();
    g.pieces[piece].mesh = mesh;
    match g.solve(&GarmentOptions::default()) {
        Ok(_) => panic!("accepted"),
        Err(e) => e,
    }
}

/// A degenerate (zero-area) face in a piece: refused naming the piece and the face.
#[test]
fn degenerate_face_is_refused_naming_piece_and_face() {
    let [_, back] = generate::bodice_tube(NX, NY);
    let mut positions = back.positions().to_vec();
    // Face 0 of cell (3, 5) is [(3,5), (4,5), (3,6)]: put (3,5) on the segment of the other
    // two, so that face has zero area.
    let (a, b, c) = (
        grid_index(NX, 3, 5),
        grid_index(NX, 4, 5),
        grid_index(NX, 3, 6),
    );
    let (pb, pc) = (positions[b as usize], positions[c as usize]);
    positions[a as usize] = std::array::from_fn(|k| 0.5 * (pb[k] + pc[k]));
    let mesh = Mesh::new(positions, back.triangles().to_vec()).unwrap();
    let e = refused_piece(1, mesh);
    println!("{e:?}");
    assert!(e.message.contains("piece \"back\""), "{}", e.message);
    assert!(e.message.contains("face"), "{}", e.message);
    assert!(
        e.face.is_some() || e.message.contains(&format!("{}", 2 * (5 * NX + 3))),
        "{e:?}"
    );
}

/// A piece mesh of two components: refused naming the piece (a piece is one disk).
#[test]
fn piece_of_two_components_is_refused() {
    let [_, back] = generate::bodice_tube(NX, NY);
    let n = back.vertex_count() as u32;
    let mut positions = back.positions().to_vec();
    let (patch, _) = generate::plane(4, 4, 0.1, 0.1);
    positions.extend(patch.positions().iter().map(|p| [p[0] + 1.0, p[1], p[2]]));
    let mut triangles = back.triangles().to_vec();
    triangles.extend(patch.triangles().iter().map(|t| t.map(|v| v + n)));
    let e = refused_piece(1, Mesh::new(positions, triangles).unwrap());
    println!("{e:?}");
    assert!(e.message.contains("piece \"back\""), "{}", e.message);
    assert!(e.message.contains("component"), "{}", e.message);
}

/// The same inputs through `weft garment`: exit 2 naming the piece, nothing written; the
/// eased seam written with a note naming the seam.
#[test]
fn unusual_garments_through_the_cli() {
    // Duplicate piece names.
    let mut g = bodice();
    g.pieces[1].name = "front".into();
    let dir = garment_dir(&g);
    let o = weft(dir.path(), &["garment", "garment.json", "-o", "out"]);
    let text = printed(&o);
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(
        text.contains("pieces 0 and 1 are both called \"front\""),
        "{text}"
    );
    assert!(!dir.path().join("out").exists());
    // Sides 2× apart in 3-D: refused naming the seam, its pieces and the vertex paths.
    let mut g = bodice();
    g.seams[1].a.vertices.truncate(NY / 2 + 1);
    let dir = garment_dir(&g);
    let o = weft(dir.path(), &["garment", "garment.json", "-o", "out"]);
    let text = printed(&o);
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(
        text.contains("seam \"seam 1\": side a (piece \"back\", vertices 16…220)"),
        "{text}"
    );
    assert!(text.contains("more than a factor 1.5 apart"), "{text}");
    assert!(!dir.path().join("out").exists());
    // Two components in one piece: refused after reading, nothing written.
    let mut g = bodice();
    let (patch, _) = generate::plane(4, 4, 0.1, 0.1);
    let n = g.pieces[1].mesh.vertex_count() as u32;
    let mut positions = g.pieces[1].mesh.positions().to_vec();
    positions.extend(patch.positions().iter().map(|p| [p[0] + 1.0, p[1], p[2]]));
    let mut triangles = g.pieces[1].mesh.triangles().to_vec();
    triangles.extend(patch.triangles().iter().map(|t| t.map(|v| v + n)));
    g.pieces[1].mesh = Mesh::new(positions, triangles).unwrap();
    let dir = garment_dir(&g);
    let o = weft(dir.path(), &["garment", "garment.json", "-o", "out"]);
    let text = printed(&o);
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(text.contains("garment.json: piece \"back\""), "{text}");
    assert!(!text.contains("panicked"), "{text}");
    assert!(!dir.path().join("out").exists());
    // Ease: written (exit 0), with a note naming the seam and the longer side.
    let mut g = bodice();
    g.seams[0].b.vertices.truncate(NY + 1 - 4);
    let dir = garment_dir(&g);
    let o = weft(dir.path(), &["garment", "garment.json", "-o", "out"]);
    let text = printed(&o);
    assert_eq!(o.status.code(), Some(0), "{text}");
    assert!(
        text.contains(
            "weft: note: seam \"seam 0\": side a (piece \"front\") is 20.07 % longer in 3-D"
        ),
        "{text}"
    );
    assert!(!text.contains("seam \"seam 1\": side"), "{text}");
    assert!(!text.contains("runs the other way"), "{text}");
    assert!(dir.path().join("out/garment.svg").exists());
    // A side given in the other order: solved (the lengths match either way), with a note.
    let mut g = bodice();
    g.seams[1].b.vertices.reverse();
    let dir = garment_dir(&g);
    let o = weft(dir.path(), &["garment", "garment.json", "-o", "out"]);
    let text = printed(&o);
    assert_eq!(o.status.code(), Some(0), "{text}");
    let first = grid_index(NX, 0, NY);
    assert!(
        text.contains(&format!(
            "weft: note: seam \"seam 1\": side b (piece \"front\") runs the other way: its \
             first vertex {first} lies on side a's last"
        )),
        "{text}"
    );
    assert_eq!(text.matches("runs the other way").count(), 1, "{text}");
}

/// The princess front on its own (16 × 24, the dart of [`DART`]), flattened with the warp
/// as its grain and without one (default options). The net's draped start has the dart's
/// legs crossing in two places; `make_start_injective` replaced it by Tutte's embedding,
/// whose convex outline opened the slit into a wedge, and the run ended at error_avg
/// 3.81e-4, 124× the no-grain run's 3.06e-6 (shear 77°). Now the LSCM start turned onto the
/// grain, which is injective here, is taken instead: 7.05e-6 in 88 iterations, no flip, no
/// crossing, warp 1e-6° off the grain (docs/notes/2026-12-24-grain-start-fallback.md). The
/// ratio 2.30 is the stop rule's: run to 3000 iterations the two reach 3.12e-6 and 2.35e-6
/// (1.33×, the straight warp through the seed the grain adds); 3× leaves room for that and
/// stays 40× below the Tutte start's ratio.
#[test]
fn darted_front_flattens_from_the_grain_as_well_as_without() {
    let front = generate::tube_panels(&[-0.5 * PI, 0.5 * PI], NX, NY, true).remove(0);
    let (darted, _) = generate::dart(&front, NX, NY, DART.0, DART.1);
    let run = |grain: Option<Grain>| {
        let mut c = weft::Constraints::new();
        if let Some(g) = grain {
            c.set_grain(g.direction, g.at_vertex);
        }
        let mut solver = weft::Solver::new(&darted, &c, &weft::SolverOptions::default()).unwrap();
        let report = solver.flatten().unwrap();
        let error = solver.error();
        let angle = solver.grain_report().map(|g| g.angle_deg);
        println!(
            "darted front, grain {}: {} iterations, error_avg {:.3e}, {} flipped, {} overlaps, \
             warp {:?}°",
            grain.is_some(),
            report.iterations,
            error.error_avg,
            error.flipped,
            error.overlaps,
            angle
        );
        (error, angle)
    };
    let ((with_grain, angle), (without, _)) = (run(warp()), run(None));
    for e in [&with_grain, &without] {
        assert_eq!((e.flipped, e.overlaps), (0, 0));
    }
    let angle = angle.unwrap();
    assert!(angle.abs() <= 1.0, "warp {angle}° off the grain");
    assert!(
        with_grain.error_avg <= 3.0 * without.error_avg,
        "grain {:e}, none {:e}",
        with_grain.error_avg,
        without.error_avg
    );
}
