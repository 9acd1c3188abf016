//! Reading case files: TOML text → table → command-line overrides → typed [`CaseSpec`] →
//! validated [`Simulation`]. Every failure names the file, the key and the fix.

use oilsph_core::case::{Case, CaseError, WaveKind};
use oilsph_core::{CaseSpec, Simulation};
use std::path::{Path, PathBuf};

/// A case file that cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CaseFileError {
    /// The file is not UTF-8 text.
    #[error("{path}: is not a text file in UTF-8 (the first bad byte is at {offset})\n  fix: give the case file (TOML), saved as UTF-8 text")]
    NotText {
        /// File.
        path: PathBuf,
        /// Byte offset of the first invalid byte.
        offset: usize,
    },
    /// The file could not be read.
    #[error("{path}: cannot read the case file: {error}\n  fix: check the path")]
    Read {
        /// File.
        path: PathBuf,
        /// Cause.
        error: std::io::Error,
    },
    /// The file is not valid TOML.
    #[error("{path}: TOML syntax error: {message}\n  fix: correct the syntax at the place shown")]
    Syntax {
        /// File.
        path: PathBuf,
        /// Parser message, with line and column.
        message: String,
    },
    /// A key is missing, unknown, of the wrong type or has a non-physical value.
    #[error("{path}: {field}: {message}\n  fix: {fix}")]
    Field {
        /// File.
        path: PathBuf,
        /// Dotted key path.
        field: String,
        /// What is wrong.
        message: String,
        /// How to fix it.
        fix: String,
    },
    /// A `--set KEY=VALUE` override is malformed.
    #[error("{path}: override `{arg}`: {message}\n  fix: {fix}")]
    Override {
        /// File.
        path: PathBuf,
        /// The override as given.
        arg: String,
        /// What is wrong.
        message: String,
        /// How to fix it.
        fix: String,
    },
}

impl CaseFileError {
    /// The key at fault, if any.
    pub fn field(&self) -> Option<&str> {
        match self {
            CaseFileError::Field { field, .. } => Some(field),
            _ => None,
        }
    }
}

/// A loaded case: its name, source and typed description.
#[derive(Clone, Debug)]
pub struct LoadedCase {
    /// Case name (the `name` key, else the file stem).
    pub name: String,
    /// The file it came from.
    pub path: PathBuf,
    /// The description, overrides applied.
    pub spec: CaseSpec,
}

impl LoadedCase {
    /// Validates the case and resolves every value.
    pub fn resolve(&self) -> Result<Case, CaseFileError> {
        Case::resolve(&self.spec).map_err(|e| self.field_error(e))
    }

    /// Validates the case, makes sure that it fits in the memory this machine has free
    /// ([`crate::memory`]; nothing is allocated before) and sets the simulation up.
    pub fn simulation(&self) -> Result<Simulation, CaseFileError> {
        let case = self.resolve()?;
        let available =
            crate::memory::available().map_err(|(message, fix)| CaseFileError::Field {
                path: self.path.clone(),
                field: crate::memory::LIMIT_VAR.into(),
                message,
                fix,
            })?;
        if let Some((bytes, source)) = available {
            case.footprint()
                .check_memory(bytes, source.words())
                .map_err(|e| self.field_error(e))?;
        }
        Simulation::from_case(case).map_err(|e| self.field_error(e))
    }

    fn field_error(&self, e: CaseError) -> CaseFileError {
        CaseFileError::Field {
            path: self.path.clone(),
            field: e.field,
            message: e.message,
            fix: e.fix,
        }
    }
}

/// Reads `path`, applies `overrides` (`KEY=VALUE`, KEY a dotted path, VALUE a TOML value or
/// a bare string) and deserialises the case.
pub fn load(path: &Path, overrides: &[String]) -> Result<LoadedCase, CaseFileError> {
    let bytes = std::fs::read(path).map_err(|error| CaseFileError::Read {
        path: path.to_path_buf(),
        error,
    })?;
    let text = String::from_utf8(bytes).map_err(|e| CaseFileError::NotText {
        path: path.to_path_buf(),
        offset: e.utf8_error().valid_up_to(),
    })?;
    parse(&text, path, overrides)
}

/// Like [`load`], from text; `path` is only used in messages, for the default name and to
/// find the motion tables the case names (relative to its folder).
pub fn parse(text: &str, path: &Path, overrides: &[String]) -> Result<LoadedCase, CaseFileError> {
    parse_with_files(text, path, overrides, &|f| std::fs::read_to_string(f))
}

/// Reads the text of a file that a case names (a motion table).
pub type ReadFile<'a> = &'a dyn Fn(&Path) -> std::io::Result<String>;

