// curvetrace render SCENE [-o OUT]... [--spp N] [--res WxH] [--threads N] [--seed S]
//                         [--set /json/pointer=value]... [--quiet]
//                         [--frames A:B[:STEP]] [--fps F]
// Loads the scene (command-line values override the file), builds the Embree
// scene, renders it in tiles and writes every output. Ctrl-C stops after the
// tiles in progress and writes the partial image (exit status 130, 143 for SIGTERM). With
// --frames each frame is rendered in turn and written under its own name
// (frame_sequence.h); Ctrl-C writes the current frame's partial image and
// stops. The traceable scene is built once when only the camera moves, else
// once per frame (moving geometry is placed over each frame's shutter).

#include "cli/commands.h"

#include "cli/fast_exit.h"
#include "cli/frame_sequence.h"
#include "cli/huge_pages.h"
#include "cli/output_checks.h"
#include "cli/scene_jobs.h"

#include "geometry/traceable_scene.h"
#include "image/image_module.h"
#include "render/interrupt.h"
#include "render/output.h"
#include "render/renderer.h"
#include "scene/scene_parser.h"
#include "scene/scene_time.h"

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
  std::string frames;         ///< --frames A:B[:STEP]; empty = one render of animation.frame
  std::optional<double> fps;  ///< --fps (overrides animation.fps)
  bool quiet = false;
};

/// "640x360" -> (640, 360), within the scene format's film limits.
std::pair<int, int> parseResolution(const std::string& text) { return parseResolutionOption(text, "--res"); }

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

/// True if one traceable scene serves every frame: nothing but (maybe) the camera moves, and
/// no flat curve's tessellation depends on where the camera is.
bool geometryIsStatic(const SceneDesc& desc) {
  if (hasMovingGeometry(desc)) return false;
  if (!desc.camera.path) return true;
  for (const CurveDesc& c : desc.curves)
    if (c.shape == CurveDesc::Shape::Flat) return false;
  return true;
}

