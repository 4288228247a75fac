#include "api/vk_fixture.h"

#include <cstdlib>

namespace mosaic_test {

VKAPI_ATTR VkBool32 VKAPI_CALL VkTest::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                 VkDebugUtilsMessageTypeFlagsEXT,
                                                 const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    auto* self = static_cast<VkTest*>(user);
    std::lock_guard<std::mutex> lock(self->messages_mutex_);
    self->validation_errors_.push_back(data->pMessage ? data->pMessage : "(no message)");
  }
  return VK_FALSE;
}

void VkTest::SetUp() {
  const char* icd = std::getenv("VK_ICD_FILENAMES");
  ASSERT_TRUE(icd && std::strstr(icd, "mosaic")) << "VK_ICD_FILENAMES must name Mosaic's manifest";

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "mosaic-tests";
  app.apiVersion = api_version_;
  std::vector<const char*> layers, extensions = instance_extensions_;
  VkDebugUtilsMessengerCreateInfoEXT dbg{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  dbg.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
  dbg.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
  dbg.pfnUserCallback = &VkTest::on_message;
  dbg.pUserData = this;
  if (use_validation_) {
    layers.push_back("VK_LAYER_KHRONOS_validation");
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pNext = use_validation_ ? &dbg : nullptr;
  ici.pApplicationInfo = &app;
  ici.enabledLayerCount = uint32_t(layers.size());
  ici.ppEnabledLayerNames = layers.data();
  ici.enabledExtensionCount = uint32_t(extensions.size());
  ici.ppEnabledExtensionNames = extensions.data();
  VK_CHECK(vkCreateInstance(&ici, nullptr, &instance_));
  if (use_validation_) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    ASSERT_NE(create, nullptr);
    VK_CHECK(create(instance_, &dbg, nullptr, &messenger_));
  }
  uint32_t count = 1;
  VkResult r = vkEnumeratePhysicalDevices(instance_, &count, &physical_);
  ASSERT_TRUE(r == VK_SUCCESS || r == VK_INCOMPLETE);
  ASSERT_EQ(count, 1u);
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  ASSERT_EQ(std::strncmp(props.deviceName, "Mosaic", 6), 0) << props.deviceName;

  float priorities[2] = {1.0f, 1.0f};
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = 0;
  qci.queueCount = queue_count_;
  qci.pQueuePriorities = priorities;
  // Mosaic's implemented Vulkan 1.2/1.3 features, unless a test brings its own chain.
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  f13.synchronization2 = VK_TRUE;
  f13.privateData = VK_TRUE;
  f13.maintenance4 = VK_TRUE;
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
  f12.timelineSemaphore = VK_TRUE;
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.pNext = device_features_chain_ ? device_features_chain_ : (api_version_ >= VK_API_VERSION_1_3 ? &f12 : nullptr);
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.enabledExtensionCount = uint32_t(device_extensions_.size());
  dci.ppEnabledExtensionNames = device_extensions_.data();
  VK_CHECK(vkCreateDevice(physical_, &dci, nullptr, &device_));
  vkGetDeviceQueue(device_, 0, 0, &queue_);
  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  VK_CHECK(vkCreateCommandPool(device_, &pci, nullptr, &pool_));
}

void VkTest::TearDown() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    for (auto& b : buffers_) {
      vkDestroyBuffer(device_, b.buffer, nullptr);
      vkFreeMemory(device_, b.memory, nullptr);
    }
    for (auto& i : images_) {
      vkDestroyImage(device_, i.image, nullptr);
      vkFreeMemory(device_, i.memory, nullptr);
    }
    vkDestroyCommandPool(device_, pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
  for (const std::string& e : validation_errors_) ADD_FAILURE() << "validation error: " << e;
}

static uint32_t memory_type(VkPhysicalDevice pd, uint32_t bits, VkMemoryPropertyFlags want) {
  VkPhysicalDeviceMemoryProperties mp;
  vkGetPhysicalDeviceMemoryProperties(pd, &mp);
  for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & want) == want) return i;
  return UINT32_MAX;
}

