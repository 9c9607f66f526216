// Sheet files (format in sheet_parser.h): the sheet's own keys are read with
// located errors; each cell's scene is the base document with the merge
// patches applied (nlohmann's merge_patch implements RFC 7386), re-serialised
// and handed to the scene parser with the cell's `set` overrides.

#include "scene/sheet_parser.h"

#include "scene/file_text.h"
#include "scene/json_document.h"
#include "scene/json_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

namespace ct {

namespace fs = std::filesystem;

namespace {

using json::Json;
using json::Node;
using json::ObjectReader;

constexpr std::int64_t kMaxCellSize = 8192;
constexpr std::int64_t kMaxGrid = 64;  ///< rows and columns
constexpr std::uintmax_t kMaxFileBytes = 512u * 1024u * 1024u;

/// Re-raises a scene error found in an in-memory (patched) document without its
/// line and column, which would point into text nobody can see.
[[noreturn]] void rethrowWithoutLines(const SceneError& e) {
  throw SceneError(SourceLoc{e.loc().file, e.loc().path, 0, 0}, e.detail());
}

SceneDesc parseJsonScene(const Json& root, const std::string& path,
                         const std::vector<SceneOverride>& overrides) {
  SceneDesc scene;
  try {
    scene = parseScene(root.dump(2), path, overrides);
  } catch (const SceneError& e) {
    rethrowWithoutLines(e);
  }
  // Lines of the re-serialised text would mislead later messages (geometry warnings).
  auto scrub = [](SourceLoc& loc) { loc.line = loc.column = 0; };
  for (CurveDesc& c : scene.curves) scrub(c.loc);
  for (ObjectDesc& o : scene.objects) scrub(o.loc);
  for (LightDesc& l : scene.lights) scrub(l.loc);
  return scene;
}

/// `rows` / `columns`: an array of header strings or a count.
int readGridAxis(const ObjectReader& r, const char* key, std::vector<std::string>& headers) {
  auto n = r.get(key);
  if (!n) return 0;
  if (n->isNumber()) return static_cast<int>(n->integer(1, kMaxGrid));
  if (!n->isArray())
    n->fail(std::string("expected an array of header strings or a count, got ") + n->describe());
  n->requireArray(1, kMaxGrid);
  for (std::size_t i = 0; i < n->size(); ++i) headers.push_back(n->at(i).string());
  return static_cast<int>(headers.size());
}

bool safeName(const std::string& s) {
  return !s.empty() && s != "." && s != ".." &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) {
           return std::isalnum(c) || c == '_' || c == '-' || c == '.';
         });
}

struct CellPlacement {
  std::optional<Node> node;
  int row = -1;
  int column = -1;
};

BasisPlot readPlot(const Node& n, int width, int height, int sppOverride) {
  const ObjectReader r(n, {"type", "degree", "title", "spp"}, "a plot");
  const Node type = r.require("type");
  BasisPlotOptions o;
  o.type = static_cast<BasisPlotType>(type.choice(basisPlotTypeNames(), "basis"));
  o.degree = static_cast<int>(r.integer("degree", 3, 1, kMaxPlotDegree));
  o.title = r.boolean("title", true);
  o.spp = sppOverride > 0 ? sppOverride : static_cast<int>(r.integer("spp", 16, 1, 1 << 16));
  o.width = width;
  o.height = height;
  try {
    checkBasisPlotDegree(o.type, o.degree);
  } catch (const std::invalid_argument& e) {
    (r.has("degree") ? r.require("degree") : n).fail(e.what());
  }
  try {
    return makeBasisPlot(o);
  } catch (const std::invalid_argument& e) {
    n.fail(e.what());
  }
}

}  // namespace

