//! Writing results so that nothing half-written is ever left under a final name.
//!
//! - One file: written to a temporary name beside its target (with the process id, so two runs
//!   side by side never share one) and renamed into place when complete ([`write_atomic`]).
//! - A set of files (trace + metrics, a sweep's CSV and plots, a PNG sequence): staged in a hidden
//!   folder inside the output folder and moved into place together on commit, stale files of an
//!   older, larger set removed ([`FileSet`]); dropped uncommitted (an error, Ctrl-C unwinding),
//!   nothing of it remains, and an output folder it had to create is removed again.
//! - Every temporary path is registered ([`temporaries`]) so that a signal handler can remove
//!   them all before the process exits ([`remove_temporaries`]).
//! - [`png`] is the one PNG encoder every image goes through.

pub mod png;

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The output folder cannot be created or written (bad input: the user chose it).
    #[error("output folder {path} cannot be used ({cause}); choose another with --out")]
    UnwritableDir {
        /// The folder.
        path: String,
        /// The reason.
        cause: String,
    },
    /// An output file's path cannot be used (bad input: the user chose it).
    #[error("output file {path} cannot be used ({cause}); choose another with --out")]
    BadFile {
        /// The file.
        path: String,
        /// The reason.
        cause: String,
    },
    /// Writing or renaming a file failed.
    #[error("writing {path}: {source}")]
    Write {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Encoding an image failed.
    #[error("encoding {what}: {source}")]
    Encode {
        /// What was encoded.
        what: String,
        /// The cause.
        source: image::ImageError,
    },
}

impl crate::InputError for OutputError {
    fn is_input_error(&self) -> bool {
        matches!(self, Self::UnwritableDir { .. } | Self::BadFile { .. })
    }
}

/// The temporary paths of this process that are not yet in place (files, staging folders, and
/// output folders to remove again if they are still empty).
fn registry() -> &'static Mutex<BTreeSet<PathBuf>> {
    static REGISTRY: Mutex<BTreeSet<PathBuf>> = Mutex::new(BTreeSet::new());
    &REGISTRY
}

/// Registers a temporary path written outside [`write_atomic`] and [`FileSet`] (e.g. a video an
/// external program writes), so a signal removes it too.
pub fn register_temporary(p: &Path) {
    register(p);
}

/// Unregisters a temporary path once it is in place or removed.
pub fn unregister_temporary(p: &Path) {
    unregister(p);
}

fn register(p: &Path) {
    if let Ok(mut r) = registry().lock() {
        r.insert(p.to_path_buf());
    }
}

fn unregister(p: &Path) {
    if let Ok(mut r) = registry().lock() {
        r.remove(p);
    }
}

/// The temporary paths not yet renamed into place or removed.
#[must_use]
pub fn temporaries() -> Vec<PathBuf> {
    registry()
        .lock()
        .map(|r| r.iter().cloned().collect())
        .unwrap_or_default()
}

/// Removes every registered temporary path (what a SIGINT or SIGTERM handler calls before the
/// process exits): temporary files and staging folders go, folders created for output that are
/// still empty go.
pub fn remove_temporaries() {
    let paths = match registry().lock() {
        Ok(mut r) => std::mem::take(&mut *r),
        Err(_) => return,
    };
    // Deepest first, so a staging folder goes before the output folder it sits in.
    for p in paths.iter().rev() {
        if p.is_dir() {
            if p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with(STAGING_PREFIX))
            {
                let _ = std::fs::remove_dir_all(p);
            } else {
                let _ = std::fs::remove_dir(p); // only if empty
            }
        } else {
            let _ = std::fs::remove_file(p);
        }
    }
}

/// The longest file name most file systems take, bytes.
const MAX_NAME: usize = 255;

/// The temporary name a file is written under before the rename (keeps the file's extension:
/// `.slowmo.mp4.partial-1234.mp4`, so programs that look at it see the format).
#[must_use]
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.partial-{}{ext}", std::process::id()))
}

