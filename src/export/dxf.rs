//! DXF output of a pattern piece: ASCII DXF R12 (AC1009), written by hand.
//!
//! Why by hand: the maintained `dxf` crate (0.6.2) writes a POLYLINE inside a BLOCK with a
//! SEQEND handle 0, which ezdxf 1.4.5 refuses ("Invalid handle 0"), puts R13 subclass
//! markers (`100 AcDbVertex`) into R12 files and writes `$INSUNITS` only from R2000 on.
//! R12 is the dialect cutting-room software (AAMA/ASTM D6673 readers) accepts most widely,
//! and the subset needed here is small: HEADER, TABLES (LTYPE, LAYER, STYLE), BLOCKS,
//! ENTITIES with POLYLINE/VERTEX/SEQEND, LINE, TEXT and INSERT, no handles.
//!
//! The header states the units: `$INSUNITS` (4 mm, 5 cm, 1 inch) and `$MEASUREMENT`
//! (1 metric, 0 imperial), plus `$EXTMIN`/`$EXTMAX`. Coordinates are `scale · uv` (no
//! translation), z = 0; numbers are written with the shortest text that reads back to the
//! same f64.
//!
//! Layers, plain ([`DxfOptions::astm`] false), all in model space: `CUT_LINE` (the
//! seam-allowance outline as a closed POLYLINE with bulges, or the outline), `SEW_LINE`
//! (the outline, when there is a seam allowance, and both sides of every dart as an open
//! POLYLINE), `GRAIN_LINE` (a LINE from start to end,
//! towards +u), `ISOLINES_U`, `ISOLINES_V` (one POLYLINE per isoline; closed flag for
//! loops), `LABELS` (the piece name as TEXT).
//!
//! AAMA/ASTM ([`DxfOptions::astm`] true): the piece is a BLOCK named after the piece,
//! inserted once in model space; inside it layer `1` the piece boundary (the cut line,
//! arcs split into points every 5° because ASTM readers expect plain vertices), `14` the
//! sew lines (the outline with a seam allowance, and both sides of every dart: the legs
//! are stitched, so they are sew lines, not internal lines), `7` the grain line (LINE), `8` the internal lines (isolines), and TEXT on
//! layer `1`: `Piece Name: NAME`, `Quantity: 1`. Model space also has TEXT
//! `Units: METRIC` (or `ENGLISH` for inches) on layer `1`.
//!
//! OpenSCAD ([`DxfFlavor::OpenScad`], [`to_dxf_string_as`]): OpenSCAD 2021.01's `import()`
//! reads LINE and LWPOLYLINE only (it warns on POLYLINE and TEXT) and joins every segment of
//! every layer into its 2D geometry, open polylines included, so a sew line or an isoline
//! would become an edge of the imported shape. This flavour therefore holds the cut line
//! alone, one closed LWPOLYLINE on `CUT_LINE` (seam-allowance arcs split into points every
//! 5°), no TEXT: `linear_extrude(1) import("piece.dxf");` gives the piece. The header is the
//! one above with `$ACADVER` AC1015 (R2000, the first with LWPOLYLINE, with its subclass
//! markers): ezdxf drops the layer and the closed flag of an LWPOLYLINE in an R12 file;
//! OpenSCAD and FreeCAD read either.

use super::{check_scale, write_text, Units};
use crate::error::{Error, Result};
use crate::pattern::{bounds, sample_bulge_polyline, Piece};
use std::fmt::Write as _;
use std::path::Path;

/// How the DXF is written.
#[derive(Debug, Clone, PartialEq)]
pub struct DxfOptions {
    /// The drawing unit stated in `$INSUNITS` (default mm).
    pub units: Units,
    /// Drawing units per uv unit (default 1).
    pub scale: f64,
    /// AAMA/ASTM layer numbers and a block per piece instead of named layers.
    pub astm: bool,
}

impl Default for DxfOptions {
    fn default() -> DxfOptions {
        DxfOptions {
            units: Units::Mm,
            scale: 1.0,
            astm: false,
        }
    }
}

