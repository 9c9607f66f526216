#pragma once
// The renderable form of a SceneDesc: curve buffers lowered to Embree (one
// mapping table in curve_lowering.cpp), overlays and objects. The renderer
// only talks to this interface; Embree types stay inside geometry/.

#include "geometry/curve_split.h"
#include "geometry/ray.h"
#include "scene/scene_desc.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ct {

struct GeometryOptions {
  int imageHeight = 512;  ///< used to pick flat-curve tessellation so no facets show
  int threads = 0;        ///< 0 = all cores (BVH build)
  CurveSplit split;       ///< long cubic segments are drawn as shorter exact pieces (curve_split.h)
  /// > 0: round cubic pieces traced as round linear chords within this fraction of their radius
  /// (chords.h); 0 (the default here): exact. Scene files default to GeometryDesc's values.
  double chordTolerance = 0.0;
  double chordPixelTolerance = 0.0;  ///< and within this fraction of a pixel (0: no pixel bound)
  double chordsPerRay = 0.0;         ///< most extra chords per expected ray (split.expectedRays); 0: no limit
};

/// Environment variable whose value is appended to Embree's device configuration
/// (e.g. "isa=avx2"); unset or empty: Embree's own choices.
inline constexpr const char* kEmbreeConfigEnv = "CURVETRACE_EMBREE_CONFIG";

/// The options a scene asks for (its `geometry` settings, film height), on `threads` threads.
GeometryOptions geometryOptionsFor(const SceneDesc& desc, int threads);

struct BuildStats {
  double seconds = 0.0;     ///< conversion + BVH build
  double lowerSeconds = 0.0;  ///< conversion: lowering, checks, splitting, Embree geometries
  double bvhSeconds = 0.0;    ///< rtcCommitScene
  std::size_t tracedSegments = 0;  ///< curve segments handed to Embree (after splitting)
  std::size_t curveSegments = 0;
  std::size_t wantedExtraPieces = 0;  ///< pieces the split's rule adds before the ray budget (0 without one; curve_split.h)
  std::size_t unsplitSegments = 0;    ///< segments the rule would split that the budget left whole
  int splitRefinements = 0;           ///< times the build halved the split's length ratio (curve_split.h)
  CurveSplit split;                   ///< the split the build used: its ray budget's k* and refined ratio applied
  std::size_t chords = 0;        ///< round linear chords traced in place of exact pieces (chords.h)
  std::size_t chordPieces = 0;   ///< the exact pieces they stand for
  std::size_t wantedChords = 0;  ///< chords the rule asked for when the ray budget refused them (else 0)
  std::size_t bytes = 0;    ///< vertex/index buffers
  std::string isa;          ///< Embree's ISA (e.g. "AVX512")
};

class TraceableScene {
 public:
  /// warn receives one message per problem (e.g. radius too large for the curvature), naming the curve.
  static std::unique_ptr<TraceableScene> build(const SceneDesc& desc, const GeometryOptions& options,
                                               const std::function<void(const std::string&)>& warn);
  virtual ~TraceableScene() = default;

  /// Closest hit in [ray.tnear, ray.tfar], or false.
  virtual bool intersect(const Ray& ray, SurfaceHit& hit) const = 0;
  /// The closest hits of n rays at once: found[i] says whether ray i hit, hits[i] is set
  /// only then. The hits of intersect(), ray by ray, up to rounding; a backend may trace
  /// coherent rays (a camera's, neighbouring film positions) faster together.
  virtual void intersectCoherent(const Ray* rays, int n, SurfaceHit* hits, bool* found) const {
    for (int i = 0; i < n; ++i) found[i] = intersect(rays[i], hits[i]);
  }
  /// Any hit in [ray.tnear, ray.tfar].
  virtual bool occluded(const Ray& ray) const = 0;
  /// A ray leaving `from` in direction dir that cannot re-hit the surface it starts on
  /// (no acne) and does not start inside another surface (no leaks).
  virtual Ray spawnRay(const SurfaceHit& from, const Vec3f& dir,
                       float tfar = std::numeric_limits<float>::infinity()) const = 0;
  /// A ray from `from` to the point `to` (shadow rays), stopping just short of it.
  virtual Ray spawnRayTo(const SurfaceHit& from, const Vec3f& to) const = 0;

  virtual Aabb bounds() const = 0;
  virtual const BuildStats& stats() const = 0;
};

}  // namespace ct
