//! The seam file of `weft flatten --seams` (`weft::mesh::parse_seams`, as the command reads
//! it) on arbitrary text, and the parsed seams through `cut_along` / `cut_to_disk_along`
//! on small meshes: never a panic; a parse error is `InvalidArgument` naming a line that
//! exists; a cut either fails with `InvalidArgument` (a bad seam) or `NotDisk` (pieces),
//! with a message naming the vertex it carries, or returns a cut that keeps every promise
//! of `CutMesh` (tests/support/cut_common.rs's `assert_consistent`).
//!
//! The first byte picks the mesh (an open tube 6 around × 3 rings: vertex j·6 + i; the
//! tube with caps, centres 24 and 25; a torus 6 × 4: vertex j·6 + i; a 4 × 4 grid: vertex
//! j·5 + i) and whether automatic cuts complete the seams; the rest is the file.
#![no_main]

#[path = "common.rs"]
mod common;
#[path = "../../tests/support/cut_common.rs"]
mod cut_common;

use common::names_elements;
use libfuzzer_sys::fuzz_target;
use weft::{ErrorKind, Mesh};

fn mesh(choice: u8) -> Mesh {
    match choice % 4 {
        0 => cut_common::tube(6, 3, 1.0, 1.0),
        1 => cut_common::capped_cylinder(6, 3, 1.0, 1.0),
        2 => cut_common::torus(6, 4, 2.0, 0.5),
        _ => weft::generate::plane(4, 4, 1.0, 1.0).0,
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&choice, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    let (seams, lines) = match weft::mesh::parse_seams(&text) {
        Ok(parsed) => parsed,
        Err(e) => {
            assert_eq!(e.kind, ErrorKind::InvalidArgument, "{e:?}");
            let line_count = text.lines().count();
            if let Some(n) = e.message.strip_prefix("line ") {
                let n: usize = n.split(':').next().unwrap().parse().unwrap();
                assert!((1..=line_count).contains(&n), "{e:?} of {line_count} lines");
            } else {
                assert!(e.message.contains("no seam"), "{e:?}");
            }
            return;
        }
    };
    assert_eq!(seams.len(), lines.len());
    assert!(seams.iter().all(|s| !s.is_empty()));
    assert!(lines.windows(2).all(|w| w[0] < w[1]), "lines in order");
    let m = mesh(choice);
    let auto = choice & 4 != 0;
    let result = if auto {
        weft::cut_to_disk_along(&m, &seams)
    } else {
        weft::cut_along(&m, &seams)
    };
    match result {
        Ok(cut) => {
            cut_common::assert_consistent(&m, &cut);
            if auto {
                assert!(
                    cut.mesh().validate().is_valid(),
                    "the completed cut is no disk"
                );
            }
        }
        Err(e) => {
            assert!(
                matches!(e.kind, ErrorKind::InvalidArgument | ErrorKind::NotDisk),
                "{e:?}"
            );
            assert!(!e.message.is_empty());
            assert!(names_elements(&e.message, e.vertex, e.face), "{e:?}");
        }
    }
});
