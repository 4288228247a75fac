// mosaic-imagediff: compares two PNG files and prints the figures of
// compare.h. Exit status: 0 when the images match within the tolerance,
// 1 when they do not, 2 on an error (unreadable file, size mismatch, bad
// arguments), so that scripts can tell "different" from "broken".
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "tools/imagediff/compare.h"
#include "tools/imagediff/png_io.h"

namespace {

using namespace mosaic::imagediff;

constexpr int kExitMatch = 0;
constexpr int kExitDiffer = 1;
constexpr int kExitError = 2;

struct Args {
  std::string a, b, diff_path;
  DiffStyle style = DiffStyle::kHighlight;
  int gain = 16;
  CompareOptions options;
  bool json = false;
  Tolerance tolerance;
};

void usage(FILE* to) {
  std::fputs(
      "usage: mosaic-imagediff A.png B.png [options]\n"
      "  --diff OUT.png          write a diff image\n"
      "  --diff-style STYLE      highlight (red on grey, default) or amplify (|a-b| * gain)\n"
      "  --gain N                amplification of --diff-style amplify (1..255, default 16)\n"
      "  --threshold N           a pixel differs when a channel differs by more than N (default 0)\n"
      "  --rgb                   ignore alpha\n"
      "  --max-rmse X            pass when RMSE <= X\n"
      "  --max-differing-percent P  pass when at most P% of pixels differ\n"
      "  --json                  print the figures as one JSON object\n"
      "Without --max-rmse/--max-differing-percent the images pass only if no pixel differs.\n"
      "Exit status: 0 pass, 1 differ, 2 error.\n",
      to);
}

template <typename T>
bool parse_number(std::string_view text, T& value) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

// Returns an empty string on success, else the complaint.
std::string parse_args(int argc, char** argv, Args& args) {
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&](std::string_view& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    std::string_view v;
    if (arg == "--json") {
      args.json = true;
    } else if (arg == "--rgb") {
      args.options.include_alpha = false;
    } else if (arg == "--diff") {
      if (!value(v)) return "--diff needs a file name";
      args.diff_path = v;
    } else if (arg == "--diff-style") {
      if (!value(v)) return "--diff-style needs highlight or amplify";
      if (v == "highlight")
        args.style = DiffStyle::kHighlight;
      else if (v == "amplify")
        args.style = DiffStyle::kAmplified;
      else
        return "unknown --diff-style '" + std::string(v) + "'";
    } else if (arg == "--gain") {
      if (!value(v) || !parse_number(v, args.gain) || args.gain < 1 || args.gain > 255)
        return "--gain needs an integer in 1..255";
    } else if (arg == "--threshold") {
      if (!value(v) || !parse_number(v, args.options.threshold) || args.options.threshold < 0 ||
          args.options.threshold > 255)
        return "--threshold needs an integer in 0..255";
    } else if (arg == "--max-rmse") {
      double limit = 0;
      if (!value(v) || !parse_number(v, limit) || !(limit >= 0)) return "--max-rmse needs a number >= 0";
      args.tolerance.max_rmse = limit;
    } else if (arg == "--max-differing-percent") {
      double limit = 0;
      if (!value(v) || !parse_number(v, limit) || !(limit >= 0)) return "--max-differing-percent needs a number >= 0";
      args.tolerance.max_differing_percent = limit;
    } else if (arg.size() > 1 && arg[0] == '-') {
      return "unknown option '" + std::string(arg) + "'";
    } else {
      (positional++ == 0 ? args.a : args.b) = arg;
    }
  }
  if (positional != 2) return "expected exactly two image files";
  return {};
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", c);
      out += esc;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

void print_text(const Args& args, const CompareResult& r, bool pass) {
  std::printf("%s vs %s\n", args.a.c_str(), args.b.c_str());
  std::printf("size          %ux%u (%llu pixels)\n", r.width, r.height, static_cast<unsigned long long>(r.pixel_count));
  std::printf("RMSE          %.6f (%s, 0..255)\n", r.rmse, args.options.include_alpha ? "RGBA" : "RGB");
  if (std::isinf(r.psnr_db))
    std::printf("PSNR          inf (identical)\n");
  else
    std::printf("PSNR          %.3f dB\n", r.psnr_db);
  std::printf("max abs diff  R %d  G %d  B %d  A %d\n", r.max_abs_diff[0], r.max_abs_diff[1], r.max_abs_diff[2],
              r.max_abs_diff[3]);
  std::printf("differing     %llu pixels (%.4f%%) beyond threshold %d\n",
              static_cast<unsigned long long>(r.differing_pixels), r.differing_percent, args.options.threshold);
  std::printf("result        %s\n", pass ? "PASS" : "FAIL");
}

void print_json(const Args& args, const CompareResult& r, bool pass) {
  std::string psnr = "null";  // JSON has no infinity; "identical" says why
  if (!std::isinf(r.psnr_db)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6f", r.psnr_db);
    psnr = buf;
  }
  std::printf(
      "{\"a\": %s, \"b\": %s, \"width\": %u, \"height\": %u, \"channels\": \"%s\", \"rmse\": %.6f, "
      "\"psnr_db\": %s, \"identical\": %s, \"max_abs_diff\": {\"r\": %d, \"g\": %d, \"b\": %d, \"a\": %d}, "
      "\"threshold\": %d, \"differing_pixels\": %llu, \"differing_percent\": %.6f, \"pass\": %s}\n",
      json_string(args.a).c_str(), json_string(args.b).c_str(), r.width, r.height,
      args.options.include_alpha ? "RGBA" : "RGB", r.rmse, psnr.c_str(), r.identical() ? "true" : "false",
      r.max_abs_diff[0], r.max_abs_diff[1], r.max_abs_diff[2], r.max_abs_diff[3], args.options.threshold,
      static_cast<unsigned long long>(r.differing_pixels), r.differing_percent, pass ? "true" : "false");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    usage(stdout);
    return kExitMatch;
  }
  Args args;
  if (const std::string complaint = parse_args(argc, argv, args); !complaint.empty()) {
    std::fprintf(stderr, "mosaic-imagediff: %s\n", complaint.c_str());
    usage(stderr);
    return kExitError;
  }
  Image a, b;
  std::string error;
  if (!load_png(args.a, a, error) || !load_png(args.b, b, error)) {
    std::fprintf(stderr, "mosaic-imagediff: %s\n", error.c_str());
    return kExitError;
  }
  if (a.width != b.width || a.height != b.height) {
    std::fprintf(stderr, "mosaic-imagediff: size mismatch: %s is %ux%u, %s is %ux%u\n", args.a.c_str(), a.width,
                 a.height, args.b.c_str(), b.width, b.height);
    return kExitError;
  }
  CompareResult result;
  if (!compare_images(a, b, args.options, result, error)) {
    std::fprintf(stderr, "mosaic-imagediff: %s\n", error.c_str());
    return kExitError;
  }
  if (!args.diff_path.empty()) {
    Image diff;
    if (!make_diff_image(a.view(), b.view(), args.options, args.style, args.gain, diff, error) ||
        !save_png(args.diff_path, diff, error)) {
      std::fprintf(stderr, "mosaic-imagediff: %s\n", error.c_str());
      return kExitError;
    }
  }
  const bool pass = within_tolerance(result, args.tolerance);
  if (args.json)
    print_json(args, result, pass);
  else
    print_text(args, result, pass);
  return pass ? kExitMatch : kExitDiffer;
}
