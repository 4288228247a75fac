// The JIT's on-disk cache (jit_disk_cache.h). Entry file layout:
//   "MOSJITC1", u64 key size, u64 object size, the key, the object,
//   SHA-256 of the object (32 bytes).
#include "compiler/jit/jit_disk_cache.h"

#include <dirent.h>
#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <llvm/ADT/ArrayRef.h>
#include <llvm/Support/SHA256.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace mosaic::jit {
namespace {

constexpr char kMagic[8] = {'M', 'O', 'S', 'J', 'I', 'T', 'C', '1'};
constexpr size_t kHeader = sizeof kMagic + 16, kDigest = 32;
constexpr uint64_t kMaxEntry = uint64_t(1) << 30;  // no real entry is near this: a larger size is corrupt

void debug(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void debug(const char* fmt, ...) {
  const char* d = std::getenv("MOSAIC_DEBUG");
  if (!d || d[0] != '1') return;
  va_list ap;
  va_start(ap, fmt);
  std::fputs("mosaic: shader cache: ", stderr);
  std::vfprintf(stderr, fmt, ap);
  std::fputc('\n', stderr);
  va_end(ap);
}

std::array<uint8_t, 32> sha256(const char* data, size_t size) {
  return llvm::SHA256::hash(llvm::ArrayRef<uint8_t>(reinterpret_cast<const uint8_t*>(data), size));
}

std::string hex(const uint8_t* p, size_t n) {
  static const char digits[] = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    s += digits[p[i] >> 4];
    s += digits[p[i] & 15];
  }
  return s;
}

bool env_true(const char* name) {
  const char* v = std::getenv(name);
  return v && (std::strcmp(v, "1") == 0 || strcasecmp(v, "true") == 0);
}

// Creates `dir` and its missing parents (owner only).
bool make_dirs(const std::string& dir) {
  for (size_t i = 1; i <= dir.size(); ++i) {
    if (i < dir.size() && dir[i] != '/') continue;
    const std::string part = dir.substr(0, i);
    if (::mkdir(part.c_str(), 0700) != 0 && errno != EEXIST) return false;
  }
  struct stat st;
  return ::stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool read_all(int fd, char* p, size_t n) {
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r, n -= size_t(r);
  }
  return true;
}

bool write_all(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t r = ::write(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r, n -= size_t(r);
  }
  return true;
}

// MOSAIC_SHADER_CACHE_MAX_MB, or 256 where it is unset, not a positive number or absurd.
uint64_t size_limit() {
  const char* v = std::getenv("MOSAIC_SHADER_CACHE_MAX_MB");
  double mb = v && *v ? std::strtod(v, nullptr) : 0.0;
  if (!(mb > 0 && mb < 1e9)) mb = 256.0;
  return uint64_t(mb * 1024 * 1024);
}

// Removes the least recently used files until the folder is within the limit.
// Temporaries younger than a minute may be another process's write in progress.
void evict(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  struct File {
    std::string path;
    timespec mtime;
    uint64_t size;
  };
  std::vector<File> files;
  uint64_t total = 0;
  const time_t now = ::time(nullptr);
  while (dirent* e = ::readdir(d)) {
    if (e->d_name[0] == '.') continue;
    File f{dir + '/' + e->d_name, {}, 0};
    struct stat st;
    if (::lstat(f.path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    f.mtime = st.st_mtim;
    f.size = uint64_t(st.st_size);
    total += f.size;
    const bool temporary = std::strchr(e->d_name, '.') != nullptr;
    if (temporary && now - st.st_mtime < 60) continue;
    files.push_back(std::move(f));
  }
  ::closedir(d);
  const uint64_t limit = size_limit();
  if (total <= limit) return;
  std::sort(files.begin(), files.end(), [](const File& a, const File& b) {
    return a.mtime.tv_sec != b.mtime.tv_sec ? a.mtime.tv_sec < b.mtime.tv_sec : a.mtime.tv_nsec < b.mtime.tv_nsec;
  });
  for (const File& f : files) {
    if (total <= limit) break;
    if (::unlink(f.path.c_str()) == 0) total -= std::min(total, f.size);
  }
}

// The build ID note of the loaded object whose segments hold `addr`.
struct BuildIdSearch {
  uintptr_t addr;
  std::string id;
};

int find_build_id(dl_phdr_info* info, size_t, void* data) {
  auto& s = *static_cast<BuildIdSearch*>(data);
  bool mine = false;
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    const uintptr_t start = info->dlpi_addr + ph.p_vaddr;
    mine |= ph.p_type == PT_LOAD && s.addr >= start && s.addr - start < ph.p_memsz;
  }
  if (!mine) return 0;
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_NOTE) continue;
    const size_t align = ph.p_align == 8 ? 8 : 4;
    auto pad = [align](size_t n) { return (n + align - 1) & ~(align - 1); };
    const char* p = reinterpret_cast<const char*>(info->dlpi_addr + ph.p_vaddr);
    const char* end = p + ph.p_memsz;
    while (size_t(end - p) >= sizeof(ElfW(Nhdr))) {
      const auto* n = reinterpret_cast<const ElfW(Nhdr)*>(p);
      const char* name = p + sizeof(ElfW(Nhdr));
      const char* desc = name + pad(n->n_namesz);
      if (desc > end || size_t(end - desc) < n->n_descsz) break;
      if (n->n_type == NT_GNU_BUILD_ID && n->n_namesz == 4 && std::memcmp(name, "GNU", 4) == 0) {
        s.id = hex(reinterpret_cast<const uint8_t*>(desc), n->n_descsz);
        return 1;
      }
      p = desc + pad(n->n_descsz);
    }
  }
  return 1;
}

}  // namespace

