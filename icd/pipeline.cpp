// Shader modules, pipeline layouts and compute pipelines.
#include "icd/pipeline.h"

#include <cstring>

#include "compiler/background.h"
#include "compiler/subgroup.h"
#include "icd/physical_device.h"
#include "icd/pipeline_cache.h"

using namespace mosaic;

namespace {

VkResult status_to_result(const Status& s, const char* where) {
  if (s.is_ok()) return VK_SUCCESS;
  if (debug_enabled()) debug_message("%s: %s: %s", where, status_code_name(s.code), s.message.c_str());
  return VK_ERROR_UNKNOWN;
}

void apply_specialization(const VkSpecializationInfo* info, CompileOptions& opt) {
  if (!info) return;
  const auto* data = static_cast<const uint8_t*>(info->pData);
  for (uint32_t i = 0; i < info->mapEntryCount; ++i) {
    const VkSpecializationMapEntry& e = info->pMapEntries[i];
    uint64_t v = 0;
    std::memcpy(&v, data + e.offset, e.size < 8 ? e.size : 8);
    std::vector<uint32_t> words{uint32_t(v)};
    if (e.size > 4) words.push_back(uint32_t(v >> 32));
    opt.spec_constants[e.constantID] = words;
  }
}

VkResult create_module(const VkShaderModuleCreateInfo& ci, const char* where, std::shared_ptr<const Module>& out) {
  std::unique_ptr<Module> m;
  if (VkResult r = status_to_result(Module::create({ci.pCode, ci.codeSize / 4}, m), where)) return r;
  out = std::move(m);
  return VK_SUCCESS;
}

}  // namespace

