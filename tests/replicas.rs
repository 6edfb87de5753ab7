//! Replicas (`gpu::replicas`): scenes stepped together in one GPU state give, each, the run of
//! that scene alone bit for bit — every statistics row, and the final positions, velocities,
//! spins, temperatures and contact histories — and a replica that fails is named.

mod common;

use kiln::gpu::replicas::replica_key;
use kiln::gpu::{GpuSimulation, StepError};
use kiln::model::Model;
use kiln::scene::Scene;
use kiln::stats::Stats;

/// A small drum: heated and adhesive when `heated`, so that every optional sub-model and the
/// per-replica wall-contact histogram are exercised.
fn drum(rpm: f64, friction: f64, level: f64, heated: bool) -> Scene {
    let drum = common::TinyDrum::new("replica")
        .friction(friction)
        .rpm(rpm)
        .level(level)
        .time(0.005, 0.015, 0.0025);
    if heated {
        drum.material(
            "conductivity = 1.0\nheat_capacity = 800.0\nsurface_energy = 0.02\nyield_stress = 1.0e6",
        )
        .heated(400.0, 300.0)
        .scene()
    } else {
        drum.scene()
    }
}

/// The statistics rows at every interval and the final state of one run.
fn rows_alone(scene: &Scene) -> (Vec<Stats>, kiln::state::SimState) {
    let ctx = common::gpu();
    let mut sim =
        GpuSimulation::new(&ctx, scene, &common::initial_state(scene)).expect("simulation");
    let mut rows = Vec::new();
    let every = scene.time.stats_every;
    while sim.step() < scene.time.total_steps {
        sim.advance_to(sim.step() + every).expect("run");
        rows.push(sim.stats());
    }
    (rows, sim.read_state().expect("state"))
}

/// Steps `scenes` together (with room for `room` pairs at the start, if given: the joint
/// state then grows its pair buffers) and checks each replica against its run alone.
fn check_replicas_match_alone(scenes: &[Scene], room: Option<u64>) {
    let keys: Vec<_> = scenes
        .iter()
        .map(|s| {
            let state = common::initial_state(s);
            replica_key(s, &Model::for_state(s, &state)).expect("replicable")
        })
        .collect();
    assert!(keys.windows(2).all(|k| k[0] == k[1]), "one group");
    let ctx = common::gpu();
    let states: Vec<_> = scenes.iter().map(common::initial_state).collect();
    let mut sim =
        GpuSimulation::with_replicas_pair_capacity(&ctx, scenes, &states, room).expect("replicas");
    assert_eq!(sim.replicas(), scenes.len());
    let every = scenes[0].time.stats_every;
    let mut rows = vec![Vec::new(); scenes.len()];
    while sim.step() < scenes[0].time.total_steps {
        sim.advance_to(sim.step() + every).expect("run");
        for (r, out) in rows.iter_mut().enumerate() {
            out.push(sim.replica_stats(r));
        }
    }
    if let Some(room) = room {
        assert!(
            sim.counters().pair_growths > 0,
            "room for {room} pairs must grow"
        );
    }
    let together = sim.read_replica_states().expect("states");
    let durations = sim.replica_wall_contact_durations().expect("durations");
    for (r, scene) in scenes.iter().enumerate() {
        let (alone_rows, alone) = rows_alone(scene);
        assert_eq!(rows[r], alone_rows, "replica {r}: statistics rows");
        let (a, b) = (&alone.particles, &together[r].particles);
        assert_eq!(a.n_free, b.n_free, "replica {r}: particles");
        assert!(a.position == b.position, "replica {r}: positions");
        assert!(a.velocity == b.velocity, "replica {r}: velocities");
        assert!(a.omega == b.omega, "replica {r}: spins");
        assert!(a.temperature == b.temperature, "replica {r}: temperatures");
        assert!(a.body == b.body, "replica {r}: body types");
        assert_eq!(
            alone.contacts, together[r].contacts,
            "replica {r}: histories"
        );
        assert!(!alone.contacts.is_empty(), "replica {r} must have contacts");
        if scene.heat.is_some() {
            let ctx = common::gpu();
            let mut sim =
                GpuSimulation::new(&ctx, scene, &common::initial_state(scene)).expect("simulation");
            sim.advance_to(scene.time.total_steps).expect("run");
            assert_eq!(
                sim.wall_contact_durations().expect("durations"),
                durations[r],
                "replica {r}: wall contact durations"
            );
        }
    }
    // The variants differ: the check compares distinct runs.
    assert_ne!(rows[0], rows[1]);
}

#[test]
fn three_drums_stepped_together_match_each_run_alone_bit_for_bit() {
    check_replicas_match_alone(
        &[
            drum(20.0, 0.35, 0.4, false),
            drum(45.0, 0.6, 0.35, false),
            drum(30.0, 0.2, 0.45, false),
        ],
        None,
    );
}

#[test]
fn heated_adhesive_drums_stepped_together_match_each_run_alone() {
    check_replicas_match_alone(
        &[drum(30.0, 0.35, 0.4, true), drum(60.0, 0.5, 0.3, true)],
        None,
    );
}

#[test]
fn free_flowing_and_adhesive_plastic_drums_share_a_state_and_match_each_run_alone() {
    // The joint kernels adhere and yield; the free-flowing replica's pairs take the plain law.
    let sticky = common::TinyDrum::new("replica")
        .rpm(45.0)
        .time(0.005, 0.015, 0.0025)
        .material("surface_energy = 0.02\nyield_stress = 1.0e6")
        .scene();
    check_replicas_match_alone(&[drum(30.0, 0.35, 0.4, false), sticky], None);
}

