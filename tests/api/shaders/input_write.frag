#version 450
// Subpass 0 of api_input_attachment_test: a colour from the pixel position.
layout(location = 0) out vec4 o_color;
void main() { o_color = vec4(gl_FragCoord.x / 32.0, gl_FragCoord.y / 32.0, 0.25, 1.0); }
