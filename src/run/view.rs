//! What a run reads of the simulation that advances it: a scene's own simulation or its
//! replica in a shared state (`session::ReplicaView`), so that the run's outputs and the VTK
//! series read both alike.

use crate::gpu::{ListCounters, StepError};
use crate::state::SimState;
use crate::stats::Stats;

/// What a run reads of the simulation that advances it.
pub trait RunView {
    /// Steps taken.
    fn step(&self) -> u64;
    /// The statistics row of the current step.
    fn stats(&self) -> Stats;
    /// The scene's state at the current step.
    fn read_state(&self) -> Result<SimState, StepError>;
    /// The wall-contact histogram since the simulation was built.
    fn wall_contact_durations(&self) -> Result<Vec<u32>, StepError>;
    /// Neighbour-list counters (shared by all replicas of a state).
    fn counters(&self) -> ListCounters;
}
