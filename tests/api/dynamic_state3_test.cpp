// VK_EXT_extended_dynamic_state3 through the loader with the validation layer
// on. For each reported state: the same value static in one pipeline and set
// with vkCmdSet*EXT in another gives the same image, and values changed between
// draws of one command buffer (the first set before the pipeline is bound, so
// binding must keep it) give the pixels worked out here from the spec's
// rules (write masks, blend equations, sample counts, clipping, provoking
// vertices). Flat colours (point_size.vert, flat_color.frag) make every pixel exact.
#include <algorithm>

#include "api/dynamic_state3_util.h"

using namespace mosaic_test;
using namespace mosaic_test::eds3;

// Exactly the states with a DrawState field are reported; the others' commands
// are not exposed, and a device that asks for one is refused.
TEST_F(ExtendedDynamicState3, ReportedFeaturesCommandsAndProperty) {
  VkPhysicalDeviceExtendedDynamicState3FeaturesEXT f{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTENDED_DYNAMIC_STATE_3_FEATURES_EXT};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f};
  vkGetPhysicalDeviceFeatures2(physical_, &f2);
  EXPECT_TRUE(f.extendedDynamicState3TessellationDomainOrigin && f.extendedDynamicState3DepthClampEnable &&
              f.extendedDynamicState3PolygonMode && f.extendedDynamicState3RasterizationSamples &&
              f.extendedDynamicState3SampleMask && f.extendedDynamicState3AlphaToCoverageEnable &&
              f.extendedDynamicState3AlphaToOneEnable && f.extendedDynamicState3LogicOpEnable &&
              f.extendedDynamicState3ColorBlendEnable && f.extendedDynamicState3ColorBlendEquation &&
              f.extendedDynamicState3ColorWriteMask && f.extendedDynamicState3DepthClipEnable &&
              f.extendedDynamicState3ProvokingVertexMode && f.extendedDynamicState3LineRasterizationMode);
  EXPECT_FALSE(
      f.extendedDynamicState3RasterizationStream || f.extendedDynamicState3ConservativeRasterizationMode ||
      f.extendedDynamicState3ExtraPrimitiveOverestimationSize || f.extendedDynamicState3SampleLocationsEnable ||
      f.extendedDynamicState3ColorBlendAdvanced || f.extendedDynamicState3LineStippleEnable || f.extendedDynamicState3DepthClipNegativeOneToOne ||
      f.extendedDynamicState3ViewportWScalingEnable || f.extendedDynamicState3ViewportSwizzle ||
      f.extendedDynamicState3CoverageToColorEnable || f.extendedDynamicState3CoverageToColorLocation ||
      f.extendedDynamicState3CoverageModulationMode || f.extendedDynamicState3CoverageModulationTableEnable ||
      f.extendedDynamicState3CoverageModulationTable || f.extendedDynamicState3CoverageReductionMode ||
      f.extendedDynamicState3RepresentativeFragmentTestEnable || f.extendedDynamicState3ShadingRateImageEnable);
  VkPhysicalDeviceExtendedDynamicState3PropertiesEXT p{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTENDED_DYNAMIC_STATE_3_PROPERTIES_EXT};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  EXPECT_TRUE(p.dynamicPrimitiveTopologyUnrestricted);

  for (const char* name : {"vkCmdSetTessellationDomainOriginEXT", "vkCmdSetDepthClampEnableEXT",
                           "vkCmdSetPolygonModeEXT", "vkCmdSetRasterizationSamplesEXT", "vkCmdSetSampleMaskEXT",
                           "vkCmdSetAlphaToCoverageEnableEXT", "vkCmdSetAlphaToOneEnableEXT",
                           "vkCmdSetLogicOpEnableEXT", "vkCmdSetColorBlendEnableEXT", "vkCmdSetColorBlendEquationEXT",
                           "vkCmdSetColorWriteMaskEXT", "vkCmdSetDepthClipEnableEXT", "vkCmdSetProvokingVertexModeEXT",
                           "vkCmdSetLineRasterizationModeEXT"})
    EXPECT_NE(vkGetDeviceProcAddr(device_, name), nullptr) << name;
}

