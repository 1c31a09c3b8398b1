//! Several pattern pieces on one sheet (a garment): SVG and DXF.
//!
//! The pieces come already placed (their uv translated so that they do not overlap, see
//! `garment::layout`); coordinates follow the convention of the single-piece writers:
//! `scale · uv` in the drawing [`Units`].
//!
//! SVG ([`sheet_svg`]): one group per piece, `id="piece_K"` and `data-piece="NAME"`, with
//! the cut line (`class="cut_line"`, a polygon), the grain line (`class="grain_line"`: a
//! line along +u with an arrow head), the notches (`class="notches"`: one `line` each,
//! from the seam line into the piece) and the name (`class="label"`).
//!
//! DXF ([`sheet_dxf`]): each piece as [`super::to_dxf_string`] writes it with `astm`
//! (a BLOCK named after the piece with layers 1, 7, 8, 14 and the "Piece Name:" text),
//! all blocks in one file, each inserted once; the notches are LINEs on layer `4` (the
//! AAMA/ASTM D6673 notch layer) inside their piece's block. The header's extents cover
//! the whole sheet.

use super::dxf::{block_name, to_dxf_string, DxfOptions};
use super::svg::{escape, num, SvgOptions};
use super::{check_scale, Units};
use crate::error::{Error, Result};
use crate::pattern::{bounds, centroid, Piece};
use std::fmt::Write as _;

/// One piece on the sheet: the piece (in sheet coordinates) and its notches as segments
/// `[on the seam line, inside the piece]`.
#[derive(Debug, Clone)]
pub struct SheetPiece {
    pub piece: Piece,
    pub notches: Vec<[[f64; 2]; 2]>,
}

fn sheet_bounds(pieces: &[SheetPiece]) -> ([f64; 2], [f64; 2]) {
    let points: Vec<[f64; 2]> = pieces.iter().flat_map(|p| p.piece.cut_polygon()).collect();
    bounds(&points)
}

/// The SVG text of the sheet (see the module docs).
pub fn sheet_svg(pieces: &[SheetPiece], title: &str, options: &SvgOptions) -> Result<String> {
    check_scale(options.scale)?;
    let (lo, hi) = sheet_bounds(pieces);
    let (s, m) = (options.scale, options.margin.max(0.0));
    let (x0, y0) = (s * lo[0] - m, s * hi[1] + m);
    let (width, height) = (s * (hi[0] - lo[0]) + 2.0 * m, s * (hi[1] - lo[1]) + 2.0 * m);
    let map = |p: [f64; 2]| [s * p[0] - x0, y0 - s * p[1]];
    let pt = |p: [f64; 2]| {
        let q = map(p);
        format!("{},{}", num(q[0]), num(q[1]))
    };
    let u = options.units.suffix();
    let w = num(options.stroke_width);
    let mut out = String::new();
    out += "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n";
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{W}{u}\" \
         height=\"{H}{u}\" viewBox=\"0 0 {W} {H}\">",
        W = num(width),
        H = num(height)
    );
    let _ = writeln!(out, "<title>{}</title>", escape(title));
    let _ = writeln!(
        out,
        "<desc>written by weft {}; true scale: 1 user unit = 1 {u}, {} {u} per uv unit; \
         +x = u (warp, grain), up = v (weft)</desc>",
        env!("CARGO_PKG_VERSION"),
        num(s)
    );
    for (k, sp) in pieces.iter().enumerate() {
        let piece = &sp.piece;
        let _ = writeln!(
            out,
            "<g id=\"piece_{k}\" data-piece=\"{}\" fill=\"none\" stroke=\"#000000\" \
             stroke-width=\"{w}\">",
            escape(&piece.name)
        );
        let cut: Vec<String> = piece.cut_polygon().into_iter().map(pt).collect();
        let _ = writeln!(
            out,
            "<polygon class=\"cut_line\" points=\"{}\"/>",
            cut.join(" ")
        );
        let [a, b] = piece.grain;
        let head = 0.05 * (b[0] - a[0]);
        let _ = writeln!(
            out,
            "<g class=\"grain_line\" stroke=\"#c80000\"><line x1=\"{}\" y1=\"{}\" x2=\"{}\" \
             y2=\"{}\"/><polyline points=\"{} {} {}\"/></g>",
            num(map(a)[0]),
            num(map(a)[1]),
            num(map(b)[0]),
            num(map(b)[1]),
            pt([b[0] - head, b[1] + 0.5 * head]),
            pt(b),
            pt([b[0] - head, b[1] - 0.5 * head]),
        );
        let _ = writeln!(out, "<g class=\"notches\" stroke=\"#0050c8\">");
        for [p, q] in &sp.notches {
            let (p, q) = (map(*p), map(*q));
            let _ = writeln!(
                out,
                "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>",
                num(p[0]),
                num(p[1]),
                num(q[0]),
                num(q[1])
            );
        }
        out += "</g>\n";
        let c = map(centroid(&piece.outline.points));
        let (plo, phi) = bounds(&piece.outline.points);
        let size = (0.05 * s * (phi[0] - plo[0]).min(phi[1] - plo[1])).max(1e-3);
        let _ = writeln!(
            out,
            "<text class=\"label\" x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"middle\" \
             fill=\"#000000\" stroke=\"none\">{}</text>",
            num(c[0]),
            num(c[1]),
            num(size),
            escape(&piece.name)
        );
        out += "</g>\n";
    }
    out += "</svg>\n";
    Ok(out)
}

