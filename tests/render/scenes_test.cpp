// Every example scene loads, builds and renders at a tiny size.
#include "render_test_util.h"

#include "scene/scene_parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace ct {
namespace {

TEST(ExampleScenes, EachLoadsAndRendersAtATinySize) {
  const std::filesystem::path dir = std::filesystem::path(CT_SOURCE_DIR) / "scenes";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    SCOPED_TRACE(entry.path().filename().string());
    SceneDesc desc = loadScene(entry.path().string());
    desc.film.width = 32;
    desc.film.height = 18;
    desc.film.spp = 1;
    const RenderResult res = test::buildAndRender(desc);
    EXPECT_FALSE(res.stats.interrupted);
    int covered = 0;
    for (int y = 0; y < 18; ++y) {
      for (int x = 0; x < 32; ++x) {
        const PixelValue& p = res.film.at(x, y);
        ASSERT_TRUE(std::isfinite(p.color.x) && std::isfinite(p.color.y) && std::isfinite(p.color.z));
        if (p.alpha > 0.5f) ++covered;
      }
    }
    EXPECT_GT(covered, 0) << "nothing of the scene is in view";
  }
  EXPECT_GE(count, 10);
}

}  // namespace
}  // namespace ct
