#pragma once
// A comparison sheet, parsed: a grid of cells, each a ready-to-render scene
// (the base scene with the cell's patches applied, or a blending-function
// plot), plus the headers, captions and style the image layer lays out.
// Plain data; sheet_parser.h produces it from a sheet file.

#include "scene/basis_plot.h"
#include "scene/scene_desc.h"

#include <string>
#include <vector>

namespace ct {

/// One cell: its place in the grid and the scene it shows.
struct SheetCellDesc {
  int row = 0;
  int column = 0;
  std::string name;     ///< for the cell's own image: the cell's `name`, else "r<row>c<column>"
  std::string caption;  ///< drawn under the cell; may be empty
  SceneDesc scene;      ///< film resolution = the sheet's cell size
  bool isPlot = false;
  std::vector<PlotLabel> labels;  ///< text drawn over the cell's image (plots)
  SourceLoc loc;                  ///< where the cell is written in the sheet file
};

/// The whole sheet: grid, headers, style and cells.
struct SheetDesc {
  std::string file;   ///< the sheet file
  std::string title;  ///< above the grid; may be empty
  int rows = 1;
  int columns = 1;
  std::vector<std::string> rowHeaders;     ///< empty, or one per row
  std::vector<std::string> columnHeaders;  ///< empty, or one per column
  int cellWidth = 320;                     ///< pixels
  int cellHeight = 240;
  int margin = 16;       ///< around the whole sheet
  int gap = 8;           ///< between cells and bands
  Vec3 background{1.0};  ///< display (sRGB) colour
  Vec3 textColor{0.08};
  std::string font;    ///< a .ttf path; empty = DejaVu Sans
  int titleSize = 22;  ///< font sizes in pixels
  int headerSize = 16;
  int captionSize = 13;
  std::string cellImages;  ///< folder (relative to the output) for each cell's own image; "" = none
  std::vector<SheetCellDesc> cells;       ///< in row-major order; grid positions may stay empty
  std::vector<std::string> dependencies;  ///< files the result depends on (sheet, base scene)
};

}  // namespace ct
