//! The analyses written at the end of a run: the energy plot, the heating curve and h_T, the
//! mixing measures with k_mix, Pe and Nu, wall-contact durations, radial temperature profiles.

use std::path::{Path, PathBuf};

use super::end_files::EndOfRunFiles;
use super::RunError;
use crate::gpu::simulation::LeadingParticles;
use crate::render::plot::{line_plot, Series};
use crate::scene::Scene;
use crate::state::SimState;

/// Mixing of species 0 over a run (eqs. 2.43–2.45, 6.1, 6.2).
#[derive(Clone, Debug)]
pub struct MixingSummary {
    /// k_mix [1/s] from IS = C_0 exp(−2π k_mix t) after settling, with its fit of ln IS.
    pub k_mix: f64,
    pub fit: crate::analysis::heating::LineFit,
    /// The last sample.
    pub last: crate::analysis::mixing::Mixing,
    /// The asymptotic IS as the reference reports it: the mean over the last half revolution
    /// (over the rotating part when that is shorter): (IS, samples averaged, from time [s]).
    pub asymptotic_is: Option<(f64, usize, f64)>,
    /// Heated scenes: Péclet number k_mix λ² / α_T (eq. 6.2, `analysis::heating::peclet`) with
    /// λ the drum's equal-area radius and α_T = k_s / (ρ_s c) (the bed's ε cancels), and
    /// Nusselt number h_T λ / k_bed with k_bed = k_s (1 − ε).
    pub peclet: Option<f64>,
    pub nusselt: Option<f64>,
    pub path: PathBuf,
}

/// The dynamic angle of repose of a rotating tumbler run: the free surface's inclination
/// (`analysis::repose`) averaged over the last revolution after settling (or the whole
/// rotating part, if shorter).
#[derive(Clone, Debug)]
pub struct ReposeSummary {
    /// Mean and standard deviation over the window [degrees].
    pub mean_deg: f64,
    pub std_deg: f64,
    /// The window averaged [s] and the samples in it.
    pub window: (f64, f64),
    pub samples: usize,
    pub path: PathBuf,
    /// The final state with its fitted surface drawn (surface.png).
    pub snapshot: Option<PathBuf>,
}

/// A two-column CSV of (time, value) rows, floats written to round-trip.
fn write_series(
    files: &EndOfRunFiles,
    path: &Path,
    header: &str,
    rows: &[(f64, f64)],
) -> Result<(), RunError> {
    let mut out = format!("{header}\n");
    for (t, v) in rows {
        out.push_str(&format!("{t:?},{v:?}\n"));
    }
    files.write(path, out)
}

/// Writes repose.csv and repose.png and averages the angle over the last revolution, or over
/// the last half of the rotating part when that is shorter (the bed's surface needs the
/// first part to tilt up from rest).
pub(super) fn repose_summary(
    files: &EndOfRunFiles,
    scene: &Scene,
    angles: &[(f64, f64)],
) -> Result<Option<ReposeSummary>, RunError> {
    let crate::scene::Container::Tumbler { omega, .. } = scene.container else {
        return Ok(None);
    };
    let Some(&(end, _)) = angles.last() else {
        return Ok(None);
    };
    let path = scene.output.join("repose.csv");
    write_series(files, &path, "time_s,dynamic_angle_of_repose_deg", angles)?;
    let settle = scene.time.settle_steps as f64 * scene.time.dt;
    let revolution = std::f64::consts::TAU / omega;
    let start = if end - settle >= revolution {
        end - revolution
    } else {
        0.5 * (settle + end)
    };
    let window: Vec<f64> = angles
        .iter()
        .filter(|(t, _)| *t > start)
        .map(|(_, a)| *a)
        .collect();
    if window.is_empty() {
        return Ok(None);
    }
    let n = window.len() as f64;
    let mean = window.iter().sum::<f64>() / n;
    let std = (window.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / n).sqrt();
    let plot_path = path.with_extension("png");
    let band = [(start, mean), (end, mean)];
    files.write_with(&plot_path, |p| {
        line_plot(
            p,
            &format!("{}: dynamic angle of repose", scene.name),
            "time [s]",
            "free-surface angle [deg]",
            &[
                Series {
                    name: "fitted over the middle half of the drum",
                    points: angles,
                    markers: true,
                },
                Series {
                    name: &if start > settle {
                        format!("mean over the last revolution {mean:.1} deg")
                    } else {
                        format!("mean after settling (under a revolution) {mean:.1} deg")
                    },
                    points: &band,
                    markers: false,
                },
            ],
        )
    })?;
    Ok(Some(ReposeSummary {
        mean_deg: mean,
        std_deg: std,
        window: (start, end),
        samples: window.len(),
        path,
        snapshot: None,
    }))
}

