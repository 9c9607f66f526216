// Curve-library throughput: evaluation of 10^6 points per construction, and
// conversion of 10^5-point curves to cubic Bezier segments. Items are evaluated
// points (evaluation) or input points (conversion).

#include "curves/bspline_curve.h"
#include "curves/catmull_rom.h"
#include "curves/conversion.h"
#include "curves/lagrange_curve.h"
#include "curves/piecewise_bezier_curve.h"
#include "curves/polynomial_curve.h"
#include "curves/presets.h"
#include "curves/splines.h"
#include "curves/trajectories.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <string>

namespace ct {
namespace {

constexpr int kEvaluations = 1'000'000;

/// A smooth-ish random walk in 3D (fixed seed), so that splines through it are tame.
std::vector<Vec3> walk(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> step(0.0, 1.0);
  std::vector<Vec3> pts;
  pts.reserve(n);
  Vec3 p(0.0), v(1.0, 0.0, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    pts.push_back(p);
    v = 0.8 * v + 0.2 * Vec3(step(rng), step(rng), step(rng));
    p += v;
  }
  return pts;
}

std::vector<double> uniformParams(std::size_t n) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) / static_cast<double>(n - 1);
  return t;
}

std::unique_ptr<Curve> makeNamed(const std::string& name) {
  const Vec3 g(0.0, -9.81, 0.0);
  if (name == "polynomial") {
    return std::make_unique<PolynomialCurve>(std::vector<Vec3>{{0, 0, 0}, {1, 2, 0}, {-3, 1, 1}, {2, -1, 0.5}});
  }
  if (name == "lagrange_deg3") return std::make_unique<LagrangeCurve>(walk(4, 1), uniformParams(4));
  if (name == "lagrange_deg7") return std::make_unique<LagrangeCurve>(walk(8, 2), uniformParams(8));
  if (name == "bezier") return makeBezier(walk(4, 3));
  if (name == "bezier_32_pieces") return makeBezier(walk(97, 4), 3);
  if (name == "hermite") return makeHermite({0, 0, 0}, {1, 1, 0}, {2, 0, 1}, {0, 3, 0});
  if (name == "linear_spline") return makeLinearSpline(walk(100, 5), uniformParams(100));
  if (name == "quadratic_spline") return makeQuadraticSpline(walk(100, 6), uniformParams(100));
  if (name == "cubic_spline") return makeCubicSpline(walk(100, 7), uniformParams(100));
  if (name == "bspline") {
    return std::make_unique<BSplineCurve>(walk(100, 8), 3, makeKnots(KnotKind::Clamped, 100, 3));
  }
  if (name == "catmull_rom") return makeCatmullRom(walk(100, 9), 0.5);
  if (name == "ballistic") return makeBallistic({0, 0, 0}, {3, 12, 1}, g, 2.0);
  if (name == "drag_trajectory") return std::make_unique<DragTrajectory>(Vec3(0.0), Vec3(3, 12, 1), g, 0.4, 2.0);
  if (name == "circle") return makeCircle(Vec3(0.0), 1.0, Vec3(0.0, 0.3, 1.0));
  return nullptr;
}

/// Position and both derivatives at 10^6 parameters evenly spread over the domain.
void evaluateCurve(benchmark::State& state, const std::string& name) {
  const std::unique_ptr<Curve> c = makeNamed(name);
  if (!c) {
    state.SkipWithError(("unknown curve " + name).c_str());
    return;
  }
  const Interval dom = c->domain();
  const double dt = dom.length() / (kEvaluations - 1);
  for (auto _ : state) {
    Vec3 sum(0.0);
    for (int i = 0; i < kEvaluations; ++i) {
      const CurveDerivs d = c->evaluate(dom.lo + dt * i);
      sum += d.p + d.d1 + d.d2;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kEvaluations);
}

constexpr std::size_t kConversionPoints = 100'000;

void convertCubicSpline(benchmark::State& state) {
  const auto c = makeCubicSpline(walk(kConversionPoints, 10), uniformParams(kConversionPoints));
  std::size_t segments = 0;
  for (auto _ : state) {
    const CubicConversion conv = toCubicBeziers(*c);
    segments = conv.segments.size();
    benchmark::DoNotOptimize(conv.segments.data());
  }
  state.counters["segments"] = static_cast<double>(segments);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kConversionPoints));
}

void convertBSpline(benchmark::State& state) {
  const BSplineCurve c(walk(kConversionPoints, 11), 3,
                       makeKnots(KnotKind::Clamped, kConversionPoints, 3));
  std::size_t segments = 0;
  for (auto _ : state) {
    const CubicConversion conv = toCubicBeziers(c);
    segments = conv.segments.size();
    benchmark::DoNotOptimize(conv.segments.data());
  }
  state.counters["segments"] = static_cast<double>(segments);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kConversionPoints));
}

const bool kRegistered = [] {
  for (const char* name :
       {"polynomial", "lagrange_deg3", "lagrange_deg7", "bezier", "bezier_32_pieces", "hermite",
        "linear_spline", "quadratic_spline", "cubic_spline", "bspline", "catmull_rom", "ballistic",
        "drag_trajectory", "circle"}) {
    benchmark::RegisterBenchmark((std::string("Evaluate/") + name).c_str(), evaluateCurve,
                                 std::string(name))
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("ToCubicBeziers/cubic_spline_1e5", convertCubicSpline)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("ToCubicBeziers/bspline_1e5", convertBSpline)
      ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
}  // namespace ct

BENCHMARK_MAIN();
