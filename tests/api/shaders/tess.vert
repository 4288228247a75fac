#version 450
// Pass-through for the tessellation tests: control point position and colour.
layout(location = 0) in vec4 pos;
layout(location = 1) in vec4 color;
layout(location = 0) out vec4 vcolor;
void main() {
  gl_Position = pos;
  vcolor = color;
}