/// The flow out of a hopper counts as stopped once less than this fraction of the bed's mass
/// left it over the last [`FLOW_WINDOW`] seconds.
pub const FLOW_STOPPED: f64 = 1e-3;
/// Seconds over which a hopper's discharge rate is judged.
pub const FLOW_WINDOW: f64 = 0.1;

/// Whether a hopper's flow has stopped: its gate open for a window, and less than
/// [`FLOW_STOPPED`] of the mass discharged over the last window.
pub fn flow_stopped(discharge: &[(f64, f64)], opens_at: f64) -> bool {
    let Some(&(now, last)) = discharge.last() else {
        return false;
    };
    if now < opens_at + 2.0 * FLOW_WINDOW {
        return false;
    }
    discharge
        .iter()
        .rev()
        .find(|(t, _)| *t <= now - FLOW_WINDOW)
        .is_some_and(|&(_, before)| last - before < FLOW_STOPPED)
}

/// The discharged fraction of the bed's mass: free particles below the hopper floor.
pub(super) fn discharged_fraction(scene: &Scene, state: &SimState) -> f64 {
    let p = &state.particles;
    let (mut out, mut total) = (0.0, 0.0);
    for i in 0..p.n_free {
        let m = scene.pairs.body(p.body[i] as usize).mass;
        total += m;
        if p.position[i].y < 0.0 {
            out += m;
        }
    }
    out / total.max(f64::MIN_POSITIVE)
}

/// A hopper run: the discharge curve and the static angle of repose of the heap left.
#[derive(Clone, Debug)]
pub struct HopperSummary {
    /// Discharged fraction of the bed's mass at the end.
    pub discharged: f64,
    /// When the flow was judged stopped [s] (`None`: the run ended first).
    pub stopped_at: Option<f64>,
    /// The heap's slope (`analysis::repose::heap_slope`) between 5 diameters off the left wall
    /// and a diameter short of the orifice; its `angle_deg` is negative (the heap falls
    /// towards the orifice).
    pub surface: Option<crate::analysis::repose::SurfaceFit>,
    /// Without a slope to fit: the steepest drop of the heap's face between two columns
    /// [degrees] (`analysis::repose::steepest_face`).
    pub steepest_face: Option<f64>,
    pub path: PathBuf,
    /// The heap left, with the fitted line drawn (heap.png).
    pub snapshot: Option<PathBuf>,
}

/// Writes discharge.csv and discharge.png and fits the heap's surface.
pub(super) fn hopper_summary(
    files: &EndOfRunFiles,
    scene: &Scene,
    discharge: &[(f64, f64)],
    state: &SimState,
    stopped: bool,
) -> Result<Option<HopperSummary>, RunError> {
    let crate::scene::Container::Hopper { .. } = scene.container else {
        return Ok(None);
    };
    let path = scene.output.join("discharge.csv");
    write_series(files, &path, "time_s,discharged_mass_fraction", discharge)?;
    if discharge.len() >= 2 {
        let plot = path.with_extension("png");
        files.write_with(&plot, |p| {
            line_plot(
                p,
                &format!("{}: hopper discharge", scene.name),
                "time [s]",
                "discharged fraction of the mass",
                &[Series {
                    name: "below the floor",
                    points: discharge,
                    markers: false,
                }],
            )
        })?;
    }
    let surface = fitted_surface(scene, state);
    let steepest_face = match (&surface, heap_range(scene)) {
        (None, Some(range)) => crate::analysis::repose::steepest_face(
            &state.particles,
            2.0 * scene.max_radius(),
            range,
            0.0,
        ),
        _ => None,
    };
    Ok(Some(HopperSummary {
        discharged: discharged_fraction(scene, state),
        stopped_at: stopped.then_some(state.step as f64 * scene.time.dt),
        surface,
        steepest_face,
        path,
        snapshot: None,
    }))
}

