//! The committed C header must equal a fresh cbindgen generation.
//! Regenerate with `TSR_UPDATE_HEADER=1 cargo test --test header` (or ./scripts/gen-header).

use std::path::Path;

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
    let path = root.join("include/tessera.h");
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
