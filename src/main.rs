//! The `kiln` command line.

mod cli;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "kiln",
    version,
    about = "GPU particle dynamics for fine, adhesive, heated powders"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario: statistics to <output>/stats.csv, the final state to <output>/state.json.
    Run(cli::run::RunArgs),
    /// Render a state file written by `kiln run` to a PNG image.
    Render(cli::render::RenderArgs),
    /// Write a state file's particles as packing CSV (read back by `fill.file`) or VTK.
    Export(cli::export::ExportArgs),
    /// Variants of a scenario's [sweep] table: run one after another, split into jobs for a
    /// scheduler (--split K), or gathered into one table (--collect DIR).
    Sweep(cli::sweep::SweepArgs),
    /// Predict -> simulate -> compare for a mixing system: its free-flowing, adhesive and
    /// Janus cases run, their predicted states beside the measured asymptotic IS.
    Study(cli::study::StudyArgs),
    /// Poincaré section of Khakhar's continuum flow in a half-filled tumbler (eqs. 2.46-2.51).
    Poincare(cli::poincare::PoincareArgs),
    /// The angle of repose of a hopper or tumbler state file, printed and drawn on it.
    Repose(cli::repose::ReposeArgs),
    /// Validate a scenario and print what it describes, without running it.
    Check {
        scenario: PathBuf,
        /// Set a key of the scenario (as `kiln run --set`).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<kiln::scene::Override>,
    },
    /// Every scenario key (table, value, required or not, meaning with unit, default and
    /// range) as Markdown: the reference docs/SCENARIO.md keeps.
    Keys,
    /// Granular Bond numbers of a scenario or of ratios α, β, φ: binary mixtures, Janus
    /// systems (Table 3), flow aids (Table 6), and the phase diagrams (Figs. 13, 22-24, 31).
    Bond(cli::bond::BondArgs),
    /// Print the GPU adapter, its backend and limits.
    Info,
    /// Throughput of the peers' rotating drums (particle-steps per second).
    Bench(kiln::bench::BenchArgs),
    /// Sweep the settings that trade cost for error (time steps, stiffness, precision) and
    /// find where the integration fails; CSV and PNG charts to --output.
    Accuracy(kiln::accuracy::AccuracyArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // A command ends quietly when its reader goes (`kiln check | head`), as Unix tools do;
    // Rust ignores SIGPIPE, which turns the next print into a panic. `run` prints to stdout
    // only once its files are written; sweeps and studies print between runs and keep
    // ignoring it.
    #[cfg(unix)]
    if !matches!(cli.command, Command::Sweep(_) | Command::Study(_)) {
        // SAFETY: called before any other thread exists; restores the default disposition.
        unsafe {
            libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        }
    }
    match execute(cli.command) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn execute(command: Command) -> Result<ExitCode, Box<dyn std::error::Error>> {
    match command {
        Command::Run(args) => return cli::run::run(args),
        Command::Sweep(args) => return cli::sweep::sweep(args),
        Command::Study(args) => return cli::study::study(args),
        Command::Render(args) => cli::render::render(args)?,
        Command::Export(args) => cli::export::export(args)?,
        Command::Repose(args) => cli::repose::repose(args)?,
        Command::Poincare(args) => cli::poincare::poincare(args)?,
        Command::Check { scenario, set } => cli::check::check(&scenario, &set)?,
        Command::Bond(args) => cli::bond::bond(args)?,
        Command::Info => cli::info::info()?,
        Command::Keys => print!("{}", kiln::scene::keys::markdown()?),
        Command::Bench(args) => kiln::bench::run_bench(&args)?,
        Command::Accuracy(args) => kiln::accuracy::run_accuracy(&args)?,
    }
    Ok(ExitCode::SUCCESS)
}
