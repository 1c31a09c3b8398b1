//! The OBJ writer of a flattening with a uv per vertex.
//!
//! The file holds, in this order: a header comment (weft and its version, the units and the
//! yarn convention), one `v x y z` line per vertex (the 3D positions unchanged, in input
//! order, including vertices no face uses), one `vt u v` line per vertex (the flattening,
//! same order, so `vt` k belongs to `v` k) and one `f a/a b/b c/c` line per triangle
//! (1-based, corners in input order, so the piece keeps the orientation of the surface).
//!
//! Numbers are written with the shortest decimal text that reads back to the same `f64`
//! (Rust's `{}` formatting, or `{:e}` for magnitudes below 1e-5 or from 1e16 on, which
//! would otherwise need very long digit strings); reading the file back with
//! [`crate::io::read_obj_with_uv`] therefore gives bit-identical positions and uv.
//!
//! Conventions: uv is in the units of the 3D positions (true scale: a pattern piece cut at
//! 1:1 from the uv has the yarn lengths of the surface); u is the warp (grain) direction and
//! v the weft. Errors: a uv array of the wrong length or with non-finite values is
//! `InvalidArgument` naming the vertex; a failed write is `Io` naming the path.

use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::parallel::prelude::*;
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

/// Writes `mesh` with per-vertex `uv` (`#V by 2`) to the OBJ file `path`, atomically
/// ([`crate::io::write_file`]: a failed write keeps the old file). See the module docs for the
/// layout.
pub fn write_obj(path: impl AsRef<Path>, mesh: &Mesh, uv: &[[f64; 2]]) -> Result<()> {
    check_uv(mesh, uv)?;
    crate::io::write_file(path, |mut w| write_lines(&mut w, mesh, uv))
}

/// Writes the OBJ text of `mesh` and `uv` to any writer (a `Vec<u8>`, a socket, stdout).
/// A failed write is `Io`.
pub fn write_obj_to_writer<W: Write>(writer: &mut W, mesh: &Mesh, uv: &[[f64; 2]]) -> Result<()> {
    check_uv(mesh, uv)?;
    write_lines(writer, mesh, uv).map_err(|e| Error::io(format!("cannot write OBJ output: {e}")))
}

/// The OBJ text of `mesh` and `uv` as a string.
pub fn to_obj_string(mesh: &Mesh, uv: &[[f64; 2]]) -> Result<String> {
    let mut bytes = Vec::new();
    write_obj_to_writer(&mut bytes, mesh, uv)?;
    Ok(String::from_utf8(bytes).expect("the OBJ writer emits ASCII only"))
}

fn check_uv(mesh: &Mesh, uv: &[[f64; 2]]) -> Result<()> {
    if uv.len() != mesh.vertex_count() {
        return Err(Error::invalid_argument(format!(
            "uv has {} rows, the mesh has {} vertices",
            uv.len(),
            mesh.vertex_count()
        )));
    }
    if let Some(v) = uv
        .iter()
        .position(|w| !(w[0].is_finite() && w[1].is_finite()))
    {
        return Err(Error::invalid_argument(format!(
            "uv of vertex {v} is not finite ({}, {})",
            uv[v][0], uv[v][1]
        ))
        .at_vertex(v as u32));
    }
    Ok(())
}

fn write_lines<W: Write>(w: &mut W, mesh: &Mesh, uv: &[[f64; 2]]) -> std::io::Result<()> {
    writeln!(
        w,
        "# written by weft {} (Chebyshev-net flattening for woven fabric)",
        env!("CARGO_PKG_VERSION")
    )?;
    writeln!(
        w,
        "# {} vertices, {} faces; v = 3D positions (unchanged, input order), vt = flattening",
        mesh.vertex_count(),
        mesh.triangle_count()
    )?;
    writeln!(
        w,
        "# uv units = 3D units (true scale); u = warp / grain direction, v = weft"
    )?;
    write_v_vt(w, mesh.positions(), uv)?;
    write_formatted(w, mesh.triangles(), |line, t| {
        let (a, b, c) = (t[0] as u64 + 1, t[1] as u64 + 1, t[2] as u64 + 1);
        let _ = writeln!(line, "f {a}/{a} {b}/{b} {c}/{c}");
    })
}

