#version 450
#extension GL_EXT_multiview : require
// multiviewTessellationShader: levels 1 + view (a different triangulation per
// view) and a patch constant of 2 pixels per view, which the evaluation stage adds to its own 2.
layout(vertices = 3) out;
layout(location = 0) patch out float shift;
void main() {
  gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
  float level = 1.0 + float(gl_ViewIndex);
  gl_TessLevelOuter[0] = level;
  gl_TessLevelOuter[1] = level;
  gl_TessLevelOuter[2] = level;
  gl_TessLevelInner[0] = level;
  shift = 0.125 * float(gl_ViewIndex);
}
