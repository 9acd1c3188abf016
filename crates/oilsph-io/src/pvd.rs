//! ParaView `.pvd` collections: a time series of snapshot files.
//!
//! A `.pvd` file lists `(time, file)` pairs; opening it in ParaView loads the snapshots as one
//! time-dependent data set:
//!
//! ```xml
//! <?xml version="1.0"?>
//! <VTKFile type="Collection" version="0.1" byte_order="LittleEndian">
//!   <Collection>
//!     <DataSet timestep="0e0" group="" part="0" file="snap_000000.vtu"/>
//!     <DataSet timestep="1.25e-3" group="" part="0" file="snap_000001.vtu"/>
//!   </Collection>
//! </VTKFile>
//! ```
//!
//! Times are written with Rust's `{:e}` formatting of `f64`, the shortest text that parses back
//! to the identical value, so a series read with [`PvdSeries::read`] equals the one written.
//! File names are stored as given (relative to the `.pvd` file's directory, by ParaView's
//! convention) and XML-escaped.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::atomic::write_atomic;

/// Errors from reading or writing a `.pvd` file; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum PvdError {
    /// Reading or writing the file failed.
    #[error("{}: {error}", path.display())]
    Io {
        /// The `.pvd` file.
        path: PathBuf,
        /// The underlying error.
        error: std::io::Error,
    },
    /// The file is not a `.pvd` collection this parser understands.
    #[error("{}:{line}: {message}", path.display())]
    Parse {
        /// The `.pvd` file.
        path: PathBuf,
        /// 1-based line number of the problem.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// An entry's time is NaN or infinite, which ParaView cannot order.
    #[error("{}: entry {index} (file `{file}`) has non-finite time {time}", path.display())]
    NonFiniteTime {
        /// The `.pvd` file.
        path: PathBuf,
        /// Index of the entry in the series.
        index: usize,
        /// The entry's file name.
        file: String,
        /// The offending time.
        time: f64,
    },
}

/// An ordered list of `(time, file)` snapshot entries, written as a ParaView `.pvd` file.
///
/// Entries keep the order in which they were pushed (ParaView sorts by time itself).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PvdSeries {
    entries: Vec<(f64, String)>,
}

impl PvdSeries {
    /// An empty series.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a snapshot at simulation time `time`, stored in `relative_file_name` (a path
    /// relative to the directory of the `.pvd` file, with `/` separators).
    pub fn push(&mut self, time: f64, relative_file_name: impl Into<String>) {
        self.entries.push((time, relative_file_name.into()));
    }

    /// The entries, in push (or file) order.
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether the series has no entries.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Removes every entry whose time is greater than `time` (and any with a NaN time).
    ///
    /// Meant for resuming from a checkpoint at `time`: snapshots written after the checkpoint by
    /// the interrupted run are dropped from the series before the resumed run appends its own.
    pub fn truncate_after(&mut self, time: f64) {
        self.entries.retain(|(t, _)| *t <= time);
    }

    /// The `.pvd` document as text (what [`write`](Self::write) puts in the file).
    ///
    /// Non-finite times are printed as Rust prints them (`NaN`, `inf`); `write` rejects them.
    pub fn to_xml_string(&self) -> String {
        let mut s = String::with_capacity(128 + 80 * self.entries.len());
        s.push_str("<?xml version=\"1.0\"?>\n");
        s.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
        s.push_str("  <Collection>\n");
        for (time, file) in &self.entries {
            // Writing to a String cannot fail.
            let _ = writeln!(
                s,
                "    <DataSet timestep=\"{time:e}\" group=\"\" part=\"0\" file=\"{}\"/>",
                escape_attr(file)
            );
        }
        s.push_str("  </Collection>\n");
        s.push_str("</VTKFile>\n");
        s
    }

    /// Writes the series to `path` atomically.
    ///
    /// # Errors
    /// [`PvdError::NonFiniteTime`] if an entry's time is NaN or infinite (nothing is written),
    /// or [`PvdError::Io`].
    pub fn write(&self, path: &Path) -> Result<(), PvdError> {
        if let Some((index, (time, file))) = self
            .entries
            .iter()
            .enumerate()
            .find(|(_, (t, _))| !t.is_finite())
        {
            return Err(PvdError::NonFiniteTime {
                path: path.to_path_buf(),
                index,
                file: file.clone(),
                time: *time,
            });
        }
        write_atomic(path, self.to_xml_string().as_bytes()).map_err(|error| PvdError::Io {
            path: path.to_path_buf(),
            error,
        })
    }

