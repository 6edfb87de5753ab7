// Pass "contact_forces": each free particle evaluates the contacts it owns (listed neighbours
// with a higher id, walls included; they follow the lower ids in its sorted list) and writes
// each contact's effect into both particles' slots: its own, and the partner's slot that lists
// it. Every slot is written by exactly one thread, so `integrate` can sum a particle's slots in
// a fixed order without float atomics.

// A pair not in contact this step: zero effect in both slots; a contact that has just ended
// is dropped (counted, if with a wall, in the duration histogram) and starts afresh if it
// re-forms. Slots of pairs that were not open already hold zeros and are not written again:
// most listed pairs are apart, and their writes were most of the pass's memory traffic.
fn clear_contact(slot: u32, hb: vec4<f32>) {
    if (!history_is_open(hb)) {
        // Not open last step either: its slots already hold zeros (a rebuild clears them all).
        return;
    }
    let other = partner[slot];
    slot_force[slot] = vec4<f32>(0.0);
    slot_torque[slot] = vec4<f32>(0.0);
    slot_force[other] = vec4<f32>(0.0);
    slot_torque[other] = vec4<f32>(0.0);
    if (MODEL_HEAT) {
        slot_heat[slot] = vec2<f32>(0.0);
        slot_heat[other] = vec2<f32>(0.0);
    }
    if (MODEL_HEAT && nbr[slot] >= params.n_free) {
        // Wall contact durations, in steps, binned by powers of two.
        atomicAdd(&contact_times[min(firstLeadingBit(max(u32(history_age(hb)), 1u)), 31u)], 1u);
    }
    store_history(slot, PackedHistory(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0)));
}

// The packed history of a slot; its third part exists only in adhesive scenes.
fn load_history(slot: u32) -> PackedHistory {
    var c = vec4<f32>(0.0);
    if (MODEL_ADHESION) {
        c = hist_c[slot];
    }
    return PackedHistory(hist_a[slot], hist_b[slot], c);
}

fn store_history(slot: u32, p: PackedHistory) {
    hist_a[slot] = p.a;
    hist_b[slot] = p.b;
    if (MODEL_ADHESION) {
        hist_c[slot] = p.c;
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn contact_forces(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_free) {
        return;
    }
    let pi = pos[i];
    let ci = pos_cell[i].xyz;
    let vi = vel[i].xyz;
    let wi = omega[i].xyz;
    let bi = body[i];
    let count = nbr_count[i];
    // First pass: geometry of every owned neighbour; pairs out of contact get zero slots (and a
    // cleared history) right away, the touching ones are queued. On SIMD hardware the law then
    // runs as many times as the busiest lane has contacts, not neighbours.
    var touching: array<u32, MAX_NEIGHBORS>;
    var n_touching = 0u;
    for (var s = nbr_first_owned[i]; s < count; s = s + 1u) {
        let slot = slot_index(i, s);
        let j = nbr[slot];
        let pj = pos[j];
        let sep = pair_separation(ci, pi.xyz, pi.w, pos_cell[j].xyz, pj.xyz, pj.w);
        // Touching, or an adhesive contact whose neck may still hold at negative overlap.
        var queue = in_contact(sep.overlap);
        if (!queue) {
            let hb = hist_b[slot];
            queue = MODEL_ADHESION && history_holds_neck(hb);
            if (!queue) {
                clear_contact(slot, hb);
            }
        }
        if (queue) {
            touching[n_touching] = slot;
            n_touching = n_touching + 1u;
        }
    }
    for (var k = 0u; k < n_touching; k = k + 1u) {
        let slot = touching[k];
        let j = nbr[slot];
        let other = partner[slot];
        let pj = pos[j];
        let sep = pair_separation(ci, pi.xyz, pi.w, pos_cell[j].xyz, pj.xyz, pj.w);
        let overlap = sep.overlap;
        let n = normalize(sep.d);
        let lever_i = pi.w - 0.5 * overlap;
        let lever_j = pj.w - 0.5 * overlap;
        let u_i = vi + cross(wi, lever_i * n);
        let u_j = vel[j].xyz + cross(omega[j].xyz, -lever_j * n);
        let geo = ContactGeometry(n, overlap, pi.w * pj.w / (pi.w + pj.w), u_i - u_j);
        let packed = load_history(slot);
        var history = unpack_history(packed);
        let bj = body[j];
        var face_i = bi;
        var face_j = bj;
        if (MODEL_JANUS) {
            let face_b_i = body_faces[bi];
            let face_b_j = body_faces[bj];
            history.faces = contact_faces(
                history_is_open(packed.b),
                history.faces,
                touching_face(face_b_i != 0u, face_axis(quat[i]), n),
                touching_face(face_b_j != 0u, face_axis(quat[j]), -n),
            );
            face_i = face_of(bi, face_b_i, history.faces.x);
            face_j = face_of(bj, face_b_j, history.faces.y);
        }
        let pair = pairs[pair_index(face_i, face_j)];
        let result = contact_force(geo, pair, history, params.dt);
        if (!result.out.open) {
            clear_contact(slot, packed.b); // an adhesive neck that broke
            continue;
        }
        let h = result.history;
        if (!is_finite_vec(result.out.force) || !is_finite_vec(h.tangential.force)) {
            // Reported by the host with the pair and its history; the largest flag is the
            // smallest slot, so the report is the same however threads interleave.
            atomicMax(&flags[1], 0xffffffffu - slot);
        }
        store_history(slot, pack_history(h, history_age(packed.b) + 1.0));
        // w: the overlap (statistics) and, in the owner's torque slot, 1 per open contact.
        let tpl = result.out.torque_per_lever;
        slot_force[slot] = vec4<f32>(result.out.force, overlap);
        slot_torque[slot] = vec4<f32>(lever_i * tpl, 1.0);
        slot_force[other] = vec4<f32>(-result.out.force, overlap);
        slot_torque[other] = vec4<f32>(lever_j * tpl, 0.0);
        if (MODEL_HEAT) {
            // Eq. 2.33: Q_ij = Hc (T_j - T_i), Hc = 2 k_s a, a from the contact law in force.
            let hc = contact_conductance(pair, result.out.contact_radius);
            let ti = temp[i];
            let tj = temp[j];
            let q = hc * ((tj.x - ti.x) + (tj.y - ti.y));
            slot_heat[slot] = vec2<f32>(q, hc);
            slot_heat[other] = vec2<f32>(-q, hc);
        }
    }
}
