// Anisotropic filtering (samplerAnisotropy, maxAnisotropy 16) of a ground plane
// at a grazing angle on Mosaic and on lavapipe. The spec leaves the method to
// the implementation: Mosaic takes the spec's example (ceil(eta) trilinear
// probes along the major axis, raster/sampler.h), lavapipe its own, which
// blurs more along the major axis; where the checker is minified 16 times and
// more, both alias into stripes that differ pixel by pixel. So the images are
// compared twice:
// - as they are, with a loose tolerance (measured 2026-12-17, 192x128: RMSE
//   9.6, 11.4% of the pixels differ by more than 24 steps; Mosaic's trilinear
//   image against lavapipe's anisotropic one: RMSE 8.8, 7.0%, the aliasing
//   stripes weigh more than the lost detail);
// - after a 4x4 box filter, which keeps what anisotropy changes (the detail
//   along the minor axis in the distance) and drops the stripe phase: there
//   Mosaic's anisotropic image must be much closer to lavapipe's than its
//   trilinear image is (measured RMSE 2.6 against 5.0).
#include <gtest/gtest.h>

#include <cmath>

#include "render/render_fixture.h"
#include "tools/render/scenes.h"

using namespace mosaic_tools;

namespace {

// RMSE over RGB of the k x k box averages of two RGBA8 images.
double box_rmse(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, uint32_t w, uint32_t h, uint32_t k) {
  double sum = 0;
  uint64_t n = 0;
  for (uint32_t by = 0; by + k <= h; by += k)
    for (uint32_t bx = 0; bx + k <= w; bx += k)
      for (uint32_t c = 0; c < 3; ++c) {
        double d = 0;
        for (uint32_t y = by; y < by + k; ++y)
          for (uint32_t x = bx; x < bx + k; ++x) d += double(a[(y * w + x) * 4 + c]) - double(b[(y * w + x) * 4 + c]);
        d /= double(k * k);
        sum += d * d;
        ++n;
      }
  return std::sqrt(sum / double(n));
}

}  // namespace

TEST_F(Render, AnisotropicGroundPlane) {
  const Scene aniso = anisotropic_ground_plane_scene(16.0f), tri = anisotropic_ground_plane_scene(0.0f);
  SceneResult m = mosaic_->render(aniso), mt = mosaic_->render(tri), l = lavapipe_->render(aniso);
  for (const std::string& e : mosaic_->take_validation_errors()) ADD_FAILURE() << "validation: " << e;
  ASSERT_TRUE(m.ok && mt.ok && l.ok) << m.error << mt.error << l.error;
  namespace diff = mosaic::imagediff;
  const diff::CompareResult r = compare_images("aniso_ground_plane", aniso, m.rgba, l.rgba, {11.0, 15.0}, 24);
  // Information only (no tolerance): Mosaic's trilinear image against lavapipe's anisotropic one.
  diff::CompareResult rt;
  diff::CompareOptions opt;
  opt.threshold = 24;
  std::string err;
  EXPECT_TRUE(diff::compare_rgba8({mt.rgba.data(), aniso.width, aniso.height, size_t(aniso.width) * 4},
                                  {l.rgba.data(), aniso.width, aniso.height, size_t(aniso.width) * 4}, opt, rt, err))
      << err;
  const double box = box_rmse(m.rgba, l.rgba, aniso.width, aniso.height, 4);
  const double box_tri = box_rmse(mt.rgba, l.rgba, aniso.width, aniso.height, 4);
  std::printf("anisotropic vs lavapipe anisotropic: %s (Mosaic %.2f ms, lavapipe %.2f ms)\n",
              diff::describe(r).c_str(), m.median_ms(), l.median_ms());
  std::printf("Mosaic trilinear vs lavapipe anisotropic: %s\n", diff::describe(rt).c_str());
  std::printf("after a 4x4 box filter: anisotropic RMSE %.2f, trilinear RMSE %.2f\n", box, box_tri);
  EXPECT_LT(box, 3.5);
  EXPECT_LT(box, 0.65 * box_tri) << "the anisotropic image is not much closer to lavapipe's than trilinear is";
}
