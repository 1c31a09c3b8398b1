//! `weft isolines`: the u/v isolines (or the Chebyshev net) of a flattened OBJ as OBJ `l` lines.

use crate::output::{self, Out};
use crate::Failure;
use clap::Args;
use std::path::PathBuf;
use weft::isolines::{self, Axis};

#[derive(Args, Debug)]
pub struct IsolinesArgs {
    /// Flattened OBJ (as written by `weft flatten`: v = 3D, vt = uv)
    pub input: PathBuf,
    /// Spacing h of the levels u = k·h + offset and v = k·h + offset, in uv units
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub spacing: f64,
    /// Offset of the levels (the same for u and v unless --offset-v is given)
    #[arg(
        long,
        value_name = "C",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub offset: f64,
    /// Offset of the v levels [default: --offset]
    #[arg(long, value_name = "C", allow_negative_numbers = true)]
    pub offset_v: Option<f64>,
    /// Output OBJ: v = points, one `l` line per isoline (groups `g u`, `g v`); `-` = stdout
    #[arg(short, long, value_name = "OUT.obj", default_value = "net.obj")]
    pub output: PathBuf,
    /// Write even when -o names the input file (which is then replaced)
    #[arg(long)]
    pub force: bool,
    /// Write the net instead: v = nodes where u = i·h and v = j·h, `l a b` = neighbours
    #[arg(long)]
    pub net: bool,
    /// Write the points in uv (u, v, 0) instead of 3D
    #[arg(long)]
    pub uv: bool,
    /// No summary on stderr
    #[arg(short, long)]
    pub quiet: bool,
}

pub fn run(args: &IsolinesArgs) -> Result<u8, Failure> {
    let out = Out {
        option: "-o",
        path: &args.output,
    };
    output::check(&[&args.input], &[out], None, args.force)?;
    let (mesh, uv) = crate::export::load_flat(&args.input)?;
    let offset_v = args.offset_v.unwrap_or(args.offset);
    let weft_err = |e: weft::Error| Failure::from_weft(&e);
    let (text, summary) = if args.net {
        let net =
            isolines::net(&mesh, &uv, args.spacing, args.offset, offset_v).map_err(weft_err)?;
        let summary = format!("{} nodes, {} edges", net.xyz.len(), net.edges.len());
        (isolines::net_obj(&net, args.uv), summary)
    } else {
        let mut lines =
            isolines::isolines(&mesh, &uv, Axis::U, args.spacing, args.offset).map_err(weft_err)?;
        let nu = lines.len();
        lines.extend(
            isolines::isolines(&mesh, &uv, Axis::V, args.spacing, offset_v).map_err(weft_err)?,
        );
        let closed = lines.iter().filter(|l| l.closed).count();
        let summary = format!(
            "{nu} u-isolines, {} v-isolines ({closed} closed)",
            lines.len() - nu
        );
        (isolines::isolines_obj(&lines, args.uv), summary)
    };
    output::write_text(&args.output, "the isolines", &text)?;
    if !args.quiet {
        eprintln!(
            "weft: {} -> {}: {summary}, spacing {}",
            args.input.display(),
            args.output.display(),
            args.spacing
        );
    }
    Ok(0)
}
