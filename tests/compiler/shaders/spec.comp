#version 450
// Specialization constants of each scalar type, and OpSpecConstantOp expressions.
layout(local_size_x = 1) in;
layout(constant_id = 3) const bool kFlag = false;
layout(constant_id = 4) const int kVal = 5;
layout(constant_id = 5) const float kF = 1.5;
layout(constant_id = 6) const uint kLen = 2u;
const int kDerived = kVal * 2 + 1;         // OpSpecConstantOp
const uint kSize = kLen + 1u;
layout(std430, set = 0, binding = 0) writeonly buffer O { int o[]; };
void main() {
  int arr[kSize];
  for (uint k = 0u; k < kSize; ++k) arr[k] = int(k) + 1;
  o[0] = kFlag ? 1 : 0;
  o[1] = kVal;
  o[2] = floatBitsToInt(kF);
  o[3] = kDerived;
  o[4] = arr[kSize - 1u];
}
