//! One scene's run as its simulation advances: what it writes and gathers at each stop (a
//! statistics row, mixing and surface samples, images, VTK frames, checkpoints) and at its end
//! (the state file, the end-of-run analyses, `summary.json`). The simulation is seen through a
//! [`RunView`], a [`ReplicaView`]: the only replica of a scene's own simulation (`kiln run`),
//! or its replica in a sweep's shared state, so a replica's outputs are those of the scene run
//! alone.

use std::cell::RefCell;
use std::path::PathBuf;

use super::end_files::EndOfRunFiles;
use super::view::RunView;
use super::{
    checkpoint, checkpoint_path, latest_state, progress::Position, read_state_file, report,
    run_time, stats_log, vtk_series, write_state_file, Observables, Resume, RunError, RunOptions,
    RunRecord, RunSummary, StateFile, CSV_HEADER, STATE_FORMAT, SUMMARY_FILE,
};
use crate::gpu::{GpuContext, GpuSimulation, ListCounters, StepError};
use crate::scene::{Container, Scene};
use crate::setup::initial_particles;
use crate::state::SimState;
use crate::stats::Stats;

/// Every replica's state at one step, downloaded once for all the reads of a stop and all
/// replicas.
#[derive(Default)]
pub struct ReplicaStates(RefCell<Option<(u64, Vec<SimState>)>>);

impl ReplicaStates {
    /// Forgets the states (after a stop, or when the replicas change).
    pub fn clear(&self) {
        *self.0.borrow_mut() = None;
    }

    /// Replica `r`'s state at `sim`'s step, downloading every replica's once per step.
    fn get(&self, sim: &GpuSimulation, r: usize) -> Result<SimState, StepError> {
        let mut cache = self.0.borrow_mut();
        if cache.as_ref().is_none_or(|(step, _)| *step != sim.step()) {
            *cache = Some((sim.step(), sim.read_replica_states()?));
        }
        let (_, states) = cache.as_ref().expect("filled above");
        Ok(states[r].clone())
    }

    /// Every replica's state at `sim`'s step (the cached ones, if of this step), leaving the
    /// cache empty.
    pub fn take_all(&self, sim: &GpuSimulation) -> Result<Vec<SimState>, StepError> {
        match self.0.borrow_mut().take() {
            Some((step, states)) if step == sim.step() => Ok(states),
            _ => sim.read_replica_states(),
        }
    }
}

/// One replica of a simulation (a run's is its only one), seen as the scene's own.
pub struct ReplicaView<'s, 'a> {
    pub sim: &'s GpuSimulation<'a>,
    pub replica: usize,
    pub states: &'s ReplicaStates,
}

impl<'s, 'a> ReplicaView<'s, 'a> {
    /// Replica `replica` of `sim`, its state reads shared through `states`.
    pub fn of(sim: &'s GpuSimulation<'a>, replica: usize, states: &'s ReplicaStates) -> Self {
        ReplicaView {
            sim,
            replica,
            states,
        }
    }
}

impl RunView for ReplicaView<'_, '_> {
    fn step(&self) -> u64 {
        self.sim.step()
    }
    fn stats(&self) -> Stats {
        self.sim.replica_stats(self.replica)
    }
    fn read_state(&self) -> Result<SimState, StepError> {
        self.states.get(self.sim, self.replica)
    }
    fn wall_contact_durations(&self) -> Result<Vec<u32>, StepError> {
        Ok(self
            .sim
            .replica_wall_contact_durations()?
            .swap_remove(self.replica))
    }
    fn counters(&self) -> ListCounters {
        self.sim.counters()
    }
}

/// A scene's run in progress.
pub struct SceneRun<'c> {
    ctx: &'c GpuContext,
    pub scene: Scene,
    opts: RunOptions,
    /// The state the run started from (the initial fill, or the resumed state).
    pub initial: SimState,
    pub resumed_from: Option<PathBuf>,
    pub record: RunRecord,
    stats_log: stats_log::StatsLog,
    renderer: Option<crate::render::Renderer>,
    /// Held for the life of the run: no second run writes this folder meanwhile.
    _lock: super::FolderLock,
    first_step: u64,
    /// Snapshot steps still ahead (images and VTK frames), across all series.
    shots: Vec<(u64, usize)>,
    frames: Vec<(u64, usize)>,
    images_written: Vec<PathBuf>,
    checkpoints: checkpoint::CheckpointClock,
    run_time: run_time::RunTime,
    last: Stats,
    /// The binary pair whose mixing is sampled (tumblers with two plain species or more).
    mixing_pair: Option<(u32, u32)>,
    mixing_every: u64,
    /// Rotating tumblers: the drum diameter (the dynamic angle of repose is sampled).
    drum: Option<f64>,
    opens_at: Option<f64>,
    pub flow_stopped: bool,
}