const std::string& build_id() {
  static const std::string id = [] {
    BuildIdSearch s{reinterpret_cast<uintptr_t>(&find_build_id), {}};
    dl_iterate_phdr(&find_build_id, &s);
    return s.id;
  }();
  return id;
}

std::string disk_cache_dir() {
  if (env_true("MOSAIC_SHADER_CACHE_DISABLE") || build_id().empty()) return {};
  if (const char* d = std::getenv("MOSAIC_SHADER_CACHE_DIR"); d && *d) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && x[0] == '/') return std::string(x) + "/mosaic";
  if (const char* h = std::getenv("HOME"); h && h[0] == '/') return std::string(h) + "/.cache/mosaic";
  return {};
}

std::string disk_cache_file(const std::string& dir, const std::string& key) {
  const auto digest = sha256(key.data(), key.size());
  return dir + '/' + hex(digest.data(), digest.size());
}

bool disk_cache_load(const std::string& key, std::string& object) {
  object.clear();
  const std::string dir = disk_cache_dir();
  if (dir.empty()) return false;
  const std::string path = disk_cache_file(dir, key);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // the usual miss: not said
  bool ok = false;
  const char* why = "truncated";
  char header[kHeader];
  uint64_t key_size = 0, object_size = 0;
  struct stat st;
  if (::fstat(fd, &st) == 0 && read_all(fd, header, kHeader)) {
    std::memcpy(&key_size, header + 8, 8);
    std::memcpy(&object_size, header + 16, 8);
    if (std::memcmp(header, kMagic, sizeof kMagic) != 0 || key_size > kMaxEntry || object_size > kMaxEntry) {
      why = "not an entry";
    } else if (uint64_t(st.st_size) != kHeader + key_size + object_size + kDigest) {
      why = "truncated or too long";
    } else {
      std::string stored_key(key_size, '\0');
      object.resize(object_size);
      char digest[kDigest];
      if (read_all(fd, stored_key.data(), key_size) && read_all(fd, object.data(), object_size) &&
          read_all(fd, digest, kDigest)) {
        if (stored_key != key) why = "another key";
        else if (std::memcmp(sha256(object.data(), object.size()).data(), digest, kDigest) != 0) why = "corrupt";
        else ok = true;
      }
    }
  }
  ::close(fd);
  if (!ok) {
    object.clear();
    debug("%s: %s; compiling", path.c_str(), why);
    return false;
  }
  ::utimensat(AT_FDCWD, path.c_str(), nullptr, 0);  // now recently used
  return true;
}

void disk_cache_store(const std::string& key, const std::string& object) {
  const std::string dir = disk_cache_dir();
  if (dir.empty()) return;
  if (!make_dirs(dir)) {
    debug("cannot create %s: %s", dir.c_str(), std::strerror(errno));
    return;
  }
  const std::string path = disk_cache_file(dir, key);
  static std::atomic<uint64_t> counter{0};
  const std::string temp = path + ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    debug("cannot write %s: %s", temp.c_str(), std::strerror(errno));
    return;
  }
  char header[kHeader];
  const uint64_t key_size = key.size(), object_size = object.size();
  std::memcpy(header, kMagic, sizeof kMagic);
  std::memcpy(header + 8, &key_size, 8);
  std::memcpy(header + 16, &object_size, 8);
  const auto digest = sha256(object.data(), object.size());
  bool ok = write_all(fd, header, kHeader) && write_all(fd, key.data(), key.size()) &&
            write_all(fd, object.data(), object.size()) &&
            write_all(fd, reinterpret_cast<const char*>(digest.data()), kDigest);
  ok = (::close(fd) == 0) && ok;
  if (!ok || ::rename(temp.c_str(), path.c_str()) != 0) {
    debug("cannot write %s: %s", path.c_str(), std::strerror(errno));
    ::unlink(temp.c_str());
    return;
  }
  evict(dir);
}

}  // namespace mosaic::jit
