// Every scene error message of issues 2 and 3: fragment, JSON path, file:line:col.

#include "scene_test_support.h"

#include <filesystem>
#include <fstream>

using ct::test::lineColOf;
using ct::test::parseError;
using ct::test::where;

TEST(SceneErrors, SyntaxErrorGivesLineColumnAndWhatWasExpected) {
  const std::string text = "{\n  \"film\": {\"spp\": 4,}\n}\n";
  const ct::SceneError e = parseError(text);
  // The offending character is the '}' after the trailing comma.
  const auto [line, col] = lineColOf(text, ",}");
  EXPECT_EQ(e.loc().line, line);
  EXPECT_EQ(e.loc().column, col + 1);
  EXPECT_EQ(std::string(e.what()).rfind("scene.json:2:" + std::to_string(col + 1) + ": ", 0), 0u)
      << e.what();
  EXPECT_NE(std::string(e.what()).find("syntax error"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("expected string literal"), std::string::npos) << e.what();
  // nlohmann's own "[json.exception...]" prefix is not shown.
  EXPECT_EQ(std::string(e.what()).find("json.exception"), std::string::npos) << e.what();
}

TEST(SceneErrors, SyntaxErrorAtEndOfInput) {
  const std::string text = "{\"curves\": [\n";
  const ct::SceneError e = parseError(text);
  EXPECT_EQ(e.loc().line, 2);
  EXPECT_EQ(e.loc().column, 1);
  EXPECT_NE(std::string(e.what()).find("unexpected end of input"), std::string::npos) << e.what();
}

TEST(SceneErrors, SyntaxErrorColumnCountsCharactersNotBytes) {
  // "ü" is two bytes in UTF-8 but one column.
  const std::string text = "{\"comment\": \"\xC3\xBC\", ]}";
  const ct::SceneError e = parseError(text);
  EXPECT_EQ(e.loc().line, 1);
  EXPECT_EQ(e.loc().column, 18);  // {"comment": "ü", ] -> ']' is the 18th character
}

TEST(SceneErrors, NanAndInfinityAreSyntaxErrors) {
  EXPECT_NE(std::string(parseError(R"({"camera": {"fov": NaN}})").what()).find("scene.json:1:20: "),
            std::string::npos);
  EXPECT_NE(std::string(parseError(R"({"camera": {"fov": Infinity}})").what()).find("syntax error"),
            std::string::npos);
}

TEST(SceneErrors, NumberOverflowIsAnErrorAtTheNumber) {
  const std::string text = "{\n \"film\": {\"exposure\": 1e400}\n}";
  const ct::SceneError e = parseError(text);
  EXPECT_EQ(std::string(e.what()).rfind(where(text, "1e400"), 0), 0u) << e.what();
  EXPECT_NE(std::string(e.what()).find("number overflow"), std::string::npos) << e.what();
}

TEST(SceneErrors, DuplicateKeyIsAnError) {
  const std::string text = R"({"film": {"spp": 4, "spp": 8}})";
  const ct::SceneError e = parseError(text);
  EXPECT_EQ(std::string(e.what()), where(text, "\"spp\"", 1) + "/film/spp: duplicate key `spp`");
}

TEST(SceneErrors, UnknownKeySuggestsNearMiss) {
  const std::string text =
      "{\"curves\": [\n  {\"type\": \"bezier\", \"points\": [[0, 0], [1, 1]],\n   \"raduis\": "
      "0.1}\n]}";
  const ct::SceneError e = parseError(text);
  EXPECT_EQ(
      std::string(e.what()),
      where(text, "\"raduis\"") +
          "/curves/0/raduis: unknown key `raduis` in a `bezier` curve; did you mean `radius`?");
  EXPECT_EQ(e.loc().path, "/curves/0/raduis");
}

TEST(SceneErrors, UnknownKeyWithoutNearMissHasNoSuggestion) {
  const ct::SceneError e = parseError(R"({"camera": {"zzzzzzzz": 1}})");
  EXPECT_NE(std::string(e.what()).find("/camera/zzzzzzzz: unknown key `zzzzzzzz` in the camera"),
            std::string::npos)
      << e.what();
  EXPECT_EQ(std::string(e.what()).find("did you mean"), std::string::npos) << e.what();
}

TEST(SceneErrors, TopLevelTypoSuggests) {
  const ct::SceneError e = parseError(R"({"camrea": {}})");
  EXPECT_NE(std::string(e.what()).find("unknown key `camrea` in the scene; did you mean `camera`?"),
            std::string::npos)
      << e.what();
}

TEST(SceneErrors, KeyOfAnotherCurveTypeDoesNotApply) {
  const ct::SceneError e =
      parseError(R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]], "alpha": 0.5}]})");
  EXPECT_NE(
      std::string(e.what()).find("/curves/0/alpha: key `alpha` does not apply to a `bezier` curve"),
      std::string::npos)
      << e.what();
}

