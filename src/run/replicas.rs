//! Several scenes run as replicas of one GPU state (`gpu::replicas`): a sweep's variants
//! stepped by the same dispatches, each writing the outputs its own run would (stats, state
//! and checkpoints, images, VTK, analyses, `summary.json` in its folder), bit for bit.
//!
//! The scenes are grouped: those with equal replica keys (kernels, time step and length, grid,
//! gravity; see [`crate::gpu::replicas::replica_key`]) starting from the same step share a
//! state; the others, and scenes that cannot be replicas (collision rigs, planar walls), run on
//! their own. A group that does not fit one storage binding of the adapter is run in chunks of
//! the most replicas that fit. A replica that fails (a guard) is finished as its run alone would
//! be and dropped; the others continue from their states at that step, as a resumed run would.

use std::time::Instant;

use super::session::{ReplicaStates, ReplicaView, SceneRun};
use super::{interrupt_requested, progress, run_scene, RunError, RunOptions, RunSummary};
use crate::gpu::memory::{human_bytes, MemoryEstimate};
use crate::gpu::replicas::{replica_key, ReplicaKey};
use crate::gpu::{GpuContext, GpuSimulation, StepError};
use crate::model::Model;
use crate::scene::Scene;
use crate::state::SimState;

/// How each scene of a set run as replicas ended, in the scenes' order, and how the set ran.
pub struct ReplicaRuns {
    pub results: Vec<Result<RunSummary, RunError>>,
    /// Per shared state: how many scenes it held (1: run on its own).
    pub groups: Vec<usize>,
    /// Stopped by the interrupt flag.
    pub interrupted: bool,
}

impl ReplicaRuns {
    /// "in G GPU state(s) of a, b, … replica(s)": how the scenes shared states.
    pub fn sharing(&self) -> String {
        let sizes: Vec<String> = self.groups.iter().map(usize::to_string).collect();
        format!(
            "in {} GPU state(s) of {} replica(s)",
            self.groups.len(),
            sizes.join(", ")
        )
    }
}

/// How scenes divide into shared states.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StatePlan {
    /// Scenes (their indices) stepped together: equal keys and starting step, in order.
    pub groups: Vec<Vec<usize>>,
    /// Scenes that run on their own, and why.
    pub alone: Vec<(usize, String)>,
}

/// The shared states of scenes starting from `states` (each the scene's initial fill or the
/// state it resumes).
pub fn plan_states<'s>(
    items: impl IntoIterator<Item = (usize, &'s Scene, &'s SimState)>,
) -> StatePlan {
    let mut plan = StatePlan::default();
    let mut keys: Vec<(ReplicaKey, u64)> = Vec::new();
    for (k, scene, state) in items {
        match replica_key(scene, &Model::for_state(scene, state)) {
            Err(why) => plan.alone.push((k, why)),
            Ok(key) => {
                let at = (key, state.step);
                match keys.iter().position(|g| *g == at) {
                    Some(g) => plan.groups[g].push(k),
                    None => {
                        keys.push(at);
                        plan.groups.push(vec![k]);
                    }
                }
            }
        }
    }
    plan
}

/// Runs `scenes` as replicas wherever they can share a state, each with `opts(scene)`.
pub fn run_replicas(
    ctx: &GpuContext,
    scenes: &[Scene],
    opts: impl Fn(&Scene) -> RunOptions,
) -> ReplicaRuns {
    let mut results: Vec<Option<Result<RunSummary, RunError>>> =
        (0..scenes.len()).map(|_| None).collect();
    let mut opened: Vec<Option<SceneRun>> = Vec::with_capacity(scenes.len());
    for (k, scene) in scenes.iter().enumerate() {
        match SceneRun::open(ctx, scene, &opts(scene)) {
            Err(e) => {
                results[k] = Some(Err(e));
                opened.push(None);
            }
            Ok(run) => opened.push(Some(run)),
        }
    }
    let plan = plan_states(
        opened
            .iter()
            .enumerate()
            .filter_map(|(k, run)| run.as_ref().map(|r| (k, &r.scene, &r.initial))),
    );
    let groups: Vec<Vec<(usize, SceneRun)>> = plan
        .groups
        .iter()
        .map(|g| {
            g.iter()
                .map(|&k| (k, opened[k].take().expect("planned once")))
                .collect()
        })
        .collect();
    let alone: Vec<usize> = plan.alone.iter().map(|(k, _)| *k).collect();
    let mut sizes = Vec::new();
    let mut interrupted = false;
    for group in groups {
        for chunk in fitting_chunks(ctx, group) {
            if interrupted {
                for (k, run) in chunk {
                    results[k] = Some(Err(RunError::Interrupted {
                        scene: run.scene.name.clone(),
                    }));
                }
                continue;
            }
            sizes.push(chunk.len());
            let (ids, runs): (Vec<usize>, Vec<SceneRun>) = chunk.into_iter().unzip();
            let stopped = run_group(ctx, runs);
            for (k, r) in ids.into_iter().zip(stopped.results) {
                results[k] = Some(r);
            }
            interrupted |= stopped.interrupted;
        }
    }
    for k in alone {
        if interrupted {
            results[k] = Some(Err(RunError::Interrupted {
                scene: scenes[k].name.clone(),
            }));
            continue;
        }
        sizes.push(1);
        let r = run_scene(ctx, &scenes[k], &opts(&scenes[k]));
        interrupted |= r.as_ref().is_ok_and(|s| s.interrupted);
        results[k] = Some(r);
    }
    ReplicaRuns {
        results: results
            .into_iter()
            .map(|r| r.expect("every scene has a result"))
            .collect(),
        groups: sizes,
        interrupted,
    }
}