/// Checks, before any work, that `path` can be written as a file: not an existing folder, a
/// name short enough for its temporary name, and a writable folder to put it in (the nearest
/// existing one, if its folder does not exist yet: nothing is created here).
pub fn check_file(path: &Path) -> Result<(), OutputError> {
    let bad = |cause: String| OutputError::BadFile {
        path: path.display().to_string(),
        cause,
    };
    if path.is_dir() {
        return Err(bad("it is an existing folder".into()));
    }
    let name_len = path.file_name().map_or(0, |n| n.len());
    if name_len == 0 {
        return Err(bad("it names no file".into()));
    }
    if temp_path(path).file_name().map_or(0, |n| n.len()) > MAX_NAME {
        return Err(bad(format!(
            "its name is {name_len} bytes, too long for its temporary name (at most {} bytes)",
            MAX_NAME - 24
        )));
    }
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) => check_dir(dir),
        None => check_dir(Path::new(".")),
    }
}

/// Checks, before any work, that `dir` can be written into: it is a writable folder, or it can be
/// created under the nearest existing folder, which must be writable. Nothing is created.
pub fn check_dir(dir: &Path) -> Result<(), OutputError> {
    let fail = |cause: String| OutputError::UnwritableDir {
        path: dir.display().to_string(),
        cause,
    };
    let mut existing = dir;
    loop {
        match std::fs::metadata(existing) {
            Ok(m) if m.is_dir() => break,
            Ok(_) => {
                return Err(fail(format!(
                    "{} is a file, not a folder",
                    existing.display()
                )));
            }
            // A link that leads nowhere (a loop, a missing target): creating the folder would
            // fail with a bare "File exists".
            Err(e)
                if std::fs::symlink_metadata(existing)
                    .is_ok_and(|m| m.file_type().is_symlink()) =>
            {
                return Err(fail(format!(
                    "{} is a symbolic link whose target cannot be reached ({e})",
                    existing.display()
                )));
            }
            Err(_) => match existing.parent().filter(|p| !p.as_os_str().is_empty()) {
                Some(p) => existing = p,
                None => {
                    existing = Path::new(".");
                    break;
                }
            },
        }
    }
    // Write permission on the folder where something will be created: try it with a probe file.
    let probe = existing.join(format!(".spinwing-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| fail(format!("{}: {e}", existing.display())))?;
    let _ = std::fs::remove_file(probe);
    Ok(())
}

/// Writes a file atomically: `write` fills a buffered writer on a temporary file that is renamed
/// to `path` only when `write` succeeds (else it is removed). Its folder must exist.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), OutputError> {
    let tmp = temp_path(path);
    register(&tmp);
    let result = (|| {
        let file = std::fs::File::create(&tmp)?;
        let mut w = std::io::BufWriter::new(file);
        write(&mut w)?;
        w.flush()?;
        w.get_ref().sync_all().ok();
        drop(w);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    unregister(&tmp);
    result.map_err(|source| OutputError::Write {
        path: path.display().to_string(),
        source,
    })
}

/// Writes bytes atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_atomic(path, |w| w.write_all(bytes))
}

/// Writes a value as pretty JSON with a final newline, atomically.
pub fn write_json<T: serde::Serialize + ?Sized>(path: &Path, value: &T) -> Result<(), OutputError> {
    write_atomic(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value).map_err(std::io::Error::other)?;
        writeln!(w)
    })
}

/// Creates `dir` (and parents) and checks it is writable, naming the fix if it is not.
pub fn ensure_dir(dir: &Path) -> Result<(), OutputError> {
    check_dir(dir)?;
    std::fs::create_dir_all(dir).map_err(|e| OutputError::UnwritableDir {
        path: dir.display().to_string(),
        cause: e.to_string(),
    })
}

/// Creates the folder a file will be written into (nothing for a bare file name).
pub fn ensure_parent(file: &Path) -> Result<(), OutputError> {
    match file.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) => ensure_dir(dir),
        None => Ok(()),
    }
}

/// The prefix of a [`FileSet`]'s staging folder.
const STAGING_PREFIX: &str = ".spinwing-partial-";

/// A set of files written together into one folder.
///
/// Files are written into a hidden staging folder inside the output folder; [`FileSet::commit`]
/// moves them all into place (one rename each, after all of them are complete) and removes any
/// file of an older set that this one replaces but no longer has (e.g. the frames past the end of
/// a shorter PNG sequence). Dropped uncommitted, the staging folder is removed, and so is the
/// output folder if this set created it and it is empty.
#[derive(Debug)]
pub struct FileSet {
    dir: PathBuf,
    staging: PathBuf,
    created: Vec<PathBuf>,
    files: Vec<String>,
    stale: Vec<PathBuf>,
    committed: bool,
}