TEST(SceneErrors, UnknownCurveTypeSuggests) {
  const std::string text = R"({"curves": [{"type": "beizer", "points": [[0,0],[1,1]]}]})";
  const ct::SceneError e = parseError(text);
  EXPECT_EQ(std::string(e.what()).rfind(
                where(text, "\"beizer\"") +
                    "/curves/0/type: unknown curve type `beizer`; did you mean `bezier`?",
                0),
            0u)
      << e.what();
}

TEST(SceneErrors, MissingTypeListsTypes) {
  const ct::SceneError e = parseError(R"({"curves": [{"points": [[0,0],[1,1]]}]})");
  EXPECT_NE(std::string(e.what()).find("/curves/0: missing key `type` (one of `polynomial`"),
            std::string::npos)
      << e.what();
}

TEST(SceneErrors, MissingRequiredKey) {
  const ct::SceneError e =
      parseError(R"({"curves": [{"type": "hermite", "points": [[0,0],[1,1]]}]})");
  EXPECT_NE(std::string(e.what()).find(
                "/curves/0: missing key `tangents` (required for a `hermite` curve)"),
            std::string::npos)
      << e.what();
}

TEST(SceneErrors, WrongTypeNamesExpectedType) {
  const std::string text = R"({"camera": {"fov": "wide"}})";
  EXPECT_EQ(std::string(parseError(text).what()),
            where(text, "\"wide\"") + "/camera/fov: expected a number, got a string (\"wide\")");
  EXPECT_NE(std::string(parseError(R"({"film": {"transparent": 1}})").what())
                .find("/film/transparent: expected true or false, got the number 1"),
            std::string::npos);
  EXPECT_NE(std::string(parseError(R"({"curves": {}})").what())
                .find("/curves: expected an array, got an object"),
            std::string::npos);
  EXPECT_NE(
      std::string(parseError(R"({"curves": [{"type": "bezier", "points": [[0,0],[1]]}]})").what())
          .find("/curves/0/points/1: expected a point [x, y] or [x, y, z], got an array of 1 "
                "element"),
      std::string::npos);
  EXPECT_NE(std::string(parseError(R"({"film": {"spp": 2.5}})").what())
                .find("/film/spp: expected an integer, got the number 2.5"),
            std::string::npos);
}

TEST(SceneErrors, LagrangeDegreeMismatchHasTheContractMessage) {
  const std::string text = R"({"curves": [
  {"type": "bezier", "points": [[0,0],[1,1]]},
  {"type": "bezier", "points": [[0,0],[1,1]]},
  {"type": "bezier", "points": [[0,0],[1,1]]},
  {"type": "lagrange", "degree": 3, "points": [[0,0],[1,1],[2,0]]}
]})";
  const ct::SceneError e = parseError(text);
  EXPECT_EQ(std::string(e.what()), where(text, "[[0,0],[1,1],[2,0]]") +
                                       "/curves/3/points: a degree-3 Lagrange curve needs 4 "
                                       "points, got 3");
  EXPECT_EQ(e.loc().path, "/curves/3/points");
  EXPECT_EQ(e.detail(), "a degree-3 Lagrange curve needs 4 points, got 3");
}