/// How a session ended, for its summary.
struct Ending {
    step: u64,
    complete: bool,
    interrupted: bool,
    wall_seconds: f64,
    state_path: PathBuf,
}

impl<'c> SceneRun<'c> {
    /// Checks the scene and its folders, and finds the state to start from (the initial fill,
    /// or the state to resume). Nothing is simulated yet.
    pub fn open(ctx: &'c GpuContext, scene: &Scene, opts: &RunOptions) -> Result<Self, RunError> {
        super::check_time_step(scene, opts.allow_unsafe_dt)?;
        // Refuse unwritable folders now, not hours into the run.
        checkpoint::check_path_lengths(scene)?;
        checkpoint::check_writable(&scene.output)?;
        checkpoint::check_writable(checkpoint::checkpoint_folder(scene))?;
        crate::gpu::memory::check_scene(scene, Some(&ctx.limits))?;
        let lock = super::FolderLock::take(&scene.output)?;
        super::end_files::remove_leftover(&scene.output);
        let (resumed_from, initial, mut record) = match &opts.resume {
            Some(resume) => {
                let (path, file) = match resume {
                    Resume::Latest => latest_state(scene)?,
                    Resume::File(path) => (path.clone(), read_state_file(path, Some(scene))?),
                };
                // The run goes on only as the run it was (its length and outputs aside).
                let changes =
                    super::scenario_changes(&file.scenario, &scene.source).map_err(|reason| {
                        RunError::BadState {
                            path: path.clone(),
                            reason,
                        }
                    })?;
                if !changes.is_empty() {
                    return Err(RunError::ChangedScenario { path, changes });
                }
                (Some(path), file.state, file.record)
            }
            None => (
                None,
                SimState {
                    step: 0,
                    particles: initial_particles(scene)?,
                    contacts: Vec::new(),
                    plane_contacts: Vec::new(),
                    grid: None,
                },
                RunRecord::default(),
            ),
        };
        let header = format!(
            "{CSV_HEADER}{}{}",
            if scene.heat.is_some() {
                crate::stats::CSV_HEAT_COLUMNS
            } else {
                ""
            },
            scene.companion().map_or(String::new(), |c| format!(
                "{}{}",
                crate::stats::CSV_COMPANION_COLUMN,
                c.label
            ))
        );
        let stats_log = stats_log::StatsLog::create(
            &scene.output.join("stats.csv"),
            &header,
            resumed_from.as_ref().map(|_| initial.step),
        )?;
        let first_step = initial.step;
        let run_time =
            run_time::RunTime::open(&scene.output, resumed_from.as_ref().map(|_| first_step))?;
        let due = |st: u64| st > first_step || (st == 0 && first_step == 0);
        // (step, series) of every snapshot still ahead, in step order.
        let schedule = |series: &mut dyn Iterator<Item = &[u64]>| {
            let mut s: Vec<(u64, usize)> = series
                .enumerate()
                .flat_map(|(k, steps)| steps.iter().map(move |&st| (st, k)))
                .filter(|&(st, _)| due(st))
                .collect();
            s.sort_unstable();
            s
        };
        let shots = schedule(&mut scene.images.iter().map(|s| s.steps.as_slice()));
        let frames = schedule(&mut scene.vtk.iter().map(|s| s.steps.as_slice()));
        // Frames listed in the record after the resumed step were written by the run that was
        // stopped; they are written again.
        record.vtk_frames.retain(|(_, step, _)| !due(*step));
        let t = &scene.time;
        // Mixing of the binary pair (the first two plain species, Janus particles aside) in
        // tumblers, sampled at no more than about 200 statistics rows (each sample downloads
        // the particles).
        let janus: Vec<bool> = scene.species.iter().map(|s| s.janus.is_some()).collect();
        let mixing_pair = crate::analysis::mixing::binary_pair(&janus)
            .filter(|_| matches!(scene.container, Container::Tumbler { .. }));
        let drum = match scene.container {
            Container::Tumbler {
                diameter, omega, ..
            } if omega > 0.0 => Some(diameter),
            _ => None,
        };
        if matches!(scene.container, Container::Collision { .. })
            && initial.particles.n_free == 2
            && record.collision.is_none()
        {
            record.collision = Some(report::CollisionRecorder::new(&initial, scene.time.dt));
        }
        let opens_at = match scene.container {
            Container::Hopper { opens_at, .. } => Some(opens_at),
            _ => None,
        };
        Ok(SceneRun {
            ctx,
            scene: scene.clone(),
            opts: opts.clone(),
            renderer: (!scene.images.is_empty()).then(|| crate::render::Renderer::new(ctx)),
            _lock: lock,
            first_step,
            shots,
            frames,
            images_written: Vec::new(),
            checkpoints: checkpoint::CheckpointClock::new(scene, first_step),
            run_time,
            last: Stats::default(),
            mixing_pair,
            mixing_every: (t.total_steps / t.stats_every / 200).max(1),
            drum,
            opens_at,
            flow_stopped: false,
            initial,
            resumed_from,
            record,
            stats_log,
        })
    }