// Without the validation layer (which would rightly object to the asking):
// a device that asks for an unreported state is refused, and the commands of
// unreported states are NULL on a device with the extension.
TEST(ExtendedDynamicState3Device, UnreportedStatesRefusedAndNotExposed) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  VkInstance inst;
  ASSERT_EQ(VK_SUCCESS, vkCreateInstance(&ici, nullptr, &inst));
  uint32_t n = 1;
  VkPhysicalDevice pd;
  ASSERT_EQ(VK_SUCCESS, vkEnumeratePhysicalDevices(inst, &n, &pd));
  float prio = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO, nullptr, 0, 0, 1, &prio};
  VkPhysicalDeviceExtendedDynamicState3FeaturesEXT ask{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTENDED_DYNAMIC_STATE_3_FEATURES_EXT};
  ask.extendedDynamicState3LineStippleEnable = VK_TRUE;  // VK_EXT_line_rasterization is not there
  const char* ext = VK_EXT_EXTENDED_DYNAMIC_STATE_3_EXTENSION_NAME;
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &ask, 0, 1, &qci, 0, nullptr, 1, &ext};
  VkDevice dev = VK_NULL_HANDLE;
  EXPECT_EQ(VK_ERROR_FEATURE_NOT_PRESENT, vkCreateDevice(pd, &dci, nullptr, &dev));
  ask.extendedDynamicState3LineStippleEnable = VK_FALSE;
  ask.extendedDynamicState3ColorWriteMask = VK_TRUE;
  ASSERT_EQ(VK_SUCCESS, vkCreateDevice(pd, &dci, nullptr, &dev));
  EXPECT_NE(vkGetDeviceProcAddr(dev, "vkCmdSetColorWriteMaskEXT"), nullptr);
  for (const char* name :
       {"vkCmdSetLineStippleEnableEXT", "vkCmdSetRasterizationStreamEXT", "vkCmdSetDepthClipNegativeOneToOneEXT",
        "vkCmdSetColorBlendAdvancedEXT", "vkCmdSetViewportSwizzleNV"})
    EXPECT_EQ(vkGetDeviceProcAddr(dev, name), nullptr) << name;
  vkDestroyDevice(dev, nullptr);
  vkDestroyInstance(inst, nullptr);
}

// Write mask 0x5 writes R and B and leaves G and A as cleared; 0xA the reverse.
TEST_F(ExtendedDynamicState3, ColorWriteMask) {
  Spec st;
  st.blend.colorWriteMask = 0x5;
  Spec dy;
  dy.dynamic = {VK_DYNAMIC_STATE_COLOR_WRITE_MASK_EXT};  // the pipeline's 0xf is ignored
  VkPipeline ps = pipeline(st), pd = pipeline(dy);
  const auto full = rect(0, 0, kSize, kSize, 200);
  auto b = same_as_static(ps, pd, VK_SAMPLE_COUNT_1_BIT, kClear, full, [&](VkCommandBuffer cb) {
    VkColorComponentFlags m = 0x5;
    CmdSetColorWriteMaskEXT(cb, 0, 1, &m);
  });
  expect_pixels(
      b, [](int, int) { return rgba(200, 20, 0, 40); }, "mask 0x5");
  auto c = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    VkColorComponentFlags m = 0x5;
    CmdSetColorWriteMaskEXT(cb, 0, 1, &m);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    draw(cb, rect(0, 0, 16, kSize, 200));
    m = 0xA;
    CmdSetColorWriteMaskEXT(cb, 0, 1, &m);
    draw(cb, rect(16, 0, kSize, kSize, 200));
  });
  expect_pixels(
      c, [](int x, int) { return x < 16 ? rgba(200, 20, 0, 40) : rgba(10, 255, 30, 255); }, "0x5 then 0xA");
}

// Blending toggled and its equation changed per draw: ONE + ONE adds to the
// clear colour (saturating), REVERSE_SUBTRACT takes the source from it
// (clamping at 0), blending off writes the source.
TEST_F(ExtendedDynamicState3, ColorBlendEnableAndEquation) {
  Spec st;
  st.blend = {VK_TRUE,
              VK_BLEND_FACTOR_ONE,
              VK_BLEND_FACTOR_ONE,
              VK_BLEND_OP_ADD,
              VK_BLEND_FACTOR_ONE,
              VK_BLEND_FACTOR_ONE,
              VK_BLEND_OP_ADD,
              0xf};
  Spec dy;
  dy.dynamic = {VK_DYNAMIC_STATE_COLOR_BLEND_ENABLE_EXT, VK_DYNAMIC_STATE_COLOR_BLEND_EQUATION_EXT};
  VkPipeline ps = pipeline(st), pd = pipeline(dy);
  const VkColorBlendEquationEXT add{VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_ONE, VK_BLEND_OP_ADD,
                                    VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_ONE, VK_BLEND_OP_ADD};
  const VkColorBlendEquationEXT rsub{VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_ONE, VK_BLEND_OP_REVERSE_SUBTRACT,
                                     VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_ONE, VK_BLEND_OP_REVERSE_SUBTRACT};
  const auto full = rect(0, 0, kSize, kSize, 100);
  auto b = same_as_static(ps, pd, VK_SAMPLE_COUNT_1_BIT, kClear, full, [&](VkCommandBuffer cb) {
    VkBool32 on = VK_TRUE;
    CmdSetColorBlendEnableEXT(cb, 0, 1, &on);
    CmdSetColorBlendEquationEXT(cb, 0, 1, &add);
  });
  // Source (100, 255, 0, 255) on the clear colour (10, 20, 30, 40).
  expect_pixels(
      b, [](int, int) { return rgba(110, 255, 30, 255); }, "static and dynamic ADD");
  auto c = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    VkBool32 on = VK_TRUE, off = VK_FALSE;
    CmdSetColorBlendEnableEXT(cb, 0, 1, &on);
    CmdSetColorBlendEquationEXT(cb, 0, 1, &add);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    draw(cb, rect(0, 0, 10, kSize, 100));
    CmdSetColorBlendEquationEXT(cb, 0, 1, &rsub);
    draw(cb, rect(10, 0, 20, kSize, 100));
    CmdSetColorBlendEnableEXT(cb, 0, 1, &off);
    draw(cb, rect(20, 0, 30, kSize, 100));
  });
  expect_pixels(
      c,
      [](int x, int) {
        return x < 10   ? rgba(110, 255, 30, 255)
               : x < 20 ? rgba(0, 0, 30, 0)
               : x < 30 ? rgba(100, 255, 0, 255)
                        : kClearRgba;
      },
      "ADD, REVERSE_SUBTRACT, off");
}

