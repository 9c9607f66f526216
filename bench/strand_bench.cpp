// strand_bench: the performance harness of issue 7 (docs/performance.md).
//
//   strand_bench [--quick] [--json OUT] [--sizes 1000,10000,...] [--variant single|multi|all]
//                [--shape round|flat|all] [--res 512] [--spp 1] [--path-spp 1] [--threads 0]
//                [--seed 1] [--raw full|basic|none] [--no-split] [--split-ratio K]
//                [--split-per-ray P] [--split-refine P] [--chords TOL] [--scaling]
//                [--ratio-threads 1] [--raw-only NAME,NAME...] [--no-load]
//   strand_bench --write-scene FILE --variant single|multi --n N --shape round|flat
//                [--res 512] [--spp 1] [--seed 1]
//   strand_bench --time-load FILE [--whole]
//
// Every (variant, shape, N) is measured in a child process of its own (this binary
// with --child), so the peak RSS it reports (VmHWM) belongs to that configuration
// alone. The child builds curvetrace's scene, renders primary rays (debug integrator,
// 1 spp, shading included) and the path tracer, then traces the very same camera rays
// through bare Embree scenes of the same curves (raw_embree.h) and prints "key value"
// lines that the parent collects into a table and, with --json, a JSON file.
// Then (unless --no-load) it writes the configuration as a scene file and times what
// `curvetrace render` does with one before its build: the file read and parsed into a
// SceneDesc (--time-load, a child of its own for its peak), with the curves parsed one by
// one as curvetrace does (json::Deferral) and, for comparison, whole (--whole).
// Exit status: 0, or 1 when a child crashed or curvetrace and raw Embree disagree on
// which camera rays hit (never because of timing).

#include "bench/raw_embree.h"
#include "bench/strand_field.h"

#include "geometry/curve_lowering.h"
#include "geometry/embree_scene.h"
#include "geometry/flat_tessellation.h"
#include "render/renderer.h"
#include "scene/file_text.h"
#include "scene/json_document.h"
#include "scene/scene_parser.h"

#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ct::bench {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// VmHWM / VmRSS of this process in MiB (Linux /proc/self/status).
double procStatusMiB(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(in, line)) {
    if (line.compare(0, n, key) == 0) return std::atof(line.c_str() + n + 1) / 1024.0;
  }
  return 0.0;
}

struct Options {
  bool quick = false;
  bool child = false;
  std::string json;
  std::string writeScene;
  std::string timeLoad;  ///< --time-load: load this scene file, nothing else
  bool whole = false;    ///< --whole: ... parsing it whole (no deferred curves)
  bool load = true;      ///< the parent times the scene file of each configuration
  std::vector<std::size_t> sizes;
  std::vector<std::string> variants{"single", "multi"};
  std::vector<std::string> shapes{"round", "flat"};
  std::size_t n = 1000;
  int res = 512;
  int spp = 1;
  int pathSpp = 1;
  int threads = 0;
  std::uint64_t seed = 1;
  std::string raw = "full";
  std::vector<std::string> rawOnly;  ///< --raw-only: these raw variants alone (all when empty)
  bool split = true;
  double splitRatio = CurveSplit{}.lengthRatio;
  double splitPerRay = CurveSplit{}.piecesPerRay;  ///< the ray budget of the split (0: none)
  /// The refinement's budget (0: the ratio as given); like a scene file, an explicit
  /// --split-ratio turns it off unless --split-refine is given too.
  double splitRefine = CurveSplit{}.refinePiecesPerRay;
  double chords = GeometryDesc{}.chordTolerance;  ///< --chords: curvetrace's geometry.chord_tolerance (0: exact)
  bool scaling = false;
  int ratioThreads = 1;
  bool noCaps = false;  ///< experiment: curves without end caps
  int primaryOnly = 0;  ///< profiling aid: render primary rays this many times, nothing else
};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

