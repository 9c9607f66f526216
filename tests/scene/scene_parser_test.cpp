// The non-curve sections of a scene: values, defaults, materials, objects.

#include "scene_test_support.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>
#include <vector>

using ct::Vec3;

TEST(SceneParser, EmptySceneHasTheDocumentedDefaults) {
  const ct::SceneDesc s = ct::parseScene("{}", "empty.json");
  EXPECT_EQ(s.file, "empty.json");
  EXPECT_EQ(s.camera.type, ct::CameraDesc::Type::Perspective);
  EXPECT_EQ(s.camera.eye, Vec3(0, 0, 5));
  EXPECT_DOUBLE_EQ(s.camera.fov, 40.0);
  EXPECT_EQ(s.film.width, 640);
  EXPECT_EQ(s.film.height, 360);
  EXPECT_EQ(s.film.spp, 16);
  EXPECT_EQ(s.film.tonemap, ct::Tonemap::Filmic);
  EXPECT_DOUBLE_EQ(s.film.filterRadius, 1.5);
  EXPECT_EQ(s.integrator.type, ct::IntegratorDesc::Type::Path);
  EXPECT_TRUE(s.geometry.split);
  EXPECT_DOUBLE_EQ(s.geometry.splitLengthRatio, 16.0);
  EXPECT_DOUBLE_EQ(s.geometry.splitMaxTurnDegrees, 30.0);
  EXPECT_EQ(s.geometry.splitMaxPieces, 16);
  EXPECT_EQ(s.background, Vec3(0));
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_EQ(s.materials[0].type, ct::MaterialDesc::Type::Diffuse);
  EXPECT_EQ(s.materials[0].color, Vec3(0.8));
  EXPECT_TRUE(s.curves.empty());
  EXPECT_TRUE(s.lights.empty());
}

TEST(SceneParser, CameraFilmIntegrator) {
  const ct::SceneDesc s = ct::parseScene(R"({
    // comments are allowed
    "camera": {"type": "orthographic", "eye": [1, 2, 3], "look_at": [0, 0, 0], "up": [0, 0, 1],
               "fov": 30, "height": 4.5, "aperture": 0.1, "focus_distance": 3},
    "film": {"resolution": [320, 200], "spp": 64, "seed": 18446744073709551615, "exposure": -1.5,
             "tonemap": "clamp", "transparent": true, "filter": "box", "outputs": ["a.exr", "a.png"],
             "aovs": ["depth", "t"], "half_float": false},
    "integrator": {"type": "debug", "debug": "curvature", "max_depth": 3, "ao_distance": 2},
    "background": [0.1, 0.2, 0.3]
  })",
                                         "s.json");
  EXPECT_EQ(s.camera.type, ct::CameraDesc::Type::Orthographic);
  EXPECT_EQ(s.camera.eye, Vec3(1, 2, 3));
  EXPECT_EQ(s.camera.up, Vec3(0, 0, 1));
  EXPECT_DOUBLE_EQ(s.camera.fov, 30);
  EXPECT_DOUBLE_EQ(s.camera.height, 4.5);
  EXPECT_DOUBLE_EQ(s.camera.aperture, 0.1);
  EXPECT_DOUBLE_EQ(s.camera.focusDistance, 3);
  EXPECT_EQ(s.film.width, 320);
  EXPECT_EQ(s.film.height, 200);
  EXPECT_EQ(s.film.spp, 64);
  EXPECT_EQ(s.film.seed, 18446744073709551615ULL);
  EXPECT_DOUBLE_EQ(s.film.exposure, -1.5);
  EXPECT_EQ(s.film.tonemap, ct::Tonemap::Clamp);
  EXPECT_TRUE(s.film.transparent);
  EXPECT_EQ(s.film.filter, ct::PixelFilter::Box);
  EXPECT_DOUBLE_EQ(s.film.filterRadius, 0.5);
  EXPECT_EQ(s.film.outputs, (std::vector<std::string>{"a.exr", "a.png"}));
  EXPECT_EQ(s.film.aovs, (std::vector<ct::Aov>{ct::Aov::Depth, ct::Aov::CurveParam}));
  EXPECT_FALSE(s.film.halfFloat);
  EXPECT_EQ(s.integrator.type, ct::IntegratorDesc::Type::Debug);
  EXPECT_EQ(s.integrator.debug, ct::IntegratorDesc::Debug::Curvature);
  EXPECT_EQ(s.integrator.maxDepth, 3);
  EXPECT_DOUBLE_EQ(s.integrator.aoDistance, 2);
  EXPECT_EQ(s.background, Vec3(0.1, 0.2, 0.3));
}

