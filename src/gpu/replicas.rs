//! Replicas: several scenes stepped as one GPU state by the same dispatches (a sweep's
//! variants). Each replica keeps its own particles, walls, container rotation, pair constants
//! and statistics; none can touch another, because replica r's grid cells lie r × `cells_x`
//! cells along x from the grid origin, beyond the empty margin every scene's grid keeps round
//! its container.
//!
//! Each scene's results are those of the scene run alone, bit for bit: its particles are
//! shifted by whole grid cells (an integer change of their position voxels, so every offset,
//! separation and overlap is the same float), ids keep their order within a replica (pairs sum
//! in the same order), its pair constants sit in their own block of the pair table, and the
//! reduction visits its particles as the scene alone lays them out (`reduce.wgsl`).
//! `tests/replicas.rs` checks it.
//!
//! What the replicas of one state must share (what the dispatches fix): the kernels (the same
//! sub-models), the time step, gravity, the grid's cells and the skin, and
//! the pair table's shape. Their lengths may differ: a replica whose run has ended is dropped
//! (`run::replicas`). [`ReplicaKey`] names them; scenes that
//! differ in any of them run as separate states.

use glam::IVec3;

use super::params::{PairParams, Replica};
use crate::model::{Grid, Model};
use crate::scene::{Container, Scene};
use crate::state::{PairHistory, Particles, SimState};

/// How the particles of one GPU state divide into replicas.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplicaLayout {
    /// Per replica: its free and wall particle ranges.
    pub ranges: Vec<Replica>,
    /// Grid cells along x of one replica (replica r is displaced by r times this).
    pub cells_x: u32,
    /// Faces of one replica's pair table (replica r's faces are r × this + its own).
    pub face_stride: u32,
    /// The pair constants, faces × faces of all replicas, block-diagonal (pairs of two
    /// replicas never meet; their entries are zero).
    pub pairs: Vec<PairParams>,
    /// Per face of all replicas: the index of its body's face B (Janus species), else 0.
    pub body_faces: Vec<u32>,
}

impl ReplicaLayout {
    /// Number of replicas.
    pub fn len(&self) -> usize {
        self.ranges.len()
    }

    /// Never empty: a run is one replica.
    pub fn is_empty(&self) -> bool {
        self.ranges.is_empty()
    }

    /// Partial reductions per replica, one per run of `REDUCE_CHUNK` particles: enough for the
    /// largest (`reduce.wgsl`).
    pub fn partials_per_replica(&self) -> usize {
        let chunk = super::kernels::REDUCE_CHUNK;
        self.ranges
            .iter()
            .map(|r| (r.free_count + r.wall_count).div_ceil(chunk).max(1) as usize)
            .max()
            .unwrap_or(1)
    }

    /// Faces of the whole pair table.
    pub fn n_faces(&self) -> u32 {
        self.face_stride * self.ranges.len() as u32
    }

    /// The replica of particle `i` of the joint state.
    pub fn replica_of(&self, i: usize) -> usize {
        let i = i as u32;
        self.ranges
            .iter()
            .position(|r| {
                (r.free_start..r.free_start + r.free_count).contains(&i)
                    || (r.wall_start..r.wall_start + r.wall_count).contains(&i)
            })
            .unwrap_or(0)
    }

    /// The replica of every particle of a joint state of `n` particles.
    pub fn replica_per_particle(&self, n: usize) -> Vec<u32> {
        let mut out = vec![0u32; n];
        for (r, range) in self.ranges.iter().enumerate() {
            for start_count in [
                (range.free_start, range.free_count),
                (range.wall_start, range.wall_count),
            ] {
                let (start, count) = (start_count.0 as usize, start_count.1 as usize);
                out[start..start + count].fill(r as u32);
            }
        }
        out
    }

    /// Replica r's position voxels relative to its own scene's (whole cells along x;
    /// `replica_shift` in common.wgsl).
    pub fn replica_shift(&self, r: usize) -> IVec3 {
        let cells = r as i32 * self.cells_x as i32;
        IVec3::new(cells * super::frame::POSITION_SUBCELLS as i32, 0, 0)
    }

    /// Particle `k` of replica r (its own scene's numbering) in the joint state.
    fn joint_id(&self, r: usize, k: u32) -> u32 {
        let range = &self.ranges[r];
        if k < range.free_count {
            range.free_start + k
        } else {
            range.wall_start + (k - range.free_count)
        }
    }

