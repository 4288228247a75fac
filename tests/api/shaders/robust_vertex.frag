#version 450
// red = 0.2 + x + (1 - w) / 2: in-bounds R32G32 data gives 0.2 + x, a zero
// attribute with the substituted w = 1 gives 0.2, a zero w would give 0.7.
layout(location = 0) flat in vec4 c;
layout(location = 0) out vec4 o;
void main() { o = vec4(0.2 + c.x + 0.5 * (1.0 - c.w), 0.0, 0.0, 1.0); }
