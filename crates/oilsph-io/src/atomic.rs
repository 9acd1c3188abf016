//! Atomic file writes: a reader never sees a half-written file.
//!
//! The content is first written to a sibling temporary file named `.<name>.<tag>.tmp` in the
//! same directory as the target (`<tag>` names the writer: its process's id, the time that
//! process first wrote, and the thread's number in it), and that file is then renamed over the target. A rename within one
//! directory is atomic on POSIX file systems (and replaces the target on Windows), so the target
//! path holds either the complete old content or the complete new content, never a mixture.
//!
//! If writing fails, the temporary file is removed (best effort) and the target is left as it
//! was. A temporary file left behind by a killed process is simply overwritten by the next
//! write to the same target from the same process.
//!
//! Two processes or threads writing the *same* target at the same time (two
//! `oilsph study run --only` sharing a study folder, each writing its plan) write their own
//! temporary files, and the
//! target holds one of the complete contents: with one shared temporary name, one process's
//! rename took the other's file away and the other failed with "No such file or directory".

use std::ffi::OsString;
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically (temporary sibling file, then rename).
///
/// The data is not fsynced: after a process crash the file is complete or absent, but after a
/// power loss the newest content may be lost. Use [`write_atomic_durable`] where that matters.
///
/// # Errors
/// Any I/O error from creating, writing or renaming the temporary file, or
/// [`io::ErrorKind::InvalidInput`] if `path` has no file name (for example `/` or `..`).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_impl(path, false, |w| w.write_all(bytes))
}

/// Like [`write_atomic`], but also fsyncs the file before the rename and (on Unix) the parent
/// directory after it, so the new content survives a power loss once this returns.
///
/// # Errors
/// As [`write_atomic`], plus errors from `fsync`.
pub fn write_atomic_durable(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_impl(path, true, |w| w.write_all(bytes))
}

/// Writes to `path` atomically through a closure that streams the content into a buffered
/// writer; the file appears at `path` only if the closure returns `Ok`.
///
/// Not fsynced, like [`write_atomic`].
///
/// # Errors
/// The closure's error (the target is then left untouched and the temporary file removed), or
/// any error [`write_atomic`] can return.
pub fn write_atomic_with<F>(path: &Path, write: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    write_impl(path, false, write)
}

/// The temporary sibling `.<name>.<tag>.tmp` used by this thread while writing `path`.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] if `path` has no file name.
pub fn temp_path_for(path: &Path) -> io::Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "cannot write atomically to {}: no file name",
                path.display()
            ),
        )
    })?;
    let mut tmp_name = OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".{}.tmp", writer_tag()));
    Ok(path.with_file_name(tmp_name))
}

/// This process's tag and the calling thread's number in it.
fn writer_tag() -> String {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(0);
    thread_local! {
        static THREAD: u64 = NEXT.fetch_add(1, Ordering::Relaxed);
    }
    THREAD.with(|t| format!("{}-{t}", process_tag()))
}

/// This process's id and the time (ns since the epoch) at which it first wrote, in hex:
/// unique among the processes that share a folder, also across machines.
fn process_tag() -> &'static str {
    static TAG: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    TAG.get_or_init(|| {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        format!("{:x}-{nanos:x}", std::process::id())
    })
}

fn write_impl<F>(path: &Path, durable: bool, write: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let tmp = temp_path_for(path)?;
    let result = write_then_rename(path, &tmp, durable, write);
    if result.is_err() {
        // Best effort: the original error is more useful than a failure to clean up.
        let _ = fs::remove_file(&tmp);
    }
    result
}

fn write_then_rename<F>(path: &Path, tmp: &Path, durable: bool, write: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let file = File::create(tmp)?;
    let mut writer = BufWriter::new(file);
    write(&mut writer)?;
    let file = writer
        .into_inner()
        .map_err(io::IntoInnerError::into_error)?;
    if durable {
        file.sync_all()?;
    }
    drop(file);
    fs::rename(tmp, path)?;
    if durable {
        sync_parent_dir(path)?;
    }
    Ok(())
}

