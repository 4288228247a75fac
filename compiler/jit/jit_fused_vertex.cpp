// Fused vertex routines (shader_abi.h): one small LLVM function per vertex
// input state that, for a SIMD group of vertex ids, fetches every attribute
// straight into the shader's input rows (vector address arithmetic, one load
// of each lane's element, the format known when the routine is built) and calls the vertex
// shader's group function. The fetch is raster/vertex_fetch.cpp's, value for
// value: word formats copy their words, 8-bit UNORM divides by 255 as the
// format table does, and an element past its buffer reads the fill words
// (zero_texel). The shader stays its own compiled function (called, not
// inlined), so a state costs only this module. The frame is set up once per
// call (not per group as run_simd_group does), which is most of the saving
// on small shaders.
#include <algorithm>
#include <cstring>

#include "compiler/jit/jit.h"
#include "compiler/jit/jit_codegen.h"
#include "compiler/jit/jit_frame.h"

namespace mosaic::jit {
using namespace ir;

namespace {

// The group function: fetch group `first / W`'s attributes, set gl_VertexIndex, call the shader.
using FusedVertexFn = int32_t (*)(Frame* f, const abi::FusedVertexArgs* a, GroupFn shader, uint32_t first);

struct VertexGen {
  const abi::FusedVertexState& st;
  uint32_t W;
  uint32_t builtins_used;
  llvm::LLVMContext& ctx;
  llvm::Module& mod;
  llvm::IRBuilder<> b;
  llvm::Type *i32 = nullptr, *i64 = nullptr, *f32 = nullptr, *ptr = nullptr;
  llvm::VectorType *vi32 = nullptr, *vi64 = nullptr, *vf32 = nullptr;

  VertexGen(const abi::FusedVertexState& s, uint32_t bu, llvm::Module& m)
      : st(s), W(s.simd_width), builtins_used(bu), ctx(m.getContext()), mod(m), b(m.getContext()) {}