    /// How the run was asked to run.
    pub fn options(&self) -> &RunOptions {
        &self.opts
    }

    /// Adds the wall contacts counted by the view's simulation to the record (before that
    /// simulation is replaced by one that counts from zero).
    pub fn keep_wall_contacts(&mut self, view: &dyn RunView) -> Result<(), RunError> {
        self.record = self.session_record(view)?;
        Ok(())
    }

    /// Free particles of the scene.
    pub fn particles(&self) -> usize {
        self.initial.particles.n_free
    }

    /// The step the run ends at.
    pub fn end(&self) -> u64 {
        let t = &self.scene.time;
        self.opts
            .stop_at_step
            .unwrap_or(t.total_steps)
            .min(t.total_steps)
    }

    /// The snapshots due at the first step (before anything is simulated).
    pub fn begin(&mut self, view: &dyn RunView) -> Result<(), RunError> {
        self.run_time.start();
        self.snapshots(view)
    }

    /// The next step at which the run must stop to write something.
    pub fn next_stop(&self, step: u64) -> u64 {
        let every = self.scene.time.stats_every;
        let next = ((step / every) + 1) * every;
        next.min(self.end())
            .min(self.shots.first().map_or(u64::MAX, |&(st, _)| st))
            .min(self.frames.first().map_or(u64::MAX, |&(st, _)| st))
            .min(self.checkpoints.next_step(step))
    }

    /// Whether the run records every step (a collision rig's force history).
    pub fn step_by_step(&self) -> bool {
        self.record.collision.is_some()
    }

    /// What is due at the view's current step: a statistics row and its samples, snapshots,
    /// and a checkpoint.
    pub fn at_stop(&mut self, view: &dyn RunView) -> Result<(), RunError> {
        let t = &self.scene.time;
        let step = view.step();
        if step.is_multiple_of(t.stats_every) {
            self.last = view.stats();
            self.stats_log.write(&self.last)?;
            record_row(&mut self.record, &self.last);
            if let Some(opens_at) = self.opens_at {
                let state = view.read_state()?;
                self.record.discharge.push((
                    self.last.time,
                    report::discharged_fraction(&self.scene, &state),
                ));
                if report::flow_stopped(&self.record.discharge, opens_at) {
                    self.flow_stopped = true;
                    return Ok(());
                }
            }
            if (self.mixing_pair.is_some() || self.drum.is_some())
                && (step / t.stats_every).is_multiple_of(self.mixing_every)
            {
                self.sample(&view.read_state()?);
            }
            if self.record.theta_profiles.is_none() && self.theta_reached() {
                let state = view.read_state()?;
                self.record.theta_profiles = report::theta_profiles(&self.scene, &state);
            }
        }
        self.snapshots(view)?;
        if step < self.end() && self.checkpoints.due(step) {
            let file = self.state_file(view.read_state()?, false, self.session_record(view)?);
            if file.state.particles.is_finite() {
                let path = checkpoint_path(&self.scene, file.state.particles.len());
                write_state_file(&path, &file)?;
                self.checkpoints.written(step);
                self.run_time.written(step, None)?;
            }
        }
        Ok(())
    }

