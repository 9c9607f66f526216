// curvetrace diff end to end: statistics against the real idiff binary (OIIO's
// openimageio-tools), exit codes of every verdict, file errors, mismatches, reports,
// outputs and the noise-aware mode.
#include "image/colormap.h"
#include "image/image_io.h"
#include "support/shell_run.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using ct::test::readFile;
using RunResult = ct::test::ShellResult;

/// A fresh directory per test.
class DiffCli : public ::testing::Test {
 protected:
  void SetUp() override { m_dir = ct::test::freshTestDir("ct_diff_cli_"); }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(m_dir, ec);
  }
  std::string path(const std::string& name) const { return (m_dir / name).string(); }

  /// Runs a shell command with stdout/stderr captured.
  RunResult run(const std::string& command) const { return ct::test::runShell(command, m_dir); }
  RunResult diff(const std::string& args) const {
    return run(std::string(CT_CURVETRACE_EXE) + " diff " + args);
  }

  /// Files in the test directory, except the capture files.
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(m_dir))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path m_dir;
};

ct::Image makeImage(int w, int h, std::vector<std::string> channels, float value) {
  ct::Image img;
  img.width = w;
  img.height = h;
  img.channels = std::move(channels);
  img.pixels.assign(static_cast<std::size_t>(w) * h * img.channels.size(), value);
  return img;
}

ct::Image randomRgb(int w, int h, unsigned seed, float lo, float hi) {
  ct::Image img = makeImage(w, h, {"R", "G", "B"}, 0.0f);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  for (float& v : img.pixels) v = u(rng);
  return img;
}

void writeFloatExr(const std::string& p, const ct::Image& img) {
  ct::WriteOptions o;
  o.halfFloat = false;
  ct::writeImage(p, img, o);
}

/// The number after "label" in idiff's output, and how many significant digits it had.
double idiffValue(const std::string& out, const std::string& label, double* tolerance = nullptr) {
  const std::regex re(label + R"(\s*=\s*([-+0-9.eE]+|inf|nan))");
  std::smatch m;
  if (!std::regex_search(out, m, re)) {
    ADD_FAILURE() << "no '" << label << "' in idiff output:\n" << out;
    return NAN;
  }
  const std::string s = m[1];
  const double v = s == "inf" ? INFINITY : std::stod(s);
  if (tolerance) {
    // idiff prints 6 significant digits: half a unit of the last one.
    *tolerance = v == 0.0 || std::isinf(v)
                     ? 1e-12
                     : 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(v))) - 5);
  }
  return v;
}

bool haveIdiff() { return std::system("command -v idiff >/dev/null 2>&1") == 0; }

}  // namespace

TEST_F(DiffCli, StatisticsAgreeWithIdiff) {
  ASSERT_TRUE(haveIdiff())
      << "idiff (Debian openimageio-tools, installed by scripts/install-deps) is required";
  struct Pair {
    const char* ext;
    float lo, hi, noise;
  };
  // Float EXR in [0,1], an HDR pair (PSNR peak > 1), and 8-bit PNGs.
  const Pair pairs[] = {
      {".exr", 0.0f, 1.0f, 0.05f}, {".exr", 0.0f, 4.0f, 0.1f}, {".png", 0.0f, 1.0f, 0.08f}};
  unsigned seed = 1;
  for (const Pair& p : pairs) {
    ct::Image a = randomRgb(41, 29, seed++, p.lo, p.hi);
    ct::Image b = a;
    std::mt19937 rng(seed++);
    std::uniform_real_distribution<float> n(-p.noise, p.noise);
    for (float& v : b.pixels) v = std::clamp(v + n(rng), 0.0f, p.hi);
    const std::string fa = path(std::string("a") + p.ext), fb = path(std::string("b") + p.ext);
    writeFloatExr(fa, a);
    writeFloatExr(fb, b);
    const RunResult ref = run("idiff -v " + fa + " " + fb);
    ASSERT_EQ(ref.status, 2) << ref.out << ref.err;
    const RunResult ours = diff(fa + " " + fb + " --json " + path("d.json"));
    ASSERT_EQ(ours.status, 2) << ours.out << ours.err;
    const nlohmann::json j = nlohmann::json::parse(readFile(path("d.json")));
    double tol = 0.0;
    const double mean = idiffValue(ref.out, "Mean error", &tol);
    EXPECT_NEAR(j["meanError"].get<double>(), mean, std::max(1e-6, tol)) << p.ext;
    EXPECT_LT(tol, 1e-6);
    const double rms = idiffValue(ref.out, "RMS error", &tol);
    EXPECT_NEAR(j["rmsError"].get<double>(), rms, std::max(1e-6, tol)) << p.ext;
    // PSNR is printed with 6 significant digits (~1e-5 dB): agree to the printed precision.
    const double psnr = idiffValue(ref.out, "Peak SNR", &tol);
    EXPECT_NEAR(j["psnr"].get<double>(), psnr, tol + 1e-9) << p.ext;
    const double maxErr = idiffValue(ref.out, "Max error", &tol);
    EXPECT_NEAR(j["maxError"]["value"].get<double>(), maxErr, std::max(1e-6, tol)) << p.ext;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(ref.out, m, std::regex(R"(@ \((\d+), (\d+), (\w+)\))")));
    EXPECT_EQ(j["maxError"]["x"].get<int>(), std::stoi(m[1]));
    EXPECT_EQ(j["maxError"]["y"].get<int>(), std::stoi(m[2]));
    EXPECT_EQ(j["maxError"]["channel"].get<std::string>(), m[3].str());
    const std::regex counts(R"((\d+) pixels \([^)]*\) over)");
    std::vector<long> idiffCounts;
    for (auto it = std::sregex_iterator(ref.out.begin(), ref.out.end(), counts);
         it != std::sregex_iterator(); ++it)
      idiffCounts.push_back(std::stol((*it)[1]));
    ASSERT_EQ(idiffCounts.size(), 2u);
    EXPECT_EQ(j["warnPixels"].get<long>(), idiffCounts[0]);
    EXPECT_EQ(j["failPixels"].get<long>(), idiffCounts[1]);
  }
}

