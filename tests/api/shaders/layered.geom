#version 450
// api_layered_test: passes the triangle through into layer (layers - 1 - rect)
// and sets gl_PrimitiveID to gl_PrimitiveIDIn + 2.
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
layout(push_constant) uniform Push { int layers; } pc;
layout(location = 0) flat in int v_rect[];
layout(location = 0) flat out int g_rect;
void main() {
  for (int i = 0; i < 3; ++i) {
    gl_Position = gl_in[i].gl_Position;
    gl_Layer = pc.layers - 1 - v_rect[0];
    gl_PrimitiveID = gl_PrimitiveIDIn + 2;
    g_rect = v_rect[0];
    EmitVertex();
  }
  EndPrimitive();
}
