//! Property-based fuzzing of the case input: mutate the shipped cases one value
//! at a time (absurd numbers, NaN and infinities, wrong types, deleted keys, huge counts)
//! and run `oilsph check` on each. It must never panic or be killed: it exits 0 (valid),
//! 1 (its trial steps went unstable) or 2 (bad input, with a `fix:`), and no run may grow
//! beyond the memory cap it is given (`OILSPH_MEMORY_LIMIT`), measured as the largest
//! resident set of the child processes.

mod common;
use common::{oilsph, root, scratch};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::path::PathBuf;

/// The memory cap given to every `check` (B).
const CAP: u64 = 256 << 20;
/// What a child may reach above the cap: the program and what `check` holds besides the
/// case (its resident set at start is ~10 MiB).
const SLACK: u64 = 128 << 20;

/// Every scalar leaf of a TOML value (numbers, strings, booleans, inside tables and
/// arrays) with its path (tables by key, arrays by index).
fn leaves(v: &toml::Value, path: &mut Vec<PathStep>, out: &mut Vec<Vec<PathStep>>) {
    let mut visit = |step: PathStep, x: &toml::Value, out: &mut Vec<Vec<PathStep>>| {
        path.push(step);
        if x.is_table() || x.is_array() {
            leaves(x, path, out);
        } else {
            out.push(path.clone());
        }
        path.pop();
    };
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                visit(PathStep::Key(k.clone()), x, out);
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                visit(PathStep::Index(i), x, out);
            }
        }
        _ => {}
    }
}

#[derive(Clone, Debug)]
enum PathStep {
    Key(String),
    Index(usize),
}

