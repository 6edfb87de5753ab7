//! The host-side state of a simulation (f64), shared by the CPU reference, GPU upload and
//! download, and the state file.

use glam::{DQuat, DVec3};

use crate::laws::history::ContactHistory;
use crate::laws::normal::NormalHistory;
use crate::laws::tangential::TangentialState;
use serde::{Deserialize, Serialize};

/// All particles of a scene: free particles first (`0..n_free`), then kinematic wall particles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Particles {
    /// Number of free (integrated) particles; the rest are wall particles.
    pub n_free: usize,
    /// Centre positions [m].
    pub position: Vec<DVec3>,
    /// Velocities [m/s] (at the half step after the last full step: leapfrog).
    pub velocity: Vec<DVec3>,
    /// Angular velocities [rad/s] (half step, as `velocity`).
    pub omega: Vec<DVec3>,
    /// Orientations (unit quaternions, body → world).
    pub orientation: Vec<DQuat>,
    /// Radii [m].
    pub radius: Vec<f64>,
    /// Body type: the species index for free particles, `n_species` for wall particles.
    pub body: Vec<u32>,
    /// Wall particle positions at container angle 0, in the container frame [m].
    pub wall_reference: Vec<DVec3>,
    /// Temperatures [K], one per particle (walls at the wall temperature); empty without heat.
    #[serde(default)]
    pub temperature: Vec<f64>,
}

impl Particles {
    /// Total number of particles, walls included.
    pub fn len(&self) -> usize {
        self.position.len()
    }
    /// Whether every position, velocity, spin and temperature is finite.
    pub fn is_finite(&self) -> bool {
        let v = |xs: &[DVec3]| xs.iter().all(|x| x.is_finite());
        v(&self.position)
            && v(&self.velocity)
            && v(&self.omega)
            && self.temperature.iter().all(|t| t.is_finite())
    }
    /// Whether there are no particles at all.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}

/// One contact's history, keyed by the particle pair (i < j), as stored in state files: the
/// fields of [`ContactHistory`], flat.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairHistory {
    pub i: u32,
    pub j: u32,
    /// Largest overlap so far [m].
    pub eta_max: f64,
    /// Tangential force on i [N].
    pub tangential_force: DVec3,
    /// Signed load-reversal force T* [N].
    pub reversal: f64,
    /// Whether the tangential force was last increasing.
    pub increasing: bool,
    /// Adhesive contacts: the contact radius of the normal law [m].
    #[serde(default)]
    pub contact_radius: f64,
    /// Adhesive contacts once yielded: the force at the largest overlap [N].
    #[serde(default)]
    pub plastic_force: f64,
    /// Adhesive contacts once yielded: the contact radius at the largest overlap [m].
    #[serde(default)]
    pub plastic_radius: f64,
    /// Adhesive contacts once yielded: the yield radius of eq. 2.18 [m].
    #[serde(default)]
    pub yield_radius: f64,
    /// Adhesive contacts: peeling has completed.
    #[serde(default)]
    pub peeled: bool,
}

impl PairHistory {
    /// The record of the contact between particles i < j.
    pub fn new(i: u32, j: u32, h: &ContactHistory) -> Self {
        let (n, t) = (&h.normal, &h.tangential);
        PairHistory {
            i,
            j,
            eta_max: n.eta_max,
            tangential_force: t.force,
            reversal: t.reversal,
            increasing: t.increasing,
            contact_radius: n.contact_radius,
            plastic_force: n.plastic_force,
            plastic_radius: n.plastic_radius,
            yield_radius: n.yield_radius,
            peeled: h.peeled,
        }
    }

    /// The contact's history.
    pub fn history(&self) -> ContactHistory {
        ContactHistory {
            normal: NormalHistory {
                eta_max: self.eta_max,
                contact_radius: self.contact_radius,
                plastic_force: self.plastic_force,
                plastic_radius: self.plastic_radius,
                yield_radius: self.yield_radius,
            },
            peeled: self.peeled,
            tangential: TangentialState {
                force: self.tangential_force,
                reversal: self.reversal,
                increasing: self.increasing,
            },
        }
    }
}

/// Everything needed to continue a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimState {
    /// Steps taken since the start of the run.
    pub step: u64,
    pub particles: Particles,
    /// Histories of the contacts open at `step`, sorted by (i, j).
    pub contacts: Vec<PairHistory>,
}
