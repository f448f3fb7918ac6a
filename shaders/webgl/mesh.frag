// shaders/mesh.wgsl's fragment stage: a headlight plus a key light, Lambert diffuse and Blinn
// specular.
in vec3 world_position;
in vec3 world_normal;
in vec4 v_color;
in vec4 v_glow;

out vec4 frag_color;

void main() {
    vec3 n = normalize(world_normal);
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 to_camera = normalize(camera_position.xyz - world_position);
    vec3 key = normalize(light_direction.xyz);
    float ambient = light_direction.w;
    float head_diffuse = max(dot(n, to_camera), 0.0);
    float key_diffuse = max(dot(n, key), 0.0);
    vec3 half_vector = normalize(key + to_camera);
    float specular = pow(max(dot(n, half_vector), 0.0), 48.0) * 0.35 + pow(head_diffuse, 64.0) * 0.15;
    vec3 lit = v_color.rgb * (ambient + 0.45 * head_diffuse + 0.4 * key_diffuse) + vec3(specular);
    frag_color = output_color(vec4(lit + v_glow.rgb, v_color.a));
}
