//! Malformed case files and the errors they must give.
//!
//! Each row is a whole case file as an inline string, optional `--set` overrides, the stage
//! that must reject it (TOML parsing, overrides and deserialisation in
//! [`oilsph_io::case_file::parse`], or validation in [`LoadedCase::simulation`]) and the
//! fragments the error message must contain: the key path and a word of the message.
//! Every error must in addition name the file (`bad.toml`) and say how to fix it (`fix`),
//! as `docs/case-format.md` promises.
//!
//! Every row is its own `#[test]` (named after the row), so a failing row does not hide the
//! others. The positive controls at the end load valid cases, so that a broken parser
//! cannot pass for a correct rejection.

use oilsph_core::integrate::Scheme;
use oilsph_core::particles::Kind;
use oilsph_io::case_file::{parse, CaseFileError, LoadedCase};
use std::path::Path;

/// The file name every error must contain.
const FILE: &str = "bad.toml";

/// Which stage must reject the case.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Stage {
    /// `case_file::parse`: TOML syntax, `--set` overrides, unknown/missing keys, types.
    Parse,
    /// `LoadedCase::simulation`: values that are well typed but cannot be run.
    Validate,
}

/// One malformed case.
struct Row {
    /// The case file.
    text: &'static str,
    /// `--set` overrides, as `KEY=VALUE` strings.
    overrides: &'static [&'static str],
    /// The stage that must reject it.
    stage: Stage,
    /// Fragments the error message must contain (besides the file name and "fix").
    expect: &'static [&'static str],
}

/// A valid minimal case: one water box in a tank of three walls. The malformed rows are
/// small edits of it, so that each is wrong in exactly one way.
const VALID: &str = r#"
name = "minimal"

[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[[walls]]
points = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]

[time]
end = 0.1
"#;

/// A valid wave flume (a paddle wall, a bed with an end wall, still water 0.4 m deep) with
/// the given TOML appended; the flume rows below are this plus one wrong section.
macro_rules! flume {
    ($extra:literal) => {
        concat!(
            r#"
name = "flume"

[domain]
min = [-0.6, -0.3]
max = [4.3, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [4.0, 0.4]

[[walls]]
points = [[0.0, 0.0], [0.0, 0.8]]
layers = 2

[[walls]]
points = [[-0.4, 0.0], [4.0, 0.0], [4.0, 0.8]]
layers = 2

[time]
end = 0.1
"#,
            $extra
        )
    };
}

/// A valid two-phase case: oil over water, with an interface table. The two-phase rows
/// edit it through overrides.
const TWO_PHASE: &str = r#"
name = "two_phase"

[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[phases]]
name = "oil"
rho0 = 850.0

[[interfaces]]
phases = ["water", "oil"]
chi = 0.05
surface_tension = 0.03

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[[fluid]]
shape = "rectangle"
phase = "oil"
min = [0.0, 0.5]
max = [1.0, 0.7]

[[walls]]
points = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]

[time]
end = 0.1
"#;

/// A valid case with a body (a disc in the water) and a monitor line; the body rows edit
/// it through overrides.
const BODY: &str = r#"
name = "body"

[domain]
min = [-0.2, -0.2]
max = [1.2, 1.2]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.6]

[[walls]]
points = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]

[[bodies]]
name = "disc"
shape = "circle"
center = [0.5, 0.3]
radius = 0.1

[[bodies]]
name = "boom"
shape = "boom"
position = [0.25]
float_radius = 0.1
skirt_length = 0.2
skirt_thickness = 0.05

[[monitors]]
name = "line"
kind = "line"
x = 0.5

[time]
end = 0.1
"#;

/// A valid channel periodic in x (20 × 10 water particles over a bed, a disc in the water);
/// the periodic rows edit it through overrides.
const PERIODIC: &str = r#"
name = "channel"

[domain]
min = [0.0, -0.2]
max = [1.0, 1.2]
periodic = ["x"]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[[walls]]
points = [[0.0, 0.0], [1.0, 0.0]]

[[bodies]]
name = "disc"
shape = "circle"
center = [0.5, 0.25]
radius = 0.1

[time]
end = 0.1
"#;

