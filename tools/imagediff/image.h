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

// A tightly packed copy of a view, e.g. to save a readback as PNG. With
// swap_red_blue the source is read as B, G, R, A (VK_FORMAT_B8G8R8A8_*, the
// usual swapchain order) and stored as R, G, B, A.
inline Image image_from_view(const RgbaView& view, bool swap_red_blue = false) {
  Image img(view.width, view.height);
  for (uint32_t y = 0; y < view.height; ++y) {
    const uint8_t* src = view.row(y);
    uint8_t* dst = img.pixel(0, y);
    for (uint32_t x = 0; x < view.width; ++x, src += 4, dst += 4) {
      dst[0] = src[swap_red_blue ? 2 : 0];
      dst[1] = src[1];
      dst[2] = src[swap_red_blue ? 0 : 2];
      dst[3] = src[3];
    }
  }
  return img;
}

}  // namespace mosaic::imagediff
