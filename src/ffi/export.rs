//! Pattern output from C: the SVG, DXF and OBJ writers of `weft export` / `weft flatten`
//! (`crate::export`), over a solver's current uv or over a mesh and a uv array, written to a
//! file (atomically, `crate::io::write_file`) or into a caller's buffer. The outline,
//! the seam-allowance offset and the boundary report are in `src/ffi/outline.rs`.
//!
//! The `_to_buffer` functions are getters of the one protocol (docs/c-api.md, "Getters"):
//! `capacity` counts bytes (a row is one byte), the size is the `_count` function beside
//! each (the text's length + 1 for the NUL), `(NULL, 0)` is a size query, a short buffer is
//! `WEFT_ERR_BUFFER_TOO_SMALL` and untouched. The counts are computed: a `_count` call runs
//! the writer and measures its text, so a query followed by a fill runs it twice. The
//! writers are deterministic (same input, same bytes), so the two runs agree.

use super::boundary::{
    self, c_str, ffi_call, ffi_value, nullable, output, reference, uv_rows, write_array, Failure,
    Rows,
};
use super::mesh::weft_mesh;
use super::solver::weft_solver;
use super::status::weft_status;
use crate::export::dxf::{to_dxf_string_as, DxfFlavor, DxfOptions};
use crate::export::svg::{pattern_svg, pattern_svg_cad, SvgOptions};
use crate::export::Units;
use crate::mesh::Mesh;
use crate::pattern::{Piece, PieceOptions};
use std::borrow::Cow;
use std::ffi::c_char;
use std::path::PathBuf;

/// `weft_export_options.units`: millimetres (the default).
pub const WEFT_UNITS_MM: u32 = 0;
/// `weft_export_options.units`: centimetres.
pub const WEFT_UNITS_CM: u32 = 1;
/// `weft_export_options.units`: inches.
pub const WEFT_UNITS_IN: u32 = 2;

/// `weft_export_options.dxf_flavor`: named layers (CUT_LINE, SEW_LINE, GRAIN_LINE,
/// ISOLINES_U, ISOLINES_V, LABELS), R12 POLYLINE with bulges (the default).
pub const WEFT_DXF_FLAVOR_PLAIN: u32 = 0;
/// `weft_export_options.dxf_flavor`: the AAMA/ASTM D6673 layer numbers (1 boundary, 7 grain
/// line, 8 internal lines, 14 sew line), the piece as a block (as `astm` true).
pub const WEFT_DXF_FLAVOR_ASTM: u32 = 1;
/// `weft_export_options.dxf_flavor`: the cut line alone as a closed LWPOLYLINE, for
/// OpenSCAD's `import()`.
pub const WEFT_DXF_FLAVOR_OPENSCAD: u32 = 2;

/// `weft_export_options.svg_flavor`: every line (cut, sew, grain, isolines) and the labels
/// (the default).
pub const WEFT_SVG_FLAVOR_PLAIN: u32 = 0;
/// `weft_export_options.svg_flavor`: the cut line alone, filled without stroke, for CAD
/// import (OpenSCAD, FreeCAD).
pub const WEFT_SVG_FLAVOR_CAD: u32 = 1;

/// What a pattern drawing holds and how it is scaled: the options of `weft export`. Always
/// start from `weft_export_options_default()` and change fields, so that fields added in
/// later versions get their defaults.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct weft_export_options {
    /// The drawing unit, `WEFT_UNITS_MM` (default), `WEFT_UNITS_CM` or `WEFT_UNITS_IN`: the
    /// SVG width/height suffix and the DXF `$INSUNITS`.
    pub units: u32,
    /// Drawing units per uv unit (default 1; e.g. 1000 for a mesh in metres drawn in mm);
    /// positive and finite.
    pub scale: f64,
    /// DXF layers by the AAMA/ASTM D6673 convention (the `--astm` of the CLI; default
    /// false); contradicts `dxf_flavor` `WEFT_DXF_FLAVOR_OPENSCAD`.
    pub astm: bool,
    /// The DXF dialect: `WEFT_DXF_FLAVOR_PLAIN` (default), `_ASTM` or `_OPENSCAD`.
    pub dxf_flavor: u32,
    /// The SVG drawing: `WEFT_SVG_FLAVOR_PLAIN` (default) or `WEFT_SVG_FLAVOR_CAD`.
    pub svg_flavor: u32,
    /// Seam allowance D in uv units (default 0 = none): the cut line is the outline offset
    /// outward by D with round corners, the outline becomes the sew line. Otherwise
    /// positive and finite.
    pub seam_allowance: f64,
    /// Spacing h of the u- and v-isolines drawn as internal lines, in uv units (default 0 =
    /// none). Otherwise positive and finite.
    pub isoline_spacing: f64,
    /// Level offsets of the u- and v-isolines: levels k h + offset (default 0).
    pub isoline_offset_u: f64,
    pub isoline_offset_v: f64,
    /// The piece name (UTF-8, NUL-terminated; labels, the DXF block and `Piece Name:`
    /// text); NULL (the default) is "PIECE". Read during the call only.
    pub name: *const c_char,
}

