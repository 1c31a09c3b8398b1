//! SVG output at true scale: the pattern piece and pictures of per-face fields.
//!
//! Geometry: a uv point (u, v) is drawn at x = s·u − x0, y = y0 − s·v (SVG's y runs down, so
//! the piece is seen as in uv, from the normal side), s = [`SvgOptions::scale`], (x0, y0) the
//! top-left corner of the drawing's bounding box less a margin. The root element carries
//! `width`/`height` with the unit suffix (mm, cm, in) and a `viewBox` of the same numbers, so
//! one user unit is one drawing unit: printing at 100% gives true size.
//!
//! The pattern ([`pattern_svg`]) has one group per kind of line, with these ids:
//! `cut_line` (the seam-allowance outline, or the outline without one), `sew_line` (the
//! outline when there is a seam allowance, and both sides of every dart as a `polyline`
//! with `data-dart` (its index) and `data-side` (`left` / `right`); empty when there is
//! neither), `grain_line` (a line along u
//! with arrow heads), `isolines` (subgroups `isolines_u`, `isolines_v`, one `polyline` each)
//! and `labels` (piece name, area, scale). [`pattern_svg_cad`] is the drawing for CAD import
//! (OpenSCAD, FreeCAD, Inkscape to CAM): the cut line alone, as a filled path without
//! stroke, because OpenSCAD's SVG import turns every stroked line into an area of the stroke
//! width (isolines, grain line and an outline stroke would all become geometry). The field pictures ([`field_svg`]) draw every face
//! as a `polygon` filled by a colour map (group `faces`), the outline, and a `legend` group
//! with a colour bar and its numbers (paper Fig. 4c–d).

use super::{check_scale, write_text, Units};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::metrics::FaceMetrics;
use crate::pattern::{bounds, Piece};
use std::fmt::Write as _;
use std::path::Path;

/// How a drawing is scaled and labelled.
#[derive(Debug, Clone, PartialEq)]
pub struct SvgOptions {
    /// The unit of the drawing (default mm).
    pub units: Units,
    /// Drawing units per uv unit (default 1).
    pub scale: f64,
    /// Margin around the piece in drawing units (default 10).
    pub margin: f64,
    /// Line width in drawing units (default 0.3).
    pub stroke_width: f64,
}

impl Default for SvgOptions {
    fn default() -> SvgOptions {
        SvgOptions {
            units: Units::Mm,
            scale: 1.0,
            margin: 10.0,
            stroke_width: 0.3,
        }
    }
}

/// The uv → drawing map and the drawing's size.
struct Frame {
    scale: f64,
    x0: f64,
    y0: f64,
    width: f64,
    height: f64,
}

impl Frame {
    /// A frame around uv points, with `extra_width` drawing units added on the right.
    fn around(points: &[[f64; 2]], options: &SvgOptions, extra_width: f64) -> Frame {
        let (lo, hi) = bounds(points);
        let s = options.scale;
        let m = options.margin.max(0.0);
        Frame {
            scale: s,
            x0: s * lo[0] - m,
            y0: s * hi[1] + m,
            width: s * (hi[0] - lo[0]) + 2.0 * m + extra_width,
            height: s * (hi[1] - lo[1]) + 2.0 * m,
        }
    }

    fn map(&self, p: [f64; 2]) -> [f64; 2] {
        [self.scale * p[0] - self.x0, self.y0 - self.scale * p[1]]
    }

    fn header(&self, units: Units, title: &str) -> String {
        let u = units.suffix();
        let mut s = String::new();
        s += "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n";
        let _ = writeln!(
            s,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" \
             width=\"{w}{u}\" height=\"{h}{u}\" viewBox=\"0 0 {w} {h}\">",
            w = num(self.width),
            h = num(self.height)
        );
        let _ = writeln!(s, "<title>{}</title>", escape(title));
        let _ = writeln!(
            s,
            "<desc>written by weft {}; true scale: 1 user unit = 1 {u}, {} {u} per uv unit; \
             +x = u (warp, grain), up = v (weft)</desc>",
            env!("CARGO_PKG_VERSION"),
            num(self.scale)
        );
        s
    }
}