/// One DXF group: code and value, as the single-piece writer prints them.
type Pair = (i32, String);

fn parse_pairs(text: &str) -> Vec<Pair> {
    let lines: Vec<&str> = text.lines().collect();
    lines
        .chunks_exact(2)
        .map(|c| (c[0].trim().parse().unwrap_or(-1), c[1].to_string()))
        .collect()
}

/// The pairs of section `name` (between its `2 NAME` and its `0 ENDSEC`).
fn section<'a>(pairs: &'a [Pair], name: &str) -> &'a [Pair] {
    let start = pairs
        .windows(2)
        .position(|w| w[0] == (0, "SECTION".into()) && w[1] == (2, name.into()))
        .map(|k| k + 2);
    let Some(start) = start else { return &[] };
    let len = pairs[start..]
        .iter()
        .position(|p| *p == (0, "ENDSEC".into()))
        .unwrap_or(pairs.len() - start);
    &pairs[start..start + len]
}

/// The entities of a section, each as its pairs from its `0 TYPE` on.
fn entities(pairs: &[Pair]) -> Vec<&[Pair]> {
    let starts: Vec<usize> = (0..pairs.len()).filter(|&k| pairs[k].0 == 0).collect();
    starts
        .iter()
        .enumerate()
        .map(|(i, &k)| &pairs[k..starts.get(i + 1).copied().unwrap_or(pairs.len())])
        .collect()
}

fn real(x: f64) -> String {
    let s = format!("{x:?}");
    if s == "-0.0" {
        "0.0".to_string()
    } else {
        s
    }
}

