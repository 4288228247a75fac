#version 450
// Bilinear over the four control points (0: (0,0), 1: (1,0), 2: (1,1), 3: (0,1)
// in u, v); red and green from invocation 1's colour as every invocation
// read it after the barrier, blue and alpha from the patch constant.
layout(quads, equal_spacing, ccw) in;
layout(location = 0) in vec4 tcolor[];
layout(location = 1) in vec4 next_color[];
layout(location = 2) patch in vec4 patch_info;
layout(location = 0) out vec4 color;
void main() {
  float u = gl_TessCoord.x, v = gl_TessCoord.y;
  vec4 a = mix(gl_in[0].gl_Position, gl_in[1].gl_Position, u);
  vec4 b = mix(gl_in[3].gl_Position, gl_in[2].gl_Position, u);
  gl_Position = mix(a, b, v);
  vec4 c = next_color[0];  // = tcolor[1]
  color = vec4(c.r, c.g, patch_info.x, patch_info.y);
}
