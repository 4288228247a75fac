// Tests of the mosaic-imagediff command: its exit status (0 match, 1 differ,
// 2 error), its figures and its diff image, run as a real process.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <sstream>

#include "tests/tools/test_images.h"
#include "tools/imagediff/png_io.h"

namespace mosaic::imagediff {
namespace {

struct CliResult {
  int status = -1;
  std::string out, err;
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ImageDiffCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::scratch_dir();
    a_ = testing::solid_image(10, 10, 40, 80, 120, 255);
    b_ = a_;
    b_.pixel(3, 4)[0] = 50;  // one pixel off by 10 in red
    write("a.png", a_);
    write("b.png", b_);
    write("small.png", testing::solid_image(10, 9, 0, 0, 0, 255));
  }

  void write(const std::string& name, const Image& img) {
    std::string error;
    ASSERT_TRUE(save_png(path(name), img, error)) << error;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  CliResult run(const std::string& args) const {
    const std::string cmd = std::string(MOSAIC_IMAGEDIFF_CLI) + " " + args + " >" + path("out.txt") + " 2>" +
                            path("err.txt");
    const int raw = std::system(cmd.c_str());
    CliResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(dir_ / "out.txt");
    r.err = slurp(dir_ / "err.txt");
    return r;
  }

  std::filesystem::path dir_;
  Image a_, b_;
};

TEST_F(ImageDiffCli, IdenticalImagesExitZero) {
  const CliResult r = run(path("a.png") + " " + path("a.png"));
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("PSNR          inf"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PASS"), std::string::npos) << r.out;
}

TEST_F(ImageDiffCli, DifferentImagesExitOneUnlessWithinTolerance) {
  CliResult r = run(path("a.png") + " " + path("b.png"));
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("1 pixels (1.0000%)"), std::string::npos) << r.out;
  // RMSE = sqrt(100 / 400) = 0.5.
  EXPECT_NE(r.out.find("RMSE          0.500000"), std::string::npos) << r.out;
  EXPECT_EQ(run(path("a.png") + " " + path("b.png") + " --max-rmse 0.5").status, 0);
  EXPECT_EQ(run(path("a.png") + " " + path("b.png") + " --max-rmse 0.49").status, 1);
  EXPECT_EQ(run(path("a.png") + " " + path("b.png") + " --max-differing-percent 1").status, 0);
  EXPECT_EQ(run(path("a.png") + " " + path("b.png") + " --max-differing-percent 0.5").status, 1);
  EXPECT_EQ(run(path("a.png") + " " + path("b.png") + " --threshold 10").status, 0);
  EXPECT_EQ(run(path("a.png") + " " + path("b.png") + " --threshold 9").status, 1);
}

TEST_F(ImageDiffCli, JsonOutputCarriesTheFigures) {
  const CliResult r = run(path("a.png") + " " + path("b.png") + " --json --rgb");
  EXPECT_EQ(r.status, 1) << r.err;
  // RGB only: sqrt(100 / 300).
  EXPECT_NE(r.out.find("\"rmse\": 0.577350"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"channels\": \"RGB\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"max_abs_diff\": {\"r\": 10, \"g\": 0, \"b\": 0, \"a\": 0}"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"differing_pixels\": 1,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"pass\": false"), std::string::npos) << r.out;
  const CliResult same = run(path("a.png") + " " + path("a.png") + " --json");
  EXPECT_NE(same.out.find("\"psnr_db\": null, \"identical\": true"), std::string::npos) << same.out;
}

TEST_F(ImageDiffCli, WritesADiffImage) {
  const CliResult r = run(path("a.png") + " " + path("b.png") + " --diff " + path("diff.png"));
  EXPECT_EQ(r.status, 1) << r.err;
  Image diff;
  std::string error;
  ASSERT_TRUE(load_png(path("diff.png"), diff, error)) << error;
  ASSERT_EQ(diff.width, 10u);
  EXPECT_EQ(diff.pixel(3, 4)[0], 255);
  EXPECT_EQ(diff.pixel(3, 4)[1], 0);
  EXPECT_EQ(diff.pixel(0, 0)[0], diff.pixel(0, 0)[1]);  // grey elsewhere
}

TEST_F(ImageDiffCli, ErrorsExitTwoWithAMessage) {
  CliResult r = run(path("a.png") + " " + path("small.png"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("size mismatch"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("10x10"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("10x9"), std::string::npos) << r.err;

  std::ofstream(path("junk.png")) << "this is not a png";
  r = run(path("a.png") + " " + path("junk.png"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("junk.png"), std::string::npos) << r.err;

  EXPECT_EQ(run(path("a.png") + " " + path("nonexistent.png")).status, 2);
  EXPECT_EQ(run(path("a.png")).status, 2);
  EXPECT_EQ(run(path("a.png") + " " + path("b.png") + " --threshold x").status, 2);
  EXPECT_EQ(run(path("a.png") + " " + path("b.png") + " --bogus").status, 2);
}

}  // namespace
}  // namespace mosaic::imagediff
