// curvetrace and its image module (src/image/image_module.h), end to end. Commands that
// need no image (--version, --help, sample, import, batch --dry-run) never load it: they
// succeed with CURVETRACE_IMAGE_MODULE naming a file that does not exist, and the dynamic
// loader's own trace (LD_DEBUG=files) shows neither the module nor OpenImageIO. Commands
// that write images fail with that setting before writing anything, naming the path.
#include "support/shell_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using ct::test::readFile;
using ct::test::shellQuote;
using Result = ct::test::ShellResult;

constexpr const char* kMissingModule = "/nonexistent/curvetrace_oiio.so";

class ImageModuleCli : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = ct::test::freshTestDir("ct_module_cli_");
    fs::create_directories(m_dir / "out");
    std::ofstream(path("scene.json")) << R"({
      "camera": {"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "height": 2},
      "film": {"resolution": [32, 24], "spp": 1},
      "integrator": {"type": "debug", "debug": "normal"},
      "curves": [{"type": "bezier", "points": [[-1, 0, 0], [-0.3, 1, 0], [0.3, -1, 0], [1, 0, 0]], "radius": 0.1}]
    })";
    std::ofstream(path("sheet.json"))
        << R"({"base": "scene.json", "columns": 2, "cell_size": [32, 24],
      "cells": [{"caption": "a"}, {"caption": "b"}]})";
    std::ofstream(path("c.pbrt"))
        << "WorldBegin\nShape \"curve\" \"point3 P\" [0 0 0 1 1 0 2 1 0 3 0 0]"
           " \"float width\" [0.1]\n";
  }
  void TearDown() override { fs::remove_all(m_dir); }

  fs::path path(const std::string& name) const { return m_dir / name; }

  /// curvetrace `args` with `env` ("NAME=value ...") in front; stdout and stderr captured.
  Result run(const std::string& env, const std::string& args) const {
    return ct::test::runShell(env + " " + shellQuote(CT_CURVETRACE_EXE) + " " + args, m_dir);
  }
  /// Run with the module pointed at a file that does not exist, the loader tracing its files.
  Result runWithoutModule(const std::string& args) const {
    return run(std::string("LD_DEBUG=files CURVETRACE_IMAGE_MODULE=") + kMissingModule, args);
  }

  std::vector<std::string> outFiles() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(m_dir / "out"))
      names.push_back(e.path().filename().string());
    return names;
  }

 private:
  fs::path m_dir;
};

/// What LD_DEBUG=files prints when a process loads the module or OIIO.
bool loadedImageCode(const Result& r) {
  return r.err.find("curvetrace_oiio") != std::string::npos ||
         r.err.find("OpenImageIO") != std::string::npos;
}

}  // namespace

TEST_F(ImageModuleCli, CommandsWithoutImagesNeverLoadTheModule) {
  const std::string scene = shellQuote(path("scene.json"));
  const std::vector<std::string> commands = {
      "--version",
      "--help",
      "render --help",
      "sample " + scene + " --samples 5",
      "sample " + scene + " --at 0,0.5 --format json",
      "import " + shellQuote(path("c.pbrt")) + " -o " + shellQuote(path("out/imported.json")),
      "batch " + scene + " --out-dir " + shellQuote(path("out/batch")) + " --dry-run",
  };
  for (const std::string& args : commands) {
    const Result r = runWithoutModule(args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err.substr(0, 2000);
    EXPECT_FALSE(loadedImageCode(r)) << args;
    EXPECT_NE(r.err.find("file="), std::string::npos) << args << ": LD_DEBUG=files printed nothing";
  }
  EXPECT_TRUE(fs::exists(path("out/imported.json")));
}

TEST_F(ImageModuleCli, RenderLoadsTheModuleBesideTheExecutable) {
  // The positive control of the test above: here the loader's trace shows the module.
  const Result r = run("LD_DEBUG=files", "render " + shellQuote(path("scene.json")) + " -o " +
                                             shellQuote(path("out/a.png")) + " -q");
  EXPECT_EQ(r.status, 0) << r.err.substr(0, 2000);
  EXPECT_TRUE(loadedImageCode(r));
  const std::string beside =
      (fs::path(CT_CURVETRACE_EXE).parent_path() / "curvetrace_oiio.so").string();
  EXPECT_NE(r.err.find(beside), std::string::npos) << "module not loaded from " << beside;
  EXPECT_EQ(outFiles(), std::vector<std::string>{"a.png"});
}

TEST_F(ImageModuleCli, ImageCommandsWithoutTheModuleFailNamingItAndWriteNothing) {
  const std::string scene = shellQuote(path("scene.json"));
  const std::string out = shellQuote(path("out/image.png"));
  const std::vector<std::string> commands = {
      "render " + scene + " -o " + out + " -o " + shellQuote(path("out/image.exr")) + " -q",
      "render " + scene + " -o " + out + " --frames 0:1 -q",
      "sheet " + shellQuote(path("sheet.json")) + " -o " + out + " -q",
      "plot-basis bezier --res 64x40 --spp 1 -o " + out + " -q",
  };
  for (const std::string& args : commands) {
    const Result r = runWithoutModule(args);
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_NE(r.err.find("curvetrace: error: cannot load the image module"), std::string::npos)
        << args << "\n"
        << r.err.substr(0, 2000);
    EXPECT_NE(r.err.find(kMissingModule), std::string::npos) << args;
    EXPECT_EQ(outFiles(), std::vector<std::string>{}) << args;
  }
}

TEST_F(ImageModuleCli, BatchAndDiffReportAMissingModuleAsTheirFailures) {
  // batch: the input fails with the loader's message (exit 1), and no image is written.
  Result r = runWithoutModule("batch " + shellQuote(path("scene.json")) + " --out-dir " +
                              shellQuote(path("out")) + " -q");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(kMissingModule), std::string::npos) << r.err.substr(0, 2000);
  EXPECT_FALSE(fs::exists(path("out/scene.png")));
  const std::string manifest = readFile(path("out/manifest.json"));
  EXPECT_NE(manifest.find("\"failed\""), std::string::npos) << manifest;
  EXPECT_NE(manifest.find(kMissingModule), std::string::npos) << manifest;

  // diff: a file error (exit 4) naming the module.
  const Result rendered =
      run("", "render " + shellQuote(path("scene.json")) + " -o " + shellQuote(path("a.exr")) + " -q");
  ASSERT_EQ(rendered.status, 0) << rendered.err;
  r = runWithoutModule("diff " + shellQuote(path("a.exr")) + " " + shellQuote(path("a.exr")));
  EXPECT_EQ(r.status, 4);
  EXPECT_NE(r.err.find(kMissingModule), std::string::npos) << r.err.substr(0, 2000);
}
