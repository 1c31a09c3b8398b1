//! Validation, topology and file reading of `weft::mesh` on small meshes built in code.

use std::f64::consts::TAU;
use std::path::PathBuf;
use weft::io::*;
use weft::mesh::*;
use weft::{ErrorKind, Mesh};

// ----------------------------------------------------------------------------------------
// mesh builders

/// (n+1) x (m+1) grid in the z = 0 plane, vertex (i, j) = j (n + 1) + i, two CCW triangles
/// per cell: (a, b, c), (a, c, d).
fn grid_arrays(n: u32, m: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let mut p = Vec::new();
    for j in 0..=m {
        for i in 0..=n {
            p.push([i as f64, j as f64, 0.0]);
        }
    }
    let mut t = Vec::new();
    for j in 0..m {
        for i in 0..n {
            let a = j * (n + 1) + i;
            let (b, c, d) = (a + 1, a + n + 2, a + n + 1);
            t.push([a, b, c]);
            t.push([a, c, d]);
        }
    }
    (p, t)
}

fn grid(n: u32, m: u32) -> Mesh {
    let (p, t) = grid_arrays(n, m);
    Mesh::new(p, t).unwrap()
}

fn tetrahedron() -> Mesh {
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    let t = vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
    Mesh::new(p, t).unwrap()
}

