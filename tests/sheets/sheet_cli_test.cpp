// curvetrace sheet and plot-basis end to end: the written image holds each cell
// where the layout puts it (found by colour, not by re-deriving the layout),
// each cell shows its own patch, label bands carry text, and plots draw the
// blending functions where the plot says they are.

#include "cli_test_support.h"
#include "image/image_io.h"
#include "scene/basis_plot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

using ct::test::CliTest;

constexpr int kCellW = 48, kCellH = 36;

/// A 2x2 sheet: the base has a blue background; one cell's merge patch makes it red,
/// one cell's `set` makes it green, the fourth is a basis plot.
const char* kSheet = R"({
  "title": "Test sheet",
  "columns": ["left column", "right column"],
  "rows": ["top", "bottom"],
  "cell_size": [48, 36],
  "margin": 12, "gap": 6,
  "background": [1, 1, 1], "text_color": [0, 0, 0],
  "base": {
    "camera": {"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "height": 2},
    "film": {"spp": 1, "tonemap": "clamp"},
    "background": [0, 0, 1],
    "curves": [{"type": "bezier", "points": [[-0.3, 0], [0, 0.3], [0.3, 0]], "radius": 0.05}]
  },
  "cells": [
    {"name": "blue", "caption": "base"},
    {"name": "red", "caption": "patched", "patch": {"background": [1, 0, 0]}},
    {"name": "green", "caption": "set", "set": {"/background": [0, 1, 0]}},
    {"name": "plot", "caption": "plot", "plot": {"type": "bezier", "degree": 3, "title": false, "spp": 1}}
  ]
})";

struct Box {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  int count = 0;
  int width() const { return x1 - x0 + 1; }
  int height() const { return y1 - y0 + 1; }
};

/// Bounding box of the pixels whose RGB equals (r, g, b) within tol.
Box findColour(const ct::Image& img, float r, float g, float b, float tol = 0.02f) {
  Box box;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (std::abs(img.at(x, y, 0) - r) > tol || std::abs(img.at(x, y, 1) - g) > tol ||
          std::abs(img.at(x, y, 2) - b) > tol)
        continue;
      box.x0 = std::min(box.x0, x);
      box.y0 = std::min(box.y0, y);
      box.x1 = std::max(box.x1, x);
      box.y1 = std::max(box.y1, y);
      ++box.count;
    }
  }
  return box;
}

/// Dark (text) pixels inside [x0, x1) x [y0, y1).
int darkPixels(const ct::Image& img, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x)
      if (img.at(x, y, 0) < 0.5f && img.at(x, y, 1) < 0.5f && img.at(x, y, 2) < 0.5f) ++n;
  return n;
}

class SheetCli : public CliTest {};

TEST_F(SheetCli, CellsLandInTheirGridPlacesWithTheirPatchesAndLabels) {
  write("sheet.json", kSheet);
  const auto r = curvetrace("sheet sheet.json -o out/sheet.png --threads 2 --cells out/cells");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const ct::Image img = ct::readImage(path("out/sheet.png"));

  const Box blue = findColour(img, 0, 0, 1), red = findColour(img, 1, 0, 0),
            green = findColour(img, 0, 1, 0);
  for (const Box* b : {&blue, &red, &green}) {
    ASSERT_GT(b->count, 0);
    EXPECT_EQ(b->width(), kCellW);  // the background fills its whole cell and nothing else
    EXPECT_EQ(b->height(), kCellH);
    EXPECT_GT(b->count, kCellW * kCellH / 2);
  }
  // Red is right of blue in the same row; green is below blue in the same column.
  EXPECT_EQ(red.y0, blue.y0);
  EXPECT_EQ(red.x0 - blue.x0, kCellW + 6);
  EXPECT_EQ(green.x0, blue.x0);
  EXPECT_GT(green.y0, blue.y1 + 6);  // a caption band and the gap lie between the rows

  // The plot cell sits at (bottom, right): mostly white with some function colour.
  const int px0 = red.x0, py0 = green.y0;
  int white = 0, coloured = 0;
  for (int y = py0; y < py0 + kCellH; ++y) {
    for (int x = px0; x < px0 + kCellW; ++x) {
      const float R = img.at(x, y, 0), G = img.at(x, y, 1), B = img.at(x, y, 2);
      if (R > 0.95f && G > 0.95f && B > 0.95f) ++white;
      if (std::max({R, G, B}) - std::min({R, G, B}) > 0.25f) ++coloured;
    }
  }
  EXPECT_GT(white, kCellW * kCellH / 3);
  EXPECT_GT(coloured, 20);

  // Text: column headers above the first row, captions under each cell, row headers on the
  // left, the title at the top; the gap between the two columns holds no ink.
  EXPECT_GT(darkPixels(img, blue.x0, blue.y0 - 20, blue.x1 + 1, blue.y0), 5);
  EXPECT_GT(darkPixels(img, red.x0, red.y0 - 20, red.x1 + 1, red.y0), 5);
  EXPECT_GT(darkPixels(img, blue.x0, blue.y1 + 1, blue.x1 + 1, green.y0), 5);
  EXPECT_GT(darkPixels(img, green.x0, green.y1 + 1, green.x1 + 1, img.height), 5);
  EXPECT_GT(darkPixels(img, 0, blue.y0, blue.x0, blue.y1 + 1), 5);
  EXPECT_GT(darkPixels(img, 0, 0, img.width, 12 + 30), 20);
  EXPECT_EQ(darkPixels(img, blue.x1 + 1, blue.y0, red.x0, blue.y1 + 1), 0);

  // Each cell's own image.
  const ct::Image redCell = ct::readImage(path("out/cells/red.png"));
  EXPECT_EQ(redCell.width, kCellW);
  EXPECT_EQ(redCell.height, kCellH);
  EXPECT_NEAR(redCell.at(1, 1, 0), 1.0f, 1e-6f);
  EXPECT_NEAR(redCell.at(1, 1, 2), 0.0f, 1e-6f);
  EXPECT_TRUE(std::filesystem::exists(path("out/cells/plot.png")));
}

