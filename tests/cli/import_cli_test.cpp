// `curvetrace import`, run as a process: a HAIR file written here becomes a scene
// that loads (curves through the file's points) and renders; --link, --max-strands and
// a pbrt input; a broken file exits 1 with the byte offset and leaves no output.

#include "scene/hair_file.h"
#include "scene/scene_parser.h"
#include "support/shell_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using ct::test::shellQuote;
using Result = ct::test::ShellResult;

class ImportCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = ct::test::freshTestDir("ct_import_");
    // 4 strands of 3 segments on a grid, hanging down in -y, thickness 0.02.
    m_hair.hairCount = 4;
    m_hair.pointCount = 16;
    m_hair.arrays = ct::kHairPoints | ct::kHairThickness;
    m_hair.defaultSegments = 3;
    for (int s = 0; s < 4; ++s)
      for (int i = 0; i < 4; ++i) {
        m_hair.points.push_back({0.3f * static_cast<float>(s), -0.25f * static_cast<float>(i),
                                 0.05f * static_cast<float>(i * i)});
        m_hair.thickness.push_back(0.02f);
      }
    std::ofstream(path("model.hair"), std::ios::binary) << ct::serializeHair(m_hair);
  }
  void TearDown() override { fs::remove_all(m_dir); }

  fs::path path(const std::string& name) const { return m_dir / name; }

  Result run(const std::string& args) const {
    return ct::test::runShell(shellQuote(CT_CURVETRACE_EXE) + " " + args, m_dir);
  }

  fs::path m_dir;
  ct::HairFile m_hair;
};

TEST_F(ImportCommand, HairBecomesARenderableScene) {
  const Result r = run("import " + shellQuote(path("model.hair")) + " -o " + shellQuote(path("scene.json")));
  ASSERT_EQ(r.status, 0) << r.err;
  const ct::SceneDesc s = ct::loadScene(path("scene.json").string());
  ASSERT_EQ(s.curves.size(), 4u);
  const ct::Curve& c = *s.curves[2].curve;
  const std::vector<double> t = c.controlParams();
  ASSERT_EQ(t.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const auto& p = m_hair.points[static_cast<std::size_t>(8 + i)];
    EXPECT_LT(glm::length(c.position(t[static_cast<std::size_t>(i)]) - ct::Vec3(p[0], p[1], p[2])), 1e-7);
  }
  EXPECT_DOUBLE_EQ(static_cast<float>(s.curves[0].radius.values[0]), 0.01f);
  // The camera sees the model: its look-at point is the centre of the points' bounds.
  EXPECT_NEAR(s.camera.lookAt.x, 0.45, 1e-6);
  EXPECT_NEAR(s.camera.lookAt.y, -0.375, 1e-6);
  const Result render = run("render " + shellQuote(path("scene.json")) + " --res 32x24 --spp 1 -q -o " +
                            shellQuote(path("out.png")));
  EXPECT_EQ(render.status, 0) << render.err;
  EXPECT_TRUE(fs::exists(path("out.png")));
}

TEST_F(ImportCommand, LinkAndMaxStrands) {
  const Result r = run("import " + shellQuote(path("model.hair")) + " -o " + shellQuote(path("linked.json")) +
                       " --link --max-strands 2 --radius-scale 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const ct::SceneDesc s = ct::loadScene(path("linked.json").string());
  ASSERT_EQ(s.curves.size(), 2u);  // strands 0 and 2 of 4
  EXPECT_EQ(s.curves[1].name, "imported/1");
  EXPECT_NEAR(s.curves[1].curve->position(0.0).x, 0.6, 1e-7);
  EXPECT_NEAR(s.curves[1].radius.values[0], 0.02, 1e-9);
}

TEST_F(ImportCommand, PbrtCurves) {
  std::ofstream(path("c.pbrt")) << "WorldBegin\nShape \"curve\" \"point3 P\" [0 0 0 1 1 0 2 1 0 3 0 0]"
                                   " \"string type\" \"cylinder\" \"float width\" 0.1\n";
  const Result r = run("import " + shellQuote(path("c.pbrt")) + " -o " + shellQuote(path("p.json")));
  ASSERT_EQ(r.status, 0) << r.err;
  const ct::SceneDesc s = ct::loadScene(path("p.json").string());
  ASSERT_EQ(s.curves.size(), 1u);
  EXPECT_EQ(s.curves[0].curve->kind(), "bezier");
  // Cubic Bezier at 1/2: (b0 + 3 b1 + 3 b2 + b3) / 8 = (1.5, 0.75, 0).
  EXPECT_LT(glm::length(s.curves[0].curve->position(0.5) - ct::Vec3(1.5, 0.75, 0.0)), 1e-12);
  EXPECT_DOUBLE_EQ(s.curves[0].radius.values[0], 0.05);
}

TEST_F(ImportCommand, BrokenFileFailsWithoutOutput) {
  std::string bytes = ct::serializeHair(m_hair);
  bytes.resize(bytes.size() - 3);
  std::ofstream(path("bad.hair"), std::ios::binary) << bytes;
  const Result r = run("import " + shellQuote(path("bad.hair")) + " -o " + shellQuote(path("bad.json")));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("byte 320 (thickness array): truncated"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("bad.json")));
  const Result f = run("import " + shellQuote(path("model.hair")) + " -o x.json --format obj");
  EXPECT_NE(f.status, 0);
}

}  // namespace
