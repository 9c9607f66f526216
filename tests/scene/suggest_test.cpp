// Edit distance and "did you mean" suggestions.

#include "scene/suggest.h"

#include <gtest/gtest.h>

TEST(Suggest, EditDistanceKnownValues) {
  EXPECT_EQ(ct::editDistance("", ""), 0u);
  EXPECT_EQ(ct::editDistance("radius", "radius"), 0u);
  EXPECT_EQ(ct::editDistance("radiu", "radius"), 1u);    // deletion
  EXPECT_EQ(ct::editDistance("raduis", "radius"), 1u);   // adjacent transposition
  EXPECT_EQ(ct::editDistance("kitten", "sitting"), 3u);  // the classic example
  EXPECT_EQ(ct::editDistance("abc", ""), 3u);
  EXPECT_EQ(ct::editDistance("flaw", "lawn"), 2u);
}

TEST(Suggest, ClosestMatchOnlyForPlausibleTypos) {
  const std::vector<std::string> keys = {"radius", "material", "shape", "points", "up"};
  EXPECT_EQ(ct::closestMatch("raduis", keys), "radius");
  EXPECT_EQ(ct::closestMatch("matrial", keys), "material");
  EXPECT_EQ(ct::closestMatch("Shape", keys), "shape");
  EXPECT_EQ(ct::closestMatch("pints", keys), "points");
  EXPECT_EQ(ct::closestMatch("colour", keys), "");
  EXPECT_EQ(ct::closestMatch("x", keys), "");
  EXPECT_EQ(ct::didYouMean("raduis", keys), "; did you mean `radius`?");
  EXPECT_EQ(ct::didYouMean("zzz", keys), "");
  EXPECT_EQ(ct::quotedList({"a", "b", "c"}), "`a`, `b` or `c`");
}
