// Pass "contact_forces": each free particle evaluates the pairs it owns (its neighbours with
// a higher id, walls included, sorted by id), sums their effect on itself into own_effect, and
// leaves each contact's effect in the pair's entry for the partner to gather (`integrate`,
// through ref_pair): each pair is evaluated once and every entry is written by exactly one
// thread, so sums run in a fixed order without float atomics.

// A contact that has just ended: its entries and history are zeroed and its partner word
// marked apart (PAIR_OPEN clear); counted, if with a wall, in the duration histogram. It starts
// afresh if it re-forms. Pairs that were apart already hold zeros: they are skipped on their
// partner word, with no history load or store — most listed pairs are apart, and every load or
// store per pair counts (on lavapipe each is a loop over the SIMD lanes).
fn clear_contact(p: u32, j: u32, hb: vec4<u32>) {
    pair_partner[p] = j;
    pair_force[p] = vec4<f32>(0.0);
    pair_torque[p] = vec4<f32>(0.0);
    if (MODEL_HEAT) {
        pair_heat[p] = vec2<f32>(0.0);
    }
    if (MODEL_COMPANION) {
        pair_heat_companion[p] = 0.0;
    }
    if (MODEL_HEAT && j >= params.n_free) {
        // Wall contact durations, in steps, binned by powers of two, per replica (the wall's).
        let replica = u32(wall_ref[j - params.n_free].w);
        let bin = min(firstLeadingBit(max(history_age(hb), 1u)), CONTACT_TIME_BINS - 1u);
        atomicAdd(&contact_times[CONTACT_TIME_BINS * replica + bin], 1u);
    }
    store_history(p, PackedHistory(vec4<f32>(0.0), vec4<u32>(0u), vec2<f32>(0.0)));
}

// Entry k of the pair table, from its mirror (src/gpu/mirrors.rs: two texels of words, in
// the field order of PairParams): gathers, where a storage load is a loop over the lanes.
fn load_pair(k: u32) -> PairParams {
    let t = 2u * k; // even, so both texels share a row
    let at = vec2<i32>(i32(t & (MIRROR_WIDTH - 1u)), i32(t >> MIRROR_SHIFT));
    let a = textureLoad(pair_table, at, 0);
    let b = textureLoad(pair_table, at + vec2<i32>(1, 0), 0);
    return PairParams(
        bitcast<f32>(a.x), bitcast<f32>(a.y), bitcast<f32>(a.z), bitcast<f32>(a.w),
        b.x, bitcast<f32>(b.y), bitcast<f32>(b.z), bitcast<f32>(b.w),
    );
}

// The packed history of a pair whose `b` part is loaded; its third part exists only in
// adhesive scenes.
fn load_history(p: u32, b: vec4<u32>) -> PackedHistory {
    var c = vec2<f32>(0.0);
    if (MODEL_ADHESION) {
        c = hist_c[p];
    }
    return PackedHistory(hist_a[p], b, c);
}

fn store_history(p: u32, h: PackedHistory) {
    hist_a[p] = h.a;
    hist_b[p] = h.b;
    if (MODEL_ADHESION) {
        hist_c[p] = h.c;
    }
}

// The owner's running sum over its pairs.
struct OwnSum {
    force: vec3<f32>,
    deepest: f32,
    torque: vec3<f32>,
    contacts: f32,
    heat: vec2<f32>,   // (sum Q, sum Hc)
    companion_heat: f32, // sum Q of the companion field
}

// What the walk loads once per owner particle.
struct Owner {
    id: u32,
    body: u32,
    pos: vec4<f32>,    // position, radius
    vel: vec3<f32>,
    omega: vec3<f32>,
}

// Pairs a particle's walk takes in turn (32 bits of `marked` in contact_forces).
const LAW_CHUNK: u32 = 32u;

// One owned pair as the walk finds it: its index, partner word and partner, the partner's
// position and radius, and the separation.
struct ListedPair {
    index: u32,
    word: u32,
    partner: u32,
    pos: vec4<f32>,
    sep: PairSeparation,
}

// Owned pair p of the particle at voxel `ci` and (offset, radius) `pi`. The partner's position
// from the mirrors: a texel fetch is a vector gather on lavapipe, a storage load a loop over
// the lanes (contact_forces 13-30 % faster on Mesa 22.3, 3-5 % on Mesa 25).
fn listed_pair(p: u32, ci: vec3<i32>, pi: vec4<f32>) -> ListedPair {
    let word = pair_partner[p];
    let j = partner_id(word);
    let texel = mirror_texel(j);
    let pj = textureLoad(pos_mirror, texel, 0);
    let cj = textureLoad(pos_cell_mirror, texel, 0).xyz;
    return ListedPair(p, word, j, pj, pair_separation(ci, pi.xyz, pi.w, cj, pj.xyz, pj.w));
}