TEST(SceneErrors, CurveLibraryErrorsMapToTheArgumentsJsonPath) {
  // Equal Lagrange parameters: the library names "params".
  {
    const std::string text =
        R"({"curves": [{"type": "lagrange", "points": [[0,0],[1,1],[2,0]], "params": [0, 0.5, 0.5]}]})";
    const ct::SceneError e = parseError(text);
    EXPECT_EQ(e.loc().path, "/curves/0/params");
    EXPECT_EQ(std::string(e.what()).rfind(where(text, "[0, 0.5, 0.5]") + "/curves/0/params: ", 0),
              0u)
        << e.what();
    EXPECT_NE(e.detail().find("t_1 and t_2"), std::string::npos) << e.detail();
  }
  // A decreasing parameter: the library names "params/2", located at that element.
  {
    const std::string text =
        R"({"curves": [{"type": "linear_spline", "points": [[0,0],[1,1],[2,0]], "params": [0, 0.5, 0.25]}]})";
    const ct::SceneError e = parseError(text);
    EXPECT_EQ(e.loc().path, "/curves/0/params/2");
    EXPECT_EQ(std::string(e.what()).rfind(where(text, "0.25") + "/curves/0/params/2: ", 0), 0u)
        << e.what();
  }
  // A decreasing knot of an explicit B-spline knot vector.
  {
    const std::string text = R"({"curves": [{"type": "bspline", "degree": 1,
      "points": [[0,0],[1,1],[2,0]], "knots": [0, 0, 0.7, 0.6, 1]}]})";
    const ct::SceneError e = parseError(text);
    EXPECT_EQ(e.loc().path.rfind("/curves/0/knots", 0), 0u) << e.what();
  }
  // A circle's radius is `circle_radius` in the file.
  {
    const ct::SceneError e = parseError(R"({"curves": [{"type": "circle", "circle_radius": -1}]})");
    EXPECT_EQ(e.loc().path, "/curves/0/circle_radius") << e.what();
  }
  // Too few Bezier points: the library's own wording at /points.
  {
    const ct::SceneError e = parseError(R"({"curves": [{"type": "bezier", "points": [[0,0]]}]})");
    EXPECT_EQ(e.loc().path, "/curves/0/points") << e.what();
    EXPECT_NE(e.detail().find("at least 2 points, got 1"), std::string::npos) << e.detail();
  }
  // Piecewise Bezier with a count that does not fit the degree.
  {
    const ct::SceneError e = parseError(
        R"({"curves": [{"type": "bezier", "degree": 3, "points": [[0,0],[1,0],[2,0],[3,0],[4,0]]}]})");
    EXPECT_EQ(e.loc().path, "/curves/0/points") << e.what();
  }
}

TEST(SceneErrors, ParamsAndParameterizationAreExclusive) {
  const ct::SceneError e = parseError(
      R"({"curves": [{"type": "lagrange", "points": [[0,0],[1,1]], "params": [0,1], "parameterization": "chordal"}]})");
  EXPECT_EQ(e.loc().path, "/curves/0/parameterization");
  EXPECT_NE(e.detail().find("either `params` or `parameterization`"), std::string::npos);
}

TEST(SceneErrors, BoundaryDerivativesOnlyForClamped) {
  const ct::SceneError e = parseError(
      R"({"curves": [{"type": "cubic_spline", "points": [[0,0],[1,1],[2,0]], "start_derivative": [1,0]}]})");
  EXPECT_EQ(e.loc().path, "/curves/0/start_derivative");
  EXPECT_NE(e.detail().find("only with boundary `clamped`"), std::string::npos) << e.detail();
}