/// Which DXF dialect is written (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DxfFlavor {
    /// Named layers, POLYLINE with bulges, TEXT labels (the default).
    #[default]
    Plain,
    /// AAMA/ASTM D6673 layer numbers, the piece as a block.
    Astm,
    /// The cut line only, as a closed LWPOLYLINE, for OpenSCAD's `import()`.
    OpenScad,
}

impl DxfFlavor {
    /// The flavour [`to_dxf_string`] writes for `options` (`astm` picks [`DxfFlavor::Astm`]).
    pub fn of(options: &DxfOptions) -> DxfFlavor {
        if options.astm {
            DxfFlavor::Astm
        } else {
            DxfFlavor::Plain
        }
    }
}

/// The layer names of the plain convention.
pub const PLAIN_LAYERS: [&str; 6] = [
    "CUT_LINE",
    "SEW_LINE",
    "GRAIN_LINE",
    "ISOLINES_U",
    "ISOLINES_V",
    "LABELS",
];

/// The one layer of the OpenSCAD flavour.
pub const OPENSCAD_LAYERS: [&str; 1] = ["CUT_LINE"];

/// The AAMA/ASTM layers: piece boundary, grain line, internal lines, sew line.
pub const ASTM_LAYERS: [&str; 4] = ["1", "7", "8", "14"];

/// Group-code / value pairs of a DXF file.
struct Writer {
    text: String,
    scale: f64,
}

impl Writer {
    fn pair(&mut self, code: i32, value: impl std::fmt::Display) {
        let _ = write!(self.text, "{code:>3}\n{value}\n");
    }

    fn real(&mut self, code: i32, value: f64) {
        // Shortest round-trip text; DXF readers want a decimal point or exponent.
        let mut s = format!("{value:?}");
        if s == "-0.0" {
            s = "0.0".to_string();
        }
        self.pair(code, s);
    }

    fn point(&mut self, code: i32, p: [f64; 2]) {
        self.real(code, self.scale * p[0]);
        self.real(code + 10, self.scale * p[1]);
        self.real(code + 20, 0.0);
    }

    fn polyline(&mut self, layer: &str, points: &[[f64; 3]], closed: bool) {
        self.pair(0, "POLYLINE");
        self.pair(8, layer);
        self.pair(66, 1);
        self.point(10, [0.0, 0.0]);
        self.pair(70, i32::from(closed));
        for p in points {
            self.pair(0, "VERTEX");
            self.pair(8, layer);
            self.point(10, [p[0], p[1]]);
            if p[2] != 0.0 {
                self.real(42, p[2]);
            }
        }
        self.pair(0, "SEQEND");
        self.pair(8, layer);
    }

    fn polyline2(&mut self, layer: &str, points: &[[f64; 2]], closed: bool) {
        let rows: Vec<[f64; 3]> = points.iter().map(|p| [p[0], p[1], 0.0]).collect();
        self.polyline(layer, &rows, closed);
    }

    /// A closed LWPOLYLINE without bulges.
    fn lwpolyline_closed(&mut self, layer: &str, points: &[[f64; 2]]) {
        self.pair(0, "LWPOLYLINE");
        // The R2000 subclass markers: strict readers (ezdxf) refuse an LWPOLYLINE without
        // them; OpenSCAD and FreeCAD skip them.
        self.pair(100, "AcDbEntity");
        self.pair(8, layer);
        self.pair(100, "AcDbPolyline");
        self.pair(90, points.len());
        self.pair(70, 1);
        for p in points {
            self.real(10, self.scale * p[0]);
            self.real(20, self.scale * p[1]);
        }
    }

    fn line(&mut self, layer: &str, a: [f64; 2], b: [f64; 2]) {
        self.pair(0, "LINE");
        self.pair(8, layer);
        self.point(10, a);
        self.point(11, b);
    }

    /// TEXT at a uv point with a height in drawing units.
    fn text(&mut self, layer: &str, at: [f64; 2], height: f64, value: &str) {
        self.pair(0, "TEXT");
        self.pair(8, layer);
        self.point(10, at);
        self.real(40, height);
        self.pair(1, value.replace(['\n', '\r'], " "));
    }
}

