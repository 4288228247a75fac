// mosaic-compute-bench: compute kernels on Mosaic and lavapipe side by side in
// one run: median time per dispatch, the Mosaic/lavapipe ratio with its spread,
// and each driver's error against an exact reference computed here.
//
//   mosaic-compute-bench [--quick] [--repeats N] [--csv FILE] [--scaling]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "tools/compute/kernels.h"

using namespace mosaic_tools;

int main(int argc, char** argv) {
  bool quick = false, scaling = false;
  uint32_t repeats = 5;
  std::string csv;
  std::string shader_dir = MOSAIC_BENCH_SHADER_DIR;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--scaling") scaling = true;
    else if (a == "--repeats" && i + 1 < argc) repeats = uint32_t(std::max(1, std::atoi(argv[++i])));
    else if (a == "--csv" && i + 1 < argc) csv = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--quick] [--repeats N] [--csv FILE] [--scaling]\n", argv[0]);
      return 2;
    }
  }
  if (quick) repeats = std::min(repeats, 3u);
  std::vector<Kernel> kernels;
  kernels.push_back(saxpy(quick ? 1u << 20 : 16u << 20));
  kernels.push_back(reduce(quick ? 1u << 20 : 16u << 20));
  kernels.push_back(matmul(quick ? 128 : 512));
  kernels.push_back(mathheavy(quick ? 1u << 14 : 1u << 18));

  ComputeRunner mosaic(mosaic_manifest()), lavapipe(lavapipe_manifest());
  if (!mosaic.ok()) {
    std::fprintf(stderr, "Mosaic: %s\n", mosaic.error().c_str());
    return 1;
  }
  std::printf("Mosaic:   %s\nlavapipe: %s\nrepeats: %u (median after one warm-up)\n\n", mosaic.device_name().c_str(),
              lavapipe.ok() ? lavapipe.device_name().c_str() : "not available", repeats);
  std::printf("%-24s %12s %12s %14s %12s %12s\n", "kernel", "Mosaic ms", "lavapipe ms", "ratio M/L", "Mosaic err",
              "lvp err");
  FILE* out = csv.empty() ? nullptr : std::fopen(csv.c_str(), "w");
  if (out) std::fprintf(out, "kernel,mosaic_ms,mosaic_spread,lavapipe_ms,lavapipe_spread,ratio,mosaic_max_rel_err,lavapipe_max_rel_err\n");
  for (const Kernel& k : kernels) {
    Measured m = measure(mosaic, k, repeats, shader_dir);
    Measured l = lavapipe.ok() ? measure(lavapipe, k, repeats, shader_dir) : Measured{};
    double ratio = (m.ok && l.ok) ? m.median_ms / l.median_ms : NAN;
    // The ratio's spread combines both drivers' relative interquartile spreads.
    double ratio_spread = std::sqrt(m.spread * m.spread + l.spread * l.spread);
    std::printf("%-24s %12.3f %12.3f %8.2f ±%4.0f%% %12.2e %12.2e\n", k.name.c_str(), m.median_ms, l.median_ms, ratio,
                ratio_spread * 100, m.err.max_rel, l.err.max_rel);
    if (out)
      std::fprintf(out, "%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.3e,%.3e\n", k.name.c_str(), m.median_ms, m.spread, l.median_ms,
                   l.spread, ratio, m.err.max_rel, l.err.max_rel);
  }
  if (out) std::fclose(out);
  std::printf("\nerr: largest |error| against the double-precision reference, over the largest |reference|.\nratio: median over median; ± combines both drivers' interquartile spread.\n");
  if (scaling) {
    std::printf("\nThread scaling of Mosaic (%s):\n", kernels[0].name.c_str());
    unsigned maxt = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned t = 1; t <= maxt; t = t < 4 ? t + 1 : t * 2) {
      setenv("MOSAIC_THREADS", std::to_string(t).c_str(), 1);
      ComputeRunner r(mosaic_manifest());
      Measured m = measure(r, kernels[0], repeats, shader_dir);
      std::printf("  %2u threads: %10.3f ms\n", t, m.median_ms);
    }
  }
  return 0;
}
