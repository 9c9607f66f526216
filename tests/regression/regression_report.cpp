// ct_regression_report --out DIR --cases DIR --refs DIR NAME...
// ct_regression_report --attribute FILE NAME   (prints a metadata attribute of an image)
// Collects the outputs of the regression cases (DIR/NAME.exr, NAME.json from
// `curvetrace diff --json`, NAME.diff.png heat map, NAME.status when the case stopped
// early) into DIR/report.html (self-contained, see report_html.h) and DIR/summary.json.
// Exits 0 when both were written, whatever the verdicts: the case tests fail on their own.

#include "report_html.h"

#include "image/image_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeFile(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

/// sRGB transfer function (IEC 61966-2-1) of a linear value clamped to [0, 1].
float srgbEncode(float linear) {
  const float x = std::clamp(std::isfinite(linear) ? linear : 0.0f, 0.0f, 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

/// The RGB of a linear EXR as an 8-bit sRGB PNG (no exposure or tone curve: a plain
/// clamp, so both images of a case are shown by the same transform). Returns the PNG bytes.
std::string displayPng(const fs::path& exr, const fs::path& png, int& width, int& height) {
  const ct::Image img = ct::readImage(exr.string());
  ct::Image out;
  out.width = width = img.width;
  out.height = height = img.height;
  out.channels = {"R", "G", "B"};
  out.pixels.resize(static_cast<std::size_t>(img.width) * img.height * 3);
  int src[3];
  for (int c = 0; c < 3; ++c) {
    src[c] = img.channelIndex(out.channels[c]);
    if (src[c] < 0) src[c] = std::min(c, img.channelCount() - 1);  // grey images: reuse the first channel
  }
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = srgbEncode(img.at(x, y, src[c]));
    }
  }
  ct::writeImage(png.string(), out);
  return readFile(png);
}

std::string dataUri(const std::string& pngBytes) { return "data:image/png;base64," + ct::regression::base64(pngBytes); }

std::string num(const nlohmann::json& v, int precision = 6) {
  if (v.is_null()) return "n/a";
  if (!v.is_number()) return v.dump();
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v.get<double>());
  return buf;
}

std::string joinReasons(const nlohmann::json& a) {
  std::string s;
  for (const auto& r : a) s += (s.empty() ? "" : "; ") + r.get<std::string>();
  return s.empty() ? "-" : s;
}

/// The rows of the statistics table, from `curvetrace diff --json`.
std::vector<std::pair<std::string, std::string>> statRows(const nlohmann::json& j) {
  std::vector<std::pair<std::string, std::string>> rows;
  const auto get = [&j](const char* a, const char* b = nullptr) {
    const nlohmann::json* v = &j;
    for (const char* k : {a, b}) {
      if (!k) break;
      if (!v->is_object() || !v->contains(k)) return nlohmann::json();
      v = &(*v)[k];
    }
    return *v;
  };
  const nlohmann::json& t = j.value("thresholds", nlohmann::json::object());
  rows.push_back({"metric", j.value("metric", "?")});
  // The JSON writes an unlimited (infinite) threshold as null.
  const auto thr = [&t](const char* k) {
    const nlohmann::json v = t.value(k, nlohmann::json());
    return v.is_null() ? std::string("inf") : num(v);
  };
  rows.push_back({"thresholds", "fail " + thr("fail") + " (" + thr("failPercent") + " %), hardfail " +
                                    thr("hardFail") + ", warn " + thr("warn") + " (" + thr("warnPercent") +
                                    " %), hardwarn " + thr("hardWarn")});
  rows.push_back({"fail reasons", joinReasons(j.value("failReasons", nlohmann::json::array()))});
  rows.push_back({"warn reasons", joinReasons(j.value("warnReasons", nlohmann::json::array()))});
  rows.push_back({"mean error", num(get("meanError"))});
  rows.push_back({"RMS error", num(get("rmsError"))});
  rows.push_back({"PSNR", j.value("psnrInfinite", false) ? "inf (identical)" : num(get("psnr")) + " dB"});
  rows.push_back({"max error", num(get("maxError", "value")) + " at (" + num(get("maxError", "x")) + ", " +
                                   num(get("maxError", "y")) + ") " + get("maxError", "channel").dump()});
  rows.push_back({"warn pixels", num(get("warnPixels")) + " (" + num(get("warnPercent"), 4) + " %)"});
  rows.push_back({"fail pixels", num(get("failPixels")) + " (" + num(get("failPercent"), 4) + " %)"});
  rows.push_back({"NaN / Inf / negative (new)", num(get("healthB", "nan")) + " / " + num(get("healthB", "inf")) +
                                                    " / " + num(get("healthB", "negative"))});
  rows.push_back({"coverage hit->miss / miss->hit",
                  num(get("coverage", "hitToMiss")) + " / " + num(get("coverage", "missToHit"))});
  rows.push_back({"ID changes", num(get("idMismatchPixels"))});
  if (get("flip", "computed") == true) {
    rows.push_back({get("flip", "variant").get<std::string>() + " mean / weighted median / max",
                    num(get("flip", "mean"), 4) + " / " + num(get("flip", "weightedMedian"), 4) + " / " +
                        num(get("flip", "max"), 4)});
  }
  return rows;
}