TEST_F(DiffCli, ExitCodesMatchIdiffWhereIdiffIsRight) {
  ASSERT_TRUE(haveIdiff());
  const ct::Image a = randomRgb(16, 16, 3, 0.0f, 1.0f);
  ct::Image b = a;
  b.at(5, 6, 1) += 0.3f;
  writeFloatExr(path("a.exr"), a);
  writeFloatExr(path("b.exr"), b);
  EXPECT_EQ(run("idiff " + path("a.exr") + " " + path("a.exr")).status, 0);
  EXPECT_EQ(diff(path("a.exr") + " " + path("a.exr")).status, 0);
  EXPECT_EQ(run("idiff " + path("a.exr") + " " + path("b.exr")).status, 2);
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr")).status, 2);
  const std::string lenient = " --fail 0.5 --hardfail 0.25";
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr") + lenient).status, 2);  // max 0.3 > hardfail
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr") + " --fail 0.5").status,
            1);  // warns at 1e-6
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr") + " --fail 0.5 --warn 0.5").status, 0);
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr") + " --fail 0.5 --warnpercent 0.4").status,
            0);  // 1 of 256
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr") + " --fail 0.5 --warnpercent 0.3").status,
            1);
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr") + " --failpercent 0.4").status, 1);
}

TEST_F(DiffCli, WarnsWhenNothingFails) {
  // idiff 2.4.7 prints PASS here; curvetrace reports the warning (docs/diff.md).
  const ct::Image a = makeImage(8, 8, {"R", "G", "B"}, 0.5f);
  ct::Image b = a;
  b.at(1, 1, 0) = 0.55f;
  writeFloatExr(path("a.exr"), a);
  writeFloatExr(path("b.exr"), b);
  const RunResult r = diff(path("a.exr") + " " + path("b.exr") + " --warn 0.01 --fail 0.1");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("WARNING"), std::string::npos);
}

