#version 450
// Two uniform blocks bound as inline uniform blocks (their bytes live in the
// descriptor set), copied to a storage buffer.
layout(local_size_x = 1) in;
layout(set = 0, binding = 0) uniform A { uvec4 v[2]; } a;
layout(set = 0, binding = 1) uniform B { uvec4 v; } b;
layout(set = 0, binding = 2) buffer O { uvec4 o[3]; };
void main() {
  o[0] = a.v[0];
  o[1] = a.v[1];
  o[2] = b.v;
}