fn octahedron() -> Mesh {
    let p = vec![
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let t = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    Mesh::new(p, t).unwrap()
}

/// Open cylinder: `n` around, `m` rings of cells.
fn tube(n: u32, m: u32) -> Mesh {
    let mut p = Vec::new();
    for j in 0..=m {
        for i in 0..n {
            let a = TAU * i as f64 / n as f64;
            p.push([a.cos(), a.sin(), j as f64]);
        }
    }
    let mut t = Vec::new();
    for j in 0..m {
        for i in 0..n {
            let (a, b) = (j * n + i, j * n + (i + 1) % n);
            let (c, d) = (b + n, a + n);
            t.push([a, b, c]);
            t.push([a, c, d]);
        }
    }
    Mesh::new(p, t).unwrap()
}

/// Two open cones (fans around vertex 0) touching at their common apex.
fn two_cones(n: u32) -> Mesh {
    let mut p = vec![[0.0, 0.0, 0.0]];
    for z in [1.0, -1.0] {
        for i in 0..n {
            let a = TAU * i as f64 / n as f64;
            p.push([a.cos(), a.sin(), z]);
        }
    }
    let mut t = Vec::new();
    for i in 0..n {
        let (a, b) = (1 + i, 1 + (i + 1) % n);
        t.push([0, a, b]);
        t.push([0, b + n, a + n]);
    }
    Mesh::new(p, t).unwrap()
}

fn kinds(r: &ValidationReport) -> Vec<ProblemKind> {
    r.problems.iter().map(|p| p.kind).collect()
}

fn only(r: &ValidationReport, kind: ProblemKind) -> Vec<&Problem> {
    r.problems.iter().filter(|p| p.kind == kind).collect()
}

// ----------------------------------------------------------------------------------------
// construction (check_arrays)

#[test]
fn construction_refuses_empty_out_of_range_and_non_finite() {
    let e = Mesh::new(vec![], vec![]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidMesh);
    let e = Mesh::new(vec![[0.0; 3]; 3], vec![]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidMesh);

    let e = Mesh::new(vec![[0.0; 3]; 3], vec![[0, 1, 2], [0, 1, 7]]).unwrap_err();
    assert_eq!(
        (e.kind, e.face, e.vertex),
        (ErrorKind::InvalidMesh, Some(1), None)
    );
    assert!(
        e.message.contains("face 1 corner 2") && e.message.contains('7'),
        "{}",
        e.message
    );

    let mut p = vec![[0.0; 3]; 4];
    p[2][1] = f64::NAN;
    let e = Mesh::new(p.clone(), vec![[0, 1, 3]]).unwrap_err();
    assert_eq!((e.kind, e.vertex), (ErrorKind::InvalidMesh, Some(2)));
    p[2][1] = f64::INFINITY;
    assert_eq!(
        Mesh::new(p.clone(), vec![[0, 1, 3]]).unwrap_err().vertex,
        Some(2)
    );
    p[2][1] = -2e150;
    let e = Mesh::new(p.clone(), vec![[0, 1, 3]]).unwrap_err();
    assert_eq!(e.vertex, Some(2));
    assert!(e.message.contains("too large"));
    p[2][1] = 1e150; // the limit itself is accepted
    assert!(Mesh::new(p, vec![[0, 1, 3]]).is_ok());

    let e = Mesh::from_flat(&[0.0; 8], &[0, 1, 2]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
}

// ----------------------------------------------------------------------------------------
// topology

#[test]
fn grid_topology() {
    let m = grid(2, 2);
    let t = Topology::new(&m);
    assert_eq!(t.edges.len(), 16);
    assert!(t.edges.windows(2).all(|w| w[0] < w[1]));
    assert!(t.edges.iter().all(|e| e[0] < e[1]));
    assert_eq!(t.euler_characteristic, 1);
    assert_eq!(t.components, 1);
    assert_eq!(t.boundary_loops, vec![vec![0, 1, 2, 5, 8, 7, 6, 3]]);
    assert!(t.is_disk());
    assert_eq!(t.neighbors(4), &[0, 1, 3, 5, 7, 8]);
    assert_eq!(t.neighbors(0), &[1, 3, 4]);
    assert_eq!(t.corners_of_vertex(0), &[0, 3]);
    assert_eq!(t.corners_of_vertex(4), &[2, 4, 11, 13, 18, 21]);
    assert!(t.is_boundary_vertex(0) && t.is_boundary_vertex(5) && !t.is_boundary_vertex(4));
    assert!(t.referenced.iter().all(|&r| r));
}

#[test]
fn tube_and_closed_topology() {
    let t = Topology::new(&tube(6, 2));
    assert_eq!(
        (t.euler_characteristic, t.boundary_loops.len(), t.components),
        (0, 2, 1)
    );
    // The two rims run in opposite directions, each following its faces' orientation.
    assert_eq!(t.boundary_loops[0], vec![0, 1, 2, 3, 4, 5]);
    assert_eq!(t.boundary_loops[1], vec![12, 17, 16, 15, 14, 13]);
    assert!(!t.is_disk());
    let t = Topology::new(&octahedron());
    assert_eq!((t.euler_characteristic, t.boundary_loops.len()), (2, 0));
    assert_eq!(t.edges.len(), 12);
}

// ----------------------------------------------------------------------------------------
// validation

#[test]
fn valid_grid_report() {
    let r = validate(&grid(4, 3));
    assert!(r.is_valid(), "{r}");
    assert_eq!((r.vertex_count, r.face_count), (20, 24));
    assert_eq!(
        (r.euler_characteristic, r.boundary_loops, r.components),
        (1, 1, 1)
    );
    assert!(r.first_error().is_none());
    assert!(r.to_string().contains("no problems"));
}

#[test]
fn tiny_but_regular_faces_are_not_zero_area() {
    let (p, t) = grid_arrays(3, 3);
    let p = p.iter().map(|q| q.map(|x| x * 1e-9)).collect();
    assert!(validate(&Mesh::new(p, t).unwrap()).is_valid());
}

#[test]
fn closed_surfaces_are_not_disks() {
    for (mesh, chi) in [(tetrahedron(), 2), (octahedron(), 2)] {
        let r = validate(&mesh);
        assert_eq!(kinds(&r), vec![ProblemKind::NotDisk], "{r}");
        assert_eq!((r.euler_characteristic, r.boundary_loops), (chi, 0));
        let msg = &r.problems[0].message;
        assert!(
            msg.contains("χ = 2") && msg.contains("0 boundary loop"),
            "{msg}"
        );
        assert!(msg.contains("a closed surface has no boundary"), "{msg}");
        assert!(msg.contains("cut it open along seams first"), "{msg}");
        let e = r.first_error().unwrap();
        assert_eq!(e.kind, ErrorKind::NotDisk);
    }
}

#[test]
fn tube_is_not_a_disk() {
    let r = validate(&tube(8, 3));
    assert_eq!(kinds(&r), vec![ProblemKind::NotDisk], "{r}");
    assert_eq!((r.euler_characteristic, r.boundary_loops), (0, 2));
    assert!(r.problems[0].message.contains("2 boundary loops"));
}

#[test]
fn two_cones_touching_are_a_non_manifold_vertex() {
    let r = validate(&two_cones(6));
    let nm = only(&r, ProblemKind::NonManifoldVertex);
    assert_eq!(nm.len(), 1, "{r}");
    assert_eq!(nm[0].vertex, Some(0));
    assert!(nm[0].message.contains("2 separate fans"));
    assert_eq!(
        (r.euler_characteristic, r.boundary_loops, r.components),
        (1, 2, 1)
    );
    assert_eq!(r.first_error().unwrap().kind, ErrorKind::InvalidMesh);
    assert_eq!(r.first_error().unwrap().vertex, Some(0));
}

#[test]
fn fin_is_a_non_manifold_edge_and_skips_the_disk_test() {
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.5, 1.0, 0.0],
        [0.5, -1.0, 0.0],
        [0.5, 0.0, 1.0],
    ];
    let t = vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]];
    let r = validate(&Mesh::new(p, t).unwrap());
    let nm = only(&r, ProblemKind::NonManifoldEdge);
    assert_eq!(nm.len(), 1, "{r}");
    assert_eq!((nm[0].vertex, nm[0].face), (Some(0), Some(0)));
    assert!(nm[0].message.contains("edge 0-1") && nm[0].message.contains("3 faces"));
    assert!(only(&r, ProblemKind::NotDisk).is_empty());
    assert!(only(&r, ProblemKind::SeveralComponents).is_empty());
    assert!(r.to_string().contains("disk-ness not decided"));
}

