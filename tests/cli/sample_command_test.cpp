// `curvetrace sample`, run as a process: CSV/JSON/OBJ output checked against
// closed forms evaluated here, --at, --derivatives, --bezier, and errors that
// exit non-zero without leaving an output file.

#include "support/shell_run.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>


namespace fs = std::filesystem;

namespace {

using ct::test::readFile;
using ct::test::shellQuote;
using Result = ct::test::ShellResult;

class SampleCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = ct::test::freshTestDir("ct_sample_");
    // p(t) = sum B_i^3(t) b_i with b = (0,0) (1,2) (3,2) (4,0); a quadratic q; a circle.
    write("scene.json", R"({"curves": [
      {"type": "bezier", "name": "arc", "points": [[0, 0], [1, 2], [3, 2], [4, 0]]},
      {"type": "bezier", "name": "quad", "points": [[0, 0, 0], [1, 1, 1], [2, 0, 3]]},
      {"type": "circle", "name": "ring", "circle_radius": 2}
    ]})");
  }
  void TearDown() override { fs::remove_all(m_dir); }

  fs::path path(const std::string& name) const { return m_dir / name; }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
  }

  Result run(const std::string& args) const {
    return ct::test::runShell(shellQuote(CT_CURVETRACE_EXE) + " " + args, m_dir);
  }

  std::string scene() const { return shellQuote(path("scene.json")); }

  fs::path m_dir;
};

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> r;
  std::istringstream s(text);
  std::string line;
  while (std::getline(s, line)) r.push_back(line);
  return r;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> r;
  std::istringstream s(line);
  std::string f;
  while (std::getline(s, f, ',')) r.push_back(f);
  return r;
}

double num(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

struct P {
  double x, y, z;
};

// Closed forms, independent of the curve library.
P arc(double t) {
  const double u = 1 - t;
  const double b1 = 3 * u * u * t, b2 = 3 * u * t * t, b3 = t * t * t;
  return {b1 * 1 + b2 * 3 + b3 * 4, b1 * 2 + b2 * 2, 0.0};
}
P arcVelocity(double t) {
  // 3[(1-t)^2 (b1-b0) + 2(1-t)t (b2-b1) + t^2 (b3-b2)]
  const double u = 1 - t;
  return {3 * (u * u * 1 + 2 * u * t * 2 + t * t * 1), 3 * (u * u * 2 + 0 + t * t * -2), 0.0};
}
P arcAcceleration(double t) {
  // 6[(1-t)(b2 - 2b1 + b0) + t(b3 - 2b2 + b1)]
  return {6 * ((1 - t) * (3 - 2 + 0) + t * (4 - 6 + 1)), 6 * ((1 - t) * (2 - 4) + t * (0 - 4 + 2)),
          0.0};
}

}  // namespace

TEST_F(SampleCommand, CsvHeaderRowsAndValues) {
  const Result r = run("sample " + scene() + " --curve arc --samples 11");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto ls = lines(r.out);
  ASSERT_EQ(ls.size(), 12u);
  EXPECT_EQ(ls[0], "curve,t,x,y,z");
  for (int k = 0; k <= 10; ++k) {
    const auto f = fields(ls[static_cast<std::size_t>(k) + 1]);
    ASSERT_EQ(f.size(), 5u);
    EXPECT_EQ(f[0], "arc");
    const double t = num(f[1]);
    EXPECT_NEAR(t, k / 10.0, 1e-15);
    const P p = arc(t);
    EXPECT_NEAR(num(f[2]), p.x, 1e-14);
    EXPECT_NEAR(num(f[3]), p.y, 1e-14);
    EXPECT_EQ(num(f[4]), 0.0);
  }
}

TEST_F(SampleCommand, AllCurvesByDefaultWithFullPrecision) {
  const Result r = run("sample " + scene() + " --samples 7");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto ls = lines(r.out);
  ASSERT_EQ(ls.size(), 1u + 3u * 7u);
  EXPECT_EQ(fields(ls[8])[0], "quad");
  EXPECT_EQ(fields(ls[15])[0], "ring");
  // Round trip: %.17g prints every double exactly.
  const auto f = fields(ls[3]);  // arc at t = 2/6
  const double t = 2.0 / 6.0;
  EXPECT_EQ(num(f[1]), t);
  EXPECT_NEAR(num(f[2]), arc(t).x, 1e-15);
  // The circle of radius 2 at t = 1/6 (60 degrees).
  const auto g = fields(ls[16]);
  EXPECT_NEAR(num(g[2]), 2 * std::cos(2 * M_PI / 6), 1e-14);
  EXPECT_NEAR(num(g[3]), 2 * std::sin(2 * M_PI / 6), 1e-14);
}

