//! `weft garment`: the files it writes, its JSON report, and bad garment files refused with
//! exit 2 and nothing written to OUTDIR.

use crate::cli_common::*;
use crate::temp_dir::TempDir;
use std::path::Path;
use weft::{generate, Mesh};

const NX: usize = 12;
const NY: usize = 18;

fn obj_text(mesh: &Mesh) -> String {
    let mut s = String::new();
    for p in mesh.positions() {
        s += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for t in mesh.triangles() {
        s += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    s
}

fn column(i: usize) -> Vec<u32> {
    (0..=NY).map(|j| generate::grid_index(NX, i, j)).collect()
}

/// The bodice's meshes in `dir` and a garment file whose seams are `seams` (JSON).
fn bodice_dir(seams: &str) -> TempDir {
    let dir = TempDir::new("garment");
    let [front, back] = generate::bodice_tube(NX, NY);
    std::fs::create_dir_all(dir.path().join("meshes")).unwrap();
    dir.write("meshes/front.obj", obj_text(&front));
    dir.write("meshes/back.obj", obj_text(&back));
    dir.write(
        "bodice.json",
        format!(
            r#"{{"shrinkage": [2, 1],
                "pieces": [{{"name": "front", "mesh": "meshes/front.obj", "grain": [0, 1, 0]}},
                           {{"name": "back", "mesh": "meshes/back.obj", "grain": [0, 1, 0], "grain_at": 100}}],
                "seams": {seams}}}"#
        ),
    );
    dir
}

fn good_seams() -> String {
    format!(
        r#"[{{"name": "right", "a": {{"piece": "front", "vertices": {:?}}}, "b": {{"piece": "back", "vertices": {:?}}}}},
            {{"name": "left", "a": {{"piece": "back", "vertices": {:?}}}, "b": {{"piece": "front", "vertices": {:?}}}}}]"#,
        column(NX),
        column(0),
        column(NX),
        column(0)
    )
}

fn run_garment(dir: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["garment", "bodice.json", "-o", "out"];
    args.extend_from_slice(extra);
    weft(dir, &args)
}