#[test]
fn flipped_face_is_inconsistent_orientation() {
    let (p, mut t) = grid_arrays(3, 3);
    let flipped = 8; // cell (1, 1), an interior face: all three edges are shared
    t[flipped].swap(1, 2);
    let r = validate(&Mesh::new(p, t.clone()).unwrap());
    let inc = only(&r, ProblemKind::InconsistentOrientation);
    assert_eq!(inc.len(), 3, "{r}");
    for p in &inc {
        let names = p.face == Some(flipped as u32) || p.message.contains("faces 8 ");
        assert!(names, "{}", p.message);
    }
    assert_eq!(kinds(&r).len(), 3, "{r}");
    // Boundary still one loop, χ unchanged.
    assert_eq!((r.euler_characteristic, r.boundary_loops), (1, 1));
}

#[test]
fn flipped_boundary_face_keeps_one_loop() {
    let (p, mut t) = grid_arrays(2, 2);
    t[0].swap(1, 2);
    let r = validate(&Mesh::new(p, t).unwrap());
    // Face 0 = (0, 4, 1) now disagrees with face 1 (edge 0-4) and face 3 (edge 1-4).
    assert_eq!(
        kinds(&r),
        vec![ProblemKind::InconsistentOrientation; 2],
        "{r}"
    );
    assert_eq!(r.boundary_loops, 1);
}

#[test]
fn duplicate_face_names_both() {
    let (p, mut t) = grid_arrays(2, 2);
    let [a, b, c] = t[3];
    t.push([c, b, a]); // same vertices, opposite orientation
    let r = validate(&Mesh::new(p, t).unwrap());
    let d = only(&r, ProblemKind::DuplicateFace);
    assert_eq!(d.len(), 1, "{r}");
    assert_eq!(d[0].face, Some(8));
    assert!(
        d[0].message.contains("face 8 repeats face 3"),
        "{}",
        d[0].message
    );
}

