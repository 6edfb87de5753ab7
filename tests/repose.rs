//! The free-surface fit behind the static and dynamic angles of repose recovers the slope of
//! synthetic heaps and tumbler beds of known angle within 0.5°, passing over grains in flight.

use glam::DVec3;
use kiln::analysis::repose::{dynamic_angle, free_surface};
use kiln::state::Particles;

const R: f64 = 0.001;

/// Uniform numbers in [0, 1) (SplitMix64), so the beds are the same on every machine.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A dense bed: hexagonal rows 2R apart, each row shifted at random (no lattice aliasing with
/// the fit's columns), jittered by 0.05 R, kept where `keep(x, y)`, plus `flying` grains
/// well above the surface.
fn bed(
    x: (f64, f64),
    y: (f64, f64),
    keep: impl Fn(f64, f64) -> bool,
    flying: &[(f64, f64)],
    seed: u64,
) -> Particles {
    let mut rng = Rng(seed);
    let mut p = Particles::default();
    let row = 3f64.sqrt() * R;
    let rows = ((y.1 - y.0) / row) as i64;
    for j in 0..rows {
        let shift = rng.next() * 2.0 * R;
        let yy = y.0 + R + j as f64 * row;
        let mut xx = x.0 + R + shift;
        while xx < x.1 - R {
            let (px, py) = (
                xx + 0.05 * R * (rng.next() - 0.5),
                yy + 0.05 * R * (rng.next() - 0.5),
            );
            if keep(px, py) {
                p.position.push(DVec3::new(px, py, 0.0));
            }
            xx += 2.0 * R;
        }
    }
    for &(fx, fy) in flying {
        p.position.push(DVec3::new(fx, fy, 0.0));
    }
    let n = p.position.len();
    p.n_free = n;
    p.radius = vec![R; n];
    p.body = vec![0; n];
    p.velocity = vec![DVec3::ZERO; n];
    p.omega = vec![DVec3::ZERO; n];
    p.orientation = vec![glam::DQuat::IDENTITY; n];
    p
}

#[test]
fn a_synthetic_heap_gives_its_angle() {
    // A hopper heap 50 d wide falling towards the orifice at +x, as in Fig. 33.
    for (k, degrees) in [12.0f64, 19.0, 24.0, 35.0].into_iter().enumerate() {
        let slope = -degrees.to_radians().tan();
        let top = 0.06;
        let surface = |x: f64| top + slope * x;
        let flyers = [(0.03, surface(0.03) + 0.01), (0.07, surface(0.07) + 0.02)];
        let p = bed(
            (0.0, 0.1),
            (0.0, 0.07),
            |x, y| y < surface(x),
            &flyers,
            k as u64 + 1,
        );
        // Fit range: clear of the wall (5 d) and of the heap's toe.
        let fit = free_surface(&p, 2.0 * R, (0.01, 0.09)).expect("a surface");
        assert!(
            (fit.angle_deg + degrees).abs() < 0.5,
            "heap of {degrees} deg fitted at {:.3} deg",
            fit.angle_deg
        );
        assert!(fit.line.r_squared > 0.95, "{:?}", fit.line);
    }
}