// Logic op XOR (static) switched on and off: 240 ^ 10, 255 ^ 20, 0 ^ 30, 255 ^ 40.
TEST_F(ExtendedDynamicState3, LogicOpEnable) {
  Spec st;
  st.logic_op_enable = true;
  st.logic_op = VK_LOGIC_OP_XOR;
  Spec dy = st;  // logic op enabled, ignored: the command buffer's value counts
  dy.dynamic = {VK_DYNAMIC_STATE_LOGIC_OP_ENABLE_EXT};
  VkPipeline ps = pipeline(st), pd = pipeline(dy);
  const auto full = rect(0, 0, kSize, kSize, 240);
  auto b = same_as_static(ps, pd, VK_SAMPLE_COUNT_1_BIT, kClear, full,
                          [&](VkCommandBuffer cb) { CmdSetLogicOpEnableEXT(cb, VK_TRUE); });
  const uint32_t xored = rgba(240 ^ 10, 255 ^ 20, 0 ^ 30, 255 ^ 40);
  expect_pixels(
      b, [&](int, int) { return xored; }, "XOR");
  auto c = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    CmdSetLogicOpEnableEXT(cb, VK_FALSE);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    draw(cb, rect(0, 0, 16, kSize, 240));
    CmdSetLogicOpEnableEXT(cb, VK_TRUE);
    draw(cb, rect(16, 0, kSize, kSize, 240));
  });
  expect_pixels(
      c, [&](int x, int) { return x < 16 ? rgba(240, 255, 0, 255) : xored; }, "off then XOR");
}

// At 4 samples, sample masks 0x1, 0x3 and 0xF resolve to 1/4, 1/2 and all of
// the red 200 on black; the rasterization sample count comes from the command buffer.
TEST_F(ExtendedDynamicState3, SampleMaskAndRasterizationSamples) {
  Spec st;
  st.samples = VK_SAMPLE_COUNT_4_BIT;
  st.sample_mask = 0x1;
  Spec dy;
  dy.dynamic = {VK_DYNAMIC_STATE_SAMPLE_MASK_EXT, VK_DYNAMIC_STATE_RASTERIZATION_SAMPLES_EXT};
  // The pipeline's count is ignored, but the validation layer (1.3.239) checks
  // it against the attachments all the same (VUID-vkCmdDraw-colorAttachmentCount-06188);
  // ExtendedDynamicState3Unchecked.RasterizationSamplesFromTheCommandBuffer gives it 1.
  dy.samples = VK_SAMPLE_COUNT_4_BIT;
  VkPipeline ps = pipeline(st), pd = pipeline(dy);
  const VkClearColorValue black{};
  const auto full = rect(0, 0, kSize, kSize, 200);
  auto b = same_as_static(ps, pd, VK_SAMPLE_COUNT_4_BIT, black, full, [&](VkCommandBuffer cb) {
    CmdSetRasterizationSamplesEXT(cb, VK_SAMPLE_COUNT_4_BIT);
    VkSampleMask m = 0x1;
    CmdSetSampleMaskEXT(cb, VK_SAMPLE_COUNT_4_BIT, &m);
  });
  auto c = render(VK_SAMPLE_COUNT_4_BIT, black, [&](VkCommandBuffer cb) {
    CmdSetRasterizationSamplesEXT(cb, VK_SAMPLE_COUNT_4_BIT);
    const VkSampleMask masks[3] = {0x1, 0x3, 0xf};
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    for (int i = 0; i < 3; ++i) {
      CmdSetSampleMaskEXT(cb, VK_SAMPLE_COUNT_4_BIT, &masks[i]);
      draw(cb, rect(10 * i, 0, 10 * i + 10, kSize, 200));
    }
  });
  ASSERT_EQ(c.size(), size_t(kSize * kSize));
  for (int y = 0; y < int(kSize); y += 7)
    for (int x = 0; x < int(kSize); ++x) {
      const uint8_t want = x < 10 ? 50 : x < 20 ? 100 : x < 30 ? 200 : 0;
      EXPECT_EQ(channel(c[size_t(y) * kSize + x], 0), want) << x << "," << y;
      if (y == 0) {
        EXPECT_EQ(channel(b[size_t(y) * kSize + x], 0), 50) << x;
      }
    }
}