/// The default export options: millimetres, scale 1, plain DXF and SVG, no seam allowance,
/// no isolines, piece name "PIECE" (those of `weft export`).
#[no_mangle]
pub extern "C" fn weft_export_options_default() -> weft_export_options {
    ffi_value(defaults(), defaults)
}

fn defaults() -> weft_export_options {
    weft_export_options {
        units: WEFT_UNITS_MM,
        scale: 1.0,
        astm: false,
        dxf_flavor: WEFT_DXF_FLAVOR_PLAIN,
        svg_flavor: WEFT_SVG_FLAVOR_PLAIN,
        seam_allowance: 0.0,
        isoline_spacing: 0.0,
        isoline_offset_u: 0.0,
        isoline_offset_v: 0.0,
        name: std::ptr::null(),
    }
}

/// The options of a C call, checked and converted.
struct Options {
    piece: PieceOptions,
    units: Units,
    scale: f64,
    dxf: DxfFlavor,
    svg_cad: bool,
}

fn options_from(options: *const weft_export_options) -> Result<Options, Failure> {
    let o = nullable(options, "options")?
        .copied()
        .unwrap_or_else(defaults);
    let units = match o.units {
        WEFT_UNITS_MM => Units::Mm,
        WEFT_UNITS_CM => Units::Cm,
        WEFT_UNITS_IN => Units::In,
        u => {
            return Err(Failure::invalid(format!(
                "options.units {u} is not WEFT_UNITS_MM, WEFT_UNITS_CM or WEFT_UNITS_IN"
            )))
        }
    };
    // As the CLI's --astm and --dxf-flavor: astm selects the ASTM flavour and contradicts
    // the OpenSCAD one.
    let dxf = match (o.dxf_flavor, o.astm) {
        (WEFT_DXF_FLAVOR_PLAIN, false) => DxfFlavor::Plain,
        (WEFT_DXF_FLAVOR_PLAIN | WEFT_DXF_FLAVOR_ASTM, _) => DxfFlavor::Astm,
        (WEFT_DXF_FLAVOR_OPENSCAD, false) => DxfFlavor::OpenScad,
        (WEFT_DXF_FLAVOR_OPENSCAD, true) => {
            return Err(Failure::invalid(
                "options.astm contradicts options.dxf_flavor WEFT_DXF_FLAVOR_OPENSCAD",
            ))
        }
        (f, _) => {
            return Err(Failure::invalid(format!(
                "options.dxf_flavor {f} is not WEFT_DXF_FLAVOR_PLAIN, WEFT_DXF_FLAVOR_ASTM or \
                 WEFT_DXF_FLAVOR_OPENSCAD"
            )))
        }
    };
    let svg_cad = match o.svg_flavor {
        WEFT_SVG_FLAVOR_PLAIN => false,
        WEFT_SVG_FLAVOR_CAD => true,
        f => {
            return Err(Failure::invalid(format!(
                "options.svg_flavor {f} is not WEFT_SVG_FLAVOR_PLAIN or WEFT_SVG_FLAVOR_CAD"
            )))
        }
    };
    let name = if o.name.is_null() {
        "PIECE".to_string()
    } else {
        c_str(o.name, "options.name")?
            .to_str()
            .map_err(|_| Failure::invalid("options.name is not valid UTF-8"))?
            .to_string()
    };
    // 0 means "none" for both; any other value goes to the library, which refuses what is
    // not positive and finite with its own message.
    let some = |x: f64| (x != 0.0).then_some(x);
    Ok(Options {
        piece: PieceOptions {
            name,
            seam_allowance: some(o.seam_allowance),
            isoline_spacing: some(o.isoline_spacing),
            isoline_offset: [o.isoline_offset_u, o.isoline_offset_v],
        },
        units,
        scale: o.scale,
        dxf,
        svg_cad,
    })
}