namespace mosaic {

VkResult stage_source(const Device& device, const VkPipelineShaderStageCreateInfo& s, abi::Stage stage,
                      const char* where, StageSource& out) {
  if (const ShaderModule* sm = from_handle<ShaderModule>(s.module)) {
    out.module = sm->module;
  } else {
    const auto* inline_ci =
        find_in_chain<VkShaderModuleCreateInfo>(s.pNext, VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
    if (!inline_ci) MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: stage without a shader module", where);
    if (VkResult r = create_module(*inline_ci, where, out.module)) return r;
  }
  out.options = CompileOptions{};
  out.options.entry_point = s.pName ? s.pName : "";
  out.options.stage = stage;
  out.options.simd_width = device.physical->simd_width;
  apply_specialization(s.pSpecializationInfo, out.options);
  return VK_SUCCESS;
}

VkResult check_subgroup_size(const VkPipelineShaderStageCreateInfo& s, const Reflection& refl, const char* where) {
  constexpr VkPipelineShaderStageCreateFlags kKnown =
      VK_PIPELINE_SHADER_STAGE_CREATE_ALLOW_VARYING_SUBGROUP_SIZE_BIT | VK_PIPELINE_SHADER_STAGE_CREATE_REQUIRE_FULL_SUBGROUPS_BIT;
  if (s.flags & ~kKnown) MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: unknown shader stage flags 0x%x", where, s.flags);
  const bool compute = s.stage == VK_SHADER_STAGE_COMPUTE_BIT;
  if ((s.flags & VK_PIPELINE_SHADER_STAGE_CREATE_REQUIRE_FULL_SUBGROUPS_BIT) && !compute)
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: REQUIRE_FULL_SUBGROUPS on a stage other than compute", where);
  uint32_t required = 0;
  for (auto* e = static_cast<const VkBaseInStructure*>(s.pNext); e; e = e->pNext)
    if (e->sType == VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_REQUIRED_SUBGROUP_SIZE_CREATE_INFO)
      required = reinterpret_cast<const VkPipelineShaderStageRequiredSubgroupSizeCreateInfo*>(e)->requiredSubgroupSize;
  if (required && (required != kSubgroupSize || !compute))
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: required subgroup size %u (only %u, compute only)", where, required, kSubgroupSize);
  if ((s.flags & VK_PIPELINE_SHADER_STAGE_CREATE_REQUIRE_FULL_SUBGROUPS_BIT) && refl.local_size[0] % kSubgroupSize)
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: REQUIRE_FULL_SUBGROUPS with a workgroup X size (%u) not a multiple of %u", where,
                refl.local_size[0], kSubgroupSize);
  return VK_SUCCESS;
}

}  // namespace mosaic

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateShaderModule(VkDevice device, const VkShaderModuleCreateInfo* pCreateInfo,
                                                         const VkAllocationCallbacks* pAllocator,
                                                         VkShaderModule* pModule) {
  ShaderModule* m;
  if (VkResult r = create_object(device, pAllocator, &m)) return r;
  try {
    if (VkResult r = create_module(*pCreateInfo, "vkCreateShaderModule", m->module)) {
      destroy_object(m, pAllocator);
      return r;
    }
  } catch (const std::bad_alloc&) {
    destroy_object(m, pAllocator);
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  start_background();
  *pModule = to_handle<VkShaderModule>(m);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyShaderModule(VkDevice, VkShaderModule module,
                                                      const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<ShaderModule>(module), pAllocator);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreatePipelineLayout(VkDevice device, const VkPipelineLayoutCreateInfo* pCreateInfo,
                                                           const VkAllocationCallbacks* pAllocator,
                                                           VkPipelineLayout* pLayout) {
  if (pCreateInfo->setLayoutCount > PipelineLayout::kMaxSets)
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreatePipelineLayout: too many set layouts");
  PipelineLayout* l;
  if (VkResult r = create_object(device, pAllocator, &l)) return r;
  l->set_count = pCreateInfo->setLayoutCount;
  uint32_t dyn = 0;
  for (uint32_t i = 0; i < l->set_count; ++i) {
    const auto* sl = from_handle<DescriptorSetLayout>(pCreateInfo->pSetLayouts[i]);
    l->dynamic_offset_start[i] = dyn;
    l->dynamic_count[i] = sl ? sl->dynamic_count : 0;
    dyn += l->dynamic_count[i];
    if (sl && sl->push) {
      try {
        copy_set_layout(l->push_layout, *sl);
      } catch (const std::bad_alloc&) {
        destroy_object(l, pAllocator);
        return VK_ERROR_OUT_OF_HOST_MEMORY;
      }
      l->push_set = i;
    }
  }
  for (uint32_t i = 0; i < pCreateInfo->pushConstantRangeCount; ++i) {
    const VkPushConstantRange& r = pCreateInfo->pPushConstantRanges[i];
    l->push_constant_size = std::max(l->push_constant_size, r.offset + r.size);
  }
  *pLayout = to_handle<VkPipelineLayout>(l);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyPipelineLayout(VkDevice, VkPipelineLayout layout,
                                                        const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<PipelineLayout>(layout), pAllocator);
}

static VkResult create_compute_pipeline(VkDevice device, PipelineCache* cache, const VkComputePipelineCreateInfo& ci,
                                        const VkAllocationCallbacks* pAllocator, VkPipeline* out) {
  Pipeline* p;
  if (VkResult r = create_object(device, pAllocator, &p)) return r;
  p->bind_point = VK_PIPELINE_BIND_POINT_COMPUTE;
  try {
    StageSource src;
    VkResult r = stage_source(*from_handle<Device>(device), ci.stage, abi::Stage::kCompute, "vkCreateComputePipelines", src);
    std::unique_ptr<Shader> shader;
    if (r == VK_SUCCESS) r = status_to_result(compile(*src.module, src.options, shader), "vkCreateComputePipelines");
    if (r != VK_SUCCESS) {
      destroy_object(p, pAllocator);
      return r;
    }
    p->compute = std::move(shader);
  } catch (const std::bad_alloc&) {
    destroy_object(p, pAllocator);
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  const Reflection& refl = p->compute->reflection();
  const VkPhysicalDeviceLimits& lim = device_caps(from_handle<Device>(device)->physical).properties.limits;
  if (refl.shared_memory_size > lim.maxComputeSharedMemorySize ||
      uint64_t(refl.local_size[0]) * refl.local_size[1] * refl.local_size[2] > lim.maxComputeWorkGroupInvocations) {
    destroy_object(p, pAllocator);
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "vkCreateComputePipelines: workgroup size or shared memory beyond the limits");
  }
  if (VkResult r = check_subgroup_size(ci.stage, refl, "vkCreateComputePipelines")) {
    destroy_object(p, pAllocator);
    return r;
  }
  p->shared_memory_size = refl.shared_memory_size;
  VkResult r = VK_SUCCESS;
  try {
    r = use_pipeline_cache(cache, ci.flags, {p->compute.get()});
  } catch (const std::bad_alloc&) {
    r = VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  if (r != VK_SUCCESS) {
    destroy_object(p, pAllocator);
    return r;
  }
  p->compute->prepare_machine_code();  // compiles in the background until the first dispatch needs it
  *out = to_handle<VkPipeline>(p);
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateComputePipelines(VkDevice device, VkPipelineCache pipelineCache, uint32_t count,
                                                             const VkComputePipelineCreateInfo* pCreateInfos,
                                                             const VkAllocationCallbacks* pAllocator,
                                                             VkPipeline* pPipelines) {
  return create_pipelines(count, pCreateInfos, pPipelines, [&](const auto& ci, VkPipeline* out) {
    return create_compute_pipeline(device, from_handle<PipelineCache>(pipelineCache), ci, pAllocator, out);
  });
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyPipeline(VkDevice, VkPipeline pipeline, const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<Pipeline>(pipeline), pAllocator);
}
