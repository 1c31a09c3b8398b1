//! `weft garment`: flattens the pieces of a garment jointly (seams of equal length) and
//! writes OUTDIR/NAME.obj per piece, OUTDIR/garment.svg and OUTDIR/garment.dxf.
//!
//! Everything is read, checked, solved and drawn before OUTDIR is touched: bad input
//! (exit 2) writes nothing there.

use crate::export::DrawingArgs;
use crate::output::{self, Out};
use crate::Failure;
use clap::Args;
use std::path::{Path, PathBuf};
use weft::export::sheet::{notch_length, sheet_dxf, sheet_svg, SheetPiece};
use weft::export::Units;
use weft::garment::{notches, sheet_layout, Garment, GarmentOptions, GarmentSolution};
use weft::{Piece, PieceOptions, SolverOptions};

#[derive(Args, Debug)]
pub struct GarmentArgs {
    /// The garment file (JSON: pieces with their meshes, seams as vertex paths)
    pub input: PathBuf,
    /// Output folder (created if missing): NAME.obj per piece, garment.svg, garment.dxf
    #[arg(short, long, value_name = "OUTDIR")]
    pub output: PathBuf,
    /// Print the report as one JSON object on stdout
    #[arg(long)]
    pub json: bool,
    /// No summary on stderr
    #[arg(short, long)]
    pub quiet: bool,
    #[command(flatten)]
    pub drawing: DrawingArgs,
    /// Notch spacing along the seams in mesh units [default: 10 cm on the drawing, i.e.
    /// 100 mm / (scale · the unit in mm)]
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    pub notch_spacing: Option<f64>,
    /// Seam weight relative to the fabric's (larger: seam lengths closer)
    #[arg(
        long,
        value_name = "W",
        default_value_t = 1000.0,
        allow_negative_numbers = true
    )]
    pub seam_weight: f64,
    /// Most joint iterations
    #[arg(long, value_name = "N", default_value_t = 500)]
    pub max_iters: u32,
    /// Least total error instead of balancing the pieces' relative errors
    #[arg(long)]
    pub no_balance: bool,
    /// Most joint Newton polish steps after the local-global phase (0: off)
    #[arg(long, value_name = "N", default_value_t = weft::garment::NEWTON_ITERATIONS)]
    pub newton: u32,
    /// The joint Newton polish runs while some piece's error exceeds R times its own
    /// separate error (0: to its other stops)
    #[arg(
        long,
        value_name = "R",
        default_value_t = weft::garment::PIECE_ERROR_RATIO,
        allow_negative_numbers = true
    )]
    pub piece_error_ratio: f64,
    /// Smallest allowed yarn angle α0 in degrees (0..=90) of every piece, in the separate
    /// and the joint solve: shear at most 90° − α0; 0 = no limit
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub shear_limit: f64,
    /// Write even when an output names an input file (which is then replaced)
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: &GarmentArgs) -> Result<u8, Failure> {
    let (units, scale): (Units, f64) = (args.drawing.units.into(), args.drawing.scale);
    if !(scale.is_finite() && scale > 0.0) {
        return Err(Failure::input(format!(
            "--scale must be positive and finite, got {scale}"
        )));
    }
    let spacing = args
        .notch_spacing
        .unwrap_or(100.0 / (units.millimetres() * scale));
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(Failure::input(format!(
            "--notch-spacing must be positive and finite, got {spacing}"
        )));
    }
    let options = GarmentOptions {
        solver: SolverOptions {
            shear_limit_deg: args.shear_limit,
            ..SolverOptions::default()
        },
        seam_weight: args.seam_weight,
        max_iterations: args.max_iters,
        balance: !args.no_balance,
        piece_error_ratio: args.piece_error_ratio,
        newton_iterations: args.newton,
        ..GarmentOptions::default()
    };
    options.check().map_err(|e| Failure::input(e.message))?;
    if args.output.exists() && !args.output.is_dir() {
        return Err(Failure::input(format!(
            "-o {} is not a folder",
            args.output.display()
        )));
    }
    let garment = Garment::from_json_file(&args.input).map_err(|e| Failure::input(e.message))?;
    garment
        .validate()
        .map_err(|e| Failure::input(format!("{}: {}", args.input.display(), e.message)))?;
    let obj_paths: Vec<PathBuf> = garment
        .pieces
        .iter()
        .map(|p| args.output.join(format!("{}.obj", p.name)))
        .collect();
    let (svg_path, dxf_path) = (
        args.output.join("garment.svg"),
        args.output.join("garment.dxf"),
    );
    let mut inputs: Vec<&Path> = vec![&args.input];
    inputs.extend(garment.pieces.iter().filter_map(|p| p.source.as_deref()));
    let mut outputs: Vec<Out> = obj_paths
        .iter()
        .map(|path| Out { option: "-o", path })
        .collect();
    outputs.push(Out {
        option: "-o",
        path: &svg_path,
    });
    outputs.push(Out {
        option: "-o",
        path: &dxf_path,
    });
    output::check(&inputs, &outputs, args.json.then_some("--json"), args.force)?;
    let solution = garment.solve(&options).map_err(|mut e| {
        e.message = format!("{}: {}", args.input.display(), e.message);
        Failure::from_weft(&e)
    })?;
    let weft_err = |e: weft::Error| Failure::from_weft(&e);
    // Every text first: a drawing that fails leaves OUTDIR untouched.
    let mut texts: Vec<(PathBuf, String)> = Vec::new();
    for ((piece, p), path) in garment.pieces.iter().zip(&solution.pieces).zip(&obj_paths) {
        let text = weft::io::obj::to_obj_string(&piece.mesh, &p.uv).map_err(weft_err)?;
        texts.push((path.clone(), text));
    }
    let sheet =
        sheet_pieces(&garment, &solution, spacing, notch_length(units, scale)).map_err(weft_err)?;
    let title = format!("weft garment {}", args.input.display());
    let svg_options = args.drawing.svg_options();
    texts.push((
        svg_path,
        sheet_svg(&sheet, &title, &svg_options).map_err(weft_err)?,
    ));
    let dxf_options = args.drawing.dxf_options(true);
    texts.push((dxf_path, sheet_dxf(&sheet, &dxf_options).map_err(weft_err)?));
    std::fs::create_dir_all(&args.output)
        .map_err(|e| Failure::other(format!("cannot create {}: {e}", args.output.display())))?;
    for (path, text) in &texts {
        output::write_text(path, "the garment output", text)?;
    }
    if !args.quiet {
        eprint!("{}", summary(args, &solution));
        for note in ease_notes(&solution)
            .into_iter()
            .chain(reversed_notes(&garment))
        {
            eprintln!("{note}");
        }
    }
    if args.json {
        let json = report_json(args, &garment, &solution, &obj_paths);
        output::print("the JSON report", &format!("{json}\n"))?;
    }
    let folds = solution
        .pieces
        .iter()
        .filter(|p| p.error.flipped > 0 || p.error.overlaps > 0)
        .map(|p| p.name.as_str())
        .collect::<Vec<_>>();
    if !folds.is_empty() {
        eprintln!(
            "weft: written, but these pieces fold or their outline crosses itself: {}",
            folds.join(", ")
        );
        return Ok(3);
    }
    Ok(0)
}

