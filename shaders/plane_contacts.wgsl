// Pass "plane_contacts" (scenes with [[wall]] only): each free particle against each planar
// wall, after contact_forces and before integrate. A wall is a sphere of infinite radius and
// mass (laws/plane.rs): the laws of contact.wgsl with R* = R, the overlap R less the distance
// to the wall's nearest point (its face, or a rectangle's rim), the normal towards that point
// and the lever R - overlap (the wall does not deform). Histories are kept per
// (wall, particle), wall-major; the walls' effects are summed in wall order into plane_effect
// (force + deepest overlap, torque + contacts, heat), which integrate adds to the slots' sums.

struct PlaneGeometry {
    overlap: f32,
    normal: vec3<f32>,   // from the particle into the wall
    touches: bool,       // in front of the wall
}

// The twin of `plane_contact` in laws/plane.rs; `rel` = x - p, the rectangle's half sides
// along `axis` and normal x axis (half_u < 0: an infinite plane).
fn plane_contact(rel: vec3<f32>, n: vec3<f32>, axis: vec3<f32>, half_u: f32, half_v: f32, radius: f32) -> PlaneGeometry {
    let distance = dot(rel, n);
    // From the nearest point of the wall to the centre: the face, or the rectangle's rim.
    var offset = distance * n;
    if (half_u >= 0.0) {
        let v = cross(n, axis);
        let su = dot(rel, axis);
        let sv = dot(rel, v);
        if (abs(su) > half_u || abs(sv) > half_v) {
            offset = rel - clamp(su, -half_u, half_u) * axis - clamp(sv, -half_v, half_v) * v;
        }
    }
    let gap = max(length(offset), 1e-30);
    return PlaneGeometry(radius - gap, -offset / gap, distance > 0.0);
}

// Rodrigues' rotation of v by angle a about the unit axis k.
fn rotate(v: vec3<f32>, k: vec3<f32>, a: f32) -> vec3<f32> {
    let c = cos(a);
    return v * c + cross(k, v) * sin(a) + k * dot(k, v) * (1.0 - c);
}

// Where a wall is at time t (`Plane::pose` in scene/mod.rs): its displacement from time 0,
// normal, rectangle axis, and (turning walls) its point less the turn's centre.
struct PlanePose {
    displacement: vec3<f32>,
    normal: vec3<f32>,
    axis: vec3<f32>,
    lever: vec3<f32>,
}

fn plane_pose(plane: Plane, t: f32) -> PlanePose {
    let start = plane.velocity.w;
    let tau = clamp(t, start, plane.motion.x) - start;
    if (plane.spin.w != 0.0) {
        let a = plane.spin.w * tau;
        let k = plane.spin.xyz;
        let lever = rotate(plane.lever.xyz, k, a);
        return PlanePose(lever - plane.lever.xyz, rotate(plane.normal.xyz, k, a), rotate(plane.axis.xyz, k, a), lever);
    }
    return PlanePose(plane.velocity.xyz * tau, plane.normal.xyz, plane.axis.xyz, vec3<f32>(0.0));
}

// The wall's surface velocity at time t at a point `from_centre` from a turning wall's centre
// (`Plane::surface_velocity`).
fn plane_surface_velocity(plane: Plane, t: f32, from_centre: vec3<f32>) -> vec3<f32> {
    if (!(t > plane.velocity.w && t <= plane.motion.x)) {
        return vec3<f32>(0.0);
    }
    if (plane.spin.w != 0.0) {
        return cross(plane.spin.xyz * plane.spin.w, from_centre);
    }
    return plane.velocity.xyz;
}

fn load_plane_history(slot: u32) -> PackedHistory {
    var c = vec2<f32>(0.0);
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
fn clear_plane_contact(slot: u32, hb: vec4<u32>) {
    if (!history_is_open(hb)) {
        return;
    }
    if (MODEL_HEAT) {
        atomicAdd(&contact_times[min(firstLeadingBit(max(history_age(hb), 1u)), CONTACT_TIME_BINS - 1u)], 1u);
    }
    store_plane_history(slot, PackedHistory(vec4<f32>(0.0), vec4<u32>(0u), vec2<f32>(0.0)));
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
    var companion_heat = 0.0;
    var deepest = 0.0;
    var count = 0.0;
    for (var k = 0u; k < N_PLANES; k = k + 1u) {
        let plane = planes[k];
        let slot = k * params.n_free + i;
        let pose = plane_pose(plane, t);
        // x_i - p(t), through the voxels as a pair's separation.
        let rel = -separation(ci, pi.xyz, plane.voxel.xyz, plane.offset.xyz + pose.displacement);
        let g = plane_contact(rel, pose.normal, pose.axis, plane.normal.w, plane.axis.w, pi.w);
        let hb = plane_hist_b[slot];
        let held = MODEL_ADHESION && history_holds_neck(hb);
        if (!g.touches || (!in_contact(g.overlap) && !held)) {
            clear_plane_contact(slot, hb);
            continue;
        }
        let lever = pi.w - g.overlap;
        let u = vi + cross(wi, lever * g.normal)
            - plane_surface_velocity(plane, t, pose.lever + rel + g.normal * lever);
        let geo = ContactGeometry(g.normal, g.overlap, pi.w, u);
        let packed = load_plane_history(slot);
        var history = unpack_history(packed);
        var face_i = bi;
        if (MODEL_JANUS) {
            let face_b_i = body_faces[bi];
            history.faces = contact_faces(
                history_is_open(packed.b),
                history.faces,
                touching_face(face_b_i != 0u, face_axis(quat[i]), g.normal),
                0u,
            );
            face_i = face_of(bi, face_b_i, history.faces.x);
        }
        let pair = plane_pairs[face_i * N_PLANES + k];
        let result = contact_force(geo, pair, history, params.dt);
        if (!result.out.open) {
            clear_plane_contact(slot, packed.b); // an adhesive neck that broke
            continue;
        }
        store_plane_history(slot, pack_history(result.history, history_age(packed.b) + 1u));
        force = force + result.out.force;
        torque = torque + lever * result.out.torque_per_lever;
        count = count + 1.0;
        deepest = max(deepest, g.overlap);
        if (MODEL_HEAT && plane.offset.w >= 0.0) {
            // Eq. 2.33 against a wall held at its temperature.
            let hc = contact_conductance(pair, result.out.contact_radius);
            let ti = temp[i];
            heat = heat + vec2<f32>(hc * ((plane.offset.w - ti.x) - ti.y), hc);
            if (MODEL_COMPANION) {
                let ci = temp_companion[i];
                companion_heat = companion_heat
                    + (params.companion_factor * hc) * ((plane.offset.w - ci.x) - ci.y);
            }
        }
    }
    plane_effect[3u * i] = vec4<f32>(force, deepest);
    plane_effect[3u * i + 1u] = vec4<f32>(torque, count);
    plane_effect[3u * i + 2u] = vec4<f32>(heat, companion_heat, 0.0);
}
