// --set /json/pointer=value, applied to the JSON before validation.

#include "scene_test_support.h"

using ct::Vec3;

namespace {
const char* kScene = R"({
  "film": {"spp": 4, "resolution": [64, 48]},
  "curves": [{"type": "bezier", "points": [[0,0],[1,1]]}]
})";
}

TEST(SceneOverride, ReplacesExistingValues) {
  const ct::SceneDesc s = ct::parseScene(
      kScene, "s.json",
      {{"/film/spp", "32"}, {"/film/resolution/1", "100"}, {"/curves/0/points/1", "[5, 6, 7]"}});
  EXPECT_EQ(s.film.spp, 32);
  EXPECT_EQ(s.film.height, 100);
  EXPECT_EQ(s.curves[0].curve->position(1.0), Vec3(5, 6, 7));
}

TEST(SceneOverride, CreatesMissingMembers) {
  const ct::SceneDesc s = ct::parseScene(
      "{}", "s.json",
      {{"/camera/fov", "25"}, {"/integrator/type", "ao"}, {"/materials/red/color", "[1, 0, 0]"}});
  EXPECT_DOUBLE_EQ(s.camera.fov, 25);
  EXPECT_EQ(s.integrator.type, ct::IntegratorDesc::Type::Ao);  // not JSON -> a string
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[1].color, Vec3(1, 0, 0));
}

TEST(SceneOverride, AppendsWithDashAndParsesObjects) {
  const ct::SceneDesc s =
      ct::parseScene(kScene, "s.json", {{"/curves/-", R"({"type": "circle", "name": "ring"})"}});
  ASSERT_EQ(s.curves.size(), 2u);
  EXPECT_EQ(s.curves[1].name, "ring");
  EXPECT_EQ(s.curves[1].loc.line, 0);  // no file location for values from --set
}

TEST(SceneOverride, ErrorsInOverriddenValuesSaySo) {
  const ct::SceneError e = ct::test::parseError(kScene, {{"/film/spp", "0"}});
  EXPECT_EQ(std::string(e.what()),
            "scene.json: /film/spp: must be between 1 and 65536, got 0 (value set by --set)");
  EXPECT_EQ(e.loc().line, 0);
  // A non-finite number is not JSON, so it arrives as a string and is rejected by type.
  EXPECT_NE(std::string(ct::test::parseError(kScene, {{"/film/spp", "1e999"}}).what())
                .find("/film/spp: expected an integer, got a string (\"1e999\")"),
            std::string::npos);
}

TEST(SceneOverride, OtherLocationsSurvive) {
  // The untouched curve still reports its file position after an override elsewhere.
  const ct::SceneError e =
      ct::test::parseError(kScene, {{"/film/spp", "8"}, {"/curves/0/raduis", "1"}});
  EXPECT_EQ(e.loc().path, "/curves/0/raduis");
  EXPECT_NE(e.detail().find("did you mean `radius`?"), std::string::npos);
  const ct::SceneError f =
      ct::test::parseError(kScene, {{"/film/spp", "8"}, {"/film/resolution/0", "0"}});
  EXPECT_EQ(f.loc().line, 0);
  const ct::SceneError g = ct::test::parseError(R"({"film": {"spp": 4}, "camera": {"fov": 500}})",
                                                {{"/film/spp", "8"}}, "s.json");
  EXPECT_EQ(g.loc().line, 1);
  EXPECT_EQ(g.loc().column,
            ct::test::lineColOf(R"({"film": {"spp": 4}, "camera": {"fov": 500}})", "500").second);
}

TEST(SceneOverride, BadPointers) {
  EXPECT_NE(std::string(ct::test::parseError(kScene, {{"film/spp", "1"}}).what())
                .find("a JSON pointer starts with `/`"),
            std::string::npos);
  EXPECT_NE(std::string(ct::test::parseError(kScene, {{"/curves/5/name", "\"x\""}}).what())
                .find("array index 5 is out of range (/curves has 1 elements)"),
            std::string::npos);
  EXPECT_NE(std::string(ct::test::parseError(kScene, {{"/film/spp/x", "1"}}).what())
                .find("cannot descend into /film/spp, which is a number"),
            std::string::npos);
}

TEST(SceneOverride, ParseArgument) {
  const ct::SceneOverride o = ct::parseSceneOverride("/camera/eye=[0, 1, 2]");
  EXPECT_EQ(o.pointer, "/camera/eye");
  EXPECT_EQ(o.value, "[0, 1, 2]");
  EXPECT_EQ(ct::parseSceneOverride("/a=b=c").value, "b=c");
  EXPECT_THROW(ct::parseSceneOverride("/film/spp"), ct::SceneError);
}
