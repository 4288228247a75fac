#version 450
#extension GL_EXT_multiview : require
// api_multiview_test: a colour from the view index.
layout(location = 0) out vec4 o_color;
void main() {
  float v = float(gl_ViewIndex);
  o_color = vec4(v / 8.0, 1.0 - v / 8.0, 0.25, 1.0);
}
