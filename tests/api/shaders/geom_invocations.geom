#version 450
// 4 invocations per point: invocation i draws a 2x2-pixel square (pixels are
// 1/16 NDC on the 32x32 target) 4 pixels to the right per invocation; green
// carries gl_InvocationID / 255, alpha gl_PrimitiveIDIn / 255.
layout(points, invocations = 4) in;
layout(triangle_strip, max_vertices = 4) out;
layout(location = 0) in vec4 vcolor[];
layout(location = 0) out vec4 color;
void main() {
  vec2 c = gl_in[0].gl_Position.xy + vec2(float(gl_InvocationID) * 0.25, 0.0);
  const float h = 1.0 / 16.0;
  vec2 corner[4] = vec2[](vec2(-h, -h), vec2(h, -h), vec2(-h, h), vec2(h, h));
  for (int i = 0; i < 4; ++i) {
    gl_Position = vec4(c + corner[i], 0.0, 1.0);
    color = vec4(vcolor[0].r, float(gl_InvocationID) / 255.0, 0.0, float(gl_PrimitiveIDIn) / 255.0);
    EmitVertex();
  }
}