/// The free surface of a state, fitted as its container's angle of repose is: a hopper's heap
/// slope between 5 diameters off the left wall and a diameter short of the orifice, or a
/// tumbler's surface over the middle half of the drum; `None` for other containers or when too
/// few columns hold grains.
/// The fit range of a hopper's heap: 5 diameters off the left wall to a diameter short of the
/// orifice (the floor, at y = 0, under bare columns).
pub fn heap_range(scene: &Scene) -> Option<(f64, f64)> {
    let d = 2.0 * scene.max_radius();
    match scene.container {
        crate::scene::Container::Hopper { width, orifice, .. } => {
            Some((5.0 * d, width - orifice - d))
        }
        _ => None,
    }
}

pub fn fitted_surface(
    scene: &Scene,
    state: &SimState,
) -> Option<crate::analysis::repose::SurfaceFit> {
    let d = 2.0 * scene.max_radius();
    match scene.container {
        crate::scene::Container::Hopper { .. } => {
            crate::analysis::repose::heap_slope(&state.particles, d, heap_range(scene)?, 0.0)
        }
        crate::scene::Container::Tumbler { diameter, .. } => {
            crate::analysis::repose::dynamic_angle(&state.particles, diameter, d)
        }
        _ => None,
    }
}

/// The final state drawn with a fitted free surface over it: the line spans the fit range, at
/// the fit's height.
pub fn surface_image(
    ctx: &crate::gpu::GpuContext,
    renderer: &crate::render::Renderer,
    scene: &Scene,
    state: &SimState,
    fit: &crate::analysis::repose::SurfaceFit,
    label: String,
) -> Result<image::RgbaImage, RunError> {
    let at = |x: f64| glam::DVec3::new(x, fit.line.slope * x + fit.line.intercept, 0.0);
    let overlay = crate::render::Overlay {
        from: at(fit.range.0),
        to: at(fit.range.1),
        label,
    };
    Ok(renderer
        .render_with(
            ctx,
            scene,
            state,
            &crate::render::RenderOptions::default(),
            &[overlay],
        )
        .map_err(crate::gpu::StepError::from)?)
}

/// The apparent heat transfer coefficient of a heated tumbler run (eq. 6.3).
#[derive(Clone, Debug)]
pub struct HeatingSummary {
    /// h_T [W/(m² K)].
    pub h_t: f64,
    /// The log heating curve's fit [1/s] over the rotating part of the run.
    pub fit: crate::analysis::heating::LineFit,
    /// Mean bed temperature at the end [K].
    pub final_mean_temperature: f64,
    /// Σ Hc of the final state's open free–wall contacts over the wetted wall area
    /// [W/(m² K)]: h_T's bound when the particles at the wall are near the bed's mean
    /// temperature, reached when the wall contacts limit the heating.
    pub wall_conductance: f64,
    /// Where the curve was written.
    pub path: PathBuf,
}

/// Kinetic energies of the run's statistics rows, as stats.png.
pub(super) fn energy_plot(
    files: &EndOfRunFiles,
    scene: &Scene,
    energies: &[(f64, f64, f64)],
) -> Result<(), RunError> {
    if energies.len() < 2 {
        return Ok(());
    }
    let translational: Vec<(f64, f64)> = energies.iter().map(|e| (e.0, e.1)).collect();
    let rotational: Vec<(f64, f64)> = energies.iter().map(|e| (e.0, e.2)).collect();
    let path = scene.output.join("stats.png");
    files.write_with(&path, |p| {
        line_plot(
            p,
            &format!("{}: kinetic energy", scene.name),
            "time [s]",
            "kinetic energy [J]",
            &[
                Series {
                    name: "translational",
                    points: &translational,
                    markers: false,
                },
                Series {
                    name: "rotational",
                    points: &rotational,
                    markers: false,
                },
            ],
        )
    })
}

/// Durations of the wall contacts that ended during the run, as wall_contacts.csv.
pub(super) fn wall_contacts(
    files: &EndOfRunFiles,
    scene: &Scene,
    histogram: &[u32],
) -> Result<Option<crate::analysis::contacts::ContactTimes>, RunError> {
    let Some(c) = crate::analysis::contacts::contact_times(histogram, scene.time.dt) else {
        return Ok(None);
    };
    let path = scene.output.join("wall_contacts.csv");
    let mut out = String::from("duration_from_s,duration_to_s,contacts\n");
    for (lo, hi, n) in &c.bins {
        out.push_str(&format!("{lo:?},{hi:?},{n}\n"));
    }
    files.write(&path, out)?;
    Ok(Some(c))
}