/// The `v` lines of `positions` then the `vt` lines of `uv`. Shared with the cut-mesh
/// writer.
pub(crate) fn write_v_vt<W: Write>(
    w: &mut W,
    positions: &[[f64; 3]],
    uv: &[[f64; 2]],
) -> std::io::Result<()> {
    write_formatted(w, positions, |line, p| {
        line.push('v');
        for &x in p {
            line.push(' ');
            push_f64(line, x);
        }
        line.push('\n');
    })?;
    write_formatted(w, uv, |line, t| {
        line.push_str("vt");
        for &x in t {
            line.push(' ');
            push_f64(line, x);
        }
        line.push('\n');
    })
}

/// Lines per formatting task.
const LINES_PER_TASK: usize = 4096;

/// Tasks formatted side by side before their text is written (bounds the memory held).
const TASKS_PER_BATCH: usize = 32;

/// Writes `format(item)` for every item, in order. Formatting numbers is most of a
/// writer's time (1M faces: 2.5M shortest round-trip floats), so blocks of lines are
/// formatted in parallel into their own buffers, then written one after the other: the
/// bytes are the same for any thread count.
pub(crate) fn write_formatted<W: Write, T: Sync>(
    w: &mut W,
    items: &[T],
    format: impl Fn(&mut String, &T) + Sync,
) -> std::io::Result<()> {
    let format_block = |block: &[T]| {
        let mut text = String::with_capacity(block.len() * 48);
        block.iter().for_each(|item| format(&mut text, item));
        text
    };
    for batch in items.chunks(LINES_PER_TASK * TASKS_PER_BATCH) {
        if batch.len() <= LINES_PER_TASK {
            w.write_all(format_block(batch).as_bytes())?;
            continue;
        }
        let texts: Vec<String> = crate::parallel::install(|| {
            batch.par_chunks(LINES_PER_TASK).map(format_block).collect()
        });
        for text in &texts {
            w.write_all(text.as_bytes())?;
        }
    }
    Ok(())
}

