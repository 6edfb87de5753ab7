//! The memory estimate made before anything is built: every GPU buffer's predicted size equals
//! the allocated one (so `kiln check` reports what a run will take), and a scene far too large
//! for the machine is refused quickly with the estimate, before any allocation.

mod common;

use kiln::gpu::memory::{check_scene, Layout, MemoryError, MemoryEstimate};
use kiln::gpu::GpuSimulation;

fn drum(extra_material: &str, heat: &str, diameter_d: f64) -> String {
    format!(
        r#"
name = "memory"
{bead}{extra_material}
[[species]]
name = "small"
material = "bead"
radius = 0.001
[[species]]
name = "large"
material = "bead"
radius = 0.0015
[container]
kind = "tumbler"
shape = "circle"
diameter_d = {diameter_d}
length_d = 3
rpm = 30
[fill]
level = 0.25
{heat}
[time]
dt = 1.0e-6
duration = 1.0e-5
stats_interval = 1.0e-5
"#,
        bead = common::SOFT_BEAD
    )
}

#[test]
fn predicted_buffer_sizes_are_the_allocated_ones() {
    let ctx = common::gpu();
    let heat = "[heat]\ninitial_temperature = 300.0\nwall_temperature = 350.0\n";
    for (what, text) in [
        ("plain", drum("", "", 14.0)),
        (
            "adhesive and heated",
            drum(
                "surface_energy = 0.05\nconductivity = 1.0\nheat_capacity = 400.0\n",
                heat,
                16.0,
            ),
        ),
        (
            "heated with a companion field",
            drum(
                "conductivity = 1.0\nheat_capacity = 400.0\n",
                &format!("{heat}[heat.companion]\nlabel = \"al\"\nconductivity_factor = 1000.0\n"),
                12.0,
            ),
        ),
    ] {
        let scene = common::scene(&text);
        let state = common::initial_state(&scene);
        let sim = GpuSimulation::new(&ctx, &scene, &state).unwrap();
        let layout = sim.layout();
        for (buffer, allocated) in sim.buffer_bytes() {
            assert_eq!(
                buffer.bytes(&layout),
                allocated,
                "{what}: buffer {} predicted wrongly",
                buffer.name()
            );
        }
        // The estimate from the scene alone (counts planned, grid estimated) is close to the
        // one from the built state: the particle counts are the fill's own.
        let planned = check_scene(&scene, Some(&ctx.limits)).unwrap().unwrap();
        let built = MemoryEstimate::new(layout);
        assert_eq!(
            built.mirrors,
            sim.mirror_bytes(),
            "{what}: position mirrors"
        );
        assert_eq!(planned.layout.n_free, built.layout.n_free, "{what}");
        assert_eq!(planned.layout.n_total, built.layout.n_total, "{what}");
        let ratio = planned.device as f64 / built.device as f64;
        assert!(
            (0.9..1.1).contains(&ratio),
            "{what}: planned {} against built {} bytes",
            planned.device,
            built.device
        );
    }
}

#[test]
fn a_scene_far_too_large_is_refused_before_anything_is_built() {
    let ctx = common::gpu();
    // About 10^11 particles: a 1 TB state.
    let scene = common::scene(&drum("", "", 99_999.0).replace("length_d = 3", "length_d = 99999"));
    let started = std::time::Instant::now();
    let err = check_scene(&scene, Some(&ctx.limits)).unwrap_err();
    assert!(started.elapsed().as_secs_f64() < 1.0);
    match &err {
        MemoryError::Host { needed, .. } => assert!(*needed > 1 << 40, "{err}"),
        // A machine with more than a terabyte free.
        MemoryError::Device { .. } | MemoryError::Mirrors { .. } => {}
    }
    let text = err.to_string();
    assert!(text.contains("GiB"), "{text}");
    // Under the host's memory but over one binding of the adapter: the device limit is named,
    // with the largest scene that fits.
    let scene = common::scene(&drum("", "", 600.0));
    let (free, walls) = kiln::setup::planned_counts(&scene);
    let estimate =
        MemoryEstimate::new(Layout::of_scene(&scene, free.unwrap() as u64, walls as u64));
    if !estimate.fits(&ctx.limits) {
        let err = check_scene(&scene, Some(&ctx.limits))
            .unwrap_err()
            .to_string();
        assert!(err.contains("free particles of this scene fit"), "{err}");
    }
}

#[test]
fn a_scene_whose_position_mirrors_exceed_the_adapter_textures_is_refused() {
    let ctx = common::gpu();
    let scene = common::scene(&drum("", "", 60.0));
    let (free, walls) = kiln::setup::planned_counts(&scene);
    let n_total = (free.unwrap() + walls) as u64;
    let rows = kiln::gpu::mirrors::mirror_rows(n_total);
    assert!(rows >= 2, "{n_total} particles fill {rows} row(s)");
    // An adapter whose 2D textures hold one row fewer than the mirrors need.
    let limits = wgpu::Limits {
        max_texture_dimension_2d: (rows - 1) as u32,
        ..ctx.limits.clone()
    };
    let err = check_scene(&scene, Some(&limits)).unwrap_err();
    assert!(matches!(err, MemoryError::Mirrors { .. }), "{err}");
    let text = err.to_string();
    assert!(text.contains("texture rows"), "{text}");
    let estimate = check_scene(&scene, Some(&ctx.limits)).unwrap().unwrap();
    let fit = estimate.largest_fitting(&limits);
    assert!(
        fit < free.unwrap() as u64 && fit as f64 > 0.5 * free.unwrap() as f64,
        "{fit} of {free:?} free particles said to fit rows - 1 of {rows} rows"
    );
}
