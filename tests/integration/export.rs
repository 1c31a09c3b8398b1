//! Pattern export (src/pattern.rs, src/export/svg.rs, src/export/dxf.rs) and the `weft
//! export` / `weft flatten` CLI: outline area and orientation, grain line, seam-allowance
//! distance at sample points, SVG parsed as XML, DXF read back by ezdxf (skipped with a
//! message when python3 or ezdxf is missing; `pip install -r tests/requirements.txt`).

use std::path::{Path, PathBuf};
use std::process::Command;
use weft::export::{self, DxfOptions, FaceField, SvgOptions, Units};
use weft::pattern::{self, Piece, PieceOptions};
use weft::{generate, Constraints, Mesh, Solver, SolverOptions};

fn flatten(mesh: &Mesh) -> Vec<[f64; 2]> {
    let mut solver = Solver::new(mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
    solver.flatten().unwrap();
    solver.uv().to_vec()
}

fn uv_area(mesh: &Mesh, uv: &[[f64; 2]]) -> f64 {
    mesh.triangles()
        .iter()
        .map(|t| weft::geometry::uv_signed_area(t, uv))
        .sum()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("weft-export-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn outline_is_closed_ccw_and_its_signed_area_is_the_uv_area() {
    for (name, mesh) in [
        ("saddle", generate::saddle(20, 2.0, 0.8)),
        ("hemisphere", generate::hemisphere(8, 1.0)),
    ] {
        let uv = flatten(&mesh);
        let outline = pattern::outline(&mesh, &uv).unwrap();
        let area = pattern::signed_area(&outline.points);
        let expect = uv_area(&mesh, &uv);
        let rel = (area - expect).abs() / expect;
        eprintln!("{name}: outline area {area}, uv area {expect}, relative difference {rel:e}");
        assert!(area > 0.0 && rel <= 1e-12, "{rel:e}");
        assert_eq!(outline.points.len(), outline.vertices.len());
        // Mirrored flattening: still counter-clockwise, same area.
        let mirrored: Vec<[f64; 2]> = uv.iter().map(|w| [-w[0], w[1]]).collect();
        let m = pattern::outline(&mesh, &mirrored).unwrap();
        assert!((pattern::signed_area(&m.points) - expect).abs() <= 1e-12 * expect);
    }
}

#[test]
fn grain_line_runs_along_u_through_the_centroid() {
    let (mesh, uv) = generate::plane(6, 4, 3.0, 2.0);
    let outline = pattern::outline(&mesh, &uv).unwrap();
    let c = pattern::centroid(&outline.points);
    assert!(
        (c[0] - 1.5).abs() < 1e-12 && (c[1] - 1.0).abs() < 1e-12,
        "{c:?}"
    );
    let [a, b] = pattern::grain_line(&outline.points);
    assert_eq!(a[1], c[1]);
    assert_eq!(b[1], c[1]);
    assert!(
        (a[0] - 0.3).abs() < 1e-12 && (b[0] - 2.7).abs() < 1e-12,
        "{a:?} {b:?}"
    );
}

/// Distance from `p` to the closed polygon `poly`.
fn distance_to_polygon(p: [f64; 2], poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let len2 = d[0] * d[0] + d[1] * d[1];
            let t = if len2 > 0.0 {
                (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p[0] - a[0] - t * d[0]).hypot(p[1] - a[1] - t * d[1])
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn seam_allowance_is_at_distance_d_from_the_outline() {
    for (name, mesh, d) in [
        ("saddle", generate::saddle(30, 2.0, 0.8), 0.05),
        ("hemisphere", generate::hemisphere(12, 1.0), 0.1),
        ("irregular plane", generate::plane(40, 25, 4.0, 2.5).0, 0.3),
    ] {
        let uv = flatten(&mesh);
        let outline = pattern::outline(&mesh, &uv).unwrap();
        let t = std::time::Instant::now();
        let seam = pattern::seam_allowance(&outline.points, d).unwrap();
        let seconds = t.elapsed().as_secs_f64();
        let samples = pattern::sample_bulge_polyline(&seam, 2f64.to_radians());
        let scale = pattern::extent(&outline.points);
        let worst = samples
            .iter()
            .map(|&p| (distance_to_polygon(p, &outline.points) - d).abs())
            .fold(0.0f64, f64::max);
        let arcs = seam.iter().filter(|v| v[2] != 0.0).count();
        eprintln!(
            "{name}: outline {} points, seam allowance {} vertices ({arcs} arcs), {} samples, \
             worst |distance - D| = {worst:e} (scale {scale}), offset took {seconds:.4} s",
            outline.points.len(),
            seam.len(),
            samples.len()
        );
        assert!(worst <= 1e-9 * scale, "{worst:e}");
        // Outward and counter-clockwise: larger, and the arcs turn left (convex corners).
        let sampled_area = pattern::signed_area(&samples);
        assert!(sampled_area > pattern::signed_area(&outline.points));
        assert!(
            seam.iter().all(|v| v[2] >= 0.0),
            "round joins only, no inward arcs"
        );
    }
    assert!(pattern::seam_allowance(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], -1.0).is_err());
}

#[test]
fn a_square_gets_round_corners_of_radius_d() {
    let square = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
    let seam = pattern::seam_allowance(&square, 1.0).unwrap();
    assert_eq!(seam.len(), 8, "4 sides + 4 corner arcs: {seam:?}");
    let arcs: Vec<_> = seam.iter().filter(|v| v[2] != 0.0).collect();
    assert_eq!(arcs.len(), 4);
    for a in arcs {
        // A quarter circle: bulge tan(90°/4).
        assert!((a[2] - (std::f64::consts::PI / 8.0).tan()).abs() < 1e-12);
    }
    let area = pattern::signed_area(&pattern::sample_bulge_polyline(&seam, 0.01));
    let exact = 100.0 + 4.0 * 10.0 + std::f64::consts::PI;
    assert!((area - exact).abs() < 1e-4, "{area} vs {exact}");
}

fn piece(seam: Option<f64>, isolines: Option<f64>) -> (Mesh, Vec<[f64; 2]>, Piece) {
    let mesh = generate::saddle(16, 2.0, 0.8);
    let uv = flatten(&mesh);
    let options = PieceOptions {
        name: "FRONT & <BACK>".to_string(),
        seam_allowance: seam,
        isoline_spacing: isolines,
        ..PieceOptions::default()
    };
    let p = Piece::new(&mesh, &uv, &options).unwrap();
    (mesh, uv, p)
}

#[test]
fn pattern_svg_is_well_formed_xml_at_true_scale() {
    let (_, _, p) = piece(Some(0.05), Some(0.25));
    for (units, scale) in [(Units::Mm, 100.0), (Units::Cm, 10.0), (Units::In, 1.0)] {
        let options = SvgOptions {
            units,
            scale,
            ..SvgOptions::default()
        };
        let text = export::pattern_svg(&p, &options).unwrap();
        let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "svg");
        let suffix = units.suffix();
        let width = root.attribute("width").unwrap();
        let height = root.attribute("height").unwrap();
        assert!(width.ends_with(suffix) && height.ends_with(suffix));
        let view: Vec<f64> = root
            .attribute("viewBox")
            .unwrap()
            .split(' ')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(
            view[2],
            width.trim_end_matches(suffix).parse::<f64>().unwrap()
        );
        assert_eq!(
            view[3],
            height.trim_end_matches(suffix).parse::<f64>().unwrap()
        );
        // True scale: the drawing is the cut line's extent times the scale plus the margins.
        let (lo, hi) = pattern::bounds(&p.cut_polygon());
        assert!((view[2] - (scale * (hi[0] - lo[0]) + 20.0)).abs() < 1e-5);
        let ids: Vec<&str> = doc
            .descendants()
            .filter_map(|n| n.attribute("id"))
            .collect();
        for id in [
            "cut_line",
            "sew_line",
            "grain_line",
            "isolines",
            "isolines_u",
            "isolines_v",
            "labels",
        ] {
            assert!(ids.contains(&id), "group {id} missing");
        }
        let group = |id: &str| {
            doc.descendants()
                .find(|n| n.attribute("id") == Some(id))
                .unwrap()
        };
        assert_eq!(
            group("cut_line")
                .children()
                .filter(|n| n.has_tag_name("path"))
                .count(),
            1
        );
        assert_eq!(
            group("sew_line")
                .children()
                .filter(|n| n.has_tag_name("polygon"))
                .count(),
            1
        );
        let drawn = group("isolines_u")
            .children()
            .filter(|n| n.is_element())
            .count()
            + group("isolines_v")
                .children()
                .filter(|n| n.is_element())
                .count();
        assert_eq!(drawn, p.isolines.len());
        let label = group("labels")
            .children()
            .find(|n| n.has_tag_name("text"))
            .unwrap();
        assert_eq!(label.text(), Some("FRONT & <BACK>"));
        // The sew line's first point is the outline's first point, mapped.
        let pts = group("sew_line")
            .children()
            .find(|n| n.has_tag_name("polygon"))
            .unwrap();
        let first: Vec<f64> = pts
            .attribute("points")
            .unwrap()
            .split(' ')
            .next()
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        let o = p.outline.points[0];
        assert!((first[0] - (scale * o[0] - (scale * lo[0] - 10.0))).abs() < 2e-6);
        assert!((first[1] - (scale * hi[1] + 10.0 - scale * o[1])).abs() < 2e-6);
    }
}

#[test]
fn field_svgs_colour_every_face_and_carry_a_legend() {
    let (mesh, uv, _) = piece(None, None);
    let metrics =
        weft::metrics::face_metrics(&mesh, &weft::geometry::FaceGeometry::new(&mesh), &uv);
    for field in [FaceField::Shear, FaceField::ChebyshevError] {
        let text = export::field_svg(&mesh, &uv, &metrics, field, &SvgOptions::default()).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        let faces = doc
            .descendants()
            .find(|n| n.attribute("id") == Some("faces"))
            .unwrap();
        assert_eq!(
            faces
                .children()
                .filter(|n| n.has_tag_name("polygon"))
                .count(),
            mesh.triangle_count()
        );
        let legend = doc
            .descendants()
            .find(|n| n.attribute("id") == Some("legend"))
            .unwrap();
        let ticks: Vec<f64> = legend
            .descendants()
            .filter_map(|n| n.attribute("data-value"))
            .map(|v| v.parse().unwrap())
            .collect();
        let max = metrics
            .iter()
            .map(|m| {
                if field == FaceField::Shear {
                    m.shear_deg()
                } else {
                    m.error
                }
            })
            .fold(0.0f64, f64::max);
        assert_eq!(ticks.first(), Some(&0.0));
        assert!(
            (ticks.last().unwrap() - max).abs() <= 1e-12 * max.max(1.0),
            "{ticks:?} vs {max}"
        );
        assert!(max > 0.0);
    }
}

const EZDXF_SCRIPT: &str = r#"
import json, sys
try:
    import ezdxf
except ImportError:
    print("NO_EZDXF"); sys.exit(0)
doc = ezdxf.readfile(sys.argv[1])
def entity(e):
    d = {"type": e.dxftype(), "layer": e.dxf.layer}
    if e.dxftype() == "POLYLINE":
        d["closed"] = e.is_closed
        d["points"] = [[v.dxf.location.x, v.dxf.location.y, v.dxf.bulge] for v in e.vertices]
    elif e.dxftype() == "LINE":
        d["points"] = [[e.dxf.start.x, e.dxf.start.y, 0.0], [e.dxf.end.x, e.dxf.end.y, 0.0]]
    elif e.dxftype() == "TEXT":
        d["text"] = e.dxf.text
    elif e.dxftype() == "INSERT":
        d["name"] = e.dxf.name
    return d
out = {
    "version": doc.dxfversion,
    "insunits": doc.header.get("$INSUNITS"),
    "measurement": doc.header.get("$MEASUREMENT"),
    "layers": sorted(l.dxf.name for l in doc.layers),
    "modelspace": [entity(e) for e in doc.modelspace()],
    "blocks": {b.name: [entity(e) for e in b] for b in doc.blocks if not b.name.startswith("*")},
    "audit_errors": len(doc.audit().errors),
}
print(json.dumps(out))
"#;

/// Runs the ezdxf reader on `path`; None (with a message) when python3 or ezdxf is missing.
fn ezdxf_read(path: &Path) -> Option<serde_json::Value> {
    let out = match Command::new("python3")
        .arg("-c")
        .arg(EZDXF_SCRIPT)
        .arg(path)
        .output()
    {
        Ok(o) => o,
        Err(e) => {
            eprintln!(
                "SKIPPED: python3 is not available ({e}); pip install -r tests/requirements.txt"
            );
            return None;
        }
    };
    let stdout = String::from_utf8_lossy(&out.stdout);
    if stdout.trim() == "NO_EZDXF" {
        eprintln!(
            "SKIPPED: the ezdxf reader is not installed; pip install -r tests/requirements.txt"
        );
        return None;
    }
    assert!(
        out.status.success(),
        "ezdxf failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(serde_json::from_str(&stdout).expect("ezdxf script prints JSON"))
}

fn points(e: &serde_json::Value) -> Vec<[f64; 3]> {
    e["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            [
                p[0].as_f64().unwrap(),
                p[1].as_f64().unwrap(),
                p[2].as_f64().unwrap(),
            ]
        })
        .collect()
}

fn on_layer<'a>(entities: &'a serde_json::Value, layer: &str) -> Vec<&'a serde_json::Value> {
    entities
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["layer"] == layer)
        .collect()
}

