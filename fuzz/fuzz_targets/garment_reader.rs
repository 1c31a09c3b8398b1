//! The garment file of `weft garment` (`weft::Garment::from_json_with`, the parser the
//! command runs, with the meshes it names supplied in memory) on arbitrary text, then its
//! validation and, when valid, a short joint solve: never a panic; a refusal is a specific
//! kind with a message; a solved garment has finite uv for every vertex of every piece and
//! one report per seam.
//!
//! Mesh names: "grid" is a 4 × 4 plane (vertex j·5 + i), "strip" a 6 × 1 plane (vertex
//! j·7 + i), "saddle" a curved 4 × 4 sheet; any other name is a missing file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use weft::{generate, Error, ErrorKind, Garment, GarmentOptions, Mesh};

fn load(name: &str) -> Result<Mesh, Error> {
    match name {
        "grid" => Ok(generate::plane(4, 4, 1.0, 1.0).0),
        "strip" => Ok(generate::plane(6, 1, 3.0, 0.5).0),
        "saddle" => Ok(generate::saddle(4, 1.0, 0.3)),
        other => Err(Error::io(format!("cannot read {other}: no such mesh"))),
    }
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let garment = match Garment::from_json_with(&text, load) {
        Ok(g) => g,
        Err(e) => {
            assert!(
                matches!(
                    e.kind,
                    ErrorKind::InvalidArgument | ErrorKind::Io | ErrorKind::InvalidMesh
                ),
                "{e:?}"
            );
            assert!(!e.message.is_empty());
            return;
        }
    };
    if let Err(e) = garment.validate() {
        assert!(
            matches!(
                e.kind,
                ErrorKind::InvalidArgument | ErrorKind::InvalidMesh | ErrorKind::NotDisk
            ),
            "{e:?}"
        );
        assert!(!e.message.is_empty());
        return;
    }
    let options = GarmentOptions {
        max_iterations: 5,
        ..GarmentOptions::default()
    };
    match garment.solve(&options) {
        Ok(solution) => {
            assert_eq!(solution.pieces.len(), garment.pieces.len());
            for piece in &solution.pieces {
                assert!(piece.uv.iter().flatten().all(|x| x.is_finite()));
            }
            assert_eq!(solution.seams.len(), garment.seams.len());
        }
        Err(e) => assert!(!e.message.is_empty(), "{e:?}"),
    }
});
