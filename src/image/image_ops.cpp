// Resampling (in the image backend, image_backend.h), cropping and channel selection; see
// image_ops.h.
#include "image/image_ops.h"

#include "curves/check.h"
#include "image/image_module.h"

namespace ct {

Image resizeImage(const Image& src, int width, int height) {
  CT_CHECK(width > 0 && height > 0 && src.width > 0 && src.height > 0);
  return imageBackend().resizeImage(src, width, height);
}

Image cropImage(const Image& src, const PixelRect& rect) {
  CT_CHECK(rect.x >= 0 && rect.y >= 0 && rect.width > 0 && rect.height > 0 &&
           rect.x + rect.width <= src.width && rect.y + rect.height <= src.height);
  Image r;
  r.width = rect.width;
  r.height = rect.height;
  r.channels = src.channels;
  const int nc = src.channelCount();
  r.pixels.resize(static_cast<std::size_t>(rect.width) * rect.height * nc);
  for (int y = 0; y < rect.height; ++y)
    for (int x = 0; x < rect.width; ++x)
      for (int c = 0; c < nc; ++c) r.at(x, y, c) = src.at(rect.x + x, rect.y + y, c);
  return r;
}

Image selectChannels(const Image& src, const std::vector<std::string>& names) {
  std::vector<int> idx;
  for (const std::string& n : names) {
    idx.push_back(src.channelIndex(n));
    CT_CHECK(idx.back() >= 0);
  }
  Image r;
  r.width = src.width;
  r.height = src.height;
  r.channels = names;
  const std::size_t npix = static_cast<std::size_t>(src.width) * src.height;
  r.pixels.resize(npix * names.size());
  for (std::size_t p = 0; p < npix; ++p)
    for (std::size_t c = 0; c < idx.size(); ++c)
      r.pixels[p * names.size() + c] =
          src.pixels[p * src.channels.size() + static_cast<std::size_t>(idx[c])];
  return r;
}

}  // namespace ct
