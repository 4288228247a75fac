// Fixed-function and draw state behind optional features, rendered on Mosaic
// (validation layer on, every reported feature enabled) and on lavapipe, and
// compared: independentBlend, logicOp, depthClamp, depthBiasClamp, depthBounds,
// sampleRateShading, alphaToOne, fullDrawIndexUint32, imageCubeArray,
// samplerMirrorClampToEdge, shaderClipDistance, shaderDrawParameters,
// largePoints (point sprites).
#include <gtest/gtest.h>

#include <cmath>

#include "render/render_fixture.h"
#include "tools/render/scenes.h"

using namespace mosaic_tools;

namespace {

// Two triangles crossing in depth: red z 0.2 -> 0.8 along x, green 0.9 -> 0.1,
// steeper, so that slope-scaled depth bias moves the line where they cross.
Scene crossing_scene() {
  Scene s = color_scene({{{-0.9f, -0.8f, 0.2f, 1}, {1, 0, 0, 1}},
                         {{0.9f, -0.8f, 0.8f, 1}, {1, 0, 0, 1}},
                         {{0.0f, 0.9f, 0.5f, 1}, {1, 0, 0, 1}},
                         {{-0.9f, 0.8f, 0.9f, 1}, {0, 1, 0, 1}},
                         {{0.9f, 0.8f, 0.1f, 1}, {0, 1, 0, 1}},
                         {{0.0f, -0.9f, 0.5f, 1}, {0, 1, 0, 1}}});
  s.depth = true;
  return s;
}

// Two overlapping translucent triangles.
Scene overlap_scene(float alpha) {
  return color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {1, 0.2f, 0, alpha}},
                      {{0.5f, -0.9f, 0.5f, 1}, {1, 0.6f, 0, alpha}},
                      {{-0.2f, 0.6f, 0.5f, 1}, {1, 0, 0.4f, alpha}},
                      {{-0.5f, -0.6f, 0.5f, 1}, {0, 0.3f, 1, alpha}},
                      {{0.9f, -0.3f, 0.5f, 1}, {0.5f, 0, 1, alpha}},
                      {{0.3f, 0.9f, 0.5f, 1}, {0, 1, 0.8f, alpha}}});
}

VkPipelineColorBlendAttachmentState blend_state(VkBlendFactor src, VkBlendFactor dst, VkBlendOp op,
                                                VkColorComponentFlags mask = 0xf) {
  return {VK_TRUE, src, dst, op, src, dst, op, mask};
}

}  // namespace

// Attachment 0 blends with src-alpha / one-minus-src-alpha, attachment 1 adds
// with a write mask: the two must not share state.
TEST_F(Render, IndependentBlend) {
  Scene s = overlap_scene(0.6f);
  s.fragment_spirv = spirv("two_outputs.frag");
  s.clear[0] = 0.2f, s.clear[1] = 0.3f, s.clear[2] = 0.4f;
  s.blend_states = {blend_state(VK_BLEND_FACTOR_SRC_ALPHA, VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA, VK_BLEND_OP_ADD),
                    blend_state(VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_ONE, VK_BLEND_OP_ADD,
                                VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_A_BIT)};
  compare("independent-blend", s, {1.0, 2.0}, 1);
}

// Logic ops work on the stored bytes, where a rounding step of an interpolated
// colour can become any difference: the triangles are flat-coloured, and the
// images must be identical.
TEST_F(Render, LogicOps) {
  for (VkLogicOp op : {VK_LOGIC_OP_XOR, VK_LOGIC_OP_AND_REVERSE, VK_LOGIC_OP_EQUIVALENT, VK_LOGIC_OP_OR_INVERTED}) {
    Scene s = color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {1, 0.2f, 0, 1}},
                           {{0.5f, -0.9f, 0.5f, 1}, {1, 0.2f, 0, 1}},
                           {{-0.2f, 0.6f, 0.5f, 1}, {1, 0.2f, 0, 1}},
                           {{-0.5f, -0.6f, 0.5f, 1}, {0, 0.6f, 0.8f, 0.4f}},
                           {{0.9f, -0.3f, 0.5f, 1}, {0, 0.6f, 0.8f, 0.4f}},
                           {{0.3f, 0.9f, 0.5f, 1}, {0, 0.6f, 0.8f, 0.4f}}});
    s.clear[0] = 0.2f, s.clear[1] = 0.6f, s.clear[2] = 1.0f;  // whole bytes: no rounding question
    s.logic_op_enable = true;
    s.logic_op = op;
    compare(("logic-op-" + std::to_string(int(op))).c_str(), s, {0.0, 0.0});
  }
}

