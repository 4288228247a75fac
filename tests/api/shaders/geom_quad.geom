#version 450
// Each point becomes an axis-aligned square of 2*half_size (NDC) as one
// 4-vertex triangle strip; alpha carries gl_PrimitiveIDIn / 255. With
// skip_odd set, odd primitives emit nothing.
layout(points) in;
layout(triangle_strip, max_vertices = 4) out;
layout(push_constant) uniform P { float half_size; uint skip_odd; } pc;
layout(location = 0) in vec4 vcolor[];
layout(location = 0) out vec4 color;
void main() {
  if (pc.skip_odd != 0u && (gl_PrimitiveIDIn & 1) == 1) return;
  vec4 c = gl_in[0].gl_Position;
  float h = pc.half_size;
  vec2 corner[4] = vec2[](vec2(-h, -h), vec2(h, -h), vec2(-h, h), vec2(h, h));
  for (int i = 0; i < 4; ++i) {
    gl_Position = vec4(c.xy + corner[i], c.z, 1.0);
    color = vec4(vcolor[0].rgb, float(gl_PrimitiveIDIn) / 255.0);
    EmitVertex();
  }
  EndPrimitive();
}
