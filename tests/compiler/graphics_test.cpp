// Vertex and fragment stages through the SIMD-group ABI entry.
#include <cmath>

#include "compiler/interp.h"
#include "compiler/passes.h"
#include "harness.h"

namespace mosaic::test {
namespace {

class Graphics : public testing::TestWithParam<Config> {};

// SoA lane arrays for every abi slot.
struct Slots {
  std::vector<std::vector<uint32_t>> data;
  std::vector<const uint32_t*> in;
  std::vector<uint32_t*> out;
  explicit Slots(uint32_t lanes) : data(abi::kSlotCount, std::vector<uint32_t>(lanes, 0xdeadbeefu)) {
    for (auto& d : data) { in.push_back(d.data()); out.push_back(d.data()); }
  }
  float f(uint32_t slot, uint32_t lane) const { return f32(data[slot][lane]); }
};

TEST_P(Graphics, VertexStage) {
  std::unique_ptr<Shader> sh;
  std::unique_ptr<Module> mod;
  ASSERT_OK(Module::create(load_spv("transform_vert"), mod));
  ASSERT_EQ(mod->entry_points()[0].stage, abi::Stage::kVertex);
  CompileOptions opt;
  opt.stage = abi::Stage::kVertex;
  opt.optimize = GetParam().optimize;
  opt.simd_width = GetParam().width;
  ASSERT_OK(compile(*mod, opt, sh));
  const Reflection& r = sh->reflection();
  ASSERT_EQ(r.inputs.size(), 2u);
  ASSERT_EQ(r.outputs.size(), 3u);
  EXPECT_EQ(r.push_constant_size, 64u);
  EXPECT_EQ(r.builtin_outputs & 1u, 1u);
  for (const ir::InterfaceVar& v : r.outputs) {
    EXPECT_EQ(v.flat, v.location == 1);
    EXPECT_EQ(v.no_perspective, v.location == 2);
  }
  const uint32_t W = GetParam().width;
  Slots in(W), out(W);
  std::vector<uint32_t> vid(W), iid(W);
  for (uint32_t l = 0; l < W; ++l) {
    for (uint32_t c = 0; c < 4; ++c) in.data[c][l] = bits(float(l) + float(c) * 0.5f + (c == 3 ? 1.0f : 0.0f));
    in.data[4][l] = bits(float(l) * 0.25f);
    in.data[5][l] = bits(1.0f - float(l) * 0.125f);
    vid[l] = l + 100;
    iid[l] = 3;
  }
  float mvp[16];  // column-major: scale x by 2, translate z by 1
  for (int k = 0; k < 16; ++k) mvp[k] = (k % 5 == 0) ? 1.0f : 0.0f;
  mvp[0] = 2.0f;
  mvp[14] = 1.0f;
  abi::Resources res;
  res.push_constants = reinterpret_cast<const uint8_t*>(mvp);
  res.push_constant_size = 64;
  abi::SimdGroup g;
  g.lane_count = W;
  g.exec_mask = (1u << (W - 1)) - 1u;  // last lane inactive
  g.vertex_index = vid.data();
  g.instance_index = iid.data();
  g.inputs = in.in.data();
  g.outputs = out.out.data();
  abi::StageEntry e = sh->entry();
  ASSERT_NE(e.run_simd_group, nullptr);
  ASSERT_EQ(e.run_simd_group(e.stage, &res, &g), 0);
  for (uint32_t l = 0; l + 1 < W; ++l) {
    float x = f32(in.data[0][l]), y = f32(in.data[1][l]), z = f32(in.data[2][l]), w = f32(in.data[3][l]);
    EXPECT_EQ(out.f(abi::kSlotPosition + 0, l), 2.0f * x + 0.0f * y + 0.0f * z + 0.0f * w);
    float pz = 0.0f * x + 0.0f * y + 1.0f * z + 1.0f * w;
    EXPECT_EQ(out.f(abi::kSlotPosition + 2, l), pz);
    EXPECT_EQ(out.f(abi::kSlotPosition + 3, l), w);
    EXPECT_EQ(out.f(0, l), f32(in.data[4][l]) * 2.0f);
    EXPECT_EQ(out.f(1, l), f32(in.data[5][l]) * 2.0f);
    EXPECT_EQ(out.data[4][l], (l + 100) * 10 + 3);
    EXPECT_EQ(out.f(8, l), pz / w);
  }
  EXPECT_EQ(out.data[0][W - 1], 0xdeadbeefu);  // inactive lane untouched
}

TEST_P(Graphics, FragmentStageQuadsAndDiscard) {
  std::unique_ptr<Module> mod;
  ASSERT_OK(Module::create(load_spv("shade_frag"), mod));
  CompileOptions opt;
  opt.stage = abi::Stage::kFragment;
  opt.optimize = GetParam().optimize;
  opt.simd_width = GetParam().width;
  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile(*mod, opt, sh));
  EXPECT_TRUE(sh->reflection().discards);
  EXPECT_FALSE(sh->reflection().has_side_effects);
  const uint32_t W = GetParam().width;
  Slots in(W), out(W);
  std::vector<float> fx(W), fy(W);
  std::vector<uint32_t> ff(W);
  for (uint32_t l = 0; l < W; ++l) {
    uint32_t q = l / 4, qx = (l & 1), qy = (l >> 1) & 1;
    fx[l] = float(q * 2 + qx) + 0.5f;
    fy[l] = float(qy) + 0.5f;
    // uv.x = 3*x^2 (so fine and coarse d/dx differ per row), uv.y = 5*y
    in.data[0][l] = bits(3.0f * fx[l] * fx[l] + fy[l]);
    in.data[1][l] = bits(5.0f * fy[l] * fy[l]);
    in.data[4][l] = 7;
    ff[l] = l & 1;
  }
  in.data[0][W - 1] = bits(5000.0f);  // discarded lane
  abi::SimdGroup g;
  g.lane_count = W;
  g.exec_mask = (1u << W) - 1u;
  g.helper_mask = 0;
  g.frag_coord[0] = fx.data();
  g.frag_coord[1] = fy.data();
  g.front_facing = ff.data();
  g.inputs = in.in.data();
  g.outputs = out.out.data();
  abi::Resources res;
  abi::StageEntry e = sh->entry();
  ASSERT_EQ(e.run_simd_group(e.stage, &res, &g), 0);
  EXPECT_EQ(g.killed_mask, 1u << (W - 1));
  for (uint32_t l = 0; l + 4 < W; ++l) {  // the last quad holds the discarded lane
    uint32_t q = l & ~3u;
    auto u = [&](uint32_t k) { return f32(in.data[0][q + k]); };
    auto v = [&](uint32_t k) { return f32(in.data[1][q + k]); };
    float dx = u(1) - u(0);  // coarse: top row
    float dy = v(2) - v(0);
    float fw = std::fabs(u(1) - u(0)) + std::fabs(u(2) - u(0));
    EXPECT_EQ(out.f(0, l), dx) << l;
    EXPECT_EQ(out.f(1, l), dy) << l;
    EXPECT_EQ(out.f(2, l), fw) << l;
    EXPECT_EQ(out.f(3, l), fx[l] + fy[l] * 1000.0f) << l;
    EXPECT_EQ(out.data[4][l], 7u + ((l & 1) ? 1000u : 0u)) << l;
  }
  EXPECT_EQ(out.data[0][W - 1], 0xdeadbeefu);  // discarded: no output
}

TEST_P(Graphics, HelperLanesFeedDerivativesButWriteNothing) {
  std::unique_ptr<Module> mod;
  ASSERT_OK(Module::create(load_spv("shade_frag"), mod));
  CompileOptions opt;
  opt.stage = abi::Stage::kFragment;
  opt.optimize = GetParam().optimize;
  opt.simd_width = GetParam().width;
  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile(*mod, opt, sh));
  const uint32_t W = GetParam().width;
  Slots in(W), out(W);
  for (uint32_t l = 0; l < W; ++l) in.data[0][l] = bits(float(l * l));
  abi::SimdGroup g;
  g.lane_count = W;
  g.exec_mask = 0x1;    // only lane 0 is covered
  g.helper_mask = 0xe;  // lanes 1..3 complete its quad
  g.inputs = in.in.data();
  g.outputs = out.out.data();
  abi::Resources res;
  ASSERT_OK(interp::run_simd_group(sh->program(), res, g));
  EXPECT_EQ(out.f(0, 0), 1.0f);  // uv.x at lane 1 (a helper) minus lane 0
  for (uint32_t l = 1; l < W; ++l) EXPECT_EQ(out.data[0][l], 0xdeadbeefu) << l;
}