/// The SVG text, as `weft export --svg` writes it.
fn svg_text(mesh: &Mesh, uv: &[[f64; 2]], o: &Options) -> Result<String, Failure> {
    let piece = Piece::new(mesh, uv, &o.piece)?;
    let svg = SvgOptions {
        units: o.units,
        scale: o.scale,
        ..SvgOptions::default()
    };
    Ok(if o.svg_cad {
        pattern_svg_cad(&piece, &svg)?
    } else {
        pattern_svg(&piece, &svg)?
    })
}

/// The DXF text, as `weft export --dxf` writes it.
fn dxf_text(mesh: &Mesh, uv: &[[f64; 2]], o: &Options) -> Result<String, Failure> {
    let piece = Piece::new(mesh, uv, &o.piece)?;
    let dxf = DxfOptions {
        units: o.units,
        scale: o.scale,
        astm: o.dxf == DxfFlavor::Astm,
    };
    Ok(to_dxf_string_as(&piece, &dxf, o.dxf)?)
}

/// The OBJ text, as `weft flatten -o` writes it.
fn obj_text(mesh: &Mesh, uv: &[[f64; 2]]) -> Result<String, Failure> {
    Ok(crate::io::obj::to_obj_string(mesh, uv)?)
}

/// The mesh and current uv of a solver (`WEFT_ERR_INVALID_ARGUMENT` before it has a uv).
pub(crate) fn solver_piece<'a>(
    solver: *const weft_solver,
) -> Result<(&'a Mesh, &'a [[f64; 2]]), Failure> {
    let s = &reference(solver, "solver")?.inner;
    if !s.has_uv() {
        return Err(Failure::invalid(
            "the solver has no uv yet: call weft_solver_init_lscm, weft_solver_set_uv, \
             weft_solver_step or weft_solver_flatten first",
        ));
    }
    Ok((s.mesh(), s.uv()))
}

/// A mesh handle and a `vertex_count x 2` uv array.
pub(crate) fn mesh_piece<'a>(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
) -> Result<(&'a Mesh, Vec<[f64; 2]>), Failure> {
    let mesh = &reference(mesh, "mesh")?.inner;
    let uv = uv_rows(uv, vertex_count, mesh.vertex_count(), "the mesh")?;
    Ok((mesh, uv))
}

/// Writes `text` to `path` atomically (a failure keeps an existing file as it was).
fn to_file(path: PathBuf, text: &str) -> Result<(), Failure> {
    Ok(crate::io::write_file(&path, |w| {
        w.write_all(text.as_bytes())
    })?)
}

/// Writes `text` and its terminating NUL into the caller's `buffer` of `capacity` bytes by
/// the getter protocol, the size counted by the exported function `count`.
fn fill(
    buffer: *mut c_char,
    capacity: usize,
    text: &str,
    count: &'static str,
) -> Result<(), Failure> {
    let rows = Rows::new("buffer", 1, "bytes", count);
    write_array(buffer, capacity, text.len() + 1, &rows, || {
        text.bytes().chain(std::iter::once(0)).map(|b| b as c_char)
    })
}

/// Writes a count to the caller's `count` (checked before any work by [`output`]).
pub(crate) fn put_count(
    count: *mut usize,
    value: impl FnOnce() -> Result<usize, Failure>,
) -> Result<(), Failure> {
    let count = output(count, "count")?;
    count.write(value()?);
    Ok(())
}

/// What an export function writes: a drawing of the piece or the mesh with its uv.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Svg,
    Dxf,
    Obj,
}

/// Where the piece comes from: a solver's current uv, or a mesh and a uv array.
#[derive(Clone, Copy)]
enum Source {
    Solver(*const weft_solver),
    Uv(*const weft_mesh, *const f64, usize),
}

/// Where the text goes: a file (replaced atomically), a caller's buffer by the getter
/// protocol, or only its size (with the NUL) into `*count`.
#[derive(Clone, Copy)]
enum Sink {
    File(*const c_char),
    Buffer(*mut c_char, usize),
    Count(*mut usize),
}

/// A uv borrowed from a solver or read from a caller's array.
type Uv<'a> = Cow<'a, [[f64; 2]]>;

