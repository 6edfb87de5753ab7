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
    if (hb.x == 0.0 && hb.w == 0.0) {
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
        atomicAdd(&contact_times[min(firstLeadingBit(max(u32(hb.z), 1u)), 31u)], 1u);
    }
    hist_a[slot] = vec4<f32>(0.0);
    hist_b[slot] = vec4<f32>(0.0);
    if (MODEL_ADHESION) {
        hist_c[slot] = vec4<f32>(0.0);
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn contact_forces(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_free) {
        return;
    }
    let pi = pos[i];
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
        let pj = pos[nbr[slot]];
        let d = minimum_image(pj.xyz - pi.xyz);
        // Touching, or an adhesive contact whose neck may still hold at negative overlap.
        var queue = in_contact(pi.w + pj.w - length(d));
        if (!queue) {
            let hb = hist_b[slot];
            queue = MODEL_ADHESION && hb.w > 0.0;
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
        let d = minimum_image(pj.xyz - pi.xyz);
        let dist = length(d);
        let overlap = pi.w + pj.w - dist;
        let n = d / dist;
        let lever_i = pi.w - 0.5 * overlap;
        let lever_j = pj.w - 0.5 * overlap;
        let u_i = vi + cross(wi, lever_i * n);
        let u_j = vel[j].xyz + cross(omega[j].xyz, -lever_j * n);
        let geo = ContactGeometry(n, overlap, pi.w * pj.w / (pi.w + pj.w), u_i - u_j);
        let ha = hist_a[slot];
        let hb = hist_b[slot];
        // hb.y packs the flags: 1 = tangential force increasing, 2 = peeled.
        let bits = u32(hb.y);
        var hc = vec4<f32>(0.0);
        if (MODEL_ADHESION) {
            hc = hist_c[slot];
        }
        let normal_history = NormalHistory(hb.x, hb.w, hc.x, hc.y, hc.z);
        let history = ContactHistory(normal_history, (bits & 2u) != 0u, TangentialState(ha.xyz, ha.w, (bits & 1u) != 0u));
        let pair = pairs[pair_index(bi, body[j])];
        let result = contact_force(geo, pair, history, params.dt);
        if (!result.out.open) {
            clear_contact(slot, hb); // an adhesive neck that broke
            continue;
        }
        let h = result.history;
        if (!is_finite_vec(result.out.force) || !is_finite_vec(h.tangential.force)) {
            // Reported by the host with the pair and its history; the largest flag is the
            // smallest slot, so the report is the same however threads interleave.
            atomicMax(&flags[1], 0xffffffffu - slot);
        }
        hist_a[slot] = vec4<f32>(h.tangential.force, h.tangential.reversal);
        // z: the contact's age in steps (statistics only; exact in f32 up to 2^24 steps).
        let new_bits = select(0u, 1u, h.tangential.increasing) + select(0u, 2u, h.peeled);
        hist_b[slot] = vec4<f32>(h.normal.eta_max, f32(new_bits), hb.z + 1.0, h.normal.contact_radius);
        if (MODEL_ADHESION) {
            hist_c[slot] = vec4<f32>(h.normal.plastic_force, h.normal.plastic_radius, h.normal.yield_radius, 0.0);
        }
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
