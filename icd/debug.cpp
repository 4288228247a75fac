#include <cstdarg>
#include <cstdlib>
#include <cstring>

#include "icd/object.h"

namespace mosaic {

bool debug_enabled() {
  static const bool enabled = [] {
    const char* v = std::getenv("MOSAIC_DEBUG");
    return v && std::strcmp(v, "0") != 0;
  }();
  return enabled;
}

void debug_message(const char* fmt, ...) {
  std::va_list ap;
  va_start(ap, fmt);
  std::fputs("mosaic: ", stderr);
  std::vfprintf(stderr, fmt, ap);
  std::fputc('\n', stderr);
  va_end(ap);
}

}  // namespace mosaic
