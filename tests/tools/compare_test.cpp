// Tests of compare.h against figures worked out independently: by hand for
// images with a few known differences, and by a naive floating-point loop for
// random images.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "tests/tools/test_images.h"
#include "tools/imagediff/compare.h"

namespace mosaic::imagediff {
namespace {

using testing::random_image;
using testing::solid_image;

CompareResult compare_ok(const Image& a, const Image& b, CompareOptions options = {}) {
  CompareResult r;
  std::string error;
  EXPECT_TRUE(compare_images(a, b, options, r, error)) << error;
  return r;
}

TEST(ImageDiffCompare, IdenticalImagesHaveZeroErrorAndInfinitePsnr) {
  const Image a = random_image(17, 9, 1);
  const CompareResult r = compare_ok(a, a);
  EXPECT_EQ(r.width, 17u);
  EXPECT_EQ(r.height, 9u);
  EXPECT_EQ(r.pixel_count, 153u);
  EXPECT_EQ(r.rmse, 0.0);
  EXPECT_TRUE(std::isinf(r.psnr_db));
  EXPECT_GT(r.psnr_db, 0.0);
  EXPECT_EQ(r.differing_pixels, 0u);
  EXPECT_EQ(r.differing_percent, 0.0);
  EXPECT_TRUE(r.identical());
  EXPECT_NE(describe(r).find("PSNR inf"), std::string::npos) << describe(r);
}

TEST(ImageDiffCompare, KnownRedDifferencesGiveHandComputedFigures) {
  // 8x8 pixels, 5 of which have red raised by 12: the squared error sum is
  // 5 * 144 over 64 * 4 channel samples.
  const Image a = solid_image(8, 8, 10, 20, 30, 255);
  Image b = a;
  const uint32_t xs[5] = {0, 3, 7, 2, 5}, ys[5] = {0, 1, 7, 6, 3};
  for (int i = 0; i < 5; ++i) b.pixel(xs[i], ys[i])[0] = 22;
  const CompareResult r = compare_ok(a, b);
  const double rmse = std::sqrt(5.0 * 144.0 / 256.0);
  EXPECT_NEAR(r.rmse, rmse, 1e-12);
  EXPECT_NEAR(r.psnr_db, 20.0 * std::log10(255.0 / rmse), 1e-9);
  EXPECT_EQ(r.max_abs_diff[0], 12);
  EXPECT_EQ(r.max_abs_diff[1], 0);
  EXPECT_EQ(r.max_abs_diff[2], 0);
  EXPECT_EQ(r.max_abs_diff[3], 0);
  EXPECT_EQ(r.differing_pixels, 5u);
  EXPECT_NEAR(r.differing_percent, 100.0 * 5.0 / 64.0, 1e-12);
  EXPECT_FALSE(r.identical());
  // The comparison is symmetric.
  const CompareResult s = compare_ok(b, a);
  EXPECT_EQ(s.rmse, r.rmse);
  EXPECT_EQ(s.differing_pixels, r.differing_pixels);
}

TEST(ImageDiffCompare, BlackAgainstWhiteIsTheWorstCase) {
  const CompareResult r = compare_ok(solid_image(4, 4, 0, 0, 0, 0), solid_image(4, 4, 255, 255, 255, 255));
  EXPECT_DOUBLE_EQ(r.rmse, 255.0);
  EXPECT_NEAR(r.psnr_db, 0.0, 1e-12);
  EXPECT_EQ(r.differing_pixels, 16u);
  EXPECT_DOUBLE_EQ(r.differing_percent, 100.0);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(r.max_abs_diff[c], 255);
}

TEST(ImageDiffCompare, RgbModeIgnoresAlphaButStillReportsIt) {
  const Image a = solid_image(4, 2, 50, 60, 70, 255);
  Image b = a;
  b.pixel(1, 1)[3] = 0;
  CompareOptions rgb;
  rgb.include_alpha = false;
  const CompareResult r = compare_ok(a, b, rgb);
  EXPECT_EQ(r.rmse, 0.0);
  EXPECT_EQ(r.differing_pixels, 0u);
  EXPECT_EQ(r.max_abs_diff[3], 255);

  const CompareResult all = compare_ok(a, b);
  EXPECT_NEAR(all.rmse, std::sqrt(255.0 * 255.0 / (8 * 4)), 1e-12);
  EXPECT_EQ(all.differing_pixels, 1u);

  // In RGB mode the mean is over three channels: a blue difference of 9 in
  // one of 8 pixels gives sqrt(81 / 24).
  b.pixel(0, 0)[2] = 79;
  EXPECT_NEAR(compare_ok(a, b, rgb).rmse, std::sqrt(81.0 / 24.0), 1e-12);
}

TEST(ImageDiffCompare, ThresholdCountsOnlyLargerDifferences) {
  const Image a = solid_image(10, 10, 100, 100, 100, 100);
  Image b = a;
  b.pixel(0, 0)[1] = 101;  // off by 1
  b.pixel(1, 0)[2] = 97;   // off by 3: not more than the threshold
  b.pixel(2, 0)[0] = 105;  // off by 5
  b.pixel(3, 0)[3] = 90;   // off by 10, in alpha
  CompareOptions options;
  options.threshold = 3;
  const CompareResult r = compare_ok(a, b, options);
  EXPECT_EQ(r.differing_pixels, 2u);
  EXPECT_DOUBLE_EQ(r.differing_percent, 2.0);
  // The threshold does not change the RMSE, which sees every difference.
  EXPECT_NEAR(r.rmse, std::sqrt((1.0 + 9.0 + 25.0 + 100.0) / 400.0), 1e-12);
  EXPECT_EQ(compare_ok(a, b).differing_pixels, 4u);
}

TEST(ImageDiffCompare, RandomImagesMatchANaiveComputation) {
  const Image a = random_image(61, 47, 7);
  const Image b = random_image(61, 47, 8);
  double sum = 0;
  uint64_t differing = 0;
  int max_g = 0;
  for (size_t i = 0; i < a.rgba.size(); i += 4) {
    bool d = false;
    for (size_t c = 0; c < 4; ++c) {
      const double e = double(a.rgba[i + c]) - double(b.rgba[i + c]);
      sum += e * e;
      d = d || std::fabs(e) > 20;
    }
    max_g = std::max(max_g, std::abs(int(a.rgba[i + 1]) - int(b.rgba[i + 1])));
    differing += d;
  }
  CompareOptions options;
  options.threshold = 20;
  const CompareResult r = compare_ok(a, b, options);
  const double rmse = std::sqrt(sum / (61.0 * 47.0 * 4.0));
  EXPECT_NEAR(r.rmse, rmse, 1e-9);
  EXPECT_NEAR(r.psnr_db, 10.0 * std::log10(255.0 * 255.0 / (rmse * rmse)), 1e-9);
  EXPECT_EQ(r.differing_pixels, differing);
  EXPECT_EQ(r.max_abs_diff[1], max_g);
}

TEST(ImageDiffCompare, RowPitchPaddingIsNotCompared) {
  const Image a = random_image(5, 4, 3);
  const Image b = random_image(5, 4, 4);
  // Copies with 12 bytes of different junk after every row, as a mapped
  // readback buffer with a padded row pitch would have.
  const size_t pitch = 5 * 4 + 12;
  std::vector<uint8_t> pa(pitch * 4, 0xAA), pb(pitch * 4, 0x55);
  for (uint32_t y = 0; y < 4; ++y) {
    std::memcpy(pa.data() + y * pitch, a.pixel(0, y), 20);
    std::memcpy(pb.data() + y * pitch, b.pixel(0, y), 20);
  }
  CompareResult padded, tight;
  std::string error;
  ASSERT_TRUE(compare_rgba8({pa.data(), 5, 4, pitch}, {pb.data(), 5, 4, pitch}, {}, padded, error)) << error;
  ASSERT_TRUE(compare_images(a, b, {}, tight, error)) << error;
  EXPECT_EQ(padded.rmse, tight.rmse);
  EXPECT_EQ(padded.differing_pixels, tight.differing_pixels);
  EXPECT_EQ(padded.max_abs_diff, tight.max_abs_diff);
  // The same image through a padded and a tight view is identical.
  ASSERT_TRUE(compare_rgba8({pa.data(), 5, 4, pitch}, a.view(), {}, padded, error)) << error;
  EXPECT_TRUE(padded.identical());
}

TEST(ImageDiffCompare, ToleranceChecksOnlyTheLimitsGiven) {
  CompareResult r;
  r.rmse = 0.5;
  r.differing_pixels = 3;
  r.differing_percent = 1.5;
  EXPECT_FALSE(within_tolerance(r, {}));  // no limits: nothing may differ
  EXPECT_TRUE(within_tolerance(r, {0.5, std::nullopt}));
  EXPECT_FALSE(within_tolerance(r, {0.49, std::nullopt}));
  EXPECT_TRUE(within_tolerance(r, {std::nullopt, 1.5}));
  EXPECT_FALSE(within_tolerance(r, {std::nullopt, 1.0}));
  EXPECT_FALSE(within_tolerance(r, {1.0, 1.0}));  // both given: both must hold
  EXPECT_TRUE(within_tolerance(r, {1.0, 2.0}));
  // Differences within the threshold leave differing_pixels at 0: a match.
  r.differing_pixels = 0;
  r.differing_percent = 0;
  EXPECT_TRUE(within_tolerance(r, {}));
}

TEST(ImageDiffCompare, ImageFromViewPacksRowsAndSwapsBgra) {
  // Two pixels per row, 4 bytes of padding: B,G,R,A order as a swapchain has.
  const uint8_t bgra[2 * 12] = {1, 2, 3, 4, 5, 6, 7, 8, 99, 99, 99, 99, 9, 10, 11, 12, 13, 14, 15, 16, 99, 99, 99, 99};
  const RgbaView view{bgra, 2, 2, 12};
  const Image same = image_from_view(view);
  EXPECT_EQ(same.rgba, (std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16}));
  const Image swapped = image_from_view(view, true);
  EXPECT_EQ(swapped.rgba, (std::vector<uint8_t>{3, 2, 1, 4, 7, 6, 5, 8, 11, 10, 9, 12, 15, 14, 13, 16}));
  CompareResult r;
  std::string error;
  ASSERT_TRUE(compare_rgba8(view, same.view(), {}, r, error)) << error;
  EXPECT_TRUE(r.identical());
}

TEST(ImageDiffCompare, SizeMismatchAndMalformedViewsAreErrors) {
  CompareResult r;
  std::string error;
  EXPECT_FALSE(compare_images(Image(4, 4), Image(4, 5), {}, r, error));
  EXPECT_NE(error.find("size mismatch: 4x4 vs 4x5"), std::string::npos) << error;
  error.clear();
  const Image a(4, 4);
  EXPECT_FALSE(compare_rgba8(a.view(), {a.rgba.data(), 4, 4, 8}, {}, r, error));
  EXPECT_NE(error.find("row pitch"), std::string::npos) << error;
  EXPECT_FALSE(compare_rgba8(a.view(), {nullptr, 4, 4, 16}, {}, r, error));
  Image diff;
  EXPECT_FALSE(make_diff_image(a.view(), Image(3, 4).view(), {}, DiffStyle::kHighlight, 1, diff, error));
  EXPECT_TRUE(diff.rgba.empty());
}

TEST(ImageDiffCompare, HighlightDiffIsRedExactlyWhereImagesDiffer) {
  const Image a = random_image(9, 7, 11);
  Image b = a;
  b.pixel(2, 3)[0] ^= 0x40;
  b.pixel(8, 6)[3] ^= 0x01;
  b.pixel(0, 0)[1] ^= 0x01;  // below the threshold of 1: not highlighted
  CompareOptions options;
  options.threshold = 1;
  Image diff;
  std::string error;
  ASSERT_TRUE(make_diff_image(a.view(), b.view(), options, DiffStyle::kHighlight, 1, diff, error)) << error;
  ASSERT_EQ(diff.width, 9u);
  ASSERT_EQ(diff.height, 7u);
  int red = 0;
  for (uint32_t y = 0; y < 7; ++y)
    for (uint32_t x = 0; x < 9; ++x) {
      const uint8_t* p = diff.pixel(x, y);
      EXPECT_EQ(p[3], 255);
      const bool is_red = p[0] == 255 && p[1] == 0 && p[2] == 0;
      if (x == 2 && y == 3) {
        EXPECT_TRUE(is_red);
      } else {
        // Grey, and dim enough that no grey pixel can be mistaken for red.
        EXPECT_FALSE(is_red) << x << "," << y;
        EXPECT_TRUE(p[0] == p[1] && p[1] == p[2] && p[0] <= 85) << x << "," << y;
      }
      red += is_red;
    }
  EXPECT_EQ(red, 1);  // the alpha change of 1 is within the threshold
}

TEST(ImageDiffCompare, AmplifiedDiffScalesAndClampsDifferences) {
  const Image a = solid_image(3, 1, 100, 100, 100, 255);
  Image b = a;
  b.pixel(0, 0)[0] = 103;  // 3 * 16 = 48
  b.pixel(1, 0)[1] = 0;    // 100 * 16 clamps to 255
  Image diff;
  std::string error;
  ASSERT_TRUE(make_diff_image(a.view(), b.view(), {}, DiffStyle::kAmplified, 16, diff, error)) << error;
  EXPECT_EQ(diff.pixel(0, 0)[0], 48);
  EXPECT_EQ(diff.pixel(0, 0)[1], 0);
  EXPECT_EQ(diff.pixel(1, 0)[1], 255);
  EXPECT_EQ(diff.pixel(1, 0)[0], 0);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(diff.pixel(2, 0)[c], 0);
  EXPECT_EQ(diff.pixel(2, 0)[3], 255);
}

}  // namespace
}  // namespace mosaic::imagediff