/// The DXF text of a piece (see the module docs): [`to_dxf_string_as`] with the flavour
/// `options.astm` selects.
pub fn to_dxf_string(piece: &Piece, options: &DxfOptions) -> Result<String> {
    to_dxf_string_as(piece, options, DxfFlavor::of(options))
}

/// The DXF text of a piece in `flavor` (which overrides `options.astm`).
pub fn to_dxf_string_as(piece: &Piece, options: &DxfOptions, flavor: DxfFlavor) -> Result<String> {
    check_scale(options.scale)?;
    if piece.name.trim().is_empty() {
        return Err(Error::invalid_argument("the piece name is empty"));
    }
    let mut w = Writer {
        text: String::new(),
        scale: options.scale,
    };
    let version = if flavor == DxfFlavor::OpenScad {
        "AC1015"
    } else {
        "AC1009"
    };
    header(&mut w, piece, options, version);
    let astm = flavor == DxfFlavor::Astm;
    let layers: &[&str] = match flavor {
        DxfFlavor::Plain => &PLAIN_LAYERS,
        DxfFlavor::Astm => &ASTM_LAYERS,
        DxfFlavor::OpenScad => &OPENSCAD_LAYERS,
    };
    tables(&mut w, layers);
    let block = block_name(&piece.name);
    w.pair(0, "SECTION");
    w.pair(2, "BLOCKS");
    if astm {
        w.pair(0, "BLOCK");
        w.pair(8, "1");
        w.pair(2, &block);
        w.pair(70, 0);
        w.point(10, [0.0, 0.0]);
        w.pair(3, &block);
        astm_entities(&mut w, piece, options);
        w.pair(0, "ENDBLK");
        w.pair(8, "1");
    }
    w.pair(0, "ENDSEC");
    w.pair(0, "SECTION");
    w.pair(2, "ENTITIES");
    if flavor == DxfFlavor::OpenScad {
        w.lwpolyline_closed("CUT_LINE", &cut_points(piece));
    } else if astm {
        w.pair(0, "INSERT");
        w.pair(8, "1");
        w.pair(2, &block);
        w.point(10, [0.0, 0.0]);
        let units = if options.units == Units::In {
            "ENGLISH"
        } else {
            "METRIC"
        };
        let (lo, _) = bounds(&piece.cut_polygon());
        let h = text_height(piece, options);
        w.text(
            "1",
            [lo[0], lo[1] - 3.0 * h / options.scale],
            h,
            &format!("Units: {units}"),
        );
    } else {
        plain_entities(&mut w, piece, options);
    }
    w.pair(0, "ENDSEC");
    w.pair(0, "EOF");
    Ok(w.text)
}

