// Pass "render_spheres": every particle an impostor quad, shaded as a sphere with correct depth
// (frag_depth), from an orthographic camera. Colours come per particle from the host; a
// two-faced (Janus) particle shows colour_a on the hemisphere around its axis, colour_b on the
// other.

struct CameraUniform {
    view: mat4x4<f32>,         // world -> view (camera looks along -z)
    view_inverse: mat4x4<f32>, // view -> world (rotation only)
    half_extent: vec2<f32>,    // half width and height of the view [m]
    near: f32,                 // depth range in front of the camera [m]
    far: f32,
    light: vec4<f32>,          // light direction in view space (xyz)
}

struct Sphere {
    center: vec3<f32>,         // [m]
    radius: f32,               // [m]
    axis: vec4<f32>,           // world direction of the particle's face axis; w = 1 for Janus
    colour_a: vec4<f32>,       // linear RGB
    colour_b: vec4<f32>,
}

@group(0) @binding(0) var<uniform> camera: CameraUniform;
@group(0) @binding(1) var<storage, read> spheres: array<Sphere>;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) @interpolate(flat) index: u32,
    @location(2) depth: f32,
}

@vertex
fn vs_sphere(@builtin(vertex_index) vertex: u32, @builtin(instance_index) index: u32) -> VertexOut {
    let corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let s = spheres[index];
    let c = camera.view * vec4<f32>(s.center, 1.0);
    let uv = corners[vertex];
    let p = c.xy + uv * s.radius;
    var out: VertexOut;
    let depth = -c.z;
    out.clip = vec4<f32>(p / camera.half_extent, clamp((depth - camera.near) / (camera.far - camera.near), 0.0, 1.0), 1.0);
    out.uv = uv;
    out.index = index;
    out.depth = depth;
    return out;
}

struct FragmentOut {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_sphere(in: VertexOut) -> FragmentOut {
    let r2 = dot(in.uv, in.uv);
    if (r2 > 1.0) {
        discard;
    }
    let s = spheres[in.index];
    let w = sqrt(1.0 - r2);
    let normal_view = vec3<f32>(in.uv, w);
    let normal_world = (camera.view_inverse * vec4<f32>(normal_view, 0.0)).xyz;
    var base = s.colour_a.rgb;
    if (s.axis.w > 0.5 && dot(normal_world, s.axis.xyz) < 0.0) {
        base = s.colour_b.rgb;
    }
    let l = normalize(camera.light.xyz);
    let diffuse = max(dot(normal_view, l), 0.0);
    let h = normalize(l + vec3<f32>(0.0, 0.0, 1.0));
    let specular = pow(max(dot(normal_view, h), 0.0), 40.0) * 0.25;
    var out: FragmentOut;
    out.colour = vec4<f32>(base * (0.35 + 0.65 * diffuse) + vec3<f32>(specular), 1.0);
    out.depth = clamp((in.depth - s.radius * w - camera.near) / (camera.far - camera.near), 0.0, 1.0);
    return out;
}