/// The pieces placed side by side, with their notches (tick `tick` uv units long).
fn sheet_pieces(
    garment: &Garment,
    solution: &GarmentSolution,
    spacing: f64,
    tick: f64,
) -> weft::Result<Vec<SheetPiece>> {
    let uvs: Vec<&[[f64; 2]]> = solution.pieces.iter().map(|p| p.uv.as_slice()).collect();
    let shifts = sheet_layout(&uvs);
    let all = notches(garment, solution, spacing)?;
    garment
        .pieces
        .iter()
        .zip(&solution.pieces)
        .zip(&shifts)
        .enumerate()
        .map(|(k, ((piece, p), d))| {
            let moved: Vec<[f64; 2]> = p.uv.iter().map(|w| [w[0] + d[0], w[1] + d[1]]).collect();
            let options = PieceOptions {
                name: piece.name.clone(),
                ..PieceOptions::default()
            };
            let notches = all
                .iter()
                .filter(|n| n.piece == k)
                .map(|n| {
                    let a = [n.at[0] + d[0], n.at[1] + d[1]];
                    [a, [a[0] + tick * n.inward[0], a[1] + tick * n.inward[1]]]
                })
                .collect();
            Ok(SheetPiece {
                piece: Piece::new(&piece.mesh, &moved, &options)?,
                notches,
            })
        })
        .collect()
}

/// Sides whose 3-D lengths differ by more than this fraction get a note: sewn to one uv
/// length, the longer side is eased into the shorter (intended in a sleeve cap, a mistake
/// in a side seam). Sides more than `MAX_SIDE_RATIO` apart are refused by validation.
const EASE_NOTE: f64 = 0.01;

/// One line per seam whose sides differ in 3-D by more than [`EASE_NOTE`].
fn ease_notes(s: &GarmentSolution) -> Vec<String> {
    s.seams
        .iter()
        .filter_map(|r| {
            let (long, short) = (
                r.length_3d_a.max(r.length_3d_b),
                r.length_3d_a.min(r.length_3d_b),
            );
            let (longer, piece) = if r.length_3d_a >= r.length_3d_b {
                ("a", &r.piece_a)
            } else {
                ("b", &r.piece_b)
            };
            (long > (1.0 + EASE_NOTE) * short).then(|| {
                format!(
                    "weft: note: seam {:?}: side {longer} (piece {piece:?}) is {:.2} % longer \
                     in 3-D ({long:.6} against {short:.6}); sewn to one uv length, it is eased \
                     into the other side",
                    r.name,
                    100.0 * (long / short - 1.0)
                )
            })
        })
        .collect()
}

/// How close (relative to the seam's 3-D length) the crossed ends of a seam must be, and
/// how far apart its matched ends, for [`reversed_notes`] to say it looks reversed.
const CROSSED_ENDS: f64 = 1e-3;
const APART_ENDS: f64 = 0.1;

