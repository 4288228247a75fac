#version 450
// Storage classes and layouts: std430 structs with arrays, std140 UBO arrays,
// push constants, function-local arrays with dynamic indices, private globals.
layout(local_size_x = 16) in;
struct Item { vec3 pos; float w; ivec2 id; float pad[3]; };  // std430: 48 bytes
layout(std430, set = 0, binding = 0) buffer Items { uint count; Item items[]; };
layout(std140, set = 0, binding = 1) uniform Params { float scale[4]; ivec4 offs; } params;  // float[4] has stride 16
layout(std430, set = 0, binding = 2) writeonly buffer O { float o[]; };
layout(push_constant) uniform PC { uint base; float bias; } pc;
float table[8];  // Private
void main() {
  uint i = gl_GlobalInvocationID.x;
  for (int k = 0; k < 8; ++k) table[k] = float(k * k);
  float local[5] = float[5](1.0, 2.0, 3.0, 4.0, 5.0);  // Function
  local[i % 5u] += 10.0;
  Item it = items[i];
  uint b = pc.base + i * 8u;
  o[b + 0] = it.pos.x + it.pos.y * it.pos.z;
  o[b + 1] = it.w * params.scale[i & 3u];
  o[b + 2] = float(it.id.x - it.id.y + params.offs[i & 3u]);
  o[b + 3] = local[(i + 1u) % 5u] + local[i % 5u];
  o[b + 4] = table[i & 7u] + pc.bias;
  o[b + 5] = float(items.length());
  o[b + 6] = it.pad[2];
  // write back through a dynamic struct array index
  items[i].pos.y = float(i);
  items[i].id = ivec2(int(i), -int(i));
  o[b + 7] = float(count);
}
