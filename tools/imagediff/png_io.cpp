// PNG reading and writing with libpng's classic API (not the "simplified"
// png_image API: that one applies gamma conversions to 16-bit files, and the
// diff must see the stored values unchanged).
#include "tools/imagediff/png_io.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <new>
#include <vector>

namespace mosaic::imagediff {
namespace {

// libpng reports an error by calling on_error, which must not return: it
// longjmps back to the setjmp of the helper below that made the libpng call.
// Those helpers hold only trivially destructible locals, so the jump skips no
// destructor (the condition under which longjmp is defined in C++); every
// C++ object (vectors, the Image) lives in the callers.
struct ErrorSink {
  char message[256];
};

void on_error(png_structp png, png_const_charp msg) {
  auto* sink = static_cast<ErrorSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", msg ? msg : "unknown libpng error");
  png_longjmp(png, 1);
}

// Warnings (unknown chunks, odd but legal metadata) do not affect the pixels.
void on_warning(png_structp, png_const_charp) {}

struct MemoryReader {
  const uint8_t* data;
  size_t size;
  size_t pos;
};

void read_from_memory(png_structp png, png_bytep out, png_size_t length) {
  auto* reader = static_cast<MemoryReader*>(png_get_io_ptr(png));
  if (length > reader->size - reader->pos) png_error(png, "file is truncated");
  std::memcpy(out, reader->data + reader->pos, length);
  reader->pos += length;
}

// Reads the header and asks libpng to convert whatever the file holds to RGBA8.
bool read_header(png_structp png, png_infop info, png_uint_32* width, png_uint_32* height) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, kMaxPngDimension, kMaxPngDimension);
  png_read_info(png, info);
  png_uint_32 w = 0, h = 0;
  int bit_depth = 0, color_type = 0;
  png_get_IHDR(png, info, &w, &h, &bit_depth, &color_type, nullptr, nullptr, nullptr);
  const bool has_trns = png_get_valid(png, info, PNG_INFO_tRNS) != 0;
  png_set_expand(png);  // palette -> RGB, grey below 8 bits -> 8 bits, tRNS -> alpha
  if (bit_depth == 16) png_set_scale_16(png);  // rounds, unlike png_set_strip_16
  if ((color_type & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
  if ((color_type & PNG_COLOR_MASK_ALPHA) == 0 && !has_trns) png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<size_t>(w) * 4)
    png_error(png, "conversion to RGBA8 gave an unexpected row size");
  *width = w;
  *height = h;
  return true;
}

bool read_pixels(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);  // also checks the chunks after the pixels (CRCs, IEND)
  return true;
}

bool write_pixels(png_structp png, png_infop info, FILE* file, png_uint_32 width, png_uint_32 height,
                  png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

bool decode_png(const uint8_t* data, size_t size, Image& out, std::string& error) {
  out = Image();
  if (data == nullptr || size < 8 || png_sig_cmp(data, 0, 8) != 0) {
    error = "not a PNG file (bad signature)";
    return false;
  }
  ErrorSink sink{};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_read_struct(&png, &info, nullptr);
    error = "libpng could not be initialised";
    return false;
  }
  MemoryReader reader{data, size, 0};
  png_set_read_fn(png, &reader, read_from_memory);

  png_uint_32 width = 0, height = 0;
  bool ok = read_header(png, info, &width, &height);
  if (ok) {
    try {
      Image image(width, height);
      std::vector<png_bytep> rows(height);
      for (png_uint_32 y = 0; y < height; ++y) rows[y] = image.pixel(0, y);
      ok = read_pixels(png, info, rows.data());
      if (ok) out = std::move(image);
    } catch (const std::bad_alloc&) {
      std::snprintf(sink.message, sizeof sink.message, "out of memory for %ux%u pixels", width, height);
      ok = false;
    }
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) error = std::string("invalid PNG: ") + sink.message;
  return ok;
}

bool load_png(const std::string& path, Image& out, std::string& error) {
  out = Image();
  FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::vector<uint8_t> bytes;
  uint8_t chunk[65536];
  size_t n = 0;
  while ((n = std::fread(chunk, 1, sizeof chunk, file)) > 0) bytes.insert(bytes.end(), chunk, chunk + n);
  const bool read_failed = std::ferror(file) != 0;
  const int read_errno = errno;
  std::fclose(file);
  if (read_failed) {
    error = path + ": cannot read: " + std::strerror(read_errno);
    return false;
  }
  if (!decode_png(bytes.data(), bytes.size(), out, error)) {
    error = path + ": " + error;
    return false;
  }
  return true;
}

bool save_png(const std::string& path, const Image& image, std::string& error) {
  if (image.width == 0 || image.height == 0 || image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4) {
    error = path + ": cannot save an empty or inconsistent image";
    return false;
  }
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) {
    error = path + ": cannot create: " + std::strerror(errno);
    return false;
  }
  ErrorSink sink{};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  bool ok = png != nullptr && info != nullptr;
  if (!ok) std::snprintf(sink.message, sizeof sink.message, "libpng could not be initialised");
  if (ok) {
    std::vector<png_bytep> rows(image.height);
    // libpng's row pointers are not const, but writing only reads them.
    for (uint32_t y = 0; y < image.height; ++y) rows[y] = const_cast<png_bytep>(image.pixel(0, y));
    ok = write_pixels(png, info, file, image.width, image.height, rows.data());
  }
  png_destroy_write_struct(&png, &info);
  // A full disk shows up at fclose, after libpng thinks all went well.
  if (std::fclose(file) != 0 && ok) {
    std::snprintf(sink.message, sizeof sink.message, "write failed: %s", std::strerror(errno));
    ok = false;
  }
  if (!ok) {
    std::remove(path.c_str());
    error = path + ": " + sink.message;
  }
  return ok;
}

}  // namespace mosaic::imagediff