Options parseArgs(int argc, char** argv) {
  Options o;
  bool ratioGiven = false, refineGiven = false;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) throw std::invalid_argument(std::string(argv[i]) + " needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") o.quick = true;
    else if (a == "--child") o.child = true;
    else if (a == "--json") o.json = value(i);
    else if (a == "--write-scene") o.writeScene = value(i);
    else if (a == "--time-load") o.timeLoad = value(i);
    else if (a == "--whole") o.whole = true;
    else if (a == "--no-load") o.load = false;
    else if (a == "--sizes") { o.sizes.clear(); for (auto& s : splitList(value(i))) o.sizes.push_back(std::stoull(s)); }
    else if (a == "--variant") { const std::string v = value(i); o.variants = v == "all" ? std::vector<std::string>{"single", "multi"} : splitList(v); }
    else if (a == "--shape") { const std::string v = value(i); o.shapes = v == "all" ? std::vector<std::string>{"round", "flat"} : splitList(v); }
    else if (a == "--n") o.n = std::stoull(value(i));
    else if (a == "--res") o.res = std::stoi(value(i));
    else if (a == "--spp") o.spp = std::stoi(value(i));
    else if (a == "--path-spp") o.pathSpp = std::stoi(value(i));
    else if (a == "--threads") o.threads = std::stoi(value(i));
    else if (a == "--seed") o.seed = std::stoull(value(i));
    else if (a == "--raw") o.raw = value(i);
    else if (a == "--raw-only") o.rawOnly = splitList(value(i));
    else if (a == "--no-split") o.split = false;
    else if (a == "--split-ratio") o.splitRatio = std::stod(value(i)), ratioGiven = true;
    else if (a == "--split-per-ray") o.splitPerRay = std::stod(value(i));
    else if (a == "--split-refine") o.splitRefine = std::stod(value(i)), refineGiven = true;
    else if (a == "--chords") o.chords = std::stod(value(i));
    else if (a == "--scaling") o.scaling = true;
    else if (a == "--no-caps") o.noCaps = true;
    else if (a == "--primary-only") o.primaryOnly = std::stoi(value(i));
    else if (a == "--ratio-threads") o.ratioThreads = std::stoi(value(i));
    else if (a == "--help" || a == "-h") {
      std::cout << "see the comment at the top of bench/strand_bench.cpp and docs/performance.md\n";
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument '" + a + "'");
    }
  }
  if (ratioGiven && !refineGiven) o.splitRefine = 0.0;
  if (o.res <= 0 || o.res % 4 != 0) throw std::invalid_argument("--res must be a positive multiple of 4");
  if (o.spp <= 0 || o.pathSpp <= 0) throw std::invalid_argument("--spp and --path-spp must be positive");
  return o;
}

StrandFieldParams fieldParams(const Options& o, const std::string& variant, const std::string& shape, std::size_t n) {
  StrandFieldParams p;
  p.variant = parseVariant(variant);
  p.shape = parseShape(shape);
  p.n = n;
  p.width = p.height = o.res;
  p.spp = o.spp;
  p.seed = o.seed;
  return p;
}

// ---------------------------------------------------------------- child: one configuration

void emit(const std::string& key, double v) { std::printf("%s %.6g\n", key.c_str(), v); }

