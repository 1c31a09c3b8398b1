//! The file readers never hand on a different or partial piece: a UTF-8 byte-order mark and
//! non-UTF-8 bytes in comments and names are accepted; header counts that disagree with the
//! data (binary STL, OFF), a binary STL that is not 84 + 50·n bytes, and a homogeneous
//! w = 0 are refused (exit 2) with a message naming the file, the line or facet and the
//! counts. Each case is checked through the library and through `weft check` / `weft flatten`.

use crate::cli_common::{flatten_quietly, printed, weft};
use crate::robustness_common::{bits, curved_grid, grid, obj, TempDir};
use std::path::Path;
use weft::{ErrorKind, Mesh};

const BOM: &[u8] = b"\xEF\xBB\xBF";

fn with_bom(text: &str) -> Vec<u8> {
    [BOM, text.as_bytes()].concat()
}

/// The 2 x 2-cell grid bent to z = x y / 4 (values exact in f32): 9 vertices, 8 faces.
fn bent_grid() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let (mut p, t) = grid(2, 2);
    for q in &mut p {
        q[2] = 0.25 * q[0] * q[1];
    }
    (p, t)
}

fn off(p: &[[f64; 3]], t: &[[u32; 3]], header: &str) -> String {
    let mut s = format!("{header}{} {} 0\n", p.len(), t.len());
    for q in p {
        s.push_str(&format!("{:?} {:?} {:?}\n", q[0], q[1], q[2]));
    }
    for f in t {
        s.push_str(&format!("3 {} {} {}\n", f[0], f[1], f[2]));
    }
    s
}

fn ascii_stl(p: &[[f64; 3]], t: &[[u32; 3]], name: &[u8]) -> Vec<u8> {
    let mut s = [b"solid ", name, b"\n"].concat();
    for f in t {
        s.extend_from_slice(b"  facet normal 0 0 1\n    outer loop\n");
        for &v in f {
            let q = p[v as usize];
            s.extend(
                format!(
                    "      vertex {} {} {}\n",
                    q[0] as f32, q[1] as f32, q[2] as f32
                )
                .bytes(),
            );
        }
        s.extend_from_slice(b"    endloop\n  endfacet\n");
    }
    s.extend_from_slice(&[b"endsolid ", name, b"\n"].concat());
    s
}

/// A binary STL whose header text is `header` (padded with blanks to 80 bytes) and whose
/// count field says `claimed`.
fn binary_stl(p: &[[f64; 3]], t: &[[u32; 3]], header: &[u8], claimed: u32) -> Vec<u8> {
    let mut out = header.to_vec();
    out.resize(80, b' ');
    out.extend(claimed.to_le_bytes());
    for f in t {
        out.extend([0u8; 12]);
        for &v in f {
            for c in p[v as usize] {
                out.extend((c as f32).to_le_bytes());
            }
        }
        out.extend([0u8; 2]);
    }
    out
}

/// `weft flatten INPUT -o INPUT.flat.obj -q`: the exit code, stderr, and the output file
/// (None when not written).
fn flatten(dir: &TempDir, input: &Path) -> (Option<i32>, String, Option<Vec<u8>>) {
    let out = input.with_extension("flat.obj");
    let _ = std::fs::remove_file(&out);
    let o = flatten_quietly(dir.path(), input, &out);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        std::fs::read(&out).ok(),
    )
}

/// `weft check INPUT`: the exit code and everything printed.
fn check(dir: &TempDir, input: &Path) -> (Option<i32>, String) {
    let o = weft(dir.path(), &["check", input.to_str().unwrap()]);
    (o.status.code(), printed(&o))
}

