#include "render/film.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

namespace ct {
namespace {

TEST(Film, LargeFilmStartsAtDefaultsOnHugePageAlignedStorage) {
  // 24 MiB of pixels: above the 2 MiB threshold, so the storage is huge-page aligned.
  Film film(700, 560);
  const PixelValue fresh;
  int differing = 0;
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      differing += std::memcmp(&film.at(x, y), &fresh, sizeof fresh) != 0;
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_TRUE(std::isinf(film.at(699, 559).depth));
  EXPECT_EQ(film.at(0, 0).curveId, -1.0f);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(&film.at(0, 0)) % (std::uintptr_t{2} << 20), 0u);
  // Rows are contiguous, row 0 first.
  EXPECT_EQ(&film.at(0, 1) - &film.at(0, 0), 700);

  film.at(12, 34).alpha = 0.5f;
  const Film copy = film;  // copies through the allocator keep the values
  EXPECT_EQ(copy.at(12, 34).alpha, 0.5f);
  EXPECT_EQ(copy.at(13, 34).alpha, 0.0f);
  Film small(3, 2);  // below the threshold
  small = copy;
  EXPECT_EQ(small.width(), 700);
  EXPECT_EQ(small.at(12, 34).alpha, 0.5f);
}

TEST(Film, AccumulatorResetEqualsAFreshOne) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const auto randomSample = [&] {
    SampleResult s;
    s.radiance = glm::vec3(u(rng), u(rng), u(rng));
    s.alpha = u(rng);
    s.normal = glm::vec3(u(rng), u(rng), u(rng));
    s.albedo = glm::vec3(u(rng), u(rng), u(rng));
    return s;
  };
  PixelAccumulator reused, fresh;
  for (int i = 0; i < 7; ++i) reused.add(randomSample(), 1.0f + u(rng));
  reused.reset();
  for (int i = 0; i < 3; ++i) {
    const SampleResult s = randomSample();
    const float w = 0.5f + u(rng);
    reused.add(s, w);
    fresh.add(s, w);
  }
  PixelValue a, b;
  reused.resolve(a);
  fresh.resolve(b);
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
  EXPECT_GT(a.variance.x, 0.0f);  // three samples: the variance path was exercised

  // A reset accumulator has no samples: resolve leaves the pixel as it is.
  reused.reset();
  PixelValue untouched;
  untouched.color = glm::vec3(0.25f);
  reused.resolve(untouched);
  EXPECT_EQ(untouched.color, glm::vec3(0.25f));
}

}  // namespace
}  // namespace ct
