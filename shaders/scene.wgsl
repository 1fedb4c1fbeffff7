// The robot: every part's vertices are turned about the spin axis (+z) by the angle of the body
// they ride on (springs blend two bodies along their length; Kapton beams bend to ride on the
// ring's teeth), then lit by key, fill and rim lights plus a sky/ground ambient.

struct Material {
    color: vec4<f32>,   // linear base colour
    params: vec4<f32>,  // x metallic, y roughness
}

struct Part {
    tint: vec4<f32>,    // rgb overlay colour, a = how much of it
    info: vec4<f32>,    // x start body, y end body, z axial offset (mm, exploded view), w visible
}

struct Globals {
    clip_from_world: mat4x4<f32>,
    eye: vec4<f32>,
    angles: vec4<f32>,      // base, coil rotor, shaft, wings (rad)
    ratchet: vec4<f32>,     // r_hill, r_valley, teeth, steep share
    beam: vec4<f32>,        // r_shaft, beam length, lean (rad), pivot share 1 − γ
    beam_count: vec4<f32>,  // x: number of beams
    beam_deflection: array<vec4<f32>, 25>, // each beam's link turn from rest (rad), four a slot
    key_light: vec4<f32>,   // xyz direction towards the light, w intensity
    fill_light: vec4<f32>,
    rim_light: vec4<f32>,
    sky: vec4<f32>,         // ambient from above (−z), w intensity
    ground: vec4<f32>,      // ambient from below (+z)
    materials: array<Material, 8>,
    parts: array<Part, 24>,
}

@group(0) @binding(0) var<uniform> g: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) part: u32,
    @location(3) material: u32,
    @location(4) deform: vec4<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) @interpolate(flat) material: u32,
    @location(3) @interpolate(flat) part: u32,
}

const TAU: f32 = 6.283185307179586;

fn body_angle(i: f32) -> f32 {
    let k = i32(round(i));
    return g.angles[clamp(k, 0, 3)];
}

fn rotate_z(p: vec2<f32>, a: f32) -> vec2<f32> {
    let c = cos(a);
    let s = sin(a);
    return vec2<f32>(c * p.x - s * p.y, s * p.x + c * p.y);
}

// The deflection (rad) of the Kapton beam rooted at `root_angle` on the shaft: its
// pseudo-rigid-body link's turn about its pivot, from the frame's table (beam i at i·2π/n).
fn beam_turn(root_angle: f32) -> f32 {
    let n = max(g.beam_count.x, 1.0);
    let i = u32(round(root_angle / TAU * n)) % u32(n);
    return g.beam_deflection[i / 4u][i % 4u];
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let part = g.parts[min(v.part, 23u)];
    var p = v.position;
    var n = v.normal;
    if v.deform.y > 0.5 && v.deform.w > g.beam.w {
        // A ratchet beam as its pseudo-rigid-body model (as the contact ratchet simulates it):
        // straight from the root (s = 0) to the pivot at s = 1 − γ, the link beyond it turned
        // about the pivot by the beam's deflection, so the tip is where its ball collider is.
        let root_angle = v.deform.z;
        let dir = vec2<f32>(cos(root_angle + g.beam.z), sin(root_angle + g.beam.z));
        let pivot = g.beam.x * vec2<f32>(cos(root_angle), sin(root_angle)) + g.beam.w * g.beam.y * dir;
        let turn = beam_turn(root_angle);
        p = vec3<f32>(pivot + rotate_z(p.xy - pivot, turn), p.z);
        n = vec3<f32>(rotate_z(n.xy, turn), n.z);
    }
    let a = mix(body_angle(part.info.x), body_angle(part.info.y), v.deform.x);
    p = vec3<f32>(rotate_z(p.xy, a), p.z + part.info.z);
    n = vec3<f32>(rotate_z(n.xy, a), n.z);
    var out: VertexOut;
    out.clip = g.clip_from_world * vec4<f32>(p, 1.0);
    if part.info.w < 0.5 {
        // Hidden part: put it behind the near plane so it is clipped.
        out.clip = vec4<f32>(0.0, 0.0, -1.0, 1.0);
    }
    out.world = p;
    out.normal = n;
    out.material = v.material;
    out.part = v.part;
    return out;
}

fn light(n: vec3<f32>, v: vec3<f32>, l: vec4<f32>, diffuse: vec3<f32>, f0: vec3<f32>, shininess: f32) -> vec3<f32> {
    let dir = normalize(l.xyz);
    let ndl = max(dot(n, dir), 0.0);
    let h = normalize(dir + v);
    let spec = pow(max(dot(n, h), 0.0), shininess) * (shininess + 8.0) / 25.0;
    return l.w * ndl * (diffuse + f0 * spec);
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let m = g.materials[min(in.material, 7u)];
    let part = g.parts[min(in.part, 23u)];
    let v = normalize(g.eye.xyz - in.world);
    var n = normalize(in.normal);
    // Thin plates are seen from both sides: light the side that faces the camera.
    if dot(n, v) < 0.0 {
        n = -n;
    }
    let base = mix(m.color.rgb, part.tint.rgb, part.tint.a);
    let metallic = m.params.x * (1.0 - part.tint.a);
    let roughness = clamp(m.params.y, 0.05, 1.0);
    let shininess = 2.0 / (roughness * roughness * roughness * roughness) + 2.0;
    let diffuse = base * (1.0 - metallic);
    let f0 = mix(vec3<f32>(0.04), base, metallic);

    var c = light(n, v, g.key_light, diffuse, f0, shininess);
    c += light(n, v, g.fill_light, diffuse, f0, shininess);
    c += light(n, v, g.rim_light, diffuse, f0, shininess);
    // Hemisphere ambient: up is −z.
    let up = -n.z * 0.5 + 0.5;
    let ambient = mix(g.ground.rgb * g.ground.w, g.sky.rgb * g.sky.w, up);
    c += ambient * diffuse;
    // Metals reflect the sky/ground gradient along the mirror direction.
    let r = reflect(-v, n);
    let env = mix(g.ground.rgb * g.ground.w, g.sky.rgb * g.sky.w, -r.z * 0.5 + 0.5);
    c += env * f0 * (1.0 - 0.6 * roughness);
    // Exponential shoulder: bright speculars on flat plates roll off instead of clipping.
    let mapped = vec3<f32>(1.0) - exp(-1.4 * c);
    return vec4<f32>(mapped, 1.0);
}
