// The inline sampler: a sample instruction's common case (abi::InlineImage)
// computed in the generated code at the full SIMD width, with run-time checks
// that send every other case through mosaic_jit_image. The operations are
// raster's sampler formulas (raster/sampler_lanes.h: texel_space,
// linear_texels, quantise8, wrap, linear_sum; the texel decoding of
// sampler_quad.cpp) in the same order, so the results are bit-identical to
// the callback's; tests/compiler/inline_sample_test.cpp compares the two.
#include <cstddef>

#include "compiler/jit/jit_codegen.h"
#include "compiler/jit/jit_frame.h"

namespace mosaic::jit {
using namespace ir;

namespace {
// LOD operands change nothing on the views the inline sampler takes (one
// level, one filter, no anisotropy): raster's pick_levels picks level 0 and that filter.
constexpr uint32_t kInlineFlags = abi::kImageImplicitLod | abi::kImageLod | abi::kImageBias | abi::kImageGrad;
}  // namespace

bool Codegen::inline_sample(const ImageInst& ii, llvm::Value* m, InlineSample& out) {
  if (ii.kind != ImageOpKind::kSample || (ii.flags & ~kInlineFlags) != 0 || ii.image_index != kNoReg ||
      ii.sampler_index != kNoReg || ii.coord[0] == kNoReg || ii.coord[1] == kNoReg || ii.sampler_slot == ~0u)
    return false;
  using abi::InlineImage;
  using abi::InlineSampler;
  llvm::Type* i8 = b.getInt8Ty();
  auto at = [&](llvm::Value* base, uint64_t off) { return b.CreateConstInBoundsGEP1_64(i8, base, off); };
  auto load8 = [&](llvm::Value* base, uint64_t off) { return b.CreateLoad(i8, at(base, off)); };
  auto fsplat = [&](float v) { return llvm::ConstantFP::get(vf32, v); };

  // Element 0's view and sampler (resolve_buffers: never null).
  llvm::Value* spans = frame_field(offsetof(Frame, buffers), ptr);
  llvm::Value* img = b.CreateLoad(ptr, at(spans, uint64_t(ii.image_slot) * sizeof(BufferSpan) + offsetof(BufferSpan, data)));
  llvm::Value* smp = b.CreateIntToPtr(
      b.CreateLoad(i64, at(spans, uint64_t(ii.sampler_slot) * sizeof(BufferSpan) + offsetof(BufferSpan, size))), ptr);
  llvm::Value* texels = load8(img, offsetof(InlineImage, texels));
  llvm::Value* pow2 = load8(img, offsetof(InlineImage, pow2));
  llvm::Value* filter = load8(smp, offsetof(InlineSampler, filter));
  llvm::Value* ok = b.CreateAnd(b.CreateICmpNE(texels, b.getInt8(0)), b.CreateICmpNE(filter, b.getInt8(0)));
  llvm::Value* repeat[2];
  llvm::Value* size[2];
  llvm::Value* u[2];
  llvm::Value* in_range = nullptr;
  for (uint32_t k = 0; k < 2; ++k) {
    repeat[k] = b.CreateICmpEQ(load8(smp, offsetof(InlineSampler, address) + k),
                               b.getInt8(uint8_t(abi::InlineAddress::kRepeat)));
    // REPEAT wraps by a mask: power-of-two sizes only.
    ok = b.CreateAnd(ok, b.CreateOr(b.CreateNot(repeat[k]),
                                    b.CreateICmpNE(b.CreateAnd(pow2, b.getInt8(uint8_t(1u << k))), b.getInt8(0))));
    size[k] = b.CreateLoad(i32, at(img, offsetof(InlineImage, size) + 4 * k));
    // texel_space: u = s * size (no offset).
    u[k] = b.CreateFMul(read_f(ii.coord[k]), b.CreateVectorSplat(W, b.CreateSIToFP(size[k], f32)));
    // Every active lane's |u| below 2^24, where floor is exact (NaN fails).
    llvm::Value* fits = b.CreateFCmpOLT(b.CreateUnaryIntrinsic(llvm::Intrinsic::fabs, u[k]), fsplat(16777216.0f));
    in_range = in_range ? b.CreateAnd(in_range, fits) : fits;
  }
  ok = b.CreateAnd(ok, b.CreateNot(any(b.CreateAnd(m, b.CreateNot(in_range)))));
  llvm::Value* pitch = b.CreateVectorSplat(W, b.CreateLoad(i32, at(img, offsetof(InlineImage, row_pitch))));
  llvm::Value* base = b.CreateLoad(ptr, at(img, offsetof(InlineImage, base)));
  llvm::Value* srgb_table = b.CreateLoad(ptr, at(img, offsetof(InlineImage, srgb)));
  using T = abi::InlineTexels;
  llvm::Value* bgra = b.CreateOr(b.CreateICmpEQ(texels, b.getInt8(uint8_t(T::kBgra8))),
                                 b.CreateICmpEQ(texels, b.getInt8(uint8_t(T::kBgra8Srgb))));
  llvm::Value* srgb = b.CreateICmpUGE(texels, b.getInt8(uint8_t(T::kRgba8Srgb)));
  llvm::Value* linear = b.CreateICmpEQ(filter, b.getInt8(uint8_t(abi::InlineFilter::kLinear)));

  // floor for |x| < 2^24: truncation, one less where it rounded up (lanes::floor_int).
  auto floor_int = [&](llvm::Value* x) {
    llvm::Value* t = b.CreateFPToSI(x, vi32);
    return b.CreateAdd(t, b.CreateSExt(b.CreateFCmpOGT(b.CreateSIToFP(t, vf32), x), vi32));
  };
  // lanes::wrap for REPEAT (a mask) and CLAMP_TO_EDGE.
  auto wrap = [&](llvm::Value* i, uint32_t k) {
    llvm::Value* last = b.CreateVectorSplat(W, b.CreateSub(size[k], b.getInt32(1)));
    llvm::Value* clamped = b.CreateBinaryIntrinsic(
        llvm::Intrinsic::smax, b.CreateBinaryIntrinsic(llvm::Intrinsic::smin, i, last), splat(0));
    return b.CreateSelect(repeat[k], b.CreateAnd(i, last), clamped);
  };
  // Texels (x, y) decoded as sampler_quad.cpp's decode_words: UNORM as
  // float(byte) / 255, sRGB colour through the table, BGRA swapped.
  auto texel = [&](llvm::Value* x, llvm::Value* y, bool srgb_codes, llvm::Value* t[4]) {
    llvm::Value* off = b.CreateAdd(b.CreateMul(y, pitch), b.CreateShl(x, 2));
    llvm::Value* word = b.CreateMaskedGather(vi32, b.CreateGEP(i8, base, off), llvm::Align(1), m, splat(0));
    llvm::Value* c[4];
    for (uint32_t j = 0; j < 4; ++j) {
      llvm::Value* byte = b.CreateAnd(b.CreateLShr(word, splat(8 * j)), splat(0xff));
      if (srgb_codes && j != 3)
        c[j] = b.CreateMaskedGather(vf32, b.CreateGEP(f32, srgb_table, byte), llvm::Align(4), m,
                                    llvm::Constant::getNullValue(vf32));
      else
        c[j] = b.CreateFDiv(b.CreateUIToFP(byte, vf32), fsplat(255.0f));
    }
    t[0] = b.CreateSelect(bgra, c[2], c[0]);
    t[1] = c[1];
    t[2] = b.CreateSelect(bgra, c[0], c[2]);
    t[3] = c[3];
  };
  auto nearest = [&](bool srgb_codes, llvm::Value* r[4]) {
    texel(wrap(floor_int(u[0]), 0), wrap(floor_int(u[1]), 1), srgb_codes, r);
  };
  auto bilinear = [&](bool srgb_codes, llvm::Value* r[4]) {
    llvm::Value* i0[2], *i1[2], *w[2];
    for (uint32_t k = 0; k < 2; ++k) {
      // linear_texels: b = u - 0.5, i0 = floor(b), the weight of i1 quantised to 1/256.
      llvm::Value* bk = b.CreateFSub(u[k], fsplat(0.5f));
      llvm::Value* i = floor_int(bk);
      llvm::Value* frac = b.CreateFSub(bk, b.CreateSIToFP(i, vf32));
      llvm::Value* q = b.CreateFAdd(b.CreateFMul(frac, fsplat(256.0f)), fsplat(0.5f));  // in [0.5, 256.5)
      w[k] = b.CreateFMul(b.CreateSIToFP(b.CreateFPToSI(q, vi32), vf32), fsplat(1.0f / 256.0f));
      i0[k] = wrap(i, k);
      i1[k] = wrap(b.CreateAdd(i, splat(1)), k);
    }
    // linear_sum<2>: corner c takes i1 in x when bit 0 is set, in y when bit 1;
    // its weight (1 * wx') * wy', the sum in corner order.
    llvm::Value* one = fsplat(1.0f);
    llvm::Value* wx[2] = {b.CreateFSub(one, w[0]), w[0]}, *wy[2] = {b.CreateFSub(one, w[1]), w[1]};
    for (uint32_t c = 0; c < 4; ++c) {
      llvm::Value* t[4];
      texel((c & 1) ? i1[0] : i0[0], (c & 2) ? i1[1] : i0[1], srgb_codes, t);
      llvm::Value* weight = b.CreateFMul(wx[c & 1], wy[c >> 1]);
      for (uint32_t j = 0; j < 4; ++j) {
        // The first term is 0 + w t in linear_sum: w t >= +0 here, so the sum is w t.
        llvm::Value* term = b.CreateFMul(weight, t[j]);
        r[j] = c == 0 ? term : b.CreateFAdd(r[j], term);
      }
    }
  };

  // One block per filter and decoding, joined with the callback's block.
  auto* slow = llvm::BasicBlock::Create(ctx, "sample_call", fn);
  auto* fast = llvm::BasicBlock::Create(ctx, "sample_inline", fn);
  out.join = llvm::BasicBlock::Create(ctx, "sample_done", fn);
  b.CreateCondBr(ok, fast, slow);
  b.SetInsertPoint(fast);
  llvm::BasicBlock* lin = llvm::BasicBlock::Create(ctx, "sample_linear", fn);
  llvm::BasicBlock* nearest_block = llvm::BasicBlock::Create(ctx, "sample_nearest", fn);
  b.CreateCondBr(linear, lin, nearest_block);
  out.fast.clear();
  for (bool lin_filter : {true, false}) {
    b.SetInsertPoint(lin_filter ? lin : nearest_block);
    auto* plain = llvm::BasicBlock::Create(ctx, "sample_unorm", fn);
    auto* coded = llvm::BasicBlock::Create(ctx, "sample_srgb", fn);
    b.CreateCondBr(srgb, coded, plain);
    for (bool codes : {false, true}) {
      b.SetInsertPoint(codes ? coded : plain);
      InlineSample::Values v;
      if (lin_filter) bilinear(codes, v.r);
      else nearest(codes, v.r);
      for (llvm::Value*& r : v.r) r = b.CreateBitCast(r, vi32);
      v.block = b.GetInsertBlock();
      out.fast.push_back(v);
      b.CreateBr(out.join);
    }
  }
  b.SetInsertPoint(slow);
  return true;
}

}  // namespace mosaic::jit
