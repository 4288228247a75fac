// Queues, fences, semaphores and events: submission returns at once, the
// queue worker does the work, and waits see it finish.
#include <chrono>
#include <thread>

#include "api/vk_fixture.h"

using mosaic_test::VkTest;
using namespace std::chrono_literals;

namespace {

constexpr uint64_t kSecond = 1000ull * 1000 * 1000;

VkSemaphore make_semaphore(VkDevice dev, VkSemaphoreType type, uint64_t initial) {
  VkSemaphoreTypeCreateInfo t{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO, nullptr, type, initial};
  VkSemaphoreCreateInfo ci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &t};
  VkSemaphore s = VK_NULL_HANDLE;
  EXPECT_EQ(VK_SUCCESS, vkCreateSemaphore(dev, &ci, nullptr, &s));
  return s;
}

VkFence make_fence(VkDevice dev, bool signaled) {
  VkFenceCreateInfo ci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO, nullptr,
                       signaled ? VkFenceCreateFlags(VK_FENCE_CREATE_SIGNALED_BIT) : 0};
  VkFence f = VK_NULL_HANDLE;
  EXPECT_EQ(VK_SUCCESS, vkCreateFence(dev, &ci, nullptr, &f));
  return f;
}

}  // namespace

TEST_F(VkTest, FenceStates) {
  VkFence on = make_fence(device_, true), off = make_fence(device_, false);
  EXPECT_EQ(VK_SUCCESS, vkGetFenceStatus(device_, on));
  EXPECT_EQ(VK_NOT_READY, vkGetFenceStatus(device_, off));
  EXPECT_EQ(VK_TIMEOUT, vkWaitForFences(device_, 1, &off, VK_TRUE, 1000));
  VkFence both[2] = {on, off};
  EXPECT_EQ(VK_SUCCESS, vkWaitForFences(device_, 2, both, VK_FALSE, 0));  // any: one is signalled
  EXPECT_EQ(VK_TIMEOUT, vkWaitForFences(device_, 2, both, VK_TRUE, 1000));
  EXPECT_EQ(VK_SUCCESS, vkResetFences(device_, 1, &on));
  EXPECT_EQ(VK_NOT_READY, vkGetFenceStatus(device_, on));
  // An empty submission signals the fence once earlier work is done.
  EXPECT_EQ(VK_SUCCESS, vkQueueSubmit(queue_, 0, nullptr, off));
  EXPECT_EQ(VK_SUCCESS, vkWaitForFences(device_, 1, &off, VK_TRUE, 10 * kSecond));
  vkDestroyFence(device_, on, nullptr);
  vkDestroyFence(device_, off, nullptr);
}

TEST_F(VkTest, TimelineSemaphoreHostSignalAndWait) {
  VkSemaphore s = make_semaphore(device_, VK_SEMAPHORE_TYPE_TIMELINE, 5);
  uint64_t v = 0;
  EXPECT_EQ(VK_SUCCESS, vkGetSemaphoreCounterValue(device_, s, &v));
  EXPECT_EQ(v, 5u);
  uint64_t want = 7;
  VkSemaphoreWaitInfo wi{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO, nullptr, 0, 1, &s, &want};
  EXPECT_EQ(VK_TIMEOUT, vkWaitSemaphores(device_, &wi, 1000));
  std::thread signaller([&] {
    std::this_thread::sleep_for(20ms);
    VkSemaphoreSignalInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_SIGNAL_INFO, nullptr, s, 7};
    vkSignalSemaphore(device_, &si);
  });
  EXPECT_EQ(VK_SUCCESS, vkWaitSemaphores(device_, &wi, 10 * kSecond));
  signaller.join();
  EXPECT_EQ(VK_SUCCESS, vkGetSemaphoreCounterValue(device_, s, &v));
  EXPECT_EQ(v, 7u);
  vkDestroySemaphore(device_, s, nullptr);
}