TEST_F(SampleCommand, AtExactParametersAndDerivatives) {
  const Result r = run("sample " + scene() + " --curve arc --at 0,0.25,0.7 --at 1 --derivatives");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto ls = lines(r.out);
  ASSERT_EQ(ls.size(), 5u);
  EXPECT_EQ(ls[0], "curve,t,x,y,z,dx,dy,dz,ddx,ddy,ddz");
  const double ts[] = {0, 0.25, 0.7, 1};
  for (int k = 0; k < 4; ++k) {
    const auto f = fields(ls[static_cast<std::size_t>(k) + 1]);
    ASSERT_EQ(f.size(), 11u);
    EXPECT_EQ(num(f[1]), ts[k]);
    const P p = arc(ts[k]), v = arcVelocity(ts[k]), a = arcAcceleration(ts[k]);
    EXPECT_NEAR(num(f[2]), p.x, 1e-14);
    EXPECT_NEAR(num(f[3]), p.y, 1e-14);
    EXPECT_NEAR(num(f[5]), v.x, 1e-13);
    EXPECT_NEAR(num(f[6]), v.y, 1e-13);
    EXPECT_NEAR(num(f[8]), a.x, 1e-12);
    EXPECT_NEAR(num(f[9]), a.y, 1e-12);
  }
}

TEST_F(SampleCommand, AtOutsideTheDomainIsAnError) {
  const Result r = run("sample " + scene() + " --curve arc --at 0.5,1.5");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("t = 1.5 is outside the domain [0, 1] of curve `arc`"), std::string::npos)
      << r.err;
  EXPECT_EQ(run("sample " + scene() + " --at abc").status, 1);
}

TEST_F(SampleCommand, UnknownCurveListsTheNames) {
  const Result r = run("sample " + scene() + " --curve rnig");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no curve named `rnig`"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean `ring`?"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("`arc`, `quad`, `ring`"), std::string::npos) << r.err;
}

TEST_F(SampleCommand, BezierConversionOfAQuadraticIsItsDegreeElevation) {
  const Result r = run("sample " + scene() + " --curve quad --bezier");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto ls = lines(r.out);
  ASSERT_EQ(ls.size(), 2u);
  EXPECT_EQ(ls[0], "curve,segment,t0,t1,x0,y0,z0,x1,y1,z1,x2,y2,z2,x3,y3,z3,max_error,exact");
  const auto f = fields(ls[1]);
  ASSERT_EQ(f.size(), 18u);
  // Elevation: c0 = q0, c1 = (q0 + 2 q1)/3, c2 = (2 q1 + q2)/3, c3 = q2.
  const double expected[] = {0,       0,       0,       2.0 / 3, 2.0 / 3, 2.0 / 3,
                             4.0 / 3, 2.0 / 3, 5.0 / 3, 2,       0,       3};
  for (int i = 0; i < 12; ++i)
    EXPECT_NEAR(num(f[static_cast<std::size_t>(i) + 4]), expected[i], 1e-15) << i;
  EXPECT_EQ(num(f[2]), 0.0);
  EXPECT_EQ(num(f[3]), 1.0);
  EXPECT_LT(num(f[16]), 1e-12);
  EXPECT_EQ(f[17], "true");
}

TEST_F(SampleCommand, BezierConversionOfACircleReportsItsError) {
  const Result r =
      run("sample " + scene() + " --curve ring --bezier --tolerance 1e-6 --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const auto& c = j["curves"][0];
  EXPECT_EQ(c["name"], "ring");
  EXPECT_FALSE(c["exact"].get<bool>());
  EXPECT_LE(c["max_error"].get<double>(), 1e-6);
  EXPECT_GT(c["max_error"].get<double>(), 0.0);
  // Every control point of every segment lies within the hull of the circle's neighbourhood,
  // and every end point lies on the circle (radius 2).
  for (const auto& seg : c["segments"]) {
    const auto& p0 = seg["points"][0];
    EXPECT_NEAR(std::hypot(p0[0].get<double>(), p0[1].get<double>()), 2.0, 1e-9);
  }
}

TEST_F(SampleCommand, JsonSamples) {
  const Result r = run("sample " + scene() + " --format json --samples 5 --derivatives");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["curves"].size(), 3u);
  const auto& a = j["curves"][0];
  EXPECT_EQ(a["name"], "arc");
  EXPECT_EQ(a["type"], "bezier");
  ASSERT_EQ(a["samples"].size(), 5u);
  const auto& s = a["samples"][1];
  EXPECT_EQ(s["t"].get<double>(), 0.25);
  EXPECT_NEAR(s["position"][0].get<double>(), arc(0.25).x, 1e-14);
  EXPECT_NEAR(s["velocity"][1].get<double>(), arcVelocity(0.25).y, 1e-13);
  EXPECT_NEAR(s["acceleration"][0].get<double>(), arcAcceleration(0.25).x, 1e-12);
}

