// Copies the view's resolved picture onto the canvas (render::webgl::Compositor): one triangle
// covering the viewport egui set for the view, no vertex buffer.
out vec2 uv;

void main() {
    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    uv = corner;
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
