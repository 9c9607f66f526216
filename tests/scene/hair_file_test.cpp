// The HAIR reader and writer: every combination of the optional arrays round trips;
// a file assembled byte by byte here (independently of the writer) reads back; every
// truncation and lying header is an error naming the byte offset; strands become
// Catmull-Rom curves through their points (checked against the Catmull-Rom midpoint
// weights -1/16, 9/16, 9/16, -1/16 of the lecture's M_CR at u = 1/2).

#include "scene/hair_file.h"
#include "scene/hair_import.h"
#include "scene/import_scene.h"
#include "scene/scene_parser.h"
#include "scene/scene_time.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

namespace fs = std::filesystem;

namespace ct {
namespace {

/// A small model: strand lengths 3, 1, 5 segments with the segments array, else
/// `defaultSegments` for each of three strands; values from a fixed-seed generator.
HairFile makeHair(std::uint32_t bits, std::uint32_t seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  HairFile h;
  h.arrays = bits;
  h.hairCount = 3;
  h.defaultSegments = 4;
  h.defaultThickness = 0.25f;
  h.defaultTransparency = 0.125f;
  h.defaultColor = {0.5f, 0.25f, 0.75f};
  h.info = "test model";
  if (bits & kHairSegments) h.segments = {3, 1, 5};
  h.pointCount = (bits & kHairSegments) ? (4 + 2 + 6) : 3 * 5;
  for (std::uint32_t i = 0; i < h.pointCount; ++i) {
    if (bits & kHairPoints) h.points.push_back({u(rng), u(rng), u(rng)});
    if (bits & kHairThickness) h.thickness.push_back(0.5f + 0.5f * u(rng));
    if (bits & kHairTransparency) h.transparency.push_back(0.5f + 0.5f * u(rng));
    if (bits & kHairColor)
      h.colors.push_back({0.5f + 0.5f * u(rng), 0.5f + 0.5f * u(rng), 0.5f + 0.5f * u(rng)});
  }
  return h;
}

bool sameBits(float a, float b) { return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b); }

/// Expected file size computed from the format description, not from the writer.
std::size_t expectedSize(std::uint32_t bits, std::size_t hairs, std::size_t points) {
  std::size_t n = 128;
  if (bits & 1) n += 2 * hairs;
  if (bits & 2) n += 12 * points;
  if (bits & 4) n += 4 * points;
  if (bits & 8) n += 4 * points;
  if (bits & 16) n += 12 * points;
  return n;
}

std::string parseErrorOf(const std::string& bytes) {
  try {
    parseHair(bytes, "model.hair");
  } catch (const HairFileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a HairFileError";
  return {};
}

void putU32(std::string& s, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}
void putF32(std::string& s, std::size_t at, float v) { putU32(s, at, std::bit_cast<std::uint32_t>(v)); }

TEST(HairFile, EveryArrayCombinationRoundTrips) {
  for (std::uint32_t bits = 0; bits < 32; ++bits) {
    SCOPED_TRACE("array bits " + std::to_string(bits));
    const HairFile h = makeHair(bits);
    const std::string bytes = serializeHair(h);
    ASSERT_EQ(bytes.size(), expectedSize(bits, h.hairCount, h.pointCount));
    const HairFile r = parseHair(bytes, "m.hair");
    EXPECT_EQ(r.hairCount, h.hairCount);
    EXPECT_EQ(r.pointCount, h.pointCount);
    EXPECT_EQ(r.arrays, bits);
    EXPECT_EQ(r.defaultSegments, 4u);
    EXPECT_TRUE(sameBits(r.defaultThickness, 0.25f));
    EXPECT_TRUE(sameBits(r.defaultTransparency, 0.125f));
    EXPECT_EQ(r.info, "test model");
    EXPECT_EQ(r.segments, h.segments);
    ASSERT_EQ(r.points.size(), h.points.size());
    ASSERT_EQ(r.thickness.size(), h.thickness.size());
    ASSERT_EQ(r.colors.size(), h.colors.size());
    for (std::size_t i = 0; i < h.points.size(); ++i)
      for (int c = 0; c < 3; ++c) EXPECT_TRUE(sameBits(r.points[i][c], h.points[i][c]));
    for (std::size_t i = 0; i < r.pointCount; ++i) {
      // Defaults from the header fill in absent arrays.
      EXPECT_TRUE(sameBits(r.thicknessAt(i), (bits & 4) ? h.thickness[i] : 0.25f));
      EXPECT_TRUE(sameBits(r.transparencyAt(i), (bits & 8) ? h.transparency[i] : 0.125f));
      const auto col = r.colorAt(i);
      const auto want = (bits & 16) ? h.colors[i] : std::array<float, 3>{0.5f, 0.25f, 0.75f};
      for (int c = 0; c < 3; ++c) EXPECT_TRUE(sameBits(col[c], want[c]));
    }
    const std::vector<std::uint32_t> starts = r.strandStarts();
    const std::vector<std::uint32_t> want =
        (bits & 1) ? std::vector<std::uint32_t>{0, 4, 6, 12} : std::vector<std::uint32_t>{0, 5, 10, 15};
    EXPECT_EQ(starts, want);
  }
}

TEST(HairFile, ReadsBytesAssembledByHand) {
  // 2 hairs of 1 segment (default), points and thickness arrays, written here byte by byte.
  std::string b(128 + 4 * 12 + 4 * 4, '\0');
  std::memcpy(b.data(), "HAIR", 4);
  putU32(b, 4, 2);
  putU32(b, 8, 4);
  putU32(b, 12, kHairPoints | kHairThickness);
  putU32(b, 16, 1);
  putF32(b, 20, 9.0f);
  putF32(b, 28, 0.1f);
  std::memcpy(b.data() + 40, "hello", 5);
  for (int i = 0; i < 12; ++i) putF32(b, 128 + 4 * i, static_cast<float>(i) * 0.5f);
  for (int i = 0; i < 4; ++i) putF32(b, 128 + 48 + 4 * i, 1.0f + static_cast<float>(i));
  const HairFile h = parseHair(b, "hand.hair");
  EXPECT_EQ(h.info, "hello");
  ASSERT_EQ(h.points.size(), 4u);
  EXPECT_EQ(h.points[3][2], 5.5f);
  EXPECT_EQ(h.thickness[2], 3.0f);
  EXPECT_EQ(h.segmentsOf(1), 1u);
  EXPECT_EQ(serializeHair(h), b);  // and the writer reproduces the same bytes
}

TEST(HairFile, EveryTruncationIsAnError) {
  const std::string bytes = serializeHair(makeHair(31));
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::string msg = parseErrorOf(bytes.substr(0, n));
    EXPECT_NE(msg.find("model.hair: byte "), std::string::npos) << n << ": " << msg;
  }
  // One byte too many is also an error (trailing bytes), at the exact end of the data.
  EXPECT_NE(parseErrorOf(bytes + "x").find("byte " + std::to_string(bytes.size()) + " (end of data)"),
            std::string::npos);
}

TEST(HairFile, LyingHeadersGiveClearErrors) {
  const std::string good = serializeHair(makeHair(kHairSegments | kHairPoints));
  auto with = [&](std::size_t at, std::uint32_t v) {
    std::string b = good;
    putU32(b, at, v);
    return parseErrorOf(b);
  };
  // A point count far beyond the file: rejected before allocating 4e9 points.
  EXPECT_NE(with(8, 0xffffffffu).find("byte 134 (points array): truncated"), std::string::npos);
  // Hair count larger than the file.
  EXPECT_NE(with(4, 1000).find("(segments array): truncated"), std::string::npos);
  EXPECT_NE(with(4, 0xffffffffu).find("byte 4 (hair count)"), std::string::npos);
  // Segment sum mismatch: change strand 1 from 1 to 2 segments.
  std::string b = good;
  b[128 + 2] = 2;
  EXPECT_NE(parseErrorOf(b).find("byte 8 (point count): the segments array implies 13 points"),
            std::string::npos);
  EXPECT_NE(with(12, 1u << 5).find("byte 12 (array bits): unknown"), std::string::npos);
  b = good;
  b[0] = 'X';
  EXPECT_NE(parseErrorOf(b).find("byte 0 (signature)"), std::string::npos);
  // Without a segments array the default must match the point count.
  std::string d = serializeHair(makeHair(kHairPoints));
  putU32(d, 16, 5);
  EXPECT_NE(parseErrorOf(d).find("byte 16 (default segments)"), std::string::npos);
}

TEST(HairFile, NonFiniteAndNegativeValuesNameTheirOffset) {
  const std::uint32_t bits = kHairSegments | kHairPoints | kHairThickness;
  HairFile h = makeHair(bits);
  h.points[5][2] = std::numeric_limits<float>::quiet_NaN();
  // 128 header + 3 uint16 segments + 5 points x 12 bytes + coordinate z at +8.
  EXPECT_NE(parseErrorOf(serializeHair(h)).find("byte " + std::to_string(128 + 6 + 60 + 8) +
                                                 " (points array): point 5"),
            std::string::npos);
  h = makeHair(bits);
  h.points[0][0] = std::numeric_limits<float>::infinity();
  EXPECT_NE(parseErrorOf(serializeHair(h)).find("byte 134 (points array)"), std::string::npos);
  h = makeHair(bits);
  h.thickness[11] = -1.0f;
  EXPECT_NE(parseErrorOf(serializeHair(h)).find("byte " + std::to_string(128 + 6 + 144 + 44) +
                                                 " (thickness array): point 11"),
            std::string::npos);
}

/// Catmull-Rom through p[i] and p[i+1] at u = 1/2: (-p[i-1] + 9 p[i] + 9 p[i+1] - p[i+2]) / 16.
Vec3 catmullRomMidpoint(const std::vector<Vec3>& p, std::size_t i) {
  return (-p[i - 1] + 9.0 * p[i] + 9.0 * p[i + 1] - p[i + 2]) / 16.0;
}

TEST(HairImport, StrandsAreCatmullRomCurvesThroughTheirPoints) {
  for (std::uint32_t bits = 0; bits < 32; ++bits) {
    SCOPED_TRACE("array bits " + std::to_string(bits));
    const HairFile h = makeHair(bits);
    if (!(bits & kHairPoints)) {
      EXPECT_THROW(hairToCurves(h, "m.hair"), std::invalid_argument);
      continue;
    }
    const ImportedCurves ic = hairToCurves(h, "m.hair");
    const std::vector<std::uint32_t> starts = h.strandStarts();
    std::size_t strand = 0;
    for (std::size_t s = 0; s < h.hairCount; ++s) {
      const std::size_t n = starts[s + 1] - starts[s];
      if (n < 2) continue;  // a single-point strand is skipped
      ASSERT_LT(strand, ic.curves.size());
      const ImportedCurve& c = ic.curves[strand++];
      const auto curve = buildImportedCurve(c);
      std::vector<Vec3> file;
      for (std::size_t i = 0; i < n; ++i) {
        const auto& p = h.points[starts[s] + i];
        file.emplace_back(p[0], p[1], p[2]);
      }
      const std::vector<double> t = curve->controlParams();
      ASSERT_EQ(t.size(), n);
      for (std::size_t i = 0; i < n; ++i)
        EXPECT_LT(glm::length(curve->position(t[i]) - file[i]), 1e-12) << "point " << i;
      for (std::size_t i = 1; i + 2 < n; ++i)
        EXPECT_LT(glm::length(curve->position(0.5 * (t[i] + t[i + 1])) - catmullRomMidpoint(file, i)),
                  1e-12);
      // radius = thickness / 2 per point (constant when the header default applies)
      if (bits & kHairThickness) {
        ASSERT_EQ(c.radius.kind, RadiusSpec::Kind::PerPoint);
        for (std::size_t i = 0; i < n; ++i)
          EXPECT_EQ(c.radius.values[i], 0.5 * static_cast<double>(h.thickness[starts[s] + i]));
      } else {
        ASSERT_EQ(c.radius.kind, RadiusSpec::Kind::Constant);
        EXPECT_EQ(c.radius.values[0], 0.125);
      }
      EXPECT_EQ(c.color >= 0, (bits & kHairColor) != 0);
    }
    EXPECT_EQ(strand, ic.curves.size());
    // With segments 3, 1, 5 every strand has >= 2 points; so does the default 4.
    EXPECT_EQ(ic.curves.size(), 3u);
  }
}

TEST(HairImport, OptionsScaleSelectAndReplaceRadii) {
  HairFile h = makeHair(kHairPoints | kHairThickness);
  ImportOptions o;
  o.scale = 2.0;
  o.radiusScale = 3.0;
  o.maxStrands = 2;
  const ImportedCurves ic = hairToCurves(h, "m.hair", o);
  ASSERT_EQ(ic.curves.size(), 2u);
  // evenly spaced: strands 0 and 1 of 3 (k * 3 / 2 = 0, 1)
  EXPECT_EQ(ic.curves[1].points[0], 2.0 * Vec3(h.points[5][0], h.points[5][1], h.points[5][2]));
  EXPECT_DOUBLE_EQ(ic.curves[0].radius.values[0], 0.5 * h.thickness[0] * 6.0);
  o = {};
  o.radius = 0.01;
  EXPECT_EQ(hairToCurves(h, "m.hair", o).curves[2].radius.values, std::vector<double>{0.01});
  // Thickness 0 everywhere and no radius given: an error that says what to do.
  h = makeHair(kHairPoints);
  h.defaultThickness = 0.0f;
  try {
    hairToCurves(h, "m.hair");
    ADD_FAILURE() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("give a radius"), std::string::npos);
  }
}

