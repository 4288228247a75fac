// Depth and stencil tests of one sample (Vulkan "Depth Bounds", "Stencil
// Test", "Depth Test"), on the tile buffer's raw depth values. Depth compares
// in the attachment's representation: fixed-point formats compare the
// fragment depth rounded exactly as encode_depth rounds it.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

#include "raster/draw.h"
#include "raster/format_ids.h"

namespace mosaic::raster::detail {

// The depth value as a totally ordered key: the integer of a UNORM plane, or
// the float of D32_SFLOAT.
inline float depth_key_of_fragment(FormatId f, float z) {
  if (f == fmt::D32_SFLOAT) return z;
  double m = f == fmt::D16_UNORM ? 65535.0 : 16777215.0;
  if (!(z > 0.0f)) return 0.0f;
  if (z >= 1.0f) return float(m);
  return float(std::floor(double(z) * m + 0.5));
}
inline float load_depth_key(FormatId f, const uint8_t* p) {
  if (f == fmt::D16_UNORM) {
    uint16_t v;
    std::memcpy(&v, p, 2);
    return float(v);
  }
  uint32_t v;
  std::memcpy(&v, p, 4);
  if (f == fmt::D32_SFLOAT) {
    float r;
    std::memcpy(&r, &v, 4);
    return r;
  }
  return float(v & 0xffffffu);
}
inline void store_depth_key(FormatId f, float key, uint8_t* p) {
  if (f == fmt::D16_UNORM) {
    uint16_t v = uint16_t(key);
    std::memcpy(p, &v, 2);
  } else if (f == fmt::D32_SFLOAT) {
    std::memcpy(p, &key, 4);
  } else {
    uint32_t v = uint32_t(key);
    std::memcpy(p, &v, 4);
  }
}
// The stored depth as decode_depth gives it (for the depth bounds test).
inline float depth_key_value(FormatId f, float key) {
  if (f == fmt::D32_SFLOAT) return key;
  return f == fmt::D16_UNORM ? key / 65535.0f : key / 16777215.0f;
}

template <class T>
inline bool compare(CompareOp op, T a, T b) {  // a: incoming, b: stored
  switch (op) {
    case CompareOp::Never: return false;
    case CompareOp::Less: return a < b;
    case CompareOp::Equal: return a == b;
    case CompareOp::LessOrEqual: return a <= b;
    case CompareOp::Greater: return a > b;
    case CompareOp::NotEqual: return a != b;
    case CompareOp::GreaterOrEqual: return a >= b;
    case CompareOp::Always: return true;
  }
  return false;
}

inline uint8_t stencil_op(StencilOp op, uint8_t s, uint8_t ref) {
  switch (op) {
    case StencilOp::Keep: return s;
    case StencilOp::Zero: return 0;
    case StencilOp::Replace: return ref;
    case StencilOp::IncrementClamp: return s == 255 ? 255 : uint8_t(s + 1);
    case StencilOp::DecrementClamp: return s == 0 ? 0 : uint8_t(s - 1);
    case StencilOp::Invert: return uint8_t(~s);
    case StencilOp::IncrementWrap: return uint8_t(s + 1);
    case StencilOp::DecrementWrap: return uint8_t(s - 1);
  }
  return s;
}

// Runs the tests for one sample and applies their writes. Returns whether the
// sample survives. `depth` / `stencil` point at the sample's tile buffer
// values (null when the attachment is absent).
inline bool depth_stencil_sample(const DrawState& s, FormatId dfmt, bool front, float frag_z, uint8_t* depth,
                                 uint8_t* stencil, bool depth_test, bool depth_write, bool stencil_test) {
  float stored = 0;
  if (depth) {
    stored = load_depth_key(dfmt, depth);
    if (s.depth_bounds_test) {
      float v = depth_key_value(dfmt, stored);
      if (!(v >= s.min_depth_bounds && v <= s.max_depth_bounds)) return false;
    }
  }
  bool spass = true;
  const StencilFace& face = front ? s.front : s.back;
  uint8_t sv = 0;
  if (stencil_test && stencil) {
    sv = *stencil;
    uint8_t ref = uint8_t(face.reference);
    spass = compare(face.compare, uint32_t(ref & face.compare_mask), uint32_t(sv & face.compare_mask));
    if (!spass) {
      uint8_t nv = stencil_op(face.fail, sv, ref);
      *stencil = uint8_t((sv & ~face.write_mask) | (nv & face.write_mask));
      return false;
    }
  }
  bool dpass = true;
  float key = 0;
  if (depth_test && depth) {
    key = depth_key_of_fragment(dfmt, frag_z);
    dpass = compare(s.depth_compare, key, stored);
  }
  if (stencil_test && stencil) {
    uint8_t ref = uint8_t(face.reference);
    uint8_t nv = stencil_op(dpass ? face.pass : face.depth_fail, sv, ref);
    *stencil = uint8_t((sv & ~face.write_mask) | (nv & face.write_mask));
  }
  if (!dpass) return false;
  if (depth_test && depth_write && depth) store_depth_key(dfmt, key, depth);
  return true;
}

}  // namespace mosaic::raster::detail