/// A number with at most 6 decimals and no trailing zeros (micrometre resolution in mm).
pub(crate) fn num(x: f64) -> String {
    let s = format!("{:.6}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// XML text escaping.
pub(crate) fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn points_attr(frame: &Frame, points: &[[f64; 2]]) -> String {
    let mut s = String::new();
    for (i, p) in points.iter().enumerate() {
        let q = frame.map(*p);
        if i > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{},{}", num(q[0]), num(q[1]));
    }
    s
}

/// The path data of a closed bulge polyline (`#S by 3`): lines and SVG arcs.
fn bulge_path(frame: &Frame, pline: &[[f64; 3]]) -> String {
    let n = pline.len();
    let mut d = String::new();
    for i in 0..n {
        let a = pline[i];
        let q = frame.map([a[0], a[1]]);
        if i == 0 {
            let _ = write!(d, "M {} {}", num(q[0]), num(q[1]));
        }
        let b = pline[(i + 1) % n];
        let e = frame.map([b[0], b[1]]);
        if a[2] == 0.0 {
            let _ = write!(d, " L {} {}", num(e[0]), num(e[1]));
        } else {
            let (_, radius, _) = crate::pattern::arc_geometry([a[0], a[1]], [b[0], b[1]], a[2]);
            // y is flipped: a counter-clockwise arc in uv is clockwise on the page (sweep 1).
            let large = u8::from(a[2].abs() > 1.0);
            let sweep = u8::from(a[2] > 0.0);
            let r = num(radius * frame.scale);
            let _ = write!(
                d,
                " A {r} {r} 0 {large} {sweep} {} {}",
                num(e[0]),
                num(e[1])
            );
        }
    }
    d.push_str(" Z");
    d
}

/// The SVG text of a pattern piece (see the module docs).
pub fn pattern_svg(piece: &Piece, options: &SvgOptions) -> Result<String> {
    check_scale(options.scale)?;
    let cut = piece.cut_polygon();
    let frame = Frame::around(&cut, options, 0.0);
    let w = num(options.stroke_width);
    let mut s = frame.header(options.units, &format!("weft pattern piece {}", piece.name));
    let _ = writeln!(
        s,
        "<g id=\"cut_line\" fill=\"none\" stroke=\"#000000\" stroke-width=\"{w}\">"
    );
    s += &cut_shape(&frame, piece);
    s += "</g>\n";
    let _ = writeln!(
        s,
        "<g id=\"sew_line\" fill=\"none\" stroke=\"#0050c8\" stroke-width=\"{w}\" \
         stroke-dasharray=\"3 1.5\">"
    );
    if piece.seam_allowance.is_some() {
        let _ = writeln!(
            s,
            "<polygon points=\"{}\"/>",
            points_attr(&frame, &piece.outline.points)
        );
    }
    for (i, sides) in piece.darts.iter().enumerate() {
        for (side, line) in ["left", "right"].iter().zip(sides) {
            let _ = writeln!(
                s,
                "<polyline data-dart=\"{i}\" data-side=\"{side}\" points=\"{}\"/>",
                points_attr(&frame, line)
            );
        }
    }
    s += "</g>\n";
    s += &grain_group(&frame, piece, options);
    s += &isoline_group(&frame, piece, options);
    s += &label_group(&frame, piece, options);
    s += "</svg>\n";
    Ok(s)
}

/// The cut line's element: the seam-allowance offset (arcs as bulges) when there is one,
/// else the outline polygon.
fn cut_shape(frame: &Frame, piece: &Piece) -> String {
    match &piece.seam_allowance {
        Some(pl) => format!("<path d=\"{}\"/>\n", bulge_path(frame, pl)),
        None => format!(
            "<polygon points=\"{}\"/>\n",
            points_attr(frame, &piece.outline.points)
        ),
    }
}

/// The SVG of a piece for CAD import (see the module docs): group `cut_line` with the
/// filled cut line, no stroke, no other lines and no text.
pub fn pattern_svg_cad(piece: &Piece, options: &SvgOptions) -> Result<String> {
    check_scale(options.scale)?;
    let frame = Frame::around(&piece.cut_polygon(), options, 0.0);
    let mut s = frame.header(
        options.units,
        &format!("weft pattern piece {} (cut line)", piece.name),
    );
    s += "<g id=\"cut_line\" fill=\"#000000\" stroke=\"none\">\n";
    s += &cut_shape(&frame, piece);
    s += "</g>\n</svg>\n";
    Ok(s)
}

fn grain_group(frame: &Frame, piece: &Piece, options: &SvgOptions) -> String {
    let [a, b] = [frame.map(piece.grain[0]), frame.map(piece.grain[1])];
    let len = (b[0] - a[0]).abs();
    let head = (0.06 * len).clamp(0.5, 8.0);
    let mut s = format!(
        "<g id=\"grain_line\" fill=\"none\" stroke=\"#c80000\" stroke-width=\"{}\">\n",
        num(options.stroke_width)
    );
    let _ = writeln!(
        s,
        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>",
        num(a[0]),
        num(a[1]),
        num(b[0]),
        num(b[1])
    );
    for (tip, dir) in [(b, -1.0), (a, 1.0)] {
        let _ = writeln!(
            s,
            "<polyline points=\"{},{} {},{} {},{}\"/>",
            num(tip[0] + dir * head),
            num(tip[1] - 0.5 * head),
            num(tip[0]),
            num(tip[1]),
            num(tip[0] + dir * head),
            num(tip[1] + 0.5 * head)
        );
    }
    s += "</g>\n";
    s
}

fn isoline_group(frame: &Frame, piece: &Piece, options: &SvgOptions) -> String {
    let w = num(0.5 * options.stroke_width);
    let mut s = "<g id=\"isolines\" fill=\"none\">\n".to_string();
    for (axis, colour) in [
        (crate::isolines::Axis::U, "#888888"),
        (crate::isolines::Axis::V, "#aa8844"),
    ] {
        let _ = writeln!(
            s,
            "<g id=\"isolines_{}\" stroke=\"{colour}\" stroke-width=\"{w}\">",
            axis.name()
        );
        for line in piece.isolines.iter().filter(|l| l.axis == axis) {
            let tag = if line.closed { "polygon" } else { "polyline" };
            let _ = writeln!(
                s,
                "<{tag} data-level=\"{}\" points=\"{}\"/>",
                line.level,
                points_attr(frame, &line.uv)
            );
        }
        s += "</g>\n";
    }
    s += "</g>\n";
    s
}

fn label_group(frame: &Frame, piece: &Piece, options: &SvgOptions) -> String {
    let c = frame.map(crate::pattern::centroid(&piece.outline.points));
    let size = (0.04 * frame.width.min(frame.height)).clamp(1.0, 12.0);
    let u = options.units.suffix();
    let area = piece.area * options.scale * options.scale;
    let mut s = format!(
        "<g id=\"labels\" font-family=\"sans-serif\" text-anchor=\"middle\" fill=\"#000000\" \
         font-size=\"{}\">\n",
        num(size)
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\">{}</text>",
        num(c[0]),
        num(c[1] - 1.5 * size),
        escape(&piece.name)
    );
    let mut info = format!("area {} {u}²", num(area));
    if piece.seam_allowance.is_some() {
        info += &format!(
            ", seam allowance {} {u}",
            num(piece.seam_distance * options.scale)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" font-size=\"{}\">{}</text>",
        num(c[0]),
        num(c[1] + 2.0 * size),
        num(0.6 * size),
        escape(&info)
    );
    s += "</g>\n";
    s
}

/// Writes [`pattern_svg`] to `path`.
pub fn write_pattern_svg(
    path: impl AsRef<Path>,
    piece: &Piece,
    options: &SvgOptions,
) -> Result<()> {
    write_text(path.as_ref(), &pattern_svg(piece, options)?)
}

/// A per-face field to picture.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FaceField {
    /// The shear angle |90° − yarn angle| in degrees (paper Fig. 4c).
    Shear,
    /// The Chebyshev error D² (paper Eq. 12, Fig. 4d).
    ChebyshevError,
}

impl FaceField {
    fn title(self) -> &'static str {
        match self {
            FaceField::Shear => "shear angle (degrees)",
            FaceField::ChebyshevError => "Chebyshev error D²",
        }
    }

    fn value(self, m: &FaceMetrics) -> f64 {
        match self {
            FaceField::Shear => m.shear_deg(),
            FaceField::ChebyshevError => m.error,
        }
    }
}

/// The viridis colour map at 9 stops, interpolated linearly.
const VIRIDIS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [71, 44, 122],
    [59, 81, 139],
    [44, 113, 142],
    [33, 144, 141],
    [39, 173, 129],
    [92, 200, 99],
    [170, 220, 50],
    [253, 231, 37],
];