/// `split`: the split curvetrace's build used (its budget's k* and refined ratio applied), so
/// that the raw variants drawing "the same pieces" do; the _k variants take the rule alone at
/// their ratio.
std::vector<RawVariant> rawVariants(const Options& o, const CurveSplit& split, const ChordRule& chords) {
  const unsigned robust = RTC_SCENE_FLAG_ROBUST, compact = RTC_SCENE_FLAG_COMPACT;
  CurveSplit off;
  off.enabled = false;
  auto adaptive = [&](double k) {
    CurveSplit s = split;
    s.enabled = true;
    s.lengthRatio = k;
    s.splitFrom = 2;
    return s;
  };
  // Name, merged, uniform pieces, adaptive split, flags, quality.
  std::vector<RawVariant> v{
      {"percurve_native_robust", false, 1, off, robust, 1},  // curvetrace before issue 7
      {"percurve_split_robust", false, 1, split, robust, 1},   // curvetrace now (same split rule)
      {"merged_native", true, 1, off, 0, 1},
      {"merged_split8", true, 8, off, 0, 1},
      {"merged_adaptive", true, 1, split, 0, 1},
  };
  if (chords.tolerance > 0.0) {  // curvetrace traces chords: the same ones, merged and per curve
    v.push_back({"merged_chords", true, 1, split, 0, 1, 0.0, chords});
    v.push_back({"merged_chords_robust", true, 1, split, robust, 1, 0.0, chords});
  }
  if (o.raw == "full") {
    const std::vector<RawVariant> more{
        {"merged_native_robust", true, 1, off, robust, 1},
        {"merged_native_compact", true, 1, off, compact, 1},
        {"merged_native_low", true, 1, off, 0, 0},
        {"merged_native_high", true, 1, off, 0, 2},
        {"merged_split2", true, 2, off, 0, 1},
        {"merged_split4", true, 4, off, 0, 1},
        {"merged_adaptive_k4", true, 1, adaptive(4.0), 0, 1},
        {"merged_adaptive_k16", true, 1, adaptive(16.0), 0, 1},
        {"merged_adaptive_k32", true, 1, adaptive(32.0), 0, 1},
        {"merged_adaptive_robust", true, 1, split, robust, 1},
        {"merged_adaptive_compact", true, 1, split, compact, 1},
        {"merged_adaptive_high", true, 1, split, 0, 2},
        {"merged_adaptive_low", true, 1, split, 0, 0},
        {"merged_linear_t02", true, 1, off, 0, 1, 0.02},
        {"merged_linear_t05", true, 1, off, 0, 1, 0.05},
        {"merged_linear_t05_robust", true, 1, off, robust, 1, 0.05},
        {"merged_linear_t20", true, 1, off, 0, 1, 0.2},
    };
    v.insert(v.end(), more.begin(), more.end());
  }
  if (!o.rawOnly.empty()) {
    std::vector<RawVariant> chosen;
    for (const std::string& name : o.rawOnly) {
      const auto it = std::find_if(v.begin(), v.end(), [&](const RawVariant& r) { return r.name == name; });
      if (it == v.end()) throw std::invalid_argument("--raw-only: no raw variant '" + name + "' (with --raw " + o.raw + ")");
      chosen.push_back(*it);
    }
    v = chosen;
  }
  return v;
}

/// Best-of-repeats throughput: Mrays per wall-clock second and per CPU second of the
/// process (the latter is what the ratios use: it does not see other load on the machine).
struct Throughput {
  double wall = 0.0;
  double cpu = 0.0;
  void keepBest(double rays, double wallSeconds, double cpuSeconds) {
    wall = std::max(wall, rays / wallSeconds * 1e-6);
    cpu = std::max(cpu, rays / cpuSeconds * 1e-6);
  }
};

/// Renders desc with the debug integrator (shading included) `repeats` times.
Throughput primaryThroughput(SceneDesc& desc, const TraceableScene& scene, int threads, int repeats, Film* film) {
  desc.integrator.type = IntegratorDesc::Type::Debug;
  desc.integrator.debug = IntegratorDesc::Debug::Normal;
  RenderOptions ro;
  ro.threads = threads;
  Throughput t;
  for (int r = 0; r < repeats; ++r) {
    const double cpu0 = workCpuSeconds(threads);
    RenderResult res = renderScene(desc, scene, ro);
    t.keepBest(static_cast<double>(res.stats.rays), res.stats.seconds, workCpuSeconds(threads) - cpu0);
    if (film && r == 0) *film = std::move(res.film);
  }
  return t;
}

/// --time-load: the scene file to a SceneDesc, as `curvetrace render` loads it (or whole).
int runTimeLoad(const Options& o) {
  const auto t0 = Clock::now();
  const double cpu0 = processCpuSeconds();
  SceneDesc desc;
  if (o.whole) {
    FileText file = readFileText(o.timeLoad, std::uintmax_t{1} << 30);
    if (file.status != FileText::Status::Ok) throw std::runtime_error(file.problem("scene file"));
    desc = parseSceneWith(std::move(file.text), o.timeLoad, {}, json::Deferral::None);
  } else {
    desc = loadScene(o.timeLoad);
  }
  emit("load_s", since(t0));
  emit("load_cpu_s", processCpuSeconds() - cpu0);
  emit("load_peak_mib", procStatusMiB("VmHWM:"));
  emit("rss_after_mib", procStatusMiB("VmRSS:"));
  emit("curves", static_cast<double>(desc.curves.size()));
  return 0;
}

