// A full-screen vertical gradient drawn before the robot (no vertex buffer: one big triangle).

struct Background {
    top: vec4<f32>,
    bottom: vec4<f32>,
}

@group(0) @binding(0) var<uniform> bg: Background;

struct Out {
    @builtin(position) clip: vec4<f32>,
    @location(0) v: f32,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> Out {
    let x = f32((i << 1u) & 2u);
    let y = f32(i & 2u);
    var out: Out;
    out.clip = vec4<f32>(x * 2.0 - 1.0, y * 2.0 - 1.0, 1.0, 1.0);
    out.v = y;
    return out;
}

@fragment
fn fs_main(in: Out) -> @location(0) vec4<f32> {
    // in.v is 0 at the bottom edge and 1 at the top edge.
    return mix(bg.bottom, bg.top, clamp(in.v, 0.0, 1.0));
}