TEST_F(SheetCli, ExrSheetsHoldLinearValues) {
  write("sheet.json", kSheet);
  const auto r = curvetrace("sheet sheet.json -o sheet.exr -q --threads 1 --cell-size 40x30");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const ct::Image img = ct::readImage(path("sheet.exr"));
  const Box blue = findColour(img, 0, 0, 1, 1e-3f);
  EXPECT_EQ(blue.width(), 40);
  EXPECT_EQ(blue.height(), 30);
  EXPECT_EQ(ct::readImageAttribute(path("sheet.exr"), "curvetrace:sheet"), "sheet.json");
}

TEST_F(SheetCli, ThreadPlanDoesNotChangeTheImage) {
  // --threads 1: cells one after another; 2: two cells side by side with one thread each;
  // 16: fewer cells than threads, so one cell at a time with 16 threads.
  write("sheet.json", kSheet);
  for (const char* t : {"1", "2", "16"})
    ASSERT_EQ(
        curvetrace(std::string("sheet sheet.json -q -o s") + t + ".exr --threads " + t).exitCode, 0)
        << t;
  const std::string one = ct::test::readFile(path("s1.exr"));
  EXPECT_FALSE(one.empty());
  const ct::Image a = ct::readImage(path("s1.exr"));
  for (const char* t : {"2", "16"}) {
    const ct::Image b = ct::readImage(path(std::string("s") + t + ".exr"));
    EXPECT_TRUE(a.pixels == b.pixels) << "--threads " << t;
  }
}

TEST_F(SheetCli, BadSheetsFailWithTheCellNamed) {
  write("bad.json",
        R"({"base": {"curves": []}, "cells": [{"patch": {"curves": [{"type": "nope"}]}}]})");
  const auto r = curvetrace("sheet bad.json -o x.png");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("cell (row 0, column 0)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("x.png")));
}

TEST_F(SheetCli, PlotBasisDrawsEachFunctionWhereThePlotMapsIt) {
  const auto r = curvetrace("plot-basis bezier --degree 3 --res 200x120 --spp 2 -o bezier.png -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const ct::Image img = ct::readImage(path("bezier.png"));
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 120);
  ct::BasisPlotOptions o;
  o.width = 200;
  o.height = 120;
  const ct::BasisPlot plot = ct::makeBasisPlot(o);
  // At t = 0.2: B_0 = 0.512 (blue), B_1 = 0.384 (orange), B_2 = 0.096, B_3 = 0.008.
  const int x = static_cast<int>(plot.pixelX(0.2));
  const int yBlue = static_cast<int>(plot.pixelY(0.512)),
            yOrange = static_cast<int>(plot.pixelY(0.384));
  EXPECT_GT(img.at(x, yBlue, 2), img.at(x, yBlue, 0) + 0.2f);      // blue tube
  EXPECT_GT(img.at(x, yOrange, 0), img.at(x, yOrange, 2) + 0.2f);  // orange tube
  // Away from every function, tick and label the plot is white.
  const int xe = static_cast<int>(plot.pixelX(0.6)), ye = static_cast<int>(plot.pixelY(0.85));
  for (int c = 0; c < 3; ++c) EXPECT_GT(img.at(xe, ye, c), 0.95f);
  EXPECT_EQ(ct::readImageAttribute(path("bezier.png"), "curvetrace:basis"), "bezier degree 3");

  EXPECT_EQ(curvetrace("plot-basis hermite --degree 4 -o h.png").exitCode, 1);
  EXPECT_NE(curvetrace("plot-basis bezir -o h.png").exitCode, 0);
}

}  // namespace
