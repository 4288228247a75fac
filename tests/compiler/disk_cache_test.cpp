// The JIT's on-disk cache (compiler/jit/jit_disk_cache.h). Each run() compiles
// a fresh Shader and frees it afterwards, so the in-memory cache cannot serve
// the next run: that one links from the disk cache (MOSAIC_JIT_STATS names a
// file here: one line per compile and per link) and must compute the same
// values, checked against values computed in the test. Damaged entries
// (corrupt, truncated, another key's), an unwritable folder and the disable
// switch all compile as without a cache; the size limit evicts the least
// recently used entries; concurrent writers never show a reader half a file.
// With MOSAIC_BACKEND=interp nothing is compiled and nothing is written.
#include <dirent.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <thread>

#include "compiler/jit/jit.h"
#include "compiler/jit/jit_disk_cache.h"
#include "harness.h"

extern char** environ;

namespace mosaic::test {
namespace {

constexpr uint32_t kGroups = 4, kCount = kGroups * 64;

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), std::streamsize(bytes.size()));
}

// Regular files of `dir` (the cache's entries), sorted.
std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d))
      if (e->d_name[0] != '.') out.push_back(dir + "/" + e->d_name);
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void remove_dir(const std::string& dir) {
  for (const std::string& f : files_in(dir)) std::remove(f.c_str());
  rmdir(dir.c_str());
}

struct Counts {
  int compiles = 0, disk_links = 0;
  bool operator==(const Counts& o) const { return compiles == o.compiles && disk_links == o.disk_links; }
};
std::ostream& operator<<(std::ostream& os, const Counts& c) {
  return os << "{compiles " << c.compiles << ", disk links " << c.disk_links << "}";
}

// Set in a child process this test starts: the parent's file names.
constexpr const char* kParentEnv = "MOSAIC_DISK_CACHE_TEST_PARENT";

class DiskCache : public testing::Test {
 protected:
  std::string base_, dir_, stats_;
  bool child_ = std::getenv(kParentEnv) != nullptr;

  void SetUp() override {
    base_ = child_ ? std::string(std::getenv(kParentEnv))
                   : testing::TempDir() + "mosaic_disk_cache_" + std::to_string(getpid()) + "_" +
                         testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = base_ + "_dir";
    stats_ = base_ + (child_ ? "_child_stats.txt" : "_stats.txt");
    if (!child_) remove_dir(dir_);
    std::remove(stats_.c_str());
    setenv("MOSAIC_SHADER_CACHE_DIR", dir_.c_str(), 1);
    unsetenv("MOSAIC_SHADER_CACHE_DISABLE");  // ctest turns it off for the other tests
    unsetenv("MOSAIC_SHADER_CACHE_MAX_MB");
    setenv("MOSAIC_JIT_STATS", stats_.c_str(), 1);
  }
  void TearDown() override {
    unsetenv("MOSAIC_JIT_STATS");
    unsetenv("MOSAIC_SHADER_CACHE_DIR");
    unsetenv("MOSAIC_SHADER_CACHE_MAX_MB");
    setenv("MOSAIC_SHADER_CACHE_DISABLE", "1", 1);
    if (!child_) remove_dir(dir_);
    std::remove(stats_.c_str());
  }

  // Runs this test again in a new process (this binary, this test only) that
  // shares the cache folder; true when it passed.
  bool passes_in_child() {
    const std::string filter = std::string("--gtest_filter=DiskCache.") +
                               testing::UnitTest::GetInstance()->current_test_info()->name();
    const std::string marker = std::string(kParentEnv) + "=" + base_;
    std::vector<char*> argv = {const_cast<char*>("/proc/self/exe"), const_cast<char*>(filter.c_str()), nullptr};
    std::vector<char*> envp;
    for (char** e = environ; *e; ++e) envp.push_back(*e);
    envp.push_back(const_cast<char*>(marker.c_str()));
    envp.push_back(nullptr);
    pid_t pid;
    if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), envp.data()) != 0) return false;
    int status = 0;
    return waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }

  // Stats lines since the last call.
  Counts take_counts() {
    Counts c;
    std::ifstream f(stats_);
    for (std::string line; std::getline(f, line);) {
      c.compiles += line.find(" insts: IR ") != std::string::npos;
      c.disk_links += line.find("linked from the disk cache") != std::string::npos;
    }
    f.close();
    std::remove(stats_.c_str());
    return c;
  }

  // Compiles disk_cache.comp with `salt` into a fresh Shader, runs it and
  // checks every output; the Shader (and with it its code) is gone afterwards.
  void run_once(uint32_t salt = 0x5a5a0000u, uint32_t width = 8) {
    std::vector<float> x(kCount);
    for (uint32_t i = 0; i < kCount; ++i) x[i] = float(i) * 0.25f - 7.0f;
    std::vector<Buffer> bufs = {Buffer::of(x), Buffer::zeros(kCount * 4), Buffer::zeros(kCount * 4)};
    RunSpec rs;
    rs.shader = "disk_cache";
    rs.config = {true, width};
    rs.buffers = &bufs;
    rs.groups[0] = kGroups;
    rs.spec[0] = {salt};
    ASSERT_OK(run(rs));
    const std::vector<float> y = bufs[1].as<float>();
    const std::vector<uint32_t> n = bufs[2].as<uint32_t>();
    for (uint32_t i = 0; i < kCount; ++i) {
      ASSERT_EQ(y[i], x[i] * 2.5f + float(i)) << "y[" << i << "]";  // exact: quarters times 2.5 plus an integer
      ASSERT_EQ(n[i], (i * 2654435761u) ^ salt) << "n[" << i << "]";
    }
  }

  // The one entry a single run left.
  std::string only_entry() {
    std::vector<std::string> f = files_in(dir_);
    EXPECT_EQ(f.size(), 1u);
    return f.empty() ? std::string() : f[0];
  }
};