#[test]
fn a_large_mesh_is_validated_side_by_side_with_the_same_report() {
    // 20k faces: the topology and the checks run in parallel (from 16k faces). The same
    // defects as in the small cases must be reported, in the same order, for any pool.
    let (mut p, mut t) = grid_arrays(100, 100);
    let n = t.len() as u32;
    let [a, b, c] = t[3];
    t.push([c, b, a]); // face n: duplicate of face 3
    t.push([4, 1, 4]); // face n + 1: repeated corner
    p.push([0.5, 0.0, 0.0]); // vertex 10201, on the edge 0-1
    t.push([0, 1, 10201]); // face n + 2: zero area
    let mesh = Mesh::new(p, t).unwrap();
    let report = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| validate(&mesh))
    };
    let r = report(2);
    for threads in [1, 8] {
        assert_eq!(report(threads).to_string(), r.to_string());
    }
    let (d, rc, z) = (
        only(&r, ProblemKind::DuplicateFace),
        only(&r, ProblemKind::RepeatedCorner),
        only(&r, ProblemKind::ZeroAreaFace),
    );
    assert_eq!((d.len(), rc.len(), z.len()), (1, 1, 1), "{r}");
    assert_eq!(
        (d[0].face, rc[0].face, z[0].face),
        (Some(n), Some(n + 1), Some(n + 2))
    );
    // Kinds in the report's fixed order, the non-manifold edge 0-1 included.
    let k = kinds(&r);
    let mut sorted = k.clone();
    sorted.sort_by_key(|&kind| kind as usize);
    assert_eq!(k, sorted, "{r}");
    assert!(k.contains(&ProblemKind::NonManifoldEdge), "{r}");
}

#[test]
fn repeated_corner() {
    let (p, mut t) = grid_arrays(2, 1);
    t.push([4, 1, 4]);
    let r = validate(&Mesh::new(p, t).unwrap());
    let rc = only(&r, ProblemKind::RepeatedCorner);
    assert_eq!(rc.len(), 1, "{r}");
    assert_eq!((rc[0].face, rc[0].vertex), (Some(4), Some(4)));
    assert!(only(&r, ProblemKind::ZeroAreaFace).is_empty());
    assert_eq!(r.first_error().unwrap().face, Some(4));
}

#[test]
fn zero_area_and_needle_faces() {
    // Vertex 1 lies on edge 0-2: face 2 (0, 2, 1) is collinear but topologically fine.
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
    ];
    let t = vec![[0, 1, 3], [1, 2, 3], [0, 2, 1]];
    let r = validate(&Mesh::new(p, t).unwrap());
    assert_eq!(kinds(&r), vec![ProblemKind::ZeroAreaFace], "{r}");
    assert_eq!(r.problems[0].face, Some(2));
    assert_eq!((r.euler_characteristic, r.boundary_loops), (1, 1));

    let p = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 1e-12, 0.0]];
    let r = validate(&Mesh::new(p, vec![[0, 1, 2]]).unwrap());
    assert_eq!(kinds(&r), vec![ProblemKind::ZeroAreaFace]);
    assert_eq!(r.problems[0].face, Some(0));
    let p = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 1e-8, 0.0]];
    assert!(validate(&Mesh::new(p, vec![[0, 1, 2]]).unwrap()).is_valid());
}

#[test]
fn two_separate_squares_are_several_components() {
    let (mut p, mut t) = grid_arrays(1, 1);
    let (p2, t2) = grid_arrays(1, 1);
    p.extend(p2.iter().map(|q| [q[0] + 5.0, q[1], q[2]]));
    t.extend(t2.iter().map(|f| f.map(|i| i + 4)));
    let r = validate(&Mesh::new(p, t).unwrap());
    assert_eq!(kinds(&r), vec![ProblemKind::SeveralComponents], "{r}");
    assert_eq!(r.components, 2);
    assert_eq!(r.problems[0].vertex, Some(4));
    assert!(r.problems[0]
        .message
        .contains("flatten each piece separately"));
    assert_eq!(r.first_error().unwrap().kind, ErrorKind::NotDisk);
}

#[test]
fn unreferenced_vertex_is_only_a_warning() {
    let (mut p, t) = grid_arrays(2, 2);
    p.insert(0, [9.0, 9.0, 9.0]);
    let t: Vec<[u32; 3]> = t.iter().map(|f| f.map(|i| i + 1)).collect();
    p.push([7.0, 7.0, 7.0]);
    let r = validate(&Mesh::new(p, t).unwrap());
    assert!(r.is_valid(), "{r}");
    assert_eq!(r.unreferenced_vertices, vec![0, 10]);
    assert_eq!(r.euler_characteristic, 1);
    let text = r.to_string();
    assert!(
        text.contains("warning: 2 unreferenced vertices") && text.contains("0, 10"),
        "{text}"
    );
}

