// Every shipped scene file parses, and its curves evaluate to finite points.

#include "scene/scene_parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

TEST(ExampleScenes, EveryShippedSceneLoads) {
  const std::filesystem::path dir = std::filesystem::path(CT_SOURCE_DIR) / "scenes";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    ct::SceneDesc s;
    ASSERT_NO_THROW(s = ct::loadScene(entry.path().string())) << entry.path();
    EXPECT_FALSE(s.curves.empty());
    for (const ct::CurveDesc& c : s.curves) {
      const ct::Interval d = c.curve->domain();
      const ct::Vec3 p = c.curve->position(0.5 * (d.lo + d.hi));
      EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << c.name;
    }
  }
  EXPECT_GE(count, 10);
  EXPECT_TRUE(std::filesystem::exists(dir / "showcase.json"));
}