INSTANTIATE_TEST_SUITE_P(All, Graphics, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test

namespace mosaic::test {
namespace {

TEST(GraphicsLink, UnreadVaryingsAreRemoved) {
  std::unique_ptr<Module> vm, fm;
  ASSERT_OK(Module::create(load_spv("transform_vert"), vm));
  ASSERT_OK(Module::create(load_spv("shade_frag"), fm));
  CompileOptions vo, fo;
  vo.stage = abi::Stage::kVertex;
  fo.stage = abi::Stage::kFragment;
  std::unique_ptr<Shader> vs, fs;
  ASSERT_OK(compile(*vm, vo, vs));
  ASSERT_OK(compile(*fm, fo, fs));
  auto count_op = [](const ir::Program& p, ir::Op op) {
    size_t n = 0;
    ir::Program copy = p;
    ir::for_each_region(copy, [&](ir::Region& r) {
      for (ir::Stmt s : r) n += !s.is_node && p.insts[s.index].op == op;
    });
    return n;
  };
  EXPECT_EQ(count_op(vs->program(), ir::Op::kFDiv), 1u);  // out_depth = z / w
  ASSERT_OK(eliminate_unread_outputs(*vs, *fs));
  EXPECT_EQ(vs->reflection().outputs.size(), 2u);  // location 2 is not read by the fragment shader
  EXPECT_EQ(count_op(vs->program(), ir::Op::kFDiv), 0u);
  EXPECT_EQ(vs->reflection().builtin_outputs & 1u, 1u);  // gl_Position stays
}

}  // namespace
}  // namespace mosaic::test
