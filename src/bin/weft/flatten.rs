//! `weft flatten`: flatten one mesh, write OBJ (and the SVG pattern with `--svg`), report on
//! stderr (and JSON on stdout). It writes no file that was not asked for.

use crate::output::{self, Out};
use crate::pipeline::{self, Outcome};
use crate::solver_args::{IterationArgs, MethodArg};
use crate::Failure;
use clap::Args;
use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use weft::{Method, SolverOptions};

// Cutting non-disk meshes open (--auto-cut, --seams).
mod cut;
// Darts where the piece is out of limits (--darts).
mod darts;

/// The mesh `weft flatten` uses when no INPUT is given, relative to the repository root.
pub const BUNDLED_MESH: &str = "examples/data/saddle.obj";

#[derive(Args, Debug)]
pub struct FlattenArgs {
    /// Mesh to flatten (.obj, .off or .stl, one disk-topology piece) [default: the bundled
    /// examples/data/saddle.obj]
    pub input: Option<PathBuf>,
    /// Output OBJ: v = the 3D positions unchanged, vt = uv (3D units), f a/a b/b c/c;
    /// `-` = stdout. Written atomically: a failed run keeps the previous file
    #[arg(short, long, value_name = "OUT.obj", default_value = "flattened.obj")]
    pub output: PathBuf,
    /// Also write the piece as an SVG pattern at true scale (as `weft export --svg`), drawn
    /// from the flattening; `-` = stdout
    #[arg(long, value_name = "OUT.svg")]
    pub svg: Option<PathBuf>,
    /// Write even when -o names the input file (which is then replaced)
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub iteration: IterationArgs,
    /// Smallest allowed yarn angle α0 in degrees (0..=90): yarn angles stay in
    /// [α0, 180° − α0], i.e. shear at most 90° − α0; 0 = no limit
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub shear_limit: f64,
    /// Also stop when the objective's relative decrease in one iteration is below E (0 = off)
    #[arg(
        long,
        value_name = "E",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub energy_tol: f64,
    /// Print one JSON object with the results on stdout
    #[arg(long)]
    pub json: bool,
    /// No summary on stderr (errors are still printed)
    #[arg(short, long)]
    pub quiet: bool,
    /// No SVG without --svg anyway; accepted so that scripts that pass it keep working
    #[arg(long, hide = true, conflicts_with = "svg")]
    pub no_pattern: bool,
    /// Cut a non-disk mesh open first: tubes along shortest paths joining the boundary
    /// loops, closed surfaces along a slit, handles along a tree-cotree cut graph; with
    /// --seams, after the user seams. OUT.obj then holds the original v, one vt per cut
    /// vertex and f a/ta b/tb c/tc
    #[arg(long)]
    pub auto_cut: bool,
    /// Cut open along the seams in this file first: one seam per line, whitespace-separated
    /// 0-based vertex indices along an edge path (a closed seam repeats its first vertex;
    /// '#' starts a comment). Add --auto-cut when the seams alone do not make a disk
    #[arg(long, value_name = "seams.txt")]
    pub seams: Option<PathBuf>,
    /// The paper's unconstrained result: no flip-free start or line search, so the piece
    /// may fold over itself (flipped faces, or an outline that crosses itself, reported in
    /// the summary and JSON) and exits 0. Without it the flattening keeps every face and
    /// the outline from folding; a piece that still overlaps is written, but the exit
    /// status is 3
    #[arg(long)]
    pub allow_overlap: bool,
    /// Cut darts where the piece is out of limits (error_avg above --max-error, shear above
    /// --shear-limit, flipped faces or an outline that crosses itself): slits along mesh
    /// edges from the worst interior vertex to the nearest outline vertex, flattening again
    /// after each. OUT.obj then has per-corner vt as with --seams; --svg draws the darts as
    /// sew lines
    #[arg(long, conflicts_with_all = ["auto_cut", "seams"])]
    pub darts: bool,
    /// --darts: the error_avg to reach (1e-4: an RMS yarn strain of 1% along one yarn)
    #[arg(
        long,
        value_name = "E",
        requires = "darts",
        allow_negative_numbers = true
    )]
    pub max_error: Option<f64>,
    /// --darts: the most darts to cut (0 = none)
    #[arg(long, value_name = "N", requires = "darts", default_value_t = weft::darts::DEFAULT_MAX_DARTS)]
    pub max_darts: usize,
    /// Grain line: the warp yarn through --grain-at runs along X,Y,Z projected onto the
    /// surface there, u increasing along it; the flattening starts from a net draped along
    /// it
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_direction, allow_hyphen_values = true)]
    pub grain: Option<[f64; 3]>,
    /// The vertex (0-based) the grain runs through [default: the vertex nearest the area
    /// centroid; with --grain-curve, its middle]
    #[arg(long, value_name = "V")]
    pub grain_at: Option<u32>,
    /// A vertex path that must be one warp yarn (e.g. the centre front): 0-based vertex
    /// indices along an edge path, separated by whitespace or commas, over any number of
    /// lines ('#' starts a comment); u increases along the file's order, or along --grain
    #[arg(long, value_name = "curve.txt")]
    pub grain_curve: Option<PathBuf>,
}

