// Fused fragment routines (shader_abi.h): one LLVM function per fixed-function
// state that, for every SIMD group of W / 4 quads of a primitive, computes the
// lanes' barycentrics from the exact edge values, interpolates the inputs and
// gl_FragCoord, calls the fragment shader's group function, and blends and
// writes the covered pixels into the tile buffer. The operations are the
// rasterizer's (raster/fragment.cpp, raster/blend.cpp) one for one, in the
// same order, so the images are bit-identical to its path; what that path
// does per lane in C++ around the shader call is straight vector code here.
// The shader is built into the routine's module and inlined, its interface
// words in registers, when all its interface accesses are at constant offsets
// (nearly always); otherwise it stays its own compiled function, called.
#include <algorithm>
#include <cstring>

#include "compiler/jit/jit.h"
#include "compiler/jit/jit_codegen.h"
#include "compiler/jit/jit_frame.h"

namespace mosaic::jit {
using namespace ir;

namespace {

using FusedFn = int32_t (*)(Frame* f, const abi::FusedFragmentArgs* a, GroupFn shader);

struct FusedGen {
  const abi::FusedFragmentState& st;
  uint32_t W, Q;              // lanes, quads per group
  uint32_t builtins_used;
  uint32_t priv_words;        // private memory per group (zeroed per group), words
  bool frag_depth_read = true;  // the shader may read its gl_FragDepth output before writing it (it starts as z)
  llvm::LLVMContext& ctx;
  llvm::Module& mod;
  llvm::IRBuilder<> b;
  llvm::Function* fn = nullptr;
  llvm::Function* inlined = nullptr;  // the shader, built into this module (else called through `shader`)
  llvm::Value *frame = nullptr, *args = nullptr, *shader = nullptr;
  llvm::Value *in_area = nullptr, *out_area = nullptr;  // its interface words, with `inlined`
  llvm::Type *i32 = nullptr, *i64 = nullptr, *f32 = nullptr, *f64 = nullptr, *ptr = nullptr;
  llvm::VectorType *vi32 = nullptr, *vf32 = nullptr, *vf64 = nullptr, *vi1 = nullptr;

  FusedGen(const abi::FusedFragmentState& s, uint32_t bu, uint32_t pw, llvm::Module& m)
      : st(s), W(s.simd_width), Q(s.simd_width / 4), builtins_used(bu), priv_words(pw), ctx(m.getContext()), mod(m),
        b(m.getContext()) {}

  llvm::Value* at(llvm::Value* base, size_t offset) { return b.CreateConstInBoundsGEP1_64(b.getInt8Ty(), base, offset); }
  llvm::Value* arg(size_t offset, llvm::Type* t) { return b.CreateLoad(t, at(args, offset)); }
  llvm::Value* farg(size_t offset) { return arg(offset, f32); }
  void set_frame(size_t offset, llvm::Value* v) { b.CreateStore(v, at(frame, offset)); }
  llvm::Value* splat_f(float v) { return llvm::ConstantFP::get(vf32, v); }
  llvm::Value* splat_i(uint32_t v) { return llvm::ConstantInt::get(vi32, v); }
  llvm::Value* vsplat(llvm::Value* s) { return b.CreateVectorSplat(W, s); }
  llvm::Value* lane_const(uint32_t (*f)(uint32_t)) {
    std::vector<llvm::Constant*> c;
    for (uint32_t l = 0; l < W; ++l) c.push_back(b.getInt32(f(l)));
    return llvm::ConstantVector::get(c);
  }
  llvm::Value* bits(llvm::Value* mask) { return b.CreateZExt(b.CreateBitCast(mask, b.getIntNTy(W)), i32); }
  // Lane l: bit l of bits32, as a test of the splat against each lane's bit
  // (a bitcast of iW to <W x i1> becomes a byte insert per lane on AVX2).
  llvm::Value* mask_of(llvm::Value* bits32) {
    return b.CreateICmpNE(b.CreateAnd(vsplat(bits32), lane_const([](uint32_t l) { return 1u << l; })), splat_i(0));
  }

  // raster/blend.cpp's vmin / vmax / vclamp: the same comparisons, so NaNs pass the same way.
  llvm::Value* vmin(llvm::Value* x, llvm::Value* y) { return b.CreateSelect(b.CreateFCmpOLT(y, x), y, x); }
  llvm::Value* vmax(llvm::Value* x, llvm::Value* y) { return b.CreateSelect(b.CreateFCmpOLT(x, y), y, x); }
  llvm::Value* vclamp(llvm::Value* v, llvm::Value* lo, llvm::Value* hi) {
    return b.CreateSelect(b.CreateFCmpOLT(v, lo), lo, b.CreateSelect(b.CreateFCmpOLT(hi, v), hi, v));
  }
  llvm::Value* one_minus(llvm::Value* v) { return b.CreateFSub(splat_f(1.0f), v); }

