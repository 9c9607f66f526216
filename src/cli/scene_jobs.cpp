#include "cli/scene_jobs.h"

#include "cli/output_checks.h"
#include "geometry/traceable_scene.h"
#include "image/text.h"
#include "render/output.h"
#include "scene/scene_parser.h"

#include <sched.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace ct::cli {

namespace fs = std::filesystem;

int availableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

ThreadPlan planSheetThreads(std::size_t tasks, int threads) {
  const int total = threads > 0 ? threads : availableCores();
  if (tasks >= static_cast<std::size_t>(total) && total > 1) return {total, 1};
  return {1, total};
}

void runConcurrently(std::size_t count, int concurrent,
                     const std::function<void(std::size_t)>& fn) {
  std::vector<std::exception_ptr> errors(count);
  auto runOne = [&](std::size_t i) {
    try {
      fn(i);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  const std::size_t workers =
      std::min<std::size_t>(count, static_cast<std::size_t>(std::max(1, concurrent)));
  if (workers <= 1) {
    for (std::size_t i = 0; i < count; ++i) runOne(i);
  } else {
    std::atomic<std::size_t> next{0};
    std::vector<std::thread> pool;
    for (std::size_t w = 0; w < workers; ++w) {
      pool.emplace_back([&] {
        for (std::size_t i = next++; i < count; i = next++) runOne(i);
      });
    }
    for (std::thread& t : pool) t.join();
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

RenderedScene renderSceneDesc(const SceneDesc& desc, int threads, const std::string& label,
                              const std::atomic<bool>* cancel) {
  static std::mutex warnMutex;
  const GeometryOptions geo = geometryOptionsFor(desc, threads);
  const auto scene = TraceableScene::build(desc, geo, [&label](const std::string& warning) {
    const std::lock_guard<std::mutex> lock(warnMutex);
    std::cerr << "curvetrace: warning: " << label << ": " << warning << "\n";
  });
  RenderOptions ro;
  ro.threads = threads;
  ro.cancel = cancel;
  RenderResult r = renderScene(desc, *scene, ro);
  return RenderedScene{std::move(r.film), r.stats, scene->stats().isa};
}

std::pair<int, int> parseResolutionOption(const std::string& text, const std::string& option) {
  const auto bad = [&]() {
    return std::invalid_argument(
        option +
        ": expected WIDTHxHEIGHT with whole numbers from 1 to 16384 (e.g. 320x240), got '" + text +
        "'");
  };
  const auto x = text.find_first_of("xX");
  if (x == std::string::npos || x == 0 || x + 1 >= text.size()) throw bad();
  const std::string w = text.substr(0, x), h = text.substr(x + 1);
  for (const std::string& part : {w, h})
    if (part.find_first_not_of("0123456789") != std::string::npos || part.size() > 5) throw bad();
  const int width = std::stoi(w), height = std::stoi(h);
  if (width < 1 || height < 1 || width > kMaxFilmSide || height > kMaxFilmSide) throw bad();
  if (static_cast<long long>(width) * height > kMaxFilmPixels)
    throw std::invalid_argument(option + ": " + text + " has too many pixels (at most " +
                                std::to_string(kMaxFilmPixels) + ", e.g. 8192x8192)");
  return {width, height};
}

bool isLinearOutput(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".exr";
}

void drawPlotLabels(Image& image, const std::vector<PlotLabel>& labels, bool linear) {
  for (const PlotLabel& l : labels) {
    TextStyle style;
    style.size = std::max(4, l.size);
    style.subscripts = true;
    for (int c = 0; c < 3; ++c) {
      const float v = static_cast<float>(l.color[c]);
      style.color[static_cast<std::size_t>(c)] = linear ? srgbToLinearValue(v) : v;
    }
    const TextAlignX ax = l.alignX == PlotLabel::AlignX::Left     ? TextAlignX::Left
                          : l.alignX == PlotLabel::AlignX::Center ? TextAlignX::Center
                                                                  : TextAlignX::Right;
    const TextAlignY ay = l.alignY == PlotLabel::AlignY::Top      ? TextAlignY::Top
                          : l.alignY == PlotLabel::AlignY::Center ? TextAlignY::Center
                                                                  : TextAlignY::Bottom;
    drawText(image, static_cast<int>(std::lround(l.x)), static_cast<int>(std::lround(l.y)), l.text,
             style, ax, ay);
  }
}

Image renderedImage(const RenderedScene& rendered, const SceneDesc& desc,
                    const std::vector<PlotLabel>& labels, bool linear) {
  Image img =
      linear ? filmToImage(rendered.film, desc.film) : filmToDisplayImage(rendered.film, desc.film);
  drawPlotLabels(img, labels, linear);
  return img;
}

void writeOutputImage(const std::string& path, const Image& image,
                      const std::vector<std::pair<std::string, std::string>>& metadata,
                      bool halfFloat) {
  validateOutputPath(path);
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec)
      throw ImageError(path + ": cannot create folder " + parent.string() + ": " + ec.message());
  }
  WriteOptions wo;
  wo.halfFloat = halfFloat;
  wo.metadata = metadata;
  writeImage(path, image, wo);
}

namespace {

SheetContent sheetContent(const SheetDesc& sheet) {
  SheetContent c;
  c.rows = sheet.rows;
  c.columns = sheet.columns;
  c.title = sheet.title;
  c.rowHeaders = sheet.rowHeaders;
  c.columnHeaders = sheet.columnHeaders;
  c.captions.assign(static_cast<std::size_t>(sheet.rows) * sheet.columns, std::string());
  for (const SheetCellDesc& cell : sheet.cells)
    c.captions[static_cast<std::size_t>(cell.row) * sheet.columns + cell.column] = cell.caption;
  return c;
}

std::array<float, 3> toFloat3(const Vec3& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

SheetStyle sheetStyle(const SheetDesc& sheet) {
  SheetStyle s;
  s.cellWidth = sheet.cellWidth;
  s.cellHeight = sheet.cellHeight;
  s.margin = sheet.margin;
  s.gap = sheet.gap;
  s.titleSize = sheet.titleSize;
  s.headerSize = sheet.headerSize;
  s.captionSize = sheet.captionSize;
  s.background = toFloat3(sheet.background);
  s.textColor = toFloat3(sheet.textColor);
  s.font = sheet.font;
  return s;
}

}  // namespace

SheetRenderResult renderSheetTo(const SheetDesc& sheet, const std::vector<std::string>& outputs,
                                const SheetRenderOptions& options) {
  if (outputs.empty()) throw std::invalid_argument("renderSheetTo: no output");
  for (const std::string& out : outputs) validateOutputPath(out);
  // No output may replace the sheet, its base scene or a map a cell reads.
  std::vector<std::string> inputs = sheet.dependencies;
  for (const SheetCellDesc& cell : sheet.cells) {
    const std::vector<std::string> files = sceneInputFiles(cell.scene);
    inputs.insert(inputs.end(), files.begin(), files.end());
  }
  checkOutputPaths(outputs, inputs);
  const ThreadPlan plan = planSheetThreads(sheet.cells.size(), options.threads);
  std::vector<RenderedScene> rendered(sheet.cells.size());
  std::mutex printMutex;
  runConcurrently(sheet.cells.size(), plan.concurrent, [&](std::size_t i) {
    const SheetCellDesc& cell = sheet.cells[i];
    rendered[i] = renderSceneDesc(cell.scene, plan.threadsEach, sheet.file + ": cell " + cell.name,
                                  options.cancel);
    if (!options.quiet) {
      const std::lock_guard<std::mutex> lock(printMutex);
      std::printf("cell %-24s %7.3f s  (%d thread%s)\n", cell.name.c_str(),
                  rendered[i].stats.seconds, rendered[i].stats.threads,
                  rendered[i].stats.threads == 1 ? "" : "s");
      std::fflush(stdout);
    }
  });

  SheetRenderResult result;
  for (const RenderedScene& r : rendered)
    result.interrupted = result.interrupted || r.stats.interrupted;
  const SheetContent content = sheetContent(sheet);
  const SheetStyle style = sheetStyle(sheet);
  const SheetLayout layout = layoutSheet(content, style);
  std::vector<std::pair<std::string, std::string>> meta{
      {"curvetrace:sheet", sheet.file},
      {"curvetrace:version", curvetraceVersion()},
      {"curvetrace:cells", std::to_string(sheet.cells.size())},
      {"curvetrace:resolution", std::to_string(layout.width) + "x" + std::to_string(layout.height)},
      {"Software", "curvetrace " + curvetraceVersion()},
  };
  if (!rendered.empty()) {
    meta.emplace_back("curvetrace:embree_isa", rendered.front().isa);
    meta.emplace_back("curvetrace:cell_spp", std::to_string(sheet.cells.front().scene.film.spp));
  }
  if (result.interrupted) meta.emplace_back("curvetrace:partial", "true");
  meta.insert(meta.end(), options.metadata.begin(), options.metadata.end());

  // Text is drawn on this thread only (FreeType is not used concurrently).
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const bool linear = isLinearOutput(outputs[k]);
    std::vector<Image> images(sheet.cells.size());
    for (std::size_t i = 0; i < sheet.cells.size(); ++i)
      images[i] = renderedImage(rendered[i], sheet.cells[i].scene, sheet.cells[i].labels, linear);
    std::vector<const Image*> placed(static_cast<std::size_t>(sheet.rows) * sheet.columns, nullptr);
    for (std::size_t i = 0; i < sheet.cells.size(); ++i)
      placed[static_cast<std::size_t>(sheet.cells[i].row) * sheet.columns + sheet.cells[i].column] =
          &images[i];
    Image image = composeSheet(layout, content, style, placed,
                               linear ? SheetColorSpace::Linear : SheetColorSpace::Display);
    writeOutputImage(outputs[k], image, meta);
    if (k > 0) continue;
    result.image = std::move(image);

    std::string cellDir = options.cellImages;
    if (cellDir.empty() && !sheet.cellImages.empty()) {
      const fs::path p(sheet.cellImages);
      cellDir = p.is_absolute() ? p.string() : (fs::path(outputs[k]).parent_path() / p).string();
    }
    if (cellDir.empty()) continue;
    const std::string ext = fs::path(outputs[k]).extension().string();
    for (std::size_t i = 0; i < sheet.cells.size(); ++i) {
      const SheetCellDesc& cell = sheet.cells[i];
      const std::string path = (fs::path(cellDir) / (cell.name + ext)).string();
      OutputInfo info;
      info.isa = rendered[i].isa;
      info.partial = rendered[i].stats.interrupted;
      writeOutputImage(path, images[i], outputMetadata(cell.scene, info),
                       cell.scene.film.halfFloat);
      result.cellFiles.push_back(path);
    }
  }
  return result;
}

}  // namespace ct::cli
