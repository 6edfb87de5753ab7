//! The invariant `contact_forces` relies on to skip pairs that stay apart: a listed pair whose
//! history is empty (not open) holds zeros in its force, torque and heat slots and in its
//! partner's, so that `integrate` can sum every slot without asking which are live; and an
//! open contact's partner slot holds the opposite force.

mod common;

use glam::Vec4;
use kiln::gpu::{Buffer, GpuSimulation};
use kiln::laws::history::history_is_open;

#[test]
fn slots_of_pairs_that_are_not_open_hold_zeros() {
    let scene = common::scene(&format!(
        r#"
name = "slots"
{bead}yield_stress = 1.0e6
conductivity = 1.0
heat_capacity = 800.0
[[species]]
name = "bead"
material = "bead"
radius = 0.001
[container]
kind = "tumbler"
shape = "circle"
diameter_d = 10
length_d = 3
rpm = 60
[fill]
level = 0.4
[heat]
wall_temperature = 400.0
initial_temperature = 300.0
[time]
dt = 1.0e-5
settle = 0.01
duration = 0.03
stats_interval = 0.005
"#,
        bead = common::SOFT_BEAD
    ));
    let ctx = common::gpu();
    let state = common::initial_state(&scene);
    let mut sim = GpuSimulation::new(&ctx, &scene, &state).expect("simulation");
    let (mut open, mut apart, mut checked_steps) = (0usize, 0usize, 0);
    // Check after several batches, across list rebuilds, while the bed settles and tumbles.
    for k in 1..=6 {
        sim.advance_to(k * scene.time.total_steps / 6).expect("run");
        let u32s =
            |b: Buffer| -> Vec<u32> { bytemuck::cast_slice(&sim.download(b).unwrap()).to_vec() };
        let vec4s =
            |b: Buffer| -> Vec<Vec4> { bytemuck::cast_slice(&sim.download(b).unwrap()).to_vec() };
        let (nbr, count, partner) = (
            u32s(Buffer::Nbr),
            u32s(Buffer::NbrCount),
            u32s(Buffer::Partner),
        );
        let (hist_b, force, torque) = (
            vec4s(Buffer::HistB),
            vec4s(Buffer::SlotForce),
            vec4s(Buffer::SlotTorque),
        );
        let heat: Vec<[f32; 2]> =
            bytemuck::cast_slice(&sim.download(Buffer::SlotHeat).unwrap()).to_vec();
        let n_free = state.particles.n_free;
        let slots = force.len();
        let mut live = vec![false; slots];
        for (i, &listed) in count.iter().enumerate().take(n_free) {
            for s in 0..listed as usize {
                let slot = s * n_free + i;
                let j = nbr[slot] as usize;
                if j < i {
                    continue; // owned by j
                }
                let other = partner[slot] as usize;
                if history_is_open(hist_b[slot].to_array()) {
                    open += 1;
                    live[slot] = true;
                    live[other] = true;
                    if j < n_free {
                        assert_eq!(
                            force[other].truncate(),
                            -force[slot].truncate(),
                            "pair ({i}, {j}): partner slot"
                        );
                    }
                } else {
                    apart += 1;
                    // A wall partner has no lists: its partner slot is the spare sink slot.
                    let slots_of_pair = if j < n_free {
                        vec![slot, other]
                    } else {
                        vec![slot]
                    };
                    for at in slots_of_pair {
                        assert_eq!(
                            (force[at], torque[at], heat[at]),
                            (Vec4::ZERO, Vec4::ZERO, [0.0; 2]),
                            "pair ({i}, {j}) is not open but slot {at} is not zero"
                        );
                    }
                }
            }
        }
        // Every slot that no open contact owns (unlisted slots) is zero; the last one is the
        // sink for wall contacts' partner writes, which nothing reads.
        let spare = slots - 1;
        for slot in (0..spare).filter(|&s| !live[s]) {
            assert_eq!(
                (force[slot], torque[slot], heat[slot]),
                (Vec4::ZERO, Vec4::ZERO, [0.0; 2]),
                "slot {slot} holds a stale contact"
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
