// Pass "plane_contacts" (scenes with [[wall]] only): each free particle against each planar
// wall, after contact_forces and before integrate. A wall is a sphere of infinite radius and
// mass (laws/plane.rs): the laws of contact.wgsl with R* = R, the overlap R - (x - p).n, the
// normal -n and the lever R - overlap (the wall does not deform). Histories are kept per
// (wall, particle), wall-major; the walls' effects are summed in wall order into plane_effect
// (force + deepest overlap, torque + contacts, heat), which integrate adds to the slots' sums.

struct PlaneGeometry {
    overlap: f32,
    normal: vec3<f32>,   // from the particle into the wall
    touches: bool,       // in front of the wall, and on its rectangle
}

// The twin of `plane_contact` in laws/plane.rs; `rel` = x - p.
fn plane_contact(rel: vec3<f32>, plane: Plane, radius: f32) -> PlaneGeometry {
    let n = plane.normal.xyz;
    let distance = dot(rel, n);
    var touches = distance > 0.0;
    if (plane.normal.w >= 0.0) {
        let u = plane.axis.xyz;
        let v = cross(n, u);
        touches = touches && abs(dot(rel, u)) <= plane.normal.w && abs(dot(rel, v)) <= plane.axis.w;
    }
    return PlaneGeometry(radius - distance, -n, touches);
}

// How far the wall has moved by time t (`Plane::displacement` in scene/mod.rs).
fn plane_displacement(plane: Plane, t: f32) -> vec3<f32> {
    let start = plane.velocity.w;
    return plane.velocity.xyz * (clamp(t, start, plane.motion.x) - start);
}

// Its velocity at time t (`Plane::velocity_at`).
fn plane_velocity(plane: Plane, t: f32) -> vec3<f32> {
    if (t > plane.velocity.w && t <= plane.motion.x) {
        return plane.velocity.xyz;
    }
    return vec3<f32>(0.0);
}

fn load_plane_history(slot: u32) -> PackedHistory {
    var c = vec4<f32>(0.0);
    if (MODEL_ADHESION) {
        c = plane_hist_c[slot];
    }
    return PackedHistory(plane_hist_a[slot], plane_hist_b[slot], c);
}

fn store_plane_history(slot: u32, p: PackedHistory) {
    plane_hist_a[slot] = p.a;
    plane_hist_b[slot] = p.b;
    if (MODEL_ADHESION) {
        plane_hist_c[slot] = p.c;
    }
}

// A wall contact that has ended: its duration joins the wall-contact histogram (heated
// scenes, as for wall particles) and its history is cleared.
fn clear_plane_contact(slot: u32, hb: vec4<f32>) {
    if (!history_is_open(hb)) {
        return;
    }
    if (MODEL_HEAT) {
        atomicAdd(&contact_times[min(firstLeadingBit(max(u32(history_age(hb)), 1u)), 31u)], 1u);
    }
    store_plane_history(slot, PackedHistory(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0)));
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn plane_contacts(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_free) {
        return;
    }
    let pi = pos[i];
    let ci = pos_cell[i].xyz;
    let vi = vel[i].xyz;
    let wi = omega[i].xyz;
    let bi = body[i];
    let t = clock.plane_time;
    var force = vec3<f32>(0.0);
    var torque = vec3<f32>(0.0);
    var heat = vec2<f32>(0.0);
    var deepest = 0.0;
    var count = 0.0;
    for (var k = 0u; k < N_PLANES; k = k + 1u) {
        let plane = planes[k];
        let slot = k * params.n_free + i;
        // x_i - p(t), through the voxels as a pair's separation.
        let rel = -separation(ci, pi.xyz, plane.voxel.xyz, plane.offset.xyz + plane_displacement(plane, t));
        let g = plane_contact(rel, plane, pi.w);
        let hb = plane_hist_b[slot];
        let held = MODEL_ADHESION && history_holds_neck(hb);
        if (!g.touches || (!in_contact(g.overlap) && !held)) {
            clear_plane_contact(slot, hb);
            continue;
        }
        let lever = pi.w - g.overlap;
        let u = vi + cross(wi, lever * g.normal) - plane_velocity(plane, t);
        let geo = ContactGeometry(g.normal, g.overlap, pi.w, u);
        let packed = load_plane_history(slot);
        let pair = plane_pairs[bi * N_PLANES + k];
        let result = contact_force(geo, pair, unpack_history(packed), params.dt);
        if (!result.out.open) {
            clear_plane_contact(slot, packed.b); // an adhesive neck that broke
            continue;
        }
        store_plane_history(slot, pack_history(result.history, history_age(packed.b) + 1.0));
        force = force + result.out.force;
        torque = torque + lever * result.out.torque_per_lever;
        count = count + 1.0;
        deepest = max(deepest, g.overlap);
        if (MODEL_HEAT && plane.offset.w >= 0.0) {
            // Eq. 2.33 against a wall held at its temperature.
            let hc = contact_conductance(pair, result.out.contact_radius);
            let ti = temp[i];
            heat = heat + vec2<f32>(hc * ((plane.offset.w - ti.x) - ti.y), hc);
        }
    }
    plane_effect[3u * i] = vec4<f32>(force, deepest);
    plane_effect[3u * i + 1u] = vec4<f32>(torque, count);
    plane_effect[3u * i + 2u] = vec4<f32>(heat, 0.0, 0.0);
}
