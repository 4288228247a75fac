#version 450
// api_layered_test: the colour tells the fragment's gl_Layer, gl_PrimitiveID / 2
// (the rectangle's two triangles give one value) and rectangle.
layout(location = 0) flat in int v_rect;
layout(location = 0) out vec4 o_color;
void main() {
  o_color = vec4(float(gl_Layer) / 8.0, float(gl_PrimitiveID / 2) / 8.0, float(v_rect) / 8.0, 1.0);
}