/// Shortest round-trip text of a finite `x`: plain decimal in the usual range, exponent
/// notation for tiny and huge magnitudes.
fn push_f64(out: &mut String, x: f64) {
    let a = x.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        let _ = write!(out, "{x:e}");
    } else {
        let _ = write!(out, "{x}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ErrorKind;
    use crate::io::read_obj_with_uv;

    fn unique_dir(tag: &str) -> std::path::PathBuf {
        use std::sync::atomic::{AtomicU32, Ordering};
        static N: AtomicU32 = AtomicU32::new(0);
        let dir = std::env::temp_dir().join(format!(
            "weft-export-{tag}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Values that stress shortest round-trip formatting: thirds, tiny and huge
    /// magnitudes, negative zero, values next to powers of ten.
    fn awkward(i: usize) -> f64 {
        let base = [
            1.0 / 3.0,
            -2.0 / 7.0,
            1e-300,
            -4.9e-12,
            1.234_567_891_234_567_9e8,
            3.0e17,
            -0.0,
            0.1 + 0.2,
            f64::MIN_POSITIVE,
            9_999_999_999_999_998.0,
            1e-5,
            f64::EPSILON,
        ];
        base[i % base.len()] * (1.0 + i as f64 * 0.0625)
    }

    fn grid(n: usize) -> (Mesh, Vec<[f64; 2]>) {
        let mut p = Vec::new();
        let mut uv = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let k = j * n + i;
                p.push([
                    i as f64 / 3.0 + awkward(k) * 1e-3,
                    j as f64 * 0.7 - awkward(k + 5) * 1e-3,
                    awkward(k + 1),
                ]);
                uv.push([awkward(k + 2), awkward(k + 3)]);
            }
        }
        let mut t = Vec::new();
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                let a = (j * n + i) as u32;
                let (b, c, d) = (a + 1, a + n as u32, a + n as u32 + 1);
                t.push([a, b, d]);
                t.push([a, d, c]);
            }
        }
        (Mesh::new(p, t).unwrap(), uv)
    }

    #[test]
    fn written_file_reads_back_bit_exactly() {
        let (mesh, uv) = grid(6);
        let dir = unique_dir("roundtrip");
        let path = dir.join("piece.obj");
        write_obj(&path, &mesh, &uv).unwrap();
        let (back, back_uv) = read_obj_with_uv(&path).unwrap();
        let back_uv = back_uv.expect("every corner names its vt");
        assert_eq!(back.triangles(), mesh.triangles());
        assert_eq!(back.vertex_count(), mesh.vertex_count());
        for (a, b) in back.positions().iter().zip(mesh.positions()) {
            for k in 0..3 {
                assert_eq!(a[k].to_bits(), b[k].to_bits(), "position {a:?} vs {b:?}");
            }
        }
        for (a, b) in back_uv.iter().zip(&uv) {
            for k in 0..2 {
                assert_eq!(a[k].to_bits(), b[k].to_bits(), "uv {a:?} vs {b:?}");
            }
        }
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn unreferenced_vertices_keep_their_place() {
        // Vertex 1 is used by no face: its `v` line must still be there, in order.
        let p = vec![
            [0.0, 0.0, 0.0],
            [9.0, 9.0, 9.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.5],
        ];
        let mesh = Mesh::new(p.clone(), vec![[0, 2, 3]]).unwrap();
        let uv = [[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [0.0, 1.25]];
        let text = to_obj_string(&mesh, &uv).unwrap();
        let vs: Vec<&str> = text.lines().filter(|l| l.starts_with("v ")).collect();
        assert_eq!(vs, ["v 0 0 0", "v 9 9 9", "v 1 0 0", "v 0 1 0.5"]);
        assert_eq!(text.lines().filter(|l| l.starts_with("vt ")).count(), 4);
        assert!(text.contains("\nf 1/1 3/3 4/4\n"));
        let (back, back_uv) = crate::io::read_obj_with_uv_str(&text).unwrap();
        assert_eq!(back.positions(), &p[..]);
        let back_uv = back_uv.unwrap();
        assert_eq!(back_uv[3], [0.0, 1.25]);
    }

    #[test]
    fn header_names_weft_units_and_warp() {
        let (mesh, uv) = grid(2);
        let text = to_obj_string(&mesh, &uv).unwrap();
        let header: Vec<&str> = text.lines().take_while(|l| l.starts_with('#')).collect();
        let header = header.join("\n");
        assert!(header.contains(&format!("weft {}", env!("CARGO_PKG_VERSION"))));
        assert!(header.contains("uv units = 3D units"));
        assert!(header.contains("u = warp"));
    }

    #[test]
    fn bad_uv_and_unwritable_path_are_reported() {
        let (mesh, mut uv) = grid(3);
        let short = write_obj_to_writer(&mut Vec::new(), &mesh, &uv[1..]).unwrap_err();
        assert_eq!(short.kind, ErrorKind::InvalidArgument);
        uv[4][1] = f64::NAN;
        let nan = write_obj_to_writer(&mut Vec::new(), &mesh, &uv).unwrap_err();
        assert_eq!(
            (nan.kind, nan.vertex),
            (ErrorKind::InvalidArgument, Some(4))
        );
        uv[4][1] = 0.0;
        let dir = unique_dir("unwritable");
        let path = dir.join("no-such-folder").join("out.obj");
        let e = write_obj(&path, &mesh, &uv).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Io);
        assert!(
            e.message.contains(&path.display().to_string()),
            "{}",
            e.message
        );
        std::fs::remove_dir_all(dir).unwrap();
    }
}
