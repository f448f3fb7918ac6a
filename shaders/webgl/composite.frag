// The picture is an sRGB texture (sampling gives linear values); the canvas is not sRGB, so
// the colour is encoded here, as egui's own colours are.
uniform sampler2D picture;

in vec2 uv;

out vec4 frag_color;

void main() {
    frag_color = output_color(texture(picture, uv));
}
