// Per-frame values shared by every pipeline; mirrors `render::gpu_types::Globals`.
struct Globals {
    clip_from_world: mat4x4<f32>,
    // xyz: camera position in world coordinates; w unused.
    camera_position: vec4<f32>,
    // xyz: unit direction from the scene towards the key light; w: ambient level.
    light_direction: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;