TEST(SceneErrors, LimitsFailEarly) {
  EXPECT_NE(std::string(parseError(R"({"film": {"resolution": [100000, 10]}})").what())
                .find("/film/resolution/0: must be between 1 and 16384, got 100000"),
            std::string::npos);
  EXPECT_NE(std::string(parseError(R"({"film": {"resolution": [16384, 16384]}})").what())
                .find("/film/resolution: a 16384x16384 film has too many pixels"),
            std::string::npos);
  EXPECT_NE(std::string(parseError(R"({"film": {"spp": 1e9}})").what())
                .find("/film/spp: must be between 1 and 65536"),
            std::string::npos);
  EXPECT_NE(std::string(parseError(R"({"film": {"spp": 0}})").what())
                .find("/film/spp: must be between 1"),
            std::string::npos);
  // A single Bezier of degree 100 is refused before any allocation for it.
  std::string points = "[";
  for (int i = 0; i <= 100; ++i)
    points += std::string(i ? "," : "") + "[" + std::to_string(i) + ",0]";
  points += "]";
  const ct::SceneError e =
      parseError(R"({"curves": [{"type": "bezier", "points": )" + points + "}]}");
  EXPECT_EQ(e.loc().path, "/curves/0/points");
  EXPECT_NE(e.detail().find("would have degree 100"), std::string::npos) << e.detail();
  EXPECT_NE(
      std::string(
          parseError(R"({"curves": [{"type": "bezier", "points": [[1e13, 0], [0, 0]]}]})").what())
          .find("/curves/0/points/0/0: must be between"),
      std::string::npos);
}

TEST(SceneErrors, RadiusCountMustFitTheCurve) {
  const ct::SceneError e = parseError(
      R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1],[2,0],[3,1]], "radius": [0.1, 0.2, 0.3]}]})");
  EXPECT_EQ(e.loc().path, "/curves/0/radius");
  EXPECT_NE(e.detail().find("one radius per control point (4), got 3 values"), std::string::npos)
      << e.detail();
  EXPECT_EQ(parseError(R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]], "radius": -1}]})")
                .loc()
                .path,
            "/curves/0/radius");
}

TEST(SceneErrors, OverlayVelocityOutsideDomain) {
  const ct::SceneError e = parseError(
      R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]], "overlay": {"velocities": [0.5, 1.5]}}]})");
  EXPECT_EQ(e.loc().path, "/curves/0/overlay/velocities/1");
  EXPECT_NE(e.detail().find("t = 1.5 is outside the curve's domain [0, 1]"), std::string::npos)
      << e.detail();
}

TEST(SceneErrors, UnknownMaterialSuggests) {
  const std::string text = R"({"materials": {"gold": {"type": "conductor"}},
 "curves": [{"type": "bezier", "points": [[0,0],[1,1]], "material": "glod"}]})";
  const ct::SceneError e = parseError(text);
  EXPECT_EQ(std::string(e.what()),
            where(text, "\"glod\"") +
                "/curves/0/material: unknown material `glod`; did you mean `gold`? (defined: "
                "`default`, `gold`)");
}

TEST(SceneErrors, DuplicateCurveNames) {
  const ct::SceneError e = parseError(R"({"curves": [
    {"type": "bezier", "name": "a", "points": [[0,0],[1,1]]},
    {"type": "bezier", "name": "a", "points": [[0,0],[1,1]]}]})");
  EXPECT_EQ(e.loc().path, "/curves/1/name");
  EXPECT_NE(e.detail().find("duplicate curve name `a` (also used by /curves/0)"),
            std::string::npos);
}

