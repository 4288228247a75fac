// Shader modules and pipelines. A pipeline owns its compiled stages; the queue
// worker calls them through the shader ABI.
#pragma once
#include <memory>

#include "compiler/compiler.h"
#include "icd/descriptor.h"
#include "raster/draw.h"

namespace mosaic {

struct ShaderModule : Object {
  ShaderModule() : Object(VK_OBJECT_TYPE_SHADER_MODULE) {}
  std::shared_ptr<const Module> module;  // shared: pipeline libraries keep it for link-time optimization
};

// The SPIR-V of a pipeline stage and how it is compiled.
struct StageSource {
  std::shared_ptr<const Module> module;
  CompileOptions options;
};

struct Pipeline : Object {
  Pipeline() : Object(VK_OBJECT_TYPE_PIPELINE) {}
  VkPipelineBindPoint bind_point = VK_PIPELINE_BIND_POINT_COMPUTE;
  std::unique_ptr<Shader> compute;
  uint32_t shared_memory_size = 0;

  // Graphics: the stages and the fixed-function state, with the groups listed
  // in dynamic_mask (icd/dynamic_state.h) taken from vkCmdSet* instead.
  // Shaders are shared with the libraries a pipeline was linked from, so
  // destroying those leaves it whole.
  std::shared_ptr<Shader> vertex, geometry, fragment;  // geometry: optional, part of pre-rasterization
  std::shared_ptr<Shader> tess_control, tess_evaluation;  // optional (both or neither), part of pre-rasterization
  StageSource vertex_source;  // for VK_PIPELINE_CREATE_LINK_TIME_OPTIMIZATION_BIT_EXT links
  raster::DrawState state;
  uint64_t dynamic_mask = 0;
  // VK_EXT_graphics_pipeline_library: the parts of the graphics pipeline this
  // one holds (VkGraphicsPipelineLibraryFlagsEXT); only their fields of
  // `state` and bits of dynamic_mask mean anything in a library, which cannot
  // be bound.
  VkGraphicsPipelineLibraryFlagsEXT parts = 0;
  bool is_library = false;
};

struct PipelineCache;

// vkCreate*Pipelines: creates each, nulls the failed ones, returns the first
// error. EARLY_RETURN_ON_FAILURE stops at the first pipeline that is not
// created; the rest stay VK_NULL_HANDLE. (A pipeline that may not be compiled,
// FAIL_ON_PIPELINE_COMPILE_REQUIRED, is `create`'s business: use_pipeline_cache.)
template <class Info, class Create>
VkResult create_pipelines(uint32_t count, const Info* infos, VkPipeline* out, Create create) {
  VkResult result = VK_SUCCESS;
  for (uint32_t i = 0; i < count; ++i) out[i] = VK_NULL_HANDLE;
  for (uint32_t i = 0; i < count; ++i) {
    VkResult r = create(infos[i], &out[i]);
    if (r != VK_SUCCESS && result == VK_SUCCESS) result = r;
    if (r != VK_SUCCESS && (infos[i].flags & VK_PIPELINE_CREATE_EARLY_RETURN_ON_FAILURE_BIT)) break;
  }
  return result;
}

// Subgroup size control (Vulkan 1.3): the one subgroup size is 8, so a
// VkPipelineShaderStageRequiredSubgroupSizeCreateInfo must ask for 8 and is
// only valid for compute; ALLOW_VARYING_SUBGROUP_SIZE changes nothing, and
// REQUIRE_FULL_SUBGROUPS needs a workgroup X size that is a multiple of 8 (the
// application's obligation), which makes every subgroup full.
VkResult check_subgroup_size(const VkPipelineShaderStageCreateInfo& s, const Reflection& refl, const char* where);

// A stage's SPIR-V (its shader module, or the VkShaderModuleCreateInfo chained
// to it when module is VK_NULL_HANDLE, as VK_EXT_graphics_pipeline_library
// allows) and compile options (entry point, stage, specialization constants,
// the device's SIMD width). `where` names the command in MOSAIC_DEBUG messages.
VkResult stage_source(const Device& device, const VkPipelineShaderStageCreateInfo& s, abi::Stage stage,
                      const char* where, StageSource& out);

}  // namespace mosaic
