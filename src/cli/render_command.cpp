// curvetrace render SCENE [-o OUT]... [--spp N] [--res WxH] [--threads N] [--seed S]
//                         [--set /json/pointer=value]... [--quiet]
// Loads the scene (command-line values override the file), builds the Embree
// scene, renders it in tiles and writes every output. Ctrl-C stops after the
// tiles in progress and writes the partial image (exit status 130).

#include "cli/commands.h"

#include "geometry/traceable_scene.h"
#include "render/interrupt.h"
#include "render/output.h"
#include "render/renderer.h"
#include "scene/scene_parser.h"

#include <CLI/CLI.hpp>

#include <sys/resource.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ct::cli {

namespace {

struct RenderCliOptions {
  std::string scene;
  std::vector<std::string> outputs;
  std::optional<int> spp;
  std::string res;
  std::optional<int> threads;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;
  bool quiet = false;
};

/// "640x360" -> (640, 360).
std::pair<int, int> parseResolution(const std::string& text) {
  const auto x = text.find_first_of("xX");
  const auto bad = [&text]() {
    return std::invalid_argument("--res: expected WIDTHxHEIGHT with positive integers (e.g. 640x360), got '" +
                                 text + "'");
  };
  if (x == std::string::npos || x == 0 || x + 1 >= text.size()) throw bad();
  const std::string w = text.substr(0, x), h = text.substr(x + 1);
  for (const std::string& part : {w, h}) {
    if (part.find_first_not_of("0123456789") != std::string::npos || part.size() > 6) throw bad();
  }
  const int width = std::stoi(w), height = std::stoi(h);
  if (width <= 0 || height <= 0) throw bad();
  return {width, height};
}

std::vector<SceneOverride> parseOverrides(const std::vector<std::string>& sets) {
  std::vector<SceneOverride> out;
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0 || s[0] != '/') {
      throw std::invalid_argument("--set: expected /json/pointer=value, got '" + s + "'");
    }
    out.push_back({s.substr(0, eq), s.substr(eq + 1)});
  }
  return out;
}

double peakMemoryMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

int runRender(const RenderCliOptions& o) {
  const std::vector<SceneOverride> overrides = parseOverrides(o.sets);
  std::optional<std::pair<int, int>> res;
  if (!o.res.empty()) res = parseResolution(o.res);
  if (o.spp && *o.spp <= 0) throw std::invalid_argument("--spp must be positive, got " + std::to_string(*o.spp));
  if (o.threads && *o.threads < 0) {
    throw std::invalid_argument("--threads must be >= 0 (0 = all cores), got " + std::to_string(*o.threads));
  }

  SceneDesc desc = loadScene(o.scene, overrides);
  if (res) {
    desc.film.width = res->first;
    desc.film.height = res->second;
  }
  if (o.spp) desc.film.spp = *o.spp;
  if (o.seed) desc.film.seed = *o.seed;

  std::vector<std::string> outputs = o.outputs;
  if (outputs.empty()) outputs = desc.film.outputs;
  if (outputs.empty()) outputs.push_back("out/" + std::filesystem::path(o.scene).stem().string() + ".png");
  for (const std::string& path : outputs) validateOutputPath(path);

  installInterruptHandlers();
  struct Restore {
    ~Restore() { removeInterruptHandlers(); }
  } restore;

  GeometryOptions geo;
  geo.imageHeight = desc.film.height;
  geo.threads = o.threads.value_or(0);
  const auto scene = TraceableScene::build(desc, geo, [](const std::string& warning) {
    std::cerr << "curvetrace: warning: " << warning << "\n";
  });
  if (interruptFlag().load()) {
    std::cerr << "curvetrace: interrupted before rendering; nothing written\n";
    return 130;
  }

  RenderOptions ro;
  ro.threads = o.threads.value_or(0);
  ro.progress = !o.quiet;
  ro.cancel = &interruptFlag();
  const RenderResult result = renderScene(desc, *scene, ro);
  const RenderStats& st = result.stats;

  OutputInfo info;
  info.isa = scene->stats().isa;
  info.partial = st.interrupted;
  for (const std::string& path : outputs) writeFilm(path, result.film, desc, info);

  if (!o.quiet) {
    const BuildStats& bs = scene->stats();
    std::printf("scene build  %8.3f s  (%zu curve segments, %.1f MiB of buffers, Embree %s)\n", bs.seconds,
                bs.curveSegments, static_cast<double>(bs.bytes) / (1024.0 * 1024.0), bs.isa.c_str());
    std::printf("render       %8.3f s  (%dx%d, %d spp, %d threads)\n", st.seconds, desc.film.width, desc.film.height,
                desc.film.spp, st.threads);
    std::printf("rays         %8.2f M  (%.2f Mrays/s)\n", static_cast<double>(st.rays) * 1e-6, st.mraysPerSecond());
    std::printf("peak memory  %8.1f MiB\n", peakMemoryMiB());
    for (const std::string& path : outputs) std::printf("wrote %s%s\n", path.c_str(), st.interrupted ? " (partial)" : "");
    std::fflush(stdout);
  }
  if (st.interrupted) {
    std::cerr << "curvetrace: render interrupted after " << st.tilesDone << " of " << st.tilesTotal
              << " tiles; the images written are partial (unrendered pixels are black/transparent)\n";
    return 130;
  }
  return 0;
}

}  // namespace

void registerRenderCommand(CLI::App& app, Action& action) {
  auto opts = std::make_shared<RenderCliOptions>();
  auto* cmd = app.add_subcommand("render", "Render a scene file to EXR/PNG images");
  cmd->add_option("scene", opts->scene, "Scene file (JSON)")->required();
  cmd->add_option("-o,--output", opts->outputs,
                  "Output image; format by extension (.exr, .png, .jpg, .tif); repeatable. "
                  "Default: the scene's film.outputs, else out/<scene>.png");
  cmd->add_option("--spp", opts->spp, "Samples per pixel (overrides film.spp)");
  cmd->add_option("--res", opts->res, "Resolution WIDTHxHEIGHT (overrides film.resolution)");
  cmd->add_option("--threads", opts->threads, "Worker threads (default: all cores)");
  cmd->add_option("--seed", opts->seed, "Random seed (overrides film.seed)");
  cmd->add_option("--set", opts->sets, "Override a scene value: /json/pointer=value (value is JSON or a string); repeatable");
  cmd->add_flag("-q,--quiet", opts->quiet, "No progress or summary");
  cmd->callback([opts, &action] { action = [opts] { return runRender(*opts); }; });
}

}  // namespace ct::cli
