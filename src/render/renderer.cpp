#include "render/renderer.h"

#include "render/camera.h"
#include "render/filter.h"
#include "render/integrator.h"
#include "render/progress.h"
#include "render/sampler.h"
#include "render/shutter.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

namespace ct {

namespace {

bool wantsCentreRay(const FilmDesc& film) {
  return std::any_of(film.aovs.begin(), film.aovs.end(), [](Aov a) {
    return a == Aov::Depth || a == Aov::CurveId || a == Aov::CurveParam;
  });
}

/// A batch of camera samples, generated before any of them is traced. Generating
/// one is a chain of hashes, a table lookup, divisions and square roots; the chains
/// of neighbouring samples are independent, so generating a batch in one loop lets
/// the CPU (and for the rays the compiler: Camera::generateRays) overlap them, which
/// cannot happen across the long Embree traversal between two samples. Measured at
/// 1 spp with a stand-in scene that costs nothing to trace: 138 -> 104 ns of renderer
/// work per sample (with PixelAccumulator::reset). Small enough for the L1 cache.
struct SampleBatch {
  static constexpr int kCapacity = 64;
  std::vector<PixelSampler> samplers;  ///< each continues with the dimensions the integrator uses
  glm::dvec2 raster[kCapacity];        ///< film positions, pixel centre + filter offset
  glm::vec2 lens[kCapacity];           ///< lens samples ((0.5, 0.5) for a pinhole)
  float weight[kCapacity];             ///< the filter's sample weights
  int pixel[kCapacity];                ///< index of the pixel in its row segment
  int sample[kCapacity];               ///< index of the sample in its pixel
  Ray rays[kCapacity];
  SurfaceHit hits[kCapacity];  ///< the rays' first intersections, found together
  bool found[kCapacity];

  int size() const { return static_cast<int>(samplers.size()); }
};

struct TileRenderer {
  const SceneDesc& desc;
  const TraceableScene& scene;
  const Camera& camera;
  const PixelFilter2D& filter;
  const Integrator& integrator;
  const ShutterSampler& shutter;
  bool centreRay;

  /// Appends sample s of pixel (x, y), key = pixelKey(seed, x, y): its sampler, film
  /// position, lens point and weight (the ray follows in makeRays).
  void addSample(SampleBatch& b, PixelSampler::PixelKey key, int x, int y, int s, int pixel) const {
    const int i = b.size();
    PixelSampler& sampler = b.samplers.emplace_back(key, s);
    const glm::vec2 offset = filter.sample(sampler.next2D(), b.weight[i]);
    // A pinhole ignores the lens sample: skip its dimensions (same stream, less work).
    b.lens[i] = camera.usesLens() ? sampler.next2D() : sampler.skip2D();
    b.raster[i] = glm::dvec2(x + 0.5 + offset.x, y + 0.5 + offset.y);
    b.pixel[i] = pixel;
    b.sample[i] = s;
  }

  /// The rays of the batch's samples (all in row y, pixels from x0 on).
  void makeRays(SampleBatch& b, int x0, int y) const {
    if (!shutter.active()) {
      camera.generateRays(b.raster, b.lens, b.rays, b.samplers.size());
      return;
    }
    for (int i = 0; i < b.size(); ++i) {
      // Motion blur: the time comes from a stream of its own (shutter.h).
      const float time = shutter.time(x0 + b.pixel[i], y, b.sample[i]);
      b.rays[i] = shutter.cameraMoves() ? shutter.cameraAt(time).generateRay(b.raster[i], b.lens[i])
                                        : camera.generateRay(b.raster[i], b.lens[i]);
      b.rays[i].time = time;
    }
  }

  /// Depth, curve id and curve parameter from one ray through the pixel centre.
  void traceCentre(PixelValue& pixel, int x, int y, std::uint64_t& rays) const {
    SurfaceHit hit;
    ++rays;
    Ray centre = camera.generateRay({x + 0.5, y + 0.5});
    if (shutter.active()) {  // mid-exposure
      if (shutter.cameraMoves()) centre = shutter.cameraAt(0.5f).generateRay({x + 0.5, y + 0.5});
      centre.time = 0.5f;
    }
    if (scene.intersect(centre, hit)) {
      pixel.depth = static_cast<float>(camera.depth(Vec3(hit.position)));
      if (hit.kind == SurfaceHit::Kind::Curve) {
        pixel.curveId = static_cast<float>(hit.curveIndex);
        pixel.curveParam = static_cast<float>(hit.curveParam);
      }
    }
  }

