//! The files a run writes at its end (analyses, plots, profiles, `summary.json`), all or none:
//! each is written under its own name into a staging folder inside the output folder, and only
//! once every one is whole are they renamed into place, in the order written (`summary.json`
//! last). A failed write (a full disk) removes the staging folder and names the file it was
//! writing; a killed run's leftover folder is removed by the next run into the folder.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use super::RunError;

/// The staging folder, inside the output folder (the same file system, so a rename moves).
pub const STAGING_FOLDER: &str = ".kiln-end-of-run";

/// The end-of-run files of one run, staged until [`EndOfRunFiles::commit`].
pub struct EndOfRunFiles {
    staging: PathBuf,
    /// Final paths, in the order staged.
    staged: RefCell<Vec<PathBuf>>,
    committed: bool,
}

impl EndOfRunFiles {
    /// A fresh staging folder in `output` (one a killed run left is removed first).
    pub fn new(output: &Path) -> Result<Self, RunError> {
        let staging = output.join(STAGING_FOLDER);
        remove_leftover(output);
        std::fs::create_dir_all(&staging).map_err(|source| RunError::Io {
            path: staging.clone(),
            source,
        })?;
        Ok(EndOfRunFiles {
            staging,
            staged: RefCell::new(Vec::new()),
            committed: false,
        })
    }

    /// Where the file that will be `path` is written now: the same name in the staging folder
    /// (plot backends choose their format by the extension, so the name is kept whole).
    pub fn stage(&self, path: &Path) -> PathBuf {
        let mut staged = self.staged.borrow_mut();
        if !staged.iter().any(|p| p == path) {
            staged.push(path.to_owned());
        }
        self.staging.join(path.file_name().unwrap_or_default())
    }

    /// Writes `contents` as the file that will be `path`; an error names `path`.
    pub fn write(&self, path: &Path, contents: impl AsRef<[u8]>) -> Result<(), RunError> {
        std::fs::write(self.stage(path), contents).map_err(|source| RunError::Io {
            path: path.to_owned(),
            source,
        })
    }

    /// Lets `write` write the file that will be `path` at the staged path it is given (a plot,
    /// an image); an error names `path`.
    pub fn write_with<E>(
        &self,
        path: &Path,
        write: impl FnOnce(&Path) -> Result<(), E>,
    ) -> Result<(), RunError>
    where
        E: Into<Box<dyn std::error::Error + Send + Sync>>,
    {
        write(&self.stage(path)).map_err(|e| RunError::Io {
            path: path.to_owned(),
            source: std::io::Error::other(e),
        })
    }

    /// Moves every staged file into place, in the order staged, and removes the staging
    /// folder. A file staged but never written (an analysis that found nothing to draw) is
    /// passed over.
    pub fn commit(mut self) -> Result<(), RunError> {
        for path in self.staged.borrow().iter() {
            let from = self.staging.join(path.file_name().unwrap_or_default());
            if !from.exists() {
                continue;
            }
            std::fs::rename(&from, path).map_err(|source| RunError::Io {
                path: path.clone(),
                source,
            })?;
        }
        self.committed = true;
        let _ = std::fs::remove_dir_all(&self.staging);
        Ok(())
    }
}

impl Drop for EndOfRunFiles {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// Removes the staging folder a killed run may have left in `output`.
pub fn remove_leftover(output: &Path) {
    let _ = std::fs::remove_dir_all(output.join(STAGING_FOLDER));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_reaches_the_folder_until_commit_and_a_dropped_set_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.csv");
        let b = dir.path().join("b.csv");
        {
            let files = EndOfRunFiles::new(dir.path()).unwrap();
            files.write(&a, "1\n").unwrap();
            files.write(&b, "2\n").unwrap();
            assert!(!a.exists() && !b.exists());
        }
        assert!(!a.exists() && !dir.path().join(STAGING_FOLDER).exists());
        let files = EndOfRunFiles::new(dir.path()).unwrap();
        files.write(&a, "1\n").unwrap();
        files.write_with(&b, |p| std::fs::write(p, "2\n")).unwrap();
        files.stage(&dir.path().join("never_written.png"));
        files.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "1\n");
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "2\n");
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 2, "only a.csv and b.csv: {left:?}");
    }
}
