#version 450
#extension GL_ARB_shader_viewport_layer_array : require
// api_viewport_test: the patch's triangle into viewport 3 - gl_PrimitiveID / 2
// (two patches make a quad; the vertex stage's own gl_ViewportIndex is not used).
layout(triangles, equal_spacing, ccw) in;
layout(location = 0) flat out int v_index;
void main() {
  gl_Position = gl_TessCoord.x * gl_in[0].gl_Position + gl_TessCoord.y * gl_in[1].gl_Position +
                gl_TessCoord.z * gl_in[2].gl_Position;
  gl_ViewportIndex = 3 - gl_PrimitiveID / 2;
  v_index = 3 - gl_PrimitiveID / 2;
}
