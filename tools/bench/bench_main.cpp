// mosaic-bench (issue 7): every scene of the bench set on Mosaic and on
// lavapipe, each run in its own process chosen by VK_ICD_FILENAMES; per scene
// the median frame time after a warm-up, the Mosaic/lavapipe ratio with its
// spread, Mosaic's image error against lavapipe, both drivers' error against
// an exact reference where there is one, pipeline creation time and the
// first frame's time (shader compiles) cold and warm: per scene and driver a
// cold child (one frame) starts with empty on-disk shader caches of its own,
// which it fills, and the measured child after it finds its shaders there.
// Then Mosaic's thread scaling. Output: a table, and optionally CSV, JSON and PNG
// charts (time ratio against error; scaling).
//
//   mosaic-bench [--quick] [--frames N] [--backends a,b] [--threads 1,2,..]
//                [--csv FILE] [--json FILE] [--charts DIR] [--only NAME]
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "tools/bench/bench_child.h"
#include "tools/bench/bench_scenes.h"
#include "tools/bench/chart.h"
#include "tools/imagediff/compare.h"
#include "tools/vkutil/driver.h"

extern char** environ;

using namespace mosaic_tools;
namespace diff = mosaic::imagediff;

namespace {

struct Options {
  bool quick = false;
  uint32_t frames = 10;
  std::vector<std::string> backends = {""};  // "" = Mosaic's default
  std::vector<unsigned> threads;
  std::string csv, json, charts;
  std::string only;  // run only the scenes whose name contains this
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(item);
  return out;
}

// Runs this program as a child with `args`, the ICD `icd` and extra
// environment variables; returns its result file's contents.
// `frames` (0: o.frames) measured frames after the warm-up frame.
ChildResult run_child(const Options& o, size_t scene, const std::string& icd,
                      const std::vector<std::string>& extra_env, uint32_t frames = 0) {
  static int counter = 0;
  const std::string out = "/tmp/mosaic-bench-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
  std::vector<std::string> args = {"/proc/self/exe", "--child", std::to_string(scene), "--icd", icd,
                                   "--frames", std::to_string(frames ? frames : o.frames), "--out", out};
  if (o.quick) args.push_back("--quick");
  std::vector<std::string> env = {"VK_ICD_FILENAMES=" + icd};
  for (const std::string& e : extra_env) env.push_back(e);
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    const std::string key = kv.substr(0, kv.find('='));
    bool overridden = false;
    for (const std::string& x : env) overridden |= x.compare(0, key.size() + 1, key + "=") == 0;
    if (!overridden) env.push_back(kv);
  }
  std::vector<char*> argv, envp;
  for (std::string& a : args) argv.push_back(a.data());
  for (std::string& e : env) envp.push_back(e.data());
  argv.push_back(nullptr);
  envp.push_back(nullptr);
  pid_t pid;
  ChildResult r;
  if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), envp.data()) != 0) {
    r.error = "cannot start a child process";
    return r;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status)) r.error = "child crashed";
  else r = read_child_result(out);
  std::remove(out.c_str());
  std::remove((out + ".data").c_str());
  return r;
}

struct Errors {
  bool valid = false;
  double rmse = 0, psnr = 0, max_abs = 0, differing = 0;
};

Errors image_errors(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, uint32_t w, uint32_t h) {
  Errors e;
  if (a.size() != size_t(w) * h * 4 || b.size() != a.size()) return e;
  diff::RgbaView va{a.data(), w, h, size_t(w) * 4}, vb{b.data(), w, h, size_t(w) * 4};
  diff::CompareResult c;
  std::string err;
  if (!diff::compare_rgba8(va, vb, diff::CompareOptions{}, c, err)) return e;
  e.valid = true;
  e.rmse = c.rmse, e.psnr = c.psnr_db, e.differing = c.differing_percent;
  e.max_abs = *std::max_element(c.max_abs_diff.begin(), c.max_abs_diff.end());
  return e;
}

std::string backend_label(const std::string& b) { return b.empty() ? "Mosaic" : "Mosaic (" + b + ")"; }

// Both drivers' on-disk shader caches in a folder of this run's own.
std::vector<std::string> cache_env(const std::string& dir) {
  return {"MESA_SHADER_CACHE_DIR=" + dir, "MOSAIC_SHADER_CACHE_DIR=" + dir};
}