// Alpha 0.5 at 4 samples covers 2 of them with alpha-to-coverage (red 200
// resolves to 100), all 4 without.
TEST_F(ExtendedDynamicState3, AlphaToCoverageEnable) {
  Spec st;
  st.samples = VK_SAMPLE_COUNT_4_BIT;
  st.alpha_to_coverage = true;
  Spec dy;
  dy.samples = VK_SAMPLE_COUNT_4_BIT;
  dy.dynamic = {VK_DYNAMIC_STATE_ALPHA_TO_COVERAGE_ENABLE_EXT};
  VkPipeline ps = pipeline(st), pd = pipeline(dy);
  const VkClearColorValue black{};
  const auto full = rect(0, 0, kSize, kSize, 200, 0.5f, 0.5f);
  auto b = same_as_static(ps, pd, VK_SAMPLE_COUNT_4_BIT, black, full,
                          [&](VkCommandBuffer cb) { CmdSetAlphaToCoverageEnableEXT(cb, VK_TRUE); });
  auto c = render(VK_SAMPLE_COUNT_4_BIT, black, [&](VkCommandBuffer cb) {
    CmdSetAlphaToCoverageEnableEXT(cb, VK_TRUE);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    draw(cb, rect(0, 0, 16, kSize, 200, 0.5f, 0.5f));
    CmdSetAlphaToCoverageEnableEXT(cb, VK_FALSE);
    draw(cb, rect(16, 0, kSize, kSize, 200, 0.5f, 0.5f));
  });
  ASSERT_EQ(c.size(), size_t(kSize * kSize));
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x) {
      EXPECT_EQ(channel(c[size_t(y) * kSize + x], 0), x < 16 ? 100 : 200) << x << "," << y;
      EXPECT_EQ(channel(b[size_t(y) * kSize + x], 0), 100) << x << "," << y;
    }
}

// Alpha-to-one writes alpha 1 in place of the shader's 51/255.
TEST_F(ExtendedDynamicState3, AlphaToOneEnable) {
  Spec st;
  st.alpha_to_one = true;
  Spec dy = st;  // alpha to one on, ignored
  dy.dynamic = {VK_DYNAMIC_STATE_ALPHA_TO_ONE_ENABLE_EXT};
  VkPipeline ps = pipeline(st), pd = pipeline(dy);
  const float alpha = 51 / 255.0f;
  const auto full = rect(0, 0, kSize, kSize, 200, 0.5f, alpha);
  auto b = same_as_static(ps, pd, VK_SAMPLE_COUNT_1_BIT, kClear, full,
                          [&](VkCommandBuffer cb) { CmdSetAlphaToOneEnableEXT(cb, VK_TRUE); });
  expect_pixels(
      b, [](int, int) { return rgba(200, 255, 0, 255); }, "alpha to one");
  auto c = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    CmdSetAlphaToOneEnableEXT(cb, VK_FALSE);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    draw(cb, rect(0, 0, 16, kSize, 200, 0.5f, alpha));
    CmdSetAlphaToOneEnableEXT(cb, VK_TRUE);
    draw(cb, rect(16, 0, kSize, kSize, 200, 0.5f, alpha));
  });
  expect_pixels(
      c, [](int x, int) { return x < 16 ? rgba(200, 255, 0, 51) : rgba(200, 255, 0, 255); }, "off then on");
}

