// Which faces a contact touches (Janus particles). Mirror of src/laws/janus.rs; its header
// gives the rule: an open contact keeps the faces it formed with until it breaks.
// Faces are 0 (A, the hemisphere around the body z axis) and 1 (B).

// The world direction of a particle's face axis: its body z axis turned by the orientation
// quaternion q = (x, y, z, w).
fn face_axis(q: vec4<f32>) -> vec3<f32> {
    let u = q.xyz;
    let v = vec3<f32>(0.0, 0.0, 1.0);
    return v + 2.0 * cross(u, cross(u, v) + q.w * v);
}

// A when the face axis leans towards the contact point (`toward`, from the centre), B
// otherwise; A for a particle with one face.
fn touching_face(janus: bool, axis: vec3<f32>, toward: vec3<f32>) -> u32 {
    return select(0u, select(1u, 0u, dot(axis, toward) >= 0.0), janus);
}

// The pair-table face of a body type on side `face`: its face B (`face_b`, from `body_faces`;
// 0 for a body with one face) or the body type itself.
fn face_of(body: u32, face_b: u32, face: u32) -> u32 {
    return select(body, face_b, face == 1u && face_b != 0u);
}

// The faces (owner's, partner's) of a contact this step: those it formed with while open.
fn contact_faces(open: bool, formed: vec2<u32>, owner: u32, partner: u32) -> vec2<u32> {
    return select(vec2<u32>(owner, partner), formed, open);
}
