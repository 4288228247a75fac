// The child side of mosaic-bench: renders one scene of the bench set (or runs
// its compute kernel) on the driver named by --icd and writes what the parent
// needs into a result file: timings, pipeline creation time and the image (or
// output buffer).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "tools/bench/bench_scenes.h"

namespace mosaic_tools {

struct ChildResult {
  bool ok = false;
  std::string error;
  double median_ms = 0, spread = 0;  // spread: interquartile range over the median
  double pipeline_ms = 0;
  // Pipeline creation plus the warm-up frame: where both drivers pay for
  // compiling shaders (lavapipe and Mosaic compile at the first draw).
  double first_ms = 0;
  std::vector<uint8_t> data;         // RGBA8 image, or the kernel's output buffer
};

// mosaic-bench --child INDEX --icd MANIFEST --frames N --out FILE [--quick]
int child_main(int argc, char** argv);
ChildResult read_child_result(const std::string& path);

}  // namespace mosaic_tools
