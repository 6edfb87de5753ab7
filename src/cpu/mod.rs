//! The CPU reference: the same contact laws (`crate::laws`) and the same leapfrog step as the
//! GPU, in f64, over all pairs (no neighbour lists), for small systems. Tests compare the GPU
//! against it.

use std::collections::BTreeMap;

use glam::{DQuat, DVec3};

use crate::laws::janus::{contact_faces, face_axis, touching_face};
use crate::laws::plane::plane_contact;
use crate::laws::{contact_force, ContactGeometry, ContactHistory, ContactOutput};
use crate::materials::Face;
use crate::model::Model;
use crate::scene::Scene;
use crate::state::{PairHistory, SimState};
use crate::stats::Stats;

/// A scene stepped on the CPU in double precision.
pub struct CpuSimulation {
    scene: Scene,
    model: Model,
    state: SimState,
    history: BTreeMap<(u32, u32), ContactHistory>,
    /// Contacts with planar walls, by (particle, wall).
    plane_history: BTreeMap<(u32, u32), ContactHistory>,
    contacts: u64,
    max_overlap: f64,
    max_thermal_ratio: f64,
}

/// The result of one evaluated pair, for tests that follow a single contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairRecord {
    pub overlap: f64,
    pub force: DVec3,
    pub contact_radius: f64,
}

/// One pair's contact over a step, as `CpuSimulation::step` applies it.
struct PairEvaluation {
    overlap: f64,
    /// Lever arms from i's and j's centres to the contact point [m].
    lever_i: f64,
    lever_j: f64,
    /// Hc of eq. 2.33 [W/K] at the step's contact radius.
    conductance: f64,
    output: ContactOutput,
    history: ContactHistory,
}

impl CpuSimulation {
    pub fn new(scene: &Scene, state: &SimState) -> Self {
        let model = Model::for_state(scene, state);
        let history = state
            .contacts
            .iter()
            .map(|c| ((c.i, c.j), c.history()))
            .collect();
        let plane_history = state
            .plane_contacts
            .iter()
            .map(|c| ((c.i, c.j), c.history()))
            .collect();
        CpuSimulation {
            scene: scene.clone(),
            model,
            state: state.clone(),
            history,
            plane_history,
            contacts: 0,
            max_overlap: 0.0,
            max_thermal_ratio: 0.0,
        }
    }

    pub fn state(&self) -> &SimState {
        &self.state
    }

    /// The history of the open contact of particle i with planar wall k, if there is one.
    pub fn plane_history(&self, i: u32, k: u32) -> Option<ContactHistory> {
        self.plane_history.get(&(i, k)).copied()
    }

    /// The history of the open contact between particles i < j, if there is one.
    pub fn pair_history(&self, i: u32, j: u32) -> Option<ContactHistory> {
        self.history.get(&(i, j)).copied()
    }

    fn minimum_image(&self, mut d: DVec3) -> DVec3 {
        if let Some(p) = self.model.period_z {
            d.z -= p * (d.z / p).round();
        }
        d
    }

    /// The contact law over one step for pair i < j with its history before the step, or
    /// `None` when the two are apart and were apart.
    fn evaluate_pair(
        &self,
        i: usize,
        j: usize,
        old: Option<ContactHistory>,
    ) -> Option<PairEvaluation> {
        let p = &self.state.particles;
        let d = self.minimum_image(p.position[j] - p.position[i]);
        let dist = d.length();
        let overlap = p.radius[i] + p.radius[j] - dist;
        if overlap <= 0.0 && old.is_none() {
            return None;
        }
        let nrm = d / dist;
        let lever_i = p.radius[i] - 0.5 * overlap;
        let lever_j = p.radius[j] - 0.5 * overlap;
        let u_i = p.velocity[i] + p.omega[i].cross(nrm * lever_i);
        let u_j = p.velocity[j] + p.omega[j].cross(-nrm * lever_j);
        let r_star = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
        let geo = ContactGeometry {
            normal: nrm,
            overlap,
            r_star,
            relative_velocity: u_i - u_j,
        };
        let table = &self.model.pairs;
        let (bi, bj) = (p.body[i] as usize, p.body[j] as usize);
        let mut history = old.unwrap_or_default();
        history.faces = contact_faces(
            old.is_some(),
            history.faces,
            touching_face(table.is_janus(bi), face_axis(p.orientation[i]), nrm),
            touching_face(table.is_janus(bj), face_axis(p.orientation[j]), -nrm),
        );
        let pair = table.face_pair(
            table.face(bi, history.faces[0]),
            table.face(bj, history.faces[1]),
        );
        let (output, history) = contact_force(&geo, pair, &history, self.scene.time.dt);
        Some(PairEvaluation {
            overlap,
            lever_i,
            lever_j,
            conductance: crate::laws::contact::contact_conductance(pair, output.contact_radius),
            output,
            history,
        })
    }