/// Parses `X,Y,Z`: three finite numbers, not all zero.
fn parse_direction(text: &str) -> Result<[f64; 3], String> {
    let words: Vec<&str> = text.split(',').map(str::trim).collect();
    let numbers: Vec<f64> = words.iter().filter_map(|w| w.parse().ok()).collect();
    if words.len() != 3 || numbers.len() != 3 || numbers.iter().any(|x| !x.is_finite()) {
        return Err(format!("{text:?} is not three finite numbers X,Y,Z"));
    }
    if numbers.iter().all(|&x| x == 0.0) {
        return Err(format!(
            "{text:?} is the zero vector; the grain needs a direction"
        ));
    }
    Ok([numbers[0], numbers[1], numbers[2]])
}

/// Reads a grain curve file (see `--grain-curve`); errors name the file and the line.
fn read_grain_curve(path: &Path) -> Result<Vec<u32>, Failure> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        Failure::input(format!(
            "cannot read the grain curve file {}: {e}",
            path.display()
        ))
    })?;
    parse_grain_curve(&text).map_err(|m| Failure::input(format!("{}: {m}", path.display())))
}

fn parse_grain_curve(text: &str) -> Result<Vec<u32>, String> {
    let mut curve = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        for word in line.split(|c: char| c == ',' || c.is_whitespace()) {
            if word.is_empty() {
                continue;
            }
            curve.push(word.parse::<u32>().map_err(|_| {
                format!(
                    "line {}: {word:?} is not a vertex index (0-based, non-negative)",
                    i + 1
                )
            })?);
        }
    }
    if curve.len() < 2 {
        return Err(format!(
            "the grain curve needs at least two vertices along an edge path, got {}",
            curve.len()
        ));
    }
    Ok(curve)
}

/// The grain constraints of the command line.
fn grain_constraints(args: &FlattenArgs) -> Result<weft::Constraints, Failure> {
    let mut c = weft::Constraints::new();
    if let Some(path) = &args.grain_curve {
        c.set_grain_curve(&read_grain_curve(path)?);
    }
    match (args.grain, args.grain_at) {
        (Some(d), at) => {
            c.set_grain(d, at);
        }
        (None, Some(v)) => {
            return Err(Failure::input(format!(
                "--grain-at {v} needs --grain X,Y,Z (a grain curve alone runs through its \
                 middle)"
            )));
        }
        (None, None) => {}
    }
    if args.iteration.method == MethodArg::Lscm && (c.grain().is_some() || c.grain_curve().is_some()) {
        return Err(Failure::input(
            "--grain and --grain-curve need --method chebyshev or arap (lscm has no draped start)",
        ));
    }
    Ok(c)
}

/// Where the bundled mesh may be: under the current directory, then under the source tree
/// this binary was built from.
pub fn bundled_mesh() -> Result<PathBuf, Failure> {
    let mut looked = Vec::new();
    let candidates = [
        std::env::current_dir().ok().map(|d| d.join(BUNDLED_MESH)),
        Some(Path::new(env!("CARGO_MANIFEST_DIR")).join(BUNDLED_MESH)),
    ];
    for c in candidates.into_iter().flatten() {
        if c.is_file() {
            return Ok(c);
        }
        looked.push(c.display().to_string());
    }
    Err(Failure::input(format!(
        "no INPUT given and the bundled mesh {BUNDLED_MESH} is missing (looked for {}); \
         create it with `cargo run --example make_data` or pass a mesh: weft flatten piece.obj",
        looked.join(" and ")
    )))
}