#[test]
fn problems_are_capped_per_kind() {
    let (p, mut t) = grid_arrays(2, 2);
    for _ in 0..25 {
        t.push([0, 0, 1]);
    }
    let r = validate(&Mesh::new(p, t).unwrap());
    let rc = only(&r, ProblemKind::RepeatedCorner);
    assert_eq!(rc.len(), 21);
    assert_eq!(rc[20].message, "... and 5 more repeated_corner");
    assert_eq!((rc[20].face, rc[20].vertex), (None, None));
    assert_eq!(rc[0].face, Some(8));
}

#[test]
fn problem_kind_names_and_error_kinds() {
    assert_eq!(ProblemKind::NonManifoldVertex.name(), "non_manifold_vertex");
    assert_eq!(
        ProblemKind::SeveralComponents.error_kind(),
        ErrorKind::NotDisk
    );
    assert_eq!(ProblemKind::NotDisk.error_kind(), ErrorKind::NotDisk);
    assert_eq!(
        ProblemKind::DuplicateFace.error_kind(),
        ErrorKind::InvalidMesh
    );
}

// ----------------------------------------------------------------------------------------
// files

fn temp_file(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("weft-mesh-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

fn to_obj(m: &Mesh) -> String {
    let mut s = String::new();
    for p in m.positions() {
        s.push_str(&format!("v {:?} {:?} {:?}\n", p[0], p[1], p[2]));
    }
    for t in m.triangles() {
        s.push_str(&format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1));
    }
    s
}

#[test]
fn obj_keeps_vertex_order_objects_and_unreferenced_vertices() {
    let text = "# two objects\n\
                o first\n\
                v 0 0 0\n\
                v 9 9 9\n\
                v 1 0 0\n\
                v 1 1 0\n\
                f 4 3 1\n\
                g second\n\
                usemtl cloth\n\
                v 0 1 0\n\
                f 1 4 5\n";
    let m = read_obj_str(text).unwrap();
    assert_eq!(m.vertex_count(), 5);
    assert_eq!(m.positions()[1], [9.0, 9.0, 9.0]);
    assert_eq!(m.positions()[3], [1.0, 1.0, 0.0]);
    assert_eq!(m.positions()[4], [0.0, 1.0, 0.0]);
    assert_eq!(m.triangles(), &[[3, 2, 0], [0, 3, 4]]);
    assert_eq!(validate(&m).unreferenced_vertices, vec![1]);
}

/// What the first pass rewrites before tobj sees the text: trailing comments (also right
/// after a number or an index), vertex colours (`v x y z r g b`, as MeshLab and Blender
/// write them), tabs and repeated blanks; the coordinates must come through exactly.
#[test]
fn obj_comments_colours_and_blanks_are_read_as_meant() {
    let text = "v 0 0 0 1 0 0 # red\n\
                v\t1.5  0 0\t0 1 0\n\
                v 1.5 2.25 0#no blank\n\
                v -0.125 1 0 0.5 0.5 0.5\n\
                # f 9 9 9 is commented out\n\
                f 1 2 3 # first\n\
                f 1//1 3//1 4//1#second\n\
                vn 0 0 1\n";
    let m = read_obj_str(text).unwrap();
    assert_eq!(
        m.positions(),
        &[
            [0.0, 0.0, 0.0],
            [1.5, 0.0, 0.0],
            [1.5, 2.25, 0.0],
            [-0.125, 1.0, 0.0]
        ]
    );
    assert_eq!(m.triangles(), &[[0, 1, 2], [0, 2, 3]]);
    // Colours on some vertices only; a fourth number is a homogeneous weight w, and the
    // point is (x/w, y/w, z/w), as tobj reads it.
    let mixed = "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0.5\nf 1 2 3\n";
    let m = read_obj_str(mixed).unwrap();
    assert_eq!(m.positions()[..2], [[0.0; 3], [1.0, 0.0, 0.0]]);
    assert_eq!(m.positions()[2], [0.0, 2.0, 0.0]);
}

/// Several of the reader's 64 KiB chunks, with statements tobj must see in order across
/// chunk boundaries (a model split by `o`/`g`, `vt` lines, relative indices, quads).
fn multi_chunk_obj(cells: usize, blank_before_v: &str) -> (String, Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let (p, _) = grid_arrays(cells as u32, cells as u32);
    let mut text = String::from("# many chunks\n");
    for (i, q) in p.iter().enumerate() {
        let blank = if i == p.len() / 2 { blank_before_v } else { "" };
        text.push_str(&format!(
            "{blank}v {} {} {}\nvt {} {}\n",
            q[0], q[1], q[2], q[0], q[1]
        ));
    }
    let id = |i: usize, j: usize| (i * (cells + 1) + j) as u32;
    let mut tris = Vec::new();
    for i in 0..cells {
        text.push_str(&format!("o row{i}\ng part\n"));
        for j in 0..cells {
            let [a, b, c, d] = [id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i + 1, j)];
            if j % 2 == 0 {
                let r = |v: u32| v as i64 - p.len() as i64; // relative: -1 is the last v
                text.push_str(&format!("f {} {} {} {}\n", r(a), r(b), r(c), r(d)));
            } else {
                text.push_str(&format!(
                    "f {0}/{0} {1}/{1} {2}/{2} {3}/{3}\n",
                    a + 1,
                    b + 1,
                    c + 1,
                    d + 1
                ));
            }
            tris.extend([[a, b, c], [a, c, d]]);
        }
    }
    (text, p, tris)
}

