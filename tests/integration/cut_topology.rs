//! Non-disk patches become disks — automatic cuts (tube, capped cylinder, sphere,
//! torus, torus with a hole) and user seams — with consistent vertex maps and seam pairs, a
//! developable flattening of the cut tube, the seam report and the OBJ write-back.

use crate::cut_common::*;
use std::f64::consts::PI;
use weft::mesh::{cut_along, cut_to_disk, cut_to_disk_along, SeamOrigin};
use weft::{seam_report, Constraints, ErrorKind, Mesh, Solver, SolverOptions};

/// Flattens with the default options, or to a tight fixed point when `tight`.
fn flatten_with(mesh: &Mesh, tight: bool) -> Solver {
    let options = if tight {
        SolverOptions {
            tolerance: 1e-10,
            max_iterations: 2000,
            ..SolverOptions::default()
        }
    } else {
        SolverOptions::default()
    };
    let mut s = Solver::new(mesh, &Constraints::new(), &options).expect("a valid disk");
    s.init_lscm().unwrap();
    s.flatten().unwrap();
    s
}

fn flatten(mesh: &Mesh) -> Solver {
    flatten_with(mesh, false)
}

#[test]
fn open_tube_becomes_a_developable_disk() {
    let (n, m, r, h) = (24, 8, 1.0, 2.0);
    let tube = tube(n, m, r, h);
    assert_eq!(
        shape(&tube),
        (0, 2, false),
        "a tube: χ = 0, two loops, not a disk"
    );
    let cut = cut_to_disk(&tube).unwrap();
    assert_consistent(&tube, &cut);
    assert_eq!(shape(cut.mesh()), (1, 1, true));
    // One shortest cut joining the loops: a straight generator of m edges, length h.
    assert_eq!(cut.seams().len(), 1);
    assert_eq!(cut.seam_edges().len(), m);
    assert_eq!(cut.mesh().vertex_count(), n * (m + 1) + m + 1);
    let solver = flatten_with(cut.mesh(), true);
    let e = solver.error();
    assert!(e.error_avg < 1e-8, "error_avg {:e}", e.error_avg);
    assert_eq!(e.flipped, 0);
    let report = seam_report(&cut, solver.uv()).unwrap();
    assert_eq!(report.len(), 1);
    let s = report[0];
    assert!((s.length_3d - h).abs() < 1e-12, "3D {}", s.length_3d);
    assert!((s.left_uv - h).abs() < 1e-6, "left {}", s.left_uv);
    assert!((s.right_uv - h).abs() < 1e-6, "right {}", s.right_uv);
    assert!(s.difference.abs() < 1e-6, "difference {:e}", s.difference);
    assert_eq!(s.origin, SeamOrigin::Automatic);
}

#[test]
fn capped_cylinder_becomes_a_valid_disk() {
    let mesh = capped_cylinder(16, 6, 1.0, 3.0);
    assert_eq!(shape(&mesh), (2, 0, false));
    let cut = cut_to_disk(&mesh).unwrap();
    assert_consistent(&mesh, &cut);
    assert_eq!(shape(cut.mesh()), (1, 1, true));
    assert_eq!(cut.seams().len(), 1, "one slit");
    let solver = flatten(cut.mesh());
    assert_eq!(solver.error().flipped, 0);
}

