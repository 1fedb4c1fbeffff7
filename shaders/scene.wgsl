// The robot: every part's vertices are turned about the spin axis (+z) by the angle of the body
// they ride on (springs blend two bodies along their length; Kapton beams bend to ride on the
// ring's teeth), then lit by key, fill and rim lights plus a sky/ground ambient. The key light
// casts shadows: `vs_shadow` draws the same deformed parts into a depth map seen from the key
// light (orthographic), and `shade` filters it (percentage-closer: 2×2 taps of a bilinear
// comparison) so shadow edges are soft. The coin uses the last part slot, the height scale the
// one before; both ride on the world. The table is not geometry: `fs_table` finds each pixel's
// point on the plane under the base in a single-sample full-screen pass after the robot's
// multisampled one, shades it (its shadow included), fades it into the background gradient and
// puts the resolved robot over it — a full-screen multisampled plane would cost lavapipe as much
// as the robot again.

struct Material {
    color: vec4<f32>,   // linear base colour
    params: vec4<f32>,  // x metallic, y roughness
}

struct Part {
    tint: vec4<f32>,    // rgb overlay colour, a = how much of it
    info: vec4<f32>,    // x start body, y end body (4: the world), z axial offset (mm: exploded view, free body's height), w visible
}

struct Globals {
    clip_from_world: mat4x4<f32>,
    eye: vec4<f32>,
    angles: vec4<f32>,      // base, coil rotor, shaft, wings (rad)
    ratchet: vec4<f32>,     // r_hill, r_valley, teeth, steep share
    beam: vec4<f32>,        // r_shaft, beam length, lean (rad), clearance
    key_light: vec4<f32>,   // xyz direction towards the light, w intensity
    fill_light: vec4<f32>,
    rim_light: vec4<f32>,
    sky: vec4<f32>,         // ambient from above (−z), w intensity
    ground: vec4<f32>,      // ambient from below (+z)
    light_from_world: mat4x4<f32>, // the key light's orthographic clip space (0–1 depth)
    shadow: vec4<f32>,      // x shadow-map texel (mm), y shadows on (1/0), z table fade start, w fade end (mm from the axis)
    backdrop_top: vec4<f32>,    // the background gradient (linear) at the image's top, w image height (px)
    backdrop_bottom: vec4<f32>, // and at its bottom, w image width (px)
    world_from_clip: mat4x4<f32>,
    table: vec4<f32>,       // x the table's z (mm), y its material
    beam_pose: vec4<f32>,   // x the beams' pivot, a share of their length from the root (1 − γ)
    beam_deflection: array<vec4<f32>, 25>, // each beam's deflection about its pivot (rad), 4 a vec4
    materials: array<Material, 10>,
    parts: array<Part, 24>,
}

@group(0) @binding(0) var<uniform> g: Globals;
@group(0) @binding(1) var shadow_map: texture_depth_2d;
@group(0) @binding(2) var shadow_sampler: sampler_comparison;
// The robot pass's resolved colour (premultiplied by coverage), for the table pass only.
@group(0) @binding(3) var robot_color: texture_2d<f32>;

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

// Body `i`'s angle: 0–3 the robot's bodies, 4 the world (the coin and the height scale, which
// stay on the table when the free body rises and turns).
fn body_angle(i: f32) -> f32 {
    let k = i32(round(i));
    if k > 3 {
        return 0.0;
    }
    return g.angles[clamp(k, 0, 3)];
}

fn rotate_z(p: vec2<f32>, a: f32) -> vec2<f32> {
    let c = cos(a);
    let s = sin(a);
    return vec2<f32>(c * p.x - s * p.y, s * p.x + c * p.y);
}

// Beam `i`'s deflection about its pivot, rad.
fn beam_deflection(i: u32) -> f32 {
    let k = min(i, 99u);
    return g.beam_deflection[k / 4u][k % 4u];
}

struct Posed {
    p: vec3<f32>,
    n: vec3<f32>,
    visible: bool,
}

// A vertex in the world: beam bending, then the body's turn, then the exploded view's offset.
fn pose(v: VertexIn) -> Posed {
    let part = g.parts[min(v.part, 23u)];
    var p = v.position;
    var n = v.normal;
    if v.deform.y > 0.5 && v.deform.w > g.beam_pose.x {
        // A ratchet beam as a pseudo-rigid body: the link past its pivot turns by the beam's
        // deflection (the simulated one, or one that keeps its tip clear of the teeth).
        let root_angle = v.deform.z;
        let root = g.beam.x * vec2<f32>(cos(root_angle), sin(root_angle));
        let dir = vec2<f32>(cos(root_angle + g.beam.z), sin(root_angle + g.beam.z));
        let pivot = root + dir * (g.beam.y * g.beam_pose.x);
        let swing = beam_deflection(u32(round(v.deform.x)));
        p = vec3<f32>(pivot + rotate_z(p.xy - pivot, swing), p.z);
        n = vec3<f32>(rotate_z(n.xy, swing), n.z);
    }
    // A beam's x is its index, not a blend (its part rides on one body).
    let blend = select(v.deform.x, 0.0, v.deform.y > 0.5);
    let a = mix(body_angle(part.info.x), body_angle(part.info.y), blend);
    p = vec3<f32>(rotate_z(p.xy, a), p.z + part.info.z);
    n = vec3<f32>(rotate_z(n.xy, a), n.z);
    return Posed(p, n, part.info.w > 0.5);
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let posed = pose(v);
    var out: VertexOut;
    out.clip = g.clip_from_world * vec4<f32>(posed.p, 1.0);
    if !posed.visible {
        // Hidden part: put it behind the near plane so it is clipped.
        out.clip = vec4<f32>(0.0, 0.0, -1.0, 1.0);
    }
    out.world = posed.p;
    out.normal = posed.n;
    out.material = v.material;
    out.part = v.part;
    return out;
}

