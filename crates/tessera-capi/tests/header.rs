//! The committed C header must equal a fresh cbindgen generation.
//! Regenerate with `TSR_UPDATE_HEADER=1 cargo test -p tessera-capi --test header` (or ./scripts/gen-header).

use std::path::{Path, PathBuf};

/// The committed header, at the workspace root.
fn header_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../include/tessera.h")
}

#[test]
fn committed_header_is_fresh() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_crate(root)
        .with_config(config)
        .generate()
        .expect("cbindgen failed to generate the header");
    let mut fresh = Vec::new();
    bindings.write(&mut fresh);
    let path = header_path();
    if std::env::var_os("TSR_UPDATE_HEADER").is_some() {
        std::fs::write(&path, &fresh).expect("write include/tessera.h");
        return;
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "include/tessera.h is stale: run ./scripts/gen-header and commit the result"
    );
}

/// The header compiles as C11 and as C++17 without warnings (catches name
/// clashes between typedefs and functions, which cbindgen does not).
#[test]
fn header_compiles_as_c_and_cpp() {
    let header = header_path();
    for (compiler, lang, std) in [("cc", "c", "-std=c11"), ("c++", "c++", "-std=c++17")] {
        let out = std::process::Command::new(compiler)
            .args([
                "-fsyntax-only",
                "-Wall",
                "-Wextra",
                "-Werror",
                std,
                "-x",
                lang,
            ])
            .arg(&header)
            .output();
        let Ok(out) = out else {
            eprintln!("skipped: no {compiler} on this machine");
            continue;
        };
        assert!(
            out.status.success(),
            "{compiler} rejects include/tessera.h:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// Every macro the header defines carries the library's prefix, so including
/// it cannot clash with a host's names (e.g. an `OUTSIDE` enumerator).
#[test]
fn every_macro_is_prefixed() {
    let header = std::fs::read_to_string(header_path()).expect("include/tessera.h");
    let bad: Vec<&str> = header
        .lines()
        .filter_map(|l| l.strip_prefix("#define "))
        .map(|l| l.split_whitespace().next().unwrap_or(""))
        .filter(|name| !name.starts_with("TSR_") && *name != "TESSERA_H")
        .collect();
    assert!(
        bad.is_empty(),
        "unprefixed macros in include/tessera.h: {bad:?}"
    );
}