// z runs from -0.5 to 1.5: without clamping, near and far planes cut the
// triangle; with it the whole triangle is drawn with depths clamped to [0, 1],
// and the depth test against the second triangle (z 0.6) shows the clamped values.
TEST_F(Render, DepthClamp) {
  Scene s = color_scene({{{-0.9f, -0.9f, -0.5f, 1}, {1, 0, 0, 1}},
                         {{0.9f, -0.9f, 1.5f, 1}, {1, 1, 0, 1}},
                         {{0.0f, 0.9f, 1.5f, 1}, {1, 0, 1, 1}},
                         {{-0.9f, 0.0f, 0.6f, 1}, {0, 1, 0, 1}},
                         {{0.9f, 0.0f, 0.6f, 1}, {0, 1, 0, 1}},
                         {{0.0f, 0.95f, 0.6f, 1}, {0, 1, 0, 1}}});
  s.depth = true;
  s.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
  s.clear_depth = 1.0f;
  s.depth_clamp = true;
  compare("depth-clamp", s, {0.5, 2.0}, 1);
}

// Slope-scaled bias moves the crossing line; large biases push fragments past
// the far plane (clamped to 1, failing LESS against the clear value 1). The
// second scene clamps the bias (depthBiasClamp).
TEST_F(Render, DepthBiasSlopeAndClamp) {
  Scene s = crossing_scene();
  s.depth_bias = true;
  s.depth_bias_slope = 12.0f;
  s.depth_bias_constant = 2.0f;
  compare("depth-bias", s, {std::nullopt, 1.0});
  s.depth_bias_clamp = 0.05f;
  compare("depth-bias-clamp", s, {std::nullopt, 1.0});
  s.depth_bias_slope = -12.0f;
  s.depth_bias_clamp = -0.1f;
  compare("depth-bias-negative-clamp", s, {std::nullopt, 1.0});
}

// The depth bounds test reads the attachment's stored depth, not the fragment's:
// cleared to 0.5 (inside [0.4, 0.6]), the first triangle passes and writes 0.8;
// the second passes only where the first did not write.
TEST_F(Render, DepthBounds) {
  Scene s = color_scene({{{-0.9f, -0.9f, 0.8f, 1}, {1, 0, 0, 1}},
                         {{0.6f, -0.9f, 0.8f, 1}, {1, 0, 0, 1}},
                         {{-0.9f, 0.6f, 0.8f, 1}, {1, 0, 0, 1}},
                         {{0.9f, 0.9f, 0.3f, 1}, {0, 1, 0, 1}},
                         {{-0.8f, 0.9f, 0.3f, 1}, {0, 1, 0, 1}},
                         {{0.9f, -0.8f, 0.3f, 1}, {0, 1, 0, 1}}});
  s.depth = true;
  s.depth_compare = VK_COMPARE_OP_ALWAYS;
  s.clear_depth = 0.5f;
  s.depth_bounds = true;
  s.min_depth_bounds = 0.4f;
  s.max_depth_bounds = 0.6f;
  compare("depth-bounds", s, {0.0, 0.0});
}

// minSampleShading 1 at 4x: the stripes shader runs per sample. Inputs without
// Centroid or Sample may be interpolated anywhere in the pixel (lavapipe takes
// the centre even when shading per sample); Mosaic interpolates at each sample,
// so its image must equal lavapipe's for the same shader with a Sample-decorated
// input. Shading per pixel gives a visibly different image, so the comparison
// would catch sample shading being ignored.
TEST_F(Render, SampleRateShading) {
  Scene s = color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {0, 0, 0, 1}},
                         {{0.9f, -0.7f, 0.5f, 1}, {1, 0.3f, 0, 1}},
                         {{-0.3f, 0.9f, 0.5f, 1}, {0.2f, 1, 1, 1}}});
  s.samples = VK_SAMPLE_COUNT_4_BIT;
  Scene reference = s;
  reference.fragment_spirv = spirv("stripes_sample.frag");
  SceneResult l = lavapipe_->render(reference);
  ASSERT_TRUE(l.ok) << l.error;
  s.fragment_spirv = spirv("stripes.frag");
  s.min_sample_shading = 1.0f;
  SceneResult m = mosaic_->render(s);
  ASSERT_TRUE(m.ok) << m.error;
  for (const std::string& e : mosaic_->take_validation_errors()) ADD_FAILURE() << "validation: " << e;
  // Stripe edges are discontinuities: a sample a rounding step away lands on
  // the other side, so a few pixels differ by a lot.
  compare_images("sample-shading", s, m.rgba, l.rgba, {2.0, 2.0}, 8);
  s.min_sample_shading = 0;
  SceneResult per_pixel = mosaic_->render(s);
  ASSERT_TRUE(per_pixel.ok) << per_pixel.error;
  mosaic::imagediff::CompareResult r;
  mosaic::imagediff::RgbaView a{per_pixel.rgba.data(), s.width, s.height, size_t(s.width) * 4};
  mosaic::imagediff::RgbaView b{l.rgba.data(), s.width, s.height, size_t(s.width) * 4};
  mosaic::imagediff::CompareOptions opt;
  opt.threshold = 8;
  std::string err;
  ASSERT_TRUE(mosaic::imagediff::compare_rgba8(a, b, opt, r, err)) << err;
  EXPECT_GT(r.differing_percent, 10.0) << "per-pixel shading is indistinguishable: the test cannot fail";
}