TEST(HairImport, ColoursBecomeAPaletteOfStrandMeans) {
  HairFile h = makeHair(kHairPoints | kHairColor);
  for (std::size_t i = 0; i < h.pointCount; ++i) h.colors[i] = {0.2f, 0.4f, 0.6f};
  for (std::size_t i = 10; i < 15; ++i) h.colors[i] = {i % 2 ? 1.0f : 0.0f, 0.0f, 0.0f};
  const ImportedCurves ic = hairToCurves(h, "m.hair");
  ASSERT_EQ(ic.colors.size(), 2u);
  EXPECT_EQ(ic.curves[0].color, ic.curves[1].color);
  // strand 2 (points 10..14): red = mean of 0, 1, 0, 1, 0 = 0.4
  EXPECT_NEAR(ic.colors[static_cast<std::size_t>(ic.curves[2].color)].x, 0.4, 0.5 / 255.0);
  EXPECT_NEAR(ic.colors[static_cast<std::size_t>(ic.curves[0].color)].z, 0.6, 0.5 / 255.0);
}

class HairScene : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = fs::temp_directory_path() /
            ("ct_hair_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(m_dir);
    fs::create_directories(m_dir);
  }
  void TearDown() override { fs::remove_all(m_dir); }
  std::string path(const std::string& name) const { return (m_dir / name).string(); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
  }
  fs::path m_dir;
};

