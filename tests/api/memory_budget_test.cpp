// VK_EXT_memory_budget: heap usage grows by exactly what is allocated and
// falls back when it is freed; the budget covers the usage, stays within the
// heap, and leaves about as much as the host reports available.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "api/vk_fixture.h"

using namespace mosaic_test;

namespace {

class MemoryBudget : public VkTest {
 protected:
  MemoryBudget() { device_extensions_ = {VK_EXT_MEMORY_BUDGET_EXTENSION_NAME}; }
  VkPhysicalDeviceMemoryBudgetPropertiesEXT query(VkPhysicalDeviceMemoryProperties* props = nullptr) {
    VkPhysicalDeviceMemoryBudgetPropertiesEXT b{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MEMORY_BUDGET_PROPERTIES_EXT};
    VkPhysicalDeviceMemoryProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MEMORY_PROPERTIES_2, &b};
    vkGetPhysicalDeviceMemoryProperties2(physical_, &p2);
    if (props) *props = p2.memoryProperties;
    return b;
  }
};

// MemAvailable of /proc/meminfo in bytes, or 0.
uint64_t host_available() {
  FILE* f = std::fopen("/proc/meminfo", "r");
  if (!f) return 0;
  char line[128];
  unsigned long long kb = 0;
  while (std::fgets(line, sizeof(line), f))
    if (std::sscanf(line, "MemAvailable: %llu kB", &kb) == 1) break;
  std::fclose(f);
  return uint64_t(kb) * 1024;
}

}  // namespace

TEST_F(MemoryBudget, UsageFollowsAllocations) {
  VkPhysicalDeviceMemoryProperties props;
  VkPhysicalDeviceMemoryBudgetPropertiesEXT before = query(&props);
  ASSERT_GE(props.memoryHeapCount, 1u);
  for (uint32_t h = props.memoryHeapCount; h < VK_MAX_MEMORY_HEAPS; ++h) {
    EXPECT_EQ(before.heapBudget[h], 0u) << "heap " << h << " does not exist";
    EXPECT_EQ(before.heapUsage[h], 0u) << "heap " << h << " does not exist";
  }
  const VkDeviceSize kSizes[2] = {48u << 20, 256u << 10};  // one mmap'd, one from the C heap
  VkDeviceMemory mem[2] = {};
  VkDeviceSize expected = before.heapUsage[0];
  for (int i = 0; i < 2; ++i) {
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, nullptr, kSizes[i], 0};
    VK_CHECK(vkAllocateMemory(device_, &ai, nullptr, &mem[i]));
    expected += kSizes[i];
    VkPhysicalDeviceMemoryBudgetPropertiesEXT now = query();
    EXPECT_EQ(now.heapUsage[0], expected) << "after allocating " << kSizes[i] << " bytes";
    EXPECT_GE(now.heapBudget[0], now.heapUsage[0]);
    EXPECT_LE(now.heapBudget[0], props.memoryHeaps[0].size);
  }
  vkFreeMemory(device_, mem[0], nullptr);
  EXPECT_EQ(query().heapUsage[0], before.heapUsage[0] + kSizes[1]);
  vkFreeMemory(device_, mem[1], nullptr);
  EXPECT_EQ(query().heapUsage[0], before.heapUsage[0]);
}

TEST_F(MemoryBudget, BudgetIsUsagePlusAvailableHostMemory) {
  VkPhysicalDeviceMemoryProperties props;
  VkPhysicalDeviceMemoryBudgetPropertiesEXT b = query(&props);
  uint64_t avail = host_available();
  if (avail == 0) GTEST_SKIP() << "no /proc/meminfo";
  uint64_t want = std::min<uint64_t>(props.memoryHeaps[0].size, b.heapUsage[0] + avail);
  // Other processes change MemAvailable between the two reads: allow 10%.
  double diff = double(b.heapBudget[0]) - double(want);
  EXPECT_LT(std::abs(diff), 0.1 * double(want)) << "budget " << b.heapBudget[0] << ", expected about " << want;
}