std::string readSceneText(const std::string& path) {
  const SourceLoc where{path, "", 0, 0};
  std::error_code ec;
  if (!fs::exists(path, ec)) throw SceneError(where, "file not found");
  if (fs::is_directory(path, ec)) throw SceneError(where, "is a directory, not a JSON file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxFileBytes)
    throw SceneError(where, "file is too large (" + std::to_string(size) + " bytes)");
  FileText file = readFileText(path, kMaxFileBytes);
  if (file.status != FileText::Status::Ok) throw SceneError(where, file.problem("the file"));
  return std::move(file.text);
}

bool isSheetFile(const std::string& path) {
  const json::Document doc(readSceneText(path), path);
  return doc.root().is_object() && doc.root().contains("cells");
}

SceneDesc parsePatchedScene(const std::string& text, const std::string& path,
                            const std::vector<std::string>& mergePatches,
                            const std::vector<SceneOverride>& overrides) {
  if (mergePatches.empty()) return parseScene(text, path, overrides);
  const json::Document doc(text, path);
  Json root = doc.root();
  for (std::size_t i = 0; i < mergePatches.size(); ++i) {
    const json::Document patch(mergePatches[i],
                               path + " (merge patch " + std::to_string(i + 1) + ")");
    root.merge_patch(patch.root());
  }
  return parseJsonScene(root, path, overrides);
}

SheetDesc parseSheet(const std::string& text, const std::string& path,
                     const SheetOverrides& overrides) {
  const json::Document doc(text, path);
  const Node root(doc, doc.root(), "");
  if (!root.isObject()) root.fail("expected a sheet object, got " + root.describe());
  const ObjectReader r(
      root,
      {"title", "base", "patch", "rows", "columns", "cell_size", "margin", "gap", "background",
       "text_color", "font", "title_size", "header_size", "caption_size", "cell_images", "cells"},
      "a sheet");
  const fs::path dir = fs::path(path).parent_path();
  auto resolve = [&dir](const std::string& file) {
    const fs::path p(file);
    return (p.is_absolute() ? p : dir / p).lexically_normal().string();
  };

  SheetDesc sheet;
  sheet.file = path;
  sheet.dependencies.push_back(path);
  sheet.title = r.string("title", "");
  if (auto cs = r.get("cell_size")) {
    cs->requireArray(2, 2);
    sheet.cellWidth = static_cast<int>(cs->at(0).integer(16, kMaxCellSize));
    sheet.cellHeight = static_cast<int>(cs->at(1).integer(16, kMaxCellSize));
  }
  if (overrides.cellWidth > 0) sheet.cellWidth = overrides.cellWidth;
  if (overrides.cellHeight > 0) sheet.cellHeight = overrides.cellHeight;
  sheet.margin = static_cast<int>(r.integer("margin", sheet.margin, 0, 4096));
  sheet.gap = static_cast<int>(r.integer("gap", sheet.gap, 0, 4096));
  sheet.background = r.color("background", sheet.background);
  sheet.textColor = r.color("text_color", sheet.textColor);
  if (auto f = r.get("font")) {
    sheet.font = resolve(f->string());
    if (!fs::is_regular_file(sheet.font))
      f->fail("font file not found (looked for " + sheet.font + ")");
  }
  sheet.titleSize = static_cast<int>(r.integer("title_size", sheet.titleSize, 4, 512));
  sheet.headerSize = static_cast<int>(r.integer("header_size", sheet.headerSize, 4, 512));
  sheet.captionSize = static_cast<int>(r.integer("caption_size", sheet.captionSize, 4, 512));
  if (auto ci = r.get("cell_images")) {
    sheet.cellImages = ci->string();
    if (sheet.cellImages.empty()) ci->fail("expected a folder name");
  }

  // The base document every scene cell starts from.
  const Node baseNode = r.require("base");
  std::string basePath = path;
  std::string baseText;
  Json baseRoot;
  if (baseNode.isString()) {
    basePath = resolve(baseNode.string());
    if (!fs::is_regular_file(basePath))
      baseNode.fail("base scene not found (looked for " + basePath + ")");
    baseText = readSceneText(basePath);
    baseRoot = json::Document(baseText, basePath).root();
    sheet.dependencies.push_back(basePath);
  } else if (baseNode.isObject()) {
    baseRoot = baseNode.json();
  } else {
    baseNode.fail("expected a scene file name or an inline scene object, got " +
                  baseNode.describe());
  }
  const std::optional<Node> sheetPatch = r.get("patch");
  if (sheetPatch) sheetPatch->requireObject();

  // Grid size and cell placement: explicit places first, then the rest row-major.
  int columns = readGridAxis(r, "columns", sheet.columnHeaders);
  int rows = readGridAxis(r, "rows", sheet.rowHeaders);
  const Node cellsNode = r.require("cells");
  cellsNode.requireArray(1, static_cast<std::size_t>(kMaxGrid * kMaxGrid));
  std::vector<CellPlacement> places(cellsNode.size());
  int maxColumn = -1;
  for (std::size_t i = 0; i < cellsNode.size(); ++i) {
    const Node c = cellsNode.at(i);
    c.requireObject();
    places[i].node = c;
    const bool hasRow = c.json().contains("row"), hasColumn = c.json().contains("column");
    if (hasRow != hasColumn)
      c.fail("give both `row` and `column`, or neither for the next free place");
    if (hasRow) {
      places[i].row = static_cast<int>(
          Node(doc, c.json()["row"], c.pointer() + "/row").integer(0, kMaxGrid - 1));
      places[i].column = static_cast<int>(
          Node(doc, c.json()["column"], c.pointer() + "/column").integer(0, kMaxGrid - 1));
      maxColumn = std::max(maxColumn, places[i].column);
    }
  }
  if (columns == 0)
    columns = maxColumn >= 0
                  ? maxColumn + 1
                  : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(places.size()))));
  std::set<std::pair<int, int>> taken;
  for (const CellPlacement& p : places) {
    if (p.row < 0) continue;
    if (p.column >= columns)
      p.node->fail("column " + std::to_string(p.column) + " is outside the sheet's " +
                   std::to_string(columns) + " columns");
    if (rows > 0 && p.row >= rows)
      p.node->fail("row " + std::to_string(p.row) + " is outside the sheet's " +
                   std::to_string(rows) + " rows");
    if (!taken.insert({p.row, p.column}).second)
      p.node->fail("two cells at row " + std::to_string(p.row) + ", column " +
                   std::to_string(p.column));
  }
  int next = 0;
  for (CellPlacement& p : places) {
    if (p.row >= 0) continue;
    while (taken.count({next / columns, next % columns})) ++next;
    p.row = next / columns;
    p.column = next % columns;
    if ((rows > 0 && p.row >= rows) || p.row >= kMaxGrid)
      p.node->fail("no free place left in the " + std::to_string(rows) + "x" +
                   std::to_string(columns) + " grid");
    taken.insert({p.row, p.column});
  }
  int usedRows = 0;
  for (const CellPlacement& p : places) usedRows = std::max(usedRows, p.row + 1);
  if (rows == 0) rows = usedRows;
  sheet.rows = rows;
  sheet.columns = columns;
  // The composed image is allocated whole: keep it within the film limits.
  const long long sheetWidth = static_cast<long long>(columns) * sheet.cellWidth;
  const long long sheetHeight = static_cast<long long>(rows) * sheet.cellHeight;
  if (sheetWidth > kMaxFilmSide || sheetHeight > kMaxFilmSide ||
      sheetWidth * sheetHeight > kMaxFilmPixels)
    (r.has("cell_size") ? r.require("cell_size") : root)
        .fail("the sheet's " + std::to_string(rows) + "x" + std::to_string(columns) + " cells of " +
              std::to_string(sheet.cellWidth) + "x" + std::to_string(sheet.cellHeight) +
              " pixels would make a " + std::to_string(sheetWidth) + "x" +
              std::to_string(sheetHeight) + " image; at most " + std::to_string(kMaxFilmSide) +
              " pixels per side and " + std::to_string(kMaxFilmPixels) + " in total");

  std::set<std::string> names;
  for (const CellPlacement& p : places) {
    const Node& c = *p.node;
    const ObjectReader cr(c, {"row", "column", "name", "caption", "patch", "set", "plot"},
                          "a sheet cell");
    SheetCellDesc cell;
    cell.row = p.row;
    cell.column = p.column;
    cell.loc = c.loc();
    cell.caption = cr.string("caption", "");
    std::string defaultName(
        1, 'r');  // built by append: GCC 12 warns falsely (-Wrestrict) on "r" + ...
    defaultName.append(std::to_string(p.row)).append("c").append(std::to_string(p.column));
    cell.name = cr.string("name", defaultName);
    if (!safeName(cell.name))
      (cr.has("name") ? cr.require("name") : c)
          .fail("a cell name must be a plain file name (letters, digits, _ - .), got `" +
                cell.name + "`");
    if (!names.insert(cell.name).second)
      (cr.has("name") ? cr.require("name") : c).fail("two cells are named `" + cell.name + "`");
    const std::string where =
        "cell (row " + std::to_string(p.row) + ", column " + std::to_string(p.column) + ")";

    if (auto plot = cr.get("plot")) {
      if (cr.has("patch") || cr.has("set"))
        c.fail(where + ": a plot cell takes no `patch` or `set`");
      BasisPlot bp = readPlot(*plot, sheet.cellWidth, sheet.cellHeight, overrides.spp);
      cell.scene = std::move(bp.scene);
      cell.labels = std::move(bp.labels);
      cell.isPlot = true;
    } else {
      std::vector<SceneOverride> sets;
      if (auto s = cr.get("set")) {
        s->requireObject();
        for (const auto& [pointer, value] : s->json().items())
          sets.push_back({pointer, value.dump()});
      }
      auto cellPatch = cr.get("patch");
      if (cellPatch) cellPatch->requireObject();
      try {
        if (!sheetPatch && !cellPatch && !baseText.empty()) {
          cell.scene = parseScene(baseText, basePath, sets);  // keeps the base file's line numbers
        } else {
          Json root = baseRoot;
          if (sheetPatch) root.merge_patch(sheetPatch->json());
          if (cellPatch) root.merge_patch(cellPatch->json());
          cell.scene = parseJsonScene(root, basePath, sets);
        }
      } catch (const SceneError& e) {
        std::string inner = e.loc().path.empty() ? "" : e.loc().path + ": ";
        if (e.loc().line > 0)
          inner = e.loc().file.str() + ":" + std::to_string(e.loc().line) + ": " + inner;
        c.fail(where + ": the patched scene is invalid: " + inner + e.detail());
      }
      if (overrides.spp > 0) cell.scene.film.spp = overrides.spp;
    }
    cell.scene.film.width = sheet.cellWidth;
    cell.scene.film.height = sheet.cellHeight;
    cell.scene.film.outputs.clear();
    sheet.cells.push_back(std::move(cell));
  }
  std::sort(sheet.cells.begin(), sheet.cells.end(),
            [](const SheetCellDesc& a, const SheetCellDesc& b) {
              return a.row != b.row ? a.row < b.row : a.column < b.column;
            });

  if (!sheet.rowHeaders.empty() && static_cast<int>(sheet.rowHeaders.size()) != sheet.rows)
    r.require("rows").fail("the cells fill " + std::to_string(sheet.rows) + " rows but " +
                           std::to_string(sheet.rowHeaders.size()) + " row headers are given");
  return sheet;
}

SheetDesc loadSheet(const std::string& path, const SheetOverrides& overrides) {
  return parseSheet(readSceneText(path), path, overrides);
}

}  // namespace ct