// FILL covers the rectangle; LINE only its edges (the same pixels as a static
// LINE pipeline); POINT exactly the pixels whose centres the vertices are on.
TEST_F(ExtendedDynamicState3, PolygonMode) {
  Spec st;
  st.polygon_mode = VK_POLYGON_MODE_LINE;
  Spec dy = st;  // LINE, ignored
  dy.dynamic = {VK_DYNAMIC_STATE_POLYGON_MODE_EXT};
  VkPipeline ps = pipeline(st), pd = pipeline(dy);
  const auto box = rect(4, 4, 28, 28, 200);
  auto b = same_as_static(ps, pd, VK_SAMPLE_COUNT_1_BIT, kClear, box,
                          [&](VkCommandBuffer cb) { CmdSetPolygonModeEXT(cb, VK_POLYGON_MODE_LINE); });
  const uint32_t drawn = rgba(200, 255, 0, 255);
  int lines = 0;
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x)
      if (b[size_t(y) * kSize + x] == drawn) {
        ++lines;
        EXPECT_TRUE(inside(x, y, 3, 3, 29, 29)) << "line pixel outside the rectangle: " << x << "," << y;
      }
  // The four sides and the diagonal: about 5 x 24 pixels, far fewer than the 576 filled.
  EXPECT_GT(lines, 4 * 20);
  EXPECT_LT(lines, 6 * 26);
  EXPECT_NE(b[size_t(8) * kSize + 10], drawn);  // inside, off the diagonal and the sides

  auto pix = [](float x, float y, uint32_t red) { return vert(x, y, red); };
  auto c = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    CmdSetPolygonModeEXT(cb, VK_POLYGON_MODE_FILL);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    draw(cb, rect(0, 0, 16, 16, 100));
    CmdSetPolygonModeEXT(cb, VK_POLYGON_MODE_POINT);
    draw(cb, {pix(20.5f, 4.5f, 200), pix(28.5f, 4.5f, 200), pix(20.5f, 12.5f, 200)});
  });
  expect_pixels(
      c,
      [](int x, int y) {
        if (x < 16 && y < 16) return rgba(100, 255, 0, 255);
        if ((x == 20 && y == 4) || (x == 28 && y == 4) || (x == 20 && y == 12)) return rgba(200, 255, 0, 255);
        return kClearRgba;
      },
      "FILL then POINT");
}

// Line rasterization mode (with VK_EXT_line_rasterization): a segment of slope
// about 1/2 is one pixel per column in Bresenham mode (the diamond-exit rule)
// and sometimes two in rectangular mode (a band one pixel wide). Dynamic gives
// each static pipeline's image, and the mode switches between two draws.
TEST_F(ExtendedDynamicState3, LineRasterizationMode) {
  VkPipelineRasterizationLineStateCreateInfoEXT bres{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_LINE_STATE_CREATE_INFO_EXT};
  bres.lineRasterizationMode = VK_LINE_RASTERIZATION_MODE_BRESENHAM_EXT;
  VkPipelineRasterizationLineStateCreateInfoEXT rect = bres;
  rect.lineRasterizationMode = VK_LINE_RASTERIZATION_MODE_RECTANGULAR_EXT;
  Spec sb;
  sb.topology = VK_PRIMITIVE_TOPOLOGY_LINE_LIST;
  sb.rasterization_next = &bres;
  Spec sr = sb;
  sr.rasterization_next = &rect;
  Spec dy = sr;  // rectangular, ignored
  dy.dynamic = {VK_DYNAMIC_STATE_LINE_RASTERIZATION_MODE_EXT};
  VkPipeline pb = pipeline(sb), pr = pipeline(sr), pd = pipeline(dy);
  const std::vector<FlatVertex> upper = {vert(2.3f, 3.1f, 200), vert(29.6f, 17.4f, 200)};
  const std::vector<FlatVertex> lower = {vert(2.3f, 15.1f, 100), vert(29.6f, 29.4f, 100)};
  auto b = same_as_static(pb, pd, VK_SAMPLE_COUNT_1_BIT, kClear, upper, [&](VkCommandBuffer cb) {
    CmdSetLineRasterizationModeEXT(cb, VK_LINE_RASTERIZATION_MODE_BRESENHAM_EXT);
  });
  auto r = same_as_static(pr, pd, VK_SAMPLE_COUNT_1_BIT, kClear, lower, [&](VkCommandBuffer cb) {
    CmdSetLineRasterizationModeEXT(cb, VK_LINE_RASTERIZATION_MODE_RECTANGULAR_EXT);
  });
  int two = 0;
  for (int x = 4; x < 28; ++x) {
    int nb = 0, nr = 0;
    for (int y = 0; y < int(kSize); ++y) {
      nb += b[size_t(y) * kSize + x] == rgba(200, 255, 0, 255);
      nr += r[size_t(y) * kSize + x] == rgba(100, 255, 0, 255);
    }
    EXPECT_EQ(nb, 1) << "Bresenham column " << x;
    EXPECT_GE(nr, 1) << "rectangular column " << x;
    two += nr == 2;
  }
  EXPECT_GT(two, 0) << "rectangular lines are a band, not one pixel per column";
  // Both modes in one command buffer, the mode set between the draws.
  auto both = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    CmdSetLineRasterizationModeEXT(cb, VK_LINE_RASTERIZATION_MODE_BRESENHAM_EXT);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    draw(cb, upper);
    CmdSetLineRasterizationModeEXT(cb, VK_LINE_RASTERIZATION_MODE_RECTANGULAR_EXT);
    draw(cb, lower);
  });
  expect_pixels(
      both,
      [&](int x, int y) {
        const uint32_t lo = r[size_t(y) * kSize + x];
        return lo != kClearRgba ? lo : b[size_t(y) * kSize + x];
      },
      "Bresenham then rectangular");
}

