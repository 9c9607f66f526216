#pragma once
// Layout and composition of comparison sheets: a title band, a band of column
// headers, row headers on the left, and a grid of equally sized cells each with
// a caption band underneath, all inside a margin on a background colour.
//
//   margin
//   [ title                                              ]
//   [       ] [ column header ] gap [ column header ]
//   [ row   ] [ cell          ] gap [ cell          ]
//   [ header] [ caption       ]     [ caption       ]
//     gap
//   ...

#include "image/image_io.h"
#include "image/image_ops.h"
#include "image/text.h"

#include <array>
#include <string>
#include <vector>

namespace ct {

/// What goes on the sheet besides the cell images.
struct SheetContent {
  int rows = 1;
  int columns = 1;
  std::string title;                       ///< "" = no title band
  std::vector<std::string> rowHeaders;     ///< empty = no row header column, else one per row
  std::vector<std::string> columnHeaders;  ///< empty = no header band, else one per column
  std::vector<std::string> captions;       ///< row-major, rows * columns entries (or empty)
};

/// Sizes (pixels), colours and font of a sheet.
struct SheetStyle {
  int cellWidth = 320;  ///< pixels
  int cellHeight = 240;
  int margin = 16;
  int gap = 8;
  int titleSize = 22;  ///< font sizes in pixels
  int headerSize = 16;
  int captionSize = 13;
  std::array<float, 3> background{1.0f, 1.0f, 1.0f};  ///< display (sRGB) colours
  std::array<float, 3> textColor{0.08f, 0.08f, 0.08f};
  std::string font;  ///< empty = DejaVu Sans
};

/// Every rectangle of the sheet, in pixels (top-left origin).
struct SheetLayout {
  int width = 0;
  int height = 0;
  PixelRect title;                       ///< zero-sized when there is no title
  std::vector<PixelRect> columnHeaders;  ///< one per column (zero-sized without headers)
  std::vector<PixelRect> rowHeaders;     ///< one per row (zero-sized without headers)
  std::vector<PixelRect> cells;          ///< row-major
  std::vector<PixelRect> captions;  ///< row-major, below each cell (zero-sized without captions)
  int columns = 1;
  const PixelRect& cell(int row, int column) const {
    return cells[static_cast<std::size_t>(row * columns + column)];
  }
};

/// Height of a band holding one line of text of the given font size.
int textBandHeight(int fontSize);

/// Computes the layout; the row-header column is as wide as the widest header
/// (measured with the style's font). std::invalid_argument for inconsistent
/// content (header or caption counts that do not match the grid, empty grid).
SheetLayout layoutSheet(const SheetContent& content, const SheetStyle& style);

/// How the cell images' values are encoded, which decides how the style's
/// display colours are converted and how alpha is composited.
enum class SheetColorSpace {
  Display,  ///< sRGB display values, straight alpha (filmToDisplayImage)
  Linear,   ///< linear values, premultiplied alpha (filmToImage)
};

/// The sheet as an RGB image: background, text, and each cell image (RGB or RGBA;
/// nullptr leaves the cell empty) composited over the background inside its rectangle,
/// centred and clipped if its size differs from the cell size. `cells` is row-major.
Image composeSheet(const SheetLayout& layout, const SheetContent& content, const SheetStyle& style,
                   const std::vector<const Image*>& cells, SheetColorSpace space);

/// sRGB transfer function, display value -> linear.
float srgbToLinearValue(float c);

}  // namespace ct