int runChild(const Options& o) {
  const std::string variant = o.variants.at(0), shape = o.shapes.at(0);
  const StrandFieldParams params = fieldParams(o, variant, shape, o.n);
  const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
  emit("threads", threads);
  const double rssStart = procStatusMiB("VmRSS:");
  auto t0 = Clock::now();
  SceneDesc desc = makeStrandField(params);
  if (o.noCaps) {
    for (CurveDesc& c : desc.curves) c.endCaps = false;
  }
  emit("gen_s", since(t0));
  const double rssGen = procStatusMiB("VmRSS:");
  emit("rss_desc_mib", rssGen - rssStart);

  desc.geometry.split = o.split;
  desc.geometry.splitLengthRatio = o.splitRatio;
  desc.geometry.splitPiecesPerRay = o.splitPerRay;
  desc.geometry.splitRefinePiecesPerRay = o.splitRefine;
  desc.geometry.chordTolerance = o.chords;
  // The split's ray budget is that of the path render (the primary-ray passes are measurements on top).
  desc.film.spp = o.pathSpp;
  const GeometryOptions geo = geometryOptionsFor(desc, threads);
  desc.film.spp = o.spp;
  t0 = Clock::now();
  const double buildCpu0 = processCpuSeconds();
  const auto scene = TraceableScene::build(desc, geo, {});
  const double buildWall = since(t0);
  emit("build_cpu_s", processCpuSeconds() - buildCpu0);
  const BuildStats& bs = scene->stats();
  const double hwmBuild = procStatusMiB("VmHWM:");
  emit("segments", static_cast<double>(bs.curveSegments));
  emit("traced_segments", static_cast<double>(bs.tracedSegments));
  emit("unsplit_segments", static_cast<double>(bs.unsplitSegments));
  emit("split_length_ratio", bs.split.lengthRatio);
  emit("chords", static_cast<double>(bs.chords));
  emit("lower_s", bs.lowerSeconds);
  emit("bvh_s", bs.bvhSeconds);
  emit("build_s", buildWall);
  emit("buffer_bytes_per_segment", static_cast<double>(bs.bytes) / std::max<std::size_t>(1, bs.curveSegments));
  emit("build_rss_bytes_per_segment",
       (hwmBuild - rssGen) * 1048576.0 / std::max<std::size_t>(1, bs.curveSegments));

  const int repeats = o.quick ? 1 : (o.n >= 100000 ? 2 : 3);
  if (o.primaryOnly > 0) {
    const Throughput t = primaryThroughput(desc, *scene, threads, o.primaryOnly, nullptr);
    emit("primary_mrays", t.wall);
    emit("primary_cpu_mrays", t.cpu);
    return 0;
  }
  Film primaryFilm(1, 1);
  const double primary = primaryThroughput(desc, *scene, threads, repeats, &primaryFilm).wall;
  emit("primary_mrays", primary);

  desc.integrator.type = IntegratorDesc::Type::Path;
  desc.film.spp = o.pathSpp;
  RenderOptions ro;
  ro.threads = threads;
  const RenderResult path = renderScene(desc, *scene, ro);
  emit("path_s", path.stats.seconds);
  emit("path_mrays", path.stats.mraysPerSecond());
  emit("path_samples_per_s", static_cast<double>(params.width) * params.height * o.pathSpp / path.stats.seconds);
  emit("peak_rss_mib", procStatusMiB("VmHWM:"));
  desc.film.spp = o.spp;

  if (o.scaling) {
    SceneDesc d1 = makeStrandField(params);
    const double p1 = primaryThroughput(d1, *scene, 1, repeats, nullptr).wall;
    const double p2 = primaryThroughput(d1, *scene, 2, repeats, nullptr).wall;
    d1.integrator.type = IntegratorDesc::Type::Path;
    d1.film.spp = o.pathSpp;
    RenderOptions r1, r2;
    r1.threads = 1;
    r2.threads = 2;
    const double s1 = renderScene(d1, *scene, r1).stats.seconds;
    const double s2 = renderScene(d1, *scene, r2).stats.seconds;
    emit("scaling_primary_1t_mrays", p1);
    emit("scaling_primary_2t_mrays", p2);
    emit("scaling_primary", p2 / p1);
    emit("scaling_path_1t_s", s1);
    emit("scaling_path_2t_s", s2);
    emit("scaling_path", s1 / s2);
  }

  int status = 0;
  if (o.raw != "none") {
    // The same lowered curves as curvetrace's scene (which keeps only what it traces).
    std::vector<CurveBuffers> lowered;
    lowered.reserve(desc.curves.size());
    for (std::size_t i = 0; i < desc.curves.size(); ++i) {
      lowered.push_back(lowerCurve(desc.curves[i], static_cast<std::uint32_t>(i)));
      if (lowered.back().style == CurveStyle::Flat) prepareFlatCurve(lowered.back(), desc.camera, params.height);
    }
    std::vector<const CurveBuffers*> curves;
    for (const CurveBuffers& b : lowered) curves.push_back(&b);
    const CameraRays rays = makeCameraRays(desc);
    emit("rays", static_cast<double>(rays.size()));
    // The comparison runs on o.ratioThreads threads (1 by default) and counts CPU time.
    const int rt = o.ratioThreads;
    const Throughput ct1 = primaryThroughput(desc, *scene, rt, repeats + 1, nullptr);
    emit("ct_primary_cpu_mrays", ct1.cpu);
    Throughput sceneAlone;
    RawTrace st;
    for (int r = 0; r < repeats + 1; ++r) {
      st = traceScene(*scene, rays, rt);
      sceneAlone.keepBest(static_cast<double>(rays.size()), st.seconds, st.cpuSeconds);
    }
    const double hitFraction = static_cast<double>(st.hits) / std::max<std::size_t>(1, rays.size());
    emit("ct_scene_cpu_mrays", sceneAlone.cpu);
    emit("ct_hit_fraction", hitFraction);
    // 1e3 / (Mrays per second) is nanoseconds per ray: the difference is the renderer's own work.
    emit("ns_renderer_per_ray", 1e3 / ct1.cpu - 1e3 / sceneAlone.cpu);
    struct Packets {
      double mrays = 0.0;
      std::vector<std::uint8_t> hit;
    };
    std::map<std::string, Packets> x16;
    double best = 0.0;
    std::string bestName;
    // curvetrace's chord rule, when its build used chords (its ray budget may refuse them).
    ChordRule chords;
    if (bs.chords > 0) chords = {geo.chordTolerance, geo.chordPixelTolerance, desc.camera, params.height};
    for (const RawVariant& v : rawVariants(o, bs.split, chords)) {
      const double rssBefore = procStatusMiB("VmRSS:");
      const RawScene raw(curves, v, desc.camera, params.height, rt);
      emit("raw." + v.name + ".rss_mib", procStatusMiB("VmRSS:") - rssBefore);
      emit("raw." + v.name + ".build_s", raw.buildSeconds());
      emit("raw." + v.name + ".prims", static_cast<double>(raw.primitives()));
      for (int packet : {1, 8, 16}) {
        Throughput t;
        RawTrace tr;
        for (int r = 0; r < repeats + 1; ++r) {
          tr = raw.trace(rays, packet, rt);
          t.keepBest(static_cast<double>(rays.size()), tr.seconds, tr.cpuSeconds);
        }
        const double mrays = t.cpu;
        const std::string key = "raw." + v.name + ".x" + std::to_string(packet);
        emit(key + "_mrays", mrays);
        if (packet == 16) x16[v.name] = {mrays, tr.hit};
        if (mrays > best) {
          best = mrays;
          bestName = v.name + ".x" + std::to_string(packet);
        }
        // Which camera rays hit: curvetrace (film alpha at 1 spp) against raw Embree.
        if (o.spp == 1 && packet == 1 && (v.name == "percurve_split_robust" || v.name == "percurve_native_robust")) {
          std::size_t differ = 0, hits = 0;
          for (std::size_t i = 0; i < rays.size(); ++i) {
            const PixelValue& px = primaryFilm.at(static_cast<int>(rays.pixel[i] % params.width),
                                                   static_cast<int>(rays.pixel[i] / params.width));
            const bool ct = px.alpha > 0.5f;
            hits += ct;
            differ += ct != (tr.hit[i] != 0);
          }
          const double frac = static_cast<double>(differ) / std::max<std::size_t>(1, hits);
          emit("hitdiff." + v.name, frac);
          // End caps (curvetrace only) cover a few rays; a real disagreement covers many.
          const double limit = v.name == "percurve_split_robust" || !o.split ? 0.02 : 0.05;
          if (frac > limit || hits == 0) {
            std::fprintf(stderr, "strand_bench: curvetrace and raw Embree (%s) disagree on %zu of %zu hit rays\n",
                         v.name.c_str(), differ, hits);
            status = 1;
          }
        }
      }
    }
    emit("best_raw_mrays", best);
    std::printf("best_raw %s\n", bestName.c_str());
    emit("ratio", ct1.cpu / best);
    // The hit's share: curvetrace's scene against the same primitives, flags and packets
    // traced bare. Both must find the same rays hit (curvetrace's end caps lie within the
    // round ends of the bare chords: 0.00 % apart on the quick configurations).
    for (const char* same : {"merged_chords_robust", "merged_adaptive_robust"}) {
      const auto it = x16.find(same);
      if (it == x16.end() || st.hits == 0) continue;
      std::printf("scene_same_raw %s\n", same);
      emit("ns_hit_per_hit", (1e3 / sceneAlone.cpu - 1e3 / it->second.mrays) / hitFraction);
      std::size_t differ = 0;
      for (std::size_t i = 0; i < rays.size(); ++i) differ += st.hit[i] != it->second.hit[i];
      const double frac = static_cast<double>(differ) / static_cast<double>(st.hits);
      emit("hitdiff.scene", frac);
      if (frac > 0.02) {
        std::fprintf(stderr, "strand_bench: curvetrace's scene and raw Embree (%s x16) disagree on %zu of %zu hit rays\n",
                     same, differ, st.hits);
        status = 1;
      }
      break;
    }
  }
  std::fflush(stdout);
  return status;
}