TEST(SceneParser, GeometrySettings) {
  const ct::SceneDesc s = ct::parseScene(
      R"({"geometry": {"split": false, "split_length_ratio": 4, "split_max_turn": 15, "split_max_pieces": 32,
          "split_pieces_per_ray": 0.05}})",
      "g.json");
  EXPECT_FALSE(s.geometry.split);
  EXPECT_DOUBLE_EQ(s.geometry.splitLengthRatio, 4.0);
  EXPECT_DOUBLE_EQ(s.geometry.splitMaxTurnDegrees, 15.0);
  EXPECT_EQ(s.geometry.splitMaxPieces, 32);
  EXPECT_DOUBLE_EQ(s.geometry.splitPiecesPerRay, 0.05);
  // A ratio the file chooses is used as given: no refinement, unless the file asks for it too.
  ASSERT_TRUE(s.geometry.splitRefinePiecesPerRay.has_value());
  EXPECT_EQ(*s.geometry.splitRefinePiecesPerRay, 0.0);
  EXPECT_DOUBLE_EQ(ct::parseScene(R"({"geometry": {"split_length_ratio": 4, "split_refine_pieces_per_ray": 0.1}})",
                                  "g.json")
                       .geometry.splitRefinePiecesPerRay.value_or(-1.0),
                   0.1);
  EXPECT_DOUBLE_EQ(ct::parseScene(R"({"geometry": {"split_refine_pieces_per_ray": 0.2}})", "g.json")
                       .geometry.splitRefinePiecesPerRay.value_or(-1.0),
                   0.2);
  // Chords by default (within 5 % of the radius and a tenth of a pixel, paid for by 4 chords per ray).
  EXPECT_EQ(s.geometry.chordTolerance, 0.05);
  EXPECT_EQ(s.geometry.chordPixelTolerance, 0.1);
  EXPECT_EQ(s.geometry.chordsPerRay, 4.0);
  const ct::SceneDesc c = ct::parseScene(
      R"({"geometry": {"chord_tolerance": 0, "chord_pixel_tolerance": 0.5, "chords_per_ray": 0}})", "g.json");
  EXPECT_EQ(c.geometry.chordTolerance, 0.0);
  EXPECT_EQ(c.geometry.chordPixelTolerance, 0.5);
  EXPECT_EQ(c.geometry.chordsPerRay, 0.0);
  // Unset: the integrator's default (geometryOptionsFor).
  EXPECT_FALSE(
      ct::parseScene(R"({"geometry": {"split_max_pieces": 8}})", "g.json").geometry.splitRefinePiecesPerRay.has_value());
  for (const char* bad : {R"({"geometry": {"split_max_pieces": 0}})", R"({"geometry": {"split_length_ratio": 0}})",
                          R"({"geometry": {"split_max_turn": 200}})", R"({"geometry": {"split": 1}})",
                          R"({"geometry": {"split_pieces_per_ray": -1}})",
                          R"({"geometry": {"split_refine_pieces_per_ray": -0.1}})",
                          R"({"geometry": {"chord_tolerance": -0.01}})", R"({"geometry": {"chord_tolerance": 2}})",
                          R"({"geometry": {"chord_pixel_tolerance": -1}})", R"({"geometry": {"chords_per_ray": -1}})",
                          R"({"geometry": {"splitt": true}})"}) {
    try {
      ct::parseScene(bad, "g.json");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ct::SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("/geometry"), std::string::npos) << e.what();
    }
  }
}

TEST(SceneParser, GreyBackgroundAndSkyBackground) {
  EXPECT_EQ(ct::parseScene(R"({"background": 0.5})", "s.json").background, Vec3(0.5));
  const ct::SceneDesc s = ct::parseScene(
      R"({"background": {"type": "sky", "horizon_color": [1, 1, 1], "zenith_color": [0.2, 0.4, 1], "intensity": 2}})",
      "s.json");
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].type, ct::LightDesc::Type::Sky);
  EXPECT_EQ(s.lights[0].zenithColor, Vec3(0.2, 0.4, 1));
  EXPECT_DOUBLE_EQ(s.lights[0].intensity, 2);
  // Without a type, a background object is a sky.
  EXPECT_EQ(ct::parseScene(R"({"background": {"zenith_color": 0.5}})", "s.json").lights.at(0).type,
            ct::LightDesc::Type::Sky);
  EXPECT_NE(ct::test::parseError(R"({"background": {"type": "point"}})")
                .detail()
                .find("`sky` or `environment`"),
            std::string::npos);
}