TEST_F(DiskCache, SecondCompileLinksFromDisk) {
  if (child_) {  // another process: the entries hold no pointer or name of the parent that matters
    run_once(0x1234u);
    EXPECT_EQ(take_counts(), (Counts{0, 1})) << "in a child process";
    return;
  }
  run_once();
  if (!jit::enabled()) {
    EXPECT_EQ(take_counts(), Counts{});
    EXPECT_TRUE(files_in(dir_).empty()) << "the interpreter wrote machine code";
    return;
  }
  EXPECT_EQ(take_counts(), (Counts{1, 0}));
  const std::string entry = only_entry();
  run_once();  // the results are checked inside
  EXPECT_EQ(take_counts(), (Counts{0, 1}));
  run_once(0x5a5a0000u, 16);  // another SIMD width is another program
  EXPECT_EQ(take_counts(), (Counts{1, 0}));
  run_once(0x1234u);  // and so is another specialisation
  EXPECT_EQ(take_counts(), (Counts{1, 0}));
  EXPECT_EQ(files_in(dir_).size(), 3u);
  for (uint32_t width : {8u, 16u}) run_once(0x5a5a0000u, width);
  EXPECT_EQ(take_counts(), (Counts{0, 2}));
  // A process of its own links the same entries.
  EXPECT_TRUE(passes_in_child());
  EXPECT_FALSE(entry.empty());
}

TEST_F(DiskCache, DamagedEntriesCompile) {
  if (!jit::enabled()) GTEST_SKIP() << "no machine code with the interpreter";
  run_once();
  EXPECT_EQ(take_counts(), (Counts{1, 0}));
  const std::string entry = only_entry();
  const std::string good = read_file(entry);
  ASSERT_GT(good.size(), 1000u);
  // The same layout under another key, moved to this key's file name.
  jit::disk_cache_store("another key", good);
  const std::string foreign_path = jit::disk_cache_file(dir_, "another key");
  const std::string foreign = read_file(foreign_path);
  std::remove(foreign_path.c_str());
  ASSERT_FALSE(foreign.empty());
  struct Damage {
    const char* what;
    std::string bytes;
  };
  std::string flipped_object = good, flipped_key = good;
  flipped_object[good.size() - 100] ^= 0x10;  // inside the object: its digest no longer matches
  flipped_key[40] ^= 0x01;                    // inside the key: another key
  const Damage damages[] = {{"a flipped object byte", flipped_object},
                            {"a flipped key byte", flipped_key},
                            {"half the file", good.substr(0, good.size() / 2)},
                            {"one byte short", good.substr(0, good.size() - 1)},
                            {"one byte long", good + 'x'},
                            {"the header only", good.substr(0, 24)},
                            {"an empty file", ""},
                            {"text", std::string(5000, 'a')},
                            {"another key's entry", foreign}};
  for (const Damage& d : damages) {
    write_file(entry, d.bytes);
    run_once();
    EXPECT_EQ(take_counts(), (Counts{1, 0})) << d.what;
    run_once();  // the compile stored a whole entry again
    EXPECT_EQ(take_counts(), (Counts{0, 1})) << d.what;
  }
  // A folder in the entry's place is a miss too, and cannot be replaced.
  std::remove(entry.c_str());
  ASSERT_EQ(mkdir(entry.c_str(), 0700), 0);
  run_once();
  EXPECT_EQ(take_counts(), (Counts{1, 0}));
  rmdir(entry.c_str());
}

TEST_F(DiskCache, UnwritableFolderCompiles) {
  if (!jit::enabled()) GTEST_SKIP() << "no machine code with the interpreter";
  // A folder below a regular file cannot be created, not even by root.
  write_file(stats_ + ".file", "not a folder");
  for (const std::string& dir : {stats_ + ".file", stats_ + ".file/cache"}) {
    setenv("MOSAIC_SHADER_CACHE_DIR", dir.c_str(), 1);
    for (int k = 0; k < 2; ++k) {
      run_once();
      EXPECT_EQ(take_counts(), (Counts{1, 0})) << dir << " run " << k;
    }
  }
  EXPECT_EQ(read_file(stats_ + ".file"), "not a folder");
  std::remove((stats_ + ".file").c_str());
}