/// The DXF text of the sheet (see the module docs); `options.astm` is implied.
pub fn sheet_dxf(pieces: &[SheetPiece], options: &DxfOptions) -> Result<String> {
    check_scale(options.scale)?;
    if pieces.is_empty() {
        return Err(Error::invalid_argument("a sheet needs at least one piece"));
    }
    for (k, p) in pieces.iter().enumerate() {
        if let Some(j) = pieces[..k]
            .iter()
            .position(|q| block_name(&q.piece.name) == block_name(&p.piece.name))
        {
            return Err(Error::invalid_argument(format!(
                "pieces {:?} and {:?} give the same DXF block name {:?}",
                pieces[j].piece.name,
                p.piece.name,
                block_name(&p.piece.name)
            )));
        }
    }
    let astm = DxfOptions {
        astm: true,
        ..options.clone()
    };
    let docs: Vec<Vec<Pair>> = pieces
        .iter()
        .map(|p| to_dxf_string(&p.piece, &astm).map(|t| parse_pairs(&t)))
        .collect::<Result<_>>()?;
    let (lo, hi) = sheet_bounds(pieces);
    let mut out: Vec<Pair> = Vec::new();
    let push = |out: &mut Vec<Pair>, code: i32, value: &str| out.push((code, value.to_string()));
    // HEADER: the first piece's, with the sheet's extents.
    push(&mut out, 0, "SECTION");
    push(&mut out, 2, "HEADER");
    let header = section(&docs[0], "HEADER");
    let mut k = 0;
    while k < header.len() {
        out.push(header[k].clone());
        let extent = match header[k].1.as_str() {
            "$EXTMIN" if header[k].0 == 9 => Some(lo),
            "$EXTMAX" if header[k].0 == 9 => Some(hi),
            _ => None,
        };
        if let Some(p) = extent {
            for (j, code) in [10, 20, 30].into_iter().enumerate() {
                let v = if j < 2 { options.scale * p[j] } else { 0.0 };
                out.push((code, real(v)));
            }
            k += 4;
        } else {
            k += 1;
        }
    }
    push(&mut out, 0, "ENDSEC");
    // TABLES: the first piece's, with the notch layer added.
    push(&mut out, 0, "SECTION");
    push(&mut out, 2, "TABLES");
    // In the LAYER table: whether its count (the first 70 after `2 LAYER`) was seen.
    let mut layer_table: Option<bool> = None;
    for p in section(&docs[0], "TABLES") {
        match layer_table {
            Some(false) if p.0 == 70 => {
                let count: i32 = p.1.trim().parse().unwrap_or(0);
                out.push((70, (count + 1).to_string()));
                layer_table = Some(true);
                continue;
            }
            Some(_) if *p == (0, "ENDTAB".into()) => {
                for (code, value) in [
                    (0, "LAYER"),
                    (2, "4"),
                    (70, "0"),
                    (62, "4"),
                    (6, "CONTINUOUS"),
                ] {
                    push(&mut out, code, value);
                }
                layer_table = None;
            }
            _ => {}
        }
        if *p == (2, "LAYER".into()) && out.last() == Some(&(0, "TABLE".into())) {
            layer_table = Some(false);
        }
        out.push(p.clone());
    }
    push(&mut out, 0, "ENDSEC");
    // BLOCKS: every piece's block, its notches inside.
    push(&mut out, 0, "SECTION");
    push(&mut out, 2, "BLOCKS");
    for (doc, sp) in docs.iter().zip(pieces) {
        for entity in entities(section(doc, "BLOCKS")) {
            if entity[0] == (0, "ENDBLK".into()) {
                for [a, b] in &sp.notches {
                    push(&mut out, 0, "LINE");
                    push(&mut out, 8, "4");
                    for (code, p) in [(10, a), (11, b)] {
                        out.push((code, real(options.scale * p[0])));
                        out.push((code + 10, real(options.scale * p[1])));
                        out.push((code + 20, real(0.0)));
                    }
                }
            }
            out.extend_from_slice(entity);
        }
    }
    push(&mut out, 0, "ENDSEC");
    // ENTITIES: every piece's INSERT, and the first piece's units text.
    push(&mut out, 0, "SECTION");
    push(&mut out, 2, "ENTITIES");
    for (k, doc) in docs.iter().enumerate() {
        for entity in entities(section(doc, "ENTITIES")) {
            if entity[0].1 == "INSERT" || k == 0 {
                out.extend_from_slice(entity);
            }
        }
    }
    push(&mut out, 0, "ENDSEC");
    push(&mut out, 0, "EOF");
    let mut text = String::new();
    for (code, value) in out {
        let _ = write!(text, "{code:>3}\n{value}\n");
    }
    Ok(text)
}

/// The notch tick length in uv units: 5 mm on the drawing.
pub fn notch_length(units: Units, scale: f64) -> f64 {
    5.0 / units.millimetres() / scale
}