/// The companion temperature field's heating (`[heat.companion]`), with its Pe and Nu.
#[derive(Clone, Debug)]
pub struct CompanionSummary {
    pub label: String,
    pub conductivity_factor: f64,
    pub heating: Option<HeatingSummary>,
    pub peclet: Option<f64>,
    pub nusselt: Option<f64>,
}

/// The companion field's heating curve (`heating_<label>.csv`) and numbers, if the scene has one.
pub(super) fn companion_summary(
    files: &EndOfRunFiles,
    scene: &Scene,
    initial: &SimState,
    wall_conductance: &dyn Fn() -> f64,
    rows: &[(f64, f64)],
    mixing: Option<&MixingSummary>,
) -> Result<Option<CompanionSummary>, RunError> {
    let Some(c) = scene.companion() else {
        return Ok(None);
    };
    let path = scene.output.join(format!("heating_{}.csv", c.label));
    let heating = heating_summary(
        files,
        scene,
        initial,
        wall_conductance,
        rows,
        &path,
        Some(c),
    )?;
    let (peclet, nusselt) = heat_numbers(
        scene,
        mixing.map(|m| m.k_mix).filter(|&k| k > 0.0),
        heating.as_ref(),
        c.conductivity_factor,
    );
    Ok(Some(CompanionSummary {
        label: c.label.clone(),
        conductivity_factor: c.conductivity_factor,
        heating,
        peclet,
        nusselt,
    }))
}

/// Fits the heating curve of a heated tumbler's run and writes it as CSV (time, ⟨T⟩, log
/// curve): of the scene's own field, or of its `companion` field (whose wall contacts conduct
/// its factor times the scene's). `wall_conductance` gives Σ Hc of the final state's wall
/// contacts [W/K], asked only when there is a curve to fit.
pub(super) fn heating_summary(
    files: &EndOfRunFiles,
    scene: &Scene,
    initial: &SimState,
    wall_conductance: &dyn Fn() -> f64,
    rows: &[(f64, f64)],
    path: &Path,
    companion: Option<&crate::scene::HeatCompanion>,
) -> Result<Option<HeatingSummary>, RunError> {
    use crate::analysis::heating::{
        apparent_heat_transfer_coefficient, fit_line, heating_curve, wetted_wall_area,
    };
    let Some(heat) = &scene.heat else {
        return Ok(None);
    };
    let Some(tw) = heat.wall_temperature else {
        return Ok(None);
    };
    let Some(area) = wetted_wall_area(&scene.container, scene.fill.level) else {
        return Ok(None);
    };
    let t0 = heat.initial_temperature;
    let curve = heating_curve(rows, t0, tw);
    let mut out = String::from(
        "time_s,mean_temperature_K,log_heating_curve
",
    );
    for (&(time, mean), &(_, y)) in rows.iter().zip(&curve) {
        out.push_str(&format!(
            "{time:?},{mean:?},{y:?}
"
        ));
    }
    files.write(path, out)?;
    let settle = scene.time.settle_steps as f64 * scene.time.dt;
    let rotating: Vec<(f64, f64)> = curve
        .iter()
        .copied()
        .filter(|&(time, _)| time > settle)
        .collect();
    let Some(fit) = fit_line(&rotating) else {
        return Ok(None);
    };
    let line: Vec<(f64, f64)> = rotating
        .iter()
        .map(|&(t, _)| (t, fit.intercept + fit.slope * t))
        .collect();
    let plot_path = path.with_extension("png");
    files.write_with(&plot_path, |p| {
        line_plot(
            p,
            &format!(
                "{}{}: heating curve (eq. 6.3)",
                scene.name,
                companion.map_or(String::new(), |c| format!(
                    ", {} (k x {})",
                    c.label, c.conductivity_factor
                ))
            ),
            "time [s]",
            "ln((T_W - T_0) / (T_W - <T>))",
            &[
                Series {
                    name: "simulated",
                    points: &curve,
                    markers: true,
                },
                Series {
                    name: &format!(
                        "fit after settling, slope {:.3e} 1/s, R2 {:.3}",
                        fit.slope, fit.r_squared
                    ),
                    points: &line,
                    markers: false,
                },
            ],
        )
    })?;
    let model = crate::model::Model::new(scene, &initial.particles);
    let capacity: f64 = model.inverse_heat_capacity[..initial.particles.n_free]
        .iter()
        .map(|c| 1.0 / c)
        .sum();
    let final_mean_temperature = rows.last().map_or(t0, |r| r.1);
    Ok(Some(HeatingSummary {
        h_t: apparent_heat_transfer_coefficient(fit.slope, capacity, area),
        fit,
        final_mean_temperature,
        wall_conductance: companion.map_or(1.0, |c| c.conductivity_factor) * wall_conductance()
            / area,
        path: path.to_owned(),
    }))
}

