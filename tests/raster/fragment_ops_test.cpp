// Per-sample operations against reference formulas: depth test with every
// compare op on D16 / X8D24 / D32F, depth bias (constant, slope, clamp), depth
// clamp, depth bounds, stencil ops / masks / faces, blend factors and ops, write
// masks, logic ops and sRGB.
#include <gtest/gtest.h>

#include <cmath>

#include "draw_harness.h"

namespace mosaic::raster::test {
namespace {

// A full-target rectangle (two triangles) at constant depth z.
void add_rect(TestDraw& d, double x0, double y0, double x1, double y1, float z, float r = 1, float g = 0, float b = 0,
              float a = 1, bool ccw = false) {
  size_t base = d.verts.size();
  d.add(x0, y0, z, 1, r, g, b, a);
  d.add(x1, y0, z, 1, r, g, b, a);
  d.add(x0, y1, z, 1, r, g, b, a);
  d.add(x1, y1, z, 1, r, g, b, a);
  std::vector<uint32_t> idx = ccw ? std::vector<uint32_t>{0, 2, 1, 1, 2, 3} : std::vector<uint32_t>{0, 1, 2, 1, 3, 2};
  for (uint32_t i : idx) d.indices.push_back(uint32_t(base) + i);
}

bool ref_compare(CompareOp op, double a, double b) {
  switch (op) {
    case CompareOp::Never: return false;
    case CompareOp::Less: return a < b;
    case CompareOp::Equal: return a == b;
    case CompareOp::LessOrEqual: return a <= b;
    case CompareOp::Greater: return a > b;
    case CompareOp::NotEqual: return a != b;
    case CompareOp::GreaterOrEqual: return a >= b;
    case CompareOp::Always: return true;
  }
  return false;
}

uint32_t depth_raw(FormatId f, const uint8_t* p) {
  uint32_t v = 0;
  std::memcpy(&v, p, f == fmt::D16_UNORM ? 2 : 4);
  return f == fmt::X8_D24_UNORM_PACK32 ? v & 0xffffff : v;
}

TEST(FragmentOps, DepthCompareOpsOnEveryFormat) {
  ThreadPool pool(2);
  for (FormatId df : {fmt::D16_UNORM, fmt::X8_D24_UNORM_PACK32, fmt::D32_SFLOAT}) {
    for (int op = 0; op < 8; ++op) {
      for (float z : {0.25f, 0.5f, 0.75f, 0.5000001f}) {
        TestTarget t(fmt::R8G8B8A8_UNORM, 16, 16, df);
        t.rt.color[0].load = LoadOp::Clear;
        t.rt.clear_depth = 0.5f;
        TestDraw d(16, 16);
        d.state.depth_test = true;
        d.state.depth_write = true;
        d.state.depth_compare = CompareOp(op);
        add_rect(d, 0, 0, 16, 16, z);
        render(pool, t, {&d});
        uint8_t stored[4], frag[4];
        encode_depth(df, 0.5f, stored);
        encode_depth(df, z, frag);
        double sv = df == fmt::D32_SFLOAT ? decode_depth(df, stored) : depth_raw(df, stored);
        double fv = df == fmt::D32_SFLOAT ? decode_depth(df, frag) : depth_raw(df, frag);
        bool pass = ref_compare(CompareOp(op), fv, sv);
        for (uint32_t y = 0; y < 16; y += 5)
          for (uint32_t x = 0; x < 16; x += 5) {
            EXPECT_EQ(t.color->at(x, y)[0], pass ? 255 : 0) << "format " << df << " op " << op << " z " << z;
            EXPECT_EQ(depth_raw(df, t.depth->at(x, y)), depth_raw(df, pass ? frag : stored));
          }
      }
    }
  }
}

TEST(FragmentOps, DepthBiasConstantSlopeAndClamp) {
  ThreadPool pool(1);
  struct C { float constant, slope, clamp; } cases[] = {{1000, 0, 0}, {0, 2, 0}, {1000, 2, 0}, {1000, 2, 0.001f}, {-500, 0, -0.00001f}};
  for (const C& c : cases) {
    for (FormatId df : {fmt::X8_D24_UNORM_PACK32, fmt::D32_SFLOAT}) {
      TestTarget t(fmt::R8G8B8A8_UNORM, 64, 8, df);
      TestDraw d(64, 8);
      d.state.depth_test = true;
      d.state.depth_write = true;
      d.state.depth_compare = CompareOp::Always;
      d.state.depth_bias_enable = true;
      d.state.depth_bias_constant = c.constant;
      d.state.depth_bias_slope = c.slope;
      d.state.depth_bias_clamp = c.clamp;
      // Depth 0.25 at x = 0 to 0.75 at x = 64: dz/dx = 1/128 per pixel.
      d.add(0, 0, 0.25f, 1);
      d.add(64, 0, 0.75f, 1);
      d.add(0, 64, 0.25f, 1);
      render(pool, t, {&d});
      double r = df == fmt::D32_SFLOAT ? std::ldexp(1.0, -1 - 23) : std::ldexp(1.0, -24);  // e of 0.75 is -1
      double bias = c.slope * (1.0 / 128) + r * c.constant;
      if (c.clamp > 0) bias = std::min(bias, double(c.clamp));
      if (c.clamp < 0) bias = std::max(bias, double(c.clamp));
      for (uint32_t x = 0; x < 60; x += 7) {
        double want = 0.25 + (x + 0.5) / 128.0 + bias;
        double got = decode_depth(df, t.depth->at(x, 2));
        EXPECT_NEAR(got, want, 1.5e-7) << "constant " << c.constant << " slope " << c.slope << " clamp " << c.clamp;
      }
    }
  }
}

TEST(FragmentOps, DepthClampKeepsWhatClippingWouldDrop) {
  ThreadPool pool(1);
  for (bool clamp : {false, true}) {
    TestTarget t(fmt::R8G8B8A8_UNORM, 16, 16, fmt::D32_SFLOAT);
    t.rt.clear_depth = 1.0f;
    TestDraw d(16, 16);
    d.state.depth_clamp = clamp;
    d.state.depth_clip = !clamp;
    d.state.depth_test = true;
    d.state.depth_write = true;
    d.state.depth_compare = CompareOp::LessOrEqual;
    d.state.viewports[0].max_depth = 0.9f;
    add_rect(d, 0, 0, 16, 16, 1.5f);  // beyond the far plane
    render(pool, t, {&d});
    EXPECT_EQ(t.color->at(8, 8)[0], clamp ? 255 : 0);
    EXPECT_EQ(decode_depth(fmt::D32_SFLOAT, t.depth->at(8, 8)), clamp ? 0.9f : 1.0f);
  }
}

TEST(FragmentOps, DepthBoundsTest) {
  ThreadPool pool(1);
  TestTarget t(fmt::R8G8B8A8_UNORM, 16, 16, fmt::D32_SFLOAT);
  t.rt.color[0].load = LoadOp::Clear;
  t.rt.clear_depth = 0.5f;
  for (float lo : {0.4f, 0.6f}) {
    TestDraw d(16, 16);
    d.state.depth_bounds_test = true;
    d.state.min_depth_bounds = lo;
    d.state.max_depth_bounds = 0.7f;
    add_rect(d, 0, 0, 16, 16, 0.1f);
    render(pool, t, {&d});
    EXPECT_EQ(t.color->at(3, 3)[0], lo < 0.5f ? 255 : 0);
  }
}

uint8_t ref_stencil_op(StencilOp op, uint8_t s, uint8_t ref) {
  switch (op) {
    case StencilOp::Keep: return s;
    case StencilOp::Zero: return 0;
    case StencilOp::Replace: return ref;
    case StencilOp::IncrementClamp: return uint8_t(std::min(255, s + 1));
    case StencilOp::DecrementClamp: return uint8_t(std::max(0, s - 1));
    case StencilOp::Invert: return uint8_t(255 - s);
    case StencilOp::IncrementWrap: return uint8_t((s + 1) % 256);
    case StencilOp::DecrementWrap: return uint8_t((s + 255) % 256);
  }
  return s;
}

TEST(FragmentOps, StencilOpsMasksAndFaces) {
  ThreadPool pool(2);
  for (int op = 0; op < 8; ++op)
    for (uint32_t initial : {0u, 5u, 255u})
      for (int path = 0; path < 3; ++path)  // 0 stencil fail, 1 depth fail, 2 pass
        for (bool back : {false, true}) {
          TestTarget t(fmt::R8G8B8A8_UNORM, 8, 8, fmt::D16_UNORM, true);
          t.rt.color[0].load = LoadOp::Clear;
          t.rt.clear_stencil = initial;
          t.rt.clear_depth = 0.5f;
          TestDraw d(8, 8);
          d.state.stencil_test = true;
          d.state.depth_test = true;
          d.state.depth_compare = path == 1 ? CompareOp::Greater : CompareOp::Less;
          StencilFace f;
          f.fail = f.pass = f.depth_fail = StencilOp::Keep;
          (path == 0 ? f.fail : path == 1 ? f.depth_fail : f.pass) = StencilOp(op);
          f.compare = path == 0 ? CompareOp::Never : CompareOp::Always;
          f.reference = 0x1c3;  // only the low 8 bits count
          f.write_mask = 0x7e;
          f.compare_mask = 0xff;
          StencilFace other;
          other.fail = other.pass = other.depth_fail = StencilOp::Zero;
          (back ? d.state.back : d.state.front) = f;
          (back ? d.state.front : d.state.back) = other;
          add_rect(d, 0, 0, 8, 8, 0.25f, 1, 0, 0, 1, /*ccw=*/!back);
          render(pool, t, {&d});
          uint8_t want = ref_stencil_op(StencilOp(op), uint8_t(initial), 0xc3);
          want = uint8_t((initial & ~0x7eu) | (want & 0x7eu));
          EXPECT_EQ(*t.stencil->at(4, 4), want) << "op " << op << " initial " << initial << " path " << path << " back " << back;
          EXPECT_EQ(t.color->at(4, 4)[0], path == 2 ? 255 : 0);
        }
}

TEST(FragmentOps, StencilCompareWithMasks) {
  ThreadPool pool(1);
  for (int op = 0; op < 8; ++op) {
    TestTarget t(fmt::R8G8B8A8_UNORM, 8, 8, 0, true);
    t.rt.color[0].load = LoadOp::Clear;
    t.rt.clear_stencil = 0x35;
    TestDraw d(8, 8);
    d.state.stencil_test = true;
    d.state.front.compare = d.state.back.compare = CompareOp(op);
    d.state.front.reference = d.state.back.reference = 0x93;
    d.state.front.compare_mask = d.state.back.compare_mask = 0x0f;
    add_rect(d, 0, 0, 8, 8, 0.5f);
    render(pool, t, {&d});
    EXPECT_EQ(t.color->at(1, 1)[0], ref_compare(CompareOp(op), 0x3, 0x5) ? 255 : 0) << op;
  }
}

float ref_factor(BlendFactor f, int c, const float* s, const float* d, const float* k) {
  switch (f) {
    case BlendFactor::Zero: return 0;
    case BlendFactor::One: return 1;
    case BlendFactor::SrcColor: return s[c];
    case BlendFactor::OneMinusSrcColor: return 1 - s[c];
    case BlendFactor::DstColor: return d[c];
    case BlendFactor::OneMinusDstColor: return 1 - d[c];
    case BlendFactor::SrcAlpha: return s[3];
    case BlendFactor::OneMinusSrcAlpha: return 1 - s[3];
    case BlendFactor::DstAlpha: return d[3];
    case BlendFactor::OneMinusDstAlpha: return 1 - d[3];
    case BlendFactor::ConstantColor: return k[c];
    case BlendFactor::OneMinusConstantColor: return 1 - k[c];
    case BlendFactor::ConstantAlpha: return k[3];
    case BlendFactor::OneMinusConstantAlpha: return 1 - k[3];
    case BlendFactor::SrcAlphaSaturate: return c == 3 ? 1 : std::min(s[3], 1 - d[3]);
    default: return 0;
  }
}

TEST(FragmentOps, BlendFactorsAndOps) {
  ThreadPool pool(1);
  const float src[4] = {0.8f, 0.3f, 0.55f, 0.35f}, dst[4] = {0.2f, 0.9f, 0.45f, 0.6f}, k[4] = {0.1f, 0.7f, 0.25f, 0.4f};
  int checked = 0;
  for (FormatId cf : {fmt::R32G32B32A32_SFLOAT, fmt::R8G8B8A8_UNORM})
    for (int sf = 0; sf <= 14; ++sf)
      for (int df = 0; df <= 14; ++df)
        for (int op = 0; op < 5; ++op) {
          if (op > 0 && (sf % 4 != 1 || df % 3 != 0)) continue;  // every op, on a subset of factor pairs
          TestTarget t(cf, 4, 4);
          t.rt.color[0].load = LoadOp::Clear;
          for (int c = 0; c < 4; ++c) t.rt.color[0].clear.f[c] = dst[c];
          TestDraw d(4, 4);
          d.state.blend[0] = BlendAttachment{true, BlendFactor(sf), BlendFactor(df), BlendOp(op), BlendFactor(df),
                                             BlendFactor(sf), BlendOp(op), 0xf};
          std::memcpy(d.state.blend_constants, k, 16);
          add_rect(d, 0, 0, 4, 4, 0.5f, src[0], src[1], src[2], src[3]);
          render(pool, t, {&d});
          // Reference: the destination as stored, then the spec's formula in float.
          TexelValue dv;
          {
            uint8_t block[16];
            TexelValue cv;
            std::memcpy(cv.f, dst, 16);
            encode_texel(*format_info(cf), cv, block);
            decode_texel(*format_info(cf), block, &dv);
          }
          TexelValue r;
          for (int c = 0; c < 4; ++c) {
            BlendFactor fs = c < 3 ? BlendFactor(sf) : BlendFactor(df), fd = c < 3 ? BlendFactor(df) : BlendFactor(sf);
            float a = src[c] * ref_factor(fs, c, src, dv.f, k), b = dv.f[c] * ref_factor(fd, c, src, dv.f, k);
            switch (BlendOp(op)) {
              case BlendOp::Add: r.f[c] = a + b; break;
              case BlendOp::Subtract: r.f[c] = a - b; break;
              case BlendOp::ReverseSubtract: r.f[c] = b - a; break;
              case BlendOp::Min: r.f[c] = std::min(src[c], dv.f[c]); break;
              case BlendOp::Max: r.f[c] = std::max(src[c], dv.f[c]); break;
            }
          }
          uint8_t want[16];
          encode_texel(*format_info(cf), r, want);
          ASSERT_EQ(std::memcmp(t.color->at(2, 2), want, format_info(cf)->block_bytes), 0)
              << "format " << cf << " src " << sf << " dst " << df << " op " << op;
          ++checked;
        }
  EXPECT_GT(checked, 450);
}

TEST(FragmentOps, WriteMaskKeepsMaskedChannelBits) {
  ThreadPool pool(1);
  for (FormatId cf : {fmt::R8G8B8A8_UNORM, fmt::A2B10G10R10_UNORM_PACK32, fmt::R16G16B16A16_SFLOAT, fmt::B5G6R5_UNORM_PACK16})
    for (uint8_t mask = 0; mask < 16; ++mask) {
      TestTarget t(cf, 4, 4);
      std::mt19937 rng(mask);
      t.color->randomize(rng);
      std::vector<uint8_t> before(t.color->at(1, 1), t.color->at(1, 1) + t.color->f->block_bytes);
      TestDraw d(4, 4);
      d.state.blend[0].write_mask = mask;
      add_rect(d, 0, 0, 4, 4, 0.5f, 0.25f, 0.5f, 0.75f, 1.0f);
      render(pool, t, {&d});
      TexelValue old_v, new_v, src;
      decode_texel(*t.color->f, before.data(), &old_v);
      decode_texel(*t.color->f, t.color->at(1, 1), &new_v);
      src.f[0] = 0.25f; src.f[1] = 0.5f; src.f[2] = 0.75f; src.f[3] = 1.0f;
      uint8_t sb[16];
      encode_texel(*t.color->f, src, sb);
      TexelValue sv;
      decode_texel(*t.color->f, sb, &sv);
      for (int c = 0; c < 4; ++c) {
        bool has = false;
        for (int i = 0; i < t.color->f->component_count; ++i) has |= int(t.color->f->components[i].channel) == c;
        if (!has) continue;
        uint32_t want = (mask >> c) & 1 ? sv.u[c] : old_v.u[c];
        EXPECT_EQ(new_v.u[c], want) << "format " << cf << " mask " << int(mask) << " channel " << c;
      }
    }
}

TEST(FragmentOps, LogicOpsOnIntegerAndNormalizedFormats) {
  ThreadPool pool(1);
  for (FormatId cf : {fmt::R8G8B8A8_UINT, fmt::R8G8B8A8_UNORM, fmt::R32_SFLOAT}) {
    for (int op = 0; op < 16; ++op) {
      TestTarget t(cf, 4, 4);
      t.rt.color[0].load = LoadOp::Clear;
      const uint8_t d8[4] = {0x5a, 0x0f, 0xf0, 0x33};
      TexelValue cv;
      if (cf == fmt::R8G8B8A8_UINT) for (int c = 0; c < 4; ++c) cv.u[c] = d8[c];
      else for (int c = 0; c < 4; ++c) cv.f[c] = d8[c] / 255.0f;
      t.rt.color[0].clear = cv;
      TestDraw d(4, 4);
      d.state.logic_op_enable = true;
      d.state.logic_op = LogicOp(op);
      d.fs.kind = TestStage::kConstant;
      const uint8_t s8[4] = {0xc3, 0xff, 0x00, 0x96};
      for (int c = 0; c < 4; ++c) d.fs.color[c] = cf == fmt::R8G8B8A8_UINT ? s8[c] : fbits(s8[c] / 255.0f);
      add_rect(d, 0, 0, 4, 4, 0.5f);
      render(pool, t, {&d});
      if (cf == fmt::R32_SFLOAT) {  // not applied to float formats: the source is written
        EXPECT_EQ(t.f32(1, 1), s8[0] / 255.0f);
        continue;
      }
      for (int c = 0; c < 4; ++c) {
        uint8_t s = s8[c], ds = d8[c], want = 0;
        switch (LogicOp(op)) {
          case LogicOp::Clear: want = 0; break;
          case LogicOp::And: want = s & ds; break;
          case LogicOp::AndReverse: want = s & ~ds; break;
          case LogicOp::Copy: want = s; break;
          case LogicOp::AndInverted: want = ~s & ds; break;
          case LogicOp::NoOp: want = ds; break;
          case LogicOp::Xor: want = s ^ ds; break;
          case LogicOp::Or: want = s | ds; break;
          case LogicOp::Nor: want = ~(s | ds); break;
          case LogicOp::Equivalent: want = ~(s ^ ds); break;
          case LogicOp::Invert: want = ~ds; break;
          case LogicOp::OrReverse: want = s | ~ds; break;
          case LogicOp::CopyInverted: want = ~s; break;
          case LogicOp::OrInverted: want = ~s | ds; break;
          case LogicOp::Nand: want = ~(s & ds); break;
          case LogicOp::Set: want = 0xff; break;
        }
        EXPECT_EQ(t.color->at(1, 1)[c], want) << "format " << cf << " op " << op << " c " << c;
      }
    }
  }
}

TEST(FragmentOps, SrgbTargetsBlendInLinearSpace) {
  ThreadPool pool(1);
  TestTarget t(fmt::R8G8B8A8_SRGB, 4, 4);
  t.rt.color[0].load = LoadOp::Clear;
  t.rt.color[0].clear.f[0] = 0.5f;
  t.rt.color[0].clear.f[3] = 1.0f;
  TestDraw d(4, 4);
  d.state.blend[0] = BlendAttachment{true, BlendFactor::One, BlendFactor::One, BlendOp::Add, BlendFactor::One,
                                     BlendFactor::Zero, BlendOp::Add, 0xf};
  add_rect(d, 0, 0, 4, 4, 0.5f, 0.25f, 0, 0, 1);
  render(pool, t, {&d});
  uint8_t block[4];
  TexelValue stored;
  TexelValue c0;
  c0.f[0] = 0.5f; c0.f[1] = 0; c0.f[2] = 0; c0.f[3] = 1;
  encode_texel(*t.color->f, c0, block);
  decode_texel(*t.color->f, block, &stored);
  TexelValue want;
  want.f[0] = stored.f[0] + 0.25f; want.f[1] = 0; want.f[2] = 0; want.f[3] = 1;
  encode_texel(*t.color->f, want, block);
  EXPECT_EQ(t.color->at(2, 2)[0], block[0]);
}

}  // namespace
}  // namespace mosaic::raster::test
