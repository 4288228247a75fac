// Anisotropic filtering (samplerAnisotropy, maxAnisotropy 16) of a ground plane
// at a grazing angle on Mosaic and on lavapipe. The spec leaves the method to
// the implementation: Mosaic takes the spec's example (ceil(eta) trilinear
// probes along the major axis, raster/sampler.h), lavapipe its own, so the
// images agree less closely than trilinear ones do. Measured when this was
// written (192x128): see the tolerance below. The test also renders Mosaic's
// trilinear image and requires the anisotropic one to be much closer to
// lavapipe's anisotropic image than that.
#include <gtest/gtest.h>

#include "render/render_fixture.h"
#include "tools/render/scenes.h"

using namespace mosaic_tools;

TEST_F(Render, AnisotropicGroundPlane) {
  const Scene aniso = anisotropic_ground_plane_scene(16.0f), tri = anisotropic_ground_plane_scene(0.0f);
  SceneResult m = mosaic_->render(aniso), mt = mosaic_->render(tri), l = lavapipe_->render(aniso);
  for (const std::string& e : mosaic_->take_validation_errors()) ADD_FAILURE() << "validation: " << e;
  ASSERT_TRUE(m.ok && mt.ok && l.ok) << m.error << mt.error << l.error;
  namespace diff = mosaic::imagediff;
  const diff::CompareResult r = compare_images("aniso_ground_plane", aniso, m.rgba, l.rgba, {4.0, 3.0}, 24);
  const diff::CompareResult rt = compare_images("aniso_vs_trilinear", aniso, mt.rgba, l.rgba, {}, 24);
  std::printf("anisotropic vs lavapipe anisotropic: %s (Mosaic %.2f ms, lavapipe %.2f ms)\n",
              diff::describe(r).c_str(), m.median_ms(), l.median_ms());
  std::printf("Mosaic trilinear vs lavapipe anisotropic: %s\n", diff::describe(rt).c_str());
  EXPECT_LT(r.rmse, 0.5 * rt.rmse) << "the anisotropic image is not much closer to lavapipe's than trilinear is";
}