  llvm::Value* at(llvm::Value* base, size_t offset) { return b.CreateConstInBoundsGEP1_64(b.getInt8Ty(), base, offset); }
  llvm::Value* splat_i(uint32_t v) { return llvm::ConstantInt::get(vi32, v); }
  void store_row(llvm::Value* rows, uint32_t slot, llvm::Value* v) {
    b.CreateAlignedStore(b.CreateBitCast(v, vi32), b.CreateConstInBoundsGEP1_64(i32, rows, uint64_t(slot) * abi::kMaxSimdWidth),
                         llvm::Align(4));
  }
  bool build(const std::string& name);
};

bool VertexGen::build(const std::string& name) {
  i32 = b.getInt32Ty();
  i64 = b.getInt64Ty();
  f32 = b.getFloatTy();
  ptr = b.getPtrTy();
  vi32 = llvm::FixedVectorType::get(i32, W);
  vi64 = llvm::FixedVectorType::get(i64, W);
  vf32 = llvm::FixedVectorType::get(f32, W);
  using A = abi::FusedVertexArgs;
  llvm::Function* fn = llvm::Function::Create(llvm::FunctionType::get(i32, {ptr, ptr, ptr, i32}, false),
                                              llvm::Function::ExternalLinkage, name, mod);
  llvm::Value* frame = fn->getArg(0);
  llvm::Value* args = fn->getArg(1);
  llvm::Value* shader = fn->getArg(2);
  llvm::Value* first = fn->getArg(3);
  b.SetInsertPoint(llvm::BasicBlock::Create(ctx, "entry", fn));

  llvm::Value* ids = b.CreateLoad(ptr, at(args, offsetof(A, vertex_ids)));
  llvm::Value* vid = b.CreateAlignedLoad(vi32, b.CreateGEP(i32, ids, {first}), llvm::Align(4));
  llvm::Value* rows = b.CreateLoad(ptr, at(args, offsetof(A, input_rows)));
  llvm::Value* vid64 = b.CreateZExt(vid, vi64);
  for (uint32_t i = 0; i < st.attribute_count; ++i) {
    const abi::FusedAttribute& at_ = st.attributes[i];
    llvm::Value* buf = b.CreateLoad(ptr, at(args, offsetof(A, buffers) + sizeof(void*) * at_.binding));
    llvm::Value* size = b.CreateLoad(i64, at(args, offsetof(A, buffer_sizes) + 8 * at_.binding));
    const uint32_t bytes = at_.fetch == abi::FusedFetch::kWords ? 4u * at_.words : 4u;
    // Element offset vertex id * stride + offset, in range when its last byte is
    // (64-bit: no overflow for 32-bit ids and strides); a null buffer has size 0.
    llvm::Value* off = b.CreateAdd(b.CreateMul(vid64, llvm::ConstantInt::get(vi64, at_.stride)),
                                   llvm::ConstantInt::get(vi64, uint64_t(at_.offset)));
    llvm::Value* in = b.CreateICmpULE(b.CreateAdd(off, llvm::ConstantInt::get(vi64, bytes)), b.CreateVectorSplat(W, size));
    // Each lane loads its whole element, from the buffer where it is in range
    // and else from the fill words (a constant of the module): no masked
    // gathers (which x86 targets without fast gathers split per lane), and
    // the element's words are transposed into the input rows.
    const uint32_t n = at_.fetch == abi::FusedFetch::kWords ? at_.words : 1;
    llvm::Constant* fill_words = llvm::ConstantDataArray::get(ctx, llvm::ArrayRef<uint32_t>(at_.fill, 4));
    auto* fill = new llvm::GlobalVariable(mod, fill_words->getType(), true, llvm::GlobalValue::PrivateLinkage, fill_words,
                                          "fill");
    llvm::Value* src = b.CreateSelect(in, b.CreateGEP(b.getInt8Ty(), b.CreateVectorSplat(W, buf), {off}),
                                      b.CreateVectorSplat(W, fill));
    llvm::Type* elem_t = n == 1 ? i32 : static_cast<llvm::Type*>(llvm::FixedVectorType::get(i32, n));
    std::vector<llvm::Value*> elems(W);
    for (uint32_t l = 0; l < W; ++l) elems[l] = b.CreateAlignedLoad(elem_t, b.CreateExtractElement(src, uint64_t(l)), llvm::Align(1));
    auto row_of = [&](uint32_t k) {
      llvm::Value* r = llvm::PoisonValue::get(vi32);
      for (uint32_t l = 0; l < W; ++l)
        r = b.CreateInsertElement(r, n == 1 ? elems[l] : b.CreateExtractElement(elems[l], uint64_t(k)), uint64_t(l));
      return r;
    };
    if (at_.fetch == abi::FusedFetch::kWords) {
      for (uint32_t k = 0; k < 4; ++k) store_row(rows, at_.slot + k, k < n ? row_of(k) : splat_i(at_.fill[k]));
      continue;
    }
    // 8-bit UNORM: float(byte) / 255.0f (the format table's, exactly).
    llvm::Value* word = row_of(0);
    const bool bgra = at_.fetch == abi::FusedFetch::kBGRA8Unorm;
    for (uint32_t k = 0; k < 4; ++k) {
      const uint32_t byte = bgra && k != 1 && k != 3 ? 2 - k : k;
      llvm::Value* u = b.CreateAnd(b.CreateLShr(word, splat_i(8 * byte)), splat_i(0xff));
      llvm::Value* v = b.CreateFDiv(b.CreateUIToFP(u, vf32), llvm::ConstantFP::get(vf32, 255.0));
      store_row(rows, at_.slot + k, b.CreateSelect(in, b.CreateBitCast(v, vi32), splat_i(at_.fill[k])));
    }
  }
  if (builtins_used & (1u << uint32_t(Builtin::kVertexIndex))) {
    llvm::Value* builtins = b.CreateLoad(ptr, at(frame, offsetof(Frame, builtins)));
    b.CreateAlignedStore(vid, b.CreateConstInBoundsGEP1_64(i32, builtins, uint64_t(Builtin::kVertexIndex) * 4 * W),
                         llvm::Align(4));
  }
  b.CreateRet(b.CreateCall(llvm::FunctionType::get(i32, {ptr}, false), shader, {frame}));
  return true;
}

struct FusedVertexRoutine : abi::FusedVertex, FusedCode {};

int run_fused_vertex(const abi::FusedVertex* self, const abi::Resources* res, const abi::FusedVertexArgs* a) {
  const auto& r = *static_cast<const FusedVertexRoutine*>(self);
  const Program& p = *r.program;
  const Code& code = *r.shader;
  const uint32_t W = code.width;
  if (a->group_count == 0) return 0;
  // run_simd_group's set-up, once for all the task's groups.
  GroupFrame gf(code, p, *res, r.max_steps);
  Frame& f = gf.frame;
  f.inputs = a->input_slots;
  f.outputs = a->output_slots;
  uint32_t instance[abi::kMaxSimdWidth];
  for (uint32_t l = 0; l < W; ++l) instance[l] = a->instance_index;
  abi::SimdGroup g;  // what is the same for every group: gl_VertexIndex the routine writes per group
  g.lane_count = W;
  g.vertex_index = a->vertex_ids;
  g.instance_index = instance;
  g.base_vertex = a->base_vertex;
  g.base_instance = a->base_instance;
  g.draw_index = a->draw_index;
  g.view_index = a->view_index;
  set_group_builtins(code, g, 0, gf.builtins);
  const size_t priv_bytes = code.uses_private ? size_t(p.private_bytes / 4 + 1) * W * 4 : 0;
  const auto glue = reinterpret_cast<FusedVertexFn>(reinterpret_cast<void*>(r.glue->fn));
  for (uint32_t gi = 0; gi < a->group_count; ++gi) {
    const uint32_t first = gi * W;
    for (uint32_t j = 0; j < a->output_count; ++j) a->output_slots[a->output_list[j]] = a->output_base[j] + first;
    const uint32_t live = a->vertex_count > first ? std::min(W, a->vertex_count - first) : 0;
    f.exec_mask = live >= 32 ? ~0u : (1u << live) - 1;
    f.helper_mask = 0;
    f.killed_mask = 0;
    f.steps_left = r.max_steps;  // each group its own budget, as run_simd_group gives
    if (gi && priv_bytes) std::memset(f.priv, 0, priv_bytes);  // zeroed per group
    if (glue(&f, a, code.fn, first) != kGroupOk) return int(StatusCode::kRuntimeLimit);
  }
  return 0;
}

}  // namespace

Status compile_fused_vertex(std::shared_ptr<const Code> shader, const Program& p, uint64_t max_steps,
                            const abi::FusedVertexState& state, std::shared_ptr<const abi::FusedVertex>& out) {
  out.reset();
  if (!shader || p.stage != abi::Stage::kVertex || p.uses_barrier || shader->width != state.simd_width ||
      state.attribute_count > abi::kMaxLocations)
    return Status::error(StatusCode::kUnsupported, "not a vertex program at the state's width");
  for (uint32_t i = 0; i < state.attribute_count; ++i) {
    const abi::FusedAttribute& a = state.attributes[i];
    const bool words = a.fetch == abi::FusedFetch::kWords && a.words >= 1 && a.words <= 4;
    if (a.binding >= abi::kMaxFusedVertexBindings || a.slot + 4 > abi::kMaxLocations * 4 ||
        !(words || a.fetch == abi::FusedFetch::kRGBA8Unorm || a.fetch == abi::FusedFetch::kBGRA8Unorm))
      return Status::error(StatusCode::kUnsupported, "a vertex attribute outside the fused routine's");
  }
  std::string key = "vertex|";
  key.append(reinterpret_cast<const char*>(&state), sizeof state);
  key.append(reinterpret_cast<const char*>(&shader->builtins_used), sizeof shader->builtins_used);
  auto r = std::make_shared<FusedVertexRoutine>();
  Status st = compile_glue(key, [&](llvm::Module& m, const std::string& name) {
    VertexGen gen(state, shader->builtins_used, m);
    return gen.build(name);
  }, r->glue);
  if (!st) return st;
  r->run = &run_fused_vertex;
  r->shader = std::move(shader);
  r->program = &p;
  r->max_steps = max_steps;
  out = std::move(r);
  return Status::ok();
}

}  // namespace mosaic::jit
