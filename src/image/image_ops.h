#pragma once
// Whole-image operations the diff needs: resampling (through OIIO), cropping and
// channel selection.

#include "image/image_io.h"

#include <string>
#include <vector>

namespace ct {

/// A pixel rectangle, x/y of the top-left corner, in pixels.
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

/// Resamples to width x height with OIIO's default filter for the scale change
/// (ImageBufAlgo::resize); all channels are kept.
Image resizeImage(const Image& src, int width, int height);

/// The pixels inside `rect`, which must lie inside the image (CT_CHECK).
Image cropImage(const Image& src, const PixelRect& rect);

/// A copy holding only the named channels, in the given order (names must exist, CT_CHECK).
Image selectChannels(const Image& src, const std::vector<std::string>& names);

}  // namespace ct
