// A Vulkan instance and device on Mosaic through the real loader, with the
// Khronos validation layer on: any validation error fails the test.
#pragma once
#include <gtest/gtest.h>
#include <vulkan/vulkan.h>

#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#define VK_CHECK(expr) ASSERT_EQ(VK_SUCCESS, (expr)) << #expr

namespace mosaic_test {

struct TestBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  uint8_t* data = nullptr;  // persistently mapped
  VkDeviceSize size = 0;
};

struct TestImage {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageCreateInfo info{};
};

class VkTest : public ::testing::Test {
 protected:
  // Options a test may set before SetUp runs (in its constructor).
  bool use_validation_ = true;
  uint32_t api_version_ = VK_API_VERSION_1_3;
  uint32_t queue_count_ = 1;
  std::vector<const char*> instance_extensions_;
  std::vector<const char*> device_extensions_;
  const void* device_features_chain_ = nullptr;

  VkInstance instance_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;

  std::mutex messages_mutex_;
  std::vector<std::string> validation_errors_;

  void SetUp() override;
  void TearDown() override;

  // Resources (freed in TearDown).
  TestBuffer make_buffer(VkDeviceSize size, VkBufferUsageFlags usage);
  TestImage make_image(const VkImageCreateInfo& info);
  TestImage make_image_2d(VkFormat format, uint32_t w, uint32_t h, VkImageUsageFlags usage, uint32_t mips = 1,
                          uint32_t layers = 1);
  // A one-level 2D image (usage plus TRANSFER_DST) holding `bytes`, tightly
  // packed, left in GENERAL layout.
  TestImage upload_image_2d(VkFormat format, uint32_t w, uint32_t h, VkImageUsageFlags usage, const void* bytes,
                            size_t size);

  VkCommandBuffer begin_commands();
  // Ends, submits, waits for completion and frees the command buffer.
  void submit_and_wait(VkCommandBuffer cb);

  std::vector<TestBuffer> buffers_;
  std::vector<TestImage> images_;

 private:
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT type,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);
};

}  // namespace mosaic_test
