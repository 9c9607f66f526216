#pragma once
// The tiled renderer: 16x16-pixel tiles scheduled by oneTBB inside a
// task_arena of the requested thread count. Each pixel traces its own spp
// camera samples (sample positions drawn from the pixel filter, random
// numbers from PixelSampler), so the image is bit-identical for any thread
// count and tile order.

#include "geometry/traceable_scene.h"
#include "render/film.h"

#include <atomic>
#include <cstdint>

namespace ct {

struct RenderOptions {
  int threads = 0;                             ///< 0 = all cores
  bool progress = false;                       ///< progress line on stderr
  const std::atomic<bool>* cancel = nullptr;   ///< polled before each pixel row
  int tileSize = 16;                           ///< pixels
};

struct RenderStats {
  double seconds = 0.0;
  std::uint64_t rays = 0;   ///< every intersect and occlusion query
  int tilesDone = 0;
  int tilesTotal = 0;
  int threads = 0;
  bool interrupted = false;  ///< cancelled before all tiles were rendered
  double mraysPerSecond() const { return seconds > 0.0 ? static_cast<double>(rays) / seconds * 1e-6 : 0.0; }
};

struct RenderResult {
  Film film;
  RenderStats stats;
};

/// Renders desc (camera, film, integrator, lights, materials) against scene, which must
/// have been built from desc. Pixels not rendered after cancellation stay black with alpha 0.
/// Throws std::invalid_argument / std::runtime_error for an invalid camera, film or light.
RenderResult renderScene(const SceneDesc& desc, const TraceableScene& scene, const RenderOptions& options = {});

}  // namespace ct
