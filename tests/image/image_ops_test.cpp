// image_ops: crop, channel selection, resize.
#include "image/image_ops.h"

#include <gtest/gtest.h>

namespace {

ct::Image ramp(int w, int h) {
  ct::Image img;
  img.width = w;
  img.height = h;
  img.channels = {"R", "G"};
  img.pixels.resize(static_cast<std::size_t>(w) * h * 2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      img.at(x, y, 0) = static_cast<float>(x);
      img.at(x, y, 1) = static_cast<float>(y);
    }
  return img;
}

}  // namespace

TEST(ImageOps, CropTakesTheRectangle) {
  const ct::Image c = ct::cropImage(ramp(10, 8), {3, 2, 4, 5});
  ASSERT_EQ(c.width, 4);
  ASSERT_EQ(c.height, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 4; ++x) {
      EXPECT_EQ(c.at(x, y, 0), 3.0f + x);
      EXPECT_EQ(c.at(x, y, 1), 2.0f + y);
    }
}

TEST(ImageOps, SelectChannelsReorders) {
  const ct::Image s = ct::selectChannels(ramp(5, 4), {"G", "R"});
  EXPECT_EQ(s.channels, (std::vector<std::string>{"G", "R"}));
  EXPECT_EQ(s.at(3, 2, 0), 2.0f);
  EXPECT_EQ(s.at(3, 2, 1), 3.0f);
}

TEST(ImageOps, ResizeKeepsConstantsAndLinearRamps) {
  ct::Image c = ramp(8, 8);
  for (float& v : c.pixels) v = 0.25f;
  const ct::Image up = ct::resizeImage(c, 16, 12);
  EXPECT_EQ(up.width, 16);
  EXPECT_EQ(up.height, 12);
  for (float v : up.pixels) EXPECT_NEAR(v, 0.25f, 1e-6f);
  // Halving a linear ramp: output pixel centre x' maps to input 2x' + 0.5.
  const ct::Image half = ct::resizeImage(ramp(32, 32), 16, 16);
  for (int x = 4; x < 12; ++x) EXPECT_NEAR(half.at(x, 8, 0), 2.0f * x + 0.5f, 1e-3f) << x;
}
