//! STL input (ASCII and binary): facets become an indexed mesh with equal vertices welded,
//! and the result flattens like the same mesh read from OBJ.

use weft::{generate, Constraints, Mesh, Solver, SolverOptions};

/// A binary STL of `mesh` (coordinates rounded to f32, as STL stores them).
fn binary_stl(mesh: &Mesh) -> Vec<u8> {
    let mut out = vec![0u8; 80];
    out.extend((mesh.triangle_count() as u32).to_le_bytes());
    for t in mesh.triangles() {
        out.extend([0u8; 12]); // normal: unused by the reader
        for &v in t {
            for c in mesh.positions()[v as usize] {
                out.extend((c as f32).to_le_bytes());
            }
        }
        out.extend([0u8; 2]);
    }
    out
}

fn ascii_stl(mesh: &Mesh) -> String {
    let mut s = String::from("solid piece\n");
    for t in mesh.triangles() {
        s.push_str("facet normal 0 0 0\nouter loop\n");
        for &v in t {
            let p = mesh.positions()[v as usize];
            s.push_str(&format!(
                "vertex {} {} {}\n",
                p[0] as f32, p[1] as f32, p[2] as f32
            ));
        }
        s.push_str("endloop\nendfacet\n");
    }
    s.push_str("endsolid piece\n");
    s
}

/// The mesh with coordinates rounded to f32, the precision STL keeps.
fn f32_mesh(mesh: &Mesh) -> Mesh {
    let p = mesh
        .positions()
        .iter()
        .map(|p| p.map(|c| c as f32 as f64))
        .collect();
    Mesh::new(p, mesh.triangles().to_vec()).unwrap()
}

#[test]
fn binary_and_ascii_stl_weld_vertices_and_flatten_like_the_obj() {
    let mesh = f32_mesh(&generate::saddle(10, 1.0, 0.6));
    for (name, bytes) in [
        ("binary", binary_stl(&mesh)),
        ("ascii", ascii_stl(&mesh).into_bytes()),
    ] {
        let read = weft::io::read_stl_bytes(&bytes).unwrap();
        assert_eq!(
            read.vertex_count(),
            mesh.vertex_count(),
            "{name}: welded vertex count"
        );
        assert_eq!(read.triangle_count(), mesh.triangle_count());
        // Same faces up to the vertex numbering: compare face corner positions.
        for (a, b) in read.triangles().iter().zip(mesh.triangles()) {
            for k in 0..3 {
                assert_eq!(
                    read.positions()[a[k] as usize],
                    mesh.positions()[b[k] as usize],
                    "{name}"
                );
            }
        }
        assert!(read.validate().is_valid(), "{name}: {}", read.validate());
        let opts = SolverOptions::default();
        let mut s = Solver::new(&read, &Constraints::new(), &opts).unwrap();
        s.flatten().unwrap();
        let mut r = Solver::new(&mesh, &Constraints::new(), &opts).unwrap();
        r.flatten().unwrap();
        let (ea, eb) = (s.error().error_avg, r.error().error_avg);
        assert!(
            (ea - eb).abs() <= 1e-7 * eb,
            "{name}: error_avg {ea:e} vs {eb:e}"
        );
    }
}

#[test]
fn a_broken_stl_is_invalid_mesh_and_a_missing_one_io() {
    let e = weft::io::read_stl_bytes(b"solid x\nfacet normal 0 0 0\nouter loop\nvertex 1 2\n")
        .unwrap_err();
    assert_eq!(e.kind, weft::ErrorKind::InvalidMesh);
    let e = Mesh::from_file("/nonexistent/piece.stl").unwrap_err();
    assert_eq!(e.kind, weft::ErrorKind::Io);
    assert!(e.message.contains("piece.stl"));
}