/// The value at `path` in `v`, mutably.
fn at<'a>(v: &'a mut toml::Value, path: &[PathStep]) -> Option<&'a mut toml::Value> {
    let mut cur = v;
    for s in path {
        cur = match (s, cur) {
            (PathStep::Key(k), toml::Value::Table(t)) => t.get_mut(k)?,
            (PathStep::Index(i), toml::Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// What is done to one leaf.
#[derive(Clone, Debug)]
enum Mutation {
    /// Delete the key or element.
    Delete,
    /// Replace the value.
    Set(toml::Value),
    /// Multiply a number by a factor (a value near a valid one, which reaches deeper
    /// checks than a wrong type); other values are left alone.
    Scale(f64),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    use toml::Value as V;
    prop_oneof![
        1 => Just(Mutation::Delete),
        4 => prop::sample::select(vec![0.0, -1.0, 1e-9, 1e-3, 0.1, 0.5, 2.0, 10.0, 1e3, 1e9])
            .prop_map(Mutation::Scale),
        2 => prop::sample::select(vec![
            0.0,
            -1.0,
            1e-300,
            1e-12,
            1e20,
            -1e20,
            1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ])
        .prop_map(|x| Mutation::Set(V::Float(x))),
        1 => prop::sample::select(vec![0i64, -1, 1_000_000_000, i64::MAX, i64::MIN])
            .prop_map(|x| Mutation::Set(V::Integer(x))),
        1 => prop::sample::select(vec![
            V::String("nonsense".into()),
            V::String(String::new()),
            V::String("../x".into()),
            V::Boolean(true),
            V::Array(vec![]),
            V::Array(vec![V::Float(1e20), V::Float(-1e20)]),
            V::Table(toml::Table::new()),
        ])
        .prop_map(Mutation::Set),
    ]
}

fn scaled(v: &toml::Value, f: f64) -> Option<toml::Value> {
    match v {
        toml::Value::Float(x) => Some(toml::Value::Float(x * f)),
        toml::Value::Integer(i) => {
            let y = *i as f64 * f;
            Some(if y.fract() == 0.0 && y.abs() < 9e15 {
                toml::Value::Integer(y as i64)
            } else {
                toml::Value::Float(y)
            })
        }
        _ => None,
    }
}

/// The shipped cases, parsed.
fn shipped() -> Vec<(String, toml::Value)> {
    let mut v: Vec<(String, toml::Value)> = std::fs::read_dir(root().join("cases"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (
                p.file_stem().unwrap().to_string_lossy().into_owned(),
                toml::Value::Table(text.parse().unwrap()),
            )
        })
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

/// The largest resident set of the waited-for children so far (B).
fn children_max_rss() -> u64 {
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: `u` is a valid, writable rusage; RUSAGE_CHILDREN is a valid `who`.
    let rc = unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut u) };
    assert_eq!(rc, 0);
    // Linux reports kilobytes.
    u.ru_maxrss as u64 * 1024
}

#[test]
fn mutated_cases_never_panic_and_stay_under_the_memory_cap() {
    let cases = shipped();
    let dir = scratch("fuzz");
    let strategy = (
        0..cases.len(),
        any::<prop::sample::Index>(),
        mutation(),
        // A second mutation, half the time.
        prop::option::of((any::<prop::sample::Index>(), mutation())),
    );
    // A longer campaign: OILSPH_FUZZ_CASES=2000 OILSPH_FUZZ_SEED=7 cargo test --test fuzz.
    let env = |k: &str, default: u64| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(default)
    };
    let mut runner = TestRunner::new(Config {
        cases: env("OILSPH_FUZZ_CASES", 96) as u32,
        // Reproducible in CI; a failure names the file it wrote.
        rng_seed: proptest::test_runner::RngSeed::Fixed(env("OILSPH_FUZZ_SEED", 16)),
        failure_persistence: None,
        ..Config::default()
    });
    let counter = std::cell::Cell::new(0usize);
    let seen = std::cell::RefCell::new([0usize; 3]);
    runner
        .run(&strategy, |(k, first, value, second)| {
            let (name, base) = &cases[k];
            let mut doc = base.clone();
            for (index, value) in std::iter::once((first, value)).chain(second) {
                let mut all = Vec::new();
                leaves(&doc, &mut Vec::new(), &mut all);
                if all.is_empty() {
                    break;
                }
                let path = &all[index.index(all.len())];
                let (parent_path, last) = path.split_at(path.len() - 1);
                let parent = at(&mut doc, parent_path).unwrap();
                match (value, &last[0], parent) {
                    (Mutation::Delete, PathStep::Key(key), toml::Value::Table(t)) => {
                        t.remove(key);
                    }
                    (Mutation::Delete, PathStep::Index(i), toml::Value::Array(a)) => {
                        a.remove(*i);
                    }
                    (Mutation::Set(v), step, parent) => {
                        *at(parent, std::slice::from_ref(step)).unwrap() = v;
                    }
                    (Mutation::Scale(f), step, parent) => {
                        let leaf = at(parent, std::slice::from_ref(step)).unwrap();
                        if let Some(v) = scaled(leaf, f) {
                            *leaf = v;
                        }
                    }
                    _ => {}
                }
            }
            counter.set(counter.get() + 1);
            let file: PathBuf = dir.join(format!("{:03}_{name}.toml", counter.get()));
            std::fs::write(&file, toml::to_string(&doc).unwrap()).unwrap();
            let o = oilsph()
                .args(["--threads", "1", "check", file.to_str().unwrap()])
                .env("OILSPH_MEMORY_LIMIT", CAP.to_string())
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&o.stderr);
            let code = o.status.code();
            prop_assert!(
                matches!(code, Some(0..=2)),
                "{}: exit {code:?}\n{err}",
                file.display()
            );
            prop_assert!(!err.contains("panicked"), "{}: {err}", file.display());
            let code = code.unwrap() as usize;
            if code != 0 {
                prop_assert!(
                    err.contains("error:") && err.contains("fix"),
                    "{}: exit {code} without a fix\n{err}",
                    file.display()
                );
            }
            seen.borrow_mut()[code] += 1;
            Ok(())
        })
        .unwrap();
    // A fuzzer that only ever hits one outcome tests little.
    let seen = seen.into_inner();
    eprintln!(
        "outcomes 0/1/2: {seen:?}, largest child {} MiB",
        children_max_rss() >> 20
    );
    assert!(seen[0] > 0 && seen[2] > 0, "outcomes 0/1/2: {seen:?}");
    let rss = children_max_rss();
    assert!(
        rss <= CAP + SLACK,
        "a check grew to {} MiB under a cap of {} MiB",
        rss >> 20,
        CAP >> 20
    );
}
