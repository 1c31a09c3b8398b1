//! The bad-input catalogue shared by `tests/integration/robustness_catalogue.rs` (Rust API)
//! and `tests/integration/cli_bad_inputs.rs` (the `weft` binary); `tests/c/test_bad_inputs.c`
//! holds the same cases for the C API. Every case is a file's bytes plus what a caller must
//! get back: the error kind (→ C status, → CLI exit 2) and the words the message must contain
//! (the vertex, face, edge or line at fault).
#![allow(dead_code)]

pub use super::temp_dir::TempDir;
use weft::ErrorKind;

/// One bad input.
pub struct Case {
    pub name: &'static str,
    /// File name (the extension picks the reader).
    pub file: &'static str,
    pub bytes: Vec<u8>,
    pub kind: ErrorKind,
    /// Substrings the message must contain.
    pub needles: Vec<&'static str>,
}

/// The 3 x 3-cell flat grid, 16 vertices (i, j) = 4 j + i at (i, j, 0), 18 faces: cell (i, j)
/// has faces 2 (3 j + i) = [a, a+1, a+5] and 2 (3 j + i) + 1 = [a, a+5, a+4], a = 4 j + i.
pub fn grid3() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    grid(3, 3)
}

pub fn grid(nx: u32, ny: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let mut p = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            p.push([i as f64, j as f64, 0.0]);
        }
    }
    let mut t = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let a = j * (nx + 1) + i;
            let (b, c) = (a + 1, a + nx + 1);
            t.push([a, b, c + 1]);
            t.push([a, c + 1, c]);
        }
    }
    (p, t)
}

/// A gently curved 6 x 5 grid (z = 0.1 x y), a valid disk with a non-trivial flattening.
pub fn curved_grid() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let (mut p, t) = grid(6, 5);
    for q in &mut p {
        q[0] *= 0.5;
        q[1] *= 0.5;
        q[2] = 0.3 * q[0] * q[1] - 0.1 * q[0] * q[0];
    }
    (p, t)
}

/// OBJ text with `{:?}` (round-trip) coordinates and 1-based indices.
pub fn obj(p: &[[f64; 3]], t: &[[u32; 3]]) -> String {
    let mut s = String::new();
    for q in p {
        s.push_str(&format!("v {:?} {:?} {:?}\n", q[0], q[1], q[2]));
    }
    for f in t {
        s.push_str(&format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1));
    }
    s
}

fn obj_case(
    name: &'static str,
    p: &[[f64; 3]],
    t: &[[u32; 3]],
    kind: ErrorKind,
    needles: Vec<&'static str>,
) -> Case {
    Case {
        name,
        file: "piece.obj",
        bytes: obj(p, t).into_bytes(),
        kind,
        needles,
    }
}

/// A closed tetrahedron (χ = 2, no boundary).
pub fn tetrahedron() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    let t = vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
    (p, t)
}

/// An open cylinder (tube): two boundary loops, χ = 0.
pub fn tube() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let (n, m) = (8u32, 2u32);
    let mut p = Vec::new();
    for j in 0..=m {
        for i in 0..n {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            p.push([a.cos(), a.sin(), j as f64]);
        }
    }
    let mut t = Vec::new();
    for j in 0..m {
        for i in 0..n {
            let (a, b) = (j * n + i, j * n + (i + 1) % n);
            let (c, d) = (a + n, b + n);
            t.push([a, b, d]);
            t.push([a, d, c]);
        }
    }
    (p, t)
}

