//! Reduced statistics of a simulation at one step, written as CSV rows.

use std::io::Write;

/// What the host learns about a simulation at a statistics step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stats {
    pub step: u64,
    /// Simulated time [s].
    pub time: f64,
    /// Translational kinetic energy of the free particles [J] (half-step velocities).
    pub kinetic_translational: f64,
    /// Rotational kinetic energy [J].
    pub kinetic_rotational: f64,
    /// Contacts with positive overlap.
    pub contacts: u64,
    /// Largest overlap [m].
    pub max_overlap: f64,
    /// Centre of mass of the free particles, x and y [m].
    pub com_x: f64,
    pub com_y: f64,
    /// Largest particle speed [m/s].
    pub max_speed: f64,
    /// Heated scenes: mean temperature of the free particles ⟨T⟩ [K], their heat content
    /// Σ ρ c V T [J], and the largest dt·ΣHc/C (eq. 2.35).
    pub mean_temperature: Option<f64>,
    pub heat_content: Option<f64>,
    pub max_thermal_ratio: Option<f64>,
    /// With `[heat.companion]`: the companion field's ⟨T⟩ [K].
    pub companion_mean_temperature: Option<f64>,
}

/// CSV header matching [`Stats::write_csv_row`].
pub const CSV_HEADER: &str = "step,time_s,kinetic_translational_J,kinetic_rotational_J,contacts,max_overlap_m,com_x_m,com_y_m,max_speed_m_per_s";
/// Columns appended in heated scenes.
pub const CSV_HEAT_COLUMNS: &str = ",mean_temperature_K,heat_content_J,max_thermal_ratio";
/// The column appended with a companion field, before its label: `,mean_temperature_K_<label>`.
pub const CSV_COMPANION_COLUMN: &str = ",mean_temperature_K_";

impl Stats {
    /// One CSV row: every number the shortest text that reads back to the same f64 (`300.0`,
    /// `1.5e-7`), so that identical runs give identical files.
    pub fn write_csv_row(&self, out: &mut impl Write) -> std::io::Result<()> {
        write!(
            out,
            "{},{:?},{:?},{:?},{},{:?},{:?},{:?},{:?}",
            self.step,
            self.time,
            self.kinetic_translational,
            self.kinetic_rotational,
            self.contacts,
            self.max_overlap,
            self.com_x,
            self.com_y,
            self.max_speed
        )?;
        if let (Some(t), Some(h), Some(r)) = (
            self.mean_temperature,
            self.heat_content,
            self.max_thermal_ratio,
        ) {
            write!(out, ",{t:?},{h:?},{r:?}")?;
        }
        if let Some(t) = self.companion_mean_temperature {
            write!(out, ",{t:?}")?;
        }
        writeln!(out)
    }
}
