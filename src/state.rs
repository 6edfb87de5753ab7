//! The host-side state of a simulation (f64), shared by the CPU reference, GPU upload and
//! download, and the state file.

use glam::{DQuat, DVec3};

use crate::laws::history::ContactHistory;
use crate::laws::normal::NormalHistory;
use crate::laws::tangential::TangentialState;
use crate::materials::Face;
use serde::{Deserialize, Serialize};

/// All particles of a scene: free particles first (`0..n_free`), then kinematic wall particles.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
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
    /// The part of each temperature [K] the GPU still holds apart from its f32 base (see
    /// integrate.wgsl), so that a resumed run continues bit for bit; empty = none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub temperature_pending: Vec<f64>,
    /// The companion field's temperatures [K] (`[heat.companion]`), as `temperature`; empty
    /// without one.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub companion_temperature: Vec<f64>,
    /// The companion field's pending parts, as `temperature_pending`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub companion_temperature_pending: Vec<f64>,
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
            && self.companion_temperature.iter().all(|t| t.is_finite())
    }

    /// Puts the companion field (`[heat.companion]`) in the place of the scene's own, so that
    /// what reads temperatures (images, profiles) shows it; refused without one.
    pub fn show_companion(&mut self) -> Result<(), &'static str> {
        if self.companion_temperature.is_empty() {
            return Err("this state carries no companion temperature field ([heat.companion])");
        }
        std::mem::swap(&mut self.temperature, &mut self.companion_temperature);
        std::mem::swap(
            &mut self.temperature_pending,
            &mut self.companion_temperature_pending,
        );
        Ok(())
    }

    /// Starts the companion field where a scene has one and the particles do not yet: every
    /// particle at its own temperature (walls included).
    pub fn start_companion(&mut self, scene: &crate::scene::Scene) {
        let wanted = scene.heat.as_ref().is_some_and(|h| h.companion.is_some());
        if wanted && self.companion_temperature.is_empty() {
            self.companion_temperature = self.temperature.clone();
            self.companion_temperature_pending = self.temperature_pending.clone();
        }
    }
    /// Whether there are no particles at all.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Checks that the arrays agree in length and hold physical values: what a damaged or
    /// hand-made state must pass before anything reads it.
    pub fn check(&self) -> Result<(), String> {
        let n = self.len();
        if self.n_free > n {
            return Err(format!(
                "n_free = {} but there are only {n} positions",
                self.n_free
            ));
        }
        let lengths = [
            ("velocity", self.velocity.len(), n),
            ("omega", self.omega.len(), n),
            ("orientation", self.orientation.len(), n),
            ("radius", self.radius.len(), n),
            ("body", self.body.len(), n),
            ("wall_reference", self.wall_reference.len(), n - self.n_free),
        ];
        for (name, len, want) in lengths {
            if len != want {
                return Err(format!("{name} has {len} entries, expected {want}"));
            }
        }
        for (name, len) in [
            ("temperature", self.temperature.len()),
            ("temperature_pending", self.temperature_pending.len()),
            ("companion_temperature", self.companion_temperature.len()),
            (
                "companion_temperature_pending",
                self.companion_temperature_pending.len(),
            ),
        ] {
            if len != 0 && len != n {
                return Err(format!("{name} has {len} entries, expected 0 or {n}"));
            }
        }
        let vectors = [
            ("position", &self.position),
            ("velocity", &self.velocity),
            ("omega", &self.omega),
            ("wall_reference", &self.wall_reference),
        ];
        for (name, xs) in vectors {
            if let Some(i) = xs.iter().position(|x| !x.is_finite()) {
                return Err(format!("particle {i}: {name} {} is not finite", xs[i]));
            }
        }
        if let Some(i) = self
            .orientation
            .iter()
            .position(|q| !(q.is_finite() && (q.length() - 1.0).abs() < 1e-3))
        {
            return Err(format!(
                "particle {i}: orientation {} is not a unit quaternion",
                self.orientation[i]
            ));
        }
        if let Some(i) = self
            .radius
            .iter()
            .position(|r| !(r.is_finite() && *r > 0.0))
        {
            return Err(format!(
                "particle {i}: radius {} is not positive",
                self.radius[i]
            ));
        }
        for (name, field) in [
            ("temperature", &self.temperature),
            ("companion_temperature", &self.companion_temperature),
        ] {
            if let Some(i) = field.iter().position(|t| !(t.is_finite() && *t > 0.0)) {
                return Err(format!(
                    "particle {i}: {name} {} K is not a positive absolute temperature",
                    field[i]
                ));
            }
        }
        for (name, field) in [
            ("temperature_pending", &self.temperature_pending),
            (
                "companion_temperature_pending",
                &self.companion_temperature_pending,
            ),
        ] {
            if let Some(i) = field.iter().position(|t| !t.is_finite()) {
                return Err(format!("particle {i}: {name} is not finite"));
            }
        }
        Ok(())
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
    /// Steps since the contact formed (the wall-contact durations count it).
    #[serde(default)]
    pub age: u32,
    /// Janus contacts: the faces it formed with (owner's, partner's; `[A, A]` otherwise).
    #[serde(default, skip_serializing_if = "plain_faces")]
    pub faces: [Face; 2],
}

