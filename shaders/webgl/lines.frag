// shaders/lines.wgsl's fragment stage.
in vec4 v_color;

out vec4 frag_color;

void main() {
    frag_color = output_color(v_color);
}
