//! The ruffle (a developable cone annulus, cut open once) and darts: its exact development,
//! the default flattening of the ruffle whose development does not overlap, and
//! `weft flatten --darts` on the one whose development does.

use crate::common::*;
use std::f64::consts::PI;
use weft::generate;
use weft::Mesh;

/// The ruffle of the tests: 240 cells along the hem (40 per wave above 2π), 8 across.
fn ruffle(cone_angle: f64) -> (Mesh, Vec<[f64; 2]>) {
    generate::ruffle(cone_angle, 240, 8, 0.5, 1.0)
}

/// The pairs of boundary edges (in uv) that cross, by brute force over all pairs: edges
/// sharing a vertex are skipped, a crossing is a strict sign change on both segments
/// (independent of the library's own count).
fn crossings(mesh: &Mesh, uv: &[[f64; 2]]) -> usize {
    let mut count = std::collections::HashMap::new();
    for t in mesh.triangles() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *count.entry([a.min(b), a.max(b)]).or_insert(0) += 1;
        }
    }
    let mut edges: Vec<[u32; 2]> = count
        .into_iter()
        .filter(|&(_, n)| n == 1)
        .map(|(e, _)| e)
        .collect();
    edges.sort();
    let orient = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    };
    let mut n = 0;
    for (i, e) in edges.iter().enumerate() {
        for f in &edges[i + 1..] {
            if e.iter().any(|v| f.contains(v)) {
                continue;
            }
            let [a, b] = e.map(|v| uv[v as usize]);
            let [c, d] = f.map(|v| uv[v as usize]);
            let (o1, o2) = (orient(a, b, c), orient(a, b, d));
            let (o3, o4) = (orient(c, d, a), orient(c, d, b));
            if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn ruffle_development_is_isometric_and_overlaps_only_above_two_pi() {
    for (theta, overlapping) in [(1.9 * PI, false), (3.0 * PI, true)] {
        let (mesh, gt) = ruffle(theta);
        assert!(
            mesh.validate().is_valid(),
            "{:?}",
            mesh.validate().first_error()
        );
        assert_eq!(mesh.vertex_count(), 241 * 9);
        // The hem has arc length θ r along every ring: the curve on the unit sphere has
        // length θ, so the outer ring (r2 = 1) is θ long less the chord deficit, about
        // h²κ²/24 relative (h = θ / 240, κ up to ~7 on the flounces: under 2e-3).
        let p = mesh.positions();
        let ring: f64 = (0..240)
            .map(|i| {
                let (a, b) = (p[8 * 241 + i], p[8 * 241 + i + 1]);
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
            })
            .sum();
        assert!(
            ring < theta && ring > theta * (1.0 - 2e-3),
            "θ = {theta}: outer ring {ring}"
        );
        // The two ends of the cut are separate vertices at the same point.
        assert_eq!(p[0], p[240]);
        let e = error_of(&mesh, &gt);
        println!(
            "θ = {theta}: exact development error_avg {:e}, face max {:e}",
            e.error_avg, e.face_max
        );
        assert!(
            e.error_avg < 1e-24 && e.face_max < 1e-22 && e.flipped == 0,
            "{e:?}"
        );
        let c = crossings(&mesh, &gt);
        println!("θ = {theta}: development outline crossings {c}");
        assert_eq!(c > 0, overlapping, "θ = {theta}: {c} crossings");
    }
}

#[test]
fn ruffle_below_two_pi_flattens_exactly_by_default() {
    let (mesh, _) = ruffle(1.9 * PI);
    let mut s = weft::Solver::new(
        &mesh,
        &weft::Constraints::new(),
        &weft::SolverOptions::default(),
    )
    .unwrap();
    let r = s.flatten().unwrap();
    let e = s.error();
    let c = crossings(&mesh, s.uv());
    println!(
        "ruffle 1.9π default: {} iterations, error_avg {:e}, flipped {}, crossings {c}",
        r.iterations, e.error_avg, e.flipped
    );
    assert!(
        e.error_avg <= 1e-6 && e.flipped == 0 && c == 0,
        "{e:?}, {c} crossings"
    );
}

/// Writes `mesh` as an OBJ (positions only matter: `weft flatten` ignores the vt).
fn write_mesh(path: &std::path::Path, mesh: &Mesh) {
    weft::io::write_obj(path, mesh, &vec![[0.0; 2]; mesh.vertex_count()]).unwrap();
}

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", crate::cli_common::printed(out));
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

/// Checks the JSON `darts` against the written cut OBJ and returns (error_avg, crossings
/// of the written piece, number of darts).
fn check_darted(
    dir: &std::path::Path,
    report: &serde_json::Value,
    obj: &str,
) -> (f64, usize, usize) {
    let (mesh, uv) = weft::io::read_obj_split_by_uv(&dir.join(obj)).unwrap();
    let e = error_of(&mesh, &uv);
    let error_avg = report["error_avg"].as_f64().unwrap();
    assert!((e.error_avg - error_avg).abs() <= 1e-9 * error_avg.max(1e-300) + 1e-30);
    let darts = report["darts"].as_array().expect("a darts list");
    // Sewn back, the two sides must match: an edge of a face with yarn stretches s_u, s_v
    // and no shear changes length by a factor within [min s, max s]⁻¹, and |s − 1| ≤ √D²,
    // so a side of 3D length L is within L √(face max D²) of L (plus rounding).
    let face_max = report["face_error_max"].as_f64().unwrap();
    // The bound needs an unsheared piece; a sheared one (the injective 3π ruffle) needs no
    // dart, so there are none to check.
    if !darts.is_empty() {
        assert!(report["max_shear_deg"].as_f64().unwrap() < 1e-6);
    }
    for d in darts {
        let path: Vec<u64> = d["path"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap())
            .collect();
        assert!(path.len() >= 2, "{d}");
        let l = d["length_3d"].as_f64().unwrap();
        let [a, b] = [0, 1].map(|k| d["uv_lengths"][k].as_f64().unwrap());
        let tol = 2.0 * l * face_max.sqrt() + 1e-9 * l;
        assert!(
            l > 0.0 && (a - b).abs() <= tol,
            "{d}: |a − b| = {:e} > {tol:e}",
            (a - b).abs()
        );
        assert!(["error", "shear", "flipped", "overlap"].contains(&d["reason"].as_str().unwrap()));
    }
    let limits = &report["dart_limits"];
    let c = crossings(&mesh, &uv);
    assert_eq!(limits["overlaps"].as_u64(), Some(c as u64), "{limits}");
    assert_eq!(
        limits["within_limits"].as_bool(),
        Some(error_avg <= 1e-4 && c == 0 && report["flipped"] == 0)
    );
    (error_avg, c, darts.len())
}

#[test]
fn darts_on_the_three_pi_ruffle_keep_the_error_and_sides_match() {
    let scratch = crate::temp_dir::TempDir::new("darts-ruffle");
    let d = scratch.path();
    write_mesh(&d.join("ruffle.obj"), &ruffle(3.0 * PI).0);
    let t = std::time::Instant::now();
    let out = crate::cli_common::weft(
        d,
        &[
            "flatten",
            "ruffle.obj",
            "-o",
            "cut.obj",
            "--darts",
            // Error and sides only: whether the outline still crosses is the next test's.
            "--allow-overlap",
            "--json",
            "-q",
            "--svg",
            "cut.svg",
        ],
    );
    let seconds = t.elapsed().as_secs_f64();
    let report = json(&out);
    let (error, c, n) = check_darted(d, &report, "cut.obj");
    println!("ruffle 3π --darts: {n} darts, error_avg {error:e}, {c} crossings, {seconds:.2} s");
    assert!(error <= 1e-4, "error_avg {error:e}");
    // Every dart is a seam of the written piece: the OBJ has one vt per cut vertex, the
    // original 241 × 9 plus one per split dart vertex (every path vertex but the point).
    let text = std::fs::read_to_string(d.join("cut.obj")).unwrap();
    let vt = text.lines().filter(|l| l.starts_with("vt ")).count();
    let split: usize = report["darts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["path"].as_array().unwrap().len() - 1)
        .sum();
    assert_eq!(vt, 241 * 9 + split);
    assert_eq!(
        report["dart_limits"]["cut_vertices"].as_u64(),
        Some(vt as u64)
    );
    // The SVG draws both sides of every dart on the sew line.
    let svg = std::fs::read_to_string(d.join("cut.svg")).unwrap();
    let sew = &svg[svg.find("<g id=\"sew_line\"").unwrap()..];
    let sew = &sew[..sew.find("</g>").unwrap()];
    assert_eq!(sew.matches("<polyline data-dart=").count(), 2 * n);
    assert!(n == 0 || sew.contains("data-dart=\"0\" data-side=\"right\""));
    // The OBJ names the vt of both sides of every dart; `weft export` draws them as sew
    // lines: ASTM layer 14, open polylines of the path's length.
    assert_eq!(
        text.lines().filter(|l| l.starts_with("# dart ")).count(),
        2 * n
    );
    let out = crate::cli_common::weft(
        d,
        &["export", "cut.obj", "--dxf", "cut.dxf", "--astm", "-q"],
    );
    assert!(out.status.success(), "{}", crate::cli_common::printed(&out));
    let dxf = std::fs::read_to_string(d.join("cut.dxf")).unwrap();
    let expected: Vec<(bool, usize)> = report["darts"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|x| [(false, x["path"].as_array().unwrap().len()); 2])
        .collect();
    assert_eq!(polylines_on(&dxf, "14"), expected);
    // A damaged dart comment is bad input naming the line.
    let broken = text.replacen("# dart 0 left vt", "# dart 0 middle vt", 1);
    std::fs::write(d.join("broken.obj"), broken).unwrap();
    let out = crate::cli_common::weft(d, &["export", "broken.obj", "--dxf", "b.dxf", "-q"]);
    let msg = crate::cli_common::printed(&out);
    assert!(
        out.status.code() == Some(2) && msg.contains("line 5") && msg.contains("dart"),
        "{msg}"
    );
}

/// The target for darts on the 3π ruffle: 0 outline crossings at error ≤ 1e-4. It
/// needs the injective solver: without it every flattening of the ruffle is its isometric
/// development, which overlaps itself however it is slit short of cutting it through.
#[test]
fn darts_on_the_three_pi_ruffle_reach_zero_crossings() {
    let scratch = crate::temp_dir::TempDir::new("darts-ruffle-injective");
    let d = scratch.path();
    write_mesh(&d.join("ruffle.obj"), &ruffle(3.0 * PI).0);
    let out = crate::cli_common::weft(
        d,
        &[
            "flatten",
            "ruffle.obj",
            "-o",
            "cut.obj",
            "--darts",
            "--json",
            "-q",
        ],
    );
    let report = json(&out);
    let (error, c, n) = check_darted(d, &report, "cut.obj");
    println!("ruffle 3π --darts: {n} darts, error_avg {error:e}, {c} crossings");
    assert!(
        error <= 1e-4 && c == 0,
        "error_avg {error:e}, {c} crossings"
    );
}

#[test]
fn max_darts_zero_cuts_nothing_and_bad_targets_are_refused() {
    let scratch = crate::temp_dir::TempDir::new("darts-none");
    let d = scratch.path();
    let mesh = generate::hemisphere(8, 1.0);
    write_mesh(&d.join("hemi.obj"), &mesh);
    let out = crate::cli_common::weft(
        d,
        &[
            "flatten",
            "hemi.obj",
            "-o",
            "cut.obj",
            "--darts",
            "--max-darts",
            "0",
            "--json",
            "-q",
        ],
    );
    let report = json(&out);
    assert_eq!(report["darts"], serde_json::json!([]));
    assert_eq!(report["dart_limits"]["within_limits"], false);
    assert_eq!(report["dart_limits"]["rounds"].as_array().unwrap().len(), 1);
    let text = std::fs::read_to_string(d.join("cut.obj")).unwrap();
    let vt = text.lines().filter(|l| l.starts_with("vt ")).count();
    assert_eq!(vt, mesh.vertex_count());
    // The hemisphere (error_avg 3.9e-4 uncut) gets darts by default, each one lowering
    // the error; the limits are not reached within the default 8.
    let out = crate::cli_common::weft(
        d,
        &[
            "flatten", "hemi.obj", "-o", "cut8.obj", "--darts", "--json", "-q",
        ],
    );
    let report = json(&out);
    let rounds = report["dart_limits"]["rounds"].as_array().unwrap();
    let errors: Vec<f64> = rounds
        .iter()
        .map(|r| r["error_avg"].as_f64().unwrap())
        .collect();
    println!("hemisphere --darts: error_avg per round {errors:?}");
    // A dart is kept only when its round lowered the error (the limit it was cut for); the
    // first one that does not ends the loop, so either all 8 were kept or the last round
    // is the rejected one, recorded but not the result.
    let kept = report["darts"].as_array().unwrap().len();
    assert!((1..=weft::darts::DEFAULT_MAX_DARTS).contains(&kept));
    for k in 1..=kept {
        assert!(errors[k] < errors[k - 1], "round {k}: {errors:?}");
    }
    if kept < weft::darts::DEFAULT_MAX_DARTS {
        assert_eq!(errors.len(), kept + 2, "{errors:?}");
        // Rejected: the error it was cut for no lower, or a fold or crossing new.
        let r = &rounds[kept + 1];
        assert!(
            errors[kept + 1] >= errors[kept] || r["flipped"] != 0 || r["overlaps"] != 0,
            "{errors:?}"
        );
    }
    // The result is that round with the darts' sides sewn to equal length (a joint solve
    // of its own, so its error is not ordered against the round's): within 3× of it.
    let sewn = report["error_avg"].as_f64().unwrap();
    assert!(sewn <= 3.0 * errors[kept], "{sewn} against {errors:?}");
    assert!(errors[kept] < 0.9 * errors[0], "{errors:?}");
    for (args, needle) in [
        (vec!["--darts", "--max-error", "0"], "max_error"),
        (vec!["--darts", "--max-error", "nan"], "max_error"),
        (vec!["--max-error", "1e-3"], "--darts"),
        (vec!["--darts", "--auto-cut"], "--auto-cut"),
    ] {
        let mut a = vec!["flatten", "hemi.obj", "-o", "bad.obj", "-q"];
        a.extend(args.iter());
        let out = crate::cli_common::weft(d, &a);
        let text = crate::cli_common::printed(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {text}");
        assert!(
            text.contains(needle) && !text.contains("panicked"),
            "{args:?}: {text}"
        );
        assert!(!d.join("bad.obj").exists());
    }
}

#[test]
fn dart_sides_are_sew_lines_in_dxf_and_svg() {
    let mesh = generate::hemisphere(8, 1.0);
    let options = weft::DartOptions {
        max_darts: 2,
        ..weft::DartOptions::default()
    };
    let piece = weft::flatten_with_darts(
        &mesh,
        &weft::Constraints::new(),
        &weft::SolverOptions::default(),
        &options,
    )
    .unwrap();
    assert_eq!(piece.darts.len(), 2);
    assert_eq!(piece.cut.seams().len(), 2);
    let mut p =
        weft::Piece::new(piece.cut.mesh(), &piece.uv, &weft::PieceOptions::default()).unwrap();
    p.darts = (0..2).map(|i| piece.dart_sides(i)).collect();
    for sides in &p.darts {
        // Both sides start at the point (one vertex, not split) and have the path's length.
        assert_eq!(sides[0][0], sides[1][0]);
    }
    let sides = &p.darts[0];
    let n = piece.darts[0].path.len();
    assert!(sides[0].len() == n && sides[1].len() == n);
    // ASTM: layer 14 holds the sew lines (here only the darts: no seam allowance), open.
    let astm = weft::export::to_dxf_string(
        &p,
        &weft::export::DxfOptions {
            astm: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(polylines_on(&astm, "14"), vec![(false, n); 4]);
    let plain = weft::export::to_dxf_string(&p, &Default::default()).unwrap();
    assert_eq!(polylines_on(&plain, "SEW_LINE"), vec![(false, n); 4]);
    // Without darts, no sew line at all.
    let mut bare = p.clone();
    bare.darts.clear();
    let astm = weft::export::to_dxf_string(
        &bare,
        &weft::export::DxfOptions {
            astm: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(polylines_on(&astm, "14").is_empty());
    let svg = weft::export::pattern_svg(&p, &Default::default()).unwrap();
    assert_eq!(svg.matches("<polyline data-dart=").count(), 4);
}

/// (closed, vertex count) of every POLYLINE on `layer` of a DXF text.
fn polylines_on(dxf: &str, layer: &str) -> Vec<(bool, usize)> {
    let lines: Vec<&str> = dxf.lines().map(str::trim).collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < lines.len() {
        if lines[i] == "0" && lines[i + 1] == "POLYLINE" && lines[i + 3] == layer {
            let mut closed = false;
            let mut vertices = 0;
            let mut j = i + 2;
            while !(lines[j] == "0" && lines[j + 1] == "SEQEND") {
                if lines[j] == "70" {
                    closed = lines[j + 1] == "1";
                }
                if lines[j] == "0" && lines[j + 1] == "VERTEX" {
                    vertices += 1;
                }
                j += 2;
            }
            out.push((closed, vertices));
            i = j;
        }
        i += 2;
    }
    out
}

/// Sewn back together, a dart's two sides must have one length, like a garment seam's
/// (0.1 %). On the hemisphere the free flattening leaves them apart (the fabric either side
/// of the slit shears differently); `flatten_with_darts` sews them with the garment's joint
/// solve, point by point, and the piece stays injective.
#[test]
fn dart_sides_are_sewn_to_equal_length() {
    let mesh = generate::hemisphere(8, 1.0);
    let limits = weft::DartOptions {
        max_darts: 2,
        ..weft::DartOptions::default()
    };
    let constraints = weft::Constraints::new();
    let options = weft::SolverOptions::default();
    let free = weft::darts::flatten_with_darts_by(&mesh, &limits, &mut |m: &Mesh| {
        let mut s = weft::Solver::new(m, &constraints, &options)?;
        let report = s.flatten()?;
        Ok((s.uv().to_vec(), report))
    })
    .unwrap();
    let worst_free = free
        .darts
        .iter()
        .map(|d| weft::darts::side_mismatch(d.uv_lengths))
        .fold(0.0, f64::max);
    let sewn = weft::flatten_with_darts(&mesh, &constraints, &options, &limits).unwrap();
    assert_eq!(sewn.darts.len(), free.darts.len());
    println!("hemisphere darts: free side mismatch {worst_free:.3e}");
    assert!(
        worst_free > weft::darts::SIDE_TOLERANCE,
        "a real test: {worst_free:e}"
    );
    for (k, d) in sewn.darts.iter().enumerate() {
        let m = weft::darts::side_mismatch(d.uv_lengths);
        // The measured lengths of the returned uv, not only the report's.
        let sides = sewn.dart_sides(k);
        let length = |s: &Vec<[f64; 2]>| {
            s.windows(2)
                .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
                .sum::<f64>()
        };
        let [a, b] = [length(&sides[0]), length(&sides[1])];
        assert!(
            (a - d.uv_lengths[0]).abs() <= 1e-12 * a && (b - d.uv_lengths[1]).abs() <= 1e-12 * b
        );
        println!("  dart {k}: sides {a:.6} / {b:.6}, mismatch {m:.3e}");
        assert!(m <= weft::darts::SIDE_TOLERANCE, "dart {k}: {m:e}");
    }
    assert_eq!(sewn.error.flipped, 0);
    assert_eq!(crossings(sewn.cut.mesh(), &sewn.uv), 0);
    let e = error_of(sewn.cut.mesh(), &sewn.uv);
    assert!((e.error_avg - sewn.error.error_avg).abs() <= 1e-12 * e.error_avg);
    // Sewing costs fabric quality only within reason: at most 3× the free piece's error.
    assert!(
        sewn.error.error_avg <= 3.0 * free.error.error_avg,
        "{} against {}",
        sewn.error.error_avg,
        free.error.error_avg
    );
}