#[test]
fn icosphere_is_slit_between_far_vertices() {
    let r = 1.5;
    let mesh = icosphere(3, r);
    assert_eq!(shape(&mesh), (2, 0, false));
    let cut = cut_to_disk(&mesh).unwrap();
    assert_consistent(&mesh, &cut);
    assert_eq!(shape(cut.mesh()), (1, 1, true));
    assert_eq!(cut.seams().len(), 1);
    let slit = &cut.seams()[0].vertices;
    let (a, b) = (slit[0] as usize, *slit.last().unwrap() as usize);
    let p = mesh.positions();
    let chord = (0..3)
        .map(|k| (p[a][k] - p[b][k]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(
        chord > 1.9 * r,
        "slit ends {a}, {b} are {chord} apart (diameter {})",
        2.0 * r
    );
    let report = seam_report(&cut, &vec![[0.0, 0.0]; cut.mesh().vertex_count()]).unwrap();
    assert!(
        report[0].length_3d >= PI * r * 0.99,
        "{}",
        report[0].length_3d
    );
    let solver = flatten(cut.mesh());
    assert_eq!(solver.error().flipped, 0);
}

#[test]
fn torus_becomes_a_disk_along_two_loops() {
    let mesh = torus(24, 12, 3.0, 1.0);
    assert_eq!(shape(&mesh), (0, 0, false));
    let cut = cut_to_disk(&mesh).unwrap();
    assert_consistent(&mesh, &cut);
    assert_eq!(shape(cut.mesh()), (1, 1, true));
    // A minimal cut graph of a torus: two loops at one vertex (2 seams) or a theta graph
    // (3 seams between two branch points). χ: 1 = V_cut − (E + E_cut) + F and 0 = V − E + F,
    // so V_cut = V + E_cut + 1.
    let k = cut.seams().len();
    assert!(k == 2 || k == 3, "{k} seams");
    assert_eq!(
        cut.mesh().vertex_count(),
        mesh.vertex_count() + cut.seam_edges().len() + 1
    );
    flatten(cut.mesh());
}

#[test]
fn torus_with_a_hole_becomes_a_disk() {
    let mesh = torus_with_hole(20, 10);
    assert_eq!(shape(&mesh), (-1, 1, false));
    let cut = cut_to_disk(&mesh).unwrap();
    assert_consistent(&mesh, &cut);
    assert_eq!(shape(cut.mesh()), (1, 1, true));
}

#[test]
fn a_disk_is_returned_unchanged() {
    let (disk, _) = weft::generate::plane(4, 3, 1.0, 1.0);
    let cut = cut_to_disk(&disk).unwrap();
    assert!(cut.is_identity());
    assert_eq!(cut.mesh(), &disk);
    assert_consistent(&disk, &cut);
}

#[test]
fn user_seam_on_a_tube_is_honoured_exactly() {
    let (n, m) = (12, 4);
    let mesh = tube(n, m, 1.0, 1.0);
    // A staircase seam from the bottom loop to the top: (i, j) -> (i + 1, j + 1) diagonals.
    let seam: Vec<u32> = (0..=m).map(|j| (j * n + j) as u32).collect();
    let cut = cut_along(&mesh, std::slice::from_ref(&seam)).unwrap();
    assert_consistent(&mesh, &cut);
    assert_eq!(shape(cut.mesh()), (1, 1, true));
    assert_eq!(cut.seams()[0].vertices, seam);
    assert_eq!(cut.seam_edges().len(), m);
    for (e, w) in cut.seam_edges().iter().zip(seam.windows(2)) {
        assert_eq!(e.original, [w[0], w[1]], "pairs follow the seam's order");
    }
    assert_eq!(cut.seams()[0].origin, SeamOrigin::User);
    // Every seam vertex split into two (ends on the boundary loops split too).
    assert_eq!(cut.mesh().vertex_count(), n * (m + 1) + m + 1);
}

#[test]
fn user_slit_on_a_sphere_then_flattens() {
    let mesh = icosphere(2, 1.0);
    let topo = weft::mesh::Topology::new(&mesh);
    // A 4-edge path: greedily walk to unvisited neighbours.
    let mut path = vec![0u32];
    while path.len() < 5 {
        let at = *path.last().unwrap();
        let next = topo
            .neighbors(at)
            .iter()
            .copied()
            .find(|w| !path.contains(w))
            .unwrap();
        path.push(next);
    }
    let cut = cut_along(&mesh, std::slice::from_ref(&path)).unwrap();
    assert_consistent(&mesh, &cut);
    assert_eq!(
        shape(cut.mesh()),
        (1, 1, true),
        "a slit opens a sphere into a disk"
    );
    // Tips of the slit do not split; the 3 inner vertices do.
    assert_eq!(cut.mesh().vertex_count(), mesh.vertex_count() + 3);
    flatten(cut.mesh());
}

#[test]
fn user_seams_then_automatic_cuts_on_a_torus() {
    let (n, m) = (16, 8);
    let mesh = torus(n, m, 3.0, 1.0);
    // One meridian loop (j around, at i = 0), closed: repeats its first vertex.
    let meridian: Vec<u32> = (0..=m).map(|j| ((j % m) * n) as u32).collect();
    let cut = cut_to_disk_along(&mesh, std::slice::from_ref(&meridian)).unwrap();
    assert_consistent(&mesh, &cut);
    assert_eq!(shape(cut.mesh()), (1, 1, true));
    assert_eq!(cut.seams()[0].origin, SeamOrigin::User);
    assert_eq!(cut.seams()[0].vertices, meridian);
    assert_eq!(
        cut.seams()[0].edges,
        0..m,
        "the user seam keeps all its edges"
    );
    assert!(cut.seams()[1..]
        .iter()
        .all(|s| s.origin == SeamOrigin::Automatic));
    // The meridian alone leaves a tube; it stays a tube when cut only along it.
    let only = cut_along(&mesh, &[meridian]).unwrap();
    assert_eq!(shape(only.mesh()), (0, 2, false));
}

#[test]
fn bad_seams_name_the_offending_pair() {
    let mesh = tube(8, 3, 1.0, 1.0);
    let e = cut_along(&mesh, &[vec![0, 1], vec![2, 3, 20]]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    assert!(
        e.message.contains("seam 1") && e.message.contains("vertices 3 and 20"),
        "{}",
        e.message
    );
    let e = cut_along(&mesh, &[vec![5, 5]]).unwrap_err();
    assert!(e.message.contains("vertices 5 and 5"), "{}", e.message);
    let e = cut_along(&mesh, &[vec![0, 1000]]).unwrap_err();
    assert!(e.message.contains("1000"), "{}", e.message);
}

#[test]
fn uncut_non_disk_still_fails_with_not_disk_and_suggests_cutting() {
    let e = Solver::new(
        &tube(8, 3, 1.0, 1.0),
        &Constraints::new(),
        &SolverOptions::default(),
    )
    .err()
    .expect("a tube is not a disk");
    assert_eq!(e.kind, ErrorKind::NotDisk);
    for needle in ["χ = 0", "2 boundary loop", "--auto-cut", "--seams"] {
        assert!(
            e.message.contains(needle),
            "missing {needle:?}: {}",
            e.message
        );
    }
}

#[test]
fn several_components_are_refused_by_automatic_cuts() {
    let a = tube(6, 2, 1.0, 1.0);
    let mut p = a.positions().to_vec();
    let mut t = a.triangles().to_vec();
    let off = p.len() as u32;
    p.extend(a.positions().iter().map(|q| [q[0] + 5.0, q[1], q[2]]));
    t.extend(a.triangles().iter().map(|f| f.map(|v| v + off)));
    let e = cut_to_disk(&Mesh::new(p, t).unwrap()).unwrap_err();
    assert_eq!(e.kind, ErrorKind::NotDisk);
    assert!(e.message.contains("components"), "{}", e.message);
}

#[test]
fn obj_write_back_has_original_v_and_per_corner_vt() {
    let mesh = tube(10, 3, 1.0, 1.0);
    let cut = cut_to_disk(&mesh).unwrap();
    let uv: Vec<[f64; 2]> = (0..cut.mesh().vertex_count())
        .map(|v| [v as f64 * 0.5, 1.0 / (v as f64 + 3.0)])
        .collect();
    let text = weft::io::obj::to_obj_cut_string(&cut, &uv).unwrap();
    let vs = text.lines().filter(|l| l.starts_with("v ")).count();
    let vts: Vec<&str> = text.lines().filter(|l| l.starts_with("vt ")).collect();
    let fs: Vec<&str> = text.lines().filter(|l| l.starts_with("f ")).collect();
    assert_eq!(vs, mesh.vertex_count());
    assert_eq!(vts.len(), cut.mesh().vertex_count());
    assert_eq!(fs.len(), mesh.triangle_count());
    for (f, line) in fs.iter().enumerate() {
        let corners: Vec<(u32, u32)> = line[2..]
            .split(' ')
            .map(|c| {
                let (a, b) = c.split_once('/').unwrap();
                (a.parse::<u32>().unwrap() - 1, b.parse::<u32>().unwrap() - 1)
            })
            .collect();
        for (k, &(v, vt)) in corners.iter().enumerate() {
            assert_eq!(v, mesh.triangles()[f][k], "original vertex");
            assert_eq!(vt, cut.mesh().triangles()[f][k], "cut vertex = vt");
        }
    }
    // vt values read back exactly.
    for (line, w) in vts.iter().zip(&uv) {
        let xs: Vec<f64> = line[3..].split(' ').map(|x| x.parse().unwrap()).collect();
        assert_eq!(xs, w.to_vec());
    }
    // The geometry reads back as the original mesh.
    let back = weft::io::read_obj_str(&text).unwrap();
    assert_eq!(back.positions(), mesh.positions());
    assert_eq!(back.triangles(), mesh.triangles());
}

/// Near-linear cost: a large torus (run with `--release -- --ignored`).
#[test]
#[ignore]
fn large_torus_cuts_quickly() {
    let mesh = torus(1000, 500, 3.0, 1.0); // 1M faces
    let t = std::time::Instant::now();
    let cut = cut_to_disk(&mesh).unwrap();
    let secs = t.elapsed().as_secs_f64();
    assert_eq!(shape(cut.mesh()).0, 1);
    eprintln!(
        "cut_to_disk on {} faces: {secs:.2} s",
        mesh.triangle_count()
    );
    assert!(secs < 10.0, "{secs} s");
}

#[test]
fn a_one_edge_interior_slit_is_refused_and_a_tetrahedron_still_cuts() {
    let tet = Mesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ],
        vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
    )
    .unwrap();
    let e = cut_along(&tet, &[vec![0, 1]]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    assert!(
        e.message.contains("edge 0-1") && e.message.contains("single edge"),
        "{}",
        e.message
    );
    // Every pair of vertices is adjacent: the automatic slit gets a second edge.
    let cut = cut_to_disk(&tet).unwrap();
    assert_consistent(&tet, &cut);
    assert_eq!(shape(cut.mesh()), (1, 1, true));
    assert_eq!(cut.seam_edges().len(), 2);
}
