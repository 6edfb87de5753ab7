// Passes "reduce_partial" and "reduce_final": the batch statistics of each replica, reduced
// in a fixed order (runs of particles in order, then a fixed tree: deterministic) so the host
// reads back one small struct per replica.
// A replica's particles are visited as a run of that scene alone holds them (its free
// particles, then its walls), so its sums are bit for bit those of the scene run alone.

const REDUCE_THREADS: u32 = 64u;
var<workgroup> scratch: array<Reduced, REDUCE_THREADS>;

fn combine(a: Reduced, b: Reduced) -> Reduced {
    var r: Reduced;
    r.kinetic_translational = a.kinetic_translational + b.kinetic_translational;
    r.kinetic_rotational = a.kinetic_rotational + b.kinetic_rotational;
    r.mass = a.mass + b.mass;
    r.com_x = a.com_x + b.com_x;
    r.com_y = a.com_y + b.com_y;
    r.max_overlap = max(a.max_overlap, b.max_overlap);
    r.max_displacement = max(a.max_displacement, b.max_displacement);
    r.max_speed = max(a.max_speed, b.max_speed);
    r.contacts = a.contacts + b.contacts;
    r.non_finite = a.non_finite + b.non_finite;
    r.first_non_finite = min(a.first_non_finite, b.first_non_finite);
    r.temperature_sum = a.temperature_sum + b.temperature_sum;
    r.heat_content = a.heat_content + b.heat_content;
    r.max_thermal_ratio = max(a.max_thermal_ratio, b.max_thermal_ratio);
    r.companion_temperature_sum = a.companion_temperature_sum + b.companion_temperature_sum;
    return r;
}

fn empty_reduced() -> Reduced {
    return Reduced(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0u, 0u, 0xffffffffu, 0.0, 0.0, 0.0, 0.0);
}

fn tree_reduce(t: u32) {
    for (var stride = REDUCE_THREADS / 2u; stride > 0u; stride = stride / 2u) {
        workgroupBarrier();
        if (t < stride) {
            scratch[t] = combine(scratch[t], scratch[t + stride]);
        }
    }
    workgroupBarrier();
}

// Particle k of replica y's statistics (k < its free + wall count).
fn particle_reduced(y: u32, k: u32) -> Reduced {
    let replica = replicas[y];
    var r = empty_reduced();
    let free = k < replica.free_count;
    let i = select(replica.wall_start + (k - replica.free_count), replica.free_start + k, free);
    let p = pos[i];
    let v = vel[i];
    let w = omega[i];
    let c = pos_cell[i].xyz;
    r.max_displacement = length(minimum_image(relative_position(c, p.xyz) - pos_build[i].xyz));
    r.max_speed = length(v.xyz);
    if (!is_finite_vec(p.xyz) || !is_finite_vec(v.xyz) || !is_finite_vec(w.xyz)) {
        r.non_finite = 1u;
        r.first_non_finite = i;
    }
    if (free) {
        let m = 1.0 / v.w;
        r.kinetic_translational = 0.5 * m * dot(v.xyz, v.xyz);
        r.kinetic_rotational = 0.5 / w.w * dot(w.xyz, w.xyz);
        r.mass = m;
        // In the replica's own frame (its cells shifted back: exact).
        let x = absolute_position(c - replica_shift(y), p.xyz);
        r.com_x = m * x.x;
        r.com_y = m * x.y;
        // The step's totals integrate left in own_effect.
        r.contacts = u32(own_effect[3u * i + 1u].w);
        r.max_overlap = own_effect[3u * i].w;
        if (MODEL_HEAT) {
            let th = temp[i];
            r.temperature_sum = th.x + th.y;
            r.heat_content = (th.x + th.y) / th.z;
            r.max_thermal_ratio = own_effect[3u * i + 2u].z;
        }
        if (MODEL_COMPANION) {
            let tc = temp_companion[i];
            r.companion_temperature_sum = tc.x + tc.y;
        }
    }
    return r;
}

// Invocation (x, y): the x-th run of REDUCE_CHUNK of replica y's particles, combined in order.
// No workgroup memory or barriers: on lavapipe a 256-thread tree per block of particles took
// 4.0 ms per batch of the D40 drum, these runs 0.5-0.7 ms (a barrier switches every 8-lane
// coroutine of the group, a shared word is a loop over lanes). Runs past the replica's
// particles leave empty partials.
@compute @workgroup_size(WORKGROUP_SIZE)
fn reduce_partial(@builtin(global_invocation_id) gid: vec3<u32>) {
    let y = gid.y;
    let per_replica = arrayLength(&partials) / params.n_replicas;
    let run = gid.x;
    if (run >= per_replica) {
        return;
    }
    let replica = replicas[y];
    let count = replica.free_count + replica.wall_count;
    let end = min((run + 1u) * REDUCE_CHUNK, count);
    var r = empty_reduced();
    for (var k = run * REDUCE_CHUNK; k < end; k = k + 1u) {
        r = combine(r, particle_reduced(y, k));
    }
    partials[y * per_replica + run] = r;
}

// Workgroup y: replica y's partials (runs past its particles hold empty partials, which
// combine exactly); 64 threads, not 256: a shallower tree (0.4 -> 0.2 ms on the D40 drum).
@compute @workgroup_size(REDUCE_THREADS)
fn reduce_final(@builtin(local_invocation_id) lid: vec3<u32>, @builtin(workgroup_id) wid: vec3<u32>) {
    let n = arrayLength(&partials) / params.n_replicas;
    let first = wid.y * n;
    var r = empty_reduced();
    // Fixed strided order per thread, then the fixed tree.
    for (var k = lid.x; k < n; k = k + REDUCE_THREADS) {
        r = combine(r, partials[first + k]);
    }
    scratch[lid.x] = r;
    tree_reduce(lid.x);
    if (lid.x == 0u) {
        reduced[wid.y] = scratch[0];
    }
}
