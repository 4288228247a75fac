// Device-group commands of Vulkan 1.1 for Mosaic's one-device groups
// (vkEnumeratePhysicalDeviceGroups, in instance.cpp, reports groups of one).
// With a single physical device, device mask 1 and device index 0 are the
// only valid values, so these commands have nothing to choose between.
#include "icd/command_buffer.h"

using namespace mosaic;

// Peer memory needs two different device indices, which a group of one lacks.
VKAPI_ATTR void VKAPI_CALL mosaic_GetDeviceGroupPeerMemoryFeatures(VkDevice, uint32_t heap, uint32_t local, uint32_t remote,
                                                                   VkPeerMemoryFeatureFlags* pFeatures) {
  if (debug_enabled() && (local != 0 || remote != 0))
    debug_message("vkGetDeviceGroupPeerMemoryFeatures: device indices %u, %u, heap %u: the group has one device", local,
                  remote, heap);
  *pFeatures = 0;
}

// The mask selects device 0, which every command runs on anyway.
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetDeviceMask(VkCommandBuffer, uint32_t mask) {
  if (debug_enabled() && mask != 1) debug_message("vkCmdSetDeviceMask: mask 0x%x, but the group has one device", mask);
}
