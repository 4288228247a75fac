// Descriptor sets and push constants bound at a bind point, as the shader ABI
// reads them.
#pragma once
#include <memory>
#include <vector>

#include "compiler/shader_abi.h"
#include "icd/command_buffer.h"
#include "icd/descriptor.h"
#include "icd/device_address.h"

namespace mosaic {

// The ABI view of the bound sets, with dynamic offsets applied to copies of the
// dynamic descriptors (the sets themselves stay untouched).
struct ResolvedResources {
  abi::DescriptorSet sets[BoundDescriptors::kMaxSets];
  std::vector<abi::DescriptorBinding> bindings;
  std::vector<abi::Descriptor> elements;
  abi::Resources res;
  std::shared_ptr<const AddressRanges> addresses;  // held while the command's shaders run
  // The push constants as the command saw them: a draw's fragments are shaded
  // when its pass flushes, after later vkCmdPushConstants.
  uint8_t push_constants[256];

  // Also points res.cancel at the device's lost flag (the watchdog's).
  void build(const uint8_t* push_constants, const BoundDescriptors& b, const Device& device);
};

}  // namespace mosaic
