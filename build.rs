//! Generates the C header from src/ffi/ with cbindgen (pinned in Cargo.toml) into
//! `$OUT_DIR/weft.h`; `WEFT_UPDATE_HEADER=1 cargo build` also writes `include/weft.h`
//! (tests/ffi/ffi_header.rs fails while the checked-in header differs from the generated one).
//! On Linux the shared library gets the soname `libweft.so.MAJOR.MINOR` (0.x) or
//! `libweft.so.MAJOR` (from 1.0): the ABI policy of the header. A program linked against the
//! cargo build (`-L target/release -lweft`) asks for that name at run time, so a symlink of
//! that name to `libweft.so` is left beside the library (in `target/<profile>/` and its
//! `deps/`); cargo's own artifacts are not touched.

use std::env;
use std::path::{Path, PathBuf};

fn main() {
    println!("cargo:rerun-if-changed=src/ffi");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=WEFT_UPDATE_HEADER");

    let crate_dir = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let out_dir = PathBuf::from(env::var("OUT_DIR").expect("set by cargo"));
    let major = env::var("CARGO_PKG_VERSION_MAJOR").expect("set by cargo");
    let minor = env::var("CARGO_PKG_VERSION_MINOR").expect("set by cargo");
    let patch = env::var("CARGO_PKG_VERSION_PATCH").expect("set by cargo");

    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml"))
        .expect("cbindgen.toml is readable and valid");
    let version_macros = format!(
        "\n/** Major version of this header (the library's is in weft_version()). */\n\
         #define WEFT_VERSION_MAJOR {major}\n\
         /** Minor version of this header. */\n\
         #define WEFT_VERSION_MINOR {minor}\n\
         /** Patch version of this header. */\n\
         #define WEFT_VERSION_PATCH {patch}\n"
    );
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(crate_dir.join("src/ffi/mod.rs"))
        .with_after_include(version_macros)
        .generate()
        .expect("cbindgen generates the header from src/ffi");
    bindings.write_to_file(out_dir.join("weft.h"));
    if env::var("WEFT_UPDATE_HEADER").is_ok_and(|v| !v.is_empty() && v != "0") {
        bindings.write_to_file(crate_dir.join("include/weft.h"));
    }

    if env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        let soname = if major == "0" {
            format!("libweft.so.{major}.{minor}")
        } else {
            format!("libweft.so.{major}")
        };
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,{soname}");
        soname_links(&out_dir, &soname);
    }
    if env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("macos") {
        // Programs record the install name; @rpath lets them find the dylib wherever the
        // package is installed (CMake gives its programs the matching rpath).
        println!("cargo:rustc-cdylib-link-arg=-Wl,-install_name,@rpath/libweft.dylib");
    }
}

/// Links `soname -> libweft.so` in the profile directory (`OUT_DIR` is
/// `<profile>/build/weft-<hash>/out`) and its `deps/`, where cargo puts the library. The link
/// is made before the library is linked and dangles until then. An existing file or link of
/// that name is left alone; a failure is a warning, never a failed build.
fn soname_links(out_dir: &Path, soname: &str) {
    let Some(profile) = out_dir
        .ancestors()
        .nth(3)
        .filter(|_| out_dir.ancestors().nth(2).and_then(Path::file_name) == Some("build".as_ref()))
    else {
        println!("cargo:warning=unexpected OUT_DIR layout, no {soname} link made");
        return;
    };
    for dir in [profile.to_path_buf(), profile.join("deps")] {
        let link = dir.join(soname);
        if !dir.is_dir() || link.symlink_metadata().is_ok() {
            continue;
        }
        #[cfg(unix)]
        if let Err(e) = std::os::unix::fs::symlink("libweft.so", &link) {
            println!(
                "cargo:warning=cannot link {} to libweft.so: {e}",
                link.display()
            );
        }
    }
}