#[test]
fn obj_spanning_many_chunks_reads_as_written_whatever_the_blanks() {
    // A no-break space or a vertical tab before a `v` is a blank to the reader (as to
    // tobj) but not to the quick count of `v` lines that sizes the ordering polygon: the
    // reader must notice and still return every vertex in file order.
    for blank in ["", "\u{a0}", "\u{b}", " \t"] {
        let (text, p, tris) = multi_chunk_obj(120, blank);
        assert!(text.len() > 4 * 65536, "{} bytes", text.len());
        let m = read_obj_str(&text).unwrap();
        // (Whole-array comparisons: a failure would print 28k triangles.)
        assert!(m.positions() == &p[..], "positions differ, blank {blank:?}");
        assert!(
            m.triangles() == &tris[..],
            "triangles differ, blank {blank:?}"
        );
    }
}

#[test]
fn obj_round_trip_is_exact() {
    let (mut p, t) = grid_arrays(3, 2);
    p[5] = [0.1234567890123457, -1e-7, 3.0e5 + 1.0 / 3.0];
    p.push([42.0, 0.1, 0.2]); // unreferenced
    let m = Mesh::new(p, t).unwrap();
    let back = read_obj_str(&to_obj(&m)).unwrap();
    assert_eq!(back, m);
    let path = temp_file("round.obj", to_obj(&m).as_bytes());
    assert_eq!(read_obj(&path).unwrap(), m);
    assert_eq!(Mesh::from_file(&path).unwrap(), m);
}

