// Instance, physical device and device through the loader: identity, versions,
// proc-address rules, queues, features and limits as reported.
#include "api/vk_fixture.h"

using mosaic_test::VkTest;

TEST_F(VkTest, DeviceIdentity) {
  VkPhysicalDeviceProperties p;
  vkGetPhysicalDeviceProperties(physical_, &p);
  EXPECT_EQ(p.deviceType, VK_PHYSICAL_DEVICE_TYPE_CPU);
  EXPECT_EQ(VK_API_VERSION_MAJOR(p.apiVersion), 1u);
  EXPECT_EQ(VK_API_VERSION_MINOR(p.apiVersion), 3u);
  EXPECT_EQ(p.limits.subPixelPrecisionBits, 8u);
  VkPhysicalDeviceVulkan12Properties p12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES};
  VkPhysicalDeviceDriverProperties drv{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES, &p12};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &drv};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  EXPECT_STREQ(drv.driverName, "Mosaic");
  EXPECT_STREQ(p12.driverName, "Mosaic");
}

TEST_F(VkTest, QueueFamilyHasGraphicsComputeTransfer) {
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, nullptr);
  ASSERT_EQ(n, 1u);
  VkQueueFamilyProperties q;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, &q);
  VkQueueFlags want = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT | VK_QUEUE_TRANSFER_BIT;
  EXPECT_EQ(q.queueFlags & want, want);
  EXPECT_GE(q.queueCount, 1u);
}

TEST_F(VkTest, MemoryIsHostVisibleCoherentCached) {
  VkPhysicalDeviceMemoryProperties mp;
  vkGetPhysicalDeviceMemoryProperties(physical_, &mp);
  ASSERT_GE(mp.memoryTypeCount, 1u);
  VkMemoryPropertyFlags want =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
  EXPECT_EQ(mp.memoryTypes[0].propertyFlags & want, want);
  EXPECT_GT(mp.memoryHeaps[0].size, 0u);
}

class VkTestNoLayers : public VkTest {
 protected:
  VkTestNoLayers() { use_validation_ = false; }  // layers answer proc queries themselves
};

TEST_F(VkTestNoLayers, UnimplementedCommandsAreNull) {
  // What does not exist must come back NULL, not as a do-nothing stub. (Core
  // commands always exist, even those of unreported features such as
  // vkQueueBindSparse: extension_commands_test checks every one.)
  EXPECT_EQ(vkGetDeviceProcAddr(device_, "vkCmdBeginQueryIndexedEXT"), nullptr);  // no transform feedback
  EXPECT_EQ(vkGetDeviceProcAddr(device_, "vkNoSuchFunction"), nullptr);
  // Implemented ones are there.
  EXPECT_NE(vkGetDeviceProcAddr(device_, "vkCmdCopyBuffer"), nullptr);
  EXPECT_NE(vkGetDeviceProcAddr(device_, "vkQueueSubmit2"), nullptr);
  EXPECT_NE(vkGetDeviceProcAddr(device_, "vkCmdBeginQuery"), nullptr);
  EXPECT_NE(vkGetDeviceProcAddr(device_, "vkResetQueryPool"), nullptr);
}

TEST_F(VkTestNoLayers, DeviceExtensionCommandsNeedTheExtension) {
  // VK_KHR_copy_commands2 is exposed but not enabled on this device.
  EXPECT_EQ(vkGetDeviceProcAddr(device_, "vkCmdCopyBuffer2KHR"), nullptr);
  EXPECT_NE(vkGetDeviceProcAddr(device_, "vkCmdCopyBuffer2"), nullptr);
}

class VkTestWithExtension : public VkTest {
 protected:
  VkTestWithExtension() {
    use_validation_ = false;
    device_extensions_ = {"VK_KHR_copy_commands2"};
  }
};

TEST_F(VkTestWithExtension, EnabledExtensionCommandsAreThere) {
  EXPECT_NE(vkGetDeviceProcAddr(device_, "vkCmdCopyBuffer2KHR"), nullptr);
}

class VkTest10 : public VkTest {
 protected:
  VkTest10() {
    use_validation_ = false;
    api_version_ = VK_API_VERSION_1_0;
  }
};

TEST_F(VkTest10, NewerCoreCommandsHiddenOnOlderDevice) {
  // A device of an instance asking for 1.0 has no 1.3 device commands.
  EXPECT_EQ(vkGetDeviceProcAddr(device_, "vkCmdCopyBuffer2"), nullptr);
  EXPECT_NE(vkGetDeviceProcAddr(device_, "vkCmdCopyBuffer"), nullptr);
}