/// `mixing_pairs.csv`: the IS of every species pair i < j (the tracer i among i and j) at the
/// mixing samples.
pub(super) fn pair_mixing_csv(
    files: &EndOfRunFiles,
    scene: &Scene,
    rows: &[(f64, Vec<f64>)],
    path: &Path,
) -> Result<(), RunError> {
    let names: Vec<&str> = scene.species.iter().map(|s| s.name.as_str()).collect();
    let mut out = String::from("time_s");
    for i in 0..names.len() {
        for j in i + 1..names.len() {
            out.push_str(&format!(",is_{}_{}", names[i], names[j]));
        }
    }
    out.push('\n');
    for (t, is) in rows {
        out.push_str(&format!("{t:?}"));
        for v in is {
            out.push_str(&format!(",{v:?}"));
        }
        out.push('\n');
    }
    files.write(path, out)
}

/// `mixing_indices.png`: the three measures of the same samples side by side — IS (eq. 2.43)
/// and Lacey's index on 0..1 (0 segregated, 1 random for Lacey; the reverse for IS), Poole's
/// (σ over the random mixture's σ: 1 when random) on its own axis.
fn indices_plot(
    files: &EndOfRunFiles,
    scene: &Scene,
    rows: &[(f64, crate::analysis::mixing::Mixing)],
    path: &Path,
) -> Result<(), RunError> {
    let of = |f: fn(&crate::analysis::mixing::Mixing) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|(t, m)| (*t, f(m))).collect()
    };
    let (is, lacey, poole) = (
        of(|m| m.intensity_of_segregation),
        of(|m| m.lacey),
        of(|m| m.poole),
    );
    files.write_with(path, |p| {
        line_plot(
            p,
            &format!("{}: IS and Lacey's index", scene.name),
            "time [s]",
            "index",
            &[
                Series {
                    name: "IS (eq. 2.43): 0 mixed",
                    points: &is,
                    markers: false,
                },
                Series {
                    name: "Lacey: 1 random",
                    points: &lacey,
                    markers: false,
                },
            ],
        )
    })?;
    files.write_with(&path.with_file_name("mixing_poole.png"), |p| {
        line_plot(
            p,
            &format!("{}: Poole's index", scene.name),
            "time [s]",
            "Poole (1 random)",
            &[Series {
                name: "Poole",
                points: &poole,
                markers: false,
            }],
        )
    })
}

