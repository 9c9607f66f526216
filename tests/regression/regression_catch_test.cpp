// The regression thresholds catch what they must: modified copies of every reference
// (a 1-pixel-wide line, a 2 % brightness shift, a NaN pixel) and a curve moved by one
// pixel fail `curvetrace diff` with the manifest's options, while an unmodified copy
// and renders with another thread count or tile size pass at zero tolerance.

#include "regression_cases.h"

#include "geometry/traceable_scene.h"
#include "image/image_io.h"
#include "render/output.h"
#include "render/renderer.h"
#include "scene/scene_parser.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ct::regression {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kZeroTolerance = {"--metric", "pixels", "--fail", "0", "--failpercent", "0",
                                                 "--hardfail", "0", "--warn", "0", "--warnpercent", "0"};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int run(const std::vector<std::string>& args) {
  std::string cmd = quote(CT_CURVETRACE_EXE);
  for (const std::string& a : args) cmd += " " + quote(a);
  cmd += " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int diffExit(const std::string& a, const std::string& b, const std::vector<std::string>& options) {
  std::vector<std::string> args = {"diff", a, b, "-q"};
  args.insert(args.end(), options.begin(), options.end());
  return run(args);
}

fs::path outDir(const std::string& sub) {
  const fs::path d = fs::path(CT_REGRESSION_OUT) / sub;
  fs::create_directories(d);
  return d;
}

std::string reference(const CaseThresholds& c) { return std::string(CT_REGRESSION_REFS) + "/" + c.name + ".exr"; }

const CaseThresholds& caseNamed(const std::string& name) {
  for (const CaseThresholds& c : kCases) {
    if (c.name == name) return c;
  }
  throw std::runtime_error("no manifest case " + name);
}

/// The RGB channel indices of an image (every image of the suite has them).
std::vector<int> rgb(const Image& img) {
  std::vector<int> idx;
  for (const char* n : {"R", "G", "B"}) idx.push_back(img.channelIndex(n));
  for (const int i : idx) EXPECT_GE(i, 0);
  return idx;
}

bool usesMetric(const std::vector<std::string>& args, const std::string& metric) {
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--metric" && args[i + 1] == metric) return true;
  }
  return false;
}

enum class Thresholds { SameIsa, CrossIsa, CrossIsaPixelMetricOnly };

/// For every reference: a copy changed by `modify` must get `expected` from curvetrace diff
/// with the case's manifest options (its "diff" or its "diff_cross_isa" options).
void expectEveryCase(const std::string& what, const std::function<void(Image&)>& modify, int expected,
                     Thresholds which = Thresholds::SameIsa) {
  ASSERT_FALSE(kCases.empty());
  const fs::path dir = outDir("catch");
  int checked = 0;
  for (const CaseThresholds& c : kCases) {
    const std::vector<std::string>& args = which == Thresholds::SameIsa ? c.diffArgs : c.crossIsaArgs;
    // A FLIP-gated case (strand_field across ISAs) is blind to a faint line by design.
    if (which == Thresholds::CrossIsaPixelMetricOnly && !usesMetric(args, "pixels")) continue;
    Image img = readImage(reference(c));
    modify(img);
    const std::string copy = (dir / (c.name + "." + what + ".exr")).string();
    writeImage(copy, img, WriteOptions{false, {}});  // float: the change is kept exactly
    EXPECT_EQ(diffExit(reference(c), copy, args), expected) << what << " of " << c.name;
    ++checked;
  }
  // Only the dense-hair cases are FLIP-gated across ISAs; the rest of the suite must be checked.
  EXPECT_GE(checked, static_cast<int>(kCases.size()) * 3 / 4);
}

void addLine(Image& img) {
  // A faint vertical line one pixel wide: +0.02 (5x the loosest fail threshold) in one column.
  const std::vector<int> ch = rgb(img);
  for (int y = 0; y < img.height; ++y) {
    for (const int c : ch) img.at(img.width / 3, y, c) += 0.02f;
  }
}

void brighten(Image& img) {
  const std::vector<int> ch = rgb(img);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      for (const int c : ch) img.at(x, y, c) *= 1.02f;
    }
  }
}

void addNan(Image& img) {
  img.at(img.width / 2, img.height / 2, rgb(img)[1]) = std::numeric_limits<float>::quiet_NaN();
}

TEST(RegressionCatch, UnmodifiedCopyPasses) {
  expectEveryCase("copy", [](Image&) {}, 0);
}

TEST(RegressionCatch, OnePixelWideLineFails) { expectEveryCase("line", addLine, 2); }

TEST(RegressionCatch, TwoPercentBrightnessShiftFails) { expectEveryCase("bright", brighten, 2); }

TEST(RegressionCatch, NanPixelFails) { expectEveryCase("nan", addNan, 2); }