// Alpha-to-one replaces the shader's alpha before blending: src-alpha blending
// of alpha-0.3 triangles then draws them opaque.
TEST_F(Render, AlphaToOne) {
  Scene s = overlap_scene(0.3f);
  s.blend = true;
  s.alpha_to_one = true;
  s.clear[0] = s.clear[1] = s.clear[2] = 1.0f;
  compare("alpha-to-one", s, {0.5, 2.0}, 1);
}

// Indices above 2^24 (the limit without fullDrawIndexUint32), brought back to
// the vertex buffer by a negative vertexOffset.
TEST_F(Render, FullDrawIndexUint32) {
  Scene s = color_scene({{{-0.8f, -0.7f, 0.5f, 1}, {1, 0, 0, 1}},
                         {{0.7f, -0.9f, 0.5f, 1}, {0, 1, 0, 1}},
                         {{0.1f, 0.8f, 0.5f, 1}, {0, 0, 1, 1}},
                         {{0.8f, 0.8f, 0.5f, 1}, {1, 1, 1, 1}}});
  const uint32_t base = 0x7ffffff0u;
  s.indices = {base + 0, base + 1, base + 2, base + 2, base + 1, base + 3};
  s.vertex_offset = -int32_t(base);
  compare("full-draw-index-uint32", s, {0.5, 2.0}, 1);
}

// imageCubeArray: a cube array view of two cubes, sampled with the layer
// stepping across the image (the last step clamps to the last cube).
TEST_F(Render, CubeArray) {
  compare("cube_array", cube_map_scene(2), {std::nullopt, 1.0});
}

// samplerMirrorClampToEdge: u and v from -1.7 to 1.4 over a 16x16 checker: the
// texture once mirrored below 0, edge texels beyond, nearest and linear.
TEST_F(Render, SamplerMirrorClampToEdge) {
  for (VkFilter filter : {VK_FILTER_NEAREST, VK_FILTER_LINEAR}) {
    const float lo = -1.7f, hi = 1.4f;
    Scene s = color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {lo, lo, 0, 1}},
                           {{0.9f, -0.9f, 0.5f, 1}, {hi, lo, 0, 1}},
                           {{-0.9f, 0.9f, 0.5f, 1}, {lo, hi, 0, 1}},
                           {{0.9f, -0.9f, 0.5f, 1}, {hi, lo, 0, 1}},
                           {{0.9f, 0.9f, 0.5f, 1}, {hi, hi, 0, 1}},
                           {{-0.9f, 0.9f, 0.5f, 1}, {lo, hi, 0, 1}}});
    s.fragment_spirv = spirv("textured.frag");
    s.texture = checker_texture(16, 1, false);
    s.texture.mag = s.texture.min = filter;
    s.texture.address = VK_SAMPLER_ADDRESS_MODE_MIRROR_CLAMP_TO_EDGE;
    // As the plain textured quads: nearest may flip a texel at a boundary within
    // an ulp of a pixel centre; linear weights round differently by a step.
    if (filter == VK_FILTER_NEAREST)
      compare("mirror-clamp-nearest", s, {std::nullopt, 1.0});
    else
      compare("mirror-clamp-linear", s, {1.0, 0.0}, 1);
  }
}