TEST_F(HairScene, FileEntryExpandsIntoOneCurvePerStrand) {
  const HairFile h = makeHair(kHairSegments | kHairPoints | kHairThickness | kHairColor);
  write("model.hair", serializeHair(h));
  write("scene.json", R"({"curves": [{"file": "model.hair", "name": "fur", "shape": "flat",
                                       "radius_scale": 2},
                                      {"type": "bezier", "points": [[0, 0], [1, 1]]}]})");
  const SceneDesc s = loadScene(path("scene.json"));
  ASSERT_EQ(s.curves.size(), 4u);
  EXPECT_EQ(s.curves[0].name, "fur/0");
  EXPECT_EQ(s.curves[2].name, "fur/2");
  EXPECT_EQ(s.curves[3].name, "curve1");
  EXPECT_EQ(s.curves[1].shape, CurveDesc::Shape::Flat);
  EXPECT_EQ(s.curves[1].curve->kind(), "catmull_rom");
  // strand 1 is points 4, 5 (1 segment); radius = thickness / 2 * radius_scale
  EXPECT_EQ(s.curves[1].radius.values[1], static_cast<double>(h.thickness[5]));
  const auto& p = h.points[5];
  EXPECT_LT(glm::length(s.curves[1].curve->position(1.0) - Vec3(p[0], p[1], p[2])), 1e-12);
  // Strand colours became materials after "default".
  const int m = s.curves[2].material;
  ASSERT_GE(m, 1);
  EXPECT_EQ(s.materials[static_cast<std::size_t>(m)].name.rfind("fur/color", 0), 0u);
}

