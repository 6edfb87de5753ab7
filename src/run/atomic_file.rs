//! Files replaced whole or not at all: written to a temporary file beside the target, synced,
//! renamed over it (the old file stays whole until then), and the folder synced so that the
//! rename survives a crash. A failed write removes its temporary file.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::RunError;

/// Tests only: a file name whose atomic replacement aborts the process just before its rename.
pub const CRASH_BEFORE_RENAME: &str = "KILN_TEST_CRASH_BEFORE_RENAME";

/// The temporary file `path` is written through (`stats.csv` → `stats.csv.tmp`).
pub fn temporary_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_owned();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Replaces `path` with what `write` writes, atomically.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<(), RunError> {
    let tmp = temporary_path(path);
    let io = |p: &Path| {
        let p = p.to_owned();
        move |source| RunError::Io { path: p, source }
    };
    let written = (|| {
        let mut out = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        write(&mut out)?;
        out.flush()?;
        out.into_inner().map_err(|e| e.into_error())?.sync_all()
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(&tmp)(e));
    }
    // Fault injection for the tests: die here, the temporary file whole and not yet renamed,
    // as a kill at this instant would.
    if std::env::var_os(CRASH_BEFORE_RENAME)
        .is_some_and(|name| Some(name.as_os_str()) == path.file_name())
    {
        std::process::abort();
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(path)(e)
    })?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        // Best effort: not every file system lets a folder be opened for syncing.
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}