// gl_ClipDistance: triangles, lines and points against two user planes, one of
// them from a per-vertex value, so that clipped vertices interpolate it.
TEST_F(Render, ClipDistances) {
  Scene tri = color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {1, 0, 0, 1.0f}},
                           {{0.9f, -0.7f, 0.5f, 1}, {0, 1, 0, 0.1f}},
                           {{-0.1f, 0.9f, 0.5f, 1}, {0, 0, 1, 0.8f}},
                           {{0.2f, -0.95f, 0.5f, 1}, {1, 1, 0, 0.9f}},
                           {{0.95f, 0.9f, 0.5f, 1}, {0, 1, 1, 0.6f}},
                           {{-0.95f, 0.4f, 0.5f, 1}, {1, 0, 1, 0.2f}}});
  tri.vertex_spirv = spirv("clip_distance.vert");
  compare("clip-distance-triangles", tri, {0.5, 2.0}, 1);
  std::vector<Vertex> v;
  for (int i = 0; i < 24; ++i) {
    float a = float(i) * 0.27f;
    v.push_back({{0.1f * std::cos(a), 0.1f * std::sin(a), 0.5f, 1}, {1, 1, 0, 0.3f + 0.03f * float(i)}});
    v.push_back({{0.9f * std::cos(a), 0.85f * std::sin(a), 0.5f, 1}, {0, 1, 1, 1.0f - 0.035f * float(i)}});
  }
  Scene lines = color_scene(v);
  lines.vertex_spirv = spirv("clip_distance.vert");
  lines.topology = VK_PRIMITIVE_TOPOLOGY_LINE_LIST;
  compare("clip-distance-lines", lines, {std::nullopt, 3.0}, 2);
  Scene points = lines;
  points.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
  compare("clip-distance-points", points, {0.0, 0.0});
}

// gl_BaseVertex (vertexOffset of indexed draws, firstVertex otherwise),
// gl_BaseInstance (firstInstance) and gl_DrawID (0: one draw per command
// without multiDrawIndirect), direct and indirect.
// Flat 64-bit varyings (a dvec3 over two locations, an int64_t) from the
// vertex to the fragment stage, against lavapipe.
TEST_F(Render, Flat64BitVaryings) {
  Scene s = color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {0.2f, 0.4f, 0.6f, 0.5f}},
                         {{0.9f, -0.8f, 0.5f, 1}, {0.9f, 0.1f, 0.3f, 0.25f}},
                         {{0.0f, 0.9f, 0.5f, 1}, {0.3f, 0.8f, 0.1f, 0.75f}}});
  s.vertex_spirv = spirv("varyings64.vert");
  s.fragment_spirv = spirv("varyings64.frag");
  compare("flat-64-bit-varyings", s, {0.5, 1.0}, 1);
}

TEST_F(Render, DrawParameters) {
  Scene s = color_scene({{{0, 0, 0.5f, 1}, {0, 0, 0, 1}},
                         {{0, 0, 0.5f, 1}, {0, 0, 0, 1}},
                         {{0, 0, 0.5f, 1}, {0, 0, 0, 1}},
                         {{-0.6f, -0.7f, 0.5f, 1}, {1, 0, 0, 1}},
                         {{0.1f, -0.6f, 0.5f, 1}, {0, 1, 0, 1}},
                         {{-0.3f, 0.8f, 0.5f, 1}, {0, 0, 1, 1}}});
  s.vertex_spirv = spirv("draw_parameters.vert");
  s.indices = {0, 1, 2};
  s.vertex_offset = 3;  // the first three vertices are never drawn
  s.first_instance = 2;
  s.instances = 2;
  compare("draw-parameters-indexed", s, {0.5, 2.0}, 1);
  Scene t = s;  // non-indexed: BaseVertex is firstVertex (0), the leading vertices are drawn
  t.indices.clear();
  compare("draw-parameters", t, {0.5, 2.0}, 1);
  // Indirect (firstInstance must be 0 there without drawIndirectFirstInstance).
  s.first_instance = 0;
  s.indirect = true;
  compare("draw-parameters-indexed-indirect", s, {0.5, 2.0}, 1);
}

// largePoints: points of sizes 1.2 to 23 (gl_PointSize from the colour's
// alpha) at positions off the pixel grid, shaded with gl_PointCoord.
TEST_F(Render, PointSprites) {
  std::vector<Vertex> v;
  for (int i = 0; i < 12; ++i) {
    float x = -0.8f + 0.31f * float(i % 6) + 0.013f * float(i), y = i < 6 ? -0.55f : 0.45f;
    v.push_back({{x, y, 0.5f, 1}, {0, 0, 0.1f * float(i % 4), 0.05f + 0.08f * float(i)}});
  }
  Scene s = color_scene(v);
  s.vertex_spirv = spirv("point_sprite.vert");
  s.fragment_spirv = spirv("point_coord.frag");
  s.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
  compare("point-sprites", s, {0.5, 2.0}, 1);
}
