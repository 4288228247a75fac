// 8- and 16-bit storage against byte layouts written here (the std430 /
// std140 offsets are static_asserted C++ structs, not the compiler's): every
// member of a struct of 8/16-bit fields loaded and stored, padding bytes and
// bytes next to each store left as they were (buffers start as 0xAA), std140
// uniforms and push constants of 8/16-bit members, float16 members as their
// bit patterns, and accesses partly or wholly past the end of 3-byte buffers
// (loads give 0, stores are dropped, in-range neighbours still written).
#include <cstddef>

#include "harness.h"

namespace mosaic::test {
namespace {

class StorageSmall : public testing::TestWithParam<Config> {};

struct Item {  // std430
  uint8_t c;
  int8_t d;
  uint16_t h;
  int16_t v[2];
  uint8_t w[3];
  uint8_t pad0;
  uint16_t f;  // float16 bits
  uint16_t pad1;
  uint16_t fv[3];
  uint16_t pad2;
  uint32_t tail;
  uint32_t pad3;
};
static_assert(offsetof(Item, v) == 4 && offsetof(Item, w) == 8 && offsetof(Item, f) == 12 && offsetof(Item, fv) == 16 &&
              offsetof(Item, tail) == 24 && sizeof(Item) == 32);

struct Uniforms {  // std140
  uint16_t u16;
  int8_t s8;
  uint8_t u8;
  uint32_t pad0;
  int16_t v3[3];
  uint16_t pad1;
  struct { int16_t v; uint8_t pad[14]; } arr[3];  // array stride 16
};
static_assert(offsetof(Uniforms, v3) == 8 && offsetof(Uniforms, arr) == 16 && sizeof(Uniforms) == 64);

struct Push {
  uint8_t pa;
  int8_t pb;
  int16_t pc;
  uint16_t pd[2];
};
static_assert(sizeof(Push) == 8);

// float16 bit patterns: normals, denormals, infinities, a NaN, signed zeros.
const uint16_t kHalves[] = {0x3c00, 0xc000, 0x0001, 0x83ff, 0x7c00, 0xfc00, 0x7e00, 0x8000, 0x7bff, 0x0400, 0x3555, 0x0000};

// The float32 value of a float16 bit pattern, decoded here.
uint32_t half_as_float_bits(uint16_t h) {
  const uint32_t sign = uint32_t(h & 0x8000) << 16, e = (h >> 10) & 31, m = h & 0x3ff;
  if (e == 31) return sign | 0x7f800000u | (m << 13);
  if (e != 0) return sign | ((e + 112) << 23) | (m << 13);
  if (m == 0) return sign;
  int shift = 0;  // normalise the denormal: m * 2^-24
  uint32_t mm = m;
  while (!(mm & 0x400)) { mm <<= 1; ++shift; }
  return sign | (uint32_t(113 - shift) << 23) | ((mm & 0x3ff) << 13);
}

TEST_P(StorageSmall, SubWordLoadsAndStoresTouchOnlyTheirBytes) {
  constexpr uint32_t n = 64;
  std::vector<Item> in(n);
  for (uint32_t g = 0; g < n; ++g) {
    Item& x = in[g];
    std::memset(&x, 0x5c, sizeof x);  // padding the shader must not copy
    x.c = uint8_t(g * 37 + 250);
    x.d = int8_t(int(g * 11) - 128);
    x.h = uint16_t(g * 4099 + 60000);
    x.v[0] = int16_t(g * 1500 - 32768);
    x.v[1] = int16_t(32767 - int(g) * 77);
    x.w[0] = uint8_t(g);
    x.w[1] = uint8_t(255 - g);
    x.w[2] = uint8_t(g * 5 + 200);
    x.f = kHalves[g % 12];
    for (int k = 0; k < 3; ++k) x.fv[k] = kHalves[(g + 5 * k + 1) % 12];
    x.tail = 0xfffffff0u + g;
  }
  Uniforms un;
  std::memset(&un, 0x77, sizeof un);
  un.u16 = 0xfedc;
  un.s8 = -5;
  un.u8 = 0xc8;
  un.v3[0] = -300;
  un.v3[1] = int16_t(0x8001);
  un.v3[2] = 0x7ffe;
  un.arr[0].v = -1;
  un.arr[1].v = 12345;
  un.arr[2].v = -32768;
  Push push{0xf0, -100, -2, {0xabcd, 0x0102}};

  std::vector<Buffer> bufs(8);
  bufs[0] = Buffer::of(in);
  bufs[1].bytes.assign(n * sizeof(Item), 0xaa);
  bufs[2].bytes.assign(2 * n, 0xaa);
  bufs[3].bytes.assign(4 * n, 0xaa);
  bufs[4].bytes.resize(sizeof un);
  std::memcpy(bufs[4].bytes.data(), &un, sizeof un);
  bufs[5].bytes = {0x11, 0x22, 0x33};
  bufs[6].bytes = {0x11, 0x22, 0x33};
  bufs[7] = Buffer::zeros(n * 8 * 4);
  RunSpec rs;
  rs.shader = "storage_small";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.push.resize(sizeof push);
  std::memcpy(rs.push.data(), &push, sizeof push);
  rs.groups[0] = n / 8;
  ASSERT_OK(run(rs));

  // The expected output items, byte for byte, padding still 0xaa.
  std::vector<uint8_t> want_items(n * sizeof(Item), 0xaa);
  for (uint32_t g = 0; g < n; ++g) {
    const Item& x = in[g];
    uint8_t* o = want_items.data() + g * sizeof(Item);
    auto put = [&](size_t off, const void* p, size_t size) { std::memcpy(o + off, p, size); };
    uint8_t c = uint8_t(x.c + push.pa);
    int8_t d = int8_t(x.d - 3);
    uint16_t h = uint16_t(x.h * 3);
    int16_t v[2] = {int16_t(x.v[1] + push.pc), int16_t(x.v[0] + push.pc)};
    uint8_t w[3] = {uint8_t(x.w[2] + 1), uint8_t(x.w[1] + 1), uint8_t(x.w[0] + 1)};
    uint16_t f = uint16_t(x.f ^ 0x8000);
    uint16_t fv[3] = {x.fv[2], x.fv[0], x.fv[1]};
    uint32_t tail = x.tail + 1;
    put(0, &c, 1);
    put(1, &d, 1);
    put(2, &h, 2);
    put(4, v, 4);
    put(8, w, 3);
    put(12, &f, 2);
    put(16, fv, 6);
    put(24, &tail, 4);
  }
  for (size_t i = 0; i < want_items.size(); ++i)
    ASSERT_EQ(bufs[1].bytes[i], want_items[i]) << "item " << i / sizeof(Item) << " byte " << i % sizeof(Item);
  for (uint32_t g = 0; g < n; ++g) {
    EXPECT_EQ(bufs[2].bytes[2 * g], 0xaa) << g;
    EXPECT_EQ(bufs[2].bytes[2 * g + 1], uint8_t(g * 7 + 1)) << g;
    uint16_t h0, h1;
    std::memcpy(&h0, &bufs[3].bytes[4 * g], 2);
    std::memcpy(&h1, &bufs[3].bytes[4 * g + 2], 2);
    EXPECT_EQ(h0, uint16_t(g * 1000 + 3)) << g;
    EXPECT_EQ(h1, 0xaaaa) << g;
  }
  EXPECT_EQ(bufs[5].bytes, (std::vector<uint8_t>{0x77, 0x66, 0x33}));
  EXPECT_EQ(bufs[6].bytes, (std::vector<uint8_t>{0x11, 0x22, 0x44}));

  const std::vector<uint32_t> r = bufs[7].as<uint32_t>();
  for (uint32_t g = 0; g < n; ++g) {
    const uint32_t* o = &r[g * 8];
    EXPECT_EQ(o[0], 0xfedcu | (0xc8u << 16) | (0xfbu << 24)) << g;
    EXPECT_EQ(o[1], uint32_t(-300)) << g;
    EXPECT_EQ(o[2], 0x8001u | (0x7ffeu << 16)) << g;
    EXPECT_EQ(o[3], uint32_t(int32_t(un.arr[g % 3].v))) << g;
    EXPECT_EQ(o[4], 0xf0u | (uint32_t(uint8_t(-100)) << 8) | (0xfffeu << 16)) << g;
    EXPECT_EQ(o[5], (g & 1) ? 0x0102u : 0xabcdu) << g;
    EXPECT_EQ(o[6], 0x22u << 16) << g;  // x[1], x[2] and y[3], y[4] are past the 3 bytes: 0
    EXPECT_EQ(o[7], half_as_float_bits(in[g].f)) << g;
  }
}

INSTANTIATE_TEST_SUITE_P(All, StorageSmall, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
