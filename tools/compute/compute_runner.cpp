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

std::string mosaic_manifest() {
  // Tests run with VK_ICD_FILENAMES naming the build tree's manifest.
  if (const char* v = std::getenv("VK_ICD_FILENAMES"))
    if (std::strstr(v, "mosaic")) return v;
  if (const char* b = std::getenv("MOSAIC_BINARY_DIR")) return std::string(b) + "/mosaic_icd.x86_64.json";
  return "build/mosaic_icd.x86_64.json";
}

std::string lavapipe_manifest() { return "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json"; }

ComputeRunner::ComputeRunner(const std::string& icd_manifest) {
  // Select the driver for this instance only, then put the environment back.
  const char* old = std::getenv("VK_ICD_FILENAMES");
  std::string saved = old ? old : "";
  setenv("VK_ICD_FILENAMES", icd_manifest.c_str(), 1);
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  VkResult r = vkCreateInstance(&ici, nullptr, &instance_);
  if (old)
    setenv("VK_ICD_FILENAMES", saved.c_str(), 1);
  else
    unsetenv("VK_ICD_FILENAMES");
  if (r != VK_SUCCESS) {
    error_ = "vkCreateInstance failed for " + icd_manifest;
    instance_ = VK_NULL_HANDLE;
    return;
  }
  uint32_t n = 1;
  r = vkEnumeratePhysicalDevices(instance_, &n, &physical_);
  if ((r != VK_SUCCESS && r != VK_INCOMPLETE) || n == 0) {
    error_ = "no physical device for " + icd_manifest;
    return;
  }
  VkPhysicalDeviceProperties p;
  vkGetPhysicalDeviceProperties(physical_, &p);
  device_name_ = p.deviceName;
  float prio = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO, nullptr, 0, 0, 1, &prio};
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  if (vkCreateDevice(physical_, &dci, nullptr, &device_) != VK_SUCCESS) {
    error_ = "vkCreateDevice failed";
    device_ = VK_NULL_HANDLE;
    return;
  }
  vkGetDeviceQueue(device_, 0, 0, &queue_);
}

ComputeRunner::~ComputeRunner() {
  if (device_) vkDestroyDevice(device_, nullptr);
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

namespace {

uint32_t host_visible_type(VkPhysicalDevice pd, uint32_t bits) {
  VkPhysicalDeviceMemoryProperties mp;
  vkGetPhysicalDeviceMemoryProperties(pd, &mp);
  const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & want) == want) return i;
  return 0;
}

}  // namespace

ComputeResult ComputeRunner::run(const ComputeJob& job) {
  ComputeResult res;
  if (!ok()) {
    res.error = error_;
    return res;
  }
  std::vector<std::vector<uint8_t>>& data = *job.buffers;
  uint32_t nb = uint32_t(data.size());
  std::vector<VkBuffer> bufs(nb);
  std::vector<VkDeviceMemory> mems(nb);
  std::vector<void*> maps(nb);
  for (uint32_t i = 0; i < nb; ++i) {
    VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bci.size = std::max<size_t>(data[i].size(), 4);
    bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    vkCreateBuffer(device_, &bci, nullptr, &bufs[i]);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device_, bufs[i], &req);
    VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, nullptr, req.size,
                             host_visible_type(physical_, req.memoryTypeBits)};
    vkAllocateMemory(device_, &mai, nullptr, &mems[i]);
    vkBindBufferMemory(device_, bufs[i], mems[i], 0);
    vkMapMemory(device_, mems[i], 0, VK_WHOLE_SIZE, 0, &maps[i]);
    std::memcpy(maps[i], data[i].data(), data[i].size());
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
      infos[i] = {bufs[i], 0, VK_WHOLE_SIZE};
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
      for (uint32_t i = 0; i < nb; ++i) std::memcpy(maps[i], data[i].data(), data[i].size());
      auto t0 = std::chrono::steady_clock::now();
      vkQueueSubmit(queue_, 1, &si, VK_NULL_HANDLE);
      vkQueueWaitIdle(queue_);
      res.dispatch_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    for (uint32_t i = 0; i < nb; ++i) std::memcpy(data[i].data(), maps[i], data[i].size());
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
  for (uint32_t i = 0; i < nb; ++i) {
    vkDestroyBuffer(device_, bufs[i], nullptr);
    vkFreeMemory(device_, mems[i], nullptr);
  }
  return res;
}

}  // namespace mosaic_tools
