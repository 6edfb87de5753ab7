//! `kiln export`: a state file's particles to a packing CSV (which `fill.file` reads back bit
//! for bit) and/or VTK `.vtp` files.

use std::path::PathBuf;

/// The options of `kiln export`.
#[derive(clap::Args)]
pub struct ExportArgs {
    /// State file (state.json or checkpoint.json).
    pub state: PathBuf,
    /// Write the free particles as packing CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write the free particles as VTK PolyData (and beside it the wall particles as
    /// <stem>_walls.vtp, the contacts as lines in <stem>_contacts.vtp).
    #[arg(long)]
    pub vtk: Option<PathBuf>,
}

pub fn export(args: ExportArgs) -> Result<(), Box<dyn std::error::Error>> {
    if args.csv.is_none() && args.vtk.is_none() {
        return Err("nothing to write: give --csv FILE and/or --vtk FILE".into());
    }
    let file = kiln::run::read_state_file(&args.state, None)?;
    let scene = kiln::scene::parse_scene(&file.scenario, &args.state)?;
    kiln::run::check_belongs(&args.state, &file, &scene)?;
    let p = &file.state.particles;
    if let Some(csv) = &args.csv {
        std::fs::write(csv, kiln::setup::packing::packing_csv(&scene, &file.state))
            .map_err(|e| format!("{}: {e}", csv.display()))?;
        println!(
            "wrote {} ({} particles, step {})",
            csv.display(),
            p.n_free,
            file.state.step
        );
    }
    if let Some(vtp) = &args.vtk {
        use kiln::vtk::{write_particles, Part};
        write_particles(vtp, &file.state, Part::Free)?;
        println!("wrote {} ({} particles)", vtp.display(), p.n_free);
        let stem = vtp
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("particles");
        if p.len() > p.n_free {
            let walls = vtp.with_file_name(format!("{stem}_walls.vtp"));
            write_particles(&walls, &file.state, Part::Walls)?;
            println!(
                "wrote {} ({} wall particles)",
                walls.display(),
                p.len() - p.n_free
            );
        }
        if !file.state.contacts.is_empty() {
            let lines = vtp.with_file_name(format!("{stem}_contacts.vtp"));
            kiln::vtk::write_contacts(&lines, &scene, &file.state)?;
            println!(
                "wrote {} ({} contacts)",
                lines.display(),
                file.state.contacts.len()
            );
        }
    }
    Ok(())
}