TEST_F(DiskCache, DisableSwitch) {
  if (!jit::enabled()) GTEST_SKIP() << "no machine code with the interpreter";
  for (const char* off : {"1", "true", "TRUE"}) {
    setenv("MOSAIC_SHADER_CACHE_DISABLE", off, 1);
    EXPECT_EQ(jit::disk_cache_dir(), "") << off;
    for (int k = 0; k < 2; ++k) {
      run_once();
      EXPECT_EQ(take_counts(), (Counts{1, 0})) << off << " run " << k;
    }
    EXPECT_TRUE(files_in(dir_).empty()) << off;
  }
  setenv("MOSAIC_SHADER_CACHE_DISABLE", "0", 1);  // any other value keeps it on
  run_once();
  run_once();
  EXPECT_EQ(take_counts(), (Counts{1, 1}));
}

TEST_F(DiskCache, DefaultFolders) {
  const char* home = std::getenv("HOME");
  const std::string saved_home = home ? home : "";
  unsetenv("MOSAIC_SHADER_CACHE_DIR");
  setenv("XDG_CACHE_HOME", "/tmp/xdg-test", 1);
  setenv("HOME", "/tmp/home-test", 1);
  EXPECT_EQ(jit::disk_cache_dir(), "/tmp/xdg-test/mosaic");
  unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(jit::disk_cache_dir(), "/tmp/home-test/.cache/mosaic");
  setenv("MOSAIC_SHADER_CACHE_DIR", dir_.c_str(), 1);
  EXPECT_EQ(jit::disk_cache_dir(), dir_);
  if (home) setenv("HOME", saved_home.c_str(), 1);
  else unsetenv("HOME");
  EXPECT_EQ(jit::disk_cache_file("/d", "k").size(), 3u + 64u) << "a SHA-256 in hex";
  EXPECT_NE(jit::disk_cache_file("/d", "k"), jit::disk_cache_file("/d", "k2"));
}

TEST_F(DiskCache, SizeLimitEvictsLeastRecentlyUsed) {
  setenv("MOSAIC_SHADER_CACHE_MAX_MB", "1", 1);
  const std::string blob(100000, 'o');
  const char* keys[] = {"key A", "key B", "key C", "key D"};
  for (int i = 0; i < 3; ++i) jit::disk_cache_store(keys[i], blob + char('0' + i));
  ASSERT_EQ(files_in(dir_).size(), 3u);
  // A, B and C used 300, 200 and 100 s ago; then B is read (used now).
  const time_t now = time(nullptr);
  for (int i = 0; i < 3; ++i) {
    timespec t[2] = {{now - 300 + 100 * i, 0}, {now - 300 + 100 * i, 0}};
    ASSERT_EQ(utimensat(AT_FDCWD, jit::disk_cache_file(dir_, keys[i]).c_str(), t, 0), 0);
  }
  std::string got;
  ASSERT_TRUE(jit::disk_cache_load(keys[1], got));
  EXPECT_EQ(got, blob + '1');
  // 256 KiB: storing D (400 kB in all) evicts A, then C.
  setenv("MOSAIC_SHADER_CACHE_MAX_MB", "0.25", 1);
  jit::disk_cache_store(keys[3], blob + '3');
  EXPECT_FALSE(jit::disk_cache_load(keys[0], got));
  EXPECT_FALSE(jit::disk_cache_load(keys[2], got));
  EXPECT_TRUE(jit::disk_cache_load(keys[1], got));
  EXPECT_EQ(got, blob + '1');
  EXPECT_TRUE(jit::disk_cache_load(keys[3], got));
  EXPECT_EQ(got, blob + '3');
  EXPECT_EQ(files_in(dir_).size(), 2u);
  // An entry larger than the limit does not stay.
  setenv("MOSAIC_SHADER_CACHE_MAX_MB", "0.05", 1);
  jit::disk_cache_store(keys[0], blob);
  EXPECT_FALSE(jit::disk_cache_load(keys[0], got));
  EXPECT_TRUE(files_in(dir_).empty());
}

TEST_F(DiskCache, ConcurrentWritersNeverShowHalfAFile) {
  // Two writers replace one entry with contents of different sizes while a
  // reader loads it: each load is a miss or one whole content.
  const std::string a(50000, 'a'), b(120000, 'b');
  std::atomic<bool> stop{false};
  std::atomic<int> bad{0};
  std::thread reader([&] {
    std::string got;
    while (!stop.load()) {
      if (jit::disk_cache_load("shared key", got) && got != a && got != b) ++bad;
    }
  });
  std::thread w1([&] { for (int i = 0; i < 200; ++i) jit::disk_cache_store("shared key", a); });
  std::thread w2([&] { for (int i = 0; i < 200; ++i) jit::disk_cache_store("shared key", b); });
  w1.join();
  w2.join();
  stop = true;
  reader.join();
  EXPECT_EQ(bad.load(), 0);
  std::string got;
  EXPECT_TRUE(jit::disk_cache_load("shared key", got));
  EXPECT_TRUE(got == a || got == b);
  EXPECT_EQ(files_in(dir_).size(), 1u) << "a temporary was left behind";
}

}  // namespace
}  // namespace mosaic::test
