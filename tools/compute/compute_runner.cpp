#include "tools/compute/compute_runner.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

namespace mosaic_tools {

double ComputeResult::median_ms() const {
  if (dispatch_ms.empty()) return 0;
  std::vector<double> v = dispatch_ms;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::vector<uint32_t> load_spirv_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<uint32_t> words(bytes.size() / 4);
  if (!words.empty()) std::memcpy(words.data(), bytes.data(), words.size() * 4);
  return words;
}

ComputeResult ComputeRunner::run(const ComputeJob& job) {
  ComputeResult res;
  if (!ok()) {
    res.error = driver_.error;
    return res;
  }
  VkDevice device_ = driver_.device;
  VkQueue queue_ = driver_.queue;
  std::vector<std::vector<uint8_t>>& data = *job.buffers;
  uint32_t nb = uint32_t(data.size());
  std::vector<Driver::Buffer> bufs(nb);
  for (uint32_t i = 0; i < nb; ++i) {
    bufs[i] = driver_.make_buffer(data[i].size(), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    std::memcpy(bufs[i].map, data[i].data(), data[i].size());
  }
  std::vector<VkDescriptorSetLayoutBinding> binds(nb);
  for (uint32_t i = 0; i < nb; ++i)
    binds[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, nb,
                                        binds.data()};
  VkDescriptorSetLayout dsl;
  vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl);
  VkPushConstantRange pcr{VK_SHADER_STAGE_COMPUTE_BIT, 0, uint32_t(job.push_constants.size())};
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl,
                                  job.push_constants.empty() ? 0u : 1u, &pcr};
  VkPipelineLayout layout;
  vkCreatePipelineLayout(device_, &plci, nullptr, &layout);
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, job.spirv.size() * 4,
                                job.spirv.data()};
  VkShaderModule module = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkResult r = vkCreateShaderModule(device_, &smci, nullptr, &module);
  if (r == VK_SUCCESS) {
    VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module,
                  "main", nullptr};
    cpci.layout = layout;
    r = vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline);
  }
  VkDescriptorPool dpool = VK_NULL_HANDLE;
  if (r == VK_SUCCESS) {
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, std::max(nb, 1u)};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &size};
    vkCreateDescriptorPool(device_, &dpci, nullptr, &dpool);
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dpool, 1, &dsl};
    VkDescriptorSet set;
    vkAllocateDescriptorSets(device_, &dsai, &set);
    std::vector<VkDescriptorBufferInfo> infos(nb);
    std::vector<VkWriteDescriptorSet> writes(nb);
    for (uint32_t i = 0; i < nb; ++i) {
      infos[i] = {bufs[i].buffer, 0, VK_WHOLE_SIZE};
      writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, i, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                   nullptr, &infos[i], nullptr};
    }
    vkUpdateDescriptorSets(device_, nb, writes.data(), 0, nullptr);
    VkCommandPoolCreateInfo cpi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    VkCommandPool cpool;
    vkCreateCommandPool(device_, &cpi, nullptr, &cpool);
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, nullptr, cpool,
                                    VK_COMMAND_BUFFER_LEVEL_PRIMARY, 1};
    VkCommandBuffer cb;
    vkAllocateCommandBuffers(device_, &cai, &cb);
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    vkBeginCommandBuffer(cb, &bi);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
    if (!job.push_constants.empty())
      vkCmdPushConstants(cb, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, uint32_t(job.push_constants.size()),
                         job.push_constants.data());
    vkCmdDispatch(cb, job.groups[0], job.groups[1], job.groups[2]);
    vkEndCommandBuffer(cb);
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO, nullptr, 0, nullptr, nullptr, 1, &cb, 0, nullptr};
    for (uint32_t k = 0; k < std::max(job.repeats, 1u); ++k) {
      // Inputs are restored before every repeat so each computes the same thing.
      for (uint32_t i = 0; i < nb; ++i) std::memcpy(bufs[i].map, data[i].data(), data[i].size());
      auto t0 = std::chrono::steady_clock::now();
      vkQueueSubmit(queue_, 1, &si, VK_NULL_HANDLE);
      vkQueueWaitIdle(queue_);
      res.dispatch_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    for (uint32_t i = 0; i < nb; ++i) std::memcpy(data[i].data(), bufs[i].map, data[i].size());
    vkDestroyCommandPool(device_, cpool, nullptr);
    res.ok = true;
  } else {
    res.error = "shader module or pipeline creation failed";
  }
  vkDestroyDescriptorPool(device_, dpool, nullptr);
  vkDestroyPipeline(device_, pipeline, nullptr);
  vkDestroyShaderModule(device_, module, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  vkDestroyDescriptorSetLayout(device_, dsl, nullptr);
  for (Driver::Buffer& b : bufs) driver_.destroy(b);
  return res;
}

}  // namespace mosaic_tools