TEST(SceneParser, Lights) {
  const std::string text = R"({"lights": [
    {"type": "distant", "direction": [0, 2, 0], "color": [1, 0.9, 0.8], "intensity": 3, "angle": 1},
    {"type": "point", "position": [1, 2, 3]},
    {"type": "sphere", "position": [0, 4, 0], "radius": 0.25},
    {"type": "quad", "position": [-1, 3, -1], "edge1": [2, 0, 0], "edge2": [0, 0, 2]},
    {"type": "sky", "color": 0.5}
  ]})";
  const ct::SceneDesc s = ct::parseScene(text, "s.json");
  ASSERT_EQ(s.lights.size(), 5u);
  EXPECT_EQ(s.lights[0].type, ct::LightDesc::Type::Distant);
  EXPECT_EQ(s.lights[0].direction, Vec3(0, 1, 0));  // normalised
  EXPECT_EQ(s.lights[0].color, Vec3(1, 0.9, 0.8));
  EXPECT_DOUBLE_EQ(s.lights[0].intensity, 3);
  EXPECT_DOUBLE_EQ(s.lights[0].angle, 1);
  EXPECT_EQ(s.lights[0].loc.path, "/lights/0");
  EXPECT_EQ(s.lights[0].loc.line, ct::test::lineColOf(text, "{\"type\": \"distant\"").first);
  EXPECT_EQ(s.lights[1].position, Vec3(1, 2, 3));
  EXPECT_DOUBLE_EQ(s.lights[2].radius, 0.25);
  EXPECT_EQ(s.lights[3].edge2, Vec3(0, 0, 2));
  EXPECT_EQ(s.lights[4].color, Vec3(0.5));
}

TEST(SceneParser, MaterialsByNameWithDefaultFirst) {
  const ct::SceneDesc s = ct::parseScene(R"({
    "materials": {
      "gold": {"type": "conductor", "color": [1, 0.8, 0.3], "roughness": 0.2},
      "shell": {"type": "plastic", "ior": 1.6},
      "lamp": {"type": "emissive", "emission": 5}
    },
    "objects": [{"type": "sphere", "radius": 2, "center": [0, 1, 0], "material": "lamp"}]})",
                                         "s.json");
  ASSERT_EQ(s.materials.size(), 4u);
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_EQ(s.materials[1].name, "gold");  // file order is kept
  EXPECT_EQ(s.materials[1].type, ct::MaterialDesc::Type::Conductor);
  EXPECT_DOUBLE_EQ(s.materials[1].roughness, 0.2);
  EXPECT_EQ(s.materials[2].name, "shell");
  EXPECT_DOUBLE_EQ(s.materials[2].ior, 1.6);
  EXPECT_EQ(s.materials[3].type, ct::MaterialDesc::Type::Emissive);
  EXPECT_DOUBLE_EQ(s.materials[3].emission, 5);
  EXPECT_EQ(s.objects.at(0).material, 3);
  // A file's own "default" replaces the built-in one, still at index 0.
  const ct::SceneDesc d =
      ct::parseScene(R"({"materials": {"x": {}, "default": {"color": 0.1}}})", "s.json");
  ASSERT_EQ(d.materials.size(), 2u);
  EXPECT_EQ(d.materials[0].name, "default");
  EXPECT_EQ(d.materials[0].color, Vec3(0.1));
  EXPECT_NE(ct::test::parseError(R"({"materials": {"m": {"type": "diffuse", "roughness": 0.1}}})")
                .detail()
                .find("does not apply to a `diffuse` material"),
            std::string::npos);
}

