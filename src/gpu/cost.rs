//! A cost model of the step: the bytes each pass moves and the floating-point work it does per
//! particle-step, counted from the kernels' loads and stores (`shaders/contact_forces.wgsl`,
//! `shaders/integrate.wgsl`) for a bed of a given number of listed and touching pairs, and the
//! throughput that predicts for a GPU of a given memory bandwidth. `kiln bench` prints it beside
//! what it measured; docs/ARCHITECTURE.md ("A cost model for real GPUs") derives the counts.
//!
//! On a GPU the step is memory-bound: ~700 flops against ~1–2 kB per particle-step, far below
//! any GPU's flops per byte. The model charges every access indexed by another particle or by
//! a pair (a gather: lanes of a warp read 16-byte entries tens of bytes apart) a whole 32-byte
//! sector, and assumes no reuse in cache: a bound from below on the throughput of large beds
//! (partners' positions are read by ~10 neighbours, so L2 absorbs some of it). Small beds are
//! bound by the two dispatches a step costs instead ([`DISPATCH_S`]).

use super::kernels::KernelConstants;

/// Bytes a gather moves per 16-byte entry (a 32-byte sector per lane).
const GATHER_SECTOR: f64 = 2.0;
/// Host-visible cost of one dispatch on a GPU driver [s] (launch and the barrier after it).
pub const DISPATCH_S: f64 = 5e-6;
/// Dispatches per step (`contact_forces`, `integrate`; the plane pass where there are planes).
const DISPATCHES_PER_STEP: f64 = 2.0;

/// What the bed looks like to the kernels, per free particle.
#[derive(Clone, Copy, Debug)]
pub struct BedShape {
    /// Pairs listed per free particle (owned: each pair counts once).
    pub listed: f64,
    /// Of those, touching (or holding an adhesive neck): the law runs for them.
    pub touching: f64,
}

/// Bytes and flops per particle-step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepCost {
    pub contact_forces_bytes: f64,
    pub integrate_bytes: f64,
    pub flops: f64,
}

impl StepCost {
    pub fn bytes(&self) -> f64 {
        self.contact_forces_bytes + self.integrate_bytes
    }
}

/// The step's cost per particle for kernels of `models` on a bed of `shape`.
pub fn step_cost(models: &KernelConstants, shape: BedShape) -> StepCost {
    let g = GATHER_SECTOR;
    let heat = models.heat as u8 as f64;
    let adhesion = models.adhesion as u8 as f64;
    let companion = models.companion as u8 as f64;
    // contact_forces, per particle: body, position and voxel texels, velocity, spin, the pair
    // range; the owned sums (force, torque; heat).
    let owner = 4.0 + 16.0 + 16.0 + 16.0 + 16.0 + 8.0 + 32.0 + 16.0 * heat;
    // Per listed pair (the first walk): the partner word, the partner's position and voxel.
    let listed = g * (4.0 + 16.0 + 16.0);
    // Per touching pair (the second walk): the walk's loads again, history a and b (and c),
    // the partner's velocity, spin and body, the pair table's two texels; history, force and
    // torque written; with heat both temperatures read and the heat entry written.
    let touching = g
        * (4.0 + 16.0 + 16.0 + 16.0 + 16.0 + 8.0 * adhesion + 16.0 + 16.0 + 4.0 + 32.0)
        + g * (16.0 + 16.0 + 8.0 * adhesion + 16.0 + 16.0)
        + heat * g * (16.0 + 16.0 + 8.0)
        + companion * g * (8.0 + 8.0 + 4.0);
    let contact_forces_bytes = owner + shape.listed * listed + shape.touching * touching;
    // integrate, per particle: own sums, the reference range, state read and written (position,
    // voxel, velocity, spin, and the two mirror texels); per listed reference the pair index
    // and partner word, per open one its force and torque (and heat).
    let particle = 32.0 + 16.0 * heat + 8.0 + 4.0 * 16.0 + 4.0 * 16.0 + 32.0 + heat * 32.0;
    let reference = g * (4.0 + 4.0);
    let open_reference = g * (16.0 + 16.0 + 8.0 * heat + 4.0 * companion);
    let integrate_bytes = particle + shape.listed * reference + shape.touching * open_reference;
    // Flops: a listed pair's separation (~25), a touching pair's law (~200: Hertz, damping,
    // Walton–Braun's power; Thornton–Ning's Newton iteration ~150 more), the update (~60).
    let law = 200.0 + 150.0 * adhesion + 20.0 * heat;
    let flops = shape.listed * 25.0 + shape.touching * law + 60.0 + shape.touching * 10.0;
    StepCost {
        contact_forces_bytes,
        integrate_bytes,
        flops,
    }
}

