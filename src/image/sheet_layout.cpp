#include "image/sheet_layout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ct {

float srgbToLinearValue(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

int textBandHeight(int fontSize) { return static_cast<int>(std::lround(1.6 * fontSize)); }

SheetLayout layoutSheet(const SheetContent& content, const SheetStyle& style) {
  if (content.rows < 1 || content.columns < 1)
    throw std::invalid_argument("a sheet needs at least one row and one column, got " +
                                std::to_string(content.rows) + "x" +
                                std::to_string(content.columns));
  const std::size_t cellCount = static_cast<std::size_t>(content.rows) * content.columns;
  if (!content.rowHeaders.empty() &&
      content.rowHeaders.size() != static_cast<std::size_t>(content.rows))
    throw std::invalid_argument(std::to_string(content.rowHeaders.size()) + " row headers for " +
                                std::to_string(content.rows) + " rows");
  if (!content.columnHeaders.empty() &&
      content.columnHeaders.size() != static_cast<std::size_t>(content.columns))
    throw std::invalid_argument(std::to_string(content.columnHeaders.size()) +
                                " column headers for " + std::to_string(content.columns) +
                                " columns");
  if (!content.captions.empty() && content.captions.size() != cellCount)
    throw std::invalid_argument(std::to_string(content.captions.size()) + " captions for " +
                                std::to_string(cellCount) + " cells");
  if (style.cellWidth < 1 || style.cellHeight < 1 || style.margin < 0 || style.gap < 0)
    throw std::invalid_argument("cell size must be positive and margin and gap non-negative");

  const bool anyCaption = std::any_of(content.captions.begin(), content.captions.end(),
                                      [](const std::string& c) { return !c.empty(); });
  const int titleH = content.title.empty() ? 0 : textBandHeight(style.titleSize);
  const int headerH = content.columnHeaders.empty() ? 0 : textBandHeight(style.headerSize);
  const int captionH = anyCaption ? textBandHeight(style.captionSize) : 0;
  int rowHeaderW = 0;
  if (!content.rowHeaders.empty()) {
    const TextStyle ts{style.headerSize, style.textColor, style.font};
    for (const std::string& h : content.rowHeaders)
      rowHeaderW = std::max(rowHeaderW, measureText(h, ts).width);
    rowHeaderW += style.headerSize / 2;  // breathing room before the first column
  }

  SheetLayout L;
  L.columns = content.columns;
  const int gridLeft = style.margin + (rowHeaderW > 0 ? rowHeaderW + style.gap : 0);
  int y = style.margin;
  const int gridWidth = content.columns * style.cellWidth + (content.columns - 1) * style.gap;
  L.width = gridLeft + gridWidth + style.margin;
  if (titleH > 0) {
    L.title = {style.margin, y, L.width - 2 * style.margin, titleH};
    y += titleH + style.gap;
  }
  L.columnHeaders.resize(static_cast<std::size_t>(content.columns));
  for (int c = 0; c < content.columns; ++c) {
    const int x = gridLeft + c * (style.cellWidth + style.gap);
    L.columnHeaders[static_cast<std::size_t>(c)] =
        headerH > 0 ? PixelRect{x, y, style.cellWidth, headerH} : PixelRect{x, y, 0, 0};
  }
  if (headerH > 0) y += headerH;  // headers sit right on top of their column
  L.rowHeaders.resize(static_cast<std::size_t>(content.rows));
  L.cells.resize(cellCount);
  L.captions.resize(cellCount);
  const int rowStride = style.cellHeight + captionH + style.gap;
  for (int r = 0; r < content.rows; ++r) {
    const int top = y + r * rowStride;
    L.rowHeaders[static_cast<std::size_t>(r)] =
        rowHeaderW > 0 ? PixelRect{style.margin, top, rowHeaderW, style.cellHeight}
                       : PixelRect{style.margin, top, 0, 0};
    for (int c = 0; c < content.columns; ++c) {
      const int x = gridLeft + c * (style.cellWidth + style.gap);
      const std::size_t k = static_cast<std::size_t>(r) * content.columns + c;
      L.cells[k] = {x, top, style.cellWidth, style.cellHeight};
      L.captions[k] = {x, top + style.cellHeight, captionH > 0 ? style.cellWidth : 0, captionH};
    }
  }
  L.height = y + content.rows * rowStride - style.gap + style.margin;
  return L;
}

namespace {

void fill(Image& img, const PixelRect& r, const std::array<float, 3>& color) {
  for (int y = std::max(0, r.y); y < std::min(img.height, r.y + r.height); ++y)
    for (int x = std::max(0, r.x); x < std::min(img.width, r.x + r.width); ++x)
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = color[static_cast<std::size_t>(c)];
}

/// Copies (compositing over the background already there) a cell image into its rectangle.
void placeCell(Image& sheet, const PixelRect& rect, const Image& cell, SheetColorSpace space) {
  const int nc = cell.channelCount();
  const int alpha = cell.channelIndex("A");
  const int ox = rect.x + (rect.width - cell.width) / 2,
            oy = rect.y + (rect.height - cell.height) / 2;
  for (int y = 0; y < cell.height; ++y) {
    const int sy = oy + y;
    if (sy < rect.y || sy >= rect.y + rect.height || sy < 0 || sy >= sheet.height) continue;
    for (int x = 0; x < cell.width; ++x) {
      const int sx = ox + x;
      if (sx < rect.x || sx >= rect.x + rect.width || sx < 0 || sx >= sheet.width) continue;
      const float a = alpha >= 0 ? std::clamp(cell.at(x, y, alpha), 0.0f, 1.0f) : 1.0f;
      for (int c = 0; c < 3; ++c) {
        const float v = c < nc ? cell.at(x, y, c) : 0.0f;
        float& out = sheet.at(sx, sy, c);
        // Premultiplied: v already carries the coverage; straight: scale by it.
        out = (space == SheetColorSpace::Linear ? v : v * a) + out * (1.0f - a);
      }
    }
  }
}

}  // namespace

Image composeSheet(const SheetLayout& layout, const SheetContent& content, const SheetStyle& style,
                   const std::vector<const Image*>& cells, SheetColorSpace space) {
  auto convert = [space](const std::array<float, 3>& c) {
    if (space == SheetColorSpace::Display) return c;
    return std::array<float, 3>{srgbToLinearValue(c[0]), srgbToLinearValue(c[1]),
                                srgbToLinearValue(c[2])};
  };
  const std::array<float, 3> background = convert(style.background);
  Image sheet;
  sheet.width = layout.width;
  sheet.height = layout.height;
  sheet.channels = {"R", "G", "B"};
  sheet.pixels.assign(static_cast<std::size_t>(sheet.width) * sheet.height * 3, 0.0f);
  fill(sheet, {0, 0, sheet.width, sheet.height}, background);

  for (std::size_t k = 0; k < layout.cells.size() && k < cells.size(); ++k)
    if (cells[k] != nullptr) placeCell(sheet, layout.cells[k], *cells[k], space);

  TextStyle text{style.headerSize, convert(style.textColor), style.font};
  auto centre = [](const PixelRect& r) {
    return std::pair<int, int>{r.x + r.width / 2, r.y + r.height / 2};
  };
  if (!content.title.empty()) {
    TextStyle ts = text;
    ts.size = style.titleSize;
    drawText(sheet, layout.title.x, layout.title.y + layout.title.height / 2, content.title, ts,
             TextAlignX::Left, TextAlignY::Center);
  }
  for (std::size_t c = 0; c < content.columnHeaders.size(); ++c) {
    const auto [x, y] = centre(layout.columnHeaders[c]);
    drawText(sheet, x, y, content.columnHeaders[c], text, TextAlignX::Center, TextAlignY::Center);
  }
  for (std::size_t r = 0; r < content.rowHeaders.size(); ++r) {
    const PixelRect& band = layout.rowHeaders[r];
    drawText(sheet, band.x, band.y + band.height / 2, content.rowHeaders[r], text, TextAlignX::Left,
             TextAlignY::Center);
  }
  TextStyle caption = text;
  caption.size = style.captionSize;
  for (std::size_t k = 0; k < content.captions.size() && k < layout.captions.size(); ++k) {
    if (content.captions[k].empty()) continue;
    const auto [x, y] = centre(layout.captions[k]);
    drawText(sheet, x, y, content.captions[k], caption, TextAlignX::Center, TextAlignY::Center);
  }
  return sheet;
}

}  // namespace ct
