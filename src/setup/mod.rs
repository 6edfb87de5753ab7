//! Initial state of a scene: the free particles (a lattice fill, or a packing file) and the
//! wall particles.

mod fill;
pub mod lammps;
pub mod packing;
mod walls;

pub use fill::{initial_particles, planned_counts, FillError};

/// Small deterministic generator (SplitMix64) for fills: the same seed gives the same bed on
/// every machine.
pub(crate) struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [-1, 1).
    pub fn symmetric(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}
