//! The memory a scene needs, known before anything is built: the size of every GPU buffer
//! ([`Buffer::bytes`], checked against the allocated buffers in tests/memory.rs) and the host's
//! peak, so that `kiln check` can report them and `kiln run` refuse what cannot fit.

use super::buffers::{Buffer, CONTACT_TIME_BINS};
use super::kernels::REDUCE_CHUNK;
use super::mirrors::{mirror_bytes, mirror_rows, MIRROR_WIDTH, PAIR_TABLE_TEXELS};
use super::params::{storage_bytes, uniform_bytes, PairParams, Plane, Reduced, StepParams};
use crate::scene::{Container, Scene};

/// What sizes the GPU buffers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    pub n_free: u64,
    pub n_total: u64,
    /// Pairs the pair buffers hold (see [`crate::model::initial_pair_capacity`]); they grow at a
    /// rebuild that lists more.
    pub pair_capacity: u64,
    pub n_cells: u64,
    pub n_body_types: u64,
    /// Faces of the pair table: the body types and a face B per Janus species.
    pub n_faces: u64,
    /// Planar walls.
    pub n_planes: u64,
    pub adhesive: bool,
    pub heated: bool,
    /// A companion temperature field (`[heat.companion]`).
    pub companion: bool,
    /// Scenes stepped together in one state (`gpu::replicas`); 1 for a run.
    pub n_replicas: u64,
}

impl Layout {
    /// Entries of the per-pair buffers.
    pub fn pairs(&self) -> u64 {
        self.pair_capacity.max(1)
    }

    /// The layout of a scene with `n_free` free and `n_walls` wall particles, its grid
    /// estimated from the container (the run builds it from the initial particles' bounds).
    pub fn of_scene(scene: &Scene, n_free: u64, n_walls: u64) -> Layout {
        let r = scene.max_radius();
        let reach = 2.0 * r * (1.0 + crate::model::SKIN_FRACTION);
        let cells = |extent: f64| ((extent + 4.0 * reach) / reach).floor().max(1.0);
        let n_cells = match scene.container {
            Container::Tumbler {
                diameter, length, ..
            } => cells(diameter + 4.0 * r).powi(2) * (length / reach).floor().max(1.0),
            Container::Box {
                width,
                height,
                length,
                ..
            } => cells(width + 2.0 * r) * cells(height + r) * (length / reach).floor().max(1.0),
            Container::Hopper {
                width,
                height,
                length,
                ..
            } => cells(width) * cells(2.0 * height) * (length / reach).floor().max(1.0),
            Container::Collision { gap, .. } => cells(4.0 * r + gap) * cells(2.0 * r).powi(2),
        };
        Layout {
            n_free,
            n_total: n_free + n_walls,
            pair_capacity: crate::model::initial_pair_capacity(n_free, 0),
            n_cells: n_cells.min(u64::MAX as f64) as u64,
            n_body_types: scene.pairs.len() as u64,
            n_faces: scene.pairs.n_faces() as u64,
            n_planes: scene.planes.len() as u64,
            adhesive: scene.pairs.pairs().iter().any(|p| p.surface_energy > 0.0),
            heated: scene.heat.is_some(),
            companion: scene.companion().is_some(),
            n_replicas: 1,
        }
    }
}

