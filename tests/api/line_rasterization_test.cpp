// VK_EXT_line_rasterization and wideLines as reported through the loader:
// the features Mosaic implements (tests/raster/line_test.cpp,
// tests/render/line_test.cpp) are on, smooth and stippled lines are off and
// cannot be enabled, and the limits say what raster/line_setup.cpp does.
#include "api/vk_fixture.h"

using namespace mosaic_test;

namespace {

class LineRasterization : public VkTest {
 protected:
  LineRasterization() { device_extensions_.push_back(VK_EXT_LINE_RASTERIZATION_EXTENSION_NAME); }
};

TEST_F(LineRasterization, Reported) {
  VkPhysicalDeviceLineRasterizationFeaturesEXT lf{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_LINE_RASTERIZATION_FEATURES_EXT};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &lf};
  vkGetPhysicalDeviceFeatures2(physical_, &f2);
  EXPECT_TRUE(f2.features.wideLines);
  EXPECT_TRUE(lf.rectangularLines);
  EXPECT_TRUE(lf.bresenhamLines);
  EXPECT_FALSE(lf.smoothLines);
  EXPECT_FALSE(lf.stippledRectangularLines);
  EXPECT_FALSE(lf.stippledBresenhamLines);
  EXPECT_FALSE(lf.stippledSmoothLines);
  VkPhysicalDeviceLineRasterizationPropertiesEXT lp{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_LINE_RASTERIZATION_PROPERTIES_EXT};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &lp};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  EXPECT_EQ(lp.lineSubPixelPrecisionBits, p2.properties.limits.subPixelPrecisionBits);  // both 1/256 pixel
  EXPECT_EQ(lp.lineSubPixelPrecisionBits, 8u);
  EXPECT_EQ(p2.properties.limits.lineWidthRange[0], 1.0f);
  EXPECT_EQ(p2.properties.limits.lineWidthRange[1], 255.0f);
  EXPECT_EQ(p2.properties.limits.lineWidthGranularity, 1.0f / 128.0f);
  EXPECT_TRUE(p2.properties.limits.strictLines);  // default lines are the rectangular ones
  // The extension's command resolves.
  EXPECT_NE(vkGetDeviceProcAddr(device_, "vkCmdSetLineStippleEXT"), nullptr);
}

TEST_F(LineRasterization, StippledAndSmoothLinesCannotBeEnabled) {
  float prio = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO, nullptr, 0, 0, 1, &prio};
  const char* ext = VK_EXT_LINE_RASTERIZATION_EXTENSION_NAME;
  for (int which = 0; which < 5; ++which) {
    VkPhysicalDeviceLineRasterizationFeaturesEXT lf{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_LINE_RASTERIZATION_FEATURES_EXT};
    lf.rectangularLines = VK_TRUE;
    lf.bresenhamLines = VK_TRUE;
    lf.smoothLines = which == 1;
    lf.stippledRectangularLines = which == 2;
    lf.stippledBresenhamLines = which == 3;
    lf.stippledSmoothLines = which == 4;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &lf};
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.enabledExtensionCount = 1;
    dci.ppEnabledExtensionNames = &ext;
    VkDevice dev = VK_NULL_HANDLE;
    const VkResult r = vkCreateDevice(physical_, &dci, nullptr, &dev);
    EXPECT_EQ(r, which == 0 ? VK_SUCCESS : VK_ERROR_FEATURE_NOT_PRESENT) << which;
    if (dev) vkDestroyDevice(dev, nullptr);
  }
  // Asking for unsupported features is invalid usage: the layer reports it.
  std::lock_guard<std::mutex> lock(messages_mutex_);
  validation_errors_.clear();
}

}  // namespace
