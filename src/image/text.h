#pragma once
// Text drawn into images with OpenImageIO's text rendering (FreeType), by
// default in DejaVu Sans. Used for sheet headers and captions and for the
// labels of blending-function plots.
//
// ASCII only: OIIO 2.4's render_text drops the high bit of UTF-8 bytes (oiiotool
// --text "ä" draws "$"), so every non-ASCII character is drawn as '?'. Subscripts,
// which plots need (b_0, b_12), are drawn as smaller lowered text instead of the
// Unicode subscript digits.

#include "image/image_io.h"
#include "image/image_ops.h"

#include <array>
#include <string>

namespace ct {

/// Where DejaVu Sans is installed on Debian (package fonts-dejavu-core).
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// Which edge (or the middle) of the text's ink box sits at the anchor's x.
enum class TextAlignX { Left, Center, Right };
/// Vertical placement; Baseline puts the text's baseline at the anchor's y.
enum class TextAlignY { Top, Center, Bottom, Baseline };

/// Font, size and colour of a piece of text.
struct TextStyle {
  int size = 16;                                 ///< nominal font height in pixels
  std::array<float, 3> color{0.0f, 0.0f, 0.0f};  ///< in the image's own colour space
  std::string font;                              ///< .ttf path; empty = kDefaultFontPath
  /// "_x" and "_{xy}" draw x / xy as a subscript (0.7 x size, lowered by 0.25 x size).
  bool subscripts = false;
};

/// The font file a style uses; ImageError when it does not exist.
std::string resolveFont(const TextStyle& style);

/// Width and height in pixels of the text's ink box (x, y relative to the left end of the
/// baseline, y down). ImageError when the font cannot be loaded.
PixelRect measureText(const std::string& text, const TextStyle& style);

/// Draws `text` (ASCII; see above) "over" the image's colour channels (the first three; a channel
/// named "A" is raised to the text's coverage) with (x, y) the anchor point chosen by the
/// alignment. Text outside the image is clipped. ImageError when the font cannot be loaded.
void drawText(Image& image, int x, int y, const std::string& text, const TextStyle& style,
              TextAlignX alignX = TextAlignX::Left, TextAlignY alignY = TextAlignY::Baseline);

}  // namespace ct
