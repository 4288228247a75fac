#version 450
#extension GL_EXT_multiview : require
// Subpass 0 of api_input_attachment_test: a colour from the pixel position
// and the view (0 without multiview).
layout(location = 0) out vec4 o_color;
void main() { o_color = vec4(gl_FragCoord.x / 32.0, gl_FragCoord.y / 32.0, 0.25 + 0.5 * float(gl_ViewIndex), 1.0); }
