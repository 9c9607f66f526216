// Blending-function plots: every plotted curve is (t, b_i(t)) with b_i checked
// against formulas typed in independently (Bernstein, Lagrange products, the
// lecture's Hermite / Catmull-Rom / uniform B-spline polynomials, the cardinal
// B-spline closed form), and the plot scene maps (t, value) to the pixel it claims.

#include "scene/basis_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>

namespace {

using ct::BasisPlotType;

double binomial(int n, int k) {
  double r = 1.0;
  for (int j = 1; j <= k; ++j) r = r * (n - k + j) / j;
  return r;
}

double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

/// Cardinal B-spline of degree n with knots 0..n+1: (1/n!) sum_k (-1)^k C(n+1,k) (x-k)_+^n.
double cardinalBSpline(int n, double x) {
  double s = 0.0;
  for (int k = 0; k <= n + 1; ++k) {
    const double d = x - k;
    if (d > 0.0) s += ((k % 2) ? -1.0 : 1.0) * binomial(n + 1, k) * std::pow(d, n);
  }
  return s / factorial(n);
}

/// Checks curve i at many t against (t, expected(i, t)).
void expectCurves(BasisPlotType type, int degree, std::size_t count,
                  const std::function<double(int, double)>& expected, double tol = 1e-11) {
  const auto curves = ct::blendingFunctionCurves(type, degree);
  ASSERT_EQ(curves.size(), count);
  for (std::size_t i = 0; i < curves.size(); ++i) {
    EXPECT_NEAR(curves[i]->domain().lo, 0.0, 1e-14);
    EXPECT_NEAR(curves[i]->domain().hi, 1.0, 1e-14);
    for (int s = 0; s <= 40; ++s) {
      const double t = s / 40.0;
      const ct::Vec3 p = curves[i]->position(t);
      EXPECT_NEAR(p.x, t, tol) << "curve " << i << " t " << t;
      EXPECT_NEAR(p.y, expected(static_cast<int>(i), t), tol) << "curve " << i << " t " << t;
      EXPECT_EQ(p.z, 0.0);
    }
  }
}

TEST(BasisPlot, BernsteinCurvesAreTheBernsteinPolynomials) {
  for (int n = 1; n <= 9; ++n) {
    SCOPED_TRACE(n);
    expectCurves(BasisPlotType::Bezier, n, static_cast<std::size_t>(n) + 1, [n](int i, double t) {
      return binomial(n, i) * std::pow(t, i) * std::pow(1.0 - t, n - i);
    });
  }
}

TEST(BasisPlot, LagrangeCurvesAreTheProductFormulaWithEquidistantNodes) {
  for (int n = 1; n <= 8; ++n) {
    SCOPED_TRACE(n);
    expectCurves(
        BasisPlotType::Lagrange, n, static_cast<std::size_t>(n) + 1,
        [n](int i, double t) {
          double p = 1.0;
          for (int j = 0; j <= n; ++j)
            if (j != i) p *= (t - static_cast<double>(j) / n) / (static_cast<double>(i - j) / n);
          return p;
        },
        1e-9);
  }
}

TEST(BasisPlot, HermiteCurvesAreTheLecturesH0ToH3) {
  // Geometry (p0, p1, s0, s1): H0 = 2t^3 - 3t^2 + 1, H1 = -2t^3 + 3t^2, H2 = t^3 - 2t^2 + t, H3 =
  // t^3 - t^2.
  expectCurves(BasisPlotType::Hermite, 3, 4, [](int i, double t) {
    const double t2 = t * t, t3 = t2 * t;
    const double h[4] = {2 * t3 - 3 * t2 + 1, -2 * t3 + 3 * t2, t3 - 2 * t2 + t, t3 - t2};
    return h[i];
  });
}

TEST(BasisPlot, CatmullRomCurvesAreTheLecturesBlendingFunctions) {
  expectCurves(BasisPlotType::CatmullRom, 3, 4, [](int i, double t) {
    const double t2 = t * t, t3 = t2 * t;
    const double b[4] = {0.5 * (-t + 2 * t2 - t3), 0.5 * (2 - 5 * t2 + 3 * t3),
                         0.5 * (t + 4 * t2 - 3 * t3), 0.5 * (-t2 + t3)};
    return b[i];
  });
}

TEST(BasisPlot, CubicUniformBSplineCurvesAreTheLecturesBlendingFunctions) {
  expectCurves(BasisPlotType::BSpline, 3, 4, [](int i, double t) {
    const double t2 = t * t, t3 = t2 * t;
    const double b[4] = {(1 - t) * (1 - t) * (1 - t) / 6, (3 * t3 - 6 * t2 + 4) / 6,
                         (-3 * t3 + 3 * t2 + 3 * t + 1) / 6, t3 / 6};
    return b[i];
  });
}

TEST(BasisPlot, UniformBSplineOfAnyDegreeIsTheShiftedCardinalBSpline) {
  for (int n = 1; n <= 5; ++n) {
    SCOPED_TRACE(n);
    expectCurves(
        BasisPlotType::BSpline, n, static_cast<std::size_t>(n) + 1,
        [n](int i, double t) { return cardinalBSpline(n, t + n - i); }, 1e-10);
  }
}

TEST(BasisPlot, DegreesOutsideEachBasisAreRejected) {
  EXPECT_THROW(ct::blendingFunctionCurves(BasisPlotType::Hermite, 4), std::invalid_argument);
  EXPECT_THROW(ct::blendingFunctionCurves(BasisPlotType::CatmullRom, 2), std::invalid_argument);
  EXPECT_THROW(ct::blendingFunctionCurves(BasisPlotType::BSpline, 6), std::invalid_argument);
  EXPECT_THROW(ct::blendingFunctionCurves(BasisPlotType::Lagrange, 0), std::invalid_argument);
  EXPECT_THROW(ct::blendingFunctionCurves(BasisPlotType::Bezier, ct::kMaxPlotDegree + 1),
               std::invalid_argument);
  EXPECT_NO_THROW(ct::blendingFunctionCurves(BasisPlotType::Bezier, ct::kMaxPlotDegree));
  EXPECT_THROW(ct::parseBasisPlotType("bezir"), std::invalid_argument);
  EXPECT_EQ(ct::parseBasisPlotType("catmull_rom"), BasisPlotType::CatmullRom);
}

TEST(BasisPlot, SceneMapsEachFunctionToThePixelsItClaims) {
  ct::BasisPlotOptions o;
  o.type = BasisPlotType::Bezier;
  o.degree = 3;
  o.width = 320;
  o.height = 200;
  const ct::BasisPlot plot = ct::makeBasisPlot(o);
  const ct::SceneDesc& s = plot.scene;
  EXPECT_EQ(s.camera.type, ct::CameraDesc::Type::Orthographic);
  EXPECT_EQ(s.film.width, 320);
  EXPECT_EQ(s.film.height, 200);
  // The camera sees y in [0, 1] and x in [0, W/H]: pixel (px, py) is world (px/H, 1 - py/H).
  EXPECT_NEAR(s.camera.height, 1.0, 1e-12);
  EXPECT_NEAR(s.camera.eye.x, 0.5 * 320.0 / 200.0, 1e-12);
  EXPECT_NEAR(s.camera.eye.y, 0.5, 1e-12);
  EXPECT_LE(plot.valueMin, 0.0);
  EXPECT_GE(plot.valueMax, 1.0);
  int functions = 0;
  for (const ct::CurveDesc& c : s.curves) {
    if (c.name.size() != 2 || c.name[0] != 'b') continue;
    const int i = c.name[1] - '0';
    ++functions;
    for (double t : {0.0, 0.2, 0.5, 0.9, 1.0}) {
      const double b = binomial(3, i) * std::pow(t, i) * std::pow(1 - t, 3 - i);
      const ct::Vec3 p = c.curve->position(t);
      EXPECT_NEAR(p.x, plot.pixelX(t) / 200.0, 1e-9) << c.name;
      EXPECT_NEAR(p.y, 1.0 - plot.pixelY(b) / 200.0, 1e-9) << c.name;
    }
  }
  EXPECT_EQ(functions, 4);
  // The plot area lies inside the image.
  EXPECT_GT(plot.pixelX(0.0), 0.0);
  EXPECT_LT(plot.pixelX(1.0), 320.0);
  EXPECT_GT(plot.pixelY(plot.valueMax), 0.0);
  EXPECT_LT(plot.pixelY(plot.valueMin), 200.0);
  // One name label per function and tick labels, all inside the image.
  int names = 0;
  bool half = false;
  for (const ct::PlotLabel& l : plot.labels) {
    if (l.text.rfind("b_{", 0) == 0) ++names;
    half = half || l.text == "0.5";
    EXPECT_GE(l.x, 0.0);
    EXPECT_LE(l.x, 320.0);
    EXPECT_GE(l.y, 0.0);
    EXPECT_LE(l.y, 200.0);
  }
  EXPECT_EQ(names, 4);
  EXPECT_TRUE(half);
}

TEST(BasisPlot, ValueRangeCoversNegativeLagrangeLobes) {
  ct::BasisPlotOptions o;
  o.type = BasisPlotType::Lagrange;
  o.degree = 6;
  const ct::BasisPlot plot = ct::makeBasisPlot(o);
  // With nodes j/6, L_2 and L_4 dip to about -1.21 and L_1, L_5 rise to about 1.36 (product
  // formula).
  double lo = 0.0, hi = 0.0;
  for (int i = 0; i <= 6; ++i) {
    for (int s = 0; s <= 600; ++s) {
      const double t = s / 600.0;
      double p = 1.0;
      for (int j = 0; j <= 6; ++j)
        if (j != i) p *= (t - j / 6.0) / ((i - j) / 6.0);
      lo = std::min(lo, p);
      hi = std::max(hi, p);
    }
  }
  EXPECT_LT(lo, -1.2);
  EXPECT_GT(hi, 1.35);
  EXPECT_LE(plot.valueMin, lo);
  EXPECT_GE(plot.valueMax, hi);
  EXPECT_GT(plot.valueMin, lo - 0.5);  // widened to a tick step, not beyond
  EXPECT_LT(plot.valueMax, hi + 0.5);
  EXPECT_THROW(ct::makeBasisPlot({BasisPlotType::Bezier, 3, 15, 40, 4, true}),
               std::invalid_argument);
}

}  // namespace
