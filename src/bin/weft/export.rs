//! `weft export`: a flattened OBJ as a pattern piece for cutting: SVG and/or DXF, and the
//! shear / Chebyshev-error pictures.

use crate::output::{self, Out};
use crate::Failure;
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};
use weft::export::dxf::DxfFlavor;
use weft::export::{self, DxfOptions, FaceField, SvgOptions, Units};
use weft::{Mesh, Piece, PieceOptions};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum UnitsArg {
    /// Millimetres
    Mm,
    /// Centimetres
    Cm,
    /// Inches
    In,
}

impl From<UnitsArg> for Units {
    fn from(u: UnitsArg) -> Units {
        match u {
            UnitsArg::Mm => Units::Mm,
            UnitsArg::Cm => Units::Cm,
            UnitsArg::In => Units::In,
        }
    }
}

/// The drawing's unit and scale, shared by `weft export` and `weft garment`.
#[derive(Args, Debug, Clone, Copy)]
pub struct DrawingArgs {
    /// Drawing unit (SVG width/height, DXF $INSUNITS)
    #[arg(long, value_enum, default_value_t = UnitsArg::Mm)]
    pub units: UnitsArg,
    /// Drawing units per uv (mesh) unit, e.g. 1000 for a mesh in metres drawn in mm
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub scale: f64,
}

impl DrawingArgs {
    pub fn svg_options(&self) -> SvgOptions {
        SvgOptions {
            units: self.units.into(),
            scale: self.scale,
            ..SvgOptions::default()
        }
    }