TEST_F(DiffCli, NanPixelIsDetectedListedAndFails) {
  const ct::Image a = makeImage(8, 6, {"R", "G", "B"}, 0.5f);
  ct::Image b = a;
  b.at(3, 2, 1) = NAN;
  b.at(6, 4, 0) = INFINITY;
  writeFloatExr(path("a.exr"), a);
  writeFloatExr(path("b.exr"), b);
  RunResult r =
      diff(path("a.exr") + " " + path("b.exr") + " --fail 1 --warn 1 --json " + path("d.json"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("(3, 2, G)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(6, 4, R)"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(readFile(path("d.json")));
  EXPECT_EQ(j["healthB"]["nan"].get<int>(), 1);
  EXPECT_EQ(j["healthB"]["inf"].get<int>(), 1);
  EXPECT_EQ(j["healthB"]["nanAt"][0]["x"].get<int>(), 3);
  r = diff(path("a.exr") + " " + path("b.exr") + " --fail 1 --warn 1 --allow-nonfinite");
  EXPECT_EQ(r.status, 1) << r.out;
}

TEST_F(DiffCli, MismatchExitsThreeUnlessReconciled) {
  writeFloatExr(path("a.exr"), makeImage(16, 16, {"R", "G", "B"}, 0.5f));
  writeFloatExr(path("small.exr"), makeImage(8, 8, {"R", "G", "B"}, 0.5f));
  writeFloatExr(path("rgba.exr"), makeImage(16, 16, {"R", "G", "B", "A"}, 0.5f));
  RunResult r = diff(path("a.exr") + " " + path("small.exr"));
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("16x16"), std::string::npos) << r.err;
  EXPECT_EQ(diff(path("a.exr") + " " + path("small.exr") + " --resize").status, 0);
  r = diff(path("a.exr") + " " + path("rgba.exr"));
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("only in B: A"), std::string::npos) << r.err;
  EXPECT_EQ(diff(path("a.exr") + " " + path("rgba.exr") + " --channels R,G,B").status, 0);
  EXPECT_EQ(diff(path("a.exr") + " " + path("rgba.exr") + " --channels R,G,Z").status, 3);
}

TEST_F(DiffCli, FileErrorsExitFourNamingTheFile) {
  const ct::Image a = randomRgb(64, 64, 5, 0.0f, 1.0f);
  writeFloatExr(path("a.exr"), a);
  const std::string full = readFile(path("a.exr"));
  std::ofstream(path("truncated.exr"), std::ios::binary)
      .write(full.data(), static_cast<std::streamsize>(full.size() / 2));
  std::ofstream(path("text.png")) << "not an image at all\n";
  std::ofstream(path("text.exr")) << "not an image either\n";
  for (const std::string& bad :
       {path("missing.exr"), path("truncated.exr"), path("text.png"), path("text.exr")}) {
    const RunResult r = diff(path("a.exr") + " " + bad);
    EXPECT_EQ(r.status, 4) << bad << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
    const RunResult swapped = diff(bad + " " + path("a.exr"));
    EXPECT_EQ(swapped.status, 4) << bad;
  }
  // An output that cannot be written is a file error too, and leaves nothing behind.
  const RunResult r =
      diff(path("a.exr") + " " + path("a.exr") + " -o " + path("no/such/dir/heat.png"));
  EXPECT_EQ(r.status, 4);
  EXPECT_NE(r.err.find("heat.png"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("no")));
}

TEST_F(DiffCli, WritesHeatMapAndErrorExrAtomically) {
  ct::Image a = makeImage(20, 10, {"R", "G", "B"}, 0.25f);
  ct::Image b = a;
  b.at(4, 3, 2) = 0.75f;  // the only difference, 0.5
  b.at(9, 7, 0) = 0.5f;   // 0.25
  writeFloatExr(path("a.exr"), a);
  writeFloatExr(path("b.exr"), b);
  const RunResult r =
      diff(path("a.exr") + " " + path("b.exr") + " --flip off -o " + path("heat.png") + " -o " +
           path("err.exr") + " --json " + path("d.json") + " --junit " + path("j.xml"));
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_EQ(listing(),
            (std::vector<std::string>{"a.exr", "b.exr", "d.json", "err.exr", "heat.png", "j.xml"}));
  const ct::Image heat = ct::readImage(path("heat.png"));
  ASSERT_EQ(heat.width, 20);
  ASSERT_EQ(heat.height, 10);
  // Without FLIP the heat map is |a-b| / max error on magma: 0 -> magma(0), max -> magma(1).
  const auto lo = ct::magma(0.0f), hi = ct::magma(1.0f), mid = ct::magma(0.5f);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(heat.at(0, 0, c), lo[c], 0.5f / 255.0f + 1e-6f);
    EXPECT_NEAR(heat.at(4, 3, c), hi[c], 0.5f / 255.0f + 1e-6f);
    EXPECT_NEAR(heat.at(9, 7, c), mid[c], 0.5f / 255.0f + 1e-6f);
  }
  const ct::Image err = ct::readImage(path("err.exr"));
  const int cb = err.channelIndex("B"), cmax = err.channelIndex("error.max");
  ASSERT_GE(cb, 0);
  ASSERT_GE(cmax, 0);
  EXPECT_FLOAT_EQ(err.at(4, 3, cb), 0.5f);
  EXPECT_FLOAT_EQ(err.at(9, 7, cmax), 0.25f);
  EXPECT_FLOAT_EQ(err.at(0, 0, cmax), 0.0f);
  const std::string junit = readFile(path("j.xml"));
  EXPECT_NE(junit.find("<failure"), std::string::npos);
  EXPECT_NE(junit.find("tests=\"1\""), std::string::npos);
  // Passing run: no <failure>.
  diff(path("a.exr") + " " + path("a.exr") + " --junit " + path("j.xml"));
  EXPECT_EQ(readFile(path("j.xml")).find("<failure"), std::string::npos);
}

