// vkCreatePipelineCache, vkGetPipelineCacheData, vkMergePipelineCaches and the
// pipeline creation hooks (icd/pipeline_cache.h).
#include "icd/pipeline_cache.h"

#include <cstring>
#include <vector>

#include "icd/physical_device.h"

using namespace mosaic;

namespace {

// What follows the spec's header: a magic, the entry count, the size and an
// FNV-1a hash of the entries, then per entry its key and object sizes and bytes.
constexpr char kMagic[8] = {'M', 'O', 'S', 'A', 'I', 'C', 'J', '1'};
struct Payload {
  char magic[8];
  uint32_t version;
  uint32_t count;
  uint64_t bytes;     // of the entries after this struct
  uint64_t checksum;  // FNV-1a of those bytes
};
constexpr uint32_t kPayloadVersion = 1;

uint64_t fnv1a(const uint8_t* p, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

VkPipelineCacheHeaderVersionOne device_header(const Device* dev) {
  const VkPhysicalDeviceProperties& p = device_caps(dev->physical).properties;
  VkPipelineCacheHeaderVersionOne h{};
  h.headerSize = sizeof(h);
  h.headerVersion = VK_PIPELINE_CACHE_HEADER_VERSION_ONE;
  h.vendorID = p.vendorID;
  h.deviceID = p.deviceID;
  std::memcpy(h.pipelineCacheUUID, p.pipelineCacheUUID, VK_UUID_SIZE);
  return h;
}

template <class T> void put(std::string& s, const T& v) { s.append(reinterpret_cast<const char*>(&v), sizeof(T)); }

// The serialised entries of `objects` (all of them, or as many whole entries as
// fit in `limit` bytes together with the headers).
std::string serialise(const Device* dev, const std::map<std::string, std::shared_ptr<const std::string>>& objects,
                      size_t limit) {
  std::string entries;
  uint32_t count = 0;
  for (const auto& [key, obj] : objects) {
    const size_t add = 16 + key.size() + obj->size();
    if (sizeof(VkPipelineCacheHeaderVersionOne) + sizeof(Payload) + entries.size() + add > limit) break;
    put(entries, uint64_t(key.size()));
    put(entries, uint64_t(obj->size()));
    entries += key;
    entries += *obj;
    ++count;
  }
  std::string out;
  put(out, device_header(dev));
  Payload pl;
  std::memcpy(pl.magic, kMagic, sizeof(kMagic));
  pl.version = kPayloadVersion;
  pl.count = count;
  pl.bytes = entries.size();
  pl.checksum = fnv1a(reinterpret_cast<const uint8_t*>(entries.data()), entries.size());
  put(out, pl);
  out += entries;
  return out;
}

// Reads initial data into `out`; false (and nothing read) when any part of it
// is not Mosaic's data for this device and build.
bool deserialise(const Device* dev, const uint8_t* data, size_t size,
                 std::map<std::string, std::shared_ptr<const std::string>>& out) {
  VkPipelineCacheHeaderVersionOne want = device_header(dev), have;
  if (size < sizeof(have)) return false;
  std::memcpy(&have, data, sizeof(have));
  if (have.headerSize != sizeof(have) || have.headerVersion != want.headerVersion || have.vendorID != want.vendorID ||
      have.deviceID != want.deviceID || std::memcmp(have.pipelineCacheUUID, want.pipelineCacheUUID, VK_UUID_SIZE) != 0)
    return false;
  data += sizeof(have);
  size -= sizeof(have);
  Payload pl;
  if (size < sizeof(pl)) return size == 0;  // the bare header of a cache without entries
  std::memcpy(&pl, data, sizeof(pl));
  data += sizeof(pl);
  size -= sizeof(pl);
  if (std::memcmp(pl.magic, kMagic, sizeof(kMagic)) != 0 || pl.version != kPayloadVersion || pl.bytes != size ||
      pl.checksum != fnv1a(data, size))
    return false;
  std::map<std::string, std::shared_ptr<const std::string>> read;
  for (uint32_t i = 0; i < pl.count; ++i) {
    uint64_t key_size, obj_size;
    if (size < 16) return false;
    std::memcpy(&key_size, data, 8);
    std::memcpy(&obj_size, data + 8, 8);
    data += 16;
    size -= 16;
    if (key_size > size || obj_size > size - key_size || obj_size == 0) return false;
    std::string key(reinterpret_cast<const char*>(data), key_size);
    read[std::move(key)] = std::make_shared<const std::string>(reinterpret_cast<const char*>(data) + key_size, obj_size);
    data += key_size + obj_size;
    size -= key_size + obj_size;
  }
  if (size != 0) return false;
  out.merge(read);
  return true;
}

}  // namespace

namespace mosaic {

bool pipeline_cache_offer(PipelineCache* cache, const Shader& shader) {
  if (!cache) return false;
  const std::string key = shader.machine_code_key();
  if (key.empty()) return false;
  std::shared_ptr<const std::string> obj;
  {
    std::lock_guard<std::mutex> lock(cache->mutex);
    auto it = cache->objects.find(key);
    if (it == cache->objects.end()) return false;
    obj = it->second;
  }
  shader.offer_machine_code(std::move(obj));
  return true;
}

void pipeline_cache_store(PipelineCache* cache, const Shader& shader) {
  if (!cache) return;
  const std::string key = shader.machine_code_key();
  if (key.empty()) return;
  std::shared_ptr<const std::string> obj = shader.machine_code();  // compiles now if needed
  if (!obj) return;  // the JIT refused this program: the interpreter runs it
  std::lock_guard<std::mutex> lock(cache->mutex);
  cache->objects.emplace(key, std::move(obj));
}

VkResult use_pipeline_cache(PipelineCache* cache, VkPipelineCreateFlags flags, std::initializer_list<const Shader*> stages) {
  bool all_cached = true;
  for (const Shader* s : stages)
    if (s) all_cached &= pipeline_cache_offer(cache, *s);
  if ((flags & VK_PIPELINE_CREATE_FAIL_ON_PIPELINE_COMPILE_REQUIRED_BIT) && !all_cached) {
    if (debug_enabled()) debug_message("vkCreate*Pipelines: FAIL_ON_PIPELINE_COMPILE_REQUIRED and a stage's machine code is not in the cache");
    return VK_PIPELINE_COMPILE_REQUIRED;
  }
  for (const Shader* s : stages)
    if (s) pipeline_cache_store(cache, *s);  // offered stages load their object here: nothing compiles
  return VK_SUCCESS;
}

}  // namespace mosaic

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreatePipelineCache(VkDevice device, const VkPipelineCacheCreateInfo* pCreateInfo,
                                                          const VkAllocationCallbacks* pAllocator,
                                                          VkPipelineCache* pCache) {
  PipelineCache* c;
  if (VkResult r = create_object(device, pAllocator, &c)) return r;
  try {
    // The spec lets incompatible initial data be ignored: the cache starts empty.
    if (pCreateInfo->initialDataSize &&
        !deserialise(from_handle<Device>(device), static_cast<const uint8_t*>(pCreateInfo->pInitialData),
                     pCreateInfo->initialDataSize, c->objects) &&
        debug_enabled())
      debug_message("vkCreatePipelineCache: initial data (%zu bytes) is not this device's and build's; ignored",
                    pCreateInfo->initialDataSize);
  } catch (const std::bad_alloc&) {
    destroy_object(c, pAllocator);
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  *pCache = to_handle<VkPipelineCache>(c);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyPipelineCache(VkDevice, VkPipelineCache cache,
                                                       const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<PipelineCache>(cache), pAllocator);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetPipelineCacheData(VkDevice device, VkPipelineCache cache, size_t* pDataSize,
                                                           void* pData) {
  PipelineCache* c = from_handle<PipelineCache>(cache);
  const Device* dev = from_handle<Device>(device);
  try {
    std::lock_guard<std::mutex> lock(c->mutex);
    if (!pData) {
      *pDataSize = serialise(dev, c->objects, SIZE_MAX).size();
      return VK_SUCCESS;
    }
    if (*pDataSize < sizeof(VkPipelineCacheHeaderVersionOne)) {
      *pDataSize = 0;
      return VK_INCOMPLETE;
    }
    std::string all = serialise(dev, c->objects, SIZE_MAX);
    if (all.size() <= *pDataSize) {
      std::memcpy(pData, all.data(), all.size());
      *pDataSize = all.size();
      return VK_SUCCESS;
    }
    // Whole entries only, so that what was written is valid data on its own.
    std::string part = serialise(dev, c->objects, *pDataSize);
    const size_t n = part.size() <= *pDataSize ? part.size() : sizeof(VkPipelineCacheHeaderVersionOne);
    std::memcpy(pData, part.data(), n);
    *pDataSize = n;
    return VK_INCOMPLETE;
  } catch (const std::bad_alloc&) {
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_MergePipelineCaches(VkDevice, VkPipelineCache dstCache, uint32_t count,
                                                          const VkPipelineCache* pSrcCaches) {
  PipelineCache* dst = from_handle<PipelineCache>(dstCache);
  try {
    for (uint32_t i = 0; i < count; ++i) {
      PipelineCache* src = from_handle<PipelineCache>(pSrcCaches[i]);
      if (src == dst) continue;  // not allowed, and nothing to do
      std::map<std::string, std::shared_ptr<const std::string>> copy;
      {
        std::lock_guard<std::mutex> lock(src->mutex);
        copy = src->objects;
      }
      std::lock_guard<std::mutex> lock(dst->mutex);
      dst->objects.merge(copy);  // keys already in dst keep dst's (equal) object
    }
  } catch (const std::bad_alloc&) {
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  return VK_SUCCESS;
}