TEST(SceneErrors, WrittenNamesClashWithTheNamesOfUnnamedCurves) {
  // An unnamed curve i is called curve<i>: a name written elsewhere can take it, before or after.
  const std::string curve = R"({"type": "bezier", "points": [[0,0],[1,1]]})";
  const auto named = [](const std::string& name) {
    return R"({"type": "bezier", "name": ")" + name + R"(", "points": [[0,0],[1,1]]})";
  };
  const auto scene = [](const std::vector<std::string>& curves) {
    std::string s = "{\"curves\": [";
    for (std::size_t i = 0; i < curves.size(); ++i) s += (i ? ",\n" : "") + curves[i];
    return s + "]}";
  };
  struct Case {
    std::vector<std::string> curves;
    std::string path, detail;
  };
  const std::vector<Case> cases = {
      {{curve, named("curve3"), curve, curve}, "/curves/3", "duplicate curve name `curve3` (also used by /curves/1)"},
      {{curve, curve, curve, named("curve1")}, "/curves/3/name", "duplicate curve name `curve1` (also used by /curves/1)"},
      {{named("curve0"), named("curve0")}, "/curves/1/name", "duplicate curve name `curve0` (also used by /curves/0)"},
      {{curve, named("b"), named("x"), named("b")}, "/curves/3/name", "duplicate curve name `b` (also used by /curves/1)"},
      {{named("curve2"), curve, named("curve2")}, "/curves/2/name", "duplicate curve name `curve2` (also used by /curves/0)"},
  };
  for (const Case& c : cases) {
    const ct::SceneError e = parseError(scene(c.curves));
    EXPECT_EQ(e.loc().path, c.path) << c.detail;
    EXPECT_EQ(e.detail(), c.detail);
  }
  // Names that only look like another curve's are names of their own.
  const ct::SceneDesc ok = ct::parseScene(
      scene({curve, named("curve01"), named("curve1x"), named("curve"), named("curve3"), curve}), "s.json");
  ASSERT_EQ(ok.curves.size(), 6u);
  EXPECT_EQ(ok.curves[0].name, "curve0");
  EXPECT_EQ(ok.curves[1].name, "curve01");
  EXPECT_EQ(ok.curves[5].name, "curve5");
}

TEST(SceneErrors, CameraGeometryChecks) {
  EXPECT_NE(std::string(parseError(R"({"camera": {"eye": [1,2,3], "look_at": [1,2,3]}})").what())
                .find("/camera/look_at: `look_at` must differ from `eye`"),
            std::string::npos);
  EXPECT_NE(std::string(parseError(R"({"camera": {"eye": [0,5,0], "look_at": [0,0,0]}})").what())
                .find("/camera: `up` must not be parallel"),
            std::string::npos);
  EXPECT_NE(std::string(parseError(R"({"camera": {"fov": 180}})").what())
                .find("/camera/fov: a field of view must be between 0 and 180"),
            std::string::npos);
}

TEST(SceneErrors, LightKeysPerType) {
  const ct::SceneError e = parseError(R"({"lights": [{"type": "point", "direction": [0,1,0]}]})");
  EXPECT_NE(std::string(e.what()).find(
                "/lights/0/direction: key `direction` does not apply to a `point` light"),
            std::string::npos)
      << e.what();
  EXPECT_NE(std::string(parseError(R"({"lights": [{"type": "spot"}]})").what())
                .find("/lights/0/type: unknown light type `spot`"),
            std::string::npos);
}

TEST(SceneErrors, MissingReferencedFilesNameTheFile) {
  const ct::SceneError mesh =
      parseError(R"({"objects": [{"type": "mesh", "file": "no_such_mesh.obj"}]})", {},
                 "/tmp/scene_dir/scene.json");
  EXPECT_EQ(mesh.loc().path, "/objects/0/file");
  EXPECT_NE(mesh.detail().find("mesh file `no_such_mesh.obj` not found (looked for "
                               "/tmp/scene_dir/no_such_mesh.obj)"),
            std::string::npos)
      << mesh.detail();
  const ct::SceneError env =
      parseError(R"({"lights": [{"type": "environment", "file": "sky.exr"}]})");
  EXPECT_EQ(env.loc().path, "/lights/0/file");
  EXPECT_NE(env.detail().find("environment map `sky.exr` not found"), std::string::npos);
  try {
    ct::loadScene("/nonexistent/dir/scene.json");
    FAIL() << "no error";
  } catch (const ct::SceneError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/dir/scene.json: scene file not found");
  }
}

TEST(SceneErrors, BadObjMeshNamesFileAndLine) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ct_scene_errors_obj";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n# comment\nf 1 2 7\n";
  const ct::SceneError e = parseError(R"({"objects": [{"type": "mesh", "file": "bad.obj"}]})", {},
                                      (dir / "scene.json").string());
  EXPECT_EQ(e.loc().path, "/objects/0/file");
  EXPECT_NE(e.detail().find("bad.obj:5: vertex index 7 is out of range (3 vertices so far)"),
            std::string::npos)
      << e.detail();
  std::filesystem::remove_all(dir);
}