TEST_F(HairScene, FileEntryMotionMovesEveryStrandAlongOneTrajectory) {
  write("model.hair", serializeHair(makeHair(kHairSegments | kHairPoints | kHairThickness)));
  write("scene.json", R"({"curves": [{"file": "model.hair", "name": "fur",
      "motion": {"path": {"type": "ballistic", "p0": [0, 1], "v0": [3, 4], "duration": 2},
                 "time": [10, 12]}},
      {"type": "bezier", "points": [[0, 0], [1, 1]]}]})");
  const SceneDesc s = loadScene(path("scene.json"));
  ASSERT_EQ(s.curves.size(), 4u);
  ASSERT_TRUE(s.curves[0].motion);
  for (std::size_t i = 1; i < 3; ++i) EXPECT_EQ(s.curves[i].motion, s.curves[0].motion) << i;
  EXPECT_FALSE(s.curves[3].motion);  // the next entry stands still
  // time [10, 12] onto the path's domain [0, 2]: t = 1 at 11 s, with the default gravity.
  const Vec3 p = s.curves[0].motion->positionAt(11.0);
  EXPECT_NEAR(p.x, 3.0, 1e-12);
  EXPECT_NEAR(p.y, 1.0 + 4.0 - 0.5 * 9.81, 1e-12);
  EXPECT_TRUE(hasMovingGeometry(s));

  // A bad trajectory is an error at its own key, like on a single curve.
  write("bad.json", R"({"curves": [{"file": "model.hair",
      "motion": {"path": {"type": "ballistic", "p0": [0, 1], "v0": [3, 4], "duration": -2}}}]})");
  try {
    loadScene(path("bad.json"));
    ADD_FAILURE() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.loc().path.rfind("/curves/0/motion", 0), 0u) << e.loc().path;
  }
}

