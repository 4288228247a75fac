#version 450
// api_viewport_test: red = the fragment's gl_ViewportIndex + 1, green = the
// index the pre-rasterization stage wrote + 1 (as 8-bit UNORM codes).
layout(location = 0) flat in int v_index;
layout(location = 0) out vec4 o_color;
void main() {
  o_color = vec4(float(gl_ViewportIndex + 1) / 255.0, float(v_index + 1) / 255.0, 0.0, 1.0);
}
