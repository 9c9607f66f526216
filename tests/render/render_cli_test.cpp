// The `curvetrace render` subcommand end to end: outputs, overrides and errors (Ctrl-C: tests/cli/signal_test.cpp).
#include "image/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace ct {
namespace {

namespace fs = std::filesystem;

fs::path outDir() {
  const fs::path d = fs::path(CT_BINARY_DIR) / "render-cli-test-out";
  fs::create_directories(d);
  return d;
}

/// A tiny scene: one round curve seen by an orthographic camera.
std::string writeScene(const std::string& name, const std::string& integrator) {
  const fs::path p = outDir() / name;
  std::ofstream(p) << R"({
  "camera": {"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "height": 2},
  "film": {"resolution": [40, 30], "spp": 2},
  "integrator": )" << integrator
                   << R"(,
  "background": [0.2, 0.3, 0.4],
  "curves": [{"type": "bezier", "points": [[-1, -0.5, 0], [-0.3, 1, 0], [0.3, -1, 0], [1, 0.5, 0]], "radius": 0.08}]
})";
  return p.string();
}

int run(const std::string& args) {
  const std::string cmd = std::string(CT_CURVETRACE_EXE) + " " + args + " 2>/dev/null >/dev/null";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RenderCli, WritesEveryOutputWithOverridesAndMetadata) {
  const std::string scene = writeScene("cli_basic.json", R"({"type": "debug", "debug": "t"})");
  const std::string exr = (outDir() / "basic.exr").string(), png = (outDir() / "basic.png").string();
  fs::remove(exr);
  fs::remove(png);
  ASSERT_EQ(run("render " + scene + " -o " + exr + " -o " + png +
                " --res 24x12 --spp 3 --seed 7 --threads 1 --quiet --set /film/half_float=false"),
            0);
  const Image img = readImage(exr);
  EXPECT_EQ(img.width, 24);  // --res wins over the file's 40x30
  EXPECT_EQ(img.height, 12);
  EXPECT_EQ(readImageAttribute(exr, "curvetrace:spp"), "3");
  EXPECT_EQ(readImageAttribute(exr, "curvetrace:seed"), "7");
  EXPECT_EQ(readImageAttribute(exr, "curvetrace:integrator"), "debug:t");
  EXPECT_TRUE(fs::exists(png));
  // The background is exact in the linear EXR (float pixels because of --set).
  EXPECT_FLOAT_EQ(img.at(0, 0, img.channelIndex("B")), 0.4f);
}

TEST(RenderCli, BadArgumentsFailWithoutWriting) {
  const std::string scene = writeScene("cli_bad.json", R"({"type": "ao"})");
  const std::string out = (outDir() / "bad.png").string();
  fs::remove(out);
  EXPECT_EQ(run("render " + scene + " -o " + out + " --res 10by10"), 1);
  EXPECT_EQ(run("render " + scene + " -o " + (outDir() / "bad.bmp").string()), 1);
  EXPECT_EQ(run("render " + scene + " -o " + out + " --set /film/spp=0"), 1);
  EXPECT_EQ(run("render " + (outDir() / "missing.json").string() + " -o " + out), 1);
  EXPECT_FALSE(fs::exists(out));
}