TEST_F(HairScene, MissingOrBrokenFilesAreSceneErrorsAtTheFileKey) {
  write("scene.json", R"({"curves": [{"file": "nope.hair"}]})");
  try {
    loadScene(path("scene.json"));
    ADD_FAILURE() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.loc().path, "/curves/0/file");
    EXPECT_NE(e.detail().find("not found"), std::string::npos);
  }
  write("bad.hair", serializeHair(makeHair(kHairPoints)).substr(0, 140));
  write("scene2.json", R"({"curves": [{"file": "bad.hair"}]})");
  try {
    loadScene(path("scene2.json"));
    ADD_FAILURE() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.loc().path, "/curves/0/file");
    EXPECT_NE(e.detail().find("byte 128 (points array): truncated"), std::string::npos);
  }
  write("scene3.json", R"({"curves": [{"file": "model.obj"}]})");
  write("model.obj", "v 0 0 0\n");
  EXPECT_THROW(loadScene(path("scene3.json")), SceneError);
}

TEST_F(HairScene, ImportedSceneJsonLoadsBackThroughTheSamePoints) {
  const HairFile h = makeHair(kHairSegments | kHairPoints | kHairThickness | kHairColor);
  const ImportedCurves ic = hairToCurves(h, "m.hair");
  const std::string text = importedSceneJson(ic, {});
  const SceneDesc s = parseScene(text, path("scene.json"));
  ASSERT_EQ(s.curves.size(), 3u);
  const std::vector<std::uint32_t> starts = h.strandStarts();
  for (std::size_t k = 0; k < 3; ++k) {
    const Curve& c = *s.curves[k].curve;
    const std::vector<double> t = c.controlParams();
    ASSERT_EQ(t.size(), starts[k + 1] - starts[k]);
    for (std::size_t i = 0; i < t.size(); ++i) {
      const auto& p = h.points[starts[k] + i];
      // Floats are written in their shortest form: the double read back rounds to the float.
      const Vec3 q = c.position(t[i]);
      EXPECT_EQ(static_cast<float>(q.x), p[0]);
      EXPECT_EQ(static_cast<float>(q.y), p[1]);
      EXPECT_EQ(static_cast<float>(q.z), p[2]);
      EXPECT_EQ(static_cast<float>(s.curves[k].radius.values[i]), 0.5f * h.thickness[starts[k] + i]);
    }
  }
  // The camera looks at the centre of the points' bounds.
  const Aabb b = ic.bounds();
  EXPECT_LT(glm::length(s.camera.lookAt - 0.5 * (b.lo + b.hi)), 1e-12);
  // Strand colours became materials; with hairMaterial they are hair materials.
  const MaterialDesc& m = s.materials.at(static_cast<std::size_t>(s.curves[0].material));
  EXPECT_EQ(m.type, MaterialDesc::Type::Diffuse);
  EXPECT_LT(glm::length(m.color - ic.colors.at(static_cast<std::size_t>(ic.curves[0].color))), 1e-12);
  ImportSceneOptions hairOptions;
  hairOptions.hairMaterial = true;
  const SceneDesc hs = parseScene(importedSceneJson(ic, hairOptions), path("scene.json"));
  EXPECT_EQ(hs.materials.at(static_cast<std::size_t>(hs.curves[0].material)).type,
            MaterialDesc::Type::Hair);
}

TEST(HairImport, SinglePointStrandsAreSkippedWithAWarning) {
  HairFile h = makeHair(kHairSegments | kHairPoints);
  h.segments = {3, 0, 6};  // 4 + 1 + 7 = 12 points, strand 1 is a single point
  const ImportedCurves ic = hairToCurves(parseHair(serializeHair(h), "m.hair"), "m.hair");
  ASSERT_EQ(ic.curves.size(), 2u);
  EXPECT_EQ(ic.curves[1].points.size(), 7u);
  EXPECT_EQ(ic.curves[1].points[0], Vec3(h.points[5][0], h.points[5][1], h.points[5][2]));
  ASSERT_EQ(ic.warnings.size(), 1u);
  EXPECT_NE(ic.warnings[0].find("skipped 1 strand"), std::string::npos);
}

}  // namespace
}  // namespace ct
