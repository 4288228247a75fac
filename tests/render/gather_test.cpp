// textureGather in fragment shaders on Mosaic and on lavapipe: the 2D forms
// (components, Offset, ConstOffsets) over the repeating checker quad, and a
// cube map's footprints across face edges. Pixels whose coordinate lies on a
// texel-centre boundary may pick the neighbouring footprint on either driver,
// and cube corners have no unique fourth texel (Mosaic averages the three the
// spec recommends), so up to 1% of the pixels may differ (none did when this
// was written); the rest must match exactly.
#include <gtest/gtest.h>

#include "render/render_fixture.h"
#include "tools/render/scenes.h"

using namespace mosaic_tools;

TEST_F(Render, Gather2D) {
  Scene s = textured_quad_scene(VK_FILTER_NEAREST);
  s.fragment_spirv = spirv("gather.frag");
  // Distinct values per texel and channel, so a wrong footprint position shows.
  for (size_t i = 0; i < s.texture.rgba.size(); ++i) s.texture.rgba[i] = uint8_t((i * 37 + (i >> 2) * 11) & 0xff);
  compare("gather_2d", s, {std::nullopt, 1.0});
}

TEST_F(Render, GatherCubeSeamless) {
  Scene s = cube_map_scene(1);
  s.fragment_spirv = spirv("gather_cube.frag");
  compare("gather_cube", s, {std::nullopt, 1.0});
}
