// The law probe: evaluates `contact_force` (shaders/laws/contact.wgsl) on a list of contact
// states, one per thread, so that tests can hold every branch of the WGSL laws to their Rust
// twins (tests/law_probe.rs). Composed after the prelude, common.wgsl and the law files.

struct ProbeCase {
    normal_overlap: vec4<f32>,     // unit normal i -> j, overlap [m]
    velocity_r_star: vec4<f32>,    // relative surface velocity [m/s], R* [m]
    hist_a: vec4<f32>,             // packed history (shaders/laws/history.wgsl)
    hist_b: vec4<u32>,
    hist_c: vec4<f32>,             // xy: the packed c
    dt: vec4<f32>,                 // x: time step [s]
    pair: PairParams,
}

struct ProbeResult {
    force_radius: vec4<f32>,       // force on i [N], contact radius [m]
    torque_open: vec4<f32>,        // n x F_t [N], 1 when open
    hist_a: vec4<f32>,             // the new packed history (age + 1)
    hist_b: vec4<u32>,
    hist_c: vec4<f32>,             // xy: the packed c
    heat: vec4<f32>,               // x: contact conductance Hc [W/K] when open
}

@group(0) @binding(0) var<storage, read> cases: array<ProbeCase>;
@group(0) @binding(1) var<storage, read_write> results: array<ProbeResult>;
// Declared for common.wgsl's helpers; the probe does not read it.
@group(0) @binding(2) var<uniform> params: StepParams;

@compute @workgroup_size(WORKGROUP_SIZE)
fn law_probe(@builtin(global_invocation_id) gid: vec3<u32>) {
    let k = gid.x;
    if (k >= arrayLength(&cases)) {
        return;
    }
    let c = cases[k];
    let geo = ContactGeometry(c.normal_overlap.xyz, c.normal_overlap.w, c.velocity_r_star.w, c.velocity_r_star.xyz);
    let packed = PackedHistory(c.hist_a, c.hist_b, c.hist_c.xy);
    let r = contact_force(geo, c.pair, unpack_history(packed), c.dt.x);
    let next = pack_history(r.history, history_age(packed.b) + 1u);
    var heat = 0.0;
    if (r.out.open) {
        heat = contact_conductance(c.pair, r.out.contact_radius);
    }
    results[k] = ProbeResult(
        vec4<f32>(r.out.force, r.out.contact_radius),
        vec4<f32>(r.out.torque_per_lever, select(0.0, 1.0, r.out.open)),
        next.a,
        next.b,
        vec4<f32>(next.c, 0.0, 0.0),
        vec4<f32>(heat, 0.0, 0.0, 0.0),
    );
}