// The shadow pass: the same parts seen from the key light.
@vertex
fn vs_shadow(v: VertexIn) -> @builtin(position) vec4<f32> {
    let posed = pose(v);
    if !posed.visible {
        return vec4<f32>(0.0, 0.0, -1.0, 1.0);
    }
    return g.light_from_world * vec4<f32>(posed.p, 1.0);
}

// How much of the key light reaches world point `p` with normal `n` (1 lit, 0 in shadow).
fn key_visibility(p: vec3<f32>, n: vec3<f32>) -> f32 {
    if g.shadow.y < 0.5 {
        return 1.0;
    }
    // Normal offset: move the lookup a texel and a half off the surface against acne.
    let q = g.light_from_world * vec4<f32>(p + n * (1.5 * g.shadow.x), 1.0);
    let uv = vec2<f32>(q.x * 0.5 + 0.5, 0.5 - q.y * 0.5);
    if any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) {
        return 1.0;
    }
    let depth = min(q.z, 1.0);
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map));
    // Four bilinear comparisons a texel and a half apart: each is a 2×2 percentage-closer
    // filter, together a 4×4-texel footprint with a smooth ramp across it.
    var lit = 0.0;
    for (var i = 0; i < 2; i++) {
        for (var j = 0; j < 2; j++) {
            let o = (vec2<f32>(f32(i), f32(j)) - 0.5) * (1.5 * texel);
            lit += textureSampleCompareLevel(shadow_map, shadow_sampler, uv + o, depth);
        }
    }
    return lit * 0.25;
}

fn light(n: vec3<f32>, v: vec3<f32>, l: vec4<f32>, diffuse: vec3<f32>, f0: vec3<f32>, shininess: f32) -> vec3<f32> {
    let dir = normalize(l.xyz);
    let ndl = max(dot(n, dir), 0.0);
    let h = normalize(dir + v);
    let spec = pow(max(dot(n, h), 0.0), shininess) * (shininess + 8.0) / 25.0;
    return l.w * ndl * (diffuse + f0 * spec);
}

// The lit, tone-mapped colour of a surface point `world` of material `material` with normal
// `normal` (flipped to face the camera), under the part tint `tint`.
fn shade(world: vec3<f32>, normal: vec3<f32>, material: u32, tint: vec4<f32>) -> vec3<f32> {
    let m = g.materials[min(material, 9u)];
    let v = normalize(g.eye.xyz - world);
    var n = normalize(normal);
    // Thin plates are seen from both sides: light the side that faces the camera.
    if dot(n, v) < 0.0 {
        n = -n;
    }
    let base = mix(m.color.rgb, tint.rgb, tint.a);
    let metallic = m.params.x * (1.0 - tint.a);
    let roughness = clamp(m.params.y, 0.05, 1.0);
    let shininess = 2.0 / (roughness * roughness * roughness * roughness) + 2.0;
    let diffuse = base * (1.0 - metallic);
    let f0 = mix(vec3<f32>(0.04), base, metallic);

    // Surfaces turned away from the key light get none of it: no lookup.
    var seen = 0.0;
    if dot(n, g.key_light.xyz) > 0.0 {
        seen = key_visibility(world, n);
    }
    var c = seen * light(n, v, g.key_light, diffuse, f0, shininess);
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
    return vec3<f32>(1.0) - exp(-1.4 * c);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let part = g.parts[min(in.part, 23u)];
    return vec4<f32>(shade(in.world, in.normal, in.material, part.tint), 1.0);
}

// One triangle that covers the screen.
@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let x = f32(i32(i & 1u) * 4 - 1);
    let y = f32(i32(i >> 1u) * 4 - 1);
    return vec4<f32>(x, y, 0.0, 1.0);
}

// The table under the robot and the background beyond it, with the robot composited over.
@fragment
fn fs_table(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let robot = textureLoad(robot_color, vec2<i32>(frag.xy), 0);
    let size = vec2<f32>(g.backdrop_bottom.w, g.backdrop_top.w);
    let u = clamp(frag.y / max(size.y - 1.0, 1.0), 0.0, 1.0);
    var c = mix(g.backdrop_top.rgb, g.backdrop_bottom.rgb, u);
    if robot.a < 1.0 {
        // The pixel's ray: from the near to the far plane, to where it meets the table.
        let ndc = vec2<f32>(frag.x / size.x * 2.0 - 1.0, 1.0 - frag.y / size.y * 2.0);
        let near = g.world_from_clip * vec4<f32>(ndc, 0.0, 1.0);
        let far = g.world_from_clip * vec4<f32>(ndc, 1.0, 1.0);
        let a = near.xyz / near.w;
        let b = far.xyz / far.w;
        let s = (g.table.x - a.z) / (b.z - a.z);
        if s > 0.0 && s < 1.0 {
            let p = mix(a, b, s);
            let fade = 1.0 - smoothstep(g.shadow.z, g.shadow.w, length(p.xy));
            if fade > 0.0 {
                let table = shade(p, vec3<f32>(0.0, 0.0, -1.0), u32(g.table.y), vec4<f32>(0.0));
                c = mix(c, table, fade);
            }
        }
    }
    return vec4<f32>(robot.rgb + c * (1.0 - robot.a), 1.0);
}
