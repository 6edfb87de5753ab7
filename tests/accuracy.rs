//! `kiln accuracy`'s studies (quick settings): their trends, their charts, and the guards
//! against the failure points they find; runs past the guard are refused, or stopped.

mod common;

use kiln::accuracy::{run_study, write_charts, write_csv, Study};

fn series(study: &Study, error: &str) -> Vec<(f64, f64)> {
    let mut s: Vec<(f64, f64)> = study
        .points
        .iter()
        .map(|p| {
            (
                p.knob,
                p.error(error)
                    .unwrap_or_else(|| panic!("{}: no {error}", study.name)),
            )
        })
        .collect();
    s.sort_by(|a, b| a.0.total_cmp(&b.0));
    s
}

/// Error falls as the knob falls: each point at or below the next larger one's (within `slack`
/// of the larger, for errors at round-off level).
fn assert_rising(study: &Study, error: &str, slack: f64) {
    let s = series(study, error);
    for w in s.windows(2) {
        assert!(
            w[0].1 <= w[1].1 * (1.0 + slack) + 1e-12,
            "{}: {error} {:e} at {} above {:e} at {}",
            study.name,
            w[0].1,
            w[0].0,
            w[1].1,
            w[1].0
        );
    }
    assert!(
        s[0].1 < s[s.len() - 1].1,
        "{}: {error} does not grow with the knob: {s:?}",
        study.name
    );
}