impl Source {
    /// The mesh and the uv.
    fn piece<'a>(self) -> Result<(&'a Mesh, Uv<'a>), Failure> {
        Ok(match self {
            Source::Solver(solver) => {
                let (mesh, uv) = solver_piece(solver)?;
                (mesh, Cow::Borrowed(uv))
            }
            Source::Uv(mesh, uv, vertex_count) => {
                let (mesh, uv) = mesh_piece(mesh, uv, vertex_count)?;
                (mesh, Cow::Owned(uv))
            }
        })
    }
}

impl Format {
    /// The text, as the CLI writes it (`options` is not read for OBJ).
    fn text(
        self,
        mesh: &Mesh,
        uv: &[[f64; 2]],
        options: *const weft_export_options,
    ) -> Result<String, Failure> {
        match self {
            Format::Svg => svg_text(mesh, uv, &options_from(options)?),
            Format::Dxf => dxf_text(mesh, uv, &options_from(options)?),
            Format::Obj => obj_text(mesh, uv),
        }
    }

    /// The exported `_count` function that gives the buffer size for this format and
    /// source (named in the message of a short buffer).
    fn count_function(self, source: Source) -> &'static str {
        match (self, matches!(source, Source::Uv(..))) {
            (Format::Svg, false) => "weft_export_svg_count",
            (Format::Svg, true) => "weft_export_svg_uv_count",
            (Format::Dxf, false) => "weft_export_dxf_count",
            (Format::Dxf, true) => "weft_export_dxf_uv_count",
            (Format::Obj, false) => "weft_export_obj_count",
            (Format::Obj, true) => "weft_export_obj_uv_count",
        }
    }
}

/// The one body of the export functions: the text of `source` in `format` with `options`,
/// to `sink`. The checks run in the order the header documents: the path and the count
/// pointer before any work, then the source, then the options, then the writer.
fn export_to(
    format: Format,
    source: Source,
    options: *const weft_export_options,
    sink: Sink,
) -> weft_status {
    ffi_call(|| {
        let text = || {
            let (mesh, uv) = source.piece()?;
            format.text(mesh, &uv, options)
        };
        match sink {
            Sink::File(path) => {
                let path = boundary::path(path)?;
                to_file(path, &text()?)
            }
            Sink::Buffer(buffer, capacity) => {
                fill(buffer, capacity, &text()?, format.count_function(source))
            }
            Sink::Count(count) => put_count(count, || Ok(text()?.len() + 1)),
        }
    })
}

/// Writes the pattern of the solver's current uv as SVG to `path` (NUL-terminated), as
/// `weft export --svg` does with the same options (`options` NULL: the defaults): the cut
/// line (the seam-allowance offset, or the outline), the sew line, the grain line, the
/// isolines and the labels, at true scale (`scale` drawing units per uv unit). The file is
/// replaced atomically: a failed write (`WEFT_ERR_IO`, naming the path) leaves an existing
/// file as it was. `WEFT_ERR_INVALID_ARGUMENT` for bad options, before the solver has a uv,
/// for a seam allowance or isoline spacing that is not positive and finite; `WEFT_ERR_NOT_DISK`
/// for a piece without exactly one boundary loop.
#[no_mangle]
pub unsafe extern "C" fn weft_export_svg(
    solver: *const weft_solver,
    options: *const weft_export_options,
    path: *const c_char,
) -> weft_status {
    export_to(
        Format::Svg,
        Source::Solver(solver),
        options,
        Sink::File(path),
    )
}

/// As `weft_export_svg` for the flattening `uv` (`vertex_count x 2` doubles; `vertex_count`
/// must equal the mesh's and every value be finite, else `WEFT_ERR_INVALID_ARGUMENT` naming
/// the vertex) of `mesh`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_svg_uv(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    options: *const weft_export_options,
    path: *const c_char,
) -> weft_status {
    export_to(
        Format::Svg,
        Source::Uv(mesh, uv, vertex_count),
        options,
        Sink::File(path),
    )
}