TEST(SceneParser, ObjectsIncludingObjMesh) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ct_scene_parser_mesh";
  std::filesystem::create_directories(dir / "meshes");
  // A unit square as one quad face, written with v/t/n and a negative index.
  std::ofstream(dir / "meshes" / "square.obj")
      << "# square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1 -1/1\n";
  const ct::SceneDesc s = ct::parseScene(R"({"objects": [
      {"type": "sphere", "center": [0, 1, 0], "radius": 0.5},
      {"type": "quad", "corner": [-5, 0, -5], "edge1": [10, 0, 0], "edge2": [0, 0, 10]},
      {"type": "mesh", "file": "meshes/square.obj", "transform": {"translate": [0, 0, 2]}}]})",
                                         (dir / "scene.json").string());
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].type, ct::ObjectDesc::Type::Sphere);
  EXPECT_DOUBLE_EQ(s.objects[0].radius, 0.5);
  EXPECT_EQ(s.objects[1].edge1, Vec3(10, 0, 0));
  const ct::ObjectDesc& m = s.objects[2];
  EXPECT_EQ(m.type, ct::ObjectDesc::Type::Mesh);
  ASSERT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.vertices[2], Vec3(1, 1, 2));
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(m.triangles[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
  std::filesystem::remove_all(dir);
}

TEST(SceneParser, LoadSceneReadsTheFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ct_scene_parser_load";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "x.json").string();
  std::ofstream(path) << R"({"curves": [{"type": "circle", "name": "c"}], "film": {"spp": 3}})";
  const ct::SceneDesc s = ct::loadScene(path, {{"/film/spp", "5"}});
  EXPECT_EQ(s.file, path);
  EXPECT_EQ(s.film.spp, 5);
  ASSERT_EQ(s.curves.size(), 1u);
  EXPECT_EQ(s.curves[0].loc.file, path);
  std::filesystem::remove_all(dir);
}

TEST(SceneParser, TheCurvesOfAFileShareOneCopyOfItsName) {
  // A name longer than a string's inline buffer: a copy per curve would be a heap block each.
  const std::string name = "scenes/a_field_of_strands_with_a_long_name.json";
  std::string text = R"({"curves": [)";
  for (int i = 0; i < 300; ++i)
    text += std::string(i ? "," : "") + R"({"type": "bezier", "points": [[0,0,0],[1,0,0]]})";
  text += "]}";
  const ct::SceneDesc s = ct::parseScene(text, name);
  ASSERT_EQ(s.curves.size(), 300u);
  for (const ct::CurveDesc& c : s.curves) {
    EXPECT_EQ(c.loc.file, name);
    EXPECT_EQ(&c.loc.file.str(), &s.curves[0].loc.file.str());  // the same storage
  }
  EXPECT_EQ(s.curves[299].loc.path, "/curves/299");
  // Names are told apart, and the empty name is empty.
  const ct::FileName other("other.json"), again(std::string("other.json"));
  EXPECT_EQ(other, "other.json");
  EXPECT_EQ(&other.str(), &again.str());
  EXPECT_NE(&other.str(), &s.curves[0].loc.file.str());
  EXPECT_TRUE(ct::FileName().empty());
  EXPECT_EQ(ct::FileName().str(), "");
}

TEST(SceneParser, OneOrTwoRadiiAreKeptInTheCurveAndPerPointRadiiOnTheHeap) {
  const std::string text = R"({"curves": [
    {"type": "bezier", "points": [[0,0,0],[1,0,0],[2,1,0],[3,0,0]], "radius": 0.01},
    {"type": "bezier", "points": [[0,0,0],[1,0,0],[2,1,0],[3,0,0]], "radius": [0.02, 0.005]},
    {"type": "bezier", "points": [[0,0,0],[1,0,0],[2,1,0],[3,0,0]], "radius": [0.01, 0.02, 0.03, 0.04]},
    {"type": "bezier", "points": [[0,0,0],[1,0,0],[2,1,0],[3,0,0]]}]})";
  const ct::SceneDesc s = ct::parseScene(text, "radii.json");
  ASSERT_EQ(s.curves.size(), 4u);
  const auto inside = [](const ct::CurveDesc& c) {
    const auto* first = reinterpret_cast<const char*>(&c);
    const auto* at = reinterpret_cast<const char*>(c.radius.values.data());
    return at >= first && at < first + sizeof(ct::CurveDesc);
  };
  EXPECT_EQ(s.curves[0].radius.values, std::vector<double>{0.01});
  EXPECT_EQ(s.curves[1].radius.values, (std::vector<double>{0.02, 0.005}));
  EXPECT_EQ(s.curves[2].radius.values, (std::vector<double>{0.01, 0.02, 0.03, 0.04}));
  EXPECT_EQ(s.curves[3].radius.values, std::vector<double>{0.02});  // the default
  EXPECT_TRUE(inside(s.curves[0]) && inside(s.curves[1]) && inside(s.curves[3]));
  EXPECT_FALSE(inside(s.curves[2]));

  // The vector's own behaviour across the boundary between the two storages.
  ct::RadiusValues v;
  EXPECT_TRUE(v.empty());
  for (int i = 0; i < 9; ++i) v.push_back(0.5 * i);
  ASSERT_EQ(v.size(), 9u);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(v[i], 0.5 * i);
  EXPECT_EQ(v.at(8), 4.0);
  EXPECT_THROW(static_cast<void>(v.at(9)), std::out_of_range);
  ct::RadiusValues copy = v;
  ct::RadiusValues moved = std::move(v);
  EXPECT_EQ(copy, moved);
  EXPECT_NE(copy.data(), moved.data());
  EXPECT_TRUE(v.empty());  // NOLINT(bugprone-use-after-move): a moved-from vector is empty
  v = {1.0, 2.0};
  EXPECT_EQ(v, (std::vector<double>{1.0, 2.0}));
  moved = v;  // two values copied in place of nine, into the heap block moved holds
  EXPECT_EQ(moved, v);
  copy.resize(1);
  EXPECT_EQ(copy, std::vector<double>{0.0});
  copy.resize(3);
  EXPECT_EQ(copy, (std::vector<double>{0.0, 0.0, 0.0}));
  ct::RadiusValues local{7.0};
  ct::RadiusValues stolen = std::move(local);
  EXPECT_EQ(stolen, std::vector<double>{7.0});
  stolen = std::move(copy);
  EXPECT_EQ(stolen.size(), 3u);
  stolen.clear();
  EXPECT_TRUE(stolen.empty());
}
