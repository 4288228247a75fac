#version 450
// gl_PointCoord in red and green, the vertex colour's blue.
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
void main() { o_color = vec4(gl_PointCoord, v_color.b, 1.0); }
