//! The garment file: JSON, read with serde.
//!
//! ```json
//! {"shrinkage": [3, 1.5],
//!  "pieces": [{"name": "front", "mesh": "front.obj", "grain": [0, 0, 1]},
//!             {"name": "back",  "mesh": "back.obj",  "grain": [0, 0, 1], "grain_at": 120,
//!              "shrinkage": [4, 2]}],
//!  "seams":  [{"name": "left side", "match_points": false,
//!              "a": {"piece": "front", "vertices": [0, 25, 50]},
//!              "b": {"piece": "back",  "vertices": [24, 49, 74]}}]}
//! ```
//!
//! `mesh` paths are relative to the JSON file (absolute ones are taken as they are) and
//! read by [`Mesh::from_file`] (OBJ, OFF, STL). `grain` / `grain_at` are those of
//! `weft flatten --grain` (`grain_at` needs `grain`); `shrinkage` is `[warp_pct,
//! weft_pct]` for the garment or a piece (see [`super::shrinkage`]); a seam's `name`
//! defaults to "seam K" and `match_points` to false (see [`super::Seam`]). Unknown fields
//! are refused (a misspelt `grain_at` would otherwise be ignored silently).
//!
//! Errors (`InvalidArgument`): JSON that does not parse or does not fit, with its line and
//! column; a seam naming a piece that is not in the file; a mesh that cannot be read
//! (its own error kind, prefixed with the piece and the path).

use super::{Garment, GarmentPiece, Seam, SeamSide};
use crate::constraints::Grain;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GarmentFile {
    pieces: Vec<PieceEntry>,
    #[serde(default)]
    seams: Vec<SeamEntry>,
    shrinkage: Option<[f64; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PieceEntry {
    name: String,
    mesh: String,
    grain: Option<[f64; 3]>,
    grain_at: Option<u32>,
    shrinkage: Option<[f64; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SeamEntry {
    name: Option<String>,
    a: SideEntry,
    b: SideEntry,
    #[serde(default)]
    match_points: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SideEntry {
    piece: String,
    vertices: Vec<u32>,
}

impl Garment {
    /// Reads a garment file and the meshes it names (see the module docs). The garment is
    /// not validated yet (see [`Garment::validate`]).
    pub fn from_json_file(path: impl AsRef<Path>) -> Result<Garment> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::io(format!("cannot read {}: {e}", path.display())))?;
        let base = path.parent().unwrap_or(Path::new(""));
        Garment::from_json_str(&text, base).map_err(|mut e| {
            e.message = format!("{}: {}", path.display(), e.message);
            e
        })
    }

    /// Reads garment JSON text whose mesh paths are relative to `base`.
    pub fn from_json_str(text: &str, base: &Path) -> Result<Garment> {
        parse(text, |file| {
            let path = base.join(file);
            Mesh::from_file(&path).map(|mesh| (mesh, Some(path)))
        })
    }

    /// Reads garment JSON text with `load` reading each piece's mesh from its `mesh` text.
    pub fn from_json_with(
        text: &str,
        mut load: impl FnMut(&str) -> Result<Mesh>,
    ) -> Result<Garment> {
        parse(text, |file| load(file).map(|mesh| (mesh, None)))
    }
}

/// Reads garment JSON text with `load` giving each piece's mesh and its file.
#[allow(clippy::type_complexity)]
fn parse(
    text: &str,
    mut load: impl FnMut(&str) -> Result<(Mesh, Option<PathBuf>)>,
) -> Result<Garment> {
    {
        let file: GarmentFile = serde_json::from_str(text).map_err(|e| {
            Error::invalid_argument(format!(
                "line {} column {}: {}",
                e.line(),
                e.column(),
                strip_position(&e.to_string())
            ))
        })?;
        let mut garment = Garment {
            shrinkage: file.shrinkage.unwrap_or([0.0, 0.0]),
            ..Garment::default()
        };
        for (k, p) in file.pieces.iter().enumerate() {
            if p.grain_at.is_some() && p.grain.is_none() {
                return Err(Error::invalid_argument(format!(
                    "piece {:?} (piece {k}) has grain_at but no grain direction",
                    p.name
                )));
            }
            let (mesh, source) = load(&p.mesh).map_err(|mut e| {
                e.message = format!("piece {:?}: mesh {}: {}", p.name, p.mesh, e.message);
                e
            })?;
            garment.pieces.push(GarmentPiece {
                name: p.name.clone(),
                mesh,
                grain: p.grain.map(|direction| Grain {
                    direction,
                    at_vertex: p.grain_at,
                }),
                shrinkage: p.shrinkage,
                source,
            });
        }
        for (k, s) in file.seams.iter().enumerate() {
            let name = s.name.clone().unwrap_or_else(|| format!("seam {k}"));
            let side = |label: &str, side: &SideEntry| -> Result<SeamSide> {
                let piece = garment.piece_index(&side.piece).ok_or_else(|| {
                    let known: Vec<&str> = garment.pieces.iter().map(|p| p.name.as_str()).collect();
                    Error::invalid_argument(format!(
                        "seam {name:?} side {label} names piece {:?}, which is not in the \
                         garment (its pieces: {})",
                        side.piece,
                        known.join(", ")
                    ))
                })?;
                Ok(SeamSide {
                    piece,
                    vertices: side.vertices.clone(),
                })
            };
            let (a, b) = (side("a", &s.a)?, side("b", &s.b)?);
            garment.seams.push(Seam {
                name,
                a,
                b,
                match_points: s.match_points,
            });
        }
        Ok(garment)
    }
}

/// serde_json's message without its trailing " at line L column C" (given separately).
fn strip_position(message: &str) -> &str {
    match message.rfind(" at line ") {
        Some(k) => &message[..k],
        None => message,
    }
}
