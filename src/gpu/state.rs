//! GPU state: one storage buffer per field (structure of arrays), created from the host state
//! and read back into it. Buffers only; the kernels live in `kernels.rs`.

use std::collections::HashMap;

use glam::Vec4;
use wgpu::util::DeviceExt;

use super::params::{PairParams, Reduced, StepParams};
use crate::laws::history::pack_history;
use crate::model::Model;
use crate::state::{Particles, SimState};

/// Bins of the wall-contact duration histogram: bin b counts contacts of 2^b to 2^(b+1) − 1 steps.
pub const CONTACT_TIME_BINS: usize = 32;

/// Every buffer of a simulation, by the name the kernels bind it with.
pub struct GpuState {
    pub buffers: HashMap<&'static str, wgpu::Buffer>,
    pub n_free: u32,
    pub n_total: u32,
    pub max_neighbors: u32,
    pub n_cells: u32,
}

fn vec4s(items: impl Iterator<Item = Vec4>) -> Vec<Vec4> {
    items.collect()
}

impl GpuState {
    /// Uploads a state. The contacts' histories are laid out as "old" neighbour lists holding
    /// only the open contacts, so that the first neighbour build carries them by pair.
    /// `adhesive`: the kernels adhere (`KernelConstants::adhesion`), so the plastic history
    /// buffer gets a slot per contact.
    pub fn new(
        device: &wgpu::Device,
        params: &StepParams,
        model: &Model,
        state: &SimState,
        adhesive: bool,
    ) -> Self {
        let p: &Particles = &state.particles;
        let max_neighbors = model.max_neighbors;
        let pairs: Vec<PairParams> = model.pairs.pairs().iter().map(PairParams::from).collect();
        let inverse: Vec<(f32, f32)> = model
            .inverse
            .iter()
            .map(|&(a, b)| (a as f32, b as f32))
            .collect();
        let n_total = p.len() as u32;
        let n_free = p.n_free as u32;
        let k = max_neighbors as usize;
        let slots = p.n_free * k + 1; // + the always-zero spare slot
        let mut buffers = HashMap::new();
        let usage = wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::UNIFORM
            | wgpu::BufferUsages::COPY_SRC
            | wgpu::BufferUsages::COPY_DST;
        let mut init = |name: &'static str, bytes: &[u8]| {
            let bytes = if bytes.is_empty() {
                &[0u8; 16][..]
            } else {
                bytes
            };
            let buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(name),
                contents: bytes,
                usage,
            });
            buffers.insert(name, buf);
        };
        let f = |x: f64| x as f32;
        let pos = vec4s((0..p.len()).map(|i| {
            Vec4::new(
                f(p.position[i].x),
                f(p.position[i].y),
                f(p.position[i].z),
                f(p.radius[i]),
            )
        }));
        let vel = vec4s((0..p.len()).map(|i| p.velocity[i].as_vec3().extend(inverse[i].0)));
        let omega = vec4s((0..p.len()).map(|i| p.omega[i].as_vec3().extend(inverse[i].1)));
        let quat = vec4s(
            p.orientation
                .iter()
                .map(|q| Vec4::new(f(q.x), f(q.y), f(q.z), f(q.w))),
        );
        let wall_ref = vec4s(p.wall_reference.iter().map(|r| r.as_vec3().extend(0.0)));
        init("params", bytemuck::bytes_of(params));
        init("pos", bytemuck::cast_slice(&pos));
        init("pos_build", bytemuck::cast_slice(&pos));
        init("vel", bytemuck::cast_slice(&vel));
        init("omega", bytemuck::cast_slice(&omega));
        init("quat", bytemuck::cast_slice(&quat));
        init("wall_ref", bytemuck::cast_slice(&wall_ref));
        init("body", bytemuck::cast_slice(&p.body));
        init("pairs", bytemuck::cast_slice(&pairs));
        // Temperatures and their per-slot heat flows exist only in heated scenes.
        let heated = !p.temperature.is_empty();
        // (T = x + y with y small, 1/C, 0), see integrate.wgsl.
        let temp: Vec<[f32; 4]> = if heated {
            (0..p.len())
                .map(|i| {
                    let hi = p.temperature[i] as f32;
                    [
                        hi,
                        (p.temperature[i] - hi as f64) as f32,
                        model.inverse_heat_capacity[i] as f32,
                        0.0,
                    ]
                })
                .collect()
        } else {
            Vec::new()
        };
        init("temp", bytemuck::cast_slice(&temp));
        let slot_heat = if heated {
            vec![[0.0f32; 2]; slots]
        } else {
            Vec::new()
        };
        init("slot_heat", bytemuck::cast_slice(&slot_heat));

        // Open contacts as the old lists (sorted by j within each i).
        let mut nbr = vec![0u32; slots];
        let mut nbr_count = vec![0u32; p.n_free.max(1)];
        let mut hist_a = vec![Vec4::ZERO; slots];
        let mut hist_b = vec![Vec4::ZERO; slots];
        // The adhesive law's plastic history exists only in adhesive scenes (one dummy slot
        // keeps the binding valid otherwise).
        let mut hist_c = vec![Vec4::ZERO; if adhesive { slots } else { 1 }];
        for c in &state.contacts {
            let i = c.i as usize;
            let s = nbr_count[i] as usize;
            if s < k {
                let slot = s * p.n_free + i; // slot-major, as slot_index() in common.wgsl
                nbr[slot] = c.j;
                // A state file keeps no ages: uploaded contacts count theirs from here.
                let packed = pack_history(&c.history(), 0.0);
                hist_a[slot] = Vec4::from_array(packed.a);
                hist_b[slot] = Vec4::from_array(packed.b);
                if adhesive {
                    hist_c[slot] = Vec4::from_array(packed.c);
                }
                nbr_count[i] += 1;
            }
        }
        init("nbr", bytemuck::cast_slice(&nbr));
        init("nbr_new", bytemuck::cast_slice(&nbr));
        init("nbr_count", bytemuck::cast_slice(&nbr_count));
        init("nbr_count_new", bytemuck::cast_slice(&nbr_count));
        init(
            "nbr_first_owned",
            bytemuck::cast_slice(&vec![0u32; p.n_free.max(1)]),
        );
        init("hist_a", bytemuck::cast_slice(&hist_a));
        init("hist_b", bytemuck::cast_slice(&hist_b));
        init("hist_c", bytemuck::cast_slice(&hist_c));
        init("hist_c_new", bytemuck::cast_slice(&hist_c));
        let zeros4 = vec![Vec4::ZERO; slots];
        for name in ["hist_a_new", "hist_b_new", "slot_force", "slot_torque"] {
            init(name, bytemuck::cast_slice(&zeros4));
        }
        init("partner", bytemuck::cast_slice(&vec![0u32; slots]));
        init(
            "contact_stats",
            bytemuck::cast_slice(&vec![[0.0f32; 4]; p.n_free.max(1)]),
        );
        let n_cells = params.n_cells as usize;
        init("cell_count", bytemuck::cast_slice(&vec![0u32; n_cells]));
        init("cell_start", bytemuck::cast_slice(&vec![0u32; n_cells + 1]));
        for name in ["cell_of", "cell_rank", "cell_sorted"] {
            init(name, bytemuck::cast_slice(&vec![0u32; p.len().max(1)]));
        }
        init("flags", bytemuck::cast_slice(&[0u32; 4]));
        init(
            "contact_times",
            bytemuck::cast_slice(&[0u32; CONTACT_TIME_BINS]),
        );
        let n_partials = (p.len() as u32)
            .div_ceil(super::kernels::REDUCE_THREADS)
            .max(1) as usize;
        init(
            "partials",
            bytemuck::cast_slice(&vec![Reduced::default(); n_partials]),
        );
        init("reduced", bytemuck::bytes_of(&Reduced::default()));
        GpuState {
            buffers,
            n_free,
            n_total,
            max_neighbors,
            n_cells: params.n_cells,
        }
    }

    pub fn buffer(&self, name: &str) -> &wgpu::Buffer {
        &self.buffers[name]
    }
}
