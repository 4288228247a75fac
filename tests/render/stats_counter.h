// The ICD's MOSAIC_STATS lines in a file of the test process, and a counter
// of them summed over the submissions since a point of the file. The ICD
// reads MOSAIC_STATS at its first submission: construct before anything runs.
#pragma once
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

class StatsFile {
 public:
  explicit StatsFile(const std::string& name)
      : path_(std::string(MOSAIC_BINARY_DIR) + "/tests/render/" + name + "_" + std::to_string(getpid()) + ".txt") {
    std::remove(path_.c_str());
    setenv("MOSAIC_STATS", path_.c_str(), 1);
  }
  ~StatsFile() { std::remove(path_.c_str()); }
  StatsFile(const StatsFile&) = delete;
  StatsFile& operator=(const StatsFile&) = delete;

  std::streamoff size() const {
    std::ifstream f(path_, std::ios::ate);
    return f ? std::streamoff(f.tellg()) : 0;
  }
  // The sum of "<name> N" over the lines since byte `from`; -1 when there are no stats lines.
  long long counter_since(std::streamoff from, const std::string& name) const {
    std::ifstream f(path_);
    f.seekg(from);
    std::string line;
    long long n = -1;
    const std::string format = name + " %llu";
    while (std::getline(f, line)) {
      const char* p = std::strstr(line.c_str(), (name + " ").c_str());
      unsigned long long v = 0;
      if (!p || std::sscanf(p, format.c_str(), &v) != 1) continue;
      n = (n < 0 ? 0 : n) + (long long)v;
    }
    return n;
  }

 private:
  std::string path_;
};