    /// Σ Hc (eq. 2.33) over the open contacts of free particles with wall particles [W/K]: the
    /// conductance the wall offers the bed, through the contact radii the laws give this step.
    pub fn wall_conductance(&self) -> f64 {
        let n_free = self.state.particles.n_free as u32;
        self.history
            .iter()
            .filter(|((_, j), _)| *j >= n_free)
            .filter_map(|(&(i, j), &h)| self.evaluate_pair(i as usize, j as usize, Some(h)))
            .filter(|e| e.output.open)
            .map(|e| e.conductance)
            .sum()
    }

    /// Takes one step; returns the record of pair (0, 1) (useful for two-particle rigs).
    pub fn step(&mut self) -> PairRecord {
        let p = &self.state.particles;
        let (n, n_free) = (p.len(), p.n_free);
        let dt = self.scene.time.dt;
        let mut force = vec![DVec3::ZERO; n_free];
        let mut torque = vec![DVec3::ZERO; n_free];
        let heated = !p.temperature.is_empty();
        let mut heat = vec![0.0f64; if heated { n_free } else { 0 }];
        // The companion field (`[heat.companion]`): the same conductances times its factor.
        let companion = (!p.companion_temperature.is_empty()).then(|| {
            self.scene
                .companion()
                .map_or(1.0, |c| c.conductivity_factor)
        });
        let mut companion_heat = vec![0.0f64; if companion.is_some() { n_free } else { 0 }];
        let mut conductance_sum = vec![0.0f64; heat.len()];
        let mut record = PairRecord::default();
        let (mut contacts, mut deepest) = (0u64, 0.0f64);
        for i in 0..n_free {
            for j in i + 1..n {
                let key = (i as u32, j as u32);
                let old = self.history.get(&key).copied();
                let Some(e) = self.evaluate_pair(i, j, old) else {
                    continue;
                };
                let out = e.output;
                if out.open {
                    self.history.insert(key, e.history);
                    contacts += 1;
                    deepest = deepest.max(e.overlap);
                } else {
                    self.history.remove(&key);
                }
                if i == 0 && j == 1 {
                    record = PairRecord {
                        overlap: e.overlap,
                        force: out.force,
                        contact_radius: out.contact_radius,
                    };
                }
                force[i] += out.force;
                torque[i] += out.torque_per_lever * e.lever_i;
                if j < n_free {
                    force[j] -= out.force;
                    torque[j] += out.torque_per_lever * e.lever_j;
                }
                if heated && out.open {
                    // Eq. 2.33.
                    let q = e.conductance * (p.temperature[j] - p.temperature[i]);
                    heat[i] += q;
                    conductance_sum[i] += e.conductance;
                    if j < n_free {
                        heat[j] -= q;
                        conductance_sum[j] += e.conductance;
                    }
                    if let Some(factor) = companion {
                        let t = &p.companion_temperature;
                        let q = factor * e.conductance * (t[j] - t[i]);
                        companion_heat[i] += q;
                        if j < n_free {
                            companion_heat[j] -= q;
                        }
                    }
                }
            }
        }
        // Planar walls: spheres of infinite radius and mass (laws/plane.rs), at their place and
        // velocity at the start of the step.
        let t = self.state.step as f64 * dt;
        for (k, plane) in self.scene.planes.iter().enumerate() {
            let pose = plane.pose(t);
            for i in 0..n_free {
                let key = (i as u32, k as u32);
                let old = self.plane_history.get(&key).copied();
                let rel = self.minimum_image(p.position[i] - pose.point);
                let r = p.radius[i];
                let Some(g) = plane_contact(rel, pose.normal, pose.rectangle, r) else {
                    self.plane_history.remove(&key);
                    continue;
                };
                if g.overlap <= 0.0 && old.is_none() {
                    continue;
                }
                let lever = r - g.overlap;
                let geo = ContactGeometry {
                    normal: g.normal,
                    overlap: g.overlap,
                    r_star: r,
                    relative_velocity: p.velocity[i] + p.omega[i].cross(g.normal * lever)
                        - plane.surface_velocity(t, pose.point + rel + g.normal * lever),
                };
                let table = &self.model.pairs;
                let bi = p.body[i] as usize;
                let mut history = old.unwrap_or_default();
                history.faces = contact_faces(
                    old.is_some(),
                    history.faces,
                    touching_face(table.is_janus(bi), face_axis(p.orientation[i]), g.normal),
                    Face::A,
                );
                let pair = table.plane_pair(table.face(bi, history.faces[0]), k);
                let (out, hist) = contact_force(&geo, pair, &history, dt);
                if out.open {
                    self.plane_history.insert(key, hist);
                    contacts += 1;
                    deepest = deepest.max(g.overlap);
                } else {
                    self.plane_history.remove(&key);
                }
                force[i] += out.force;
                torque[i] += out.torque_per_lever * lever;
                if let (true, true, Some(tw)) = (heated, out.open, plane.temperature) {
                    let hc = crate::laws::contact::contact_conductance(pair, out.contact_radius);
                    heat[i] += hc * (tw - p.temperature[i]);
                    conductance_sum[i] += hc;
                    if let Some(factor) = companion {
                        companion_heat[i] += factor * hc * (tw - p.companion_temperature[i]);
                    }
                }
            }
        }
        self.contacts = contacts;
        self.max_overlap = deepest;
        self.max_thermal_ratio = (0..heat.len())
            .map(|i| dt * conductance_sum[i] * self.model.inverse_heat_capacity[i])
            .fold(0.0, f64::max);
        let p = &mut self.state.particles;
        for (i, q) in heat.iter().enumerate() {
            p.temperature[i] += dt * q * self.model.inverse_heat_capacity[i]; // eq. 2.34
        }
        for (i, q) in companion_heat.iter().enumerate() {
            p.companion_temperature[i] += dt * q * self.model.inverse_heat_capacity[i];
        }
        self.integrate(&force, &torque);
        record
    }