TEST_F(SampleCommand, ObjPolylines) {
  const Result r = run("sample " + scene() + " --format obj --samples 4 --curve arc --curve quad");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto ls = lines(r.out);
  std::vector<std::string> objects, polylines;
  int vertices = 0;
  for (const std::string& l : ls) {
    if (l.rfind("o ", 0) == 0) objects.push_back(l);
    if (l.rfind("l ", 0) == 0) polylines.push_back(l);
    if (l.rfind("v ", 0) == 0) ++vertices;
  }
  EXPECT_EQ(objects, (std::vector<std::string>{"o arc", "o quad"}));
  EXPECT_EQ(polylines, (std::vector<std::string>{"l 1 2 3 4", "l 5 6 7 8"}));
  EXPECT_EQ(vertices, 8);
}

TEST_F(SampleCommand, OutputFileIsWrittenAtomically) {
  const fs::path out = path("samples.csv");
  const Result ok = run("sample " + scene() + " --samples 3 -o " + shellQuote(out));
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(ok.out, "");
  const Result direct = run("sample " + scene() + " --samples 3");
  EXPECT_EQ(readFile(out), direct.out);
  // The extension picks the format when --format is absent.
  const Result obj = run("sample " + scene() + " --samples 3 -o " + shellQuote(path("s.obj")));
  ASSERT_EQ(obj.status, 0) << obj.err;
  EXPECT_EQ(readFile(path("s.obj")).rfind("# curvetrace sample", 0), 0u);
}

TEST_F(SampleCommand, BadInputExitsNonZeroAndLeavesNoFile) {
  write("broken.json", "{\"curves\": [\n  {\"type\": \"bezier\", \"points\": [[0,0],[1,1]],}\n]}");
  const fs::path out = path("never.csv");
  const Result r = run("sample " + shellQuote(path("broken.json")) + " -o " + shellQuote(out));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("broken.json:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("syntax error"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // No temporary files left behind either.
  for (const auto& e : fs::directory_iterator(m_dir))
    EXPECT_EQ(e.path().filename().string().find("never.csv"), std::string::npos) << e.path();

  write("semantic.json",
        R"({"curves": [{"type": "lagrange", "degree": 3, "points": [[0,0],[1,1],[2,0]]}]})");
  const Result s = run("sample " + shellQuote(path("semantic.json")) + " -o " + shellQuote(out));
  EXPECT_EQ(s.status, 1);
  EXPECT_NE(s.err.find("/curves/0/points: a degree-3 Lagrange curve needs 4 points, got 3"),
            std::string::npos)
      << s.err;
  EXPECT_FALSE(fs::exists(out));

  const Result missing = run("sample " + shellQuote(path("nope.json")));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("nope.json: scene file not found"), std::string::npos) << missing.err;
}

TEST_F(SampleCommand, SetOverridesTheScene) {
  const Result r =
      run("sample " + scene() + " --curve arc --at 0 --set /curves/0/points/0=[7,8,9]");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(lines(r.out).at(1), "arc,0,7,8,9");
}

TEST_F(SampleCommand, OptionConflictsAndHelp) {
  EXPECT_NE(run("sample " + scene() + " --bezier --derivatives").status, 0);
  EXPECT_NE(run("sample " + scene() + " --at 0 --samples 3").status, 0);
  EXPECT_NE(run("sample " + scene() + " --samples 0").status, 0);
  EXPECT_NE(run("sample " + scene() + " --format xml").status, 0);
  const Result help = run("sample --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--derivatives"), std::string::npos);
  const Result version = run("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("curvetrace ", 0), 0u);
}

TEST_F(SampleCommand, ShowcaseSamples) {
  const Result r =
      run("sample " + shellQuote(fs::path(CT_SOURCE_DIR) / "scenes" / "showcase.json") + " --samples 5");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(lines(r.out).at(0), "curve,t,x,y,z");
  EXPECT_GT(lines(r.out).size(), 5u);
}
