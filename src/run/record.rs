//! What a run gathers for its end-of-run analyses, carried in every state file and checkpoint so
//! that the analyses of a resumed run cover the whole run, as if it had never stopped.

use serde::{Deserialize, Serialize};

use super::report::CollisionRecorder;
use crate::analysis::mixing::Mixing;

/// The run's history up to the state it travels with.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RunRecord {
    /// (time [s], ⟨T⟩ [K]) of every statistics row of a heated scene.
    pub temperatures: Vec<(f64, f64)>,
    /// (time [s], ⟨T⟩ [K]) of the companion field (`[heat.companion]`) at the same rows.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub companion_temperatures: Vec<(f64, f64)>,
    /// (time [s], translational, rotational kinetic energy [J]) of every statistics row.
    pub energies: Vec<(f64, f64, f64)>,
    /// (time [s], mixing of the binary pair) of the sampled statistics rows.
    pub mixing: Vec<(f64, Mixing)>,
    /// Scenes of three or more species: (time [s], IS of every species pair i < j in order)
    /// at the same samples (`mixing_pairs.csv`).
    pub pair_mixing: Vec<(f64, Vec<f64>)>,
    /// Rotating tumblers: (time [s], dynamic angle of repose [degrees]) of the sampled rows.
    pub surface_angles: Vec<(f64, f64)>,
    /// Hoppers: (time [s], discharged fraction of the bed's mass) of every statistics row.
    pub discharge: Vec<(f64, f64)>,
    /// Histogram of the wall contacts that have ended (power-of-two bins of steps).
    pub wall_contact_durations: Vec<u32>,
    /// Collision rigs: the contact force history so far.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub collision: Option<CollisionRecorder>,
    /// (series, step, file name) of the VTK frames written, for the `.pvd` collections.
    pub vtk_frames: Vec<(String, u64, String)>,
    /// Heated tumblers with a wall temperature: the radial temperature profiles, dimensionless,
    /// at the first statistics row where the bed's ⟨θ⟩ reached [`THETA_PROFILES`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub theta_profiles: Option<ThetaProfiles>,
}

/// The bed's mean scaled temperature ⟨θ⟩ = (⟨T⟩ − T0)/(TW − T0) at which the reference draws
/// its radial profiles (Fig. 45).
pub const THETA_PROFILES: f64 = 0.1;

/// Radial profiles of θ = (T − T0)/(TW − T0) against the distance from the axis over the
/// drum's radius, at the moment ⟨θ⟩ reached [`THETA_PROFILES`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ThetaProfiles {
    /// Simulated time [s] and the bed's ⟨θ⟩ then.
    pub time: f64,
    pub mean_theta: f64,
    /// (angle from the free surface [degrees], the profile along it).
    pub profiles: Vec<(f64, ThetaProfile)>,
}

/// (r/R, θ, particles) at each distance along one radial plane.
pub type ThetaProfile = Vec<(f64, f64, usize)>;

impl RunRecord {
    /// The wall-contact histogram of the whole run: this record's plus `session`'s, the
    /// histogram of the GPU state since it was built from this record's state.
    pub fn wall_contacts_with(&self, session: &[u32]) -> Vec<u32> {
        let n = self.wall_contact_durations.len().max(session.len());
        (0..n)
            .map(|b| {
                self.wall_contact_durations.get(b).copied().unwrap_or(0)
                    + session.get(b).copied().unwrap_or(0)
            })
            .collect()
    }
}