TEST_F(DiffCli, JsonHoldsEveryStatisticAndTheVerdict) {
  const ct::Image a = randomRgb(24, 16, 8, 0.0f, 1.0f);
  ct::Image b = a;
  for (float& v : b.pixels) v = std::min(1.0f, v * 1.02f);
  ct::writeImage(path("a.png"), a);
  ct::writeImage(path("b.png"), b);
  const RunResult r = diff(path("a.png") + " " + path("b.png") +
                           " --fail 0.05 --warn 0.001 --json " + path("d.json"));
  EXPECT_EQ(r.status, 1) << r.out;
  const nlohmann::json j = nlohmann::json::parse(readFile(path("d.json")));
  EXPECT_EQ(j["verdict"], "WARNING");
  EXPECT_EQ(j["exitCode"], 1);
  for (const char* key :
       {"meanError", "rmsError", "psnr", "maxError", "warnPixels", "warnPercent", "failPixels",
        "failPercent", "flip", "noise", "coverage", "healthA", "healthB", "thresholds"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["flip"]["computed"].get<bool>());
  EXPECT_EQ(j["flip"]["variant"], "LDR-FLIP");  // PNG inputs are display-referred
  EXPECT_GT(j["flip"]["mean"].get<double>(), 0.0);
  EXPECT_LE(j["flip"]["max"].get<double>(), 1.0);
  EXPECT_NEAR(j["thresholds"]["fail"].get<double>(), 0.05, 1e-8);
}

TEST_F(DiffCli, CropAndMaskLimitTheComparison) {
  const ct::Image a = makeImage(12, 12, {"R", "G", "B"}, 0.5f);
  ct::Image b = a;
  b.at(1, 1, 0) = 0.9f;
  writeFloatExr(path("a.exr"), a);
  writeFloatExr(path("b.exr"), b);
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr")).status, 2);
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr") + " --crop 4,4,8,8").status, 0);
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr") + " --crop 0,0,8,8").status, 2);
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr") + " --crop 8,8,8,8").status,
            3);  // outside the image
  ct::Image mask = makeImage(12, 12, {"Y"}, 1.0f);
  mask.at(1, 1, 0) = 0.0f;
  writeFloatExr(path("mask.exr"), mask);
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr") + " --mask " + path("mask.exr")).status, 0);
}

TEST_F(DiffCli, NoiseAwareModeWithVarianceLayers) {
  auto render = [](unsigned seed, float bias) {
    ct::Image img =
        makeImage(40, 40, {"R", "G", "B", "variance.R", "variance.G", "variance.B"}, 0.0f);
    std::mt19937 rng(seed);
    const float varOfMean = 0.02f * 0.02f;
    std::normal_distribution<float> noise(0.0f, std::sqrt(varOfMean));
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x)
        for (int c = 0; c < 3; ++c) {
          img.at(x, y, c) = (0.3f + 0.01f * x) * (1.0f + bias) + noise(rng);
          img.at(x, y, 3 + c) = varOfMean;
        }
    return img;
  };
  writeFloatExr(path("a.exr"), render(1, 0.0f));
  writeFloatExr(path("b.exr"), render(2, 0.0f));
  writeFloatExr(path("biased.exr"), render(3, 0.02f));
  RunResult r = diff(path("a.exr") + " " + path("b.exr"));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("noise-aware test"), std::string::npos);
  r = diff(path("a.exr") + " " + path("biased.exr"));
  EXPECT_EQ(r.status, 2) << r.out;
  // The pixel metric would fail the unbiased pair.
  EXPECT_EQ(diff(path("a.exr") + " " + path("b.exr") + " --metric pixels").status, 2);
}

TEST_F(DiffCli, BadOptionsAreUsageErrorsNotVerdicts) {
  writeFloatExr(path("a.exr"), makeImage(4, 4, {"R", "G", "B"}, 0.5f));
  for (const char* bad : {" --metric nonsense", " --crop 1,2,3", " --flip maybe", " --fail -1"}) {
    const RunResult r = diff(path("a.exr") + " " + path("a.exr") + bad);
    EXPECT_GT(r.status, 4) << bad << " " << r.err;
  }
}
