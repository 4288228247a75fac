// The scene set of mosaic-bench (issue 7): what users draw, each as a Scene
// (tools/render/scene_runner.h) or a compute kernel (tools/compute/kernels.h),
// with an exact reference image where the tool can compute one.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "tools/compute/kernels.h"
#include "tools/render/scene_runner.h"

namespace mosaic_tools {

struct BenchScene {
  std::string name;
  bool is_compute = false;
  Scene scene;    // when !is_compute
  Kernel kernel;  // when is_compute
  // RGBA8 image computed in double precision and rounded once, for the scenes
  // where that is exact to the spec (empty: none).
  std::function<std::vector<uint8_t>()> reference;
};

// quick: smaller images and meshes, so that `mosaic-bench --quick` runs in
// under a minute on 2 cores.
std::vector<BenchScene> bench_scenes(bool quick);

}  // namespace mosaic_tools
