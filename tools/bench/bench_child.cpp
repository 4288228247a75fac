#include "tools/bench/bench_child.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

namespace mosaic_tools {
namespace {

void median_and_spread(std::vector<double> t, double& median, double& spread) {
  std::sort(t.begin(), t.end());
  if (t.empty()) return;
  median = t[t.size() / 2];
  spread = (t[t.size() * 3 / 4] - t[t.size() / 4]) / std::max(median, 1e-9);
}

int write_result(const std::string& out, const ChildResult& r) {
  std::ofstream f(out);
  f << (r.ok ? "ok" : "failed") << " " << r.median_ms << " " << r.spread << " " << r.pipeline_ms << " " << r.first_ms << "\n"
    << r.error << "\n";
  std::ofstream d(out + ".data", std::ios::binary);
  d.write(reinterpret_cast<const char*>(r.data.data()), std::streamsize(r.data.size()));
  return r.ok ? 0 : 1;
}

}  // namespace

int child_main(int argc, char** argv) {
  size_t index = 0;
  uint32_t frames = 3;
  bool quick = false;
  std::string icd, out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--child" && i + 1 < argc) index = size_t(std::atoi(argv[++i]));
    else if (a == "--icd" && i + 1 < argc) icd = argv[++i];
    else if (a == "--frames" && i + 1 < argc) frames = uint32_t(std::atoi(argv[++i]));
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--quick") quick = true;
  }
  std::vector<BenchScene> scenes = bench_scenes(quick);
  ChildResult r;
  if (index >= scenes.size() || out.empty()) {
    r.error = "bad child arguments";
    return write_result(out.empty() ? "/dev/null" : out, r);
  }
  BenchScene& s = scenes[index];
  if (s.is_compute) {
    ComputeRunner runner(icd);
    if (!runner.ok()) {
      r.error = runner.error();
      return write_result(out, r);
    }
    Measured m = measure(runner, s.kernel, frames, MOSAIC_BENCH_SHADER_DIR);
    r.ok = m.ok;
    r.median_ms = m.median_ms;
    r.spread = m.spread;
    r.data = m.output;
    if (!m.ok) r.error = "dispatch failed";
    return write_result(out, r);
  }
  SceneRunner runner(icd);
  if (!runner.ok()) {
    r.error = runner.error();
    return write_result(out, r);
  }
  s.scene.frames = frames + 1;  // the first is warm-up
  SceneResult res = runner.render(s.scene);
  r.ok = res.ok;
  r.error = res.error;
  if (res.frame_ms.size() > 1)
    median_and_spread(std::vector<double>(res.frame_ms.begin() + 1, res.frame_ms.end()), r.median_ms, r.spread);
  r.pipeline_ms = res.pipeline_ms;
  r.first_ms = res.pipeline_ms + (res.frame_ms.empty() ? 0 : res.frame_ms[0]);
  r.data = std::move(res.rgba);
  return write_result(out, r);
}

ChildResult read_child_result(const std::string& path) {
  ChildResult r;
  std::ifstream f(path);
  std::string status;
  if (!(f >> status >> r.median_ms >> r.spread >> r.pipeline_ms >> r.first_ms)) {
    r.error = "no result from the child process";
    return r;
  }
  std::getline(f, r.error);
  std::getline(f, r.error);
  r.ok = status == "ok";
  std::ifstream d(path + ".data", std::ios::binary);
  r.data.assign(std::istreambuf_iterator<char>(d), std::istreambuf_iterator<char>());
  return r;
}

}  // namespace mosaic_tools