impl FileSet {
    /// Starts a set in `dir` (created if missing, with its parents).
    pub fn begin(dir: &Path) -> Result<Self, OutputError> {
        check_dir(dir)?;
        // Remember every folder this creates, to remove them again if the set is abandoned.
        let mut created = Vec::new();
        let mut d = dir;
        while !d.as_os_str().is_empty() && !d.exists() {
            created.push(d.to_path_buf());
            match d.parent() {
                Some(p) => d = p,
                None => break,
            }
        }
        std::fs::create_dir_all(dir).map_err(|e| OutputError::UnwritableDir {
            path: dir.display().to_string(),
            cause: e.to_string(),
        })?;
        for c in &created {
            register(c);
        }
        static SERIAL: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let staging = dir.join(format!(
            "{STAGING_PREFIX}{}-{}",
            std::process::id(),
            SERIAL.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
        ));
        register(&staging);
        std::fs::create_dir(&staging).map_err(|e| OutputError::UnwritableDir {
            path: dir.display().to_string(),
            cause: e.to_string(),
        })?;
        Ok(Self {
            dir: dir.to_path_buf(),
            staging,
            created,
            files: Vec::new(),
            stale: Vec::new(),
            committed: false,
        })
    }

    /// The output folder.
    #[must_use]
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Where `name` (a relative path, `/`-separated) will be once committed.
    #[must_use]
    pub fn final_path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// Writes `name` (a relative path) into the set.
    pub fn write(
        &mut self,
        name: &str,
        write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> Result<PathBuf, OutputError> {
        let staged = self.staging.join(name);
        let fail = |source: std::io::Error| OutputError::Write {
            path: self.dir.join(name).display().to_string(),
            source,
        };
        if let Some(parent) = staged.parent() {
            std::fs::create_dir_all(parent).map_err(fail)?;
        }
        let result = (|| {
            let mut w = std::io::BufWriter::new(std::fs::File::create(&staged)?);
            write(&mut w)?;
            w.flush()
        })();
        result.map_err(fail)?;
        self.files.push(name.to_string());
        Ok(self.final_path(name))
    }

    /// Writes bytes as `name`.
    pub fn write_bytes(&mut self, name: &str, bytes: &[u8]) -> Result<PathBuf, OutputError> {
        self.write(name, |w| w.write_all(bytes))
    }

    /// Writes a value as pretty JSON as `name`.
    pub fn write_json<T: serde::Serialize + ?Sized>(
        &mut self,
        name: &str,
        value: &T,
    ) -> Result<PathBuf, OutputError> {
        self.write(name, |w| {
            serde_json::to_writer_pretty(&mut *w, value).map_err(std::io::Error::other)?;
            writeln!(w)
        })
    }

    /// On commit, also removes the files of the output folder whose names `stale` accepts and
    /// that this set does not write (an older, longer sequence's frames).
    pub fn replace_matching(&mut self, stale: impl Fn(&str) -> bool) {
        if let Ok(entries) = std::fs::read_dir(&self.dir) {
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                if stale(&name) && e.path().is_file() {
                    self.stale.push(e.path());
                }
            }
        }
    }

    /// Moves every file into place; returns their final paths, in the order written.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, OutputError> {
        let mut out = Vec::with_capacity(self.files.len());
        for name in &self.files {
            let target = self.dir.join(name);
            let fail = |source: std::io::Error| OutputError::Write {
                path: target.display().to_string(),
                source,
            };
            if let Some(parent) = target.parent() {
                std::fs::create_dir_all(parent).map_err(fail)?;
            }
            std::fs::rename(self.staging.join(name), &target).map_err(fail)?;
            out.push(target);
        }
        for s in &self.stale {
            if !out.contains(s) {
                let _ = std::fs::remove_file(s);
            }
        }
        let _ = std::fs::remove_dir_all(&self.staging);
        unregister(&self.staging);
        for c in &self.created {
            unregister(c);
        }
        self.committed = true;
        Ok(out)
    }
}

impl Drop for FileSet {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        let _ = std::fs::remove_dir_all(&self.staging);
        unregister(&self.staging);
        for c in &self.created {
            let _ = std::fs::remove_dir(c); // only if empty
            unregister(c);
        }
    }
}