#[test]
fn garment_writes_pieces_sheet_and_report() {
    let dir = bodice_dir(&good_seams());
    let o = run_garment(dir.path(), &["--json", "--scale", "1000"]);
    assert_eq!(o.status.code(), Some(0), "{}", printed(&o));
    let report: serde_json::Value =
        serde_json::from_slice(&o.stdout).expect("one JSON object on stdout");
    let pieces = report["pieces"].as_array().unwrap();
    assert_eq!(pieces.len(), 2);
    for p in pieces {
        for field in [
            "error_avg",
            "error_sum",
            "face_error_max",
            "flipped",
            "overlaps",
            "max_shear_deg",
            "separate_error_avg",
        ] {
            assert!(p[field].is_number(), "{field} in {p}");
        }
        assert!(p["grain"]["angle_deg"].as_f64().unwrap().abs() < 1.0, "{p}");
        assert_eq!(p["shrinkage"], serde_json::json!([2.0, 1.0]));
    }
    assert_eq!(pieces[1]["grain"]["vertex"], 100);
    let seams = report["seams"].as_array().unwrap();
    assert_eq!(seams.len(), 2);
    for s in seams {
        let (a, b) = (
            s["uv_length_a"].as_f64().unwrap(),
            s["uv_length_b"].as_f64().unwrap(),
        );
        assert!(((a - b) / a).abs() <= 1e-3, "{s}");
        assert_eq!(s["difference"].as_f64().unwrap(), a - b);
        let l3 = s["length_3d"].as_f64().unwrap();
        assert!((l3 - 0.601).abs() < 1e-3, "{s}");
    }
    let out = dir.path().join("out");
    for name in ["front", "back"] {
        let (mesh, uv) = weft::io::read_obj_with_uv(&out.join(format!("{name}.obj"))).unwrap();
        let uv = uv.expect("vt per vertex");
        assert_eq!(mesh.vertex_count(), (NX + 1) * (NY + 1));
        assert!(uv.iter().all(|w| w[0].is_finite() && w[1].is_finite()));
    }
    let svg = std::fs::read_to_string(out.join("garment.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    let groups: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("data-piece").is_some())
        .collect();
    assert_eq!(groups.len(), 2);
    // 0.61 m seams (scale 1000: mm), a notch every 100 mm and at both ends: 8 per side;
    // each piece has one side of each of the two seams.
    for g in &groups {
        let notches = g
            .descendants()
            .filter(|n| n.attribute("class") == Some("notches"))
            .flat_map(|n| n.children().filter(|c| c.has_tag_name("line")))
            .count();
        assert_eq!(notches, 16, "{:?}", g.attribute("data-piece"));
        assert!(g
            .descendants()
            .any(|n| n.attribute("class") == Some("grain_line")));
    }
    // Side by side: the pieces' x ranges do not overlap.
    let ranges: Vec<(f64, f64)> = groups
        .iter()
        .map(|g| {
            let cut = g
                .descendants()
                .find(|n| n.attribute("class") == Some("cut_line"))
                .unwrap();
            let xs: Vec<f64> = cut
                .attribute("points")
                .unwrap()
                .split(' ')
                .map(|p| p.split(',').next().unwrap().parse().unwrap())
                .collect();
            (
                xs.iter().cloned().fold(f64::MAX, f64::min),
                xs.iter().cloned().fold(f64::MIN, f64::max),
            )
        })
        .collect();
    assert!(ranges[0].1 < ranges[1].0, "{ranges:?}");
    let dxf = std::fs::read_to_string(out.join("garment.dxf")).unwrap();
    for needle in [
        "\n  2\nfront\n",
        "\n  2\nback\n",
        "Piece Name: front",
        "Piece Name: back",
    ] {
        assert!(dxf.contains(needle), "DXF lacks {needle:?}");
    }
    assert_eq!(dxf.matches("\n  0\nINSERT\n").count(), 2);
    assert_eq!(
        dxf.matches("\n  0\nLINE\n  8\n4\n").count(),
        32,
        "notches on layer 4"
    );
    assert!(dxf.ends_with("  0\nEOF\n"));
}

#[test]
fn garment_output_does_not_depend_on_the_thread_count() {
    let dir = bodice_dir(&good_seams());
    let mut files = Vec::new();
    for threads in ["1", "2"] {
        let o = std::process::Command::new(BIN)
            .args(["garment", "bodice.json", "-o", threads, "-q"])
            .current_dir(dir.path())
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", printed(&o));
        let read = |f: &str| std::fs::read(dir.path().join(threads).join(f)).unwrap();
        files.push([
            read("front.obj"),
            read("back.obj"),
            read("garment.svg"),
            read("garment.dxf"),
        ]);
    }
    assert!(
        files[0] == files[1],
        "outputs differ between 1 and 2 threads"
    );
}

#[test]
fn bad_garment_files_exit_2_and_write_nothing() {
    let n = (NX + 1) * (NY + 1);
    let side = |piece: &str, v: &[u32]| format!(r#"{{"piece": "{piece}", "vertices": {v:?}}}"#);
    let seam = |a: String, b: String| format!(r#"[{{"name": "right", "a": {a}, "b": {b}}}]"#);
    let (c0, cn) = (column(0), column(NX));
    let cases = [
        ("[{", "missing field `a`".to_string()),
        (
            &*seam(side("frnt", &cn), side("back", &c0)),
            "seam \"right\" side a names piece \"frnt\"".to_string(),
        ),
        (
            &*seam(side("front", &[cn[0], n as u32]), side("back", &c0[..2])),
            format!("seam \"right\" side a (piece \"front\"): vertex {n} is out of range"),
        ),
        (
            &*seam(side("front", &cn), side("back", &[0, 2])),
            "seam \"right\" side b (piece \"back\") is not an edge path: vertices 0 and 2"
                .to_string(),
        ),
        (
            &*format!(
                r#"[{{"name": "right", "a": {}, "b": {}}}, {{"name": "again", "a": {}, "b": {}}}]"#,
                side("front", &cn),
                side("back", &c0),
                side("front", &cn[3..6]),
                side("back", &column(NX)[3..6])
            ),
            "seam \"again\" side a (piece \"front\") claims the edge".to_string(),
        ),
    ];
    for (seams, expect) in cases {
        let seams: String = seams.to_string();
        let dir = bodice_dir(&seams);
        let o = run_garment(dir.path(), &[]);
        let text = printed(&o);
        assert_eq!(o.status.code(), Some(2), "{text}");
        assert!(text.starts_with("weft: error: "), "{text}");
        assert!(text.contains("bodice.json"), "{text}");
        assert!(text.contains(&expect), "{text}\n  lacks {expect:?}");
        assert!(!text.contains("panicked"), "{text}");
        assert!(
            !dir.path().join("out").exists(),
            "{seams}: OUTDIR was created"
        );
    }
    // A missing mesh names the piece and the file.
    let dir = bodice_dir(&good_seams());
    std::fs::remove_file(dir.path().join("meshes/back.obj")).unwrap();
    let o = run_garment(dir.path(), &[]);
    assert_eq!(o.status.code(), Some(2), "{}", printed(&o));
    assert!(
        printed(&o).contains("piece \"back\": mesh meshes/back.obj"),
        "{}",
        printed(&o)
    );
    assert!(!dir.path().join("out").exists());
}
