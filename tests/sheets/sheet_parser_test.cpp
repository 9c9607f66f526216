// Sheet files: merge patches (RFC 7386) and `set` pointers reach the cell scenes,
// cells are placed as written (or row-major), and errors name the cell.

#include "scene/sheet_parser.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

/// A small valid scene as JSON text, used as the inline base.
const char* kBase = R"({
  "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
  "film": {"resolution": [64, 48], "spp": 8},
  "background": [0.1, 0.2, 0.3],
  "materials": {"red": {"color": [0.9, 0.1, 0.1]}},
  "curves": [{"name": "c", "type": "lagrange", "points": [[0, 0], [1, 1], [2, 0]], "material": "red"}]
})";

std::string sheetWith(const std::string& cells, const std::string& extra = "") {
  return std::string("{\n  \"base\": ") + kBase + ",\n" + extra + "  \"cells\": " + cells + "\n}";
}

ct::SheetDesc parse(const std::string& text, const ct::SheetOverrides& o = {}) {
  return ct::parseSheet(text, "test_sheet.json", o);
}

TEST(SheetParser, MergePatchChangesOnlyItsCell) {
  const ct::SheetDesc s = parse(sheetWith(R"([
    {"caption": "base"},
    {"caption": "green background", "patch": {"background": [0, 1, 0]}},
    {"patch": {"materials": {"red": {"color": [0.2, 0.3, 0.4]}}}}
  ])"));
  ASSERT_EQ(s.cells.size(), 3u);
  EXPECT_EQ(s.cells[0].scene.background, ct::Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(s.cells[1].scene.background, ct::Vec3(0.0, 1.0, 0.0));
  EXPECT_EQ(s.cells[2].scene.background, ct::Vec3(0.1, 0.2, 0.3));
  // Objects merge member by member: the material keeps its name and index, only the colour changes.
  const auto& m2 = s.cells[2].scene.materials;
  ASSERT_EQ(m2.size(), 2u);
  EXPECT_EQ(m2[1].name, "red");
  EXPECT_EQ(m2[1].color, ct::Vec3(0.2, 0.3, 0.4));
  EXPECT_EQ(s.cells[0].scene.materials[1].color, ct::Vec3(0.9, 0.1, 0.1));
  EXPECT_EQ(s.cells[1].caption, "green background");
}

TEST(SheetParser, MergePatchFollowsRfc7386NullDeletesAndArraysAreReplaced) {
  const ct::SheetDesc s = parse(sheetWith(R"([
    {"patch": {"film": {"spp": null}}},
    {"patch": {"curves": [{"type": "bezier", "points": [[0, 0], [1, 2]]},
                          {"type": "bezier", "points": [[0, 1], [1, 3]]}]}}
  ])"));
  EXPECT_EQ(s.cells[0].scene.film.spp, ct::FilmDesc{}.spp);  // deleted: back to the default
  ASSERT_EQ(s.cells[1].scene.curves.size(), 2u);             // the array is replaced, not merged
  EXPECT_EQ(s.cells[1].scene.curves[0].curve->kind(), "bezier");
  EXPECT_EQ(s.cells[1].scene.curves[1].curve->position(1.0), ct::Vec3(1, 3, 0));
}

TEST(SheetParser, SetPointersApplyAfterTheSheetAndCellPatches) {
  const ct::SheetDesc s = parse(sheetWith(R"([
    {"set": {"/curves/0/type": "bezier"}},
    {"patch": {"background": [1, 1, 1]}, "set": {"/background": [0.5, 0.5, 0.5]}},
    {}
  ])",
                                          R"(  "patch": {"background": [0, 0, 1]},
)"));
  EXPECT_EQ(s.cells[0].scene.curves[0].curve->kind(), "bezier");
  EXPECT_EQ(s.cells[0].scene.background, ct::Vec3(0, 0, 1));        // the sheet's patch
  EXPECT_EQ(s.cells[1].scene.background, ct::Vec3(0.5, 0.5, 0.5));  // set wins over both patches
  EXPECT_EQ(s.cells[2].scene.background, ct::Vec3(0, 0, 1));
  EXPECT_EQ(s.cells[2].scene.curves[0].curve->kind(), "lagrange");
}

TEST(SheetParser, CellsArePlacedRowMajorOrWhereTheySay) {
  const ct::SheetDesc s = parse(sheetWith(R"([
    {"name": "a"}, {"name": "b", "row": 0, "column": 0}, {"name": "c"}, {"name": "d", "row": 2, "column": 1}
  ])",
                                          R"(  "columns": ["left", "right"],
)"));
  EXPECT_EQ(s.columns, 2);
  EXPECT_EQ(s.rows, 3);
  ASSERT_EQ(s.cells.size(), 4u);
  // Sorted row-major: b (0,0) is explicit, a and c fill the next free places, d is at (2,1).
  EXPECT_EQ(s.cells[0].name, "b");
  EXPECT_EQ(s.cells[1].name, "a");
  EXPECT_EQ(s.cells[1].row, 0);
  EXPECT_EQ(s.cells[1].column, 1);
  EXPECT_EQ(s.cells[2].name, "c");
  EXPECT_EQ(s.cells[2].row, 1);
  EXPECT_EQ(s.cells[2].column, 0);
  EXPECT_EQ(s.cells[3].name, "d");
  EXPECT_EQ(s.cells[3].row, 2);
  EXPECT_EQ(s.cells[3].column, 1);
  EXPECT_EQ(s.columnHeaders.size(), 2u);
}

