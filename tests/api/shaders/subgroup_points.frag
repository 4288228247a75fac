#version 450
// Writes the vertex stage's subgroup results (subgroup_points.vert).
layout(location = 0) flat in uvec4 r0;
layout(location = 1) flat in uvec4 r1;
layout(location = 0) out uvec4 o0;
layout(location = 1) out uvec4 o1;
void main() {
  o0 = r0;
  o1 = r1;
}