fn plain_faces(f: &[Face; 2]) -> bool {
    *f == [Face::A; 2]
}

impl PairHistory {
    /// The record of the contact between particles i < j.
    pub fn new(i: u32, j: u32, h: &ContactHistory, age: u32) -> Self {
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
            age,
            faces: h.faces,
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
            faces: self.faces,
        }
    }
}

/// Everything needed to continue a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SimState {
    /// Steps taken since the start of the run.
    pub step: u64,
    pub particles: Particles,
    /// Histories of the contacts open at `step`, sorted by (i, j).
    pub contacts: Vec<PairHistory>,
    /// Histories of the open contacts with planar walls: `j` is the wall's index in the
    /// scene's `[[wall]]` list; sorted by (i, j).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub plane_contacts: Vec<PairHistory>,
    /// The neighbour grid the run started with (it frames the GPU's positions); `None` for a
    /// state that has not run yet.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid: Option<Grid>,
}

impl SimState {
    /// Checks the particles ([`Particles::check`]) and that every contact joins a free
    /// particle to a later particle with finite history.
    pub fn check(&self) -> Result<(), String> {
        self.particles.check()?;
        let (n_free, n) = (self.particles.n_free, self.particles.len());
        for (k, c) in self.contacts.iter().enumerate() {
            let (i, j) = (c.i as usize, c.j as usize);
            if !(i < n_free && i < j && j < n) {
                return Err(format!(
                    "contact {k} joins particles {i} and {j}: expected a free particle and a later one, below {n}"
                ));
            }
            let finite = [
                c.eta_max,
                c.reversal,
                c.contact_radius,
                c.plastic_force,
                c.plastic_radius,
                c.yield_radius,
            ]
            .iter()
            .all(|x| x.is_finite())
                && c.tangential_force.is_finite();
            if !finite {
                return Err(format!("contact {k} ({i}, {j}): its history is not finite"));
            }
        }
        if let Some(g) = &self.grid {
            let ok = g.origin.is_finite()
                && g.cell_size.is_finite()
                && g.cell_size.min_element() > 0.0
                && g.dims.iter().all(|&d| d >= 1);
            if !ok {
                return Err(format!(
                    "grid {g:?}: needs a finite origin, positive cell sizes and at least one cell along each axis"
                ));
            }
        }
        for (k, c) in self.plane_contacts.iter().enumerate() {
            if c.i as usize >= n_free {
                return Err(format!(
                    "wall contact {k} is of particle {}, not a free particle (below {n_free})",
                    c.i
                ));
            }
            if !(c.eta_max.is_finite() && c.tangential_force.is_finite()) {
                return Err(format!("wall contact {k}: its history is not finite"));
            }
        }
        Ok(())
    }
}

/// The cell grid for neighbour search. It also frames the GPU's positions (voxel + offset),
/// so a run keeps the grid it started with: state files carry it, and a resumed run reuses it.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Grid {
    pub origin: DVec3,
    pub cell_size: DVec3,
    pub dims: [u32; 3],
}
