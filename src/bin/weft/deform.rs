//! `weft deform`: Chebyshev deformation of a flattened OBJ (v = 3D positions, vt = the uv
//! that defines the yarns, per corner: seams cut open only in uv stay welded) with handles
//! read from a text file; writes OBJ with the deformed v and the same vt.

use crate::output::{self, Out};
use crate::Failure;
use clap::Args;
use std::path::{Path, PathBuf};
use weft::io::obj::{read_obj_corner_uv, write_obj_corner_uv, write_obj_corner_uv_to_writer};
use weft::{Deformer, DeformerOptions};

#[derive(Args, Debug)]
#[command(
    after_help = "HANDLES file: one handle per line, `vertex x y z`, where vertex is the \
    0-based index of a `v` line of FLAT.obj (the first `v` is 0) and x y z its target \
    position; blank lines and lines starting with # are ignored.\n\n\
    Example: weft deform flattened.obj --handles handles.txt --gravity 0,-9.81,0 --iters 500 \
    -o draped.obj"
)]
pub struct DeformArgs {
    /// Flattened OBJ: v = 3D positions, vt = uv (every face corner needs v/vt)
    #[arg(value_name = "FLAT.obj")]
    pub input: PathBuf,
    /// Handles: lines `vertex x y z` (vertex 0-based)
    #[arg(long, value_name = "handles.txt")]
    pub handles: PathBuf,
    /// Gravity acceleration X,Y,Z (quasi-static unless --time-step is set)
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub gravity: Option<[f64; 3]>,
    /// Most iterations
    #[arg(long, value_name = "N", default_value_t = DeformerOptions::default().max_iterations)]
    pub iters: u32,
    /// Output OBJ: v = deformed positions, vt and faces as in the input; `-` = stdout
    #[arg(short, long, value_name = "OUT.obj", default_value = "deformed.obj")]
    pub output: PathBuf,
    /// Write even when -o names the input file (which is then replaced)
    #[arg(long)]
    pub force: bool,
    /// Stop when no vertex moves more than T × √(uv area) in an iteration (0 = run all)
    #[arg(long, value_name = "T", default_value_t = DeformerOptions::default().tolerance)]
    pub tol: f64,
    /// Shear regulariser weight (0 = off)
    #[arg(long, value_name = "W", default_value_t = 0.0)]
    pub shear_weight: f64,
    /// Bending (bi-Laplacian) weight in uv length² (0 = off)
    #[arg(long, value_name = "W", default_value_t = 0.0)]
    pub bending_weight: f64,
    /// Mass per unit uv area relative to unit stretch stiffness
    #[arg(long, value_name = "RHO", default_value_t = DeformerOptions::default().density)]
    pub density: f64,
    /// Implicit-dynamics time step (0 = quasi-static)
    #[arg(long, value_name = "H", default_value_t = 0.0)]
    pub time_step: f64,
}

fn parse_vec3(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!(
            "expected X,Y,Z (three comma-separated numbers), got '{s}'"
        ));
    }
    let mut v = [0.0; 3];
    for (out, p) in v.iter_mut().zip(parts) {
        let value: f64 = p
            .trim()
            .parse()
            .map_err(|_| format!("'{p}' is not a number"))?;
        *out = value;
        if !value.is_finite() {
            return Err(format!("'{p}' is not finite"));
        }
    }
    Ok(v)
}

/// Reads `vertex x y z` lines.
pub fn read_handles(path: &Path) -> Result<Vec<(u32, [f64; 3])>, Failure> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::input(format!("cannot read {}: {e}", path.display())))?;
    weft::deform::parse_handles(&text)
        .map_err(|e| Failure::input(format!("{}: {}", path.display(), e.message)))
}

pub fn run(args: &DeformArgs) -> Result<u8, Failure> {
    let out = Out {
        option: "-o",
        path: &args.output,
    };
    output::check(&[&args.input, &args.handles], &[out], None, args.force)?;
    let (mesh, uv) = read_obj_corner_uv(&args.input).map_err(|e| Failure::from_weft(&e))?;
    let handles = read_handles(&args.handles)?;
    let options = DeformerOptions {
        gravity: args.gravity.unwrap_or([0.0; 3]),
        max_iterations: args.iters,
        tolerance: args.tol,
        shear_weight: args.shear_weight,
        bending_weight: args.bending_weight,
        density: args.density,
        time_step: args.time_step,
        ..DeformerOptions::default()
    };
    let mut d = Deformer::with_corner_uv(&mesh, &uv.corner_uv(), &options)
        .map_err(|e| Failure::from_weft(&e))?;
    d.set_handles(&handles)
        .map_err(|e| Failure::from_weft(&e))?;
    let report = d.deform().map_err(|e| Failure::from_weft(&e))?;
    output::emit(
        &args.output,
        "the OBJ",
        |p| write_obj_corner_uv(p, &mesh, d.positions(), &uv),
        |mut w| write_obj_corner_uv_to_writer(&mut w, &mesh, d.positions(), &uv),
    )?;
    let shear = d.shear_angles_deg();
    let max_shear = shear.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "weft deform: {} vertices, {} faces, {} handles; {} iterations ({}), last change \
         {:.2e}; mean yarn stretch error {:.3e}, max shear {:.1}°; wrote {} in {:.3} s",
        mesh.vertex_count(),
        mesh.triangle_count(),
        handles.len(),
        report.iterations,
        if report.converged {
            "converged"
        } else {
            "iteration limit"
        },
        report.change,
        d.mean_stretch_error(),
        max_shear,
        args.output.display(),
        report.seconds
    );
    Ok(0)
}
