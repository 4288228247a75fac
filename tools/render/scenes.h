// The scene set shared by the rendering tests and the benchmark: each builds a
// Scene (tools/render/scene_runner.h) with its shaders and geometry.
#pragma once
#include <cstdint>
#include <vector>

#include "tools/render/scene_runner.h"

namespace mosaic_tools {

// SPIR-V of one of tools/render/shaders, by file name ("color.vert").
std::vector<uint32_t> spirv(const char* name);

struct Vertex {
  float pos[4];
  float color[4];
};

// Clip-space vertices with colours, drawn with color.vert / color.frag.
Scene color_scene(const std::vector<Vertex>& verts);

// A lit UV sphere (24 x 32 quads) under perspective, depth-tested, 128x96.
Scene lit_sphere_scene(VkSampleCountFlagBits samples);

}  // namespace mosaic_tools