/// The valid minimal case (VALID) with the given TOML appended: a `[[bodies]]` or
/// `[[monitors]]` table.
macro_rules! with {
    ($extra:literal) => {
        concat!(
            r#"
[domain]
min = [-0.2, -0.2]
max = [1.2, 1.2]
[resolution]
dx = 0.05
[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0
[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.6]
[[walls]]
points = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
[time]
end = 0.1
"#,
            $extra
        )
    };
}

/// Runs a row: the error must come from the expected stage and contain every fragment,
/// the file name and "fix".
fn check_row(name: &str, row: &Row) {
    let overrides: Vec<String> = row.overrides.iter().map(|s| s.to_string()).collect();
    let parsed = parse(row.text, Path::new(FILE), &overrides);
    let message = match (parsed, row.stage) {
        (Err(e), Stage::Parse) => e.to_string(),
        (Err(e), Stage::Validate) => panic!(
            "row `{name}`: expected the case to parse and fail validation, but parsing failed:\n{e}"
        ),
        (Ok(case), stage) => match (case.simulation(), stage) {
            (Err(e), Stage::Validate) => e.to_string(),
            (Err(e), Stage::Parse) => panic!(
                "row `{name}`: expected parsing to fail, but it passed and validation failed:\n{e}"
            ),
            (Ok(_), _) => panic!("row `{name}`: the malformed case was accepted"),
        },
    };
    let missing: Vec<&str> = row
        .expect
        .iter()
        .copied()
        .chain([FILE, "fix"])
        .filter(|frag| !message.contains(frag))
        .collect();
    assert!(
        missing.is_empty(),
        "row `{name}`: the error message\n---\n{message}\n---\nlacks {missing:?}"
    );
}

/// Declares the table: `all_rows()` lists every row, and `row::<name>` tests each one.
macro_rules! rows {
    ($($name:ident: $row:expr,)*) => {
        fn all_rows() -> Vec<(&'static str, Row)> {
            vec![$((stringify!($name), $row)),*]
        }

        mod row {
            use super::*;
            $(
                #[test]
                fn $name() {
                    check_row(stringify!($name), &$row);
                }
            )*
        }
    };
}

rows! {
    // ---- TOML itself
    toml_syntax_error: Row {
        text: r#"
[domain
min = [-0.1, -0.1]
max = [1.1, 1.1]
"#,
        overrides: &[],
        stage: Stage::Parse,
        expect: &["TOML syntax error", "line 2"],
    },

    // ---- keys: unknown, missing, wrong type, unknown variant
    unknown_key_top_level: Row {
        text: r#"
name = "minimal"
titel = "a misspelt key"

[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Parse,
        expect: &["titel: unknown field `titel`", "expected one of `name`"],
    },

    unknown_key_in_table: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[physics]
artifical_viscosity = 0.05

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Parse,
        expect: &["physics", "unknown field", "artifical_viscosity"],
    },

    unknown_key_in_region: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]
radius = 0.3

[time]
end = 0.1
"#,
        overrides: &[],
        // `radius` is a region key, but not one a rectangle uses: refused by validation with
        // the full key path.
        stage: Stage::Validate,
        expect: &["fluid[0].radius", "not used by shape \"rectangle\""],
    },

    missing_resolution_dx: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
h_factor = 1.3

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Parse,
        expect: &["resolution", "missing field", "`dx`"],
    },

    missing_time_end: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
cfl = 0.2
"#,
        overrides: &[],
        stage: Stage::Parse,
        expect: &["time", "missing field", "`end`"],
    },

    missing_time_table: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]
"#,
        overrides: &[],
        stage: Stage::Parse,
        expect: &["(top level)", "missing field", "`time`"],
    },

    string_for_number: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = "1000"
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Parse,
        expect: &["phases[0].rho0", "expected a number", "got \"1000\""],
    },

    // A wrong type inside a [[fluid]] region. Regions are an internally tagged enum
    // (`shape = ...`), buffered by serde before the variant is known, so the key-path
    // tracking stops at `fluid[0]` and the message ("invalid type: string \"big\", expected
    // f64") names no key at all. The user must be told which key is wrong: this row
    // documents that expectation and FAILS until case_file.rs names the key.
    string_for_number_in_region: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "circle"
phase = "water"
center = [0.5, 0.5]
radius = "big"

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Parse,
        expect: &["fluid[0].radius", "expected a number", "got \"big\""],
    },

    wrong_length_coordinates: Row {
        text: r#"
[domain]
min = [-0.1, -0.1, 0.0]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Parse,
        expect: &["domain.min", "too many values", "got [-0.1, -0.1, 0.0]"],
    },

    unknown_integrator: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
integrator = "runge_kutta"
"#,
        overrides: &[],
        stage: Stage::Parse,
        expect: &["time.integrator", "unknown variant", "runge_kutta", "predictor_corrector"],
    },

    unknown_shape: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "square"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Parse,
        expect: &["fluid[0]", "unknown variant", "square", "rectangle"],
    },

    // ---- [resolution]
    h_factor_out_of_range: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05
h_factor = 10.0

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["resolution.h_factor", "between 1 and 4"],
    },

    h_factor_and_smoothing: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05
h_factor = 1.3
smoothing = "paper"

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["resolution.h_factor", "both"],
    },

    // ---- [[phases]]
    rho0_negative: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = -1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["phases[0].rho0", "positive", "-1000"],
    },

    rho0_zero: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 0.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["phases[0].rho0", "positive"],
    },

    c0_and_b_both: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0
b = 57142.9

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["phases[0].c0", "both c0 and b"],
    },

    c0_and_b_neither: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["phases[0].c0", "no phase gives c0 or b"],
    },

    duplicate_phase_names: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[phases]]
name = "water"
rho0 = 900.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["phases[1].name", "used twice", "water"],
    },

    // ---- [[fluid]]
    unknown_phase_in_region: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "oil"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["fluid[0].phase", "unknown phase", "oil", "water"],
    },

    region_outside_domain: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [2.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["fluid[0]", "outside the domain"],
    },

    no_fluid_region: Row {
        text: r#"
fluid = []

[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["fluid", "no fluid region"],
    },

    fluid_key_missing: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Parse,
        expect: &["(top level)", "missing field", "`fluid`"],
    },

    // dx = 0.5 puts lattice points at 0.25, 0.75, ...: none falls in [0.3, 0.45).
    region_holds_no_particle: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.5

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.3, 0.3]
max = [0.45, 0.45]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["fluid[0]", "holds no particle"],
    },

    region_hidden_by_later_region: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[phases]]