/// The particle-steps per second `cost` predicts for `n` free particles on a GPU that moves
/// `bandwidth` bytes per second: DRAM traffic plus the dispatches' fixed time.
pub fn predicted_rate(cost: &StepCost, n: f64, bandwidth: f64) -> f64 {
    let step_s = n * cost.bytes() / bandwidth + DISPATCHES_PER_STEP * DISPATCH_S;
    n / step_s
}

/// The memory bandwidth of GPUs kiln may meet [bytes/s], by a part of the adapter's name
/// (vendors' figures); `KILN_GPU_BANDWIDTH` (GB/s) overrides it for any other.
pub fn known_bandwidth(adapter: &str) -> Option<f64> {
    if let Some(gbs) = std::env::var("KILN_GPU_BANDWIDTH")
        .ok()
        .and_then(|s| s.trim().parse::<f64>().ok())
        .filter(|g| *g > 0.0)
    {
        return Some(gbs * 1e9);
    }
    let name = adapter.to_lowercase();
    const TABLE: [(&str, f64); 10] = [
        ("h200", 4.8e12),
        ("h100 pcie", 2.0e12),
        ("h100", 3.35e12),
        ("a100", 2.0e12),
        ("l40s", 8.64e11),
        ("rtx 4090", 1.008e12),
        ("rtx 4080", 7.17e11),
        ("rtx 4070", 5.04e11),
        ("rtx 3090", 9.36e11),
        ("rtx 3080", 7.6e11),
    ];
    TABLE
        .iter()
        .find(|(key, _)| name.contains(key))
        .map(|&(_, b)| b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The peers' drum: elastic with damping.
    fn plain() -> KernelConstants {
        KernelConstants {
            damping: true,
            ..KernelConstants::default()
        }
    }

    #[test]
    fn the_d40_bed_costs_about_a_kilobyte_and_a_half_per_particle_step() {
        // The settled D40 drum: 5.3 listed and 2.4 touching owned pairs per particle.
        let c = step_cost(
            &plain(),
            BedShape {
                listed: 5.3,
                touching: 2.4,
            },
        );
        assert!((1200.0..2500.0).contains(&c.bytes()), "{c:?}");
        assert!((500.0..1000.0).contains(&c.flops), "{c:?}");
        // contact_forces moves most of it.
        assert!(c.contact_forces_bytes > 2.0 * c.integrate_bytes, "{c:?}");
    }

    #[test]
    fn heat_and_adhesion_cost_more_and_large_beds_are_bandwidth_bound() {
        let shape = BedShape {
            listed: 5.3,
            touching: 2.4,
        };
        let base = step_cost(&plain(), shape);
        let full = step_cost(
            &KernelConstants {
                heat: true,
                adhesion: true,
                ..plain()
            },
            shape,
        );
        assert!(full.bytes() > base.bytes() && full.flops > base.flops);
        let h100 = known_bandwidth("NVIDIA H100 80GB HBM3").expect("a known GPU");
        let big = predicted_rate(&base, 1e7, h100);
        let small = predicted_rate(&base, 2880.0, h100);
        // 10⁷ particles: within 1 % of the bandwidth bound; 2 880: bound by the dispatches.
        assert!((big - h100 / base.bytes()).abs() < 0.01 * big, "{big}");
        assert!(small < 0.5 * big, "{small} {big}");
        assert!(known_bandwidth("llvmpipe (LLVM 15.0.6, 256 bits)").is_none());
    }
}