/// As `weft_export_svg`, into `buffer` (`capacity` bytes) instead of a file: the text and a
/// terminating NUL, `weft_export_svg_count` bytes (the text's length + 1). A getter of the
/// one protocol: `buffer` NULL with `capacity` 0 is the size query (`WEFT_OK`, nothing
/// written); a `capacity` below the count is `WEFT_ERR_BUFFER_TOO_SMALL` (the message gives
/// the count; nothing is written); a longer buffer is written up to the NUL only.
/// Count: `weft_export_svg_count`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_svg_to_buffer(
    solver: *const weft_solver,
    options: *const weft_export_options,
    buffer: *mut c_char,
    capacity: usize,
) -> weft_status {
    export_to(
        Format::Svg,
        Source::Solver(solver),
        options,
        Sink::Buffer(buffer, capacity),
    )
}

/// The size in bytes that `weft_export_svg_to_buffer` writes: the length of the text of `weft_export_svg`
/// (the same options) + 1 for the NUL, into `*count`. The text is computed (the writer runs;
/// it is deterministic, so a following `weft_export_svg_to_buffer` writes exactly this many bytes).
/// Errors as `weft_export_svg`; `WEFT_ERR_NULL_ARGUMENT` for a NULL `count`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_svg_count(
    solver: *const weft_solver,
    options: *const weft_export_options,
    count: *mut usize,
) -> weft_status {
    export_to(
        Format::Svg,
        Source::Solver(solver),
        options,
        Sink::Count(count),
    )
}

/// As `weft_export_svg_to_buffer` for the flattening `uv` (`vertex_count x 2` doubles) of
/// `mesh` (as `weft_export_svg_uv`).
/// Count: `weft_export_svg_uv_count`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_svg_uv_to_buffer(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    options: *const weft_export_options,
    buffer: *mut c_char,
    capacity: usize,
) -> weft_status {
    export_to(
        Format::Svg,
        Source::Uv(mesh, uv, vertex_count),
        options,
        Sink::Buffer(buffer, capacity),
    )
}

/// The size in bytes that `weft_export_svg_uv_to_buffer` writes (as `weft_export_svg_count` for the
/// flattening `uv` of `mesh`), into `*count`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_svg_uv_count(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    options: *const weft_export_options,
    count: *mut usize,
) -> weft_status {
    export_to(
        Format::Svg,
        Source::Uv(mesh, uv, vertex_count),
        options,
        Sink::Count(count),
    )
}

/// Writes the pattern of the solver's current uv as ASCII DXF to `path`, as
/// `weft export --dxf` does with the same options: `dxf_flavor` / `astm` choose named
/// layers (R12), the AAMA/ASTM D6673 layers 1, 7, 8, 14 with the piece as a block named
/// after it (R12), or the cut line alone for OpenSCAD (R2000 LWPOLYLINE); `$INSUNITS` states
/// `units`. Errors as `weft_export_svg`, and `WEFT_ERR_INVALID_ARGUMENT` for an empty piece
/// name and for `astm` with `WEFT_DXF_FLAVOR_OPENSCAD`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_dxf(
    solver: *const weft_solver,
    options: *const weft_export_options,
    path: *const c_char,
) -> weft_status {
    export_to(
        Format::Dxf,
        Source::Solver(solver),
        options,
        Sink::File(path),
    )
}

/// As `weft_export_dxf` for the flattening `uv` of `mesh` (as `weft_export_svg_uv`).
#[no_mangle]
pub unsafe extern "C" fn weft_export_dxf_uv(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    options: *const weft_export_options,
    path: *const c_char,
) -> weft_status {
    export_to(
        Format::Dxf,
        Source::Uv(mesh, uv, vertex_count),
        options,
        Sink::File(path),
    )
}

/// As `weft_export_dxf`, into `buffer` (`capacity` bytes): the text and its NUL, by the
/// protocol of `weft_export_svg_to_buffer`.
/// Count: `weft_export_dxf_count`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_dxf_to_buffer(
    solver: *const weft_solver,
    options: *const weft_export_options,
    buffer: *mut c_char,
    capacity: usize,
) -> weft_status {
    export_to(
        Format::Dxf,
        Source::Solver(solver),
        options,
        Sink::Buffer(buffer, capacity),
    )
}

/// The size in bytes that `weft_export_dxf_to_buffer` writes: the length of the text of `weft_export_dxf`
/// (the same options) + 1 for the NUL, into `*count`. The text is computed (the writer runs;
/// it is deterministic, so a following `weft_export_dxf_to_buffer` writes exactly this many bytes).
/// Errors as `weft_export_dxf`; `WEFT_ERR_NULL_ARGUMENT` for a NULL `count`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_dxf_count(
    solver: *const weft_solver,
    options: *const weft_export_options,
    count: *mut usize,
) -> weft_status {
    export_to(
        Format::Dxf,
        Source::Solver(solver),
        options,
        Sink::Count(count),
    )
}