  // VkBlendFactor numbering (raster's BlendFactor); no Src1 factors here.
  llvm::Value* factor(uint8_t f, int c, llvm::Value* const* s, llvm::Value* const* d, llvm::Value* const* k) {
    switch (f) {
      case 0: return splat_f(0.0f);
      case 1: return splat_f(1.0f);
      case 2: return s[c];
      case 3: return one_minus(s[c]);
      case 4: return d[c];
      case 5: return one_minus(d[c]);
      case 6: return s[3];
      case 7: return one_minus(s[3]);
      case 8: return d[3];
      case 9: return one_minus(d[3]);
      case 10: return k[c];
      case 11: return one_minus(k[c]);
      case 12: return k[3];
      case 13: return one_minus(k[3]);
      case 14: return c == 3 ? splat_f(1.0f) : vmin(s[3], one_minus(d[3]));
      default: return splat_f(0.0f);
    }
  }
  llvm::Value* apply(uint8_t op, llvm::Value* s, llvm::Value* fs, llvm::Value* d, llvm::Value* fd) {
    switch (op) {
      case 0: return b.CreateFAdd(b.CreateFMul(s, fs), b.CreateFMul(d, fd));
      case 1: return b.CreateFSub(b.CreateFMul(s, fs), b.CreateFMul(d, fd));
      case 2: return b.CreateFSub(b.CreateFMul(d, fd), b.CreateFMul(s, fs));
      case 3: return vmin(s, d);
      case 4: return vmax(s, d);
      default: return s;
    }
  }
  // encode_unorm8_x4 (raster/blend.h): clamp, * 255 + 0.5 in double, truncate, pack.
  llvm::Value* encode(llvm::Value* const* ch, bool bgra) {
    llvm::Value* byte[4];
    for (int c = 0; c < 4; ++c) {
      llvm::Value* v = b.CreateSelect(b.CreateFCmpOGT(ch[c], splat_f(0.0f)), ch[c], splat_f(0.0f));
      v = b.CreateSelect(b.CreateFCmpOLT(v, splat_f(1.0f)), v, splat_f(1.0f));
      llvm::Value* d = b.CreateFAdd(b.CreateFMul(b.CreateFPExt(v, vf64), llvm::ConstantFP::get(vf64, 255.0)),
                                    llvm::ConstantFP::get(vf64, 0.5));
      byte[c] = b.CreateFPToSI(d, vi32);
    }
    llvm::Value* rb = bgra ? b.CreateOr(byte[2], b.CreateShl(byte[0], 16)) : b.CreateOr(byte[0], b.CreateShl(byte[2], 16));
    return b.CreateOr(b.CreateOr(rb, b.CreateShl(byte[1], 8)), b.CreateShl(byte[3], 24));
  }
  // blend_unorm8_x4 (raster/blend.cpp): clamped sources, decoded destination, the equations, encode.
  llvm::Value* blend(const abi::FusedBlend& bl, llvm::Value* const* src, llvm::Value* dst, llvm::Value* const* k, bool bgra) {
    llvm::Value *sc[4], *d[4], *r[4];
    for (int c = 0; c < 4; ++c) {
      sc[c] = vclamp(src[c], splat_f(0.0f), splat_f(1.0f));
      const uint32_t byte = bgra && c != 1 && c != 3 ? 2 - c : c;
      llvm::Value* u = b.CreateAnd(b.CreateAShr(dst, splat_i(8 * byte)), splat_i(0xff));
      d[c] = b.CreateFDiv(b.CreateSIToFP(u, vf32), splat_f(255.0f));
    }
    for (int c = 0; c < 3; ++c)
      r[c] = apply(bl.color_op, sc[c], factor(bl.src_color, c, sc, d, k), d[c], factor(bl.dst_color, c, sc, d, k));
    r[3] = apply(bl.alpha_op, sc[3], factor(bl.src_alpha, 3, sc, d, k), d[3], factor(bl.dst_alpha, 3, sc, d, k));
    return encode(r, bgra);
  }

  void store_to(llvm::Value* row, llvm::Value* v) { b.CreateAlignedStore(b.CreateBitCast(v, vi32), row, llvm::Align(4)); }
  llvm::Value* input_rows = nullptr;
  void store_in(uint32_t slot, llvm::Value* v) {
    if (in_area) store_to(b.CreateConstInBoundsGEP1_64(i32, in_area, uint64_t(slot) * W), v);
    else store_to(b.CreateConstInBoundsGEP1_64(i32, input_rows, uint64_t(slot) * abi::kMaxSimdWidth), v);
  }
  void set_builtin(llvm::Value* builtins, Builtin bi, uint32_t comp, llvm::Value* v) {
    if (!(builtins_used & (1u << uint32_t(bi)))) return;
    b.CreateAlignedStore(b.CreateBitCast(v, vi32), b.CreateConstInBoundsGEP1_64(i32, builtins, (uint64_t(bi) * 4 + comp) * W),
                         llvm::Align(4));
  }

