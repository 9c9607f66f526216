// curvetrace sheet SHEET.json [-o OUT] [--spp N] [--cell-size WxH] [--threads N]
//                             [--cells DIR] [--quiet]
// Renders every cell of a comparison sheet (format: scene/sheet_parser.h and the
// README) and writes the composed grid with its title, headers and captions.
// .exr writes linear values, other formats display sRGB. Cells render in
// parallel under the plan of cli/scene_jobs.h.

#include "cli/commands.h"

#include "cli/scene_jobs.h"
#include "image/image_module.h"
#include "render/interrupt.h"
#include "scene/sheet_parser.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace ct::cli {

namespace {

struct SheetCliOptions {
  std::string sheet;
  std::string output;
  std::optional<int> spp;
  std::string cellSize;
  int threads = 0;
  std::string cells;
  bool quiet = false;
};

int runSheet(const SheetCliOptions& o) {
  SheetOverrides overrides;
  if (o.spp) {
    if (*o.spp <= 0 || *o.spp > kMaxFilmSpp)
      throw std::invalid_argument("--spp must be in 1.." + std::to_string(kMaxFilmSpp) +
                                  ", got " + std::to_string(*o.spp));
    overrides.spp = *o.spp;
  }
  if (!o.cellSize.empty()) {
    const auto [w, h] = parseResolutionOption(o.cellSize, "--cell-size");
    overrides.cellWidth = w;
    overrides.cellHeight = h;
  }
  if (o.threads < 0)
    throw std::invalid_argument("--threads must be >= 0 (0 = all cores), got " +
                                std::to_string(o.threads));
  const std::string output = o.output.empty()
                                 ? "out/" + std::filesystem::path(o.sheet).stem().string() + ".png"
                                 : o.output;

  const auto start = std::chrono::steady_clock::now();
  const SheetDesc sheet = loadSheet(o.sheet, overrides);
  // A sheet is an image: load the image module while the cells are rendered (after parsing,
  // as in `render`).
  const ImageModulePreload preload = preloadImageModule();
  installInterruptHandlers();
  struct Restore {
    ~Restore() { removeInterruptHandlers(); }
  } restore;

  SheetRenderOptions ro;
  ro.threads = o.threads;
  ro.cellImages = o.cells;
  ro.quiet = o.quiet;
  ro.cancel = &interruptFlag();
  const ThreadPlan plan = planSheetThreads(sheet.cells.size(), o.threads);
  throwIfImageModuleFailed();  // not worth rendering cells that could not be written
  const SheetRenderResult result = renderSheetTo(sheet, {output}, ro);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet) {
    std::printf("sheet %dx%d cells of %dx%d, %d at a time with %d thread%s each, %.3f s\n",
                sheet.rows, sheet.columns, sheet.cellWidth, sheet.cellHeight, plan.concurrent,
                plan.threadsEach, plan.threadsEach == 1 ? "" : "s", seconds);
    std::printf("wrote %s (%dx%d)%s\n", output.c_str(), result.image.width, result.image.height,
                result.interrupted ? " (partial)" : "");
    for (const std::string& f : result.cellFiles) std::printf("wrote %s\n", f.c_str());
    std::fflush(stdout);
  }
  if (result.interrupted) {
    std::cerr << "curvetrace: sheet interrupted; the image written is partial\n";
    return interruptExitStatus();
  }
  return 0;
}

}  // namespace

void registerSheetCommand(CLI::App& app, Action& action) {
  auto opts = std::make_shared<SheetCliOptions>();
  auto* cmd = app.add_subcommand(
      "sheet", "Render a comparison sheet: a grid of scene variants with headers and captions");
  cmd->add_option("sheet", opts->sheet, "Sheet file (JSON with `base` and `cells`)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opts->output,
                  "Output image (.png, .exr, .jpg, .tif); default out/<sheet>.png");
  cmd->add_option("--spp", opts->spp, "Samples per pixel for every cell (overrides the scenes)");
  cmd->add_option("--cell-size", opts->cellSize,
                  "Cell resolution WIDTHxHEIGHT (overrides cell_size)");
  cmd->add_option("--threads", opts->threads, "Threads in total (default: all cores)");
  cmd->add_option("--cells", opts->cells, "Also write each cell's own image into this folder");
  cmd->add_flag("-q,--quiet", opts->quiet, "No summary");
  cmd->callback([opts, &action] { action = [opts] { return runSheet(*opts); }; });
}

}  // namespace ct::cli
