// Text through OIIO: the glyphs are rendered as white coverage into a small
// one-channel buffer just large enough for the ink, then composited "over" the
// target image. This works for any channel layout (only colour and alpha are
// touched) and any colour, and alignment is by the ink box, so a test can know
// exactly which pixels the text may cover.

#include "image/text.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace ct {

std::string resolveFont(const TextStyle& style) {
  const std::string font = style.font.empty() ? std::string(kDefaultFontPath) : style.font;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(font, ec))
    throw ImageError("font not found: " + font + (style.font.empty() ? " (install fonts-dejavu-core)" : ""));
  return font;
}

namespace {

OIIO::ROI inkBox(const std::string& text, int size, const std::string& font) {
  const OIIO::ROI box = OIIO::ImageBufAlgo::text_size(text, size, font);
  if (!box.defined()) throw ImageError("cannot measure text with font " + font + ": " + OIIO::geterror());
  return box;
}

}  // namespace

PixelRect measureText(const std::string& text, const TextStyle& style) {
  if (text.empty()) return {};
  const OIIO::ROI box = inkBox(text, style.size, resolveFont(style));
  return {box.xbegin, box.ybegin, box.width(), box.height()};
}

void drawText(Image& image, int x, int y, const std::string& text, const TextStyle& style, TextAlignX alignX,
              TextAlignY alignY) {
  if (text.empty() || image.width <= 0 || image.height <= 0) return;
  const std::string font = resolveFont(style);
  const OIIO::ROI box = inkBox(text, style.size, font);

  // Coverage buffer with a one-pixel border; the baseline origin sits at (ox, oy) in it.
  constexpr int kPad = 1;
  const int bw = box.width() + 2 * kPad, bh = box.height() + 2 * kPad;
  OIIO::ImageBuf coverage(OIIO::ImageSpec(bw, bh, 1, OIIO::TypeDesc::FLOAT));
  OIIO::ImageBufAlgo::zero(coverage);
  const int ox = kPad - box.xbegin, oy = kPad - box.ybegin;
  const float white = 1.0f;
  if (!OIIO::ImageBufAlgo::render_text(coverage, ox, oy, text, style.size, font, OIIO::cspan<float>(&white, 1)))
    throw ImageError("cannot render text with font " + font + ": " + coverage.geterror());

  // Image position of the buffer's top-left pixel, from the ink-box alignment.
  int left = x;
  if (alignX == TextAlignX::Center) left = x - box.width() / 2;
  if (alignX == TextAlignX::Right) left = x - box.width();
  int top = y;
  switch (alignY) {
    case TextAlignY::Top: top = y; break;
    case TextAlignY::Center: top = y - box.height() / 2; break;
    case TextAlignY::Bottom: top = y - box.height(); break;
    case TextAlignY::Baseline: top = y + box.ybegin; break;
  }
  left -= kPad;
  top -= kPad;

  const int nc = image.channelCount();
  const int colorChannels = std::min(nc, 3);
  const int alpha = image.channelIndex("A");
  std::vector<float> cov(static_cast<std::size_t>(bw) * bh);
  coverage.get_pixels(OIIO::ROI(0, bw, 0, bh, 0, 1, 0, 1), OIIO::TypeDesc::FLOAT, cov.data());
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
