// Sheet layout and composition: rectangles that tile without overlap, each cell
// image in its own rectangle, text ink inside the title/header/caption bands and
// nowhere else, and text drawn inside the box its alignment promises.

#include "image/sheet_layout.h"
#include "image/text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {

bool overlaps(const ct::PixelRect& a, const ct::PixelRect& b) {
  if (a.width <= 0 || a.height <= 0 || b.width <= 0 || b.height <= 0) return false;
  return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

bool inside(const ct::PixelRect& r, int x, int y) {
  return x >= r.x && x < r.x + r.width && y >= r.y && y < r.y + r.height;
}

ct::SheetContent content2x3() {
  ct::SheetContent c;
  c.rows = 2;
  c.columns = 3;
  c.title = "Title of the sheet";
  c.rowHeaders = {"first row", "second"};
  c.columnHeaders = {"A", "B", "C"};
  c.captions = {"a0", "b0", "", "a1", "b1", "c1"};
  return c;
}

ct::SheetStyle smallStyle() {
  ct::SheetStyle s;
  s.cellWidth = 60;
  s.cellHeight = 40;
  s.margin = 10;
  s.gap = 6;
  s.titleSize = 18;
  s.headerSize = 14;
  s.captionSize = 12;
  return s;
}

TEST(SheetLayout, CellsFormAGridOfEqualStepsAndNothingOverlaps) {
  const ct::SheetContent c = content2x3();
  const ct::SheetStyle s = smallStyle();
  const ct::SheetLayout L = ct::layoutSheet(c, s);
  ASSERT_EQ(L.cells.size(), 6u);
  const ct::PixelRect& first = L.cell(0, 0);
  for (int r = 0; r < 2; ++r) {
    for (int col = 0; col < 3; ++col) {
      const ct::PixelRect& cell = L.cell(r, col);
      EXPECT_EQ(cell.width, 60);
      EXPECT_EQ(cell.height, 40);
      // Columns step by cell width + gap; rows by cell + caption band + gap.
      EXPECT_EQ(cell.x, first.x + col * (60 + 6));
      EXPECT_EQ(cell.y, first.y + r * (L.cell(1, 0).y - first.y));
      // Caption directly below its cell, header directly above the first row.
      const ct::PixelRect& cap = L.captions[static_cast<std::size_t>(r * 3 + col)];
      EXPECT_EQ(cap.x, cell.x);
      EXPECT_EQ(cap.y, cell.y + cell.height);
      EXPECT_GT(cap.height, 12);
    }
  }
  EXPECT_EQ(L.cell(1, 0).y - (L.captions[0].y + L.captions[0].height), 6);
  EXPECT_EQ(L.columnHeaders[1].y + L.columnHeaders[1].height, first.y);
  EXPECT_EQ(L.columnHeaders[1].x, L.cell(0, 1).x);
  // The row header column is as wide as the widest header's ink (plus room).
  const int widest = ct::measureText("first row", {14, {0, 0, 0}, ""}).width;
  EXPECT_GE(L.rowHeaders[0].width, widest);
  EXPECT_LE(L.rowHeaders[0].x + L.rowHeaders[0].width, first.x);
  EXPECT_EQ(L.rowHeaders[1].y, L.cell(1, 0).y);
  // Margins all round.
  EXPECT_EQ(L.title.x, 10);
  EXPECT_EQ(L.title.y, 10);
  EXPECT_EQ(L.width, L.cell(0, 2).x + 60 + 10);
  EXPECT_EQ(L.height, L.captions[5].y + L.captions[5].height + 10);

  std::vector<ct::PixelRect> all = {L.title};
  for (const auto& v : {L.columnHeaders, L.rowHeaders, L.cells, L.captions})
    all.insert(all.end(), v.begin(), v.end());
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_GE(all[i].x, 0);
    EXPECT_GE(all[i].y, 0);
    EXPECT_LE(all[i].x + all[i].width, L.width);
    EXPECT_LE(all[i].y + all[i].height, L.height);
    for (std::size_t j = i + 1; j < all.size(); ++j)
      EXPECT_FALSE(overlaps(all[i], all[j])) << i << " " << j;
  }
}

TEST(SheetLayout, BandsDisappearWhenEmpty) {
  ct::SheetContent c;
  c.rows = 1;
  c.columns = 2;
  const ct::SheetStyle s = smallStyle();
  const ct::SheetLayout L = ct::layoutSheet(c, s);
  EXPECT_EQ(L.cell(0, 0).x, 10);
  EXPECT_EQ(L.cell(0, 0).y, 10);
  EXPECT_EQ(L.width, 10 + 60 + 6 + 60 + 10);
  EXPECT_EQ(L.height, 10 + 40 + 10);
  c.captions = {"x", "y", "z"};
  EXPECT_THROW(ct::layoutSheet(c, s), std::invalid_argument);
}

