// The inline sampler: a sample instruction's common cases (abi::InlineImage)
// computed in the generated code at the full SIMD width, with run-time checks
// that send every other case through mosaic_jit_image. The operations are
// raster's sampler formulas in the same order — sampler.cpp's lod_log2,
// lambda_from_gradients, compute_lambda and coarse derivatives per quad;
// sampler_lanes.h's pick_levels, texel_space, linear_texels, quantise8,
// wrap, linear_sum and filter_levels; sampler_quad.cpp's texel decoding — so
// the results are bit-identical to the callback's;
// tests/compiler/inline_sample_test.cpp compares the two.
#include <cstddef>

#include "compiler/jit/jit_codegen.h"
#include "compiler/jit/jit_frame.h"

namespace mosaic::jit {
using namespace ir;

namespace {
// Every LOD source is taken (they only pick levels on the views it takes),
// texel offsets and the depth compare.
constexpr uint32_t kInlineFlags = abi::kImageImplicitLod | abi::kImageLod | abi::kImageBias | abi::kImageGrad |
                                  abi::kImageOffset | abi::kImageDref;
}  // namespace

bool Codegen::inline_sample(const ImageInst& ii, llvm::Value* m, InlineSample& out) {
  if (ii.kind != ImageOpKind::kSample || (ii.flags & ~kInlineFlags) != 0 || ii.image_index != kNoReg ||
      ii.sampler_index != kNoReg || ii.coord[0] == kNoReg || ii.coord[1] == kNoReg || ii.sampler_slot == ~0u)
    return false;
  using abi::InlineImage;
  using abi::InlineLevel;
  using abi::InlineSampler;
  llvm::Type* i8 = b.getInt8Ty();
  auto at = [&](llvm::Value* base, uint64_t off) { return b.CreateConstInBoundsGEP1_64(i8, base, off); };
  auto load8 = [&](llvm::Value* base, uint64_t off) { return b.CreateLoad(i8, at(base, off)); };
  auto fsplat = [&](float v) { return llvm::ConstantFP::get(vf32, v); };
  auto vec = [&](llvm::Value* scalar) { return b.CreateVectorSplat(W, scalar); };
  auto select_f = [&](llvm::Value* c, float t, llvm::Value* f) { return b.CreateSelect(c, fsplat(t), f); };

  // Element 0's view and sampler (resolve_buffers: never null).
  llvm::Value* spans = frame_field(offsetof(Frame, buffers), ptr);
  llvm::Value* img = b.CreateLoad(ptr, at(spans, uint64_t(ii.image_slot) * sizeof(BufferSpan) + offsetof(BufferSpan, data)));
  llvm::Value* smp = b.CreateIntToPtr(
      b.CreateLoad(i64, at(spans, uint64_t(ii.sampler_slot) * sizeof(BufferSpan) + offsetof(BufferSpan, size))), ptr);
  llvm::Value* texels = load8(img, offsetof(InlineImage, texels));
  llvm::Value* pow2 = load8(img, offsetof(InlineImage, pow2));
  llvm::Value* levels = b.CreateZExt(load8(img, offsetof(InlineImage, levels)), i32);
  llvm::Value* filter = load8(smp, offsetof(InlineSampler, filter));
  llvm::Value* linear = b.CreateICmpEQ(filter, b.getInt8(uint8_t(abi::InlineFilter::kLinear)));
  llvm::Value* one_level = b.CreateICmpEQ(levels, b.getInt32(1));
  using T = abi::InlineTexels;
  llvm::Value* depth = b.CreateICmpUGE(texels, b.getInt8(uint8_t(T::kD24)));
  llvm::Value* d24 = b.CreateICmpEQ(texels, b.getInt8(uint8_t(T::kD24)));
  // Several levels: LINEAR filtering only. The depth compare on depth views
  // of one level; other instructions on colour views.
  const bool dref = (ii.flags & abi::kImageDref) != 0;
  llvm::Value* ok = b.CreateAnd(b.CreateICmpNE(texels, b.getInt8(0)), b.CreateICmpNE(filter, b.getInt8(0)));
  ok = b.CreateAnd(ok, dref ? b.CreateAnd(depth, one_level) : b.CreateAnd(b.CreateNot(depth), b.CreateOr(one_level, linear)));
  llvm::Value* repeat[2];
  llvm::Value* border[2];
  llvm::Value* offset[2] = {nullptr, nullptr};  // texel_space's offset as float, with kImageOffset
  llvm::Value* fsize0[2];
  llvm::Value* coord[2] = {read_f(ii.coord[0]), read_f(ii.coord[1])};
  llvm::Value* in_range = nullptr;
  const uint64_t level0 = offsetof(InlineImage, level);
  for (uint32_t k = 0; k < 2; ++k) {
    llvm::Value* mode = load8(smp, offsetof(InlineSampler, address) + k);
    repeat[k] = b.CreateICmpEQ(mode, b.getInt8(uint8_t(abi::InlineAddress::kRepeat)));
    border[k] = b.CreateICmpEQ(mode, b.getInt8(uint8_t(abi::InlineAddress::kClampToBorder)));
    // REPEAT wraps by a mask: power-of-two sizes only.
    ok = b.CreateAnd(ok, b.CreateOr(b.CreateNot(repeat[k]),
                                    b.CreateICmpNE(b.CreateAnd(pow2, b.getInt8(uint8_t(1u << k))), b.getInt8(0))));
    fsize0[k] = vec(b.CreateSIToFP(b.CreateLoad(i32, at(img, level0 + offsetof(InlineLevel, size) + 4 * k)), f32));
    // Every active lane's |s * size| below 2^24 at level 0 (the largest),
    // where floor is exact (NaN fails).
    llvm::Value* u = b.CreateFMul(coord[k], fsize0[k]);
    llvm::Value* fits = b.CreateFCmpOLT(b.CreateUnaryIntrinsic(llvm::Intrinsic::fabs, u), fsplat(16777216.0f));
    if (ii.flags & abi::kImageOffset) {  // and offsets within +-2^16, as the 4-lane path
      llvm::Value* off = read(ii.offset[k]);
      fits = b.CreateAnd(fits, b.CreateAnd(b.CreateICmpSLT(off, splat(65536)), b.CreateICmpSGT(off, splat(uint32_t(-65536)))));
      offset[k] = b.CreateSIToFP(off, vf32);
    }
    in_range = in_range ? b.CreateAnd(in_range, fits) : fits;
  }
  ok = b.CreateAnd(ok, b.CreateNot(any(b.CreateAnd(m, b.CreateNot(in_range)))));
  llvm::Value* rgb_table = b.CreateLoad(ptr, at(img, offsetof(InlineImage, rgb)));
  llvm::Value* srgb = b.CreateAnd(b.CreateICmpUGE(texels, b.getInt8(uint8_t(abi::InlineTexels::kRgba8Srgb))),
                                  b.CreateICmpULE(texels, b.getInt8(uint8_t(abi::InlineTexels::kBgra8Srgb))));
  llvm::Value* bgra = b.CreateOr(b.CreateICmpEQ(texels, b.getInt8(uint8_t(T::kBgra8))),
                                 b.CreateICmpEQ(texels, b.getInt8(uint8_t(T::kBgra8Srgb))));

  // A level as the lanes see it: sizes, pitch and base per lane (vectors; the
  // base a scalar when every lane reads level 0).
  struct Level {
    llvm::Value* size[2];
    llvm::Value* fsize[2];
    llvm::Value* pitch;
    llvm::Value* base;
  };
  auto floor_int = [&](llvm::Value* x) {  // lanes::floor_int for |x| < 2^24
    llvm::Value* t = b.CreateFPToSI(x, vi32);
    return b.CreateAdd(t, b.CreateSExt(b.CreateFCmpOGT(b.CreateSIToFP(t, vf32), x), vi32));
  };
  // texel_space: u = s * size + offset.
  auto texel_space = [&](const Level& L, uint32_t k) {
    llvm::Value* u = b.CreateFMul(coord[k], L.fsize[k]);
    return offset[k] ? b.CreateFAdd(u, offset[k]) : u;
  };
  // lanes::wrap: REPEAT, CLAMP_TO_EDGE, CLAMP_TO_BORDER (-1: the border texel).
  auto wrap = [&](const Level& L, llvm::Value* i, uint32_t k) {
    llvm::Value* last = b.CreateSub(L.size[k], splat(1));
    llvm::Value* clamped = b.CreateBinaryIntrinsic(
        llvm::Intrinsic::smax, b.CreateBinaryIntrinsic(llvm::Intrinsic::smin, i, last), splat(0));
    llvm::Value* outside = b.CreateOr(b.CreateICmpSLT(i, splat(0)), b.CreateICmpSGT(i, last));
    llvm::Value* bordered = b.CreateSelect(outside, splat(~0u), i);
    return b.CreateSelect(repeat[k], b.CreateAnd(i, last), b.CreateSelect(border[k], bordered, clamped));
  };
  llvm::Value* border_texel[4];
  for (uint32_t j = 0; j < 4; ++j)
    border_texel[j] = vec(b.CreateLoad(f32, at(smp, offsetof(InlineSampler, border) + 4 * j)));
  // The depth compare's reference (depth_reference: clamped to [0, 1] for UNORM depth).
  llvm::Value* ref = nullptr;
  llvm::Value* compare_op = nullptr;
  if (dref) {
    llvm::Value* r = read_f(ii.dref);
    llvm::Value* clamped = select_f(b.CreateFCmpOLT(r, fsplat(0.0f)), 0.0f,
                                    select_f(b.CreateFCmpOGT(r, fsplat(1.0f)), 1.0f, r));
    ref = b.CreateSelect(d24, clamped, r);
    compare_op = load8(smp, offsetof(InlineSampler, compare_op));
  }
  // Texels (x, y), decoded as sampler_quad.cpp's decode_words (UNORM
  // float(c) / 255, sRGB colour srgb8_to_linear's table), BGRA swapped.
  // Depth views: (d, 0, 0, 1) from D32's float or X8_D24's 24 bits / (2^24 - 1).
  // Borders as sampler.cpp's texel(): (x, y) with -1 read the border texel;
  // then the depth compare (compare_texel).
  auto texel = [&](const Level& L, llvm::Value* x, llvm::Value* y, llvm::Value* t[4]) {
    llvm::Value* inside = b.CreateAnd(b.CreateICmpSGE(x, splat(0)), b.CreateICmpSGE(y, splat(0)));
    llvm::Value* keep = b.CreateSExt(inside, vi32);
    x = b.CreateAnd(x, keep);
    y = b.CreateAnd(y, keep);
    // Inactive lanes read the level's first texel: gathers without a mask,
    // which LLVM turns into plain loads where it avoids gathers (a masked one
    // becomes a branch per lane, slow to compile and to run).
    llvm::Value* off = b.CreateSelect(m, b.CreateAdd(b.CreateMul(y, L.pitch), b.CreateShl(x, 2)), splat(0));
    llvm::Value* word = b.CreateMaskedGather(vi32, b.CreateGEP(i8, L.base, off), llvm::Align(1));
    if (dref) {
      llvm::Value* d32 = b.CreateBitCast(word, vf32);
      llvm::Value* unorm24 = b.CreateFDiv(b.CreateSIToFP(b.CreateAnd(word, splat(0xffffff)), vf32), fsplat(16777215.0f));
      t[0] = b.CreateSelect(d24, unorm24, d32);
      t[1] = t[2] = fsplat(0.0f);
      t[3] = fsplat(1.0f);
    } else {
      // UNORM by division; sRGB colour through the table, in a block of its
      // own (gathers are per-lane loads on CPUs where LLVM avoids them).
      llvm::Value* code[4];
      for (uint32_t j = 0; j < 4; ++j) code[j] = b.CreateAnd(b.CreateLShr(word, splat(8 * j)), splat(0xff));
      auto unorm = [&](llvm::Value* v) { return b.CreateFDiv(b.CreateUIToFP(v, vf32), fsplat(255.0f)); };
      llvm::BasicBlock* from = b.GetInsertBlock();
      auto* coded = llvm::BasicBlock::Create(ctx, "srgb_codes", fn);
      auto* decoded = llvm::BasicBlock::Create(ctx, "codes_decoded", fn);
      llvm::Value* plain[3];
      for (uint32_t j = 0; j < 3; ++j) plain[j] = unorm(code[j]);
      b.CreateCondBr(srgb, coded, decoded);
      b.SetInsertPoint(coded);
      llvm::Value* table[3];
      for (uint32_t j = 0; j < 3; ++j)
        table[j] = b.CreateMaskedGather(vf32, b.CreateGEP(f32, rgb_table, code[j]), llvm::Align(4));
      b.CreateBr(decoded);
      b.SetInsertPoint(decoded);
      llvm::Value* c[4];
      for (uint32_t j = 0; j < 3; ++j) {
        auto* phi = b.CreatePHI(vf32, 2);
        phi->addIncoming(plain[j], from);
        phi->addIncoming(table[j], coded);
        c[j] = phi;
      }
      c[3] = unorm(code[3]);
      t[0] = b.CreateSelect(bgra, c[2], c[0]);
      t[1] = c[1];
      t[2] = b.CreateSelect(bgra, c[0], c[2]);
      t[3] = c[3];
    }
    for (uint32_t j = 0; j < 4; ++j) t[j] = b.CreateSelect(inside, t[j], border_texel[j]);
    if (!dref) return;
    // compare_texel: ops numbered as VkCompareOp.
    llvm::Value* d = t[0];
    llvm::Value* pass = b.CreateFCmpOLT(ref, d);  // kLess
    const std::pair<uint32_t, llvm::Value*> ops[] = {
        {0, llvm::ConstantVector::getSplat(llvm::ElementCount::getFixed(W), b.getFalse())},
        {2, b.CreateFCmpOEQ(ref, d)}, {3, b.CreateFCmpOLE(ref, d)}, {4, b.CreateFCmpOGT(ref, d)},
        {5, b.CreateFCmpUNE(ref, d)}, {6, b.CreateFCmpOGE(ref, d)},
        {7, llvm::ConstantVector::getSplat(llvm::ElementCount::getFixed(W), b.getTrue())}};
    for (const auto& [op, v] : ops) pass = b.CreateSelect(b.CreateICmpEQ(compare_op, b.getInt8(uint8_t(op))), v, pass);
    t[0] = b.CreateSelect(pass, fsplat(1.0f), fsplat(0.0f));
    t[1] = t[2] = fsplat(0.0f);
    t[3] = fsplat(1.0f);
  };
  auto nearest = [&](const Level& L, llvm::Value* r[4]) {
    llvm::Value* x = wrap(L, floor_int(texel_space(L, 0)), 0);
    llvm::Value* y = wrap(L, floor_int(texel_space(L, 1)), 1);
    texel(L, x, y, r);
  };
  auto bilinear = [&](const Level& L, llvm::Value* r[4]) {
    llvm::Value* i0[2], *i1[2], *w[2];
    for (uint32_t k = 0; k < 2; ++k) {
      // linear_texels: b = s * size - 0.5, i0 = floor(b), the weight of i1 quantised to 1/256.
      llvm::Value* bk = b.CreateFSub(texel_space(L, k), fsplat(0.5f));
      llvm::Value* i = floor_int(bk);
      llvm::Value* frac = b.CreateFSub(bk, b.CreateSIToFP(i, vf32));
      llvm::Value* q = b.CreateFAdd(b.CreateFMul(frac, fsplat(256.0f)), fsplat(0.5f));  // in [0.5, 256.5)
      w[k] = b.CreateFMul(b.CreateSIToFP(b.CreateFPToSI(q, vi32), vf32), fsplat(1.0f / 256.0f));
      i0[k] = wrap(L, i, k);
      i1[k] = wrap(L, b.CreateAdd(i, splat(1)), k);
    }
    // linear_sum<2>: corner c takes i1 in x when bit 0 is set, in y when bit 1;
    // its weight (1 * wx') * wy', the sum in corner order.
    llvm::Value* one = fsplat(1.0f);
    llvm::Value* wx[2] = {b.CreateFSub(one, w[0]), w[0]}, *wy[2] = {b.CreateFSub(one, w[1]), w[1]};
    for (uint32_t c = 0; c < 4; ++c) {
      llvm::Value* t[4];
      texel(L, (c & 1) ? i1[0] : i0[0], (c & 2) ? i1[1] : i0[1], t);
      llvm::Value* weight = b.CreateFMul(wx[c & 1], wy[c >> 1]);
      for (uint32_t j = 0; j < 4; ++j) {
        // linear_sum starts from 0 (which turns a -0 term of a border texel into +0).
        llvm::Value* term = b.CreateFMul(weight, t[j]);
        r[j] = b.CreateFAdd(c == 0 ? fsplat(0.0f) : r[j], term);
      }
    }
  };

  auto* slow = llvm::BasicBlock::Create(ctx, "sample_call", fn);
  auto* fast = llvm::BasicBlock::Create(ctx, "sample_inline", fn);
  out.join = llvm::BasicBlock::Create(ctx, "sample_done", fn);
  out.fast.clear();
  auto finish = [&](llvm::Value* r[4]) {
    InlineSample::Values v;
    for (uint32_t j = 0; j < 4; ++j) v.r[j] = b.CreateBitCast(r[j], vi32);
    v.block = b.GetInsertBlock();
    out.fast.push_back(v);
    b.CreateBr(out.join);
  };
  b.CreateCondBr(ok, fast, slow);
  b.SetInsertPoint(fast);

  // One level: its sizes for every lane, either filter.
  auto* single = llvm::BasicBlock::Create(ctx, "sample_level", fn);
  auto* mips = llvm::BasicBlock::Create(ctx, "sample_mips", fn);
  b.CreateCondBr(one_level, single, mips);
  b.SetInsertPoint(single);
  Level L0;
  for (uint32_t k = 0; k < 2; ++k) {
    L0.size[k] = vec(b.CreateLoad(i32, at(img, level0 + offsetof(InlineLevel, size) + 4 * k)));
    L0.fsize[k] = fsize0[k];
  }
  L0.pitch = vec(b.CreateLoad(i32, at(img, level0 + offsetof(InlineLevel, row_pitch))));
  L0.base = b.CreateLoad(ptr, at(img, level0 + offsetof(InlineLevel, base)));
  auto* lin = llvm::BasicBlock::Create(ctx, "sample_linear", fn);
  auto* nearest_block = llvm::BasicBlock::Create(ctx, "sample_nearest", fn);
  b.CreateCondBr(linear, lin, nearest_block);
  for (bool lin_filter : {true, false}) {
    b.SetInsertPoint(lin_filter ? lin : nearest_block);
    llvm::Value* r[4];
    if (lin_filter) bilinear(L0, r);
    else nearest(L0, r);
    finish(r);
  }

  // Several levels, LINEAR: lambda per lane, then level selection and the mip blend.
  b.SetInsertPoint(mips);
  auto fmax_gt = [&](llvm::Value* x, llvm::Value* y) { return b.CreateSelect(b.CreateFCmpOGT(x, y), x, y); };
  // Mosaic's log2 (sampler.cpp's lod_log2), lane by lane.
  auto lod_log2 = [&](llvm::Value* x) {
    llvm::Value* bits = b.CreateBitCast(x, vi32);
    llvm::Value* e = b.CreateAnd(b.CreateLShr(bits, splat(23)), splat(0xff));
    llvm::Value* denormal = b.CreateICmpEQ(e, splat(0));
    llvm::Value* scaled = b.CreateBitCast(b.CreateFMul(x, fsplat(8388608.0f)), vi32);
    bits = b.CreateSelect(denormal, scaled, bits);
    e = b.CreateSelect(denormal, b.CreateSub(b.CreateAnd(b.CreateLShr(scaled, splat(23)), splat(0xff)), splat(23)), e);
    e = b.CreateSub(e, splat(127));
    llvm::Value* mant = b.CreateBitCast(b.CreateOr(b.CreateAnd(bits, splat(0x7fffff)), splat(0x3f800000)), vf32);
    llvm::Value* high = b.CreateFCmpOGT(mant, fsplat(1.41421356f));
    mant = b.CreateSelect(high, b.CreateFMul(mant, fsplat(0.5f)), mant);
    e = b.CreateAdd(e, b.CreateZExt(high, vi32));
    llvm::Value* z = b.CreateFDiv(b.CreateFSub(mant, fsplat(1.0f)), b.CreateFAdd(mant, fsplat(1.0f)));
    llvm::Value* z2 = b.CreateFMul(z, z);
    llvm::Value* poly = b.CreateFAdd(fsplat(2.0f / 5.0f), b.CreateFMul(z2, fsplat(2.0f / 7.0f)));
    poly = b.CreateFAdd(fsplat(2.0f / 3.0f), b.CreateFMul(z2, poly));
    poly = b.CreateFAdd(fsplat(2.0f), b.CreateFMul(z2, poly));
    llvm::Value* ln = b.CreateFMul(z, poly);
    llvm::Value* r = b.CreateFAdd(b.CreateSIToFP(e, vf32), b.CreateFMul(ln, fsplat(1.44269504f)));
    r = select_f(b.CreateFCmpOGT(x, fsplat(3.0e38f)), 1000.0f, r);
    return select_f(b.CreateNot(b.CreateFCmpOGT(x, fsplat(0.0f))), -1000.0f, r);
  };
  // lambda_from_gradients: 0.5 log2(max(|d/dx|^2, |d/dy|^2)) scaled by level 0's size.
  auto from_gradients = [&](llvm::Value* const dx[2], llvm::Value* const dy[2]) {
    llvm::Value* ax[2], *ay[2];
    for (uint32_t k = 0; k < 2; ++k) {
      ax[k] = b.CreateFMul(dx[k], fsize0[k]);
      ay[k] = b.CreateFMul(dy[k], fsize0[k]);
    }
    // rx = 0 + ax0^2 + ax1^2: the squares are >= +0 or NaN, so the 0 changes nothing.
    llvm::Value* rx = b.CreateFAdd(b.CreateFMul(ax[0], ax[0]), b.CreateFMul(ax[1], ax[1]));
    llvm::Value* ry = b.CreateFAdd(b.CreateFMul(ay[0], ay[0]), b.CreateFMul(ay[1], ay[1]));
    return b.CreateFMul(fsplat(0.5f), lod_log2(fmax_gt(rx, ry)));
  };
  llvm::Value* base_lod = fsplat(0.0f);
  if (ii.flags & abi::kImageLod) {
    base_lod = read_f(ii.lod);
  } else if (ii.flags & abi::kImageGrad) {
    llvm::Value* dx[2] = {read_f(ii.grad_x[0]), read_f(ii.grad_x[1])};
    llvm::Value* dy[2] = {read_f(ii.grad_y[0]), read_f(ii.grad_y[1])};
    base_lod = from_gradients(dx, dy);
  } else if (ii.flags & abi::kImageImplicitLod) {
    // Coarse derivatives, once per quad: lanes 4q+1 - 4q (x) and 4q+2 - 4q (y).
    std::vector<int> first(W), right(W), below(W);
    for (uint32_t l = 0; l < W; ++l) {
      first[l] = int(l & ~3u);
      right[l] = int(l & ~3u) + 1;
      below[l] = int(l & ~3u) + 2;
    }
    llvm::Value* dx[2], *dy[2];
    for (uint32_t k = 0; k < 2; ++k) {
      llvm::Value* c0 = b.CreateShuffleVector(coord[k], first);
      dx[k] = b.CreateFSub(b.CreateShuffleVector(coord[k], right), c0);
      dy[k] = b.CreateFSub(b.CreateShuffleVector(coord[k], below), c0);
    }
    base_lod = from_gradients(dx, dy);
  }
  // compute_lambda: bias clamped to [-16, 16], then [min_lod, max_lod].
  auto sampler_f = [&](uint64_t off) { return vec(b.CreateLoad(f32, at(smp, off))); };
  llvm::Value* bias = b.CreateFAdd(sampler_f(offsetof(InlineSampler, lod_bias)),
                                   (ii.flags & abi::kImageBias) ? read_f(ii.lod) : fsplat(0.0f));
  bias = select_f(b.CreateFCmpOLT(bias, fsplat(-16.0f)), -16.0f,
                  select_f(b.CreateFCmpOGT(bias, fsplat(16.0f)), 16.0f, bias));
  llvm::Value* lambda = b.CreateFAdd(base_lod, bias);
  llvm::Value* min_lod = sampler_f(offsetof(InlineSampler, min_lod));
  llvm::Value* max_lod = sampler_f(offsetof(InlineSampler, max_lod));
  lambda = b.CreateSelect(b.CreateFCmpOGE(lambda, min_lod), lambda, min_lod);
  lambda = b.CreateSelect(b.CreateFCmpOGT(lambda, max_lod), max_lod, lambda);
  // pick_levels: d = lambda clamped to [0, levels - 1].
  llvm::Value* last = vec(b.CreateSub(levels, b.getInt32(1)));
  llvm::Value* q = b.CreateSIToFP(last, vf32);
  llvm::Value* d = select_f(b.CreateFCmpOLT(lambda, fsplat(0.0f)), 0.0f,
                            b.CreateSelect(b.CreateFCmpOGT(lambda, q), q, lambda));
  // NEAREST: ceil(d + 0.5) - 1 (in [0, levels - 1] here).
  llvm::Value* near_level = b.CreateFPToSI(
      b.CreateFSub(b.CreateUnaryIntrinsic(llvm::Intrinsic::ceil, b.CreateFAdd(d, fsplat(0.5f))), fsplat(1.0f)), vi32);
  near_level = b.CreateBinaryIntrinsic(llvm::Intrinsic::smin, near_level, last);
  // LINEAR: floor(d) and the next level, blended by the quantised fraction.
  llvm::Value* fl = b.CreateUnaryIntrinsic(llvm::Intrinsic::floor, d);
  llvm::Value* lin_level = b.CreateFPToSI(fl, vi32);
  llvm::Value* next = b.CreateAdd(lin_level, splat(1));
  llvm::Value* second = b.CreateSelect(b.CreateICmpSLT(next, vec(levels)), next, last);
  llvm::Value* delta = b.CreateFAdd(b.CreateFMul(b.CreateFSub(d, fl), fsplat(256.0f)), fsplat(0.5f));
  delta = b.CreateFMul(b.CreateUnaryIntrinsic(llvm::Intrinsic::floor, delta), fsplat(1.0f / 256.0f));
  llvm::Value* mip_linear = b.CreateICmpEQ(load8(smp, offsetof(InlineSampler, mipmap)),
                                           b.getInt8(uint8_t(abi::InlineMipmap::kLinear)));
  llvm::Value* blend = b.CreateAnd(b.CreateNot(b.CreateOr(b.CreateFCmpOEQ(delta, fsplat(0.0f)),
                                                          b.CreateICmpEQ(second, lin_level))),
                                   vec(mip_linear));
  llvm::Value* first_level = b.CreateSelect(mip_linear, lin_level, near_level);
  // Each lane's level from the view's table.
  // Each lane's level from the view's table: one scalar load per field when
  // every active lane is on the same level (a quad's lanes share their LOD,
  // neighbouring quads mostly their level), else a gather per field.
  auto level_at = [&](llvm::Value* index) {
    llvm::Value* hi = b.CreateIntMaxReduce(b.CreateSelect(m, index, splat(0)), true);
    llvm::Value* lo = b.CreateIntMinReduce(b.CreateSelect(m, index, splat(uint32_t(abi::kInlineLevels))), true);
    auto* one = llvm::BasicBlock::Create(ctx, "level_uniform", fn);
    auto* many = llvm::BasicBlock::Create(ctx, "level_per_lane", fn);
    auto* done = llvm::BasicBlock::Create(ctx, "level_done", fn);
    b.CreateCondBr(b.CreateICmpEQ(hi, lo), one, many);
    Level u, g;
    b.SetInsertPoint(one);
    llvm::Value* row = b.CreateGEP(i8, at(img, level0), b.CreateMul(hi, b.getInt32(uint32_t(sizeof(InlineLevel)))));
    for (uint32_t k = 0; k < 2; ++k) u.size[k] = vec(b.CreateLoad(i32, at(row, offsetof(InlineLevel, size) + 4 * k)));
    u.pitch = vec(b.CreateLoad(i32, at(row, offsetof(InlineLevel, row_pitch))));
    u.base = vec(b.CreateLoad(ptr, at(row, offsetof(InlineLevel, base))));
    b.CreateBr(done);
    b.SetInsertPoint(many);
    llvm::Value* safe = b.CreateSelect(m, index, splat(0));  // inactive lanes: level 0
    llvm::Value* entry = b.CreateGEP(i8, at(img, level0), b.CreateMul(safe, splat(uint32_t(sizeof(InlineLevel)))));
    auto field = [&](uint64_t off) {
      return b.CreateMaskedGather(vi32, b.CreateGEP(i8, entry, llvm::ConstantInt::get(vi64, off)), llvm::Align(4));
    };
    for (uint32_t k = 0; k < 2; ++k) g.size[k] = field(offsetof(InlineLevel, size) + 4 * k);
    g.pitch = field(offsetof(InlineLevel, row_pitch));
    g.base = b.CreateMaskedGather(vptr, b.CreateGEP(i8, entry, llvm::ConstantInt::get(vi64, offsetof(InlineLevel, base))),
                                  llvm::Align(8));
    b.CreateBr(done);
    b.SetInsertPoint(done);
    auto merge = [&](llvm::Value* x, llvm::Value* y) {
      auto* phi = b.CreatePHI(x->getType(), 2);
      phi->addIncoming(x, one);
      phi->addIncoming(y, many);
      return phi;
    };
    Level L;
    for (uint32_t k = 0; k < 2; ++k) L.size[k] = merge(u.size[k], g.size[k]);
    L.pitch = merge(u.pitch, g.pitch);
    L.base = merge(u.base, g.base);
    for (uint32_t k = 0; k < 2; ++k) L.fsize[k] = b.CreateSIToFP(L.size[k], vf32);  // after the phis
    return L;
  };
  llvm::Value* a[4];
  bilinear(level_at(first_level), a);
  // filter_levels: (1 - delta) a + delta b where the lane blends.
  auto* blend_block = llvm::BasicBlock::Create(ctx, "sample_blend", fn);
  auto* single_mip = llvm::BasicBlock::Create(ctx, "sample_one_mip", fn);
  b.CreateCondBr(any(b.CreateAnd(m, blend)), blend_block, single_mip);
  b.SetInsertPoint(single_mip);
  finish(a);
  b.SetInsertPoint(blend_block);
  llvm::Value* c[4];
  bilinear(level_at(second), c);
  llvm::Value* keep = b.CreateFSub(fsplat(1.0f), delta);
  for (uint32_t j = 0; j < 4; ++j)
    c[j] = b.CreateSelect(blend, b.CreateFAdd(b.CreateFMul(keep, a[j]), b.CreateFMul(delta, c[j])), a[j]);
  finish(c);

  b.SetInsertPoint(slow);
  return true;
}

}  // namespace mosaic::jit