// A rectangle at z = 1.5, beyond the far plane: clipped without depth clamp,
// drawn with it, since without VK_EXT_depth_clip_enable state clipping is on
// exactly when the (dynamic) clamp is off.
TEST_F(ExtendedDynamicState3, DepthClampEnable) {
  Spec st;
  st.depth_clamp = true;
  Spec dy = st;  // clamp on, ignored
  dy.dynamic = {VK_DYNAMIC_STATE_DEPTH_CLAMP_ENABLE_EXT};
  VkPipeline ps = pipeline(st), pd = pipeline(dy);
  const auto far = rect(0, 0, kSize, kSize, 200, 1.5f);
  auto b = same_as_static(ps, pd, VK_SAMPLE_COUNT_1_BIT, kClear, far,
                          [&](VkCommandBuffer cb) { CmdSetDepthClampEnableEXT(cb, VK_TRUE); });
  expect_pixels(
      b, [](int, int) { return rgba(200, 255, 0, 255); }, "clamped");
  auto c = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    CmdSetDepthClampEnableEXT(cb, VK_FALSE);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    draw(cb, rect(0, 0, 16, kSize, 200, 1.5f));
    CmdSetDepthClampEnableEXT(cb, VK_TRUE);
    draw(cb, rect(16, 0, kSize, kSize, 200, 1.5f));
  });
  expect_pixels(
      c, [](int x, int) { return x < 16 ? kClearRgba : rgba(200, 255, 0, 255); }, "clipped then clamped");
}

// Depth clipping set apart from clamping (off): the far rectangle is clipped
// with clipping on and drawn with it off.
TEST_F(ExtendedDynamicState3, DepthClipEnable) {
  VkPipelineRasterizationDepthClipStateCreateInfoEXT off{
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_DEPTH_CLIP_STATE_CREATE_INFO_EXT};
  off.depthClipEnable = VK_FALSE;
  Spec st;
  st.rasterization_next = &off;
  Spec dy = st;  // clipping off, ignored
  dy.dynamic = {VK_DYNAMIC_STATE_DEPTH_CLIP_ENABLE_EXT};
  VkPipeline ps = pipeline(st), pd = pipeline(dy);
  const auto far = rect(0, 0, kSize, kSize, 200, 1.5f);
  auto b = same_as_static(ps, pd, VK_SAMPLE_COUNT_1_BIT, kClear, far,
                          [&](VkCommandBuffer cb) { CmdSetDepthClipEnableEXT(cb, VK_FALSE); });
  expect_pixels(
      b, [](int, int) { return rgba(200, 255, 0, 255); }, "not clipped");
  auto c = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    CmdSetDepthClipEnableEXT(cb, VK_TRUE);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    draw(cb, rect(0, 0, 16, kSize, 200, 1.5f));
    CmdSetDepthClipEnableEXT(cb, VK_FALSE);
    draw(cb, rect(16, 0, kSize, kSize, 200, 1.5f));
  });
  expect_pixels(
      c, [](int x, int) { return x < 16 ? kClearRgba : rgba(200, 255, 0, 255); }, "clipped then not");
}

// Flat colour from the first vertex (red 10) or the last (red 30).
TEST_F(ExtendedDynamicState3, ProvokingVertexMode) {
  VkPipelineRasterizationProvokingVertexStateCreateInfoEXT last{
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_PROVOKING_VERTEX_STATE_CREATE_INFO_EXT};
  last.provokingVertexMode = VK_PROVOKING_VERTEX_MODE_LAST_VERTEX_EXT;
  Spec st;
  st.rasterization_next = &last;
  Spec dy = st;  // last vertex, ignored
  dy.dynamic = {VK_DYNAMIC_STATE_PROVOKING_VERTEX_MODE_EXT};
  VkPipeline ps = pipeline(st), pd = pipeline(dy);
  auto tri = [](int x0) {
    return std::vector<FlatVertex>{vert(float(x0), 0, 10), vert(float(x0 + 16), 0, 20),
                                   vert(float(x0), float(kSize), 30)};
  };
  auto a = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, ps);
    draw(cb, tri(0));
  });
  auto b = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    CmdSetProvokingVertexModeEXT(cb, VK_PROVOKING_VERTEX_MODE_LAST_VERTEX_EXT);
    draw(cb, tri(0));
  });
  EXPECT_EQ(a, b);
  auto c = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    CmdSetProvokingVertexModeEXT(cb, VK_PROVOKING_VERTEX_MODE_FIRST_VERTEX_EXT);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    draw(cb, tri(0));
    CmdSetProvokingVertexModeEXT(cb, VK_PROVOKING_VERTEX_MODE_LAST_VERTEX_EXT);
    draw(cb, tri(16));
  });
  // Pixels well inside each triangle (x - x0 + y < 16 with margin).
  for (int y = 2; y < 10; ++y)
    for (int x0 : {0, 16}) {
      const int x = x0 + 2;
      EXPECT_EQ(c[size_t(y) * kSize + x], rgba(x0 ? 30 : 10, 255, 0, 255)) << x << "," << y;
      if (!x0) {
        EXPECT_EQ(b[size_t(y) * kSize + x], rgba(30, 255, 0, 255)) << x << "," << y;
      }
    }
}

