// The on-disk cache of the JIT's machine code: the object files compile()
// and compile_glue() produce, kept across processes (as Mesa keeps its shader
// cache), so that a program's second run links its shaders instead of
// compiling them. One file per entry, named by the SHA-256 of its key; the file
// holds the full key (compared on load: a hash collision or a stale file is a
// miss), the object and a SHA-256 of it. Writes go to a temporary in the same
// folder and are renamed into place, so concurrent processes never read half
// a file. Any I/O error or a corrupt or truncated file is a miss (MOSAIC_DEBUG=1
// says why), never an error.
//
// Settings, read at every call (tests change them):
//   MOSAIC_SHADER_CACHE_DISABLE=1|true   no cache
//   MOSAIC_SHADER_CACHE_DIR=DIR          the folder; else $XDG_CACHE_HOME/mosaic, else $HOME/.cache/mosaic
//   MOSAIC_SHADER_CACHE_MAX_MB=N         size limit (default 256, also for a value that is not a
//                                        positive number): past it the least recently used files go
#pragma once
#include <string>

namespace mosaic::jit {

// The cache's folder, or "" when the cache is off (disabled, no folder named,
// or a build without a build ID, whose code could be stale).
std::string disk_cache_dir();

// The file of `key`'s entry in `dir`.
std::string disk_cache_file(const std::string& dir, const std::string& key);

// The object stored for exactly `key`; false when there is none that is whole.
// A hit marks the file as recently used.
bool disk_cache_load(const std::string& key, std::string& object);

// Stores `object` for `key`, then evicts the least recently used files while
// the folder is over the size limit. Failures only lose the entry.
void disk_cache_store(const std::string& key, const std::string& object);

// The GNU build ID (hex) of the binary this code is linked into, "" if it has
// none: part of every code key, so that another build never links this one's objects.
const std::string& build_id();

}  // namespace mosaic::jit