// ---------------------------------------------------------------- parent: table and JSON

using Result = std::map<std::string, std::string>;

double num(const Result& r, const std::string& k) {
  const auto it = r.find(k);
  return it == r.end() ? 0.0 : std::atof(it->second.c_str());
}

std::string selfPath() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find /proc/self/exe");
  buf[n] = 0;
  return buf;
}

/// Runs `strand_bench ARGS` and adds its "key value" lines to out, keys prefixed.
bool runCollect(const std::string& args, const std::string& prefix, Result& out) {
  const std::string cmd = "'" + selfPath() + "' " + args;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return false;
  char line[512];
  while (std::fgets(line, sizeof line, pipe)) {
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    const auto sp = s.find(' ');
    if (sp != std::string::npos) out[prefix + s.substr(0, sp)] = s.substr(sp + 1);
  }
  return pclose(pipe) == 0;
}

bool runOne(const Options& o, const std::string& variant, const std::string& shape, std::size_t n, Result& out) {
  std::ostringstream args;
  args << "--child --variant " << variant << " --shape " << shape << " --n " << n << " --res "
       << o.res << " --spp " << o.spp << " --path-spp " << o.pathSpp << " --threads " << o.threads << " --seed "
       << o.seed << " --raw " << o.raw << " --split-ratio " << o.splitRatio << " --split-per-ray " << o.splitPerRay
       << " --split-refine " << o.splitRefine << " --chords " << o.chords
       << (o.split ? "" : " --no-split")
       << " --ratio-threads " << o.ratioThreads << (o.scaling ? " --scaling" : "") << (o.quick ? " --quick" : "");
  if (!o.rawOnly.empty()) {
    args << " --raw-only ";
    for (std::size_t i = 0; i < o.rawOnly.size(); ++i) args << (i ? "," : "") << o.rawOnly[i];
  }
  const bool ok = runCollect(args.str(), "", out);
  out["variant"] = variant;
  out["shape"] = shape;
  out["n"] = std::to_string(n);
  return ok;
}