    /// Reads a `.pvd` file written by [`write`](Self::write) (or a similar one: attributes in
    /// any order, single or double quotes, one or more `DataSet` elements per line).
    ///
    /// Only `timestep` and `file` are used; `part` and `group` are ignored, so a multi-part
    /// collection gives one entry per `DataSet` element.
    ///
    /// # Errors
    /// [`PvdError::Io`] if the file cannot be read, [`PvdError::Parse`] if it is not a
    /// collection or a `DataSet` element lacks or has a malformed `timestep` or `file`.
    pub fn read(path: &Path) -> Result<Self, PvdError> {
        let text = std::fs::read_to_string(path).map_err(|error| PvdError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        Self::parse(&text).map_err(|(line, message)| PvdError::Parse {
            path: path.to_path_buf(),
            line,
            message,
        })
    }

    /// Parses `.pvd` text; on error returns the 1-based line and a message.
    fn parse(text: &str) -> Result<Self, (usize, String)> {
        let line_of = |pos: usize| text[..pos].matches('\n').count() + 1;
        let Some(vtk_pos) = find_tag(text, 0, "VTKFile") else {
            return Err((1, "no <VTKFile> element".to_string()));
        };
        let (vtk_attrs, _) =
            parse_tag(text, vtk_pos, "VTKFile").map_err(|m| (line_of(vtk_pos), m))?;
        match attr(&vtk_attrs, "type") {
            Some("Collection") => {}
            other => {
                return Err((
                    line_of(vtk_pos),
                    format!("VTKFile type is {other:?}, expected \"Collection\""),
                ))
            }
        }
        if find_tag(text, vtk_pos, "Collection").is_none() {
            return Err((line_of(vtk_pos), "no <Collection> element".to_string()));
        }

        let mut series = PvdSeries::new();
        let mut pos = vtk_pos;
        while let Some(start) = find_tag(text, pos, "DataSet") {
            let line = line_of(start);
            let (attrs, end) = parse_tag(text, start, "DataSet").map_err(|m| (line, m))?;
            let timestep = attr(&attrs, "timestep")
                .ok_or_else(|| (line, "DataSet without a timestep attribute".to_string()))?;
            let time: f64 = timestep
                .trim()
                .parse()
                .map_err(|_| (line, format!("timestep {timestep:?} is not a number")))?;
            let file = attr(&attrs, "file")
                .ok_or_else(|| (line, "DataSet without a file attribute".to_string()))?;
            if file.is_empty() {
                return Err((line, "DataSet with an empty file attribute".to_string()));
            }
            series.push(time, file);
            pos = end;
        }
        Ok(series)
    }
}

/// Escapes a string for use inside a double-quoted XML attribute.
fn escape_attr(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if c.is_control() => {
                let _ = write!(out, "&#{};", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out
}

/// Resolves the five predefined XML entities and numeric character references.
fn unescape_attr(s: &str) -> Result<String, String> {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(amp) = rest.find('&') {
        out.push_str(&rest[..amp]);
        let after = &rest[amp + 1..];
        let semi = after
            .find(';')
            .ok_or_else(|| format!("unterminated entity in {s:?}"))?;
        let entity = &after[..semi];
        let c = match entity {
            "amp" => '&',
            "lt" => '<',
            "gt" => '>',
            "quot" => '"',
            "apos" => '\'',
            _ => {
                let code =
                    if let Some(hex) = entity.strip_prefix("#x").or(entity.strip_prefix("#X")) {
                        u32::from_str_radix(hex, 16).ok()
                    } else if let Some(dec) = entity.strip_prefix('#') {
                        dec.parse().ok()
                    } else {
                        None
                    };
                code.and_then(char::from_u32)
                    .ok_or_else(|| format!("unknown entity &{entity}; in {s:?}"))?
            }
        };
        out.push(c);
        rest = &after[semi + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

/// Byte position of the next `<name` start tag (followed by whitespace, `/` or `>`) at or
/// after `from`.
fn find_tag(text: &str, from: usize, name: &str) -> Option<usize> {
    let pattern = format!("<{name}");
    let mut pos = from;
    while let Some(off) = text[pos..].find(&pattern) {
        let start = pos + off;
        let next = text[start + pattern.len()..].chars().next();
        if matches!(next, Some(c) if c.is_whitespace() || c == '/' || c == '>') {
            return Some(start);
        }
        pos = start + pattern.len();
    }
    None
}

/// Parses the attributes of the start tag `<name ...>` or `<name .../>` at `start`; returns
/// them (unescaped, in order) and the byte position just after the tag.
fn parse_tag(
    text: &str,
    start: usize,
    name: &str,
) -> Result<(Vec<(String, String)>, usize), String> {
    let bytes = text.as_bytes();
    let mut i = start + 1 + name.len();
    let mut attrs = Vec::new();
    loop {
        while i < bytes.len() && bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        match bytes.get(i) {
            None => return Err(format!("unterminated <{name}> tag")),
            Some(b'>') => return Ok((attrs, i + 1)),
            Some(b'/') if bytes.get(i + 1) == Some(&b'>') => return Ok((attrs, i + 2)),
            Some(_) => {}
        }
        let key_start = i;
        while i < bytes.len()
            && !bytes[i].is_ascii_whitespace()
            && !matches!(bytes[i], b'=' | b'>' | b'/')
        {
            i += 1;
        }
        let key = &text[key_start..i];
        while i < bytes.len() && bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        if key.is_empty() || bytes.get(i) != Some(&b'=') {
            return Err(format!("malformed attribute in <{name}> tag"));
        }
        i += 1;
        while i < bytes.len() && bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        let quote = match bytes.get(i) {
            Some(&q @ (b'"' | b'\'')) => q,
            _ => return Err(format!("attribute {key} in <{name}> is not quoted")),
        };
        i += 1;
        let value_start = i;
        while i < bytes.len() && bytes[i] != quote {
            i += 1;
        }
        if i >= bytes.len() {
            return Err(format!("unterminated value of attribute {key} in <{name}>"));
        }
        let value = unescape_attr(&text[value_start..i])?;
        attrs.push((key.to_string(), value));
        i += 1;
    }
}

fn attr<'a>(attrs: &'a [(String, String)], key: &str) -> Option<&'a str> {
    attrs
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;
    use std::sync::atomic::{AtomicUsize, Ordering};

    fn scratch_dir(tag: &str) -> PathBuf {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "oilsph-io-pvd-{}-{}-{}",
            std::process::id(),
            tag,
            n
        ));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn sample() -> PvdSeries {
        let mut s = PvdSeries::new();
        s.push(0.0, "snap_000000.vtu");
        s.push(0.1 + 0.2, "snap_000001.vtu"); // 0.30000000000000004: needs all 17 digits
        s.push(1.0 / 3.0, String::from("sub dir/snap_000002.vtu"));
        s.push(1e-300, "tiny.vtu");
        s.push(-2.5e12, "a&b<c>\"d'e.vtu");
        s.push(f64::MIN_POSITIVE / 4.0, "subnormal.vtu");
        s
    }

    #[test]
    fn format_matches_paraview_collection() {
        let mut s = PvdSeries::new();
        s.push(0.0, "snap_000000.vtu");
        s.push(1.25e-3, "snap_000001.vtu");
        let expected = "<?xml version=\"1.0\"?>\n\
            <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  \
            <Collection>\n    \
            <DataSet timestep=\"0e0\" group=\"\" part=\"0\" file=\"snap_000000.vtu\"/>\n    \
            <DataSet timestep=\"1.25e-3\" group=\"\" part=\"0\" file=\"snap_000001.vtu\"/>\n  \
            </Collection>\n\
            </VTKFile>\n";
        assert_eq!(s.to_xml_string(), expected);
    }

    #[test]
    fn write_then_read_round_trips_exactly() {
        let dir = scratch_dir("roundtrip");
        let path = dir.join("series.pvd");
        let s = sample();
        s.write(&path).unwrap();
        let back = PvdSeries::read(&path).unwrap();
        assert_eq!(back.len(), s.len());
        for ((t0, f0), (t1, f1)) in s.entries().iter().zip(back.entries()) {
            assert_eq!(t0.to_bits(), t1.to_bits(), "time {t0} read back as {t1}");
            assert_eq!(f0, f1);
        }
        assert_eq!(back, s);
        // No temporary file is left next to the series.
        let names: Vec<String> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec!["series.pvd".to_string()]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn resume_appends_to_a_read_series() {
        let dir = scratch_dir("resume");
        let path = dir.join("run.pvd");
        let mut s = PvdSeries::new();
        for i in 0..5 {
            s.push(f64::from(i) * 0.5, format!("snap_{i:06}.vtu"));
        }
        s.write(&path).unwrap();

        // Resume from a checkpoint at t = 1.0: later snapshots are dropped, then continued.
        let mut resumed = PvdSeries::read(&path).unwrap();
        resumed.truncate_after(1.0);
        assert_eq!(resumed.len(), 3);
        resumed.push(1.5, "snap_000003.vtu");
        resumed.write(&path).unwrap();
        let back = PvdSeries::read(&path).unwrap();
        let times: Vec<f64> = back.entries().iter().map(|e| e.0).collect();
        assert_eq!(times, [0.0, 0.5, 1.0, 1.5]);
        assert_eq!(back.entries()[3].1, "snap_000003.vtu");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn empty_series_round_trips() {
        let dir = scratch_dir("empty");
        let path = dir.join("e.pvd");
        PvdSeries::new().write(&path).unwrap();
        let back = PvdSeries::read(&path).unwrap();
        assert!(back.is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn parses_foreign_layout() {
        // Attributes reordered, single quotes, several elements on one line, no group/part,
        // an extra non-DataSet element with a similar name.
        let text = "<?xml version='1.0'?>\n<VTKFile byte_order='LittleEndian' type='Collection'>\n\
            <Collection><DataSetX junk='1'/>\n\
            <DataSet file='a.vtu' timestep=' 2 '/><DataSet\n part=\"0\" timestep=\"3.5\" file=\"b&amp;c.vtu\" />\n\
            </Collection></VTKFile>";
        let s = PvdSeries::parse(text).unwrap();
        assert_eq!(
            s.entries(),
            &[(2.0, "a.vtu".to_string()), (3.5, "b&c.vtu".to_string())]
        );
    }

    #[test]
    fn malformed_files_are_rejected_with_line_numbers() {
        let bad = [
            ("<Foo/>", 1, "no <VTKFile>"),
            (
                "<VTKFile type=\"UnstructuredGrid\">\n<Collection/></VTKFile>",
                1,
                "expected \"Collection\"",
            ),
            ("<VTKFile type=\"Collection\">\n</VTKFile>", 1, "no <Collection>"),
            (
                "<VTKFile type=\"Collection\"><Collection>\n\n<DataSet file=\"a.vtu\"/>",
                3,
                "without a timestep",
            ),
            (
                "<VTKFile type=\"Collection\"><Collection>\n<DataSet timestep=\"x\" file=\"a.vtu\"/>",
                2,
                "not a number",
            ),
            (
                "<VTKFile type=\"Collection\"><Collection>\n<DataSet timestep=\"1\"/>",
                2,
                "without a file",
            ),
            (
                "<VTKFile type=\"Collection\"><Collection>\n<DataSet timestep=\"1\" file=\"a.vtu",
                2,
                "unterminated value",
            ),
            (
                "<VTKFile type=\"Collection\"><Collection>\n<DataSet timestep=1 file=\"a\"/>",
                2,
                "not quoted",
            ),
            (
                "<VTKFile type=\"Collection\"><Collection>\n<DataSet timestep=\"1\" file=\"a&bogus;\"/>",
                2,
                "unknown entity",
            ),
        ];
        for (text, want_line, want_msg) in bad {
            let (line, msg) = PvdSeries::parse(text).unwrap_err();
            assert_eq!(line, want_line, "{text:?}: {msg}");
            assert!(msg.contains(want_msg), "{text:?}: {msg}");
        }
    }

    #[test]
    fn read_errors_name_the_path() {
        let dir = scratch_dir("readerr");
        let missing = dir.join("missing.pvd");
        let err = PvdSeries::read(&missing).unwrap_err();
        assert!(matches!(err, PvdError::Io { .. }), "{err:?}");
        assert!(err.to_string().contains("missing.pvd"), "{err}");

        let garbage = dir.join("garbage.pvd");
        fs::write(&garbage, "not xml at all").unwrap();
        let err = PvdSeries::read(&garbage).unwrap_err();
        assert!(matches!(err, PvdError::Parse { line: 1, .. }), "{err:?}");
        assert!(err.to_string().contains("garbage.pvd"), "{err}");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn non_finite_time_is_rejected_and_nothing_is_written() {
        let dir = scratch_dir("nan");
        let path = dir.join("nan.pvd");
        let mut s = PvdSeries::new();
        s.push(0.0, "a.vtu");
        s.push(f64::NAN, "b.vtu");
        let err = s.write(&path).unwrap_err();
        assert!(
            matches!(err, PvdError::NonFiniteTime { index: 1, .. }),
            "{err:?}"
        );
        assert!(!path.exists());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn truncate_after_drops_later_and_nan_entries() {
        let mut s = PvdSeries::new();
        s.push(0.0, "a");
        s.push(2.0, "c");
        s.push(1.0, "b");
        s.push(f64::NAN, "n");
        s.truncate_after(1.0);
        assert_eq!(
            s.entries(),
            &[(0.0, "a".to_string()), (1.0, "b".to_string())]
        );
    }
}