TEST(SheetParser, CellSizeBecomesEachCellsFilmAndOverridesWin) {
  const std::string text =
      sheetWith(R"([{}, {"plot": {"type": "hermite"}}])", R"(  "cell_size": [100, 60],
)");
  const ct::SheetDesc s = parse(text);
  for (const ct::SheetCellDesc& c : s.cells) {
    EXPECT_EQ(c.scene.film.width, 100);
    EXPECT_EQ(c.scene.film.height, 60);
    EXPECT_TRUE(c.scene.film.outputs.empty());
  }
  EXPECT_EQ(s.cells[0].scene.film.spp, 8);
  EXPECT_FALSE(s.cells[0].isPlot);
  EXPECT_TRUE(s.cells[1].isPlot);
  EXPECT_FALSE(s.cells[1].labels.empty());
  EXPECT_EQ(s.cells[1].scene.camera.type, ct::CameraDesc::Type::Orthographic);

  ct::SheetOverrides o;
  o.spp = 2;
  o.cellWidth = 40;
  o.cellHeight = 32;
  const ct::SheetDesc t = parse(text, o);
  for (const ct::SheetCellDesc& c : t.cells) {
    EXPECT_EQ(c.scene.film.spp, 2);
    EXPECT_EQ(c.scene.film.width, 40);
    EXPECT_EQ(c.scene.film.height, 32);
  }
  EXPECT_EQ(t.cellWidth, 40);
}

/// The message of the SceneError that parsing throws ("" if none).
std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const ct::SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(SheetParser, ErrorsNameTheSheetLineAndCell) {
  // A patched scene that is invalid: hermite needs tangents.
  const std::string bad = errorOf(sheetWith(R"([
    {},
    {"set": {"/curves/0/type": "hermite"}}
  ])"));
  EXPECT_NE(bad.find("test_sheet.json:"), std::string::npos) << bad;
  EXPECT_NE(bad.find("/cells/1"), std::string::npos) << bad;
  EXPECT_NE(bad.find("cell (row 0, column 1)"), std::string::npos) << bad;
  EXPECT_NE(bad.find("/curves/0"), std::string::npos) << bad;

  EXPECT_NE(errorOf(sheetWith(R"([{"row": 0, "column": 0}, {"row": 0, "column": 0}])"))
                .find("two cells at row 0"),
            std::string::npos);
  EXPECT_NE(
      errorOf(sheetWith(R"([{"row": 0, "column": 5}])", "  \"columns\": 2,\n")).find("outside"),
      std::string::npos);
  EXPECT_NE(errorOf(sheetWith(R"([{"row": 1}])")).find("both `row` and `column`"),
            std::string::npos);
  EXPECT_NE(errorOf(sheetWith(R"([{"plot": {"type": "hermite"}, "patch": {}}])")).find("plot cell"),
            std::string::npos);
  EXPECT_NE(
      errorOf(sheetWith(R"([{"plot": {"type": "hermite", "degree": 4}}])")).find("degree is 3"),
      std::string::npos);
  EXPECT_NE(errorOf(sheetWith(R"([{"name": "x"}, {"name": "x"}])")).find("two cells are named"),
            std::string::npos);
  EXPECT_NE(errorOf(sheetWith(R"([{"name": "../up"}])")).find("plain file name"),
            std::string::npos);
  EXPECT_NE(errorOf(sheetWith("[{}]", "  \"colums\": 2,\n")).find("colums"), std::string::npos);
  EXPECT_NE(errorOf("{\"cells\": [{}]}").find("missing key `base`"), std::string::npos);
}

class SheetFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = fs::temp_directory_path() / ("ct_sheet_parser_" + std::to_string(::getpid()));
    fs::create_directories(m_dir / "scenes");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(m_dir, ec);
  }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = m_dir / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path m_dir;
};

TEST_F(SheetFiles, BaseFileIsFoundBesideTheSheetAndIsADependency) {
  const std::string base = write("scenes/base.json", kBase);
  const std::string sheet = write(
      "scenes/sheet.json", R"({"base": "base.json", "cells": [{}, {"set": {"/film/spp": 3}}]})");
  EXPECT_TRUE(ct::isSheetFile(sheet));
  EXPECT_FALSE(ct::isSheetFile(base));
  const ct::SheetDesc s = ct::loadSheet(sheet);
  ASSERT_EQ(s.dependencies.size(), 2u);
  EXPECT_EQ(s.dependencies[0], sheet);
  EXPECT_EQ(fs::path(s.dependencies[1]), fs::path(base).lexically_normal());
  EXPECT_EQ(s.cells[0].scene.film.spp, 8);
  EXPECT_EQ(s.cells[1].scene.film.spp, 3);
  // An unpatched cell keeps the base file's own line numbers in errors and locations.
  EXPECT_EQ(s.cells[0].scene.curves[0].loc.line, 6);
}

TEST(SheetParser, ParsePatchedSceneAppliesPatchesInOrder) {
  const ct::SceneDesc d = ct::parsePatchedScene(
      kBase, "base.json",
      {R"({"background": [1, 1, 1], "film": {"spp": 2}})", R"({"background": [0, 0, 0.5]})"});
  EXPECT_EQ(d.background, ct::Vec3(0, 0, 0.5));
  EXPECT_EQ(d.film.spp, 2);
  EXPECT_EQ(d.film.width, 64);
}

}  // namespace
