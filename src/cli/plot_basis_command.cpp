// curvetrace plot-basis TYPE [--degree n] [-o OUT] [--res WxH] [--spp N] [--threads N]
//                            [--no-title] [--quiet]
// Renders the blending functions b_i(t), t in [0, 1], of a basis as coloured
// tubes over a grid, axes and ticks, seen by an orthographic camera (the
// lecture's blending-function figures), with tick values and b_i names as text.
// TYPE: lagrange (equidistant nodes, any degree), bezier (Bernstein, any degree),
// hermite, bspline (uniform, degree 1..5), catmull_rom.

#include "cli/commands.h"

#include "cli/scene_jobs.h"
#include "image/image_module.h"
#include "render/output.h"
#include "scene/basis_plot.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace ct::cli {

namespace {

struct PlotCliOptions {
  std::string type;
  std::optional<int> degree;
  std::string output;
  std::string res = "640x400";
  int spp = 16;
  int threads = 0;
  bool noTitle = false;
  bool quiet = false;
};

int runPlot(const PlotCliOptions& o) {
  BasisPlotOptions po;
  po.type = parseBasisPlotType(o.type);
  po.degree = o.degree.value_or(3);
  const auto [w, h] = parseResolutionOption(o.res, "--res");
  po.width = w;
  po.height = h;
  po.spp = o.spp;
  po.title = !o.noTitle;
  if (o.threads < 0)
    throw std::invalid_argument("--threads must be >= 0 (0 = all cores), got " +
                                std::to_string(o.threads));
  const std::string output = o.output.empty() ? "out/basis_" + o.type + ".png" : o.output;
  validateOutputPath(output);

  // The plot is lettered and written: load the image module while it is built and rendered.
  const ImageModulePreload preload = preloadImageModule();
  const BasisPlot plot = makeBasisPlot(po);
  throwIfImageModuleFailed();
  const RenderedScene rendered = renderSceneDesc(plot.scene, o.threads, plot.scene.file);
  const bool linear = isLinearOutput(output);
  const Image image = renderedImage(rendered, plot.scene, plot.labels, linear);
  OutputInfo info;
  info.isa = rendered.isa;
  auto meta = outputMetadata(plot.scene, info);
  meta.emplace_back("curvetrace:basis",
                    basisPlotTypeName(po.type) + " degree " + std::to_string(po.degree));
  writeOutputImage(output, image, meta, plot.scene.film.halfFloat);
  if (!o.quiet) {
    std::printf("plotted %zu blending functions of %s (degree %d) in %.3f s\nwrote %s\n",
                blendingFunctionCurves(po.type, po.degree).size(),
                basisPlotTypeName(po.type).c_str(), po.degree, rendered.stats.seconds,
                output.c_str());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

void registerPlotBasisCommand(CLI::App& app, Action& action) {
  auto opts = std::make_shared<PlotCliOptions>();
  auto* cmd = app.add_subcommand("plot-basis",
                                 "Render a basis's blending functions b_i(t) on [0, 1] as a plot");
  cmd->add_option("type", opts->type, "Basis: lagrange, bezier, hermite, bspline, catmull_rom")
      ->required()
      ->check(CLI::IsMember(basisPlotTypeNames()));
  cmd->add_option("--degree", opts->degree,
                  "Degree (default 3): lagrange and bezier 1.." + std::to_string(kMaxPlotDegree) +
                      ", bspline 1..5, hermite and catmull_rom 3");
  cmd->add_option("-o,--output", opts->output,
                  "Output image (.png, .exr, ...); default out/basis_<type>.png");
  cmd->add_option("--res", opts->res, "Resolution WIDTHxHEIGHT (default 640x400)");
  cmd->add_option("--spp", opts->spp, "Samples per pixel (default 16)")
      ->check(CLI::Range(1, 1 << 16));
  cmd->add_option("--threads", opts->threads, "Threads (default: all cores)");
  cmd->add_flag("--no-title", opts->noTitle, "Leave out the title line");
  cmd->add_flag("-q,--quiet", opts->quiet, "No summary");
  cmd->callback([opts, &action] { action = [opts] { return runPlot(*opts); }; });
}

}  // namespace ct::cli