#[test]
fn obj_polygons_are_fan_triangulated_and_relative_indices_work() {
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0.5 0\nf 1 2 3 4\nf -1 -5 -2\n";
    let m = read_obj_str(text).unwrap();
    assert_eq!(m.triangles(), &[[0, 1, 2], [0, 2, 3], [4, 0, 3]]);
    let text = "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1/1/1 2//1 3 4 5\n";
    let m = read_obj_str(text).unwrap();
    assert_eq!(m.triangles(), &[[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
}

#[test]
fn obj_with_uv() {
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 5 5 5\nv 0 1 0\n\
                vt 0 0\nvt 0.5 0\nvt 0.5 0.5\nvt 9 9\nvt 0 0.5\n\
                f 1/1 2/2 3/3\nf 1/1 3/3 5/5\n";
    let (m, uv) = read_obj_with_uv_str(text).unwrap();
    assert_eq!(m.vertex_count(), 5);
    let uv = uv.unwrap();
    assert_eq!(uv.len(), 5);
    assert_eq!(
        (uv[0], uv[1], uv[2], uv[4]),
        ([0.0, 0.0], [0.5, 0.0], [0.5, 0.5], [0.0, 0.5])
    );
    assert_eq!(uv[3], [0.0, 0.0]); // unreferenced vertex 3 has no corner to take a vt from: (0, 0)

    // Vertex 1 (index 0) takes two different vt: no per-vertex uv.
    let split = text.replace("f 1/1 3/3 5/5", "f 1/4 3/3 5/5");
    assert!(read_obj_with_uv_str(&split).unwrap().1.is_none());
    // A corner without vt: none either.
    let partial = text.replace("f 1/1 3/3 5/5", "f 1 3/3 5/5");
    assert!(read_obj_with_uv_str(&partial).unwrap().1.is_none());
    assert!(read_obj_with_uv_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
        .unwrap()
        .1
        .is_none());
}

#[test]
fn obj_errors_name_the_line() {
    let truncated = "v 0 0 0\nv 1 0 0\nv 1 1";
    let e = read_obj_str(truncated).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidMesh);
    assert!(e.message.starts_with("line 3:"), "{}", e.message);

    let e = read_obj_str("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2\n").unwrap_err();
    assert!(
        e.message.starts_with("line 4:") && e.message.contains("found 2"),
        "{}",
        e.message
    );

    let e = read_obj_str("v 0 0 0\nv 1 0 0\nv 1 1 0\n\nf 1 2 9\n").unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidMesh);
    assert!(
        e.message.starts_with("line 5:") && e.message.contains("vertex 9"),
        "{}",
        e.message
    );
    assert!(e.message.contains("has 3"), "{}", e.message);

    let e = read_obj_str("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 x\n").unwrap_err();
    assert!(e.message.starts_with("line 4:"), "{}", e.message);

    let e = read_obj_str("v 0 0 0\nv nan 0 0\nv 1 1 0\nf 1 2 3\n").unwrap_err();
    assert_eq!((e.kind, e.vertex), (ErrorKind::InvalidMesh, Some(1)));
    assert!(e.message.starts_with("line 2:"), "{}", e.message);

    let e = read_obj_str("hello world\nthis is not a mesh\n").unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidMesh);
    assert!(
        e.message.starts_with("line 1:") && e.message.contains("hello"),
        "{}",
        e.message
    );

    let e = read_obj_str("").unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidMesh);
}

#[test]
fn obj_garbage_bytes_and_missing_file() {
    let mut bytes = b"v 0 0 0\nv 1 0 0\n".to_vec();
    bytes.extend([0xff, 0xfe, 0x00, 0x80, b'\n', 0xc3]);
    let path = temp_file("garbage.obj", &bytes);
    let e = read_obj(&path).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidMesh);
    assert!(
        e.message.contains("line 3") && e.message.contains("garbage.obj"),
        "{}",
        e.message
    );

    let missing = std::env::temp_dir().join("weft-no-such-dir/none.obj");
    let e = read_obj(&missing).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io);
    assert!(e.message.contains("none.obj"));
    assert_eq!(read_off(&missing).unwrap_err().kind, ErrorKind::Io);
}

#[test]
fn no_panic_on_odd_inputs() {
    let inputs = [
        "f",
        "f 1 2 3",
        "v 1 2 3\nf 0 0 0",
        "v 1 2 3\nf -9 -8 -7",
        "v 1 2 3 0",
        "v 1 2 3 4 5",
        "v 1 2 3\nvt\n",
        "v 1 2 3\nf 1/99999999999999999999 1 1",
        "v 1 2 3\nf 1/2/3/4 1 1",
        "v 1 2 3\nf /1 1 1",
        "\u{0}\u{0}\u{0}",
        "OFF\n",
        "OFF\n3 1\n",
        "OFF\n-3 1 0\n",
        "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n99999999999 0 1 2\n",
        "OFF\n18446744073709551615 1 0\n",
    ];
    for s in inputs {
        let _ = read_obj_str(s);
        let _ = read_off_str(s);
        let _ = read_obj_with_uv_str(s);
    }
}

const OFF_SQUARE: &str =
    "OFF\n# a unit square and a spare vertex\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n\
                          7 7 7 # unused\n4 0 1 2 3\n3 0 2 4 255 0 0\n";