  // Stores v's lanes [4q, 4q + 4) as a quad's two rows of two at addr0 / addr1,
  // for the valid quads only (an invalid one repeats a real quad's address).
  void store_quads(llvm::Value* v, const std::vector<llvm::Value*>& addr0, const std::vector<llvm::Value*>& addr1,
                   const std::vector<llvm::Value*>& qvalid) {
    for (uint32_t q = 0; q < Q; ++q) {
      llvm::BasicBlock* next = nullptr;
      if (q > 0) {  // the group's first quad always exists
        auto* store = llvm::BasicBlock::Create(ctx, "store", fn);
        next = llvm::BasicBlock::Create(ctx, "stored", fn);
        b.CreateCondBr(qvalid[q], store, next);
        b.SetInsertPoint(store);
      }
      const int o = int(q * 4);
      b.CreateAlignedStore(b.CreateShuffleVector(v, llvm::ArrayRef<int>{o, o + 1}), addr0[q], llvm::Align(2));
      b.CreateAlignedStore(b.CreateShuffleVector(v, llvm::ArrayRef<int>{o + 2, o + 3}), addr1[q], llvm::Align(2));
      if (next) {
        b.CreateBr(next);
        b.SetInsertPoint(next);
      }
    }
  }
  // Concatenates equal vectors pairwise (a power of two of them) into one.
  llvm::Value* concat(std::vector<llvm::Value*> parts) {
    while (parts.size() > 1) {
      std::vector<llvm::Value*> next;
      for (size_t i = 0; i < parts.size(); i += 2) {
        const int n = int(llvm::cast<llvm::FixedVectorType>(parts[i]->getType())->getNumElements());
        std::vector<int> cat(size_t(2 * n));
        for (int j = 0; j < 2 * n; ++j) cat[size_t(j)] = j;
        next.push_back(b.CreateShuffleVector(parts[i], parts[i + 1], cat));
      }
      parts = std::move(next);
    }
    return parts[0];
  }
  // The early depth test of the group's covered lanes, as raster/depth_quad.h's
  // depth_test_x4 and fragment.cpp's block bounds per quad; returns the lanes that pass.
  llvm::Value* depth_test(llvm::Value* z, llvm::Value* covered, const std::vector<llvm::Value*>& qx,
                          const std::vector<llvm::Value*>& qy, const std::vector<llvm::Value*>& qvalid,
                          llvm::Value* origin_x, llvm::Value* origin_y);
  bool build(const std::string& name);
};

llvm::Value* FusedGen::depth_test(llvm::Value* z, llvm::Value* covered, const std::vector<llvm::Value*>& qx,
                                  const std::vector<llvm::Value*>& qy, const std::vector<llvm::Value*>& qvalid,
                                  llvm::Value* origin_x, llvm::Value* origin_y) {
  using A = abi::FusedFragmentArgs;
  const abi::FusedDepth f = st.depth_format;
  const bool d16 = f == abi::FusedDepth::kD16, d32f = f == abi::FusedDepth::kD32F;
  // depth_keys_x4: the float itself, or floor(clamp(z) * (2^n - 1) + 0.5) in double.
  llvm::Value* key = z;
  if (!d32f) {
    llvm::Value* zc = b.CreateSelect(b.CreateFCmpOGT(z, splat_f(0.0f)),
                                     b.CreateSelect(b.CreateFCmpOLT(z, splat_f(1.0f)), z, splat_f(1.0f)), splat_f(0.0f));
    llvm::Value* k = b.CreateFAdd(b.CreateFMul(b.CreateFPExt(zc, vf64), llvm::ConstantFP::get(vf64, d16 ? 65535.0 : 16777215.0)),
                                  llvm::ConstantFP::get(vf64, 0.5));
    key = b.CreateSIToFP(b.CreateFPToSI(k, vi32), vf32);
  }
  // The stored values, two rows of two per quad.
  llvm::Value* depth = arg(offsetof(A, depth), ptr);
  llvm::Value* pitch = b.CreateZExt(arg(offsetof(A, depth_pitch), i32), i64);
  llvm::Type* word = d16 ? b.getInt16Ty() : i32;
  llvm::VectorType* v2 = llvm::FixedVectorType::get(word, 2);
  std::vector<llvm::Value*> addr0(Q), addr1(Q), parts(Q);
  for (uint32_t q = 0; q < Q; ++q) {
    llvm::Value* off = b.CreateAdd(b.CreateMul(b.CreateSExt(b.CreateSub(qy[q], origin_y), i64), pitch),
                                   b.CreateMul(b.CreateSExt(b.CreateSub(qx[q], origin_x), i64), b.getInt64(d16 ? 2 : 4)));
    addr0[q] = b.CreateGEP(b.getInt8Ty(), depth, {off});
    addr1[q] = b.CreateGEP(b.getInt8Ty(), addr0[q], {pitch});
    parts[q] = b.CreateShuffleVector(b.CreateAlignedLoad(v2, addr0[q], llvm::Align(2)),
                                     b.CreateAlignedLoad(v2, addr1[q], llvm::Align(2)), llvm::ArrayRef<int>{0, 1, 2, 3});
  }
  llvm::Value* raw = concat(parts);
  if (d16) raw = b.CreateZExt(raw, vi32);
  llvm::Value* stored = d32f ? b.CreateBitCast(raw, vf32)
                             : b.CreateSIToFP(d16 ? raw : b.CreateAnd(raw, splat_i(0xffffff)), vf32);
  llvm::Value* pass;
  switch (st.depth_compare) {  // C++'s float comparisons: ordered, except !=
    case 0: pass = llvm::ConstantInt::getFalse(vi1); break;
    case 1: pass = b.CreateFCmpOLT(key, stored); break;
    case 2: pass = b.CreateFCmpOEQ(key, stored); break;
    case 3: pass = b.CreateFCmpOLE(key, stored); break;
    case 4: pass = b.CreateFCmpOGT(key, stored); break;
    case 5: pass = b.CreateFCmpUNE(key, stored); break;
    case 6: pass = b.CreateFCmpOGE(key, stored); break;
    default: pass = llvm::ConstantInt::getTrue(vi1); break;
  }
  pass = b.CreateAnd(pass, covered);
  // Quads left without coverage are not shaded: counted for the caller's statistics.
  llvm::Value* pass_bits = bits(pass);
  llvm::Value* dead = b.getInt32(0);
  for (uint32_t q = 0; q < Q; ++q) {
    llvm::Value* none = b.CreateICmpEQ(b.CreateAnd(b.CreateLShr(pass_bits, b.getInt32(4 * q)), b.getInt32(0xf)), b.getInt32(0));
    dead = b.CreateAdd(dead, b.CreateZExt(b.CreateAnd(none, qvalid[q]), i32));
  }
  llvm::Value* killed_at = arg(offsetof(A, depth_killed), ptr);
  b.CreateStore(b.CreateAdd(b.CreateLoad(i32, killed_at), dead), killed_at);
  if (!st.depth_write) return pass;
  llvm::Value* fresh = d32f ? b.CreateBitCast(key, vi32) : b.CreateFPToSI(key, vi32);  // keys are integers below 2^24
  llvm::Value* result = b.CreateSelect(pass, fresh, raw);
  store_quads(d16 ? b.CreateTrunc(result, llvm::FixedVectorType::get(word, W)) : result, addr0, addr1, qvalid);
  // Each quad's written keys widen its block's bounds, in lane order, while
  // they are exact; 16 written quads make them stale (refresh_block_depth).
  llvm::Value* zmin = arg(offsetof(A, block_zmin), ptr);
  llvm::Value* zmax = arg(offsetof(A, block_zmax), ptr);
  llvm::Value* dirty = arg(offsetof(A, block_dirty), ptr);
  llvm::Value* writes = arg(offsetof(A, block_writes), ptr);
  llvm::Value* per_row = arg(offsetof(A, blocks_per_row), i32);
  llvm::Type* i8 = b.getInt8Ty();
  for (uint32_t q = 0; q < Q; ++q) {
    llvm::Value* lo = llvm::ConstantFP::get(f32, 3.4e38f);
    llvm::Value* hi = llvm::ConstantFP::get(f32, -3.4e38f);
    for (uint32_t k = 0; k < 4; ++k) {
      llvm::Value* p = b.CreateExtractElement(pass, uint64_t(q * 4 + k));
      llvm::Value* kv = b.CreateExtractElement(key, uint64_t(q * 4 + k));
      lo = b.CreateSelect(b.CreateAnd(p, b.CreateFCmpOLT(kv, lo)), kv, lo);  // std::min(lo, kv)
      hi = b.CreateSelect(b.CreateAnd(p, b.CreateFCmpOLT(hi, kv)), kv, hi);  // std::max(hi, kv)
    }
    llvm::Value* block = b.CreateAdd(b.CreateMul(b.CreateLShr(b.CreateSub(qy[q], origin_y), 3), per_row),
                                     b.CreateLShr(b.CreateSub(qx[q], origin_x), 3));
    block = b.CreateZExt(block, i64);
    llvm::Value* dp = b.CreateGEP(i8, dirty, {block});
    llvm::Value* wp = b.CreateGEP(i8, writes, {block});
    llvm::Value* minp = b.CreateGEP(f32, zmin, {block});
    llvm::Value* maxp = b.CreateGEP(f32, zmax, {block});
    llvm::Value* d = b.CreateLoad(i8, dp);
    llvm::Value* upd = b.CreateAnd(b.CreateFCmpOLE(lo, hi), b.CreateICmpEQ(d, b.getInt8(0)));
    llvm::Value* m0 = b.CreateLoad(f32, minp);
    llvm::Value* m1 = b.CreateLoad(f32, maxp);
    b.CreateStore(b.CreateSelect(upd, b.CreateSelect(b.CreateFCmpOLT(lo, m0), lo, m0), m0), minp);
    b.CreateStore(b.CreateSelect(upd, b.CreateSelect(b.CreateFCmpOLT(m1, hi), hi, m1), m1), maxp);
    llvm::Value* w = b.CreateLoad(i8, wp);
    llvm::Value* w1 = b.CreateAdd(w, b.getInt8(1));
    b.CreateStore(b.CreateSelect(upd, w1, w), wp);
    b.CreateStore(b.CreateSelect(b.CreateAnd(upd, b.CreateICmpUGE(w1, b.getInt8(16))), b.getInt8(1), d), dp);
  }
  return pass;
}

bool FusedGen::build(const std::string& name) {
  i32 = b.getInt32Ty();
  i64 = b.getInt64Ty();
  f32 = b.getFloatTy();
  f64 = b.getDoubleTy();
  ptr = b.getPtrTy();
  vi32 = llvm::FixedVectorType::get(i32, W);
  vf32 = llvm::FixedVectorType::get(f32, W);
  vf64 = llvm::FixedVectorType::get(f64, W);
  vi1 = llvm::FixedVectorType::get(b.getInt1Ty(), W);
  using A = abi::FusedFragmentArgs;
  fn = llvm::Function::Create(llvm::FunctionType::get(i32, {ptr, ptr, ptr}, false), llvm::Function::ExternalLinkage, name,
                              mod);
  frame = fn->getArg(0);
  args = fn->getArg(1);
  shader = fn->getArg(2);
  auto* entry = llvm::BasicBlock::Create(ctx, "entry", fn);
  b.SetInsertPoint(entry);
  if (inlined) {
    in_area = b.CreateAlloca(llvm::ArrayType::get(i32, uint64_t(std::max<uint32_t>(st.input_count, 1)) * W));
    out_area = b.CreateAlloca(llvm::ArrayType::get(i32, uint64_t(abi::kMaxFusedTargets) * 4 * W));
  }

  // The shader's interface rows: inputs, gl_FragDepth, the colour outputs (the caller's memory).
  const uint32_t n_in = st.input_count;
  input_rows = arg(offsetof(A, input_rows), ptr);
  llvm::Value* output_slots = arg(offsetof(A, output_slots), ptr);
  auto out_row = [&](uint32_t slot) { return b.CreateLoad(ptr, b.CreateConstInBoundsGEP1_64(ptr, output_slots, slot)); };
  llvm::Value* depth_row = out_row(abi::kSlotFragDepth);
  llvm::Value* builtins = b.CreateLoad(ptr, at(frame, offsetof(Frame, builtins)));
  llvm::Value* priv = b.CreateLoad(ptr, at(frame, offsetof(Frame, priv)));
  llvm::Value* steps = b.CreateLoad(i64, at(frame, offsetof(Frame, steps_left)));
  llvm::Value* quads = arg(offsetof(A, quads), ptr);
  llvm::Value* count = arg(offsetof(A, quad_count), i32);
  llvm::Value* inputs = arg(offsetof(A, inputs), ptr);
  // Each edge as A x + B y + C' in sub-pixels relative to the tile origin:
  // C' = C + A 256 origin_x + B 256 origin_y, once per call in 64 bits.
  llvm::Value *ea_d[3], *eb_d[3], *ec_d[3];
  {
    llvm::Value* ox256 = b.CreateMul(b.CreateSExt(arg(offsetof(A, origin_x), i32), i64), b.getInt64(256));
    llvm::Value* oy256 = b.CreateMul(b.CreateSExt(arg(offsetof(A, origin_y), i32), i64), b.getInt64(256));
    for (int i = 0; i < 3; ++i) {
      llvm::Value* ea = b.CreateSExt(arg(offsetof(A, edge_a) + 4 * i, i32), i64);
      llvm::Value* eb = b.CreateSExt(arg(offsetof(A, edge_b) + 4 * i, i32), i64);
      llvm::Value* ec = b.CreateAdd(b.CreateAdd(arg(offsetof(A, edge_c) + 8 * i, i64), b.CreateMul(ea, ox256)),
                                    b.CreateMul(eb, oy256));
      ea_d[i] = vsplat(b.CreateSIToFP(ea, f64));
      eb_d[i] = vsplat(b.CreateSIToFP(eb, f64));
      ec_d[i] = vsplat(b.CreateSIToFP(ec, f64));
    }
  }
  llvm::Value* inv_area2 = vsplat(farg(offsetof(A, inv_area2)));
  llvm::Value* inv_w[3];
  for (int i = 0; i < 3; ++i) inv_w[i] = vsplat(farg(offsetof(A, inv_w) + 4 * i));
  llvm::Value* z0 = vsplat(farg(offsetof(A, z0)));
  llvm::Value* dz1 = vsplat(farg(offsetof(A, dz1)));
  llvm::Value* dz2 = vsplat(farg(offsetof(A, dz2)));
  llvm::Value* zlo = vsplat(farg(offsetof(A, depth_min)));
  llvm::Value* zhi = vsplat(farg(offsetof(A, depth_max)));
  llvm::Value* origin_x = arg(offsetof(A, origin_x), i32);
  llvm::Value* origin_y = arg(offsetof(A, origin_y), i32);
  llvm::Value* k[4];
  for (int c = 0; c < 4; ++c) k[c] = vsplat(farg(offsetof(A, blend_constants) + 4 * c));
  llvm::Value *color[abi::kMaxFusedTargets] = {}, *pitch[abi::kMaxFusedTargets] = {};
  for (uint32_t a = 0; a < abi::kMaxFusedTargets; ++a) {
    if (st.target[a] == abi::FusedTarget::kNone) continue;
    color[a] = arg(offsetof(A, color) + 8 * a, ptr);
    pitch[a] = b.CreateZExt(arg(offsetof(A, color_pitch) + 4 * a, i32), i64);
  }
  const uint64_t priv_bytes = uint64_t(priv_words) * W * 4;

  // for (g = 0; g * Q < count; ++g)
  auto* loop = llvm::BasicBlock::Create(ctx, "group", fn);
  auto* done = llvm::BasicBlock::Create(ctx, "done", fn);
  auto* fail = llvm::BasicBlock::Create(ctx, "fail", fn);
  // The primitive's input values and deltas, loaded before the loop (the
  // routine's stores may alias them as far as LLVM knows).
  llvm::Value *in_v0[abi::kMaxFusedInputs] = {}, *in_d1[abi::kMaxFusedInputs] = {}, *in_d2[abi::kMaxFusedInputs] = {};
  for (uint32_t c = 0; c < n_in; ++c) {
    in_v0[c] = vsplat(b.CreateLoad(i32, b.CreateConstInBoundsGEP1_64(i32, inputs, uint64_t(c) * 3)));
    in_d1[c] = vsplat(b.CreateLoad(f32, b.CreateConstInBoundsGEP1_64(i32, inputs, uint64_t(c) * 3 + 1)));
    in_d2[c] = vsplat(b.CreateLoad(f32, b.CreateConstInBoundsGEP1_64(i32, inputs, uint64_t(c) * 3 + 2)));
  }
  b.CreateBr(loop);
  b.SetInsertPoint(loop);
  llvm::PHINode* first = b.CreatePHI(i32, 2);  // index of the group's first quad
  first->addIncoming(b.getInt32(0), entry);

  // The group's quads (the last group's missing ones repeat a real quad, without lanes).
  llvm::Value* left = b.CreateSub(count, first);
  std::vector<llvm::Value*> qx(Q), qy(Q), qcov(Q), qvalid(Q);
  llvm::Type* quad_t = llvm::ArrayType::get(i32, 3);
  for (uint32_t q = 0; q < Q; ++q) {
    qvalid[q] = b.CreateICmpULT(b.getInt32(q), left);
    llvm::Value* idx = b.CreateSelect(qvalid[q], b.CreateAdd(first, b.getInt32(q)), first);
    llvm::Value* qp = b.CreateGEP(quad_t, quads, {idx});
    qx[q] = b.CreateLoad(i32, qp);
    qy[q] = b.CreateLoad(i32, at(qp, 4));
    qcov[q] = b.CreateSelect(qvalid[q], b.CreateLoad(i32, at(qp, 8)), b.getInt32(0));
  }
  auto per_quad = [&](const std::vector<llvm::Value*>& v) {  // lane l: v[l / 4]
    llvm::Value* r = llvm::PoisonValue::get(vi32);
    for (uint32_t l = 0; l < W; ++l) r = b.CreateInsertElement(r, v[l / 4], uint64_t(l));
    return r;
  };
  llvm::Value* X = b.CreateAdd(per_quad(qx), lane_const([](uint32_t l) { return l & 1u; }));
  llvm::Value* Y = b.CreateAdd(per_quad(qy), lane_const([](uint32_t l) { return (l >> 1) & 1u; }));
  llvm::Value* cov = b.CreateAnd(b.CreateLShr(per_quad(qcov), lane_const([](uint32_t l) { return l & 3u; })), splat_i(1));
  llvm::Value* valid = b.CreateICmpULT(lane_const([](uint32_t l) { return l / 4; }), vsplat(left));
  llvm::Value* covered = b.CreateICmpNE(cov, splat_i(0));  // invalid quads have no coverage
  llvm::Value* helper = b.CreateAnd(valid, b.CreateNot(covered));

  // Exact edge values at the pixel centres, then barycentrics
  // (barycentrics_from_edges). The caller guarantees |C'| < 2^52 and every
  // edge value below 2^53 in magnitude (else it shades the quads itself);
  // with |A|, |B| < 2^31 and coordinates below 2^14 inside the tile, every
  // product and sum is an integer below 2^53, exact in double, and the one
  // rounding to float is the rounding of the 64-bit integer to float (AVX2
  // has no 64-bit vector multiply or conversion).
  llvm::Value* fxr = b.CreateSIToFP(
      b.CreateAdd(b.CreateMul(b.CreateSub(X, vsplat(origin_x)), splat_i(256)), splat_i(128)), vf64);
  llvm::Value* fyr = b.CreateSIToFP(
      b.CreateAdd(b.CreateMul(b.CreateSub(Y, vsplat(origin_y)), splat_i(256)), splat_i(128)), vf64);
  llvm::Value* e[3];
  for (int i = 0; i < 3; ++i)
    e[i] = b.CreateFPTrunc(b.CreateFAdd(b.CreateFAdd(b.CreateFMul(ea_d[i], fxr), b.CreateFMul(eb_d[i], fyr)), ec_d[i]),
                           vf32);
  llvm::Value* l[3];
  for (int i = 0; i < 3; ++i) l[i] = b.CreateFMul(e[i], inv_area2);
  llvm::Value* q0 = b.CreateFMul(l[0], inv_w[0]);
  llvm::Value* q1 = b.CreateFMul(l[1], inv_w[1]);
  llvm::Value* q2 = b.CreateFMul(l[2], inv_w[2]);
  llvm::Value* sum = b.CreateFAdd(b.CreateFAdd(q0, q1), q2);
  llvm::Value* nz = b.CreateFCmpUNE(sum, splat_f(0.0f));
  llvm::Value* rcp = b.CreateFDiv(splat_f(1.0f), b.CreateSelect(nz, sum, splat_f(1.0f)));
  rcp = b.CreateSelect(nz, rcp, splat_f(0.0f));
  llvm::Value* p1 = b.CreateFMul(q1, rcp);
  llvm::Value* p2 = b.CreateFMul(q2, rcp);
  for (uint32_t c = 0; c < n_in; ++c) {
    if (st.interpolation[c] == abi::FusedInterpolation::kFlat) {
      store_in(c, in_v0[c]);
      continue;
    }
    const bool linear = st.interpolation[c] == abi::FusedInterpolation::kNoPerspective;
    llvm::Value* v = b.CreateFAdd(b.CreateBitCast(in_v0[c], vf32), b.CreateFMul(linear ? l[1] : p1, in_d1[c]));
    store_in(c, b.CreateFAdd(v, b.CreateFMul(linear ? l[2] : p2, in_d2[c])));
  }
  llvm::Value* z = b.CreateFAdd(b.CreateFAdd(z0, b.CreateFMul(l[1], dz1)), b.CreateFMul(l[2], dz2));
  z = b.CreateSelect(b.CreateFCmpOLT(z, zlo), zlo, b.CreateSelect(b.CreateFCmpOLT(zhi, z), zhi, z));
  auto* latch = llvm::BasicBlock::Create(ctx, "latch", fn);
  if (st.depth_format != abi::FusedDepth::kNone) {
    covered = depth_test(z, covered, qx, qy, qvalid, origin_x, origin_y);
    helper = b.CreateAnd(valid, b.CreateNot(covered));
    auto* live = llvm::BasicBlock::Create(ctx, "live", fn);
    b.CreateCondBr(b.CreateICmpNE(bits(covered), b.getInt32(0)), live, latch);  // no lane left: nothing to shade
    b.SetInsertPoint(live);
  }
  set_builtin(builtins, Builtin::kFragCoord, 0, b.CreateFAdd(b.CreateSIToFP(X, vf32), splat_f(0.5f)));
  set_builtin(builtins, Builtin::kFragCoord, 1, b.CreateFAdd(b.CreateSIToFP(Y, vf32), splat_f(0.5f)));
  set_builtin(builtins, Builtin::kFragCoord, 2, z);
  set_builtin(builtins, Builtin::kFragCoord, 3, sum);
  set_builtin(builtins, Builtin::kHelperInvocation, 0, b.CreateZExt(helper, vi32));
  if (frag_depth_read) store_to(depth_row, z);
  // Outputs a shader leaves unwritten read as 0 (the rasterizer's rule).
  llvm::Value* color_rows[abi::kMaxFusedTargets][4] = {};
  for (uint32_t a = 0; a < abi::kMaxFusedTargets; ++a)
    if (color[a])
      for (uint32_t c = 0; c < 4; ++c) {
        color_rows[a][c] = out_area ? b.CreateConstInBoundsGEP1_64(i32, out_area, uint64_t(a * 4 + c) * W) : out_row(a * 4 + c);
        store_to(color_rows[a][c], splat_i(0));
      }
  if (priv_bytes) b.CreateMemSet(priv, b.getInt8(0), priv_bytes, llvm::Align(4));
  const uint32_t all = W >= 32 ? ~0u : (1u << W) - 1;
  llvm::Value* valid_bits = bits(valid);
  llvm::Value* helper_bits = bits(helper);
  set_frame(offsetof(Frame, exec_mask), valid_bits);
  set_frame(offsetof(Frame, helper_mask), helper_bits);
  set_frame(offsetof(Frame, killed_mask), b.getInt32(0));
  set_frame(offsetof(Frame, steps_left), steps);
  llvm::Value* rc = inlined ? b.CreateCall(inlined, {frame, in_area, out_area})
                            : b.CreateCall(llvm::FunctionType::get(i32, {ptr}, false), shader, {frame});
  auto* shaded = llvm::BasicBlock::Create(ctx, "shaded", fn);
  b.CreateCondBr(b.CreateICmpEQ(rc, b.getInt32(0)), shaded, fail);
  b.SetInsertPoint(shaded);
  // run_simd_group's killed mask: OpKill, or demoted (helper) among the covered lanes.
  llvm::Value* killed = b.CreateOr(b.CreateLoad(i32, at(frame, offsetof(Frame, killed_mask))),
                                   b.CreateAnd(b.CreateLoad(i32, at(frame, offsetof(Frame, helper_mask))), bits(covered)));
  llvm::Value* keep = b.CreateAnd(covered, b.CreateNot(mask_of(b.CreateAnd(killed, b.getInt32(all)))));

  // Colour: the quads' texels (two rows of two), blended or replaced where kept.
  llvm::VectorType* v2 = llvm::FixedVectorType::get(i32, 2);
  for (uint32_t a = 0; a < abi::kMaxFusedTargets; ++a) {
    if (!color[a]) continue;
    const bool bgra = st.target[a] == abi::FusedTarget::kBGRA8;
    std::vector<llvm::Value*> addr0(Q), addr1(Q);
    for (uint32_t q = 0; q < Q; ++q) {
      llvm::Value* off = b.CreateAdd(b.CreateMul(b.CreateSExt(b.CreateSub(qy[q], origin_y), i64), pitch[a]),
                                     b.CreateMul(b.CreateSExt(b.CreateSub(qx[q], origin_x), i64), b.getInt64(4)));
      addr0[q] = b.CreateGEP(b.getInt8Ty(), color[a], {off});
      addr1[q] = b.CreateGEP(b.getInt8Ty(), addr0[q], {pitch[a]});
    }
    auto load_old = [&] {
      std::vector<llvm::Value*> parts(Q);
      for (uint32_t q = 0; q < Q; ++q)
        parts[q] = b.CreateShuffleVector(b.CreateAlignedLoad(v2, addr0[q], llvm::Align(4)),
                                         b.CreateAlignedLoad(v2, addr1[q], llvm::Align(4)), llvm::ArrayRef<int>{0, 1, 2, 3});
      return concat(parts);
    };
    llvm::Value* src[4];
    for (uint32_t c = 0; c < 4; ++c)
      src[c] = b.CreateBitCast(b.CreateAlignedLoad(vi32, color_rows[a][c], llvm::Align(4)), vf32);
    if (st.blend[a].enable) {
      llvm::Value* old = load_old();
      store_quads(b.CreateSelect(keep, blend(st.blend[a], src, old, k, bgra), old), addr0, addr1, qvalid);
      continue;
    }
    // Replaced: every lane kept (so every quad valid) needs no old texels.
    llvm::Value* texel = encode(src, bgra);
    auto* whole = llvm::BasicBlock::Create(ctx, "whole", fn);
    auto* part = llvm::BasicBlock::Create(ctx, "part", fn);
    auto* written = llvm::BasicBlock::Create(ctx, "written", fn);
    b.CreateCondBr(b.CreateICmpEQ(bits(keep), b.getInt32(all)), whole, part);
    b.SetInsertPoint(whole);
    for (uint32_t q = 0; q < Q; ++q) {
      const int o = int(q * 4);
      b.CreateAlignedStore(b.CreateShuffleVector(texel, llvm::ArrayRef<int>{o, o + 1}), addr0[q], llvm::Align(4));
      b.CreateAlignedStore(b.CreateShuffleVector(texel, llvm::ArrayRef<int>{o + 2, o + 3}), addr1[q], llvm::Align(4));
    }
    b.CreateBr(written);
    b.SetInsertPoint(part);
    store_quads(b.CreateSelect(keep, texel, load_old()), addr0, addr1, qvalid);
    b.CreateBr(written);
    b.SetInsertPoint(written);
  }
  b.CreateBr(latch);
  b.SetInsertPoint(latch);
  llvm::Value* next_first = b.CreateAdd(first, b.getInt32(Q));
  first->addIncoming(next_first, latch);
  b.CreateCondBr(b.CreateICmpULT(next_first, count), loop, done);
  b.SetInsertPoint(done);
  b.CreateRet(b.getInt32(0));
  b.SetInsertPoint(fail);
  b.CreateRet(rc);
  return true;
}

// Whether every access to the program's inputs and outputs is a plain load or
// store at a constant offset: then the routine can build the shader into its
// own module with those words in registers (Codegen::fused_interface); the
// other accesses read the Frame's slot tables, which the inlined words bypass.
bool interface_at_constant_offsets(const Program& p) {
  for (const Inst& in : p.insts) {
    if (in.space != Space::kInput && in.space != Space::kOutput) continue;
    if (in.op != Op::kLoad && in.op != Op::kStore) return false;
    if (in.src[0] != kNoReg && !p.regs[in.src[0]].is_const) return false;
  }
  return !p.uses_barrier;
}

// Whether the program may read gl_Layer, gl_PrimitiveID or gl_ViewportIndex
// through their input slots (any input access at a computed offset may).
bool reads_primitive_slots(const Program& p) {
  for (const Inst& in : p.insts) {
    if (in.space != Space::kInput) continue;
    if (in.src[0] != kNoReg && !p.regs[in.src[0]].is_const) return true;
    const uint32_t word = ((in.src[0] == kNoReg ? 0 : p.regs[in.src[0]].value) + in.imm2) / 4;
    if (word == abi::kSlotLayer || word == abi::kSlotPrimitiveId || word == abi::kSlotViewportIndex) return true;
  }
  return false;
}

// Whether the program may read its gl_FragDepth output (anything but a store
// at a constant offset of another word): only then does the routine give
// that row its starting value, the fragment's depth, as shade_quads does.
bool reads_frag_depth_output(const Program& p) {
  for (const Inst& in : p.insts) {
    if (in.space != Space::kOutput) continue;
    if (in.src[0] != kNoReg && !p.regs[in.src[0]].is_const) return true;
    const uint32_t word = ((in.src[0] == kNoReg ? 0 : p.regs[in.src[0]].value) + in.imm2) / 4;
    if (word == abi::kSlotFragDepth && in.op != Op::kStore) return true;
  }
  return false;
}

struct FusedRoutine : abi::FusedFragment, FusedCode {};

int run_fused(const abi::FusedFragment* self, const abi::Resources* res, const abi::FusedFragmentArgs* a) {
  const auto& r = *static_cast<const FusedRoutine*>(self);
  const Program& p = *r.program;
  const Code& code = *r.shader;
  const uint32_t W = code.width;
  if (a->quad_count == 0) return 0;
  // run_simd_group's set-up, once for all the primitive's groups (the routine
  // zeroes private memory per group itself).
  GroupFrame gf(code, p, *res, r.max_steps);
  Frame& f = gf.frame;
  f.inputs = a->input_slots;
  f.outputs = a->output_slots;
  uint32_t facing[abi::kMaxSimdWidth];
  for (uint32_t l = 0; l < W; ++l) facing[l] = a->front_facing;
  abi::SimdGroup g;  // what is the same for every group: the rest the routine writes per group
  g.lane_count = W;
  g.front_facing = facing;
  g.view_index = a->view_index;
  set_group_builtins(code, g, 0, gf.builtins);
  const int32_t rc = reinterpret_cast<FusedFn>(reinterpret_cast<void*>(r.glue->fn))(&f, a, code.fn);
  return rc == kGroupOk ? 0 : int(StatusCode::kRuntimeLimit);
}

}  // namespace

Status compile_fused_fragment(std::shared_ptr<const Code> shader, const Program& p, uint64_t max_steps,
                              const abi::FusedFragmentState& state, std::shared_ptr<const abi::FusedFragment>& out) {
  out.reset();
  if (!shader || p.stage != abi::Stage::kFragment || shader->width != state.simd_width || shader->width < 4 ||
      state.input_count > abi::kMaxFusedInputs)
    return Status::error(StatusCode::kUnsupported, "not a fragment program at the state's width");
  for (const abi::FusedBlend& bl : state.blend)
    if (bl.enable && (bl.src_color > 14 || bl.dst_color > 14 || bl.src_alpha > 14 || bl.dst_alpha > 14 ||
                      bl.color_op > 4 || bl.alpha_op > 4))
      return Status::error(StatusCode::kUnsupported, "a blend factor or op outside the fused routine's");
  // With the depth test inside, groups are formed before it (the rasterizer
  // forms them from the quads that pass), so subgroup operations could see
  // other lanes: such shaders keep the caller's test.
  if (state.depth_format != abi::FusedDepth::kNone)
    for (const Inst& in : p.insts)
      if (in.op == Op::kSubgroup) return Status::error(StatusCode::kUnsupported, "subgroup operations with the depth test");
  const uint32_t priv_words = shader->uses_private ? p.private_bytes / 4 + 1 : 0;
  std::string key(reinterpret_cast<const char*>(&state), sizeof state);
  key.append(reinterpret_cast<const char*>(&shader->builtins_used), sizeof shader->builtins_used);
  key.append(reinterpret_cast<const char*>(&priv_words), sizeof priv_words);
  const bool frag_depth_read = reads_frag_depth_output(p);
  key += frag_depth_read ? "|fragdepth" : "";
  const bool inline_shader = interface_at_constant_offsets(p);
  if (inline_shader) key += "|inlined|" + code_key(p, state.simd_width);
  auto r = std::make_shared<FusedRoutine>();
  Status st = compile_glue(key, [&](llvm::Module& m, const std::string& name) {
    FusedGen gen(state, shader->builtins_used, priv_words, m);
    gen.frag_depth_read = frag_depth_read;
    if (inline_shader) {
      Codegen cg(p, state.simd_width, m.getContext(), m);
      cg.fused_interface = true;
      cg.fused_inputs = state.input_count;
      cg.fused_outputs = abi::kMaxFusedTargets * 4;
      if (!cg.build(name + "_shader")) return false;
      gen.inlined = cg.fn;
    }
    return gen.build(name);
  }, r->glue);
  if (!st) return st;
  r->run = &run_fused;
  r->reads_primitive_slots = reads_primitive_slots(p);
  r->shader = std::move(shader);
  r->program = &p;
  r->max_steps = max_steps;
  out = std::move(r);
  return Status::ok();
}

}  // namespace mosaic::jit