#[test]
fn time_step_studies_trade_cost_for_error_and_write_their_charts() {
    let ctx = common::gpu();
    let folder = std::env::temp_dir().join(format!("kiln_accuracy_{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    let contact = run_study(&ctx, "timestep", true).unwrap().remove(0);
    for error in [
        "elastic_restitution",
        "plastic_restitution",
        "bed_energy_drift",
    ] {
        assert_rising(&contact, error, 0.0);
    }
    // Cost rises as the step falls: wall seconds per simulated second fall with the fraction.
    let mut by_fraction: Vec<_> = contact
        .points
        .iter()
        .map(|p| (p.knob, p.cost.wall_per_simulated))
        .collect();
    by_fraction.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Wall time, so only the ends are compared: 10x the step should cost about a tenth, and
    // other work on the machine can slow one point by 2-3x (neighbouring points, 3x apart,
    // were seen swapped beside two long runs).
    let (first, last) = (by_fraction[0], by_fraction[by_fraction.len() - 1]);
    assert!(
        first.1 > 2.0 * last.1,
        "cost must fall as dt grows: {by_fraction:?}"
    );
    let thermal = run_study(&ctx, "thermal", true).unwrap().remove(0);
    assert_rising(&thermal, "relaxation", 0.0);
    for study in [&contact, &thermal] {
        write_csv(study, &folder).unwrap();
        let charts = write_charts(study, &folder).unwrap();
        assert!(!charts.is_empty());
        for c in charts {
            let img = image::open(&c).unwrap_or_else(|e| panic!("{}: {e}", c.display()));
            assert_eq!((img.width(), img.height()), (800, 560));
        }
    }
    assert!(
        folder.join("timestep.csv").exists()
            && folder.join("timestep_cost.png").exists()
            && folder.join("thermal_timestep_error.png").exists()
    );
    std::fs::remove_dir_all(&folder).ok();
}

#[test]
fn every_guard_sits_below_the_failure_point_its_sweep_finds() {
    let ctx = common::gpu();
    for study in run_study(&ctx, "stability", true).unwrap() {
        let guard = study.guard.unwrap();
        let failure = study
            .failure
            .unwrap_or_else(|| panic!("{}: the sweep must reach failure", study.name));
        eprintln!("{}: guard {guard}, fails from {failure}", study.name);
        assert!(
            guard < failure,
            "{}: guard {guard} at or above the failure point {failure}",
            study.name
        );
        // Every point at or below the guard passed.
        for p in study.points.iter().filter(|p| p.knob <= guard) {
            assert_eq!(
                p.error("failed"),
                Some(0.0),
                "{} fails at {} under the guard",
                study.name,
                p.knob
            );
        }
    }
}

#[test]
fn f32_difference_from_the_cpu_reference_stays_small_and_stiffness_reduction_is_cheaper() {
    let ctx = common::gpu();
    let mut studies = run_study(&ctx, "precision", true).unwrap();
    // An impact placed up to 1 m from the origin, and at dt down to t_c/100 0.5 m out: the GPU
    // keeps to the CPU within 1e-3 in restitution and kinetic energy wherever it is.
    for study in &studies[1..] {
        for p in &study.points {
            let (e, k) = (
                p.error("restitution").unwrap(),
                p.error("kinetic_energy").unwrap(),
            );
            assert!(e < 1e-3 && k < 1e-3, "{}: {p:?}", study.name);
        }
    }
    let precision = studies.remove(0);
    for p in &precision.points {
        eprintln!(
            "after {} steps: position {:.2e} d, velocity {:.2e}, force {:.2e} m g",
            p.knob,
            p.error("position").unwrap(),
            p.error("velocity").unwrap(),
            p.error("contact_force").unwrap()
        );
        assert!(
            p.error("position").unwrap() < 1e-4
                && p.error("velocity").unwrap() < 1e-3
                && p.error("contact_force").unwrap() < 1e-2,
            "{p:?}"
        );
    }
    let stiffness = run_study(&ctx, "stiffness", true).unwrap().remove(0);
    let (stiff, soft) = (&stiffness.points[0], &stiffness.points[1]);
    assert!(stiff.knob > soft.knob);
    assert!(
        soft.cost.wall_per_simulated < stiff.cost.wall_per_simulated,
        "a softer drum must cost less per simulated second: {stiffness:?}"
    );
    // Softening E tenfold barely moves the angle of repose (measured: 0.8°, both near 12°) but
    // shows in the heat: contacts are larger (a ∝ E^(-1/3), so Hc = 2k_s a grows by 10^(1/3)),
    // and the heating curve departs from the stiff one by a sizeable part of its rise
    // (measured: 0.93 of it).
    for p in [stiff, soft] {
        let angle = p.error("angle_deg").unwrap();
        assert!(
            (3.0..45.0).contains(&angle),
            "angle of repose {angle}° is not a rolling bed's"
        );
    }
    let angle_change = soft.error("angle_of_repose_deg").unwrap();
    assert!(
        angle_change < 3.0,
        "softening moved the angle by {angle_change}°"
    );
    let heating = soft.error("heating_curve").unwrap();
    assert!(
        (0.2..5.0).contains(&heating),
        "softening must change the heating curve by a part of its rise comparable to 10^(1/3) - 1: {heating}"
    );
}

fn bed_text(dt_fraction_of_hertz: f64, output: &std::path::Path) -> String {
    let probe = kiln::accuracy::rigs::bed_scene(0.05, 0.5);
    let dt = dt_fraction_of_hertz * 10.0 * probe.time.dt_limit;
    format!(
        "{}\n[output]\nfolder = \"{}\"\n",
        probe.source.replace(
            &format!("dt = {:e}", probe.time.dt),
            &format!("dt = {dt:e}")
        ),
        output.display()
    )
}

#[test]
fn a_run_past_the_guard_is_refused_and_one_forced_past_it_stops_without_nan() {
    // 1.5x the guard (dt = 0.15 t_Hertz): refused at load, naming the limit.
    let dir = std::env::temp_dir().join(format!("kiln_unstable_{}", std::process::id()));
    let scene = common::scene(&bed_text(0.15, &dir));
    let err = kiln::run::check_time_step(&scene, false)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("stability limit") && err.contains(&format!("{:.3e}", scene.time.dt_limit)),
        "{err}"
    );
    // Forced past it with the override at 3x the failure point the sweep finds (0.3): detected
    // and stopped with a message, and nothing written holds NaN.
    let scene = common::scene(&bed_text(1.0, &dir));
    let ctx = common::gpu();
    let opts = kiln::run::RunOptions {
        allow_unsafe_dt: true,
        ..Default::default()
    };
    let err = kiln::run::run_scene(&ctx, &scene, &opts)
        .expect_err("an unstable run must stop")
        .to_string();
    eprintln!("{err}");
    assert!(
        err.contains("unstable") || err.contains("non-finite"),
        "{err}"
    );
    let stats = std::fs::read_to_string(dir.join("stats.csv")).unwrap();
    assert!(
        !stats.to_lowercase().contains("nan") && !stats.contains("inf"),
        "stats.csv holds non-finite values:\n{stats}"
    );
    if let Ok(state) = std::fs::read_to_string(dir.join("state.json")) {
        assert!(
            !state.contains("NaN") && !state.contains("null"),
            "state.json holds non-finite values"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