pub fn run(args: &FlattenArgs) -> Result<u8, Failure> {
    let options = args.iteration.apply(SolverOptions {
        energy_tolerance: args.energy_tol,
        shear_limit_deg: args.shear_limit,
        injective: !args.allow_overlap,
        ..SolverOptions::default()
    });
    options.check().map_err(|e| Failure::from_weft(&e))?;
    let input = match &args.input {
        Some(p) => p.clone(),
        None => bundled_mesh()?,
    };
    let constraints = grain_constraints(args)?;
    let mut inputs = vec![input.as_path()];
    inputs.extend(args.seams.as_deref());
    inputs.extend(args.grain_curve.as_deref());
    let mut outputs = vec![Out {
        option: "-o",
        path: &args.output,
    }];
    outputs.extend(args.svg.as_deref().map(|path| Out {
        option: "--svg",
        path,
    }));
    output::check(&inputs, &outputs, args.json.then_some("--json"), args.force)?;
    let mut progress = Progress::new(args.iteration.max_iters, options.method != Method::Lscm);
    let mut on_progress = |k, objective| {
        progress.update(k, objective);
        ControlFlow::Continue(())
    };
    let svg = args.svg.as_deref();
    let mut cut_run = None;
    let mut dart_run = None;
    let dart_options = weft::DartOptions {
        max_error: args.max_error.unwrap_or(weft::darts::DEFAULT_MAX_ERROR),
        shear_limit_deg: args.shear_limit,
        max_darts: args.max_darts,
    };
    let result = if args.darts {
        let write = |piece: &weft::DartedPiece, pattern: &dyn Fn() -> Result<String, Failure>| {
            let text = weft::darts::to_obj_string(piece).map_err(|e| Failure::from_weft(&e))?;
            write_outputs(
                &args.output,
                svg.map(|p| (p, pattern)),
                |p| weft::io::write_file(p, |w| w.write_all(text.as_bytes())),
                |w| {
                    w.write_all(text.as_bytes())
                        .map_err(|e| weft::Error::io(format!("cannot write OBJ output: {e}")))
                },
            )
        };
        darts::run(
            &input,
            &constraints,
            &options,
            &dart_options,
            &mut on_progress,
            write,
        )
        .map(|(outcome, piece)| {
            dart_run = Some(piece);
            outcome
        })
    } else if args.auto_cut || args.seams.is_some() {
        let seams = args.seams.as_deref();
        let write = |cut: &weft::CutMesh, uv: &[[f64; 2]]| {
            let pattern = || crate::export::default_pattern(cut.mesh(), uv);
            write_outputs(
                &args.output,
                svg.map(|p| (p, &pattern as &dyn Fn() -> Result<String, Failure>)),
                |p| weft::io::obj::write_obj_cut(p, cut, uv),
                |mut w| weft::io::obj::write_obj_cut_to_writer(&mut w, cut, uv),
            )
        };
        cut::run(
            &input,
            &constraints,
            &options,
            args.auto_cut,
            seams,
            &mut on_progress,
            write,
        )
        .map(|(outcome, run)| {
            cut_run = Some(run);
            outcome
        })
    } else {
        let write = |mesh: &weft::Mesh, uv: &[[f64; 2]]| {
            let pattern = || crate::export::default_pattern(mesh, uv);
            write_outputs(
                &args.output,
                svg.map(|p| (p, &pattern as &dyn Fn() -> Result<String, Failure>)),
                |p| weft::io::write_obj(p, mesh, uv),
                |mut w| weft::io::write_obj_to_writer(&mut w, mesh, uv),
            )
        };
        pipeline::run_with(&input, &constraints, &options, &mut on_progress, write)
    };
    progress.finish();
    let outcome = result?;
    if !args.quiet {
        eprint!("{}", summary(&input, &args.output, &options, &outcome));
        if let Some(run) = &cut_run {
            eprint!("{}", cut::summary(run));
        }
        if let Some(piece) = &dart_run {
            eprint!("{}", darts::summary(piece, &dart_options));
        }
    }
    if args.json {
        let report = JsonReport::new(&input, &args.output, &options, &outcome, args.allow_overlap);
        let json = serde_json::to_value(&report)
            .map(|mut value| {
                if let Some(run) = &cut_run {
                    value["cut"] = cut::json(run);
                }
                if let Some(piece) = &dart_run {
                    (value["darts"], value["dart_limits"]) = darts::json(piece, &dart_options);
                }
                value.to_string()
            })
            .map_err(|e| Failure::other(format!("cannot encode the JSON report: {e}")))?;
        output::print("the JSON report", &format!("{json}\n"))?;
    }
    if outcome.report.injective_abandoned && !args.allow_overlap {
        eprintln!(
            "weft: no flattening without overlap was found at a fabric error (the \
             flip-free steps stalled); the unconstrained result is written (--darts may cut \
             the piece so that it lies flat)"
        );
    }
    Ok(folding_exit(
        &args.output,
        &outcome.error,
        args.allow_overlap,
    ))
}

