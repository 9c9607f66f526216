// Text through OIIO (the image backend's measureText and renderTextCoverage,
// image_backend.h): the glyphs are rendered as white coverage into a small
// one-channel buffer just large enough for the ink, then composited "over" the
// target image here. This works for any channel layout (only colour and alpha are
// touched) and any colour, and alignment is by the ink box, so a test can know
// exactly which pixels the text may cover.

#include "image/text.h"

#include "image/image_module.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <vector>

namespace ct {

std::string resolveFont(const TextStyle& style) {
  const std::string font = style.font.empty() ? std::string(kDefaultFontPath) : style.font;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(font, ec))
    throw ImageError("font not found: " + font +
                     (style.font.empty() ? " (install fonts-dejavu-core)" : ""));
  return font;
}

namespace {

/// A piece of text drawn at one size, its baseline origin at (dx, dy) from the text's origin.
struct Run {
  std::string text;
  int size = 16;
  int dx = 0;
  int dy = 0;
  TextInk ink;  ///< relative to the run's own origin
};

/// ASCII with every other byte sequence (a UTF-8 character) replaced by one '?'.
std::string asciiOnly(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      out += (c < 0x20 && c != '\n') ? ' ' : static_cast<char>(c);
    } else if ((c & 0xC0) != 0x80) {
      out += '?';  // lead byte of a multi-byte character; continuation bytes are dropped
    }
  }
  return out;
}

/// Splits into normal and subscript runs and places them along the baseline.
std::vector<Run> layoutRuns(const std::string& raw, const TextStyle& style,
                            const std::string& font) {
  const std::string text = asciiOnly(raw);
  std::vector<std::pair<std::string, bool>> parts;  // (text, subscript)
  if (!style.subscripts) {
    parts.emplace_back(text, false);
  } else {
    std::string cur;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] != '_' || i + 1 >= text.size()) {
        cur += text[i];
        continue;
      }
      if (!cur.empty()) parts.emplace_back(cur, false), cur.clear();
      std::string sub;
      if (text[i + 1] == '{') {
        const std::size_t close = text.find('}', i + 2);
        const std::size_t end = close == std::string::npos ? text.size() : close;
        sub = text.substr(i + 2, end - i - 2);
        i = end;
      } else {
        sub = text.substr(i + 1, 1);
        i += 1;
      }
      if (!sub.empty()) parts.emplace_back(sub, true);
    }
    if (!cur.empty()) parts.emplace_back(cur, false);
  }
  std::vector<Run> runs;
  int pen = 0;
  for (const auto& [part, sub] : parts) {
    if (part.find_first_not_of(" \n") == std::string::npos) {  // no ink to measure
      pen += static_cast<int>(part.size()) * std::max(1, style.size * 3 / 10);
      continue;
    }
    Run r;
    r.text = part;
    r.size = sub ? std::max(4, static_cast<int>(std::lround(0.7 * style.size))) : style.size;
    r.dy = sub ? static_cast<int>(std::lround(0.25 * style.size)) : 0;
    r.ink = imageBackend().measureText(part, r.size, font);
    r.dx = pen;
    // The ink box ends at the last glyph's ink; leave a small letter gap before the next run.
    pen += r.ink.xend + std::max(1, r.size / 10);
    runs.push_back(std::move(r));
  }
  return runs;
}

/// Union of the runs' ink boxes relative to the text's origin.
TextInk unionBox(const std::vector<Run>& runs) {
  int x0 = INT_MAX, y0 = INT_MAX, x1 = INT_MIN, y1 = INT_MIN;
  for (const Run& r : runs) {
    x0 = std::min(x0, r.dx + r.ink.xbegin);
    x1 = std::max(x1, r.dx + r.ink.xend);
    y0 = std::min(y0, r.dy + r.ink.ybegin);
    y1 = std::max(y1, r.dy + r.ink.yend);
  }
  if (runs.empty()) return {};
  return {x0, x1, y0, y1};
}

}  // namespace

PixelRect measureText(const std::string& text, const TextStyle& style) {
  if (text.empty()) return {};
  const TextInk box = unionBox(layoutRuns(text, style, resolveFont(style)));
  return {box.xbegin, box.ybegin, box.width(), box.height()};
}

void drawText(Image& image, int x, int y, const std::string& text, const TextStyle& style,
              TextAlignX alignX, TextAlignY alignY) {
  if (text.empty() || image.width <= 0 || image.height <= 0) return;
  const std::string font = resolveFont(style);
  const std::vector<Run> runs = layoutRuns(text, style, font);
  const TextInk box = unionBox(runs);
  if (box.width() <= 0 || box.height() <= 0) return;

  // Coverage buffer with a one-pixel border; the text's origin sits at (ox, oy) in it.
  constexpr int kPad = 1;
  const int bw = box.width() + 2 * kPad, bh = box.height() + 2 * kPad;
  const int ox = kPad - box.xbegin, oy = kPad - box.ybegin;
  std::vector<TextPiece> pieces;
  for (const Run& r : runs) pieces.push_back({r.text, r.size, ox + r.dx, oy + r.dy});
  const std::vector<float> cov = imageBackend().renderTextCoverage(bw, bh, pieces, font);

  // Image position of the buffer's top-left pixel, from the ink-box alignment.
  int left = x;
  if (alignX == TextAlignX::Center) left = x - box.width() / 2;
  if (alignX == TextAlignX::Right) left = x - box.width();
  int top = y;
  switch (alignY) {
    case TextAlignY::Top:
      top = y;
      break;
    case TextAlignY::Center:
      top = y - box.height() / 2;
      break;
    case TextAlignY::Bottom:
      top = y - box.height();
      break;
    case TextAlignY::Baseline:
      top = y + box.ybegin;
      break;
  }
  left -= kPad;
  top -= kPad;

  const int nc = image.channelCount();
  const int colorChannels = std::min(nc, 3);
  const int alpha = image.channelIndex("A");
  for (int j = 0; j < bh; ++j) {
    const int py = top + j;
    if (py < 0 || py >= image.height) continue;
    for (int i = 0; i < bw; ++i) {
      const int px = left + i;
      if (px < 0 || px >= image.width) continue;
      const float a = std::clamp(cov[static_cast<std::size_t>(j) * bw + i], 0.0f, 1.0f);
      if (a <= 0.0f) continue;
      for (int c = 0; c < colorChannels; ++c) {
        float& v = image.at(px, py, c);
        v = v * (1.0f - a) + style.color[static_cast<std::size_t>(c)] * a;
      }
      if (alpha >= 0) {
        float& v = image.at(px, py, alpha);
        v = a + v * (1.0f - a);
      }
    }
  }
}

}  // namespace ct
