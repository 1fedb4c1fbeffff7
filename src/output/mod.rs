//! Writing results: every file is written to a temporary name beside its target and renamed into
//! place when complete, so an interrupted run never leaves a half-written file under the final name.

use anyhow::Context;
use std::io::Write;
use std::path::{Path, PathBuf};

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
    write: impl FnOnce(&mut dyn Write) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let tmp = temp_path(path);
    let result = (|| {
        let file = std::fs::File::create(&tmp)
            .with_context(|| format!("creating {} (is the folder writable?)", tmp.display()))?;
        let mut w = std::io::BufWriter::new(file);
        write(&mut w)?;
        w.flush()?;
        w.get_ref().sync_all().ok();
        drop(w);
        std::fs::rename(&tmp, path).with_context(|| format!("renaming into {}", path.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.with_context(|| format!("writing {}", path.display()))
}

/// Writes bytes atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    write_atomic(path, |w| Ok(w.write_all(bytes)?))
}

/// The output folder cannot be created or written (bad input: exit code 2).
#[derive(Debug, thiserror::Error)]
#[error("output folder {path} cannot be used ({cause}); choose another with --out")]
pub struct UnwritableDir {
    /// The folder.
    pub path: String,
    /// The operating system's reason.
    pub cause: String,
}

/// Creates `dir` (and parents) and checks it is writable, naming the fix if it is not.
pub fn ensure_dir(dir: &Path) -> anyhow::Result<()> {
    let fail = |e: std::io::Error| UnwritableDir {
        path: dir.display().to_string(),
        cause: e.to_string(),
    };
    std::fs::create_dir_all(dir).map_err(fail)?;
    let probe = dir.join(format!(".spinwing-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(fail)?;
    let _ = std::fs::remove_file(probe);
    Ok(())
}
