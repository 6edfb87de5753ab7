//! `kiln study`: a mixing system's free-flowing, adhesive and Janus cases run as replicas of
//! shared GPU states where they can (or one after another with `--separately`; resuming what
//! was run before), their predicted states printed beside the measured
//! asymptotic IS, the IS curves in one chart and the final snapshots side by side.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use kiln::render::plot::{line_plot, Series};
use kiln::study::{measured, prediction, study_cases};

/// The options of `kiln study`.
#[derive(clap::Args)]
pub struct StudyArgs {
    /// A scenario of a binary mixture (two plain species), with or without a Janus species.
    pub scenario: PathBuf,
    /// Set a key of the scenario for every case (as `kiln run --set`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<kiln::scene::Override>,
    /// The study's folder (a folder per case, study.csv, is.png, snapshots.png); default
    /// out/<scenario name>_study.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Only these cases (free-flowing, adhesive, janus), comma-separated.
    #[arg(long, value_delimiter = ',')]
    pub cases: Vec<String>,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
    /// Run the cases one after another instead of as replicas of shared GPU states.
    #[arg(long)]
    pub separately: bool,
}

pub fn study(args: StudyArgs) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(&args.scenario)
        .map_err(|e| format!("{}: {e}", args.scenario.display()))?;
    let text = kiln::scene::overrides::apply(&text, &args.set)
        .map_err(|e| format!("{}: {e}", args.scenario.display()))?;
    let mut cases = study_cases(&text).map_err(|e| format!("{}: {e}", args.scenario.display()))?;
    if let Some(bad) = args
        .cases
        .iter()
        .find(|c| !["free-flowing", "adhesive", "janus"].contains(&c.as_str()))
    {
        return Err(format!("--cases {bad}: the cases are free-flowing, adhesive, janus").into());
    }
    if !args.cases.is_empty() {
        cases.retain(|c| args.cases.iter().any(|a| a == c.name));
    }
    let dir = super::default_folder(&text, "study", args.out.as_deref());
    // Every case is validated before anything runs.
    let mut scenes = Vec::new();
    for case in &cases {
        let mut scene = kiln::scene::parse_scene(&case.text, &args.scenario)
            .map_err(|e| format!("the {} case: {e}", case.name))?;
        scene.output = dir.join(case.name);
        scene.source = case.text.clone();
        kiln::run::check_time_step(&scene, false)?;
        scenes.push((case.name, scene));
    }
    std::fs::create_dir_all(&dir)?;
    let ctx = kiln::gpu::GpuContext::new()?;
    let interrupt = super::interrupt_flag()?;
    let label = |k: usize| format!("[{}/{}] {}", k + 1, scenes.len(), scenes[k].0);
    let mut pending = Vec::new();
    for (k, (_, scene)) in scenes.iter().enumerate() {
        if super::finished(scene) {
            println!("{}: done earlier", label(k));
        } else {
            pending.push(k);
        }
    }
    let report_run = |k: usize, s: &kiln::run::RunSummary| {
        println!(
            "{}: {} steps, {} particles, {:.1} s wall",
            label(k),
            s.steps,
            s.particles,
            s.wall_seconds
        )
    };
    let mut interrupted = false;
    if args.separately || pending.len() < 2 {
        for &k in &pending {
            let scene = &scenes[k].1;
            let opts = super::continuing(scene, &interrupt, args.quiet);
            let s = kiln::run::run_scene(&ctx, scene, &opts)?;
            report_run(k, &s);
            if s.interrupted {
                interrupted = true;
                break;
            }
        }
    } else {
        // Cases with the same time step, grid and particle models step together as replicas
        // of one GPU state (the free-flowing and adhesive cases; a Janus case has faces of its
        // own and runs beside them), each writing what its run alone would, bit for bit.
        let to_run: Vec<kiln::scene::Scene> =
            pending.iter().map(|&k| scenes[k].1.clone()).collect();
        let runs = kiln::run::run_replicas(&ctx, &to_run, |scene| {
            super::continuing(scene, &interrupt, args.quiet)
        });
        println!("study: {} cases {}", pending.len(), runs.sharing());
        let mut failed = None;
        for (&k, r) in pending.iter().zip(runs.results) {
            match r {
                Ok(s) => report_run(k, &s),
                Err(e) => {
                    eprintln!("{}: failed: {e}", label(k));
                    failed.get_or_insert(e);
                }
            }
        }
        interrupted = runs.interrupted;
        if let (Some(e), false) = (failed, interrupted) {
            return Err(e.into());
        }
    }
    if interrupted {
        eprintln!("kiln: study stopped; run the same command again to go on");
        return Ok(ExitCode::from(super::run::INTERRUPTED));
    }
    report(&ctx, &dir, &scenes)?;
    Ok(ExitCode::SUCCESS)
}

