//! `stats.csv`: one row per statistics interval, flushed row by row so that a crash leaves
//! every complete row readable; on resume, the rows up to the resumed step are kept and the
//! rest (written after the state the run resumes from) dropped, so none is duplicated; the
//! kept rows replace the file atomically.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::{io_err, RunError};
use crate::stats::Stats;

pub(super) struct StatsLog {
    path: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
    /// Step of the last row written or kept.
    pub last_step: Option<u64>,
}

impl StatsLog {
    /// Creates the file with its header; on resume (`keep_to`), first keeps the whole rows
    /// of the existing file up to that step.
    pub(super) fn create(
        path: &Path,
        header: &str,
        keep_to: Option<u64>,
    ) -> Result<StatsLog, RunError> {
        let kept = match keep_to {
            Some(step) => kept_rows(path, header, step),
            None => Vec::new(),
        };
        // The kept rows replace the file in one rename: a kill at any point leaves either the
        // old file or the new one, never fewer rows than the resumed state had.
        super::atomic_file::write_atomically(path, |out| {
            writeln!(out, "{header}")?;
            for (_, row) in &kept {
                writeln!(out, "{row}")?;
            }
            Ok(())
        })?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(io_err(path))?;
        Ok(StatsLog {
            path: path.to_owned(),
            out: std::io::BufWriter::new(file),
            last_step: kept.last().map(|(step, _)| *step),
        })
    }

    pub(super) fn write(&mut self, stats: &Stats) -> Result<(), RunError> {
        stats
            .write_csv_row(&mut self.out)
            .and_then(|()| self.out.flush())
            .map_err(io_err(&self.path))?;
        self.last_step = Some(stats.step);
        Ok(())
    }
}

/// The rows of an existing statistics file with the same header, whole (every column, ended
/// by a newline) and at steps up to `step`.
fn kept_rows(path: &Path, header: &str, step: u64) -> Vec<(u64, String)> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    let mut lines = text.split_inclusive('\n');
    if lines.next().map(str::trim_end) != Some(header) {
        return Vec::new();
    }
    let columns = header.split(',').count();
    lines
        .filter(|l| l.ends_with('\n'))
        .map(str::trim_end)
        .filter(|l| l.split(',').count() == columns)
        .filter_map(|l| {
            let s = l.split(',').next()?.parse::<u64>().ok()?;
            (s <= step).then(|| (s, l.to_owned()))
        })
        .collect()
}