    pub fn dxf_options(&self, astm: bool) -> DxfOptions {
        DxfOptions {
            units: self.units.into(),
            scale: self.scale,
            astm,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum DxfFlavorArg {
    /// Named layers (CUT_LINE, SEW_LINE, GRAIN_LINE, ISOLINES_U/V, LABELS), R12 POLYLINE
    Plain,
    /// AAMA/ASTM D6673 layer numbers, the piece as a block (same as --astm)
    Astm,
    /// The cut line alone as a closed LWPOLYLINE: `import("piece.dxf")` in OpenSCAD
    Openscad,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SvgFlavorArg {
    /// Every line (cut, sew, grain, isolines) and the labels
    Plain,
    /// The cut line alone, filled without stroke, for CAD import (OpenSCAD, FreeCAD)
    Cad,
}

#[derive(Args, Debug)]
pub struct ExportArgs {
    /// Flattened OBJ (as written by `weft flatten`: v = 3D, vt = uv)
    pub input: PathBuf,
    /// Write the pattern as SVG (true scale; `-` = stdout) [default: pattern.svg when
    /// neither --svg nor --dxf is given]
    #[arg(long, value_name = "OUT.svg")]
    pub svg: Option<PathBuf>,
    /// Write the pattern as DXF R12
    #[arg(long, value_name = "OUT.dxf")]
    pub dxf: Option<PathBuf>,
    /// DXF layers by the AAMA/ASTM D6673 convention (1 boundary, 7 grain, 8 internal,
    /// 14 sew line; the piece as a block) instead of named layers
    #[arg(long)]
    pub astm: bool,
    /// The DXF dialect [default: plain, or astm with --astm]
    #[arg(long, value_enum, value_name = "FLAVOR")]
    pub dxf_flavor: Option<DxfFlavorArg>,
    /// The SVG drawing: plain (for people and cutters) or cad (the cut line only, for import)
    #[arg(long, value_enum, value_name = "FLAVOR", default_value_t = SvgFlavorArg::Plain)]
    pub svg_flavor: SvgFlavorArg,
    /// Seam allowance D in uv units: the cut line is the outline offset outward by D
    /// (round corners), the outline becomes the sew line
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    pub seam_allowance: Option<f64>,
    /// Draw u- and v-isolines at spacing H (uv units) as internal lines
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub isolines: Option<f64>,
    #[command(flatten)]
    pub drawing: DrawingArgs,
    /// Piece name (labels, DXF "Piece Name:" text and block name)
    #[arg(long, value_name = "PIECE", default_value = "PIECE")]
    pub name: String,
    /// Also write the faces coloured by shear angle (paper Fig. 4c) to this SVG
    #[arg(long, value_name = "OUT.svg")]
    pub shear_svg: Option<PathBuf>,
    /// Also write the faces coloured by Chebyshev error (paper Fig. 4d) to this SVG
    #[arg(long, value_name = "OUT.svg")]
    pub error_svg: Option<PathBuf>,
    /// Write even when an output names the input file (which is then replaced)
    #[arg(long)]
    pub force: bool,
    /// No summary on stderr
    #[arg(short, long)]
    pub quiet: bool,
}

/// Reads a flattened OBJ: its mesh and its per-vertex uv (bad input, exit 2, without vt).
pub fn load_flat(path: &Path) -> Result<(Mesh, Vec<[f64; 2]>), Failure> {
    let (mesh, uv) = weft::io::read_obj_with_uv(path).map_err(|e| Failure::input(e.message))?;
    if let Some(uv) = uv {
        return Ok((mesh, uv));
    }
    // A piece cut open along seams has several vt per v: read it back as the cut disk.
    weft::io::read_obj_split_by_uv(path).map_err(|_| {
        Failure::input(format!(
            "{} has no vt at every face corner: pass a flattened OBJ written by `weft flatten`",
            path.display()
        ))
    })
}

/// The SVG pattern of a flattening with the default options (`weft flatten --svg`).
pub fn default_pattern(mesh: &Mesh, uv: &[[f64; 2]]) -> Result<String, Failure> {
    let piece =
        Piece::new(mesh, uv, &PieceOptions::default()).map_err(|e| Failure::from_weft(&e))?;
    export::pattern_svg(&piece, &SvgOptions::default()).map_err(|e| Failure::from_weft(&e))
}

pub fn run(args: &ExportArgs) -> Result<u8, Failure> {
    let flavor = match (args.dxf_flavor, args.astm) {
        (None, false) | (Some(DxfFlavorArg::Plain), false) => DxfFlavor::Plain,
        (None, true) | (Some(DxfFlavorArg::Astm), _) => DxfFlavor::Astm,
        (Some(DxfFlavorArg::Openscad), false) => DxfFlavor::OpenScad,
        (Some(other), true) => {
            return Err(Failure::input(format!(
                "--astm contradicts --dxf-flavor {}",
                if other == DxfFlavorArg::Plain {
                    "plain"
                } else {
                    "openscad"
                }
            )))
        }
    };
    let svg = match (&args.svg, &args.dxf) {
        (None, None) => Some(PathBuf::from("pattern.svg")),
        (s, _) => s.clone(),
    };
    let named = [
        ("--svg", svg.as_deref()),
        ("--dxf", args.dxf.as_deref()),
        ("--shear-svg", args.shear_svg.as_deref()),
        ("--error-svg", args.error_svg.as_deref()),
    ];
    let outputs: Vec<Out> = named
        .iter()
        .filter_map(|&(option, path)| path.map(|path| Out { option, path }))
        .collect();
    output::check(&[&args.input], &outputs, None, args.force)?;
    let (mesh, uv) = load_flat(&args.input)?;
    let options = PieceOptions {
        name: args.name.clone(),
        seam_allowance: args.seam_allowance,
        isoline_spacing: args.isolines,
        ..PieceOptions::default()
    };
    let weft_err = |e: weft::Error| Failure::from_weft(&e);
    let mut piece = Piece::new(&mesh, &uv, &options).map_err(weft_err)?;
    // Darts written by `weft flatten --darts` are drawn as sew lines.
    if let Ok(text) = std::fs::read_to_string(&args.input) {
        piece.darts = weft::darts::read_dart_sides(&text)
            .map_err(|e| Failure::input(format!("{}: {}", args.input.display(), e.message)))?;
    }
    let svg_options = args.drawing.svg_options();
    // Every text is made before the first file is written: a drawing that fails leaves
    // no partial set of files.
    let mut texts: Vec<(&Path, &str, String)> = Vec::new();
    if let Some(path) = &svg {
        let text = match args.svg_flavor {
            SvgFlavorArg::Plain => export::pattern_svg(&piece, &svg_options),
            SvgFlavorArg::Cad => export::svg::pattern_svg_cad(&piece, &svg_options),
        }
        .map_err(weft_err)?;
        texts.push((path, "the SVG", text));
    }
    if let Some(path) = &args.dxf {
        let dxf_options = args.drawing.dxf_options(flavor == DxfFlavor::Astm);
        let text = export::dxf::to_dxf_string_as(&piece, &dxf_options, flavor).map_err(weft_err)?;
        texts.push((path, "the DXF", text));
    }
    let pictures = [
        (&args.shear_svg, FaceField::Shear),
        (&args.error_svg, FaceField::ChebyshevError),
    ];
    if pictures.iter().any(|(p, _)| p.is_some()) {
        let geometry = weft::geometry::FaceGeometry::new(&mesh);
        let metrics = weft::metrics::face_metrics(&mesh, &geometry, &uv);
        for (path, field) in pictures {
            if let Some(path) = path {
                let text = export::field_svg(&mesh, &uv, &metrics, field, &svg_options)
                    .map_err(weft_err)?;
                texts.push((path, "the SVG", text));
            }
        }
    }
    let mut written = Vec::new();
    for (path, what, text) in &texts {
        output::write_text(path, what, text)?;
        written.push(path.display().to_string());
    }
    if !args.quiet {
        eprintln!(
            "weft: {} -> {} (piece {}, area {:.6} uv units², {} isolines)",
            args.input.display(),
            written.join(", "),
            piece.name,
            piece.area,
            piece.isolines.len()
        );
    }
    Ok(0)
}
