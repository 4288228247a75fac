#version 450
#extension GL_ARB_shader_viewport_layer_array : require
// api_layered_test: rectangle r's triangles into layer 3 - r from the
// evaluation stage (shaderOutputLayer), not the vertex stage's layer r.
layout(triangles, equal_spacing, ccw) in;
layout(location = 0) flat in int t_rect[];
layout(location = 0) flat out int v_rect;
void main() {
  gl_Position = gl_TessCoord.x * gl_in[0].gl_Position + gl_TessCoord.y * gl_in[1].gl_Position +
                gl_TessCoord.z * gl_in[2].gl_Position;
  gl_Layer = 3 - t_rect[0];
  v_rect = t_rect[0];
}
