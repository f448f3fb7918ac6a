// The view's picture copied onto the screen by the app's paint callback (render::blit): one
// triangle over the callback's viewport, the picture sampled bilinearly (it may be smaller
// than the viewport while the view moves on a software renderer), no blending. The globals
// prepended to every shader file are not used here.

struct BlitOut {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> BlitOut {
    // (-1, -1), (3, -1), (-1, 3): one triangle that covers the viewport.
    let xy = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u)) * 2.0 - 1.0;
    var out: BlitOut;
    out.clip_position = vec4<f32>(xy, 0.0, 1.0);
    out.uv = vec2<f32>(0.5 * (xy.x + 1.0), 0.5 * (1.0 - xy.y));
    return out;
}

@group(0) @binding(0) var picture: texture_2d<f32>;
@group(0) @binding(1) var picture_sampler: sampler;

@fragment
fn fs_main(in: BlitOut) -> @location(0) vec4<f32> {
    return vec4<f32>(textureSample(picture, picture_sampler, in.uv).rgb, 1.0);
}
