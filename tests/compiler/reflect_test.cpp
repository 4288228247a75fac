// Reflection, the ABI entry point as the ICD calls it, and IR dump/verify.
#include "compiler/interp.h"
#include "compiler/passes.h"
#include "harness.h"

namespace mosaic::test {
namespace {

TEST(Reflect, EntryPointsAndResources) {
  std::unique_ptr<Module> mod;
  ASSERT_OK(Module::create(load_spv("memory"), mod));
  ASSERT_EQ(mod->entry_points().size(), 1u);
  EXPECT_EQ(mod->entry_points()[0].name, "main");
  EXPECT_EQ(mod->entry_points()[0].stage, abi::Stage::kCompute);
  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile(*mod, CompileOptions{}, sh));
  const Reflection& r = sh->reflection();
  EXPECT_EQ(r.local_size[0], 16u);
  EXPECT_EQ(r.local_size[1], 1u);
  EXPECT_EQ(r.push_constant_size, 8u);
  EXPECT_EQ(r.shared_memory_size, 0u);
  EXPECT_FALSE(r.uses_barrier);
  ASSERT_EQ(r.descriptors.size(), 3u);
  bool seen[3] = {false, false, false};
  for (const abi::DescriptorUse& d : r.descriptors) {
    ASSERT_LT(d.binding, 3u);
    EXPECT_EQ(d.set, 0u);
    seen[d.binding] = true;
    EXPECT_EQ(d.kind, d.binding == 1 ? abi::DescriptorKind::kUniformBuffer : abi::DescriptorKind::kStorageBuffer);
    EXPECT_EQ(d.written, d.binding != 1);
  }
  EXPECT_TRUE(seen[0] && seen[1] && seen[2]);
}

TEST(Reflect, LocalSizeIdWithSpecConstants) {
  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile_named("local_size_id", Config{true, 8}, sh, {{10, {5}}, {11, {3}}}));
  EXPECT_EQ(sh->reflection().local_size[0], 5u);
  EXPECT_EQ(sh->reflection().local_size[1], 3u);
  EXPECT_EQ(sh->reflection().local_size[2], 1u);
  ASSERT_OK(compile_named("local_size_id", Config{false, 16}, sh));
  EXPECT_EQ(sh->reflection().local_size[0], 4u);  // defaults
  EXPECT_EQ(sh->reflection().local_size[1], 2u);
}

TEST(Reflect, AbiEntryRunsAWorkgroup) {
  // What the ICD does at vkCmdDispatch: fill abi structs, call the entry.
  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile_named("local_size_id", Config{true, 8}, sh, {{10, {7}}, {11, {3}}}));
  abi::StageEntry e = sh->entry();
  ASSERT_NE(e.run_workgroup, nullptr);
  EXPECT_EQ(e.simd_width, 8u);
  std::vector<uint32_t> out(32, 0);
  abi::Descriptor d;
  d.buffer.data = reinterpret_cast<uint8_t*>(out.data());
  d.buffer.size = out.size() * 4;
  abi::DescriptorBinding b{&d, 1};
  abi::DescriptorSet set{&b, 1};
  abi::Resources res;
  res.sets = &set;
  res.set_count = 1;
  abi::ComputeWorkgroup wg;
  EXPECT_EQ(e.run_workgroup(e.stage, &res, &wg), 0);
  for (uint32_t i = 0; i < 32; ++i) EXPECT_EQ(out[i], i < 21 ? i + 1 : 0u) << i;
  // A missing binding is not a crash: loads read 0, stores vanish.
  abi::Resources empty;
  EXPECT_EQ(e.run_workgroup(e.stage, &empty, &wg), 0);
}

TEST(Reflect, DumpAndVerify) {
  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile_named("control", Config{true, 8}, sh));
  std::string text = ir::dump(sh->program());
  EXPECT_NE(text.find("loop @"), std::string::npos);
  EXPECT_NE(text.find("switch @"), std::string::npos);
  EXPECT_NE(text.find("Store ssbo#"), std::string::npos);
  EXPECT_EQ(ir::verify(sh->program()), "");
  // The verifier catches a broken program.
  ir::Program bad = sh->program();
  bad.insts[0].src[0] = static_cast<ir::Reg>(bad.regs.size() + 5);
  bad.insts[0].op = ir::Op::kIAdd;
  EXPECT_NE(ir::verify(bad), "");
}

TEST(Reflect, FoldingUsesInterpreterSemantics) {
  ir::Program p;
  auto k = [&](uint32_t v) {
    ir::Reg r = p.new_reg(ir::Type::kI32);
    p.regs[r].is_const = true;
    p.regs[r].value = v;
    return r;
  };
  ir::Inst div;
  div.op = ir::Op::kSDiv;
  div.src[0] = k(0x80000000u);
  div.src[1] = k(0xffffffffu);
  div.dst = p.new_reg(ir::Type::kI32);
  p.insts.push_back(div);
  p.body.push_back({0, 0});
  EXPECT_EQ(ir::fold_constants(p), 1u);
  EXPECT_TRUE(p.regs[div.dst].is_const);
  EXPECT_EQ(p.regs[div.dst].value, 0x80000000u);  // INT_MIN / -1 is defined as INT_MIN
  EXPECT_TRUE(p.body.empty());
}

}  // namespace
}  // namespace mosaic::test

namespace mosaic::test {
namespace {

TEST(Reflect, SpecializationConstants) {
  for (bool opt : {true, false}) {
    std::vector<Buffer> bufs = {Buffer::zeros(5 * 4)};
    RunSpec rs;
    rs.shader = "spec";
    rs.config = Config{opt, 8};
    rs.buffers = &bufs;
    ASSERT_OK(run(rs));
    std::vector<int32_t> o = bufs[0].as<int32_t>();
    EXPECT_EQ(o[0], 0);
    EXPECT_EQ(o[1], 5);
    EXPECT_EQ(f32(uint32_t(o[2])), 1.5f);
    EXPECT_EQ(o[3], 11);
    EXPECT_EQ(o[4], 3);
    rs.spec = {{3, {1}}, {4, {uint32_t(-7)}}, {5, {bits(-2.25f)}}, {6, {6}}};
    bufs = {Buffer::zeros(5 * 4)};
    ASSERT_OK(run(rs));
    o = bufs[0].as<int32_t>();
    EXPECT_EQ(o[0], 1);
    EXPECT_EQ(o[1], -7);
    EXPECT_EQ(f32(uint32_t(o[2])), -2.25f);
    EXPECT_EQ(o[3], -13);
    EXPECT_EQ(o[4], 7);  // the array length followed kLen
  }
}

}  // namespace
}  // namespace mosaic::test
