// The render tests' fixture: one scene runner on Mosaic (validation layer on)
// and one on lavapipe; compare() renders a scene on both and checks that the
// images agree within the scene's stated tolerance. On a mismatch both images
// and a diff image are written to the test's working directory.
#pragma once
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "tools/imagediff/compare.h"
#include "tools/imagediff/png_io.h"
#include "tools/render/scene_runner.h"
#include "tools/vkutil/driver.h"

class Render : public ::testing::Test {
 protected:
  using Scene = mosaic_tools::Scene;
  using SceneResult = mosaic_tools::SceneResult;

  void SetUp() override {
    // Mosaic runs with the validation layer on: the scenes are valid Vulkan, and
    // the driver must not make the layer see otherwise.
    mosaic_ = std::make_unique<mosaic_tools::SceneRunner>(mosaic_tools::mosaic_manifest(), true);
    ASSERT_TRUE(mosaic_->ok()) << mosaic_->error();
    ASSERT_EQ(mosaic_->device_name().rfind("Mosaic", 0), 0u);
    lavapipe_ = std::make_unique<mosaic_tools::SceneRunner>(mosaic_tools::lavapipe_manifest());
    if (!lavapipe_->ok()) GTEST_SKIP() << "lavapipe is not available";
  }

  // Compares two RGBA8 images of `s`'s size within `tol`; `name` labels messages and files.
  mosaic::imagediff::CompareResult compare_images(const std::string& name, const Scene& s,
                                                  const std::vector<uint8_t>& mosaic,
                                                  const std::vector<uint8_t>& lavapipe,
                                                  mosaic::imagediff::Tolerance tol, int threshold = 0) {
    namespace diff = mosaic::imagediff;
    diff::CompareResult r;
    diff::RgbaView a{mosaic.data(), s.width, s.height, size_t(s.width) * 4};
    diff::RgbaView b{lavapipe.data(), s.width, s.height, size_t(s.width) * 4};
    diff::CompareOptions opt;
    opt.threshold = threshold;
    std::string err;
    EXPECT_TRUE(diff::compare_rgba8(a, b, opt, r, err)) << err;
    bool ok = diff::within_tolerance(r, tol);
    EXPECT_TRUE(ok) << name << ": " << diff::describe(r);
    // MOSAIC_TEST_SAVE_IMAGES=1 writes the images of passing scenes too, to look at.
    if (!ok || std::getenv("MOSAIC_TEST_SAVE_IMAGES")) {
      diff::Image ia(s.width, s.height), ib(s.width, s.height), id;
      ia.rgba = mosaic;
      ib.rgba = lavapipe;
      diff::save_png(name + "-mosaic.png", ia, err);
      diff::save_png(name + "-lavapipe.png", ib, err);
      if (diff::make_diff_image(a, b, opt, diff::DiffStyle::kHighlight, 1, id, err))
        diff::save_png(name + "-diff.png", id, err);
    }
    // Something was drawn: the image is not just the clear colour.
    bool any = false;
    for (size_t i = 0; i < mosaic.size(); i += 4) any |= mosaic[i] != mosaic[0] || mosaic[i + 1] != mosaic[1];
    EXPECT_TRUE(any) << name << ": Mosaic drew nothing";
    return r;
  }

  // Renders on both; checks the images (and those of extra colour attachments)
  // agree within `tol`; returns the result for attachment 0.
  mosaic::imagediff::CompareResult compare(const char* name, const Scene& s, mosaic::imagediff::Tolerance tol,
                                           int threshold = 0) {
    SceneResult m = mosaic_->render(s), l = lavapipe_->render(s);
    for (const std::string& e : mosaic_->take_validation_errors()) ADD_FAILURE() << name << ": validation: " << e;
    EXPECT_TRUE(m.ok) << name << " on Mosaic: " << m.error;
    EXPECT_TRUE(l.ok) << name << " on lavapipe: " << l.error;
    if (!m.ok || !l.ok) return {};
    mosaic::imagediff::CompareResult r = compare_images(name, s, m.rgba, l.rgba, tol, threshold);
    std::printf("%s: %s (Mosaic %.2f ms, lavapipe %.2f ms)\n", name, mosaic::imagediff::describe(r).c_str(),
                m.median_ms(), l.median_ms());
    EXPECT_EQ(m.extra.size(), l.extra.size());
    for (size_t i = 0; i < m.extra.size() && i < l.extra.size(); ++i)
      compare_images(std::string(name) + "-attachment" + std::to_string(i + 1), s, m.extra[i], l.extra[i], tol,
                     threshold);
    return r;
  }

  std::unique_ptr<mosaic_tools::SceneRunner> mosaic_, lavapipe_;
};
