// Runs one compute shader on one Vulkan driver, chosen by its ICD manifest, in
// this process: the loader reads VK_ICD_FILENAMES at each vkCreateInstance, so
// Mosaic and lavapipe can be compared side by side in one run. Used by the
// differential tests and by mosaic-compute-bench.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <vector>

#include "tools/vkutil/driver.h"

namespace mosaic_tools {

struct ComputeJob {
  std::vector<uint32_t> spirv;
  std::vector<std::vector<uint8_t>>* buffers = nullptr;  // storage buffers at set 0, bindings 0..n-1; read back
  std::vector<uint8_t> push_constants;
  uint32_t groups[3] = {1, 1, 1};
  uint32_t repeats = 1;  // dispatches timed (each in its own submission)
};

struct ComputeResult {
  bool ok = false;
  std::string error;
  std::vector<double> dispatch_ms;  // one per repeat
  double median_ms() const;
};

class ComputeRunner {
 public:
  explicit ComputeRunner(const std::string& icd_manifest) : driver_(icd_manifest) {}
  ComputeRunner(const ComputeRunner&) = delete;
  ComputeRunner& operator=(const ComputeRunner&) = delete;

  bool ok() const { return driver_.ok(); }
  const std::string& device_name() const { return driver_.name; }
  const std::string& error() const { return driver_.error; }
  // The buffers' contents after the last repeat are written back into job.buffers.
  ComputeResult run(const ComputeJob& job);

 private:
  Driver driver_;
};

std::vector<uint32_t> load_spirv_file(const std::string& path);

}  // namespace mosaic_tools
