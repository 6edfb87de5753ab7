// A contact's history and its packing into the 40 bytes kept per listed pair.
// Mirror of src/laws/history.rs: same names, same order; see its header for the layout.
// `tests/history_packing.rs` checks that both pack and unpack alike.

// AGE_SHIFT, AGE_LIMIT and the FLAG_* bits of b.y come from the prelude (src/laws/history.rs).

struct ContactHistory {
    normal: NormalHistory,        // largest overlap; adhesive radii and plastic state
    peeled: bool,                 // adhesive contacts: peeling has completed (eq. 2.25)
    tangential: TangentialState,
    faces: vec2<u32>,             // the faces it formed with, owner's then partner's (0 A, 1 B)
}

// ContactHistory::default() in Rust.
fn empty_history() -> ContactHistory {
    return ContactHistory(NormalHistory(0.0, 0.0, 0.0, 0.0, 0.0), false, TangentialState(vec3<f32>(0.0), 0.0, false), vec2<u32>(0u));
}

struct PackedHistory {
    a: vec4<f32>,   // tangential force xyz, reversal T*
    b: vec4<u32>,   // bits of eta_max, flags + age << AGE_SHIFT, bits of contact radius, bits of plastic force
    c: vec2<f32>,   // plastic radius, yield radius (adhesive scenes)
}

fn pack_history(h: ContactHistory, age: u32) -> PackedHistory {
    let t = h.tangential;
    let n = h.normal;
    let flags = select(0u, FLAG_INCREASING, t.increasing) + select(0u, FLAG_PEELED, h.peeled)
        + FLAG_OWNER_FACE_B * h.faces.x + FLAG_PARTNER_FACE_B * h.faces.y;
    return PackedHistory(
        vec4<f32>(t.force, t.reversal),
        vec4<u32>(
            bitcast<u32>(n.eta_max),
            flags | (min(age, AGE_LIMIT) << AGE_SHIFT),
            bitcast<u32>(n.contact_radius),
            bitcast<u32>(n.plastic_force),
        ),
        vec2<f32>(n.plastic_radius, n.yield_radius),
    );
}

fn unpack_history(p: PackedHistory) -> ContactHistory {
    let flags = p.b.y;
    return ContactHistory(
        NormalHistory(bitcast<f32>(p.b.x), bitcast<f32>(p.b.z), bitcast<f32>(p.b.w), p.c.x, p.c.y),
        (flags & FLAG_PEELED) != 0u,
        TangentialState(p.a.xyz, p.a.w, (flags & FLAG_INCREASING) != 0u),
        vec2<u32>(select(0u, 1u, (flags & FLAG_OWNER_FACE_B) != 0u), select(0u, 1u, (flags & FLAG_PARTNER_FACE_B) != 0u)),
    );
}

// Open: it touched (eta_max > 0) or holds an adhesive neck (contact radius > 0). Pairs that
// are not open hold zeros, and so do their force, torque and heat entries.
fn history_is_open(b: vec4<u32>) -> bool {
    return bitcast<f32>(b.x) != 0.0 || bitcast<f32>(b.z) != 0.0;
}

fn history_holds_neck(b: vec4<u32>) -> bool {
    return bitcast<f32>(b.z) > 0.0;
}

fn history_age(b: vec4<u32>) -> u32 {
    return b.y >> AGE_SHIFT;
}
