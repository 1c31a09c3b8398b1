//! `weft flatten --json` carries the per-phase times (validate, factor, local and global
//! steps) and the peak memory that `weft-bench --series` reads from its child processes,
//! consistent with the whole run.

use crate::cli_common::*;
use crate::temp_dir::TempDir;
use serde_json::Value;
use std::path::Path;

#[test]
fn flatten_json_has_the_phase_fields() {
    let dir = TempDir::new("json");
    let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/data/saddle.obj");
    let o = weft(
        dir.path(),
        &[
            "flatten",
            input.to_str().unwrap(),
            "-o",
            "out.obj",
            "--json",
            "--no-pattern",
            "-q",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_str(String::from_utf8_lossy(&o.stdout).trim()).unwrap();
    let num = |k: &str| {
        v[k].as_f64()
            .unwrap_or_else(|| panic!("{k} is not a number: {v}"))
    };
    for k in [
        "seconds_validate",
        "seconds_factor",
        "seconds_local",
        "seconds_global",
    ] {
        assert!(num(k) >= 0.0, "{k}");
    }
    // The local and global steps happen inside the iterations; the factorisation runs
    // beside LSCM on the first start (or on the first iteration), all inside the whole run.
    assert!(num("seconds_local") + num("seconds_global") <= num("seconds_iterations") + 1e-6);
    assert!(num("seconds_factor") <= num("seconds_lscm") + num("seconds_iterations") + 1e-6);
    assert!(num("seconds_iterations") <= num("seconds"));
    assert!(num("seconds_validate") <= num("seconds_setup") + 1e-6);
    let steps = num("local_steps");
    assert!(steps >= num("iterations"), "local_steps {steps}");
    if cfg!(target_os = "linux") {
        assert!(num("peak_memory_bytes") > 1e6, "{v}");
    } else {
        assert!(v["peak_memory_bytes"].is_null());
    }
}
