// Shader modules and pipelines. A pipeline owns its compiled stages; the queue
// worker calls them through the shader ABI.
#pragma once
#include <memory>

#include "compiler/compiler.h"
#include "icd/descriptor.h"

namespace mosaic {

struct ShaderModule : Object {
  ShaderModule() : Object(VK_OBJECT_TYPE_SHADER_MODULE) {}
  std::unique_ptr<Module> module;
};

struct Pipeline : Object {
  Pipeline() : Object(VK_OBJECT_TYPE_PIPELINE) {}
  VkPipelineBindPoint bind_point = VK_PIPELINE_BIND_POINT_COMPUTE;
  std::unique_ptr<Shader> compute;
  uint32_t shared_memory_size = 0;
};

struct PipelineCache : Object {
  PipelineCache() : Object(VK_OBJECT_TYPE_PIPELINE_CACHE) {}
};

}  // namespace mosaic