#[test]
fn off_reads_order_quads_and_comments() {
    let m = read_off_str(OFF_SQUARE).unwrap();
    assert_eq!(m.vertex_count(), 5);
    assert_eq!(m.positions()[4], [7.0, 7.0, 7.0]);
    assert_eq!(m.triangles(), &[[0, 1, 2], [0, 2, 3], [0, 2, 4]]);
    // Header optional, counts on the header line, colours after coordinates.
    let m = read_off_str("3 1\n0 0 0 1 1 1 1\n1 0 0\n0 1 0\n3 0 1 2\n").unwrap();
    assert_eq!(m.triangles(), &[[0, 1, 2]]);
    let m = read_off_str("OFF 3 1 3\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").unwrap();
    assert_eq!(m.vertex_count(), 3);
    let path = temp_file("square.off", OFF_SQUARE.as_bytes());
    assert_eq!(Mesh::from_file(&path).unwrap().triangle_count(), 3);
}

#[test]
fn off_errors_name_the_line() {
    let truncated = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n";
    let e = read_off_str(truncated).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidMesh);
    assert!(
        e.message.starts_with("line 7:") && e.message.contains("face 1"),
        "{}",
        e.message
    );

    let e = read_off_str("OFF\nfour 2 0\n").unwrap_err();
    assert!(
        e.message.starts_with("line 2:") && e.message.contains("four"),
        "{}",
        e.message
    );

    let e = read_off_str("OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n").unwrap_err();
    assert!(
        e.message.starts_with("line 4:") && e.message.contains("zero"),
        "{}",
        e.message
    );

    let e = read_off_str("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n").unwrap_err();
    assert!(
        e.message.starts_with("line 6:") && e.message.contains("vertex 3"),
        "{}",
        e.message
    );

    let e = read_off_str("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n").unwrap_err();
    assert!(
        e.message.starts_with("line 6:") && e.message.contains("2 corners"),
        "{}",
        e.message
    );

    let e = read_off_str("OFF\n3 1 0\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n").unwrap_err();
    assert_eq!(e.vertex, Some(1));
    assert!(e.message.starts_with("line 4:"), "{}", e.message);

    let path = temp_file("bad.off", &[b'O', b'F', b'F', b'\n', 0xff]);
    let e = read_off(&path).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidMesh);
    assert!(
        e.message.contains("line 2") && e.message.contains("bad.off"),
        "{}",
        e.message
    );
}

/// Release-mode timing of validate() on a 1M-face grid:
/// `cargo test --release --test integration -- --ignored --nocapture mesh_validation::`.
#[test]
#[ignore]
fn validate_1m_faces_timing() {
    let m = grid(1000, 500);
    assert_eq!(m.triangle_count(), 1_000_000);
    for _ in 0..3 {
        let t0 = std::time::Instant::now();
        let topo = Topology::new(&m);
        let t1 = t0.elapsed();
        let t0 = std::time::Instant::now();
        let r = validate(&m);
        let t2 = t0.elapsed();
        assert!(r.is_valid());
        assert_eq!(topo.boundary_loops[0].len(), 2 * (1000 + 500));
        eprintln!("Topology::new {t1:?}, validate {t2:?}");
    }
    let text = to_obj(&m);
    let t0 = std::time::Instant::now();
    assert_eq!(read_obj_str(&text).unwrap(), m);
    eprintln!(
        "read_obj_str of {} MB: {:?}",
        text.len() >> 20,
        t0.elapsed()
    );
}

#[test]
fn relative_indices_reaching_before_the_first_element_are_refused() {
    // One vt, but corners refer to the 5th-last one: tobj would resolve it by a wrapping
    // subtraction (a panic with overflow checks); the reader refuses it naming the line.
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-5 2/1 3/1\n";
    let e = read_obj_str(text).unwrap_err();
    assert_eq!(e.kind, weft::ErrorKind::InvalidMesh);
    assert!(
        e.message.contains("line 5") && e.message.contains("texture index -5"),
        "{}",
        e.message
    );
    let e = read_obj_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\n").unwrap_err();
    assert!(e.message.contains("vertex index -4"), "{}", e.message);
    // In range relative indices still work.
    let m = read_obj_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n").unwrap();
    assert_eq!(m.triangles(), &[[0, 1, 2]]);
}