    /// Particle `i` of the joint state in its replica's own numbering.
    pub fn local_id(&self, i: u32) -> (usize, u32) {
        let r = self.replica_of(i as usize);
        let range = &self.ranges[r];
        if i >= range.wall_start && i < range.wall_start + range.wall_count {
            (r, range.free_count + (i - range.wall_start))
        } else {
            (r, i - range.free_start)
        }
    }

    /// The joint state of several scenes' states (all at the same step), each in its own
    /// scene's frame: free particles replica by replica, then wall particles replica by
    /// replica, body types moved to the replica's block of faces, contacts renumbered.
    pub fn join(&self, states: &[SimState]) -> SimState {
        let mut p = Particles::default();
        let heated = states.iter().any(|s| !s.particles.temperature.is_empty());
        // The small parts of the temperatures the GPU held (resumed states); a state without
        // them gets the split its own upload would make (T's f32, and the rest).
        let pending = states
            .iter()
            .any(|s| !s.particles.temperature_pending.is_empty());
        let pending_of = |q: &Particles, i: usize| {
            q.temperature_pending.get(i).copied().unwrap_or_else(|| {
                let t = q.temperature[i];
                (t - t as f32 as f64) as f32 as f64
            })
        };
        for (r, i) in joint_order(states) {
            let q = &states[r].particles;
            p.position.push(q.position[i]);
            p.velocity.push(q.velocity[i]);
            p.omega.push(q.omega[i]);
            p.orientation.push(q.orientation[i]);
            p.radius.push(q.radius[i]);
            p.body.push(q.body[i] + r as u32 * self.face_stride);
            if heated {
                p.temperature.push(q.temperature[i]);
                if pending {
                    p.temperature_pending.push(pending_of(q, i));
                }
            }
            if i >= q.n_free {
                p.wall_reference.push(q.wall_reference[i - q.n_free]);
            }
        }
        p.n_free = states.iter().map(|s| s.particles.n_free).sum();
        let mut contacts = Vec::new();
        for (r, s) in states.iter().enumerate() {
            contacts.extend(s.contacts.iter().map(|c| PairHistory {
                i: self.joint_id(r, c.i),
                j: self.joint_id(r, c.j),
                ..*c
            }));
        }
        SimState {
            step: states.first().map_or(0, |s| s.step),
            particles: p,
            contacts,
            plane_contacts: Vec::new(),
            grid: None,
        }
    }

    /// Each replica's state, in its own scene's numbering and frame, from the joint state.
    pub fn split(&self, joint: &SimState, grid: Option<&Grid>) -> Vec<SimState> {
        let p = &joint.particles;
        let mut out: Vec<SimState> = self
            .ranges
            .iter()
            .enumerate()
            .map(|(r, range)| {
                let ids: Vec<usize> = (range.free_start..range.free_start + range.free_count)
                    .chain(range.wall_start..range.wall_start + range.wall_count)
                    .map(|i| i as usize)
                    .collect();
                let pick = |v: &Vec<glam::DVec3>| ids.iter().map(|&i| v[i]).collect();
                let offset = r as u32 * self.face_stride;
                let walls = (range.wall_start - p.n_free as u32) as usize;
                let particles = Particles {
                    n_free: range.free_count as usize,
                    position: pick(&p.position),
                    velocity: pick(&p.velocity),
                    omega: pick(&p.omega),
                    orientation: ids.iter().map(|&i| p.orientation[i]).collect(),
                    radius: ids.iter().map(|&i| p.radius[i]).collect(),
                    body: ids.iter().map(|&i| p.body[i] - offset).collect(),
                    wall_reference: p.wall_reference[walls..walls + range.wall_count as usize]
                        .to_vec(),
                    temperature: if p.temperature.is_empty() {
                        Vec::new()
                    } else {
                        ids.iter().map(|&i| p.temperature[i]).collect()
                    },
                    temperature_pending: if p.temperature_pending.is_empty() {
                        Vec::new()
                    } else {
                        ids.iter().map(|&i| p.temperature_pending[i]).collect()
                    },
                    // (Sweeps refuse scenes with a companion field.)
                    ..Particles::default()
                };
                SimState {
                    step: joint.step,
                    particles,
                    contacts: Vec::new(),
                    plane_contacts: Vec::new(),
                    grid: grid.cloned(),
                }
            })
            .collect();
        for c in &joint.contacts {
            let (r, i) = self.local_id(c.i);
            let (_, j) = self.local_id(c.j);
            out[r].contacts.push(PairHistory { i, j, ..*c });
        }
        out
    }
}