/// Like [`parse`], with the motion tables read by `read` (given their path relative to the
/// case file's folder): a case embedded in a program can take them from the program too.
pub fn parse_with_files(
    text: &str,
    path: &Path,
    overrides: &[String],
    read: ReadFile<'_>,
) -> Result<LoadedCase, CaseFileError> {
    let mut table: toml::Table =
        text.parse()
            .map_err(|e: toml::de::Error| CaseFileError::Syntax {
                path: path.to_path_buf(),
                message: e.to_string().trim_end().to_string(),
            })?;
    for arg in overrides {
        apply_override(&mut table, arg).map_err(|(message, fix)| CaseFileError::Override {
            path: path.to_path_buf(),
            arg: arg.clone(),
            message,
            fix,
        })?;
    }
    let spec: CaseSpec = serde_path_to_error::deserialize(toml::Value::Table(table.clone()))
        .map_err(|e| {
            let field = match e.path().to_string() {
                p if p == "." => "(top level)".to_string(),
                p => p,
            };
            let raw = e.inner().message().to_string();
            let fix = fix_for(&raw);
            let message = reword(&raw, &table, e.path());
            CaseFileError::Field {
                path: path.to_path_buf(),
                field,
                message,
                fix,
            }
        })?;
    let mut spec = spec;
    read_wavemaker_table(&mut spec, path, read)?;
    read_body_tables(&mut spec, path, read)?;
    let name = spec.name.clone().unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "case".into())
    });
    Ok(LoadedCase {
        name,
        path: path.to_path_buf(),
        spec,
    })
}

/// For `[wavemaker] wave = "table"`, reads the `table` file (relative to the case file's
/// folder) into `samples`, so that the core gets the values and the resolved case records
/// them (a changed table then refuses `--resume`).
fn read_wavemaker_table(
    spec: &mut CaseSpec,
    path: &Path,
    read: ReadFile<'_>,
) -> Result<(), CaseFileError> {
    let Some(w) = spec.wavemaker.as_mut() else {
        return Ok(());
    };
    let (WaveKind::Table, Some(name)) = (w.wave, w.table.clone()) else {
        return Ok(());
    };
    let field_err = |message: String, fix: &str| CaseFileError::Field {
        path: path.to_path_buf(),
        field: "wavemaker.table".into(),
        message,
        fix: fix.into(),
    };
    if w.samples.is_some() {
        return Err(field_err(
            "both table and samples are given".into(),
            "give the motion as a file (table) or inline (samples), not both",
        ));
    }
    let file = path.parent().unwrap_or(Path::new("")).join(&name);
    let text = read(&file).map_err(|e| {
        field_err(
            format!("cannot read the motion table {}: {e}", file.display()),
            "give the path of a file of (t, x) rows relative to the case file",
        )
    })?;
    let samples = crate::gauges::parse_motion_table(&text).map_err(|m| {
        field_err(
            format!("{}: {m}", file.display()),
            "write one sample per line: t (s) and x (m), separated by a comma or spaces",
        )
    })?;
    w.samples = Some(samples);
    Ok(())
}

/// For every body whose motion names a `table` (a rotation's angles), reads the file
/// (relative to the case file's folder) into `samples`, as for the wavemaker.
fn read_body_tables(
    spec: &mut CaseSpec,
    path: &Path,
    read: ReadFile<'_>,
) -> Result<(), CaseFileError> {
    for (k, b) in spec.bodies.iter_mut().enumerate() {
        let m = &mut b.motion;
        let Some(name) = m.table.clone() else {
            continue;
        };
        let field = format!("bodies[{k}].motion.table");
        let field_err = |message: String, fix: &str| CaseFileError::Field {
            path: path.to_path_buf(),
            field: field.clone(),
            message,
            fix: fix.into(),
        };
        if m.samples.is_some() {
            return Err(field_err(
                "both table and samples are given".into(),
                "give the angles as a file (table) or inline (samples), not both",
            ));
        }
        let file = path.parent().unwrap_or(Path::new("")).join(&name);
        let text = read(&file).map_err(|e| {
            field_err(
                format!("cannot read the angle table {}: {e}", file.display()),
                "give the path of a file of (t, angle in degrees) rows relative to the case file",
            )
        })?;
        let samples = crate::gauges::parse_motion_table(&text).map_err(|msg| {
            field_err(
                format!("{}: {msg}", file.display()),
                "write one sample per line: t (s) and the angle (degrees), separated by a comma or spaces",
            )
        })?;
        m.samples = Some(samples);
    }
    Ok(())
}

