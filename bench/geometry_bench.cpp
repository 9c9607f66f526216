// Geometry-layer throughput: building the Embree scene of a strand field
// (lowering, curvature check, BVH) and tracing rays through it. Items are
// curves (build) or rays (trace).

#include "curves/bspline_curve.h"
#include "curves/catmull_rom.h"
#include "geometry/traceable_scene.h"

#include <benchmark/benchmark.h>

#include <random>

namespace ct {
namespace {

/// n uniform cubic B-spline strands of 8 points growing up from the unit square.
SceneDesc strandField(int n, CurveDesc::Shape shape) {
  SceneDesc desc;
  desc.materials.push_back(MaterialDesc{});
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<double> knots = makeKnots(KnotKind::Uniform, 8, 3);
  for (int i = 0; i < n; ++i) {
    std::vector<Vec3> pts{Vec3(u(rng), 0.0, u(rng))};
    for (int k = 1; k < 8; ++k) pts.push_back(pts.back() + Vec3(0.03 * u(rng), 0.06, 0.03 * u(rng)));
    CurveDesc c;
    c.curve = std::make_unique<BSplineCurve>(pts, 3, knots);
    c.shape = shape;
    c.radius = {RadiusSpec::Kind::Taper, {0.004, 0.001}};
    desc.curves.push_back(std::move(c));
  }
  return desc;
}

void buildField(benchmark::State& state, CurveDesc::Shape shape) {
  const SceneDesc desc = strandField(static_cast<int>(state.range(0)), shape);
  GeometryOptions opt;
  opt.threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    auto scene = TraceableScene::build(desc, opt, {});
    benchmark::DoNotOptimize(scene.get());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_BuildRoundStrands(benchmark::State& state) { buildField(state, CurveDesc::Shape::Round); }
void BM_BuildFlatStrands(benchmark::State& state) { buildField(state, CurveDesc::Shape::Flat); }
BENCHMARK(BM_BuildRoundStrands)->Args({10000, 1})->Args({10000, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildFlatStrands)->Args({10000, 0})->Unit(benchmark::kMillisecond);

/// Rays from in front of the field, at random times of the shutter (their own generator:
/// the origins and directions stay those of the static benchmarks before times existed).
void traceRays(benchmark::State& state, const SceneDesc& desc) {
  auto scene = TraceableScene::build(desc, {}, {});
  std::mt19937 rng(2), timeRng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), unit(0.0f, 1.0f);
  std::vector<Ray> rays(1 << 16);
  for (Ray& r : rays) {
    r.origin = Vec3f(1.2f * u(rng), 0.25f + 0.2f * u(rng), 3.0f);
    r.direction = Vec3f(0.1f * u(rng), 0.1f * u(rng), -1.0f);
    r.time = unit(timeRng);
  }
  std::size_t hits = 0, i = 0;
  for (auto _ : state) {
    SurfaceHit hit;
    hits += scene->intersect(rays[i++ & (rays.size() - 1)], hit) ? 1 : 0;
  }
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(state.iterations());
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}

void traceField(benchmark::State& state, CurveDesc::Shape shape) { traceRays(state, strandField(10000, shape)); }

void BM_TraceRoundStrands(benchmark::State& state) { traceField(state, CurveDesc::Shape::Round); }
void BM_TraceFlatStrands(benchmark::State& state) { traceField(state, CurveDesc::Shape::Flat); }
BENCHMARK(BM_TraceRoundStrands);
BENCHMARK(BM_TraceFlatStrands);

// Moving strands: the field swept along a curved path (9 time steps) during the shutter,
// static, with one motion shared by every strand (a curve file entry with a motion: one
// Embree instance), or with a motion of its own per strand (per-vertex time steps).
enum class Motion { None, Shared, PerCurve };

std::shared_ptr<const MotionPath> sweep() {
  std::shared_ptr<const Curve> path =
      makeCatmullRom({{-0.3, 0.0, 0.0}, {0.0, 0.1, 0.0}, {0.3, 0.0, 0.0}, {0.5, -0.2, 0.0}});
  MotionSpec spec;
  spec.range = path->domain();
  spec.time = {0.0, 1.0};
  return std::make_shared<const MotionPath>(path, spec);
}

SceneDesc movingField(int n, Motion motion) {
  SceneDesc desc = strandField(n, CurveDesc::Shape::Round);
  if (motion == Motion::None) return desc;
  desc.camera.shutter = {0.0, 1.0};
  const auto shared = sweep();
  for (CurveDesc& c : desc.curves) c.motion = motion == Motion::Shared ? shared : sweep();
  return desc;
}

void BM_BuildMovingStrands(benchmark::State& state) {
  const SceneDesc desc = movingField(static_cast<int>(state.range(1)), static_cast<Motion>(state.range(0)));
  for (auto _ : state) {
    auto scene = TraceableScene::build(desc, {}, {});
    benchmark::DoNotOptimize(scene.get());
  }
  state.SetItemsProcessed(state.iterations() * state.range(1));
}
// Args: {motion (0 none, 1 shared, 2 per curve), strands}.
BENCHMARK(BM_BuildMovingStrands)
    ->Args({0, 10000})->Args({1, 10000})->Args({2, 10000})
    ->Unit(benchmark::kMillisecond);

void BM_TraceMovingStrands(benchmark::State& state) {
  traceRays(state, movingField(10000, static_cast<Motion>(state.range(0))));
}
BENCHMARK(BM_TraceMovingStrands)->Arg(0)->Arg(1)->Arg(2);

}  // namespace
}  // namespace ct

BENCHMARK_MAIN();