struct Args {
  fs::path out, cases, refs;
  std::vector<std::string> names;
};

Args parseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(s + " needs a value");
      return argv[++i];
    };
    if (s == "--out") a.out = next();
    else if (s == "--cases") a.cases = next();
    else if (s == "--refs") a.refs = next();
    else if (!s.empty() && s[0] == '-') throw std::invalid_argument("unknown option " + s);
    else a.names.push_back(s);
  }
  if (a.out.empty() || a.cases.empty() || a.refs.empty()) {
    throw std::invalid_argument("usage: ct_regression_report --out DIR --cases DIR --refs DIR NAME...");
  }
  return a;
}

std::string nowUtc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
  return buf;
}

}  // namespace

int main(int argc, char** argv) try {
  // --attribute FILE NAME: print one metadata attribute (the case scripts read the Embree ISA).
  if (argc == 4 && std::string(argv[1]) == "--attribute") {
    std::cout << ct::readImageAttribute(argv[2], argv[3]) << "\n";
    return 0;
  }
  const Args args = parseArgs(argc, argv);
  fs::create_directories(args.out);
  const fs::path pngDir = args.out / "png";
  fs::create_directories(pngDir);

  std::vector<ct::regression::ReportCase> cases;
  nlohmann::json summary = {{"generated", nowUtc()}, {"cases", nlohmann::json::array()}};
  std::map<std::string, int> counts;
  std::string refIsa, newIsa;
  for (const std::string& name : args.names) {
    ct::regression::ReportCase c;
    c.name = name;
    nlohmann::json entry = {{"name", name}};
    const fs::path ref = args.refs / (name + ".exr"), out = args.cases / (name + ".exr");
    const fs::path json = args.cases / (name + ".json"), heat = args.cases / (name + ".diff.png");
    const fs::path status = args.cases / (name + ".status");
    try {
      if (fs::exists(ref)) {
        c.refUri = dataUri(displayPng(ref, pngDir / (name + ".ref.png"), c.width, c.height));
        refIsa = ct::readImageAttribute(ref.string(), "curvetrace:embree_isa");
      }
      if (fs::exists(out)) {
        c.newUri = dataUri(displayPng(out, pngDir / (name + ".new.png"), c.width, c.height));
        newIsa = ct::readImageAttribute(out.string(), "curvetrace:embree_isa");
      }
      if (fs::exists(heat)) c.diffUri = dataUri(readFile(heat));
    } catch (const std::exception& e) {
      c.message = e.what();
    }
    if (fs::exists(json)) {
      const nlohmann::json j = nlohmann::json::parse(readFile(json));
      c.verdict = j.value("verdict", "?");
      c.stats = statRows(j);
      entry["diff"] = j;
    } else if (fs::exists(status)) {
      c.verdict = "ERROR";
      c.message = readFile(status);
    } else {
      c.verdict = "NOT RUN";
      c.message = "this case did not run in this ctest invocation";
    }
    entry["verdict"] = c.verdict;
    if (!c.message.empty()) entry["message"] = c.message;
    entry["reference"] = ref.string();
    entry["image"] = out.string();
    entry["heatMap"] = heat.string();
    summary["cases"].push_back(entry);
    ++counts[c.verdict];
    cases.push_back(std::move(c));
  }
  std::string notes = nowUtc() + " - " + std::to_string(cases.size()) + " cases:";
  for (const auto& [verdict, n] : counts) notes += " " + std::to_string(n) + " " + verdict;
  notes += ". Embree ISA: reference " + (refIsa.empty() ? "?" : refIsa) + ", new " + (newIsa.empty() ? "?" : newIsa) +
           ". Images: linear EXR shown as clamped sRGB, 2x.";
  summary["counts"] = counts;
  summary["embreeIsa"] = {{"reference", refIsa}, {"new", newIsa}};
  writeFile(args.out / "report.html", ct::regression::reportHtml("curvetrace regression report", notes, cases));
  writeFile(args.out / "summary.json", summary.dump(2) + "\n");
  std::cout << "wrote " << (args.out / "report.html").string() << " and summary.json (" << notes << ")\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "ct_regression_report: error: " << e.what() << "\n";
  return 1;
}
