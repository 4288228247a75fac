// Pipeline caches: the JIT's machine code of each pipeline stage, as
// relocatable object files keyed by jit::code_key (the program, its
// specialisation, the SIMD width, the host CPU and the build). Their data is
// the spec's header (VkPipelineCacheHeaderVersionOne with the device's
// vendorID, deviceID and pipelineCacheUUID) followed by the entries; data that
// is truncated, corrupt or from another device or build is ignored as a whole.
#pragma once
#include <initializer_list>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "compiler/compiler.h"
#include "icd/device.h"

namespace mosaic {

struct PipelineCache : Object {
  PipelineCache() : Object(VK_OBJECT_TYPE_PIPELINE_CACHE) {}
  std::mutex mutex;  // caches are internally synchronized (unless EXTERNALLY_SYNCHRONIZED, where it costs nothing)
  std::map<std::string, std::shared_ptr<const std::string>> objects;  // code key -> object file
};

// Gives `shader` the cache's machine code for it, if the cache has it; true
// when it does (so the stage needs no compile). `cache` may be null.
bool pipeline_cache_offer(PipelineCache* cache, const Shader& shader);

// Compiles `shader` now if it has no machine code yet and keeps its object file
// in the cache (nothing with the interpreter as the backend). `cache` may be null.
void pipeline_cache_store(PipelineCache* cache, const Shader& shader);

// At the end of pipeline creation, once its stages are final: offers each
// stage the cache's code, and compiles and stores the others. With
// VK_PIPELINE_CREATE_FAIL_ON_PIPELINE_COMPILE_REQUIRED_BIT a pipeline is only
// created when no stage needs compiling, i.e. every stage's machine code is in
// the cache (pipelineCreationCacheControl): else VK_PIPELINE_COMPILE_REQUIRED.
VkResult use_pipeline_cache(PipelineCache* cache, VkPipelineCreateFlags flags, std::initializer_list<const Shader*> stages);

}  // namespace mosaic
