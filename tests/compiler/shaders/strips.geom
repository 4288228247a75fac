#version 450
// Lane-dependent strips: primitive p emits p % 3 + 1 vertices (a divergent
// loop over the input vertices, dynamically indexed), each the input vertex's
// position plus gl_InvocationID and its varying doubled; even primitives cut
// the strip after their first vertex.
layout(triangles, invocations = 2) in;
layout(line_strip, max_vertices = 3) out;
layout(location = 1) in vec2 v[];
layout(location = 0) out vec2 o;
void main() {
  int n = gl_PrimitiveIDIn % 3 + 1;
  for (int i = 0; i < n; ++i) {
    gl_Position = gl_in[i].gl_Position + vec4(float(gl_InvocationID));
    o = v[i] * 2.0;
    EmitVertex();
    if (i == 0 && (gl_PrimitiveIDIn & 1) == 0) EndPrimitive();
  }
}