/// The table, study.csv, is.png and snapshots.png of the finished cases.
fn report(
    ctx: &kiln::gpu::GpuContext,
    dir: &Path,
    scenes: &[(&str, kiln::scene::Scene)],
) -> Result<(), Box<dyn std::error::Error>> {
    let mut csv = String::from(
        "case,predicted,asymptotic_is,revolutions,is_last_revolution,is_revolution_before,asymptotic\n",
    );
    let mut curves = Vec::new();
    let mut panels = Vec::new();
    let renderer = kiln::render::Renderer::new(ctx);
    println!(
        "{:<13} {:<44} {:>15} {:>12}  asymptote (mean IS, last revolution / the one before)",
        "case", "predicted (Bond numbers)", "asymptotic IS", "revolutions"
    );
    for (case, scene) in scenes {
        let predicted = prediction(scene).unwrap_or_else(|| "- (no adhesion)".into());
        let (asymptotic, curve) = measured(&scene.output);
        let revolutions = curve.last().map_or(0.0, |c| c.0);
        let is = asymptotic.map_or("-".to_owned(), |v| format!("{v:.3}"));
        let asymptote = kiln::study::Asymptote::of(&curve);
        let verdict = asymptote.map_or("under two revolutions: not judged".to_owned(), |a| {
            format!(
                "{:.3} / {:.3}: {}",
                a.last,
                a.before,
                if a.reached() {
                    "reached"
                } else {
                    "still moving"
                }
            )
        });
        println!("{case:<13} {predicted:<44} {is:>15} {revolutions:>12.2}  {verdict}");
        csv.push_str(&format!(
            "{case},\"{predicted}\",{},{revolutions:?},{},{},{}\n",
            asymptotic.map_or(String::new(), |v| format!("{v:?}")),
            asymptote.map_or(String::new(), |a| format!("{:?}", a.last)),
            asymptote.map_or(String::new(), |a| format!("{:?}", a.before)),
            asymptote.is_some_and(|a| a.reached()),
        ));
        curves.push((case.to_string(), curve));
        let state = kiln::run::final_state_path(scene)
            .and_then(|path| kiln::run::read_state_file(&path, Some(scene)).ok());
        if let Some(file) = state {
            let opts = kiln::scene::output::RenderOptions {
                width: 560,
                height: 420,
                ..Default::default()
            };
            panels.push(renderer.render(ctx, scene, &file.state, &opts)?);
        }
    }
    std::fs::write(dir.join("study.csv"), csv)?;
    let series: Vec<Series<'_>> = curves
        .iter()
        .filter(|(_, c)| !c.is_empty())
        .map(|(name, c)| Series {
            name,
            points: c,
            markers: false,
        })
        .collect();
    if !series.is_empty() {
        line_plot(
            &dir.join("is.png"),
            "Intensity of Segregation of the binary pair (eq. 2.43)",
            "revolutions",
            "IS",
            &series,
        )?;
    }
    if !panels.is_empty() {
        kiln::render::poincare::panel_set(&panels).save(dir.join("snapshots.png"))?;
    }
    println!(
        "wrote {}, {} and {}",
        dir.join("study.csv").display(),
        dir.join("is.png").display(),
        dir.join("snapshots.png").display()
    );
    Ok(())
}