int runRender(const RenderCliOptions& o) {
  const std::vector<SceneOverride> overrides = parseOverrides(o.sets);
  std::optional<std::pair<int, int>> res;
  if (!o.res.empty()) res = parseResolution(o.res);
  if (o.spp && (*o.spp <= 0 || *o.spp > kMaxFilmSpp)) {
    throw std::invalid_argument("--spp must be in 1.." + std::to_string(kMaxFilmSpp) + ", got " + std::to_string(*o.spp));
  }
  if (o.threads && *o.threads < 0) {
    throw std::invalid_argument("--threads must be >= 0 (0 = all cores), got " + std::to_string(*o.threads));
  }
  if (o.fps && !(*o.fps > 0.0 && *o.fps <= 1e6)) {
    throw std::invalid_argument("--fps must be in (0, 1e6], got " + std::to_string(*o.fps));
  }
  const bool sequence = !o.frames.empty();
  const std::vector<int> frames = sequence ? parseFrameRange(o.frames) : std::vector<int>{};

  {
    std::error_code ec;
    const std::uintmax_t bytes = std::filesystem::file_size(o.scene, ec);
    if (!ec) restartWithHugePages(bytes);  // returns when it does not restart
  }
  SceneDesc desc = loadScene(o.scene, overrides);
  if (res) {
    desc.film.width = res->first;
    desc.film.height = res->second;
  }
  if (o.spp) desc.film.spp = *o.spp;
  if (o.seed) desc.film.seed = *o.seed;
  if (o.fps) desc.animation.fps = *o.fps;

  std::vector<std::string> outputs = o.outputs;
  if (outputs.empty()) outputs = desc.film.outputs;
  if (outputs.empty()) outputs.push_back("out/" + std::filesystem::path(o.scene).stem().string() + ".png");
  for (const std::string& path : outputs) validateOutputPath(sequence ? frameOutputPath(path, frames[0]) : path);
  // Before any work: no output may overwrite the scene or a map it reads, and every folder must be writable.
  checkOutputPaths(outputs, sceneInputFiles(desc));
  if (sequence)
    for (int f : frames)
      for (const std::string& path : outputs) checkOutputPath(frameOutputPath(path, f), sceneInputFiles(desc));
  // Images will be written: load the image module while the scene is built and rendered. Not
  // earlier: a scene that fails to parse then never pays for the load, and starting before the
  // parse gained nothing measurable (docs/performance.md, "Fifth session").
  const ImageModulePreload preload = preloadImageModule();

  installInterruptHandlers();
  struct Restore {
    ~Restore() { removeInterruptHandlers(); }
  } restore;

  GeometryOptions geo = geometryOptionsFor(desc, o.threads.value_or(0));
  const auto warn = [](const std::string& warning) { std::cerr << "curvetrace: warning: " << warning << "\n"; };
  const bool reuse = geometryIsStatic(desc);
  std::unique_ptr<TraceableScene> scene;
  const std::size_t frameCount = sequence ? frames.size() : 1;
  // One build serves every frame: its split may spend the rays of all of them.
  if (reuse) geo.split.expectedRays *= static_cast<double>(frameCount);
  for (std::size_t k = 0; k < frameCount; ++k) {
    if (sequence) {
      desc.animation.frame = frames[k];
      if (!o.quiet) std::fprintf(stderr, "frame %d (%zu of %zu)\n", frames[k], k + 1, frameCount);
    }
    // Moving geometry is placed per frame (its time steps span this frame's shutter).
    const bool rebuilt = !scene || !reuse;
    if (rebuilt) scene = TraceableScene::build(desc, geo, warn);
    if (interruptFlag().load()) {
      if (sequence && k > 0)
        std::cerr << "curvetrace: interrupted before rendering frame " << frames[k] << "; earlier frames are complete\n";
      else
        std::cerr << "curvetrace: interrupted before rendering; nothing written\n";
      return exitWhenDone(interruptExitStatus());
    }
    // No render whose result could not be written (a load still in progress is not waited for).
    throwIfImageModuleFailed();

    RenderOptions ro;
    ro.threads = o.threads.value_or(0);
    ro.progress = !o.quiet;
    ro.cancel = &interruptFlag();
    const RenderResult result = renderScene(desc, *scene, ro);
    const RenderStats& st = result.stats;

    OutputInfo info;
    info.isa = scene->stats().isa;
    info.partial = st.interrupted;
    std::vector<std::string> written;
    for (const std::string& path : outputs) {
      written.push_back(sequence ? frameOutputPath(path, frames[k]) : path);
      writeFilm(written.back(), result.film, desc, info);
    }

    if (!o.quiet) {
      const BuildStats& bs = scene->stats();
      if (rebuilt) {
        std::printf("scene build  %8.3f s  (%zu curve segments, %zu traced, %.1f MiB of buffers, Embree %s)\n",
                    bs.seconds, bs.curveSegments, bs.tracedSegments, static_cast<double>(bs.bytes) / (1024.0 * 1024.0),
                    bs.isa.c_str());
        if (bs.splitRefinements > 0) {
          std::printf("             (pieces of %g radii instead of %g: the render's rays pay for finer ones;"
                      " geometry.split_refine_pieces_per_ray)\n",
                      bs.split.lengthRatio, bs.split.lengthRatio * (1 << bs.splitRefinements));
        }
        if (bs.chords > 0) {
          std::printf("             (%zu of them traced as %zu round linear chords within %g of the radius and %g pixel;"
                      " geometry.chord_tolerance)\n", bs.chordPieces, bs.chords, desc.geometry.chordTolerance,
                      desc.geometry.chordPixelTolerance);
        }
        if (bs.wantedChords > 0) {
          std::printf("             (round curves traced exact: their %zu chords cost more than the render's rays pay for;"
                      " geometry.chords_per_ray)\n", bs.wantedChords);
        }
        if (bs.unsplitSegments > 0) {
          std::printf("             (%zu segments drawn whole: the render's rays do not pay for their pieces;"
                      " geometry.split_pieces_per_ray)\n", bs.unsplitSegments);
        }
      } else {
        std::printf("scene build  (reused: only the camera moves)\n");
      }
      std::printf("render       %8.3f s  (%dx%d, %d spp, %d threads)\n", st.seconds, desc.film.width,
                  desc.film.height, desc.film.spp, st.threads);
      std::printf("rays         %8.2f M  (%.2f Mrays/s)\n", static_cast<double>(st.rays) * 1e-6,
                  st.mraysPerSecond());
      const std::string huge = hugePageNote();
      std::printf("peak memory  %8.1f MiB%s%s\n", peakMemoryMiB(), huge.empty() ? "" : "  ", huge.c_str());
      for (const std::string& path : written) std::printf("wrote %s%s\n", path.c_str(), st.interrupted ? " (partial)" : "");
      std::fflush(stdout);
    }
    if (st.interrupted) {
      std::cerr << "curvetrace: render interrupted after " << st.tilesDone << " of " << st.tilesTotal
                << " tiles; the images written are partial (unrendered pixels are black/transparent)";
      if (sequence && k + 1 < frameCount) std::cerr << "; frames after " << frames[k] << " were not rendered";
      std::cerr << "\n";
      return exitWhenDone(interruptExitStatus());
    }
  }
  return exitWhenDone(0);  // every image is written and closed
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
  cmd->add_option("--frames", opts->frames,
                  "Render frames A..B (A:B, or A:B:STEP) of the animation; each output gets the frame number "
                  "(out.png -> out.0001.png, or at a %04d in the name)");
  cmd->add_option("--fps", opts->fps, "Frames per second (overrides animation.fps; frame f is at time f / fps)");
  cmd->add_flag("-q,--quiet", opts->quiet, "No progress or summary");
  cmd->callback([opts, &action] { action = [opts] { return runRender(*opts); }; });
}

}  // namespace ct::cli