// The cold child (empty caches: every shader compiled, and stored), then the
// measured child (warm: the shaders from those caches).
struct Runs {
  ChildResult cold, warm;
};
Runs run_cold_and_warm(const Options& o, size_t scene, bool compute, const std::string& icd,
                       std::vector<std::string> env) {
  static int counter = 0;
  const std::string dir = "/tmp/mosaic-bench-cache-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
  for (const std::string& e : cache_env(dir)) env.push_back(e);
  Runs r;
  if (!compute) r.cold = run_child(o, scene, icd, env, 1);  // a compute kernel's first dispatch is not measured
  r.warm = run_child(o, scene, icd, env);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return r;
}

struct Row {
  std::string scene, driver;
  ChildResult r, cold;
  double ratio = NAN, ratio_spread = NAN;
  Errors vs_lavapipe, vs_reference;
  double compute_rel_err = NAN;  // compute: max |error| / max |reference|
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--child") return child_main(argc, argv);
    if (a == "--quick") o.quick = true;
    else if (a == "--frames" && i + 1 < argc) o.frames = uint32_t(std::max(1, std::atoi(argv[++i])));
    else if (a == "--backends" && i + 1 < argc) o.backends = split(argv[++i]);
    else if (a == "--threads" && i + 1 < argc)
      for (const std::string& t : split(argv[++i])) o.threads.push_back(unsigned(std::max(1, std::atoi(t.c_str()))));
    else if (a == "--csv" && i + 1 < argc) o.csv = argv[++i];
    else if (a == "--json" && i + 1 < argc) o.json = argv[++i];
    else if (a == "--charts" && i + 1 < argc) o.charts = argv[++i];
    else if (a == "--only" && i + 1 < argc) o.only = argv[++i];
    else {
      std::fprintf(stderr,
                   "usage: %s [--quick] [--frames N] [--backends interp,jit] [--threads 1,2,...] [--csv FILE] "
                   "[--json FILE] [--charts DIR] [--only NAME]\n",
                   argv[0]);
      return 2;
    }
  }
  if (o.quick) o.frames = std::min(o.frames, 3u);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  if (o.threads.empty())
    for (unsigned t = 1; t <= cores; t = t < 4 ? t + 1 : t * 2) o.threads.push_back(t);
  const std::string mosaic = mosaic_manifest(), lavapipe = lavapipe_manifest();
  const std::vector<BenchScene> scenes = bench_scenes(o.quick);
  std::printf("mosaic-bench%s: %zu scenes, median of %u frames after a warm-up frame, each driver in its own process\n"
              "machine: %u hardware threads; Mosaic %s; lavapipe %s\n\n",
              o.quick ? " --quick" : "", scenes.size(), o.frames, cores, mosaic.c_str(), lavapipe.c_str());
  std::printf("%-36s %-16s %9s %8s %13s %7s %7s %4s %6s %9s %8s %8s %8s\n", "scene", "driver", "ms", "±%", "ratio M/L",
              "RMSE", "PSNR", "max", "%diff", "ref RMSE", "pipe ms", "1st cold", "1st warm");
  std::vector<Row> rows;
  auto skipped = [&](size_t i) { return !o.only.empty() && scenes[i].name.find(o.only) == std::string::npos; };
  for (size_t i = 0; i < scenes.size(); ++i) {
    if (skipped(i)) continue;
    const BenchScene& s = scenes[i];
    Runs lvp_runs = run_cold_and_warm(o, i, s.is_compute, lavapipe, {});
    Row lvp{s.name, "lavapipe", lvp_runs.warm, lvp_runs.cold};
    std::vector<uint8_t> reference = s.reference ? s.reference() : std::vector<uint8_t>{};
    std::vector<Row> group = {lvp};
    for (const std::string& b : o.backends) {
      std::vector<std::string> env;
      if (!b.empty()) env.push_back("MOSAIC_BACKEND=" + b);
      Runs runs = run_cold_and_warm(o, i, s.is_compute, mosaic, env);
      group.push_back(Row{s.name, backend_label(b), runs.warm, runs.cold});
    }
    for (Row& r : group) {
      const bool is_lvp = &r == &group[0];
      if (!r.r.ok) {
        std::printf("%-36s %-16s failed: %s\n", s.name.c_str(), r.driver.c_str(), r.r.error.c_str());
        continue;
      }
      if (!is_lvp && lvp.r.ok) {
        r.ratio = r.r.median_ms / lvp.r.median_ms;
        r.ratio_spread = std::sqrt(r.r.spread * r.r.spread + lvp.r.spread * lvp.r.spread);
      }
      if (s.is_compute) {
        r.compute_rel_err = errors_of(s.kernel, r.r.data).max_rel;
      } else {
        if (!is_lvp && lvp.r.ok) r.vs_lavapipe = image_errors(r.r.data, lvp.r.data, s.scene.width, s.scene.height);
        if (!reference.empty()) r.vs_reference = image_errors(r.r.data, reference, s.scene.width, s.scene.height);
      }
      char ratio[32] = "", ref[32] = "";
      if (std::isfinite(r.ratio)) std::snprintf(ratio, sizeof(ratio), "%.2f ±%.0f%%", r.ratio, r.ratio_spread * 100);
      if (r.vs_reference.valid) std::snprintf(ref, sizeof(ref), "%.4f", r.vs_reference.rmse);
      if (s.is_compute) std::snprintf(ref, sizeof(ref), "%.1e rel", r.compute_rel_err);
      const double cold_pipe = r.cold.ok ? r.cold.pipeline_ms : NAN, cold_first = r.cold.ok ? r.cold.first_ms : NAN;
      if (r.vs_lavapipe.valid)
        std::printf("%-36s %-16s %9.3f %7.0f%% %13s %7.4f %7.1f %4.0f %5.2f%% %9s %8.2f %8.1f %8.1f\n", s.name.c_str(),
                    r.driver.c_str(), r.r.median_ms, r.r.spread * 100, ratio, r.vs_lavapipe.rmse, r.vs_lavapipe.psnr,
                    r.vs_lavapipe.max_abs, r.vs_lavapipe.differing, ref, cold_pipe, cold_first, r.r.first_ms);
      else
        std::printf("%-36s %-16s %9.3f %7.0f%% %13s %7s %7s %4s %6s %9s %8.2f %8.1f %8.1f\n", s.name.c_str(),
                    r.driver.c_str(), r.r.median_ms, r.r.spread * 100, ratio, "", "", "", "", ref, cold_pipe,
                    cold_first, r.r.first_ms);
    }
    for (Row& r : group) rows.push_back(r);
  }
  std::printf("\nms: median time per frame (submission to completion); ±: interquartile range over the median.\n"
              "ratio: Mosaic over lavapipe (< 1: Mosaic faster), ± combining both spreads. RMSE/PSNR/max/%%diff: "
              "Mosaic's image against lavapipe's (0..255).\nref RMSE: against the exact image computed by the tool "
              "(rasterization rules and interpolation in double precision); compute: max relative error.\n"
              "pipe ms: vkCreateGraphicsPipelines with empty shader caches; 1st: that plus the warm-up frame, where "
              "both drivers compile their shaders' machine code (cold: empty on-disk shader caches, in a process of "
              "its own; warm: the next process, which finds the shaders the cold one stored).\n");

  // Thread scaling of Mosaic (default backend) on every scene.
  struct Scaling {
    std::string scene;
    std::vector<double> ms;
  };
  std::vector<Scaling> scaling;
  std::printf("\nThread scaling of Mosaic (MOSAIC_THREADS), ms per frame:\n%-36s", "scene");
  for (unsigned t : o.threads) std::printf(" %8u", t);
  std::printf("  speed-up at %u\n", o.threads.back());
  for (size_t i = 0; i < scenes.size(); ++i) {
    if (skipped(i)) continue;
    Scaling sc{scenes[i].name, {}};
    std::printf("%-36s", scenes[i].name.c_str());
    for (unsigned t : o.threads) {
      ChildResult r = run_child(o, i, mosaic, {"MOSAIC_THREADS=" + std::to_string(t)});
      sc.ms.push_back(r.ok ? r.median_ms : NAN);
      std::printf(" %8.3f", sc.ms.back());
      std::fflush(stdout);
    }
    std::printf("  %.2fx\n", sc.ms.front() / sc.ms.back());
    scaling.push_back(sc);
  }

  if (!o.csv.empty()) {
    FILE* f = std::fopen(o.csv.c_str(), "w");
    if (f) {
      std::fprintf(f, "scene,driver,median_ms,spread,ratio,ratio_spread,rmse,psnr_db,max_abs,differing_percent,"
                      "reference_rmse,compute_max_rel_error,pipeline_ms,first_frame_ms,pipeline_cold_ms,"
                      "first_frame_cold_ms\n");
      for (const Row& r : rows)
        std::fprintf(f, "\"%s\",%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.2f,%.0f,%.4f,%.4f,%.3e,%.3f,%.3f,%.3f,%.3f\n", r.scene.c_str(),
                     r.driver.c_str(), r.r.median_ms, r.r.spread, r.ratio, r.ratio_spread, r.vs_lavapipe.rmse,
                     r.vs_lavapipe.psnr, r.vs_lavapipe.max_abs, r.vs_lavapipe.differing,
                     r.vs_reference.valid ? r.vs_reference.rmse : NAN, r.compute_rel_err, r.r.pipeline_ms,
                     r.r.first_ms, r.cold.ok ? r.cold.pipeline_ms : NAN, r.cold.ok ? r.cold.first_ms : NAN);
      std::fclose(f);
    }
  }
  if (!o.json.empty()) {
    std::ofstream f(o.json);
    auto num = [](double v) { return std::isfinite(v) ? std::to_string(v) : std::string("null"); };
    f << "{\n  \"quick\": " << (o.quick ? "true" : "false") << ",\n  \"frames\": " << o.frames
      << ",\n  \"hardware_threads\": " << cores << ",\n  \"results\": [\n";
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      f << "    {\"scene\": \"" << r.scene << "\", \"driver\": \"" << r.driver << "\", \"ok\": "
        << (r.r.ok ? "true" : "false") << ", \"median_ms\": " << num(r.r.median_ms) << ", \"spread\": "
        << num(r.r.spread) << ", \"ratio\": " << num(r.ratio) << ", \"rmse\": "
        << num(r.vs_lavapipe.valid ? r.vs_lavapipe.rmse : NAN) << ", \"reference_rmse\": "
        << num(r.vs_reference.valid ? r.vs_reference.rmse : NAN) << ", \"compute_max_rel_error\": "
        << num(r.compute_rel_err) << ", \"pipeline_ms\": " << num(r.r.pipeline_ms)
        << ", \"first_frame_ms\": " << num(r.r.first_ms)
        << ", \"pipeline_cold_ms\": " << num(r.cold.ok ? r.cold.pipeline_ms : NAN)
        << ", \"first_frame_cold_ms\": " << num(r.cold.ok ? r.cold.first_ms : NAN) << "}"
        << (i + 1 < rows.size() ? "," : "") << "\n";
    }
    f << "  ],\n  \"scaling\": {\"threads\": [";
    for (size_t i = 0; i < o.threads.size(); ++i) f << (i ? ", " : "") << o.threads[i];
    f << "], \"scenes\": [\n";
    for (size_t i = 0; i < scaling.size(); ++i) {
      f << "    {\"scene\": \"" << scaling[i].scene << "\", \"ms\": [";
      for (size_t k = 0; k < scaling[i].ms.size(); ++k) f << (k ? ", " : "") << num(scaling[i].ms[k]);
      f << "]}" << (i + 1 < scaling.size() ? "," : "") << "\n";
    }
    f << "  ]}\n}\n";
  }
  if (!o.charts.empty()) {
    std::string err;
    // Time against error: one series per scene, one point per Mosaic backend
    // (joined, so that a speed/accuracy setting shows as a trade-off line).
    std::vector<chart::Series> tradeoff;
    for (size_t i = 0; i < scenes.size(); ++i) {
      chart::Series s{scenes[i].name, chart::palette(i), {}, o.backends.size() > 1};
      for (const Row& r : rows)
        if (r.scene == s.name && r.vs_lavapipe.valid) s.points.push_back({r.ratio, std::max(r.vs_lavapipe.rmse, 1e-3)});
      if (!s.points.empty()) tradeoff.push_back(s);
    }
    if (!chart::plot(o.charts + "/time-vs-error.png",
                     {"MOSAIC-BENCH: TIME RATIO AGAINST IMAGE ERROR", "TIME MOSAIC / LAVAPIPE (LOG)",
                      "RMSE VS LAVAPIPE (LOG, 0 SHOWN AS 1E-3)", true, true},
                     tradeoff, err))
      std::fprintf(stderr, "chart: %s\n", err.c_str());
    std::vector<chart::Series> sc;
    for (size_t i = 0; i < scaling.size(); ++i) {
      chart::Series s{scaling[i].scene, chart::palette(i), {}, true};
      for (size_t k = 0; k < o.threads.size(); ++k) s.points.push_back({double(o.threads[k]), scaling[i].ms[0] / scaling[i].ms[k]});
      sc.push_back(s);
    }
    if (!chart::plot(o.charts + "/scaling.png", {"MOSAIC THREAD SCALING", "THREADS", "SPEED-UP OVER 1 THREAD", false, false},
                     sc, err))
      std::fprintf(stderr, "chart: %s\n", err.c_str());
    std::printf("\ncharts: %s/time-vs-error.png, %s/scaling.png\n", o.charts.c_str(), o.charts.c_str());
  }
  return 0;
}