/// Pixels differing from the background colour by more than 0.2 in any channel.
bool inked(const ct::Image& img, int x, int y, const std::array<float, 3>& bg) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(img.at(x, y, c) - bg[static_cast<std::size_t>(c)]) > 0.2f) return true;
  return false;
}

TEST(SheetLayout, ComposedSheetHasCellsInPlaceAndTextOnlyInItsBands) {
  const ct::SheetContent c = content2x3();
  ct::SheetStyle s = smallStyle();
  s.background = {0.9f, 0.9f, 0.9f};
  s.textColor = {0.0f, 0.0f, 0.0f};
  const ct::SheetLayout L = ct::layoutSheet(c, s);

  // Cell (r, col) is a solid colour with red = col/2, green = r, blue 0.5; cell (0, 2) stays empty.
  std::vector<ct::Image> images(6);
  std::vector<const ct::Image*> cells(6, nullptr);
  for (int k = 0; k < 6; ++k) {
    if (k == 2) continue;
    ct::Image& im = images[static_cast<std::size_t>(k)];
    im.width = 60;
    im.height = 40;
    im.channels = {"R", "G", "B"};
    im.pixels.clear();
    for (int p = 0; p < 60 * 40; ++p)
      im.pixels.insert(im.pixels.end(), {(k % 3) / 2.0f, static_cast<float>(k / 3), 0.5f});
    cells[static_cast<std::size_t>(k)] = &im;
  }
  const ct::Image sheet = ct::composeSheet(L, c, s, cells, ct::SheetColorSpace::Display);
  ASSERT_EQ(sheet.width, L.width);
  ASSERT_EQ(sheet.height, L.height);
  ASSERT_EQ(sheet.channelCount(), 3);

  for (int k = 0; k < 6; ++k) {
    const ct::PixelRect& r = L.cells[static_cast<std::size_t>(k)];
    for (int y = r.y; y < r.y + r.height; ++y) {
      for (int x = r.x; x < r.x + r.width; ++x) {
        if (k == 2) {
          ASSERT_FLOAT_EQ(sheet.at(x, y, 0), 0.9f);  // an empty cell shows the background
          continue;
        }
        ASSERT_FLOAT_EQ(sheet.at(x, y, 0), (k % 3) / 2.0f) << k;
        ASSERT_FLOAT_EQ(sheet.at(x, y, 1), static_cast<float>(k / 3)) << k;
        ASSERT_FLOAT_EQ(sheet.at(x, y, 2), 0.5f) << k;
      }
    }
  }

  // Ink counts per band; every inked pixel outside the cells lies in some text band.
  std::vector<ct::PixelRect> bands = {L.title};
  bands.insert(bands.end(), L.columnHeaders.begin(), L.columnHeaders.end());
  bands.insert(bands.end(), L.rowHeaders.begin(), L.rowHeaders.end());
  bands.insert(bands.end(), L.captions.begin(), L.captions.end());
  std::vector<int> ink(bands.size(), 0);
  const std::array<float, 3> bg = s.background;
  for (int y = 0; y < sheet.height; ++y) {
    for (int x = 0; x < sheet.width; ++x) {
      bool inCell = false;
      for (const ct::PixelRect& r : L.cells) inCell = inCell || inside(r, x, y);
      if (inCell || !inked(sheet, x, y, bg)) continue;
      bool found = false;
      for (std::size_t b = 0; b < bands.size(); ++b) {
        if (inside(bands[b], x, y)) {
          ++ink[b];
          found = true;
          break;
        }
      }
      EXPECT_TRUE(found) << "ink outside every band at " << x << "," << y;
    }
  }
  EXPECT_GT(ink[0], 50);  // title
  for (std::size_t b = 1; b <= 3; ++b) EXPECT_GT(ink[b], 5) << "column header " << b - 1;
  for (std::size_t b = 4; b <= 5; ++b) EXPECT_GT(ink[b], 20) << "row header " << b - 4;
  for (std::size_t k = 0; k < 6; ++k) {
    if (c.captions[k].empty())
      EXPECT_EQ(ink[6 + k], 0) << "caption " << k;
    else
      EXPECT_GT(ink[6 + k], 5) << "caption " << k;
  }
}

