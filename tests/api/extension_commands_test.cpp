// Every exposed extension works by name: with all of them enabled (the
// validation layer on), each command an exposed extension brings resolves to
// a function, and each extension the device lists is one Mosaic means to
// expose. The command list is generated from vk.xml with the ICD's own table
// (icd/gen/gen_entrypoints.py), so a listed extension whose commands are not
// all implemented fails here.
#include <set>
#include <string>

#include "api/vk_fixture.h"
#include "extension_commands.h"

using namespace mosaic_test;

namespace {

class ExtensionCommands : public VkTest {
 protected:
  ExtensionCommands() {
    uint32_t n = 0;
    vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr);
    instance_list_.resize(n);
    vkEnumerateInstanceExtensionProperties(nullptr, &n, instance_list_.data());
    // Mosaic's instance extensions that need no display to enable.
    for (const VkExtensionProperties& e : instance_list_)
      if (std::string(e.extensionName) == "VK_KHR_surface" || std::string(e.extensionName) == "VK_EXT_headless_surface" ||
          std::string(e.extensionName) == "VK_KHR_get_surface_capabilities2")
        instance_extensions_.push_back(e.extensionName);
  }
  void SetUp() override {
    // The device's extensions are only known once there is an instance: ask a
    // throwaway one, then create the fixture's device with all of them.
    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.apiVersion = VK_API_VERSION_1_3;
    ici.pApplicationInfo = &app;
    VkInstance probe = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateInstance(&ici, nullptr, &probe), VK_SUCCESS);
    uint32_t count = 1;
    VkPhysicalDevice pd = VK_NULL_HANDLE;
    vkEnumeratePhysicalDevices(probe, &count, &pd);
    uint32_t n = 0;
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
    device_list_.resize(n);
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, device_list_.data());
    // Some extensions require their feature on when enabled (e.g. drawIndirectCount
    // with VK_KHR_draw_indirect_count): enable every feature the device reports.
    f2_.pNext = &f11_, f11_.pNext = &f12_, f12_.pNext = &f13_;
    vkGetPhysicalDeviceFeatures2(pd, &f2_);
    vkDestroyInstance(probe, nullptr);
    device_features_chain_ = &f2_;
    for (const VkExtensionProperties& e : device_list_) device_extensions_.push_back(e.extensionName);
    VkTest::SetUp();
  }
  std::vector<VkExtensionProperties> instance_list_, device_list_;
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan11Features f11_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES};
  VkPhysicalDeviceVulkan12Features f12_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
};

TEST_F(ExtensionCommands, EveryCommandOfEveryExposedExtensionResolves) {
  ASSERT_NE(device_, VK_NULL_HANDLE);
  std::set<std::string> listed;
  for (const VkExtensionProperties& e : device_list_) listed.insert(e.extensionName);
  int checked = 0;
  for (const MosaicExtensionCommand& c : kMosaicExtensionCommands) {
    if (!c.device_extension) continue;
    ASSERT_TRUE(listed.count(c.extension)) << c.extension << " has commands but is not listed by the device";
    // Physical-device commands come through the instance; the rest through the device.
    PFN_vkVoidFunction f = vkGetDeviceProcAddr(device_, c.command);
    if (!f) f = vkGetInstanceProcAddr(instance_, c.command);
    EXPECT_NE(f, nullptr) << c.extension << ": " << c.command;
    ++checked;
  }
  std::printf("%zu device extensions enabled, %d of their commands resolve\n", listed.size(), checked);
  EXPECT_GT(checked, 30);
}

// Core commands whose every use is invalid on Mosaic's device (a group of
// one, no sparse binding, no Y'CbCr conversion): they must still behave, so
// these run without the validation layer, which would rightly object.
class CoreCommandsWithoutTheirFeature : public VkTest {
 protected:
  CoreCommandsWithoutTheirFeature() { use_validation_ = false; }
};