/// Every particle of `states` as (replica, its id in its own scene), in the joint state's
/// order: free particles replica by replica, then wall particles replica by replica.
fn joint_order(states: &[SimState]) -> impl Iterator<Item = (usize, usize)> + '_ {
    let part = move |walls: bool| {
        states.iter().enumerate().flat_map(move |(r, s)| {
            let q = &s.particles;
            let ids = if walls {
                q.n_free..q.len()
            } else {
                0..q.n_free
            };
            ids.map(move |i| (r, i))
        })
    };
    part(false).chain(part(true))
}

/// What the replicas of one GPU state must share, as a comparable value: scenes with equal
/// keys can be stepped together.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplicaKey(String);

/// The key of a scene and its model, or why it must run on its own.
pub fn replica_key(scene: &Scene, model: &Model) -> Result<ReplicaKey, String> {
    match scene.container {
        Container::Collision { .. } => {
            return Err("a collision rig is recorded step by step".into())
        }
        Container::Hopper { .. } => return Err("a hopper has planar walls".into()),
        _ => {}
    }
    if !model.planes.is_empty() {
        return Err("scenes with planar walls run on their own".into());
    }
    if scene.companion().is_some() {
        return Err("a scene with a companion temperature field runs on its own".into());
    }
    // Adhesion, plasticity and damping are chosen per pair inside the law (a pair without
    // them takes the same arithmetic in kernels that have them), so scenes that differ only
    // in them share a state, whose kernels have what any replica needs
    // (`KernelConstants::union`): a study's free-flowing and adhesive cases, a sweep over the
    // surface energy from 0. Heat, orientations and faces change what every particle carries.
    let constants = super::kernels::KernelConstants {
        adhesion: false,
        plastic: false,
        damping: false,
        ..super::kernels::KernelConstants::for_pairs(
            &model.pairs,
            scene.heat.as_ref(),
            scene.tracks_orientation(),
        )
    };
    let g = &model.grid;
    let bits = |v: glam::DVec3| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
    Ok(ReplicaKey(format!(
        "{constants:?} dt={} gravity={:?} cells={:?} dims={:?} skin={} period={:?} faces={} bodies={}",
        scene.time.dt.to_bits(),
        bits(scene.gravity),
        bits(g.cell_size),
        g.dims,
        model.skin.to_bits(),
        model.period_z.map(f64::to_bits),
        model.pairs.n_faces(),
        model.pairs.len(),
    )))
}

/// The joint model and layout of scenes with equal [`replica_key`]s: the first scene's model
/// with every replica's particle constants, and a grid `len` replicas wide. One scene alone is
/// one replica: its own model and a layout of one.
pub fn joint_model(models: &[Model], states: &[SimState]) -> (Model, ReplicaLayout) {
    let first = &models[0];
    let face_stride = first.pairs.n_faces() as u32;
    let n_faces = face_stride as usize * models.len();
    let mut pairs = vec![PairParams::default(); n_faces * n_faces];
    let mut body_faces = vec![0u32; n_faces];
    for (r, m) in models.iter().enumerate() {
        let base = r * face_stride as usize;
        let f = face_stride as usize;
        for a in 0..f {
            for b in 0..f {
                pairs[(base + a) * n_faces + base + b] = PairParams::from(m.pairs.face_pair(a, b));
            }
        }
        for (b, &fb) in m.pairs.face_b_indices().iter().enumerate() {
            body_faces[base + b] = if fb == 0 { 0 } else { fb + base as u32 };
        }
    }
    let n_free: u32 = states.iter().map(|s| s.particles.n_free as u32).sum();
    let mut ranges = Vec::with_capacity(states.len());
    let (mut free, mut wall) = (0u32, n_free);
    for s in states {
        let q = &s.particles;
        let (nf, nw) = (q.n_free as u32, (q.len() - q.n_free) as u32);
        ranges.push(Replica {
            free_start: free,
            free_count: nf,
            wall_start: wall,
            wall_count: nw,
        });
        free += nf;
        wall += nw;
    }
    let mut model = first.clone();
    model.inverse = joint_order(states)
        .map(|(r, i)| models[r].inverse[i])
        .collect();
    model.inverse_heat_capacity = joint_order(states)
        .map(|(r, i)| models[r].inverse_heat_capacity[i])
        .collect();
    model.min_radius = models
        .iter()
        .map(|m| m.min_radius)
        .fold(f64::INFINITY, f64::min);
    model.grid.dims[0] = first.grid.dims[0] * models.len() as u32;
    let layout = ReplicaLayout {
        ranges,
        cells_x: first.grid.dims[0],
        face_stride,
        pairs,
        body_faces,
    };
    (model, layout)
}
