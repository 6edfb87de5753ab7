// Tangential contact: Walton & Braun (1986) hysteretic friction, eqs. 2.10-2.13.
// Mirror of src/laws/tangential.rs: same names, same order; see its header for how the
// one-dimensional law is applied to the force vector.

const WALTON_BRAUN_EXPONENT: f32 = 0.333333333;

struct TangentialState {
    force: vec3<f32>,      // tangential force on the owner, world frame [N]
    reversal: f32,         // signed force at the last load reversal, T* [N]
    increasing: bool,      // last increment increased the force (eq. 2.11) or not (2.12)
}

fn project_tangential(force: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let magnitude = length(force);
    let in_plane = force - n * dot(n, force);
    let len = length(in_plane);
    if (len > 0.0) {
        return in_plane * (magnitude / len);
    }
    return vec3<f32>(0.0);
}

fn walton_braun_tangential(state: TangentialState, slip: vec3<f32>, limit: f32, k_t0: f32) -> TangentialState {
    if (limit <= 0.0) {
        return TangentialState(vec3<f32>(0.0), 0.0, true);
    }
    let t = length(state.force);
    let increasing = t == 0.0 || dot(state.force, slip) <= 0.0;
    var reversal = state.reversal;
    if (increasing != state.increasing) {
        reversal = t;
    }
    var ratio: f32;
    if (increasing) {
        ratio = (t - reversal) / (limit - reversal); // eq. 2.11
    } else {
        ratio = (reversal - t) / (limit + reversal); // eq. 2.12
    }
    let k_t = k_t0 * pow(clamp(1.0 - ratio, 0.0, 1.0), WALTON_BRAUN_EXPONENT);
    var force = state.force - slip * k_t; // eq. 2.10
    var now_increasing = increasing;
    if (!increasing && dot(force, state.force) < 0.0) {
        // Unloaded through zero: in the flipped frame the force grows again from -T*.
        reversal = -reversal;
        now_increasing = true;
    }
    let magnitude = length(force);
    if (magnitude > limit) {
        force = force * (limit / magnitude); // Amontons-Coulomb sliding
    }
    return TangentialState(force, reversal, now_increasing);
}