TEST(RegressionCatch, CrossIsaThresholdsStillCatchTheChanges) {
  expectEveryCase("x_line", addLine, 2, Thresholds::CrossIsaPixelMetricOnly);
  expectEveryCase("x_bright", brighten, 2, Thresholds::CrossIsaPixelMetricOnly);
  expectEveryCase("x_nan", addNan, 2, Thresholds::CrossIsa);
}

/// Render arguments of a case as the suite uses them (1 thread), plus extra options.
std::vector<std::string> renderArgs(const CaseThresholds& c, const std::string& out,
                                    const std::vector<std::string>& extra) {
  std::vector<std::string> a = {"render", std::string(CT_SOURCE_DIR) + "/" + c.file, "-o", out,
                                "--res", std::to_string(c.width) + "x" + std::to_string(c.height),
                                "--spp", std::to_string(c.spp), "--seed", std::to_string(c.seed), "--quiet"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

TEST(RegressionCatch, CurveMovedByOnePixelFails) {
  // uniform_bspline: orthographic camera 3.6 units high on 90 rows, so one pixel is
  // 3.6 / 90 = 0.04 units; the control points (from scenes/uniform_bspline.json) move up by that.
  const CaseThresholds& c = caseNamed("uniform_bspline");
  ASSERT_EQ(c.height, 90);
  const fs::path dir = outDir("catch");
  const std::string same = (dir / "bspline_same.exr").string(), moved = (dir / "bspline_moved.exr").string();
  const std::string points = "/curves/0/points=[[0,0.04],[0.8,1.94],[1.8,0.24],[2.6,2.04],[3.4,0.14],[4.2,1.84],[5,0.44]]";
  const std::string original = "/curves/0/points=[[0,0],[0.8,1.9],[1.8,0.2],[2.6,2.0],[3.4,0.1],[4.2,1.8],[5,0.4]]";
  // Control: setting the original points through the same path reproduces the reference.
  ASSERT_EQ(run(renderArgs(c, same, {"--threads", "1", "--set", original})), 0);
  EXPECT_EQ(diffExit(reference(c), same, c.diffArgs), 0);
  ASSERT_EQ(run(renderArgs(c, moved, {"--threads", "1", "--set", points})), 0);
  EXPECT_EQ(diffExit(reference(c), moved, c.diffArgs), 2);
}

bool samePixels(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

TEST(RegressionInvariance, ThreadCountDoesNotChangeTheImage) {
  for (const char* name : {"spiral", "uniform_bspline"}) {
    const CaseThresholds& c = caseNamed(name);
    const fs::path dir = outDir("invariance");
    const std::string one = (dir / (c.name + ".t1.exr")).string(), two = (dir / (c.name + ".t2.exr")).string();
    ASSERT_EQ(run(renderArgs(c, one, {"--threads", "1"})), 0);
    ASSERT_EQ(run(renderArgs(c, two, {"--threads", "2"})), 0);
    EXPECT_EQ(diffExit(one, two, kZeroTolerance), 0) << name;
    EXPECT_TRUE(samePixels(readImage(one), readImage(two))) << name;
  }
}

TEST(RegressionInvariance, TileSizeDoesNotChangeTheImage) {
  const CaseThresholds& c = caseNamed("spiral");
  SceneDesc desc = loadScene(std::string(CT_SOURCE_DIR) + "/" + c.file);
  desc.film.width = c.width;
  desc.film.height = c.height;
  desc.film.spp = c.spp;
  desc.film.seed = c.seed;
  // The options the CLI's render of this case uses (its split depends on the rays it traces).
  const GeometryOptions geo = geometryOptionsFor(desc, 2);
  const auto scene = TraceableScene::build(desc, geo, [](const std::string&) {});
  const fs::path dir = outDir("invariance");
  std::vector<std::string> files;
  for (const int tile : {16, 5, 64}) {  // the default, one that divides nothing, one larger than the image rows
    RenderOptions ro;
    ro.threads = 2;
    ro.tileSize = tile;
    const RenderResult r = renderScene(desc, *scene, ro);
    files.push_back((dir / ("spiral.tile" + std::to_string(tile) + ".exr")).string());
    writeFilm(files.back(), r.film, desc, OutputInfo{scene->stats().isa, false});
  }
  for (std::size_t i = 1; i < files.size(); ++i) {
    EXPECT_EQ(diffExit(files[0], files[i], kZeroTolerance), 0) << files[i];
    EXPECT_TRUE(samePixels(readImage(files[0]), readImage(files[i]))) << files[i];
  }
  // And the CLI render (1 thread, 16-pixel tiles) matches the reference exactly.
  EXPECT_EQ(diffExit(reference(c), files[0], kZeroTolerance), 0);
}

}  // namespace
}  // namespace ct::regression