/// The colour of `t` in [0, 1] (clamped; NaN and infinity give grey / the top colour).
pub fn colour(t: f64) -> String {
    if t.is_nan() {
        return "#808080".to_string();
    }
    let x = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let c: Vec<u8> = (0..3)
        .map(|k| {
            let (a, b) = (VIRIDIS[i][k] as f64, VIRIDIS[i + 1][k] as f64);
            (a + f * (b - a)).round() as u8
        })
        .collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// The SVG text of `mesh` flattened by `uv` with every face filled by `field` of its
/// `metrics` (`#F`), on a colour bar from 0 to the largest finite value, with a legend.
pub fn field_svg(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    metrics: &[FaceMetrics],
    field: FaceField,
    options: &SvgOptions,
) -> Result<String> {
    check_scale(options.scale)?;
    if metrics.len() != mesh.triangle_count() || uv.len() != mesh.vertex_count() {
        return Err(Error::invalid_argument(format!(
            "field picture: {} metrics and {} uv rows for {} faces and {} vertices",
            metrics.len(),
            uv.len(),
            mesh.triangle_count(),
            mesh.vertex_count()
        )));
    }
    let outline = crate::pattern::outline(mesh, uv)?;
    let values: Vec<f64> = metrics.iter().map(|m| field.value(m)).collect();
    let max = values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let frame0 = Frame::around(&outline.points, options, 0.0);
    let legend_width = 0.25 * frame0.height.max(40.0);
    let frame = Frame::around(&outline.points, options, legend_width);
    let mut s = frame.header(options.units, &format!("weft: {}", field.title()));
    s += "<g id=\"faces\" stroke=\"none\">\n";
    for (tri, &value) in mesh.triangles().iter().zip(&values) {
        let pts: Vec<[f64; 2]> = tri.iter().map(|&v| uv[v as usize]).collect();
        let t = if max > 0.0 { value / max } else { 0.0 };
        let _ = writeln!(
            s,
            "<polygon fill=\"{}\" points=\"{}\"/>",
            colour(t),
            points_attr(&frame, &pts)
        );
    }
    s += "</g>\n";
    let _ = writeln!(
        s,
        "<g id=\"outline\" fill=\"none\" stroke=\"#000000\" stroke-width=\"{}\">\n<polygon points=\"{}\"/>\n</g>",
        num(options.stroke_width),
        points_attr(&frame, &outline.points)
    );
    s += &legend(&frame, frame0.width, legend_width, field, max);
    s += "</svg>\n";
    Ok(s)
}

fn legend(frame: &Frame, left: f64, width: f64, field: FaceField, max: f64) -> String {
    let steps = 32;
    let top = 0.15 * frame.height;
    let bar_h = 0.7 * frame.height;
    let bar_w = 0.15 * width;
    let x = left + 0.1 * width;
    let size = (0.08 * width).clamp(1.0, 10.0);
    let mut s = "<g id=\"legend\" font-family=\"sans-serif\" fill=\"#000000\">\n".to_string();
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" font-size=\"{}\">{}</text>",
        num(x),
        num(top - size),
        num(size),
        escape(field.title())
    );
    for k in 0..steps {
        let t = 1.0 - (k as f64 + 0.5) / steps as f64;
        let _ = writeln!(
            s,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"/>",
            num(x),
            num(top + bar_h * k as f64 / steps as f64),
            num(bar_w),
            num(bar_h / steps as f64 * 1.02),
            colour(t)
        );
    }
    for k in 0..=4 {
        let t = k as f64 / 4.0;
        let value = t * max;
        let text = if field == FaceField::Shear {
            format!("{value:.1}")
        } else {
            format!("{value:.2e}")
        };
        let _ = writeln!(
            s,
            "<text class=\"tick\" data-value=\"{value}\" x=\"{}\" y=\"{}\" font-size=\"{}\">{text}</text>",
            num(x + 1.2 * bar_w),
            num(top + bar_h * (1.0 - t) + 0.35 * size),
            num(0.8 * size)
        );
    }
    s += "</g>\n";
    s
}

