//! `kiln export`: a state file's particles to a packing CSV (which `fill.file` reads back bit
//! for bit) and/or VTK `.vtp` files.

use std::path::PathBuf;

/// The options of `kiln export`.
#[derive(clap::Args)]
pub struct ExportArgs {
    /// State file (state.json, checkpoint.json, or their .msgpack forms).
    pub state: PathBuf,
    /// Write the whole state again, as MessagePack where FILE ends in .msgpack, else as JSON
    /// (a large run's checkpoint to JSON for other tools, or the reverse); it resumes alike.
    #[arg(long, value_name = "FILE")]
    pub state_to: Option<PathBuf>,
    /// Write the free particles as packing CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Lay the bed N times end to end along the periodic axis in the CSV: the settled bed of a
    /// drum N times as long (settle a short slice, then run the long drum with
    /// `--set container.length_d=<N x its length_d> --set fill.file=<the CSV>`).
    #[arg(long, value_name = "N", default_value_t = 1, requires = "csv")]
    pub repeat_axial: usize,
    /// Write the free particles as VTK PolyData (.vtp), or as an unstructured grid of vertices
    /// where FILE ends in .vtu (meshio reads that); beside it the wall particles as
    /// <stem>_walls.<ext>, the contacts as lines in <stem>_contacts.vtp.
    #[arg(long)]
    pub vtk: Option<PathBuf>,
    /// Write the free particles as a LAMMPS data file (atom style granular: LIGGGHTS'
    /// `read_data`; type k is the k-th species; velocities and spins included).
    #[arg(long, value_name = "FILE")]
    pub lammps_data: Option<PathBuf>,
}

pub fn export(args: ExportArgs) -> Result<(), Box<dyn std::error::Error>> {
    if args.csv.is_none()
        && args.vtk.is_none()
        && args.state_to.is_none()
        && args.lammps_data.is_none()
    {
        return Err(
            "nothing to write: give --csv FILE, --vtk FILE, --lammps-data FILE and/or --state-to FILE"
                .into(),
        );
    }
    let file = kiln::run::read_state_file(&args.state, None)?;
    let scene = kiln::scene::parse_scene(&file.scenario, &args.state)?;
    kiln::run::check_belongs(&args.state, &file, &scene)?;
    let p = &file.state.particles;
    if let Some(to) = &args.state_to {
        kiln::run::write_state_file(to, &file)?;
        println!(
            "wrote {} ({} particles, step {}, {} bytes)",
            to.display(),
            p.len(),
            file.state.step,
            std::fs::metadata(to).map_or(0, |m| m.len())
        );
    }
    if let Some(csv) = &args.csv {
        let text =
            kiln::setup::packing::repeated_packing_csv(&scene, &file.state, args.repeat_axial)?;
        std::fs::write(csv, text).map_err(|e| format!("{}: {e}", csv.display()))?;
        println!(
            "wrote {} ({} particles, step {})",
            csv.display(),
            p.n_free * args.repeat_axial,
            file.state.step
        );
        if args.repeat_axial > 1 {
            let length_d =
                scene.container.periodic_length().unwrap_or(0.0) / (2.0 * scene.max_radius());
            println!(
                "the bed of a drum {} times as long: --set container.length_d={} --set fill.file={}",
                args.repeat_axial,
                length_d * args.repeat_axial as f64,
                csv.display()
            );
        }
    }
    if let Some(data) = &args.lammps_data {
        let text = kiln::setup::lammps::lammps_data(&scene, &file.state);
        std::fs::write(data, text).map_err(|e| format!("{}: {e}", data.display()))?;
        println!(
            "wrote {} ({} atoms of {} types, step {})",
            data.display(),
            p.n_free,
            scene.species.len(),
            file.state.step
        );
        if let kiln::scene::Container::Tumbler { diameter, .. } = scene.container {
            println!(
                "the bed reaches {:.6} m from the drum's axis (its wall particles, {:.6} m inner radius, let it nest between them): a smooth cylinder wall needs at least that radius",
                kiln::setup::lammps::reach_from_axis(&file.state),
                diameter / 2.0
            );
        }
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
            let ext = vtp.extension().and_then(|e| e.to_str()).unwrap_or("vtp");
            let walls = vtp.with_file_name(format!("{stem}_walls.{ext}"));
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