    /// Whether the last statistics row's ⟨θ⟩ reached [`super::record::THETA_PROFILES`] (heated
    /// tumblers with a wall temperature).
    fn theta_reached(&self) -> bool {
        let Some(heat) = &self.scene.heat else {
            return false;
        };
        let (Some(tw), Some(mean), Some(_)) =
            (heat.wall_temperature, self.last.mean_temperature, self.drum)
        else {
            return false;
        };
        let t0 = heat.initial_temperature;
        tw != t0 && (mean - t0) / (tw - t0) >= super::record::THETA_PROFILES
    }

    /// Mixing and surface samples of a statistics row.
    fn sample(&mut self, state: &SimState) {
        let scene = &self.scene;
        let d = 2.0 * scene.max_radius();
        let time = self.last.time;
        if let Some(m) = self.mixing_pair.and_then(|pair| {
            crate::analysis::mixing::mixing(&state.particles, pair, &scene.mixing_scale)
        }) {
            self.record.mixing.push((time, m));
        }
        if self.mixing_pair.is_some() && scene.species.len() >= 3 {
            let is = species_pairs(scene.species.len())
                .map(|pair| {
                    crate::analysis::mixing::mixing(&state.particles, pair, &scene.mixing_scale)
                        .map_or(f64::NAN, |m| m.intensity_of_segregation)
                })
                .collect();
            self.record.pair_mixing.push((time, is));
        }
        if let Some(fit) = self.drum.and_then(|diameter| {
            crate::analysis::repose::dynamic_angle(&state.particles, diameter, d)
        }) {
            self.record.surface_angles.push((time, fit.angle_deg.abs()));
        }
    }

    /// The progress of the run's session so far.
    pub(super) fn position(&self, step: u64, wall: f64) -> Position {
        let session_steps = (step - self.first_step) as f64;
        let wall = wall.max(1e-9);
        Position {
            step,
            total: self.scene.time.total_steps,
            dt: self.scene.time.dt,
            rate: self.particles() as f64 * session_steps / wall,
            steps_per_second: session_steps / wall,
        }
    }

    /// Ends the run at the view's current step: the last statistics row, the state file, the
    /// end-of-run analyses and `summary.json`. `result` is how the stepping ended (an error is
    /// returned after the state is kept, unless the state went non-finite).
    pub fn finish(
        mut self,
        view: &dyn RunView,
        result: Result<(), RunError>,
        interrupted: bool,
        wall_seconds: f64,
    ) -> Result<RunSummary, RunError> {
        let scene = self.scene.clone();
        let t = &scene.time;
        let step = view.step();
        // The last, shorter statistics interval of a run whose length is not a multiple of it.
        if result.is_ok()
            && !interrupted
            && step == t.total_steps
            && self.stats_log.last_step.is_none_or(|s| s < step)
        {
            self.last = view.stats();
            self.stats_log.write(&self.last)?;
            record_row(&mut self.record, &self.last);
        }
        // Keep the state even when the step failed (it shows where), unless it went
        // non-finite: no output holds NaN (statistics rows are written only after a batch
        // passed its checks).
        let state = view.read_state()?;
        let state_path = super::state_path(&scene, state.particles.len());
        let complete = (state.step >= t.total_steps || self.flow_stopped) && !interrupted;
        if !state.particles.is_finite() {
            eprintln!("{}: not written, the state holds non-finite values; stats.csv ends at the last good batch", state_path.display());
            result?;
            return Err(RunError::NonFiniteState { step: state.step });
        }
        let record = self.session_record(view)?;
        let file = self.state_file(state, complete, record);
        write_state_file(&state_path, &file)?;
        self.run_time.written(file.state.step, Some(wall_seconds))?;
        result?;
        // The analyses, all or none beside the state just written.
        let ending = Ending {
            step,
            complete,
            interrupted,
            wall_seconds,
            state_path: state_path.clone(),
        };
        EndOfRunFiles::new(&scene.output)
            .and_then(|files| {
                let summary = self.end_of_run_files(&files, view, &file, ending)?;
                files.commit()?;
                Ok(summary)
            })
            .map_err(|e| match e {
                RunError::Io { path, source } => RunError::EndOfRunFiles {
                    path,
                    source,
                    state: state_path,
                },
                e => e,
            })
    }

