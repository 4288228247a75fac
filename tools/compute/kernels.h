// The compute kernels of the benchmarks (mosaic-compute-bench, mosaic-bench):
// inputs, dispatch size and the exact double-precision reference of each.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "tools/compute/compute_runner.h"

namespace mosaic_tools {

struct Kernel {
  std::string name;
  std::string shader;                         // file name in the benchmark shader folder, without .spv
  std::vector<std::vector<uint8_t>> buffers;  // inputs; the last one is the output
  std::vector<uint8_t> push;
  uint32_t groups[3] = {1, 1, 1};
  std::vector<double> reference;  // expected output values
};

struct Errors {
  double max_abs = 0, max_rel = 0;  // max_rel: max |error| / max |reference|, so near-zero outputs don't dominate
};
// Errors of the float outputs `out` against k.reference.
Errors errors_of(const Kernel& k, const std::vector<uint8_t>& out);

Kernel saxpy(uint32_t n);
Kernel reduce(uint32_t n);
Kernel matmul(uint32_t n);
Kernel mathheavy(uint32_t n);

struct Measured {
  bool ok = false;
  double median_ms = 0, spread = 0;  // spread: (p75 - p25) / median
  Errors err;
  std::vector<uint8_t> output;
};
// Runs k repeats + 1 times (the first is warm-up) on r.
Measured measure(ComputeRunner& r, const Kernel& k, uint32_t repeats, const std::string& shader_dir);

}  // namespace mosaic_tools