/// Fits the mixing rate, writes mixing.csv and mixing.png, and forms Pe and Nu when heated.
pub(super) fn mixing_summary(
    files: &EndOfRunFiles,
    scene: &Scene,
    rows: &[(f64, crate::analysis::mixing::Mixing)],
    heating: Option<&HeatingSummary>,
    path: &Path,
) -> Result<Option<MixingSummary>, RunError> {
    if rows.len() < 3 {
        return Ok(None);
    }
    // Revolutions since the end of settling (0 where the container does not turn).
    let settle_time = scene.time.settle_steps as f64 * scene.time.dt;
    let revolutions = |t: f64| match scene.container {
        crate::scene::Container::Tumbler { omega, .. } => {
            ((t - settle_time) * omega / std::f64::consts::TAU).max(0.0)
        }
        _ => 0.0,
    };
    let mut out = String::from("time_s,revolutions,intensity_of_segregation,lacey,poole,cells\n");
    for (t, m) in rows {
        out.push_str(&format!(
            "{t:?},{:?},{:?},{:?},{:?},{}\n",
            revolutions(*t),
            m.intensity_of_segregation,
            m.lacey,
            m.poole,
            m.cells
        ));
    }
    files.write(path, out)?;
    indices_plot(
        files,
        scene,
        rows,
        &path.with_file_name("mixing_indices.png"),
    )?;
    let settle = scene.time.settle_steps as f64 * scene.time.dt;
    let series: Vec<(f64, f64)> = rows
        .iter()
        .map(|(t, m)| (*t, m.intensity_of_segregation))
        .collect();
    let rotating: Vec<(f64, f64)> = series
        .iter()
        .copied()
        .filter(|(t, _)| *t > settle)
        .collect();
    let Some((k_mix, fit)) = crate::analysis::mixing::mixing_rate(&rotating) else {
        return Ok(None);
    };
    // A rate only means something if IS decays; Pe is not formed otherwise.
    let decays = k_mix > 0.0;
    let line: Vec<(f64, f64)> = rotating
        .iter()
        .map(|&(t, _)| (t, (fit.intercept + fit.slope * t).exp()))
        .collect();
    let plot_path = path.with_extension("png");
    files.write_with(&plot_path, |p| {
        line_plot(
            p,
            &format!(
                "{}: Intensity of Segregation of {}",
                scene.name, scene.species[0].name
            ),
            "time [s]",
            "IS (eq. 2.43)",
            &[
                Series {
                    name: "simulated",
                    points: &series,
                    markers: true,
                },
                Series {
                    name: &format!("IS = C0 exp(-2 pi k_mix t), k_mix = {k_mix:.3e} 1/s"),
                    points: &line,
                    markers: false,
                },
            ],
        )
    })?;
    let (peclet, nusselt) = heat_numbers(scene, decays.then_some(k_mix), heating, 1.0);
    let last = rows[rows.len() - 1].1;
    let asymptotic_is = match scene.container {
        crate::scene::Container::Tumbler { omega, .. } if omega > 0.0 => {
            let end = rows[rows.len() - 1].0;
            let from = settle.max(end - std::f64::consts::PI / omega);
            let tail: Vec<f64> = rows
                .iter()
                .filter(|(t, _)| *t > from)
                .map(|(_, m)| m.intensity_of_segregation)
                .collect();
            (!tail.is_empty()).then(|| {
                (
                    tail.iter().sum::<f64>() / tail.len() as f64,
                    tail.len(),
                    from,
                )
            })
        }
        _ => None,
    };
    Ok(Some(MixingSummary {
        k_mix,
        fit,
        last,
        asymptotic_is,
        peclet,
        nusselt,
        path: path.to_owned(),
    }))
}

/// Pe = k_mix λ² / α_T (eq. 6.2) for a mixing rate and Nu = h_T λ / k_bed, with the
/// conductivity of species 0's material times `conductivity_factor` (1, or a companion
/// field's); `None` where the scene has no heat, no drum length λ or no such rate.
fn heat_numbers(
    scene: &Scene,
    k_mix: Option<f64>,
    heating: Option<&HeatingSummary>,
    conductivity_factor: f64,
) -> (Option<f64>, Option<f64>) {
    let lambda = crate::analysis::heating::characteristic_length(&scene.container);
    let (Some(_), Some(lambda)) = (&scene.heat, lambda) else {
        return (None, None);
    };
    let m = &scene.materials[scene.species[0].material];
    let (Some(k), Some(c)) = (m.conductivity, m.heat_capacity) else {
        return (None, None);
    };
    let k = k * conductivity_factor;
    let alpha = k / (m.density * c);
    (
        k_mix.map(|k_mix| crate::analysis::heating::peclet(k_mix, alpha, lambda)),
        heating.map(|h| h.h_t * lambda / (k * scene.fill.packing)),
    )
}

/// Radial profiles, (angle from the surface [degrees], points), as a plot at `path`, a curve
/// for each angle.
fn profile_plot(
    files: &EndOfRunFiles,
    path: &Path,
    labels: [&str; 3],
    curves: &[(f64, Vec<(f64, f64)>)],
) -> Result<(), RunError> {
    let names: Vec<String> = curves.iter().map(|(a, _)| format!("{a} deg")).collect();
    let series: Vec<Series> = names
        .iter()
        .zip(curves)
        .map(|(name, (_, points))| Series {
            name,
            points,
            markers: false,
        })
        .collect();
    files.write_with(path, |p| {
        line_plot(p, labels[0], labels[1], labels[2], &series)
    })
}

