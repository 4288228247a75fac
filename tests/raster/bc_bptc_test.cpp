// BC6H and BC7 (raster/bc_decode_bptc.cpp) against a reference written here
// in another style: the block as a string of bits read front to back, the
// spec's partitions as digit strings, BC6H's header layouts as the spec's
// field lists ("rw[0:9]": bits 0..9 of endpoint w's red). Random blocks in
// every mode, so every field of every mode takes many values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include "raster/bc_decode.h"
#include "raster/format_ids.h"

using namespace mosaic::raster;

namespace {

const char* const kPart2[64] = {
    "0011001100110011", "0001000100010001", "0111011101110111", "0001001100110111",
    "0000000100010011", "0011011101111111", "0001001101111111", "0000000100110111",
    "0000000000010011", "0011011111111111", "0000000101111111", "0000000000010111",
    "0001011111111111", "0000000011111111", "0000111111111111", "0000000000001111",
    "0000100011101111", "0111000100000000", "0000000010001110", "0111001100010000",
    "0011000100000000", "0000100011001110", "0000000010001100", "0111001100110001",
    "0011000100010000", "0000100010001100", "0110011001100110", "0011011001101100",
    "0001011111101000", "0000111111110000", "0111000110001110", "0011100110011100",
    "0101010101010101", "0000111100001111", "0101101001011010", "0011001111001100",
    "0011110000111100", "0101010110101010", "0110100101101001", "0101101010100101",
    "0111001111001110", "0001001111001000", "0011001001001100", "0011101111011100",
    "0110100110010110", "0011110011000011", "0110011010011001", "0000011001100000",
    "0100111001000000", "0010011100100000", "0000001001110010", "0000010011100100",
    "0110110010010011", "0011011011001001", "0110001110011100", "0011100111000110",
    "0110110011001001", "0110001100111001", "0111111010000001", "0001100011100111",
    "0000111100110011", "0011001111110000", "0010001011101110", "0100010001110111",
};
const char* const kPart3[64] = {
    "0011001102212222", "0001001122112221", "0000200122112211", "0222002200110111",
    "0000000011221122", "0011001100220022", "0022002211111111", "0011001122112211",
    "0000000011112222", "0000111111112222", "0000111122222222", "0012001200120012",
    "0112011201120112", "0122012201220122", "0011011211221222", "0011200122002220",
    "0001001101121122", "0111001120012200", "0000112211221122", "0022002200221111",
    "0111011102220222", "0001000122212221", "0000001101220122", "0000110022102210",
    "0122012200110000", "0012001211222222", "0110122112210110", "0000011012211221",
    "0022110211020022", "0110011020022222", "0011012201220011", "0000200022112221",
    "0000000211221222", "0222002200120011", "0011001200220222", "0120012001200120",
    "0000111122220000", "0120120120120120", "0120201212010120", "0011220011220011",
    "0011112222000011", "0101010122222222", "0000000021212121", "0022112200221122",
    "0022001100220011", "0220122102201221", "0101222222220101", "0000212121212121",
    "0101010101012222", "0222011102220111", "0002111200021112", "0000211221122112",
    "0222011101110222", "0002111211120002", "0110011001102222", "0000000021122112",
    "0110011022222222", "0022001100110022", "0022112211220022", "0000000000002112",
    "0002000100020001", "0222122202221222", "0101222222222222", "0111201122012220",
};
const int kAnchor2[64] = {15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 2, 8, 2, 2, 8,
                          8, 15, 2, 8, 2, 2, 8, 8, 2, 2, 15, 15, 6, 8, 2, 8, 15, 15, 2, 8, 2, 2, 2, 15, 15,
                          6, 6, 2, 6, 8, 15, 15, 2, 2, 15, 15, 15, 15, 15, 2, 2, 15};
const int kAnchor3a[64] = {3, 3, 15, 15, 8, 3, 15, 15, 8, 8, 6, 6, 6, 5, 3, 3, 3, 3, 8, 15, 3, 3,
                           6, 10, 5, 8, 8, 6, 8, 5, 15, 15, 8, 15, 3, 5, 6, 10, 8, 15, 15, 3, 15, 5,
                           15, 15, 15, 15, 3, 15, 5, 5, 5, 8, 5, 10, 5, 10, 8, 13, 15, 12, 3, 3};
const int kAnchor3b[64] = {15, 8, 8, 3, 15, 15, 3, 8, 15, 15, 15, 15, 15, 15, 15, 8, 15, 8, 15, 3, 15, 8,
                           15, 8, 3, 15, 6, 10, 15, 15, 10, 8, 15, 3, 15, 10, 10, 8, 9, 10, 6, 15, 8, 15,
                           3, 6, 6, 8, 15, 3, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 3, 15, 15, 8};

// The block's bits, consumed front to back (bit 0 = byte 0's lowest).
struct Cursor {
  std::string bits;
  size_t at = 0;
  explicit Cursor(const uint8_t* b) {
    for (int i = 0; i < 128; ++i) bits += ((b[i / 8] >> (i % 8)) & 1) ? '1' : '0';
  }
  int take(int n) {  // first bit read is the least significant
    int v = 0;
    for (int i = 0; i < n; ++i) v |= (bits[at++] == '1' ? 1 : 0) << i;
    return v;
  }
};

int subset(int subsets, int partition, int t) {
  if (subsets == 1) return 0;
  return (subsets == 2 ? kPart2 : kPart3)[partition][t] - '0';
}
bool anchor(int subsets, int partition, int t) {
  return t == 0 || (subsets == 2 && t == kAnchor2[partition]) ||
         (subsets == 3 && (t == kAnchor3a[partition] || t == kAnchor3b[partition]));
}
// Weights (spec): round(64 * i / (2^bits - 1)) as the spec tabulates them.
int weight(int bits, int i) {
  static const int w2[] = {0, 21, 43, 64}, w3[] = {0, 9, 18, 27, 37, 46, 55, 64},
                   w4[] = {0, 4, 9, 13, 17, 21, 26, 30, 34, 38, 43, 47, 51, 55, 60, 64};
  return bits == 2 ? w2[i] : bits == 3 ? w3[i] : w4[i];
}

// ---- BC7 reference: all 16 texels of a block ----------------------------------

struct Texels7 {
  int rgba[16][4];
};
Texels7 ref_bc7(const uint8_t* block) {
  Texels7 out{};
  Cursor c(block);
  int mode = 0;
  while (mode < 8 && c.take(1) == 0) ++mode;
  if (mode == 8) return out;
  // NS PB RB ISB CB AB EPB SPB IB IB2 (spec table "BC7 modes").
  const int table[8][10] = {{3, 4, 0, 0, 4, 0, 1, 0, 3, 0}, {2, 6, 0, 0, 6, 0, 0, 1, 3, 0},
                            {3, 6, 0, 0, 5, 0, 0, 0, 2, 0}, {2, 6, 0, 0, 7, 0, 1, 0, 2, 0},
                            {1, 0, 2, 1, 5, 6, 0, 0, 2, 3}, {1, 0, 2, 0, 7, 8, 0, 0, 2, 2},
                            {1, 0, 0, 0, 7, 7, 1, 0, 4, 0}, {2, 6, 0, 0, 5, 5, 1, 0, 2, 0}};
  const int* m = table[mode];
  const int ns = m[0], partition = c.take(m[1]), rotation = c.take(m[2]), isb = c.take(m[3]);
  int ep[6][4] = {};
  int prec[4] = {m[4], m[4], m[4], m[5]};
  for (int ch = 0; ch < 4; ++ch)
    for (int e = 0; e < 2 * ns; ++e) ep[e][ch] = c.take(prec[ch]);
  if (m[6]) {
    for (int e = 0; e < 2 * ns; ++e) {
      int p = c.take(1);
      for (int ch = 0; ch < 4; ++ch) ep[e][ch] = ep[e][ch] * 2 + p;
    }
  } else if (m[7]) {
    for (int s = 0; s < ns; ++s) {
      int p = c.take(1);
      for (int ch = 0; ch < 4; ++ch) ep[2 * s][ch] = ep[2 * s][ch] * 2 + p, ep[2 * s + 1][ch] = ep[2 * s + 1][ch] * 2 + p;
    }
  }
  const int pbit = (m[6] || m[7]) ? 1 : 0;
  for (int e = 0; e < 2 * ns; ++e)
    for (int ch = 0; ch < 4; ++ch) {
      const int n = prec[ch] == 0 ? 0 : prec[ch] + pbit;
      if (n == 0) ep[e][ch] = 255;
      else ep[e][ch] = (ep[e][ch] << (8 - n)) | (ep[e][ch] >> (2 * n - 8));  // replicate the top bits
    }
  int idx1[16], idx2[16] = {};
  for (int t = 0; t < 16; ++t) idx1[t] = c.take(m[8] - (anchor(ns, partition, t) ? 1 : 0));
  if (m[9])
    for (int t = 0; t < 16; ++t) idx2[t] = c.take(m[9] - (t == 0 ? 1 : 0));
  EXPECT_EQ(c.at, 128u) << "mode " << mode << " does not fill the block";
  for (int t = 0; t < 16; ++t) {
    const int s = subset(ns, partition, t);
    int cw, aw;
    if (!m[9]) cw = aw = weight(m[8], idx1[t]);
    else if (isb) cw = weight(m[9], idx2[t]), aw = weight(m[8], idx1[t]);
    else cw = weight(m[8], idx1[t]), aw = weight(m[9], idx2[t]);
    for (int ch = 0; ch < 4; ++ch) {
      const int w = ch < 3 ? cw : aw;
      out.rgba[t][ch] = (ep[2 * s][ch] * (64 - w) + ep[2 * s + 1][ch] * w + 32) / 64;
    }
    if (rotation) std::swap(out.rgba[t][3], out.rgba[t][rotation - 1]);
  }
  return out;
}

// ---- BC6H reference -----------------------------------------------------------

const char* const kLayouts[14] = {
    "m[0:1] gy[4] by[4] bz[4] rw[0:9] gw[0:9] bw[0:9] rx[0:4] gz[4] gy[0:3] gx[0:4] bz[0] gz[0:3] bx[0:4] bz[1] by[0:3] ry[0:4] bz[2] rz[0:4] bz[3] d[0:4]",
    "m[0:1] gy[5] gz[4:5] rw[0:6] bz[0:1] by[4] gw[0:6] by[5] bz[2] gy[4] bw[0:6] bz[3] bz[5:4] rx[0:5] gy[0:3] gx[0:5] gz[0:3] bx[0:5] by[0:3] ry[0:5] rz[0:5] d[0:4]",
    "m[0:4] rw[0:9] gw[0:9] bw[0:9] rx[0:4] rw[10] gy[0:3] gx[0:3] gw[10] bz[0] gz[0:3] bx[0:3] bw[10] bz[1] by[0:3] ry[0:4] bz[2] rz[0:4] bz[3] d[0:4]",
    "m[0:4] rw[0:9] gw[0:9] bw[0:9] rx[0:3] rw[10] gz[4] gy[0:3] gx[0:4] gw[10] gz[0:3] bx[0:3] bw[10] bz[1] by[0:3] ry[0:3] bz[0] bz[2] rz[0:3] gy[4] bz[3] d[0:4]",
    "m[0:4] rw[0:9] gw[0:9] bw[0:9] rx[0:3] rw[10] by[4] gy[0:3] gx[0:3] gw[10] bz[0] gz[0:3] bx[0:4] bw[10] by[0:3] ry[0:3] bz[1:2] rz[0:3] bz[4:3] d[0:4]",
    "m[0:4] rw[0:8] by[4] gw[0:8] gy[4] bw[0:8] bz[4] rx[0:4] gz[4] gy[0:3] gx[0:4] bz[0] gz[0:3] bx[0:4] bz[1] by[0:3] ry[0:4] bz[2] rz[0:4] bz[3] d[0:4]",
    "m[0:4] rw[0:7] gz[4] by[4] gw[0:7] bz[2] gy[4] bw[0:7] bz[3:4] rx[0:5] gy[0:3] gx[0:4] bz[0] gz[0:3] bx[0:4] bz[1] by[0:3] ry[0:5] rz[0:5] d[0:4]",
    "m[0:4] rw[0:7] bz[0] by[4] gw[0:7] gy[5:4] bw[0:7] gz[5] bz[4] rx[0:4] gz[4] gy[0:3] gx[0:5] gz[0:3] bx[0:4] bz[1] by[0:3] ry[0:4] bz[2] rz[0:4] bz[3] d[0:4]",
    "m[0:4] rw[0:7] bz[1] by[4] gw[0:7] by[5] gy[4] bw[0:7] bz[5:4] rx[0:4] gz[4] gy[0:3] gx[0:4] bz[0] gz[0:3] bx[0:5] by[0:3] ry[0:4] bz[2] rz[0:4] bz[3] d[0:4]",
    "m[0:4] rw[0:5] gz[4] bz[0:1] by[4] gw[0:5] gy[5] by[5] bz[2] gy[4] bw[0:5] gz[5] bz[3] bz[5:4] rx[0:5] gy[0:3] gx[0:5] gz[0:3] bx[0:5] by[0:3] ry[0:5] rz[0:5] d[0:4]",
    "m[0:4] rw[0:9] gw[0:9] bw[0:9] rx[0:9] gx[0:9] bx[0:9]",
    "m[0:4] rw[0:9] gw[0:9] bw[0:9] rx[0:8] rw[10] gx[0:8] gw[10] bx[0:8] bw[10]",
    "m[0:4] rw[0:9] gw[0:9] bw[0:9] rx[0:7] rw[11:10] gx[0:7] gw[11:10] bx[0:7] bw[11:10]",
    "m[0:4] rw[0:9] gw[0:9] bw[0:9] rx[0:3] rw[15:10] gx[0:3] gw[15:10] bx[0:3] bw[15:10]",
};
// Mode value, subsets, transformed, index bits, precision of w and of x/y/z per channel.
const int kModes[14][8] = {{0x00, 2, 1, 3, 10, 5, 5, 5}, {0x01, 2, 1, 3, 7, 6, 6, 6},  {0x02, 2, 1, 3, 11, 5, 4, 4},
                           {0x06, 2, 1, 3, 11, 4, 5, 4}, {0x0a, 2, 1, 3, 11, 4, 4, 5}, {0x0e, 2, 1, 3, 9, 5, 5, 5},
                           {0x12, 2, 1, 3, 8, 6, 5, 5},  {0x16, 2, 1, 3, 8, 5, 6, 5},  {0x1a, 2, 1, 3, 8, 5, 5, 6},
                           {0x1e, 2, 0, 3, 6, 6, 6, 6},  {0x03, 1, 0, 4, 10, 10, 10, 10}, {0x07, 1, 1, 4, 11, 9, 9, 9},
                           {0x0b, 1, 1, 4, 12, 8, 8, 8}, {0x0f, 1, 1, 4, 16, 4, 4, 4}};

int64_t sext(int64_t v, int bits) { return (v & (int64_t(1) << (bits - 1))) ? v - (int64_t(1) << bits) : v; }

// The value of texel t's components; false for a reserved mode.
bool ref_bc6h(const uint8_t* block, bool sgn, int t, double out[3]) {
  Cursor c(block);
  int value = c.bits[0] == '0' && c.bits[1] == '0' ? 0 : c.bits[0] == '1' && c.bits[1] == '0' ? 1 : -1;
  if (value < 0) {
    Cursor c5(block);
    value = c5.take(5);
  }
  int mode = -1;
  for (int i = 0; i < 14; ++i)
    if (kModes[i][0] == value) mode = i;
  if (mode < 0) return false;
  const int* m = kModes[mode];
  // Fields: e[endpoint][channel], endpoint w x y z = 0 1 2 3.
  int64_t e[4][3] = {};
  int64_t shape = 0;
  std::string layout = kLayouts[mode];
  size_t pos = 0;
  while (pos < layout.size()) {
    size_t end = layout.find(' ', pos);
    if (end == std::string::npos) end = layout.size();
    const std::string tok = layout.substr(pos, end - pos);
    pos = end + 1;
    const std::string name = tok.substr(0, tok.find('['));
    int lo, hi;
    if (std::sscanf(tok.c_str() + name.size(), "[%d:%d]", &lo, &hi) != 2) hi = lo = std::atoi(tok.c_str() + name.size() + 1);
    for (int b = lo;; b += hi >= lo ? 1 : -1) {
      const int64_t bit = c.take(1);
      if (name == "d") shape |= bit << b;
      else if (name != "m") e[std::string("wxyz").find(name[1])][std::string("rgb").find(name[0])] |= bit << b;
      if (b == hi) break;
    }
  }
  const int ns = m[1], ib = m[3], wb = m[4];
  for (int k = 0; k < 2 * ns; ++k)
    for (int ch = 0; ch < 3; ++ch) {
      const int bits = k == 0 ? wb : m[5 + ch];
      if (k == 0 ? sgn : (sgn || m[2])) e[k][ch] = sext(e[k][ch], bits);
      if (k > 0 && m[2]) {
        e[k][ch] = (e[0][ch] + e[k][ch]) & ((int64_t(1) << wb) - 1);
        if (sgn) e[k][ch] = sext(e[k][ch], wb);
      }
    }
  // Indices after the header; anchors have one bit less.
  int index = 0;
  for (int i = 0; i <= t; ++i) {
    const int v = c.take(ib - (anchor(ns, int(shape), i) ? 1 : 0));
    if (i == t) index = v;
  }
  const int s = subset(ns, int(shape), t), w = weight(ib, index);
  for (int ch = 0; ch < 3; ++ch) {
    int64_t q[2];
    for (int k = 0; k < 2; ++k) {
      int64_t v = e[2 * s + k][ch];
      if (!sgn) {
        q[k] = wb >= 15 ? v : v == 0 ? 0 : v == (int64_t(1) << wb) - 1 ? 0xFFFF : ((v << 16) + 0x8000) >> wb;
      } else {
        const int64_t a = v < 0 ? -v : v;
        int64_t r = wb >= 16 ? a : a == 0 ? 0 : a >= (int64_t(1) << (wb - 1)) - 1 ? 0x7FFF : ((a << 15) + 0x4000) >> (wb - 1);
        q[k] = v < 0 ? -r : r;
      }
    }
    const int64_t v = (q[0] * (64 - w) + q[1] * w + 32) >> 6;
    // Final scaling to half-float bits, then the half's value.
    int64_t hbits;
    if (!sgn) hbits = (v * 31) >> 6;
    else hbits = v < 0 ? (0x8000 | ((-v * 31) >> 5)) : (v * 31) >> 5;
    const int exp = int((hbits >> 10) & 31), man = int(hbits & 1023);
    double mag = exp == 0 ? std::ldexp(man, -24) : std::ldexp(1024 + man, exp - 25);
    out[ch] = (hbits & 0x8000) ? -mag : mag;
  }
  return true;
}

TEST(BptcDecode, Bc7EveryModeMatchesTheReference) {
  std::mt19937 rng(5);
  for (int mode = 0; mode < 8; ++mode) {
    for (int n = 0; n < 300; ++n) {
      uint8_t block[16];
      for (uint8_t& b : block) b = uint8_t(rng());
      block[0] = uint8_t((block[0] & ~((2u << mode) - 1u)) | (1u << mode));
      const Texels7 want = ref_bc7(block);
      for (uint32_t t = 0; t < 16; ++t) {
        uint8_t got[4];
        decode_bc7_texel(block, t, got);
        for (int ch = 0; ch < 4; ++ch)
          ASSERT_EQ(int(got[ch]), want.rgba[t][ch]) << "mode " << mode << " block " << n << " texel " << t << " c" << ch;
      }
    }
  }
  // Reserved (no mode bit in byte 0): transparent black.
  uint8_t reserved[16] = {0, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  TexelValue v;
  ASSERT_TRUE(decode_bc_texel(*format_info(fmt::BC7_UNORM_BLOCK), reserved, 1, 2, &v));
  for (int ch = 0; ch < 4; ++ch) EXPECT_EQ(v.f[ch], 0.0f);
}

TEST(BptcDecode, Bc7ThroughTheFormat) {
  // Mode 6 with endpoint 0 = (0, 0, 0, 0) and endpoint 1 all ones: texel t's
  // index is t, so its value is weight(4, t) / 64 of the way, 8-bit rounded.
  std::string bits = "0000001";  // mode 6
  auto put = [&](uint32_t v, int n) {
    for (int i = 0; i < n; ++i) bits += ((v >> i) & 1) ? '1' : '0';
  };
  for (int ch = 0; ch < 4; ++ch) {
    put(0, 7);
    put(127, 7);
  }
  put(0, 1);  // P-bits
  put(1, 1);
  for (uint32_t t = 0; t < 16; ++t) put(t, t == 0 ? 3 : 4);
  ASSERT_EQ(bits.size(), 128u);
  uint8_t block[16] = {};
  for (int i = 0; i < 128; ++i)
    if (bits[size_t(i)] == '1') block[i / 8] |= uint8_t(1 << (i % 8));
  for (uint32_t t = 0; t < 16; ++t) {
    TexelValue v;
    ASSERT_TRUE(decode_bc_texel(*format_info(fmt::BC7_UNORM_BLOCK), block, t % 4, t / 4, &v));
    const int code = (255 * weight(4, int(t)) + 32) / 64;
    for (int ch = 0; ch < 4; ++ch) EXPECT_EQ(v.f[ch], float(code) / 255.0f) << "texel " << t;
  }
}

TEST(BptcDecode, Bc6hEveryModeMatchesTheReference) {
  std::mt19937 rng(9);
  for (bool sgn : {false, true}) {
    const FormatInfo& f = *format_info(sgn ? fmt::BC6H_SFLOAT_BLOCK : fmt::BC6H_UFLOAT_BLOCK);
    for (int mode = 0; mode < 14; ++mode) {
      for (int n = 0; n < 300; ++n) {
        uint8_t block[16];
        for (uint8_t& b : block) b = uint8_t(rng());
        const int value = kModes[mode][0];
        block[0] = value < 2 ? uint8_t((block[0] & ~3u) | unsigned(value)) : uint8_t((block[0] & ~31u) | unsigned(value));
        for (int t = 0; t < 16; ++t) {
          double want[3];
          ASSERT_TRUE(ref_bc6h(block, sgn, t, want));
          TexelValue v;
          ASSERT_TRUE(decode_bc_texel(f, block, uint32_t(t % 4), uint32_t(t / 4), &v));
          for (int ch = 0; ch < 3; ++ch)
            ASSERT_EQ(double(v.f[ch]), want[ch]) << f.name << " mode " << mode << " block " << n << " texel " << t;
          ASSERT_EQ(v.f[3], 1.0f);
          for (int ch = 0; ch < 3 && !sgn; ++ch) {
            ASSERT_GE(v.f[ch], 0.0f);
          }
        }
      }
    }
  }
  // Reserved mode values (0x13, 0x17, 0x1b, 0x1f) decode to zeros.
  for (uint8_t value : {0x13, 0x17, 0x1b, 0x1f}) {
    uint8_t block[16];
    std::memset(block, 0x5A, 16);
    block[0] = uint8_t((0x5A & ~31u) | value);
    double ignored[3];
    EXPECT_FALSE(ref_bc6h(block, false, 0, ignored));
    TexelValue v;
    ASSERT_TRUE(decode_bc_texel(*format_info(fmt::BC6H_UFLOAT_BLOCK), block, 0, 0, &v));
    EXPECT_EQ(v.f[0], 0.0f);
    EXPECT_EQ(v.f[1], 0.0f);
    EXPECT_EQ(v.f[2], 0.0f);
  }
}

}  // namespace