/// Exit status 3 (after everything was written) when the piece folds over itself (flipped
/// faces) or its outline crosses itself, and `--allow-overlap` was not given; 0 otherwise.
fn folding_exit(output: &Path, e: &weft::ErrorSummary, allow_overlap: bool) -> u8 {
    if allow_overlap {
        return 0;
    }
    let mut code = 0;
    if let Some(first) = e.first_flipped {
        eprintln!(
            "weft: written, but the piece folds: {} flipped faces, first face {first}; {} \
             overlaps itself when cut (--allow-overlap accepts it)",
            e.flipped,
            output.display()
        );
        code = 3;
    }
    if let Some(first) = e.first_overlap {
        eprintln!(
            "weft: written, but the outline crosses itself: {} pairs of outline edges \
             overlap, first {}; {} overlaps itself when cut (--allow-overlap accepts it)",
            e.overlaps,
            edge_pair(first),
            output.display()
        );
        code = 3;
    }
    code
}

/// "edges A-B and C-D" (vertex indices).
pub fn edge_pair(pair: [[u32; 2]; 2]) -> String {
    let [[a, b], [c, d]] = pair;
    format!("edges {a}-{b} and {c}-{d}")
}

/// Writes the OBJ (`to_file` or `to_writer`) at `obj`, then, when asked for, the pattern
/// made by `svg`'s function at its path. The pattern is drawn first, so a piece that cannot
/// be drawn writes nothing.
#[allow(clippy::type_complexity)]
fn write_outputs(
    obj: &Path,
    svg: Option<(&Path, &dyn Fn() -> Result<String, Failure>)>,
    to_file: impl FnOnce(&Path) -> weft::Result<()>,
    to_writer: impl FnOnce(&mut dyn Write) -> weft::Result<()>,
) -> Result<(), Failure> {
    let pattern = svg.map(|(_, draw)| draw()).transpose()?;
    let svg = svg.map(|(path, _)| path);
    output::emit(obj, "the OBJ", to_file, to_writer)?;
    match (svg, pattern) {
        (Some(path), Some(text)) => output::write_text(path, "the SVG", &text),
        _ => Ok(()),
    }
}

/// A progress bar on stderr, drawn only when stderr is a terminal.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    fn new(max_iterations: u32, iterates: bool) -> Progress {
        if !(iterates && std::io::stderr().is_terminal()) {
            return Progress { bar: None };
        }
        let bar = indicatif::ProgressBar::with_draw_target(
            Some(max_iterations as u64),
            indicatif::ProgressDrawTarget::stderr(),
        );
        bar.set_style(
            indicatif::ProgressStyle::with_template("weft: {msg} [{elapsed}]")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Progress { bar: Some(bar) }
    }

    fn update(&mut self, iteration: u32, objective: f64) {
        if let Some(bar) = &self.bar {
            // One message per iteration: one redraw (indicatif also rate-limits them).
            bar.set_message(format!(
                "iteration {iteration} of at most {}, objective {objective:.6e}",
                bar.length().unwrap_or(0)
            ));
        }
    }

    fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

