#version 450
// Vertex stage: attribute inputs, a push-constant matrix, varyings with
// interpolation qualifiers, gl_Position and built-in vertex/instance ids.
layout(location = 0) in vec4 in_pos;
layout(location = 1) in vec2 in_uv;
layout(location = 0) out vec2 out_uv;
layout(location = 1) flat out int out_id;
layout(location = 2) noperspective out float out_depth;
layout(push_constant) uniform PC { mat4 mvp; } pc;
void main() {
  gl_Position = pc.mvp * in_pos;
  out_uv = in_uv * 2.0;
  out_id = gl_VertexIndex * 10 + gl_InstanceIndex;
  out_depth = gl_Position.z / gl_Position.w;
}
