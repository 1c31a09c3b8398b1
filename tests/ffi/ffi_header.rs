//! The checked-in C header is exactly what build.rs generates from src/ffi/, is plain ASCII,
//! carries the crate's version, and compiles alone and twice-included as C99 and C++17 with
//! -Wall -Wextra -Werror -pedantic (when a C/C++ compiler is installed).

use std::path::{Path, PathBuf};
use std::process::Command;

const GENERATED: &str = include_str!(concat!(env!("OUT_DIR"), "/weft.h"));

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn cargo_toml_version() -> String {
    let text = std::fs::read_to_string(repo().join("Cargo.toml")).unwrap();
    let package = text.split("[package]").nth(1).expect("a [package] table");
    let line = package
        .lines()
        .find(|l| l.trim_start().starts_with("version"))
        .expect("a version line");
    line.split('"')
        .nth(1)
        .expect("a quoted version")
        .to_string()
}

#[test]
fn checked_in_header_matches_the_generated_one() {
    let path = repo().join("include/weft.h");
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        checked_in == GENERATED,
        "include/weft.h differs from the header cbindgen generates from src/ffi/.\n\
         Regenerate it with:  WEFT_UPDATE_HEADER=1 cargo build   (then commit include/weft.h)"
    );
}

#[test]
fn header_is_ascii_and_documents_every_declaration() {
    assert!(
        GENERATED.is_ascii(),
        "weft.h must be plain ASCII (some compilers choke otherwise)"
    );
    // Every function declaration and typedef is preceded by a doc comment.
    let lines: Vec<&str> = GENERATED.lines().collect();
    for (i, line) in lines.iter().enumerate() {
        let decl = line.starts_with("typedef ")
            || line.starts_with("#define WEFT_VERSION")
            || (line.contains('(')
                && line.starts_with(|c: char| c.is_ascii_alphabetic())
                && !line.starts_with("extern"));
        if decl {
            assert!(
                i > 0 && lines[i - 1].trim_end().ends_with("*/"),
                "undocumented: {line}"
            );
        }
    }
    for needle in [
        "Thread safety",
        "one handle is never used by two threads at once",
        "Distinct handles",
    ] {
        assert!(GENERATED.contains(needle), "header lacks `{needle}`");
    }
}

#[test]
fn version_macros_and_weft_version_match_cargo_toml() {
    let version = cargo_toml_version();
    let parts: Vec<&str> = version.split(['.', '-', '+']).take(3).collect();
    for (name, value) in ["MAJOR", "MINOR", "PATCH"].iter().zip(&parts) {
        let line = format!("#define WEFT_VERSION_{name} {value}\n");
        assert!(GENERATED.contains(&line), "header lacks `{}`", line.trim());
    }
    let from_c = unsafe { std::ffi::CStr::from_ptr(weft::ffi::weft_version()) };
    assert_eq!(from_c.to_str().unwrap(), version);
}

fn compiles(compiler: &str, args: &[&str], source: &Path) -> Option<bool> {
    let include = repo().join("include");
    let output = Command::new(compiler)
        .args(args)
        .arg("-Wall")
        .arg("-Wextra")
        .arg("-Werror")
        .arg("-pedantic")
        .arg("-fsyntax-only")
        .arg("-I")
        .arg(&include)
        .arg(source)
        .output()
        .ok()?;
    if !output.status.success() {
        eprintln!(
            "{compiler} {args:?}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    Some(output.status.success())
}

#[test]
fn header_compiles_alone_and_twice_as_c99_and_cxx17() {
    let dir = std::env::temp_dir().join(format!("weft-header-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let once = "#include \"weft.h\"\nint main(void) { return WEFT_OK; }\n";
    let twice = "#include \"weft.h\"\n#include \"weft.h\"\nint main(void) { return (int)WEFT_METHOD_CHEBYSHEV; }\n";
    let mut checked = 0;
    for (name, text) in [("once", once), ("twice", twice)] {
        let c = dir.join(format!("{name}.c"));
        let cpp = dir.join(format!("{name}.cpp"));
        std::fs::write(&c, text).unwrap();
        std::fs::write(&cpp, text).unwrap();
        for (compiler, args, file) in [
            ("cc", ["-x", "c", "-std=c99"], &c),
            ("c++", ["-x", "c++", "-std=c++17"], &cpp),
        ] {
            match compiles(compiler, &args, file) {
                Some(ok) => {
                    assert!(ok, "{compiler} {args:?} rejects weft.h ({name})");
                    checked += 1;
                }
                None => eprintln!("skipping: no `{compiler}` found"),
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    if std::env::var_os("CI").is_some() {
        assert_eq!(checked, 4, "CI must have cc and c++");
    }
}
