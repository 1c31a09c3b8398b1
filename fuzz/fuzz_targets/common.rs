//! Shared input shapes of the weft fuzz targets: meshes that are mostly near-valid (a
//! jittered grid with arbitrary edits) so the fuzzer gets past construction and validation
//! into the solver, plus fully raw arrays.
#![allow(dead_code)]

use arbitrary::Arbitrary;
use weft::{ErrorKind, Mesh};

/// A mesh description: either raw arrays or a grid with edits.
#[derive(Arbitrary, Debug, Clone)]
pub enum MeshSpec {
    Raw {
        positions: Vec<[f64; 3]>,
        triangles: Vec<[u32; 3]>,
    },
    Grid {
        nx: u8,
        ny: u8,
        /// Per-vertex height offsets in 1/16 units (cycled).
        heights: Vec<i8>,
        edits: Vec<Edit>,
    },
}

/// One change to a grid mesh.
#[derive(Arbitrary, Debug, Clone)]
pub enum Edit {
    /// Overwrites a coordinate of a vertex (modulo the count) with any f64.
    SetCoordinate {
        vertex: u16,
        axis: u8,
        value: f64,
    },
    /// Overwrites a corner of a face (modulo the count) with any index.
    SetCorner {
        face: u16,
        corner: u8,
        index: u32,
    },
    /// Reverses the orientation of a face.
    Flip {
        face: u16,
    },
    /// Appends a copy of a face, or a face on arbitrary vertices.
    Duplicate {
        face: u16,
    },
    AddFace {
        a: u16,
        b: u16,
        c: u16,
    },
    /// Removes a face.
    Remove {
        face: u16,
    },
    /// Appends an unreferenced vertex.
    AddVertex {
        x: i16,
        y: i16,
        z: i16,
    },
    /// Scales every coordinate by 2^exp (tiny to huge pieces).
    Scale {
        exp: i8,
    },
}

pub const MAX_GRID: usize = 12;

/// The arrays of a spec, capped to small sizes.
pub fn build(spec: &MeshSpec) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    match spec {
        MeshSpec::Raw {
            positions,
            triangles,
        } => (
            positions.iter().take(256).copied().collect(),
            triangles.iter().take(256).copied().collect(),
        ),
        MeshSpec::Grid {
            nx,
            ny,
            heights,
            edits,
        } => {
            let nx = 1 + *nx as usize % MAX_GRID;
            let ny = 1 + *ny as usize % MAX_GRID;
            let mut p = Vec::new();
            for j in 0..=ny {
                for i in 0..=nx {
                    let k = j * (nx + 1) + i;
                    let h = if heights.is_empty() {
                        0.0
                    } else {
                        heights[k % heights.len()] as f64 / 16.0
                    };
                    p.push([i as f64, j as f64, h]);
                }
            }
            let mut t = Vec::new();
            for j in 0..ny {
                for i in 0..nx {
                    let a = (j * (nx + 1) + i) as u32;
                    let (b, c) = (a + 1, a + nx as u32 + 1);
                    t.push([a, b, c + 1]);
                    t.push([a, c + 1, c]);
                }
            }
            for e in edits.iter().take(16) {
                apply(e, &mut p, &mut t);
            }
            (p, t)
        }
    }
}

fn apply(e: &Edit, p: &mut Vec<[f64; 3]>, t: &mut Vec<[u32; 3]>) {
    let nv = p.len().max(1);
    let nf = t.len().max(1);
    match *e {
        Edit::SetCoordinate {
            vertex,
            axis,
            value,
        } => {
            if let Some(q) = p.get_mut(vertex as usize % nv) {
                q[axis as usize % 3] = value;
            }
        }
        Edit::SetCorner {
            face,
            corner,
            index,
        } => {
            if let Some(f) = t.get_mut(face as usize % nf) {
                // Mostly in range, sometimes anything.
                f[corner as usize % 3] = if index & 0x8000_0000 != 0 {
                    index
                } else {
                    index % nv as u32
                };
            }
        }
        Edit::Flip { face } => {
            if let Some(f) = t.get_mut(face as usize % nf) {
                f.swap(1, 2);
            }
        }
        Edit::Duplicate { face } => {
            if let Some(&f) = t.get(face as usize % nf) {
                t.push(f);
            }
        }
        Edit::AddFace { a, b, c } => {
            t.push([a, b, c].map(|x| (x as usize % nv) as u32));
        }
        Edit::Remove { face } => {
            if !t.is_empty() {
                t.remove(face as usize % nf);
            }
        }
        Edit::AddVertex { x, y, z } => p.push([x as f64, y as f64, z as f64]),
        Edit::Scale { exp } => {
            let s = 2f64.powi(exp as i32);
            p.iter_mut().flatten().for_each(|c| *c *= s);
        }
    }
}

/// Whether `message` names vertex `v` / face `f` as the error says: the number appears as a
/// whole number in the text ("vertex 7", "edge 7-9", "faces 3 and 7", "(3, 7, 9)").
pub fn names_elements(message: &str, vertex: Option<u32>, face: Option<u32>) -> bool {
    let numbers: Vec<&str> = message
        .split(|c: char| !c.is_ascii_digit())
        .filter(|w| !w.is_empty())
        .collect();
    let has = |x: u32| numbers.contains(&x.to_string().as_str());
    vertex.is_none_or(has) && face.is_none_or(has)
}

/// What every mesh a reader returns must satisfy: non-empty, indices in range, finite
/// coordinates (within the readers' 1e150), and a validation report that can be built and
/// printed whose first error has a mesh kind and a message.
pub fn check_read_mesh(m: &Mesh) {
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

/// A reader's refusal of in-memory bytes: `InvalidMesh` (never `Io`) with a message.
pub fn check_read_error(e: &weft::Error) {
    assert_eq!(
        e.kind,
        ErrorKind::InvalidMesh,
        "unexpected kind for {:?}",
        e
    );
    assert!(!e.message.is_empty());
}