impl Buffer {
    /// Bytes of this buffer as allocated for `l` (every buffer holds at least 16).
    pub fn bytes(self, l: &Layout) -> u64 {
        let (n, free, pairs) = (l.n_total, l.n_free.max(1), l.pairs());
        let stride = |one: usize, two: usize| (two - one) as u64;
        let pair_stride = stride(
            storage_bytes(&vec![PairParams::default(); 1]).len(),
            storage_bytes(&vec![PairParams::default(); 2]).len(),
        );
        let plane_stride = stride(
            storage_bytes(&vec![Plane::default(); 1]).len(),
            storage_bytes(&vec![Plane::default(); 2]).len(),
        );
        let plane_slots = l.n_free * l.n_planes;
        let reduced_stride = stride(
            storage_bytes(&vec![Reduced::default(); 1]).len(),
            storage_bytes(&vec![Reduced::default(); 2]).len(),
        );
        let bytes = match self {
            Buffer::Params => uniform_bytes(&StepParams::default()).len() as u64,
            Buffer::Body => 4 * n,
            Buffer::Pairs => pair_stride * l.n_faces * l.n_faces,
            Buffer::BodyFaces => 4 * l.n_faces,
            Buffer::Replicas => 16 * l.n_replicas,
            Buffer::WallClock => 16 * super::buffers::MAX_BATCH * l.n_replicas,
            Buffer::Planes => plane_stride * l.n_planes,
            Buffer::PlanePairs => pair_stride * l.n_faces * l.n_planes,
            Buffer::PlaneHistA | Buffer::PlaneHistB => 16 * plane_slots,
            Buffer::PlaneHistC => {
                if l.adhesive {
                    8 * plane_slots
                } else {
                    0
                }
            }
            // Three vec4 per free particle, in scenes with walls.
            Buffer::PlaneEffect => {
                if l.n_planes > 0 {
                    48 * l.n_free
                } else {
                    0
                }
            }
            Buffer::WallRef => 16 * (n - l.n_free),
            Buffer::Pos
            | Buffer::PosBuild
            | Buffer::PosCell
            | Buffer::Vel
            | Buffer::Omega
            | Buffer::Quat => 16 * n,
            Buffer::Temp => {
                if l.heated {
                    16 * n
                } else {
                    0
                }
            }
            Buffer::TempCompanion => {
                if l.companion {
                    8 * n
                } else {
                    0
                }
            }
            Buffer::PairHeatCompanion => {
                if l.companion {
                    4 * pairs
                } else {
                    0
                }
            }
            // Heat flows, and a rebuild's stash of the histories' `c` (adhesive scenes).
            Buffer::PairHeat => {
                if l.heated || l.adhesive {
                    8 * pairs
                } else {
                    0
                }
            }
            Buffer::PairStart | Buffer::PairStartNew | Buffer::RefStart => 4 * (free + 1),
            Buffer::PairCount | Buffer::RefCount => 4 * free,
            Buffer::PairPartner | Buffer::PairPartnerNew | Buffer::RefPair => 4 * pairs,
            Buffer::HistA | Buffer::HistB | Buffer::PairForce | Buffer::PairTorque => 16 * pairs,
            Buffer::HistC => {
                if l.adhesive {
                    8 * pairs
                } else {
                    16
                }
            }
            // Three vec4 per free particle.
            Buffer::OwnEffect => 48 * free,
            Buffer::CellCount => 4 * l.n_cells,
            Buffer::CellStart => 4 * (l.n_cells + 1),
            Buffer::CellOf | Buffer::CellRank | Buffer::CellSorted => 4 * n.max(1),
            // (An upper bound for several replicas: each gets as many as the largest needs.)
            Buffer::Partials => {
                reduced_stride * l.n_replicas * n.div_ceil(REDUCE_CHUNK as u64).max(1)
            }
            Buffer::Reduced => reduced_stride * l.n_replicas,
            Buffer::Flags => 16,
            Buffer::ContactTimes => 4 * CONTACT_TIME_BINS as u64 * l.n_replicas,
        };
        bytes.max(16)
    }
}

/// The memory a scene needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MemoryEstimate {
    pub layout: Layout,
    /// All GPU buffers [bytes].
    pub device: u64,
    /// The largest single buffer (what one storage binding must hold).
    pub largest: (Buffer, u64),
    /// The mirrors' textures (positions and the pair table) [bytes] (`gpu::mirrors`; in
    /// `device`).
    pub mirrors: u64,
    /// Peak host memory while building, uploading and reading back the state [bytes]: the f64
    /// particles twice (the state and its download), the upload's staging arrays, the largest
    /// buffer's bytes, and the contact histories read back.
    pub host: u64,
}

impl MemoryEstimate {
    pub fn new(layout: Layout) -> Self {
        let (device, largest) =
            Buffer::ALL
                .iter()
                .fold((0, (Buffer::Params, 0)), |(sum, big), &b| {
                    let bytes = b.bytes(&layout);
                    (sum + bytes, if bytes > big.1 { (b, bytes) } else { big })
                });
        // Host f64 state: three vectors, a quaternion, radius, body, temperatures.
        let particle = 3 * 24
            + 32
            + 8
            + 4
            + if layout.heated { 16 } else { 0 }
            + if layout.companion { 16 } else { 0 };
        let n = layout.n_total;
        let host = 2 * particle * n + 64 * n + 56 * layout.pairs() + largest.1;
        let mirrors = mirror_bytes(n, layout.n_faces * layout.n_faces);
        MemoryEstimate {
            layout,
            device: device + mirrors,
            largest,
            mirrors,
            host,
        }
    }

    /// Device bytes per free particle.
    pub fn device_per_particle(&self) -> f64 {
        self.device as f64 / self.layout.n_free.max(1) as f64
    }

