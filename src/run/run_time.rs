//! A run's wall time across the sessions that ran it: `wall_time.csv` in the output folder
//! holds a row (step, wall seconds since step 0) for every state the run writes, so a session
//! that resumes a state adds its own time to the sessions before it. Kept apart from the state
//! files, which identical runs write byte for byte alike.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::{io_err, RunError};

/// File name of the wall-time record, in the output folder.
pub const WALL_TIME_FILE: &str = "wall_time.csv";
const HEADER: &str = "step,wall_s\n";

pub(super) struct RunTime {
    path: PathBuf,
    /// Wall seconds of the sessions before this one, where known: a fresh run has 0; a resumed
    /// one the row of the state it resumed (none where the record lacks it: removed, or a state
    /// taken from another run).
    earlier: Option<f64>,
    start: Instant,
}

impl RunTime {
    /// Starts the record of a fresh run (`resumed_step` None) or finds the resumed state's row.
    pub(super) fn open(output: &Path, resumed_step: Option<u64>) -> Result<Self, RunError> {
        let path = output.join(WALL_TIME_FILE);
        let earlier = match resumed_step {
            None => {
                std::fs::write(&path, HEADER).map_err(io_err(&path))?;
                Some(0.0)
            }
            Some(step) => std::fs::read_to_string(&path)
                .ok()
                .and_then(|text| wall_at(&text, step)),
        };
        Ok(RunTime {
            path,
            earlier,
            start: Instant::now(),
        })
    }

    /// Restarts this session's clock (when the stepping begins, after the set-up).
    pub(super) fn start(&mut self) {
        self.start = Instant::now();
    }

    /// The run's wall seconds so far, or at `session` seconds into this session.
    pub(super) fn total(&self, session: Option<f64>) -> Option<f64> {
        let session = session.unwrap_or_else(|| self.start.elapsed().as_secs_f64());
        self.earlier.map(|w| w + session)
    }

    /// Records the wall time of the state written at `step` (nothing where it is unknown).
    pub(super) fn written(&self, step: u64, session: Option<f64>) -> Result<(), RunError> {
        let Some(total) = self.total(session) else {
            return Ok(());
        };
        let mut file = std::fs::OpenOptions::new()
            .append(true)
            .create(true)
            .open(&self.path)
            .map_err(io_err(&self.path))?;
        writeln!(file, "{step},{total:.3}").map_err(io_err(&self.path))
    }
}

/// The wall time of the last row for `step` in a record's text.
fn wall_at(text: &str, step: u64) -> Option<f64> {
    text.lines()
        .skip(1)
        .filter_map(|line| {
            let (s, w) = line.split_once(',')?;
            Some((s.trim().parse::<u64>().ok()?, w.trim().parse::<f64>().ok()?))
        })
        .filter(|&(s, _)| s == step)
        .map(|(_, w)| w)
        .last()
}

#[cfg(test)]
mod tests {
    use super::wall_at;

    #[test]
    fn the_last_row_of_a_step_counts_and_damaged_rows_are_passed_over() {
        let text = "step,wall_s\n100,5.0\n200,9.5\nbroken\n200,12.25\n300,x\n";
        assert_eq!(wall_at(text, 200), Some(12.25));
        assert_eq!(wall_at(text, 100), Some(5.0));
        assert_eq!(wall_at(text, 300), None);
        assert_eq!(wall_at(text, 400), None);
    }
}