/// Runs curvetrace with `args` and returns its standard output ("" when it fails).
std::string stdoutOf(const std::string& args) {
  const fs::path out = outDir() / "stdout.txt";
  const std::string cmd = std::string(CT_CURVETRACE_EXE) + " " + args + " 2>/dev/null >" + out.string();
  const int status = std::system(cmd.c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "";
  std::ifstream in(out);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RenderCli, TheRaysOfARenderDecideHowFinelyLongSegmentsAreSplitAndItSaysSo) {
  // A straight segment of length 2 and radius 0.013 asks for ceil(2 / (16 x 0.013)) = 10
  // pieces: 9 extra. 3x3 pixels at 1 spp trace 9 debug rays, a budget of 0.3 x 9 = 2.7 pieces.
  const fs::path scene = outDir() / "cli_budget.json";
  std::ofstream(scene) << R"({
  "camera": {"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "height": 2},
  "film": {"resolution": [3, 3], "spp": 1},
  "integrator": {"type": "debug"},
  "geometry": {"split_pieces_per_ray": 0.3},
  "curves": [{"type": "bezier", "points": [[-1, 0, 0], [-0.333333333333, 0, 0], [0.333333333333, 0, 0], [1, 0, 0]],
              "radius": 0.013}]
})";
  const std::string png = (outDir() / "budget.png").string();
  const std::string one = stdoutOf("render " + scene.string() + " -o " + png + " --threads 1");
  EXPECT_NE(one.find("(1 curve segments, 1 traced,"), std::string::npos) << one;
  EXPECT_NE(one.find("1 segments drawn whole"), std::string::npos) << one;
  // 4 frames of a static scene share one build, so its budget is 4 x 9 x 0.3 = 10.8: all 10 pieces.
  const std::string frames =
      stdoutOf("render " + scene.string() + " -o " + (outDir() / "budget_%d.png").string() + " --frames 0:3 --threads 1");
  EXPECT_NE(frames.find("(1 curve segments, 10 traced,"), std::string::npos) << frames;
  EXPECT_EQ(frames.find("drawn whole"), std::string::npos) << frames;
  // Without a budget the rule alone decides.
  const std::string unlimited =
      stdoutOf("render " + scene.string() + " -o " + png + " --threads 1 --set /geometry/split_pieces_per_ray=0");
  EXPECT_NE(unlimited.find("(1 curve segments, 10 traced,"), std::string::npos) << unlimited;
  // Path traced at 20x20 pixels: 3 x 400 rays pay for the 15 extra pieces of a quarter of the
  // ratio (16 pieces, the most per segment) within the refinement's budget of 0.05 x 1200 = 60.
  const std::string path = " --threads 1 --res 20x20 --set '/integrator={\"type\": \"path\"}'";
  const std::string many = stdoutOf("render " + scene.string() + " -o " + png + path);
  EXPECT_NE(many.find("(1 curve segments, 16 traced,"), std::string::npos) << many;
  EXPECT_NE(many.find("pieces of 4 radii instead of 16"), std::string::npos) << many;
  // The debug view is not refined unless the scene asks.
  const std::string debug = stdoutOf("render " + scene.string() + " -o " + png + " --threads 1 --res 20x20");
  EXPECT_NE(debug.find("(1 curve segments, 10 traced,"), std::string::npos) << debug;
  const std::string asked = stdoutOf("render " + scene.string() + " -o " + png +
                                     " --threads 1 --res 20x20 --set /geometry/split_refine_pieces_per_ray=0.05");
  EXPECT_NE(asked.find("(1 curve segments, 16 traced,"), std::string::npos) << asked;
  // A ratio the scene sets is used as given.
  const std::string given = stdoutOf("render " + scene.string() + " -o " + png + path +
                                     " --set /geometry/split_length_ratio=16");
  EXPECT_NE(given.find("(1 curve segments, 10 traced,"), std::string::npos) << given;
  EXPECT_EQ(given.find("instead of"), std::string::npos) << given;
  // Chords: a straight piece with evenly spaced points needs one, so the 10 pieces are 10 chords.
  const std::string chords = stdoutOf("render " + scene.string() + " -o " + png + " --threads 1 --res 20x20" +
                                      " --set /geometry/chord_tolerance=0.05");
  EXPECT_NE(chords.find("(10 of them traced as 10 round linear chords within 0.05 of the radius and 0.1 pixel;"),
            std::string::npos)
      << chords;
  // A bent segment needs more chords than pieces; 3x3 debug rays at 0.1 chords per ray pay for
  // at most 0.9 extra chords, so it stays exact, and 0 means no limit.
  const std::string bent = " --threads 1 --res 3x3 --set '/curves/0/points=[[-1,0,0],[-0.3,0.05,0],[0.3,-0.05,0],[1,0,0]]'";
  const std::string exact = stdoutOf("render " + scene.string() + " -o " + png + bent +
                                     " --set /geometry/chords_per_ray=0.1");
  EXPECT_NE(exact.find("round curves traced exact: their "), std::string::npos) << exact;
  EXPECT_EQ(exact.find("round linear chords"), std::string::npos) << exact;
  const std::string noLimit = stdoutOf("render " + scene.string() + " -o " + png + bent +
                                         " --set /geometry/chords_per_ray=0");
  EXPECT_NE(noLimit.find("round linear chords"), std::string::npos) << noLimit;
}

}  // namespace
}  // namespace ct