TEST_F(VkTest, ReportedFeaturesMatchImplementation) {
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
  VkPhysicalDeviceTimelineSemaphoreFeatures tl{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_TIMELINE_SEMAPHORE_FEATURES, &f12};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &tl};
  vkGetPhysicalDeviceFeatures2(physical_, &f2);
  EXPECT_TRUE(f12.timelineSemaphore);
  EXPECT_TRUE(tl.timelineSemaphore);  // the promoted structure agrees with Vulkan12Features
  EXPECT_TRUE(f13.synchronization2);
  EXPECT_TRUE(f13.privateData);
  EXPECT_TRUE(f2.features.geometryShader);  // api_geometry_shader_test
  EXPECT_TRUE(f2.features.tessellationShader);  // api_tessellation_test
  EXPECT_TRUE(f2.features.shaderTessellationAndGeometryPointSize);  // api_geometry_shader_test, api_tessellation_test
  EXPECT_TRUE(f2.features.fillModeNonSolid);
  EXPECT_TRUE(f13.dynamicRendering);
  EXPECT_TRUE(f2.features.shaderCullDistance);  // raster_ext_test CullDistance
  EXPECT_TRUE(f2.features.wideLines);  // render_line_test
}

TEST(DeviceCreation, UnsupportedFeatureIsRejected) {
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
  VkPhysicalDeviceFeatures f{};
  f.sparseBinding = VK_TRUE;  // not implemented
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.pEnabledFeatures = &f;
  VkDevice dev = VK_NULL_HANDLE;
  EXPECT_EQ(VK_ERROR_FEATURE_NOT_PRESENT, vkCreateDevice(pd, &dci, nullptr, &dev));
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  f13.textureCompressionASTC_HDR = VK_TRUE;  // not implemented
  dci.pEnabledFeatures = nullptr;
  dci.pNext = &f13;
  EXPECT_EQ(VK_ERROR_FEATURE_NOT_PRESENT, vkCreateDevice(pd, &dci, nullptr, &dev));
  // Extension feature structures are checked against what
  // vkGetPhysicalDeviceFeatures2 reports for the same structure type.
  VkPhysicalDeviceProvokingVertexFeaturesEXT pv{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROVOKING_VERTEX_FEATURES_EXT};
  pv.transformFeedbackPreservesProvokingVertex = VK_TRUE;  // no transform feedback
  dci.pNext = &pv;
  EXPECT_EQ(VK_ERROR_FEATURE_NOT_PRESENT, vkCreateDevice(pd, &dci, nullptr, &dev));
  VkPhysicalDevice4444FormatsFeaturesEXT f4444{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_4444_FORMATS_FEATURES_EXT};
  f4444.formatA4R4G4B4 = VK_TRUE;  // VK_EXT_4444_formats is not offered
  f13.textureCompressionASTC_HDR = VK_FALSE;
  f13.pNext = &f4444;
  dci.pNext = &f13;
  EXPECT_EQ(VK_ERROR_FEATURE_NOT_PRESENT, vkCreateDevice(pd, &dci, nullptr, &dev));
  // Supported extension features in the same chain create a device.
  VkPhysicalDeviceRobustness2FeaturesEXT r2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ROBUSTNESS_2_FEATURES_EXT};
  r2.nullDescriptor = VK_TRUE;
  pv.transformFeedbackPreservesProvokingVertex = VK_FALSE;
  pv.provokingVertexLast = VK_TRUE;
  pv.pNext = &r2;
  f13.pNext = &pv;
  f13.dynamicRendering = VK_TRUE;
  const char* exts[] = {"VK_EXT_provoking_vertex", "VK_EXT_robustness2"};
  dci.enabledExtensionCount = 2;
  dci.ppEnabledExtensionNames = exts;
  ASSERT_EQ(VK_SUCCESS, vkCreateDevice(pd, &dci, nullptr, &dev));
  vkDestroyDevice(dev, nullptr);
  dci.enabledExtensionCount = 0;
  const char* ext = "VK_KHR_no_such_extension";
  dci.pNext = nullptr;
  dci.enabledExtensionCount = 1;
  dci.ppEnabledExtensionNames = &ext;
  EXPECT_EQ(VK_ERROR_EXTENSION_NOT_PRESENT, vkCreateDevice(pd, &dci, nullptr, &dev));
  vkDestroyInstance(inst, nullptr);
}