/// Temperature along radial planes at the scene's profile angles to the free surface, as
/// profiles.csv and profiles.png.
pub(super) fn write_profiles(
    files: &EndOfRunFiles,
    scene: &Scene,
    state: &SimState,
) -> Result<(), RunError> {
    let d = 2.0 * scene.max_radius();
    let crate::scene::Container::Tumbler { diameter, .. } = scene.container else {
        return Ok(());
    };
    let Some(heat) = &scene.heat else {
        return Ok(());
    };
    let Some(profiles) = crate::analysis::profiles::radial_profiles(
        &state.particles,
        diameter,
        &heat.profile_angles,
        d,
        d,
    ) else {
        return Ok(());
    };
    let path = scene.output.join("profiles.csv");
    let mut out =
        String::from("angle_from_surface_deg,distance_from_axis_m,mean_temperature_K,particles\n");
    for p in &profiles {
        for (s, temp, n) in &p.points {
            out.push_str(&format!("{:?},{s:?},{temp:?},{n}\n", p.angle_deg));
        }
    }
    files.write(&path, out)?;
    let curves: Vec<(f64, Vec<(f64, f64)>)> = profiles
        .iter()
        .map(|p| {
            let points = p.points.iter().map(|&(s, temp, _)| (s, temp)).collect();
            (p.angle_deg, points)
        })
        .collect();
    let title = format!(
        "{}: temperature along radial planes, t = {:.3} s",
        scene.name,
        state.step as f64 * scene.time.dt
    );
    profile_plot(
        files,
        &scene.output.join("profiles.png"),
        [&title, "distance from the axis [m]", "mean temperature [K]"],
        &curves,
    )
}

/// The radial profiles of a heated tumbler's state as θ = (T − T0)/(TW − T0) against r/R, with
/// the bed's ⟨θ⟩ (for [`super::record::RunRecord::theta_profiles`]).
pub(super) fn theta_profiles(
    scene: &Scene,
    state: &SimState,
) -> Option<super::record::ThetaProfiles> {
    let crate::scene::Container::Tumbler { diameter, .. } = scene.container else {
        return None;
    };
    let heat = scene.heat.as_ref()?;
    let tw = heat.wall_temperature?;
    let t0 = heat.initial_temperature;
    let theta = |t: f64| (t - t0) / (tw - t0);
    let d = 2.0 * scene.max_radius();
    let p = &state.particles;
    let profiles =
        crate::analysis::profiles::radial_profiles(p, diameter, &heat.profile_angles, d, d)?;
    let n = p.n_free.max(1) as f64;
    let mean = p.temperature[..p.n_free].iter().sum::<f64>() / n;
    Some(super::record::ThetaProfiles {
        time: state.step as f64 * scene.time.dt,
        mean_theta: theta(mean),
        profiles: profiles
            .iter()
            .map(|pr| {
                let points = pr
                    .points
                    .iter()
                    .map(|&(s, t, k)| (s / (0.5 * diameter), theta(t), k))
                    .collect();
                (pr.angle_deg, points)
            })
            .collect(),
    })
}

/// `profiles_theta.csv` and `profiles_theta.png`: the profiles at ⟨θ⟩ = 0.1, dimensionless (the
/// reference's Fig. 45).
pub(super) fn write_theta_profiles(
    files: &EndOfRunFiles,
    scene: &Scene,
    theta: &super::record::ThetaProfiles,
) -> Result<(), RunError> {
    let path = scene.output.join("profiles_theta.csv");
    let mut out = String::from("angle_from_surface_deg,r_over_R,theta,particles\n");
    for (angle, points) in &theta.profiles {
        for (r, th, n) in points {
            out.push_str(&format!("{angle:?},{r:?},{th:?},{n}\n"));
        }
    }
    files.write(&path, out)?;
    let curves: Vec<(f64, Vec<(f64, f64)>)> = theta
        .profiles
        .iter()
        .map(|(angle, points)| (*angle, points.iter().map(|&(r, th, _)| (r, th)).collect()))
        .collect();
    let title = format!(
        "{}: theta along radial planes at <theta> = {:.3} (t = {:.3} s)",
        scene.name, theta.mean_theta, theta.time
    );
    profile_plot(
        files,
        &scene.output.join("profiles_theta.png"),
        [
            &title,
            "distance from the axis r / R",
            "theta = (T - T0) / (TW - T0)",
        ],
        &curves,
    )
}