/// Writes the configuration as a scene file and times its load both ways (file.*, whole.*).
bool timeSceneFile(const Options& o, const std::string& variant, const std::string& shape, std::size_t n, Result& out) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
      ("strand_bench_" + std::to_string(getpid()) + "_" + variant + "_" + shape + "_" + std::to_string(n) + ".json");
  {
    std::ofstream f(path);
    writeStrandFieldJson(fieldParams(o, variant, shape, n), f);
    if (!f) return false;
  }
  std::error_code ec;
  out["file_mb"] = std::to_string(static_cast<double>(std::filesystem::file_size(path, ec)) * 1e-6);
  const std::string quoted = "'" + path.string() + "'";
  const bool ok = runCollect("--time-load " + quoted, "file.", out) &&
                  runCollect("--time-load " + quoted + " --whole", "whole.", out) &&
                  num(out, "file.curves") == num(out, "whole.curves");
  std::filesystem::remove(path, ec);
  return ok;
}

void printTable(const std::vector<Result>& results) {
  std::printf("\n%-6s %-5s %8s %9s %6s %7s %7s %8s %8s %8s %7s %8s %6s %8s %6s %7s\n", "var", "shape", "N",
              "segments", "split", "conv_s", "bvh_s", "prim_Mr", "ct_cpuMr", "rawcpuMr", "ratio", "path_Mr", "ksps",
              "peakMiB", "B/seg", "hitdif");
  for (const Result& r : results) {
    std::printf("%-6s %-5s %8s %9.0f %6.2f %7.3f %7.3f %8.2f %8.2f %8.2f %7.3f %8.2f %6.0f %8.1f %6.0f %7.4f\n",
                r.at("variant").c_str(), r.at("shape").c_str(), r.at("n").c_str(), num(r, "segments"),
                num(r, "traced_segments") / std::max(1.0, num(r, "segments")), num(r, "lower_s"), num(r, "bvh_s"),
                num(r, "primary_mrays"), num(r, "ct_primary_cpu_mrays"), num(r, "best_raw_mrays"), num(r, "ratio"),
                num(r, "path_mrays"), num(r, "path_samples_per_s") * 1e-3, num(r, "peak_rss_mib"),
                num(r, "build_rss_bytes_per_segment"), num(r, "hitdiff.percurve_split_robust"));
  }
  if (results.front().count("file.load_s")) {
    std::printf("\nscene file -> SceneDesc (what render does before its build; curves parsed one by one, and whole)\n");
    std::printf("%-6s %-5s %8s %8s %8s %9s %9s %9s %9s\n", "var", "shape", "N", "file_MB", "load_s", "peak_MiB",
                "whole_s", "whole_MiB", "rss_MiB");
    for (const Result& r : results) {
      if (!r.count("file.load_s")) continue;
      std::printf("%-6s %-5s %8s %8.1f %8.3f %9.1f %9.3f %9.1f %9.1f\n", r.at("variant").c_str(), r.at("shape").c_str(),
                  r.at("n").c_str(), num(r, "file_mb"), num(r, "file.load_s"), num(r, "file.load_peak_mib"),
                  num(r, "whole.load_s"), num(r, "whole.load_peak_mib"), num(r, "file.rss_after_mib"));
    }
  }
  // The raw variants, one table per configuration.
  for (const Result& r : results) {
    std::printf("\nraw Embree, %s %s N=%s (Mrays per CPU second, rtcIntersect1 / 8 / 16; build s; primitives)\n",
                r.at("variant").c_str(), r.at("shape").c_str(), r.at("n").c_str());
    for (const auto& [k, v] : r) {
      if (k.rfind("raw.", 0) != 0 || k.size() < 9 || k.compare(k.size() - 8, 8, ".build_s") != 0) continue;
      const std::string name = k.substr(4, k.size() - 12);
      const std::string p = "raw." + name;
      std::printf("  %-26s %7.2f %7.2f %7.2f   %7.3f s  %9.0f\n", name.c_str(), num(r, p + ".x1_mrays"),
                  num(r, p + ".x8_mrays"), num(r, p + ".x16_mrays"), num(r, p + ".build_s"), num(r, p + ".prims"));
    }
    if (r.count("best_raw")) std::printf("  best: %s; curvetrace/best = %.3f\n", r.at("best_raw").c_str(), num(r, "ratio"));
    if (r.count("ct_scene_cpu_mrays")) {
      std::printf(
          "  curvetrace's scene alone (intersectCoherent: packets and hit reconstruction) %.2f, "
          "it/best = %.3f; the renderer's own work %.0f ns per ray\n",
          num(r, "ct_scene_cpu_mrays"), num(r, "ct_scene_cpu_mrays") / num(r, "best_raw_mrays"),
          num(r, "ns_renderer_per_ray"));
    }
    if (r.count("scene_same_raw")) {
      std::printf(
          "  the hit reconstruction: %.0f ns per hit (%.0f %% of the rays hit), against %s x16,"
          " which disagrees on %.2f %% of the hits\n",
          num(r, "ns_hit_per_hit"), 100.0 * num(r, "ct_hit_fraction"),
          r.at("scene_same_raw").c_str(), 100.0 * num(r, "hitdiff.scene"));
    }
    if (r.count("scaling_primary")) {
      std::printf("  1 -> 2 threads: primary %.2fx (%.2f -> %.2f Mrays/s), path %.2fx (%.3f -> %.3f s)\n",
                  num(r, "scaling_primary"), num(r, "scaling_primary_1t_mrays"), num(r, "scaling_primary_2t_mrays"),
                  num(r, "scaling_path"), num(r, "scaling_path_1t_s"), num(r, "scaling_path_2t_s"));
    }
  }
}

