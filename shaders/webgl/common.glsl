// The WebGL2 fallback's shaders (GLSL ES 3.00): the same drawing as `shaders/*.wgsl`, value for
// value, for `render::webgl`. `#version 300 es` and the precision line are prepended there.
// Depth: the camera's matrix maps depth to [0, w] (wgpu's convention); every vertex shader maps
// it to GL's [-w, w] (`depth_to_gl`), so near and far clip at the same places on both backends.

vec4 depth_to_gl(vec4 clip) {
    return vec4(clip.xy, 2.0 * clip.z - clip.w, clip.w);
}

// Mirrors `Globals` in shaders/globals.wgsl: xyz camera position, w = 1 when the shader must
// sRGB-encode its output (the scene's target is SRGB8_ALPHA8, which encodes by itself and
// blends in linear light as WebGPU does: w = 0 there; the compositor sets 1); xyz key light,
// w ambient level.
uniform vec4 camera_position;
uniform vec4 light_direction;

vec4 output_color(vec4 linear_color) {
    if (camera_position.w < 0.5) {
        return linear_color;
    }
    vec3 c = max(linear_color.rgb, vec3(0.0));
    vec3 lower = c * 12.92;
    vec3 higher = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
    return vec4(mix(higher, lower, vec3(lessThanEqual(c, vec3(0.0031308)))), linear_color.a);
}
