//! Every validation's quick run against its `expected/quick/NAME.toml`. The quick runs of
//! `dam_break`, `still_water`, `kelvin_helmholtz`, `floating_box_piston` and
//! `floating_box_flap` are checked for drift by the command-line tests on every
//! `cargo test`; this test runs all of them (about an hour and a half on a 2-core machine), so it is
//! left out of the default run:
//!
//! ```sh
//! cargo test --release -p oilsph-validate --test expected_quick -- --ignored
//! ```

use oilsph_validate::{registry, run_entry, Context};

#[test]
#[ignore = "runs every quick validation (about an hour and a half): run it with -- --ignored"]
fn every_quick_validation_keeps_its_expected_metrics() {
    let root = std::env::temp_dir().join(format!("oilsph-expected-{}", std::process::id()));
    let mut moved = Vec::new();
    for entry in registry() {
        let dir = root.join(entry.name);
        std::fs::create_dir_all(&dir).unwrap();
        let ctx = Context::quiet(&dir, None, true);
        match run_entry(&entry, &ctx) {
            Ok(f) => {
                assert!(f.compared, "{}", entry.name);
                for d in &f.drift {
                    moved.push(format!("{}: {d}", entry.name));
                }
            }
            Err(e) => moved.push(format!("{}: did not finish: {e}", entry.name)),
        }
    }
    let _ = std::fs::remove_dir_all(&root);
    assert!(moved.is_empty(), "drift:\n{}", moved.join("\n"));
}