/// The contact force history of a two-particle collision rig: each step's contact force on
/// particle 0 as `contact_forces` evaluated it (its first contact slot), with the overlap it
/// was evaluated at, so each row is one evaluation of the law. Rows start at first contact.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CollisionRecorder {
    /// Positions before the step being recorded (for the normal while not in contact).
    previous_position: [glam::DVec3; 2],
    dt: f64,
    step: u64,
    touched: bool,
    /// (time [s], overlap [m], normal force [N] (repulsive > 0), tangential force [N]).
    rows: Vec<(f64, f64, f64, f64)>,
}

impl CollisionRecorder {
    pub fn new(initial: &SimState, dt: f64) -> Self {
        let p = &initial.particles;
        CollisionRecorder {
            previous_position: [p.position[0], p.position[1]],
            dt,
            step: initial.step,
            touched: false,
            rows: Vec::new(),
        }
    }

    /// Records the step that led to `now` (one step after the last record).
    pub(super) fn record(&mut self, now: &LeadingParticles) {
        let [x0, x1] = self.previous_position;
        let n = (x1 - x0).normalize();
        let force = now.first_contact_force;
        let in_contact = force != glam::DVec3::ZERO || now.first_contact_overlap != 0.0;
        self.touched |= in_contact;
        if self.touched {
            let overlap = if in_contact {
                now.first_contact_overlap
            } else {
                now.radius[0] + now.radius[1] - (x1 - x0).length()
            };
            let normal = -force.dot(n);
            let tangential = (force + n * normal).length();
            self.rows
                .push((self.step as f64 * self.dt, overlap, normal, tangential));
        }
        self.previous_position = [now.position[0], now.position[1]];
        self.step += 1;
    }

    /// collision.csv and collision.png (normal force against overlap; forces against time).
    pub(super) fn write(&self, files: &EndOfRunFiles, scene: &Scene) -> Result<(), RunError> {
        let path = scene.output.join("collision.csv");
        let mut out = String::from("time_s,overlap_m,normal_force_N,tangential_force_N\n");
        for (t, o, f_n, f_t) in &self.rows {
            out.push_str(&format!("{t:?},{o:?},{f_n:?},{f_t:?}\n"));
        }
        files.write(&path, out)?;
        // Only the stretch where the particles interact (forces come from f32 velocity
        // differences, so rounding noise of free flight is cut at 1e-4 of the peak).
        let peak = self
            .rows
            .iter()
            .map(|r| r.2.abs().max(r.3.abs()))
            .fold(0.0, f64::max);
        let active: Vec<&(f64, f64, f64, f64)> = self
            .rows
            .iter()
            .filter(|r| r.2.abs().max(r.3.abs()) > 1e-4 * peak)
            .collect();
        if active.len() < 2 {
            return Ok(());
        }
        let curve: Vec<(f64, f64)> = active.iter().map(|r| (r.1, r.2)).collect();
        let plot = |name: &str,
                    title: &str,
                    x: &str,
                    y: &str,
                    series: &[Series<'_>]|
         -> Result<(), RunError> {
            files.write_with(&scene.output.join(name), |p| {
                line_plot(p, title, x, y, series)
            })
        };
        plot(
            "collision.png",
            &format!("{}: normal force against overlap", scene.name),
            "overlap [m]",
            "normal force [N]",
            &[Series {
                name: "normal force",
                points: &curve,
                markers: false,
            }],
        )?;
        let normal: Vec<(f64, f64)> = active.iter().map(|r| (r.0, r.2)).collect();
        let tangential: Vec<(f64, f64)> = active.iter().map(|r| (r.0, r.3)).collect();
        plot(
            "collision_forces.png",
            &format!("{}: contact forces", scene.name),
            "time [s]",
            "force [N]",
            &[
                Series {
                    name: "normal",
                    points: &normal,
                    markers: false,
                },
                Series {
                    name: "tangential",
                    points: &tangential,
                    markers: false,
                },
            ],
        )
    }
}