void writeJson(const std::string& path, const Options& o, const std::vector<Result>& results) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "{\n  \"res\": " << o.res << ", \"spp\": " << o.spp << ", \"path_spp\": " << o.pathSpp
      << ", \"threads\": " << o.threads << ", \"seed\": " << o.seed << ",\n  \"results\": [\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    out << "    {";
    bool first = true;
    for (const auto& [k, v] : results[i]) {
      out << (first ? "" : ", ") << "\"" << k << "\": ";
      char* end = nullptr;
      std::strtod(v.c_str(), &end);
      const bool isNumber = !v.empty() && end && *end == '\0' && v != "nan" && v != "inf";
      if (isNumber) out << v; else out << "\"" << v << "\"";
      first = false;
    }
    out << "}" << (i + 1 < results.size() ? ",\n" : "\n");
  }
  out << "  ]\n}\n";
}

int runParent(Options o) {
  if (o.sizes.empty()) {
    o.sizes = o.quick ? std::vector<std::size_t>{1000, 10000} : std::vector<std::size_t>{1000, 10000, 100000, 1000000};
  }
  if (o.quick) {
    if (o.res == 512) o.res = 128;
    if (o.raw == "full") o.raw = "basic";
  }
  std::vector<Result> results;
  int status = 0;
  for (const std::string& variant : o.variants) {
    for (const std::string& shape : o.shapes) {
      for (std::size_t n : o.sizes) {
        Result r;
        const auto t0 = Clock::now();
        bool ok = runOne(o, variant, shape, n, r);
        if (ok && o.load) ok = timeSceneFile(o, variant, shape, n, r);
        std::fprintf(stderr, "strand_bench: %s %s N=%zu: %s (%.1f s)\n", variant.c_str(), shape.c_str(), n,
                     ok ? "ok" : "FAILED", since(t0));
        if (!ok) status = 1;
        results.push_back(std::move(r));
      }
    }
  }
  printTable(results);
  if (!o.json.empty()) writeJson(o.json, o, results);
  std::printf("\n%s\n", status == 0 ? "strand_bench: all configurations ran and agree with raw Embree"
                                    : "strand_bench: FAILED (see messages above)");
  return status;
}

}  // namespace
}  // namespace ct::bench

int main(int argc, char** argv) {
  using namespace ct::bench;
  try {
    const Options o = parseArgs(argc, argv);
    if (!o.writeScene.empty()) {
      std::ofstream out(o.writeScene);
      if (!out) throw std::runtime_error("cannot write " + o.writeScene);
      if (o.variants.size() != 1 || o.shapes.size() != 1) {
        throw std::invalid_argument("--write-scene needs one --variant and one --shape");
      }
      writeStrandFieldJson(fieldParams(o, o.variants[0], o.shapes[0], o.n), out);
      out.close();
      if (!out) throw std::runtime_error("error writing " + o.writeScene);
      return 0;
    }
    if (!o.timeLoad.empty()) return runTimeLoad(o);
    return o.child ? runChild(o) : runParent(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "strand_bench: error: %s\n", e.what());
    return 2;
  }
}