TEST(SceneErrors, RootMustBeObjectOrArray) {
  const ct::SceneError e = parseError("42");
  EXPECT_EQ(std::string(e.what()),
            "scene.json:1:1: expected a scene object (or an array of curves), got the number 42");
}

TEST(SceneErrors, ManyCurvesReportTheFirstProblemInFileOrder) {
  // Curves are parsed in parallel; the error must still be the one a sequential
  // parse meets first, whichever curve a thread happens to finish first.
  auto scene = [](int badPoints, int duplicate, int badRadius) {
    std::string s = "{\"curves\": [\n";
    for (int i = 0; i < 400; ++i) {
      const std::string name = i == duplicate ? "c20" : "c" + std::to_string(i);
      const std::string points = i == badPoints ? "[[0, 0]]" : "[[0, 0], [1, 1], [2, 0], [3, 1]]";
      const std::string radius = i == badRadius ? "-1" : "0.01";
      s += "  {\"type\": \"bezier\", \"name\": \"" + name + "\", \"points\": " + points + ", \"radius\": " + radius + "}";
      s += i + 1 < 400 ? ",\n" : "\n";
    }
    return s + "]}";
  };
  EXPECT_NE(std::string(ct::test::parseError(scene(150, -1, 250)).what()).find("/curves/150/points"), std::string::npos);
  EXPECT_NE(std::string(ct::test::parseError(scene(390, -1, 120)).what()).find("/curves/120/radius"), std::string::npos);
  const std::string dup = ct::test::parseError(scene(300, 100, -1)).what();
  EXPECT_NE(dup.find("/curves/100/name"), std::string::npos) << dup;
  EXPECT_NE(dup.find("duplicate curve name `c20`"), std::string::npos) << dup;
  // And a good file gives every curve in order.
  const ct::SceneDesc ok = ct::parseScene(scene(-1, -1, -1), "ok.json");
  ASSERT_EQ(ok.curves.size(), 400u);
  for (std::size_t i = 0; i < ok.curves.size(); ++i) EXPECT_EQ(ok.curves[i].name, "c" + std::to_string(i));
}

TEST(SceneErrors, BadCoordinatesAreLocatedAtTheirElement) {
  // Points, vectors, colours and number lists are read without a node per element; a bad
  // element must still be reported at its own pointer with the element's message.
  struct Case {
    std::string text;
    std::string path;
    std::string detail;
  };
  const std::vector<Case> cases = {
      {R"({"curves": [{"type": "bezier", "points": [[0,0],[1,"a"]]}]})", "/curves/0/points/1/1", "a number"},
      {R"({"curves": [{"type": "bezier", "points": [[0,0],[1,2,3,4]]}]})", "/curves/0/points/1", "a point [x, y] or [x, y, z]"},
      {R"({"curves": [{"type": "bezier", "points": [[0,0],7]}]})", "/curves/0/points/1", "a point [x, y] or [x, y, z]"},
      {R"({"curves": [{"type": "bezier", "points": [[0,0],[0,-2e12]]}]})", "/curves/0/points/1/1", "must be between"},
      {R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]]}], "materials": {"m": {"color": [0.5, -1, 0]}}})",
       "/materials/m/color/1", "must be at least 0"},
      {R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]]}], "camera": {"eye": [0, null, 1]}})", "/camera/eye/1",
       "a number"},
      {R"({"curves": [{"type": "lagrange", "points": [[0,0],[1,1],[2,0]], "params": [0, true, 1]}]})",
       "/curves/0/params/1", "a number"},
  };
  for (const Case& c : cases) {
    const ct::SceneError e = parseError(c.text);
    EXPECT_EQ(e.loc().path, c.path) << e.what();
    EXPECT_NE(e.detail().find(c.detail), std::string::npos) << e.what();
    EXPECT_GT(e.loc().line, 0) << e.what();
  }
}
