#version 450
#extension GL_EXT_multiview : require
// multiviewTessellationShader: the control stage's 2 pixels per view plus 2 of its own.
layout(triangles, equal_spacing, ccw) in;
layout(location = 0) patch in float shift;
void main() {
  vec4 p = gl_TessCoord.x * gl_in[0].gl_Position + gl_TessCoord.y * gl_in[1].gl_Position +
           gl_TessCoord.z * gl_in[2].gl_Position;
  gl_Position = p + vec4(shift + 0.125 * float(gl_ViewIndex), 0.0, 0.0, 0.0);
}
