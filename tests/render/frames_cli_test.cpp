// `curvetrace render --frames`: the files a sequence writes, and that each frame
// equals a single render of that frame.
#include "image/image_io.h"
#include "support/shell_run.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>

#include <csignal>

namespace ct {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(CT_BINARY_DIR) / "frames-cli-test-out" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A camera flying a Catmull-Rom path over two seconds past a curve and a ball thrown
/// through the shutter of every frame.
std::string writeScene(const fs::path& dir) {
  const fs::path p = dir / "flight.json";
  std::ofstream(p) << R"({
  "camera": {"fov": 40, "look_at": [0, 0, 0], "shutter": [0, 0.04],
             "path": {"type": "catmull_rom", "points": [[-3, 1, 6], [0, 1.5, 5], [3, 1, 6], [4, 0.5, 3]]},
             "path_time": [0, 2]},
  "animation": {"fps": 4},
  "film": {"resolution": [32, 24], "spp": 2, "seed": 3},
  "integrator": {"type": "debug", "debug": "normal"},
  "curves": [{"type": "bezier", "points": [[-1, -0.5, 0], [-0.3, 1, 0], [0.3, -1, 0], [1, 0.5, 0]], "radius": 0.08}],
  "objects": [{"type": "sphere", "radius": 0.2,
               "motion": {"path": {"type": "ballistic", "p0": [-1, 0, 0.5], "v0": [1, 3, 0], "duration": 2}}}]
})";
  return p.string();
}

/// curvetrace's exit status (-1: killed by a signal). When it is not 0 its stderr is
/// printed, so that a failure seen only in CI says what curvetrace said.
int run(const std::string& args) {
  // Where runShell keeps the output while the command runs; removed when the process ends.
  struct Scratch {
    fs::path dir = fs::temp_directory_path() / ("ct-frames-cli-" + std::to_string(::getpid()));
    Scratch() { fs::create_directories(dir); }
    ~Scratch() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  };
  static const Scratch scratch;
  const test::ShellResult r = test::runShell(std::string(CT_CURVETRACE_EXE) + " " + args, scratch.dir);
  if (r.status != 0) std::cerr << "curvetrace " << args << ": exit " << r.status << ", stderr:\n" << r.err;
  return r.status;
}

std::set<std::string> filesIn(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

TEST(FramesCli, WritesExactlyTheNumberedFiles) {
  const fs::path dir = freshDir("names");
  const std::string scene = writeScene(dir);
  ASSERT_EQ(run("render " + scene + " --frames 2:6:2 -o " + (dir / "seq.png").string() +
                " --threads 1 --quiet"),
            0);
  EXPECT_EQ(filesIn(dir),
            (std::set<std::string>{"flight.json", "seq.0002.png", "seq.0004.png", "seq.0006.png"}));

  const fs::path sub = freshDir("pattern");
  ASSERT_EQ(
      run("render " + scene + " --frames 0:1 -o " + (sub / "f_%03d.exr").string() + " --quiet"), 0);
  EXPECT_EQ(filesIn(sub), (std::set<std::string>{"f_000.exr", "f_001.exr"}));

  for (const std::string bad : {"5:2", "1", "1:2:0", "a:b", "-1:3"}) {
    EXPECT_NE(run("render " + scene + " --frames " + bad + " -o " + (sub / "x.png").string() +
                  " --quiet"),
              0)
        << bad;
  }
  EXPECT_NE(
      run("render " + scene + " --frames 0:1 -o " + (sub / "x_%d_%d.png").string() + " --quiet"),
      0);
  EXPECT_EQ(filesIn(sub), (std::set<std::string>{"f_000.exr", "f_001.exr"}));  // no stray files
}

TEST(FramesCli, EachFrameEqualsASingleRenderOfThatFrame) {
  const fs::path dir = freshDir("equal");
  const std::string scene = writeScene(dir);
  ASSERT_EQ(run("render " + scene + " --frames 1:3 -o " + (dir / "seq.exr").string() + " --quiet"),
            0);
  for (int frame : {1, 3}) {
    const std::string single = (dir / ("single" + std::to_string(frame) + ".exr")).string();
    ASSERT_EQ(run("render " + scene + " --set /animation/frame=" + std::to_string(frame) + " -o " +
                  single + " --threads 1 --quiet"),
              0);
    const Image a = readImage((dir / ("seq.000" + std::to_string(frame) + ".exr")).string());
    const Image b = readImage(single);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_TRUE(a.pixels == b.pixels) << "frame " << frame;
  }
  // Different frames differ (the camera and the ball move).
  EXPECT_FALSE(readImage((dir / "seq.0001.exr").string()).pixels ==
               readImage((dir / "seq.0002.exr").string()).pixels);
}

TEST(FramesCli, FpsOptionScalesFrameTimes) {
  // Frame 2 at 8 fps is t = 0.25 s, which is frame 1 at the scene's 4 fps.
  const fs::path dir = freshDir("fps");
  const std::string scene = writeScene(dir);
  ASSERT_EQ(
      run("render " + scene + " --frames 2:2 --fps 8 -o " + (dir / "a.exr").string() + " --quiet"),
      0);
  ASSERT_EQ(run("render " + scene + " --set /animation/frame=1 -o " + (dir / "b.exr").string() +
                " --quiet"),
            0);
  EXPECT_TRUE(readImage((dir / "a.0002.exr").string()).pixels ==
              readImage((dir / "b.exr").string()).pixels);
}

TEST(FramesCli, InterruptWritesTheCurrentFramePartiallyAndStops) {
  const fs::path dir = freshDir("interrupt");
  const std::string scene = writeScene(dir);
  const std::string out = (dir / "seq.exr").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string exe = CT_CURVETRACE_EXE;
    execl(exe.c_str(), exe.c_str(), "render", scene.c_str(), "--frames", "0:5", "-o", out.c_str(),
          "--res", "64x64", "--spp", "3000", "--threads", "1", "--quiet",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  sleep(2);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string first = (dir / "seq.0000.exr").string();
  ASSERT_TRUE(fs::exists(first));
  EXPECT_EQ(readImageAttribute(first, "curvetrace:partial"), "true");
  EXPECT_EQ(filesIn(dir), (std::set<std::string>{"flight.json", "seq.0000.exr"}));
}

}  // namespace
}  // namespace ct
