//! `weft_garment`: pieces and seams flattened jointly (seams of equal uv length).

use super::boundary::{
    c_str, check_buffer, ffi_call, ffi_value, free_handle, new_handle, nullable, optional_output,
    output, query, reference, reference_mut, slice, write_array, Failure, Rows,
};
use super::garment_options::{options_to, weft_garment_options};
use super::garment_report::{piece_report, weft_garment_report, weft_piece_report};
use super::mesh::weft_mesh;
use super::status::weft_status;
use crate::constraints::Grain;
use crate::garment::{Garment, GarmentOptions, GarmentSolution, SeamReport};
use std::ffi::{c_char, c_int};

/// A garment: pieces (meshes with a name and an optional grain) and seams, and after
/// `weft_garment_solve` its solution.
#[allow(non_camel_case_types)]
pub struct weft_garment {
    inner: Garment,
    solution: Option<GarmentSolution>,
}

/// One seam of a solved garment (lengths in mesh units).
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct weft_seam_report {
    /// 3-D lengths of sides a and b.
    pub length_3d_a: f64,
    pub length_3d_b: f64,
    /// uv lengths of the sides at finished size.
    pub uv_length_a: f64,
    pub uv_length_b: f64,
    /// uv_length_a - uv_length_b, and its absolute value over the larger length.
    pub difference: f64,
    pub relative_difference: f64,
    /// Lengths on the cut pattern (shrinkage applied).
    pub cut_length_a: f64,
    pub cut_length_b: f64,
}

/// Creates an empty garment. On success `*out` receives a handle to free with
/// `weft_garment_free`.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_new(out: *mut *mut weft_garment) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        out.write(new_handle(weft_garment {
            inner: Garment::new(),
            solution: None,
        }));
        Ok(())
    })
}

/// Releases a garment. NULL is a no-op.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_free(garment: *mut weft_garment) {
    ffi_value((), || free_handle(garment, "garment"))
}

/// Adds a piece: a copy of `mesh`, called `name` (UTF-8, NUL-terminated; unique, usable as
/// a file name), with the grain `grain` (3 doubles, or NULL for none) through vertex
/// `grain_vertex` (negative: the vertex nearest the area centroid). On success
/// `*index_out` receives the piece's index. Names and grains are checked by
/// `weft_garment_solve`. Clears a previous solution.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_add_piece(
    garment: *mut weft_garment,
    name: *const c_char,
    mesh: *const weft_mesh,
    grain: *const f64,
    grain_vertex: i64,
    index_out: *mut usize,
) -> weft_status {
    ffi_call(|| {
        let g = reference_mut(garment, "garment")?;
        let mesh = reference(mesh, "mesh")?;
        let index_out = output(index_out, "index_out")?;
        let name = c_str(name, "name")?
            .to_str()
            .map_err(|_| Failure::invalid("argument `name` is not UTF-8"))?;
        let grain = if grain.is_null() {
            None
        } else {
            let d = slice(grain, 3, "grain")?;
            let at_vertex =
                match grain_vertex {
                    v if v < 0 => None,
                    v => Some(u32::try_from(v).map_err(|_| {
                        Failure::invalid(format!("grain_vertex {v} is out of range"))
                    })?),
                };
            Some(Grain {
                direction: [d[0], d[1], d[2]],
                at_vertex,
            })
        };
        let k = g.inner.add_piece(name, mesh.inner.clone(), grain);
        g.solution = None;
        index_out.write(k);
        Ok(())
    })
}

/// Sets the shrinkage `[warp_pct, weft_pct]` of piece `piece`, or of the whole garment
/// (pieces without their own) when `piece` is `SIZE_MAX`. The cut piece is scaled so that it
/// has its finished size after the fabric shrinks (u by 1 / (1 - warp/100), v by
/// 1 / (1 - weft/100)). `WEFT_ERR_INVALID_ARGUMENT` for a piece out of range; the values are
/// checked by `weft_garment_solve` (each in (-100, 100)). Clears a previous solution.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_set_shrinkage(
    garment: *mut weft_garment,
    piece: usize,
    warp_pct: f64,
    weft_pct: f64,
) -> weft_status {
    ffi_call(|| {
        let g = reference_mut(garment, "garment")?;
        let s = [warp_pct, weft_pct];
        match piece {
            usize::MAX => g.inner.shrinkage = s,
            k => {
                let count = g.inner.pieces.len();
                let p = g.inner.pieces.get_mut(k).ok_or_else(|| {
                    Failure::invalid(format!(
                        "piece {k} is out of range: the garment has {count}"
                    ))
                })?;
                p.shrinkage = Some(s);
            }
        }
        g.solution = None;
        Ok(())
    })
}

