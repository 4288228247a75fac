// Image comparison. Sums are kept in 64-bit integers (a squared byte
// difference is below 2^16, so 2^48 pixels fit): the figures are exact and do
// not depend on pixel order.
#include "tools/imagediff/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace mosaic::imagediff {
namespace {

bool check_pair(const RgbaView& a, const RgbaView& b, std::string& error) {
  for (const RgbaView* v : {&a, &b}) {
    if (v->width != 0 && v->height != 0 && (v->data == nullptr || v->row_pitch < static_cast<size_t>(v->width) * 4)) {
      error = "malformed image view (null data or row pitch below width * 4)";
      return false;
    }
  }
  if (a.width != b.width || a.height != b.height) {
    error = "size mismatch: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " vs " +
            std::to_string(b.width) + "x" + std::to_string(b.height);
    return false;
  }
  return true;
}

}  // namespace

bool compare_rgba8(const RgbaView& a, const RgbaView& b, const CompareOptions& options, CompareResult& out,
                   std::string& error) {
  out = CompareResult();
  if (!check_pair(a, b, error)) return false;
  const int channels = options.include_alpha ? 4 : 3;
  uint64_t sum_sq = 0;
  uint64_t differing = 0;
  std::array<int, 4> max_diff{};
  for (uint32_t y = 0; y < a.height; ++y) {
    const uint8_t* pa = a.row(y);
    const uint8_t* pb = b.row(y);
    for (uint32_t x = 0; x < a.width; ++x, pa += 4, pb += 4) {
      bool differs = false;
      for (int c = 0; c < 4; ++c) {
        const int d = std::abs(static_cast<int>(pa[c]) - static_cast<int>(pb[c]));
        max_diff[c] = std::max(max_diff[c], d);
        if (c < channels) {
          sum_sq += static_cast<uint64_t>(d * d);
          differs = differs || d > options.threshold;
        }
      }
      differing += differs ? 1 : 0;
    }
  }
  out.width = a.width;
  out.height = a.height;
  out.pixel_count = static_cast<uint64_t>(a.width) * a.height;
  out.max_abs_diff = max_diff;
  out.differing_pixels = differing;
  if (out.pixel_count > 0) {
    out.rmse = std::sqrt(static_cast<double>(sum_sq) / (static_cast<double>(out.pixel_count) * channels));
    out.differing_percent = 100.0 * static_cast<double>(differing) / static_cast<double>(out.pixel_count);
  }
  out.psnr_db = out.rmse == 0.0 ? std::numeric_limits<double>::infinity() : 20.0 * std::log10(255.0 / out.rmse);
  return true;
}

bool make_diff_image(const RgbaView& a, const RgbaView& b, const CompareOptions& options, DiffStyle style,
                     int gain, Image& out, std::string& error) {
  out = Image();
  if (!check_pair(a, b, error)) return false;
  const int channels = options.include_alpha ? 4 : 3;
  gain = std::clamp(gain, 1, 255);  // keeps d * gain far from overflow
  Image diff(a.width, a.height);
  for (uint32_t y = 0; y < a.height; ++y) {
    const uint8_t* pa = a.row(y);
    const uint8_t* pb = b.row(y);
    for (uint32_t x = 0; x < a.width; ++x, pa += 4, pb += 4) {
      uint8_t* pd = diff.pixel(x, y);
      int d[4];
      bool differs = false;
      for (int c = 0; c < 4; ++c) {
        d[c] = std::abs(static_cast<int>(pa[c]) - static_cast<int>(pb[c]));
        if (c < channels) differs = differs || d[c] > options.threshold;
      }
      if (style == DiffStyle::kAmplified) {
        for (int c = 0; c < 3; ++c) pd[c] = static_cast<uint8_t>(std::min(255, d[c] * gain));
        // Alpha differences cannot be shown in an opaque pixel's alpha; fold
        // them into all three colours so they are still visible.
        if (channels == 4 && d[3] > 0)
          for (int c = 0; c < 3; ++c) pd[c] = static_cast<uint8_t>(std::min(255, pd[c] + d[3] * gain));
      } else if (differs) {
        pd[0] = 255;
        pd[1] = 0;
        pd[2] = 0;
      } else {
        // Rec. 601 luma of `a`, dimmed to a third so that red stands out.
        const int luma = (299 * pa[0] + 587 * pa[1] + 114 * pa[2]) / 1000;
        const auto grey = static_cast<uint8_t>(luma / 3);
        pd[0] = pd[1] = pd[2] = grey;
      }
      pd[3] = 255;
    }
  }
  out = std::move(diff);
  return true;
}

bool within_tolerance(const CompareResult& result, const Tolerance& tolerance) {
  if (!tolerance.max_rmse && !tolerance.max_differing_percent) return result.differing_pixels == 0;
  if (tolerance.max_rmse && !(result.rmse <= *tolerance.max_rmse)) return false;
  if (tolerance.max_differing_percent && !(result.differing_percent <= *tolerance.max_differing_percent)) return false;
  return true;
}

std::string describe(const CompareResult& r) {
  char psnr[32];
  if (std::isinf(r.psnr_db))
    std::snprintf(psnr, sizeof psnr, "inf");
  else
    std::snprintf(psnr, sizeof psnr, "%.2f", r.psnr_db);
  char text[256];
  std::snprintf(text, sizeof text, "%ux%u: RMSE %.4f, PSNR %s dB, %llu pixels (%.4f%%) differ, max diff R%d G%d B%d A%d",
                r.width, r.height, r.rmse, psnr, static_cast<unsigned long long>(r.differing_pixels),
                r.differing_percent, r.max_abs_diff[0], r.max_abs_diff[1], r.max_abs_diff[2], r.max_abs_diff[3]);
  return text;
}

}  // namespace mosaic::imagediff