    /// Whether the largest buffer fits one storage binding of `limits`, and the position
    /// mirrors a texture.
    pub fn fits(&self, limits: &wgpu::Limits) -> bool {
        self.largest.1 <= limits.max_storage_buffer_binding_size
            && self.largest.1 <= limits.max_buffer_size
            && self.mirrors_fit(limits)
    }

    /// Whether the mirrors' rows fit the adapter's largest 2D texture.
    pub fn mirrors_fit(&self, limits: &wgpu::Limits) -> bool {
        let entries = self.layout.n_faces * self.layout.n_faces;
        let rows = mirror_rows(self.layout.n_total).max(mirror_rows(PAIR_TABLE_TEXELS * entries));
        rows <= limits.max_texture_dimension_2d as u64
    }

    /// The most free particles (walls in proportion) whose largest buffer fits `limits` and
    /// whose mirrors fit a texture.
    pub fn largest_fitting(&self, limits: &wgpu::Limits) -> u64 {
        let cap = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size) as f64;
        let free = self.layout.n_free.max(1) as f64;
        let per_free = self.largest.1 as f64 / free;
        let texels = MIRROR_WIDTH as f64 * limits.max_texture_dimension_2d as f64;
        let mirrored = texels * free / self.layout.n_total.max(1) as f64;
        (cap / per_free).min(mirrored).floor() as u64
    }
}

/// Host memory available now [bytes] (Linux: MemAvailable of /proc/meminfo), if known.
pub fn available_host_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Bytes as MiB/GiB for people.
pub fn human_bytes(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= (1u64 << 30) as f64 {
        format!("{:.2} GiB", b / (1u64 << 30) as f64)
    } else {
        format!("{:.1} MiB", b / (1u64 << 20) as f64)
    }
}

/// Why a scene cannot be built on this machine.
#[derive(Debug, thiserror::Error)]
pub enum MemoryError {
    #[error("the scene needs about {} of host memory ({n_free} free particles, {} bytes each on the device), but {} is available; lower fill.level or the container size", human_bytes(*needed), *device / (*n_free).max(1), human_bytes(*available))]
    Host {
        needed: u64,
        available: u64,
        device: u64,
        n_free: u64,
    },
    #[error("the scene's largest GPU buffer ({buffer}) needs {} but this adapter allows {} in one binding: at most about {fit} free particles of this scene fit; run a smaller scene or use a GPU with larger limits", human_bytes(*needed), human_bytes(*limit))]
    Device {
        buffer: &'static str,
        needed: u64,
        limit: u64,
        fit: u64,
    },
    #[error("the scene's {particles} particles need position mirrors of {rows} texture rows of {MIRROR_WIDTH}, but this adapter's textures hold {limit} rows: at most about {fit} free particles of this scene fit; run a smaller scene or use a GPU with larger limits")]
    Mirrors {
        particles: u64,
        rows: u64,
        limit: u32,
        fit: u64,
    },
}

/// The scene's memory estimate, refused if the host (its available memory now) or one storage
/// binding of `limits` cannot hold it. `None` where the free particle count is known only once
/// the packing file is read (the adapter's limits are checked again then, on upload).
pub fn check_scene(
    scene: &Scene,
    limits: Option<&wgpu::Limits>,
) -> Result<Option<MemoryEstimate>, MemoryError> {
    let (free, walls) = crate::setup::planned_counts(scene);
    let Some(free) = free else {
        return Ok(None);
    };
    let estimate = MemoryEstimate::new(Layout::of_scene(scene, free as u64, walls as u64));
    if let Some(available) = available_host_memory() {
        if estimate.host > available {
            return Err(MemoryError::Host {
                needed: estimate.host,
                available,
                device: estimate.device,
                n_free: free as u64,
            });
        }
    }
    if let Some(limits) = limits {
        if !estimate.mirrors_fit(limits) {
            return Err(MemoryError::Mirrors {
                particles: estimate.layout.n_total,
                rows: mirror_rows(estimate.layout.n_total),
                limit: limits.max_texture_dimension_2d,
                fit: estimate.largest_fitting(limits),
            });
        }
        if !estimate.fits(limits) {
            return Err(MemoryError::Device {
                buffer: estimate.largest.0.name(),
                needed: estimate.largest.1,
                limit: limits
                    .max_storage_buffer_binding_size
                    .min(limits.max_buffer_size),
                fit: estimate.largest_fitting(limits),
            });
        }
    }
    Ok(Some(estimate))
}