fn stop_reason(options: &SolverOptions, outcome: &Outcome) -> String {
    let r = &outcome.report;
    let fabric = weft::flatten::is_fabric_error(r.error_avg);
    let not_fabric = format!(
        "error_avg {:.4e} is no piece of fabric (from {} on, yarns are stretched to twice \
         their length on average)",
        r.error_avg,
        weft::flatten::ERROR_AVG_LIMIT
    );
    if options.method == Method::Lscm {
        match fabric {
            true => "lscm: no iterations".to_string(),
            false => format!("lscm: no iterations; {not_fabric}"),
        }
    } else if r.converged {
        "a stop rule was met".to_string()
    } else if r.iterations < options.max_iterations && !fabric {
        format!("a stop rule was met, but {not_fabric}: the iterations stalled")
    } else {
        format!(
            "stopped at the iteration cap {}; raise --max-iters or --tol",
            r.iterations
        )
    }
}

fn summary(input: &Path, output: &Path, options: &SolverOptions, o: &Outcome) -> String {
    let e = &o.error;
    let t = &o.timings;
    let shear_limit = if options.shear_limit_deg > 0.0 {
        format!(", yarn angle >= {}°", options.shear_limit_deg)
    } else {
        String::new()
    };
    let unref = if o.unreferenced > 0 {
        format!(
            " ({} unreferenced, ignored; their uv is (0, 0))",
            o.unreferenced
        )
    } else {
        String::new()
    };
    let mut s = String::new();
    s += &format!("weft: {} -> {}\n", input.display(), output.display());
    s += &format!(
        "  mesh            {} vertices{unref}, {} faces\n",
        o.vertices, o.faces
    );
    s += &format!("  method          {}{shear_limit}\n", options.method.name());
    s += &format!("  iterations      {}\n", o.report.iterations);
    s += &format!(
        "  converged       {} ({})\n",
        o.report.converged,
        stop_reason(options, o)
    );
    s += &format!(
        "  seconds         {:.3} (read {:.3}, setup {:.3}, LSCM {:.3}, iterations {:.3}, write {:.3})\n",
        t.total, t.read, t.setup, t.lscm, t.iterate, t.write
    );
    s += &format!(
        "  error_avg       {:.4e}  (Σ A·D² / Σ A; {} start {:.4e})\n",
        e.error_avg,
        if o.grain.is_some() { "draped" } else { "LSCM" },
        o.lscm_error.error_avg
    );
    s += &format!("  error_sum       {:.4e}\n", e.error_sum);
    s += &format!("  face_error_max  {:.4e}\n", e.face_max);
    s += &match e.first_flipped {
        Some(first) => format!(
            "  flipped         {} (the piece folds over itself; first face {first})\n",
            e.flipped
        ),
        None => format!("  flipped         {}\n", e.flipped),
    };
    s += &match e.first_overlap {
        Some(first) => format!(
            "  overlaps        {} (the outline crosses itself; first {})\n",
            e.overlaps,
            edge_pair(first)
        ),
        None => format!("  overlaps        {}\n", e.overlaps),
    };
    s += &format!("  max shear       {:.2}°\n", e.max_shear_deg);
    if let Some(g) = &o.grain {
        s += &format!(
            "  grain           vertex {}, warp {:.3}° off the grain\n",
            g.vertex, g.angle_deg
        );
    }
    s
}

