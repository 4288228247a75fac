#version 450
// Point sprites (largePoints): the size comes from the colour's alpha (x 24).
layout(location = 0) in vec4 pos;
layout(location = 1) in vec4 color;
layout(location = 0) out vec4 v_color;
void main() {
  gl_Position = pos;
  gl_PointSize = color.a * 24.0;
  v_color = vec4(color.rgb, 1.0);
}