TEST(SheetLayout, LinearSheetsConvertStyleColoursAndCompositePremultipliedAlpha) {
  ct::SheetContent c;
  c.rows = 1;
  c.columns = 2;
  ct::SheetStyle s = smallStyle();
  s.background = {0.5f, 0.5f, 0.5f};
  const ct::SheetLayout L = ct::layoutSheet(c, s);
  ct::Image half;  // colour (0.4, 0, 0) premultiplied with alpha 0.5
  half.width = 60;
  half.height = 40;
  half.channels = {"R", "G", "B", "A"};
  for (int p = 0; p < 60 * 40; ++p) half.pixels.insert(half.pixels.end(), {0.4f, 0.0f, 0.0f, 0.5f});
  const ct::Image lin = ct::composeSheet(L, c, s, {&half, nullptr}, ct::SheetColorSpace::Linear);
  // sRGB 0.5 decodes to ((0.5 + 0.055) / 1.055)^2.4.
  const float bgLinear = std::pow((0.5f + 0.055f) / 1.055f, 2.4f);
  EXPECT_NEAR(lin.at(L.cell(0, 1).x + 5, L.cell(0, 1).y + 5, 0), bgLinear, 1e-6f);
  EXPECT_NEAR(lin.at(L.cell(0, 0).x + 5, L.cell(0, 0).y + 5, 0), 0.4f + 0.5f * bgLinear, 1e-6f);
  EXPECT_NEAR(lin.at(L.cell(0, 0).x + 5, L.cell(0, 0).y + 5, 1), 0.5f * bgLinear, 1e-6f);
  // Display images carry straight alpha: colour is scaled by alpha first.
  const ct::Image disp = ct::composeSheet(L, c, s, {&half, nullptr}, ct::SheetColorSpace::Display);
  EXPECT_NEAR(disp.at(L.cell(0, 0).x + 5, L.cell(0, 0).y + 5, 0), 0.5f * 0.4f + 0.5f * 0.5f, 1e-6f);
}

TEST(Text, DrawsInsideTheMeasuredBoxAtEveryAlignment) {
  const ct::TextStyle style{20, {1.0f, 1.0f, 1.0f}, ""};
  const std::string text = "Bezier p(t)";
  const ct::PixelRect box = ct::measureText(text, style);
  EXPECT_GT(box.width, 60);
  EXPECT_GT(box.height, 10);
  EXPECT_LE(box.height, 30);
  EXPECT_GT(ct::measureText(text + text, style).width, box.width + 50);
  const struct {
    ct::TextAlignX ax;
    ct::TextAlignY ay;
    int left, top;  // expected box corner for an anchor at (100, 50)
  } cases[] = {
      {ct::TextAlignX::Left, ct::TextAlignY::Top, 100, 50},
      {ct::TextAlignX::Right, ct::TextAlignY::Bottom, 100 - box.width, 50 - box.height},
      {ct::TextAlignX::Center, ct::TextAlignY::Center, 100 - box.width / 2, 50 - box.height / 2},
      {ct::TextAlignX::Left, ct::TextAlignY::Baseline, 100, 50 + box.y},
  };
  for (const auto& k : cases) {
    ct::Image img;
    img.width = 220;
    img.height = 100;
    img.channels = {"R", "G", "B", "A"};
    img.pixels.assign(220 * 100 * 4, 0.0f);
    ct::drawText(img, 100, 50, text, style, k.ax, k.ay);
    int count = 0;
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) {
        if (img.at(x, y, 0) <= 0.0f) continue;
        ++count;
        EXPECT_GE(x, k.left - 1);
        EXPECT_LE(x, k.left + box.width + 1);
        EXPECT_GE(y, k.top - 1);
        EXPECT_LE(y, k.top + box.height + 1);
        EXPECT_FLOAT_EQ(img.at(x, y, 3),
                        img.at(x, y, 0));  // alpha follows coverage over a transparent image
      }
    }
    EXPECT_GT(count, 100);
  }
}

TEST(Text, SubscriptsSitLowerAndNonAsciiBecomesQuestionMarks) {
  ct::TextStyle style{20, {1, 1, 1}, ""};
  style.subscripts = true;
  const ct::PixelRect b = ct::measureText("b", style);
  const ct::PixelRect b0 = ct::measureText("b_{0}", style);
  const ct::PixelRect plain = ct::measureText("b0", {20, {1, 1, 1}, ""});
  EXPECT_GT(b0.width, b.width);
  EXPECT_GT(b0.y + b0.height, b.y + b.height);  // the subscript reaches below the baseline
  EXPECT_LT(b0.width, plain.width + 3);         // smaller digit
  EXPECT_GT(ct::measureText("b_{0}", {20, {1, 1, 1}, ""}).width,
            b0.width);  // markup drawn literally when off
  EXPECT_EQ(ct::measureText("\xC3\xA9", {20, {1, 1, 1}, ""}).width,
            ct::measureText("?", {20, {1, 1, 1}, ""}).width);
  EXPECT_THROW(ct::measureText("x", {20, {1, 1, 1}, "/no/such/font.ttf"}), ct::ImageError);
}

}  // namespace