    /// The end-of-run analyses of the run that ended in `file`, written through `files`, and
    /// the run's summary (summary.json last).
    fn end_of_run_files(
        &mut self,
        files: &EndOfRunFiles,
        view: &dyn RunView,
        file: &StateFile,
        ending: Ending,
    ) -> Result<RunSummary, RunError> {
        let Ending {
            step,
            complete,
            interrupted,
            wall_seconds,
            state_path,
        } = ending;
        let scene = self.scene.clone();
        if scene.heat.is_some() && matches!(scene.container, Container::Tumbler { .. }) {
            report::write_profiles(files, &scene, &file.state)?;
        }
        if let Some(theta) = &file.record.theta_profiles {
            report::write_theta_profiles(files, &scene, theta)?;
        }
        let record = &file.record;
        let counters = view.counters();
        // Σ Hc of the final wall contacts, from the CPU reference's laws: built once, for
        // both temperature fields.
        let wall_conductance = std::cell::OnceCell::new();
        let wall_conductance = || {
            *wall_conductance.get_or_init(|| {
                crate::cpu::CpuSimulation::new(&scene, &file.state).wall_conductance()
            })
        };
        let heating = report::heating_summary(
            files,
            &scene,
            &self.initial,
            &wall_conductance,
            &record.temperatures,
            &scene.output.join("heating.csv"),
            None,
        )?;
        let mixing = report::mixing_summary(
            files,
            &scene,
            &record.mixing,
            heating.as_ref(),
            &scene.output.join("mixing.csv"),
        )?;
        let companion = report::companion_summary(
            files,
            &scene,
            &self.initial,
            &wall_conductance,
            &record.companion_temperatures,
            mixing.as_ref(),
        )?;
        if !record.pair_mixing.is_empty() {
            report::pair_mixing_csv(
                files,
                &scene,
                &record.pair_mixing,
                &scene.output.join("mixing_pairs.csv"),
            )?;
        }
        let wall_contacts = if scene.heat.is_some() {
            report::wall_contacts(files, &scene, &record.wall_contact_durations)?
        } else {
            None
        };
        report::energy_plot(files, &scene, &record.energies)?;
        let mut repose = report::repose_summary(files, &scene, &record.surface_angles)?;
        let mut hopper = report::hopper_summary(
            files,
            &scene,
            &record.discharge,
            &file.state,
            self.flow_stopped,
        )?;
        // The fitted surfaces drawn on the final state (the reference's auxiliary lines).
        let heap_fit = hopper.as_ref().and_then(|h| h.surface.clone());
        let drum_fit = repose
            .as_ref()
            .and_then(|_| report::fitted_surface(&scene, &file.state));
        if heap_fit.is_some() || drum_fit.is_some() {
            let ctx = self.ctx;
            let renderer = self
                .renderer
                .take()
                .unwrap_or_else(|| crate::render::Renderer::new(ctx));
            let draw = |fit, label, name| {
                let path = scene.output.join(format!("{name}.png"));
                let img = report::surface_image(ctx, &renderer, &scene, &file.state, fit, label)?;
                files.write_with(&path, |p| img.save(p)).map(|()| path)
            };
            if let (Some(h), Some(fit)) = (hopper.as_mut(), &heap_fit) {
                let label = format!("static angle of repose {:.1} deg", fit.angle_deg.abs());
                h.snapshot = Some(draw(fit, label, "heap")?);
            }
            if let (Some(r), Some(fit)) = (repose.as_mut(), &drum_fit) {
                let label = format!(
                    "surface {:.1} deg; mean {:.1} deg over t = {:.3} to {:.3} s",
                    fit.angle_deg.abs(),
                    r.mean_deg,
                    r.window.0,
                    r.window.1
                );
                r.snapshot = Some(draw(fit, label, "surface")?);
            }
        }
        if let Some(recorder) = &record.collision {
            recorder.write(files, &scene)?;
        }
        let summary = RunSummary {
            steps: step,
            first_step: self.first_step,
            complete,
            interrupted,
            resumed_from: self.resumed_from.clone(),
            last: self.last,
            wall_seconds,
            run_wall_seconds: self.run_time.total(Some(wall_seconds)),
            particles: self.particles(),
            rebuilds: counters.rebuilds,
            skin_violations: counters.skin_violations,
            state_path,
            stats_path: scene.output.join("stats.csv"),
            images: std::mem::take(&mut self.images_written),
            heating,
            companion,
            mixing,
            wall_contacts,
            repose,
            hopper,
            vtk: scene
                .vtk
                .iter()
                .map(|v| scene.output.join(format!("{}.pvd", v.name)))
                .collect(),
        };
        let path = scene.output.join(SUMMARY_FILE);
        let mut observables = Observables::of(&scene, &summary);
        // A session that found the run already at its end only analysed it again (a newer kiln
        // on an old run): the run's own wall time and throughput stay those of its last steps.
        if summary.steps == summary.first_step {
            if let Some(earlier) =
                Observables::read(&scene.output).filter(|o| o.steps == summary.steps)
            {
                observables.wall_s = earlier.wall_s;
                observables.run_wall_s = earlier.run_wall_s;
                observables.particle_steps_per_s = earlier.particle_steps_per_s;
            }
        }
        let json = serde_json::to_string_pretty(&observables).map_err(|e| RunError::Io {
            path: path.clone(),
            source: std::io::Error::other(e),
        })?;
        files.write(&path, json + "\n")?;
        Ok(summary)
    }