TestBuffer VkTest::make_buffer(VkDeviceSize size, VkBufferUsageFlags usage) {
  TestBuffer b;
  b.size = size;
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = size;
  bci.usage = usage;
  EXPECT_EQ(VK_SUCCESS, vkCreateBuffer(device_, &bci, nullptr, &b.buffer));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device_, b.buffer, &req);
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  // Buffers with a device address need memory allocated for it.
  VkMemoryAllocateFlagsInfo flags{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO, nullptr,
                                  VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT, 0};
  if (usage & VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT) mai.pNext = &flags;
  mai.allocationSize = req.size;
  mai.memoryTypeIndex = memory_type(physical_, req.memoryTypeBits,
                                    VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  EXPECT_EQ(VK_SUCCESS, vkAllocateMemory(device_, &mai, nullptr, &b.memory));
  EXPECT_EQ(VK_SUCCESS, vkBindBufferMemory(device_, b.buffer, b.memory, 0));
  void* p = nullptr;
  EXPECT_EQ(VK_SUCCESS, vkMapMemory(device_, b.memory, 0, VK_WHOLE_SIZE, 0, &p));
  b.data = static_cast<uint8_t*>(p);
  buffers_.push_back(b);
  return b;
}

TestImage VkTest::make_image(const VkImageCreateInfo& info) {
  TestImage img;
  img.info = info;
  EXPECT_EQ(VK_SUCCESS, vkCreateImage(device_, &info, nullptr, &img.image));
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(device_, img.image, &req);
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  mai.allocationSize = req.size;
  mai.memoryTypeIndex = memory_type(physical_, req.memoryTypeBits, 0);
  EXPECT_EQ(VK_SUCCESS, vkAllocateMemory(device_, &mai, nullptr, &img.memory));
  EXPECT_EQ(VK_SUCCESS, vkBindImageMemory(device_, img.image, img.memory, 0));
  images_.push_back(img);
  return img;
}

TestImage VkTest::make_image_2d(VkFormat format, uint32_t w, uint32_t h, VkImageUsageFlags usage, uint32_t mips,
                                uint32_t layers) {
  VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ici.imageType = VK_IMAGE_TYPE_2D;
  ici.format = format;
  ici.extent = {w, h, 1};
  ici.mipLevels = mips;
  ici.arrayLayers = layers;
  ici.samples = VK_SAMPLE_COUNT_1_BIT;
  ici.tiling = VK_IMAGE_TILING_OPTIMAL;
  ici.usage = usage;
  ici.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  return make_image(ici);
}

TestImage VkTest::upload_image_2d(VkFormat format, uint32_t w, uint32_t h, VkImageUsageFlags usage,
                                  const void* bytes, size_t size) {
  TestImage img = make_image_2d(format, w, h, usage | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  TestBuffer up = make_buffer(size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  std::memcpy(up.data, bytes, size);
  VkCommandBuffer cb = begin_commands();
  VkImageMemoryBarrier ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  ib.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  ib.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  ib.newLayout = VK_IMAGE_LAYOUT_GENERAL;
  ib.srcQueueFamilyIndex = ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  ib.image = img.image;
  ib.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                       nullptr, 1, &ib);
  VkBufferImageCopy r{};
  r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  r.imageExtent = {w, h, 1};
  vkCmdCopyBufferToImage(cb, up.buffer, img.image, VK_IMAGE_LAYOUT_GENERAL, 1, &r);
  submit_and_wait(cb);
  return img;
}

VkCommandBuffer VkTest::begin_commands() {
  VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cai.commandPool = pool_;
  cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cai.commandBufferCount = 1;
  VkCommandBuffer cb = VK_NULL_HANDLE;
  EXPECT_EQ(VK_SUCCESS, vkAllocateCommandBuffers(device_, &cai, &cb));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  EXPECT_EQ(VK_SUCCESS, vkBeginCommandBuffer(cb, &bi));
  return cb;
}

void VkTest::submit_and_wait(VkCommandBuffer cb) {
  ASSERT_EQ(VK_SUCCESS, vkEndCommandBuffer(cb));
  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence;
  VK_CHECK(vkCreateFence(device_, &fci, nullptr, &fence));
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cb;
  VK_CHECK(vkQueueSubmit(queue_, 1, &si, fence));
  EXPECT_EQ(VK_SUCCESS, vkWaitForFences(device_, 1, &fence, VK_TRUE, 10ull * 1000 * 1000 * 1000));
  vkDestroyFence(device_, fence, nullptr);
  vkFreeCommandBuffers(device_, pool_, 1, &cb);
}

}  // namespace mosaic_test