/// The `--json` object (one line on stdout).
#[derive(serde::Serialize)]
struct JsonReport {
    weft_version: &'static str,
    input: String,
    output: String,
    method: Method,
    vertices: usize,
    faces: usize,
    unreferenced_vertices: usize,
    iterations: u32,
    converged: bool,
    /// Whole run: read, validate, LSCM, iterate, write.
    seconds: f64,
    seconds_read: f64,
    seconds_setup: f64,
    seconds_lscm: f64,
    seconds_iterations: f64,
    seconds_write: f64,
    error_sum: f64,
    error_avg: f64,
    face_error_min: f64,
    face_error_max: f64,
    flipped: u32,
    /// The lowest-numbered flipped face (null when none): the piece folds over itself.
    first_flipped_face: Option<u32>,
    /// Pairs of outline edges that cross or touch in uv: the outline crosses itself.
    overlaps: u32,
    /// The first such pair, `[[a, b], [c, d]]` (vertex indices; null when none).
    first_overlap: Option<[[u32; 2]; 2]>,
    /// `--allow-overlap`: a piece that folds or whose outline crosses itself exits 0
    /// instead of 3.
    allow_overlap: bool,
    /// No injective result at fabric error was found; the unconstrained one was written.
    injective_abandoned: bool,
    max_shear_deg: f64,
    /// The grain used and where the warp ended up (`direction`, `vertex`, `angle_deg`);
    /// null without --grain / --grain-curve.
    grain: Option<weft::GrainReport>,
    /// The error of the start: LSCM, or the draped net with a grain.
    lscm_error_avg: f64,
    lscm_flipped: u32,
    objective: Option<f64>,
    objective_initial: Option<f64>,
    shear_limit_deg: f64,
    /// "quality" (the default) or "motion" (the paper's).
    stop_rule: weft::StopRule,
    tolerance: f64,
    max_iterations: u32,
    anderson_history: u32,
    lbfgs_history: u32,
    /// Topology and validation of the mesh (part of `seconds_setup`, which also holds the
    /// per-face precompute).
    seconds_validate: f64,
    /// Assembly and factorisation of the global system (inside `seconds_iterations`: the
    /// factorisation happens on the first iteration).
    seconds_factor: f64,
    /// All local steps (inside `seconds_iterations`).
    seconds_local: f64,
    /// All global solves (inside `seconds_iterations`).
    seconds_global: f64,
    /// L-BFGS's gradient and two-loop recursion (inside `seconds_iterations`; 0 without
    /// `--lbfgs`).
    seconds_acceleration: f64,
    /// Local steps run: one per iteration, two when an accelerated point is refused.
    local_steps: u32,
    /// The process's peak resident set (VmHWM) when the report is written, in bytes; null
    /// where /proc/self/status does not exist (not Linux).
    peak_memory_bytes: Option<u64>,
}

/// The peak resident set size of this process (VmHWM in /proc/self/status), in bytes.
fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let mut words = line["VmHWM:".len()..].split_whitespace();
    let value: u64 = words.next()?.parse().ok()?;
    match words.next() {
        Some("kB") => Some(value * 1024),
        _ => None,
    }
}

impl JsonReport {
    fn new(
        input: &Path,
        output: &Path,
        options: &SolverOptions,
        o: &Outcome,
        allow_overlap: bool,
    ) -> JsonReport {
        let t = &o.timings;
        JsonReport {
            weft_version: env!("CARGO_PKG_VERSION"),
            input: input.display().to_string(),
            output: output.display().to_string(),
            method: options.method,
            vertices: o.vertices,
            faces: o.faces,
            unreferenced_vertices: o.unreferenced,
            iterations: o.report.iterations,
            converged: o.report.converged,
            seconds: t.total,
            seconds_read: t.read,
            seconds_setup: t.setup,
            seconds_lscm: t.lscm,
            seconds_iterations: t.iterate,
            seconds_write: t.write,
            error_sum: o.error.error_sum,
            error_avg: o.error.error_avg,
            face_error_min: o.error.face_min,
            face_error_max: o.error.face_max,
            flipped: o.error.flipped,
            first_flipped_face: o.error.first_flipped,
            overlaps: o.error.overlaps,
            first_overlap: o.error.first_overlap,
            allow_overlap,
            injective_abandoned: o.report.injective_abandoned,
            max_shear_deg: o.error.max_shear_deg,
            grain: o.grain,
            lscm_error_avg: o.lscm_error.error_avg,
            lscm_flipped: o.lscm_error.flipped,
            objective: o.objective_last,
            objective_initial: o.objective_first,
            shear_limit_deg: options.shear_limit_deg,
            stop_rule: options.stop_rule,
            tolerance: options.tolerance,
            max_iterations: options.max_iterations,
            anderson_history: options.anderson_history,
            lbfgs_history: options.lbfgs_history,
            seconds_validate: o.phases.validate,
            seconds_factor: o.phases.factor,
            seconds_local: o.phases.local,
            seconds_global: o.phases.global,
            seconds_acceleration: o.phases.acceleration,
            local_steps: o.phases.local_steps,
            peak_memory_bytes: peak_memory_bytes(),
        }
    }
}