    fn integrate(&mut self, force: &[DVec3], torque: &[DVec3]) {
        let dt = self.scene.time.dt;
        let g = self.scene.gravity;
        let next = self.state.step + 1;
        let period = self.model.period_z;
        let p = &mut self.state.particles;
        for i in 0..p.n_free {
            let (inv_m, inv_i) = self.model.inverse[i];
            p.velocity[i] += (force[i] * inv_m + g) * dt; // eq. 2.1
            p.omega[i] += torque[i] * inv_i * dt; // eq. 2.2
            p.position[i] += p.velocity[i] * dt;
            if let Some(l) = period {
                p.position[i].z -= l * (p.position[i].z / l).floor();
            }
            let w = p.omega[i];
            let angle = w.length() * dt;
            if angle > 0.0 {
                let dq = DQuat::from_axis_angle(w / w.length(), angle);
                p.orientation[i] = (dq * p.orientation[i]).normalize();
            }
        }
        let angle = self.scene.container_angle(next);
        let omega = self.scene.container_omega(next);
        let (c, s) = (angle.cos(), angle.sin());
        for k in 0..p.wall_reference.len() {
            let r = p.wall_reference[k];
            let x = DVec3::new(c * r.x + s * r.y, -s * r.x + c * r.y, r.z);
            let i = p.n_free + k;
            p.position[i] = x;
            p.velocity[i] = DVec3::new(omega * x.y, -omega * x.x, 0.0);
            p.omega[i] = DVec3::new(0.0, 0.0, -omega);
        }
        self.state.step = next;
    }

    /// Runs until `target` steps have been taken.
    pub fn advance_to(&mut self, target: u64) {
        while self.state.step < target {
            self.step();
        }
    }

    /// Statistics at the current step.
    pub fn stats(&self) -> Stats {
        let p = &self.state.particles;
        let mut s = Stats {
            step: self.state.step,
            time: self.state.step as f64 * self.scene.time.dt,
            ..Default::default()
        };
        let mut mass = 0.0;
        for i in 0..p.n_free {
            let (inv_m, inv_i) = self.model.inverse[i];
            let m = 1.0 / inv_m;
            s.kinetic_translational += 0.5 * m * p.velocity[i].length_squared();
            s.kinetic_rotational += 0.5 / inv_i * p.omega[i].length_squared();
            s.com_x += m * p.position[i].x;
            s.com_y += m * p.position[i].y;
            mass += m;
        }
        s.com_x /= mass;
        s.com_y /= mass;
        s.max_speed = p.velocity.iter().map(|v| v.length()).fold(0.0, f64::max);
        s.contacts = self.contacts;
        s.max_overlap = self.max_overlap;
        if !p.temperature.is_empty() {
            let n = p.n_free as f64;
            s.mean_temperature = Some(p.temperature[..p.n_free].iter().sum::<f64>() / n);
            s.heat_content = Some(
                (0..p.n_free)
                    .map(|i| p.temperature[i] / self.model.inverse_heat_capacity[i])
                    .sum(),
            );
            s.max_thermal_ratio = Some(self.max_thermal_ratio);
        }
        if !p.companion_temperature.is_empty() {
            let n = p.n_free as f64;
            s.companion_mean_temperature =
                Some(p.companion_temperature[..p.n_free].iter().sum::<f64>() / n);
        }
        s
    }

    /// The full state with the open contacts' histories.
    pub fn snapshot(&self) -> SimState {
        let mut st = self.state.clone();
        st.contacts = self
            .history
            .iter()
            .map(|(&(i, j), h)| PairHistory::new(i, j, h, 0))
            .collect();
        st.grid = Some(self.model.grid.clone());
        st.plane_contacts = self
            .plane_history
            .iter()
            .map(|(&(i, k), h)| PairHistory::new(i, k, h, 0))
            .collect();
        st
    }
}