  /// Renders the pixels [x0, x1) x [y0, y1) into film, adding the rays traced to `rays`.
  /// Returns false if cancel was raised before the last row (later rows stay black).
  bool render(Film& film, int x0, int y0, int x1, int y1, const std::atomic<bool>* cancel,
              std::uint64_t& rays) const {
    const int spp = desc.film.spp;
    SampleBatch batch;
    batch.samplers.reserve(SampleBatch::kCapacity);
    std::vector<PixelAccumulator> acc(static_cast<std::size_t>(x1 - x0));
    for (int y = y0; y < y1; ++y) {
      // Rows are the unit of cancellation, so Ctrl-C is quick even at high spp.
      if (cancel && cancel->load(std::memory_order_relaxed)) return false;
      for (PixelAccumulator& a : acc) a.reset();
      // Walk the row's samples (pixel by pixel, each in sample order) in batches; a
      // pixel's samples still reach its accumulator in order 0 .. spp-1.
      int x = x0, s = 0;
      PixelSampler::PixelKey key = PixelSampler::pixelKey(desc.film.seed, x, y);
      while (x < x1) {
        batch.samplers.clear();
        while (batch.size() < SampleBatch::kCapacity && x < x1) {
          addSample(batch, key, x, y, s, x - x0);
          if (++s == spp) {
            s = 0;
            if (++x < x1) key = PixelSampler::pixelKey(desc.film.seed, x, y);
          }
        }
        makeRays(batch, x0, y);
        // Camera rays of one row are coherent: traced together, they share Embree's node tests.
        scene.intersectCoherent(batch.rays, batch.size(), batch.hits, batch.found);
        for (int i = 0; i < batch.size(); ++i) {
          const SampleResult r = integrator.trace(batch.rays[i], batch.found[i] ? &batch.hits[i] : nullptr,
                                                  batch.samplers[static_cast<std::size_t>(i)], rays);
          acc[static_cast<std::size_t>(batch.pixel[i])].add(r, batch.weight[i]);
        }
      }
      for (int px = x0; px < x1; ++px) {
        PixelValue& pixel = film.at(px, y);
        acc[static_cast<std::size_t>(px - x0)].resolve(pixel);
        if (centreRay) traceCentre(pixel, px, y, rays);
      }
    }
    return true;
  }
};

}  // namespace

RenderResult renderScene(const SceneDesc& desc, const TraceableScene& scene, const RenderOptions& options) {
  const FilmDesc& fd = desc.film;
  if (fd.width <= 0 || fd.height <= 0) {
    throw std::invalid_argument("film: resolution must be positive, got " + std::to_string(fd.width) + "x" +
                                std::to_string(fd.height));
  }
  if (fd.spp <= 0) throw std::invalid_argument("film: spp must be positive, got " + std::to_string(fd.spp));
  const ShutterSampler shutter(desc, fd.width, fd.height);
  const Camera& camera = shutter.camera();
  const PixelFilter2D filter(fd.filter, fd.filterRadius);
  const IntegratorContext context(desc, scene);
  const std::unique_ptr<Integrator> integrator = makeIntegrator(context);
  const TileRenderer tiles{desc, scene, camera, filter, *integrator, shutter, wantsCentreRay(fd)};

  RenderResult result{Film(fd.width, fd.height), {}};
  const int ts = std::max(1, options.tileSize);
  const int tilesX = (fd.width + ts - 1) / ts;
  const int tilesY = (fd.height + ts - 1) / ts;
  const int tileCount = tilesX * tilesY;
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  ProgressReporter progress(tileCount, !options.progress);
  std::atomic<std::uint64_t> rays{0};
  std::atomic<int> done{0};

  const auto start = std::chrono::steady_clock::now();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tileCount, 1), [&](const tbb::blocked_range<int>& range) {
      for (int tile = range.begin(); tile != range.end(); ++tile) {
        if (options.cancel && options.cancel->load(std::memory_order_relaxed)) return;
        const int x0 = (tile % tilesX) * ts;
        const int y0 = (tile / tilesX) * ts;
        std::uint64_t r = 0;
        const bool complete = tiles.render(result.film, x0, y0, std::min(x0 + ts, fd.width),
                                           std::min(y0 + ts, fd.height), options.cancel, r);
        rays.fetch_add(r, std::memory_order_relaxed);
        if (!complete) return;
        done.fetch_add(1, std::memory_order_relaxed);
        progress.unitDone(r);
      }
    });
  });
  progress.finish();

  RenderStats& st = result.stats;
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  st.rays = rays.load();
  st.tilesDone = done.load();
  st.tilesTotal = tileCount;
  st.threads = threads;
  st.interrupted = st.tilesDone < tileCount;
  return result;
}

}  // namespace ct
