//! The OBJ and OFF readers on arbitrary text: never a panic; an error is `InvalidMesh`
//! (never `Io` for in-memory text) with a message; a success is a mesh that satisfies
//! `Mesh::new`'s guarantees (non-empty, indices in range, finite coordinates), whose
//! validation report can be built and printed, and whose uv (when returned) has one row
//! per vertex.
#![no_main]

use libfuzzer_sys::fuzz_target;
use weft::{ErrorKind, Mesh};

fn check_mesh(m: &Mesh) {
    let nv = m.vertex_count();
    assert!(nv > 0 && m.triangle_count() > 0, "empty mesh accepted");
    for t in m.triangles() {
        assert!(
            t.iter().all(|&i| (i as usize) < nv),
            "index out of range accepted: {t:?}"
        );
    }
    for p in m.positions() {
        assert!(
            p.iter().all(|c| c.is_finite() && c.abs() <= 1e150),
            "bad coordinate accepted: {p:?}"
        );
    }
    let report = m.validate();
    let _ = report.to_string();
    if let Some(e) = report.first_error() {
        assert!(matches!(
            e.kind,
            ErrorKind::InvalidMesh | ErrorKind::NotDisk
        ));
        assert!(!e.message.is_empty());
    }
}

fn check_error(e: &weft::Error) {
    assert_eq!(
        e.kind,
        ErrorKind::InvalidMesh,
        "unexpected kind for {:?}",
        e
    );
    assert!(!e.message.is_empty());
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match weft::mesh::read_obj_with_uv_str(&text) {
        Ok((m, uv)) => {
            check_mesh(&m);
            if let Some(uv) = uv {
                assert_eq!(uv.len(), m.vertex_count());
            }
        }
        Err(e) => check_error(&e),
    }
    match weft::mesh::read_off_str(&text) {
        Ok(m) => check_mesh(&m),
        Err(e) => check_error(&e),
    }
});
