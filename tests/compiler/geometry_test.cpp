// The geometry stage through the SIMD-group ABI entry: per-vertex input
// arrays, gl_PrimitiveIDIn / gl_InvocationID, EmitVertex / EndPrimitive into
// abi::GeometryOutput (compiler/geometry.h), in both backends (the suite runs
// under MOSAIC_BACKEND=interp too) and at both SIMD widths.
#include "harness.h"

namespace mosaic::test {
namespace {

class Geometry : public testing::TestWithParam<Config> {};

std::unique_ptr<Shader> compile_strips(const Config& cfg, Status* status = nullptr, uint32_t max_vertices = 0) {
  std::vector<uint32_t> words = load_spv("strips_geom");
  // OpExecutionMode %main OutputVertices n: optionally raised past the limit.
  for (size_t i = 5; max_vertices && i < words.size(); i += words[i] >> 16)
    if ((words[i] & 0xffffu) == 16 && words[i + 2] == 26) words[i + 3] = max_vertices;
  std::unique_ptr<Module> mod;
  Status st = Module::create(words, mod);
  if (!st.is_ok()) { if (status) *status = st; return nullptr; }
  CompileOptions opt;
  opt.stage = abi::Stage::kGeometry;
  opt.optimize = cfg.optimize;
  opt.simd_width = cfg.width;
  std::unique_ptr<Shader> sh;
  st = compile(*mod, opt, sh);
  if (status) *status = st;
  return st.is_ok() ? std::move(sh) : nullptr;
}

TEST_P(Geometry, StripsPerLane) {
  Status st;
  std::unique_ptr<Shader> sh = compile_strips(GetParam(), &st);
  ASSERT_TRUE(sh) << st.message;
  const ir::GeometryInfo& gi = sh->reflection().geometry;
  EXPECT_EQ(gi.input_vertices, 3u);
  EXPECT_EQ(gi.output, ir::GeometryOutputKind::kLineStrip);
  EXPECT_EQ(gi.max_vertices, 3u);
  EXPECT_EQ(gi.invocations, 2u);

  const uint32_t W = GetParam().width;
  // Inputs: vertex v of lane l at position (l, v, 10 l + v, 1), varying v = (l + v / 4, -l).
  std::vector<std::vector<uint32_t>> in(abi::kGeometryInputSlots, std::vector<uint32_t>(W, 0));
  auto pos_in = [](uint32_t l, uint32_t v, uint32_t c) {
    const float p[4] = {float(l), float(v), float(10 * l + v), 1.0f};
    return p[c];
  };
  auto var_in = [](uint32_t l, uint32_t v, uint32_t c) { return c == 0 ? float(l) + float(v) / 4.0f : -float(l); };
  for (uint32_t v = 0; v < 3; ++v)
    for (uint32_t l = 0; l < W; ++l) {
      for (uint32_t c = 0; c < 4; ++c) in[v * abi::kSlotCount + abi::kSlotPosition + c][l] = bits(pos_in(l, v, c));
      for (uint32_t c = 0; c < 2; ++c) in[v * abi::kSlotCount + 4 + c][l] = bits(var_in(l, v, c));  // location 1
    }
  std::vector<const uint32_t*> in_ptr;
  for (auto& s : in) in_ptr.push_back(s.data());
  std::vector<std::vector<uint32_t>> out(abi::kSlotCount, std::vector<uint32_t>(W, 0));
  std::vector<uint32_t*> out_ptr;
  for (auto& s : out) out_ptr.push_back(s.data());
  std::vector<uint32_t> prim(W), inv(W);
  for (uint32_t l = 0; l < W; ++l) {
    prim[l] = 5 + l;
    inv[l] = l % 2;
  }
  // Captured words: o.xy (slots 0, 1), then gl_Position.
  const uint32_t slots[6] = {0, 1, abi::kSlotPosition, abi::kSlotPosition + 1, abi::kSlotPosition + 2,
                             abi::kSlotPosition + 3};
  abi::GeometryOutput go;
  go.max_vertices = 3;
  go.slot_count = 6;
  go.slots = slots;
  std::vector<uint32_t> verts(size_t(W) * 3 * 6, 0xdeadbeefu);
  std::vector<uint8_t> starts(size_t(W) * 3, 7);
  go.vertices = verts.data();
  go.strip_start = starts.data();
  abi::SimdGroup g;
  g.lane_count = W;
  g.exec_mask = (1u << (W - 1)) - 1u;  // last lane inactive
  g.inputs = in_ptr.data();
  g.outputs = out_ptr.data();
  g.primitive_id = prim.data();
  g.invocation_id = inv.data();
  g.geometry = &go;
  abi::StageEntry e = sh->entry();
  abi::Resources res;
  ASSERT_EQ(e.run_simd_group(e.stage, &res, &g), 0);
  for (uint32_t l = 0; l < W; ++l) {
    const uint32_t n = l + 1 < W ? prim[l] % 3 + 1 : 0;
    ASSERT_EQ(go.count[l], n) << "lane " << l;
    for (uint32_t k = 0; k < n; ++k) {
      const uint32_t* r = &verts[(size_t(l) * 3 + k) * 6];
      EXPECT_EQ(f32(r[0]), var_in(l, k, 0) * 2.0f) << l << " " << k;
      EXPECT_EQ(f32(r[1]), var_in(l, k, 1) * 2.0f);
      for (uint32_t c = 0; c < 4; ++c) EXPECT_EQ(f32(r[2 + c]), pos_in(l, k, c) + float(inv[l])) << l << " " << k << " " << c;
      const bool cut = k == 1 && prim[l] % 2 == 0;
      EXPECT_EQ(starts[size_t(l) * 3 + k], k == 0 || cut ? 1 : 0) << l << " " << k;
    }
  }
}

TEST_P(Geometry, LimitsAreEnforced) {
  Status st;
  EXPECT_FALSE(compile_strips(GetParam(), &st, abi::kMaxGeometryOutputVertices + 1));
  EXPECT_EQ(st.code, StatusCode::kUnsupported) << st.message;
  EXPECT_TRUE(compile_strips(GetParam(), &st, abi::kMaxGeometryOutputVertices)) << st.message;
}

INSTANTIATE_TEST_SUITE_P(All, Geometry, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
