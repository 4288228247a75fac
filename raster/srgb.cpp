// sRGB tables. Decoding is a 256-entry table; encoding finds the code by binary
// search over the 255 linear values where round(255 * srgb(v)) steps up, i.e.
// the linear images of the code midpoints (k - 0.5) / 255. Comparing the input
// with exact thresholds gives the correctly rounded code without evaluating pow
// per texel.
#include "raster/srgb.h"

#include <cmath>

namespace mosaic::raster {
namespace {

double srgb_to_linear_exact(double s) {
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

struct Tables {
  float decode[256];
  double threshold[256];  // threshold[k]: smallest linear value that encodes to >= k (k >= 1)
  Tables() {
    for (int c = 0; c < 256; ++c) decode[c] = float(srgb_to_linear_exact(c / 255.0));
    threshold[0] = 0.0;
    for (int k = 1; k < 256; ++k) threshold[k] = srgb_to_linear_exact((k - 0.5) / 255.0);
  }
};

const Tables& tables() {
  static const Tables t;
  return t;
}

}  // namespace

float srgb8_to_linear(uint8_t c) { return tables().decode[c]; }
const float* srgb8_decode_table() { return tables().decode; }

uint8_t linear_to_srgb8(float v) {
  if (!(v > 0.0f)) return 0;  // negative, zero, NaN
  if (v >= 1.0f) return 255;
  const double* t = tables().threshold;
  const double x = v;
  int lo = 0, hi = 255;  // invariant: t[lo] <= x, answer in [lo, hi]
  while (lo < hi) {
    int mid = (lo + hi + 1) / 2;
    if (t[mid] <= x) lo = mid; else hi = mid - 1;
  }
  return uint8_t(lo);
}

}  // namespace mosaic::raster
