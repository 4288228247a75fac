// Comparison of two RGBA8 images: the figures every rendering test and the
// benchmark use to say how far Mosaic's image is from lavapipe's.
//
// All figures are on the 0..255 scale of the stored bytes (no gamma decoding):
// two drivers writing the same UNORM/SRGB bytes agree exactly.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "tools/imagediff/image.h"

namespace mosaic::imagediff {

struct CompareOptions {
  // A pixel "differs" when some compared channel differs by more than this
  // (0: any difference counts).
  int threshold = 0;
  // Compare alpha too. Off for targets whose alpha is undefined (e.g. an
  // R8G8B8 swapchain read back as RGBA).
  bool include_alpha = true;
};

struct CompareResult {
  uint32_t width = 0;
  uint32_t height = 0;
  uint64_t pixel_count = 0;
  // Root mean square of the per-channel differences over the compared
  // channels (RGB or RGBA) of all pixels.
  double rmse = 0.0;
  // 20 * log10(255 / rmse), in dB; +infinity when rmse is 0.
  double psnr_db = 0.0;
  // Largest |a - b| of each of R, G, B, A (alpha is reported even when it is
  // not compared, as information).
  std::array<int, 4> max_abs_diff{};
  // Pixels where some compared channel differs by more than the threshold.
  uint64_t differing_pixels = 0;
  double differing_percent = 0.0;  // 100 * differing_pixels / pixel_count

  bool identical() const { return rmse == 0.0; }
};

// When two images count as matching; shared by the CLI and the tests so that
// "within tolerance" means one thing. A limit left unset is not checked; with
// neither set, no pixel may differ by more than the comparison's threshold.
struct Tolerance {
  std::optional<double> max_rmse;
  std::optional<double> max_differing_percent;
};

bool within_tolerance(const CompareResult& result, const Tolerance& tolerance);

// Compares two views of the same size. Returns false with a message (and
// leaves `out` zeroed) when the sizes differ or a view is malformed.
bool compare_rgba8(const RgbaView& a, const RgbaView& b, const CompareOptions& options, CompareResult& out,
                   std::string& error);

inline bool compare_images(const Image& a, const Image& b, const CompareOptions& options, CompareResult& out,
                           std::string& error) {
  return compare_rgba8(a.view(), b.view(), options, out, error);
}

enum class DiffStyle {
  // A dimmed grey copy of `a`, with the differing pixels (per the options'
  // threshold) in pure red: shows where.
  kHighlight,
  // |a - b| per channel times `gain`, clamped, alpha opaque: shows how much.
  kAmplified,
};

// Builds the diff image of two same-size views. Returns false with a message
// when the sizes differ.
bool make_diff_image(const RgbaView& a, const RgbaView& b, const CompareOptions& options, DiffStyle style,
                     int gain, Image& out, std::string& error);

// Short human summary, e.g. "64x64: RMSE 1.25, PSNR 46.2 dB, 12 pixels (0.29%) differ, max diff R1 G0 B3 A0".
std::string describe(const CompareResult& result);

}  // namespace mosaic::imagediff