/// Both files read to the same mesh, `weft check` reports the same counts and `weft flatten`
/// writes byte-identical output (which holds the uv bit for bit).
fn assert_same_piece(dir: &TempDir, plain: &Path, other: &Path, vertices: usize, faces: usize) {
    let a = Mesh::from_file(plain).unwrap();
    let b = Mesh::from_file(other).unwrap_or_else(|e| panic!("{}: {e}", other.display()));
    assert_eq!((a.vertex_count(), a.triangle_count()), (vertices, faces));
    assert_eq!(a, b, "{}", other.display());
    let counts = format!("mesh: {vertices} vertices, {faces} faces");
    for input in [plain, other] {
        let (code, all) = check(dir, input);
        assert_eq!(code, Some(0), "{all}");
        assert!(all.contains(&counts), "{all}");
    }
    let (code_a, err_a, out_a) = flatten(dir, plain);
    let (code_b, err_b, out_b) = flatten(dir, other);
    assert_eq!((code_a, code_b), (Some(0), Some(0)), "{err_a}{err_b}");
    let (out_a, out_b) = (out_a.unwrap(), out_b.unwrap());
    assert!(out_a.len() > 100);
    assert!(out_a == out_b, "{}: flattened differently", other.display());
}

/// The library refuses with InvalidMesh and `weft check` / `weft flatten` exit 2 without
/// output; every message contains each needle.
fn assert_refused(dir: &TempDir, input: &Path, needles: &[&str]) {
    let e = Mesh::from_file(input).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidMesh, "{}", e.message);
    let path = input.to_str().unwrap();
    for n in needles.iter().chain([&path]) {
        assert!(
            e.message.contains(n),
            "library: {n:?} not in {:?}",
            e.message
        );
    }
    let (code, all) = check(dir, input);
    assert_eq!(code, Some(2), "{all}");
    let (fcode, ferr, out) = flatten(dir, input);
    assert_eq!(fcode, Some(2), "{ferr}");
    assert!(out.is_none());
    assert!(ferr.starts_with("weft: error:"), "{ferr}");
    for n in needles.iter().chain([&path]) {
        assert!(all.contains(n), "check: {n:?} not in {all:?}");
        assert!(ferr.contains(n), "flatten: {n:?} not in {ferr:?}");
    }
    assert!(!ferr.contains("panicked") && !all.contains("panicked"));
}

#[test]
fn a_bom_before_the_first_vertex_changes_nothing_in_obj() {
    let dir = TempDir::new("readers");
    let (p, t) = curved_grid();
    let text = obj(&p, &t);
    // Without and with a vertex no face uses: a hidden first vertex either shifted every
    // face onto its neighbour (and flattened another piece) or left a face out of range.
    let unused = format!("{text}v 9 9 9\n");
    for (name, text, vertices) in [("grid", &text, p.len()), ("unused", &unused, p.len() + 1)] {
        let plain = dir.write(&format!("{name}.obj"), text);
        let bom = dir.write(&format!("{name}-bom.obj"), with_bom(text));
        assert_same_piece(&dir, &plain, &bom, vertices, t.len());
        assert_eq!(Mesh::from_file(&bom).unwrap().positions()[0], p[0]);
        let (mesh, uv) = weft::io::read_obj_with_uv(&bom).unwrap();
        assert_eq!((mesh.vertex_count(), uv), (vertices, None));
        let s = String::from_utf8(with_bom(text)).unwrap();
        assert_eq!(weft::io::read_obj_str(&s).unwrap().vertex_count(), vertices);
    }
}

#[test]
fn a_bom_is_accepted_in_off_and_ascii_stl() {
    let dir = TempDir::new("readers");
    let (p, t) = curved_grid();
    for header in ["OFF\n", ""] {
        let text = off(&p, &t, header);
        let plain = dir.write("piece.off", &text);
        let bom = dir.write("piece-bom.off", with_bom(&text));
        assert_same_piece(&dir, &plain, &bom, p.len(), t.len());
        let s = String::from_utf8(with_bom(&text)).unwrap();
        assert_eq!(weft::io::read_off_str(&s).unwrap().vertex_count(), p.len());
    }
    let stl = ascii_stl(&p, &t, b"piece");
    let plain = dir.write("piece.stl", &stl);
    let bom = dir.write("piece-bom.stl", [BOM, &stl].concat());
    assert_same_piece(&dir, &plain, &bom, p.len(), t.len());
}