// dynamicPrimitiveTopologyUnrestricted: a triangle-list pipeline draws a line
// list and a point list, the same pixels as pipelines made for them.
TEST_F(ExtendedDynamicState3, TopologyOfAnotherClass) {
  Spec dy;
  dy.dynamic = {VK_DYNAMIC_STATE_PRIMITIVE_TOPOLOGY};
  Spec lines_spec, points_spec;
  lines_spec.topology = VK_PRIMITIVE_TOPOLOGY_LINE_LIST;
  points_spec.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
  VkPipeline pd = pipeline(dy), pl = pipeline(lines_spec), pp = pipeline(points_spec);
  auto pix = [](float x, float y, uint32_t red) { return vert(x, y, red); };
  const std::vector<FlatVertex> line = {pix(3.5f, 4.5f, 100), pix(28.5f, 4.5f, 100)};
  const std::vector<FlatVertex> points = {pix(5.5f, 20.5f, 200), pix(9.5f, 24.5f, 200), pix(13.5f, 28.5f, 200)};
  auto a = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pl);
    draw(cb, line);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pp);
    draw(cb, points);
  });
  auto b = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    vkCmdSetPrimitiveTopology(cb, VK_PRIMITIVE_TOPOLOGY_LINE_LIST);
    draw(cb, line);
    vkCmdSetPrimitiveTopology(cb, VK_PRIMITIVE_TOPOLOGY_POINT_LIST);
    draw(cb, points);
  });
  EXPECT_EQ(a, b);
  // The line runs along row 4 from pixel 3 to pixel 27 or 28; the points are one pixel each.
  ASSERT_EQ(b.size(), size_t(kSize * kSize));
  int line_pixels = 0;
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x) {
      const uint32_t p = b[size_t(y) * kSize + x];
      const bool point = (x == 5 && y == 20) || (x == 9 && y == 24) || (x == 13 && y == 28);
      if (point) {
        EXPECT_EQ(p, rgba(200, 255, 0, 255)) << x << "," << y;
      } else if (y == 4 && x >= 4 && x <= 27) {
        EXPECT_EQ(p, rgba(100, 255, 0, 255)) << x << "," << y;
      } else if (y != 4) {
        EXPECT_EQ(p, kClearRgba) << x << "," << y;
      }
      line_pixels += y == 4 && p == rgba(100, 255, 0, 255);
    }
  EXPECT_GE(line_pixels, 24);
  EXPECT_LE(line_pixels, 26);
}

// The evaluation stage maps the domain corners (1,0,0), (0,1,0), (0,0,1) to
// p0, p1, p2, which run clockwise on screen (y down). The corners in that order
// run clockwise in the upper-left domain and counter-clockwise in the
// lower-left one, and the generated triangles (Ccw) keep that orientation on
// screen exactly with the lower-left origin (tessellation_test's rule): so with
// back faces culled the patch is drawn with the upper-left origin only.
TEST_F(ExtendedDynamicState3, TessellationDomainOrigin) {
  Spec upper, lower, dy;
  upper.tessellation = lower.tessellation = dy.tessellation = true;
  upper.cull = lower.cull = dy.cull = VK_CULL_MODE_BACK_BIT;
  lower.lower_left = true;
  dy.dynamic = {VK_DYNAMIC_STATE_TESSELLATION_DOMAIN_ORIGIN_EXT};
  VkPipeline pu = pipeline(upper), pl = pipeline(lower), pd = pipeline(dy);
  const float levels[8] = {3.2f, 5.0f, 2.0f, 0, 4.5f, 0, 0, 0};
  auto patch = [](uint32_t red) {
    return std::vector<FlatVertex>{vert(1.25f, 2.25f, red), vert(30.25f, 5.25f, red), vert(6.25f, 28.25f, red)};
  };
  auto one = [&](VkPipeline p, int origin) {
    return render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
      vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
      vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, 0, sizeof(levels), levels);
      if (origin >= 0) CmdSetTessellationDomainOriginEXT(cb, VkTessellationDomainOrigin(origin));
      draw(cb, patch(100));
    });
  };
  auto su = one(pu, -1), sl = one(pl, -1);
  EXPECT_EQ(su, one(pd, VK_TESSELLATION_DOMAIN_ORIGIN_UPPER_LEFT));
  EXPECT_EQ(sl, one(pd, VK_TESSELLATION_DOMAIN_ORIGIN_LOWER_LEFT));
  const uint32_t drawn = rgba(100, 255, 0, 255);
  const auto count = [&](const std::vector<uint32_t>& img) { return std::count(img.begin(), img.end(), drawn); };
  EXPECT_GT(count(su), 200);  // about half the target
  EXPECT_EQ(count(sl), 0);
  // Lower-left (culled, red 200) then upper-left (red 100) in one command buffer.
  auto c = render(VK_SAMPLE_COUNT_1_BIT, kClear, [&](VkCommandBuffer cb) {
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, 0, sizeof(levels), levels);
    CmdSetTessellationDomainOriginEXT(cb, VK_TESSELLATION_DOMAIN_ORIGIN_LOWER_LEFT);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    draw(cb, patch(200));
    CmdSetTessellationDomainOriginEXT(cb, VK_TESSELLATION_DOMAIN_ORIGIN_UPPER_LEFT);
    draw(cb, patch(100));
  });
  EXPECT_EQ(c, su);
}

