//! Writing results: every file is written to a temporary name beside its target and renamed into
//! place when complete, so an interrupted run never leaves a half-written file under the final
//! name; and the one PNG encoder every image goes through ([`png`]).

pub mod png;

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The output folder cannot be created or written (bad input: the user chose it).
    #[error("output folder {path} cannot be used ({cause}); choose another with --out")]
    UnwritableDir {
        /// The folder.
        path: String,
        /// The operating system's reason.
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
        matches!(self, Self::UnwritableDir { .. })
    }
}

/// The temporary name a file is written under before the rename.
#[must_use]
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.partial-{}", std::process::id()))
}

/// Writes a file atomically: `write` fills a buffered writer on a temporary file that is renamed
/// to `path` only when `write` succeeds (else it is removed).
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), OutputError> {
    let tmp = temp_path(path);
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
    let fail = |e: std::io::Error| OutputError::UnwritableDir {
        path: dir.display().to_string(),
        cause: e.to_string(),
    };
    std::fs::create_dir_all(dir).map_err(fail)?;
    let probe = dir.join(format!(".spinwing-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(fail)?;
    let _ = std::fs::remove_file(probe);
    Ok(())
}

/// Creates the folder a file will be written into (nothing for a bare file name).
pub fn ensure_parent(file: &Path) -> Result<(), OutputError> {
    match file.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) => ensure_dir(dir),
        None => Ok(()),
    }
}