/// A block name DXF accepts: the piece name with characters outside [A-Za-z0-9_-] as '_'.
pub fn block_name(name: &str) -> String {
    name.trim()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn text_height(piece: &Piece, options: &DxfOptions) -> f64 {
    let (lo, hi) = bounds(&piece.outline.points);
    (0.03 * options.scale * (hi[0] - lo[0]).min(hi[1] - lo[1])).max(1e-3)
}

fn header(w: &mut Writer, piece: &Piece, options: &DxfOptions, version: &str) {
    let (lo, hi) = bounds(&piece.cut_polygon());
    w.pair(0, "SECTION");
    w.pair(2, "HEADER");
    w.pair(9, "$ACADVER");
    w.pair(1, version);
    w.pair(9, "$INSUNITS");
    w.pair(70, options.units.insunits());
    w.pair(9, "$MEASUREMENT");
    w.pair(70, i32::from(options.units != Units::In));
    w.pair(9, "$EXTMIN");
    w.point(10, lo);
    w.pair(9, "$EXTMAX");
    w.point(10, hi);
    w.pair(0, "ENDSEC");
}

fn tables(w: &mut Writer, layers: &[&str]) {
    w.pair(0, "SECTION");
    w.pair(2, "TABLES");
    w.pair(0, "TABLE");
    w.pair(2, "LTYPE");
    w.pair(70, 1);
    w.pair(0, "LTYPE");
    w.pair(2, "CONTINUOUS");
    w.pair(70, 0);
    w.pair(3, "Solid line");
    w.pair(72, 65);
    w.pair(73, 0);
    w.real(40, 0.0);
    w.pair(0, "ENDTAB");
    w.pair(0, "TABLE");
    w.pair(2, "LAYER");
    w.pair(70, layers.len() + 1);
    for (i, name) in std::iter::once(&"0").chain(layers).enumerate() {
        w.pair(0, "LAYER");
        w.pair(2, name);
        w.pair(70, 0);
        w.pair(62, if i == 0 { 7 } else { i });
        w.pair(6, "CONTINUOUS");
    }
    w.pair(0, "ENDTAB");
    w.pair(0, "TABLE");
    w.pair(2, "STYLE");
    w.pair(70, 1);
    w.pair(0, "STYLE");
    w.pair(2, "STANDARD");
    w.pair(70, 0);
    w.real(40, 0.0);
    w.real(41, 1.0);
    w.real(50, 0.0);
    w.pair(71, 0);
    w.real(42, 2.5);
    w.pair(3, "txt");
    w.pair(4, "");
    w.pair(0, "ENDTAB");
    w.pair(0, "ENDSEC");
}

fn plain_entities(w: &mut Writer, piece: &Piece, options: &DxfOptions) {
    match &piece.seam_allowance {
        Some(pl) => {
            w.polyline("CUT_LINE", pl, true);
            w.polyline2("SEW_LINE", &piece.outline.points, true);
        }
        None => w.polyline2("CUT_LINE", &piece.outline.points, true),
    }
    dart_lines(w, piece, "SEW_LINE");
    w.line("GRAIN_LINE", piece.grain[0], piece.grain[1]);
    for line in &piece.isolines {
        let layer = match line.axis {
            crate::isolines::Axis::U => "ISOLINES_U",
            crate::isolines::Axis::V => "ISOLINES_V",
        };
        w.polyline2(layer, &line.uv, line.closed);
    }
    let c = crate::pattern::centroid(&piece.outline.points);
    w.text("LABELS", c, text_height(piece, options), &piece.name);
}

/// Both sides of every dart, open polylines on the sew-line `layer`.
fn dart_lines(w: &mut Writer, piece: &Piece, layer: &str) {
    for side in piece.darts.iter().flatten() {
        w.polyline2(layer, side, false);
    }
}

/// The cut line as plain points: seam-allowance arcs split every 5° (readers that expect
/// plain vertices), else the outline.
fn cut_points(piece: &Piece) -> Vec<[f64; 2]> {
    match &piece.seam_allowance {
        Some(pl) => sample_bulge_polyline(pl, 5f64.to_radians()),
        None => piece.outline.points.clone(),
    }
}

fn astm_entities(w: &mut Writer, piece: &Piece, options: &DxfOptions) {
    w.polyline2("1", &cut_points(piece), true);
    if piece.seam_allowance.is_some() {
        w.polyline2("14", &piece.outline.points, true);
    }
    dart_lines(w, piece, "14");
    w.line("7", piece.grain[0], piece.grain[1]);
    for line in &piece.isolines {
        w.polyline2("8", &line.uv, line.closed);
    }
    let c = crate::pattern::centroid(&piece.outline.points);
    let h = text_height(piece, options);
    let step = 1.5 * h / options.scale;
    w.text(
        "1",
        [c[0], c[1] + step],
        h,
        &format!("Piece Name: {}", piece.name.trim()),
    );
    w.text("1", [c[0], c[1] - step], h, "Quantity: 1");
}

/// Writes [`to_dxf_string`] to `path`.
pub fn write_dxf(path: impl AsRef<Path>, piece: &Piece, options: &DxfOptions) -> Result<()> {
    write_text(path.as_ref(), &to_dxf_string(piece, options)?)
}

/// Writes [`to_dxf_string_as`] to `path`.
pub fn write_dxf_as(
    path: impl AsRef<Path>,
    piece: &Piece,
    options: &DxfOptions,
    flavor: DxfFlavor,
) -> Result<()> {
    write_text(path.as_ref(), &to_dxf_string_as(piece, options, flavor)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::PieceOptions;

    fn piece(seam: Option<f64>) -> Piece {
        let (mesh, uv) = crate::generate::plane(8, 6, 80.0, 60.0);
        let options = PieceOptions {
            seam_allowance: seam,
            isoline_spacing: Some(10.0),
            ..PieceOptions::default()
        };
        Piece::new(&mesh, &uv, &options).unwrap()
    }

    /// The (x, y) rows of the LWPOLYLINEs of a DXF text, with their closed flags.
    fn lwpolylines(text: &str) -> Vec<(bool, Vec<[f64; 2]>)> {
        let lines: Vec<&str> = text.lines().map(str::trim).collect();
        let mut out: Vec<(bool, Vec<[f64; 2]>)> = Vec::new();
        let mut in_lw = false;
        for pair in lines.chunks(2) {
            let (code, value) = (pair[0], pair[1]);
            match code {
                "0" => {
                    in_lw = value == "LWPOLYLINE";
                    if in_lw {
                        out.push((false, Vec::new()));
                    }
                }
                "70" if in_lw => out.last_mut().unwrap().0 = value == "1",
                "10" if in_lw => out
                    .last_mut()
                    .unwrap()
                    .1
                    .push([value.parse().unwrap(), 0.0]),
                "20" if in_lw => {
                    let p = out.last_mut().unwrap().1.last_mut().unwrap();
                    p[1] = value.parse().unwrap();
                }
                _ => {}
            }
        }
        out
    }

    #[test]
    fn openscad_flavour_is_the_cut_line_alone_as_one_closed_lwpolyline() {
        let p = piece(None);
        let text = to_dxf_string_as(&p, &DxfOptions::default(), DxfFlavor::OpenScad).unwrap();
        let entities = &text[text.find("ENTITIES").unwrap()..];
        for absent in [
            "\nPOLYLINE\n",
            "\nTEXT\n",
            "\nLINE\n",
            "ISOLINES",
            "SEW_LINE",
        ] {
            assert!(!entities.contains(absent), "{absent:?} in {entities}");
        }
        let polys = lwpolylines(&text);
        assert_eq!(polys.len(), 1);
        assert!(polys[0].0);
        assert_eq!(polys[0].1, p.outline.points);
        assert!(text.contains("\n 90\n28\n"), "vertex count 2 (8 + 6) = 28");
    }

    #[test]
    fn openscad_flavour_samples_the_seam_allowance_arcs() {
        let p = piece(Some(5.0));
        let text = to_dxf_string_as(&p, &DxfOptions::default(), DxfFlavor::OpenScad).unwrap();
        let polys = lwpolylines(&text);
        assert_eq!(polys.len(), 1);
        let pts = &polys[0].1;
        assert_eq!(*pts, cut_points(&p));
        // every point lies on the cut line: 5 from the rectangle [0, 80] x [0, 60]
        for q in pts {
            let dx = (-q[0]).max(q[0] - 80.0).max(0.0);
            let dy = (-q[1]).max(q[1] - 60.0).max(0.0);
            assert!(((dx * dx + dy * dy).sqrt() - 5.0).abs() < 1e-9, "{q:?}");
        }
        // four quarter circles at 5 degree steps: 18 segments each
        assert!(pts.len() >= 4 * 18, "{}", pts.len());
    }

    #[test]
    fn plain_and_astm_are_the_flavours_of_the_astm_flag() {
        let p = piece(Some(5.0));
        for astm in [false, true] {
            let options = DxfOptions {
                astm,
                ..DxfOptions::default()
            };
            let flavor = DxfFlavor::of(&options);
            assert_eq!(
                flavor,
                if astm {
                    DxfFlavor::Astm
                } else {
                    DxfFlavor::Plain
                }
            );
            assert_eq!(
                to_dxf_string(&p, &options).unwrap(),
                to_dxf_string_as(&p, &options, flavor).unwrap()
            );
        }
    }
}
