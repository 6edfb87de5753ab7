//! Progress of a long run: a bar on a terminal, otherwise a line on stderr every few seconds
//! (what a batch job's log shows).

use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Seconds between progress lines when stderr is not a terminal.
pub const PROGRESS_LINE_SECONDS: u64 = 10;

pub(super) enum Progress {
    Off,
    Bar(indicatif::ProgressBar),
    Lines { last: Instant },
}

/// Where a run stands, for a progress report.
pub(super) struct Position {
    pub step: u64,
    pub total: u64,
    pub dt: f64,
    /// Particle-steps per second over this session.
    pub rate: f64,
    /// Steps per second over this session.
    pub steps_per_second: f64,
}

impl Progress {
    pub(super) fn new(enabled: bool, total: u64, at: u64) -> Self {
        if !enabled {
            return Progress::Off;
        }
        if !std::io::stderr().is_terminal() {
            return Progress::Lines {
                last: Instant::now(),
            };
        }
        let bar = indicatif::ProgressBar::new(total);
        let style =
            indicatif::ProgressStyle::with_template("{bar:24} {percent:>3}% {msg} ETA {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
        bar.set_style(style);
        bar.set_position(at);
        Progress::Bar(bar)
    }

    pub(super) fn update(&mut self, at: &Position) {
        match self {
            Progress::Off => {}
            Progress::Bar(bar) => {
                bar.set_position(at.step);
                bar.set_message(format!(
                    "t={} s {:.3e} particle-steps/s",
                    seconds(at.step as f64 * at.dt),
                    at.rate
                ));
            }
            Progress::Lines { last } => {
                if last.elapsed() < Duration::from_secs(PROGRESS_LINE_SECONDS) {
                    return;
                }
                *last = Instant::now();
                let left = at.total.saturating_sub(at.step) as f64;
                let eta = left / at.steps_per_second.max(1e-9);
                eprintln!(
                    "kiln: step {}/{} ({:.1} %), t = {} s, {:.3e} particle-steps/s, ETA {}",
                    at.step,
                    at.total,
                    100.0 * at.step as f64 / at.total.max(1) as f64,
                    seconds(at.step as f64 * at.dt),
                    at.rate,
                    clock(eta)
                );
            }
        }
    }

    pub(super) fn finish(self) {
        if let Progress::Bar(bar) = self {
            bar.finish_and_clear();
        }
    }
}

/// A simulated time for people: at most six significant digits, no binary noise
/// (`1.7`, not `1.7000000000000002`).
pub fn seconds(t: f64) -> String {
    let s = format!("{t:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// A wall-clock duration as h:mm:ss.
pub fn clock(seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}
