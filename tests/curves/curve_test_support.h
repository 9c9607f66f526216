#pragma once
// Assertions shared by the curve tests.

#include "curves/check.h"
#include "curves/types.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <string>

namespace ct::test {

/// Each coordinate of a within tol of b's.
inline void expectComponentsNear(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

/// |a - b| <= tol.
inline void expectWithinDistance(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_LE(glm::length(a - b), tol) << "(" << a.x << "," << a.y << "," << a.z << ") vs (" << b.x
                                     << "," << b.y << "," << b.z << ")";
}

/// f throws CurveError naming `input` with a message containing `fragment`.
template <class F>
void expectCurveErrorContaining(F&& f, const std::string& input, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no CurveError thrown";
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), input);
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace ct::test