#[cfg(unix)]
fn sync_parent_dir(path: &Path) -> io::Result<()> {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    File::open(parent)?.sync_all()
}

#[cfg(not(unix))]
fn sync_parent_dir(_path: &Path) -> io::Result<()> {
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// A fresh, empty directory under the system temp dir, unique per test.
    fn scratch_dir(tag: &str) -> PathBuf {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "oilsph-io-atomic-{}-{}-{}",
            std::process::id(),
            tag,
            n
        ));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn dir_entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn temp_name_is_hidden_sibling() {
        let tag = writer_tag();
        let tmp = temp_path_for(Path::new("out/snap_0001.vtu")).unwrap();
        assert_eq!(tmp, Path::new(&format!("out/.snap_0001.vtu.{tag}.tmp")));
        let tmp = temp_path_for(Path::new("a.pvd")).unwrap();
        assert_eq!(tmp, Path::new(&format!(".a.pvd.{tag}.tmp")));
        assert!(tag.starts_with(&format!("{:x}-", std::process::id())));
    }

    /// Writers racing on one target each succeed, and it ends with one whole content.
    #[test]
    fn concurrent_writers_of_one_target_do_not_interfere() {
        let dir = scratch_dir("race");
        let target = dir.join("plan.json");
        let contents: Vec<String> = (0..4).map(|k| format!("{k}").repeat(4096)).collect();
        std::thread::scope(|s| {
            for c in &contents {
                let target = &target;
                s.spawn(move || {
                    for _ in 0..200 {
                        write_atomic(target, c.as_bytes()).expect("every write succeeds");
                    }
                });
            }
        });
        let end = fs::read_to_string(&target).unwrap();
        assert!(contents.contains(&end));
        assert_eq!(dir_entries(&dir), vec!["plan.json".to_string()]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn path_without_file_name_is_rejected() {
        let err = write_atomic(Path::new("/"), b"x").unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
        let err = temp_path_for(Path::new("..")).unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
    }

    #[test]
    fn writes_content_and_leaves_no_temp_file() {
        let dir = scratch_dir("plain");
        let target = dir.join("data.bin");
        write_atomic(&target, b"hello world").unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"hello world");
        assert_eq!(dir_entries(&dir), vec!["data.bin".to_string()]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn durable_write_replaces_existing_file() {
        let dir = scratch_dir("durable");
        let target = dir.join("data.bin");
        fs::write(&target, b"old content that is longer").unwrap();
        write_atomic_durable(&target, b"new").unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"new");
        assert_eq!(dir_entries(&dir), vec!["data.bin".to_string()]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn streaming_write_and_stale_temp_file_is_overwritten() {
        let dir = scratch_dir("stream");
        let target = dir.join("s.txt");
        // A temp file left behind by a killed writer must not block the next write.
        fs::write(temp_path_for(&target).unwrap(), b"stale garbage").unwrap();
        write_atomic_with(&target, |w| {
            for i in 0..3 {
                writeln!(w, "line {i}")?;
            }
            Ok(())
        })
        .unwrap();
        assert_eq!(
            fs::read_to_string(&target).unwrap(),
            "line 0\nline 1\nline 2\n"
        );
        assert_eq!(dir_entries(&dir), vec!["s.txt".to_string()]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failing_writer_keeps_old_file_and_removes_temp() {
        let dir = scratch_dir("fail");
        let target = dir.join("keep.txt");
        fs::write(&target, b"original").unwrap();
        let err = write_atomic_with(&target, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("simulated failure"))
        })
        .unwrap_err();
        assert_eq!(err.to_string(), "simulated failure");
        assert_eq!(fs::read(&target).unwrap(), b"original");
        assert_eq!(dir_entries(&dir), vec!["keep.txt".to_string()]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn missing_directory_is_an_error() {
        let dir = scratch_dir("missing");
        let target = dir.join("no_such_dir").join("f.txt");
        let err = write_atomic(&target, b"x").unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::NotFound);
        assert!(!target.exists());
        fs::remove_dir_all(&dir).unwrap();
    }
}