/// One line per seam whose sides look sewn the wrong way round: pieces cut from one 3-D
/// garment have the two sides of a seam on one curve, so a[0] lies on b[0]; when instead
/// a[0] lies on b's last vertex and a's last on b[0], side b was most likely given in the
/// other order (a[0] is sewn to b[0]), which matches the lengths but not the notches. Pieces
/// modelled apart (their seams' ends not coinciding either way) get no note.
fn reversed_notes(garment: &Garment) -> Vec<String> {
    let distance = |p: [f64; 3], q: [f64; 3]| {
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
    };
    garment
        .seams
        .iter()
        .filter_map(|seam| {
            let ends = |side: &weft::garment::SeamSide| {
                let p = garment.pieces[side.piece].mesh.positions();
                let v = &side.vertices;
                (p[v[0] as usize], p[v[v.len() - 1] as usize])
            };
            let ((a0, a1), (b0, b1)) = (ends(&seam.a), ends(&seam.b));
            let p = garment.pieces[seam.a.piece].mesh.positions();
            let length: f64 = seam
                .a
                .vertices
                .windows(2)
                .map(|e| distance(p[e[0] as usize], p[e[1] as usize]))
                .sum();
            let crossed = distance(a0, b1) + distance(a1, b0);
            let straight = distance(a0, b0) + distance(a1, b1);
            (crossed <= CROSSED_ENDS * length && straight > APART_ENDS * length).then(|| {
                format!(
                    "weft: note: seam {:?}: side b (piece {:?}) runs the other way: its first \
                     vertex {} lies on side a's last; a[0] is sewn to b[0], so reverse one \
                     side's vertices unless that is meant",
                    seam.name, garment.pieces[seam.b.piece].name, seam.b.vertices[0]
                )
            })
        })
        .collect()
}

fn summary(args: &GarmentArgs, s: &GarmentSolution) -> String {
    let mut out = format!(
        "weft: {} -> {}/ ({} pieces, {} seams)\n  joint iterations {} (converged {}) + {} \
         Newton steps (stop: {}), seconds {:.3} separate + {:.3} joint\n",
        args.input.display(),
        args.output.display(),
        s.pieces.len(),
        s.seams.len(),
        s.iterations,
        s.converged,
        s.newton_iterations,
        s.newton_stop.name(),
        s.seconds_separate,
        s.seconds_joint
    );
    for p in &s.pieces {
        out += &format!(
            "  piece {:<12} error_avg {:.4e} (alone {:.4e}), flipped {}, overlaps {}",
            p.name,
            p.error.error_avg,
            p.separate_error.error_avg,
            p.error.flipped,
            p.error.overlaps
        );
        if let Some(g) = &p.grain {
            out += &format!(", warp {:.3}° off the grain", g.angle_deg);
        }
        if p.shrinkage != [0.0, 0.0] {
            out += &format!(", shrinkage {}/{} %", p.shrinkage[0], p.shrinkage[1]);
        }
        out += "\n";
    }
    for r in &s.seams {
        out += &format!(
            "  seam  {:<12} 3D {:.6}, uv {:.6} ({}) / {:.6} ({}), difference {:.3e} ({:.4} %)\n",
            r.name,
            r.length_3d,
            r.uv_length_a,
            r.piece_a,
            r.uv_length_b,
            r.piece_b,
            r.difference,
            100.0 * r.relative_difference
        );
    }
    out
}

fn report_json(
    args: &GarmentArgs,
    garment: &Garment,
    s: &GarmentSolution,
    obj_paths: &[PathBuf],
) -> serde_json::Value {
    let pieces: Vec<serde_json::Value> = s
        .pieces
        .iter()
        .zip(&garment.pieces)
        .zip(obj_paths)
        .map(|((p, g), path)| {
            let e = &p.error;
            serde_json::json!({
                "name": p.name,
                "output": path.display().to_string(),
                "vertices": g.mesh.vertex_count(),
                "faces": g.mesh.triangle_count(),
                "iterations": p.separate_report.iterations,
                "converged": p.separate_report.converged,
                "error_sum": e.error_sum,
                "error_avg": e.error_avg,
                "face_error_min": e.face_min,
                "face_error_max": e.face_max,
                "flipped": e.flipped,
                "first_flipped_face": e.first_flipped,
                "overlaps": e.overlaps,
                "first_overlap": e.first_overlap,
                "max_shear_deg": e.max_shear_deg,
                "grain": p.grain,
                "separate_error_avg": p.separate_error.error_avg,
                "shrinkage": p.shrinkage,
            })
        })
        .collect();
    serde_json::json!({
        "weft_version": env!("CARGO_PKG_VERSION"),
        "input": args.input.display().to_string(),
        "output": args.output.display().to_string(),
        "iterations": s.iterations,
        "newton_iterations": s.newton_iterations,
        "newton_stop": s.newton_stop.name(),
        "converged": s.converged,
        "seconds_separate": s.seconds_separate,
        "seconds_joint": s.seconds_joint,
        "objective_initial": s.objective_history.first(),
        "objective": s.objective_history.get(s.kept_at),
        "max_seam_mismatch": s.max_seam_mismatch,
        "pieces": pieces,
        "seams": s.seams,
    })
}
