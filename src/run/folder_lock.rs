//! One run per output folder: an advisory lock on `<folder>/.kiln.lock`, held for the life of
//! the run. Two runs writing one folder would interleave `stats.csv` and overwrite each other's
//! checkpoints; the second is refused at once instead. The lock is the operating system's
//! (`flock` on Unix), so it dies with its process: a lock file left by a killed run is taken
//! over, with a line saying whose it was.

use std::io::{Read, Seek, Write};
use std::path::Path;

use super::{io_err, RunError};

/// The lock file's name in the output folder.
pub const LOCK_FILE: &str = ".kiln.lock";

/// A held lock on an output folder, released when dropped (or when the process ends).
#[derive(Debug)]
pub struct FolderLock {
    file: std::fs::File,
}

impl FolderLock {
    /// Takes the lock on `folder` (created if missing), or refuses with who holds it.
    pub fn take(folder: &Path) -> Result<FolderLock, RunError> {
        std::fs::create_dir_all(folder).map_err(io_err(folder))?;
        let path = folder.join(LOCK_FILE);
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(io_err(&path))?;
        let mut holder = String::new();
        let _ = file.read_to_string(&mut holder);
        let holder = holder.trim().to_owned();
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(RunError::FolderInUse {
                    folder: folder.to_owned(),
                    holder: if holder.is_empty() {
                        "its lock file names no process".into()
                    } else {
                        holder
                    },
                })
            }
            Err(std::fs::TryLockError::Error(e)) => {
                // A file system without locks (some network mounts): run, but say so.
                eprintln!(
                    "kiln: {}: cannot lock ({e}); nothing stops a second run from writing the same folder",
                    path.display()
                );
            }
        }
        if !holder.is_empty() {
            eprintln!(
                "kiln: {} was left by a run that is no longer running ({holder}); taken over",
                path.display()
            );
        }
        let me = format!("process {} on {}", std::process::id(), host_name());
        file.set_len(0).map_err(io_err(&path))?;
        file.rewind().map_err(io_err(&path))?;
        file.write_all(me.as_bytes()).map_err(io_err(&path))?;
        Ok(FolderLock { file })
    }
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        // An empty lock file is a released one; the lock itself goes with the file handle.
        let _ = self.file.set_len(0);
    }
}

fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| std::fs::read_to_string("/etc/hostname"))
        .map(|h| h.trim().to_owned())
        .unwrap_or_else(|_| "this machine".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_on_a_held_folder_is_refused_and_a_released_one_is_taken() {
        let dir = std::env::temp_dir().join(format!("kiln-lock-{}", std::process::id()));
        let first = FolderLock::take(&dir).expect("first lock");
        let second = FolderLock::take(&dir);
        match second {
            Err(RunError::FolderInUse { holder, .. }) => {
                assert!(holder.contains(&std::process::id().to_string()), "{holder}")
            }
            other => panic!("expected FolderInUse, got {other:?}"),
        }
        drop(first);
        let again = FolderLock::take(&dir).expect("lock after release");
        drop(again);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
