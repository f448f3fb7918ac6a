// Instanced, lit triangle meshes (shaders/mesh.wgsl's vertex stage).
uniform mat4 clip_from_world;

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
// Per instance: world_from_model (columns), its inverse transpose for normals, colour, glow.
layout(location = 2) in vec4 world_from_model_0;
layout(location = 3) in vec4 world_from_model_1;
layout(location = 4) in vec4 world_from_model_2;
layout(location = 5) in vec4 world_from_model_3;
layout(location = 6) in vec4 normal_from_model_0;
layout(location = 7) in vec4 normal_from_model_1;
layout(location = 8) in vec4 normal_from_model_2;
layout(location = 9) in vec4 color;
layout(location = 10) in vec4 glow;

out vec3 world_position;
out vec3 world_normal;
out vec4 v_color;
out vec4 v_glow;

void main() {
    mat4 world_from_model = mat4(world_from_model_0, world_from_model_1, world_from_model_2, world_from_model_3);
    mat3 normal_from_model = mat3(normal_from_model_0.xyz, normal_from_model_1.xyz, normal_from_model_2.xyz);
    vec4 world = world_from_model * vec4(position, 1.0);
    gl_Position = depth_to_gl(clip_from_world * world);
    world_position = world.xyz;
    world_normal = normal_from_model * normal;
    v_color = color;
    v_glow = glow;
}
