//! The pair layout `contact_forces` and `integrate` rely on: each pair stored once, by its
//! owner (the lower id), partners sorted; each free partner gathering every pair that lists it
//! exactly once, by owner id; pairs that are not open holding zeros in their force, torque and
//! heat entries (so nothing asks which are live), and their partner word's open bit saying
//! whether they are (`contact_forces` skips the others on it); and pair buffers that grow when a bed lists
//! more pairs than they hold, without changing the run.

mod common;

use glam::Vec4;
use kiln::gpu::state::{partner_id, PAIR_OPEN};
use kiln::gpu::{Buffer, GpuSimulation};
use kiln::laws::history::history_is_open;

#[test]
fn pairs_are_stored_once_and_gathered_once_by_their_partner() {
    let scene = common::TinyDrum::new("slots")
        .material("yield_stress = 1.0e6\nconductivity = 1.0\nheat_capacity = 800.0")
        .rpm(60.0)
        .heated(400.0, 300.0)
        .time(0.01, 0.03, 0.005)
        .scene();
    let ctx = common::gpu();
    let state = common::initial_state(&scene);
    let mut sim = GpuSimulation::new(&ctx, &scene, &state).expect("simulation");
    let (mut open, mut apart, mut checked_steps) = (0usize, 0usize, 0);
    let n_free = state.particles.n_free;
    // Check after several batches, across list rebuilds, while the bed settles and tumbles.
    for k in 1..=6 {
        sim.advance_to(k * scene.time.total_steps / 6).expect("run");
        let u32s =
            |b: Buffer| -> Vec<u32> { bytemuck::cast_slice(&sim.download(b).unwrap()).to_vec() };
        let vec4s =
            |b: Buffer| -> Vec<Vec4> { bytemuck::cast_slice(&sim.download(b).unwrap()).to_vec() };
        let (start, words) = (u32s(Buffer::PairStart), u32s(Buffer::PairPartner));
        let partner: Vec<u32> = words.iter().map(|&w| partner_id(w)).collect();
        let (ref_start, ref_pair) = (u32s(Buffer::RefStart), u32s(Buffer::RefPair));
        let hist_b: Vec<[u32; 4]> =
            bytemuck::cast_slice(&sim.download(Buffer::HistB).unwrap()).to_vec();
        let (force, torque) = (vec4s(Buffer::PairForce), vec4s(Buffer::PairTorque));
        let heat: Vec<[f32; 2]> =
            bytemuck::cast_slice(&sim.download(Buffer::PairHeat).unwrap()).to_vec();
        let pairs = start[n_free] as usize;
        assert_eq!(pairs as u64, sim.counters().pairs, "pairs listed");
        let mut owner = vec![u32::MAX; pairs];
        for i in 0..n_free {
            let (a, b) = (start[i] as usize, start[i + 1] as usize);
            assert!(a <= b, "pair_start of {i} decreases");
            for p in a..b {
                owner[p] = i as u32;
                assert!(
                    partner[p] as usize > i,
                    "pair {p} of {i}: partner not higher"
                );
                if p > a {
                    assert!(partner[p] > partner[p - 1], "partners of {i} not sorted");
                }
                assert_eq!(
                    words[p] & PAIR_OPEN != 0,
                    history_is_open(hist_b[p]),
                    "pair ({i}, {}): its partner word's open bit disagrees with its history",
                    partner[p]
                );
                if history_is_open(hist_b[p]) {
                    open += 1;
                } else {
                    apart += 1;
                    assert_eq!(
                        (force[p], torque[p], heat[p]),
                        (Vec4::ZERO, Vec4::ZERO, [0.0; 2]),
                        "pair ({i}, {}) is not open but its entries are not zero",
                        partner[p]
                    );
                }
            }
        }
        // Every pair with a free partner is gathered once, by that partner, in owner order.
        let mut gathered = vec![0u32; pairs];
        for j in 0..n_free {
            let listed = &ref_pair[ref_start[j] as usize..ref_start[j + 1] as usize];
            for (r, &p) in listed.iter().enumerate() {
                let p = p as usize;
                assert_eq!(partner[p] as usize, j, "listing {r} of {j} names pair {p}");
                gathered[p] += 1;
                if r > 0 {
                    assert!(
                        owner[p] > owner[listed[r - 1] as usize],
                        "listings of {j} not by owner"
                    );
                }
            }
        }
        for p in 0..pairs {
            let expected = u32::from((partner[p] as usize) < n_free);
            assert_eq!(
                gathered[p], expected,
                "pair {p} gathered {} times",
                gathered[p]
            );
        }
        // Entries past the listed pairs are zero.
        for p in pairs..force.len() {
            assert_eq!(
                (force[p], torque[p]),
                (Vec4::ZERO, Vec4::ZERO),
                "entry {p} is stale"
            );
        }
        checked_steps += 1;
    }
    assert_eq!(checked_steps, 6);
    assert!(
        open > 100 && apart > 100,
        "the bed must have both open and listed-but-apart pairs: {open} open, {apart} apart"
    );
    assert!(
        sim.counters().rebuilds > 1,
        "the check must span list rebuilds"
    );
}

#[test]
fn pair_buffers_grow_without_changing_the_run() {
    let scene = common::TinyDrum::new("growth")
        .time(0.01, 0.01, 0.005)
        .scene();
    let ctx = common::gpu();
    let state = common::initial_state(&scene);
    let run = |capacity: Option<u64>| {
        let mut sim = match capacity {
            Some(c) => GpuSimulation::with_pair_capacity(&ctx, &scene, &state, c),
            None => GpuSimulation::new(&ctx, &scene, &state),
        }
        .expect("simulation");
        sim.advance_to(scene.time.total_steps).expect("run");
        (sim.read_state().expect("state"), sim.counters())
    };
    let (roomy, roomy_counters) = run(None);
    let (grown, grown_counters) = run(Some(8));
    assert_eq!(
        roomy_counters.pair_growths, 0,
        "the default room must hold this bed"
    );
    assert!(
        grown_counters.pair_growths >= 1,
        "8 pairs cannot hold the bed"
    );
    assert_eq!(roomy_counters.pairs, grown_counters.pairs);
    assert_eq!(
        roomy.particles.position, grown.particles.position,
        "positions differ"
    );
    assert_eq!(
        roomy.particles.velocity, grown.particles.velocity,
        "velocities differ"
    );
    assert_eq!(roomy.contacts, grown.contacts, "contact histories differ");
}