#[test]
fn a_binary_stl_count_below_its_facets_reads_every_facet() {
    let dir = TempDir::new("readers");
    let (p, t) = bent_grid();
    let plain = dir.write("right.stl", binary_stl(&p, &t, b"weft test", 8));
    // 4: a wrong count; 0: what streaming exporters write (they cannot seek back).
    for claimed in [4, 0] {
        let path = dir.write(
            &format!("count{claimed}.stl"),
            binary_stl(&p, &t, b"x", claimed),
        );
        assert_same_piece(&dir, &plain, &path, 9, 8);
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(
            weft::io::read_stl_bytes(&bytes).unwrap().triangle_count(),
            8
        );
    }
}

#[test]
fn a_binary_stl_whose_header_begins_with_solid_is_binary() {
    let dir = TempDir::new("readers");
    let (p, t) = bent_grid();
    let plain = dir.write("plain.stl", binary_stl(&p, &t, b"weft test", 8));
    for claimed in [8, 0] {
        let name = format!("solid{claimed}.stl");
        let solid = dir.write(
            &name,
            binary_stl(&p, &t, b"solid piece exported by CAD", claimed),
        );
        assert_same_piece(&dir, &plain, &solid, 9, 8);
    }
}

#[test]
fn a_truncated_binary_stl_is_refused_naming_the_path_and_sizes() {
    let dir = TempDir::new("readers");
    let (p, t) = bent_grid();
    let full = binary_stl(&p, &t, b"weft test", 8);
    assert_eq!(full.len(), 484);
    // Cut inside facet 6: 6 whole facets and 30 bytes of the seventh.
    let cut = dir.write("cut.stl", &full[..84 + 6 * 50 + 30]);
    assert_refused(
        &dir,
        &cut,
        &[
            "414 bytes",
            "84 + 50",
            "6 whole facets",
            "30 bytes",
            "claims 8 facets",
        ],
    );
    // Cut between facets: the size is 84 + 50·6, but the header claims 8.
    let short = dir.write("short.stl", &full[..84 + 6 * 50]);
    assert_refused(&dir, &short, &["claims 8 facets", "384 bytes", "holds 6"]);
    // Shorter than the header.
    let tiny = dir.write("tiny.stl", &full[..40]);
    assert_refused(&dir, &tiny, &["40 bytes", "84-byte header"]);
}