// Graphics pipeline libraries carry their parts' dynamic states through a
// link: the polygon mode (pre-rasterization) and the write mask (fragment
// output) set on the linked pipeline give the monolithic static pipeline's image.
TEST_F(ExtendedDynamicState3, LinkedLibrariesKeepDynamicStates) {
  Spec st;
  st.polygon_mode = VK_POLYGON_MODE_LINE;
  st.blend.colorWriteMask = 0x5;
  std::vector<VkPipeline> libs;
  for (VkGraphicsPipelineLibraryFlagsEXT part : {VK_GRAPHICS_PIPELINE_LIBRARY_VERTEX_INPUT_INTERFACE_BIT_EXT,
                                                 VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT,
                                                 VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_SHADER_BIT_EXT,
                                                 VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_OUTPUT_INTERFACE_BIT_EXT}) {
    Spec l;
    l.library_parts = part;
    l.dynamic = {VK_DYNAMIC_STATE_POLYGON_MODE_EXT, VK_DYNAMIC_STATE_COLOR_WRITE_MASK_EXT};
    libs.push_back(pipeline(l));
  }
  VkPipeline ps = pipeline(st), pl = link(libs);
  const auto box = rect(4, 4, 28, 28, 200);
  auto b = same_as_static(ps, pl, VK_SAMPLE_COUNT_1_BIT, kClear, box, [&](VkCommandBuffer cb) {
    CmdSetPolygonModeEXT(cb, VK_POLYGON_MODE_LINE);
    VkColorComponentFlags m = 0x5;
    CmdSetColorWriteMaskEXT(cb, 0, 1, &m);
  });
  const auto n = std::count(b.begin(), b.end(), rgba(200, 20, 0, 40));
  EXPECT_GT(n, 4 * 20);
  EXPECT_LT(n, 6 * 26);
  EXPECT_EQ(n + std::count(b.begin(), b.end(), kClearRgba), long(kSize * kSize));
}

// Without the validation layer (it rightly rejects them first): a dynamic
// state whose feature is not reported makes pipeline creation fail cleanly.
class ExtendedDynamicState3Unchecked : public ExtendedDynamicState3 {
 protected:
  ExtendedDynamicState3Unchecked() { use_validation_ = false; }
};

TEST_F(ExtendedDynamicState3Unchecked, UnreportedDynamicStateFailsPipelineCreation) {
  for (VkDynamicState d :
       {VK_DYNAMIC_STATE_LINE_STIPPLE_ENABLE_EXT, VK_DYNAMIC_STATE_RASTERIZATION_STREAM_EXT,
        VK_DYNAMIC_STATE_DEPTH_CLIP_NEGATIVE_ONE_TO_ONE_EXT, VK_DYNAMIC_STATE_COLOR_BLEND_ADVANCED_EXT}) {
    Spec s;
    s.dynamic = {d};
    s.expect = VK_ERROR_UNKNOWN;
    EXPECT_EQ(pipeline(s), VK_NULL_HANDLE) << int(d);
  }
}

// A pipeline that says 1 sample, with the count dynamic, draws into a 4-sample
// target as a static 4-sample pipeline does (sample mask 0x3: half the red 200).
TEST_F(ExtendedDynamicState3Unchecked, RasterizationSamplesFromTheCommandBuffer) {
  Spec st;
  st.samples = VK_SAMPLE_COUNT_4_BIT;
  st.sample_mask = 0x3;
  Spec dy = st;
  dy.samples = VK_SAMPLE_COUNT_1_BIT;
  dy.dynamic = {VK_DYNAMIC_STATE_RASTERIZATION_SAMPLES_EXT};
  VkPipeline ps = pipeline(st), pd = pipeline(dy);
  const auto full = rect(0, 0, kSize, kSize, 200);
  auto b = same_as_static(ps, pd, VK_SAMPLE_COUNT_4_BIT, {}, full,
                          [&](VkCommandBuffer cb) { CmdSetRasterizationSamplesEXT(cb, VK_SAMPLE_COUNT_4_BIT); });
  ASSERT_EQ(b.size(), size_t(kSize * kSize));
  for (uint32_t p : b) EXPECT_EQ(channel(p, 0), 100);
}
