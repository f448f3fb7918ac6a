// Unlit coloured line lists: the ground grid (shaders/lines.wgsl).
uniform mat4 clip_from_world;

layout(location = 0) in vec3 position;
layout(location = 1) in vec4 color;

out vec4 v_color;

void main() {
    gl_Position = depth_to_gl(clip_from_world * vec4(position, 1.0));
    v_color = color;
}