#[test]
fn a_synthetic_tumbler_bed_gives_its_dynamic_angle() {
    // Half-filled drums 50 d across, beds tilted up to the left (a drum turning clockwise),
    // with grains in flight above the bed, and a clump of aids stuck together to the drum's
    // wall above it (as adhesive aids coat a drum's upper wall).
    let diameter = 0.1;
    for (k, degrees) in [20.0f64, 34.0, 49.0].into_iter().enumerate() {
        let t = degrees.to_radians();
        let normal = (t.sin(), t.cos()); // upward normal of a line rising to the left
        let below = |x: f64, y: f64| x * normal.0 + y * normal.1 < 0.0;
        let inside = |x: f64, y: f64| (x * x + y * y).sqrt() < diameter / 2.0 - R;
        let wall = diameter / 2.0 - 1.5 * R;
        let mut flyers = vec![(0.0, 0.02), (-0.01, 0.03)];
        for x in [-0.024, -0.021, -0.018, -0.015, -0.012] {
            let top = (wall * wall - x * x).sqrt();
            flyers.extend([(x, top), (x, top - 2.0 * R), (x, top - 4.0 * R)]);
        }
        let p = bed(
            (-diameter / 2.0, diameter / 2.0),
            (-diameter / 2.0, diameter / 2.0),
            |x, y| inside(x, y) && below(x, y),
            &flyers,
            10 + k as u64,
        );
        let fit = dynamic_angle(&p, diameter, 2.0 * R).expect("a surface");
        assert!(
            (fit.angle_deg.abs() - degrees).abs() < 0.5,
            "bed at {degrees} deg fitted at {:.3} deg over {:?}",
            fit.angle_deg,
            fit.range
        );
    }
}

#[test]
fn a_heap_with_a_flat_top_gives_the_angle_of_its_slope() {
    // A cohesive bed that stopped flowing: flat at 0.05 m up to x = 0.04, then falling at a
    // known angle to a layer of grains on the floor, as in the hopper's heap.png.
    // (Steeper and shorter slopes leave fewer columns: at 44° over 19 columns the grains'
    // roughness moves the fit by about 0.6°.)
    for (k, degrees) in [20.0f64, 24.0, 30.0, 38.0].into_iter().enumerate() {
        let slope = degrees.to_radians().tan();
        let surface = |x: f64| (0.05 - slope * (x - 0.04)).clamp(0.004, 0.05);
        // And a discharged pile in the catch basin below the floor, which is not the heap.
        let mut others = vec![(0.02, 0.07)];
        for x in [0.05, 0.06, 0.07, 0.08] {
            others.extend((0..6).map(|j| (x, -0.1 + 2.0 * R * j as f64)));
        }
        let p = bed(
            (0.0, 0.12),
            (0.0, 0.06),
            |x, y| y < surface(x),
            &others,
            k as u64 + 11,
        );
        let fit =
            kiln::analysis::repose::heap_slope(&p, 2.0 * R, (0.01, 0.11), 0.0).expect("a slope");
        assert!(
            (fit.angle_deg + degrees).abs() < 0.5,
            "heap of {degrees} deg fitted at {:.3} deg over {:?}",
            fit.angle_deg,
            fit.range
        );
        // The range kept lies on the slope: off the plateau and off the floor's layer.
        let (a, b) = fit.range;
        let foot = 0.04 + (0.05 - 0.004) / slope;
        assert!(
            a > 0.04 && b < foot,
            "{:?} against the slope 0.04..{foot}",
            fit.range
        );
        // A line through plateau and slope together (of the bed alone) is not the heap's angle.
        let heap_only = bed(
            (0.0, 0.12),
            (0.0, 0.06),
            |x, y| y < surface(x),
            &[],
            k as u64 + 11,
        );
        let naive = free_surface(&heap_only, 2.0 * R, (0.01, 0.11)).unwrap();
        assert!(
            (naive.angle_deg + degrees).abs() > 3.0,
            "{}",
            naive.angle_deg
        );
    }
}

#[test]
fn a_heap_standing_with_a_vertical_face_has_no_slope_but_a_steep_face() {
    // A cohesive bed that stopped with a cliff at x = 0.06 (as aids D left it in heap.png).
    let p = bed((0.0, 0.12), (0.0, 0.05), |x, _| x < 0.06, &[], 31);
    let range = (0.01, 0.11);
    assert!(kiln::analysis::repose::heap_slope(&p, 2.0 * R, range, 0.0).is_none());
    let face = kiln::analysis::repose::steepest_face(&p, 2.0 * R, range, 0.0).unwrap();
    assert!(face > 80.0, "face {face} deg");
}
