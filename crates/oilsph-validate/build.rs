//! Embeds every shipped case (`cases/*.toml`) into the library, so that `oilsph validate`
//! works from any folder, and the expected quick metrics (`expected/quick/*.toml`): writes
//! `$OUT_DIR/shipped_cases.rs` with `SHIPPED_CASES: &[(stem, text)]` and
//! `$OUT_DIR/expected_quick.rs` with `EXPECTED_QUICK: &[(stem, text)]`, each text an
//! `include_str!` of the file.

use std::path::{Path, PathBuf};

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    embed(
        &manifest.join("../../cases"),
        "SHIPPED_CASES",
        "shipped_cases.rs",
        "shipped case",
    );
    embed(
        &manifest.join("expected/quick"),
        "EXPECTED_QUICK",
        "expected_quick.rs",
        "expected quick metrics file",
    );
}

/// Writes `$OUT_DIR/<file>` declaring `<name>: &[(stem, text)]` for every `*.toml` in `dir`,
/// sorted by stem.
fn embed(dir: &Path, name: &str, file: &str, what: &str) {
    // A directory: cargo reruns this script when any file in it is added, removed or changed.
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut found: Vec<(String, PathBuf)> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                .filter_map(|p| {
                    let stem = p.file_stem()?.to_str()?.to_string();
                    Some((stem, p.canonicalize().unwrap_or(p)))
                })
                .collect()
        })
        .unwrap_or_default();
    found.sort();
    let mut code = format!(
        "/// (stem, text) of every {what}.\npub(super) static {name}: &[(&str, &str)] = &[\n"
    );
    for (stem, path) in &found {
        code.push_str(&format!(
            "    ({stem:?}, include_str!({:?})),\n",
            path_str(path)
        ));
    }
    code.push_str("];\n");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("set by cargo")).join(file);
    std::fs::write(&out, code).unwrap_or_else(|e| panic!("write {file}: {e}"));
}

fn path_str(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}