/// The group in chunks whose joint state fits one storage binding of the adapter (the pair
/// and particle buffers grow with the replicas' particles together).
fn fitting_chunks<'c>(
    ctx: &GpuContext,
    group: Vec<(usize, SceneRun<'c>)>,
) -> Vec<Vec<(usize, SceneRun<'c>)>> {
    let limit = ctx
        .limits
        .max_storage_buffer_binding_size
        .min(ctx.limits.max_buffer_size);
    let largest = |run: &SceneRun| {
        let p = &run.initial.particles;
        let layout = crate::gpu::memory::Layout::of_scene(
            &run.scene,
            p.n_free as u64,
            (p.len() - p.n_free) as u64,
        );
        MemoryEstimate::new(layout).largest.1
    };
    let need: u64 = group.iter().map(|(_, r)| largest(r)).sum();
    if need <= limit || group.len() == 1 {
        return vec![group];
    }
    let per = largest(&group[0].1).max(1);
    let fit = (limit / per).max(1) as usize;
    eprintln!(
        "kiln: {} replicas need {} in one buffer and this adapter allows {}: at most {fit} fit in one state; running them {fit} at a time",
        group.len(),
        human_bytes(need),
        human_bytes(limit)
    );
    let mut chunks = Vec::new();
    let mut rest = group.into_iter().peekable();
    while rest.peek().is_some() {
        chunks.push(rest.by_ref().take(fit).collect());
    }
    chunks
}

/// How one shared state's runs ended.
struct GroupResults {
    results: Vec<Result<RunSummary, RunError>>,
    interrupted: bool,
}

/// The runs of one shared state: each still going (`runs[m]`) or ended (`results[m]`), and
/// which run each replica of the current state is (`members[r]`).
struct Group<'c> {
    runs: Vec<Option<SceneRun<'c>>>,
    results: Vec<Option<Result<RunSummary, RunError>>>,
    members: Vec<usize>,
    states: ReplicaStates,
    start: Instant,
}

impl<'c> Group<'c> {
    /// Replica r of `sim`, seen as its scene's own simulation.
    fn view<'s, 'a>(&'s self, sim: &'s GpuSimulation<'a>, r: usize) -> ReplicaView<'s, 'a> {
        ReplicaView::of(sim, r, &self.states)
    }

    /// Ends replica r's run with `result` (its outputs written as its run alone would).
    fn end(
        &mut self,
        sim: &GpuSimulation,
        r: usize,
        result: Result<(), RunError>,
        interrupted: bool,
    ) {
        let m = self.members[r];
        if let Some(run) = self.runs[m].take() {
            let wall = self.start.elapsed().as_secs_f64();
            let summary = run.finish(&self.view(sim, r), result, interrupted, wall);
            self.results[m] = Some(summary);
        }
    }

    /// Whether some replica's run has ended.
    fn has_ended(&self) -> bool {
        self.members.iter().any(|&m| self.runs[m].is_none())
    }

    /// The next step any run must stop at.
    fn next_stop(&self, step: u64) -> Option<u64> {
        self.members
            .iter()
            .filter_map(|&m| self.runs[m].as_ref())
            .map(|run| run.next_stop(step))
            .min()
    }
}

