//! Helpers shared by the integration tests.
#![allow(dead_code)]

use oilsph_core::Simulation;
use oilsph_io::case_file;
use std::path::PathBuf;

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A shipped case file.
pub fn case_path(name: &str) -> PathBuf {
    root().join("cases").join(format!("{name}.toml"))
}

/// A simulation of a shipped case with overrides.
pub fn simulation(name: &str, overrides: &[&str]) -> Simulation {
    let ov: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    case_file::load(&case_path(name), &ov)
        .expect("case loads")
        .simulation()
        .expect("case validates")
}

/// A fresh scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The oilsph binary.
pub fn oilsph() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_oilsph"))
}

/// Fails unless the `metrics.json` of a default quick validation (`json`) was compared with
/// the expected quick metrics and nothing moved; `output` is shown on failure.
#[allow(dead_code)]
pub fn assert_no_drift(json: &serde_json::Value, output: &str) {
    assert_eq!(
        json["compared_with_expected"], true,
        "not compared with the expected quick metrics (crates/oilsph-validate/expected/quick/)\n{output}"
    );
    let drift = json["drift"].as_array().expect("a drift list");
    assert!(
        drift.is_empty(),
        "the quick metrics of `{}` moved from crates/oilsph-validate/expected/quick/: {}\n{output}",
        json["name"].as_str().unwrap_or("?"),
        serde_json::to_string_pretty(drift).unwrap_or_default()
    );
}