/// Writes [`field_svg`] to `path`.
pub fn write_field_svg(
    path: impl AsRef<Path>,
    mesh: &Mesh,
    uv: &[[f64; 2]],
    metrics: &[FaceMetrics],
    field: FaceField,
    options: &SvgOptions,
) -> Result<()> {
    write_text(
        path.as_ref(),
        &field_svg(mesh, uv, metrics, field, options)?,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::PieceOptions;

    #[test]
    fn cad_svg_is_the_filled_cut_line_alone() {
        let (mesh, uv) = crate::generate::plane(8, 6, 80.0, 60.0);
        let options = PieceOptions {
            isoline_spacing: Some(10.0),
            ..PieceOptions::default()
        };
        let piece = Piece::new(&mesh, &uv, &options).unwrap();
        let plain = pattern_svg(&piece, &SvgOptions::default()).unwrap();
        assert!(plain.contains("isolines_u") && plain.contains("<text"));
        let cad = pattern_svg_cad(&piece, &SvgOptions::default()).unwrap();
        for absent in [
            "isolines",
            "grain_line",
            "sew_line",
            "<text",
            "polyline",
            "stroke-width",
        ] {
            assert!(!cad.contains(absent), "{absent} in {cad}");
        }
        assert_eq!(cad.matches("<polygon ").count(), 1);
        assert!(cad.contains("<g id=\"cut_line\" fill=\"#000000\" stroke=\"none\">"));
        let frame = Frame::around(&piece.cut_polygon(), &SvgOptions::default(), 0.0);
        assert!(cad.contains(&points_attr(&frame, &piece.outline.points)));
    }
}