/// Adds a seam: side a is the vertex path `vertices_a` (`count_a` vertices along boundary
/// edges of piece `piece_a`, in sewing order), sewn to side b (`vertices_b` of `piece_b`);
/// `vertices_a[0]` meets `vertices_b[0]`. Both sides may be on one piece. With
/// `match_points` non-zero the k-th edges of the sides get equal lengths too (equal counts
/// needed). On success `*index_out` receives the seam's index (its name is "seam K"). The
/// paths are checked by `weft_garment_solve`. Clears a previous solution.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_add_seam(
    garment: *mut weft_garment,
    piece_a: usize,
    vertices_a: *const u32,
    count_a: usize,
    piece_b: usize,
    vertices_b: *const u32,
    count_b: usize,
    match_points: c_int,
    index_out: *mut usize,
) -> weft_status {
    ffi_call(|| {
        let g = reference_mut(garment, "garment")?;
        let index_out = output(index_out, "index_out")?;
        let a = slice(vertices_a, count_a, "vertices_a")?;
        let b = slice(vertices_b, count_b, "vertices_b")?;
        let k = g
            .inner
            .add_seam((piece_a, a), (piece_b, b), match_points != 0);
        g.solution = None;
        index_out.write(k);
        Ok(())
    })
}

/// Validates the garment and flattens all pieces jointly with the default options: the
/// same as `weft_garment_solve_with(garment, NULL, NULL)`. Bad garments are
/// `WEFT_ERR_INVALID_ARGUMENT` with a message naming the seam, the piece and the vertex; a
/// piece's mesh that is not a disk is the solver's status, its message prefixed with the
/// piece name.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_solve(garment: *mut weft_garment) -> weft_status {
    solve(garment, std::ptr::null(), std::ptr::null_mut())
}

/// Validates the garment and flattens all pieces jointly with `options` (NULL for
/// `weft_garment_options_default()`). `report` (nullable) receives what the solve did, on
/// success only. A bad option is `WEFT_ERR_INVALID_ARGUMENT` with a message naming the field
/// (`options.seam_weight: ...`), checked before anything is solved; the garment's own
/// failures are those of `weft_garment_solve`. Any failure leaves the garment unsolved.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_solve_with(
    garment: *mut weft_garment,
    options: *const weft_garment_options,
    report: *mut weft_garment_report,
) -> weft_status {
    solve(garment, options, report)
}

fn solve(
    garment: *mut weft_garment,
    options: *const weft_garment_options,
    report: *mut weft_garment_report,
) -> weft_status {
    ffi_call(|| {
        let g = reference_mut(garment, "garment")?;
        g.solution = None;
        let options = match nullable(options, "options")? {
            Some(o) => options_to(o)?,
            None => GarmentOptions::default(),
        };
        let report = optional_output(report, "report")?;
        let s = g.inner.solve(&options)?;
        if let Some(out) = report {
            out.write(weft_garment_report::from(&s));
        }
        g.solution = Some(s);
        Ok(())
    })
}

/// Writes the report of piece `piece` of the solved garment to `*out`: its error, shear,
/// flips, overlaps and grain in the garment, against its own separate flattening's.
/// `WEFT_ERR_INVALID_ARGUMENT` (`*out` untouched) before a solve or for a piece out of
/// range.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_piece_report(
    garment: *const weft_garment,
    piece: usize,
    out: *mut weft_piece_report,
) -> weft_status {
    ffi_call(|| {
        let g = reference(garment, "garment")?;
        let out = output(out, "out")?;
        let s = solution(g)?;
        if piece >= s.pieces.len() {
            return Err(Failure::invalid(format!(
                "piece {piece} is out of range: the garment has {}",
                s.pieces.len()
            )));
        }
        out.write(piece_report(s, piece));
        Ok(())
    })
}