name = "oil"
rho0 = 900.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "oil"
min = [0.2, 0.2]
max = [0.4, 0.4]

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["fluid[0]", "holds no particle"],
    },

    // ---- [[walls]]
    wall_with_one_point: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[[walls]]
points = [[0.0, 0.0]]

[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["walls[0].points", "at least 2"],
    },

    // ---- [time]
    cfl_out_of_range: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0

[[fluid]]
shape = "rectangle"
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[time]
end = 0.1
cfl = 1.5
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["time.cfl", "(0, 1]", "1.5"],
    },

    // ---- [wavemaker], [[damping]], [gauges] (wave flume)
    wavemaker_unknown_wave: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"stokes\"\nheight = 0.05\nperiod = 1.5\ndepth = 0.4\n"),
        overrides: &[],
        stage: Stage::Parse,
        expect: &["wavemaker.wave", "unknown variant", "regular"],
    },

    wavemaker_unknown_key: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"regular\"\nheigth = 0.05\nperiod = 1.5\n"),
        overrides: &[],
        stage: Stage::Parse,
        expect: &["wavemaker", "unknown field", "heigth"],
    },

    wavemaker_wall_out_of_range: Row {
        text: flume!("[wavemaker]\nwall = 2\nwave = \"regular\"\nheight = 0.05\nperiod = 1.5\ndepth = 0.4\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.wall", "does not exist", "2 wall"],
    },

    wavemaker_regular_without_period: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"regular\"\nheight = 0.05\ndepth = 0.4\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.period", "missing"],
    },

    wavemaker_regular_height_without_depth: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"regular\"\nheight = 0.05\nperiod = 1.5\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.depth", "missing"],
    },

    wavemaker_height_and_stroke: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"regular\"\nheight = 0.05\nstroke = 0.05\nperiod = 1.5\ndepth = 0.4\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.stroke", "both height and stroke"],
    },

    wavemaker_negative_height: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"cnoidal\"\nheight = -0.1\nperiod = 2.0\ndepth = 0.4\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.height", "positive", "-0.1"],
    },

    wavemaker_key_not_used: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"solitary\"\nheight = 0.1\ndepth = 0.4\nperiod = 2.0\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.period", "not used by wave = \"solitary\""],
    },

    wavemaker_cnoidal_too_short: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"cnoidal\"\nheight = 0.05\nperiod = 0.5\ndepth = 0.4\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.period", "cnoidal", "shortest period"],
    },

    wavemaker_stream_function_higher_than_the_highest_wave: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"stream_function\"\nheight = 0.39\nperiod = 2.0\ndepth = 0.4\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.height", "no steady stream-function wave", "the highest is about 0.28", "lower the height"],
    },

    wavemaker_solitary_higher_than_deep: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"solitary\"\nheight = 0.5\ndepth = 0.4\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.height", "smaller than the depth"],
    },

    wavemaker_negative_ramp: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"regular\"\nstroke = 0.05\nperiod = 1.5\nramp = -1.0\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.ramp", "non-negative"],
    },

    wavemaker_negative_start: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"regular\"\nstroke = 0.05\nperiod = 1.5\nstart = -0.5\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.start", "non-negative"],
    },

    wavemaker_zero_direction: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"regular\"\nstroke = 0.05\nperiod = 1.5\ndirection = [0.0, 0.0]\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.direction", "non-zero"],
    },

    wavemaker_paddle_leaves_domain: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"regular\"\nstroke = 3.0\nperiod = 0.4\nramp = 0.0\ndirection = [-1.0, 0.0]\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker", "outside the domain", "enlarge"],
    },

    wavemaker_table_file_missing: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"table\"\ntable = \"no/such/paddle.csv\"\n"),
        overrides: &[],
        stage: Stage::Parse,
        expect: &["wavemaker.table", "cannot read", "no/such/paddle.csv"],
    },

    wavemaker_table_without_rows: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"table\"\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.table", "missing"],
    },

    wavemaker_table_times_not_increasing: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"table\"\nsamples = [[0.0, 0.0], [1.0, 0.01], [0.5, 0.02]]\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.samples", "strictly increasing"],
    },

    damping_without_length: Row {
        text: flume!("[[damping]]\nfrom = 3.0\nto = 3.0\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["damping[0].to", "no length"],
    },

    damping_negative_strength: Row {
        text: flume!("[[damping]]\nfrom = 3.0\nto = 4.0\nstrength = -2.0\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["damping[0].strength", "non-negative"],
    },

    damping_missing_to: Row {
        text: flume!("[[damping]]\nfrom = 3.0\n"),
        overrides: &[],
        stage: Stage::Parse,
        expect: &["damping", "missing field `to`"],
    },

    gauges_none_given: Row {
        text: flume!("[gauges]\nstill_level = 0.4\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["gauges", "no gauge"],
    },

    gauge_outside_domain: Row {
        text: flume!("[gauges]\nx = [1.0, 9.0]\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["gauges.x[1]", "outside the domain"],
    },

    gauge_line_of_zero: Row {
        text: flume!("[gauges]\nline = { from = 1.0, to = 3.0, count = 0 }\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["gauges.line.count", "between 1 and 10000", "got 0"],
    },

    gauge_interval_negative: Row {
        text: flume!("[gauges]\nx = [1.0]\ninterval = -0.02\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["gauges.interval", "positive"],
    },

    gauge_still_level_outside: Row {
        text: flume!("[gauges]\nx = [1.0]\nstill_level = 5.0\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["gauges.still_level", "inside the domain"],
    },

    override_wavemaker_value: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"regular\"\nheight = 0.05\nperiod = 1.5\ndepth = 0.4\n"),
        overrides: &["wavemaker.depth=0.0"],
        stage: Stage::Validate,
        expect: &["wavemaker.depth", "positive"],
    },

    // ---- particle shifting (on the valid case)
    physics_shifting_coefficient_negative: Row {
        text: VALID,
        overrides: &["physics.shifting=\"delta_plus\"", "physics.shifting_coefficient=-1.0"],
        stage: Stage::Validate,
        expect: &["physics.shifting_coefficient", "positive", "got -1"],
    },

    physics_shifting_speed_zero: Row {
        text: VALID,
        overrides: &["physics.shifting=\"delta_plus\"", "physics.shifting_speed=0.0"],
        stage: Stage::Validate,
        expect: &["physics.shifting_speed", "positive speed in m/s", "got 0"],
    },

    physics_shifting_unknown: Row {
        text: VALID,
        overrides: &["physics.shifting=\"fickian\""],
        stage: Stage::Parse,
        expect: &["physics.shifting", "fickian", "delta_plus"],
    },

    // ---- [domain] exit rules (on the valid case)
    domain_max_removed_above_one: Row {
        text: VALID,
        overrides: &["domain.max_removed=2.0"],
        stage: Stage::Validate,
        expect: &["domain.max_removed", "from 0 to 1", "got 2"],
    },

    domain_max_removed_nan: Row {
        text: VALID,
        overrides: &["domain.max_removed=nan"],
        stage: Stage::Validate,
        expect: &["domain.max_removed", "got NaN"],
    },

    domain_exit_unknown: Row {
        text: VALID,
        overrides: &["domain.exit=\"bounce\""],
        stage: Stage::Parse,
        expect: &["domain.exit", "bounce", "remove", "stop"],
    },

    // ---- --set overrides (on the valid case)
    override_not_key_value: Row {
        text: VALID,
        overrides: &["time.end"],
        stage: Stage::Parse,
        expect: &["override `time.end`", "KEY=VALUE"],
    },

    override_index_out_of_range: Row {
        text: VALID,
        overrides: &["phases.3.c0=30"],
        stage: Stage::Parse,
        expect: &["override `phases.3.c0=30`", "phases", "out of range"],
    },

    override_list_without_index: Row {
        text: VALID,
        overrides: &["phases.c0=30"],
        stage: Stage::Parse,
        expect: &["override `phases.c0=30`", "not an index"],
    },

    // A value that is not TOML is taken as a string, which then has the wrong type.
    override_string_for_number: Row {
        text: VALID,
        overrides: &["time.end=soon"],
        stage: Stage::Parse,
        expect: &["time.end", "expected a number", "soon"],
    },

    // ---- [[interfaces]] and the two-phase physics keys (on the valid two-phase case)
    interface_unknown_phase: Row {
        text: TWO_PHASE,
        overrides: &["interfaces.0.phases=[\"water\", \"gas\"]"],
        stage: Stage::Validate,
        expect: &["interfaces[0].phases", "unknown phase \"gas\"", "water, oil"],
    },

    interface_same_phase_twice: Row {
        text: TWO_PHASE,
        overrides: &["interfaces.0.phases=[\"oil\", \"oil\"]"],
        stage: Stage::Validate,
        expect: &["interfaces[0].phases", "twice"],
    },

    interface_negative_chi: Row {
        text: TWO_PHASE,
        overrides: &["interfaces.0.chi=-0.05"],
        stage: Stage::Validate,
        expect: &["interfaces[0].chi", "non-negative", "-0.05"],
    },

    interface_negative_surface_tension: Row {
        text: TWO_PHASE,
        overrides: &["interfaces.0.surface_tension=-1.0"],
        stage: Stage::Validate,
        expect: &["interfaces[0].surface_tension", "non-negative"],
    },

    interface_one_phase_only: Row {
        text: TWO_PHASE,
        overrides: &["interfaces.0.phases=[\"water\"]"],
        stage: Stage::Parse,
        expect: &["interfaces[0].phases", "a list of 2 values", "got [\"water\"]"],
    },

    interface_unknown_key: Row {
        text: TWO_PHASE,
        overrides: &["interfaces.0.sigma=0.03"],
        stage: Stage::Parse,
        expect: &["interfaces[0]", "unknown field `sigma`"],
    },

    surface_tension_model_unknown: Row {
        text: TWO_PHASE,
        overrides: &["physics.surface_tension_model=\"adami\""],
        stage: Stage::Parse,
        expect: &["physics.surface_tension_model", "unknown variant `adami`", "hu_adams"],
    },

    wall_slip_unknown: Row {
        text: TWO_PHASE,
        overrides: &["walls.0.slip=\"slippery\""],
        stage: Stage::Parse,
        expect: &["walls[0].slip", "unknown variant `slippery`", "free_slip"],
    },

    wall_boundary_unknown: Row {
        text: TWO_PHASE,
        overrides: &["walls.0.boundary=\"ghost\""],
        stage: Stage::Parse,
        expect: &["walls[0].boundary", "unknown variant `ghost`", "adami"],
    },

    periodic_axis_unknown: Row {
        text: PERIODIC,
        overrides: &["domain.periodic=[\"y\"]"],
        stage: Stage::Parse,
        expect: &["domain.periodic", "unknown variant `y`", "x"],
    },

    periodic_period_not_whole_dx: Row {
        text: PERIODIC,
        overrides: &["domain.max=[1.03, 1.2]"],
        stage: Stage::Validate,
        expect: &["domain.periodic", "not a whole number", "multiple of dx"],
    },

    periodic_period_too_short: Row {
        text: PERIODIC,
        overrides: &["resolution.h_factor=4.0"],
        stage: Stage::Validate,
        expect: &["domain.periodic", "fewer than three kernel supports"],
    },

    periodic_gauge_at_the_end: Row {
        text: PERIODIC,
        overrides: &["gauges.x=[0.05]"],
        stage: Stage::Validate,
        expect: &["gauges.x[0]", "periodic end"],
    },

    periodic_body_at_the_end: Row {
        text: PERIODIC,
        overrides: &["bodies.0.center=[0.15, 0.25]"],
        stage: Stage::Validate,
        expect: &["bodies[0]", "\"disc\"", "periodic ends"],
    },

    background_pressure_negative: Row {
        text: TWO_PHASE,
        overrides: &["physics.background_pressure=-100.0"],
        stage: Stage::Validate,
        expect: &["physics.background_pressure", "non-negative"],
    },

    override_non_physical_value: Row {
        text: VALID,
        overrides: &["phases.0.rho0=-1.0"],
        stage: Stage::Validate,
        expect: &["phases[0].rho0", "positive"],
    },

    // ---- derived quantities that are not finite
    sound_speed_squares_to_infinity: Row {
        text: VALID,
        overrides: &["phases.0.c0=1e200"],
        stage: Stage::Validate,
        expect: &["phases[0].c0", "not usable"],
    },

    density_makes_an_infinite_stiffness: Row {
        text: VALID,
        overrides: &["phases.0.rho0=1e308"],
        stage: Stage::Validate,
        expect: &["phases[0].c0", "not usable"],
    },

    fixed_step_too_small: Row {
        text: VALID,
        overrides: &["time.dt_fixed=1e-300"],
        stage: Stage::Validate,
        expect: &["time.dt_fixed", "steps to t = 0.1 s"],
    },

    case_name_escapes_the_output_folder: Row {
        text: VALID,
        overrides: &["name=\"../elsewhere\""],
        stage: Stage::Validate,
        expect: &["name", "cannot name the output folder"],
    },

    case_name_empty: Row {
        text: VALID,
        overrides: &["name=\"\""],
        stage: Stage::Validate,
        expect: &["name", "cannot name the output folder"],
    },

    // ---- polygons and polylines the docs rule out
    fluid_polygon_bow_tie: Row {
        text: r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]
[resolution]
dx = 0.05
[[phases]]
name = "water"
rho0 = 1000.0
c0 = 20.0
[[fluid]]
shape = "polygon"
phase = "water"
points = [[0.1, 0.1], [0.9, 0.4], [0.9, 0.1], [0.1, 0.4]]
[time]
end = 0.1
"#,
        overrides: &[],
        stage: Stage::Validate,
        expect: &["fluid[0].points", "crosses itself"],
    },

    wall_closed_with_two_points: Row {
        text: VALID,
        overrides: &["walls.0.points=[[0.0, 0.0], [1.0, 0.0]]", "walls.0.closed=true"],
        stage: Stage::Validate,
        expect: &["walls[0].closed", "at least 3"],
    },

    // ---- bodies
    body_outside_the_domain: Row {
        text: BODY,
        overrides: &["bodies.0.center=[1.5, 0.3]"],
        stage: Stage::Validate,
        expect: &["bodies[0]", "\"disc\"", "outside the domain"],
    },

    body_cuts_through_the_bed: Row {
        text: BODY,
        overrides: &["bodies.0.center=[0.5, 0.05]"],
        stage: Stage::Validate,
        expect: &["bodies[0]", "cuts through the wall", "walls[0]"],
    },

    boom_skirt_pokes_through_the_bed: Row {
        text: BODY,
        overrides: &["bodies.1.skirt_length=0.6"],
        stage: Stage::Validate,
        expect: &["bodies[1]", "\"boom\"", "cuts through the wall", "skirt"],
    },

    bodies_overlap: Row {
        text: BODY,
        overrides: &["bodies.1.position=[0.45, 0.45]"],
        stage: Stage::Validate,
        expect: &["bodies[1]", "overlaps body \"disc\"", "bodies[0]"],
    },

    body_key_missing: Row {
        text: with!("[[bodies]]\nname = \"disc\"\nshape = \"circle\"\ncenter = [0.5, 0.3]\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["bodies[0].radius", "is missing", "center, radius"],
    },

    body_polygon_crosses_itself: Row {
        text: with!("[[bodies]]\nname = \"bow\"\nshape = \"polygon\"\npoints = [[0.4, 0.2], [0.6, 0.4], [0.6, 0.2], [0.4, 0.4]]\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["bodies[0].points", "crosses itself"],
    },

    monitor_zone_without_a_shape: Row {
        text: with!("[[monitors]]\nname = \"zone\"\nkind = \"zone\"\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["monitors[0].points", "points, or min and max"],
    },

    monitor_mode_box_not_whole_wavelengths: Row {
        text: with!("[[monitors]]\nname = \"wave\"\nkind = \"mode\"\nmin = [0.0, 0.2]\nmax = [1.0, 0.4]\nwavelength = 0.3\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["monitors[0].wavelength", "not a whole number", "whole number of wavelengths"],
    },

    monitor_mode_without_a_box: Row {
        text: with!("[[monitors]]\nname = \"wave\"\nkind = \"mode\"\nwavelength = 0.5\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["monitors[0].wavelength", "min, max and wavelength"],
    },

    monitor_wavelength_on_a_zone: Row {
        text: with!("[[monitors]]\nname = \"z\"\nkind = \"zone\"\nmin = [0.0, 0.2]\nmax = [1.0, 0.4]\nwavelength = 0.5\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["monitors[0].wavelength", "not used by a zone monitor"],
    },

    fluid_velocity_not_finite: Row {
        text: VALID,
        overrides: &["fluid.0.velocity=[inf, 0.0]"],
        stage: Stage::Validate,
        expect: &["fluid[0].velocity", "finite"],
    },

    fluid_velocity_on_a_released_region: Row {
        text: VALID,
        overrides: &["fluid.0.release=1.0", "fluid.0.velocity=[0.5, 0.0]"],
        stage: Stage::Validate,
        expect: &["fluid[0].velocity", "released"],
    },

    body_key_of_another_shape: Row {
        text: BODY,
        overrides: &["bodies.0.thickness=0.05"],
        stage: Stage::Validate,
        expect: &["bodies[0].thickness", "is not used by shape \"circle\""],
    },

    body_shape_unknown: Row {
        text: BODY,
        overrides: &["bodies.0.shape=\"sphere\""],
        stage: Stage::Parse,
        expect: &["bodies[0].shape", "unknown variant `sphere`", "boom"],
    },

    body_name_taken_by_a_wall: Row {
        text: BODY,
        overrides: &["bodies.0.name=\"wall0\""],
        stage: Stage::Validate,
        expect: &["bodies[0].name", "already used by walls[0].name"],
    },

    body_name_unusable: Row {
        text: BODY,
        overrides: &["bodies.0.name=\"my disc\""],
        stage: Stage::Validate,
        expect: &["bodies[0].name", "not a usable name"],
    },

    boom_skirt_angle_too_large: Row {
        text: BODY,
        overrides: &["bodies.1.skirt_angle=95.0"],
        stage: Stage::Validate,
        expect: &["bodies[1].skirt_angle", "between -90 and 90"],
    },

    boom_position_three_values: Row {
        text: BODY,
        overrides: &["bodies.1.position=[0.25, 0.6, 0.0]"],
        stage: Stage::Validate,
        expect: &["bodies[1].position", "[x, y] or [x]"],
    },

    tow_without_velocity: Row {
        text: BODY,
        overrides: &["bodies.0.motion={ kind = \"tow\", ramp = 1.0 }"],
        stage: Stage::Validate,
        expect: &["bodies[0].motion.velocity", "is missing"],
    },

    tow_with_a_pivot: Row {
        text: BODY,
        overrides: &["bodies.0.motion={ kind = \"tow\", velocity = [0.1, 0.0], pivot = [0.0, 0.0] }"],
        stage: Stage::Validate,
        expect: &["bodies[0].motion.pivot", "not used by a tow motion"],
    },

    rotation_without_a_signal: Row {
        text: BODY,
        overrides: &["bodies.0.motion={ kind = \"rotation\", pivot = [0.5, 0.3] }"],
        stage: Stage::Validate,
        expect: &["bodies[0].motion.amplitude", "angle signal"],
    },

    towed_body_leaves_the_domain: Row {
        text: BODY,
        overrides: &["bodies.0.motion={ kind = \"tow\", velocity = [10.0, 0.0] }"],
        stage: Stage::Validate,
        expect: &["bodies[0]", "sweeps, over the run,", "outside the domain"],
    },

    // ---- monitors
    monitor_line_outside_the_domain: Row {
        text: BODY,
        overrides: &["monitors.0.x=2.0"],
        stage: Stage::Validate,
        expect: &["monitors[0].x", "outside the domain"],
    },

    monitor_unknown_phase: Row {
        text: BODY,
        overrides: &["monitors.0.phases=[\"oil\"]"],
        stage: Stage::Validate,
        expect: &["monitors[0].phases", "unknown phase \"oil\"", "water"],
    },

    monitor_following_no_body: Row {
        text: BODY,
        overrides: &["monitors.0.follow=\"float\""],
        stage: Stage::Validate,
        expect: &["monitors[0].follow", "no body is named \"float\"", "boom"],
    },

    monitor_key_of_another_kind: Row {
        text: BODY,
        overrides: &["monitors.0.quantile=0.05"],
        stage: Stage::Validate,
        expect: &["monitors[0].quantile", "not used by a line monitor"],
    },

    wavemaker_phase_of_a_solitary_wave: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"solitary\"\nheight = 0.1\ndepth = 0.4\nphase = 90.0\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.phase", "is not used by wave = \"solitary\""],
    },

    wavemaker_third_order: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"regular\"\nheight = 0.1\nperiod = 1.2\ndepth = 0.4\norder = 3\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.order", "must be 1 or 2, got 3"],
    },

    wavemaker_order_with_a_stroke: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"regular\"\nstroke = 0.1\nperiod = 1.2\norder = 2\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.order", "not with stroke"],
    },

    wavemaker_order_of_a_solitary_wave: Row {
        text: flume!("[wavemaker]\nwall = 0\nwave = \"solitary\"\nheight = 0.1\ndepth = 0.4\norder = 2\n"),
        overrides: &[],
        stage: Stage::Validate,
        expect: &["wavemaker.order", "is not used by wave = \"solitary\""],
    },
}

#[test]
fn the_table_covers_at_least_14_malformed_cases() {
    let rows = all_rows();
    assert!(rows.len() >= 14, "only {} rows", rows.len());
    // Every row must be a real case file or an override of one: none may be empty.
    for (name, row) in &rows {
        assert!(!row.text.trim().is_empty(), "row `{name}` has no text");
        assert!(!row.expect.is_empty(), "row `{name}` expects nothing");
    }
}

// ---- positive controls

fn load_valid(text: &str, overrides: &[&str]) -> LoadedCase {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match parse(text, Path::new(FILE), &overrides) {
        Ok(c) => c,
        Err(e) => panic!("the valid case failed to parse:\n{e}"),
    }
}

#[test]
fn valid_minimal_case_loads_and_validates() {
    let case = load_valid(VALID, &[]);
    assert_eq!(case.name, "minimal");
    assert_eq!(case.path, Path::new(FILE));
    let sim = match case.simulation() {
        Ok(s) => s,
        Err(e) => panic!("the valid case failed validation:\n{e}"),
    };
    // A 1 m × 0.5 m box at dx = 0.05: 20 × 10 lattice points, all kept (the first ones
    // sit exactly dx/2 from the walls).
    let kinds = sim.particles.count_kinds();
    assert_eq!(kinds[Kind::Fluid as usize], 200);
    assert!(kinds[Kind::Boundary as usize] > 0, "no wall particles");
    // Defaults: h from the paper's rule, Wendland kernel, predictor-corrector, cfl 0.2.
    let h_expected = 0.92 * 2f64.sqrt() * 0.05;
    assert!(
        (sim.params().h - h_expected).abs() < 1e-12,
        "h = {}",
        sim.params().h
    );
    assert_eq!(case.spec.time.integrator, Scheme::PredictorCorrector);
    assert_eq!(case.spec.time.cfl, 0.2);
}

#[test]
fn valid_periodic_channel_leaves_out_the_image_of_each_end_point() {
    let sim = load_valid(PERIODIC, &[])
        .simulation()
        .expect("the channel validates");
    let p = &sim.particles;
    let wall: Vec<f64> = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Boundary && p.body[i] == 0)
        .map(|i| p.pos[i].x)
        .collect();
    // Every layer of the bed holds 20 particles, 0.05 m apart, none at x = 1.
    assert!(
        !wall.is_empty() && wall.len().is_multiple_of(20),
        "{} bed particles",
        wall.len()
    );
    assert!(wall.iter().all(|&x| (0.0..1.0 - 1e-9).contains(&x)));
    let top_row = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Fluid && (p.pos[i].y - 0.475).abs() < 1e-9)
        .count();
    assert_eq!(top_row, 20);
}

#[test]
fn valid_case_without_name_takes_the_file_stem() {
    let text = VALID.replace("name = \"minimal\"\n", "");
    let case = load_valid(&text, &[]);
    assert_eq!(case.name, "bad");
}

#[test]
fn valid_overrides_apply_and_validate() {
    let case = load_valid(
        VALID,
        &[
            "time.end=0.5",
            "phases.0.c0=30",
            "time.integrator=verlet",
            "resolution.dx = 0.025",
            "physics.gravity=[0.0, -1.0]",
        ],
    );
    assert_eq!(case.spec.time.end, 0.5);
    assert_eq!(case.spec.phases[0].c0, Some(30.0));
    assert_eq!(case.spec.time.integrator, Scheme::Verlet);
    assert_eq!(case.spec.resolution.dx, 0.025);
    assert_eq!(case.spec.physics.gravity, [0.0, -1.0]);
    if let Err(e) = case.simulation() {
        panic!("the overridden valid case failed validation:\n{e}");
    }
}

#[test]
fn valid_flume_case_loads_and_validates() {
    use oilsph_core::case::WaveKind;
    let text = flume!(
        r#"
[wavemaker]
wall = 0
wave = "cnoidal"
height = 0.1
period = 2.0
depth = 0.4

[[damping]]
from = 3.0
to = 4.0

[gauges]
x = [1.0, 2.0]
line = { from = 1.0, to = 3.0, count = 5 }
"#
    );
    let case = load_valid(text, &[]);
    let w = case.spec.wavemaker.as_ref().unwrap();
    assert_eq!(w.wave, WaveKind::Cnoidal);
    assert_eq!(w.direction, [1.0, 0.0]);
    assert_eq!(case.spec.damping[0].strength, 10.0);
    let sim = match case.simulation() {
        Ok(s) => s,
        Err(e) => panic!("the valid flume failed validation:\n{e}"),
    };
    // Two layers of 17 paddle particles (0 to 0.8 m at 0.05 m), in a body of their own.
    let paddle = sim.bodies().index("paddle").expect("the paddle body");
    assert_eq!(sim.bodies().list[paddle].particles, 34);
    let on_paddle = (0..sim.particles.len())
        .filter(|&i| {
            sim.particles.kind[i] == Kind::Boundary && sim.particles.body[i] == paddle as u16
        })
        .count();
    assert_eq!(on_paddle, 34);
    let g = sim.gauges().unwrap();
    // x = 1 and 2 are also on the line: kept once.
    assert_eq!(
        g.names,
        ["x=1.000", "x=2.000", "x=1.500", "x=2.500", "x=3.000"]
    );
    assert!((g.still_level - 0.4).abs() < 1e-12);
    assert_eq!(sim.gauge_elevations().len(), 5);
}

#[test]
fn stream_function_wavemaker_follows_its_goring_paddle() {
    use oilsph_core::waves::{PaddleMotion, StreamFunctionPaddle, StreamFunctionWave};
    let text = flume!(
        "[wavemaker]\nwall = 0\nwave = \"stream_function\"\nheight = 0.1\nperiod = 2.0\ndepth = 0.4\nramp = 1.0\n"
    );
    let case = load_valid(text, &[]);
    let sim = match case.simulation() {
        Ok(s) => s,
        Err(e) => panic!("the stream-function flume failed validation:\n{e}"),
    };
    let summary = sim.summary.join("\n");
    for frag in ["stream-function wave H = 0.1 m", "modes", "stroke"] {
        assert!(summary.contains(frag), "{frag} missing in {summary}");
    }
    // After the ramp the wall moves as the paddle of the same wave does.
    let wave = StreamFunctionWave::new(0.1, 2.0, 0.4, 9.81).unwrap();
    let paddle = StreamFunctionPaddle::new(wave, StreamFunctionPaddle::DEFAULT_STEPS).unwrap();
    let wm = sim.case.wavemaker.as_ref().expect("a wavemaker");
    let m = &wm.motion;
    for t in [1.3, 2.1, 3.7] {
        assert!(
            (m.pose(t).offset.x - paddle.position(t)).abs() < 1e-12,
            "t = {t}"
        );
        assert!(
            (m.twist(t).velocity.x - paddle.velocity(t)).abs() < 1e-12,
            "t = {t}"
        );
    }
}

#[test]
fn motion_table_is_read_relative_to_the_case_file() {
    let dir = std::env::temp_dir().join(format!("oilsph_table_{}", std::process::id()));
    std::fs::create_dir_all(dir.join("motions")).unwrap();
    std::fs::write(
        dir.join("motions/paddle.csv"),
        "# t (s), x (m)\nt,x\n0.0,0.0\n0.5,0.01\n1.0,0.02\n1.5,0.0\n",
    )
    .unwrap();
    let text = flume!("[wavemaker]\nwall = 0\nwave = \"table\"\ntable = \"motions/paddle.csv\"\n");
    let path = dir.join("flume.toml");
    let case = parse(text, &path, &[]).expect("the table case parses");
    let w = case.spec.wavemaker.as_ref().unwrap();
    assert_eq!(
        w.samples.as_deref(),
        Some(&[[0.0, 0.0], [0.5, 0.01], [1.0, 0.02], [1.5, 0.0]][..])
    );
    case.simulation().expect("the table case validates");
    // A bad row names the file, the key and the line.
    std::fs::write(dir.join("motions/paddle.csv"), "0.0,0.0\n0.5,oops\n").unwrap();
    let err = parse(text, &path, &[]).unwrap_err().to_string();
    for frag in ["wavemaker.table", "paddle.csv", "line 2", "fix"] {
        assert!(err.contains(frag), "{frag} missing in {err}");
    }
    // Table and inline samples together are refused.
    let both = format!("{text}samples = [[0.0, 0.0], [1.0, 0.0]]\n");
    let err = parse(&both, &path, &[]).unwrap_err().to_string();
    assert!(err.contains("both table and samples"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn field_errors_name_the_key_programmatically() {
    let overrides = vec!["phases.0.rho0=0".to_string()];
    let err = parse(VALID, Path::new(FILE), &overrides)
        .expect("parses")
        .simulation()
        .expect_err("rho0 = 0 must be rejected");
    assert!(matches!(err, CaseFileError::Field { .. }), "{err:?}");
    assert_eq!(err.field(), Some("phases[0].rho0"));
}

#[test]
fn valid_two_phase_case_matches_pressure_and_warns_on_chi() {
    let case = load_valid(TWO_PHASE, &[]);
    let sim = match case.simulation() {
        Ok(s) => s,
        Err(e) => panic!("the valid two-phase case failed validation:\n{e}"),
    };
    let prm = sim.params();
    // The oil gives no c0: it takes the water's stiffness B (pressure matching).
    assert_eq!(prm.phases[1].eos.b, prm.phases[0].eos.b);
    assert!((prm.phases[1].c0 - 20.0 * (1000.0f64 / 850.0).sqrt()).abs() < 1e-9);
    // χ |Δρ0| / Σρ0 for the pair, zero within a phase.
    let c = prm.pair(0, 1).interface_coef;
    assert!((c - 0.05 * 150.0 / 1850.0).abs() < 1e-15, "{c}");
    assert_eq!(prm.pair(1, 1).interface_coef, 0.0);
    assert!(sim.warnings.is_empty(), "{:?}", sim.warnings);
    let st = prm
        .surface_tension
        .as_ref()
        .expect("σ > 0 gives surface tension");
    assert_eq!(st.colour, vec![Some(1.0), Some(0.0)]);
    // χ outside the paper's range is allowed with a warning that names the key.
    let sim = load_valid(TWO_PHASE, &["interfaces.0.chi=0.5"])
        .simulation()
        .expect("χ = 0.5 is allowed");
    assert!(
        sim.warnings.iter().any(|w| w.contains("interfaces[0].chi")),
        "{:?}",
        sim.warnings
    );
}
