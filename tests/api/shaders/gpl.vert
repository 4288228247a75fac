#version 450
// VK_EXT_graphics_pipeline_library test: position with depth, a per-vertex
// colour, and an output the fragment stage does not read (removed when the
// stages are linked with link-time optimization or compiled together).
layout(location = 0) in vec3 pos;
layout(location = 1) in vec4 color;
layout(location = 0) out vec4 v_color;
layout(location = 1) out vec4 v_unused;
void main() {
  gl_Position = vec4(pos, 1.0);
  v_color = color;
  v_unused = vec4(pos * 3.0, 1.0);
}
