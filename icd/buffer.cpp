// vkCreateBuffer, buffer views and buffer memory binding.
#include <algorithm>

#include "icd/physical_device.h"
#include "icd/resource.h"

using namespace mosaic;

static VkMemoryRequirements buffer_requirements(VkDeviceSize size) {
  VkMemoryRequirements r;
  r.alignment = kMinMemoryAlignment;
  r.size = (size + r.alignment - 1) & ~(r.alignment - 1);
  r.memoryTypeBits = (1u << kMemoryTypeCount) - 1;
  return r;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateBuffer(VkDevice device, const VkBufferCreateInfo* pCreateInfo,
                                                   const VkAllocationCallbacks* pAllocator, VkBuffer* pBuffer) {
  if (pCreateInfo->flags & (VK_BUFFER_CREATE_SPARSE_BINDING_BIT | VK_BUFFER_CREATE_PROTECTED_BIT))
    MOSAIC_FAIL(VK_ERROR_FEATURE_NOT_PRESENT, "vkCreateBuffer: sparse and protected buffers are not supported");
  Buffer* b;
  if (VkResult r = create_object(device, pAllocator, &b)) return r;
  b->size = pCreateInfo->size;
  b->usage = pCreateInfo->usage;
  b->flags = pCreateInfo->flags;
  *pBuffer = to_handle<VkBuffer>(b);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyBuffer(VkDevice, VkBuffer buffer, const VkAllocationCallbacks* pAllocator) {
  Buffer* b = from_handle<Buffer>(buffer);
  if (b && b->device) b->device->addresses.remove(b);
  destroy_object(b, pAllocator);
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetBufferMemoryRequirements(VkDevice, VkBuffer buffer,
                                                              VkMemoryRequirements* pReqs) {
  *pReqs = buffer_requirements(from_handle<Buffer>(buffer)->size);
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetBufferMemoryRequirements2(VkDevice, const VkBufferMemoryRequirementsInfo2* pInfo,
                                                               VkMemoryRequirements2* pReqs) {
  pReqs->memoryRequirements = buffer_requirements(from_handle<Buffer>(pInfo->buffer)->size);
  fill_dedicated_requirements(pReqs->pNext);
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetDeviceBufferMemoryRequirements(VkDevice, const VkDeviceBufferMemoryRequirements* pInfo,
                                                                    VkMemoryRequirements2* pReqs) {
  pReqs->memoryRequirements = buffer_requirements(pInfo->pCreateInfo->size);
  fill_dedicated_requirements(pReqs->pNext);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_BindBufferMemory(VkDevice device, VkBuffer buffer, VkDeviceMemory memory,
                                                       VkDeviceSize offset) {
  Buffer* b = from_handle<Buffer>(buffer);
  DeviceMemory* mem = from_handle<DeviceMemory>(memory);
  b->data = mem->data + offset;
  if ((b->usage & VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT) && b->size && offset < mem->size) {
    // Only the memory the buffer covers (the bind is valid: size fits the memory).
    uint64_t begin = reinterpret_cast<uintptr_t>(b->data);
    uint64_t end = begin + std::min<uint64_t>(b->size, mem->size - offset);
    b->device = from_handle<Device>(device);
    b->device->addresses.add(b, mem, begin, end);
  }
  return VK_SUCCESS;
}

// The device address is the host pointer (Vulkan 1.2 core; the KHR and EXT
// names alias these).
VKAPI_ATTR VkDeviceAddress VKAPI_CALL mosaic_GetBufferDeviceAddress(VkDevice, const VkBufferDeviceAddressInfo* pInfo) {
  return reinterpret_cast<uintptr_t>(from_handle<Buffer>(pInfo->buffer)->data);
}

// bufferDeviceAddressCaptureReplay is not reported: no opaque addresses to give.
VKAPI_ATTR uint64_t VKAPI_CALL mosaic_GetBufferOpaqueCaptureAddress(VkDevice, const VkBufferDeviceAddressInfo*) {
  return 0;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_BindBufferMemory2(VkDevice device, uint32_t count,
                                                        const VkBindBufferMemoryInfo* pInfos) {
  for (uint32_t i = 0; i < count; ++i)
    mosaic_BindBufferMemory(device, pInfos[i].buffer, pInfos[i].memory, pInfos[i].memoryOffset);
  return VK_SUCCESS;
}

// raster's view of a texel buffer: a 1D image, one level, one layer. With
// VK_WHOLE_SIZE the element count rounds down (the spec's floor rule).
static void build_texels(BufferView* v) {
  const raster::FormatInfo* f = raster::format_info(v->format);
  if (!f || !f->block_bytes || !v->buffer->data || v->offset > v->buffer->size) return;  // reads zeros
  raster::SampledImage& t = v->texels;
  const uint64_t elements = std::min<uint64_t>(std::min(v->range, v->buffer->size - v->offset) / f->block_bytes, kMaxTexelBufferElements);
  t.format = f;
  t.view_type = raster::ViewType::k1D;
  raster::Surface& s = t.level[0];
  s.base = v->buffer->data + v->offset;
  s.format = v->format;
  s.width = uint32_t(elements);
  s.height = s.depth = s.layers = 1;
  s.row_pitch = s.slice_pitch = s.layer_pitch = elements * f->block_bytes;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateBufferView(VkDevice device, const VkBufferViewCreateInfo* pCreateInfo,
                                                       const VkAllocationCallbacks* pAllocator, VkBufferView* pView) {
  BufferView* v;
  if (VkResult r = create_object(device, pAllocator, &v)) return r;
  v->buffer = from_handle<Buffer>(pCreateInfo->buffer);
  v->format = pCreateInfo->format;
  v->offset = pCreateInfo->offset;
  v->range = pCreateInfo->range == VK_WHOLE_SIZE ? v->buffer->size - v->offset : pCreateInfo->range;
  build_texels(v);
  *pView = to_handle<VkBufferView>(v);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyBufferView(VkDevice, VkBufferView view,
                                                    const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<BufferView>(view), pAllocator);
}