#[test]
fn replicas_that_outgrow_their_pair_buffers_still_match_each_run_alone() {
    check_replicas_match_alone(
        &[drum(30.0, 0.35, 0.4, true), drum(45.0, 0.5, 0.45, true)],
        Some(8),
    );
}

#[test]
fn scenes_that_cannot_share_a_state_have_different_keys() {
    let key = |s: &Scene| replica_key(s, &Model::for_state(s, &common::initial_state(s)));
    let plain = drum(30.0, 0.35, 0.4, false);
    let heated = drum(30.0, 0.35, 0.4, true);
    assert_ne!(key(&plain).unwrap(), key(&heated).unwrap());
    let mut finer = plain.clone();
    finer.time.dt *= 0.5;
    assert_ne!(key(&plain).unwrap(), key(&finer).unwrap());
    // Runs of different lengths share a state (a replica that has ended is dropped).
    let mut longer = plain.clone();
    longer.time.total_steps += 1;
    assert_eq!(key(&plain).unwrap(), key(&longer).unwrap());
}

#[test]
fn a_failing_replica_is_named_with_its_own_particle_ids() {
    let good = drum(30.0, 0.35, 0.4, false);
    let bad = drum(30.0, 0.35, 0.4, false);
    let ctx = common::gpu();
    let mut bad_state = common::initial_state(&bad);
    bad_state.particles.velocity[5] = glam::DVec3::new(f64::NAN, 0.0, 0.0);
    let states = vec![common::initial_state(&good), bad_state];
    let mut sim = GpuSimulation::with_replicas(&ctx, &[good, bad], &states).expect("replicas");
    match sim.advance_to(100) {
        Err(StepError::Replica { replica, source }) => {
            assert_eq!(replica, 1);
            match *source {
                StepError::NonFinite { particle, .. } => assert_eq!(particle, 5),
                e => panic!("expected a non-finite particle, got {e}"),
            }
        }
        other => panic!("expected replica 1 to fail, got {other:?}"),
    }
}

/// drum_small (two sizes, yielding contacts), short: settled after 1407 steps, then turning.
fn drum_small() -> Scene {
    let text = std::fs::read_to_string("scenarios/drum_small.toml")
        .expect("scenario")
        .replace("settle = 0.15", "settle = 0.01")
        .replace("revolutions = 0.25", "revolutions = 0.01")
        .replace("at = [0.15, 0.65]", "at = [0.01]")
        .replace("every = 0.05", "every = 0.01");
    let mut scene = common::scene(&text);
    scene.time.total_steps = 4000;
    scene.images.clear();
    scene.vtk.clear();
    scene
}

/// What dropping a replica (and resuming a run) relies on: a state read back while the walls
/// turn and uploaded again continues bit for bit. (The walls' positions are split into voxel
/// and offset on the GPU each step; an offset whose quotient rounded below zero or onto the
/// voxel's edge once came back from the host in the neighbouring voxel, a different
/// separation's rounding.)
#[test]
fn a_state_read_back_while_the_walls_turn_continues_bit_for_bit() {
    let scene = drum_small();
    let ctx = common::gpu();
    let mut straight =
        GpuSimulation::new(&ctx, &scene, &common::initial_state(&scene)).expect("simulation");
    straight.advance_to(scene.time.total_steps).expect("run");
    let end = straight.read_state().expect("state");
    for mid in [2000, 3000, 3517] {
        let mut first =
            GpuSimulation::new(&ctx, &scene, &common::initial_state(&scene)).expect("simulation");
        first.advance_to(mid).expect("run");
        let state = first.read_state().expect("state");
        let mut second = GpuSimulation::new(&ctx, &scene, &state).expect("simulation");
        second.advance_to(scene.time.total_steps).expect("run");
        let resumed = second.read_state().expect("state");
        assert!(
            end.particles.position == resumed.particles.position,
            "read back at step {mid}: positions"
        );
        assert!(end.particles.velocity == resumed.particles.velocity);
        assert_eq!(end.contacts, resumed.contacts, "read back at step {mid}");
    }
}

/// A replica taken out of a shared state mid-run (as a sweep drops the replicas whose runs have
/// ended) continues as its run alone.
#[test]
fn a_replica_taken_out_mid_run_continues_as_its_run_alone() {
    let slow = drum_small();
    let mut fast = drum_small();
    if let kiln::scene::Container::Tumbler { omega, .. } = &mut fast.container {
        *omega *= 2.0;
    }
    let ctx = common::gpu();
    let (alone_rows, alone) = rows_alone(&slow);
    let states = vec![common::initial_state(&slow), common::initial_state(&fast)];
    let mut shared =
        GpuSimulation::with_replicas(&ctx, &[slow.clone(), fast], &states).expect("replicas");
    let every = slow.time.stats_every;
    let mut rows = Vec::new();
    while shared.step() < 3 * every {
        shared.advance_to(shared.step() + every).expect("run");
        rows.push(shared.replica_stats(0));
    }
    let mid = shared.read_replica_states().expect("states");
    let mut own =
        GpuSimulation::with_replicas(&ctx, std::slice::from_ref(&slow), &mid[..1]).expect("alone");
    while own.step() < slow.time.total_steps {
        own.advance_to((own.step() + every).min(slow.time.total_steps))
            .expect("run");
        rows.push(own.stats());
    }
    let end = own.read_replica_states().expect("state").remove(0);
    assert_eq!(rows[..alone_rows.len()], alone_rows[..], "statistics rows");
    assert!(
        end.particles.position == alone.particles.position,
        "positions"
    );
    assert_eq!(end.contacts, alone.contacts);
}
