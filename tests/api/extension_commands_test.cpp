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

}  // namespace
