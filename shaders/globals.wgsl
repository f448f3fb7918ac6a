// Per-frame values shared by every pipeline; mirrors `render::gpu_types::Globals`.
struct Globals {
    clip_from_world: mat4x4<f32>,
    // xyz: camera position in world coordinates; w: 1 when the target is not sRGB and the
    // shader must gamma-encode its output itself (GL adapters, where sRGB views are unavailable).
    camera_position: vec4<f32>,
    // xyz: unit direction from the scene towards the key light; w: ambient level.
    light_direction: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

// The colour written to the target: linear, or sRGB-encoded when the target cannot do it.
fn output_color(linear: vec4<f32>) -> vec4<f32> {
    if (globals.camera_position.w < 0.5) {
        return linear;
    }
    let c = max(linear.rgb, vec3<f32>(0.0));
    let lower = c * 12.92;
    let higher = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return vec4<f32>(select(higher, lower, c <= vec3<f32>(0.0031308)), linear.a);
}