#[test]
fn plain_dxf_reads_back_in_ezdxf_with_layers_entities_and_coordinates() {
    let (_, _, p) = piece(Some(0.05), Some(0.25));
    let dir = scratch("plain");
    let path = dir.join("piece.dxf");
    let scale = 100.0;
    export::write_dxf(
        &path,
        &p,
        &DxfOptions {
            units: Units::Mm,
            scale,
            astm: false,
        },
    )
    .unwrap();
    let Some(doc) = ezdxf_read(&path) else { return };
    assert_eq!(doc["version"], "AC1009");
    assert_eq!(doc["insunits"], 4);
    assert_eq!(doc["measurement"], 1);
    assert_eq!(doc["audit_errors"], 0);
    for layer in export::dxf::PLAIN_LAYERS {
        assert!(
            doc["layers"].as_array().unwrap().iter().any(|l| l == layer),
            "{layer}"
        );
    }
    let ms = &doc["modelspace"];
    let sew = on_layer(ms, "SEW_LINE");
    assert_eq!(sew.len(), 1);
    assert_eq!(sew[0]["closed"], true);
    let got = points(sew[0]);
    assert_eq!(got.len(), p.outline.points.len());
    for (g, o) in got.iter().zip(&p.outline.points) {
        // ezdxf parses to within one ulp of the written shortest round-trip text.
        assert!(
            (g[0] - scale * o[0]).abs() <= 1e-13 * scale
                && (g[1] - scale * o[1]).abs() <= 1e-13 * scale
        );
    }
    let cut = on_layer(ms, "CUT_LINE");
    let seam = p.seam_allowance.as_ref().unwrap();
    let got = points(cut[0]);
    assert_eq!(got.len(), seam.len());
    for (g, s) in got.iter().zip(seam) {
        assert!(
            (g[0] - scale * s[0]).abs() <= 1e-13 * scale
                && (g[1] - scale * s[1]).abs() <= 1e-13 * scale
                && (g[2] - s[2]).abs() <= 1e-15,
            "vertices and bulges: {g:?} vs {s:?}"
        );
    }
    let grain = on_layer(ms, "GRAIN_LINE");
    assert_eq!(grain[0]["type"], "LINE");
    let g = points(grain[0]);
    for (q, w) in g.iter().zip(&p.grain) {
        assert!((q[0] - scale * w[0]).abs() <= 1e-13 * scale);
        assert!((q[1] - scale * w[1]).abs() <= 1e-13 * scale);
    }
    let nu = p
        .isolines
        .iter()
        .filter(|l| l.axis == weft::Axis::U)
        .count();
    assert_eq!(on_layer(ms, "ISOLINES_U").len(), nu);
    assert_eq!(on_layer(ms, "ISOLINES_V").len(), p.isolines.len() - nu);
    assert_eq!(on_layer(ms, "LABELS")[0]["text"], "FRONT & <BACK>");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn astm_dxf_has_the_aama_layers_a_block_and_the_piece_name() {
    let (_, _, p) = piece(Some(0.05), Some(0.5));
    let dir = scratch("astm");
    let path = dir.join("piece.dxf");
    export::write_dxf(
        &path,
        &p,
        &DxfOptions {
            units: Units::In,
            scale: 1.0,
            astm: true,
        },
    )
    .unwrap();
    let Some(doc) = ezdxf_read(&path) else { return };
    assert_eq!(doc["insunits"], 1);
    assert_eq!(doc["measurement"], 0);
    assert_eq!(doc["audit_errors"], 0);
    let block_name = export::dxf::block_name(&p.name);
    let block = &doc["blocks"][&block_name];
    assert!(
        block.is_array(),
        "block {block_name} missing: {}",
        doc["blocks"]
    );
    let boundary = on_layer(block, "1")
        .into_iter()
        .filter(|e| e["type"] == "POLYLINE")
        .collect::<Vec<_>>();
    assert_eq!(boundary.len(), 1);
    assert!(
        points(boundary[0]).iter().all(|v| v[2] == 0.0),
        "ASTM boundary without bulges"
    );
    let sew = on_layer(block, "14");
    assert_eq!(points(sew[0]).len(), p.outline.points.len());
    assert_eq!(on_layer(block, "7")[0]["type"], "LINE");
    assert_eq!(on_layer(block, "8").len(), p.isolines.len());
    let texts: Vec<&str> = on_layer(block, "1")
        .iter()
        .filter_map(|e| e["text"].as_str())
        .collect();
    assert!(texts.contains(&"Piece Name: FRONT & <BACK>"), "{texts:?}");
    let ms = doc["modelspace"].as_array().unwrap();
    assert!(ms
        .iter()
        .any(|e| e["type"] == "INSERT" && e["name"] == block_name.as_str()));
    assert!(ms.iter().any(|e| e["text"] == "Units: ENGLISH"));
    // The sampled boundary stays at distance D from the sew line.
    let sew_pts: Vec<[f64; 2]> = points(sew[0]).iter().map(|v| [v[0], v[1]]).collect();
    for v in points(boundary[0]) {
        let d = distance_to_polygon([v[0], v[1]], &sew_pts);
        assert!((d - 0.05).abs() < 1e-9, "{d}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn weft_cli(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_weft"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn cli_export_and_flatten_write_pattern_files() {
    let dir = scratch("cli");
    let mesh = generate::saddle(8, 2.0, 0.8);
    weft::io::write_obj(
        dir.join("in.obj"),
        &mesh,
        &vec![[0.0, 0.0]; mesh.vertex_count()],
    )
    .unwrap();
    let o = weft_cli(
        &dir,
        &[
            "flatten",
            "in.obj",
            "-o",
            "flat.obj",
            "-q",
            "--svg",
            "piece.svg",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(dir.join("piece.svg")).expect("--svg writes the SVG");
    roxmltree::Document::parse(&svg).unwrap();
    // No SVG unless asked for; --no-pattern is still accepted.
    for extra in [None, Some("--no-pattern")] {
        let mut args = vec!["flatten", "in.obj", "-o", "flat2.obj", "-q"];
        args.extend(extra);
        let o = weft_cli(&dir, &args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(
            !dir.join("pattern.svg").exists(),
            "{args:?} wrote pattern.svg"
        );
    }
    let o = weft_cli(
        &dir,
        &[
            "export",
            "flat.obj",
            "--svg",
            "p.svg",
            "--dxf",
            "p.dxf",
            "--astm",
            "--seam-allowance",
            "0.1",
            "--isolines",
            "0.25",
            "--units",
            "cm",
            "--scale",
            "10",
            "--name",
            "SLEEVE",
            "--shear-svg",
            "shear.svg",
            "--error-svg",
            "error.svg",
            "-q",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["p.svg", "shear.svg", "error.svg"] {
        let text = std::fs::read_to_string(dir.join(f)).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        assert!(
            doc.root_element()
                .attribute("width")
                .unwrap()
                .ends_with("cm"),
            "{f}"
        );
    }
    let dxf = std::fs::read_to_string(dir.join("p.dxf")).unwrap();
    assert!(dxf.contains("$INSUNITS\n 70\n5\n") && dxf.contains("Piece Name: SLEEVE"));
    let o = weft_cli(&dir, &["export", "in_missing.obj"]);
    assert_eq!(o.status.code(), Some(2));
    let o = weft_cli(
        &dir,
        &[
            "export",
            "flat.obj",
            "--seam-allowance",
            "-1",
            "--svg",
            "x.svg",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_large_obj_is_written_in_order_and_reads_back_bit_for_bit_for_any_thread_count() {
    // 20402 vertices and 40000 faces: more lines than one formatting task or one batch
    // holds, so blocks formatted side by side must come out in order.
    let (mesh, _) = generate::irregular(100, 200, 0.3, 5, |s, t| [s, 2.0 * t, s * t]);
    let uv: Vec<[f64; 2]> = mesh
        .positions()
        .iter()
        .map(|p| [p[0] * std::f64::consts::PI, p[1] / 3.0 - 1e-7])
        .collect();
    let text = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| weft::io::obj::to_obj_string(&mesh, &uv))
            .unwrap()
    };
    let one = text(1);
    assert!(
        one == text(2) && one == text(8),
        "the bytes depend on the thread count"
    );
    let (back, back_uv) = weft::io::read_obj_with_uv_str(&one).unwrap();
    assert!(back == mesh, "positions or faces changed");
    let back_uv = back_uv.expect("every corner names its vertex's vt");
    assert!(back_uv
        .iter()
        .zip(&uv)
        .all(|(a, b)| a[0].to_bits() == b[0].to_bits() && a[1].to_bits() == b[1].to_bits()));
    // Line k after the header is vertex k, then vt k, then face k.
    let body: Vec<&str> = one.lines().filter(|l| !l.starts_with('#')).collect();
    let nv = mesh.vertex_count();
    assert_eq!(body.len(), 2 * nv + mesh.triangle_count());
    let t = mesh.triangles()[mesh.triangle_count() - 1];
    assert_eq!(
        body[body.len() - 1],
        format!("f {0}/{0} {1}/{1} {2}/{2}", t[0] + 1, t[1] + 1, t[2] + 1)
    );
    assert!(body[nv - 1].starts_with("v ") && body[nv].starts_with("vt "));
}
