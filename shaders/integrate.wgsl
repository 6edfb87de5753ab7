// Pass "integrate": each free particle adds to its owned pairs' sum the shares of the pairs it
// is partner of, by owner id (deterministic), then takes a leapfrog step of translation, rotation and orientation.
// Wall particles are placed on the rotating container instead.

// Kelvin collected in a temperature's small term before it joins the large one: increments
// down to 1e-7 K survive, and a fold rounds by at most 1.5e-5 K per kelvin of change.
const TEMPERATURE_FOLD: f32 = 1.0;

fn quat_mul(a: vec4<f32>, b: vec4<f32>) -> vec4<f32> {
    // (x, y, z, w) storage, w the scalar part.
    return vec4<f32>(
        a.w * b.xyz + b.w * a.xyz + cross(a.xyz, b.xyz),
        a.w * b.w - dot(a.xyz, b.xyz),
    );
}

// One explicit step of eq. 2.34 of a temperature held as (large part, small part), with heat
// flow `q` [W] into a particle of inverse heat capacity `inverse_c` [K/J].
fn advance_temperature(t: vec2<f32>, q: f32, inverse_c: f32) -> vec2<f32> {
    var base = t.x;
    var delta = t.y + params.dt * q * inverse_c;
    if (abs(delta) > TEMPERATURE_FOLD) {
        base = base + delta;
        delta = 0.0;
    }
    return vec2<f32>(base, delta);
}

// A particle's new voxel and (offset, radius), in the buffers and in their mirrors.
fn place(i: u32, voxel: vec3<i32>, offset_radius: vec4<f32>) {
    pos[i] = offset_radius;
    pos_cell[i] = vec4<i32>(voxel, 0);
    let texel = mirror_texel(i);
    textureStore(pos_mirror, texel, offset_radius);
    textureStore(pos_cell_mirror, texel, vec4<i32>(voxel, 0));
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn integrate(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_total) {
        return;
    }
    if (i >= params.n_free) {
        // Kinematic wall particle: rigid rotation of its reference position, clockwise, by
        // the angle of its replica's container (wall_ref.w).
        let reference = wall_ref[i - params.n_free];
        let r = reference.xyz;
        let replica = u32(reference.w);
        let pose = wall_clock[clock.wall_clock + replica]; // (cos, sin, angular velocity)
        let c = pose.x;
        let s = pose.y;
        let x = vec3<f32>(c * r.x + s * r.y, -s * r.x + c * r.y, r.z);
        // Walls are placed from their angle each step: they keep the absolute coordinate's
        // spacing (there is no slow motion of theirs to accumulate).
        let parts = split_position(x - params.grid_origin);
        place(i, parts.voxel + replica_shift(replica), vec4<f32>(parts.offset, pos[i].w));
        vel[i] = vec4<f32>(pose.z * x.y, -pose.z * x.x, 0.0, 0.0);
        omega[i] = vec4<f32>(0.0, 0.0, -pose.z, 0.0);
        return;
    }
    // The owned pairs' sum (contact_forces), then the shares of the pairs that list i as
    // partner, in owner order: the same order every run.
    let own_f = own_effect[3u * i];
    let own_t = own_effect[3u * i + 1u];
    var force = own_f.xyz;
    var torque = own_t.xyz;
    var contacts = own_t.w;
    var deepest = own_f.w;
    var heat = vec2<f32>(0.0); // (sum Q, sum Hc)
    var companion_heat = 0.0;  // sum Q of the companion field
    if (MODEL_HEAT) {
        heat = own_effect[3u * i + 2u].xy;
    }
    if (MODEL_COMPANION) {
        companion_heat = own_effect[3u * i + 2u].w;
    }
    for (var r = ref_start[i]; r < ref_start[i + 1u]; r = r + 1u) {
        let p = ref_pair[r];
        // Most listed pairs are apart, and their entries hold zeros (contact_forces): one load
        // of the partner word instead of three or four (integrate 22-34 % faster on lavapipe;
        // adding the zeros changed nothing but the sign of a zero).
        if (pair_partner[p] < PAIR_OPEN) {
            continue;
        }
        let f = pair_force[p];
        force = force - f.xyz;
        torque = torque + pair_torque[p].xyz;
        deepest = max(deepest, f.w);
        if (MODEL_HEAT) {
            let h = pair_heat[p];
            heat = heat + vec2<f32>(-h.x, h.y);
        }
        if (MODEL_COMPANION) {
            companion_heat = companion_heat - pair_heat_companion[p];
        }
    }
    if (MODEL_PLANES) {
        // The planar walls' effect (plane_contacts.wgsl), after the pairs, as on the CPU.
        let f = plane_effect[3u * i];
        let t = plane_effect[3u * i + 1u];
        force = force + f.xyz;
        deepest = max(deepest, f.w);
        torque = torque + t.xyz;
        contacts = contacts + t.w;
        if (MODEL_HEAT) {
            heat = heat + plane_effect[3u * i + 2u].xy;
        }
        if (MODEL_COMPANION) {
            companion_heat = companion_heat + plane_effect[3u * i + 2u].z;
        }
    }
    var thermal_ratio = 0.0;
    if (MODEL_HEAT) {
        // Eq. 2.34, explicit: dT_i = dt sum_j Q_ij / (rho_i c_i V_i). Near 300 K an f32
        // resolves 3e-5 K, more than a step's increment, so increments collect in a small
        // second term folded into the first once it passes TEMPERATURE_FOLD.
        let th = temp[i];
        temp[i] = vec4<f32>(advance_temperature(th.xy, heat.x, th.z), th.z, 0.0);
        thermal_ratio = params.dt * heat.y * th.z;
        if (MODEL_COMPANION) {
            temp_companion[i] = advance_temperature(temp_companion[i], companion_heat, th.z);
        }
    }
    // The batch's last step leaves its totals for the statistics (reduce.wgsl);
    // contact_forces rewrites the sums. Only then: each store is a loop over the lanes.
    if (clock.statistics == 1u) {
        own_effect[3u * i].w = deepest;
        own_effect[3u * i + 1u].w = contacts;
        if (MODEL_HEAT) {
            own_effect[3u * i + 2u].z = thermal_ratio;
        }
    }
    let v = vel[i];
    let w = omega[i];
    let dt = params.dt;
    let v_new = v.xyz + (force * v.w + params.gravity) * dt;   // eq. 2.1
    let w_new = w.xyz + torque * w.w * dt;                     // eq. 2.2 (isotropic sphere)
    let here = pos[i];
    let moved = displace(pos_cell[i].xyz, here.xyz, v_new * dt);
    place(i, moved.voxel, vec4<f32>(moved.offset, here.w));
    vel[i] = vec4<f32>(v_new, v.w);
    omega[i] = vec4<f32>(w_new, w.w);
    // Orientation: exact rotation by |w| dt about w (space frame), q' = dq * q, then renormalised
    // (replaces eq. 2.42, whose signs the text lost). Only scenes that read orientations
    // (MODEL_ORIENTATION) advance them: the contact laws of spheres do not depend on them.
    let angle = length(w_new) * dt;
    if (MODEL_ORIENTATION && angle > 0.0) {
        let axis = w_new / length(w_new);
        let dq = vec4<f32>(axis * sin(0.5 * angle), cos(0.5 * angle));
        quat[i] = normalize(quat_mul(dq, quat[i]));
    }
}
