// Tests of png_io.h. The files read are built here byte by byte (chunks,
// zlib, CRC) rather than by libpng, so the reader is checked against the PNG
// specification and not against itself.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <fstream>
#include <vector>

#include "tests/tools/test_images.h"
#include "tools/imagediff/png_io.h"

namespace mosaic::imagediff {
namespace {

using Bytes = std::vector<uint8_t>;

void put32(Bytes& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

void put_chunk(Bytes& out, const char type[5], const Bytes& data) {
  put32(out, static_cast<uint32_t>(data.size()));
  Bytes body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  out.insert(out.end(), body.begin(), body.end());
  put32(out, static_cast<uint32_t>(crc32(0, body.data(), static_cast<uInt>(body.size()))));
}

struct Chunk {
  const char* type;
  Bytes data;
};

// A PNG with the given header fields; `rows` are the unfiltered scanlines
// (each gets filter byte 0). `extra` chunks go between IHDR and IDAT.
Bytes make_png(uint32_t w, uint32_t h, uint8_t bit_depth, uint8_t color_type, const std::vector<Bytes>& rows,
               const std::vector<Chunk>& extra = {}) {
  Bytes file = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr;
  put32(ihdr, w);
  put32(ihdr, h);
  ihdr.insert(ihdr.end(), {bit_depth, color_type, 0, 0, 0});
  put_chunk(file, "IHDR", ihdr);
  for (const Chunk& c : extra) put_chunk(file, c.type, c.data);
  Bytes raw;
  for (const Bytes& row : rows) {
    raw.push_back(0);
    raw.insert(raw.end(), row.begin(), row.end());
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  Bytes packed(packed_size);
  EXPECT_EQ(compress(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size())), Z_OK);
  packed.resize(packed_size);
  put_chunk(file, "IDAT", packed);
  put_chunk(file, "IEND", {});
  return file;
}

Image decode_ok(const Bytes& file) {
  Image img;
  std::string error;
  EXPECT_TRUE(decode_png(file.data(), file.size(), img, error)) << error;
  return img;
}

void expect_pixel(const Image& img, uint32_t x, uint32_t y, int r, int g, int b, int a) {
  const uint8_t* p = img.pixel(x, y);
  EXPECT_EQ(p[0], r) << x << "," << y;
  EXPECT_EQ(p[1], g) << x << "," << y;
  EXPECT_EQ(p[2], b) << x << "," << y;
  EXPECT_EQ(p[3], a) << x << "," << y;
}

TEST(ImageDiffPng, SaveThenLoadGivesTheSamePixels) {
  const auto dir = testing::scratch_dir();
  const Image original = testing::random_image(37, 23, 5);
  std::string error;
  const std::string path = (dir / "round.png").string();
  ASSERT_TRUE(save_png(path, original, error)) << error;
  Image loaded;
  ASSERT_TRUE(load_png(path, loaded, error)) << error;
  EXPECT_EQ(loaded.width, 37u);
  EXPECT_EQ(loaded.height, 23u);
  EXPECT_EQ(loaded.rgba, original.rgba);
}

TEST(ImageDiffPng, Reads8BitRgbaExactly) {
  const Image img = decode_ok(make_png(2, 1, 8, 6, {{1, 2, 3, 4, 250, 251, 252, 0}}));
  ASSERT_EQ(img.width, 2u);
  ASSERT_EQ(img.height, 1u);
  expect_pixel(img, 0, 0, 1, 2, 3, 4);
  expect_pixel(img, 1, 0, 250, 251, 252, 0);
}

TEST(ImageDiffPng, Reads16BitRgbaRoundedTo8Bits) {
  // Big-endian 16-bit samples; each becomes round(v * 255 / 65535).
  const uint16_t samples[8] = {0x0000, 0xFFFF, 0x1234, 0x8080, 0x7F7F, 0x0081, 0x0080, 0xFF7F};
  Bytes row;
  for (uint16_t s : samples) {
    row.push_back(static_cast<uint8_t>(s >> 8));
    row.push_back(static_cast<uint8_t>(s));
  }
  const Image img = decode_ok(make_png(2, 1, 16, 6, {row}));
  ASSERT_EQ(img.width, 2u);
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(img.rgba[i], std::lround(samples[i] * 255.0 / 65535.0)) << "sample " << i << " = " << samples[i];
}

TEST(ImageDiffPng, Reads16BitRgbWithOpaqueAlpha) {
  const Image img = decode_ok(make_png(1, 2, 16, 2, {{0xFF, 0xFF, 0x00, 0x00, 0x80, 0x80}, {0, 0, 0, 0, 0, 0}}));
  ASSERT_EQ(img.height, 2u);
  expect_pixel(img, 0, 0, 255, 0, 128, 255);
  expect_pixel(img, 0, 1, 0, 0, 0, 255);
}

TEST(ImageDiffPng, ReadsGreyGreyAlphaAndLowBitDepths) {
  expect_pixel(decode_ok(make_png(1, 1, 8, 0, {{77}})), 0, 0, 77, 77, 77, 255);
  expect_pixel(decode_ok(make_png(1, 1, 8, 4, {{77, 9}})), 0, 0, 77, 77, 77, 9);
  // 1-bit grey: bits 1,0,1 of the first byte scale to 255, 0, 255.
  const Image bits = decode_ok(make_png(3, 1, 1, 0, {{0xA0}}));
  expect_pixel(bits, 0, 0, 255, 255, 255, 255);
  expect_pixel(bits, 1, 0, 0, 0, 0, 255);
  expect_pixel(bits, 2, 0, 255, 255, 255, 255);
}

TEST(ImageDiffPng, ReadsPaletteWithTransparency) {
  const std::vector<Chunk> extra = {{"PLTE", {10, 20, 30, 200, 100, 50}}, {"tRNS", {0x40}}};
  const Image img = decode_ok(make_png(2, 1, 8, 3, {{1, 0}}, extra));
  expect_pixel(img, 0, 0, 200, 100, 50, 255);  // entry 1: beyond tRNS, opaque
  expect_pixel(img, 1, 0, 10, 20, 30, 0x40);
}

TEST(ImageDiffPng, GarbageAndTruncatedDataAreRejected) {
  Image img;
  std::string error;
  EXPECT_FALSE(decode_png(nullptr, 0, img, error));
  EXPECT_NE(error.find("not a PNG"), std::string::npos) << error;

  const Bytes garbage = {'G', 'I', 'F', '8', '9', 'a', 0, 1, 2, 3, 4, 5};
  EXPECT_FALSE(decode_png(garbage.data(), garbage.size(), img, error));

  const Image source = testing::random_image(16, 16, 9);
  std::vector<Bytes> rows;
  for (uint32_t y = 0; y < 16; ++y) rows.emplace_back(source.pixel(0, y), source.pixel(0, y) + 64);
  const Bytes good = make_png(16, 16, 8, 6, rows);
  ASSERT_EQ(decode_ok(good).rgba, source.rgba);  // the intact file is fine
  // Every truncation point must give an error, never a crash or a hang.
  for (size_t cut = 0; cut < good.size(); cut += 7) {
    error.clear();
    EXPECT_FALSE(decode_png(good.data(), cut, img, error)) << "cut at " << cut;
    EXPECT_FALSE(error.empty());
    EXPECT_TRUE(img.rgba.empty());
  }
}

TEST(ImageDiffPng, CorruptChunksAndAbsurdHeadersAreRejected) {
  Image img;
  std::string error;
  Bytes bad_crc = make_png(2, 2, 8, 6, {Bytes(8, 1), Bytes(8, 2)});
  bad_crc[bad_crc.size() - 20] ^= 0xFF;  // inside IDAT
  EXPECT_FALSE(decode_png(bad_crc.data(), bad_crc.size(), img, error));

  const Bytes zero_width = make_png(0, 2, 8, 6, {{}, {}});
  EXPECT_FALSE(decode_png(zero_width.data(), zero_width.size(), img, error));

  // A header asking for 40000 x 40000 pixels is refused before any allocation.
  const Bytes huge = make_png(40000, 40000, 8, 6, {});
  error.clear();
  EXPECT_FALSE(decode_png(huge.data(), huge.size(), img, error));
  EXPECT_NE(error.find("invalid PNG"), std::string::npos) << error;

  const Bytes bad_depth = make_png(1, 1, 7, 6, {{1, 2, 3, 4}});
  EXPECT_FALSE(decode_png(bad_depth.data(), bad_depth.size(), img, error));
}

// Recomputes every chunk's CRC, so that a corrupted file gets past the CRC
// checks and into the header, zlib and filter code.
void fix_crcs(Bytes& file) {
  size_t pos = 8;
  while (pos + 12 <= file.size()) {
    const uint32_t len = (uint32_t(file[pos]) << 24) | (uint32_t(file[pos + 1]) << 16) |
                         (uint32_t(file[pos + 2]) << 8) | file[pos + 3];
    if (len > file.size() - pos - 12) break;
    const uint32_t crc = static_cast<uint32_t>(crc32(0, file.data() + pos + 4, len + 4));
    for (int i = 0; i < 4; ++i) file[pos + 8 + len + i] = static_cast<uint8_t>(crc >> (24 - 8 * i));
    pos += 12 + len;
  }
}

TEST(ImageDiffPng, CorruptedFilesNeverCrash) {
  std::vector<Bytes> rows;
  const Image source = testing::random_image(9, 5, 21);
  for (uint32_t y = 0; y < 5; ++y) rows.emplace_back(source.pixel(0, y), source.pixel(0, y) + 36);
  const Bytes good = make_png(9, 5, 8, 6, rows);
  uint32_t rng = 12345;
  int decoded = 0, rejected = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    Bytes file = good;
    for (int k = 0; k < 1 + iter % 4; ++k) {
      rng = rng * 1664525u + 1013904223u;
      file[8 + (rng >> 8) % (file.size() - 8)] ^= static_cast<uint8_t>(1u << (rng % 8));
    }
    if (iter % 2 == 0) fix_crcs(file);
    Image img;
    std::string error;
    if (decode_png(file.data(), file.size(), img, error)) {
      ++decoded;  // a flip in a harmless place: the result must still be whole
      EXPECT_EQ(img.rgba.size(), static_cast<size_t>(img.width) * img.height * 4);
    } else {
      ++rejected;
      EXPECT_FALSE(error.empty());
      EXPECT_TRUE(img.rgba.empty());
    }
  }
  EXPECT_GT(rejected, 1000);  // the corruption really reached the decoder
  EXPECT_EQ(decoded + rejected, 3000);
}

TEST(ImageDiffPng, FileErrorsNameTheFile) {
  const auto dir = testing::scratch_dir();
  Image img;
  std::string error;
  const std::string missing = (dir / "missing.png").string();
  EXPECT_FALSE(load_png(missing, img, error));
  EXPECT_NE(error.find(missing), std::string::npos) << error;

  const std::string empty = (dir / "empty.png").string();
  std::ofstream(empty).close();
  EXPECT_FALSE(load_png(empty, img, error));
  EXPECT_NE(error.find("not a PNG"), std::string::npos) << error;

  EXPECT_FALSE(load_png(dir.string(), img, error));  // a directory

  EXPECT_FALSE(save_png((dir / "no" / "such" / "dir.png").string(), Image(2, 2), error));
  EXPECT_FALSE(save_png((dir / "empty-image.png").string(), Image(), error));
  EXPECT_FALSE(std::filesystem::exists(dir / "empty-image.png"));
}

}  // namespace
}  // namespace mosaic::imagediff
