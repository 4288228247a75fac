// PNG files <-> RGBA8 images, with libpng. Any PNG colour type and bit depth
// is read (palette, grey, grey+alpha, RGB, RGBA; 1 to 16 bits) and converted
// to RGBA8 without gamma correction: the stored values are what gets compared.
// 16-bit channels are rounded to 8 bits (v * 255 / 65535, nearest).
//
// Errors are returned, never thrown and never fatal: a bad file is an input
// the tests must survive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "tools/imagediff/image.h"

namespace mosaic::imagediff {

// Largest width or height accepted when reading (guards against a header that
// asks for gigabytes). Vulkan's maxImageDimension2D is at most this on CPUs.
inline constexpr uint32_t kMaxPngDimension = 32768;

// Decodes a PNG held in memory. On failure returns false, leaves `out` empty
// and puts a message in `error`.
bool decode_png(const uint8_t* data, size_t size, Image& out, std::string& error);

// Reads and decodes a PNG file.
bool load_png(const std::string& path, Image& out, std::string& error);

// Writes an 8-bit RGBA PNG. Returns false with a message on failure.
bool save_png(const std::string& path, const Image& image, std::string& error);

}  // namespace mosaic::imagediff