// Evaluates an owned pair of `owner` whose history's `b` part is `hb`: its history advanced,
// the partner's share left in the pair's entries, the owner's added to `sum`.
fn evaluate_pair(owner: Owner, listed: ListedPair, hb: vec4<u32>, sum: OwnSum) -> OwnSum {
    var out = sum;
    let i = owner.id;
    let p = listed.index;
    let j = listed.partner;
    let word = listed.word;
    let pi = owner.pos;
    let pj = listed.pos;
    let overlap = listed.sep.overlap;
    let n = normalize(listed.sep.d);
    let lever_i = pi.w - 0.5 * overlap;
    let lever_j = pj.w - 0.5 * overlap;
    let u_i = owner.vel + cross(owner.omega, lever_i * n);
    let u_j = vel[j].xyz + cross(omega[j].xyz, -lever_j * n);
    let geo = ContactGeometry(n, overlap, pi.w * pj.w / (pi.w + pj.w), u_i - u_j);
    let packed = load_history(p, hb);
    var history = unpack_history(packed);
    let bj = body[j];
    let bi = owner.body;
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
    let pair = load_pair(pair_index(face_i, face_j));
    let result = contact_force(geo, pair, history, params.dt);
    if (!result.out.open) {
        if (word >= PAIR_OPEN) {
            clear_contact(p, j, hb); // an adhesive neck that broke
        }
        return out;
    }
    let h = result.history;
    if (!is_finite_vec(result.out.force) || !is_finite_vec(h.tangential.force)) {
        // Reported by the host with the pair and its history; the largest flag is the
        // smallest pair, so the report is the same however threads interleave.
        atomicMax(&flags[1], 0xffffffffu - p);
    }
    store_history(p, pack_history(h, history_age(packed.b) + 1u));
    if (word < PAIR_OPEN) {
        pair_partner[p] = j | PAIR_OPEN; // a contact that has just formed
    }
    let tpl = result.out.torque_per_lever;
    // The partner's share: the opposite force, its own lever's torque, the opposite heat flow.
    pair_force[p] = vec4<f32>(result.out.force, overlap);
    pair_torque[p] = vec4<f32>(lever_j * tpl, 0.0);
    out.force = out.force + result.out.force;
    out.torque = out.torque + lever_i * tpl;
    out.contacts = out.contacts + 1.0;
    out.deepest = max(out.deepest, overlap);
    if (MODEL_HEAT) {
        // Eq. 2.33: Q_ij = Hc (T_j - T_i), Hc = 2 k_s a, a from the contact law in force.
        let hc = contact_conductance(pair, result.out.contact_radius);
        let ti = temp[i];
        let tj = temp[j];
        let q = hc * ((tj.x - ti.x) + (tj.y - ti.y));
        pair_heat[p] = vec2<f32>(q, hc);
        out.heat = out.heat + vec2<f32>(q, hc);
        if (MODEL_COMPANION) {
            // The companion field: every conductivity times its factor (Hc linear in k).
            let ci = temp_companion[i];
            let cj = temp_companion[j];
            let qc = (params.companion_factor * hc) * ((cj.x - ci.x) + (cj.y - ci.y));
            pair_heat_companion[p] = qc;
            out.companion_heat = out.companion_heat + qc;
        }
    }
    return out;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn contact_forces(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_free) {
        return;
    }
    // The owner's position and voxel from the mirrors too (a gather, not a loop over lanes).
    let here = mirror_texel(i);
    let owner = Owner(i, body[i], textureLoad(pos_mirror, here, 0), vel[i].xyz, omega[i].xyz);
    let pi = owner.pos;
    let ci = textureLoad(pos_cell_mirror, here, 0).xyz;
    let end = pair_start[i + 1u];
    // Pairs in owner order, so the sums run in the same order every run, in chunks of
    // LAW_CHUNK: first every pair's separation, marking the ones the law must see (touching,
    // or an adhesive neck that may hold apart) and clearing contacts that ended; then the law
    // over the marked ones only. gallivm runs a branch whose lanes are all off, masked, so in
    // one walk the law ran for every listed pair any of the 8 lanes had; now for as many as the
    // lane with the most marked pairs (d40adhesion 23 % faster on lavapipe, results the same).
    var sum = OwnSum(vec3<f32>(0.0), 0.0, vec3<f32>(0.0), 0.0, vec2<f32>(0.0), 0.0);
    for (var first = pair_start[i]; first < end; first = first + LAW_CHUNK) {
        let last = min(first + LAW_CHUNK, end);
        var marked = 0u; // bit k: pair first + k
        for (var p = first; p < last; p = p + 1u) {
            let listed = listed_pair(p, ci, pi);
            if (in_contact(listed.sep.overlap)) {
                marked = marked | (1u << (p - first));
            } else if (listed.word >= PAIR_OPEN) {
                // Apart after it was open: an adhesive neck may still hold at negative overlap.
                let hb = hist_b[p];
                if (MODEL_ADHESION && history_holds_neck(hb)) {
                    marked = marked | (1u << (p - first));
                } else {
                    clear_contact(p, listed.partner, hb);
                }
            }
        }
        while (marked != 0u) {
            let p = first + firstTrailingBit(marked);
            marked = marked & (marked - 1u);
            sum = evaluate_pair(owner, listed_pair(p, ci, pi), hist_b[p], sum);
        }
    }
    own_effect[3u * i] = vec4<f32>(sum.force, sum.deepest);
    own_effect[3u * i + 1u] = vec4<f32>(sum.torque, sum.contacts);
    if (MODEL_HEAT) {
        own_effect[3u * i + 2u] = vec4<f32>(sum.heat, 0.0, sum.companion_heat);
    }
}
