// Every allocation made through VkAllocationCallbacks during object creation
// fails in turn: each call must return VK_ERROR_OUT_OF_HOST_MEMORY (or succeed
// once enough allocations are allowed), never crash, and free everything it took.
#include <map>

#include "api/vk_fixture.h"

namespace {

// Fails the allocation numbered `fail_at` (0-based) and every later one, and
// tracks the live blocks so that a leak or a foreign free shows up.
struct FailingAllocator {
  int64_t fail_at = -1;  // -1: never fail
  int64_t count = 0;
  std::map<void*, size_t> live;
  bool foreign_free = false;

  VkAllocationCallbacks callbacks() {
    VkAllocationCallbacks cb{};
    cb.pUserData = this;
    cb.pfnAllocation = [](void* user, size_t size, size_t align, VkSystemAllocationScope) -> void* {
      auto* self = static_cast<FailingAllocator*>(user);
      if (self->fail_at >= 0 && self->count++ >= self->fail_at) return nullptr;
      void* p = std::aligned_alloc(align, (size + align - 1) / align * align);
      if (p) self->live[p] = size;
      return p;
    };
    cb.pfnReallocation = [](void* user, void* old, size_t size, size_t align, VkSystemAllocationScope) -> void* {
      auto* self = static_cast<FailingAllocator*>(user);
      if (self->fail_at >= 0 && self->count++ >= self->fail_at) return nullptr;
      void* p = std::aligned_alloc(align, (size + align - 1) / align * align);
      if (!p) return nullptr;
      if (old) {
        auto it = self->live.find(old);
        if (it == self->live.end()) {
          self->foreign_free = true;
        } else {
          std::memcpy(p, old, std::min(size, it->second));
          self->live.erase(it);
          std::free(old);
        }
      }
      self->live[p] = size;
      return p;
    };
    cb.pfnFree = [](void* user, void* p) {
      if (!p) return;
      auto* self = static_cast<FailingAllocator*>(user);
      auto it = self->live.find(p);
      if (it == self->live.end()) {
        self->foreign_free = true;
        return;
      }
      self->live.erase(it);
      std::free(p);
    };
    return cb;
  }
};

constexpr int kMaxSteps = 20000;

// Runs `attempt(callbacks)` with allocation k failing, for k = 0, 1, ... until it
// succeeds; `cleanup` destroys what a successful attempt made.
template <class Attempt, class Cleanup>
void fail_each_allocation(const char* what, Attempt attempt, Cleanup cleanup) {
  int failures = 0;
  for (int k = 0; k < kMaxSteps; ++k) {
    FailingAllocator fa;
    fa.fail_at = k;
    VkAllocationCallbacks cb = fa.callbacks();
    VkResult r = attempt(&cb);
    if (r == VK_SUCCESS) {
      cleanup(&cb);
      EXPECT_TRUE(fa.live.empty()) << what << ": " << fa.live.size() << " blocks leaked after success";
      EXPECT_FALSE(fa.foreign_free) << what;
      EXPECT_GT(failures + 1, 0);
      return;
    }
    ++failures;
    ASSERT_EQ(r, VK_ERROR_OUT_OF_HOST_MEMORY) << what << " with allocation " << k << " failing";
    ASSERT_TRUE(fa.live.empty()) << what << ": " << fa.live.size() << " blocks leaked when allocation " << k
                                 << " failed";
    ASSERT_FALSE(fa.foreign_free) << what;
  }
  FAIL() << what << " never succeeded";
}

class AllocFailure : public mosaic_test::VkTest {
 protected:
  AllocFailure() { use_validation_ = false; }  // the layer allocates through the callbacks too
};

}  // namespace

TEST(AllocFailureInstance, CreateInstance) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  VkInstance inst = VK_NULL_HANDLE;
  fail_each_allocation(
      "vkCreateInstance", [&](const VkAllocationCallbacks* cb) { return vkCreateInstance(&ici, cb, &inst); },
      [&](const VkAllocationCallbacks* cb) { vkDestroyInstance(inst, cb); });
}