/// The value at a deserialiser's error path in `table`, if it is there.
fn value_at<'a>(
    table: &'a toml::Table,
    path: &serde_path_to_error::Path,
) -> Option<&'a toml::Value> {
    use serde_path_to_error::Segment;
    let mut segs = path.iter();
    let Some(Segment::Map { key }) = segs.next() else {
        return None;
    };
    let mut cur = table.get(key)?;
    for s in segs {
        cur = match s {
            Segment::Map { key } => cur.as_table()?.get(key)?,
            Segment::Seq { index } => cur.as_array()?.get(*index)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// A TOML value as the user wrote it, shortened.
fn shown(v: &toml::Value) -> String {
    let s = match v {
        toml::Value::String(t) => format!("\"{}\"", t.escape_debug()),
        toml::Value::Table(_) => "a table".into(),
        other => other.to_string(),
    };
    if s.chars().count() > 60 {
        format!("{}…", s.chars().take(60).collect::<String>())
    } else {
        s
    }
}

/// The deserialiser's message in the case's words: what was expected, in plain terms, and
/// what was given. A name key (an enum) given a value that is not a string gets the list
/// of its names, found by asking the deserialiser again with a string there.
fn reword(message: &str, table: &toml::Table, path: &serde_path_to_error::Path) -> String {
    let given = value_at(table, path).map(shown);
    if message.contains("expected string only") || message.starts_with("wanted exactly 1 element") {
        let names = names_of(table, path);
        return match (names, given) {
            (Some(list), Some(g)) => format!("expected one of {list} (a name in quotes), got {g}"),
            (Some(list), None) => format!("expected one of {list} (a name in quotes)"),
            (None, Some(g)) => format!("expected a name in quotes, got {g}"),
            (None, None) => "expected a name in quotes".into(),
        };
    }
    if message.starts_with("invalid length ")
        && message.ends_with("expected fewer elements in array")
    {
        return match given {
            Some(g) => format!("too many values in the list, got {g}"),
            None => "too many values in the list".into(),
        };
    }
    if let Some(rest) = message.strip_prefix("invalid length ") {
        if let Some((_, n)) = rest.split_once(", expected an array of length ") {
            let what = format!("a list of {} values", n.trim());
            return match given {
                Some(g) => format!("expected {what}, got {g}"),
                None => format!("expected {what}"),
            };
        }
    }
    let Some(rest) = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "))
    else {
        return message.to_string();
    };
    let Some((_, expected)) = rest.split_once(", expected ") else {
        return message.to_string();
    };
    let expected = match expected.trim() {
        "u8" => "a whole number from 0 to 255".to_string(),
        "u16" | "u32" | "u64" | "usize" => "a whole number, 0 or more".to_string(),
        "i8" | "i16" | "i32" | "i64" | "isize" => "a whole number".to_string(),
        "f32" | "f64" => "a number".to_string(),
        "a boolean" => "true or false".to_string(),
        "a sequence" => "a list [...]".to_string(),
        "a string" => "a name or text in quotes".to_string(),
        other if other.starts_with("struct ") || other == "a map" => "a table".to_string(),
        other => other.to_string(),
    };
    match given {
        Some(g) => format!("expected {expected}, got {g}"),
        None => format!("expected {expected}"),
    }
}

/// "`a`, `b` or `c`": the names a name key takes, from the deserialiser's own list.
fn names_of(table: &toml::Table, path: &serde_path_to_error::Path) -> Option<String> {
    use serde_path_to_error::Segment;
    const PROBE: &str = "\u{1}not-a-name";
    let mut t = table.clone();
    let mut segs: Vec<&Segment> = path.iter().collect();
    let last = segs.pop()?;
    let mut cur: &mut toml::Value = match segs.first() {
        Some(Segment::Map { key }) => t.get_mut(key)?,
        None => {
            let Segment::Map { key } = last else {
                return None;
            };
            t.insert(key.clone(), toml::Value::String(PROBE.into()));
            return probe(t, PROBE);
        }
        _ => return None,
    };
    for s in segs.iter().skip(1) {
        cur = match s {
            Segment::Map { key } => cur.as_table_mut()?.get_mut(key)?,
            Segment::Seq { index } => cur.as_array_mut()?.get_mut(*index)?,
            _ => return None,
        };
    }
    match last {
        Segment::Map { key } => {
            cur.as_table_mut()?
                .insert(key.clone(), toml::Value::String(PROBE.into()));
        }
        Segment::Seq { index } => {
            *cur.as_array_mut()?.get_mut(*index)? = toml::Value::String(PROBE.into())
        }
        _ => return None,
    }
    probe(t, PROBE)
}

fn probe(t: toml::Table, probe: &str) -> Option<String> {
    let e = serde_path_to_error::deserialize::<_, CaseSpec>(toml::Value::Table(t)).err()?;
    let m = e.inner().message().to_string();
    let list = m.strip_prefix(&format!("unknown variant `{probe}`, expected "))?;
    Some(list.strip_prefix("one of ").unwrap_or(list).to_string())
}

fn fix_for(message: &str) -> String {
    if message.starts_with("unknown field") {
        "remove the key or correct its spelling (docs/case-format.md lists every key)".into()
    } else if message.starts_with("missing field") {
        "add the key (docs/case-format.md says what it means)".into()
    } else if message.contains("expected string only")
        || message.starts_with("wanted exactly 1 element")
    {
        "write one of the names listed, in quotes, e.g. shape = \"rectangle\"".into()
    } else if message.starts_with("invalid type") {
        "give a value of the expected type, e.g. 1.0 for a number, \"name\" for text".into()
    } else if message.starts_with("unknown variant") {
        "use one of the values listed".into()
    } else if message.starts_with("invalid length") {
        "give as many values as asked, e.g. [x, y] for a point".into()
    } else {
        "see docs/case-format.md".into()
    }
}

/// An override `KEY=VALUE` (or `KEY?=VALUE`) split into its dotted key, whether it is
/// optional, and its value text, both trimmed; the error is (what is wrong, the fix).
pub fn split_override(arg: &str) -> Result<(&str, bool, &str), (String, String)> {
    let Some((key, value)) = arg.split_once('=') else {
        return Err((
            "expected KEY=VALUE".into(),
            "write e.g. --set time.end=2.0".into(),
        ));
    };
    let key = key.trim();
    let (key, optional) = match key.strip_suffix('?') {
        Some(k) => (k.trim(), true),
        None => (key, false),
    };
    if key.is_empty() {
        return Err((
            "the key is empty".into(),
            "write e.g. --set time.end=2.0".into(),
        ));
    }
    Ok((key, optional, value.trim()))
}

/// Sets the dotted `KEY` of `table` to `VALUE`; array elements are addressed by index
/// (`phases.0.rho0`). Missing table keys are created. A key ending in `?` (`KEY?=VALUE`) is
/// optional: where its path does not exist (an index beyond a list, a missing table above
/// the last key), the override is skipped instead of refused (a study applies one override
/// to variants with and without a boom).
fn apply_override(table: &mut toml::Table, arg: &str) -> Result<(), (String, String)> {
    let (key, optional, value) = split_override(arg)?;
    let parsed: toml::Value = match format!("v = {value}").parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").expect("parsed key"),
        Err(_) => toml::Value::String(value.to_string()),
    };
    let parts: Vec<&str> = key.split('.').collect();
    if optional && !path_exists(table, &parts[..parts.len() - 1]) {
        return Ok(());
    }
    let mut root = toml::Value::Table(std::mem::take(table));
    let result = set_path(&mut root, &parts, parsed);
    if let toml::Value::Table(t) = root {
        *table = t;
    }
    result
}

/// True when every part of `parts` names an existing table key or list element.
fn path_exists(table: &toml::Table, parts: &[&str]) -> bool {
    let mut cur = match parts.first() {
        None => return true,
        Some(p) => match table.get(*p) {
            Some(v) => v,
            None => return false,
        },
    };
    for part in &parts[1..] {
        cur = match cur {
            toml::Value::Table(t) => match t.get(*part) {
                Some(v) => v,
                None => return false,
            },
            toml::Value::Array(a) => match part.parse::<usize>().ok().and_then(|i| a.get(i)) {
                Some(v) => v,
                None => return false,
            },
            _ => return false,
        };
    }
    true
}

fn set_path(
    root: &mut toml::Value,
    parts: &[&str],
    value: toml::Value,
) -> Result<(), (String, String)> {
    let mut cur = root;
    for (k, part) in parts.iter().enumerate() {
        let here = parts[..k].join(".");
        let last = k + 1 == parts.len();
        let next = match cur {
            toml::Value::Table(t) => {
                if last {
                    t.insert(part.to_string(), value);
                    return Ok(());
                }
                t.entry(part.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            }
            toml::Value::Array(a) => {
                let idx: usize = part.parse().map_err(|_| {
                    (
                        format!("`{here}` is a list; `{part}` is not an index"),
                        format!("address list elements by number, e.g. {here}.0"),
                    )
                })?;
                let len = a.len();
                let Some(elem) = a.get_mut(idx) else {
                    return Err((
                        format!("`{here}` has {len} elements, index {idx} is out of range"),
                        format!("use an index below {len}"),
                    ));
                };
                if last {
                    *elem = value;
                    return Ok(());
                }
                elem
            }
            _ => {
                return Err((
                    format!("`{here}` is a value, not a table"),
                    "override the value itself, not a key below it".into(),
                ))
            }
        };
        cur = next;
    }
    Ok(())
}
