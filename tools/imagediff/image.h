// Plain RGBA8 images for the image diff (tools/imagediff). An Image owns its
// pixels; an RgbaView borrows them, with a row pitch, so that a mapped Vulkan
// readback buffer (whose rows may be padded) can be compared without a copy.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mosaic::imagediff {

// Borrowed, read-only RGBA8 pixels: row y starts at data + y * row_pitch.
struct RgbaView {
  const uint8_t* data = nullptr;
  uint32_t width = 0;
  uint32_t height = 0;
  size_t row_pitch = 0;  // bytes; at least width * 4

  const uint8_t* row(uint32_t y) const { return data + static_cast<size_t>(y) * row_pitch; }
};

// Owned RGBA8 pixels, tightly packed (row pitch = width * 4), straight
// (not premultiplied) alpha, in the byte order R, G, B, A.
struct Image {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> rgba;

  Image() = default;
  Image(uint32_t w, uint32_t h) : width(w), height(h), rgba(static_cast<size_t>(w) * h * 4, 0) {}

  size_t row_pitch() const { return static_cast<size_t>(width) * 4; }
  uint8_t* pixel(uint32_t x, uint32_t y) { return rgba.data() + y * row_pitch() + static_cast<size_t>(x) * 4; }
  const uint8_t* pixel(uint32_t x, uint32_t y) const {
    return rgba.data() + y * row_pitch() + static_cast<size_t>(x) * 4;
  }
  RgbaView view() const { return RgbaView{rgba.data(), width, height, row_pitch()}; }
};

}  // namespace mosaic::imagediff