/// Every mesh-file case of the catalogue.
pub fn file_cases() -> Vec<Case> {
    use ErrorKind::{InvalidMesh, NotDisk};
    let (p, t) = grid3();
    let mut cases = vec![
        Case {
            name: "empty file",
            file: "empty.obj",
            bytes: vec![],
            kind: InvalidMesh,
            needles: vec!["empty", "0 vertices"],
        },
        Case {
            name: "empty OFF file",
            file: "empty.off",
            bytes: vec![],
            kind: InvalidMesh,
            needles: vec!["line 1", "OFF header"],
        },
        Case {
            name: "comments only",
            file: "comments.obj",
            bytes: b"# nothing here\n\n".to_vec(),
            kind: InvalidMesh,
            needles: vec!["empty"],
        },
        Case {
            name: "garbage text",
            file: "garbage.obj",
            bytes: b"hello world\nthis is not a mesh\n".to_vec(),
            kind: InvalidMesh,
            needles: vec!["line 1", "'hello'"],
        },
        Case {
            name: "garbage bytes (not UTF-8)",
            file: "garbage.obj",
            bytes: b"v 0 0 0\n\xff\xfe\x00\x01binary".to_vec(),
            kind: InvalidMesh,
            needles: vec!["line 2", "UTF-8"],
        },
        Case {
            name: "garbage OFF",
            file: "garbage.off",
            bytes: b"OFF\nfour two zero\n".to_vec(),
            kind: InvalidMesh,
            needles: vec!["line 2", "'four'"],
        },
    ];
    // Truncated OBJ: the last face line cut after two corners, and a cut vertex line.
    let mut text = obj(&p, &t);
    text.truncate(text.trim_end().rfind(' ').unwrap());
    cases.push(Case {
        name: "truncated OBJ (face line cut)",
        file: "truncated.obj",
        bytes: text.into_bytes(),
        kind: InvalidMesh,
        needles: vec!["line 34", "at least 3 vertices"],
    });
    let mut text = obj(&p, &t);
    text.truncate(text.find("v 3.0 0.0").unwrap() + "v 3.0 0.0".len());
    cases.push(Case {
        name: "truncated OBJ (vertex line cut)",
        file: "truncated.obj",
        bytes: text.into_bytes(),
        kind: InvalidMesh,
        needles: vec!["line 4", "needs 3 numbers"],
    });
    cases.push(Case {
        name: "truncated OFF",
        file: "truncated.off",
        bytes: b"OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 3\n3 0 3".to_vec(),
        kind: InvalidMesh,
        needles: vec!["line 8", "face 1"],
    });
    let mut t2 = t.clone();
    t2[5][2] = 98; // 1-based 99 in the file, line 16 + 5 + 1
    cases.push(obj_case(
        "index out of range",
        &p,
        &t2,
        InvalidMesh,
        vec!["line 22", "vertex 99", "16"],
    ));
    cases.push(Case {
        name: "index out of range (OFF)",
        file: "range.off",
        bytes: b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n".to_vec(),
        kind: InvalidMesh,
        needles: vec!["line 6", "face 0", "vertex 7"],
    });
    for (name, value, what) in [
        ("NaN coordinate", f64::NAN, "not finite"),
        ("infinite coordinate", f64::INFINITY, "not finite"),
        ("-inf coordinate", f64::NEG_INFINITY, "not finite"),
        ("1e300 coordinate", 1e300, "too large"),
    ] {
        let mut p2 = p.clone();
        p2[5][1] = value;
        cases.push(obj_case(
            name,
            &p2,
            &t,
            InvalidMesh,
            vec!["vertex 5", "line 6", what],
        ));
    }
    // Vertex 1 on the segment 0-5: face 0 = [0, 1, 5] is collinear; a hair off it, a needle.
    for (name, eps) in [("zero-area face", 0.0), ("needle face", 1e-12)] {
        let mut p2 = p.clone();
        p2[1] = [0.5, 0.5 + eps, 0.0];
        cases.push(obj_case(
            name,
            &p2,
            &t,
            InvalidMesh,
            vec!["face 0", "zero area"],
        ));
    }
    let mut t2 = t.clone();
    t2[3] = [t2[3][0], t2[3][0], t2[3][2]];
    cases.push(obj_case(
        "repeated corner",
        &p,
        &t2,
        InvalidMesh,
        vec!["face 3", "vertex 1", "more than once"],
    ));
    let mut t2 = t.clone();
    t2.push(t[4]);
    cases.push(obj_case(
        "duplicate face",
        &p,
        &t2,
        InvalidMesh,
        vec!["face 18", "face 4"],
    ));
    // A fin on the interior edge 5-6 (faces 3 and 8) adds a third face there.
    let mut p2 = p.clone();
    p2.push([1.5, 1.5, 1.0]);
    let mut t2 = t.clone();
    t2.push([5, 6, 16]);
    cases.push(obj_case(
        "non-manifold edge",
        &p2,
        &t2,
        InvalidMesh,
        vec!["edge 5-6", "3 faces", "18"],
    ));
    // A triangle touching the grid only at its corner vertex 15.
    let mut p2 = p.clone();
    p2.extend([[4.0, 3.0, 0.0], [4.0, 4.0, 0.0]]);
    let mut t2 = t.clone();
    t2.push([15, 16, 17]);
    cases.push(obj_case(
        "non-manifold vertex",
        &p2,
        &t2,
        InvalidMesh,
        vec!["vertex 15", "2 separate fans"],
    ));
    let mut t2 = t.clone();
    t2[8].swap(1, 2);
    cases.push(obj_case(
        "flipped face",
        &p,
        &t2,
        InvalidMesh,
        vec!["faces", "8", "orientation"],
    ));
    let mut p2 = p.clone();
    let mut t2 = t.clone();
    p2.extend(p.iter().map(|q| [q[0] + 10.0, q[1], q[2]]));
    t2.extend(t.iter().map(|f| f.map(|v| v + 16)));
    cases.push(obj_case(
        "two components",
        &p2,
        &t2,
        NotDisk,
        vec!["2 connected components", "vertex 16"],
    ));
    let (tp, tt) = tetrahedron();
    cases.push(obj_case(
        "closed surface",
        &tp,
        &tt,
        NotDisk,
        vec!["not a topological disk", "χ = 2", "0 boundary loop"],
    ));
    let (tp, tt) = tube();
    cases.push(obj_case(
        "tube",
        &tp,
        &tt,
        NotDisk,
        vec!["not a topological disk", "2 boundary loops"],
    ));
    // The centre cell (1, 1) removed: an annulus.
    let t2: Vec<[u32; 3]> = t
        .iter()
        .enumerate()
        .filter(|(f, _)| *f != 8 && *f != 9)
        .map(|(_, f)| *f)
        .collect();
    cases.push(obj_case(
        "piece with a hole",
        &p,
        &t2,
        NotDisk,
        vec!["χ = 0", "2 boundary loops"],
    ));
    cases
}

/// Bit patterns, for bit-identical comparisons (NaN-safe).
pub fn bits(uv: &[[f64; 2]]) -> Vec<[u64; 2]> {
    uv.iter()
        .map(|w| [w[0].to_bits(), w[1].to_bits()])
        .collect()
}