TEST_F(AllocFailure, CreateDevice) {
  float prio = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO, nullptr, 0, 0, 1, &prio};
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  VkDevice dev = VK_NULL_HANDLE;
  fail_each_allocation(
      "vkCreateDevice", [&](const VkAllocationCallbacks* cb) { return vkCreateDevice(physical_, &dci, cb, &dev); },
      [&](const VkAllocationCallbacks* cb) { vkDestroyDevice(dev, cb); });
}

TEST_F(AllocFailure, CreateBufferAndImage) {
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = 1024;
  bci.usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
  VkBuffer buf = VK_NULL_HANDLE;
  fail_each_allocation(
      "vkCreateBuffer", [&](const VkAllocationCallbacks* cb) { return vkCreateBuffer(device_, &bci, cb, &buf); },
      [&](const VkAllocationCallbacks* cb) { vkDestroyBuffer(device_, buf, cb); });
  VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ici.imageType = VK_IMAGE_TYPE_2D;
  ici.format = VK_FORMAT_R8G8B8A8_UNORM;
  ici.extent = {64, 64, 1};
  ici.mipLevels = 7;
  ici.arrayLayers = 2;
  ici.samples = VK_SAMPLE_COUNT_1_BIT;
  ici.tiling = VK_IMAGE_TILING_OPTIMAL;
  ici.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  VkImage img = VK_NULL_HANDLE;
  fail_each_allocation(
      "vkCreateImage", [&](const VkAllocationCallbacks* cb) { return vkCreateImage(device_, &ici, cb, &img); },
      [&](const VkAllocationCallbacks* cb) { vkDestroyImage(device_, img, cb); });
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, nullptr, 4096, 0};
  VkDeviceMemory mem = VK_NULL_HANDLE;
  fail_each_allocation(
      "vkAllocateMemory", [&](const VkAllocationCallbacks* cb) { return vkAllocateMemory(device_, &mai, cb, &mem); },
      [&](const VkAllocationCallbacks* cb) { vkFreeMemory(device_, mem, cb); });
}

// Command pools, command buffers and recording: the pool's callbacks serve the
// buffers and their arenas; a recording that runs out fails at vkEndCommandBuffer.
TEST_F(AllocFailure, CommandPoolBuffersAndRecording) {
  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  mosaic_test::TestBuffer a = make_buffer(1 << 16, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer cbs[3] = {};
  fail_each_allocation(
      "command pool, buffers and recording",
      [&](const VkAllocationCallbacks* cb) {
        VkResult r = vkCreateCommandPool(device_, &pci, cb, &pool);
        if (r != VK_SUCCESS) return r;
        VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, nullptr, pool,
                                        VK_COMMAND_BUFFER_LEVEL_PRIMARY, 3};
        r = vkAllocateCommandBuffers(device_, &cai, cbs);
        if (r != VK_SUCCESS) {
          for (VkCommandBuffer c : cbs) EXPECT_EQ(c, VK_NULL_HANDLE);
          vkDestroyCommandPool(device_, pool, cb);
          return r;
        }
        VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        vkBeginCommandBuffer(cbs[0], &bi);
        // Enough commands to need several arena chunks.
        for (int i = 0; i < 3000; ++i) {
          VkBufferCopy region{VkDeviceSize(i * 16), VkDeviceSize(32768 + i * 8), 8};
          vkCmdCopyBuffer(cbs[0], a.buffer, a.buffer, 1, &region);
        }
        r = vkEndCommandBuffer(cbs[0]);
        if (r != VK_SUCCESS) vkDestroyCommandPool(device_, pool, cb);
        return r;
      },
      [&](const VkAllocationCallbacks* cb) { vkDestroyCommandPool(device_, pool, cb); });
}
