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
// One triangle with a colour gradient (color.vert) shaded by `fragment` (a
// shader of tools/render/shaders reading location 0's colour), over a blue-grey clear.
Scene gradient_scene(const char* fragment);

// A lit UV sphere (24 x 32 quads) under perspective, depth-tested, 128x96.
Scene lit_sphere_scene(VkSampleCountFlagBits samples);

// Two passes: a shadow map of `map_size` squared drawn from a directional
// light, then a ground plane, nine boxes and a sphere lit through it with
// four-tap percentage-closer filtering (shadowed.vert/frag), width x height.
Scene shadow_map_scene(uint32_t width, uint32_t height, uint32_t map_size);

// RGBA8 texture of `size` x `size` (a power of two) with all mips down to 1x1,
// box-filtered: a checkerboard of `cell`-texel squares in varied colours.
SceneTexture checker_texture(uint32_t size, uint32_t cell, bool mips);

// A screen-aligned quad textured with checker_texture(16, 1) (uv 0..1.3, repeat),
// filtered with `filter` (textured.frag), 64x64.
Scene textured_quad_scene(VkFilter filter);

// A ground plane receding to a grazing angle under perspective, textured with
// a mip-mapped checker_texture(64, 4), trilinear filtering, 96x64.
Scene ground_plane_scene();

// The ground plane at a grazing angle, 192x128, textured with a mip-mapped
// checker_texture(256, 16), trilinear, with anisotropic filtering up to
// `max_anisotropy` (0: off).
Scene anisotropic_ground_plane_scene(float max_anisotropy);

// The ground plane drawn with textured_ops.frag: bias, gradients, explicit LOD
// and a texel offset, one per screen quarter.
Scene texture_ops_scene();

// A quad whose interpolated directions sweep five faces of a cube map (8x8 per
// face, a checker tinted per face), nearest filtering, 64x64 (cube.frag).
// cubes > 1: a cube array of that many (tinted per layer), the cube chosen by
// the pixel's x (cube_array.frag).
Scene cube_map_scene(uint32_t cubes = 1);

}  // namespace mosaic_tools