/// As `weft_export_dxf_to_buffer` for the flattening `uv` (`vertex_count x 2` doubles) of
/// `mesh` (as `weft_export_svg_uv`).
/// Count: `weft_export_dxf_uv_count`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_dxf_uv_to_buffer(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    options: *const weft_export_options,
    buffer: *mut c_char,
    capacity: usize,
) -> weft_status {
    export_to(
        Format::Dxf,
        Source::Uv(mesh, uv, vertex_count),
        options,
        Sink::Buffer(buffer, capacity),
    )
}

/// The size in bytes that `weft_export_dxf_uv_to_buffer` writes (as `weft_export_dxf_count` for the
/// flattening `uv` of `mesh`), into `*count`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_dxf_uv_count(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    options: *const weft_export_options,
    count: *mut usize,
) -> weft_status {
    export_to(
        Format::Dxf,
        Source::Uv(mesh, uv, vertex_count),
        options,
        Sink::Count(count),
    )
}

/// Writes the solver's mesh and current uv as Wavefront OBJ to `path`, as `weft flatten -o`
/// does: `v` = the 3D positions, `vt` = the uv (one per vertex, same order), `f a/a b/b c/c`,
/// numbers as the shortest text that reads back to the same double. Atomic as
/// `weft_export_svg`; `WEFT_ERR_INVALID_ARGUMENT` before the solver has a uv.
#[no_mangle]
pub unsafe extern "C" fn weft_export_obj(
    solver: *const weft_solver,
    path: *const c_char,
) -> weft_status {
    export_to(
        Format::Obj,
        Source::Solver(solver),
        std::ptr::null(),
        Sink::File(path),
    )
}

/// As `weft_export_obj` for the flattening `uv` (`vertex_count x 2` doubles) of `mesh`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_obj_uv(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    path: *const c_char,
) -> weft_status {
    export_to(
        Format::Obj,
        Source::Uv(mesh, uv, vertex_count),
        std::ptr::null(),
        Sink::File(path),
    )
}

/// As `weft_export_obj`, into `buffer` (`capacity` bytes): the text and its NUL, by the
/// protocol of `weft_export_svg_to_buffer`.
/// Count: `weft_export_obj_count`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_obj_to_buffer(
    solver: *const weft_solver,
    buffer: *mut c_char,
    capacity: usize,
) -> weft_status {
    export_to(
        Format::Obj,
        Source::Solver(solver),
        std::ptr::null(),
        Sink::Buffer(buffer, capacity),
    )
}

/// The size in bytes that `weft_export_obj_to_buffer` writes: the length of the text of `weft_export_obj`
/// (the same solver) + 1 for the NUL, into `*count`. The text is computed (the writer runs;
/// it is deterministic, so a following `weft_export_obj_to_buffer` writes exactly this many bytes).
/// Errors as `weft_export_obj`; `WEFT_ERR_NULL_ARGUMENT` for a NULL `count`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_obj_count(
    solver: *const weft_solver,
    count: *mut usize,
) -> weft_status {
    export_to(
        Format::Obj,
        Source::Solver(solver),
        std::ptr::null(),
        Sink::Count(count),
    )
}

/// As `weft_export_obj_to_buffer` for the flattening `uv` (`vertex_count x 2` doubles) of
/// `mesh` (as `weft_export_svg_uv`).
/// Count: `weft_export_obj_uv_count`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_obj_uv_to_buffer(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    buffer: *mut c_char,
    capacity: usize,
) -> weft_status {
    export_to(
        Format::Obj,
        Source::Uv(mesh, uv, vertex_count),
        std::ptr::null(),
        Sink::Buffer(buffer, capacity),
    )
}

/// The size in bytes that `weft_export_obj_uv_to_buffer` writes (as `weft_export_obj_count` for the
/// flattening `uv` of `mesh`), into `*count`.
#[no_mangle]
pub unsafe extern "C" fn weft_export_obj_uv_count(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    count: *mut usize,
) -> weft_status {
    export_to(
        Format::Obj,
        Source::Uv(mesh, uv, vertex_count),
        std::ptr::null(),
        Sink::Count(count),
    )
}