fn solution(g: &weft_garment) -> Result<&GarmentSolution, Failure> {
    g.solution.as_ref().ok_or_else(|| {
        Failure::invalid(
            "the garment is not solved: call weft_garment_solve or weft_garment_solve_with",
        )
    })
}

/// The number of pieces added; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_piece_count(garment: *const weft_garment) -> usize {
    query(garment, "garment", 0, |g| g.inner.pieces.len())
}

/// The number of seams added; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_seam_count(garment: *const weft_garment) -> usize {
    query(garment, "garment", 0, |g| g.inner.seams.len())
}

/// The vertex count of piece `piece` (the rows `weft_garment_get_uv` writes); 0 for NULL
/// or a piece out of range.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_piece_vertex_count(
    garment: *const weft_garment,
    piece: usize,
) -> usize {
    query(garment, "garment", 0, |g| {
        g.inner
            .pieces
            .get(piece)
            .map_or(0, |p| p.mesh.vertex_count())
    })
}

/// Writes the cut uv of piece `piece` (`capacity x 2` doubles, u v per vertex; shrinkage
/// applied) to `uv_out`. Count: `weft_garment_piece_vertex_count`. The getter protocol of
/// the header's preamble: (NULL, 0) is a size query, `WEFT_ERR_BUFFER_TOO_SMALL` (buffer
/// untouched) below the count. `WEFT_ERR_INVALID_ARGUMENT` before `weft_garment_solve` or
/// for a piece out of range.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_get_uv(
    garment: *const weft_garment,
    piece: usize,
    uv_out: *mut f64,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let g = reference(garment, "garment")?;
        check_buffer(uv_out, capacity, "uv_out")?;
        let s = solution(g)?;
        let p = s.pieces.get(piece).ok_or_else(|| {
            Failure::invalid(format!(
                "piece {piece} is out of range: the garment has {}",
                s.pieces.len()
            ))
        })?;
        let rows = Rows::new("uv_out", 2, "vertices", "weft_garment_piece_vertex_count");
        write_array(uv_out, capacity, p.uv.len(), &rows, || {
            p.uv.iter().flatten().copied()
        })
    })
}

/// Writes the report of seam `seam` of the solved garment to `*out`.
/// `WEFT_ERR_INVALID_ARGUMENT` (`*out` untouched) before `weft_garment_solve` or for a seam
/// out of range.
#[no_mangle]
pub unsafe extern "C" fn weft_garment_seam_report(
    garment: *const weft_garment,
    seam: usize,
    out: *mut weft_seam_report,
) -> weft_status {
    ffi_call(|| {
        let g = reference(garment, "garment")?;
        let out = output(out, "out")?;
        let s = solution(g)?;
        let r = s.seams.get(seam).ok_or_else(|| {
            Failure::invalid(format!(
                "seam {seam} is out of range: the garment has {}",
                s.seams.len()
            ))
        })?;
        out.write(weft_seam_report::from(r));
        Ok(())
    })
}

impl From<&SeamReport> for weft_seam_report {
    /// Every field of the Rust report is named here, none with `..`: a field added to
    /// [`SeamReport`] does not compile until it is carried over to the C struct or left out
    /// on purpose, so the two cannot drift apart unnoticed.
    fn from(r: &SeamReport) -> weft_seam_report {
        let SeamReport {
            // Strings and the seam's larger 3-D length: the C caller has the names it gave
            // and both 3-D lengths.
            name: _,
            piece_a: _,
            piece_b: _,
            length_3d: _,
            length_3d_a,
            length_3d_b,
            uv_length_a,
            uv_length_b,
            difference,
            relative_difference,
            cut_length_a,
            cut_length_b,
        } = *r;
        weft_seam_report {
            length_3d_a,
            length_3d_b,
            uv_length_a,
            uv_length_b,
            difference,
            relative_difference,
            cut_length_a,
            cut_length_b,
        }
    }
}
