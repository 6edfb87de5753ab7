//! `kiln sweep`: a scenario's `[sweep]` variants run one after another here, or written as job
//! files for a cluster scheduler (`--split K`), and gathered into one table (`--collect`).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use kiln::sweep::collect::{collect, SweepIndex};
use kiln::sweep::SweepPlan;

/// The options of `kiln sweep`.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// A scenario with a [sweep] table.
    #[arg(required_unless_present = "collect")]
    pub scenario: Option<PathBuf>,
    /// The sweep's folder (a folder per variant, sweep.json, summary.csv, summary.png);
    /// default out/<scenario name>_sweep.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the variants as self-contained scenario files and K jobs (jobs.txt for GNU
    /// parallel, slurm.sh for a Slurm job array) instead of running them.
    #[arg(long, value_name = "K")]
    pub split: Option<usize>,
    /// Gather the variants' summary.json in DIR into summary.csv and summary.png.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["scenario", "split"])]
    pub collect: Option<PathBuf>,
    /// The observable charted (a key of summary.json); default the first the runs have of
    /// asymptotic_is, dynamic_angle_deg, static_angle_deg, h_t, k_mix.
    #[arg(long)]
    pub observable: Option<String>,
    /// Run the variants one after another, each in its own GPU state, instead of as replicas
    /// of shared states (the same results; the comparison of throughput).
    #[arg(long, conflicts_with = "split")]
    pub separately: bool,
    /// Print how the variants divide into shared GPU states (and which run alone, and why),
    /// without running them.
    #[arg(long, conflicts_with_all = ["split", "separately"])]
    pub plan: bool,
    /// Stop every variant after this many steps in total (their states are written; the
    /// same command without it goes on from them).
    #[arg(long, conflicts_with = "split")]
    pub stop_at_step: Option<u64>,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}

pub fn sweep(args: SweepArgs) -> Result<ExitCode, Box<dyn std::error::Error>> {
    if let Some(dir) = &args.collect {
        report(dir, args.observable.as_deref())?;
        return Ok(ExitCode::SUCCESS);
    }
    let scenario = args
        .scenario
        .as_deref()
        .ok_or("give a scenario with a [sweep] table")?;
    let plan = SweepPlan::load(scenario)?;
    let dir = super::default_folder(&plan.base, "sweep", args.out.as_deref());
    // Every variant is validated before anything runs or is written.
    let scenes = plan.scenes(&dir)?;
    for (_, scene, _) in &scenes {
        kiln::run::check_time_step(scene, false)?;
    }
    if args.plan {
        print_plan(&scenes)?;
        return Ok(ExitCode::SUCCESS);
    }
    std::fs::create_dir_all(&dir)?;
    SweepIndex::of(&plan).write(&dir)?;
    println!(
        "{}: {} variants of {} ({}) -> {}",
        scenario.display(),
        scenes.len(),
        plan.keys.len(),
        plan.keys.join(", "),
        dir.display()
    );
    if let Some(k) = args.split {
        split(&plan, &dir, &scenes, k)?;
        return Ok(ExitCode::SUCCESS);
    }

    let ctx = kiln::gpu::GpuContext::new()?;
    let interrupt = super::interrupt_flag()?;
    let start = std::time::Instant::now();
    let pending: Vec<usize> = (0..scenes.len())
        .filter(|&k| {
            let done = super::finished(&scenes[k].1);
            if done {
                println!(
                    "[{}/{}] {}: done earlier",
                    k + 1,
                    scenes.len(),
                    scenes[k].0.name
                );
            }
            !done
        })
        .collect();
    let label = |k: usize| format!("[{}/{}] {}", k + 1, scenes.len(), scenes[k].0.name);
    let options = |scene: &kiln::scene::Scene| kiln::run::RunOptions {
        stop_at_step: args.stop_at_step,
        ..super::continuing(scene, &interrupt, args.quiet)
    };
    let mut particle_steps = 0.0;
    let mut tally = |k: usize, r: &Result<kiln::run::RunSummary, kiln::run::RunError>| match r {
        Ok(s) => {
            particle_steps += s.particles as f64 * (s.steps - s.first_step) as f64;
            println!(
                "{}: {} steps, {:.1} s wall",
                label(k),
                s.steps,
                s.wall_seconds
            );
        }
        // One variant that fails is reported; the others go on.
        Err(e) => eprintln!("{}: failed: {e}", label(k)),
    };
    let interrupted = if args.separately {
        let mut stopped = false;
        for &k in &pending {
            let scene = &scenes[k].1;
            let r = kiln::run::run_scene(
                &ctx,
                scene,
                &super::continuing(scene, &interrupt, args.quiet),
            );
            tally(k, &r);
            if r.is_ok_and(|s| s.interrupted) {
                stopped = true;
                break;
            }
        }
        stopped
    } else {
        let pending_scenes: Vec<kiln::scene::Scene> =
            pending.iter().map(|&k| scenes[k].1.clone()).collect();
        let runs = kiln::run::run_replicas(&ctx, &pending_scenes, options);
        println!("sweep: {} variants {}", pending.len(), runs.sharing());
        for (&k, r) in pending.iter().zip(&runs.results) {
            tally(k, r);
        }
        runs.interrupted
    };
    if interrupted {
        eprintln!("kiln: sweep stopped; run the same command again to go on");
        return Ok(ExitCode::from(super::run::INTERRUPTED));
    }
    let wall = start.elapsed().as_secs_f64();
    println!(
        "sweep: {:.1} s wall, {:.3e} particle-steps/s over the variants run now",
        wall,
        particle_steps / wall.max(1e-9)
    );
    report(&dir, args.observable.as_deref())?;
    Ok(ExitCode::SUCCESS)
}