    /// The record of the whole run at the view's current step: the run's record with the
    /// wall contacts that ended on the GPU since it was built added.
    fn session_record(&self, view: &dyn RunView) -> Result<RunRecord, RunError> {
        let mut r = self.record.clone();
        if self.scene.heat.is_some() {
            r.wall_contact_durations = self
                .record
                .wall_contacts_with(&view.wall_contact_durations()?);
        }
        Ok(r)
    }

    fn state_file(&self, state: SimState, complete: bool, record: RunRecord) -> StateFile {
        let scene = &self.scene;
        StateFile {
            format: STATE_FORMAT.into(),
            scene: scene.name.clone(),
            dt: scene.time.dt,
            time: state.step as f64 * scene.time.dt,
            complete,
            scenario: scene.source.clone(),
            state,
            record,
        }
    }

    /// Renders the images and writes the VTK frames due at the view's current step.
    fn snapshots(&mut self, view: &dyn RunView) -> Result<(), RunError> {
        let scene = &self.scene;
        if let Some(renderer) = &self.renderer {
            while let Some(&(step, k)) = self.shots.first() {
                if step != view.step() {
                    break;
                }
                self.shots.remove(0);
                let series = &scene.images[k];
                let state = view.read_state()?;
                let img = renderer
                    .render(self.ctx, scene, &state, &series.options)
                    .map_err(StepError::from)?;
                let path = scene
                    .output
                    .join(format!("{}_{:08}.png", series.name, step));
                img.save(&path).map_err(|e| RunError::Io {
                    path: path.clone(),
                    source: std::io::Error::other(e),
                })?;
                self.images_written.push(path);
            }
        }
        vtk_series::write_due(scene, view, &mut self.frames, &mut self.record)
    }
}

/// Adds a statistics row's energies and mean temperature to the record.
fn record_row(record: &mut RunRecord, row: &Stats) {
    record
        .energies
        .push((row.time, row.kinetic_translational, row.kinetic_rotational));
    if let Some(mean) = row.mean_temperature {
        record.temperatures.push((row.time, mean));
    }
    if let Some(mean) = row.companion_mean_temperature {
        record.companion_temperatures.push((row.time, mean));
    }
}

/// Every species pair (i, j), i < j, in order: the columns of `mixing_pairs.csv`.
fn species_pairs(n: usize) -> impl Iterator<Item = (u32, u32)> {
    (0..n as u32).flat_map(move |i| (i + 1..n as u32).map(move |j| (i, j)))
}
