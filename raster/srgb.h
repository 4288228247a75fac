// sRGB transfer functions of the spec ("sRGB EOTF"), 8-bit codes only (the only
// sRGB formats Vulkan has). Tables are computed once in double from the exact
// formulas, so per-texel work has no pow().
#pragma once
#include <cstdint>

namespace mosaic::raster {

// Linear value of sRGB code c: c/255 -> linear.
float srgb8_to_linear(uint8_t c);
// The 256 values of srgb8_to_linear, for code that looks them up itself (the JIT's inline sampler).
const float* srgb8_decode_table();
// Nearest sRGB code of linear value v (clamped to [0, 1], NaN -> 0), rounded
// as round(255 * linear_to_srgb(v)) with the exact formula.
uint8_t linear_to_srgb8(float v);

}  // namespace mosaic::raster
