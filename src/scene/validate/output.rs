//! `[output]` besides images: the snapshot schedule every series shares, VTK series and
//! checkpoints.

use std::path::PathBuf;

use super::{Checker, SceneError};
use crate::scene::file::OutputFile;
use crate::scene::output::{Checkpoints, VtkSeries, DEFAULT_CHECKPOINT_MINUTES};
use crate::scene::{Container, TimeControl};

/// The most snapshots (images or VTK frames) one series may write: beyond it, a folder of
/// files no one opens, and gigabytes.
pub const MAX_SNAPSHOTS: u64 = 100_000;

impl Checker<'_> {
    /// A series' name, the stem of its files (`<name>_<step>.png`): letters, digits, `_` and
    /// `-`, short enough that every file name fits any file system (255 bytes).
    pub(super) fn file_stem(&self, key: &str, name: &str) -> Result<(), SceneError> {
        let plain = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
        if name.is_empty() || name.len() > 200 || !name.chars().all(plain) {
            return Err(self.bad(
                key,
                format!("\"{name}\""),
                "a file name stem: 1 to 200 letters, digits, _ and - only",
            ));
        }
        Ok(())
    }

    /// The steps of a snapshot schedule: `every` [s], `every_revolutions` (tumblers, counted
    /// from the end of settling) or `at` = [times in s]; `prefix` names the table in messages.
    pub(super) fn schedule(
        &self,
        prefix: &str,
        schedule: (Option<f64>, Option<f64>, Option<&[f64]>),
        time: &TimeControl,
        container: &Container,
    ) -> Result<Vec<u64>, SceneError> {
        let key = |field: &str| format!("{prefix}.{field}");
        let dt = time.dt;
        let end = time.total_steps;
        // Counted before anything is listed: an interval of one step over a long run would
        // be millions of files.
        let too_many = |what: &str, value: f64, count: u64| {
            self.bad(
                key(what),
                value,
                format!(
                    "writes {count} snapshots over the run, more than {MAX_SNAPSHOTS}; raise the interval"
                ),
            )
        };
        let every_steps = |every: f64, what: &str| -> Result<Vec<u64>, SceneError> {
            let n = (every / dt).round();
            if !(every.is_finite() && n >= 1.0) {
                return Err(self.bad(
                    key(what),
                    every,
                    "must be a positive interval of at least one time step",
                ));
            }
            let n = n as u64;
            if end / n > MAX_SNAPSHOTS {
                return Err(too_many(what, every, end / n));
            }
            Ok((1..=end / n).map(|m| m * n).collect())
        };
        let steps = match schedule {
            (Some(e), None, None) => every_steps(e, "every")?,
            (None, Some(r), None) => match container {
                Container::Tumbler { omega, .. } if *omega > 0.0 => {
                    // Revolutions count from the end of settling.
                    let per = r * std::f64::consts::TAU / omega;
                    let n = (per / dt).round();
                    if !(r.is_finite() && n >= 1.0) {
                        return Err(self.bad(
                            key("every_revolutions"),
                            r,
                            "must be a positive number of revolutions, at least one time step",
                        ));
                    }
                    let n = n as u64;
                    let count = end.saturating_sub(time.settle_steps) / n;
                    if count > MAX_SNAPSHOTS {
                        return Err(too_many("every_revolutions", r, count));
                    }
                    (1..)
                        .map(|m| time.settle_steps + m * n)
                        .take_while(|&s| s <= end)
                        .collect()
                }
                _ => {
                    return Err(self.bad(
                        key("every_revolutions"),
                        r,
                        "only a rotating tumbler counts revolutions; use `every` [s]",
                    ))
                }
            },
            (None, None, Some(at)) => {
                if at.len() as u64 > MAX_SNAPSHOTS {
                    return Err(too_many("at", at.len() as f64, at.len() as u64));
                }
                let mut steps = Vec::new();
                for &t in at {
                    let s = (t / dt).round();
                    if !(t.is_finite() && t >= 0.0) || s as u64 > end {
                        return Err(self.bad(
                            key("at"),
                            t,
                            format!(
                                "snapshot times must lie within the run, 0..={:.6} s",
                                end as f64 * dt
                            ),
                        ));
                    }
                    steps.push(s as u64);
                }
                steps.sort_unstable();
                steps.dedup();
                steps
            }
            _ => {
                return Err(self.bad(
                    key("every"),
                    "(schedule)",
                    "give exactly one of every [s], every_revolutions or at = [times in s]",
                ))
            }
        };
        Ok(steps)
    }

    /// `[[output.vtk]]` series.
    pub(super) fn vtk_series(
        &self,
        out: &OutputFile,
        time: &TimeControl,
        container: &Container,
    ) -> Result<Vec<VtkSeries>, SceneError> {
        let mut series: Vec<VtkSeries> = Vec::new();
        for (k, v) in out.vtk.iter().enumerate() {
            let prefix = format!("output.vtk[{k}]");
            let name = v.name.clone().unwrap_or_else(|| {
                if k == 0 {
                    "particles".to_owned()
                } else {
                    format!("particles{k}")
                }
            });
            self.file_stem(&format!("{prefix}.name"), &name)?;
            if series.iter().any(|s| s.name == name) {
                return Err(self.bad(
                    format!("{prefix}.name"),
                    format!("\"{name}\""),
                    "another VTK series has this name",
                ));
            }
            let steps = self.schedule(
                &prefix,
                (v.every, v.every_revolutions, v.at.as_deref()),
                time,
                container,
            )?;
            let extension =
                match v.format.as_deref() {
                    None | Some("vtp") => "vtp",
                    Some("vtu") => "vtu",
                    Some(other) => return Err(self.bad(
                        format!("{prefix}.format"),
                        format!("\"{other}\""),
                        "must be \"vtp\" (PolyData) or \"vtu\" (an unstructured grid, for meshio)",
                    )),
                };
            series.push(VtkSeries {
                name,
                steps,
                contacts: v.contacts.unwrap_or(false),
                extension,
            });
        }
        Ok(series)
    }

    /// `mixing_cell_d` and `mixing_min_particles`: the mixing measures' scale of scrutiny.
    pub(super) fn mixing_scale(
        &self,
        out: &OutputFile,
        d: f64,
    ) -> Result<crate::scene::output::SampleScale, SceneError> {
        use crate::scene::output::{SampleScale, CELL_DIAMETERS, MIN_PER_CELL};
        let cells =
            match out.mixing_cell_d {
                Some(c) if c.is_finite() && c >= 1.0 => c,
                Some(c) => return Err(self.bad(
                    "output.mixing_cell_d",
                    c,
                    "a sampling cell must hold a particle: at least 1 diameter (the reference's \
                     scale of scrutiny is a few diameters; default 4)",
                )),
                None => CELL_DIAMETERS,
            };
        let least = match out.mixing_min_particles {
            Some(0) | Some(1) => {
                return Err(self.bad(
                    "output.mixing_min_particles",
                    out.mixing_min_particles.unwrap_or(0),
                    "a concentration needs at least 2 particles per cell (default 5)",
                ))
            }
            Some(n) => n,
            None => MIN_PER_CELL,
        };
        Ok(SampleScale::of_diameters(cells, d, least))
    }

    /// `checkpoint_every` [s simulated], `checkpoint_every_minutes` [wall] and
    /// `checkpoint_folder` (default: the output folder).
    pub(super) fn checkpoints(
        &self,
        out: &OutputFile,
        time: &TimeControl,
    ) -> Result<Checkpoints, SceneError> {
        let every_steps = match out.checkpoint_every {
            Some(s) => {
                let n = (s / time.dt).round();
                if !(s.is_finite() && s > 0.0 && n >= 1.0) {
                    return Err(self.bad(
                        "output.checkpoint_every",
                        s,
                        format!(
                            "must be a positive simulated interval of at least one time step ({:e} s)",
                            time.dt
                        ),
                    ));
                }
                Some(n as u64)
            }
            None => None,
        };
        let wall_seconds = match out.checkpoint_every_minutes {
            Some(m) if m.is_finite() && m > 0.0 => Some(60.0 * m),
            Some(m) => {
                return Err(self.bad(
                    "output.checkpoint_every_minutes",
                    m,
                    "must be a positive number of wall-clock minutes",
                ))
            }
            None if every_steps.is_none() => Some(60.0 * DEFAULT_CHECKPOINT_MINUTES),
            None => None,
        };
        use crate::scene::output::StateFormat;
        let format =
            match out.state_format.as_deref() {
                None | Some("auto") => StateFormat::Auto,
                Some("json") => StateFormat::Json,
                Some("msgpack") => StateFormat::MessagePack,
                Some(other) => return Err(self.bad(
                    "output.state_format",
                    format!("\"{other}\""),
                    "one of \"json\", \"msgpack\" or \"auto\" (MessagePack from 100 000 particles)",
                )),
            };
        Ok(Checkpoints {
            every_steps,
            wall_seconds,
            folder: out.checkpoint_folder.as_ref().map(PathBuf::from),
            format,
        })
    }
}