TEST_F(VkTest, PrivateData) {
  VkPrivateDataSlotCreateInfo ci{VK_STRUCTURE_TYPE_PRIVATE_DATA_SLOT_CREATE_INFO};
  VkPrivateDataSlot slot;
  VK_CHECK(vkCreatePrivateDataSlot(device_, &ci, nullptr, &slot));
  uint64_t v = 1;
  vkGetPrivateData(device_, VK_OBJECT_TYPE_COMMAND_POOL, uint64_t(pool_), slot, &v);
  EXPECT_EQ(v, 0u);
  VK_CHECK(vkSetPrivateData(device_, VK_OBJECT_TYPE_COMMAND_POOL, uint64_t(pool_), slot, 0xfeed));
  vkGetPrivateData(device_, VK_OBJECT_TYPE_COMMAND_POOL, uint64_t(pool_), slot, &v);
  EXPECT_EQ(v, 0xfeedu);
  vkDestroyPrivateDataSlot(device_, slot, nullptr);
}

TEST_F(VkTest, ImageFormatQueriesRejectUnsupported) {
  VkImageFormatProperties p;
  // A YCbCr format is in the registry but not supported.
  EXPECT_EQ(VK_ERROR_FORMAT_NOT_SUPPORTED,
            vkGetPhysicalDeviceImageFormatProperties(physical_, VK_FORMAT_G8_B8_R8_3PLANE_420_UNORM, VK_IMAGE_TYPE_2D,
                                                     VK_IMAGE_TILING_OPTIMAL, VK_IMAGE_USAGE_TRANSFER_DST_BIT, 0, &p));
  // Depth formats have no linear tiling.
  EXPECT_EQ(VK_ERROR_FORMAT_NOT_SUPPORTED,
            vkGetPhysicalDeviceImageFormatProperties(physical_, VK_FORMAT_D32_SFLOAT, VK_IMAGE_TYPE_2D,
                                                     VK_IMAGE_TILING_LINEAR, VK_IMAGE_USAGE_TRANSFER_DST_BIT, 0, &p));
  // A usage whose feature is not reported for the format.
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(physical_, VK_FORMAT_R8G8B8A8_UNORM, &fp);
  if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT)) {
    EXPECT_EQ(VK_ERROR_FORMAT_NOT_SUPPORTED,
              vkGetPhysicalDeviceImageFormatProperties(physical_, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_TYPE_2D,
                                                       VK_IMAGE_TILING_OPTIMAL, VK_IMAGE_USAGE_STORAGE_BIT, 0, &p));
  }
  // Supported: transfer on an optimal RGBA8 image.
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceImageFormatProperties(
                            physical_, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL,
                            VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, 0, &p));
  EXPECT_EQ(p.maxExtent.width, 16384u);
  EXPECT_EQ(p.maxMipLevels, 15u);
  // Every format with reported features is accepted by the image query with those usages.
  for (int f = 1; f <= 184; ++f) {
    vkGetPhysicalDeviceFormatProperties(physical_, VkFormat(f), &fp);
    if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_TRANSFER_DST_BIT)) continue;
    EXPECT_EQ(VK_SUCCESS, vkGetPhysicalDeviceImageFormatProperties(physical_, VkFormat(f), VK_IMAGE_TYPE_2D,
                                                                   VK_IMAGE_TILING_OPTIMAL,
                                                                   VK_IMAGE_USAGE_TRANSFER_DST_BIT, 0, &p))
        << "format " << f;
  }
}

TEST_F(VkTest, DeviceMemoryBeyondTheHeapFails) {
  VkPhysicalDeviceMemoryProperties mp;
  vkGetPhysicalDeviceMemoryProperties(physical_, &mp);
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  mai.allocationSize = mp.memoryHeaps[0].size + 4096;
  mai.memoryTypeIndex = 0;
  VkDeviceMemory mem = VK_NULL_HANDLE;
  // The validation layer rightly flags an allocation over the heap size
  // (VUID-vkAllocateMemory-pAllocateInfo-01713); the test makes the call anyway
  // to check the result, and drops only that message.
  EXPECT_EQ(VK_ERROR_OUT_OF_DEVICE_MEMORY, vkAllocateMemory(device_, &mai, nullptr, &mem));
  EXPECT_EQ(mem, VK_NULL_HANDLE);
  std::lock_guard<std::mutex> lock(messages_mutex_);
  std::erase_if(validation_errors_, [](const std::string& m) { return m.find("01713") != std::string::npos; });
}