/// How the variants would share GPU states: each from the state it would resume, or its fill.
fn print_plan(
    scenes: &[(kiln::sweep::Variant, kiln::scene::Scene, String)],
) -> Result<(), Box<dyn std::error::Error>> {
    let mut states = Vec::with_capacity(scenes.len());
    for (_, scene, _) in scenes {
        let state = if kiln::run::has_state(scene) {
            kiln::run::latest_state(scene)?.1.state
        } else {
            kiln::state::SimState {
                step: 0,
                particles: kiln::setup::initial_particles(scene)?,
                contacts: Vec::new(),
                plane_contacts: Vec::new(),
                grid: None,
            }
        };
        states.push(state);
    }
    let plan = kiln::run::plan_states(
        scenes
            .iter()
            .zip(&states)
            .enumerate()
            .map(|(k, ((_, scene, _), state))| (k, scene, state)),
    );
    for (g, group) in plan.groups.iter().enumerate() {
        let first = &scenes[group[0]].1;
        let particles: usize = group.iter().map(|&k| states[k].particles.n_free).sum();
        println!(
            "state {}: {} replica(s) from step {}, dt = {:.4e} s, {particles} free particles",
            g + 1,
            group.len(),
            states[group[0]].step,
            first.time.dt
        );
        for &k in group {
            println!(
                "  {} ({} free particles, {} steps)",
                scenes[k].0.name, states[k].particles.n_free, scenes[k].1.time.total_steps
            );
        }
    }
    for (k, why) in &plan.alone {
        println!("alone: {} ({why})", scenes[*k].0.name);
    }
    Ok(())
}

/// Variants as scenario files, and `k` jobs over them: `jobs.txt` (a line per job, for GNU
/// parallel) and `slurm.sh` (a job array over those lines).
fn split(
    plan: &SweepPlan,
    dir: &Path,
    scenes: &[(kiln::sweep::Variant, kiln::scene::Scene, String)],
    k: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    if k == 0 {
        return Err("--split 0: expected at least one job".into());
    }
    let k = k.min(scenes.len());
    let variants = dir.join("variants");
    std::fs::create_dir_all(&variants)?;
    let kiln = std::env::current_exe()?;
    let mut jobs = vec![Vec::new(); k];
    for (i, (v, _, _)) in scenes.iter().enumerate() {
        // Self-contained: the scenario as set, writing to the variant's folder (the jobs run
        // in the sweep's folder).
        let text = plan.variant_text(v, Path::new(&v.name))?;
        std::fs::write(variants.join(format!("{}.toml", v.name)), text)?;
        jobs[i % k].push(format!(
            "\"${{KILN:-{}}}\" run variants/{}.toml --output {} --continue --quiet",
            kiln.display(),
            v.name,
            v.name
        ));
    }
    let lines: Vec<String> = jobs.iter().map(|j| j.join("; ")).collect();
    std::fs::write(dir.join("jobs.txt"), lines.join("\n") + "\n")?;
    let abs = std::fs::canonicalize(dir)?;
    std::fs::write(
        dir.join("slurm.sh"),
        format!(
            "#!/usr/bin/env bash\n# A Slurm job array over jobs.txt: sbatch {}/slurm.sh\n\
             #SBATCH --job-name=kiln-sweep\n#SBATCH --array=1-{k}\n#SBATCH --chdir={}\n\
             #SBATCH --output=slurm-%a.log\nset -u\n\
             eval \"$(sed -n \"${{SLURM_ARRAY_TASK_ID}}p\" jobs.txt)\"\n",
            abs.display(),
            abs.display()
        ),
    )?;
    println!(
        "wrote {} scenario files in {}, {k} jobs in {} (cd {} && parallel -j N < jobs.txt) and {}; then: kiln sweep --collect {}",
        scenes.len(),
        variants.display(),
        dir.join("jobs.txt").display(),
        dir.display(),
        dir.join("slurm.sh").display(),
        dir.display()
    );
    Ok(())
}

fn report(dir: &Path, observable: Option<&str>) -> Result<(), Box<dyn std::error::Error>> {
    let c = collect(dir, observable)?;
    println!(
        "collected {} of {} variants -> {}{}",
        c.done,
        c.done + c.missing.len(),
        c.csv.display(),
        c.chart
            .as_ref()
            .map(|p| format!(
                ", {} ({})",
                p.display(),
                c.observable.as_deref().unwrap_or("")
            ))
            .unwrap_or_default()
    );
    if !c.missing.is_empty() {
        println!("not run yet (or failed): {}", c.missing.join(", "));
    }
    Ok(())
}
