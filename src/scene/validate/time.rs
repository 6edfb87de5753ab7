//! `[time]`: the time step against the stability, heat and neck limits of the pair table.

use glam::DVec3;

use super::{Checker, SceneError};
use crate::laws::timestep::{
    neck_dt_limit, overlap_resolution, shortest_contact_time, smallest_overlap_scale,
    thermal_dt_limit, OVERLAP_SCALE_RESOLUTION,
};
use crate::materials::{Conduction, PairTable};
use crate::scene::file::{DtFile, SceneFile};
use crate::scene::{Container, Heat, Material, Species, TimeControl};

/// The most steps a run may ask for: 1e11 steps of a thousand particles is some three years
/// at 10^9 particle-steps per second.
const MAX_STEPS: f64 = 1e11;

impl Checker<'_> {
    pub(super) fn time(
        &self,
        f: &SceneFile,
        pairs: &PairTable,
        container: &Container,
        g: DVec3,
    ) -> Result<TimeControl, SceneError> {
        let t = &f.time;
        // Characteristic impact speed: the rig's, or a fall across the container, or the wall's.
        let v = match *container {
            Container::Collision { speed, .. } => speed,
            Container::Tumbler {
                diameter, omega, ..
            } => (2.0 * g.length() * diameter)
                .sqrt()
                .max(omega * diameter / 2.0),
            Container::Box { height, .. } => (2.0 * g.length() * height).sqrt(),
            // A grain falling from the top to the catch floor.
            Container::Hopper { height, .. } => (4.0 * g.length() * height).sqrt(),
        }
        .max(0.01);
        let contact_time = shortest_contact_time(pairs, v);
        let largest_radius = pairs.bodies().iter().map(|b| b.radius).fold(0.0, f64::max);
        let scale = smallest_overlap_scale(pairs, v);
        let resolution = overlap_resolution(largest_radius);
        if scale < OVERLAP_SCALE_RESOLUTION * resolution {
            return Err(self.bad(
                "species",
                format!("radius up to {largest_radius:e} m"),
                format!(
                    "the smallest overlap scale of this scene (a Hertz impact at {v:.3} m/s) \
                     is {scale:.3e} m, but the GPU resolves overlaps of particles this large \
                     to {resolution:.3e} m (f32); it needs {OVERLAP_SCALE_RESOLUTION} steps \
                     of it: use particles of closer sizes or stiffer contacts"
                ),
            ));
        }
        let dt_limit = contact_time / 10.0;
        let thermal_dt_limit = self.heated.as_ref().map(|_| thermal_dt_limit(pairs, v));
        let neck_dt_limit = neck_dt_limit(pairs, v);
        let dt = match &t.dt {
            DtFile::Seconds(s) => self.range(
                "time.dt",
                *s,
                0.0,
                f64::INFINITY,
                "a positive time step in s, or \"auto\"",
            )?,
            DtFile::Keyword(k) if k == "auto" => {
                contact_time
                    * self.range(
                        "time.dt_fraction",
                        t.dt_fraction.unwrap_or(0.05),
                        0.0,
                        0.1 + 1e-12,
                        "in (0, 0.1] of the Hertz contact time",
                    )?
            }
            DtFile::Keyword(k) => {
                return Err(self.bad(
                    "time.dt",
                    format!("\"{k}\""),
                    "must be a time step in s or \"auto\"",
                ))
            }
        };
        let settle = self.range(
            "time.settle",
            t.settle.unwrap_or(0.0),
            -1e-300,
            f64::INFINITY,
            ">= 0 s",
        )?;
        let run = match (t.duration, t.revolutions, container) {
            (Some(d), None, _) => self.range("time.duration", d, 0.0, f64::INFINITY, "> 0 s")?,
            (None, Some(r), Container::Tumbler { omega, .. }) if *omega > 0.0 => {
                self.range("time.revolutions", r, 0.0, f64::INFINITY, "> 0")?
                    * std::f64::consts::TAU
                    / omega
            }
            (None, Some(r), _) => {
                return Err(self.bad(
                    "time.revolutions",
                    r,
                    "only a rotating tumbler counts revolutions; give time.duration",
                ))
            }
            (Some(_), Some(_), _) => {
                return Err(self.bad(
                    "time.duration",
                    "(with time.revolutions)",
                    "give one of duration or revolutions",
                ))
            }
            (None, None, _) => {
                return Err(self.bad(
                    "time.duration",
                    "(missing)",
                    "give time.duration [s] or time.revolutions",
                ))
            }
        };
        let stats = self.range(
            "time.stats_interval",
            t.stats_interval,
            0.0,
            f64::INFINITY,
            "> 0 s",
        )?;
        let steps = |s: f64| (s / dt).round() as u64;
        // Counted in floating point first: 1e-30 s steps would wrap a u64.
        let total = (settle + run) / dt;
        if total > MAX_STEPS {
            return Err(self.bad(
                "time",
                format!("{total:.3e} steps of {dt:e} s"),
                format!(
                    "more than {MAX_STEPS:e} steps (years on any machine); shorten time.duration or time.revolutions, or raise time.dt (or dt_fraction)"
                ),
            ));
        }
        Ok(TimeControl {
            dt,
            dt_limit,
            thermal_dt_limit,
            neck_dt_limit,
            settle_steps: steps(settle),
            total_steps: steps(settle + run).max(1),
            stats_every: steps(stats).max(1),
        })
    }
}

/// The scene's pair table: its species against each other and against the container's wall
/// material, with the heat settings' wall rule.
pub(super) fn pair_table(
    materials: &[Material],
    species: &[Species],
    container: &Container,
    heat: Option<&Heat>,
) -> PairTable {
    // Wall particles line tumblers and boxes; a hopper's walls are planes.
    let wall = match container {
        Container::Tumbler { wall_material, .. } | Container::Box { wall_material, .. } => {
            Some(*wall_material)
        }
        Container::Hopper { .. } | Container::Collision { .. } => None,
    };
    let conduction = match heat {
        None => Conduction::None,
        Some(Heat {
            wall_temperature: None,
            ..
        }) => Conduction::InsulatedWalls,
        Some(h) => Conduction::Walls {
            ratio: h.wall_conductance_ratio,
        },
    };
    let bodies: Vec<_> = species
        .iter()
        .map(|s| (s.material, s.radius, s.janus.as_ref().map(|j| j.faces)))
        .collect();
    PairTable::new(materials, &bodies, wall, conduction)
        .with_absent(species.iter().map(|s| s.share <= 0.0).collect())
}