// A submission that waits on a timeline value the host signals later: vkQueueSubmit2
// returns at once, the command runs only after the signal, and the queue then signals
// a second timeline value and a fence.
TEST_F(VkTest, SubmitWaitsForTimelineValue) {
  mosaic_test::TestBuffer buf = make_buffer(256, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  std::memset(buf.data, 0, 256);
  VkCommandBuffer cb = begin_commands();
  vkCmdFillBuffer(cb, buf.buffer, 0, 256, 0xabcdef01u);
  ASSERT_EQ(VK_SUCCESS, vkEndCommandBuffer(cb));
  VkSemaphore gate = make_semaphore(device_, VK_SEMAPHORE_TYPE_TIMELINE, 0);
  VkSemaphore done = make_semaphore(device_, VK_SEMAPHORE_TYPE_TIMELINE, 0);
  VkFence fence = make_fence(device_, false);
  VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO, nullptr, gate, 3,
                             VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0};
  VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO, nullptr, done, 9,
                               VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0};
  VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO, nullptr, cb, 0};
  VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2, nullptr, 0, 1, &wait, 1, &cbi, 1, &signal};
  auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(VK_SUCCESS, vkQueueSubmit2(queue_, 1, &si, fence));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s) << "submission must not block";
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(VK_NOT_READY, vkGetFenceStatus(device_, fence));
  EXPECT_EQ(buf.data[0], 0u) << "the fill ran before its wait was satisfied";
  VkSemaphoreSignalInfo host{VK_STRUCTURE_TYPE_SEMAPHORE_SIGNAL_INFO, nullptr, gate, 3};
  ASSERT_EQ(VK_SUCCESS, vkSignalSemaphore(device_, &host));
  ASSERT_EQ(VK_SUCCESS, vkWaitForFences(device_, 1, &fence, VK_TRUE, 10 * kSecond));
  uint64_t v = 0;
  vkGetSemaphoreCounterValue(device_, done, &v);
  EXPECT_EQ(v, 9u);
  for (int i = 0; i < 256; i += 4) {
    uint32_t w;
    std::memcpy(&w, buf.data + i, 4);
    ASSERT_EQ(w, 0xabcdef01u);
  }
  vkFreeCommandBuffers(device_, pool_, 1, &cb);
  vkDestroyFence(device_, fence, nullptr);
  vkDestroySemaphore(device_, gate, nullptr);
  vkDestroySemaphore(device_, done, nullptr);
}

class TwoQueues : public VkTest {
 protected:
  TwoQueues() { queue_count_ = 2; }
};