/// Runs scenes with equal keys from the same step as replicas of one state. A run that ends
/// (its last step, or a failed guard) is finished and its replica dropped: the others go on
/// in a state without it, from their states at that step.
fn run_group(ctx: &GpuContext, runs: Vec<SceneRun>) -> GroupResults {
    let scenes: Vec<Scene> = runs.iter().map(|r| r.scene.clone()).collect();
    let states: Vec<_> = runs.iter().map(|r| r.initial.clone()).collect();
    let mut sim = match GpuSimulation::with_replicas(ctx, &scenes, &states) {
        Ok(sim) => sim,
        Err(e) => {
            return GroupResults {
                results: runs.iter().map(|_| Err(shared_failure(&e))).collect(),
                interrupted: false,
            }
        }
    };
    let opts = runs[0].options().clone();
    let particles: usize = runs.iter().map(SceneRun::particles).sum();
    let total = runs.iter().map(SceneRun::end).max().unwrap_or(0);
    let n = runs.len();
    let mut g = Group {
        runs: runs.into_iter().map(Some).collect(),
        results: (0..n).map(|_| None).collect(),
        members: (0..n).collect(),
        states: ReplicaStates::default(),
        start: Instant::now(),
    };
    for r in 0..n {
        let Some(mut run) = g.runs[r].take() else {
            continue;
        };
        let begun = run.begin(&g.view(&sim, r));
        g.runs[r] = Some(run);
        if let Err(e) = begun {
            g.end(&sim, r, Err(e), false);
        }
    }
    let first = sim.step();
    let mut progress = progress::Progress::new(opts.progress, total, first);
    let mut interrupted = false;
    loop {
        // Drop the replicas whose runs have ended.
        if g.has_ended() {
            match without_ended(ctx, &sim, &mut g) {
                Ok(Some(next)) => sim = next,
                Ok(None) => break,
                Err(e) => {
                    for m in std::mem::take(&mut g.members) {
                        g.runs[m] = None;
                        g.results[m] = Some(Err(shared_failure(&e)));
                    }
                    break;
                }
            }
        }
        let target = g.next_stop(sim.step()).unwrap_or(total);
        let slice_end = (sim.step() + 4 * crate::gpu::simulation::MAX_BATCH).min(target);
        match sim.advance_to(slice_end) {
            Ok(()) => {}
            Err(StepError::Replica { replica, source }) => {
                // That scene ends as its run alone would; the others go on without it.
                g.end(&sim, replica, Err(RunError::Step(*source)), false);
                continue;
            }
            Err(e) => {
                // Not one replica's failure (the device): every run ends with it.
                for r in 0..g.members.len() {
                    g.end(&sim, r, Err(shared_failure(&e)), false);
                }
                break;
            }
        }
        for r in 0..g.members.len() {
            let m = g.members[r];
            let Some(mut run) = g.runs[m].take() else {
                continue;
            };
            let stop = run.at_stop(&g.view(&sim, r));
            let ended = sim.step() >= run.end();
            g.runs[m] = Some(run);
            match stop {
                Err(e) => g.end(&sim, r, Err(e), false),
                Ok(()) if ended => g.end(&sim, r, Ok(()), false),
                Ok(()) => {}
            }
        }
        // (The stop's states are not kept past it: a large bed's would double the host's.)
        if !g.has_ended() {
            g.states.clear();
        }
        let steps = (sim.step() - first) as f64;
        let seconds = g.start.elapsed().as_secs_f64().max(1e-9);
        progress.update(&progress::Position {
            step: sim.step(),
            total,
            dt: scenes[0].time.dt,
            rate: particles as f64 * steps / seconds,
            steps_per_second: steps / seconds,
        });
        if interrupt_requested(&opts) {
            interrupted = true;
            break;
        }
    }
    progress.finish();
    for r in 0..g.members.len() {
        g.end(&sim, r, Ok(()), interrupted);
    }
    GroupResults {
        results: g
            .results
            .into_iter()
            .map(|r| r.expect("every replica has a result"))
            .collect(),
        interrupted,
    }
}

/// The error a run takes when the state it shares fails as a whole.
fn shared_failure(e: &dyn std::fmt::Display) -> RunError {
    RunError::SharedState {
        reason: e.to_string(),
    }
}

/// A state of the replicas of `sim` whose runs go on, at the same step (`None` if none do):
/// each first keeps the wall contacts counted so far (the new state counts from zero), then
/// the states go through the host as a resumed run's do, bit for bit.
fn without_ended<'a>(
    ctx: &'a GpuContext,
    sim: &GpuSimulation<'a>,
    g: &mut Group,
) -> Result<Option<GpuSimulation<'a>>, RunError> {
    let mut states = g.states.take_all(sim)?;
    for r in 0..g.members.len() {
        let m = g.members[r];
        if let Some(mut run) = g.runs[m].take() {
            let kept = run.keep_wall_contacts(&g.view(sim, r));
            g.runs[m] = Some(run);
            kept?;
        }
    }
    g.states.clear();
    let going_on: Vec<bool> = g.members.iter().map(|&m| g.runs[m].is_some()).collect();
    let mut keep = going_on.iter();
    states.retain(|_| *keep.next().expect("a state per replica"));
    let mut keep = going_on.iter();
    g.members
        .retain(|_| *keep.next().expect("a flag per replica"));
    if g.members.is_empty() {
        return Ok(None);
    }
    let scenes: Vec<Scene> = g
        .members
        .iter()
        .filter_map(|&m| g.runs[m].as_ref().map(|r| r.scene.clone()))
        .collect();
    Ok(Some(GpuSimulation::with_replicas(ctx, &scenes, &states)?))
}