// The version's own commands resolve whatever the features: the loader and
// programs (vkd3d resolves vkQueueBindSparse up front) rely on every 1.0-1.3
// command existing; those of unreported features fail at call time instead.
TEST_F(CoreCommandsWithoutTheirFeature, EveryCoreCommandResolves) {
  ASSERT_NE(device_, VK_NULL_HANDLE);
  int checked = 0;
  for (const MosaicCoreCommand& c : kMosaicCoreCommands) {
    // The loader's vkGetInstanceProcAddr answers every core command with a
    // trampoline (and the validation layer, off here, every device command
    // with its own), so device commands are asked of the device, where the
    // loader hands out the driver's own pointer or NULL.
    PFN_vkVoidFunction f = c.level == 2   ? vkGetDeviceProcAddr(device_, c.command)
                           : c.level == 1 ? vkGetInstanceProcAddr(instance_, c.command)
                                          : vkGetInstanceProcAddr(VK_NULL_HANDLE, c.command);
    EXPECT_NE(f, nullptr) << c.command;
    ++checked;
  }
  EXPECT_GT(checked, 200);
}

TEST_F(CoreCommandsWithoutTheirFeature, DeviceGroupOfOneYcbcrAndSparseBinding) {
  ASSERT_NE(device_, VK_NULL_HANDLE);
  VkPeerMemoryFeatureFlags peer = ~0u;
  vkGetDeviceGroupPeerMemoryFeatures(device_, 0, 0, 0, &peer);
  EXPECT_EQ(peer, 0u);

  VkSamplerYcbcrConversionCreateInfo ci{VK_STRUCTURE_TYPE_SAMPLER_YCBCR_CONVERSION_CREATE_INFO};
  ci.format = VK_FORMAT_G8_B8R8_2PLANE_420_UNORM;
  VkSamplerYcbcrConversion conv = reinterpret_cast<VkSamplerYcbcrConversion>(uintptr_t(1));
  EXPECT_EQ(vkCreateSamplerYcbcrConversion(device_, &ci, nullptr, &conv), VK_ERROR_FEATURE_NOT_PRESENT);
  EXPECT_EQ(conv, VK_NULL_HANDLE);
  vkDestroySamplerYcbcrConversion(device_, VK_NULL_HANDLE, nullptr);

  // A bind-sparse batch without binds still orders its semaphore and fence:
  // it waits for a timeline value signalled from the host and then signals.
  VkSemaphoreTypeCreateInfo type{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
  type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
  VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &type};
  VkSemaphore wait_sem, signal_sem;
  ASSERT_EQ(vkCreateSemaphore(device_, &sci, nullptr, &wait_sem), VK_SUCCESS);
  ASSERT_EQ(vkCreateSemaphore(device_, &sci, nullptr, &signal_sem), VK_SUCCESS);
  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence;
  ASSERT_EQ(vkCreateFence(device_, &fci, nullptr, &fence), VK_SUCCESS);
  uint64_t wait_value = 5, signal_value = 7;
  VkTimelineSemaphoreSubmitInfo tl{VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO};
  tl.waitSemaphoreValueCount = 1;
  tl.pWaitSemaphoreValues = &wait_value;
  tl.signalSemaphoreValueCount = 1;
  tl.pSignalSemaphoreValues = &signal_value;
  VkBindSparseInfo bind{VK_STRUCTURE_TYPE_BIND_SPARSE_INFO, &tl};
  bind.waitSemaphoreCount = 1;
  bind.pWaitSemaphores = &wait_sem;
  bind.signalSemaphoreCount = 1;
  bind.pSignalSemaphores = &signal_sem;
  ASSERT_EQ(vkQueueBindSparse(queue_, 1, &bind, fence), VK_SUCCESS);
  EXPECT_EQ(vkWaitForFences(device_, 1, &fence, VK_TRUE, 20'000'000), VK_TIMEOUT);  // still waiting for value 5
  VkSemaphoreSignalInfo sig{VK_STRUCTURE_TYPE_SEMAPHORE_SIGNAL_INFO};
  sig.semaphore = wait_sem;
  sig.value = 5;
  ASSERT_EQ(vkSignalSemaphore(device_, &sig), VK_SUCCESS);
  EXPECT_EQ(vkWaitForFences(device_, 1, &fence, VK_TRUE, 5'000'000'000), VK_SUCCESS);
  uint64_t value = 0;
  ASSERT_EQ(vkGetSemaphoreCounterValue(device_, signal_sem, &value), VK_SUCCESS);
  EXPECT_EQ(value, 7u);
  vkDestroyFence(device_, fence, nullptr);
  vkDestroySemaphore(device_, wait_sem, nullptr);
  vkDestroySemaphore(device_, signal_sem, nullptr);
}

}  // namespace
