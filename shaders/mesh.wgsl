// Instanced, lit triangle meshes: the arm, joint housings, arrows, frames, ellipsoids.
// Lighting: a headlight (from the camera) plus a key light, Lambert diffuse and Blinn specular.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // Per instance: world_from_model (columns), its inverse transpose for normals, colour, glow.
    @location(2) world_from_model_0: vec4<f32>,
    @location(3) world_from_model_1: vec4<f32>,
    @location(4) world_from_model_2: vec4<f32>,
    @location(5) world_from_model_3: vec4<f32>,
    @location(6) normal_from_model_0: vec4<f32>,
    @location(7) normal_from_model_1: vec4<f32>,
    @location(8) normal_from_model_2: vec4<f32>,
    @location(9) color: vec4<f32>,
    @location(10) glow: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) world_position: vec3<f32>,
    @location(1) world_normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) glow: vec4<f32>,
};

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    let world_from_model = mat4x4<f32>(
        in.world_from_model_0, in.world_from_model_1, in.world_from_model_2, in.world_from_model_3);
    let normal_from_model = mat3x3<f32>(
        in.normal_from_model_0.xyz, in.normal_from_model_1.xyz, in.normal_from_model_2.xyz);
    let world_position = world_from_model * vec4<f32>(in.position, 1.0);
    var out: VertexOut;
    out.clip_position = globals.clip_from_world * world_position;
    out.world_position = world_position.xyz;
    out.world_normal = normal_from_model * in.normal;
    out.color = in.color;
    out.glow = in.glow;
    return out;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    var n = normalize(in.world_normal);
    if (!front) {
        n = -n;
    }
    let to_camera = normalize(globals.camera_position.xyz - in.world_position);
    let key = normalize(globals.light_direction.xyz);
    let ambient = globals.light_direction.w;
    let head_diffuse = max(dot(n, to_camera), 0.0);
    let key_diffuse = max(dot(n, key), 0.0);
    let half_vector = normalize(key + to_camera);
    let specular = pow(max(dot(n, half_vector), 0.0), 48.0) * 0.35 + pow(head_diffuse, 64.0) * 0.15;
    let lit = in.color.rgb * (ambient + 0.45 * head_diffuse + 0.4 * key_diffuse) + vec3<f32>(specular);
    return output_color(vec4<f32>(lit + in.glow.rgb, in.color.a));
}