#[test]
fn a_non_finite_binary_stl_coordinate_names_the_facet() {
    let dir = TempDir::new("readers");
    let (p, t) = bent_grid();
    let mut bytes = binary_stl(&p, &t, b"weft test", 8);
    // Facet 5, second corner, y.
    let at = 84 + 5 * 50 + 12 + 12 + 4;
    bytes[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    let path = dir.write("nan.stl", &bytes);
    assert_refused(&dir, &path, &["facet 5", "not finite"]);
}

#[test]
fn ascii_stl_errors_name_the_path_line_and_facet() {
    let dir = TempDir::new("readers");
    let (p, t) = bent_grid();
    let good = String::from_utf8(ascii_stl(&p, &t, b"piece")).unwrap();
    // Line 12 is the second vertex of facet 1.
    assert!(good
        .lines()
        .nth(11)
        .unwrap()
        .trim_start()
        .starts_with("vertex"));
    let bad = dir.write("bad.stl", replace_line(&good, 12, "      vertex 1 2"));
    assert_refused(&dir, &bad, &["line 12:", "facet 1", "3 numbers"]);
    // The `endsolid` line is missing: a truncated file, not a piece with fewer facets.
    let cut = good.trim_end().rsplit_once('\n').unwrap().0;
    let cut = dir.write("cut.stl", cut);
    assert_refused(&dir, &cut, &["endsolid", "8 facets", "truncated"]);
    // A second solid is read too, not ignored.
    let (a, b) = (&t[..4], &t[4..]);
    let two = [ascii_stl(&p, a, b"a"), ascii_stl(&p, b, b"b")].concat();
    let two = dir.write("two.stl", two);
    let plain = dir.write("one.stl", ascii_stl(&p, &t, b"piece"));
    assert_same_piece(&dir, &plain, &two, 9, 8);
    let junk = [
        ascii_stl(&p, &t, b"piece"),
        b"facet normal 0 0 1\n".to_vec(),
    ]
    .concat();
    let junk = dir.write("junk.stl", junk);
    assert_refused(&dir, &junk, &["line 59:", "'facet'", "endsolid"]);
}

#[test]
fn stl_zero_and_minus_zero_are_one_vertex() {
    let dir = TempDir::new("readers");
    let (p, t) = bent_grid();
    let plain = dir.write("plain.stl", ascii_stl(&p, &t, b"piece"));
    let text = String::from_utf8(ascii_stl(&p, &t, b"piece")).unwrap();
    // Exporters print tiny negative values rounded as -0: the same point as 0.
    let mut seen = 0;
    let signed: Vec<String> = text
        .lines()
        .map(|l| match l.strip_prefix("      vertex 0 ") {
            Some(rest) => {
                seen += 1;
                format!(
                    "      vertex {} {rest}",
                    if seen % 2 == 0 { "-0" } else { "0" }
                )
            }
            None => l.to_string(),
        })
        .collect();
    assert!(seen >= 4);
    let signed = dir.write("signed.stl", signed.join("\n") + "\n");
    // Equal meshes (-0 == 0); the written `v` lines keep each vertex's first sign.
    let a = Mesh::from_file(&plain).unwrap();
    assert_eq!(Mesh::from_file(&signed).unwrap(), a);
    assert_eq!((a.vertex_count(), a.triangle_count()), (9, 8));
    let (code, all) = check(&dir, &signed);
    assert!(
        code == Some(0) && all.contains("mesh: 9 vertices, 8 faces"),
        "{all}"
    );
    let flat = |input: &Path| {
        let (code, err, _) = flatten(&dir, input);
        assert_eq!(code, Some(0), "{err}");
        let (_, uv) = weft::io::read_obj_with_uv(&input.with_extension("flat.obj")).unwrap();
        bits(&uv.unwrap())
    };
    assert_eq!(flat(&plain), flat(&signed));
}

#[test]
fn an_off_with_more_faces_than_its_header_claims_is_refused() {
    let dir = TempDir::new("readers");
    let (p, t) = bent_grid();
    let text = off(&p, &t, "OFF\n").replacen("9 8 0", "9 6 0", 1);
    let path = dir.write("under.off", &text);
    // Faces start on line 12 (header, counts, 9 vertices); face 6 is on line 18.
    assert_refused(&dir, &path, &["line 18", "claims 6 faces", "has 8"]);
}

#[test]
fn an_off_with_fewer_faces_or_vertices_than_its_header_claims_is_refused() {
    let dir = TempDir::new("readers");
    let (p, t) = bent_grid();
    let text = off(&p, &t, "OFF\n");
    let faces = dir.write("faces.off", text.replacen("9 8 0", "9 10 0", 1));
    assert_refused(&dir, &faces, &["before face 8", "claims 10 faces", "has 8"]);
    let cut: String = text.lines().take(2 + 7).map(|l| format!("{l}\n")).collect();
    let vertices = dir.write("vertices.off", cut);
    assert_refused(
        &dir,
        &vertices,
        &["before vertex 7", "claims 9 vertices", "has 7"],
    );
}

/// Text with every char below U+0100 written as its one Latin-1 byte.
fn latin1(text: &str) -> Vec<u8> {
    text.chars()
        .map(|c| u8::try_from(u32::from(c)).expect("a Latin-1 char"))
        .collect()
}

/// `text` with its line `n` (1-based) replaced by `line`.
fn replace_line(text: &str, n: usize, line: &str) -> String {
    let mut lines: Vec<&str> = text.lines().collect();
    lines[n - 1] = line;
    lines.join("\n") + "\n"
}

#[test]
fn non_utf8_bytes_in_comments_and_names_are_accepted() {
    let dir = TempDir::new("readers");
    let (p, t) = curved_grid();
    let text = obj(&p, &t);
    let plain = dir.write("plain.obj", &text);
    // Latin-1 "café" (0xE9) in every place that holds free text.
    let (head, faces) = text.split_at(text.find("\nf ").unwrap() + 1);
    let names = "g caf\u{e9} \u{e9}\nusemtl caf\u{e9}\ns caf\u{e9}\n";
    let faces = faces.replacen('\n', " # caf\u{e9}\n", 1);
    let text = format!("# caf\u{e9}\nmtllib caf\u{e9}.mtl\no caf\u{e9}\n{head}{names}{faces}");
    let path = dir.write("latin1.obj", latin1(&text));
    assert!(std::str::from_utf8(&std::fs::read(&path).unwrap()).is_err());
    assert_same_piece(&dir, &plain, &path, p.len(), t.len());

    let text = off(&p, &t, "OFF\n");
    let plain = dir.write("plain.off", &text);
    let path = dir.write(
        "latin1.off",
        latin1(&format!("# caf\u{e9}\n{text}# \u{e9}\u{ff}\n")),
    );
    assert_same_piece(&dir, &plain, &path, p.len(), t.len());

    let plain = dir.write("plain.stl", ascii_stl(&p, &t, b"piece"));
    let path = dir.write("latin1.stl", ascii_stl(&p, &t, b"caf\xe9"));
    assert_same_piece(&dir, &plain, &path, p.len(), t.len());
}

#[test]
fn non_utf8_bytes_in_numbers_and_keywords_are_refused_naming_the_line() {
    let dir = TempDir::new("readers");
    let (p, t) = curved_grid();
    let bad = replace_line(&obj(&p, &t), 3, "v 1.\u{e9} 0.0 0.0");
    let path = dir.write("bad.obj", latin1(&bad));
    assert_refused(&dir, &path, &["line 3:", "UTF-8"]);
    let bad = format!("{}\u{e9}\n", off(&p, &t, "OFF\n"));
    let path = dir.write("bad.off", latin1(&bad));
    let at = 2 + p.len() + t.len() + 1;
    assert_refused(&dir, &path, &[&format!("line {at}:"), "UTF-8"]);
    let bad = replace_line(
        &String::from_utf8(ascii_stl(&p, &t, b"x")).unwrap(),
        2,
        "facet \u{e9}",
    );
    let path = dir.write("bad.stl", latin1(&bad));
    assert_refused(&dir, &path, &["line 2:", "UTF-8"]);
}

#[test]
fn an_obj_vertex_with_w_zero_is_refused_naming_the_line() {
    let dir = TempDir::new("readers");
    let (p, t) = curved_grid();
    let text = obj(&p, &t);
    let w0 = replace_line(
        &text,
        2,
        &format!("v {:?} {:?} {:?} 0", p[1][0], p[1][1], p[1][2]),
    );
    let path = dir.write("w0.obj", w0);
    assert_refused(&dir, &path, &["line 2:", "w = 0", "non-zero"]);
    let word = replace_line(&text, 1, "v 0 0 0 one");
    let path = dir.write("wword.obj", word);
    assert_refused(&dir, &path, &["line 1:", "'one'"]);
}

#[test]
fn every_obj_reader_names_the_path() {
    let dir = TempDir::new("readers");
    let path = dir.write("bad.obj", "v 0 0 0\nv 1 0 0\nv 1 1\n");
    let e = weft::io::read_obj_split_by_uv(&path).unwrap_err();
    assert!(e.message.contains(path.to_str().unwrap()), "{}", e.message);
    assert!(e.message.contains("line 3"), "{}", e.message);
}

#[test]
fn the_corner_uv_reader_accepts_a_bom() {
    let dir = TempDir::new("readers");
    let (p, t) = curved_grid();
    let mut text = String::new();
    for (k, q) in p.iter().enumerate() {
        text.push_str(&format!("v {:?} {:?} {:?}\nvt {k} 0\n", q[0], q[1], q[2]));
    }
    for f in &t {
        let [a, b, c] = f.map(|i| i + 1);
        text.push_str(&format!("f {a}/{a} {b}/{b} {c}/{c}\n"));
    }
    let plain = dir.write("plain.obj", &text);
    let bom = dir.write("bom.obj", with_bom(&text));
    let (ma, ua) = weft::io::obj::read_obj_corner_uv(&plain).unwrap();
    let (mb, ub) = weft::io::obj::read_obj_corner_uv(&bom).unwrap();
    assert_eq!(ma, mb);
    assert_eq!(ua.texcoords, ub.texcoords);
    assert_eq!(ua.corners, ub.corners);
    assert_eq!(ma.vertex_count(), p.len());
}