// A binary semaphore orders work between two queues: queue 1 waits for queue 0.
TEST_F(TwoQueues, BinarySemaphoreBetweenQueues) {
  VkQueue q1;
  vkGetDeviceQueue(device_, 0, 1, &q1);
  ASSERT_NE(q1, VK_NULL_HANDLE);
  ASSERT_NE(q1, queue_);
  mosaic_test::TestBuffer a = make_buffer(4096, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  mosaic_test::TestBuffer b = make_buffer(4096, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  std::memset(a.data, 0, 4096);
  std::memset(b.data, 0, 4096);
  VkCommandBuffer fill = begin_commands();
  vkCmdFillBuffer(fill, a.buffer, 0, VK_WHOLE_SIZE, 0x11223344u);
  ASSERT_EQ(VK_SUCCESS, vkEndCommandBuffer(fill));
  VkCommandBuffer copy = begin_commands();
  VkBufferCopy region{0, 0, 4096};
  vkCmdCopyBuffer(copy, a.buffer, b.buffer, 1, &region);
  ASSERT_EQ(VK_SUCCESS, vkEndCommandBuffer(copy));
  VkSemaphore sem = make_semaphore(device_, VK_SEMAPHORE_TYPE_BINARY, 0);
  VkFence fence = make_fence(device_, false);
  VkPipelineStageFlags stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
  VkSubmitInfo wait_si{VK_STRUCTURE_TYPE_SUBMIT_INFO, nullptr, 1, &sem, &stage, 1, &copy, 0, nullptr};
  VkSubmitInfo signal_si{VK_STRUCTURE_TYPE_SUBMIT_INFO, nullptr, 0, nullptr, nullptr, 1, &fill, 1, &sem};
  // The fill is submitted first, as binary semaphores require, but to the other queue.
  ASSERT_EQ(VK_SUCCESS, vkQueueSubmit(queue_, 1, &signal_si, VK_NULL_HANDLE));
  ASSERT_EQ(VK_SUCCESS, vkQueueSubmit(q1, 1, &wait_si, fence));
  ASSERT_EQ(VK_SUCCESS, vkWaitForFences(device_, 1, &fence, VK_TRUE, 10 * kSecond));
  uint32_t w;
  std::memcpy(&w, b.data + 4092, 4);
  EXPECT_EQ(w, 0x11223344u);
  EXPECT_EQ(VK_SUCCESS, vkQueueWaitIdle(queue_));
  EXPECT_EQ(VK_SUCCESS, vkDeviceWaitIdle(device_));
  vkFreeCommandBuffers(device_, pool_, 1, &fill);
  vkFreeCommandBuffers(device_, pool_, 1, &copy);
  vkDestroyFence(device_, fence, nullptr);
  vkDestroySemaphore(device_, sem, nullptr);
}

TEST_F(VkTest, EventsFromHostAndQueue) {
  VkEventCreateInfo ci{VK_STRUCTURE_TYPE_EVENT_CREATE_INFO};
  VkEvent host_event, queue_event;
  VK_CHECK(vkCreateEvent(device_, &ci, nullptr, &host_event));
  VK_CHECK(vkCreateEvent(device_, &ci, nullptr, &queue_event));
  EXPECT_EQ(VK_EVENT_RESET, vkGetEventStatus(device_, host_event));
  // The queue waits for an event the host sets, then sets another.
  VkCommandBuffer cb = begin_commands();
  vkCmdWaitEvents(cb, 1, &host_event, VK_PIPELINE_STAGE_HOST_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, nullptr, 0,
                  nullptr, 0, nullptr);
  vkCmdSetEvent(cb, queue_event, VK_PIPELINE_STAGE_TRANSFER_BIT);
  ASSERT_EQ(VK_SUCCESS, vkEndCommandBuffer(cb));
  VkFence fence = make_fence(device_, false);
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO, nullptr, 0, nullptr, nullptr, 1, &cb, 0, nullptr};
  ASSERT_EQ(VK_SUCCESS, vkQueueSubmit(queue_, 1, &si, fence));
  std::this_thread::sleep_for(20ms);
  EXPECT_EQ(VK_EVENT_RESET, vkGetEventStatus(device_, queue_event));
  VK_CHECK(vkSetEvent(device_, host_event));
  ASSERT_EQ(VK_SUCCESS, vkWaitForFences(device_, 1, &fence, VK_TRUE, 10 * kSecond));
  EXPECT_EQ(VK_EVENT_SET, vkGetEventStatus(device_, queue_event));
  VK_CHECK(vkResetEvent(device_, queue_event));
  EXPECT_EQ(VK_EVENT_RESET, vkGetEventStatus(device_, queue_event));
  vkFreeCommandBuffers(device_, pool_, 1, &cb);
  vkDestroyFence(device_, fence, nullptr);
  vkDestroyEvent(device_, host_event, nullptr);
  vkDestroyEvent(device_, queue_event, nullptr);
}

// Secondary command buffers run inline; a buffer submitted twice (simultaneous
// use is not needed for sequential submits) runs twice.
TEST_F(VkTest, SecondaryCommandBuffersAndResubmission) {
  mosaic_test::TestBuffer buf = make_buffer(64, VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  std::memset(buf.data, 0, 64);
  VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, nullptr, pool_,
                                  VK_COMMAND_BUFFER_LEVEL_SECONDARY, 1};
  VkCommandBuffer secondary;
  VK_CHECK(vkAllocateCommandBuffers(device_, &cai, &secondary));
  VkCommandBufferInheritanceInfo inh{VK_STRUCTURE_TYPE_COMMAND_BUFFER_INHERITANCE_INFO};
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO, nullptr, 0, &inh};
  VK_CHECK(vkBeginCommandBuffer(secondary, &bi));
  uint32_t words[4] = {1, 2, 3, 4};
  vkCmdUpdateBuffer(secondary, buf.buffer, 16, sizeof(words), words);
  VK_CHECK(vkEndCommandBuffer(secondary));

  cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  VkCommandBuffer primary;
  VK_CHECK(vkAllocateCommandBuffers(device_, &cai, &primary));
  bi.pInheritanceInfo = nullptr;
  VK_CHECK(vkBeginCommandBuffer(primary, &bi));
  vkCmdFillBuffer(primary, buf.buffer, 0, 16, 7);
  vkCmdExecuteCommands(primary, 1, &secondary);
  VkBufferCopy region{16, 32, 16};
  vkCmdCopyBuffer(primary, buf.buffer, buf.buffer, 1, &region);
  VK_CHECK(vkEndCommandBuffer(primary));
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO, nullptr, 0, nullptr, nullptr, 1, &primary, 0, nullptr};
  for (int round = 0; round < 2; ++round) {
    std::memset(buf.data, 0, 64);
    VK_CHECK(vkQueueSubmit(queue_, 1, &si, VK_NULL_HANDLE));
    VK_CHECK(vkQueueWaitIdle(queue_));
    uint32_t out[16];
    std::memcpy(out, buf.data, 64);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(out[i], 7u);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(out[4 + i], words[i]);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(out[8 + i], words[i]);
    for (int i = 12; i < 16; ++i) EXPECT_EQ(out[i], 0u);
  }
  // After a reset the buffer records anew and the old commands are gone.
  VK_CHECK(vkResetCommandBuffer(primary, 0));
  VK_CHECK(vkBeginCommandBuffer(primary, &bi));
  vkCmdFillBuffer(primary, buf.buffer, 48, 16, 9);
  VK_CHECK(vkEndCommandBuffer(primary));
  std::memset(buf.data, 0, 64);
  VK_CHECK(vkQueueSubmit(queue_, 1, &si, VK_NULL_HANDLE));
  VK_CHECK(vkQueueWaitIdle(queue_));
  uint32_t out[16];
  std::memcpy(out, buf.data, 64);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(out[i], 0u);
  for (int i = 12; i < 16; ++i) EXPECT_EQ(out[i], 9u);
  VkCommandBuffer both[2] = {primary, secondary};
  vkFreeCommandBuffers(device_, pool_, 2, both);
}
