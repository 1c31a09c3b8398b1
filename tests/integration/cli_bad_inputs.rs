//! The `weft` binary: every bad file of the catalogue (tests/support/robustness_common.rs)
//! gives exit status 2 with one `weft: error:` message naming the element at fault (for
//! both `flatten` and `check`), no panic text, no output file; invalid options are exit 2
//! naming the option.

use crate::cli_common::{flatten_quietly, printed as text, weft};
use crate::robustness_common::*;
use std::process::Output;

fn no_panic_text(o: &Output) -> bool {
    let all = text(o);
    !["panicked", "RUST_BACKTRACE", "stack backtrace", "thread '"]
        .iter()
        .any(|b| all.contains(b))
}

#[test]
fn every_bad_file_exits_2_naming_the_element_for_flatten_and_check() {
    let dir = TempDir::new("cli");
    let mut failures = Vec::new();
    for case in file_cases() {
        let input = dir.write(case.file, &case.bytes);
        let out = dir.path().join("out.obj");
        let _ = std::fs::remove_file(&out);
        let flat = flatten_quietly(dir.path(), &input, &out);
        let stderr = String::from_utf8_lossy(&flat.stderr).into_owned();
        let missing: Vec<&&str> = case
            .needles
            .iter()
            .filter(|n| !stderr.contains(**n))
            .collect();
        if flat.status.code() != Some(2)
            || !missing.is_empty()
            || !stderr.starts_with("weft: error:")
        {
            failures.push(format!(
                "flatten {}: exit {:?}, missing {missing:?} in {stderr:?}",
                case.name,
                flat.status.code()
            ));
        }
        if !no_panic_text(&flat) || out.exists() {
            failures.push(format!(
                "flatten {}: panic text or output written: {}",
                case.name,
                text(&flat)
            ));
        }
        let check = weft(dir.path(), &["check", input.to_str().unwrap()]);
        let all = text(&check);
        let missing: Vec<&&str> = case.needles.iter().filter(|n| !all.contains(**n)).collect();
        if check.status.code() != Some(2) || !missing.is_empty() || !no_panic_text(&check) {
            failures.push(format!(
                "check {}: exit {:?}, missing {missing:?} in {all:?}",
                case.name,
                check.status.code()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} failure(s):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn invalid_options_exit_2_naming_the_option() {
    let dir = TempDir::new("cli-opts");
    let (p, t) = grid3();
    let input = dir.write("ok.obj", obj(&p, &t).as_bytes());
    let input = input.to_str().unwrap();
    let cases: [(&[&str], &str); 7] = [
        (&["--tol", "-1"], "tolerance"),
        (&["--tol", "nan"], "tolerance"),
        (&["--shear-limit", "nan"], "shear"),
        (&["--shear-limit", "-3"], "shear"),
        (&["--shear-limit", "95"], "shear"),
        (&["--max-iters", "0"], "max_iterations"),
        (&["--energy-tol", "-0.5"], "energy"),
    ];
    let mut failures = Vec::new();
    for (args, needle) in cases {
        let mut all = vec!["flatten", input, "-q", "-o", "never.obj"];
        all.extend_from_slice(args);
        let o = weft(dir.path(), &all);
        let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
        if o.status.code() != Some(2) || !stderr.contains(needle) || !no_panic_text(&o) {
            failures.push(format!("{args:?}: exit {:?}: {stderr:?}", o.status.code()));
        }
        if dir.path().join("never.obj").exists() {
            failures.push(format!("{args:?}: wrote the output"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn unreferenced_vertices_are_accepted_and_written_at_uv_zero() {
    let dir = TempDir::new("cli-unref");
    let (mut p, t) = curved_grid();
    p.push([50.0, 50.0, 50.0]);
    let input = dir.write("unref.obj", obj(&p, &t).as_bytes());
    let o = weft(
        dir.path(),
        &["flatten", input.to_str().unwrap(), "-o", "out.obj", "-q"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let written = std::fs::read_to_string(dir.path().join("out.obj")).unwrap();
    let vts: Vec<&str> = written.lines().filter(|l| l.starts_with("vt ")).collect();
    assert_eq!(vts.len(), p.len());
    let last: Vec<f64> = vts[p.len() - 1]
        .split_whitespace()
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(last, vec![0.0, 0.0]);
    let check = weft(dir.path(), &["check", input.to_str().unwrap()]);
    assert_eq!(check.status.code(), Some(0));
    assert!(
        text(&check).contains("unreferenced") && text(&check).contains("42"),
        "{}",
        text(&check)
    );
}
